// Tests of the HTML comparison report: the page itself (escaping, no external
// URLs, rounding, atomic writes, the plotly.js lookup and its errors) and the
// page in a real headless browser (Debian's chromium): plotly must render one
// plot per channel and per residual (and one for the progress, if any), with
// no script error, and a screenshot is kept in the build tree as an artefact.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "thorlx/compare/comparison.h"
#include "thorlx/compare/html_report.h"
#include "thorlx/error.h"
#include "thorlx/io/gzip_base64.h"
#include "thorlx/signal/iso18571.h"
#include "thorlx/signal/metrics.h"

#ifndef THORLX_ARTIFACT_DIR
#error "THORLX_ARTIFACT_DIR must be defined by tests/compare/tests.cmake"
#endif

namespace fs = std::filesystem;
using namespace thorlx::compare;

namespace {

const char* const kChromium = "/usr/bin/chromium";
const double kPi = 3.14159265358979323846;

// Hostile strings: every report string must come out escaped.
const std::string kTestName = "heel<1> & \"A\" 'B'";
const std::string kChannelName = "Tibia Fz <lower> & \"quoted\" 'x'";

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::size_t count(const std::string& hay, const std::string& needle) {
    std::size_t n = 0;
    for (auto p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + needle.size())) ++n;
    return n;
}

/// A fresh empty folder under the system temp folder.
fs::path freshDir(const std::string& stem) {
    std::string templ = (fs::temp_directory_path() / (stem + "-XXXXXX")).string();
    std::vector<char> buf(templ.begin(), templ.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + templ);
    return fs::path(buf.data());
}

/// Sets an environment variable for the scope of the object.
struct EnvGuard {
    std::string name;
    bool had = false;
    std::string old;
    EnvGuard(const std::string& n, const std::string& value) : name(n) {
        if (const char* v = std::getenv(n.c_str())) {
            had = true;
            old = v;
        }
        ::setenv(n.c_str(), value.c_str(), 1);
    }
    ~EnvGuard() {
        if (had) ::setenv(name.c_str(), old.c_str(), 1);
        else ::unsetenv(name.c_str());
    }
};

/// Contiguous runs where |sim - test| > half_width, as failure windows.
void addWindows(ChannelComparison& ch, double half_width, Corridor corridor) {
    const std::size_t n = ch.test.size();
    std::size_t i = 0;
    while (i < n) {
        if (std::fabs(ch.sim[i] - ch.test[i]) <= half_width) {
            ++i;
            continue;
        }
        std::size_t j = i, worst = i;
        while (j < n && std::fabs(ch.sim[j] - ch.test[j]) > half_width) {
            if (std::fabs(ch.sim[j] - ch.test[j]) > std::fabs(ch.sim[worst] - ch.test[worst])) worst = j;
            ++j;
        }
        FailureWindow w;
        w.corridor = corridor;
        w.t_start = ch.t0 + static_cast<double>(i) * ch.dt;
        w.t_end = ch.t0 + static_cast<double>(j - 1) * ch.dt;
        w.phase = ch.phases.empty() ? EventPhase::Loading : ch.phases[worst];
        w.max_deviation = std::fabs(ch.sim[worst] - ch.test[worst]);
        ch.windows.push_back(w);
        i = j;
    }
}

/// A half-sine pulse from 10 to 70 ms of amplitude @p amp on 1200 samples at
/// 10 kHz; the simulation is @p scale times it, @p shift_ms later, plus a bump
/// of @p bump (fraction of amp) from 30 to 40 ms: a known failure window.
ChannelComparison makeChannel(const std::string& name, const std::string& code, const std::string& unit, double amp,
                              double scale, double shift_ms, double bump) {
    ChannelComparison ch;
    ch.name = name;
    ch.iso_code = code;
    ch.sim_code = code;
    ch.unit = unit;
    ch.quantity = "synthetic";
    ch.cfc = 600;
    ch.test_filtered = true;
    ch.t0 = 0;
    ch.dt = 1e-4;
    const std::size_t n = 1200;
    auto pulse = [](double t_ms) { return (t_ms > 10 && t_ms < 70) ? std::sin(kPi * (t_ms - 10) / 60.0) : 0.0; };
    for (std::size_t i = 0; i < n; ++i) {
        const double t_ms = static_cast<double>(i) * 0.1;
        ch.test.push_back(amp * pulse(t_ms));
        double s = scale * amp * pulse(t_ms - shift_ms);
        if (t_ms >= 30 && t_ms <= 40) s += bump * amp * std::sin(kPi * (t_ms - 30) / 10.0);
        ch.sim.push_back(s);
        EventPhase ph = EventPhase::PreImpact;
        if (t_ms >= 70) ph = EventPhase::Rebound;
        else if (t_ms >= 10) ph = pulse(t_ms) > 0.9 ? EventPhase::Peak : (t_ms < 40 ? EventPhase::Loading
                                                                                  : EventPhase::Unloading);
        ch.phases.push_back(ph);
    }
    double m = 0;
    for (double x : ch.test) m = std::max(m, std::fabs(x));
    ch.inner_half_width.assign(n, 0.05 * m);
    ch.outer_half_width.assign(n, 0.5 * m);
    ch.iso = thorlx::signal::rateIso18571(ch.test, ch.sim);
    ch.cora = thorlx::signal::rateCora(ch.test, ch.sim);
    ch.peak_error = thorlx::signal::peakError(ch.test, ch.sim);
    ch.time_of_peak_error = thorlx::signal::timeOfPeakError(ch.test, ch.sim, ch.dt);
    ch.nrmse = thorlx::signal::nrmse(ch.test, ch.sim);
    addWindows(ch, 0.05 * m, Corridor::Inner);
    addWindows(ch, 0.5 * m, Corridor::Outer);
    ch.error_kind = bump > 0 ? ErrorKind::Shape : (shift_ms != 0 ? ErrorKind::Phase : ErrorKind::Magnitude);
    return ch;
}

