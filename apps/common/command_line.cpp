#include "common/command_line.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>

#include "thorlx/error.h"

#ifndef THORLX_VERSION
#error "THORLX_VERSION must be defined by the build (apps/CMakeLists.txt)"
#endif

namespace thorlx::cli {

CommandLine::CommandLine(std::string tool, std::string purpose) : tool_(std::move(tool)), purpose_(std::move(purpose)) {}

CommandLine& CommandLine::usage(std::string synopsis) {
    usages_.push_back(std::move(synopsis));
    return *this;
}

CommandLine& CommandLine::flag(std::string name, std::string help, std::function<void()> on) {
    options_.push_back({std::move(name), "", std::move(help), Kind::kFlag, std::move(on), {}});
    return *this;
}

CommandLine& CommandLine::option(std::string name, std::string value_name, std::string help,
                                 std::function<void(const std::string&)> on) {
    options_.push_back({std::move(name), std::move(value_name), std::move(help), Kind::kValue, {}, std::move(on)});
    return *this;
}

CommandLine& CommandLine::list(std::string name, std::string value_name, std::string help,
                               std::function<void(const std::string&)> on) {
    options_.push_back({std::move(name), std::move(value_name), std::move(help), Kind::kList, {}, std::move(on)});
    return *this;
}

CommandLine& CommandLine::positional(std::string value_name, std::string help, std::function<void(const std::string&)> on) {
    positional_name_ = std::move(value_name);
    positional_help_ = std::move(help);
    on_positional_ = std::move(on);
    return *this;
}

const CommandLine::Option* CommandLine::find(const std::string& name) const {
    for (const Option& o : options_)
        if (o.name == name) return &o;
    return nullptr;
}

namespace {
bool isOptionWord(const std::string& a) { return a.size() > 2 && a[0] == '-' && a[1] == '-'; }

// `text` as lines of at most 100 columns.
std::string wrapped(const std::string& text) {
    std::string out, line;
    for (std::size_t start = 0; start < text.size();) {
        std::size_t end = text.find(' ', start);
        if (end == std::string::npos) end = text.size();
        const std::string word = text.substr(start, end - start);
        if (!line.empty() && line.size() + 1 + word.size() > 100) {
            out += line + "\n";
            line.clear();
        }
        line += (line.empty() ? "" : " ") + word;
        start = end + 1;
    }
    return out + line + "\n";
}
}  // namespace

bool CommandLine::parse(int argc, const char* const* argv) const {
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "-h" || a == "--help") {
            std::cout << help();
            return false;
        }
        if (a == "--version") {
            std::cout << version() << "\n";
            return false;
        }
        if (!isOptionWord(a)) {
            if (a.size() > 1 && a[0] == '-') throw Error("unknown option " + a + " (see " + tool_ + " --help)");
            if (!on_positional_) throw Error("unexpected argument '" + a + "' (see " + tool_ + " --help)");
            on_positional_(a);
            continue;
        }
        std::string value;
        bool has_value = false;
        if (const auto eq = a.find('='); eq != std::string::npos) {
            value = a.substr(eq + 1);
            a = a.substr(0, eq);
            has_value = true;
        }
        const Option* o = find(a);
        if (!o) throw Error("unknown option " + a + " (see " + tool_ + " --help)");
        switch (o->kind) {
            case Kind::kFlag:
                if (has_value) throw Error("option " + a + " takes no value, got '" + value + "'");
                o->on_flag();
                break;
            case Kind::kValue:
                if (!has_value) {
                    if (i + 1 >= argc) throw Error("option " + a + " needs a value (" + o->value_name + ")");
                    value = argv[++i];
                }
                o->on_value(value);
                break;
            case Kind::kList: {
                int taken = 0;
                if (has_value) o->on_value(value), ++taken;
                while (i + 1 < argc && !isOptionWord(argv[i + 1])) o->on_value(argv[++i]), ++taken;
                if (taken == 0) throw Error("option " + a + " needs at least one value (" + o->value_name + ")");
                break;
            }
        }
    }
    return true;
}

std::string CommandLine::help() const {
    std::string h;
    for (std::size_t k = 0; k < usages_.size(); ++k) h += (k ? "       " : "usage: ") + tool_ + " " + usages_[k] + "\n";
    h += "\n" + wrapped(purpose_) + "\n";
    std::vector<std::pair<std::string, std::string>> rows;
    if (on_positional_) rows.emplace_back(positional_name_, positional_help_);
    for (const Option& o : options_) {
        std::string left = o.name;
        if (o.kind == Kind::kValue) left += " " + o.value_name;
        if (o.kind == Kind::kList) left += " " + o.value_name + " [...]";
        rows.emplace_back(left, o.help);
    }
    rows.emplace_back("--help, -h", "print this help and exit");
    rows.emplace_back("--version", "print the version and exit");
    std::size_t width = 0;
    for (const auto& r : rows) width = std::max(width, r.first.size());
    width = std::min<std::size_t>(width, 28);
    h += "options (values in SI units unless a unit is named; --opt=value works as --opt value):\n";
    for (const auto& [left, text] : rows) {
        std::string cur = "  " + left;
        if (left.size() > width) {
            h += cur + "\n";
            cur = std::string(width + 2, ' ');
        } else {
            cur += std::string(width - left.size(), ' ');
        }
        // The help wrapped at 100 columns, continuation lines indented.
        bool first = true;
        for (std::size_t start = 0; start < text.size();) {
            std::size_t end = text.find(' ', start);
            if (end == std::string::npos) end = text.size();
            const std::string word = text.substr(start, end - start);
            if (!first && cur.size() + 1 + word.size() > 100) {
                h += cur + "\n";
                cur = std::string(width + 4, ' ') + word;
            } else {
                cur += (first ? "  " : " ") + word;
            }
            first = false;
            start = end + 1;
        }
        h += cur + "\n";
    }
    h += "\nexit status: 0 done, 1 the run (fit, diagnosis) failed, 2 bad usage or input.\n";
    return h;
}

std::string CommandLine::version() const { return tool_ + " (libthorlx " THORLX_VERSION ")"; }

std::vector<std::string> CommandLine::optionNames() const {
    std::vector<std::string> out;
    for (const Option& o : options_) out.push_back(o.name);
    return out;
}

int runTool(const std::string& tool, const std::function<int(bool& inputs_read)>& body) {
    bool inputs_read = false;
    try {
        return body(inputs_read);
    } catch (const std::exception& e) {
        std::cerr << tool << ": " << e.what() << "\n";
        return inputs_read ? kFailed : kBadInput;
    } catch (...) {  // a plugin may throw anything: still one line and the exit scheme, never an abort
        std::cerr << tool << ": an exception that is not a std::exception escaped (thrown by an effect plugin?); "
                             "nothing was written as complete\n";
        return kFailed;
    }
}

}  // namespace thorlx::cli
