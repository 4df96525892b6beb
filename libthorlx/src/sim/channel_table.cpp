#include "thorlx/channel_table.h"

#include "install_layout.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "thorlx/error.h"

namespace thorlx {

namespace {
std::vector<std::string> splitCsv(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
        if (c == '"') quoted = !quoted;
        else if (c == ',' && !quoted) { out.push_back(cell); cell.clear(); }
        else cell += c;
    }
    out.push_back(cell);
    return out;
}
}  // namespace

ChannelTable readChannelTable(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open channel table");
    ChannelTable t;
    t.file = path;
    const std::vector<std::string> header = {"iso_code", "name", "quantity", "unit", "cfc", "frame", "polarity"};
    std::string line;
    int n = 0;
    bool seen_header = false;
    while (std::getline(in, line)) {
        ++n;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty() || line[0] == '#') continue;
        const auto cells = splitCsv(line);
        if (!seen_header) {
            if (cells != header) throw Error(path + ":" + std::to_string(n) + ": header must be iso_code,name,quantity,unit,cfc,frame,polarity");
            seen_header = true;
            continue;
        }
        if (cells.size() != header.size())
            throw Error(path + ":" + std::to_string(n) + ": expected 7 columns, found " + std::to_string(cells.size()));
        ChannelSpec c{cells[0], cells[1], cells[2], cells[3], 0, cells[5], cells[6], n};
        std::string code = c.iso_code;
        const auto s = code.find("{S}");
        if (s != std::string::npos) code.replace(s, 3, "LE");
        if (code.size() != 16)
            throw Error(path + ":" + std::to_string(n) + ": column iso_code: '" + c.iso_code + "' is not 16 characters");
        try {
            c.cfc = std::stoi(cells[4]);
        } catch (...) {
            throw Error(path + ":" + std::to_string(n) + ": column cfc: expected an integer, got '" + cells[4] + "'");
        }
        t.channels.push_back(c);
    }
    if (!seen_header) throw Error(path + ": empty channel table");
    return t;
}

std::vector<ChannelSpec> ChannelTable::forSide(const std::string& side) const {
    std::vector<ChannelSpec> out = channels;
    for (ChannelSpec& c : out) {
        const auto s = c.iso_code.find("{S}");
        if (s != std::string::npos) c.iso_code.replace(s, 3, side == "right" ? "RI" : "LE");
    }
    return out;
}

std::string dataRoot() {
    if (const char* d = std::getenv("THORLX_DATA_DIR")) return d;  // an override, never needed
    // The source tree for the library in its build directory; an installed copy's own tree otherwise.
    if (install::runningFromBuildTree()) return THORLX_DATA_DIR;
    return install::installedDataDirectory().string();
}

std::string defaultChannelTablePath() { return dataRoot() + "/data/channels/thorlx_channels.csv"; }

}  // namespace thorlx
