// Hidden effects that are NOT entries of the named catalogue: each is an element
// only the truth has (a compliant knee fixture, cross-talk in a load cell, a dead
// band in a stop, a heavier foot, a late channel, a faster impactor, a gain error
// of a channel the catalogue has no entry for), in data made like the bundled measurements (1 %
// noise, CFC 60, base parameters a few percent off). The diagnosis, falling back
// on the generic families of the model's structure, must accept the family of
// the right kind at the right place, recover its strength within 20 %, bring the
// cost to within 1.5 times the noise floor (the cost at the truth itself) and
// raise the ISO/TS 18571 total. Each case writes its row of the families'
// confusion matrix to THORLX_CONFUSION_DIR (scripts/confusion_matrix.py).

#include <algorithm>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "diagnose_test_support.h"

using namespace thorlx;
using namespace thorlx::test;

namespace {

struct FamilyCase {
    std::string id;                   ///< the case's name
    ForceElementDescription hidden;   ///< what only the truth has
    std::string strength_param;       ///< the hidden element's parameter that is the strength
    std::string expected;             ///< the family that describes it
    std::vector<std::string> tests;
};

const std::vector<FamilyCase>& cases() {
    static const std::vector<FamilyCase> c = {
        // A fixture of 4 MN/m along the tibia axis (the impacts load it axially), lightly damped.
        {"compliant_knee_fixture",
         siElement("mount_compliance", "fixture", {{"axis", "z"}}, {{"compliance", 2.5e-7, "m/N"}, {"damping_ratio", 0.25, "1"}}),
         "compliance", "series_compliance:knee_mount_z", {"heel1", "ball3"}},
        // 6 mm of the lower cell's Fz read as My (a six-axis cell's cross-talk).
        {"lower_cell_cross_talk",
         siElement("sensor_cross_talk", "ct", {{"quantity", "lower_load_cell.My"}, {"source", "lower_load_cell.Fz"}},
                   {{"coefficient", 0.006, "m"}}),
         "coefficient", "cross_talk:lower_load_cell.My<-Fz", {"heel1", "ball3"}},
        // 2 degrees of free play before the eversion stop engages.
        {"eversion_stop_dead_band",
         siElement("soft_stop_deviation", "worn", {{"stop", "ankle_eversion_soft_stop"}},
                   {{"free_play", 0.035, "rad"}, {"shift", 0, "rad"}, {"positive_scale_error", 0, "1"}, {"negative_scale_error", 0, "1"}}),
         "free_play", "stop_free_play:ankle_eversion_soft_stop", {"quick_inversion_eversion", "quick_inversion_eversion_low"}},
        // The foot 25 % heavier than the model's (its mass and inertia alike).
        {"heavier_foot", siElement("link_mass_error", "foot_mass", {{"link", "foot"}}, {{"scale_error", 0.25, "1"}}),
         "scale_error", "mass_error:foot", {"ball3", "heel1"}},
        // The lower cell's Fz channel 0.5 ms late (an amplifier's group delay).
        {"lower_cell_fz_lag",
         siElement("sensor_dynamics", "delay", {{"quantity", "lower_load_cell.Fz"}}, {{"lag", 5e-4, "s"}, {"time_constant", 0, "s"}}),
         "lag", "sensor_lag:lower_load_cell.Fz", {"heel1", "heel2"}},
        // The impactor 0.2 m/s faster than the scenarios say.
        {"faster_impactor",
         siElement("impactor_deviation", "speed", {}, {{"mass_error", 0, "kg"}, {"speed_error", 0.2, "m/s"},
                                                      {"aim_offset_x", 0, "m"}, {"aim_offset_y", 0, "m"}}),
         "speed_error", "setup:impactor_speed", {"ball3", "heel1"}},
        // The upper cell's Fz reading 6 % high (the catalogue's gains are the lower and Achilles cells').
        {"upper_cell_gain",
         siElement("sensor_calibration", "gain", {{"quantity", "upper_load_cell.Fz"}}, {{"offset", 0, "N"}, {"gain_error", 0.06, "1"}}),
         "gain_error", "sensor_gain:upper_load_cell.Fz", {"heel1", "heel2"}},
        // The eversion stop's curve 0.03 rad (1.7 deg) off its zero. (The same shift of the
        // dorsi stop in ball3 and heel1 is taken for dorsi Coulomb friction, which leaves 5.7
        // times the floor, then called systematic: docs/diagnose.md, "Measured".)
        {"eversion_stop_shift",
         siElement("soft_stop_deviation", "shifted", {{"stop", "ankle_eversion_soft_stop"}},
                   {{"free_play", 0, "rad"}, {"shift", 0.03, "rad"}, {"positive_scale_error", 0, "1"}, {"negative_scale_error", 0, "1"}}),
         "shift", "stop_shift:ankle_eversion_soft_stop", {"quick_inversion_eversion", "quick_inversion_eversion_low"}},
        // One side of the eversion stop 40 % stiffer (a hardened bumper). Not the dorsi stop's:
        // its moment_scale is a base parameter, and with it one side 40 % stiffer is the same
        // curve as the whole stop stiffer and the other side 29 % softer.
        {"eversion_stop_one_side_stiffer",
         siElement("soft_stop_deviation", "hard_side", {{"stop", "ankle_eversion_soft_stop"}},
                   {{"free_play", 0, "rad"}, {"shift", 0, "rad"}, {"positive_scale_error", 0.4, "1"}, {"negative_scale_error", 0, "1"}}),
         "positive_scale_error", "stop_scale_positive:ankle_eversion_soft_stop",
         {"quick_inversion_eversion", "quick_inversion_eversion_low"}},
        // The heel pad losing more energy than the model's Hunt-Crossley damping (0.1 s/m): 0.16 s/m.
        {"heel_pad_damping",
         siElement("contact_deviation", "lossy_heel", {{"contact", "heel_pad"}}, {{"stiffness_scale_error", 0, "1"}, {"damping_error", 0.06, "s/m"}}),
         "damping_error", "contact_damping:heel_pad", {"heel1", "heel2"}},
        // The upper cell's Fz zeroed 60 N off.
        {"upper_cell_offset",
         siElement("sensor_calibration", "zero", {{"quantity", "upper_load_cell.Fz"}}, {{"offset", 60, "N"}, {"gain_error", 0, "1"}}),
         "offset", "sensor_offset:upper_load_cell.Fz", {"heel1", "heel2"}},
        // The Achilles cell's amplifier filtering at about 160 Hz (time constant 1 ms).
        {"achilles_cell_lowpass",
         siElement("sensor_dynamics", "slow_amp", {{"quantity", "achilles_cable.tension"}}, {{"lag", 0, "s"}, {"time_constant", 1e-3, "s"}}),
         "time_constant", "sensor_lowpass:achilles_cable.tension", {"achilles1", "achilles2"}},
        // The impactor 0.5 kg heavier than the scenarios say, in tests with a 5 and an 8.3 kg
        // impactor (with one mass, 0.5 kg and 10 % are one effect and either name is right).
        {"heavier_impactor",
         siElement("impactor_deviation", "mass", {}, {{"mass_error", 0.5, "kg"}, {"speed_error", 0, "m/s"},
                                                    {"aim_offset_x", 0, "m"}, {"aim_offset_y", 0, "m"}}),
         "mass_error", "setup:impactor_mass", {"ball3", "achilles1"}},
    };
    return c;
}

void PrintTo(const FamilyCase& c, std::ostream* os) { *os << c.id; }

class HiddenFamily : public ::testing::TestWithParam<FamilyCase> {};

}  // namespace

