#include "thorlx/io/iso_mme.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <system_error>

#include "io/text.h"
#include "thorlx/error.h"
#include "thorlx/io/units.h"

namespace fs = std::filesystem;

namespace thorlx::io {
namespace {

using namespace text;  // io/text.h

// ---------------------------------------------------------------- text helpers



// Keys are compared ignoring case and runs of blanks: writers differ in both
// ("Name of the Channel", "Sampling  interval").
std::string normKey(const std::string& key) {
    std::string out;
    bool blank = false;
    for (char c : trim(key)) {
        if (c == ' ' || c == '\t') {
            blank = true;
            continue;
        }
        if (blank && !out.empty()) out += ' ';
        blank = false;
        out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return out;
}

bool isNoValue(const std::string& v) {
    const std::string t = lower(trim(v));
    return t.empty() || t == "novalue";
}


bool hasLineBreak(const std::string& s) {
    return s.find('\n') != std::string::npos || s.find('\r') != std::string::npos;
}


// "file 'F', line N, channel C" with the parts that are known.
std::string where(const std::string& file, std::size_t line = 0, const std::string& channel = {}) {
    std::string w = "file '" + file + "'";
    if (line) w += ", line " + std::to_string(line);
    if (!channel.empty()) w += ", channel " + channel;
    return w;
}




bool parseCount(const std::string& text, std::size_t& out) {
    const std::string s = trim(text);
    if (s.empty()) return false;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}



std::vector<TextLine> readLines(const fs::path& path, const std::string& what) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        const int err = errno;
        throw Error(where(path.string()) + ": cannot open " + what + " for reading (" + std::strerror(err) +
                    "); expected a readable file");
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw Error(where(path.string()) + ": read error in " + what);
    return text::splitLines(ss.str());
}

bool splitKeyValue(const std::string& line, std::string& key, std::string& value) {
    const std::size_t c = line.find(':');
    if (c == std::string::npos) return false;
    key = trim(line.substr(0, c));
    value = trim(line.substr(c + 1));
    return !key.empty();
}

struct Field {
    std::string key;   // as written
    std::string norm;  // normKey(key)
    std::string value;
    std::size_t line;
};

// A file of "Key :value" lines (.mme, .chn); blank lines are skipped.
std::vector<Field> readFieldFile(const fs::path& path, const std::string& what) {
    std::vector<Field> fields;
    for (const auto& l : readLines(path, what)) {
        if (trim(l.text).empty()) continue;
        Field f;
        if (!splitKeyValue(l.text, f.key, f.value))
            throw Error(where(path.string(), l.number) + ": " + quote(l.text) +
                        " is not a header line; expected 'Key :value'");
        f.norm = normKey(f.key);
        f.line = l.number;
        fields.push_back(std::move(f));
    }
    return fields;
}

// ------------------------------------------------------------- data-set layout

bool iequals(const std::string& a, const std::string& b) { return lower(a) == lower(b); }

struct Layout {
    fs::path mme;
    fs::path channel_dir;  // empty when there is none
    fs::path chn;          // empty when there is none
};

Layout locate(const std::string& dir_or_mme, bool need_channels) {
    const fs::path p(dir_or_mme);
    std::error_code ec;
    Layout lay;
    if (fs::is_directory(p, ec)) {
        std::vector<fs::path> found;
        for (const auto& e : fs::directory_iterator(p, ec))
            if (e.is_regular_file(ec) && iequals(e.path().extension().string(), ".mme")) found.push_back(e.path());
        if (ec) throw Error(where(p.string()) + ": cannot list folder (" + ec.message() + ")");
        if (found.empty())
            throw Error(where(p.string()) + ": no *.mme file in this folder; expected an ISO-MME data-set folder");
        if (found.size() > 1) {
            std::sort(found.begin(), found.end());
            std::string names;
            for (const auto& f : found) names += " " + f.filename().string();
            throw Error(where(p.string()) + ": several *.mme files (" + names +
                        " ); expected one, or pass the .mme file itself");
        }
        lay.mme = found.front();
    } else if (fs::is_regular_file(p, ec)) {
        if (!iequals(p.extension().string(), ".mme"))
            throw Error(where(p.string()) + ": not a .mme file; expected an ISO-MME data-set folder or its .mme file");
        lay.mme = p;
    } else {
        throw Error(where(p.string()) + ": no such file or folder; expected an ISO-MME data-set folder or its .mme file");
    }

    const fs::path base = lay.mme.parent_path().empty() ? fs::path(".") : lay.mme.parent_path();
    for (const auto& e : fs::directory_iterator(base, ec))
        if (e.is_directory(ec) && iequals(e.path().filename().string(), "Channel")) lay.channel_dir = e.path();
    if (lay.channel_dir.empty()) {
        if (need_channels)
            throw Error(where(lay.mme.string()) + ": no 'Channel' folder beside the .mme file; expected " +
                        (base / "Channel").string());
        return lay;
    }
    const std::string stem = lay.mme.stem().string();
    std::vector<fs::path> chns;
    for (const auto& e : fs::directory_iterator(lay.channel_dir, ec)) {
        if (!e.is_regular_file(ec) || !iequals(e.path().extension().string(), ".chn")) continue;
        if (iequals(e.path().stem().string(), stem)) {
            lay.chn = e.path();
            break;
        }
        chns.push_back(e.path());
    }
    if (lay.chn.empty() && chns.size() == 1) lay.chn = chns.front();
    if (lay.chn.empty() && need_channels)
        throw Error(where(lay.channel_dir.string()) + ": no channel list; expected " +
                    (lay.channel_dir / (stem + ".chn")).string());
    return lay;
}

struct ChnEntry {
    std::string number;  // "001": also the channel file's extension
    std::string code;
    std::size_t line;
};

struct ChnFile {
    std::string instrumentation_standard;
    std::vector<ChnEntry> entries;
};

ChnFile readChn(const fs::path& chn) {
    const std::string file = chn.string();
    ChnFile out;
    std::size_t declared = 0, declared_line = 0;
    bool have_count = false;
    std::map<std::string, std::size_t> seen;  // code -> line
    for (const auto& f : readFieldFile(chn, "channel list")) {
        if (f.norm == "instrumentation standard") {
            out.instrumentation_standard = isNoValue(f.value) ? "" : f.value;
        } else if (f.norm == "number of channels") {
            if (!parseCount(f.value, declared))
                throw Error(where(file, f.line) + ": 'Number of channels' is " + quote(f.value) +
                            "; expected a whole number");
            have_count = true;
            declared_line = f.line;
        } else if (f.norm.compare(0, 16, "name of channel ") == 0) {
            ChnEntry e;
            e.number = trim(f.key.substr(f.key.find_last_of(" \t") + 1));
            e.line = f.line;
            // "11TIBILEUPTHFOZ0 / upper tibia Fz": the code is the first word.
            std::string v = f.value;
            const std::size_t slash = v.find('/');
            if (slash != std::string::npos) v = v.substr(0, slash);
            std::istringstream words(v);
            words >> e.code;
            if (!isIsoCode(e.code))
                throw Error(where(file, f.line) + ": " + f.key + " is " + quote(f.value) +
                            "; expected a 16-character ISO/TS 13499 channel code first");
            if (!seen.emplace(e.code, f.line).second)
                throw Error(where(file, f.line, e.code) + ": channel code listed twice (also line " +
                            std::to_string(seen[e.code]) + "); expected unique codes");
            out.entries.push_back(std::move(e));
        }
    }
    if (!have_count)
        throw Error(where(file) + ": no 'Number of channels' line; expected e.g. 'Number of channels          :3'");
    if (declared != out.entries.size())
        throw Error(where(file, declared_line) + ": 'Number of channels' is " + std::to_string(declared) + " but " +
                    std::to_string(out.entries.size()) + " 'Name of channel' lines follow; expected them to agree");
    return out;
}

fs::path channelFilePath(const Layout& lay, const ChnEntry& e) {
    const std::string name = lay.chn.stem().string() + "." + e.number;
    const fs::path exact = lay.channel_dir / name;
    std::error_code ec;
    if (fs::is_regular_file(exact, ec)) return exact;
    for (const auto& d : fs::directory_iterator(lay.channel_dir, ec))
        if (iequals(d.path().filename().string(), name) && d.is_regular_file(ec)) return d.path();
    throw Error(where(lay.chn.string(), e.line, e.code) + ": channel file is missing; expected " + exact.string());
}

// -------------------------------------------------------------- channel files

struct HeaderValue {
    std::string value;
    std::size_t line = 0;
};

SampledChannel readChannelFile(const fs::path& path, const ChnEntry& entry, const fs::path& chn) {
    const std::string file = path.string();
    const auto lines = readLines(path, "channel file");

    std::map<std::string, HeaderValue> hdr;  // first occurrence of each key
    std::vector<std::string> comments;
    std::size_t i = 0;
    for (; i < lines.size(); ++i) {
        const std::string& t = lines[i].text;
        if (trim(t).empty()) continue;
        std::string k, v;
        if (!splitKeyValue(t, k, v)) break;  // first line without ':' starts the data
        const std::string nk = normKey(k);
        if (nk == "comments") comments.push_back(v);
        const auto [it, fresh] = hdr.emplace(nk, HeaderValue{v, lines[i].number});
        // A field given twice with two values: which one the lab meant is not for the reader to
        // guess (comments may repeat; the same value twice is harmless).
        if (!fresh && nk != "comments" && trim(it->second.value) != trim(v))
            throw Error(where(file, lines[i].number, entry.code) + ": '" + trim(k) + "' given twice, " +
                        quote(it->second.value) + " on line " + std::to_string(it->second.line) + " and " + quote(v) +
                        " here; expected one value");
    }
    const std::size_t data_line = i < lines.size() ? lines[i].number : lines.size() + 1;

    // The channel code: the file's own, checked against the list's.
    std::string code = entry.code;
    if (auto it = hdr.find("channel code"); it != hdr.end() && !isNoValue(it->second.value)) {
        if (it->second.value != entry.code)
            throw Error(where(file, it->second.line, entry.code) + ": 'Channel code' is " +
                        quote(it->second.value) + " but " + where(chn.string(), entry.line) + " lists " +
                        entry.code + "; expected them to agree");
        code = it->second.value;
    }

    const auto require = [&](const char* key, const char* example) -> const HeaderValue& {
        auto it = hdr.find(normKey(key));
        if (it == hdr.end() || isNoValue(it->second.value))
            throw Error(where(file, data_line, code) + ": header (ending before line " + std::to_string(data_line) +
                        ") has no value for '" + key + "'; expected a line like '" + example + "'");
        return it->second;
    };
    const auto number = [&](const char* key, const char* example) {
        const HeaderValue& hv = require(key, example);
        double v = 0;
        const NumberStatus st = parseDouble(hv.value, v);
        if (st != NumberStatus::ok)
            throw Error(where(file, hv.line, code) + ": '" + key + "': " + numberProblem(st, hv.value));
        return std::make_pair(v, hv.line);
    };

    if (auto it = hdr.find("reference channel"); it != hdr.end() && lower(it->second.value) == "explicit")
        throw Error(where(file, it->second.line, code) +
                    ": 'Reference channel' is explicit (time in a separate channel); "
                    "expected implicit time ('Time of first sample' and 'Sampling interval')");

    SampledChannel sc;
    sc.file = file;
    sc.channel.iso_code = code;
    sc.t0 = number("Time of first sample", "Time of first sample        :-0.01").first;
    const auto [dt, dt_line] = number("Sampling interval", "Sampling interval           :0.0001");
    if (!(dt > 0))
        throw Error(where(file, dt_line, code) + ": 'Sampling interval' is " + formatDouble(dt) +
                    "; expected a positive number of seconds");
    sc.dt = dt;
    const HeaderValue& unit = require("Unit", "Unit                        :N");
    sc.source_unit = unit.value;
    const SiUnit si = toSi(unit.value, where(file, unit.line, code));
    sc.channel.unit = si.unit;
    const HeaderValue& count_hv = require("Number of samples", "Number of samples           :6000");
    std::size_t count = 0;
    if (!parseCount(count_hv.value, count))
        throw Error(where(file, count_hv.line, code) + ": 'Number of samples' is " + quote(count_hv.value) +
                    "; expected a whole number");

    if (auto it = hdr.find("name of the channel"); it != hdr.end() && !isNoValue(it->second.value))
        sc.channel.name = it->second.value;
    if (auto it = hdr.find("data source"); it != hdr.end() && !isNoValue(it->second.value))
        sc.data_source = it->second.value;
    if (auto it = hdr.find("data status"); it != hdr.end() && !isNoValue(it->second.value))
        sc.data_status = it->second.value;
    if (auto it = hdr.find("sensor accuracy"); it != hdr.end() && !isNoValue(it->second.value)) {
        const std::string& text = it->second.value;
        const std::size_t sp = text.find_first_of(" %");
        const std::string number = text.substr(0, sp), rest = sp == std::string::npos ? "" : text.substr(sp);
        const std::string unit_text = rest.substr(std::min(rest.find_first_not_of(' '), rest.size()));
        double v = 0;
        if (parseDouble(number, v) != NumberStatus::ok || !(v > 0) || unit_text.empty())
            throw Error(where(file, it->second.line, code) + ": 'Sensor accuracy' is " + quote(text) +
                        "; expected a standard uncertainty > 0 with '%' (of the reading) or a unit, e.g. '0.5 %' or '2 N'");
        if (unit_text == "%") {
            sc.accuracy_fraction = v / 100;
        } else {
            const SiUnit au = toSi(unit_text, where(file, it->second.line, code) + ": 'Sensor accuracy'");
            if (au.unit != si.unit)
                throw Error(where(file, it->second.line, code) + ": 'Sensor accuracy' is in " + quote(unit_text) +
                            ", not a unit of the channel's " + quote(unit.value) + " (or give '%')");
            sc.accuracy = v * au.scale;
        }
    }
    if (auto it = hdr.find("channel frequency class"); it != hdr.end() && !isNoValue(it->second.value)) {
        double cfc = 0;
        if (parseDouble(it->second.value, cfc) != NumberStatus::ok || cfc < 0 || cfc != std::floor(cfc) ||
            cfc > 1e6)
            throw Error(where(file, it->second.line, code) + ": 'Channel frequency class' is " +
                        quote(it->second.value) + "; expected a whole number (e.g. 60, 180, 600, 1000) or NOVALUE");
        sc.channel.cfc = static_cast<int>(cfc);
    }
    static const std::string frame_tag = "thorlx frame:";
    for (const auto& c : comments)
        if (c.compare(0, frame_tag.size(), frame_tag) == 0) sc.channel.frame = trim(c.substr(frame_tag.size()));
    if (sc.channel.frame.empty())
        if (auto it = hdr.find("reference system"); it != hdr.end() && !isNoValue(it->second.value))
            sc.channel.frame = it->second.value;

    // Data: one number a line.
    std::vector<double>& values = sc.channel.values;
    values.reserve(count);
    for (; i < lines.size(); ++i) {
        const std::string t = trim(lines[i].text);
        if (t.empty()) continue;
        if (t.find(':') != std::string::npos)
            throw Error(where(file, lines[i].number, code) + ": header line " + quote(t) +
                        " inside the data; expected one number a line after the header");
        double v = 0;
        const NumberStatus st = parseDouble(t, v);
        if (st != NumberStatus::ok)
            throw Error(where(file, lines[i].number, code) + ": sample " + std::to_string(values.size() + 1) + ": " +
                        numberProblem(st, t));
        if (values.size() == count)
            throw Error(where(file, lines[i].number, code) + ": more values than 'Number of samples' (" +
                        std::to_string(count) + ", line " + std::to_string(count_hv.line) +
                        "); expected exactly that many");
        values.push_back(v * si.scale);
    }
    if (values.size() < count)
        throw Error(where(file, lines.size(), code) + ": truncated: 'Number of samples' (line " +
                    std::to_string(count_hv.line) + ") is " + std::to_string(count) + " but the file ends after " +
                    std::to_string(values.size()) + " values; expected " + std::to_string(count));
    return sc;
}

// ------------------------------------------------------------------ writing

const char* const kPadding = "                            ";  // 28 blanks

std::string line(const std::string& key, const std::string& value) {
    std::string s = key;
    if (s.size() < 28) s.append(kPadding, 28 - s.size());
    s += ':';
    s += value.empty() ? std::string("NOVALUE") : value;
    s += "\r\n";  // the standard separates items by CR/LF
    return s;
}

void writeFile(const fs::path& path, const std::string& content) {
    std::FILE* f = std::fopen(path.string().c_str(), "wb");
    if (!f) {
        const int err = errno;
        throw Error(where(path.string()) + ": cannot create (" + std::strerror(err) + ")");
    }
    const std::size_t n = std::fwrite(content.data(), 1, content.size(), f);
    const int err = errno;
    const bool ok = n == content.size() && std::fflush(f) == 0;
    if (std::fclose(f) != 0 || !ok)
        throw Error(where(path.string()) + ": write failed (" + std::strerror(err) + ")");
}


// A sibling path that does not exist yet: ".<name>.<what>-<random>".
fs::path freshSibling(const fs::path& target, const std::string& what) {
    std::error_code ec;
    for (int tries = 0; tries < 100; ++tries) {
        fs::path p = target.parent_path() / ("." + target.filename().string() + "." + what + "-" + randomTag());
        if (!fs::exists(p, ec)) return p;
    }
    throw Error(where(target.string()) + ": cannot find a free temporary name beside it");
}

// Only an empty folder or one that holds a data set may be replaced.
bool replaceable(const fs::path& dir) {
    std::error_code ec;
    bool empty = true;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        empty = false;
        if (e.is_regular_file(ec) && iequals(e.path().extension().string(), ".mme")) return true;
    }
    return !ec && empty;
}

std::string sanitizeStem(const std::string& s) {
    std::string out;
    for (char c : s)
        out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') ? c : '_';
    while (!out.empty() && out.front() == '.') out.erase(0, 1);  // no hidden files
    return out;
}

std::string channelFile(const ChannelSet& set, const Channel& c, const IsoMmeHeader& h, const std::string& ctx) {
    const std::string& code = c.iso_code;
    std::string s;
    s += line("Test object number", std::isdigit(static_cast<unsigned char>(code[0])) ? code.substr(0, 1) : "");
    s += line("Name of the channel", c.name);
    s += line("Laboratory channel code", code);
    s += line("Customer channel code", "");
    s += line("Channel code", code);
    if (!c.frame.empty()) s += line("Comments", "thorlx frame: " + c.frame);
    s += line("Direction", code.substr(14, 1));
    s += line("Dimension", code.substr(12, 2));
    s += line("Channel frequency class", c.cfc > 0 ? std::to_string(c.cfc) : "");
    s += line("Unit", c.unit);
    s += line("Reference system", c.frame.empty() ? "" : "local");
    s += line("Sampling interval", formatDouble(set.dt));
    s += line("Time of first sample", formatDouble(set.t0));
    s += line("Number of samples", std::to_string(c.values.size()));
    s += line("Reference channel", "implicit");
    s += line("Data source", h.data_source);
    s += line("Data status", "ok");
    // Values are checked here, as they are formatted: a NaN found now aborts
    // the write and the temporary folder is discarded.
    std::size_t imax = 0, imin = 0;
    std::string data;
    data.reserve(c.values.size() * 24);
    for (std::size_t i = 0; i < c.values.size(); ++i) {
        const double v = c.values[i];
        if (!std::isfinite(v))
            throw Error(ctx + ", channel " + code + ": sample " + std::to_string(i) + " (t = " +
                        formatDouble(set.timeAt(i)) + " s) is " + formatDouble(v) + "; expected finite values");
        if (v > c.values[imax]) imax = i;
        if (v < c.values[imin]) imin = i;
        data += formatDouble(v);
        data += "\r\n";
    }
    const bool any = !c.values.empty();
    s += line("First global maximum value", any ? formatDouble(c.values[imax]) : "");
    s += line("Time of maximum value", any ? formatDouble(set.timeAt(imax)) : "");
    s += line("First global minimum value", any ? formatDouble(c.values[imin]) : "");
    s += line("Time of minimum value", any ? formatDouble(set.timeAt(imin)) : "");
    return s + data;
}

const std::set<std::string>& writerOwnedKeys() {
    static const std::set<std::string> k = {
        "data format edition number", "laboratory name", "laboratory test ref. number", "title",
        "medium no./number of media", "timestamp", "type of the test", "date of the test",
        "number of test objects"};
    return k;
}

}  // namespace

