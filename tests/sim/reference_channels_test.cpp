// The ten correlation tests against reference channels from before the speed work
// (tests/sim/reference_channels/: Debian's Simbody 3.7 binary, every run stepping
// exactly to each 0.1 ms output time; every 10th sample kept, 9 significant digits,
// written by scripts/make_reference_channels.py).
//
// - Stepped output (solver.dense_output = false) must give the reference channels to
//   the digits stored, whichever Simbody this build uses: the Release build of
//   Debian's source and the binary package integrate alike.
// - Dense output (the default) must stay within the solver's tolerance of them:
//   every channel within kDenseTolerance of its peak, the energy balance within
//   1e-4 of the impact energy. docs/model.md#speed gives the largest differences
//   measured per channel class.

#include <cmath>

#include <gtest/gtest.h>

#include "sim_test_support.h"
#include "sim/fixed_step_rk3.h"
#include "thorlx/io/channel_csv.h"
#include "thorlx/leg.h"

using namespace thorlx;
using namespace thorlx::test;

namespace {

constexpr int kDecimation = 10;             // reference rows: every 10th output sample
constexpr double kStoredDigits = 2e-8;      // 9 significant digits, relative to the channel's peak
constexpr double kDenseTolerance = 2e-3;    // of the channel's peak (largest measured: 7.4e-4)
const std::string kBalanceCode = "11ENRG00ERTHEN00";

struct Worst {
    double share = 0;  // |difference| / allowed
    std::string where;
};

// Largest |run - reference| of every channel over the reference's rows, as a share
// of what is allowed: relative * peak (the balance error: balance_share * reference energy).
Worst compare(const RunResult& r, const ChannelSet& ref, double relative, double balance_share) {
    Worst w;
    EXPECT_EQ(r.channels.sampleCount(), (ref.sampleCount() - 1) * kDecimation + 1);
    for (const Channel& c : ref.channels) {
        const Channel* run = r.channels.find(c.iso_code);
        if (!run) {
            ADD_FAILURE() << r.channels.test_name << ": the run has no channel " << c.iso_code;
            continue;
        }
        double peak = 0, diff = 0;
        for (std::size_t i = 0; i < c.values.size(); ++i) {
            peak = std::max(peak, std::abs(c.values[i]));
            diff = std::max(diff, std::abs(run->values[i * kDecimation] - c.values[i]));
        }
        const double allowed = c.iso_code == kBalanceCode ? balance_share * r.energy_reference
                                                          : relative * peak + 1e-12;
        if (diff / allowed > w.share) w = {diff / allowed, c.iso_code + " |d| = " + std::to_string(diff) +
                                                               ", peak " + std::to_string(peak)};
    }
    return w;
}

RunResult run(const std::string& test, bool dense) {
    Scenario sc = bundledScenario(test);
    sc.solver.dense_output = dense;
    RunResult r = runScenario(sc, bundledTable());
    EXPECT_TRUE(r.completed) << r.failure;
    return r;
}

ChannelSet reference(const std::string& test) {
    return io::readChannelCsv(sourcePath("tests/sim/reference_channels/" + test + ".csv"));
}

}  // namespace

class ReferenceChannels : public ::testing::TestWithParam<const char*> {};

TEST_P(ReferenceChannels, SteppedOutputGivesTheReferenceToItsStoredDigits) {
    const RunResult r = run(GetParam(), false);
    const Worst w = compare(r, reference(GetParam()), kStoredDigits, kStoredDigits);
    EXPECT_LE(w.share, 1.0) << GetParam() << ": " << w.where;
}

TEST_P(ReferenceChannels, DenseOutputStaysWithinTheSolverTolerance) {
    const RunResult dense = run(GetParam(), true);
    const Worst w = compare(dense, reference(GetParam()), kDenseTolerance, 1e-4);
    EXPECT_LE(w.share, 1.0) << GetParam() << ": " << w.where;
    EXPECT_LT(dense.energy_error, 1e-4);
    // And it is what makes the run cheap: far fewer evaluations than stepping to every sample.
    const RunResult stepped = run(GetParam(), false);
    EXPECT_LT(dense.realizations * 3, stepped.realizations) << dense.realizations << " vs " << stepped.realizations;
}

// The default samples (the step ends' quantities, interpolated; solver.dense_samples
// "step_ends") against samples of the interpolated state realized one by one
// ("state"): every channel within kStepEndTolerance of its peak (largest measured
// over the ten tests: 5.9e-4, docs/model.md#speed; an energy, of the impact energy:
// 1.7e-4), the balance within 5e-5 of the
// impact energy (measured: 1.2e-5, Ball 1; the interpolated state's own error, which
// the step ends do not have), and most samples not realized at all.
constexpr double kStepEndTolerance = 1e-3;

