#include "io/json_text.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "thorlx/error.h"

namespace thorlx::io {

using nlohmann::json;

namespace {

int lineOfByte(const std::string& text, std::size_t byte) {
    const std::size_t before = std::min(byte > 0 ? byte - 1 : 0, text.size());
    return 1 + int(std::count(text.begin(), text.begin() + before, '\n'));
}

// The DOM parser's events, plus a set of keys per open object.
class StrictSax {
public:
    explicit StrictSax(json& root) : dom_(root, true) {}

    bool null() { return dom_.null(); }
    bool boolean(bool v) { return dom_.boolean(v); }
    bool number_integer(json::number_integer_t v) { return dom_.number_integer(v); }
    bool number_unsigned(json::number_unsigned_t v) { return dom_.number_unsigned(v); }
    bool number_float(json::number_float_t v, const json::string_t& s) { return dom_.number_float(v, s); }
    bool string(json::string_t& v) {
        ++seen_[v];
        return dom_.string(v);
    }
    bool binary(json::binary_t& v) { return dom_.binary(v); }
    bool start_object(std::size_t n) {
        keys_.emplace_back();
        path_.emplace_back();
        return dom_.start_object(n);
    }
    bool key(json::string_t& k) {
        ++seen_[k];
        path_.back() = k;
        if (!keys_.back().insert(k).second) {
            duplicate_ = k;
            duplicate_path_ = joinedPath();
            duplicate_occurrence_ = seen_[k];
            return false;  // stops the parse
        }
        return dom_.key(k);
    }
    bool end_object() {
        keys_.pop_back();
        path_.pop_back();
        return dom_.end_object();
    }
    bool start_array(std::size_t n) {
        path_.emplace_back("[]");
        return dom_.start_array(n);
    }
    bool end_array() {
        path_.pop_back();
        return dom_.end_array();
    }
    bool parse_error(std::size_t byte, const std::string&, const nlohmann::detail::exception& e) {
        error_byte_ = byte;
        error_ = e.what();
        return false;
    }

    std::string duplicate_, duplicate_path_, error_;
    int duplicate_occurrence_ = 0;
    std::size_t error_byte_ = 0;

private:
    std::string joinedPath() const {
        std::string p;
        for (const std::string& s : path_)
            if (s == "[]") p += "[]";
            else p += (p.empty() ? "" : ".") + s;
        return p;
    }
    nlohmann::detail::json_sax_dom_parser<json> dom_;
    std::vector<std::set<std::string>> keys_;
    std::vector<std::string> path_;
    std::map<std::string, int> seen_;  // strings (keys and values) read so far
};

// The line of the n-th "text" in the file (best effort: 0 when not found as written).
int lineOfOccurrence(const std::string& file_text, const std::string& s, int n) {
    const std::string quoted = json(s).dump();
    std::size_t at = 0;
    for (int k = 0; k < n; ++k) {
        at = file_text.find(quoted, k == 0 ? 0 : at + 1);
        if (at == std::string::npos) return 0;
    }
    return lineOfByte(file_text, at + 1);
}

}  // namespace

json parseJsonText(const std::string& text, const std::string& file) {
    json root;
    StrictSax sax(root);
    const bool ok = json::sax_parse(text, &sax, json::input_format_t::json, false);
    if (!sax.duplicate_.empty()) {
        const int line = lineOfOccurrence(text, sax.duplicate_, sax.duplicate_occurrence_);
        throw Error(file + (line > 0 ? ":" + std::to_string(line) : "") + ": field '" + sax.duplicate_path_ +
                    "' is given twice in one object (each field takes one value)");
    }
    if (!ok || !sax.error_.empty()) {
        // nlohmann's own "at line L, column C" counts a newline that ends a bad token
        // as read; keep only its description and give our line.
        std::string why = sax.error_.empty() ? "invalid JSON" : sax.error_;
        const std::size_t at = why.find("parse error at line ");
        const std::size_t colon = at == std::string::npos ? at : why.find(": ", at);
        if (colon != std::string::npos) why.erase(0, colon + 2);
        throw Error(file + ":" + std::to_string(lineOfByte(text, sax.error_byte_)) + ": JSON syntax error: " + why);
    }
    return root;
}

json readJsonFile(const std::string& path, const std::string& what) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open " + what);
    std::stringstream buf;
    buf << in.rdbuf();
    return parseJsonText(buf.str(), path);
}

}  // namespace thorlx::io
