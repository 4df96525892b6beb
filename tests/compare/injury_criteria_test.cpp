// The Tibia Index and the peaks (issue 14): against a hand computation from the
// formula on curves built here, and on Ball 1 against the measurement set itself.

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "thorlx/channel_table.h"
#include "thorlx/compare/channel_matching.h"
#include "thorlx/compare/crash_test_comparison.h"
#include "thorlx/compare/injury_criteria.h"
#include "thorlx/compare/measurement_set.h"
#include "thorlx/compare/simulation_data.h"
#include "thorlx/error.h"
#include "thorlx/scenario.h"
#include "thorlx/simulation.h"

using namespace thorlx;
using namespace thorlx::compare;

namespace {

const CriterionComparison& byId(const std::vector<CriterionComparison>& v, const std::string& id) {
    for (const auto& c : v)
        if (c.id == id) return c;
    throw Error("no criterion " + id);
}

}  // namespace

// M_R = |(30, 40)| = 50 N m throughout; Fz a half sine of -7180 N at sample 50, then
// +2000 N of tension. TI peaks at 50/225 + 7180/35900 = 0.42222 at sample 50, and in
// tension only the moment term counts (0.2222, not 0.2222 + 2000/35900).
TEST(TibiaIndex, IsTheFormulaSampleBySample) {
    const int n = 200;
    std::vector<double> fz(n), mx(n, 30.0), my(n, 40.0);
    for (int i = 0; i < n; ++i) fz[i] = i <= 100 ? -7180 * std::sin(M_PI * i / 100.0) : 2000.0;
    const std::vector<double> ti = tibiaIndex(fz, mx, my);
    ASSERT_EQ(ti.size(), std::size_t(n));
    EXPECT_NEAR(ti[50], 50.0 / 225 + 7180.0 / 35900, 1e-12);
    EXPECT_NEAR(ti[150], 50.0 / 225, 1e-12);  // tension: no force term
    EXPECT_NEAR(ti[0], 50.0 / 225, 1e-12);
    for (int i = 0; i <= 100; ++i) EXPECT_NEAR(ti[i], 50.0 / 225 + std::abs(fz[i]) / 35900, 1e-12) << i;
    // Other critical values are the caller's to give (e.g. the Revised Tibia Index's).
    TibiaIndexLimits rti{240, 12e3, "test"};
    EXPECT_NEAR(tibiaIndex(fz, mx, my, rti)[50], 50.0 / 240 + 7180.0 / 12e3, 1e-12);
    EXPECT_THROW(tibiaIndex(fz, mx, std::vector<double>(3)), Error);
    EXPECT_THROW(tibiaIndex(fz, mx, my, {0, 1, ""}), Error);
    EXPECT_EQ(tibiaIndexCode("LE", "LO", 'D'), "11TIINLELOTH000D");
    EXPECT_EQ(tibiaIndexCode("RI", "UP", 'B').size(), 16u);
}