TEST_P(HiddenFamily, IsNamedByKindAndPlaceRecoveredAndTheErrorFallsToTheNoiseFloor) {
    const FamilyCase& fc = GetParam();
    HiddenCase c{perturbedBase(), fc.tests};
    c.truth_elements = {fc.hidden};
    c.max_effects = 1;
    double floor = 0;
    const diagnose::Diagnosis d = runHiddenCase(c, "family_" + fc.id, &floor);
    const double truth = fc.hidden.params.at(fc.strength_param).value;
    const std::string first = d.accepted.empty() ? "(nothing)" : d.accepted.front();
    const double fitted = d.accepted.empty() ? 0.0 : candidate(d, first).strength;

    nlohmann::json row = {{"hidden", fc.id}, {"expected", fc.expected}, {"true_strength", truth}, {"first", first},
                          {"accepted", d.accepted}, {"fitted_strength", fitted}, {"cost_base", d.steps.front().cost},
                          {"cost_final", d.steps.back().cost}, {"noise_floor", floor}, {"noise_floor_estimated", d.noise_floor},
                          {"iso_before", d.steps.front().iso_total}, {"iso_after", d.steps.back().iso_total},
                          {"residual_kind", d.residual_kind.kind}, {"tests", fc.tests}, {"simulations", d.simulations},
                          {"wall_s", d.wall_s}};
    std::filesystem::create_directories(THORLX_CONFUSION_DIR);
    std::ofstream(std::string(THORLX_CONFUSION_DIR) + "/family_" + fc.id + ".json") << row.dump(2) << "\n";

    ASSERT_EQ(first, fc.expected) << "residual: " << d.residual_kind.kind << " at " << d.residual_kind.where;
    EXPECT_NEAR(fitted, truth, 0.2 * std::abs(truth));
    EXPECT_LT(d.steps.back().cost, 1.5 * floor) << "cost " << d.steps.front().cost << " -> " << d.steps.back().cost
                                                 << ", noise floor " << floor;
    EXPECT_GT(d.steps.back().iso_total, d.steps.front().iso_total);
    // The floor read from the data agrees with the true one (the cost at the truth).
    EXPECT_NEAR(d.noise_floor / floor, 1.0, 0.3);
    // The accepted family is a model entry at its fitted strength.
    ASSERT_EQ(d.accepted_effects.size(), 1u);
    ASSERT_EQ(d.accepted_effects[0].adds.size(), 1u);
    const auto& entry = d.accepted_effects[0].adds[0];
    EXPECT_DOUBLE_EQ(entry.params.at(d.accepted_effects[0].strength.substr(entry.name.size() + 1)).value, fitted);
}

