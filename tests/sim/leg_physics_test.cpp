// The leg against the physics and the public figures it must reproduce.

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "sim_test_support.h"
#include "thorlx/compare/injury_criteria.h"
#include "thorlx/forces/tabulated_curve.h"
#include "thorlx/run_outputs.h"

using namespace thorlx;
using namespace thorlx::test;

// ---- masses (seed Table 1 components; Table 3 FE-model column as the target) ----

namespace {
double linkMass(const ModelDescription& m, const std::string& link) { return m.findLink(link)->mass; }
double componentMass(const ModelDescription& m, const std::string& name) {
    for (const auto& l : m.links)
        for (const auto& c : l.components)
            if (c.name == name) return c.mass;
    throw std::runtime_error("no component " + name);
}
}  // namespace

TEST(LegMasses, TibiaTotalWithinHalfAPercentOfTable3) {
    const ModelDescription m = readModelFile(sourcePath("models/thorlx_left.urdf"));
    double tibia = 0;  // knee clevis to the ankle: every link above the dorsi-plantar pin, skin excluded
    for (const char* l : {"knee_clevis", "upper_tibia", "lower_tibia", "achilles_assembly", "lower_cell_torque_base", "ankle_ie_rotor"})
        tibia += linkMass(m, l);
    EXPECT_NEAR(tibia, 2.86, 0.005 * 2.86) << "tibia total " << tibia << " kg";
}

TEST(LegMasses, Table3RowsThatMapToTable1Components) {
    const ModelDescription m = readModelFile(sourcePath("models/thorlx_left.urdf"));
    auto c = [&](const char* n) { return componentMass(m, n); };
    const double rounding = 0.0005;  // Table 3 prints three decimals
    EXPECT_NEAR(c("upr_Tibia_LoadCell1") + c("upr_Tibia_LoadCell2"), 0.550, rounding);
    EXPECT_NEAR(c("lwr_Tibia_LoadCell1") + c("lwr_Tibia_LoadCell2"), 0.591, rounding);
    EXPECT_NEAR(c("Knee_Clevis"), 0.237, rounding);
    EXPECT_NEAR(c("upr_Tibia_Tube"), 0.058, rounding);
    EXPECT_NEAR(c("lwr_Tibia_Tube"), 0.180, rounding);
    EXPECT_NEAR(c("Tibia_skin"), 0.550, rounding);
    // Foot rows: composite plate, Achilles mounting plate, heel pad, foot skin.
    EXPECT_NEAR(c("Foot_Composite_Sole"), 0.177, rounding);
    EXPECT_NEAR(c("Achilles_lwr_Mountng_Post"), 0.055, rounding);
    EXPECT_NEAR(c("Heel_Padding"), 0.035, rounding);
    EXPECT_NEAR(c("Foot"), 0.325, rounding);
}

TEST(LegMasses, BuiltLegCarriesEveryLinkOnce) {
    const ModelDescription m = readModelFile(sourcePath("models/thorlx_left.urdf"));
    double all = 0;
    for (const auto& l : m.links)
        if (l.name != "tibia_skin") all += l.mass;
    LegConfiguration cfg;
    const Leg leg(m, cfg);
    EXPECT_NEAR(leg.calcLegMass(), all, 1e-12);
    cfg.options["tibia_skin"] = true;
    EXPECT_NEAR(Leg(m, cfg).calcLegMass(), all + 0.55, 1e-12);
}

// ---- energy ----

class EveryScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryScenario, ConservesEnergyWithoutDissipation) {
    Scenario sc = bundledScenario(GetParam());
    sc.leg.dissipation = false;
    sc.solver.accuracy = 1e-9;
    const RunResult r = runScenario(sc, bundledTable());
    ASSERT_TRUE(r.completed) << r.failure;
    EXPECT_LT(r.energy_error, 1e-6) << "relative to " << r.energy_reference << " J";
    EXPECT_LT(maxOf(channelOf(r, "energy.dissipated")), 1e-12);
}

TEST_P(EveryScenario, BalancesEnergyWithDissipation) {
    const Scenario sc = bundledScenario(GetParam());
    const RunResult r = runScenario(sc, bundledTable());
    ASSERT_TRUE(r.completed) << r.failure;
    EXPECT_LT(r.energy_error, 1e-3) << "relative to " << r.energy_reference << " J";
    // Dissipation is real: a correlation test loses energy.
    EXPECT_GT(channelOf(r, "energy.dissipated").back(), 0.01 * r.energy_reference);
}

