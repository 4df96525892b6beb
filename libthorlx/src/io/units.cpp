#include "thorlx/io/units.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "thorlx/error.h"

namespace thorlx::io {
namespace {

// Exact definitions (international yard and pound agreement, CGPM standard gravity).
constexpr double kLbf = 4.4482216152605;  // N
constexpr double kInch = 0.0254;          // m
constexpr double kFoot = 0.3048;          // m
constexpr double kG0 = 9.80665;           // m/s**2
const double kDeg = std::acos(-1.0) / 180.0;

struct Entry {
    const char* name;
    const char* si;
    double scale;
};

// One table, searched linearly: it is short and a lookup happens once per
// channel, not per sample.
const std::vector<Entry>& table() {
    static const std::vector<Entry> t = {
        // force
        {"N", "N", 1.0},
        {"kN", "N", 1e3},
        {"lbf", "N", kLbf},
        // moment
        {"Nm", "Nm", 1.0},
        {"N*m", "Nm", 1.0},
        {"N.m", "Nm", 1.0},
        {"N-m", "Nm", 1.0},
        {"N m", "Nm", 1.0},
        {"N\xC2\xB7m", "Nm", 1.0},  // N·m (UTF-8 middle dot)
        {"kNm", "Nm", 1e3},
        {"kN*m", "Nm", 1e3},
        {"kN.m", "Nm", 1e3},
        {"kN-m", "Nm", 1e3},
        {"in-lbf", "Nm", kLbf * kInch},
        {"in*lbf", "Nm", kLbf * kInch},
        {"in.lbf", "Nm", kLbf * kInch},
        {"lbf-in", "Nm", kLbf * kInch},
        {"lbf*in", "Nm", kLbf * kInch},
        {"lbf.in", "Nm", kLbf * kInch},
        {"in-lb", "Nm", kLbf * kInch},
        {"ft-lbf", "Nm", kLbf * kFoot},
        {"ft*lbf", "Nm", kLbf * kFoot},
        {"ft.lbf", "Nm", kLbf * kFoot},
        {"lbf-ft", "Nm", kLbf * kFoot},
        {"ft-lb", "Nm", kLbf * kFoot},
        // acceleration
        {"m/s**2", "m/s**2", 1.0},
        {"m/s^2", "m/s**2", 1.0},
        {"m/s2", "m/s**2", 1.0},
        {"m/s\xC2\xB2", "m/s**2", 1.0},  // m/s² (UTF-8 superscript two)
        {"m/(s*s)", "m/s**2", 1.0},
        {"m/s/s", "m/s**2", 1.0},
        {"g", "m/s**2", kG0},
        {"G", "m/s**2", kG0},
        // angle
        {"rad", "rad", 1.0},
        {"deg", "rad", kDeg},
        {"degree", "rad", kDeg},
        {"degrees", "rad", kDeg},
        {"\xC2\xB0", "rad", kDeg},  // ° (UTF-8 degree sign)
        // angular rate
        {"rad/s", "rad/s", 1.0},
        {"deg/s", "rad/s", kDeg},
        {"\xC2\xB0/s", "rad/s", kDeg},
        // length
        {"m", "m", 1.0},
        {"mm", "m", 1e-3},
        {"cm", "m", 1e-2},
        {"in", "m", kInch},
        {"inch", "m", kInch},
        {"ft", "m", kFoot},
        // velocity
        {"m/s", "m/s", 1.0},
        {"mm/s", "m/s", 1e-3},
        {"km/h", "m/s", 1.0 / 3.6},
        // time
        {"s", "s", 1.0},
        {"ms", "s", 1e-3},
        {"us", "s", 1e-6},
        {"\xC2\xB5s", "s", 1e-6},  // µs (UTF-8 micro sign)
        // energy
        {"J", "J", 1.0},
        {"kJ", "J", 1e3},
        // power
        {"W", "W", 1.0},
        {"kW", "W", 1e3},
        // Dimensionless (an injury criterion such as the Tibia Index).
        {"1", "1", 1.0},
    };
    return t;
}

std::string trim(const std::string& s) {
    std::size_t b = 0, e = s.size();
    while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
    while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
    return s.substr(b, e - b);
}

// Spreadsheets and some loggers bracket units ("[kN]", "(deg)"): strip one pair.
std::string normalise(const std::string& unit) {
    std::string u = trim(unit);
    if (u.size() >= 2 && ((u.front() == '[' && u.back() == ']') ||
                          (u.front() == '(' && u.back() == ')')))
        u = trim(u.substr(1, u.size() - 2));
    return u;
}

const Entry* lookup(const std::string& unit) {
    const std::string u = normalise(unit);
    for (const auto& e : table())
        if (u == e.name) return &e;
    return nullptr;
}

}  // namespace

bool isKnownUnit(const std::string& unit) { return lookup(unit) != nullptr; }

SiUnit toSi(const std::string& unit, const std::string& context) {
    if (const Entry* e = lookup(unit)) return SiUnit{e->si, e->scale};
    std::string known;
    for (const auto& e : table()) {
        const std::string name = e.name;
        // The UTF-8 spellings (°, µs, ...) are aliases: list the ASCII ones.
        if (std::any_of(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) > 127; }))
            continue;
        if (!known.empty()) known += ", ";
        known += name;
    }
    throw Error(context + ": unknown unit \"" + unit + "\"; expected one of: " + known);
}

std::string convertToSi(std::vector<double>& values, const std::string& unit,
                        const std::string& context) {
    const SiUnit si = toSi(unit, context);
    if (si.scale != 1.0)
        for (double& v : values) v *= si.scale;
    return si.unit;
}

SiUnit displayUnit(const std::string& si_unit) {
    if (si_unit == "m") return {"mm", 1e3};
    if (si_unit == "rad") return {"deg", 1 / kDeg};
    if (si_unit == "rad/s") return {"deg/s", 1 / kDeg};
    if (si_unit == "m/s**2") return {"g", 1 / kG0};
    return {si_unit, 1.0};
}

}  // namespace thorlx::io
