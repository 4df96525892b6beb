// Totals and weights (per test, over tests, weights file and its errors), the
// ranking, the residuals against the model's state, and the comparison JSON.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "compare_test_support.h"
#include "thorlx/compare/comparison_json.h"
#include "thorlx/compare/residuals.h"
#include "thorlx/compare/totals.h"

using namespace thorlx;
using namespace thorlx::compare;
using namespace compare_test;

namespace {

ChannelComparison ch(const std::string& code, double iso, double cora) {
    ChannelComparison c;
    c.iso_code = code;
    c.sim_code = code.substr(0, 15) + "0";
    c.iso.overall = iso;
    c.cora.overall = cora;
    return c;
}

Comparison twoTests() {
    Comparison c;
    CrashTestComparison a;
    a.test = "ball1";
    a.channels = {ch("11TIBILELOTHFOZD", 0.9, 0.8), ch("11ACHILE00THFORD", 0.5, 0.6), ch("D0IMPA000000ACXD", 0.7, 0.7)};
    CrashTestComparison b;
    b.test = "heel1";
    b.channels = {ch("11TIBILELOTHFOZD", 0.6, 0.9), ch("11ANKLLE00THANYD", 0.5, 0.4)};
    c.tests = {a, b};
    return c;
}

}  // namespace

TEST(Totals, EqualWeightsByDefault) {
    Comparison c = twoTests();
    computeTotals(c);
    EXPECT_DOUBLE_EQ(c.tests[0].iso_total, (0.9 + 0.5 + 0.7) / 3);
    EXPECT_DOUBLE_EQ(c.tests[0].cora_total, (0.8 + 0.6 + 0.7) / 3);
    EXPECT_DOUBLE_EQ(c.tests[1].iso_total, (0.6 + 0.5) / 2);
    EXPECT_DOUBLE_EQ(c.iso_total, (c.tests[0].iso_total + c.tests[1].iso_total) / 2);
    EXPECT_DOUBLE_EQ(c.cora_total, (c.tests[0].cora_total + c.tests[1].cora_total) / 2);
    // worst first; the tie 0.5/0.5 keeps test order
    ASSERT_EQ(c.ranking.size(), 5u);
    EXPECT_EQ(c.ranking[0], std::make_pair(0, 1));
    EXPECT_EQ(c.ranking[1], std::make_pair(1, 1));
    EXPECT_EQ(c.ranking[2], std::make_pair(1, 0));
    EXPECT_EQ(c.ranking[3], std::make_pair(0, 2));
    EXPECT_EQ(c.ranking[4], std::make_pair(0, 0));
}

TEST(Totals, WeightsFileForTestsAndChannels) {
    TempDir d;
    writeText(d / "w.txt",
              "# weights\n"
              "ball1 3\n"
              "\n"
              "ball1/11ACHILE00THFOR0  2   # matches the measured ...D code, ignoring the filter class\n"
              "heel1/11ANKLLE00THANYD\t0\n");
    const Weights w = readWeights((d / "w.txt").string());
    ASSERT_EQ(w.entries.size(), 3u);
    EXPECT_EQ(w.entries[1].channel, "11ACHILE00THFOR0");
    EXPECT_EQ(w.entries[1].line, 4);
    Comparison c = twoTests();
    applyWeights(c, w);
    computeTotals(c);
    EXPECT_DOUBLE_EQ(c.tests[0].weight, 3);
    EXPECT_DOUBLE_EQ(c.tests[0].channels[1].weight, 2);
    EXPECT_DOUBLE_EQ(c.tests[0].iso_total, (0.9 + 2 * 0.5 + 0.7) / 4);
    EXPECT_DOUBLE_EQ(c.tests[1].iso_total, 0.6);
    EXPECT_DOUBLE_EQ(c.iso_total, (3 * c.tests[0].iso_total + 1 * 0.6) / 4);
    EXPECT_EQ(c.ranking.size(), 5u);  // a channel weighted 0 is still ranked
}