// ======================================================================= API

void writeIsoMme(const ChannelSet& set, const std::string& dir, const IsoMmeHeader& header) {
    const std::string ctx = "writeIsoMme to '" + dir + "'";

    // Everything that can be checked before touching the disk is checked here.
    if (!std::isfinite(set.t0))
        throw Error(ctx + ": t0 is " + formatDouble(set.t0) + "; expected a finite time in s");
    if (!std::isfinite(set.dt) || !(set.dt > 0))
        throw Error(ctx + ": dt is " + formatDouble(set.dt) + "; expected a positive, finite interval in s");
    std::map<std::string, std::size_t> seen;
    const std::size_t n = set.sampleCount();
    for (std::size_t k = 0; k < set.channels.size(); ++k) {
        const Channel& c = set.channels[k];
        const std::string cctx = ctx + ", channel " + std::to_string(k + 1) + " " + quote(c.iso_code);
        if (!isIsoCode(c.iso_code))
            throw Error(cctx + ": code is not an ISO/TS 13499 code; expected 16 letters or digits");
        if (!seen.emplace(c.iso_code, k).second)
            throw Error(cctx + ": code already used by channel " + std::to_string(seen[c.iso_code] + 1) +
                        "; expected unique codes");
        if (c.values.size() != n)
            throw Error(cctx + ": " + std::to_string(c.values.size()) + " samples but channel 1 (" +
                        set.channels.front().iso_code + ") has " + std::to_string(n) +
                        "; expected equal lengths on one time base");
        if (trim(c.unit).empty()) throw Error(cctx + ": empty unit; expected e.g. N, Nm, m/s**2, rad");
        toSi(c.unit, cctx);  // refuses units a reader would refuse
        if (hasLineBreak(c.name) || hasLineBreak(c.frame) || hasLineBreak(c.unit))
            throw Error(cctx + ": name, frame or unit holds a line break; expected single-line text");
        if (c.cfc < 0) throw Error(cctx + ": cfc is " + std::to_string(c.cfc) + "; expected 0 (none) or a CFC");
    }
    const std::string test_number = header.test_number.empty() ? set.test_name : header.test_number;
    for (const std::string* s : {&test_number, &header.title, &header.laboratory_name, &header.test_type,
                                 &header.test_date, &header.timestamp, &header.data_format_edition,
                                 &header.instrumentation_standard, &header.data_source})
        if (hasLineBreak(*s)) throw Error(ctx + ": header text " + quote(*s) + " holds a line break");
    for (const auto& [k, v] : header.fields) {
        if (trim(k).empty() || k.find(':') != std::string::npos || hasLineBreak(k) || hasLineBreak(v))
            throw Error(ctx + ": header field " + quote(k) + " = " + quote(v) +
                        "; expected a non-empty key without ':' and single-line text");
        if (writerOwnedKeys().count(normKey(k)))
            throw Error(ctx + ": header field " + quote(k) +
                        " is written from the IsoMmeHeader members; set the member instead");
    }

    fs::path target = fs::absolute(fs::path(dir)).lexically_normal();
    if (target.filename().empty()) target = target.parent_path();
    const std::string leaf = target.filename().string();
    if (leaf.empty() || leaf == "." || leaf == "..")
        throw Error(ctx + ": expected a folder path with a name");
    std::error_code ec;
    if (fs::exists(target, ec)) {
        if (!fs::is_directory(target, ec))
            throw Error(ctx + ": '" + target.string() + "' exists and is not a folder; expected a folder path");
        if (!replaceable(target))
            throw Error(ctx + ": '" + target.string() +
                        "' exists and holds no *.mme; refusing to replace a folder that is not a data set");
    }
    std::string stem = sanitizeStem(test_number);
    if (stem.empty()) stem = sanitizeStem(leaf);
    if (stem.empty()) stem = "test";

    fs::create_directories(target.parent_path(), ec);
    if (ec) throw Error(ctx + ": cannot create parent folder (" + ec.message() + ")");
    const fs::path tmp = freshSibling(target, "tmp");
    if (!fs::create_directory(tmp, ec) || ec)
        throw Error(ctx + ": cannot create temporary folder '" + tmp.string() + "' (" + ec.message() + ")");

    try {
        const fs::path chdir = tmp / "Channel";
        fs::create_directory(chdir, ec);
        if (ec) throw Error(ctx + ": cannot create '" + chdir.string() + "' (" + ec.message() + ")");

        std::set<char> objects;
        for (const auto& c : set.channels)
            if (std::isdigit(static_cast<unsigned char>(c.iso_code[0]))) objects.insert(c.iso_code[0]);

        std::string mme;
        mme += line("Data format edition number", header.data_format_edition.empty() ? "1.6"
                                                                                     : header.data_format_edition);
        mme += line("Laboratory name", header.laboratory_name);
        mme += line("Laboratory test ref. number", test_number);
        mme += line("Title", header.title);
        mme += line("Medium No./number of media", "1/1");
        mme += line("Timestamp", header.timestamp);
        mme += line("Type of the test", header.test_type);
        mme += line("Date of the test", header.test_date);
        mme += line("Number of test objects", std::to_string(objects.size()));
        for (const auto& [k, v] : header.fields) mme += line(trim(k), v);
        writeFile(tmp / (stem + ".mme"), mme);

        std::string chn;
        chn += line("Instrumentation standard", header.instrumentation_standard);
        chn += line("Number of channels", std::to_string(set.channels.size()));
        char num[24];
        for (std::size_t k = 0; k < set.channels.size(); ++k) {
            const Channel& c = set.channels[k];
            std::snprintf(num, sizeof num, "%03zu", k + 1);
            chn += line(std::string("Name of channel ") + num, c.name.empty() ? c.iso_code : c.iso_code + " / " + c.name);
            writeFile(chdir / (stem + "." + num), channelFile(set, c, header, ctx));
        }
        writeFile(chdir / (stem + ".chn"), chn);

        // Commit: the complete folder appears under its name in one rename.
        if (!fs::exists(target, ec)) {
            fs::rename(tmp, target, ec);
            if (ec) throw Error(ctx + ": cannot rename '" + tmp.string() + "' to '" + target.string() + "' (" +
                                ec.message() + ")");
        } else {
            const fs::path old = freshSibling(target, "old");
            fs::rename(target, old, ec);
            if (ec) throw Error(ctx + ": cannot move the previous data set aside (" + ec.message() + ")");
            fs::rename(tmp, target, ec);
            if (ec) {
                std::error_code ec2;
                fs::rename(old, target, ec2);  // put the previous data set back
                throw Error(ctx + ": cannot rename '" + tmp.string() + "' to '" + target.string() + "' (" +
                            ec.message() + ")");
            }
            fs::remove_all(old, ec);  // best effort: the new data set is in place
        }
    } catch (...) {
        std::error_code ec2;
        fs::remove_all(tmp, ec2);
        throw;
    }
}

