// The catalogue of candidate effects: each reduces exactly (bit for bit) to the
// base model at zero strength, and each changes the channels when switched on.

#include <cmath>

#include <gtest/gtest.h>

#include "sim_test_support.h"

using namespace thorlx;
using namespace thorlx::test;

namespace {

RunResult runWith(const ModelDescription& m, const Scenario& sc, const std::map<std::string, double>& params = {}) {
    LegConfiguration cfg = sc.leg;
    for (const auto& kv : params) cfg.parameters[kv.first] = kv.second;
    const Leg leg(m, cfg);
    RunOptions o;
    o.duration = 0.04;
    o.output_rate = sc.output_rate;
    o.solver = sc.solver;
    return simulate(leg, bundledTable(), o);
}

// Largest relative difference over the channels both runs have.
double maxDifference(const RunResult& a, const RunResult& b) {
    double worst = 0;
    for (std::size_t k = 0; k < a.channels.channels.size(); ++k) {
        const Channel& ca = a.channels.channels[k];
        const Channel* cb = b.channels.find(ca.iso_code);
        if (!cb || ca.iso_code.compare(2, 4, "ENRG") == 0) continue;
        double peak = 0, d = 0;
        for (std::size_t i = 0; i < ca.values.size(); ++i) {
            peak = std::max(peak, std::abs(ca.values[i]));
            d = std::max(d, std::abs(ca.values[i] - cb->values[i]));
        }
        if (peak > 0) worst = std::max(worst, d / peak);
    }
    return worst;
}

bool bitIdentical(const RunResult& a, const RunResult& b) {
    if (a.channels.channels.size() != b.channels.channels.size()) return false;
    for (std::size_t k = 0; k < a.channels.channels.size(); ++k)
        if (a.channels.channels[k].values != b.channels.channels[k].values) return false;
    return true;
}

const char* const kSeparateElements[] = {"ankle_dorsi_friction", "ankle_eversion_friction", "ankle_ie_friction",
                                         "tibia_slider_friction", "ankle_pin_rubber_supports",
                                         "lower_cell_fz_calibration", "achilles_cell_calibration"};

}  // namespace

TEST(Catalogue, ZeroStrengthElementsAreTheBaseModelBitForBit) {
    const ModelDescription with = readModelFile(sourcePath("models/thorlx_left.urdf"));
    ModelDescription without = with;
    for (const char* name : kSeparateElements) {
        auto it = std::find_if(without.forces.begin(), without.forces.end(), [&](auto& f) { return f.name == name; });
        ASSERT_NE(it, without.forces.end()) << name;
        without.forces.erase(it);
    }
    without.globals.erase("gravity_magnitude");
    for (const char* test : {"ball3", "heel1"}) {
        const Scenario sc = bundledScenario(test);
        EXPECT_TRUE(bitIdentical(runWith(with, sc), runWith(without, sc))) << test;
    }
}

TEST(Catalogue, EveryEffectChangesTheChannelsWhenSwitchedOn) {
    const ModelDescription m = readModelFile(sourcePath("models/thorlx_left.urdf"));
    const Scenario sc = bundledScenario("ball3");
    const RunResult base = runWith(m, sc);
    const std::vector<std::pair<std::string, double>> effects = {
        {"achilles_cable.hysteresis_force", 100},       {"achilles_cable.capstan_friction", 0.3},
        {"achilles_cable.preload", 100},                {"ankle_dorsi_friction.coulomb", 2},
        {"ankle_dorsi_friction.viscous", 1},            {"tibia_slider_friction.coulomb", 50},
        {"ankle_pin_rubber_supports.stiffness", 20},   {"ball_of_foot_skin.rate_stiffening", 0.3},
        {"ankle_dorsi_soft_stop.bottoming_stiffness", 200}, {"gravity_magnitude", 9.81},
        {"lower_cell_fz_calibration.offset", 50},       {"lower_cell_fz_calibration.gain_error", 0.05},
        {"achilles_cell_calibration.gain_error", 0.05},
    };
    for (const auto& [path, strength] : effects) {
        std::map<std::string, double> p{{path, strength}};
        if (path == "ankle_dorsi_soft_stop.bottoming_stiffness") p["ankle_dorsi_soft_stop.bottoming_angle"] = 0.2;
        const RunResult on = runWith(m, sc, p);
        ASSERT_TRUE(on.completed) << path << ": " << on.failure;
        EXPECT_GT(maxDifference(base, on), 1e-3) << path;
    }
}

// The tibia_skin effect switches the skin option on and scales the sleeve from 0:
// at 0 it must be the leg without the skin (the knee is clamped in these tests,
// so the skin's mass, welded to the knee, moves nothing).
TEST(Catalogue, TibiaSkinAtZeroScaleIsTheLegWithoutIt) {
    const ModelDescription m = readModelFile(sourcePath("models/thorlx_left.urdf"));
    for (const char* test : {"heel1", "ball3"}) {
        Scenario off = bundledScenario(test);
        off.leg.options["tibia_skin"] = false;
        Scenario on = off;
        on.leg.options["tibia_skin"] = true;
        EXPECT_TRUE(bitIdentical(runWith(m, off), runWith(m, on, {{"tibia_skin.force_scale", 0}}))) << test;
        EXPECT_GT(maxDifference(runWith(m, off), runWith(m, on, {{"tibia_skin.force_scale", 0.5}})), 1e-3) << test;
    }
}
