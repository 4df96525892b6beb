#include "thorlx/compare/plain_csv.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/text.h"
#include "thorlx/io/output_folder.h"
#include "thorlx/compare/processing.h"
#include "io/text.h"
#include "thorlx/error.h"
#include "thorlx/io/units.h"

namespace thorlx::compare {
namespace {

using io::text::trim;  // io/text.h

std::string at(const std::string& file, std::size_t line, const std::string& column = {}) {
    std::string s = "file '" + file + "', line " + std::to_string(line);
    if (!column.empty()) s += ", column " + column;
    return s;
}

// Splits a CSV line; "" inside quotes is a quote. Returns false for an unterminated quote.
bool split(const std::string& line, std::vector<std::string>& out) {
    out.clear();
    std::string f;
    bool quoted = false, was_quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                f += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                f += c;
            }
        } else if (c == '"' && trim(f).empty()) {
            quoted = was_quoted = true;
            f.clear();
        } else if (c == ',') {
            out.push_back(was_quoted ? f : trim(f));
            f.clear();
            was_quoted = false;
        } else {
            f += c;
        }
    }
    if (quoted) return false;
    out.push_back(was_quoted ? f : trim(f));
    return true;
}

// Whole-field, locale-independent parse.
bool parse(const std::string& text, double& v) {
    std::string s = trim(text);
    if (!s.empty() && s[0] == '+') s.erase(0, 1);
    if (s.empty()) return false;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\r\n") == std::string::npos && trim(s) == s) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

}  // namespace

PlainCsv readPlainCsv(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        const int err = errno;
        throw Error("file '" + file + "': cannot open CSV for reading (" + std::strerror(err) + ")");
    }
    PlainCsv csv;
    csv.file = file;
    std::string line;
    std::size_t number = 0;
    std::vector<std::string> f;
    double time_scale = 1;
    bool header = false, second = false;
    while (std::getline(in, line)) {
        ++number;
        if (number == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
        if (trim(line).empty()) continue;
        if (!split(line, f)) throw Error(at(file, number) + ": unterminated quoted field");
        if (!header) {
            if (f.size() < 2)
                throw Error(at(file, number) + ": " + std::to_string(f.size()) +
                            " column(s) in the header; expected a time column and at least one value column");
            csv.names = f;
            csv.columns.resize(f.size() - 1);
            header = true;
            continue;
        }
        double v = 0;
        if (!second) {
            second = true;
            if (!f.empty() && !parse(f[0], v)) {  // a units row
                if (f.size() != csv.names.size())
                    throw Error(at(file, number) + ": " + std::to_string(f.size()) + " units for " +
                                std::to_string(csv.names.size()) + " columns; expected one unit per column");
                const io::SiUnit tu = io::toSi(f[0], at(file, number, "1 \"" + csv.names[0] + "\""));
                if (tu.unit != "s")
                    throw Error(at(file, number, "1 \"" + csv.names[0] + "\"") + ": time unit '" + f[0] +
                                "' is not a time; expected s, ms or us");
                time_scale = tu.scale;
                csv.units = f;
                continue;
            }
        }
        if (f.size() != csv.names.size())
            throw Error(at(file, number) + ": " + std::to_string(f.size()) + " fields; expected " +
                        std::to_string(csv.names.size()) + " as in the header (truncated or extra fields?)");
        for (std::size_t k = 0; k < f.size(); ++k) {
            const std::string col = std::to_string(k + 1) + " \"" + csv.names[k] + "\"";
            if (!parse(f[k], v))
                throw Error(at(file, number, col) + ": value '" + trim(f[k]) + "' is not a number");
            if (!std::isfinite(v))
                throw Error(at(file, number, col) + ": value '" + trim(f[k]) + "' is NaN or infinite");
            if (k == 0) {
                v *= time_scale;
                if (!csv.time.empty() && v == csv.time.back())
                    throw Error(at(file, number, col) + ": duplicated time " + trim(f[k]) + " (also line " +
                                std::to_string(csv.lines.back()) + "); expected strictly increasing times");
                if (!csv.time.empty() && v < csv.time.back())
                    throw Error(at(file, number, col) + ": time " + trim(f[k]) + " is before line " +
                                std::to_string(csv.lines.back()) + "'s; expected strictly increasing times");
                csv.time.push_back(v);
                csv.lines.push_back(number);
            } else {
                csv.columns[k - 1].push_back(v);
            }
        }
    }
    if (!header) throw Error("file '" + file + "': empty; expected a header 'time,<name>,...'");
    if (csv.time.empty()) throw Error("file '" + file + "': no data rows; expected at least one");
    return csv;
}

void writePlainCsv(const PlainCsv& csv, const std::string& file) {
    if (csv.names.size() != csv.columns.size() + 1)
        throw Error("writing '" + file + "': " + std::to_string(csv.names.size()) + " names for " +
                    std::to_string(csv.columns.size()) + " value columns plus time");
    for (const auto& c : csv.columns)
        if (c.size() != csv.time.size())
            throw Error("writing '" + file + "': a column of " + std::to_string(c.size()) + " values for " +
                        std::to_string(csv.time.size()) + " times; expected equal lengths");
    std::ostringstream out;
    for (std::size_t k = 0; k < csv.names.size(); ++k) out << (k ? "," : "") << csvField(csv.names[k]);
    out << "\n";
    if (!csv.units.empty()) {
        out << "s";
        for (std::size_t k = 1; k < csv.units.size(); ++k) out << "," << csvField(csv.units[k]);
        out << "\n";
    }
    for (std::size_t i = 0; i < csv.time.size(); ++i) {
        if (!std::isfinite(csv.time[i])) throw Error("writing '" + file + "': time of row " + std::to_string(i + 1) + " is not finite");
        out << io::text::formatDouble(csv.time[i]);
        for (const auto& c : csv.columns) {
            if (!std::isfinite(c[i]))
                throw Error("writing '" + file + "': value of row " + std::to_string(i + 1) + " is not finite");
            out << "," << io::text::formatDouble(c[i]);
        }
        out << "\n";
    }
    io::writeFileAtomically(file, out.str(), "CSV");
}

double uniformStep(const PlainCsv& csv) {
    const std::size_t n = csv.time.size();
    if (n < 2)
        throw Error("file '" + csv.file + "': one sample row cannot define a time step; expected at least two");
    double dt = 0;
    if (isUniform(csv.time, &dt)) return dt;
    // Name the first row off the grid that the first two rows define.
    dt = csv.time[1] - csv.time[0];
    for (std::size_t i = 0; i < n; ++i)
        if (std::fabs(csv.time[i] - (csv.time.front() + static_cast<double>(i) * dt)) > 1e-6 * dt)
            throw Error(at(csv.file, csv.lines[i], "1 \"" + csv.names[0] + "\"") + ": time " +
                        io::text::formatDouble(csv.time[i]) + " s is off the uniform grid t0 + i*dt (t0 = " +
                        io::text::formatDouble(csv.time.front()) + " s, dt = " + io::text::formatDouble(dt) +
                        " s from the first two rows); expected uniformly sampled times");
    // Uniform to the first step but not to the mean one: only round-off apart; use the mean.
    return (csv.time.back() - csv.time.front()) / static_cast<double>(n - 1);
}

}  // namespace thorlx::compare
