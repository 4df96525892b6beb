#include "thorlx/calibrate/model_file_writer.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "model/parameter_units.h"
#include "thorlx/error.h"
#include "thorlx/model_description.h"

namespace thorlx::calibrate {

namespace {

std::string xmlEscape(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '&') o += "&amp;";
        else if (c == '<') o += "&lt;";
        else if (c == '>') o += "&gt;";
        else if (c == '"') o += "&quot;";
        else o += c;
    }
    return o;
}

// Replaces the value of attribute `name` in one element's text.
bool replaceAttribute(std::string& element, const std::string& name, const std::string& value) {
    const std::string key = " " + name + "=\"";
    const auto a = element.find(key);
    if (a == std::string::npos) return false;
    const auto start = a + key.size(), end = element.find('"', start);
    if (end == std::string::npos) return false;
    element.replace(start, end - start, xmlEscape(value));
    return true;
}

}  // namespace

void writeModelFileWithUpdates(const std::string& in_file, const std::map<std::string, ParameterUpdate>& updates,
                               const std::string& out_file) {
    const ModelDescription model = readModelFile(in_file);  // lines of every parameter
    std::ifstream in(in_file);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    for (const auto& [path, u] : updates) {
        const Parameter& p = model.parameterByPath(path);
        std::string& line = lines.at(std::size_t(p.line - 1));
        // Back to the file's own unit.
        model::SiUnit si;
        model::lookupUnit(p.unit, si);
        const double factor = si.factor;
        std::ostringstream v;
        v.precision(10);
        v << u.value_si / factor;
        if (line.find("name=\"" + p.name + "\"") == std::string::npos || !replaceAttribute(line, "value", v.str()) ||
            !replaceAttribute(line, "source", u.source))
            throw Error(in_file + ":" + std::to_string(p.line) + ": cannot update parameter '" + path +
                        "': its element must sit on one line with its value and source attributes");
    }
    // Plugins the file finds beside itself or by a relative path: point the
    // written file (possibly elsewhere) at the same libraries.
    namespace fs = std::filesystem;
    const fs::path in_dir = fs::absolute(in_file).parent_path(), out_dir = fs::absolute(out_file).parent_path();
    for (const PluginReference& pr : model.plugins) {
        fs::path lib;
        if (pr.library.find('/') != std::string::npos) {
            if (fs::path(pr.library).is_relative()) lib = in_dir / pr.library;
        } else if (fs::exists(in_dir / ("lib" + pr.library + ".so"))) {
            lib = in_dir / ("lib" + pr.library + ".so");
        }
        if (lib.empty() || in_dir == out_dir) continue;
        std::string rel = fs::relative(lib, out_dir).string();
        if (rel.find('/') == std::string::npos) rel = "./" + rel;  // still a path, not a bare name
        if (!replaceAttribute(lines.at(std::size_t(pr.line - 1)), "library", rel))
            throw Error(in_file + ":" + std::to_string(pr.line) + ": cannot update plugin '" + pr.name +
                        "': its element must sit on one line with its library attribute");
    }
    const std::filesystem::path tmp = out_file + ".tmp";
    {
        std::ofstream out(tmp);
        for (const auto& l : lines) out << l << "\n";
        if (!out) throw Error(out_file + ": cannot write the model file");
    }
    std::filesystem::rename(tmp, out_file);
}

}  // namespace thorlx::calibrate
