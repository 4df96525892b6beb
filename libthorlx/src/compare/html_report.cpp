/// @file html_report.cpp
/// The self-contained HTML comparison report (see html_report.h).
///
/// The tables and scores are written here as HTML (readable even if scripts
/// fail); the curves go into one JSON block (in display units, each curve
/// rounded to 5 significant digits of its peak) that a small inline script
/// hands to plotly.js, read from the file plotlySource() finds. Both are
/// inlined gzipped and base64-encoded (io/gzip_base64.h; the browser unpacks
/// them with DecompressionStream): a ten-test report is 3 MB, not 14. Every string from the
/// Comparison is escaped for where it goes: HTML text and attributes
/// (htmlEscape), the JSON block (jsonString: also <, >, & and U+2028/2029 as
/// \u escapes, so nothing can end the script element), and plotly's own
/// pseudo-HTML labels (escaped again by the page script).

#include "thorlx/compare/html_report.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "install_layout.h"
#include "thorlx/error.h"
#include "thorlx/io/gzip_base64.h"
#include "thorlx/io/output_folder.h"
#include "thorlx/io/units.h"
#include "thorlx/signal/iso18571.h"

#ifndef THORLX_PLOTLY_JS_DEFAULT
#error "THORLX_PLOTLY_JS_DEFAULT must come from the build (CMake cache variable THORLX_PLOTLY_JS, see src/compare/sources.cmake)"
#endif