IsoMmeHeader readIsoMmeHeader(const std::string& dir_or_mme_file) {
    const Layout lay = locate(dir_or_mme_file, false);
    IsoMmeHeader h;
    h.data_format_edition.clear();
    h.instrumentation_standard.clear();
    std::set<std::string> filled;
    const std::map<std::string, std::string*> members = {
        {"data format edition number", &h.data_format_edition}, {"laboratory name", &h.laboratory_name},
        {"laboratory test ref. number", &h.test_number},        {"title", &h.title},
        {"timestamp", &h.timestamp},                            {"type of the test", &h.test_type},
        {"date of the test", &h.test_date}};
    for (const auto& f : readFieldFile(lay.mme, "test header")) {
        if (auto it = members.find(f.norm); it != members.end()) {
            if (filled.insert(f.norm).second) *it->second = isNoValue(f.value) ? "" : f.value;
        } else if (f.norm != "medium no./number of media" && f.norm != "number of test objects") {
            h.fields.emplace_back(f.key, isNoValue(f.value) ? "" : f.value);
        }
    }
    if (h.test_number.empty()) h.test_number = lay.mme.stem().string();
    if (!lay.chn.empty()) h.instrumentation_standard = readChn(lay.chn).instrumentation_standard;
    return h;
}

std::vector<SampledChannel> readIsoMmeChannels(const std::string& dir_or_mme_file,
                                               const IsoMmeReadOptions& options) {
    const Layout lay = locate(dir_or_mme_file, true);
    const ChnFile chn = readChn(lay.chn);
    std::vector<const ChnEntry*> selected;
    if (options.channels.empty()) {
        for (const auto& e : chn.entries) selected.push_back(&e);
    } else {
        for (const auto& code : options.channels) {
            auto it = std::find_if(chn.entries.begin(), chn.entries.end(),
                                   [&](const ChnEntry& e) { return e.code == code; });
            if (it == chn.entries.end()) {
                std::string listed;
                for (const auto& e : chn.entries) listed += " " + e.code;
                throw Error(where(lay.chn.string(), 0, code) + ": requested channel is not in the data set; listed:" +
                            (listed.empty() ? std::string(" none") : listed));
            }
            selected.push_back(&*it);
        }
    }
    std::vector<SampledChannel> out;
    out.reserve(selected.size());
    for (const ChnEntry* e : selected) out.push_back(readChannelFile(channelFilePath(lay, *e), *e, lay.chn));
    return out;
}

