// A hidden effect no family has the form of, written as the example plugin's tabulated
// bushing spring (libthorlx_bushing_damper's bushing_spring): the tibia bushing
// stiffening exponentially, F = f0 sinh(q / q0). The generic families have linear
// springs only; the diagnosis learns a law on the tibia slider from the residual
// (discrepancy_locator.h), writes it as a learned_joint_law entry, refits it with the
// base, and the error falls by far (measured 2026-12-21: 1211 -> 127 times the floor,
// ISO 0.856 -> 0.948; not to the floor: a second law is refused by its held-out test,
// the goal of 1.5 times the floor is not met here). The diagnosed model file,
// read back, gives the diagnosis's final channels.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "diagnose_test_support.h"
#include "thorlx/calibrate/model_file_writer.h"
#include "thorlx/compare/crash_test_comparison.h"
#include "thorlx/compare/simulation_data.h"

using namespace thorlx;
using namespace thorlx::test;
namespace fs = std::filesystem;

namespace {

const double kF0 = 60, kQ0 = 1.5e-3;  // N, m: 60 N at 1.8 mm, 220 N at 3 mm of bushing travel

fs::path scratch() {
    const fs::path dir = fs::temp_directory_path() / ("thorlx_learned_law_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}

// The bundled leg with the plugin's hardening bushing spring on the tibia slider.
std::string hardeningModel() {
    std::ifstream in(src("models/thorlx_left.urdf"));
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    std::string pts;
    for (int k = -20; k <= 20; ++k) {
        const double x = 0.01 * k / 20;
        pts += "      <thorlx:point x=\"" + std::to_string(x) + "\" y=\"" + std::to_string(kF0 * std::sinh(x / kQ0)) + "\"/>\n";
    }
    const std::string extra =
        "  <thorlx:plugin name=\"bushing\" library=\"thorlx_bushing_damper\" source=\"hidden effect (test)\"/>\n"
        "  <thorlx:force type=\"bushing_spring\" name=\"hidden_bushing_spring\" joint=\"tibia_slider\">\n"
        "    <thorlx:param name=\"scale\" value=\"1\" unit=\"1\" source=\"hidden\"/>\n"
        "    <thorlx:curve name=\"force\" x_unit=\"m\" y_unit=\"N\" source=\"hidden\">\n" + pts + "    </thorlx:curve>\n"
        "  </thorlx:force>\n";
    s.insert(s.rfind("</robot>"), extra);
    const fs::path p = scratch() / "hardening_truth.urdf";
    std::ofstream(p) << s;
    return p.string();
}

}  // namespace

TEST(DiagnoseLearnedLaw, LearnsAHardeningBushingNoFamilyHasAndTheErrorFalls) {
    HiddenCase c{perturbedBase(), {"heel1", "heel2"}};
    c.truth_model = hardeningModel();
    c.max_effects = 2;
    std::vector<calibrate::MeasuredCrashTest> measured;
    const diagnose::Diagnosis d = runHiddenCase(c, "learned_hardening", nullptr, &measured);
    ASSERT_FALSE(d.accepted.empty()) << d.residual_kind.kind << " at " << d.residual_kind.where;
    // Kind and place: something at the tibia slider, a learned law among what is accepted.
    bool learned = false;
    for (const auto& e : d.accepted_effects) {
        EXPECT_NE(e.where.find("tibia_slider"), std::string::npos) << e.name << " at " << e.where;
        learned = learned || e.family == "learned law";
    }
    EXPECT_TRUE(learned) << "accepted: " << ::testing::PrintToString(d.accepted);
    const double base = d.steps.front().floor_multiple, final_multiple = d.steps.back().floor_multiple;
    EXPECT_GT(base, 5.0);
    EXPECT_LT(final_multiple, 0.2 * base) << d.residual_kind.where;  // the error falls by 80 % or more
    EXPECT_GT(d.steps.back().iso_total, d.steps.front().iso_total);
    std::printf("hardening bushing: accepted %s; %.1f -> %.2f times the floor (read %.4g); ISO %.4f -> %.4f; %.0f s\n",
                ::testing::PrintToString(d.accepted).c_str(), base, final_multiple, d.noise_floor,
                d.steps.front().iso_total, d.steps.back().iso_total, d.wall_s);

    // The diagnosed model file (as thorlx-diagnose writes it) gives the final residual.
    std::map<std::string, calibrate::ParameterUpdate> updates;
    for (const auto& p : d.final_parameters) updates[p.parameter.path] = {p.value, "fitted (test)"};
    std::vector<ForceElementDescription> additions;
    for (const auto& e : d.accepted_effects) additions.insert(additions.end(), e.adds.begin(), e.adds.end());
    const fs::path out = scratch() / "diagnosed.urdf";
    calibrate::writeModelFileWithUpdates(src("models/thorlx_left.urdf"), updates, out.string(), additions);
    const ModelDescription diagnosed = readModelFile(out.string());
    bool has_law = false;
    for (const auto& fe : diagnosed.forces) has_law = has_law || fe.type == "learned_joint_law";
    EXPECT_TRUE(has_law);
    const ChannelTable table = readChannelTable(src("data/channels/thorlx_channels.csv"));
    ASSERT_EQ(measured.size(), d.report.tests.size());
    for (std::size_t k = 0; k < measured.size(); ++k) {
        Scenario sc = measured[k].scenario;
        sc.solver = calibrate::CrashTestResidualOptions().solver;  // as the diagnosis ran it
        const Leg leg(diagnosed, sc.leg);
        RunOptions ro;
        ro.duration = sc.duration;
        ro.output_rate = sc.output_rate;
        ro.solver = sc.solver;
        const RunResult r = simulate(leg, table, ro);
        ASSERT_TRUE(r.completed) << r.failure;
        compare::CompareOptions co;
        co.t0 = d.report.tests[k].time_shift;
        const compare::CrashTestComparison again =
            compare::compareCrashTest(measured[k].measurement, compare::simulationFromRun(sc.name, sc.file, r), co);
        for (const auto& ch : d.report.tests[k].channels) {
            bool found = false;
            for (const auto& a : again.channels) {
                if (a.iso_code != ch.iso_code) continue;
                found = true;
                ASSERT_EQ(a.sim.size(), ch.sim.size()) << ch.iso_code;
                double peak = 0, diff = 0;
                for (std::size_t i = 0; i < a.sim.size(); ++i) {
                    peak = std::max(peak, std::abs(ch.sim[i]));
                    diff = std::max(diff, std::abs(a.sim[i] - ch.sim[i]));
                }
                EXPECT_LE(diff, 1e-6 * peak + 1e-12) << sc.name << " " << ch.iso_code;
            }
            EXPECT_TRUE(found) << ch.iso_code;
        }
    }
    fs::remove_all(scratch());
}
