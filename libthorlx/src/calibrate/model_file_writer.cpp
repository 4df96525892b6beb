#include "thorlx/calibrate/model_file_writer.h"

#include "thorlx/io/output_folder.h"

#include <algorithm>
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

std::string forceElementXml(const ForceElementDescription& fe, const std::string& indent) {
    std::ostringstream o;
    o.precision(10);
    o << indent << "<thorlx:force type=\"" << xmlEscape(fe.type) << "\" name=\"" << xmlEscape(fe.name) << "\"";
    for (const auto& [k, v] : fe.refs) o << " " << k << "=\"" << xmlEscape(v) << "\"";
    o << ">\n";
    for (const auto& [name, p] : fe.params)
        o << indent << "  <thorlx:param name=\"" << xmlEscape(name) << "\" value=\"" << p.value << "\" unit=\""
          << xmlEscape(p.dimension) << "\" source=\"" << xmlEscape(p.source) << "\"/>\n";
    o << indent << "</thorlx:force>\n";
    return o.str();
}

void writeModelFileWithUpdates(const std::string& in_file, const std::map<std::string, ParameterUpdate>& updates,
                               const std::string& out_file, const std::vector<ForceElementDescription>& additions) {
    const ModelDescription model = readModelFile(in_file);  // lines of every parameter
    std::ifstream in(in_file);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    std::vector<ForceElementDescription> added = additions;
    for (const ForceElementDescription& fe : added)
        if (model.findForce(fe.name)) throw Error(in_file + ": cannot add force element '" + fe.name + "': the file has one of that name");
    for (const auto& [path, u] : updates) {
        const ParameterPath where = ParameterPath::parse(path);
        auto it = std::find_if(added.begin(), added.end(), [&](const ForceElementDescription& fe) {
            return !where.isGlobal() && fe.name == where.element && fe.params.count(where.name);
        });
        if (it != added.end()) {
            Parameter& p = it->params.at(where.name);
            p.value = p.file_value = u.value_si;
            p.source = u.source;
            continue;
        }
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
    for (const EffectPluginReference& pr : model.effect_plugins) {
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
    if (!added.empty()) {
        auto end = std::find_if(lines.rbegin(), lines.rend(), [](const std::string& l) { return l.find("</robot>") != std::string::npos; });
        if (end == lines.rend()) throw Error(in_file + ": no </robot> line to add force elements before");
        std::vector<std::string> block;
        for (const ForceElementDescription& fe : added) {
            std::istringstream xml(forceElementXml(fe));
            for (std::string l; std::getline(xml, l);) block.push_back(l);
        }
        lines.insert(end.base() - 1, block.begin(), block.end());
    }
    std::string text;
    for (const auto& l : lines) text += l + "\n";
    io::writeFileAtomically(out_file, text, "model file");
}

}  // namespace thorlx::calibrate
