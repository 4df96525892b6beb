#include "thorlx/io/channel_csv.h"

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
#include <random>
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





std::string where(const std::string& file, std::size_t line = 0, const std::string& column = {}) {
    std::string w = "file '" + file + "'";
    if (line) w += ", line " + std::to_string(line);
    if (!column.empty()) w += ", " + column;
    return w;
}

std::string columnLabel(std::size_t index, const std::string& name) {
    return "column " + std::to_string(index + 1) + " " + quote(name);
}






std::vector<TextLine> readLines(const std::string& file, const std::string& what) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        const int err = errno;
        throw Error(where(file) + ": cannot open " + what + " for reading (" + std::strerror(err) +
                    "); expected a readable file");
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw Error(where(file) + ": read error in " + what);
    return text::splitLines(ss.str());
}

// Splits one CSV line. Quoted fields may hold ',' and '#' ("" is a quote).
// With `comments`, an unquoted '#' ends the line. Returns false (and `error`)
// for an unterminated quote or text after a closing quote.
bool splitCsv(const std::string& line, bool comments, std::vector<std::string>& out, std::string& error) {
    out.clear();
    std::size_t i = 0;
    const std::size_t n = line.size();
    const auto blank = [&](std::size_t k) { return k < n && (line[k] == ' ' || line[k] == '\t'); };
    bool more = true;
    while (more) {
        while (blank(i)) ++i;
        if (comments && i < n && line[i] == '#') {
            if (!out.empty()) out.push_back("");  // "a,#..." : an empty last field
            return true;
        }
        std::string field;
        if (i < n && line[i] == '"') {
            ++i;
            bool closed = false;
            while (i < n) {
                if (line[i] == '"') {
                    if (i + 1 < n && line[i + 1] == '"') {
                        field += '"';
                        i += 2;
                        continue;
                    }
                    ++i;
                    closed = true;
                    break;
                }
                field += line[i++];
            }
            if (!closed) {
                error = "unterminated quoted field";
                return false;
            }
            while (blank(i)) ++i;
            if (i < n && line[i] != ',' && !(comments && line[i] == '#')) {
                error = "text after a closing quote";
                return false;
            }
        } else {
            while (i < n && line[i] != ',' && !(comments && line[i] == '#')) field += line[i++];
            field = trim(field);
        }
        out.push_back(field);
        if (i < n && line[i] == ',') {
            ++i;
        } else {
            more = false;  // end of line, or a comment follows
        }
    }
    // A line that is only a comment gives no fields at all.
    if (comments && out.size() == 1 && out.front().empty()) {
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#') out.clear();
    }
    return true;
}

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"#\r\n") == std::string::npos && trim(s) == s) return s;
    std::string q = "\"";
    for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}


}  // namespace

// ======================================================================= API

std::map<std::string, std::string> readChannelNameMap(const std::string& file) {
    std::map<std::string, std::string> map;
    std::map<std::string, std::size_t> line_of;
    bool first = true;
    std::vector<std::string> f;
    std::string err;
    for (const auto& l : readLines(file, "channel name map")) {
        if (trim(l.text).empty()) continue;
        if (!splitCsv(l.text, true, f, err)) throw Error(where(file, l.number) + ": " + err);
        if (f.empty()) continue;  // comment line
        if (f.size() != 2)
            throw Error(where(file, l.number) + ": " + std::to_string(f.size()) +
                        " fields; expected two: name,iso_code");
        const bool header = first && lower(f[0]) == "name" && lower(f[1]) == "iso_code";
        first = false;
        if (header) continue;
        if (f[0].empty()) throw Error(where(file, l.number) + ": empty name; expected name,iso_code");
        if (!isIsoCode(f[1]))
            throw Error(where(file, l.number) + ": ISO code " + quote(f[1]) + " for " + quote(f[0]) +
                        "; expected 16 letters or digits");
        if (!line_of.emplace(f[0], l.number).second)
            throw Error(where(file, l.number) + ": name " + quote(f[0]) + " given twice (also line " +
                        std::to_string(line_of[f[0]]) + "); expected each name once");
        map.emplace(f[0], f[1]);
    }
    return map;
}