TEST(Totals, WeightsFileErrorsNameFileAndLine) {
    TempDir d;
    const std::string f = (d / "w.txt").string();
    struct Case {
        const char* text;
        const char* expect;
        const char* line;
    };
    for (const Case& k : {Case{"ball1\n", "fields", "line 1"}, Case{"ball1 1\nheel1 x\n", "not a finite number", "line 2"},
                          Case{"ball1 -1\n", "negative", "line 1"}, Case{"ball1 nan\n", "finite", "line 1"},
                          Case{"ball1 1\n\nball1 2\n", "already", "line 3"},
                          Case{"ball1/ 1\n", "expected 'test' or 'test/ISO_CODE'", "line 1"}}) {
        writeText(f, k.text);
        const std::string e = errorOf([&] { readWeights(f); });
        EXPECT_HAS(e, f);
        EXPECT_HAS(e, k.expect);
        EXPECT_HAS(e, k.line);
    }
    writeText(f, "ball1 1\nsled1 2\n");
    Comparison c = twoTests();
    std::string e = errorOf([&] { applyWeights(c, readWeights(f)); });
    EXPECT_HAS(e, "line 2");
    EXPECT_HAS(e, "sled1");
    writeText(f, "heel1/11ACHILE00THFORD 2\n");
    e = errorOf([&] { applyWeights(c, readWeights(f)); });
    EXPECT_HAS(e, "line 1");
    EXPECT_HAS(e, "11ACHILE00THFORD");
}

TEST(Totals, ZeroWeightsAreAnError) {
    Comparison c = twoTests();
    for (auto& x : c.tests[1].channels) x.weight = 0;
    EXPECT_HAS(errorOf([&] { computeTotals(c); }), "heel1");
    c = twoTests();
    for (auto& t : c.tests) t.weight = 0;
    EXPECT_HAS(errorOf([&] { computeTotals(c); }), "test weights sum to 0");
}

// ---------------------------------------------------------------- residuals

TEST(Residuals, AgainstTheStatesThatExplainTheChannel) {
    EXPECT_EQ(explainingStates("ankle_dorsi.moment_from_lower_load_cell"),
              (std::vector<std::string>{"ankle_dorsi.angle", "ankle_dorsi.angular_velocity"}));
    EXPECT_EQ(explainingStates("achilles_cable.tension"),
              (std::vector<std::string>{"achilles_cable.stretch", "achilles_cable.stretch_rate"}));
    EXPECT_EQ(explainingStates("lower_load_cell.Fz"),
              (std::vector<std::string>{"tibia_slider.displacement", "tibia_slider.velocity"}));
    EXPECT_EQ(explainingStates("impactor.acceleration"),
              (std::vector<std::string>{"impactor.displacement", "impactor.velocity"}));
    EXPECT_TRUE(explainingStates("foot_accelerometer.Ax").empty());

    // The simulation at 10 kHz from 0; the channel compared from 1 ms on.
    ChannelSet sim;
    sim.t0 = 0;
    sim.dt = 1e-4;
    sim.channels.push_back(channel("11ACHILE00THFOR0", "N", 100, 0, 1e-4, [](double t) { return 1e5 * t; }));
    sim.channels.push_back(channel("11ACHILE00THDSR0", "m", 100, 0, 1e-4, [](double t) { return 2 * t; }));
    const std::vector<std::string> q = {"achilles_cable.tension", "achilles_cable.stretch"};  // no stretch rate
    ChannelComparison c;
    c.quantity = "achilles_cable.tension";
    c.t0 = 0.001;
    c.dt = 1e-4;
    for (int i = 0; i < 50; ++i) {
        c.sim.push_back(1e5 * (0.001 + i * 1e-4));
        c.test.push_back(0.9 * c.sim.back());
    }
    const std::vector<StateResidual> r = stateResiduals(c, sim, q);
    ASSERT_EQ(r.size(), 1u);  // the missing state is left out
    EXPECT_EQ(r[0].state_quantity, "achilles_cable.stretch");
    EXPECT_EQ(r[0].state_unit, "m");
    ASSERT_EQ(r[0].state.size(), 50u);
    for (int i = 0; i < 50; ++i) {
        EXPECT_NEAR(r[0].state[i], 2 * (0.001 + i * 1e-4), 1e-15);
        EXPECT_NEAR(r[0].residual[i], 0.1 * c.sim[i], 1e-9);
    }
}

// ---------------------------------------------------------------------- JSON