INSTANTIATE_TEST_SUITE_P(Bundled, EveryScenario,
                         ::testing::Values("ball1", "ball2", "ball3", "heel1", "heel2", "achilles1", "achilles2",
                                           "achilles3", "skin1", "skin2", "cert_inversion_eversion", "sled_deceleration"));

// ---- certification corridors (reference.md section 1) ----

TEST(Certification, Ball1PeaksInsideTheCorridors) {
    const RunResult r = runScenario(bundledScenario("ball1"), bundledTable());
    ASSERT_TRUE(r.completed) << r.failure;
    const double compression = -minOf(channelOf(r, "lower_load_cell.Fz"));
    const double moment = -minOf(channelOf(r, "ankle_dorsi.moment_from_lower_load_cell"));
    EXPECT_GE(compression, 3058);
    EXPECT_LE(compression, 3738);
    EXPECT_GE(moment, 76.2);
    EXPECT_LE(moment, 93.2);
}

TEST(Certification, InversionEversionAnglesInsideTheCorridors) {
    const RunResult r = runScenario(bundledScenario("cert_inversion_eversion"), bundledTable());
    ASSERT_TRUE(r.completed) << r.failure;
    const auto& M = channelOf(r, "applied_moment_ankle_eversion.moment");
    const auto& a = channelOf(r, "ankle_eversion.angle");
    auto angleAt = [&](double target) {  // first crossing of the applied moment
        for (std::size_t i = 1; i < M.size(); ++i)
            if ((M[i - 1] - target) * (M[i] - target) <= 0 && M[i] != M[i - 1]) {
                const double w = (target - M[i - 1]) / (M[i] - M[i - 1]);
                return ((1 - w) * a[i - 1] + w * a[i]) * 180 / M_PI;
            }
        ADD_FAILURE() << "moment never reached " << target;
        return 0.0;
    };
    for (double sign : {+1.0, -1.0}) {
        const double a6 = sign * angleAt(sign * 6), a23 = sign * angleAt(sign * 23);
        EXPECT_GE(a6, 17.5);
        EXPECT_LE(a6, 21.3);
        EXPECT_GE(a23, 29.3);
        EXPECT_LE(a23, 35.9);
    }
}