CsvColumns readChannelCsvColumns(const std::string& file, const ChannelCsvReadOptions& options) {
    CsvColumns out;
    out.file = file;
    const auto lines = readLines(file, "channel CSV");
    std::size_t li = 0;
    const auto nextLine = [&]() -> const TextLine* {
        while (li < lines.size() && trim(lines[li].text).empty()) ++li;
        return li < lines.size() ? &lines[li++] : nullptr;
    };
    std::string err;

    // Line 1: names.
    std::vector<std::string> names;
    const TextLine* hl = nextLine();
    if (!hl) throw Error(where(file) + ": empty file; expected a header line 'time,<ISO code>,...'");
    if (!splitCsv(hl->text, false, names, err)) throw Error(where(file, hl->number) + ": " + err);
    if (lower(names.front()) != "time")
        throw Error(where(file, hl->number, columnLabel(0, names.front())) +
                    ": first column is not the time; expected \"time\"");

    // Line 2: units.
    std::vector<std::string> units;
    const TextLine* ul = nextLine();
    if (!ul) throw Error(where(file) + ": no units line after the header; expected e.g. 's,N,Nm'");
    if (!splitCsv(ul->text, false, units, err)) throw Error(where(file, ul->number) + ": " + err);
    if (units.size() != names.size())
        throw Error(where(file, ul->number) + ": " + std::to_string(units.size()) + " units for " +
                    std::to_string(names.size()) + " columns (line " + std::to_string(hl->number) +
                    "); expected one unit per column");

    const SiUnit tu = toSi(units[0], where(file, ul->number, columnLabel(0, names[0])));
    if (tu.unit != "s")
        throw Error(where(file, ul->number, columnLabel(0, names[0])) + ": time unit " + quote(units[0]) +
                    " is not a time; expected s, ms or us");

    const std::size_t nch = names.size() - 1;
    std::vector<double> scale(nch);
    std::map<std::string, std::size_t> col_of;  // code -> column index
    out.channels.resize(nch);
    for (std::size_t k = 0; k < nch; ++k) {
        const std::string& name = names[k + 1];
        const std::string label = columnLabel(k + 1, name);
        std::string code;
        if (auto it = options.name_to_iso.find(name); it != options.name_to_iso.end())
            code = it->second;
        else if (isIsoCode(name))
            code = name;
        else
            throw Error(where(file, hl->number, label) +
                        ": name is neither a 16-character ISO/TS 13499 code nor in the name map; "
                        "expected an ISO code or a mapping name -> code");
        if (!isIsoCode(code))
            throw Error(where(file, hl->number, label) + ": name map gives " + quote(code) +
                        "; expected a 16-character ISO code");
        if (auto [it, fresh] = col_of.emplace(code, k + 1); !fresh)
            throw Error(where(file, hl->number, label) + ": channel " + code + " already in " +
                        columnLabel(it->second, names[it->second]) + "; expected each channel once");
        const SiUnit si =
            toSi(units[k + 1], where(file, ul->number, name == code ? label : label + " (channel " + code + ")"));
        scale[k] = si.scale;
        Channel& c = out.channels[k];
        c.iso_code = code;
        c.name = name == code ? std::string() : name;
        c.unit = si.unit;
    }
    for (const auto& code : options.required)
        if (!col_of.count(code))
            throw Error(where(file, hl->number) + ": required channel " + code + " is not among the columns");

    // Data rows.
    std::vector<std::string> f;
    while (const TextLine* l = nextLine()) {
        if (!splitCsv(l->text, false, f, err)) throw Error(where(file, l->number) + ": " + err);
        if (f.size() < names.size())
            throw Error(where(file, l->number, columnLabel(f.size(), names[f.size()])) + ": short row of " +
                        std::to_string(f.size()) + " fields; expected " + std::to_string(names.size()) +
                        " (time and " + std::to_string(nch) + " channels)");
        if (f.size() > names.size())
            throw Error(where(file, l->number) + ": row of " + std::to_string(f.size()) + " fields; expected " +
                        std::to_string(names.size()) + " as in the header (line " + std::to_string(hl->number) +
                        ")");
        double t = 0;
        if (const NumberStatus st = parseDouble(f[0], t); st != NumberStatus::ok)
            throw Error(where(file, l->number, columnLabel(0, names[0])) + ": " + numberProblem(st, f[0]));
        t *= tu.scale;
        if (!out.time.empty()) {
            const double prev = out.time.back();
            if (t == prev)
                throw Error(where(file, l->number, columnLabel(0, names[0])) + ": duplicated time " + f[0] +
                            " (also line " + std::to_string(out.line.back()) + "); expected strictly increasing times");
            if (t < prev)
                throw Error(where(file, l->number, columnLabel(0, names[0])) + ": time " + f[0] +
                            " is before the previous row's (line " + std::to_string(out.line.back()) +
                            "); expected strictly increasing (monotonic) times");
        }
        for (std::size_t k = 0; k < nch; ++k) {
            double v = 0;
            if (const NumberStatus st = parseDouble(f[k + 1], v); st != NumberStatus::ok)
                throw Error(where(file, l->number,
                                  names[k + 1] == out.channels[k].iso_code
                                      ? columnLabel(k + 1, names[k + 1])
                                      : columnLabel(k + 1, names[k + 1]) + " (channel " + out.channels[k].iso_code +
                                            ")") +
                            ": " + numberProblem(st, f[k + 1]));
            out.channels[k].values.push_back(v * scale[k]);
        }
        out.time.push_back(t);
        out.line.push_back(l->number);
    }
    if (out.time.empty())
        throw Error(where(file) + ": no data rows after the units line (line " + std::to_string(ul->number) +
                    "); expected at least one sample row");
    return out;
}

