#include "io/text.h"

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

namespace thorlx::io::text {

std::vector<TextLine> splitLines(std::string all) {
    if (all.compare(0, 3, "\xEF\xBB\xBF") == 0) all.erase(0, 3);  // UTF-8 byte-order mark
    std::vector<TextLine> lines;
    std::size_t pos = 0, n = 1;
    while (pos < all.size()) {
        std::size_t end = all.find_first_of("\r\n", pos);
        if (end == std::string::npos) end = all.size();
        lines.push_back({n++, all.substr(pos, end - pos)});
        pos = end + (end + 1 < all.size() && all[end] == '\r' && all[end + 1] == '\n' ? 2 : 1);
    }
    return lines;
}

std::string trim(const std::string& s) {
    std::size_t b = 0, e = s.size();
    while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
    while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
    return s.substr(b, e - b);
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool isIsoCode(const std::string& code) {
    if (code.size() != 16) return false;
    for (char c : code)
        if (!std::isalnum(static_cast<unsigned char>(c))) return false;
    return true;
}

std::string quote(const std::string& s) { return "\"" + s + "\""; }

// Locale-independent, whole-string parse (strtod would follow LC_NUMERIC).
NumberStatus parseDouble(const std::string& text, double& out) {
    std::string s = trim(text);
    if (!s.empty() && s[0] == '+') s.erase(0, 1);
    if (s.empty()) return NumberStatus::not_a_number;
    const char* last = s.data() + s.size();
    const auto r = std::from_chars(s.data(), last, out, std::chars_format::general);
    if (r.ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
    if (r.ec != std::errc() || r.ptr != last) return NumberStatus::not_a_number;
    if (!std::isfinite(out)) return NumberStatus::not_finite;
    return NumberStatus::ok;
}

std::string numberProblem(NumberStatus st, const std::string& text) {
    switch (st) {
        case NumberStatus::not_finite:
            return "value " + quote(trim(text)) + " is NaN or infinite; expected a finite number";
        case NumberStatus::out_of_range:
            return "value " + quote(trim(text)) + " is out of the range of a double; expected a finite number";
        default:
            return trim(text).empty() ? std::string("empty value; expected a decimal number")
                                      : "value " + quote(trim(text)) + " is not a number; expected a decimal number";
    }
}

// Shortest text that reads back to the identical double; plain decimals
// ("0.0001") unless the exponent form is more than two characters shorter.
std::string formatDouble(double v) {
    char sci[64];
    const auto rs = std::to_chars(sci, sci + sizeof sci, v, std::chars_format::scientific);
    const std::size_t ns = static_cast<std::size_t>(rs.ptr - sci);
    char fix[400];  // the fixed form of a double has at most ~330 characters
    const auto rf = std::to_chars(fix, fix + sizeof fix, v, std::chars_format::fixed);
    const std::size_t nf = static_cast<std::size_t>(rf.ptr - fix);
    if (rf.ec == std::errc() && nf <= ns + 2) return std::string(fix, nf);
    return std::string(sci, ns);
}

std::string randomTag() {
    static std::mt19937_64 rng(std::random_device{}() ^
                               static_cast<std::uint64_t>(
                                   std::chrono::steady_clock::now().time_since_epoch().count()));
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng()));
    return buf;
}

}  // namespace thorlx::io::text