/// A state that opens a loop against the channel's residual (sim - test, as
/// residuals.h makes it): an angle or a rate over the event.
StateResidual loopResidual(const ChannelComparison& ch, const std::string& quantity, const std::string& unit,
                           bool velocity) {
    StateResidual r;
    r.state_quantity = quantity;
    r.state_unit = unit;
    for (std::size_t i = 0; i < ch.test.size(); ++i) {
        const double t_ms = static_cast<double>(i) * 0.1;
        const double u = (t_ms > 10 && t_ms < 70) ? kPi * (t_ms - 10) / 60.0 : 0.0;
        const bool in = t_ms > 10 && t_ms < 70;
        const double angle = in ? 20 * std::sin(u) : 0.0;
        const double rate = in ? 20 * std::cos(u) * kPi / 0.06 : 0.0;
        r.state.push_back(velocity ? rate : angle);
        r.residual.push_back(ch.sim[i] - ch.test[i]);
    }
    return r;
}

/// A plausible energy ledger over @p n samples: impact energy 50 J passing
/// from kinetic to stored and dissipated, a balance error of 1e-4 J.
EnergyCurves makeEnergy(std::size_t n) {
    EnergyCurves e;
    e.dt = 1e-4;
    for (std::size_t i = 0; i < n; ++i) {
        const double s = static_cast<double>(i) / static_cast<double>(n);
        e.kinetic.push_back(50 * (1 - s) * (1 - s));
        e.stored.push_back(50 * s * (1 - s));
        e.dissipated.push_back(50 * s);
        e.external_work.push_back(0);
        e.balance_error.push_back(1e-4 * std::sin(10 * s));
    }
    return e;
}

/// Two tests: the first (hostile name) with a channel that leaves the outer
/// corridor and has two residual plots (a loop), and a late channel with one;
/// the second with one good channel, no residuals and no energy ledger.
Comparison makeComparison() {
    Comparison c;
    CrashTestComparison a;
    a.test = kTestName;
    a.measurement = "data/measurements/heel1/heel1.mme";
    a.simulation = "data/scenarios/heel1.json";
    a.time_zero_method = "onset";
    a.onset_channel = "11TIBILELOFOZB";
    a.test_onset = 0.0123;
    a.sim_onset = 0.0101;
    a.time_shift = 0.0022;
    a.missing_channels = {"11ACTBLE00FOXB"};
    ChannelComparison f = makeChannel(kChannelName, "11TIBILELOFOZB", "N", -3500, 1.0, 0.0, 0.8);
    f.residuals.push_back(loopResidual(f, "ankle_dorsi.angle", "deg", false));
    f.residuals.push_back(loopResidual(f, "ankle_dorsi.rate", "deg/s", true));
    ChannelComparison m = makeChannel("Lower tibia My", "11TIBILELOMOYB", "N·m", 110, 1.1, 3.0, 0.0);
    m.residuals.push_back(loopResidual(m, "achilles.stretch", "mm", false));
    a.channels = {f, m};
    a.energy = makeEnergy(f.test.size());
    a.iso_total = (f.iso.overall + m.iso.overall) / 2;
    a.cora_total = (f.cora.overall + m.cora.overall) / 2;
    CrashTestComparison b;
    b.test = "ball1";
    ChannelComparison g = makeChannel("Impactor acceleration", "S0SLED000000ACXD", "m/s²", -700, 1.02, 0.0, 0.0);
    b.channels = {g};
    b.iso_total = g.iso.overall;
    b.cora_total = g.cora.overall;
    b.unrated_channels = {"11FOOTLE00ACXA: zero everywhere"};
    c.tests = {a, b};
    c.iso_total = (a.iso_total + b.iso_total) / 2;
    c.cora_total = (a.cora_total + b.cora_total) / 2;
    c.ranking = {{0, 0}, {0, 1}, {1, 0}};
    std::sort(c.ranking.begin(), c.ranking.end(), [&](auto x, auto y) {
        return c.tests[x.first].channels[x.second].iso.overall < c.tests[y.first].channels[y.second].iso.overall;
    });
    return c;
}

