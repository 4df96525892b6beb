// Reading a measurement set: find its data (ISO-MME or CSV), read every
// channel with its own time base through the io module, apply the mapping
// file. The io readers already refuse bad files with file/line/channel; what
// is checked here is what only a comparison needs (enough samples to
// resample, one measured channel per mapped code).
#include "thorlx/compare/measurement_set.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <system_error>

#include "thorlx/error.h"
#include "thorlx/io/channel_csv.h"
#include "thorlx/io/iso_mme.h"

namespace fs = std::filesystem;

namespace thorlx::compare {
namespace {

bool hasMme(const fs::path& dir) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return false;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        if (ext == ".mme" && e.is_regular_file(ec)) return true;
    }
    return false;
}

bool isIsoCode(const std::string& s) {
    if (s.size() != 16) return false;
    for (char c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) return false;
    return true;
}

void checkSamples(const MeasuredChannel& c) {
    if (c.time.size() < 2)
        throw Error("file '" + c.file + "', channel " + c.measured_code + ": " + std::to_string(c.time.size()) +
                    " sample(s); expected at least 2 to resample");
}

MeasurementSet readIsoMmeSet(const fs::path& data_dir, const std::string& dir, const ChannelMap* map) {
    MeasurementSet set;
    set.dir = dir;
    set.format = "iso-mme";
    const io::IsoMmeHeader header = io::readIsoMmeHeader(data_dir.string());
    set.test_name = header.test_number;
    for (const auto& e : fs::directory_iterator(data_dir)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        if (ext == ".mme") set.file = e.path().string();
    }
    for (io::SampledChannel& s : io::readIsoMmeChannels(data_dir.string())) {
        MeasuredChannel m;
        m.measured_code = s.channel.iso_code;
        m.source_name = s.channel.name;
        m.file = s.file;
        m.data_status = s.data_status;
        m.accuracy_fraction = s.accuracy_fraction;
        m.accuracy = s.accuracy;
        m.time.resize(s.channel.values.size());
        for (std::size_t i = 0; i < m.time.size(); ++i) m.time[i] = s.timeAt(i);
        m.channel = std::move(s.channel);
        if (map)
            if (const ChannelMapEntry* e = map->find(m.measured_code, m.source_name)) {
                m.channel.iso_code = e->iso_code;
                m.negated = e->negate;
            }
        set.channels.push_back(std::move(m));
    }
    return set;
}

// io's reader would take a first data row for the units and call "0" an
// unknown unit; say what is actually missing.
void checkUnitsRow(const fs::path& csv) {
    std::ifstream in(csv, std::ios::binary);
    std::string line;
    int number = 0, seen = 0;
    while (seen < 2 && std::getline(in, line)) {
        ++number;
        std::size_t b = line.find_first_not_of(" \t\r\xEF\xBB\xBF");
        if (b == std::string::npos) continue;
        if (++seen < 2) continue;
        std::string first = line.substr(b, line.find(',', b) - b);
        while (!first.empty() && (first.back() == ' ' || first.back() == '\t' || first.back() == '\r')) first.pop_back();
        char* end = nullptr;
        std::strtod(first.c_str(), &end);
        if (!first.empty() && end == first.c_str() + first.size())
            throw Error("file '" + csv.string() + "', line " + std::to_string(number) +
                        ": no units row after the header (this line is data); expected a units row such as "
                        "'s,N,Nm' so that the values can be brought to SI");
    }
}

MeasurementSet readCsvSet(const fs::path& csv, const std::string& dir, const ChannelMap* map) {
    checkUnitsRow(csv);
    MeasurementSet set;
    set.dir = dir;
    set.format = "csv";
    set.file = csv.string();
    set.test_name = fs::path(dir).filename().string();
    if (set.test_name.empty()) set.test_name = fs::path(dir).parent_path().filename().string();
    io::ChannelCsvReadOptions opt;
    if (map) opt.name_to_iso = map->nameToIso();
    io::CsvColumns cols = io::readChannelCsvColumns(csv.string(), opt);
    for (Channel& c : cols.channels) {
        MeasuredChannel m;
        // The reader sets name only when the column name differs from the code (a mapped name).
        m.source_name = c.name.empty() ? c.iso_code : c.name;
        m.measured_code = isIsoCode(m.source_name) ? m.source_name : c.iso_code;
        m.file = csv.string();
        m.time = cols.time;
        if (map)
            if (const ChannelMapEntry* e = map->find(m.source_name)) m.negated = e->negate;
        m.channel = std::move(c);
        set.channels.push_back(std::move(m));
    }
    return set;
}

}  // namespace

std::string findMeasurementData(const std::string& dir) {
    const fs::path d(dir);
    std::error_code ec;
    if (hasMme(d)) return d.string();
    if (hasMme(d / "iso-mme")) return (d / "iso-mme").string();
    if (fs::is_regular_file(d / "channels.csv", ec)) return (d / "channels.csv").string();
    return {};
}

MeasurementSet readMeasurementSet(const std::string& dir, const ChannelMap* map) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw Error("measurement set '" + dir + "': no such folder; expected a folder holding an ISO-MME data set "
                    "(*.mme, or iso-mme/*.mme) or channels.csv");
    const std::string data = findMeasurementData(dir);
    if (data.empty())
        throw Error("measurement set '" + dir + "': no *.mme, iso-mme/*.mme or channels.csv in this folder; "
                    "expected an ISO-MME data set or a channels.csv");
    MeasurementSet set = fs::path(data).filename() == "channels.csv" && !hasMme(data)
                             ? readCsvSet(data, dir, map)
                             : readIsoMmeSet(data, dir, map);
    if (set.channels.empty())
        throw Error("measurement set '" + dir + "', file '" + set.file + "': no channels; expected at least one");
    std::map<std::string, const MeasuredChannel*> by_code;
    for (MeasuredChannel& m : set.channels) {
        checkSamples(m);
        if (auto [it, fresh] = by_code.emplace(m.channel.iso_code, &m); !fresh)
            throw Error("file '" + m.file + "', channel " + m.measured_code + " and file '" + it->second->file +
                        "', channel " + it->second->measured_code + ": both map to " + m.channel.iso_code +
                        (map ? " (map '" + map->file + "')" : std::string()) + "; expected each code once");
        if (m.negated)
            for (double& v : m.channel.values) v = -v;
    }
    return set;
}

}  // namespace thorlx::compare