namespace thorlx::compare {
namespace {

// ---------------------------------------------------------------- plotly.js

struct PlotlySource {
    std::string path;
    std::string origin;  // where the path came from, for messages
};

/// The environment's choice; else the copy minified at build time (the build
/// tree's, or the installed one beside the bundled data); else Debian's file.
PlotlySource plotlySource() {
    const char* env = std::getenv("THORLX_PLOTLY_JS");
    if (env != nullptr && env[0] != '\0') return {env, "environment variable THORLX_PLOTLY_JS"};
    const std::filesystem::path minified = install::runningFromBuildTree()
                                               ? std::filesystem::path(THORLX_PLOTLY_MIN_JS_BUILD)
                                               : install::installedDataDirectory() / "plotly.min.js";
    std::error_code ec;
    if (std::filesystem::is_regular_file(minified, ec)) return {minified.string(), "minified at build time"};
    return {THORLX_PLOTLY_JS_DEFAULT, "build setting THORLX_PLOTLY_JS"};
}

struct Plotly {
    std::string js;
    PlotlySource source;
};

Plotly readPlotly() {
    const PlotlySource src = plotlySource();
    const std::string hint =
        "; install Debian's package python3-plotly (apt-get install python3-plotly, or "
        "bash scripts/install_deps.sh), or set the environment variable THORLX_PLOTLY_JS "
        "to a plotly.js file";
    std::error_code ec;
    if (!std::filesystem::is_regular_file(src.path, ec))
        throw Error("writeHtmlReport: plotly.js not found at '" + src.path + "' (" + src.origin + ")" + hint);
    std::ifstream in(src.path, std::ios::binary);
    if (!in)
        throw Error("writeHtmlReport: cannot read plotly.js at '" + src.path + "' (" + src.origin + ")" + hint);
    std::string js((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad() || js.empty())
        throw Error("writeHtmlReport: plotly.js at '" + src.path + "' (" + src.origin + ") is empty or unreadable" +
                    hint);
    // Inlined as base64 and run from the unpacked text (kDrawScript), so no
    // sequence in it can end the script element it travels in.
    return {std::move(js), src};
}

std::string plotlyVersion(const std::string& js) {
    const std::string head = js.substr(0, 400);
    const auto p = head.find("plotly.js v");
    if (p == std::string::npos) return "";
    std::size_t e = p + 11;
    while (e < head.size() && (std::isalnum(static_cast<unsigned char>(head[e])) || head[e] == '.' || head[e] == '-'))
        ++e;
    return head.substr(p + 10, e - (p + 10));
}

// ---------------------------------------------------------------- escaping and numbers

std::string htmlEscape(const std::string& s) {
    std::string o;
    o.reserve(s.size() + 8);
    for (char ch : s) {
        switch (ch) {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            case '\'': o += "&#39;"; break;
            default: o += ch;
        }
    }
    return o;
}

/// A JSON string literal safe inside an HTML script element.
std::string jsonString(const std::string& s) {
    std::string o = "\"";
    char buf[8];
    for (std::size_t i = 0; i < s.size(); ++i) {
        const unsigned char ch = static_cast<unsigned char>(s[i]);
        switch (ch) {
            case '"': o += "\\\""; break;
            case '\\': o += "\\\\"; break;
            case '\n': o += "\\n"; break;
            case '\r': o += "\\r"; break;
            case '\t': o += "\\t"; break;
            case '<': o += "\\u003c"; break;
            case '>': o += "\\u003e"; break;
            case '&': o += "\\u0026"; break;
            default:
                if (ch < 0x20 || ch == 0x7f) {
                    std::snprintf(buf, sizeof buf, "\\u%04x", ch);
                    o += buf;
                } else if (ch == 0xE2 && i + 2 < s.size() && static_cast<unsigned char>(s[i + 1]) == 0x80 &&
                           (static_cast<unsigned char>(s[i + 2]) == 0xA8 ||
                            static_cast<unsigned char>(s[i + 2]) == 0xA9)) {
                    o += static_cast<unsigned char>(s[i + 2]) == 0xA8 ? "\\u2028" : "\\u2029";
                    i += 2;
                } else {
                    o += static_cast<char>(ch);
                }
        }
    }
    o += '"';
    return o;
}

/// A JSON number with @p digits significant digits; null if not finite.
void appendNumber(std::string& o, double x, int digits = 6) {
    if (!std::isfinite(x)) {
        o += "null";
        return;
    }
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    o += buf;
}

/// A curve to plot, as a JSON array: each value times @p scale (to its display
/// unit), rounded to 5 significant digits of the curve's peak |value| (a
/// 10^-4 step of the peak: far below a pixel, and half the size of 6 digits
/// of every value); null where not finite.
void appendCurve(std::string& o, const std::vector<double>& v, double scale = 1.0) {
    double peak = 0;
    for (double x : v)
        if (std::isfinite(x * scale)) peak = std::max(peak, std::fabs(x * scale));
    const int decimals = peak > 0 ? std::clamp(4 - static_cast<int>(std::floor(std::log10(peak))), 0, 15) : 0;
    o += '[';
    char buf[48];
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (i) o += ',';
        const double x = v[i] * scale;
        if (!std::isfinite(x)) {
            o += "null";
            continue;
        }
        int len = std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
        if (std::strchr(buf, '.')) {
            while (len > 0 && buf[len - 1] == '0') --len;
            if (len > 0 && buf[len - 1] == '.') --len;
        }
        buf[len] = '\0';
        o += std::strcmp(buf, "-0") == 0 ? "0" : buf;
    }
    o += ']';
}

/// Runs of equal values as [[value, count], ...] (the phases of a curve).
template <class T>
void appendRuns(std::string& o, const std::vector<T>& v) {
    o += '[';
    for (std::size_t i = 0; i < v.size();) {
        std::size_t j = i;
        while (j < v.size() && v[j] == v[i]) ++j;
        if (i) o += ',';
        o += '[' + std::to_string(static_cast<int>(v[i])) + ',' + std::to_string(j - i) + ']';
        i = j;
    }
    o += ']';
}

/// Fixed-point number for the HTML tables; an en dash if not finite.
std::string fixed(double x, int decimals) {
    if (!std::isfinite(x)) return "&ndash;";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
    return buf;
}

std::string signedFixed(double x, int decimals) {
    if (!std::isfinite(x)) return "&ndash;";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%+.*f", decimals, x);
    return buf;
}

std::string general(double x) {
    if (!std::isfinite(x)) return "&ndash;";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", x);
    return buf;
}

/// CSS class of a rating in [0, 1] by its ISO/TS 18571 grade.
std::string gradeClass(double r) {
    if (!std::isfinite(r)) return "grade-none";
    return std::string("grade-") + signal::iso18571Grade(r);
}

std::string gradeWord(double r) { return std::isfinite(r) ? signal::iso18571Grade(r) : "n/a"; }

/// A score cell: the number and a bar of its length.
std::string scoreCells(double r) {
    std::string o = "<td class=\"num " + gradeClass(r) + "\">" + fixed(r, 3) + "</td><td class=\"bar\">";
    if (std::isfinite(r)) {
        const double pct = std::clamp(r, 0.0, 1.0) * 100.0;
        o += "<span class=\"" + gradeClass(r) + "\" style=\"width:" + fixed(pct, 1) + "%\"></span>";
    }
    o += "</td>";
    return o;
}

// ---------------------------------------------------------------- checks

std::string where(const CrashTestComparison& t, const ChannelComparison& ch) {
    return "test '" + t.test + "', channel '" + (ch.iso_code.empty() ? ch.name : ch.iso_code) + "'";
}

void checkComparison(const Comparison& c) {
    for (const CrashTestComparison& t : c.tests) {
        for (const ChannelComparison& ch : t.channels) {
            const std::size_t n = ch.test.size();
            if (ch.sim.size() != n)
                throw Error("writeHtmlReport: " + where(t, ch) + ": the measurement has " + std::to_string(n) +
                            " samples, the simulation " + std::to_string(ch.sim.size()));
            if (!(std::isfinite(ch.dt) && ch.dt > 0) || !std::isfinite(ch.t0))
                throw Error("writeHtmlReport: " + where(t, ch) + ": bad time base (t0 = " + std::to_string(ch.t0) +
                            " s, dt = " + std::to_string(ch.dt) + " s)");
            for (const auto* w : {&ch.inner_half_width, &ch.outer_half_width})
                if (!(w->empty() || w->size() == 1 || w->size() == n))
                    throw Error("writeHtmlReport: " + where(t, ch) + ": " +
                                (w == &ch.inner_half_width ? "inner" : "outer") + " corridor half-width has " +
                                std::to_string(w->size()) + " values for " + std::to_string(n) + " samples");
            if (!ch.phases.empty() && ch.phases.size() != n)
                throw Error("writeHtmlReport: " + where(t, ch) + ": " + std::to_string(ch.phases.size()) +
                            " phases for " + std::to_string(n) + " samples");
            // The page draws the residual as sim - measurement (what residuals.h makes it).
            for (const StateResidual& r : ch.residuals)
                if (r.state.size() != n)
                    throw Error("writeHtmlReport: " + where(t, ch) + ", residual against '" + r.state_quantity +
                                "': " + std::to_string(r.state.size()) + " state values for " + std::to_string(n) +
                                " samples");
            for (const auto& [label, curve] : ch.sim_references)
                if (curve.size() != n)
                    throw Error("writeHtmlReport: " + where(t, ch) + ", reference simulation '" + label + "': " +
                                std::to_string(curve.size()) + " samples for " + std::to_string(n) +
                                " (a reference must be on the channel's time base)");
        }
    }
    for (std::size_t k = 0; k < c.ranking.size(); ++k) {
        const auto [ti, ci] = c.ranking[k];
        if (ti < 0 || static_cast<std::size_t>(ti) >= c.tests.size() || ci < 0 ||
            static_cast<std::size_t>(ci) >= c.tests[static_cast<std::size_t>(ti)].channels.size())
            throw Error("writeHtmlReport: ranking entry " + std::to_string(k) + " (" + std::to_string(ti) + ", " +
                        std::to_string(ci) + ") names no channel of the comparison");
    }
}

/// The ranking to show: the comparison's own, or (if it has none) every
/// channel by ISO rating, worst first.
std::vector<std::pair<int, int>> rankingOf(const Comparison& c) {
    if (!c.ranking.empty()) return c.ranking;
    std::vector<std::pair<int, int>> r;
    for (std::size_t ti = 0; ti < c.tests.size(); ++ti)
        for (std::size_t ci = 0; ci < c.tests[ti].channels.size(); ++ci)
            r.emplace_back(static_cast<int>(ti), static_cast<int>(ci));
    auto score = [&](const std::pair<int, int>& p) {
        const double v = c.tests[static_cast<std::size_t>(p.first)].channels[static_cast<std::size_t>(p.second)]
                             .iso.overall;
        return std::isfinite(v) ? v : -1.0;
    };
    std::stable_sort(r.begin(), r.end(), [&](const auto& a, const auto& b) { return score(a) < score(b); });
    return r;
}

// ---------------------------------------------------------------- pieces of the page

std::string channelLabel(const ChannelComparison& ch) {
    return ch.name.empty() ? ch.iso_code : ch.name;
}

std::string channelId(std::size_t ti, std::size_t ci) {
    return "t" + std::to_string(ti) + "-c" + std::to_string(ci);
}

std::string windowsList(const ChannelComparison& ch) {
    if (ch.windows.empty()) return "<span class=\"ok\">stays inside the inner corridor</span>";
    std::string o = "<ul class=\"windows\">";
    for (const FailureWindow& w : ch.windows) {
        const bool outer = w.corridor == Corridor::Outer;
        o += "<li><span class=\"win " + std::string(outer ? "win-outer" : "win-inner") + "\">" +
             toString(w.corridor) + std::string("</span> ") + fixed(w.t_start * 1e3, 1) + "&ndash;" + fixed(w.t_end * 1e3, 1) +
             " ms, " + toString(w.phase) + ", max |sim &minus; meas| " + general(w.max_deviation) + " " +
             htmlEscape(ch.unit) + "</li>";
    }
    o += "</ul>";
    return o;
}

std::string worstChannelCell(const CrashTestComparison& t, std::size_t ti) {
    if (t.channels.empty()) return "<td>&ndash;</td>";
    auto score = [&](std::size_t i) {
        const double v = t.channels[i].iso.overall;
        return std::isfinite(v) ? v : -1.0;
    };
    std::size_t w = 0;
    for (std::size_t i = 1; i < t.channels.size(); ++i)
        if (score(i) < score(w)) w = i;
    const ChannelComparison& ch = t.channels[w];
    return "<td><a href=\"#" + channelId(ti, w) + "\">" + htmlEscape(channelLabel(ch)) + "</a> <code>" +
           htmlEscape(ch.iso_code) + "</code> <span class=\"num " + gradeClass(ch.iso.overall) + "\">" +
           fixed(ch.iso.overall, 3) + "</span></td>";
}

std::string scoresTable(const ChannelComparison& ch) {
    const auto& s = ch.iso;
    const auto& k = ch.cora;
    std::string o = "<table class=\"scores\">";
    o += "<tr><th colspan=\"3\">ISO/TS 18571</th></tr>";
    o += "<tr><td>corridor Z</td>" + scoreCells(s.corridor) + "</tr>";
    o += "<tr><td>phase E<sub>P</sub> <span class=\"aside\">shift " + signedFixed(s.shift_samples * ch.dt * 1e3, 1) +
         " ms</span></td>" + scoreCells(s.phase) + "</tr>";
    o += "<tr><td>magnitude E<sub>M</sub> <span class=\"aside\">e " + fixed(s.magnitude_error, 3) + "</span></td>" +
         scoreCells(s.magnitude) + "</tr>";
    o += "<tr><td>slope E<sub>S</sub> <span class=\"aside\">e " + fixed(s.slope_error, 3) + "</span></td>" +
         scoreCells(s.slope) + "</tr>";
    o += "<tr class=\"overall\"><td>overall R <span class=\"aside\">" + htmlEscape(gradeWord(s.overall)) +
         "</span></td>" + scoreCells(s.overall) + "</tr>";
    o += "<tr><th colspan=\"3\">CORA</th></tr>";
    o += "<tr><td>corridor</td>" + scoreCells(k.corridor) + "</tr>";
    o += "<tr><td>cross-correlation <span class=\"aside\">V " + fixed(k.phase, 2) + ", G " + fixed(k.size, 2) +
         ", P " + fixed(k.progression, 2) + "</span></td>" + scoreCells(k.cross_correlation) + "</tr>";
    o += "<tr class=\"overall\"><td>CORA</td>" + scoreCells(k.overall) + "</tr>";
    o += "<tr><th colspan=\"3\">other</th></tr>";
    o += "<tr><td>peak error</td><td class=\"num\" colspan=\"2\">" + signedFixed(ch.peak_error * 100.0, 1) +
         " %</td></tr>";
    o += "<tr><td>time-of-peak error</td><td class=\"num\" colspan=\"2\">" +
         signedFixed(ch.time_of_peak_error * 1e3, 2) + " ms</td></tr>";
    o += "<tr><td>NRMSE</td><td class=\"num\" colspan=\"2\">" + fixed(ch.nrmse, 3) + "</td></tr>";
    o += "<tr><td>kind of error</td><td class=\"num\" colspan=\"2\">" + std::string(toString(ch.error_kind)) +
         "</td></tr>";
    o += "</table>";
    return o;
}

/// The corridor half-width as JSON (times @p scale): a number if constant, else an
/// array; the ISO/TS 18571 default fraction of max|T| if the comparison gives none.
void appendHalfWidth(std::string& o, const std::vector<double>& w, const std::vector<double>& test,
                     double default_fraction, double scale) {
    if (w.empty()) {
        double m = 0;
        for (double x : test)
            if (std::isfinite(x)) m = std::max(m, std::fabs(x));
        appendNumber(o, default_fraction * m * scale);
        return;
    }
    if (std::all_of(w.begin(), w.end(), [&](double x) { return x == w.front(); })) {
        appendNumber(o, w.front() * scale);
        return;
    }
    appendCurve(o, w, scale);
}

/// The states the residuals are drawn against, each written once per test
/// (the tibia Fz channels and the compression share one tibia displacement).
class StateTable {
public:
    std::size_t indexOf(std::size_t test, const StateResidual& r) {
        for (std::size_t k = 0; k < entries_.size(); ++k)
            if (entries_[k].first == test && entries_[k].second->state_quantity == r.state_quantity &&
                entries_[k].second->state_unit == r.state_unit && entries_[k].second->state == r.state)
                return k;
        entries_.emplace_back(test, &r);
        return entries_.size() - 1;
    }
    std::string json() const {
        std::string o = "[";
        for (std::size_t k = 0; k < entries_.size(); ++k) {
            const StateResidual& r = *entries_[k].second;
            const io::SiUnit shown = io::displayUnit(r.state_unit);
            if (k) o += ',';
            o += "{\"quantity\":" + jsonString(r.state_quantity) + ",\"unit\":" + jsonString(shown.unit) + ",\"x\":";
            appendCurve(o, r.state, shown.scale);
            o += '}';
        }
        return o + "]";
    }

private:
    std::vector<std::pair<std::size_t, const StateResidual*>> entries_;
};

std::string channelJson(const CrashTestComparison& t, const ChannelComparison& ch, std::size_t ti, std::size_t ci,
                        StateTable& states) {
    const signal::Iso18571Options iso_defaults;
    const io::SiUnit shown = io::displayUnit(ch.unit);
    const double k_of_validation = t.validation.k;
    std::string o = "{\"id\":";
    o += jsonString(channelId(ti, ci));
    o += ",\"label\":" + jsonString(channelLabel(ch));
    o += ",\"code\":" + jsonString(ch.iso_code);
    o += ",\"test\":" + jsonString(t.test);
    o += ",\"unit\":" + jsonString(shown.unit);
    o += ",\"t0\":";
    appendNumber(o, ch.t0, 12);
    o += ",\"dt\":";
    appendNumber(o, ch.dt, 12);
    o += ",\"meas\":";
    appendCurve(o, ch.test, shown.scale);
    o += ",\"sim\":";
    appendCurve(o, ch.sim, shown.scale);
    o += ",\"inner\":";
    appendHalfWidth(o, ch.inner_half_width, ch.test, iso_defaults.a0, shown.scale);
    o += ",\"outer\":";
    appendHalfWidth(o, ch.outer_half_width, ch.test, iso_defaults.b0, shown.scale);
    o += ",\"windows\":[";
    for (std::size_t i = 0; i < ch.windows.size(); ++i) {
        const FailureWindow& w = ch.windows[i];
        if (i) o += ',';
        o += "{\"outer\":";
        o += w.corridor == Corridor::Outer ? "true" : "false";
        o += ",\"a\":";
        appendNumber(o, w.t_start * 1e3, 8);
        o += ",\"b\":";
        appendNumber(o, w.t_end * 1e3, 8);
        o += '}';
    }
    o += "],\"phases\":";
    appendRuns(o, ch.phases);
    o += ",\"residuals\":[";
    for (std::size_t r = 0; r < ch.residuals.size(); ++r) {
        if (r) o += ',';
        o += "{\"id\":" + jsonString(channelId(ti, ci) + "-r" + std::to_string(r)) +
             ",\"state\":" + std::to_string(states.indexOf(ti, ch.residuals[r])) + '}';
    }
    o += ']';
    if (ch.validation.verdict != ValidationVerdict::kNotAssessed && ch.validation.u_val.size() == ch.sim.size()) {
        o += ",\"uval_k\":";  // V&V 20: k u_val around the simulation
        appendNumber(o, k_of_validation, 6);
        o += ",\"uval\":";
        appendCurve(o, ch.validation.u_val, shown.scale * k_of_validation);
    }
    o += ",\"refs\":[";
    for (std::size_t r = 0; r < ch.sim_references.size(); ++r) {
        if (r) o += ',';
        o += "{\"label\":" + jsonString(ch.sim_references[r].first) + ",\"y\":";
        appendCurve(o, ch.sim_references[r].second, shown.scale);
        o += '}';
    }
    o += "]}";
    return o;
}

/// A test's energy ledger as JSON (null if it has none), at most kEnergyPoints
/// points: the plot is an overview, and the balance error is reported exactly
/// in the caption (energyCaption).
constexpr std::size_t kEnergyPoints = 400;

std::string energyJson(const EnergyCurves& e, std::size_t ti) {
    if (e.empty()) return "null";
    const std::size_t n = e.kinetic.size(), stride = std::max<std::size_t>(1, (n + kEnergyPoints - 1) / kEnergyPoints);
    auto thin = [&](const std::vector<double>& v) {
        std::vector<double> out;
        for (std::size_t i = 0; i < v.size(); i += stride) out.push_back(v[i]);
        return out;
    };
    std::string o = "{\"id\":\"energy-" + std::to_string(ti) + "\",\"t0\":";
    appendNumber(o, e.t0, 12);
    o += ",\"dt\":";
    appendNumber(o, e.dt * static_cast<double>(stride), 12);
    const std::pair<const char*, const std::vector<double>*> parts[] = {
        {"kinetic", &e.kinetic}, {"stored", &e.stored}, {"dissipated", &e.dissipated},
        {"external", &e.external_work}, {"error", &e.balance_error}};
    for (const auto& [name, curve] : parts) {
        o += ",\"" + std::string(name) + "\":";
        appendCurve(o, thin(*curve));
    }
    return o + "}";
}

/// The energy plot's place and caption: the largest balance error against the
/// largest energy in play.
std::string energySection(const EnergyCurves& e, std::size_t ti) {
    if (e.empty()) return "";
    double err = 0, scale = 0;
    for (std::size_t i = 0; i < e.kinetic.size(); ++i) {
        if (std::isfinite(e.balance_error[i])) err = std::max(err, std::fabs(e.balance_error[i]));
        for (const auto* v : {&e.kinetic, &e.stored, &e.dissipated, &e.external_work})
            if (i < v->size() && std::isfinite((*v)[i])) scale = std::max(scale, std::fabs((*v)[i]));
    }
    return "<article class=\"channel energy\" id=\"energy-" + std::to_string(ti) + "\"><h3>Energy balance of the simulation</h3>\n<div class=\"plot energy\" "
           "id=\"plot-energy-" + std::to_string(ti) + "\"></div>\n<p class=\"note\">Kinetic, stored (elastic and "
           "gravity), dissipated and external work, J, on the simulation&rsquo;s clock. The balance error (kinetic + "
           "stored + dissipated &minus; initial &minus; external work, right axis) peaks at " + general(err) +
           " J, " + general(scale > 0 ? err / scale : 0.0) + " of the largest energy in play (" + general(scale) +
           " J).</p></article>\n";
}

/// The progress points as JSON (cost null where it cannot go on a log axis).
// The channels a test could not rate, one line: each reason once, with its channels
// (unrated_channels holds "CODE: reason").
std::string unratedSummary(const CrashTestComparison& t) {
    std::vector<std::pair<std::string, std::string>> groups;  // reason, codes
    for (const std::string& u : t.unrated_channels) {
        const auto colon = u.find(": ");
        const std::string code = u.substr(0, colon), why = colon == std::string::npos ? "?" : u.substr(colon + 2);
        auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& x) { return x.first == why; });
        if (g == groups.end()) groups.emplace_back(why, "<code>" + htmlEscape(code) + "</code>");
        else g->second += " <code>" + htmlEscape(code) + "</code>";
    }
    if (groups.empty()) return "";
    // Folded: the count and (if there is only one) the reason; the codes inside.
    std::string h = "<details class=\"unrated\"><summary>" + std::to_string(t.unrated_channels.size()) + " not rated" +
                    (groups.size() == 1 ? ": " + htmlEscape(groups.front().first) : "") + "</summary>";
    for (const auto& [why, codes] : groups) h += "<p>" + (groups.size() > 1 ? htmlEscape(why) + ": " : "") + codes + "</p>";
    return h + "</details>";
}

