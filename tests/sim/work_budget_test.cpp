// The work budget (thorlx/solver_options.h): a run that cannot finish within
// its steps, its wall time or its output size fails with an error naming the
// limit, instead of running on or allocating without bound; and the budget
// changes nothing of a run that keeps within it.

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "sim_test_support.h"
#include "thorlx/error.h"
#include "thorlx/leg.h"

using namespace thorlx;
using namespace thorlx::test;

namespace {

RunOptions optionsOf(const Scenario& sc) {
    RunOptions o;
    o.duration = sc.duration;
    o.output_rate = sc.output_rate;
    o.solver = sc.solver;
    return o;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST(WorkBudget, TooManyStepsIsAClearFailure) {
    const Scenario sc = bundledScenario("ball1");
    const Leg leg(readModelFile(sc.model_file), sc.leg);
    RunOptions o = optionsOf(sc);
    o.solver.max_steps = 50;  // ball1 takes about 170
    const RunResult r = simulate(leg, bundledTable(), o);
    EXPECT_FALSE(r.completed);
    EXPECT_NE(r.failure.find("work budget exceeded"), std::string::npos) << r.failure;
    EXPECT_NE(r.failure.find("solver.max_steps = 50"), std::string::npos) << r.failure;
    EXPECT_LE(r.steps, 50 + 1000);  // checked at least every 1000 internal steps
}

TEST(WorkBudget, AWallLimitStopsARun) {
    const Scenario sc = bundledScenario("ball1");
    const Leg leg(readModelFile(sc.model_file), sc.leg);
    RunOptions o = optionsOf(sc);
    o.solver.integrator = "explicit-euler";
    o.solver.fixed_step = 1e-7;  // 1.2 million steps: far more than 20 ms of wall time
    o.solver.wall_limit = 0.02;
    const RunResult r = simulate(leg, bundledTable(), o);
    EXPECT_FALSE(r.completed);
    EXPECT_NE(r.failure.find("solver.wall_limit"), std::string::npos) << r.failure;
    EXPECT_LT(r.wall_s, 2.0);
}

TEST(WorkBudget, ImpossibleRunsAreRefusedBeforeTheyStart) {
    const Scenario sc = bundledScenario("ball1");
    const Leg leg(readModelFile(sc.model_file), sc.leg);
    RunOptions o = optionsOf(sc);
    o.output_rate = 1e12;  // 1.2e11 samples x ~45 channels
    std::string e = errorOf([&] { simulate(leg, bundledTable(), o); });
    EXPECT_NE(e.find("GB, above the limit"), std::string::npos) << e;
    o = optionsOf(sc);
    o.solver.fixed_step = 1e-11;
    e = errorOf([&] { simulate(leg, bundledTable(), o); });
    EXPECT_NE(e.find("above solver.max_steps"), std::string::npos) << e;
    EXPECT_NE(e.find("a fixed step of 1e-11 s"), std::string::npos) << e;  // not "0.000000 s"
    o = optionsOf(sc);
    o.solver.fixed_step = 1e-15;
    EXPECT_NE(o.solver.validate().find("solver.fixed_step"), std::string::npos);
    o.solver = SolverOptions();
    o.solver.min_step = 0;
    EXPECT_NE(o.solver.validate().find("solver.min_step"), std::string::npos);
    o.solver = SolverOptions();
    o.solver.wall_limit = std::nan("");
    EXPECT_NE(o.solver.validate().find("solver.wall_limit"), std::string::npos);
    o.solver = SolverOptions();
    o.solver.max_steps = -1;
    EXPECT_NE(o.solver.validate().find("solver.max_steps"), std::string::npos);
}

// A parameter an override puts out of range is named with the value it was given.
TEST(WorkBudget, AnOverrideOutOfRangeIsNamedWithItsOwnValue) {
    Scenario sc = bundledScenario("ball1");
    sc.leg.parameters["achilles_cable.pulley_radius"] = -0.01;
    const std::string e = errorOf([&] { const Leg leg(readModelFile(sc.model_file), sc.leg); });
    EXPECT_NE(e.find("= -0.01 m (an override; the file has 10 mm)"), std::string::npos) << e;
    // A pulley larger than its reach to the canister (10 m: a radius in m written for mm).
    sc.leg.parameters["achilles_cable.pulley_radius"] = 10;
    const std::string big = errorOf([&] { const Leg leg(readModelFile(sc.model_file), sc.leg); });
    EXPECT_NE(big.find("'pulley_radius' = 10.000000 m is not smaller than the distance"), std::string::npos) << big;
}

TEST(WorkBudget, WithinTheBudgetNothingChanges) {
    const Scenario sc = bundledScenario("heel1");
    const Leg leg(readModelFile(sc.model_file), sc.leg);
    RunOptions o = optionsOf(sc);
    const RunResult a = simulate(leg, bundledTable(), o);
    o.solver.max_steps = 0;  // no limit
    o.solver.wall_limit = 3600;
    const RunResult b = simulate(leg, bundledTable(), o);
    ASSERT_TRUE(a.completed && b.completed);
    for (std::size_t k = 0; k < a.channels.channels.size(); ++k)
        EXPECT_EQ(a.channels.channels[k].values, b.channels.channels[k].values);
    // The stepped mode (steps exactly to each output time) returns for its budget checks, bit for bit too.
    o.solver.dense_output = false;
    o.solver.max_steps = 20'000'000;
    const RunResult c = simulate(leg, bundledTable(), o);
    o.solver.max_steps = 0;
    const RunResult d = simulate(leg, bundledTable(), o);
    ASSERT_TRUE(c.completed && d.completed);
    EXPECT_EQ(c.channels.channels[0].values, d.channels.channels[0].values);
}

TEST(WorkBudget, TheScenarioFileSetsIt) {
    const std::string dir = ::testing::TempDir() + "/thorlx_budget";
    std::filesystem::create_directories(dir);
    std::ifstream in(sourcePath("data/scenarios/ball1.json"));
    nlohmann::json j = nlohmann::json::parse(in);
    j["model"] = sourcePath("models/thorlx_left.urdf");
    j["solver"]["max_steps"] = 1234;
    j["solver"]["min_step_s"] = 1e-10;
    j["solver"]["wall_limit_s"] = 60;
    std::ofstream(dir + "/ball1.json") << j.dump();
    const Scenario sc = readScenarioFile(dir + "/ball1.json");
    EXPECT_EQ(sc.solver.max_steps, 1234);
    EXPECT_EQ(sc.solver.min_step, 1e-10);
    EXPECT_EQ(sc.solver.wall_limit, 60);
    j["solver"]["max_steps"] = 1.5;
    std::ofstream(dir + "/bad.json") << j.dump();
    const std::string e = errorOf([&] { readScenarioFile(dir + "/bad.json"); });
    EXPECT_NE(e.find("solver.max_steps"), std::string::npos) << e;
    EXPECT_NE(e.find("bad.json"), std::string::npos) << e;
}

// A run whose energy balance is off by more than the limit fails: its channels are
// not a physical leg's (a loose explicit integration, say). The bundled run keeps it.
TEST(WorkBudget, AnEnergyBalanceBeyondTheLimitIsAFailure) {
    const Scenario sc = bundledScenario("heel1");
    const Leg leg(readModelFile(sc.model_file), sc.leg);
    RunOptions o = optionsOf(sc);
    const RunResult ok = simulate(leg, bundledTable(), o);
    ASSERT_TRUE(ok.completed) << ok.failure;
    EXPECT_LT(ok.energy_error, o.max_energy_error);
    o.max_energy_error = ok.energy_error / 2;  // the same run against a limit it exceeds
    const RunResult bad = simulate(leg, bundledTable(), o);
    EXPECT_FALSE(bad.completed);
    EXPECT_NE(bad.failure.find("energy balance is off by"), std::string::npos) << bad.failure;
    EXPECT_NE(bad.failure.find("tighten"), std::string::npos) << bad.failure;
}