INSTANTIATE_TEST_SUITE_P(Families, HiddenFamily,
                         ::testing::ValuesIn(selectedCases(cases(), [](const FamilyCase& c) { return c.id; })),
                         [](const ::testing::TestParamInfo<FamilyCase>& i) { return i.param.id; });

// Without the families the same systematic residual is never called noise: it is
// "systematic", stated against the floor, with its test, channel and window.
TEST(DiagnoseFamilies, ASystematicResidualIsNeverCalledNoise) {
    HiddenCase c{perturbedBase(), {"heel1", "ball3"}};
    c.truth_elements = {cases()[0].hidden};
    c.families = false;
    c.max_effects = 1;
    const diagnose::Diagnosis d = runHiddenCase(c, "family_off");
    EXPECT_TRUE(d.accepted.empty());
    EXPECT_NE(d.residual_kind.kind, "noise") << d.residual_kind.where;
    EXPECT_GT(d.residual_kind.floor_multiple, 3.0);
    EXPECT_FALSE(d.residual_kind.test.empty());
    EXPECT_FALSE(d.residual_kind.channel.empty());
    EXPECT_LT(d.residual_kind.window_start, d.residual_kind.window_end);
    EXPECT_GT(d.residual_kind.window_multiple, 3.0);
}

// A catalogue effect hidden together with an uncatalogued one: both are found.
TEST(DiagnoseFamilies, FindsACatalogueEffectBesideAnUncataloguedOne) {
    HiddenCase c{perturbedBase(), {"ball3", "achilles2", "heel1"}};
    c.hidden["achilles_cable.hysteresis_force"] = 120;
    c.truth_elements = {cases()[1].hidden};  // the lower cell's cross-talk
    c.max_effects = 3;
    double floor = 0;
    const diagnose::Diagnosis d = runHiddenCase(c, "family_two", &floor);
    EXPECT_TRUE(std::count(d.accepted.begin(), d.accepted.end(), "achilles_hysteresis"));
    EXPECT_TRUE(std::count(d.accepted.begin(), d.accepted.end(), "cross_talk:lower_load_cell.My<-Fz"));
    EXPECT_LT(d.steps.back().cost, 1.5 * floor);
}