const int kExpectedPlots = 3 /* overlays */ + 3 /* residuals */ + 1 /* energy */;

// Hostile label: the reference's legend entry must come out escaped too.
const std::string kRefLabel = "before <calibration> & 'x'";

/// makeComparison() with a reference simulation on two channels (the first
/// with two, one of them hostile) and three progress points (one unlabelled).
Comparison makeComparisonWithReferencesAndProgress() {
    Comparison c = makeComparison();
    ChannelComparison& f = c.tests[0].channels[0];
    std::vector<double> before = f.sim, other = f.sim;
    for (double& x : before) x *= 0.8;
    for (double& x : other) x *= 1.15;
    f.sim_references.emplace_back(kRefLabel, before);
    f.sim_references.emplace_back("start values", other);
    ChannelComparison& g = c.tests[1].channels[0];
    std::vector<double> gb = g.sim;
    for (double& x : gb) x *= 0.9;
    g.sim_references.emplace_back("before calibration", gb);
    c.progress = {{0, "iteration 0", 1234.5, 0.5123, 0.0},
                  {1, "iteration 1", 87.25, 0.6789, 12.5},
                  {2, "", 3.0e-2, 0.8642, 25.0}};
    return c;
}

const int kExpectedPlotsWithProgress = kExpectedPlots + 1 /* progress */;

const std::string kLibraryOpen = "<script type=\"application/octet-stream\" id=\"plotly-js\" data-encoding=\"gzip+base64\">";

const std::string kDataOpen = "<script type=\"application/octet-stream\" id=\"report-data\" data-encoding=\"gzip+base64\">";

/// The page as a reader of its source checks it: without the inlined plotly.js,
/// and with the data block unpacked (as <script type="application/json" id="report-data">).
std::string readable(const std::string& html) {
    std::string page = html;
    if (const auto a = page.find(kLibraryOpen); a != std::string::npos) {
        const auto b = page.find("</script>", a);
        page = page.substr(0, a) + page.substr(b == std::string::npos ? page.size() : b);
    }
    if (const auto a = page.find(kDataOpen); a != std::string::npos) {
        const auto b = page.find("</script>", a);
        const std::string data = thorlx::io::gunzipBase64(page.substr(a + kDataOpen.size(), b - a - kDataOpen.size()));
        page = page.substr(0, a) + "<script type=\"application/json\" id=\"report-data\">" + data + page.substr(b);
    }
    return page;
}

/// The inlined plotly.js, unpacked (empty if the page has none).
std::string inlinedLibrary(const std::string& html) {
    const auto a = html.find(kLibraryOpen);
    if (a == std::string::npos) return "";
    const auto b = html.find("</script>", a);
    return thorlx::io::gunzipBase64(html.substr(a + kLibraryOpen.size(), b - a - kLibraryOpen.size()));
}

/// The DOM without the contents of script and style elements (the inlined
/// library and the page's own code), i.e. what the page shows.
std::string withoutScriptsAndStyles(const std::string& dom) {
    std::string out;
    std::size_t pos = 0;
    // (std::regex on megabytes recurses too deeply: scan by hand.)
    while (pos < dom.size()) {
        const auto a = dom.find('<', pos);
        if (a == std::string::npos) break;
        std::string close;
        if (dom.compare(a, 7, "<script") == 0) close = "</script>";
        else if (dom.compare(a, 6, "<style") == 0) close = "</style>";
        if (close.empty()) {
            out.append(dom, pos, a + 1 - pos);
            pos = a + 1;
            continue;
        }
        out.append(dom, pos, a - pos);
        const auto b = dom.find(close, a);
        pos = b == std::string::npos ? dom.size() : b + close.size();
    }
    if (pos < dom.size()) out.append(dom, pos, std::string::npos);
    return out;
}

struct BrowserRun {
    int status = -1;
    std::string out, err;
};

