// The plugin driven through the C ABI gives thorlx-sim's channels: same
// scenario, same solver settings, the host advancing in whole output intervals.

#include <cstdio>

#include <gtest/gtest.h>

#include "embed_test_support.h"
#include "thorlx/channel_table.h"
#include "thorlx/scenario.h"
#include "thorlx/simulation.h"

using namespace thorlx;
using namespace thorlx::test;

namespace {

ChannelTable table() { return readChannelTable(embedSource("data/channels/thorlx_channels.csv")); }

// Runs a scenario through the plugin: host steps of `every` output intervals.
void runThroughPlugin(const std::string& scenario, const SolverOptions* solver, int every, thorlx_leg** out) {
    thorlx_leg* leg = nullptr;
    const std::string path = embedSource("data/scenarios/" + scenario + ".json");
    THORLX_OK_OR_FAIL(leg, thorlx_create_leg_from_scenario(THORLX_PLUGIN_ABI_VERSION, path.c_str(), &leg));
    if (solver)
        THORLX_OK_OR_FAIL(leg, thorlx_set_solver(leg, solver->integrator.c_str(), solver->accuracy, solver->fixed_step,
                                                 solver->max_step));
    THORLX_OK_OR_FAIL(leg, thorlx_init_leg(leg));
    long ns = 0;
    double dt = 0;
    THORLX_OK_OR_FAIL(leg, thorlx_get_sample_count(leg, &ns, &dt));
    ASSERT_EQ(ns, 1);
    ASSERT_DOUBLE_EQ(dt, 1e-4);
    const Scenario sc = readScenarioFile(path);
    const long n = long(std::floor(sc.duration / dt + 1e-9));
    for (long k = every; k <= n; k += every) THORLX_OK_OR_FAIL(leg, thorlx_advance(leg, k * dt));
    *out = leg;
}

void expectSameChannels(const std::string& scenario, const SolverOptions* solver, int every, double tolerance) {
    Scenario sc = readScenarioFile(embedSource("data/scenarios/" + scenario + ".json"));
    if (solver) sc.solver = *solver;
    // An embedded leg steps to every output time (its host may change the knee and the
    // loads at any of them), as thorlx-sim does without dense output.
    sc.solver.dense_output = false;
    const RunResult ref = runScenario(sc, table());
    ASSERT_TRUE(ref.completed) << ref.failure;

    thorlx_leg* leg = nullptr;
    runThroughPlugin(scenario, solver, every, &leg);
    ASSERT_NE(leg, nullptr);
    const auto got = recordedSamples(leg);
    int nc = 0;
    thorlx_get_channel_count(leg, &nc);
    ASSERT_EQ(std::size_t(nc), ref.channels.channels.size());
    double worst = 0;
    std::string worst_code;
    for (int c = 0; c < nc; ++c) {
        char code[32];
        ASSERT_EQ(thorlx_get_channel_text(leg, c, THORLX_CHANNEL_ISO_CODE, code, sizeof code), THORLX_OK);
        const Channel& rc = ref.channels.channels[c];
        ASSERT_EQ(code, rc.iso_code);
        ASSERT_EQ(got[c].size(), rc.values.size()) << code;
        const double d = relativeDifference(got[c], rc.values);
        if (d > worst) worst = d, worst_code = code;
    }
    EXPECT_LE(worst, tolerance) << scenario << ": worst channel " << worst_code;
    ::testing::Test::RecordProperty("worst_relative_difference", std::to_string(worst));
    std::printf("%s: worst relative difference %.3g (%s)\n", scenario.c_str(), worst, worst_code.c_str());
    thorlx_destroy_leg(leg);
}

}  // namespace

TEST(CAbiPluginEquivalence, Ball3FixedStepRk3EveryOutputInterval) {
    SolverOptions s;
    s.integrator = "rk3";
    s.fixed_step = 1e-5;
    expectSameChannels("ball3", &s, 1, 1e-9);
}

TEST(CAbiPluginEquivalence, Ball3FixedStepRk3HostStepsOfThreeOutputIntervals) {
    SolverOptions s;
    s.integrator = "rk3";
    s.fixed_step = 1e-5;
    expectSameChannels("ball3", &s, 3, 1e-9);
}

TEST(CAbiPluginEquivalence, Ball3ScenarioSolverAdaptiveRkMerson) {
    expectSameChannels("ball3", nullptr, 2, 1e-9);
}

TEST(CAbiPluginEquivalence, SledDecelerationWithTheScenarioKneeTable) {
    expectSameChannels("sled_deceleration", nullptr, 5, 1e-9);
}

TEST(CAbiPluginEquivalence, EnergyBalanceHoldsThroughThePlugin) {
    thorlx_leg* leg = nullptr;
    SolverOptions s;
    s.integrator = "rk3";
    s.fixed_step = 1e-5;
    runThroughPlugin("ball3", &s, 1, &leg);
    ASSERT_NE(leg, nullptr);
    double e[THORLX_ENERGY_COUNT];
    ASSERT_EQ(thorlx_get_energies(leg, e), THORLX_OK);
    const double initial = 0.5 * 5.0 * 3.17 * 3.17;  // the impactor's kinetic energy
    EXPECT_LT(std::abs(e[THORLX_ENERGY_BALANCE_ERROR]), 1e-3 * initial);
    EXPECT_NEAR(e[THORLX_ENERGY_KINETIC] + e[THORLX_ENERGY_STORED] + e[THORLX_ENERGY_DISSIPATED] -
                    e[THORLX_ENERGY_EXTERNAL_WORK] - e[THORLX_ENERGY_BALANCE_ERROR],
                initial, 1e-9 * initial);
    double t = 0;
    ASSERT_EQ(thorlx_get_time(leg, &t), THORLX_OK);
    EXPECT_NEAR(t, 0.12, 1e-12);
    thorlx_destroy_leg(leg);
}