// The injury criteria of every test, measurement against model: what a lab decides with.
// One row a test, one column a criterion (criteria in injury_criteria.h's order).
std::string criteriaSection(const Comparison& c) {
    std::vector<std::pair<std::string, std::string>> columns;  // id, header
    for (const CrashTestComparison& t : c.tests)
        for (const CriterionComparison& k : t.criteria)
            if (std::none_of(columns.begin(), columns.end(), [&](const auto& x) { return x.first == k.id; }))
                columns.emplace_back(k.id, k.name + (k.unit == "1" ? "" : " [" + k.unit + "]"));
    if (columns.empty()) return "";
    std::string h = "<section class=\"criteria\" id=\"criteria\">\n<h2>Injury criteria</h2>\n<p class=\"note\">The "
                    "Tibia Index and the peaks labs report: measured / model, and the model&rsquo;s error, 100 (model "
                    "&minus; measured) / |measured|, on the compared curves (the comparison&rsquo;s filter class; Euro NCAP "
                    "computes the Tibia Index from CFC 600 loads, M_Rc 225 N&middot;m, F_Zc 35.9 kN). Hover a cell for "
                    "when it occurs and what it is computed from.</p>\n";
    h += "<div class=\"wide\"><table class=\"list criteria\"><tr><th>test</th>";
    for (const auto& col : columns) h += "<th class=\"num\">" + htmlEscape(col.second) + "</th>";
    h += "</tr>\n";
    for (const CrashTestComparison& t : c.tests) {
        if (t.criteria.empty()) continue;
        h += "<tr><td>" + htmlEscape(t.test) + "</td>";
        for (const auto& col : columns) {
            auto k = std::find_if(t.criteria.begin(), t.criteria.end(), [&](const auto& x) { return x.id == col.first; });
            if (k == t.criteria.end() || !k->available) {
                h += "<td class=\"num grade-none\" title=\"" + htmlEscape(k == t.criteria.end() ? "" : k->note) +
                     "\">&ndash;</td>";
                continue;
            }
            const double e = k->error_percent;
            const std::string grade =
                !std::isfinite(e) ? "grade-none" : std::abs(e) <= 10 ? "grade-good" : std::abs(e) <= 25 ? "grade-fair" : "grade-poor";
            const std::string title = "at " + fixed(1e3 * k->test_time, 1) + " / " + fixed(1e3 * k->model_time, 1) +
                                      " ms; " + k->how + "; from " + k->channels +
                                      (k->cfc > 0 ? ", CFC " + std::to_string(k->cfc) : "") + (k->note.empty() ? "" : "; " + k->note);
            h += "<td class=\"num\" title=\"" + htmlEscape(title) + "\">" + general(k->test) + " / " + general(k->model) +
                 "<br><span class=\"" + grade + "\">" + (std::isfinite(e) ? signedFixed(e, 1) + " %" : "&ndash;") +
                 "</span></td>";
        }
        h += "</tr>\n";
    }
    return h + "</table></div>\n</section>\n";
}

std::string progressJson(const std::vector<Comparison::ProgressPoint>& progress) {
    std::string o = "[";
    for (std::size_t i = 0; i < progress.size(); ++i) {
        const Comparison::ProgressPoint& p = progress[i];
        if (i) o += ',';
        o += "{\"step\":" + std::to_string(p.step) + ",\"label\":" + jsonString(p.label) + ",\"cost\":";
        appendNumber(o, p.cost > 0 ? p.cost : std::nan(""));
        o += ",\"iso\":";
        appendNumber(o, p.iso_total);
        o += ",\"elapsed\":";
        appendNumber(o, p.elapsed_s);
        o += '}';
    }
    return o + "]";
}