/// Runs chromium headless on @p html with @p extra flags (time bounded),
/// with a fresh profile folder.
BrowserRun runChromium(const fs::path& html, const std::string& extra) {
    const fs::path profile = freshDir("thorlx-chromium-profile");
    const fs::path out = profile.string() + ".out", err = profile.string() + ".err";
    // The virtual time budget lets the page unpack plotly.js (a promise) before the dump.
    const std::string cmd = std::string("timeout -k 5 60 ") + kChromium +
                            " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                            " --virtual-time-budget=20000"
                            " --disable-background-networking --disable-component-update --disable-sync"
                            " --user-data-dir='" + profile.string() + "' " + extra + " 'file://" +
                            fs::absolute(html).string() + "' >'" + out.string() + "' 2>'" + err.string() + "'";
    const int rc = std::system(cmd.c_str());
    BrowserRun r;
    r.status = (rc != -1 && WIFEXITED(rc)) ? WEXITSTATUS(rc) : -1;
    r.out = readFile(out);
    r.err = readFile(err);
    std::error_code ec;
    fs::remove_all(profile, ec);
    fs::remove(out, ec);
    fs::remove(err, ec);
    return r;
}

}  // namespace

TEST(HtmlReport, EscapesEveryString) {
    const fs::path dir = freshDir("thorlx-html");
    const fs::path file = dir / "report.html";
    HtmlReportOptions o;
    o.title = "Report <b>&</b> \"t\" 'q'";
    writeHtmlReport(makeComparison(), file.string(), o);
    const std::string page = readable(readFile(file));
    // HTML text: escaped.
    EXPECT_NE(page.find("heel&lt;1&gt; &amp; &quot;A&quot; &#39;B&#39;"), std::string::npos);
    EXPECT_NE(page.find("Tibia Fz &lt;lower&gt; &amp; &quot;quoted&quot; &#39;x&#39;"), std::string::npos);
    EXPECT_NE(page.find("<title>Report &lt;b&gt;&amp;&lt;/b&gt; &quot;t&quot; &#39;q&#39;</title>"), std::string::npos);
    // Raw forms nowhere (not in HTML, not in the JSON block).
    EXPECT_EQ(page.find("<lower>"), std::string::npos);
    EXPECT_EQ(page.find("heel<1>"), std::string::npos);
    EXPECT_EQ(page.find("<b>&</b>"), std::string::npos);
    // JSON: <, >, & as \u escapes, quotes backslashed.
    EXPECT_NE(page.find("Tibia Fz \\u003clower\\u003e \\u0026 \\\"quoted\\\" 'x'"), std::string::npos);
    // Exactly the three scripts the report writes: the error handler, plotly, the drawing code, plus the data.
    EXPECT_EQ(count(readFile(file), "<script"), 4u);
    fs::remove_all(dir);
}

TEST(HtmlReport, HasNoExternalUrls) {
    const fs::path dir = freshDir("thorlx-html");
    const fs::path file = dir / "report.html";
    writeHtmlReport(makeComparison(), file.string());
    const std::string full = readFile(file);
    const std::string page = readable(full);
    ASSERT_LT(page.size(), full.size()) << "the plotly.js script element was not found";
    EXPECT_EQ(page.find("http://"), std::string::npos);
    EXPECT_EQ(page.find("https://"), std::string::npos);
    EXPECT_EQ(page.find("<link"), std::string::npos);
    EXPECT_EQ(page.find("@import"), std::string::npos);
    EXPECT_EQ(page.find("url("), std::string::npos);
    // Every src= and href= attribute of the whole page (library included)
    // points inside the page.
    const std::regex attr(R"((?:src|href)\s*=\s*["']?([^"'\s>]*))", std::regex::icase);
    std::size_t n_links = 0;
    for (std::sregex_iterator it(page.begin(), page.end(), attr), end; it != end; ++it) {
        ++n_links;
        const std::string v = (*it)[1].str();
        EXPECT_TRUE(!v.empty() && v[0] == '#') << "attribute points outside the page: " << it->str();
    }
    EXPECT_GT(n_links, 3u);  // the tables link to the channel sections
    const std::regex script_src(R"(<script[^>]*\ssrc\s*=)", std::regex::icase);
    EXPECT_FALSE(std::regex_search(full, script_src));
    fs::remove_all(dir);
}

