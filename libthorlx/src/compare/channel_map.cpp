// The mapping file with the "-" (negate) extension. The file is checked by
// io::readChannelNameMap, so both readers accept and refuse the same things;
// the only work here is taking the '-' off the codes (into a temporary copy
// with the same lines, so line numbers in messages stay right) and
// remembering which names carried it.
#include "thorlx/compare/channel_map.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "io/text.h"
#include "thorlx/io/output_folder.h"
#include "io/text.h"
#include "thorlx/error.h"
#include "thorlx/io/channel_csv.h"

namespace fs = std::filesystem;

namespace thorlx::compare {
namespace {

using io::text::trim;  // io/text.h

// One line of the map: its first field (the name, unquoted) and where the
// second field's first character is (npos when there is no second field).
struct LineFields {
    std::string name;
    std::size_t code_pos = std::string::npos;
};

LineFields scanLine(const std::string& line) {
    LineFields f;
    std::size_t i = 0;
    const std::size_t n = line.size();
    while (i < n && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i < n && line[i] == '#') return f;
    if (i < n && line[i] == '"') {
        ++i;
        while (i < n) {
            if (line[i] == '"') {
                if (i + 1 < n && line[i + 1] == '"') {
                    f.name += '"';
                    i += 2;
                    continue;
                }
                ++i;
                break;
            }
            f.name += line[i++];
        }
        while (i < n && line[i] != ',' && line[i] != '#') ++i;
    } else {
        while (i < n && line[i] != ',' && line[i] != '#') f.name += line[i++];
        f.name = trim(f.name);
    }
    if (i >= n || line[i] != ',') return f;
    ++i;
    while (i < n && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i < n && line[i] == '"') ++i;  // a quoted code: its sign is inside the quotes
    f.code_pos = i;
    return f;
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    if (from.empty()) return s;
    for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
        s.replace(p, from.size(), to);
    return s;
}

}  // namespace

const ChannelMapEntry* ChannelMap::find(const std::string& code, const std::string& name) const {
    if (auto it = entries.find(code); it != entries.end()) return &it->second;
    if (!name.empty())
        if (auto it = entries.find(name); it != entries.end()) return &it->second;
    return nullptr;
}

std::map<std::string, std::string> ChannelMap::nameToIso() const {
    std::map<std::string, std::string> m;
    for (const auto& [name, e] : entries) m.emplace(name, e.iso_code);
    return m;
}

ChannelMap readChannelMap(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        const int err = errno;
        throw Error("file '" + file + "': cannot open channel map for reading (" + std::strerror(err) +
                    "); expected a readable file of name,iso_code lines");
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    std::string all = ss.str();

    // Split keeping the line ends, so the copy has the file's lines exactly: LF, CR LF or a
    // lone CR, as io::text::splitLines (the name map's reader) counts them.
    std::vector<std::string> lines;
    for (std::size_t pos = 0; pos < all.size();) {
        std::size_t end = all.find_first_of("\r\n", pos);
        if (end == std::string::npos) end = all.size();
        else if (all[end] == '\r' && end + 1 < all.size() && all[end + 1] == '\n') end += 2;
        else ++end;
        lines.push_back(all.substr(pos, end - pos));
        pos = end;
    }
    std::map<std::string, int> line_of;  // name -> first line (for ChannelMapEntry::line)
    std::map<std::string, bool> negated;
    bool any_sign = false;
    for (std::size_t k = 0; k < lines.size(); ++k) {
        std::string& l = lines[k];
        const std::string body = k == 0 && l.compare(0, 3, "\xEF\xBB\xBF") == 0 ? l.substr(3) : l;
        const std::size_t offset = l.size() - body.size();
        const LineFields f = scanLine(body);
        if (f.code_pos == std::string::npos) continue;
        line_of.emplace(f.name, static_cast<int>(k + 1));
        if (f.code_pos < body.size() && body[f.code_pos] == '-') {
            l.erase(offset + f.code_pos, 1);
            negated[f.name] = true;
            any_sign = true;
        }
    }

    std::map<std::string, std::string> plain;
    if (!any_sign) {
        plain = io::readChannelNameMap(file);
    } else {
        const std::string tmp = (fs::temp_directory_path() / fs::path(io::temporarySibling(
                                                                  fs::path(file).filename().string()))
                                                                  .filename())
                                    .string();
        {
            std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
            for (const auto& l : lines) out << l;
            if (!out) throw Error("file '" + file + "': cannot make a working copy '" + tmp + "'");
        }
        try {
            plain = io::readChannelNameMap(tmp);
        } catch (const Error& e) {
            std::error_code ec;
            fs::remove(tmp, ec);
            throw Error(replaceAll(e.what(), tmp, file));
        }
        std::error_code ec;
        fs::remove(tmp, ec);
    }

    ChannelMap m;
    m.file = file;
    for (const auto& [name, code] : plain) {
        ChannelMapEntry e;
        e.iso_code = code;
        e.negate = negated.count(name) > 0;
        if (auto it = line_of.find(name); it != line_of.end()) e.line = it->second;
        m.entries.emplace(name, e);
    }
    return m;
}

}  // namespace thorlx::compare