/// The "Progress" section: the plot's place and a table of the points.
std::string progressSection(const std::vector<Comparison::ProgressPoint>& progress) {
    std::string h = "<section class=\"progress\" id=\"progress\">\n<h2>Progress</h2>\n<p class=\"note\">How this "
                    "result was reached: ISO/TS 18571 total over all tests (left axis) and cost (right axis, log "
                    "scale) at each step.</p>\n<div class=\"row\"><div class=\"plot progress\" "
                    "id=\"plot-progress\"></div>\n<div class=\"progress-table\"><table class=\"list\"><tr><th class=\"num\">step"
                    "</th><th>label</th><th class=\"num\">ISO/TS 18571</th><th class=\"num\">cost</th>"
                    "<th class=\"num\">elapsed [s]</th></tr>\n";
    for (const Comparison::ProgressPoint& p : progress)
        h += "<tr><td class=\"num\">" + std::to_string(p.step) + "</td><td>" +
             (p.label.empty() ? std::string("&ndash;") : htmlEscape(p.label)) + "</td><td class=\"num " +
             gradeClass(p.iso_total) + "\">" + fixed(p.iso_total, 4) + "</td><td class=\"num\">" + general(p.cost) +
             "</td><td class=\"num\">" + fixed(p.elapsed_s, 1) + "</td></tr>\n";
    h += "</table></div></div>\n</section>\n";
    return h;
}

/// A tool's own section (HtmlReportOptions::sections): paragraphs, then tables.
std::string extraSection(const ReportSection& sec) {
    std::string h = "<section class=\"extra\" id=\"" + sec.id + "\">\n<h2>" + htmlEscape(sec.title) + "</h2>\n";
    for (const std::string& p : sec.paragraphs) h += "<p class=\"lead\">" + htmlEscape(p) + "</p>\n";
    for (const ReportTable& t : sec.tables) {
        if (!t.caption.empty()) h += "<h3>" + htmlEscape(t.caption) + "</h3>\n";
        std::string head = "<tr>";
        for (std::size_t k = 0; k < t.columns.size(); ++k)
            head += std::string(k < t.numeric.size() && t.numeric[k] ? "<th class=\"num\">" : "<th>") +
                    htmlEscape(t.columns[k]) + "</th>";
        head += "</tr>\n";
        h += "<table class=\"list\">" + head;
        for (std::size_t r = 0; r < t.rows.size(); ++r) {
            if (t.shown_rows > 0 && r == t.shown_rows)
                h += "</table>\n<details><summary>" + std::to_string(t.rows.size() - r) +
                     " more</summary>\n<table class=\"list\">" + head;
            const bool mark = r < t.marked.size() && t.marked[r];
            h += mark ? "<tr class=\"marked\">" : "<tr>";
            for (std::size_t k = 0; k < t.rows[r].size(); ++k)
                h += std::string(k < t.numeric.size() && t.numeric[k] ? "<td class=\"num\">" : "<td>") +
                     htmlEscape(t.rows[r][k]) + "</td>";
            h += "</tr>\n";
        }
        h += t.shown_rows > 0 && t.rows.size() > t.shown_rows ? "</table>\n</details>\n" : "</table>\n";
    }
    return h + "</section>\n";
}

void checkSections(const std::vector<ReportSection>& sections) {
    for (const ReportSection& sec : sections) {
        if (sec.id.empty() || !std::all_of(sec.id.begin(), sec.id.end(), [](unsigned char ch) {
                return std::isalnum(ch) || ch == '-';
            }))
            throw Error("writeHtmlReport: section '" + sec.title + "': id '" + sec.id +
                        "' must be letters, digits and '-' (and not empty)");
        for (const ReportTable& t : sec.tables)
            for (std::size_t r = 0; r < t.rows.size(); ++r)
                if (t.rows[r].size() != t.columns.size())
                    throw Error("writeHtmlReport: section '" + sec.title + "', table '" + t.caption + "': row " +
                                std::to_string(r + 1) + " has " + std::to_string(t.rows[r].size()) + " cells for " +
                                std::to_string(t.columns.size()) + " columns");
    }
}

// ---------------------------------------------------------------- static text