TEST(HtmlReport, RoundsCurvesToFiveDigitsOfTheirPeakAndKeepsEverySample) {
    Comparison c = makeComparison();
    ChannelComparison& ch = c.tests[1].channels[0];  // peak |meas| about 700: a step of 0.01
    ch.test[5] = 0.123456789;
    ch.sim[5] = -98765.4321;                          // peak |sim| 98765: a step of 1
    ch.sim[6] = 0.4;
    const fs::path dir = freshDir("thorlx-html");
    const fs::path file = dir / "report.html";
    writeHtmlReport(c, file.string());
    const std::string page = readable(readFile(file));
    EXPECT_NE(page.find(",0.12,"), std::string::npos);
    EXPECT_EQ(page.find("0.123"), std::string::npos);
    EXPECT_NE(page.find(",-98765,0,"), std::string::npos);  // 0.4 on a step of 1; no "-0"
    EXPECT_EQ(page.find("-98765.4"), std::string::npos);
    // No decimation: the data block holds every sample (1200 per curve).
    const auto a = page.find("<script type=\"application/json\" id=\"report-data\">");
    ASSERT_NE(a, std::string::npos);
    const auto meas = page.find("\"meas\":[", a);
    ASSERT_NE(meas, std::string::npos);
    const auto close = page.find(']', meas);
    const std::string arr = page.substr(meas, close - meas);
    EXPECT_EQ(count(arr, ",") + 1, 1200u);
    fs::remove_all(dir);
}

TEST(HtmlReport, ShowsTotalsRankingAndWindows) {
    const Comparison c = makeComparison();
    const fs::path dir = freshDir("thorlx-html");
    const fs::path file = dir / "report.html";
    writeHtmlReport(c, file.string());
    const std::string page = readable(readFile(file));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", c.iso_total);
    EXPECT_NE(page.find(buf), std::string::npos);
    std::snprintf(buf, sizeof buf, "%.3f", c.cora_total);
    EXPECT_NE(page.find(buf), std::string::npos);
    // The known bump: an outer window around 31.x-38.x ms in the unloading/loading phase.
    const ChannelComparison& f = c.tests[0].channels[0];
    bool found = false;
    for (const auto& w : f.windows) {
        if (w.corridor != Corridor::Outer) continue;
        found = true;
        std::snprintf(buf, sizeof buf, "%.1f&ndash;%.1f ms", w.t_start * 1e3, w.t_end * 1e3);
        EXPECT_NE(page.find(std::string("win-outer\">outer</span> ") + buf), std::string::npos) << buf;
    }
    EXPECT_TRUE(found) << "the synthetic channel should leave the outer corridor";
    // The ranking table lists the worst channel first.
    const auto fails = page.find("id=\"where-it-fails\"");
    ASSERT_NE(fails, std::string::npos);
    const auto first_row = page.find("<td class=\"num\">1</td>", fails);
    ASSERT_NE(first_row, std::string::npos);
    const auto& worst = c.tests[c.ranking[0].first].channels[c.ranking[0].second];
    EXPECT_LT(page.find(worst.iso_code, first_row), page.find("<td class=\"num\">2</td>", fails));
    EXPECT_NE(page.find("11ACTBLE00FOXB"), std::string::npos);  // missing channel reported
    EXPECT_NE(page.find("loop that opens between loading and unloading"), std::string::npos);
    fs::remove_all(dir);
}

TEST(HtmlReport, MissingPlotlyIsAnErrorNamingPathAndPackage) {
    const fs::path dir = freshDir("thorlx-html");
    const fs::path file = dir / "report.html";
    const std::string missing = (dir / "no-such-dir" / "plotly.min.js").string();
    EnvGuard env("THORLX_PLOTLY_JS", missing);
    try {
        writeHtmlReport(makeComparison(), file.string());
        FAIL() << "expected thorlx::Error";
    } catch (const thorlx::Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(missing), std::string::npos) << what;
        EXPECT_NE(what.find("python3-plotly"), std::string::npos) << what;
        EXPECT_NE(what.find("THORLX_PLOTLY_JS"), std::string::npos) << what;
    }
    EXPECT_FALSE(fs::exists(file));
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST(HtmlReport, ShowsCurvesAndStatesInDisplayUnits) {
    Comparison c = makeComparison();
    ChannelComparison& m = c.tests[0].channels[1];
    // An angle channel (peak 1.1 rad = 63 deg: a step of 0.001 deg) against a
    // length state (peak 0.02 m = 20 mm: a step of 0.001 mm).
    m.unit = "rad";
    for (auto* v : {&m.test, &m.sim}) for (double& x : *v) x /= 100;
    m.test[10] = 0.5;  // 28.648 deg
    m.residuals[0].state_unit = "m";
    for (double& x : m.residuals[0].state) x /= 1000;
    m.residuals[0].state[10] = 0.0123;  // 12.3 mm
    const fs::path dir = freshDir("thorlx-html");
    const fs::path file = dir / "report.html";
    writeHtmlReport(c, file.string());
    const std::string page = readable(readFile(file));
    EXPECT_NE(page.find("\"code\":\"11TIBILELOMOYB\",\"test\":"), std::string::npos);
    EXPECT_NE(page.find("\"unit\":\"deg\""), std::string::npos);
    EXPECT_EQ(page.find("\"unit\":\"rad\""), std::string::npos);
    EXPECT_NE(page.find(",28.648,"), std::string::npos) << "0.5 rad in deg";
    EXPECT_NE(page.find("{\"quantity\":\"achilles.stretch\",\"unit\":\"mm\",\"x\":["), std::string::npos);
    EXPECT_NE(page.find(",12.3,"), std::string::npos) << "0.0123 m in mm";
    EXPECT_NE(page.find("<code>achilles.stretch</code> [mm]"), std::string::npos);
    fs::remove_all(dir);
}

