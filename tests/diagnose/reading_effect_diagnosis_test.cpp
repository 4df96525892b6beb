// Hidden effects written into the measured data, not into any model: the noisy readings
// altered before the lab's CFC filter, as a late amplifier alters them (a
// linear-interpolation delay written here, not the model's SensorDynamics). A lag of all three axes of the foot
// accelerometer is one lag of the transducer: the diagnosis must name that one
// transducer-wide family (one parameter), not a low-pass or a lag per axis, recover the
// lag within 20 % and leave at most 1.5 times the noise floor it reads from the data.

#include <cmath>
#include <cstdio>
#include <regex>

#include <gtest/gtest.h>

#include "diagnose_test_support.h"

using namespace thorlx;
using namespace thorlx::test;

namespace {

// x(t - tau) by linear interpolation between samples, the first sample held before it.
std::vector<double> delayed(const std::vector<double>& v, double dt, double tau) {
    std::vector<double> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        const double s = double(i) - tau / dt;
        if (s <= 0) {
            out[i] = v.front();
            continue;
        }
        const std::size_t k = std::size_t(std::floor(s));
        const double f = s - double(k);
        out[i] = k + 1 < v.size() ? (1 - f) * v[k] + f * v[k + 1] : v.back();
    }
    return out;
}

}  // namespace

TEST(DiagnoseReadingEffect, ALagOfATriaxialAccelerometerInTheDataIsOneLagOfTheTransducer) {
    const double tau = 3.3e-4;  // s: 3.3 samples at 10 kHz
    HiddenCase c{perturbedBase(), {"ball3", "heel1", "achilles1"}};
    c.max_effects = 1;
    int altered = 0;
    c.post_process = [&](ChannelSet& cs) {
        for (Channel& ch : cs.channels)
            if (std::regex_search(ch.iso_code, std::regex("^11FOOT..00THAC[XYZ]"))) {
                ch.values = delayed(ch.values, cs.dt, tau);
                ++altered;
            }
    };
    std::vector<calibrate::MeasuredCrashTest> measured;
    const diagnose::Diagnosis d = runHiddenCase(c, "reading_foot_triax_lag", nullptr, &measured);
    // The cost at the truth written as the model's own element: what the lag can reach.
    HiddenCase truth = c;
    truth.truth_elements = {siElement("sensor_dynamics", "true_lag", {{"quantity", "foot_accelerometer"}},
                                      {{"lag", tau, "s"}, {"time_constant", 0, "s"}})};
    const double floor = noiseFloorCost(truth, readModelFile(c.believed_model), measured,
                                        readChannelTable(src("data/channels/thorlx_channels.csv")));
    std::printf("  cost at the truth %.4g, noise floor read from the data %.4g\n", floor, d.noise_floor);
    for (const auto& k : d.candidates)
        if (k.refitted || k.explained_share > 0.02)
            std::printf("  %-45s share %5.1f %%  refit cost %-10.4g strength %-10.4g %s\n", k.effect.name.c_str(),
                        100 * k.explained_share, k.error_after_refit, k.strength, k.verdictText().c_str());
    ASSERT_EQ(altered, 9) << "three axes in each of three tests";
    ASSERT_FALSE(d.accepted.empty()) << "nothing accepted; residual " << d.residual_kind.kind << " at " << d.residual_kind.where;
    EXPECT_EQ(d.accepted.front(), "sensor_lag:foot_accelerometer");
    const diagnose::CandidateResult& lag = candidate(d, d.accepted.front());
    EXPECT_NEAR(lag.strength, tau, 0.2 * tau);
    EXPECT_LE(d.steps.back().cost, 1.5 * d.noise_floor)
        << "cost " << d.steps.front().cost << " -> " << d.steps.back().cost << ", noise floor " << d.noise_floor;
    EXPECT_GT(d.steps.back().iso_total, d.steps.front().iso_total);
    // The entry written into the model: one sensor_dynamics on the transducer.
    ASSERT_EQ(d.accepted_effects.size(), 1u);
    ASSERT_EQ(d.accepted_effects[0].adds.size(), 1u);
    EXPECT_EQ(d.accepted_effects[0].adds[0].type, "sensor_dynamics");
    EXPECT_EQ(d.accepted_effects[0].adds[0].refs.at("quantity"), "foot_accelerometer");
}
