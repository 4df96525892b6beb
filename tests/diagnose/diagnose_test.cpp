// Hidden-effect tests: synthetic measurements from the model with one effect
// at a strength within its range (or none), 1 % noise, CFC 60, and the base
// parameters perturbed by a few percent. The diagnosis must name the hidden
// effect first (within the first two for a documented look-alike pair), recover
// its strength within 20 %, and accept nothing when nothing is hidden.

#include <algorithm>

#include <gtest/gtest.h>

#include "diagnose_test_support.h"

using namespace thorlx;
using namespace thorlx::test;

TEST(Diagnose, FindsAHiddenAchillesHysteresis) {
    HiddenCase c{perturbedBase(), {"ball3", "achilles2", "heel1"}};
    c.hidden["achilles_cable.hysteresis_force"] = 120;
    const diagnose::Diagnosis d = runHiddenCase(c, "hysteresis");
    ASSERT_FALSE(d.accepted.empty()) << "nothing accepted";
    EXPECT_EQ(d.accepted.front(), "achilles_hysteresis");
    EXPECT_NEAR(candidate(d, "achilles_hysteresis").strength, 120, 0.2 * 120);
    EXPECT_LT(d.steps.back().cost, 0.2 * d.steps.front().cost);  // the error falls
}

TEST(Diagnose, FindsAHiddenLoadCellOffsetOrItsLookAlike) {
    HiddenCase c{perturbedBase(), {"ball3", "heel1", "heel2"}};
    c.hidden["lower_cell_fz_calibration.offset"] = -60;
    const diagnose::Diagnosis d = runHiddenCase(c, "offset");
    ASSERT_FALSE(d.accepted.empty()) << "nothing accepted";
    // Documented look-alike: Achilles preload.
    EXPECT_TRUE(d.accepted.front() == "lower_cell_offset" || d.accepted.front() == "achilles_preload") << d.accepted.front();
    if (d.accepted.front() == "lower_cell_offset") EXPECT_NEAR(candidate(d, "lower_cell_offset").strength, -60, 12);
}

TEST(Diagnose, FindsTwoHiddenEffectsAtOnce) {
    HiddenCase c{perturbedBase(), {"ball3", "achilles2", "heel1", "heel2"}};
    c.hidden["achilles_cable.hysteresis_force"] = 150;
    c.hidden["tibia_slider_friction.coulomb"] = 150;
    // Two catalogue effects: the catalogue alone (the families beside a catalogue effect are
    // DiagnoseFamilies.FindsACatalogueEffectBesideAnUncataloguedOne's; with them this case
    // took 168 s of the test budget, issue 23).
    c.families = false;
    c.learn_laws = false;
    const diagnose::Diagnosis d = runHiddenCase(c, "two");
    ASSERT_EQ(d.accepted.size(), 2u) << (d.accepted.empty() ? "nothing" : d.accepted.front());
    EXPECT_TRUE(std::count(d.accepted.begin(), d.accepted.end(), "achilles_hysteresis"));
    EXPECT_TRUE(std::count(d.accepted.begin(), d.accepted.end(), "tibia_slider_coulomb"));
}

TEST(Diagnose, AcceptsNothingWhenNothingIsHidden) {
    const diagnose::Diagnosis d = runHiddenCase({perturbedBase(), {"ball3", "achilles2", "heel1"}}, "null");
    EXPECT_TRUE(d.accepted.empty()) << "accepted " << (d.accepted.empty() ? "" : d.accepted.front());
    // A residual at the floor is called noise, and the floor is read from the data.
    EXPECT_EQ(d.residual_kind.kind, "noise") << d.residual_kind.where;
    EXPECT_LT(d.residual_kind.floor_multiple, 1.5);
    // The validation floor (V&V 20) adds the base fit's parameter uncertainty: about p noise
    // variances for parameters fitted to these data, a small share of the floor.
    EXPECT_GT(d.validation_floor, d.noise_floor);
    EXPECT_LT(d.validation_floor, 1.05 * d.noise_floor);
    EXPECT_NEAR(d.residual_kind.validation_multiple, d.residual_kind.floor_multiple * d.noise_floor / d.validation_floor, 1e-12);
}