TEST(HtmlReport, SharesAStateBetweenChannelsAndShowsTheEnergyBalance) {
    Comparison c = makeComparison();
    // Two channels of one test explained by one state: written once.
    ChannelComparison& m = c.tests[0].channels[1];
    m.residuals[0] = c.tests[0].channels[0].residuals[0];
    const fs::path dir = freshDir("thorlx-html");
    const fs::path file = dir / "report.html";
    writeHtmlReport(c, file.string());
    const std::string page = readable(readFile(file));
    EXPECT_EQ(count(page, "{\"quantity\":\"ankle_dorsi.angle\""), 1u);
    EXPECT_EQ(count(page, "{\"quantity\":"), 2u);  // angle and rate
    // The energy plot for the test with a ledger, its caption with the peak error; none for the other.
    EXPECT_NE(page.find("id=\"plot-energy-0\""), std::string::npos);
    EXPECT_EQ(page.find("id=\"plot-energy-1\""), std::string::npos);
    EXPECT_NE(page.find("peaks at 0.0001 J"), std::string::npos);
    EXPECT_NE(page.find("\"energy\":[{\"id\":\"energy-0\""), std::string::npos);
    EXPECT_NE(page.find("},null],\"progress\""), std::string::npos);
    fs::remove_all(dir);
}

TEST(HtmlReport, InlinesPlotlyOnceGzippedAndUnpackedItIsTheFile) {
    const fs::path dir = freshDir("thorlx-html");
    const fs::path fake = dir / "fake-plotly.js";
    const std::string js = "/* fake plotly for the test */ var s = \"</script><b>x</b>\", t = '<!-- c'; "
                           "window.Plotly = { newPlot: function () {} };\n";
    {
        std::ofstream out(fake);
        out << js;
    }
    EnvGuard env("THORLX_PLOTLY_JS", fake.string());
    const fs::path file = dir / "report.html";
    writeHtmlReport(makeComparison(), file.string());
    const std::string page = readFile(file);
    EXPECT_EQ(inlinedLibrary(page), js);
    EXPECT_EQ(count(page, kLibraryOpen), 1u);
    EXPECT_EQ(page.find("fake plotly for the test"), std::string::npos);  // only packed
    EXPECT_EQ(count(page, "</script>"), 4u);
    fs::remove_all(dir);
}

TEST(HtmlReport, WritesAtomically) {
    const fs::path dir = freshDir("thorlx-html");
    const fs::path file = dir / "report.html";
    {
        std::ofstream old(file);
        old << "old report";
    }
    writeHtmlReport(makeComparison(), file.string());
    EXPECT_EQ(readFile(file).rfind("<!DOCTYPE html>", 0), 0u);
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    EXPECT_EQ(n, 1u) << "a temporary file was left behind";
    // A folder that does not exist: an error naming the path, nothing written.
    const fs::path bad = dir / "missing-folder" / "report.html";
    try {
        writeHtmlReport(makeComparison(), bad.string());
        FAIL() << "expected thorlx::Error";
    } catch (const thorlx::Error& e) {
        EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / "missing-folder"));
    fs::remove_all(dir);
}

TEST(HtmlReport, InconsistentComparisonIsAnError) {
    Comparison c = makeComparison();
    c.tests[1].channels[0].sim.pop_back();
    try {
        writeHtmlReport(c, (fs::temp_directory_path() / "thorlx-never-written.html").string());
        FAIL() << "expected thorlx::Error";
    } catch (const thorlx::Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("ball1"), std::string::npos) << what;
        EXPECT_NE(what.find("S0SLED000000ACXD"), std::string::npos) << what;
        EXPECT_NE(what.find("1199"), std::string::npos) << what;
    }
    c = makeComparison();
    c.ranking.push_back({5, 0});
    EXPECT_THROW(writeHtmlReport(c, (fs::temp_directory_path() / "thorlx-never-written.html").string()),
                 thorlx::Error);
}