// The criteria from curve pairs: values, times, errors, and what is missing said so.
TEST(InjuryCriteria, FromCurvePairsWithTheModelsError) {
    const int n = 101;
    std::map<std::string, CriterionCurves::Pair> pairs;
    auto put = [&](const std::string& key, auto test_of, auto sim_of) {
        CriterionCurves::Pair p;
        p.cfc = 600;
        for (int i = 0; i < n; ++i) {
            p.test.push_back(test_of(i));
            p.sim.push_back(sim_of(i));
        }
        pairs[key] = p;
    };
    auto bump = [](double peak, int at) { return [=](int i) { return peak * std::exp(-0.01 * (i - at) * (i - at)); }; };
    put("11TIBILELOTHFOZ", bump(-4000, 40), bump(-4400, 42));  // model 10 % more compression
    put("11TIBILELOTHMOX", [](int) { return 0.0; }, [](int) { return 0.0; });
    put("11TIBILELOTHMOY", bump(90, 40), bump(90, 42));
    put("11ACHILE00THFOR", bump(1500, 60), bump(1200, 60));
    put("11ANKLLE00THANY", bump(0.5, 30), bump(-0.6, 30));  // rad; the model's peak the other way
    CriterionCurves curves;
    curves.dt = 1e-4;
    curves.find = [&](const std::string& k) -> const CriterionCurves::Pair* {
        auto it = pairs.find(k);
        return it == pairs.end() ? nullptr : &it->second;
    };
    const std::vector<CriterionComparison> v = injuryCriteria(curves, "LE");
    const CriterionComparison& ti = byId(v, "tibia_index_lower");
    ASSERT_TRUE(ti.available) << ti.note;
    EXPECT_NEAR(ti.test, 90.0 / 225 + 4000.0 / 35900, 1e-9);
    EXPECT_NEAR(ti.model, 90.0 / 225 + 4400.0 / 35900, 1e-9);
    EXPECT_NEAR(ti.error_percent, 100 * (ti.model - ti.test) / ti.test, 1e-9);
    EXPECT_NEAR(ti.test_time, 40e-4, 1e-12);
    EXPECT_NEAR(ti.model_time, 42e-4, 1e-12);
    EXPECT_EQ(ti.cfc, 600);
    EXPECT_NE(ti.channels.find("11TIINLELOTH000B"), std::string::npos) << ti.channels;
    const CriterionComparison& fz = byId(v, "lower_tibia_fz");
    EXPECT_DOUBLE_EQ(fz.test, -4000);
    EXPECT_DOUBLE_EQ(fz.model, -4400);
    EXPECT_NEAR(fz.error_percent, -10, 1e-9);  // 10 % more compression: -10 % in the J211 sign
    EXPECT_NEAR(byId(v, "achilles_force").error_percent, -20, 1e-9);
    const CriterionComparison& rot = byId(v, "ankle_rotation_y");
    EXPECT_NEAR(rot.test, 0.5 * 180 / M_PI, 1e-9);
    EXPECT_NEAR(rot.model, -0.6 * 180 / M_PI, 1e-9);
    EXPECT_EQ(rot.unit, "deg");
    // The upper cell and the other rotations are not in the pairs: not available, and why.
    const CriterionComparison& up = byId(v, "tibia_index_upper");
    EXPECT_FALSE(up.available);
    EXPECT_NE(up.note.find("11TIBILEUPTHFOZ"), std::string::npos) << up.note;
    EXPECT_FALSE(byId(v, "ankle_rotation_x").available);
    // A faster channel covers one more grid point at each end: the index is taken over the
    // span all three cover, with the same value and time.
    CriterionCurves::Pair& fz_pair = pairs["11TIBILELOTHFOZ"];
    fz_pair.t0 = -1e-4;
    for (auto* x : {&fz_pair.test, &fz_pair.sim}) {
        x->insert(x->begin(), x->front());
        x->push_back(x->back());
    }
    const CriterionComparison& ti2 = byId(injuryCriteria(curves, "LE"), "tibia_index_lower");
    ASSERT_TRUE(ti2.available) << ti2.note;
    EXPECT_NEAR(ti2.test, ti.test, 1e-12);
    EXPECT_NEAR(ti2.test_time, 40e-4, 1e-12);
}

// Ball 1: the lower Tibia Index the comparison reports equals the formula applied to
// the measurement set's own Fz, Mx, My (CFC 60 as bundled), within what resampling
// onto the common 10 kHz base moves a peak.
TEST(InjuryCriteria, OnBall1MatchTheMeasurementSet) {
    const std::string src = THORLX_SOURCE_DIR;
    const ChannelTable table = readChannelTable(src + "/data/channels/thorlx_channels.csv");
    const Scenario sc = readScenarioFile(src + "/data/scenarios/ball1.json");
    const RunResult run = runScenario(sc, table);
    const MeasurementSet m = readMeasurementSet(src + "/data/measurements/ball1");
    const CrashTestComparison tc = compareCrashTest(m, simulationFromRun("ball1", sc.file, run));
    const CriterionComparison& ti = byId(tc.criteria, "tibia_index_lower");
    ASSERT_TRUE(ti.available) << ti.note;
    EXPECT_EQ(ti.cfc, 60);
    std::map<std::string, std::vector<double>> measured;
    for (const MeasuredChannel& c : m.channels) measured[matchKey(c.measured_code)] = c.channel.values;
    const std::vector<double> by_hand =
        tibiaIndex(measured.at("11TIBILELOTHFOZ"), measured.at("11TIBILELOTHMOX"), measured.at("11TIBILELOTHMOY"));
    double peak = 0;
    for (double x : by_hand) peak = std::max(peak, x);
    EXPECT_GT(peak, 0.05);  // a real load: Ball 1 loads the lower tibia
    EXPECT_NEAR(ti.test, peak, 0.01 * peak);
    EXPECT_TRUE(std::isfinite(ti.error_percent));
    EXPECT_NEAR(ti.error_percent, 100 * (ti.model - ti.test) / ti.test, 1e-9);
    // Every criterion is there, in the order an engineer reads them.
    ASSERT_EQ(tc.criteria.size(), 9u);
    EXPECT_EQ(tc.criteria[0].id, "tibia_index_upper");
    EXPECT_EQ(tc.criteria[1].id, "tibia_index_lower");
}

