#pragma once
/// @file units.h
/// Conversion of the units found in crash-test data files to the SI units a
/// ChannelSet holds (N, Nm, m/s**2, rad, rad/s, m, m/s, s, J, W).
///
/// Every unit here is a pure scale (no offsets: no temperatures), so
/// SI value = scale * file value.
///
/// Accepted unit strings (exact spelling, surrounding blanks and one enclosing
/// pair of [] or () ignored, e.g. "[kN]"):
///   force           N, kN, lbf
///   moment          Nm, N*m, N.m, N-m, N m, N·m, kNm, kN*m, kN.m, kN-m,
///                   in-lbf, in*lbf, in.lbf, lbf-in, lbf*in, lbf.in, in-lb,
///                   ft-lbf, ft*lbf, ft.lbf, lbf-ft, ft-lb
///   acceleration    m/s**2, m/s^2, m/s2, m/s², m/(s*s), m/s/s, g, G (9.80665 m/s**2)
///   angle           rad, deg, degree, degrees, °
///   angular rate    rad/s, deg/s, °/s
///   length          m, mm, cm, in, inch, ft
///   velocity        m/s, mm/s, km/h
///   time            s, ms, us, µs
///   energy          J, kJ
///   power           W, kW
/// "ft-lbf" (and the other foot-pound spellings) is taken as a moment (Nm): in
/// crash data it labels joint and load-cell moments far more often than energy.
/// The factor (1.3558179483314004) is the same for J, so only the unit label
/// would differ.

#include <string>
#include <vector>

namespace thorlx::io {

/// The SI equivalent of a unit: SI value = scale * value in that unit.
struct SiUnit {
    std::string unit;   ///< SI unit string as ChannelSet uses it ("N", "Nm", "m/s**2", ...)
    double scale = 1.0; ///< multiply a value in the source unit by this to get SI
};

/// True when `unit` is one of the strings listed above.
bool isKnownUnit(const std::string& unit);

/// The SI equivalent of `unit`. Throws thorlx::Error naming the unit and
/// `context` (who asked: file, channel or column, line) when it is unknown.
SiUnit toSi(const std::string& unit, const std::string& context);

/// Converts `values` in place from `unit` to SI and returns the SI unit string.
/// Throws like toSi.
std::string convertToSi(std::vector<double>& values, const std::string& unit,
                        const std::string& context);

/// The unit a test engineer reads a plot of an SI quantity in: m -> mm,
/// rad -> deg, rad/s -> deg/s, m/s**2 -> g; any other unit is shown as it is.
/// `scale` takes an SI value to it (value shown = scale * SI value). One of the
/// table's units, so `toSi(displayUnit(u).unit)` undoes it.
SiUnit displayUnit(const std::string& si_unit);

}  // namespace thorlx::io