ChannelSet readChannelCsv(const std::string& file, const ChannelCsvReadOptions& options) {
    CsvColumns cols = readChannelCsvColumns(file, options);
    const std::vector<double>& t = cols.time;
    const std::size_t n = t.size();
    if (n < 2)
        throw Error(where(file, cols.line.front()) + ": one sample row cannot define a time step; expected at least two");
    const double t0 = t.front();
    const double span = (t.back() - t0) / static_cast<double>(n - 1);

    // Prefer a step that reproduces every time exactly (t0 + i*dt, as
    // ChannelSet::timeAt computes it): files written here then read back with
    // the very dt they were written with.
    const auto exact = [&](double dt) {
        for (std::size_t i = 0; i < n; ++i)
            if (t0 + static_cast<double>(i) * dt != t[i]) return false;
        return true;
    };
    std::vector<double> candidates = {span, t[1] - t0};
    for (double d = span, u = span; candidates.size() < 66;) {  // span +- 32 ulps
        d = std::nextafter(d, 0.0);
        u = std::nextafter(u, 1e300);
        candidates.push_back(d);
        candidates.push_back(u);
    }
    double dt = span;
    bool found = false;
    for (double c : candidates)
        if (c > 0 && exact(c)) {
            dt = c;
            found = true;
            break;
        }
    if (!found) {
        const double tol = 1e-9 * std::max({std::fabs(t0), std::fabs(t.back()), span});
        for (std::size_t i = 0; i < n; ++i) {
            const double expect = t0 + static_cast<double>(i) * span;
            if (std::fabs(t[i] - expect) > tol)
                throw Error(where(file, cols.line[i], "column 1 \"time\"") + ": time " + formatDouble(t[i]) +
                            " s is off the uniform grid t0 + i*dt = " + formatDouble(expect) + " s (t0 = " +
                            formatDouble(t0) + " s, dt = " + formatDouble(span) + " s, tolerance " +
                            formatDouble(tol) +
                            " s); expected uniform time (use readChannelCsvColumns and resample)");
        }
    }
    ChannelSet set;
    set.test_name = fs::path(file).stem().string();
    set.t0 = t0;
    set.dt = dt;
    set.channels = std::move(cols.channels);
    return set;
}

void writeChannelCsv(const ChannelSet& set, const std::string& file) {
    const std::string ctx = "writeChannelCsv to '" + file + "'";
    if (!std::isfinite(set.t0))
        throw Error(ctx + ": t0 is " + formatDouble(set.t0) + "; expected a finite time in s");
    if (!std::isfinite(set.dt) || !(set.dt > 0))
        throw Error(ctx + ": dt is " + formatDouble(set.dt) + "; expected a positive, finite interval in s");
    const std::size_t n = set.sampleCount();
    std::map<std::string, std::size_t> seen;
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
        toSi(c.unit, cctx);
    }

    const fs::path target(file);
    std::error_code ec;
    if (fs::is_directory(target, ec)) throw Error(ctx + ": the path is a folder; expected a file path");
    const fs::path dir = target.parent_path();
    if (!dir.empty()) {
        fs::create_directories(dir, ec);
        if (ec) throw Error(ctx + ": cannot create folder '" + dir.string() + "' (" + ec.message() + ")");
    }
    fs::path tmp;
    std::FILE* f = nullptr;
    for (int tries = 0; tries < 100 && !f; ++tries) {
        tmp = dir / ("." + target.filename().string() + ".tmp-" + randomTag());
        f = std::fopen(tmp.string().c_str(), "wbx");  // 'x': never reuse an existing file
        if (!f && errno != EEXIST) break;
    }
    if (!f) {
        const int err = errno;
        throw Error(ctx + ": cannot create temporary file '" + tmp.string() + "' (" + std::strerror(err) + ")");
    }

    try {
        std::string row = "time";
        for (const auto& c : set.channels) row += "," + csvField(c.iso_code);
        row += "\ns";
        for (const auto& c : set.channels) row += "," + csvField(c.unit);
        row += "\n";
        std::fputs(row.c_str(), f);
        for (std::size_t i = 0; i < n; ++i) {
            row = formatDouble(set.timeAt(i));
            for (const auto& c : set.channels) {
                const double v = c.values[i];
                // Checked as written: a NaN found now discards the temporary file.
                if (!std::isfinite(v))
                    throw Error(ctx + ", channel " + c.iso_code + ": sample " + std::to_string(i) + " (t = " +
                                formatDouble(set.timeAt(i)) + " s) is " + formatDouble(v) +
                                "; expected finite values");
                row += ',';
                row += formatDouble(v);
            }
            row += '\n';
            std::fputs(row.c_str(), f);
        }
        const bool ok = std::fflush(f) == 0 && !std::ferror(f);
        const int err = errno;
        const bool closed = std::fclose(f) == 0;
        f = nullptr;
        if (!ok || !closed) throw Error(ctx + ": write failed (" + std::strerror(err) + ")");
        fs::rename(tmp, target, ec);  // atomic replacement on POSIX
        if (ec) throw Error(ctx + ": cannot rename '" + tmp.string() + "' to '" + file + "' (" + ec.message() + ")");
    } catch (...) {
        if (f) std::fclose(f);
        std::error_code ec2;
        fs::remove(tmp, ec2);
        throw;
    }
}

}  // namespace thorlx::io