ChannelSet readIsoMme(const std::string& dir_or_mme_file, const IsoMmeReadOptions& options, IsoMmeHeader* header) {
    IsoMmeHeader h = readIsoMmeHeader(dir_or_mme_file);
    std::vector<SampledChannel> channels = readIsoMmeChannels(dir_or_mme_file, options);
    ChannelSet set;
    set.test_name = h.test_number;
    if (!channels.empty()) {
        const SampledChannel& first = channels.front();
        set.t0 = first.t0;
        set.dt = first.dt;
        for (const SampledChannel& c : channels) {
            const bool same_dt = std::fabs(c.dt - first.dt) <= 1e-9 * first.dt;
            const bool same_t0 =
                std::fabs(c.t0 - first.t0) <= 1e-9 * std::max({std::fabs(first.t0), std::fabs(c.t0), first.dt});
            const bool same_n = c.channel.values.size() == first.channel.values.size();
            if (!same_dt || !same_t0 || !same_n)
                throw Error(where(c.file, 0, c.channel.iso_code) + ": time base t0 = " + formatDouble(c.t0) +
                            " s, dt = " + formatDouble(c.dt) + " s, " + std::to_string(c.channel.values.size()) +
                            " samples differs from channel " + first.channel.iso_code + " (t0 = " +
                            formatDouble(first.t0) + " s, dt = " + formatDouble(first.dt) + " s, " +
                            std::to_string(first.channel.values.size()) +
                            " samples); expected one common time base (use readIsoMmeChannels and resample)");
        }
        set.channels.reserve(channels.size());
        for (auto& c : channels) set.channels.push_back(std::move(c.channel));
    }
    if (header) *header = std::move(h);
    return set;
}

}  // namespace thorlx::io