TEST(HtmlReport, ShowsReferencesAndProgress) {
    const Comparison c = makeComparisonWithReferencesAndProgress();
    const fs::path dir = freshDir("thorlx-html");
    const fs::path file = dir / "report.html";
    writeHtmlReport(c, file.string());
    const std::string page = readable(readFile(file));
    // The reference curves go into the data block, one per reference, labelled (escaped).
    EXPECT_EQ(count(page, "\"refs\":["), 3u);  // one list per channel
    EXPECT_NE(page.find("{\"label\":\"before \\u003ccalibration\\u003e \\u0026 'x'\",\"y\":["), std::string::npos);
    EXPECT_NE(page.find("{\"label\":\"start values\",\"y\":["), std::string::npos);
    EXPECT_NE(page.find("{\"label\":\"before calibration\",\"y\":["), std::string::npos);
    EXPECT_EQ(page.find("<calibration>"), std::string::npos);
    // ... and are named in the key below their overlay.
    EXPECT_NE(page.find("Dashed, for comparison (not rated): before &lt;calibration&gt; &amp; &#39;x&#39;, start values."),
              std::string::npos);
    EXPECT_NE(page.find("Dashed, for comparison (not rated): before calibration."), std::string::npos);
    // The progress section comes before "where it fails", with its plot and one row a point.
    const auto prog = page.find("<h2>Progress</h2>");
    ASSERT_NE(prog, std::string::npos);
    EXPECT_LT(prog, page.find("id=\"where-it-fails\""));
    EXPECT_NE(page.find("id=\"plot-progress\""), std::string::npos);
    EXPECT_NE(page.find("<td>iteration 1</td><td class=\"num grade-fair\">0.6789</td><td class=\"num\">87.25</td>"),
              std::string::npos);
    EXPECT_NE(page.find("<td class=\"num\">2</td><td>&ndash;</td>"), std::string::npos);  // unlabelled point
    EXPECT_NE(page.find("\"progress\":[{\"step\":0,\"label\":\"iteration 0\",\"cost\":1234.5,\"iso\":0.5123"),
              std::string::npos);
    // Without progress points: no section, and an empty list in the data.
    writeHtmlReport(makeComparison(), file.string());
    const std::string plain = readable(readFile(file));
    EXPECT_EQ(plain.find("<h2>Progress</h2>"), std::string::npos);
    EXPECT_EQ(plain.find("plot-progress\""), std::string::npos);
    EXPECT_NE(plain.find("\"progress\":[]"), std::string::npos);
    EXPECT_EQ(plain.find("Dashed, for comparison"), std::string::npos);
    fs::remove_all(dir);
}

TEST(HtmlReport, ReferenceOfWrongLengthIsAnError) {
    Comparison c = makeComparisonWithReferencesAndProgress();
    c.tests[1].channels[0].sim_references[0].second.resize(1000);
    const fs::path never = fs::temp_directory_path() / "thorlx-never-written.html";
    try {
        writeHtmlReport(c, never.string());
        FAIL() << "expected thorlx::Error";
    } catch (const thorlx::Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("ball1"), std::string::npos) << what;
        EXPECT_NE(what.find("S0SLED000000ACXD"), std::string::npos) << what;
        EXPECT_NE(what.find("before calibration"), std::string::npos) << what;
        EXPECT_NE(what.find("1000"), std::string::npos) << what;
        EXPECT_NE(what.find("1200"), std::string::npos) << what;
    }
    EXPECT_FALSE(fs::exists(never));
}