const char* kCss = R"CSS(
:root { --ink:#1d232a; --muted:#5b6570; --rule:#d5dae0; --bg:#f6f7f9; --card:#ffffff;
        --excellent:#1a7f37; --good:#5a9e2f; --fair:#c28a00; --poor:#c62828; }
* { box-sizing: border-box; }
body { margin: 0; background: var(--bg); color: var(--ink);
       font: 14px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif; }
main { max-width: 1360px; margin: 0 auto; padding: 0 20px 40px; }
header.top { background: var(--card); border-bottom: 1px solid var(--rule); padding: 16px 20px 12px; }
header.top .inner { max-width: 1360px; margin: 0 auto; }
h1 { font-size: 22px; margin: 0 0 10px; }
h2 { font-size: 18px; margin: 26px 0 8px; border-bottom: 2px solid var(--rule); padding-bottom: 4px; }
h3 { font-size: 15px; margin: 0 0 6px; }
h4 { font-size: 13px; margin: 10px 0 4px; color: var(--muted); text-transform: uppercase; letter-spacing: .04em; }
code { font: 12px/1.3 ui-monospace, "DejaVu Sans Mono", Menlo, Consolas, monospace; background: #eef0f3;
       padding: 1px 4px; border-radius: 3px; }
a { color: #1f5fbf; text-decoration: none; } a:hover { text-decoration: underline; }
.totals { display: flex; gap: 14px; flex-wrap: wrap; }
.total { background: var(--bg); border: 1px solid var(--rule); border-radius: 6px; padding: 8px 14px; min-width: 180px; }
.total .label { display: block; color: var(--muted); font-size: 12px; }
.total .value { font-size: 26px; font-weight: 600; margin-right: 6px; }
.help { color: var(--muted); font-size: 12px; margin: 8px 0 0; }
table { border-collapse: collapse; background: var(--card); }
table.list { width: 100%; border: 1px solid var(--rule); }
table.list th, table.list td { border-bottom: 1px solid var(--rule); padding: 4px 8px; text-align: left; vertical-align: top; }
table.list th { background: #eef0f3; font-weight: 600; font-size: 12px; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.grade-excellent { color: var(--excellent); } .grade-good { color: var(--good); }
.grade-fair { color: var(--fair); } .grade-poor { color: var(--poor); } .grade-none { color: var(--muted); }
span.num { font-weight: 600; }
ul.windows { margin: 0; padding-left: 16px; }
.win { display: inline-block; padding: 0 5px; border-radius: 3px; font-size: 12px; }
.win-inner { background: rgba(240,140,20,0.22); } .win-outer { background: rgba(200,20,20,0.38); }
.ok { color: var(--excellent); }
section.test { margin-top: 10px; }
.test-summary { color: var(--muted); margin: 0 0 10px; }
article.channel { background: var(--card); border: 1px solid var(--rule); border-radius: 6px; padding: 12px 14px;
                  margin: 12px 0; }
article.channel h3 .meta { color: var(--muted); font-weight: normal; font-size: 13px; }
.row { display: flex; gap: 16px; align-items: flex-start; flex-wrap: wrap; }
.plot { min-width: 0; }
.plot.overlay { flex: 1 1 640px; height: 380px; }
.plot.progress { flex: 1 1 640px; height: 340px; }
.plot.energy { height: 340px; max-width: 960px; }
tr.marked td { background: #e7f4ea; font-weight: 600; }
p.lead { max-width: 1100px; margin: 4px 0 8px; }
details.unrated summary { color: var(--muted); font-size: 12px; }
details.unrated p { font-size: 12px; margin: 2px 0 4px 14px; }
.progress-table { flex: 0 1 520px; max-height: 340px; overflow-y: auto; }
.progress-table table.list { font-size: 13px; }
table.scores { font-size: 13px; flex: 0 0 330px; }
table.scores th { text-align: left; padding: 6px 4px 2px; font-size: 12px; color: var(--muted); border-bottom: 1px solid var(--rule); }
table.scores td { padding: 1px 4px; }
table.scores tr.overall td { font-weight: 600; }
table.scores .aside { color: var(--muted); font-size: 11px; font-weight: normal; }
td.bar { width: 90px; } td.bar span { display: block; height: 8px; border-radius: 2px; background: currentColor; }
.key { color: var(--muted); font-size: 12px; margin: 4px 0; }
.swatch { display: inline-block; width: 14px; height: 10px; vertical-align: middle; margin: 0 3px 0 10px; border-radius: 2px; }
.sw-inner-band { background: rgba(40,150,80,0.30); } .sw-outer-band { background: rgba(120,130,140,0.22); }
.sw-win-inner { background: rgba(240,140,20,0.22); } .sw-win-outer { background: rgba(200,20,20,0.38); }
.residuals .grid { display: flex; flex-wrap: wrap; gap: 12px; }
.residuals figure { margin: 0; flex: 0 1 420px; }
.residuals .plot.residual { height: 320px; }
.residuals figcaption { font-size: 12px; color: var(--muted); }
div.wide { overflow-x: auto; }
table.criteria td, table.criteria th { white-space: nowrap; }
details summary { cursor: pointer; color: var(--muted); margin: 4px 0; }
p.note { font-size: 12px; color: var(--muted); margin: 2px 0 6px; max-width: 1000px; }
#script-errors { background: #fde8e8; color: #8a1010; border: 1px solid #e0a0a0; padding: 8px 12px; margin: 10px 20px; }
#script-errors[hidden] { display: none; }
footer { color: var(--muted); font-size: 12px; margin-top: 30px; }
)CSS";

// Installed before plotly.js so that its failures show in the page too.
const char* kErrorScript = R"JS(
(function () {
  function show(msg) {
    var box = document.getElementById('script-errors');
    if (!box) return;
    box.hidden = false;
    var p = document.createElement('p');
    p.className = 'script-error';
    p.textContent = 'Error: ' + msg;
    box.appendChild(p);
  }
  window.thorlxReportError = show;
  window.onerror = function (msg, src, line) { show(String(msg) + (line ? ' (line ' + line + ')' : '')); return false; };
  window.addEventListener('unhandledrejection', function (e) { show('unhandled rejection: ' + (e.reason && e.reason.message || e.reason)); });
})();
)JS";

// Unpacks the inlined plotly.js (gzip + base64), runs it, then draws.
const char* kDrawScript = R"JS(
(function () {
  'use strict';
  // The text of a gzip+base64 script element.
  function unpack(id) {
    if (typeof DecompressionStream === 'undefined')
      return Promise.reject(new Error('this browser cannot unpack the inlined plotly.js and data (it needs ' +
                                      'DecompressionStream: Chromium 80, Firefox 113, Safari 16.4 or later)'));
    var bin = atob(document.getElementById(id).textContent), bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Response(new Blob([bytes]).stream().pipeThrough(new DecompressionStream('gzip'))).text();
  }
  Promise.all([unpack('plotly-js'), unpack('report-data')]).then(function (parts) {
    var s = document.createElement('script');
    s.textContent = parts[0];
    document.head.appendChild(s);
    drawAll(JSON.parse(parts[1]));
  }).catch(function (e) {
    window.thorlxReportError('the plots could not be drawn (' + e.message + ')');
    document.body.setAttribute('data-plots-drawn', '0');
  });
function drawAll(D) {
  if (typeof Plotly === 'undefined') { window.thorlxReportError('plotly.js did not load; no plots drawn'); return; }
  var PHASES = ['pre-impact', 'loading', 'peak', 'unloading', 'rebound'];
  var PHASE_COLORS = ['#9aa0a6', '#1f77b4', '#d62728', '#2ca02c', '#9467bd'];
  // Reference simulations: dashed, none of them black (measurement) or blue (simulation).
  var REF_COLORS = ['#e07b00', '#8e44ad', '#17a589', '#c0392b', '#7f8c8d', '#b7950b'];
  // plotly reads labels as pseudo-HTML: escape what it would interpret.
  function esc(s) { return String(s).replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;'); }
  function unitOf(u) { return u ? ' [' + esc(u) + ']' : ''; }
  // A y-axis title that fits beside a 300 px plot: the quantity the unit
  // measures (the channel's full name heads the plot already).
  var QUANTITY = { 'N': 'force', 'Nm': 'moment', 'mm': 'displacement', 'm': 'displacement', 'deg': 'angle',
                   'rad': 'angle', 'deg/s': 'angular rate', 'rad/s': 'angular rate', 'g': 'acceleration',
                   'm/s**2': 'acceleration', 'm/s': 'velocity', 'J': 'energy', 'W': 'power', '1': 'index' };
  function axisTitle(c) {
    var q = QUANTITY[c.unit];
    if (!q) q = c.label.length > 28 ? c.label.slice(0, 27) + '\u2026' : c.label;
    return esc(q) + unitOf(c.unit);
  }
  // Phases come as runs [[phase, count], ...].
  function phasesOf(c) {
    var out = [];
    c.phases.forEach(function (r) { for (var k = 0; k < r[1]; k++) out.push(r[0]); });
    return out;
  }
  var FONT = { family: 'system-ui, -apple-system, "Segoe UI", Roboto, Arial, sans-serif', size: 12, color: '#1d232a' };
  var CONFIG = { displaylogo: false, responsive: true, showLink: false, showSendToCloud: false,
                 modeBarButtonsToRemove: ['lasso2d', 'select2d'] };
  var drawn = 0;
  function times(c) {
    var n = c.meas.length, t = new Array(n);
    for (var i = 0; i < n; i++) t[i] = +((c.t0 + i * c.dt) * 1000).toPrecision(9);
    return t;
  }
  function band(c, w, sign) {
    var n = c.meas.length, y = new Array(n);
    for (var i = 0; i < n; i++) {
      var h = Array.isArray(w) ? w[i] : w, m = c.meas[i];
      y[i] = (m === null || h === null) ? null : m + sign * h;
    }
    return y;
  }
  function draw(div, traces, layout) {
    var el = document.getElementById(div);
    if (!el) { window.thorlxReportError('no element ' + div); return; }
    try {
      Plotly.newPlot(el, traces, layout, CONFIG);
      el.setAttribute('data-drawn', '1');
      drawn++;
    } catch (e) { window.thorlxReportError('plot ' + div + ': ' + e.message); }
  }
  function overlay(c) {
    var t = times(c), dtms = c.dt * 1000;
    var traces = [
      { x: t, y: band(c, c.outer, -1), mode: 'lines', line: { width: 0 }, hoverinfo: 'skip', showlegend: false, legendgroup: 'outer' },
      { x: t, y: band(c, c.outer, 1), mode: 'lines', line: { width: 0 }, fill: 'tonexty', fillcolor: 'rgba(120,130,140,0.20)',
        hoverinfo: 'skip', name: 'outer corridor', legendgroup: 'outer' },
      { x: t, y: band(c, c.inner, -1), mode: 'lines', line: { width: 0 }, hoverinfo: 'skip', showlegend: false, legendgroup: 'inner' },
      { x: t, y: band(c, c.inner, 1), mode: 'lines', line: { width: 0 }, fill: 'tonexty', fillcolor: 'rgba(40,150,80,0.30)',
        hoverinfo: 'skip', name: 'inner corridor', legendgroup: 'inner' },
      { x: t, y: c.meas, mode: 'lines', line: { color: '#111111', width: 2 }, name: 'measurement' },
      { x: t, y: c.sim, mode: 'lines', line: { color: '#1f5fbf', width: 2 }, name: 'simulation' }
    ];
    if (c.uval) {  // V&V 20: the model +- k u_val, drawn under the curves
      var lo = c.sim.map(function (y, i) { return y - c.uval[i]; }), hi = c.sim.map(function (y, i) { return y + c.uval[i]; });
      traces.splice(4, 0,
        { x: t, y: lo, mode: 'lines', line: { width: 0 }, hoverinfo: 'skip', showlegend: false, legendgroup: 'uval' },
        { x: t, y: hi, mode: 'lines', line: { width: 0 }, fill: 'tonexty', fillcolor: 'rgba(31,95,191,0.22)',
          hoverinfo: 'skip', name: 'model \u00b1 ' + c.uval_k + ' u_val (V&V 20)', legendgroup: 'uval' });
    }
    (c.refs || []).forEach(function (r, k) {
      traces.push({ x: t, y: r.y, mode: 'lines', name: esc(r.label),
                    line: { color: REF_COLORS[k % REF_COLORS.length], width: 1.6, dash: 'dash' } });
    });
    var shapes = c.windows.map(function (w) {
      return { type: 'rect', xref: 'x', yref: 'paper', x0: w.a, x1: Math.max(w.b, w.a + dtms), y0: 0, y1: 1,
               fillcolor: w.outer ? 'rgba(200,20,20,0.30)' : 'rgba(240,140,20,0.16)', line: { width: 0 }, layer: 'below' };
    });
    draw('plot-' + c.id, traces, {
      font: FONT, margin: { l: 64, r: 12, t: 10, b: 40 }, shapes: shapes, hovermode: 'x',
      xaxis: { title: { text: 'time [ms]' }, zeroline: false, gridcolor: '#e6e9ed' },
      yaxis: { title: { text: axisTitle(c) }, automargin: true, gridcolor: '#e6e9ed', zerolinecolor: '#c0c6cc' },
      legend: { orientation: 'h', x: 0, y: 1.0, yanchor: 'bottom' },
      paper_bgcolor: '#ffffff', plot_bgcolor: '#ffffff'
    });
  }
  function residual(c, ref) {
    // The residual is sim - measurement (residuals.h), against one of the test's states.
    var st = D.states[ref.state], n = st.x.length, t = times(c), phases = phasesOf(c), traces = [];
    var r = { id: ref.id, quantity: st.quantity, unit: st.unit, x: st.x, y: new Array(n) };
    for (var j = 0; j < n; j++) {
      var a = c.sim[j], b = c.meas[j];
      r.y[j] = (a === null || b === null) ? null : +(a - b).toPrecision(6);
    }
    if (phases.length === n && n > 0) {
      // One trace per phase, in time order; a new stretch of a phase starts at
      // the last point of the stretch before it, so the line stays unbroken.
      var byPhase = {};
      for (var i = 0; i < n; i++) {
        var p = phases[i], tr = byPhase[p];
        if (!tr) tr = byPhase[p] = { x: [], y: [], t: [] };
        if (i > 0 && phases[i - 1] !== p) {
          if (tr.x.length) { tr.x.push(null); tr.y.push(null); tr.t.push(null); }
          tr.x.push(r.x[i - 1]); tr.y.push(r.y[i - 1]); tr.t.push(t[i - 1]);
        }
        tr.x.push(r.x[i]); tr.y.push(r.y[i]); tr.t.push(t[i]);
      }
      Object.keys(byPhase).map(Number).sort().forEach(function (p) {
        var tr = byPhase[p];
        traces.push({ x: tr.x, y: tr.y, customdata: tr.t, mode: 'lines', name: PHASES[p] || ('phase ' + p),
                      line: { color: PHASE_COLORS[p] || '#444', width: 1.8 },
                      hovertemplate: 't %{customdata} ms<br>state %{x}<br>residual %{y}<extra>%{fullData.name}</extra>' });
      });
    } else {
      traces.push({ x: r.x, y: r.y, customdata: t.slice(0, n), mode: 'lines', name: 'residual', line: { color: '#444', width: 1.8 },
                    hovertemplate: 't %{customdata} ms<br>state %{x}<br>residual %{y}<extra></extra>' });
    }
    if (n > 0) traces.push({ x: [r.x[0]], y: [r.y[0]], mode: 'markers', name: 'start',
                             marker: { symbol: 'circle-open', size: 9, color: '#111111' }, hoverinfo: 'skip' });
    draw('plot-' + r.id, traces, {
      font: FONT, margin: { l: 64, r: 10, t: 10, b: 40 }, hovermode: 'closest',
      xaxis: { title: { text: esc(r.quantity) + unitOf(r.unit) }, automargin: true, gridcolor: '#e6e9ed', zerolinecolor: '#c0c6cc' },
      yaxis: { title: { text: 'sim \u2212 meas' + unitOf(c.unit) }, automargin: true, gridcolor: '#e6e9ed', zeroline: true,
               zerolinecolor: '#9aa0a6' },
      legend: { orientation: 'h', x: 0, y: 1.0, yanchor: 'bottom', font: { size: 11 } },
      paper_bgcolor: '#ffffff', plot_bgcolor: '#ffffff'
    });
  }
  function progress(P) {
    var x = P.map(function (p) { return p.step; });
    var text = P.map(function (p) { return p.label ? esc(p.label) : 'step ' + p.step; });
    var labelled = P.some(function (p) { return p.label; });
    var xaxis = { title: { text: 'step' }, gridcolor: '#e6e9ed', zeroline: false };
    if (labelled) {
      xaxis.tickmode = 'array';
      xaxis.tickvals = x;
      xaxis.ticktext = P.map(function (p) { return p.label ? esc(p.label) : String(p.step); });
    }
    draw('plot-progress', [
      { x: x, y: P.map(function (p) { return p.iso; }), text: text, mode: 'lines+markers', name: 'ISO/TS 18571 total',
        line: { color: '#1a7f37', width: 2 }, marker: { size: 6 },
        hovertemplate: '%{text}<br>ISO total %{y:.4f}<extra></extra>' },
      { x: x, y: P.map(function (p) { return p.cost; }), text: text, yaxis: 'y2', mode: 'lines+markers', name: 'cost',
        line: { color: '#c62828', width: 2, dash: 'dot' }, marker: { size: 6, symbol: 'square' },
        hovertemplate: '%{text}<br>cost %{y:.4g}<extra></extra>' }
    ], {
      font: FONT, margin: { l: 64, r: 72, t: 10, b: 60 }, hovermode: 'closest', xaxis: xaxis,
      yaxis: { title: { text: 'ISO/TS 18571 total' }, gridcolor: '#e6e9ed', zeroline: false },
      yaxis2: { title: { text: 'cost (log)' }, type: 'log', overlaying: 'y', side: 'right', showgrid: false },
      legend: { orientation: 'h', x: 0, y: 1.0, yanchor: 'bottom' },
      paper_bgcolor: '#ffffff', plot_bgcolor: '#ffffff'
    });
  }
  function energyPlot(e) {
    var n = e.kinetic.length, t = new Array(n);
    for (var i = 0; i < n; i++) t[i] = +((e.t0 + i * e.dt) * 1000).toPrecision(9);
    var line = function (y, name, color, extra) {
      var tr = { x: t, y: y, mode: 'lines', name: name, line: { color: color, width: 2 },
                 hovertemplate: name + ' %{y:.4g} J<extra></extra>' };
      for (var k in extra) tr[k] = extra[k];
      return tr;
    };
    draw('plot-' + e.id, [
      line(e.kinetic, 'kinetic', '#1f5fbf'), line(e.stored, 'stored', '#1a7f37'),
      line(e.dissipated, 'dissipated', '#c28a00'), line(e.external, 'external work', '#111111', { line: { color: '#111111', width: 1.5, dash: 'dash' } }),
      line(e.error, 'balance error (right)', '#c62828', { yaxis: 'y2', line: { color: '#c62828', width: 1.5, dash: 'dot' } })
    ], {
      font: FONT, margin: { l: 64, r: 72, t: 10, b: 40 }, hovermode: 'x',
      xaxis: { title: { text: 'simulation time [ms]' }, zeroline: false, gridcolor: '#e6e9ed' },
      yaxis: { title: { text: 'energy [J]' }, automargin: true, gridcolor: '#e6e9ed', zerolinecolor: '#c0c6cc' },
      yaxis2: { title: { text: 'balance error [J]' }, automargin: true, overlaying: 'y', side: 'right', showgrid: false,
                zeroline: false, exponentformat: 'e' },
      legend: { orientation: 'h', x: 0, y: 1.0, yanchor: 'bottom' },
      paper_bgcolor: '#ffffff', plot_bgcolor: '#ffffff'
    });
  }
  if (D.progress && D.progress.length) {
    try { progress(D.progress); }
    catch (e) { window.thorlxReportError('progress: ' + e.message); }
  }
  D.channels.forEach(function (c) {
    try { overlay(c); c.residuals.forEach(function (r) { residual(c, r); }); }
    catch (e) { window.thorlxReportError('channel ' + c.code + ': ' + e.message); }
  });
  D.energy.forEach(function (e) {
    if (!e) return;
    try { energyPlot(e); }
    catch (err) { window.thorlxReportError('energy plot: ' + err.message); }
  });
  document.body.setAttribute('data-plots-drawn', String(drawn));
}
})();
)JS";

const char* kResidualNote =
    "Residual = simulation &minus; measurement against a state of the model, drawn in time order and coloured by "
    "the phase of the event (the circle marks the start). How to read it: a loop that opens between loading and "
    "unloading points to hysteresis (damping or rate dependence the model lacks or overstates); a step where the "
    "state&rsquo;s velocity reverses points to friction; a straight slope points to a stiffness error (the slope "
    "is the stiffness difference); a flat line near zero is a good fit.";

// ---------------------------------------------------------------- the page

/// Where a test's curves came from and how time zero was set.
std::string provenance(const CrashTestComparison& t) {
    std::vector<std::string> parts;
    if (!t.measurement.empty()) parts.push_back("measurement <code>" + htmlEscape(t.measurement) + "</code>");
    if (!t.simulation.empty()) parts.push_back("simulation <code>" + htmlEscape(t.simulation) + "</code>");
    if (t.time_zero_method == "onset") {
        parts.push_back("time zero from the onset of <code>" + htmlEscape(t.onset_channel) + "</code> (measured " +
                        fixed(t.test_onset * 1e3, 2) + " ms, simulated " + fixed(t.sim_onset * 1e3, 2) +
                        " ms; shift " + signedFixed(t.time_shift * 1e3, 2) + " ms)");
    } else if (!t.time_zero_method.empty()) {
        parts.push_back("time zero: " + htmlEscape(t.time_zero_method) + " (shift " +
                        signedFixed(t.time_shift * 1e3, 2) + " ms)");
    }
    if (parts.empty()) return "";
    std::string o = "<p class=\"note\">";
    for (std::size_t i = 0; i < parts.size(); ++i) o += (i ? "; " : "") + parts[i];
    return o + ".</p>\n";
}

// A test's data-quality table (data_quality.h): the channels with a finding, one row each,
// or one line saying there is none.
std::string qualityTable(const CrashTestComparison& t) {
    std::string rows;
    for (const ChannelQuality& q : t.data_quality) {
        if (q.findings.empty()) continue;
        std::string f;
        for (const std::string& s : q.findings) f += (f.empty() ? "" : "; ") + htmlEscape(s);
        rows += "<tr><td><code>" + htmlEscape(q.code) + "</code></td><td>" +
                (q.status.empty() ? "&ndash;" : htmlEscape(q.status)) + "</td><td class=\"num\">" +
                std::to_string(q.pre_event_samples) + "</td><td class=\"num\">" +
                std::to_string(q.spike_times.size()) + "</td><td class=\"num\">" +
                std::to_string(q.clipped_samples) + "</td><td>" + f + "</td></tr>\n";
    }
    if (rows.empty())
        return t.data_quality.empty() ? "" : "<p class=\"note\">Data quality: no finding in " +
                                                 std::to_string(t.data_quality.size()) +
                                                 " channels (declared status, pre-event offset, mains hum, spikes, drop-outs, clipping, polarity).</p>\n";
    return "<details class=\"quality\" open><summary>Data quality</summary><table class=\"list\"><tr><th>channel</th>"
           "<th>status</th><th class=\"num\">pre-event samples</th><th class=\"num\">spikes</th><th class=\"num\">"
           "clipped samples</th><th>findings</th></tr>\n" + rows + "</table></details>\n";
}

// A repeated test's table (repeats.h): per channel the repeats, the scatter and the
// rating of repeat against repeat; nothing for a test measured once.
std::string repeatsTable(const CrashTestComparison& t) {
    if (!t.repeats.grouped()) return "";
    std::string rows;
    for (const RepeatScatter& s : t.repeats.channels) {
        if (s.peak == 0) continue;  // a channel zero throughout has no scatter to show
        char b[160];
        std::snprintf(b, sizeof b, "<td class=\"num\">%d</td><td class=\"num\">%.4g %s</td><td class=\"num\">%.2f %%</td>",
                      s.repeats, s.scatter_rms, s.unit.c_str(), 100 * s.scatter_fraction);
        char iso[32] = "&ndash;";
        if (s.iso_between >= 0) std::snprintf(iso, sizeof iso, "%.3f", s.iso_between);
        rows += "<tr><td><code>" + htmlEscape(s.code) + "</code></td>" + b + "<td class=\"num\">" + iso + "</td></tr>\n";
    }
    std::string folders;
    for (const std::string& f : t.repeats.folders) folders += (folders.empty() ? "" : ", ") + htmlEscape(f);
    for (const std::string& f : t.repeats.findings) folders += "; " + htmlEscape(f);
    return "<details class=\"quality\" open><summary>Repeats: the mean of " + std::to_string(t.repeats.folders.size()) +
           " tests, aligned by <code>" + htmlEscape(t.repeats.onset_channel) + "</code></summary><p class=\"note\">" +
           folders + ". Scatter: RMS over the event of the across-repeat standard deviation; ISO 18571 between: repeat "
           "against repeat, the most a model exact for one test scores against another.</p><table class=\"list\"><tr>"
           "<th>channel</th><th class=\"num\">repeats</th><th class=\"num\">scatter</th><th class=\"num\">of peak</th>"
           "<th class=\"num\">ISO 18571 between</th></tr>\n" + rows + "</table></details>\n";
}

// A validated test's V&V 20 table (validation_result.h): per channel and criterion the
// comparison error against the validation uncertainty and the verdict.
std::string validationTable(const CrashTestComparison& t) {
    if (!t.validation.done) return "";
    auto cell = [](double v) {
        char b[40];
        std::snprintf(b, sizeof b, "<td class=\"num\">%.3g</td>", v);
        return std::string(b);
    };
    std::string rows;
    for (const ChannelComparison& ch : t.channels) {
        const ChannelValidation& v = ch.validation;
        rows += "<tr><td><code>" + htmlEscape(ch.iso_code) + "</code></td><td>" + htmlEscape(ch.unit) + "</td>";
        if (v.verdict == ValidationVerdict::kNotAssessed) {
            rows += "<td colspan=\"8\">" + htmlEscape(v.note) + "</td></tr>\n";
            continue;
        }
        char z[64];
        std::snprintf(z, sizeof z, "<td class=\"num\">%.2f</td><td class=\"num\">%.1f %%</td>", v.normalized_rms, 100 * v.coverage);
        rows += cell(v.error_rms) + cell(v.u_num_rms) + cell(v.u_input_rms) + cell(v.u_data_rms) + cell(v.u_val_rms) + z +
                "<td class=\"" + (v.verdict == ValidationVerdict::kModelFormError ? "grade-poor" : "grade-excellent") + "\">" +
                toString(v.verdict) + (v.note.empty() ? "" : " (" + htmlEscape(v.note) + ")") + "</td></tr>\n";
    }
    for (const CriterionComparison& k : t.criteria) {
        const CriterionValidation& v = k.validation;
        if (!k.available || v.verdict == ValidationVerdict::kNotAssessed) continue;
        rows += "<tr><td>" + htmlEscape(k.name) + "</td><td>" + htmlEscape(k.unit) + "</td>" + cell(std::fabs(v.error)) +
                cell(v.u_num) + cell(v.u_input) + cell(v.u_data) + cell(v.u_val);
        char z[40];
        std::snprintf(z, sizeof z, "<td class=\"num\">%.2f</td><td></td>", v.u_val > 0 ? std::fabs(v.error) / v.u_val : 0.0);
        rows += std::string(z) + "<td class=\"" + (v.verdict == ValidationVerdict::kModelFormError ? "grade-poor" : "grade-excellent") +
                "\">" + toString(v.verdict) + (v.note.empty() ? "" : " (" + htmlEscape(v.note) + ")") + "</td></tr>\n";
    }
    std::string params;
    for (std::size_t i = 0; i < t.validation.parameters.size(); ++i) {
        char b[48];
        std::snprintf(b, sizeof b, " (&sigma; %.4g SI)", t.validation.sigma[i]);
        params += (params.empty() ? "" : ", ") + ("<code>" + htmlEscape(t.validation.parameters[i]) + "</code>") + b;
    }
    char head[200];
    std::snprintf(head, sizeof head, "k = %g; %d runs (%d sampled), %.1f s", t.validation.k, t.validation.simulations,
                  t.validation.samples, t.validation.wall_s);
    std::string warn;
    for (const std::string& w : t.validation.warnings) warn += "<br>warning: " + htmlEscape(w);
    return "<details class=\"quality\" id=\"validation-" + htmlEscape(t.test) + "\" open><summary>Validation uncertainty (ASME V&amp;V 20)</summary><p class=\"note\">"
           "E = simulation &minus; measurement against u<sub>val</sub> = &radic;(u<sub>num</sub>&sup2; + u<sub>input</sub>&sup2; + "
           "u<sub>D</sub>&sup2;); a channel is within the uncertainty when the RMS of E/u<sub>val</sub> is at most k, a "
           "criterion when |E| &le; k u<sub>val</sub>; the overlays draw the model &plusmn; k u<sub>val</sub>. Numerical: " +
           htmlEscape(t.validation.numerical) + ". Inputs: " + htmlEscape(t.validation.inputs_source) +
           (params.empty() ? "" : ": " + params) + ". " + head + "." + warn +
           "</p><table class=\"list\"><tr><th>channel or criterion</th><th>unit</th><th class=\"num\">|E| (RMS)</th>"
           "<th class=\"num\">u<sub>num</sub></th><th class=\"num\">u<sub>input</sub></th><th class=\"num\">u<sub>D</sub></th>"
           "<th class=\"num\">u<sub>val</sub></th><th class=\"num\">E/u<sub>val</sub></th><th class=\"num\">within k u<sub>val</sub></th>"
           "<th>verdict</th></tr>\n" + rows + "</table></details>\n";
}

/// How a channel was matched and filtered.
std::string channelProvenance(const ChannelComparison& ch) {
    std::vector<std::string> parts;
    if (!ch.sim_code.empty() && ch.sim_code != ch.iso_code)
        parts.push_back("matched with simulated <code>" + htmlEscape(ch.sim_code) + "</code>");
    if (ch.negated) parts.push_back("measurement sign flipped by the mapping file");
    if (ch.test_prefiltered_cfc > 0)
        parts.push_back("measurement already CFC " + std::to_string(ch.test_prefiltered_cfc));
    if (ch.cfc > 0) parts.push_back(ch.test_filtered ? "both curves filtered here" : "simulation filtered here");
    if (ch.sim_referenced)
        parts.push_back("measurement zeroed by its pre-event mean, simulation referenced to its first sample (rest)");
    if (!ch.measured_file.empty()) parts.push_back("from <code>" + htmlEscape(ch.measured_file) + "</code>");
    if (parts.empty()) return "";
    std::string o = "<p class=\"note\">";
    for (std::size_t i = 0; i < parts.size(); ++i) o += (i ? "; " : "") + parts[i];
    return o + ".</p>\n";
}

/// @p plotly_packed: plotly.js gzipped and base64-encoded (io/gzip_base64.h).
std::string buildPage(const Comparison& c, const HtmlReportOptions& o, const std::string& plotly_packed,
                      const std::string& plotly_credit) {
    const auto ranking = rankingOf(c);
    std::size_t n_channels = 0, n_inner = 0, n_outer = 0;
    for (const auto& t : c.tests)
        for (const auto& ch : t.channels) {
            ++n_channels;
            for (const auto& w : ch.windows) (w.corridor == Corridor::Outer ? n_outer : n_inner)++;
        }

    std::string h;
    h.reserve(plotly_packed.size() + 4'000'000);
    h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
    h += "<meta name=\"generator\" content=\"libthorlx writeHtmlReport\">\n";
    h += "<title>" + htmlEscape(o.title) + "</title>\n<style>" + kCss + "</style>\n</head>\n<body>\n";
    h += "<div id=\"script-errors\" hidden></div>\n";
    h += "<script>" + std::string(kErrorScript) + "</script>\n";

    // ---- header: totals and the table of tests
    h += "<header class=\"top\"><div class=\"inner\">\n<h1>" + htmlEscape(o.title) + "</h1>\n<div class=\"totals\">";
    h += "<div class=\"total\"><span class=\"label\">ISO/TS 18571, all tests</span><span class=\"value " +
         gradeClass(c.iso_total) + "\">" + fixed(c.iso_total, 3) + "</span>" + htmlEscape(gradeWord(c.iso_total)) +
         "</div>";
    h += "<div class=\"total\"><span class=\"label\">CORA, all tests</span><span class=\"value " +
         gradeClass(c.cora_total) + "\">" + fixed(c.cora_total, 3) + "</span></div>";
    h += "<div class=\"total\"><span class=\"label\">rated</span><span class=\"value\">" +
         std::to_string(c.tests.size()) + "</span>tests, " + std::to_string(n_channels) + " channels</div>";
    h += "<div class=\"total\"><span class=\"label\">failure windows</span><span class=\"value\">" +
         std::to_string(n_outer) + "</span>outside the outer corridor, " + std::to_string(n_inner) +
         " outside the inner</div>";
    h += "</div>\n<p class=\"help\">Ratings run from 0 to 1 (1: identical). ISO/TS 18571 grades: excellent &gt; 0.94, "
         "good &gt; 0.80, fair &gt; 0.58, else poor. Totals are weighted means (channels within a test, tests "
         "overall).</p>\n";
    h += "<h2 id=\"tests\">Tests</h2>\n<table class=\"list\"><tr><th>test</th><th class=\"num\">weight</th>"
         "<th class=\"num\">channels</th><th class=\"num\">ISO/TS 18571</th><th class=\"num\">CORA</th>"
         "<th>worst channel (ISO)</th><th>measured, not simulated</th><th>not rated</th></tr>\n";
    for (std::size_t ti = 0; ti < c.tests.size(); ++ti) {
        const CrashTestComparison& t = c.tests[ti];
        std::string missing;
        for (std::size_t i = 0; i < t.missing_channels.size(); ++i)
            missing += (i ? ", " : "") + std::string("<code>") + htmlEscape(t.missing_channels[i]) + "</code>";
        const std::string unrated = unratedSummary(t);
        h += "<tr><td><a href=\"#test-" + std::to_string(ti) + "\">" + htmlEscape(t.test) + "</a></td><td class=\"num\">" +
             general(t.weight) + "</td><td class=\"num\">" + std::to_string(t.channels.size()) +
             "</td><td class=\"num " + gradeClass(t.iso_total) + "\">" + fixed(t.iso_total, 3) +
             "</td><td class=\"num " + gradeClass(t.cora_total) + "\">" + fixed(t.cora_total, 3) + "</td>" +
             worstChannelCell(t, ti) + "<td>" + (missing.empty() ? "&ndash;" : missing) + "</td><td>" +
             (unrated.empty() ? "&ndash;" : unrated) + "</td></tr>\n";
    }
    h += "</table>\n</div></header>\n<main>\n";
    h += criteriaSection(c);
    for (const ReportSection& sec : o.sections) h += extraSection(sec);
    if (!c.progress.empty()) h += progressSection(c.progress);

    // ---- where it fails
    h += "<h2 id=\"where-it-fails\">Where it fails</h2>\n<p class=\"note\">Every channel of every test, worst ISO/TS "
         "18571 rating first. Kind of error: the sub-score that costs the channel most (magnitude, phase or shape). "
         "Failure windows: where the simulation leaves the inner or the outer corridor around the measurement, and "
         "the phase of the event the largest deviation falls in.</p>\n";
    h += "<table class=\"list\"><tr><th class=\"num\">#</th><th>test</th><th>channel</th><th class=\"num\">ISO</th>"
         "<th class=\"num\">CORA</th><th>kind of error</th><th>failure windows (start&ndash;end, corridor, phase)</th>"
         "</tr>\n";
    const std::size_t shown = 10;  // the worst; the others folded, so the plots come soon
    for (std::size_t k = 0; k < ranking.size(); ++k) {
        if (k == shown)
            h += "</table>\n<details><summary>the other " + std::to_string(ranking.size() - shown) +
                 " channels</summary>\n<table class=\"list\">\n";
        const auto ti = static_cast<std::size_t>(ranking[k].first), ci = static_cast<std::size_t>(ranking[k].second);
        const CrashTestComparison& t = c.tests[ti];
        const ChannelComparison& ch = t.channels[ci];
        h += "<tr><td class=\"num\">" + std::to_string(k + 1) + "</td><td>" + htmlEscape(t.test) +
             "</td><td><a href=\"#" + channelId(ti, ci) + "\">" + htmlEscape(channelLabel(ch)) + "</a> <code>" +
             htmlEscape(ch.iso_code) + "</code></td><td class=\"num " + gradeClass(ch.iso.overall) + "\">" +
             fixed(ch.iso.overall, 3) + "</td><td class=\"num " + gradeClass(ch.cora.overall) + "\">" +
             fixed(ch.cora.overall, 3) + "</td><td>" + toString(ch.error_kind) + "</td><td>" + windowsList(ch) +
             "</td></tr>\n";
    }
    h += ranking.size() > shown ? "</table>\n</details>\n" : "</table>\n";

    // ---- per test, per channel (the worst rated first)
    std::string data = "{\"channels\":[", energy = "[";
    StateTable states;
    bool first = true;
    for (std::size_t ti = 0; ti < c.tests.size(); ++ti) {
        const CrashTestComparison& t = c.tests[ti];
        h += "<section class=\"test\" id=\"test-" + std::to_string(ti) + "\">\n<h2>Test " + htmlEscape(t.test) +
             "</h2>\n<p class=\"test-summary\">ISO/TS 18571 <span class=\"num " + gradeClass(t.iso_total) + "\">" +
             fixed(t.iso_total, 3) + "</span> (" + htmlEscape(gradeWord(t.iso_total)) + "), CORA <span class=\"num " +
             gradeClass(t.cora_total) + "\">" + fixed(t.cora_total, 3) + "</span>, weight " + general(t.weight) +
             ", " + std::to_string(t.channels.size()) + " channels";
        if (!t.missing_channels.empty()) {
            h += "; measured but not simulated:";
            for (const auto& m : t.missing_channels) h += " <code>" + htmlEscape(m) + "</code>";
        }
        h += ".</p>\n" + unratedSummary(t) + provenance(t) + qualityTable(t) + repeatsTable(t) + validationTable(t);
        std::vector<std::size_t> order(t.channels.size());
        for (std::size_t ci = 0; ci < order.size(); ++ci) order[ci] = ci;
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
            const double ra = t.channels[a].iso.overall, rb = t.channels[b].iso.overall;
            return (std::isfinite(ra) ? ra : 2.0) < (std::isfinite(rb) ? rb : 2.0);
        });
        for (const std::size_t ci : order) {
            const ChannelComparison& ch = t.channels[ci];
            const std::string id = channelId(ti, ci);
            h += "<article class=\"channel\" id=\"" + id + "\">\n<h3>" + htmlEscape(channelLabel(ch)) + " <code>" +
                 htmlEscape(ch.iso_code) + "</code> <span class=\"meta\">" +
                 (ch.unit.empty() ? std::string() : "[" + htmlEscape(io::displayUnit(ch.unit).unit) + "], ") +
                 (ch.cfc > 0 ? "CFC " + std::to_string(ch.cfc) : std::string("unfiltered")) + ", weight " +
                 general(ch.weight) + (ch.quantity.empty() ? "" : ", " + htmlEscape(ch.quantity)) +
                 "</span></h3>\n" + channelProvenance(ch);
            h += "<div class=\"row\"><div class=\"plot overlay\" id=\"plot-" + id + "\"></div>" + scoresTable(ch) +
                 "</div>\n";
            h += "<p class=\"key\">Bands around the measurement:<span class=\"swatch sw-inner-band\"></span>inner "
                 "corridor<span class=\"swatch sw-outer-band\"></span>outer corridor. Shaded time:<span "
                 "class=\"swatch sw-win-inner\"></span>outside the inner corridor<span class=\"swatch "
                 "sw-win-outer\"></span>outside the outer corridor.";
            if (ch.inner_half_width.empty() || ch.outer_half_width.empty())
                h += " (Corridor widths not given: drawn with the ISO/TS 18571 defaults, 0.05 and 0.5 of max|T|.)";
            if (!ch.sim_references.empty()) {
                h += " Dashed, for comparison (not rated):";
                for (std::size_t r = 0; r < ch.sim_references.size(); ++r)
                    h += (r ? ", " : " ") + htmlEscape(ch.sim_references[r].first);
                h += ".";
            }
            h += "</p>\n<h4>Failure windows</h4>" + windowsList(ch) + "\n";
            h += "<div class=\"residuals\"><h4>Residual against the model&rsquo;s state</h4>";
            if (ch.residuals.empty()) {
                h += "<p class=\"note\">No state residuals for this channel.</p>";
            } else {
                h += "<p class=\"note\">" + std::string(kResidualNote) + "</p><div class=\"grid\">";
                for (std::size_t r = 0; r < ch.residuals.size(); ++r) {
                    const StateResidual& sr = ch.residuals[r];
                    const std::string state_unit = io::displayUnit(sr.state_unit).unit;
                    h += "<figure><div class=\"plot residual\" id=\"plot-" + id + "-r" + std::to_string(r) +
                         "\"></div><figcaption>" + htmlEscape(channelLabel(ch)) + " residual against <code>" +
                         htmlEscape(sr.state_quantity) + "</code>" +
                         (state_unit.empty() ? "" : " [" + htmlEscape(state_unit) + "]") +
                         "</figcaption></figure>";
                }
                h += "</div>";
            }
            h += "</div>\n</article>\n";
            if (!first) data += ',';
            first = false;
            data += channelJson(t, ch, ti, ci, states);
        }
        h += energySection(t.energy, ti) + "</section>\n";
        energy += (ti ? "," : "") + energyJson(t.energy, ti);
    }
    data += "],\"states\":" + states.json() + ",\"energy\":" + energy + "],\"progress\":" +
            progressJson(c.progress) + "}";

    h += "<footer>Written by libthorlx. Plots: " + htmlEscape(plotly_credit) +
         ", inlined; the page needs no network.</footer>\n</main>\n";
    h += "<script type=\"application/octet-stream\" id=\"plotly-js\" data-encoding=\"gzip+base64\">" +
         plotly_packed + "</script>\n";
    h += "<script type=\"application/octet-stream\" id=\"report-data\" data-encoding=\"gzip+base64\">" +
         io::gzipBase64(data) + "</script>\n";
    h += "<script>" + std::string(kDrawScript) + "</script>\n</body>\n</html>\n";
    return h;
}

}  // namespace

void writeHtmlReport(const Comparison& c, const std::string& path, const HtmlReportOptions& o) {
    if (path.empty()) throw Error("writeHtmlReport: empty output path");
    checkComparison(c);
    checkSections(o.sections);
    const Plotly plotly = readPlotly();
    const std::string version = plotlyVersion(plotly.js);
    const std::string credit = "plotly.js" + (version.empty() ? "" : " " + version) + " (MIT licence; " +
                               std::filesystem::path(plotly.source.path).filename().string() + ", " +
                               plotly.source.origin + ")";
    io::writeFileAtomically(path, buildPage(c, o, io::gzipBase64(plotly.js), credit), "HTML report");
}

}  // namespace thorlx::compare