TEST(ComparisonJson, HoldsEveryScoreWindowTotalAndTheRanking) {
    Comparison c = twoTests();
    ChannelComparison& x = c.tests[0].channels[1];
    x.iso.corridor = 0.1234567890123456789;
    x.iso.phase = 1.0 / 3.0;
    x.iso.magnitude = 0.7;
    x.iso.slope = std::nextafter(0.5, 1.0);
    x.iso.correlation = std::nan("");
    x.cora.size = 0.25;
    x.error_kind = ErrorKind::Shape;
    x.t0 = 0.001;
    x.dt = 1e-4;
    x.test.assign(4, 1.0);
    x.sim.assign(4, 1.0);
    x.phases = {EventPhase::PreImpact, EventPhase::Loading, EventPhase::Loading, EventPhase::Peak};
    x.windows.push_back({Corridor::Inner, 0.0012, 0.0019, EventPhase::Loading, 12.5});
    x.residuals.push_back({"achilles_cable.stretch", "m", {0, 0, 0, 0}, {0, 0, 0, 0}});
    c.tests[1].missing_channels = {"11KNSLLE00THDSXD"};
    c.tests[1].unrated_channels = {"11TIBILELOTHFOYD: the measured curve is constant"};
    c.tests[0].time_zero_method = "onset";
    c.tests[0].time_shift = 0.00123;
    computeTotals(c);

    const nlohmann::json j = nlohmann::json::parse(comparisonJson(c));
    EXPECT_EQ(j["format"], "libthorlx-comparison-1");
    EXPECT_EQ(j["iso_total"].get<double>(), c.iso_total);
    const auto& jc = j["tests"][0]["channels"][1];
    EXPECT_EQ(jc["iso_code"], "11ACHILE00THFORD");
    EXPECT_EQ(jc["iso18571"]["corridor"].get<double>(), x.iso.corridor);  // unrounded
    EXPECT_EQ(jc["iso18571"]["phase"].get<double>(), 1.0 / 3.0);
    EXPECT_EQ(jc["iso18571"]["slope"].get<double>(), std::nextafter(0.5, 1.0));
    EXPECT_TRUE(jc["iso18571"]["correlation"].is_null());
    EXPECT_EQ(jc["cora"]["size"].get<double>(), 0.25);
    EXPECT_EQ(jc["error_kind"], "shape");
    ASSERT_EQ(jc["windows"].size(), 1u);
    EXPECT_EQ(jc["windows"][0]["corridor"], "inner");
    EXPECT_EQ(jc["windows"][0]["phase"], "loading");
    EXPECT_EQ(jc["windows"][0]["t_start_s"].get<double>(), 0.0012);
    EXPECT_EQ(jc["windows"][0]["max_deviation"].get<double>(), 12.5);
    ASSERT_EQ(jc["phases"].size(), 3u);
    EXPECT_EQ(jc["phases"][1]["phase"], "loading");
    EXPECT_DOUBLE_EQ(jc["phases"][1]["t_start_s"].get<double>(), 0.0011);
    EXPECT_DOUBLE_EQ(jc["phases"][1]["t_end_s"].get<double>(), 0.0012);
    EXPECT_EQ(jc["residual_states"][0], "achilles_cable.stretch");
    EXPECT_EQ(j["tests"][0]["time_zero"]["shift_s"].get<double>(), 0.00123);
    EXPECT_EQ(j["tests"][1]["missing_channels"][0], "11KNSLLE00THDSXD");
    EXPECT_EQ(j["tests"][1]["unrated_channels"].size(), 1u);
    ASSERT_EQ(j["ranking"].size(), 5u);
    EXPECT_EQ(j["ranking"][0]["rank"], 1);
    EXPECT_EQ(j["ranking"][0]["iso_code"], "11ACHILE00THFORD");
    EXPECT_EQ(j["ranking"][0]["test_index"], 0);
    EXPECT_EQ(j["ranking"][0]["channel_index"], 1);

    TempDir d;
    writeComparisonJson(c, (d / "comparison.json").string());
    EXPECT_EQ(readText(d / "comparison.json"), comparisonJson(c));
    for (const auto& e : fs::directory_iterator(d.path)) EXPECT_EQ(e.path().filename(), "comparison.json");
    EXPECT_HAS(errorOf([&] { writeComparisonJson(c, (d / "no" / "such" / "c.json").string()); }), "c.json");
}

TEST(Totals, WeightsFilesWithCrLfOrLoneCrLineEndsReadTheSame) {
    TempDir d;
    for (const std::string end : {"\r\n", "\r"}) {
        writeText(d / "w.txt", "# weights" + end + "ball1 3" + end + end + "heel1/11ANKLLE00THANYD\t0" + end);
        const Weights w = readWeights((d / "w.txt").string());
        ASSERT_EQ(w.entries.size(), 2u) << (end == "\r" ? "CR" : "CRLF");
        EXPECT_EQ(w.entries[0].weight, 3);
        EXPECT_EQ(w.entries[1].line, 4);
        EXPECT_EQ(w.entries[1].channel, "11ANKLLE00THANYD");
    }
}