// The certification test records at 1 kHz: too slow for the CFC 600 loads the Tibia
// Index is defined on. Its outputs are written in full, without the index, and the
// summary says why (it failed after simulating before, issue 26).
TEST(Certification, InversionEversionWritesItsOutputsWithoutATibiaIndexAndSaysWhy) {
    const Scenario sc = bundledScenario("cert_inversion_eversion");
    const RunResult r = runScenario(sc, bundledTable());
    ASSERT_TRUE(r.completed) << r.failure;
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("thorlx_cert_outputs_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    const ChannelSet ti = writeRunOutputs(sc, r, dir.string(), {"leg_physics_test", "", ""});
    EXPECT_TRUE(ti.channels.empty());
    EXPECT_TRUE(std::filesystem::exists(dir / "iso-mme"));
    EXPECT_FALSE(std::filesystem::exists(dir / "criteria"));
    std::ifstream in(dir / "summary.json");
    const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(summary.find("\"tibia_index_note\": \"no Tibia Index: the run is sampled every 1 ms (1000 Hz), too slow for the CFC 600"),
              std::string::npos) << summary.substr(0, 400);
    std::filesystem::remove_all(dir);
    // A run sampled fast enough has its index and no note.
    std::string note = "unset";
    const RunResult b = runScenario(bundledScenario("ball1"), bundledTable());
    ASSERT_TRUE(b.completed) << b.failure;
    EXPECT_FALSE(compare::runTibiaIndex(b.channels, note).channels.empty());
    EXPECT_EQ(note, "");
}

// ---- statics: each soft-stop curve reproduced by a slow quasi-static run ----

class SoftStopStatics : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(SoftStopStatics, SlowRunReproducesTheCurveToOnePercent) {
    const auto [joint, element] = GetParam();
    ModelDescription model = readModelFile(sourcePath("models/thorlx_left.urdf"));
    const CurveTable& table = model.findForce(element)->curve("moment");
    const TabulatedCurve curve(table.x, table.y);
    // Load to the moment at 90 % of the table's largest angle, both ways.
    const double Mmax = 0.9 * std::min(curve.value(0.9 * table.x.back()), -curve.value(0.9 * table.x.front()));
    LegConfiguration cfg;
    cfg.options["achilles_cable"] = false;  // the cable would add its own moment about the dorsi axis
    for (const char* other : {"ankle_ie", "ankle_dorsi", "ankle_eversion"})
        if (std::string(other) != joint) cfg.locked_joints[other] = 0;
    // A staircase of moments (0.5 s ramps, 1.5 s holds), the angle read at the end
    // of each hold once the foot has settled: statics, free of damping and inertia.
    std::vector<double> t{0}, m{0}, levels;
    for (int k = 1; k <= 10; ++k) levels.push_back(Mmax * k / 10);
    for (int k = 1; k <= 10; ++k) levels.push_back(-Mmax * k / 10);
    for (double level : levels) {
        t.push_back(t.back() + 0.5); m.push_back(level);
        t.push_back(t.back() + 1.5); m.push_back(level);
    }
    cfg.applied_moments.push_back({joint, t, m});
    const Leg leg(model, cfg);
    RunOptions o;
    o.duration = t.back();
    o.output_rate = 100;
    o.solver.accuracy = 1e-7;
    const RunResult r = simulate(leg, bundledTable(), o);
    ASSERT_TRUE(r.completed) << r.failure;
    const auto& q = channelOf(r, std::string(joint) + ".angle");
    for (std::size_t k = 0; k < levels.size(); ++k) {
        const std::size_t i = std::size_t(std::lround(t[2 * k + 2] * o.output_rate));  // end of hold k
        EXPECT_NEAR(curve.value(q[i]), levels[k], 0.01 * std::abs(levels[k]))
            << joint << " at " << q[i] * 180 / M_PI << " deg";
    }
}

INSTANTIATE_TEST_SUITE_P(AnkleAxes, SoftStopStatics,
                         ::testing::Values(std::make_pair("ankle_dorsi", "ankle_dorsi_soft_stop"),
                                           std::make_pair("ankle_eversion", "ankle_eversion_soft_stop"),
                                           std::make_pair("ankle_ie", "ankle_ie_soft_stop")));

// ---- the report's qualitative findings ----

TEST(ReportFindings, SkinLowersTibiaForcesAndCompression) {
    const RunResult heel = runScenario(bundledScenario("heel1"), bundledTable());
    const RunResult skin = runScenario(bundledScenario("skin1"), bundledTable());
    ASSERT_TRUE(heel.completed && skin.completed);
    for (const char* q : {"lower_load_cell.Fz", "upper_load_cell.Fz", "tibia_slider.displacement"})
        EXPECT_LT(std::abs(minOf(channelOf(skin, q))), std::abs(minOf(channelOf(heel, q)))) << q;
}

TEST(ReportFindings, DorsiMomentFromTheLowerCellEqualsTheJointMomentWithoutTheCable) {
    // Ball 2 (no Achilles): the report's M = -My - Fx H is the joint's moment,
    // up to the inertia of the parts between cell and joint.
    const RunResult r = runScenario(bundledScenario("ball2"), bundledTable());
    ASSERT_TRUE(r.completed);
    const auto& cell = channelOf(r, "ankle_dorsi.moment_from_lower_load_cell");
    const auto& joint = channelOf(r, "ankle_dorsi_soft_stop.moment");
    const double peak = std::abs(minOf(joint));
    for (std::size_t i = 0; i < cell.size(); ++i) EXPECT_NEAR(cell[i], joint[i], 0.05 * peak) << "sample " << i;
}

TEST(ReportFindings, AchillesForceRisesWithImpactSpeed) {
    double last = 0;
    for (const char* t : {"achilles1", "achilles2", "achilles3"}) {
        const RunResult r = runScenario(bundledScenario(t), bundledTable());
        ASSERT_TRUE(r.completed);
        const double peak = maxOf(channelOf(r, "achilles_cable.tension"));
        EXPECT_GT(peak, last) << t;
        last = peak;
    }
}
