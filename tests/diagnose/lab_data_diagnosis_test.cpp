// The diagnosis on data as labs hand them over (issue 26): a set recorded at 1 kHz
// finds the hidden hysteresis the 10 kHz set finds (the noise read at the lab's own
// instants and with the shape its processing gave it), and a null set with what labs'
// records carry besides the leg (20 ms before time zero, a zero offset, 50 Hz mains hum
// and a slow drift; no hidden effect) accepts nothing mechanical.

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "diagnose_test_support.h"
#include "thorlx/synthetic_measurement.h"

using namespace thorlx;
using namespace thorlx::test;

namespace {

double peakOf(const std::vector<double>& v) {
    double p = 0;
    for (double x : v) p = std::max(p, std::fabs(x));
    return p;
}

void printCandidates(const diagnose::Diagnosis& d) {
    for (const auto& k : d.candidates)
        if (k.refitted || k.explained_share > 0.02)
            std::printf("  %-45s share %5.1f %%  refit cost %-10.4g strength %-10.4g %s\n", k.effect.name.c_str(),
                        100 * k.explained_share, k.error_after_refit, k.strength, k.verdictText().c_str());
    std::printf("  residual: %s (%s)\n", d.residual_kind.kind.c_str(), d.residual_kind.where.c_str());
}

}  // namespace

TEST(DiagnoseLabData, ASetRecordedAt1kHzFindsTheHysteresisThe10kHzSetFinds) {
    HiddenCase c{perturbedBase(), {"ball3", "achilles2", "heel1"}};
    c.hidden["achilles_cable.hysteresis_force"] = 120;
    c.max_effects = 1;
    c.lab_record = [](ChannelSet& cs) {  // every 10th sample of the CFC 60 record
        for (Channel& ch : cs.channels) {
            std::vector<double> kept;
            for (std::size_t i = 0; i < ch.values.size(); i += 10) kept.push_back(ch.values[i]);
            ch.values = kept;
        }
        cs.dt *= 10;
    };
    const diagnose::Diagnosis d = runHiddenCase(c, "lab_1khz");
    printCandidates(d);
    for (const auto& n : d.noise) EXPECT_EQ(n.method, "spectrum, decimated") << n.test << " " << n.channel;
    ASSERT_FALSE(d.accepted.empty()) << "nothing accepted; residual " << d.residual_kind.kind;
    EXPECT_EQ(d.accepted.front(), "achilles_hysteresis");
    EXPECT_NEAR(candidate(d, "achilles_hysteresis").strength, 120, 0.25 * 120);
    EXPECT_LT(d.steps.back().cost, 0.3 * d.steps.front().cost);
}

TEST(DiagnoseLabData, ANullSetWithPreEventOffsetHumAndDriftAcceptsNothingMechanical) {
    HiddenCase c{perturbedBase(), {"ball3", "achilles2", "heel1"}};
    unsigned test_index = 0;
    c.post_process = [&](ChannelSet& cs) {
        std::mt19937_64 rng(100 + test_index);
        const double phase = 2 * M_PI * (0.17 + 0.31 * test_index++);  // the mains' phase at each test's trigger
        std::normal_distribution<double> normal;
        const std::size_t pre = 200;  // 20 ms at 10 kHz
        for (Channel& ch : cs.channels) {
            const double p = peakOf(ch.values);
            const bool transducer = ch.iso_code.substr(12, 2) == "FO" || ch.iso_code.substr(12, 2) == "MO" ||
                                    ch.iso_code.substr(12, 2) == "AC";
            std::vector<double> x(pre);
            for (double& v : x) v = ch.values.front() + 0.01 * p * normal(rng);
            x.insert(x.end(), ch.values.begin(), ch.values.end());
            for (std::size_t i = 0; i < x.size(); ++i) {
                const double t = -0.02 + double(i) * cs.dt;
                x[i] += 0.01 * p * std::sin(2 * M_PI * 50 * t + phase)  // mains hum
                        + 0.005 * p * (t + 0.02) / 0.1                   // thermal drift
                        + (transducer ? 0.04 * p : 0.0);                 // a zero offset the lab removes
            }
            ch.values = x;
        }
        cs.t0 = -0.02;
    };
    const diagnose::Diagnosis d = runHiddenCase(c, "lab_null_hum");
    printCandidates(d);
    int from_pre_event = 0;
    for (const auto& n : d.noise) from_pre_event += n.method == "pre-event";
    EXPECT_GT(from_pre_event, 0) << "the hum is in the pre-event scatter";
    for (const std::string& a : d.accepted) {
        const auto& k = candidate(d, a);
        const bool instrument = k.effect.kind == "offset" || k.effect.kind == "gain" || k.effect.kind == "lag" ||
                                k.effect.kind == "low-pass" || k.effect.kind == "cross-talk";
        EXPECT_TRUE(instrument) << "a mechanical effect accepted from hum and drift: " << a << " (" << k.effect.kind << ")";
    }
}