TEST_P(ReferenceChannels, StepEndSamplesMatchSamplesOfTheInterpolatedState) {
    Scenario sc = bundledScenario(GetParam());
    const RunResult ends = runScenario(sc, bundledTable());
    sc.solver.dense_samples = SolverOptions::DenseSamples::kState;
    const RunResult state = runScenario(sc, bundledTable());
    ASSERT_TRUE(ends.completed && state.completed) << ends.failure << state.failure;
    ASSERT_EQ(ends.channels.sampleCount(), state.channels.sampleCount());
    double worst = 0;
    std::string where;
    for (const Channel& c : state.channels.channels) {
        const Channel* e = ends.channels.find(c.iso_code);
        ASSERT_NE(e, nullptr) << c.iso_code;
        double peak = 0, diff = 0;
        for (std::size_t i = 0; i < c.values.size(); ++i) {
            peak = std::max(peak, std::abs(c.values[i]));
            diff = std::max(diff, std::abs(e->values[i] - c.values[i]));
        }
        // Energies against the impact energy (the account's reference), the balance tighter.
        const bool energy = c.iso_code.rfind("11ENRG", 0) == 0;
        const double allowed = c.iso_code == kBalanceCode ? 5e-5 * state.energy_reference
                               : energy                   ? kStepEndTolerance * state.energy_reference
                                                          : kStepEndTolerance * peak + 1e-12;
        if (diff / allowed > worst) worst = diff / allowed, where = c.iso_code + " |d| = " + std::to_string(diff);
    }
    EXPECT_LE(worst, 1.0) << GetParam() << ": " << where;
    // The same steps; samples realized only where an interval is not smooth (and one check an interval).
    EXPECT_EQ(ends.steps, state.steps);
    EXPECT_LT(ends.samples_from_state * 3, state.samples_from_state)
        << ends.samples_from_state << " of " << ends.channels.sampleCount() << " samples realized";
}

INSTANTIATE_TEST_SUITE_P(CorrelationTests, ReferenceChannels, ::testing::ValuesIn(kCorrelationTests));

// Samples of channels that need no acceleration (angles, the cable's force, an energy)
// are realized to velocities only (Sampler::stage), and equal the same channels of a
// run that records everything, bit for bit.
TEST(StageOfSamples, ChannelsWithoutAccelerationsAreRealizedNoFurtherAndEqualTheFullRun) {
    Scenario sc = bundledScenario("ball3");
    sc.solver.dense_samples = SolverOptions::DenseSamples::kState;
    const Leg leg(readModelFile(sc.model_file), sc.leg);
    const std::vector<std::string> codes = {"11ANKLLE00THANY0", "11ACHILE00THFOR0", "11ENRG00KITHEN00"};
    EXPECT_EQ(leg.makeSampler({"ankle_dorsi.angle", "achilles_cable.tension", "energy.kinetic"}).stage(),
              SimTK::Stage::Velocity);
    EXPECT_EQ(leg.makeSampler({"ankle_dorsi.angle", "lower_load_cell.Fz"}).stage(), SimTK::Stage::Acceleration);
    RunOptions o;
    o.duration = sc.duration;
    o.output_rate = sc.output_rate;
    o.solver = sc.solver;
    const RunResult all = simulate(leg, bundledTable(), o);
    o.only_channels = codes;
    o.check_energy = false;
    const RunResult some = simulate(leg, bundledTable(), o);
    ASSERT_TRUE(all.completed && some.completed) << all.failure << some.failure;
    for (const std::string& c : codes) {
        ASSERT_NE(some.channels.find(c), nullptr) << c;
        EXPECT_EQ(some.channels.find(c)->values, all.channels.find(c)->values) << c;
    }
}


// The residuals' stepper (RK3 at a fixed step, sim/fixed_step_rk3.h) against Simbody's
// RungeKutta3Integrator at the same step: the same states, bit for bit, step after step.
TEST(FixedStepRk3, GivesSimbodysStatesBitForBit) {
    for (const char* test : {"ball3", "achilles3", "heel1"}) {
        const Scenario sc = bundledScenario(test);
        const Leg leg(readModelFile(sc.model_file), sc.leg);
        const SimTK::MultibodySystem& sys = leg.getSystem();
        SolverOptions so;
        so.integrator = "rk3";
        so.fixed_step = 1e-4;
        std::unique_ptr<SimTK::Integrator> simbody = makeIntegrator(sys, so);
        simbody->setAllowInterpolation(false);
        simbody->initialize(leg.getInitialState());
        sim::FixedStepRk3 ours(sys, simbody->getState());
        for (int i = 1; i <= 1200; ++i) {
            const double t = i * 1e-4;
            while (simbody->getTime() < t) simbody->stepTo(t, SimTK::Infinity);
            ours.stepTo(t);
            sys.realize(simbody->getState(), SimTK::Stage::Acceleration);
            const SimTK::Vector& a = simbody->getState().getY();
            const SimTK::Vector& b = ours.state().getY();
            ASSERT_EQ(a.size(), b.size());
            for (int k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << test << ", step " << i << ", y[" << k << "]";
            ASSERT_EQ(simbody->getTime(), ours.state().getTime()) << test << ", step " << i;
        }
        EXPECT_EQ(ours.steps(), 1200);
    }
}
