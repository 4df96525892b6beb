#pragma once
// Reading the numbers of the tools' command-line options: the whole text must be
// the number (locale-independent), finite and in range; an error names the
// option, the text and what was expected (never a bare "stod").

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <utility>

#include "thorlx/error.h"

namespace thorlx::cli {

/// A finite number in [lo, hi].
inline double numberOption(const std::string& option, const std::string& text, double lo = -HUGE_VAL,
                           double hi = HUGE_VAL) {
    double v = 0;
    const char* begin = text.data() + (text.size() > 1 && text[0] == '+' ? 1 : 0);
    const auto r = std::from_chars(begin, text.data() + text.size(), v);
    if (text.empty() || r.ec == std::errc::invalid_argument || r.ptr != text.data() + text.size())
        throw Error("option " + option + ": expected a number, got '" + text + "'");
    if (r.ec == std::errc::result_out_of_range || !std::isfinite(v))
        throw Error("option " + option + ": '" + text + "' is not a finite number");
    if (!(v >= lo && v <= hi))
        throw Error("option " + option + ": " + text + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
}

/// A whole number in [lo, hi].
inline long wholeOption(const std::string& option, const std::string& text, long lo, long hi) {
    long v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || r.ec == std::errc::invalid_argument || r.ptr != text.data() + text.size())
        throw Error("option " + option + ": expected a whole number, got '" + text + "'");
    if (r.ec == std::errc::result_out_of_range || v < lo || v > hi)
        throw Error("option " + option + ": " + text + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
}

/// PATH=VALUE, VALUE a finite number: e.g. --set tibia_compliance_spring.K0=2e6.
inline std::pair<std::string, double> assignmentOption(const std::string& option, const std::string& text) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
        throw Error("option " + option + ": expected PATH=VALUE (SI), got '" + text + "'");
    return {text.substr(0, eq), numberOption(option + " " + text.substr(0, eq), text.substr(eq + 1))};
}

}  // namespace thorlx::cli