TEST(HtmlReportBrowser, PlotlyRendersEveryPlotAndScreenshotIsKept) {
    ASSERT_EQ(::access(kChromium, X_OK), 0)
        << kChromium << " not found: the report is tested in Debian's chromium; run bash scripts/install_deps.sh";
    const fs::path artifacts = THORLX_ARTIFACT_DIR;
    fs::create_directories(artifacts);
    const fs::path html = artifacts / "compare_report.html";
    const fs::path png = artifacts / "compare_report.png";
    writeHtmlReport(makeComparison(), html.string(), HtmlReportOptions{"libthorlx comparison (browser test)"});

    const BrowserRun dom = runChromium(html, "--dump-dom");
    ASSERT_EQ(dom.status, 0) << "chromium --dump-dom failed (124: timed out):\n" << dom.err;
    ASSERT_GT(dom.out.size(), 1000u) << "empty DOM; chromium said:\n" << dom.err;
    const std::string d = withoutScriptsAndStyles(dom.out);
    EXPECT_NE(d.find("<div id=\"script-errors\" hidden=\"\"></div>"), std::string::npos)
        << "the page reported a script error:\n" << d.substr(0, 4000);
    EXPECT_EQ(d.find("Error"), std::string::npos) << "the page reported a script error";
    EXPECT_NE(d.find("data-plots-drawn=\"" + std::to_string(kExpectedPlots) + "\""), std::string::npos)
        << "not every plot was drawn";
    EXPECT_EQ(count(d, "data-drawn=\"1\""), static_cast<std::size_t>(kExpectedPlots));
    EXPECT_EQ(count(d, " js-plotly-plot\""), static_cast<std::size_t>(kExpectedPlots));
    EXPECT_GE(count(d, "class=\"main-svg\""), static_cast<std::size_t>(kExpectedPlots));
    EXPECT_NE(d.find("id=\"plot-energy-0\" data-drawn=\"1\""), std::string::npos) << "no energy plot drawn";
    // Corridor bands (plotly's fills) in every overlay: outer and inner.
    EXPECT_GE(count(d, "class=\"js-fill\""), 2u * 3u);
    // The hostile strings arrive as text, not markup.
    EXPECT_NE(d.find("Tibia Fz &lt;lower&gt; &amp;"), std::string::npos);
    EXPECT_EQ(d.find("<lower>"), std::string::npos);

    std::error_code ec;
    fs::remove(png, ec);
    const BrowserRun shot = runChromium(html, "--screenshot='" + png.string() + "' --window-size=1400,2400");
    ASSERT_EQ(shot.status, 0) << "chromium --screenshot failed (124: timed out):\n" << shot.err;
    ASSERT_TRUE(fs::exists(png)) << "no screenshot written; chromium said:\n" << shot.err;
    EXPECT_GT(fs::file_size(png), 20000u);
    const std::string head = readFile(png).substr(0, 8);
    EXPECT_EQ(head, std::string("\x89PNG\r\n\x1a\n", 8));
    std::cout << "screenshot: " << png.string() << "\n";
}

TEST(HtmlReportBrowser, ReferencesAndProgressRenderWithoutErrors) {
    ASSERT_EQ(::access(kChromium, X_OK), 0)
        << kChromium << " not found: the report is tested in Debian's chromium; run bash scripts/install_deps.sh";
    const fs::path artifacts = THORLX_ARTIFACT_DIR;
    fs::create_directories(artifacts);
    const fs::path html = artifacts / "compare_report_progress.html";
    const fs::path png = artifacts / "compare_report_progress.png";
    writeHtmlReport(makeComparisonWithReferencesAndProgress(), html.string(),
                    HtmlReportOptions{"libthorlx comparison (references and progress)"});

    const BrowserRun dom = runChromium(html, "--dump-dom");
    ASSERT_EQ(dom.status, 0) << "chromium --dump-dom failed (124: timed out):\n" << dom.err;
    ASSERT_GT(dom.out.size(), 1000u) << "empty DOM; chromium said:\n" << dom.err;
    const std::string d = withoutScriptsAndStyles(dom.out);
    EXPECT_NE(d.find("<div id=\"script-errors\" hidden=\"\"></div>"), std::string::npos)
        << "the page reported a script error:\n" << d.substr(0, 4000);
    EXPECT_EQ(d.find("Error"), std::string::npos) << "the page reported a script error";
    EXPECT_NE(d.find("data-plots-drawn=\"" + std::to_string(kExpectedPlotsWithProgress) + "\""), std::string::npos)
        << "not every plot was drawn";
    EXPECT_EQ(count(d, "data-drawn=\"1\""), static_cast<std::size_t>(kExpectedPlotsWithProgress));
    EXPECT_EQ(count(d, " js-plotly-plot\""), static_cast<std::size_t>(kExpectedPlotsWithProgress));
    // The progress plot has its second (log) axis, and its tick text is the labels.
    const auto p = d.find("id=\"plot-progress\"");
    ASSERT_NE(p, std::string::npos);
    EXPECT_NE(d.find("cost (log)", p), std::string::npos);
    EXPECT_NE(d.find(">iteration 1<", p), std::string::npos);
    // The references are in their overlays' legends: the hostile label as text.
    EXPECT_NE(d.find("before &lt;calibration&gt; &amp; 'x'"), std::string::npos);
    EXPECT_EQ(d.find("<calibration>"), std::string::npos);
    EXPECT_NE(d.find(">start values<"), std::string::npos);
    EXPECT_NE(d.find(">before calibration<"), std::string::npos);

    std::error_code ec;
    fs::remove(png, ec);
    const BrowserRun shot = runChromium(html, "--screenshot='" + png.string() + "' --window-size=1400,1600");
    ASSERT_EQ(shot.status, 0) << "chromium --screenshot failed (124: timed out):\n" << shot.err;
    ASSERT_TRUE(fs::exists(png)) << "no screenshot written; chromium said:\n" << shot.err;
    std::cout << "screenshot: " << png.string() << "\n";
}