namespace {

MeasuredChannel measured(const std::string& code, const std::vector<double>& t, const std::vector<double>& x) {
    MeasuredChannel c;
    c.measured_code = code;
    c.channel.iso_code = code;
    c.channel.values = x;
    c.time = t;
    c.file = "lab/" + code + ".001";
    return c;
}

}  // namespace

// The measurement's own Tibia Index: on CFC 60 data as they are (code D, the
// formula sample by sample), Mx and My interpolated onto Fz's clock; unfiltered
// data filtered at CFC 600 (code B); a cell whose inputs disagree in filter class
// left out.
TEST(MeasuredTibiaIndex, IsTheFormulaOnTheLabsOwnCurves) {
    const int n = 400;
    std::vector<double> t(n), th(n), fz(n), mx(n), my(n);
    for (int i = 0; i < n; ++i) {
        t[i] = -0.01 + i * 1e-4;
        th[i] = t[i] - 0.5e-4;  // the moments half a sample earlier: interpolated onto Fz's times
        fz[i] = -7180 * std::exp(-std::pow((t[i] - 0.01) / 0.004, 2));
        mx[i] = 30 + 1000 * th[i];  // linear in time: interpolation is exact
        my[i] = 40;
    }
    MeasurementSet m;
    m.test_name = "lab1";
    m.channels = {measured("11TIBILELOTHFOZD", t, fz), measured("11TIBILELOTHMOXD", th, mx),
                  measured("11TIBILELOTHMOYD", th, my)};
    // The moments must cover Fz's span: drop Fz's last sample.
    m.channels[0].time.pop_back();
    m.channels[0].channel.values.pop_back();
    const ChannelSet ti = measuredTibiaIndexChannels(m);
    ASSERT_EQ(ti.channels.size(), 1u);
    const Channel& c = ti.channels[0];
    EXPECT_EQ(c.iso_code, "11TIINLELOTH000D");
    EXPECT_EQ(c.cfc, 60);
    EXPECT_EQ(c.unit, "1");
    EXPECT_DOUBLE_EQ(ti.t0, -0.01);
    EXPECT_NEAR(ti.dt, 1e-4, 1e-15);
    ASSERT_EQ(c.values.size(), std::size_t(n - 1));
    for (int i = 0; i < n - 1; ++i) {
        const double mx_at = 30 + 1000 * t[i];
        EXPECT_NEAR(c.values[i], std::hypot(mx_at, 40.0) / 225 + std::abs(fz[i]) / 35900, 1e-9) << i;
    }
    // Unfiltered inputs: filtered here at CFC 600, coded B.
    MeasurementSet raw = m;
    for (auto& ch : raw.channels) ch.measured_code.back() = '0';
    const ChannelSet ti_raw = measuredTibiaIndexChannels(raw);
    ASSERT_EQ(ti_raw.channels.size(), 1u);
    EXPECT_EQ(ti_raw.channels[0].iso_code, "11TIINLELOTH000B");
    EXPECT_EQ(ti_raw.channels[0].cfc, 600);
    // Inputs at different classes: no Tibia Index from them.
    MeasurementSet mixed = m;
    mixed.channels[1].measured_code.back() = 'A';
    EXPECT_TRUE(measuredTibiaIndexChannels(mixed).channels.empty());
}
