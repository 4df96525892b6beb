// One hidden-effect test per catalogue effect (the confusion matrix of
// docs/diagnose.md): synthetic measurements from the model with that effect at
// a random strength within its physical range, 1 % noise, CFC 60 and the base
// parameters a few percent off, on tests that excite it. The diagnosis must
// rank the hidden effect first (within the first two for a documented
// look-alike pair), recover its strength within 20 % and bring the error down
// to the noise floor (the cost at the truth itself). Each case writes its row
// to THORLX_CONFUSION_DIR; scripts/confusion_matrix.py assembles the matrix.

#include <algorithm>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "diagnose_test_support.h"

using namespace thorlx;
using namespace thorlx::test;

namespace {

struct EffectCase {
    std::string effect;          ///< catalogue name
    double low, high;            ///< physical range of the hidden strength (SI); a random sign when low < 0 < high
    std::vector<std::string> tests;
    std::map<std::string, bool> options;  ///< switched on in the truth (the effect's model option)
};

// Ranges: a few times the screening probe, what a worn or mis-set dummy shows.
const std::vector<EffectCase> kCases = {
    {"achilles_hysteresis", 80, 250, {"ball3", "achilles2", "heel1"}, {}},
    {"capstan_friction", 0.15, 0.5, {"ball3", "achilles1", "achilles2"}, {}},
    {"achilles_preload", 60, 200, {"ball3", "achilles2", "heel1"}, {}},
    {"ankle_dorsi_coulomb", 2, 6, {"ball1", "ball3", "achilles2"}, {}},
    {"ankle_dorsi_viscous", 1, 4, {"ball1", "ball3", "achilles2"}, {}},
    {"ankle_eversion_coulomb", 1, 3, {"quick_inversion_eversion", "ball3"}, {}},
    {"ankle_ie_coulomb", 0.5, 2, {"quick_internal_external", "ball3"}, {}},
    {"tibia_slider_coulomb", 60, 200, {"heel1", "heel2", "ball3"}, {}},
    {"ankle_pin_rubber_supports", 20, 80, {"ball1", "ball3", "achilles2"}, {}},
    {"heel_rate_stiffening", 0.3, 1.0, {"heel1", "heel2", "ball3"}, {}},
    {"ball_rate_stiffening", 0.3, 1.0, {"ball1", "ball2", "ball3"}, {}},
    {"dorsi_bottoming", 200, 800, {"ball1", "ball2", "achilles2"}, {}},
    {"gravity", 5, 12, {"heel1", "ball3", "achilles2"}, {}},
    {"tibia_skin", 0.5, 1.5, {"heel1", "heel2", "ball3"}, {{"tibia_skin", true}}},
    {"lower_cell_offset", -150, 150, {"heel1", "heel2", "ball3"}, {}},
    {"lower_cell_gain", -0.08, 0.08, {"heel1", "heel2", "ball3"}, {}},
    {"achilles_cell_offset", -150, 150, {"achilles1", "achilles2", "ball3"}, {}},
    {"achilles_cell_gain", -0.08, 0.08, {"achilles1", "achilles2", "ball3"}, {}},
};

// A strength drawn in [low, high]; for signed ranges at least 30 % of the bound
// in magnitude (a strength near zero is no effect to find).
double drawStrength(const EffectCase& c, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    if (c.low >= 0) return std::uniform_real_distribution<double>(c.low, c.high)(rng);
    const double m = std::uniform_real_distribution<double>(0.3, 1.0)(rng) * c.high;
    return std::bernoulli_distribution(0.5)(rng) ? m : -m;
}

void PrintTo(const EffectCase& c, std::ostream* os) { *os << c.effect; }

class HiddenEffect : public ::testing::TestWithParam<EffectCase> {};

}  // namespace

TEST_P(HiddenEffect, IsRankedFirstRecoveredAndTheErrorFallsToTheNoiseFloor) {
    const EffectCase& ec = GetParam();
    const std::vector<diagnose::CandidateEffect> catalogue = diagnose::builtinCatalogue();
    const auto it = std::find_if(catalogue.begin(), catalogue.end(), [&](const auto& e) { return e.name == ec.effect; });
    ASSERT_NE(it, catalogue.end());
    const diagnose::CandidateEffect& effect = *it;
    const std::uint64_t seed = 1000 + std::uint64_t(it - catalogue.begin());
    const double truth = drawStrength(ec, seed);

    HiddenCase c{perturbedBase(), ec.tests};
    c.hidden[effect.strength] = truth;
    c.truth_options = ec.options;
    c.seed = seed;
    c.max_effects = 1;
    double floor = 0;
    const diagnose::Diagnosis d = runHiddenCase(c, "matrix_" + ec.effect, &floor);

    std::vector<std::string> order;
    for (const auto& r : d.rounds.at(0).screened) order.push_back(r.effect.name);
    const std::string first = d.accepted.empty() ? "(nothing)" : d.accepted.front();
    const std::size_t rank = std::size_t(std::find(order.begin(), order.end(), ec.effect) - order.begin()) + 1;
    const bool lookalike_first = std::count(effect.lookalikes.begin(), effect.lookalikes.end(), first) > 0;
    double fitted = 0, stderr_si = 0;
    for (const auto& r : d.candidates)
        if (r.effect.name == ec.effect) { fitted = r.strength; stderr_si = r.strength_stderr; }

    // The row of the confusion matrix, whatever the verdict.
    nlohmann::json row = {{"hidden", ec.effect}, {"true_strength", truth}, {"first", first}, {"rank", rank},
                          {"accepted", d.accepted}, {"fitted_strength", first == ec.effect ? fitted : 0.0},
                          {"strength_stderr", stderr_si}, {"cost_base", d.steps.front().cost},
                          {"cost_final", d.steps.back().cost}, {"noise_floor", floor}, {"tests", ec.tests},
                          {"screening_top3", std::vector<std::string>(order.begin(), order.begin() + std::min<std::size_t>(3, order.size()))},
                          {"simulations", d.simulations}, {"wall_s", d.wall_s}};
    std::filesystem::create_directories(THORLX_CONFUSION_DIR);
    std::ofstream(std::string(THORLX_CONFUSION_DIR) + "/" + ec.effect + ".json") << row.dump(2) << "\n";

    ASSERT_FALSE(d.accepted.empty()) << "nothing accepted; screening: " << order.front() << ", " << order.at(1);
    if (first == ec.effect) {
        EXPECT_NEAR(fitted, truth, 0.2 * std::abs(truth)) << ec.effect;
    } else {
        EXPECT_TRUE(lookalike_first) << "first accepted " << first << ", not " << ec.effect << " nor a documented look-alike";
        EXPECT_LE(rank, 2u) << ec.effect << " screened " << rank << "th";
    }
    EXPECT_LT(d.steps.back().cost, 1.5 * floor) << "cost " << d.steps.front().cost << " -> " << d.steps.back().cost
                                                 << ", noise floor " << floor;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, HiddenEffect,
                         ::testing::ValuesIn(selectedCases(kCases, [](const EffectCase& c) { return c.effect; })),
                         [](const ::testing::TestParamInfo<EffectCase>& i) { return i.param.effect; });
