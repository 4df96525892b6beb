// The thorlx-compare tool, run as a program: --pair (JSON round trip of the
// unrounded sub-scores), --filter against signal::filterCfc, the comparison
// of a scenario and of a thorlx-sim run folder with a measurement set made
// from the model (shifted in time, CFC 60, an extra channel), and errors:
// exit status 2, a message naming file and line, no partial output.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "compare_test_support.h"
#include "thorlx/channel_table.h"
#include "thorlx/compare/plain_csv.h"
#include "thorlx/io/iso_mme.h"
#include "thorlx/scenario.h"
#include "thorlx/signal/cfc_filter.h"
#include "thorlx/signal/iso18571.h"
#include "thorlx/simulation.h"

#ifndef THORLX_COMPARE_EXE
#error "THORLX_COMPARE_EXE must be defined by tests/compare/tests.cmake"
#endif

using namespace thorlx;
using namespace compare_test;
using nlohmann::json;

namespace {

struct ToolRun {
    int status = -1;
    std::string out, err;
};

// Runs thorlx-compare with @p args (already quoted as needed) in @p dir.
ToolRun tool(const TempDir& dir, const std::string& args) {
    const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
    const std::string cmd = std::string("'") + THORLX_COMPARE_EXE + "' " + args + " >'" + out + "' 2>'" + err + "'";
    const int st = std::system(cmd.c_str());
    ToolRun r;
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.out = readText(out);
    r.err = readText(err);
    return r;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

std::string shortest(double v) {
    char b[64];
    return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}

void writeCurve(const fs::path& p, const std::vector<double>& x, bool units) {
    std::string s = "time,value\n";
    if (units) s += "s,N\n";
    for (std::size_t i = 0; i < x.size(); ++i) s += shortest(i * 1e-4) + "," + shortest(x[i]) + "\n";
    writeText(p, s);
}

std::vector<double> curve(double scale, double shift, double wiggle) {
    std::vector<double> x(1200);
    for (int i = 0; i < 1200; ++i) {
        const double t = i * 1e-4;
        x[i] = scale * pulse(t - shift) + wiggle * std::sin(2 * M_PI * 700 * t);
    }
    return x;
}

}  // namespace

TEST(CompareTool, PairWritesExactlyTheUnroundedIsoSubScores) {
    TempDir d;
    const std::vector<double> t = curve(1, 0, 3), s = curve(0.9, 0.0013, 0);
    writeCurve(d / "test.csv", t, true);
    writeCurve(d / "sim.csv", s, false);
    // Units on one side only: raw numbers are not compared with a declared unit.
    const ToolRun mixed = tool(d, "--pair " + q(d / "test.csv") + " " + q(d / "sim.csv") + " --json " + q(d / "out.json"));
    EXPECT_EQ(mixed.status, 2);
    EXPECT_HAS(mixed.err, "declares no units");
    EXPECT_HAS(mixed.err, "sim.csv");
    EXPECT_FALSE(fs::exists(d / "out.json"));
    writeCurve(d / "sim.csv", s, true);
    const ToolRun r = tool(d, "--pair " + q(d / "test.csv") + " " + q(d / "sim.csv") + " --json " + q(d / "out.json"));
    ASSERT_EQ(r.status, 0) << r.err;
    const json j = json::parse(readText(d / "out.json"));
    ASSERT_EQ(j.size(), 1u);
    ASSERT_TRUE(j.contains("iso18571"));
    const json& k = j["iso18571"];
    ASSERT_EQ(k.size(), 5u);
    const signal::Iso18571Result want = signal::rateIso18571(t, s);
    EXPECT_EQ(k["corridor"].get<double>(), want.corridor);
    EXPECT_EQ(k["phase"].get<double>(), want.phase);
    EXPECT_EQ(k["magnitude"].get<double>(), want.magnitude);
    EXPECT_EQ(k["slope"].get<double>(), want.slope);
    EXPECT_EQ(k["overall"].get<double>(), want.overall);
    EXPECT_LT(want.overall, 0.99);  // a pair that is not trivially perfect
    EXPECT_GT(want.overall, 0.3);
}

TEST(CompareTool, PairWithFilterFiltersBothCurves) {
    TempDir d;
    const std::vector<double> t = curve(1, 0, 30), s = curve(1.1, 0.0005, 0);
    writeCurve(d / "test.csv", t, true);
    writeCurve(d / "sim.csv", s, true);
    const ToolRun r = tool(d, "--pair " + q(d / "test.csv") + " " + q(d / "sim.csv") + " --json " + q(d / "out.json") +
                              " --filter 60");
    ASSERT_EQ(r.status, 0) << r.err;
    const json j = json::parse(readText(d / "out.json"));
    const signal::Iso18571Result want =
        signal::rateIso18571(signal::filterCfc(t, 1e-4, 60), signal::filterCfc(s, 1e-4, 60));
    EXPECT_EQ(j["iso18571"]["overall"].get<double>(), want.overall);
    EXPECT_EQ(j["iso18571"]["slope"].get<double>(), want.slope);
    EXPECT_NE(want.overall, signal::rateIso18571(t, s).overall);
}

TEST(CompareTool, PairBadInputExits2NamingFileAndLine) {
    TempDir d;
    writeCurve(d / "sim.csv", curve(1, 0, 0), true);
    writeText(d / "test.csv", "time,value\ns,N\n0,1\n0.0001,nan\n0.0002,1\n");
    ToolRun r = tool(d, "--pair " + q(d / "test.csv") + " " + q(d / "sim.csv") + " --json " + q(d / "out.json"));
    EXPECT_EQ(r.status, 2);
    EXPECT_HAS(r.err, "test.csv");
    EXPECT_HAS(r.err, "line 4");
    EXPECT_FALSE(fs::exists(d / "out.json"));

    writeText(d / "test.csv", "time,value\n0,1\n0.0001,2\n");  // 2 samples against 1200
    r = tool(d, "--pair " + q(d / "test.csv") + " " + q(d / "sim.csv") + " --json " + q(d / "out.json"));
    EXPECT_EQ(r.status, 2);
    EXPECT_HAS(r.err, "samples");
    writeText(d / "test.csv", "time,a,b\n0,1,1\n0.0001,2,2\n");
    r = tool(d, "--pair " + q(d / "test.csv") + " " + q(d / "sim.csv") + " --json " + q(d / "out.json"));
    EXPECT_EQ(r.status, 2);
    EXPECT_HAS(r.err, "exactly one");
    EXPECT_FALSE(fs::exists(d / "out.json"));
}

TEST(CompareTool, FilterModeMatchesFilterCfc) {
    TempDir d;
    const std::vector<double> a = curve(1, 0, 40), b = curve(-2, 0.002, 10);
    std::string s = "time,Fz lower,\"My, lower\"\ns,kN,Nm\n";
    for (int i = 0; i < 1200; ++i) s += shortest(i * 1e-4) + "," + shortest(a[i]) + "," + shortest(b[i]) + "\n";
    writeText(d / "in.csv", s);
    const ToolRun r = tool(d, "--filter 60 --in " + q(d / "in.csv") + " --out " + q(d / "out.csv"));
    ASSERT_EQ(r.status, 0) << r.err;
    const compare::PlainCsv out = compare::readPlainCsv((d / "out.csv").string());
    EXPECT_EQ(out.names, (std::vector<std::string>{"time", "Fz lower", "My, lower"}));
    EXPECT_EQ(out.units, (std::vector<std::string>{"s", "kN", "Nm"}));
    ASSERT_EQ(out.columns.size(), 2u);
    const std::vector<double> fa = signal::filterCfc(a, 1e-4, 60), fb = signal::filterCfc(b, 1e-4, 60);
    ASSERT_EQ(out.columns[0].size(), 1200u);
    for (int i = 0; i < 1200; ++i) {
        EXPECT_EQ(out.time[i], i * 1e-4);
        EXPECT_EQ(out.columns[0][i], fa[i]) << i;
        EXPECT_EQ(out.columns[1][i], fb[i]) << i;
    }
}

TEST(CompareTool, FilterModeRefusesNonUniformTime) {
    TempDir d;
    writeText(d / "in.csv", "time,x\n0,1\n0.0001,2\n0.0003,3\n");
    const ToolRun r = tool(d, "--filter 60 --in " + q(d / "in.csv") + " --out " + q(d / "out.csv"));
    EXPECT_EQ(r.status, 2);
    EXPECT_HAS(r.err, "line 4");
    EXPECT_HAS(r.err, "uniform");
    EXPECT_FALSE(fs::exists(d / "out.csv"));
}

// ------------------------------------------------ comparisons of whole tests

namespace {

const std::string kScenario = std::string(THORLX_SOURCE_DIR) + "/data/scenarios/ball1.json";

struct Ball1 {
    Scenario sc;
    RunResult run;
    Ball1() {
        sc = readScenarioFile(kScenario);
        run = runScenario(sc, readChannelTable(defaultChannelTablePath()));
    }
};

const Ball1& ball1() {
    static const Ball1 b;
    return b;
}

// A measurement of ball1 made from the model: the instrument channels, CFC 60
// (codes ...D), on a clock that reads `lead` s more than the model's, and a
// knee channel the model does not have.
void writeMeasurement(const fs::path& dir, double lead) {
    const RunResult& r = ball1().run;
    ChannelSet m;
    m.test_name = "ball1";
    m.t0 = r.channels.t0 + lead;
    m.dt = r.channels.dt;
    for (const char* code : {"11TIBILELOTHFOZ0", "11TIBILELOTHFOX0", "11TIBILELOTHMOY0", "11ACHILE00THFOR0",
                             "11ANKLLE00THMOY0", "D0IMPA000000ACX0"}) {
        const Channel* c = r.channels.find(code);
        ASSERT_NE(c, nullptr) << code;
        Channel x = *c;
        x.values = signal::filterCfc(c->values, m.dt, 60);
        x.iso_code.back() = 'D';
        x.cfc = 60;
        m.channels.push_back(x);
    }
    Channel knee = m.channels.front();
    knee.iso_code = "11KNSLLE00THDSXD";
    knee.unit = "m";
    m.channels.push_back(knee);
    io::IsoMmeHeader h;
    h.data_source = "transducer";
    io::writeIsoMme(m, dir.string(), h);
}

// A thorlx-sim output folder for ball1 (ISO-MME + summary.json).
void writeRunFolder(const fs::path& dir) {
    const RunResult& r = ball1().run;
    io::writeIsoMme(r.channels, (dir / "iso-mme").string());
    json ch = json::object();
    for (std::size_t k = 0; k < r.channels.channels.size(); ++k)
        ch[r.channels.channels[k].iso_code] = {{"quantity", r.channel_quantities[k]}};
    writeText(dir / "summary.json", json{{"scenario", "ball1"}, {"completed", true}, {"channels", ch}}.dump());
}

const json* findChannel(const json& test, const std::string& code) {
    for (const json& c : test["channels"])
        if (c["iso_code"] == code) return &c;
    return nullptr;
}

}  // namespace

TEST(CompareTool, ScenarioAgainstAShiftedMeasurementOfItself) {
    TempDir d;
    writeMeasurement(d / "meas" / "ball1", 0.0025);
    const ToolRun r = tool(d, "--scenarios " + q(kScenario) + " --measurements " + q(d / "meas") + " --out " +
                              q(d / "out") + " --write-processed " + q(d / "proc"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_HAS(r.err, "ball1");  // progress
    EXPECT_HAS(r.out, "ISO 18571");
    EXPECT_HAS(r.out, "worst channels");
    EXPECT_HAS(r.out, "11KNSLLE00THDSXD");
    ASSERT_TRUE(fs::exists(d / "out" / "report.html"));
    const json j = json::parse(readText(d / "out" / "comparison.json"));
    const json& t = j["tests"][0];
    EXPECT_EQ(t["test"], "ball1");
    EXPECT_EQ(t["time_zero"]["method"], "onset");
    EXPECT_EQ(t["time_zero"]["channel"], "D0IMPA000000ACXD");
    EXPECT_NEAR(t["time_zero"]["shift_s"].get<double>(), 0.0025, 1e-6);
    EXPECT_EQ(t["missing_channels"], json::array({"11KNSLLE00THDSXD"}));
    EXPECT_EQ(t["channels"].size(), 6u);
    for (const json& c : t["channels"]) {
        EXPECT_GT(c["iso18571"]["overall"].get<double>(), 0.99) << c["iso_code"];
        EXPECT_EQ(c["cfc"], 60);
        EXPECT_EQ(c["test_filtered"], false);  // already CFC 60
    }
    EXPECT_GT(j["iso_total"].get<double>(), 0.99);
    const json* imp = findChannel(t, "D0IMPA000000ACXD");
    ASSERT_NE(imp, nullptr);
    EXPECT_EQ((*imp)["residual_states"], json::array({"impactor.displacement", "impactor.velocity"}));
    const json* dorsi = findChannel(t, "11ANKLLE00THMOYD");
    ASSERT_NE(dorsi, nullptr);
    EXPECT_EQ((*dorsi)["residual_states"], json::array({"ankle_dorsi.angle", "ankle_dorsi.angular_velocity"}));
    EXPECT_EQ(j["ranking"].size(), 6u);

    const std::string proc = readText(d / "proc" / "ball1" / "11TIBILELOTHFOZD.csv");
    EXPECT_EQ(proc.rfind("time,test,sim\ns,N,N\n", 0), 0u);
}

TEST(CompareTool, RunFolderGivesTheSameComparisonAsTheScenario) {
    TempDir d;
    writeMeasurement(d / "meas" / "ball1", 0.0);
    writeRunFolder(d / "runs" / "ball1");
    const ToolRun a = tool(d, "--quiet --scenarios " + q(kScenario) + " --measurements " + q(d / "meas") + " --out " +
                              q(d / "a"));
    ASSERT_EQ(a.status, 0) << a.err;
    const ToolRun b = tool(d, "--runs " + q(d / "runs") + " --measurements " + q(d / "meas") + " --out " + q(d / "b"));
    ASSERT_EQ(b.status, 0) << b.err;
    const json ja = json::parse(readText(d / "a" / "comparison.json"));
    const json jb = json::parse(readText(d / "b" / "comparison.json"));
    EXPECT_EQ(ja["iso_total"].get<double>(), jb["iso_total"].get<double>());
    EXPECT_EQ(ja["tests"][0]["channels"], jb["tests"][0]["channels"]);
    EXPECT_NEAR(jb["tests"][0]["time_zero"]["shift_s"].get<double>(), 0.0, 1e-6);
}

TEST(CompareTool, ErrorsExit2AndLeaveTheOutputFolderAsItWas) {
    TempDir d;
    writeMeasurement(d / "meas" / "ball1", 0.0);
    // What the folder held before (an earlier result, the user's notes) survives a failed run untouched.
    writeText(d / "out" / "comparison.json", "{}");
    writeText(d / "out" / "report.html", "<html></html>");
    writeText(d / "out" / "notes.txt", "mine");
    auto listing = [&] {
        std::map<std::string, std::string> files;
        for (const auto& e : fs::recursive_directory_iterator(d / "out")) {
            std::ifstream in(e.path());
            std::stringstream ss;
            ss << in.rdbuf();
            files[fs::relative(e.path(), d / "out").string()] = ss.str();
        }
        return files;
    };
    const auto before = listing();
    writeText(d / "w.txt", "ball1 1\nheel7 2\n");
    ToolRun r = tool(d, "--scenarios " + q(kScenario) + " --measurements " + q(d / "meas") + " --out " + q(d / "out") +
                        " --weights " + q(d / "w.txt"));
    EXPECT_EQ(r.status, 2);
    EXPECT_HAS(r.err, "w.txt");
    EXPECT_HAS(r.err, "line 2");
    EXPECT_EQ(listing(), before);
    for (const auto& e : fs::directory_iterator(d.path))
        EXPECT_EQ(e.path().filename().string().rfind(".out.", 0), std::string::npos) << "left behind: " << e.path();

    r = tool(d, "--scenarios " + q(kScenario) + " --measurements " + q(d / "nowhere") + " --out " + q(d / "out"));
    EXPECT_EQ(r.status, 2);
    EXPECT_HAS(r.err, "nowhere");
    EXPECT_EQ(listing(), before);

    r = tool(d, "--scenarios " + q(kScenario) + " --measurements " + q(d / "meas") + " --out " + q(d / "out") +
                    " --cfc sixty");
    EXPECT_EQ(r.status, 2);
    EXPECT_HAS(r.err, "--cfc");
    r = tool(d, "--bogus");
    EXPECT_EQ(r.status, 2);
    EXPECT_HAS(r.err, "--bogus");
}

// The report on the bundled data: all ten correlation tests, under the 5 MB
// goal (it was 14.4 MB with plotly.js inlined as Debian ships it), every
// test with its energy-balance plot, plotly.js inlined once; and the Tibia
// Index channels of both sides.
TEST(CompareTool, TheReportOnTheTenBundledTestsStaysUnderFiveMegabytes) {
    TempDir d;
    const std::string src = THORLX_SOURCE_DIR;
    std::string scenarios;
    for (const char* t : {"ball1", "ball2", "ball3", "heel1", "heel2", "achilles1", "achilles2", "achilles3", "skin1",
                          "skin2"})
        scenarios += " " + std::string(t);  // bundled scenarios by name
    const ToolRun r = tool(d, "--scenarios" + scenarios + " --measurements " + q(src + "/data/measurements") +
                                  " --out " + q(d / "out") + " --quiet");
    ASSERT_EQ(r.status, 0) << r.err;
    const fs::path report = d / "out" / "report.html";
    const auto size = fs::file_size(report);
    std::cout << "report on the ten bundled tests: " << size << " bytes\n";
    EXPECT_LT(size, 5'000'000u);
    const std::string page = readText(report);
    for (int t = 0; t < 10; ++t) EXPECT_HAS(page, "id=\"plot-energy-" + std::to_string(t) + "\"");
    std::size_t libraries = 0;
    for (auto p = page.find("id=\"plotly-js\""); p != std::string::npos; p = page.find("id=\"plotly-js\"", p + 1))
        ++libraries;
    EXPECT_EQ(libraries, 1u);
    // Each test's Tibia Index, measured and simulated, as ISO-MME at the measurement's class (CFC 60 here).
    for (const char* side : {"measurement", "model"}) {
        const fs::path ch = d / "out" / "criteria" / "heel1" / side / "Channel";
        ASSERT_TRUE(fs::exists(ch / "heel1.001")) << ch;
        EXPECT_HAS(readText(ch / "heel1.001"), "11TIINLEUPTH000D");
        EXPECT_HAS(readText(ch / "heel1.002"), "11TIINLELOTH000D");
        EXPECT_HAS(readText(ch / "heel1.001"), std::string("Data source                 :") +
                                                   (side == std::string("model") ? "simulation" : "measurement"));
    }
    EXPECT_HAS(readText(d / "out" / "criteria" / "ball1" / "measurement" / "ball1.mme"), "Tibia Index of the measurement");
}

// The bundled lab-format example (data/measurements/lab): two repeats of ball3 with a
// pre-event, offsets, hum, drift, a spike, a 20 kHz channel and a defect channel, read by
// the naming rule, aligned, averaged, zeroed and listed in the JSON and the report.
TEST(CompareTool, TheBundledLabExampleIsComparedAsTheMeanOfItsRepeatsWithItsDataQuality) {
    TempDir d;
    const std::string src = THORLX_SOURCE_DIR;
    const ToolRun r = tool(d, "--scenarios ball3 --measurements " + q(src + "/data/measurements/lab") + " --out " +
                                  q(d / "out") + " --quiet");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_HAS(r.out, "the mean of 2 repeats");
    const nlohmann::json j = nlohmann::json::parse(readText(d / "out" / "comparison.json"));
    const auto& t = j.at("tests").at(0);
    EXPECT_EQ(t.at("repeats").at("folders").size(), 2u);
    EXPECT_EQ(t.at("repeats").at("onset_channel"), "D0IMPA000000ACXD");
    // The second is 0.4 ms later; hum and noise of other phase leave a fraction of a sample.
    EXPECT_NEAR(t.at("repeats").at("shifts_s").at(1).get<double>(), -0.0004, 3e-5);
    int zeroed = 0, spikes = 0;
    for (const auto& q : t.at("data_quality")) {
        zeroed += q.at("zeroed").get<bool>();
        if (q.at("iso_code") == "D0IMPA000000ACXD") spikes = int(q.at("spike_times_s").size());
    }
    EXPECT_GE(zeroed, 10) << "the load cells and accelerometers";
    EXPECT_EQ(spikes, 0);  // replaced in each repeat before they were averaged:
    ASSERT_EQ(t.at("repeats").at("findings").size(), 2u);
    EXPECT_HAS(t.at("repeats").at("findings").at(1).get<std::string>(), "ball3_2, D0IMPA000000ACXD: 1 single-sample spike");
    bool defect = false;
    for (const auto& u : t.at("unrated_channels")) defect |= u.get<std::string>().find("11FOOTLE00THACXD: declared") == 0;
    EXPECT_TRUE(defect);
    for (const auto& c : t.at("channels")) EXPECT_NE(c.at("iso_code"), "11FOOTLE00THACXD");
    EXPECT_GT(t.at("iso_total").get<double>(), 0.8);
    const std::string page = readText(d / "out" / "report.html");
    EXPECT_HAS(page, "Data quality");
    EXPECT_HAS(page, "Repeats: the mean of 2 tests");
}

// --uncertainty (docs/validation.md): the V&V 20 table on the terminal and in
// comparison.json, inputs from a calibration result; refused with --runs, named when bad.
TEST(CompareTool, UncertaintyWritesTheValidationOfEveryChannelAndCriterion) {
    TempDir d;
    writeMeasurement(d / "meas" / "ball1", 0.0);
    writeText(d / "calibration.json",
              R"({"params": {"tibia_compliance_spring.K0": {"stderr": 50000}}, "correlation": {"params": ["tibia_compliance_spring.K0"], "matrix": [[1]]}})");
    ToolRun r = tool(d, "--scenarios " + q(kScenario) + " --measurements " + q(d / "meas") + " --out " + q(d / "out") +
                            " --uncertainty " + q(d / "calibration.json") + " --uncertainty-samples 4 --quiet");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_HAS(r.out, "validation uncertainty (ASME V&V 20");
    const json j = json::parse(readText(d / "out" / "comparison.json"));
    const json& v = j["tests"][0]["validation"];
    EXPECT_EQ(v["simulations"], 1 + 1 + 4);
    EXPECT_EQ(v["samples"], 4);
    EXPECT_EQ(v["parameters"][0], "tibia_compliance_spring.K0");
    for (const auto& ch : j["tests"][0]["channels"]) {
        ASSERT_TRUE(ch["validation"].is_object()) << ch["iso_code"];
        EXPECT_GT(ch["validation"]["u_val_rms"].get<double>(), 0) << ch["iso_code"];
    }
    EXPECT_HAS(readText(d / "out" / "report.html"), "Validation uncertainty (ASME V&amp;V 20)");

    r = tool(d, "--runs " + q(d / "out") + " --measurements " + q(d / "meas") + " --out " + q(d / "o2") +
                    " --uncertainty model");
    EXPECT_EQ(r.status, 2);
    EXPECT_HAS(r.err, "--uncertainty needs --scenarios");
    writeText(d / "bad.json", R"({"params": {"tibia_compliance_spring.K0": {"stderr": null}}})");
    r = tool(d, "--scenarios " + q(kScenario) + " --measurements " + q(d / "meas") + " --out " + q(d / "o3") +
                    " --uncertainty " + q(d / "bad.json"));
    EXPECT_EQ(r.status, 2);
    EXPECT_HAS(r.err, "bad.json");
    EXPECT_HAS(r.err, "stderr");
    EXPECT_FALSE(fs::exists(d / "o3" / "comparison.json"));
}
