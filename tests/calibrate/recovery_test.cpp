// Recovery: measurements made from the model with 9 parameters perturbed by
// up to 30 %, with 1 % noise and CFC 60; calibrating from the default values
// brings every identifiable parameter back within 2 %, and a parameter the
// tests cannot see (the eversion stop: nothing everts the foot) is reported as
// not identifiable instead of as fitted.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "thorlx/calibrate/calibrator.h"
#include "thorlx/calibrate/crash_test_residual.h"
#include "thorlx/compare/measurement_set.h"
#include "thorlx/io/iso_mme.h"
#include "thorlx/simulation.h"
#include "thorlx/synthetic_measurement.h"

using namespace thorlx;

namespace {
std::string src(const std::string& rel) { return std::string(THORLX_SOURCE_DIR) + "/" + rel; }
}  // namespace

TEST(CalibrationRecovery, NinePerturbedParametersComeBack) {
    const ModelDescription model = readModelFile(src("models/thorlx_left.urdf"));
    const ChannelTable table = readChannelTable(src("data/channels/thorlx_channels.csv"));
    const std::vector<std::string> names = {
        "tibia_compliance_spring.K0", "tibia_compliance_spring.Kinf", "heel_pad.stiffness", "ball_of_foot_skin.stiffness",
        "ankle_dorsi_soft_stop.moment_scale", "achilles_cable.force_scale", "achilles_cable.damping", "heel_pad.damping",
        "ankle_eversion_soft_stop.moment_scale"};
    std::vector<calibrate::CalibrationParameter> params = calibrate::makeParameters(model, names);
    // The truth: each parameter off by a random factor within +-30 % (fixed seed).
    std::mt19937 rng(20261212);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    std::vector<double> truth;
    for (const auto& p : params) {
        double f = u(rng);
        if (std::abs(f) < 0.1) f = f < 0 ? -0.1 : 0.1;  // a real perturbation, not a rounding
        truth.push_back(p.start * (1 + f));
    }
    const calibrate::CrashTestResidualOptions tro;  // the loop's fixed-step solver
    std::vector<std::unique_ptr<calibrate::CrashTestResidual>> tests;
    const auto dir = std::filesystem::temp_directory_path() / "thorlx_recovery_test";
    std::filesystem::remove_all(dir);
    int k = 0;
    for (const char* name : {"ball2", "ball3", "heel1", "achilles2"}) {
        Scenario sc = readScenarioFile(src("data/scenarios/") + name + ".json");
        sc.solver = tro.solver;  // same discretisation as the fit: no model-form error
        for (std::size_t i = 0; i < params.size(); ++i) sc.leg.parameters[params[i].path] = truth[i];
        const RunResult r = runScenario(sc, table);
        ASSERT_TRUE(r.completed) << r.failure;
        SyntheticMeasurementOptions so;
        so.noise_fraction = 0.01;
        so.seed = 100 + k++;
        io::IsoMmeHeader h;
        h.test_number = name;
        io::writeIsoMme(synthesizeMeasurement(r.channels, so), (dir / name).string(), h);
        sc.leg.parameters.clear();
        tests.push_back(std::make_unique<calibrate::CrashTestResidual>(
            model, sc, compare::readMeasurementSet((dir / name).string()), params, table, tro));
    }
    std::vector<const calibrate::ResidualBlock*> blocks;
    for (const auto& t : tests) blocks.push_back(t.get());
    calibrate::CalibrationOptions co;
    co.max_iterations = 30;
    const calibrate::CalibrationResult res = calibrate::fitParameters(params, blocks, co);
    std::filesystem::remove_all(dir);

    int identifiable = 0;
    std::printf("%-40s %12s %12s %12s %9s %8s  %s\n", "parameter", "start", "truth", "fitted", "error%", "stderr%", "verdict");
    for (std::size_t i = 0; i < params.size(); ++i) {
        const auto& p = res.params[i];
        std::printf("%-40s %12.6g %12.6g %12.6g %9.3f %8.3f  %s\n", p.parameter.path.c_str(), p.parameter.start, truth[i],
                    p.value, 100 * (p.value - truth[i]) / truth[i], 100 * p.stderr_si / std::abs(p.value), p.verdict.c_str());
        SCOPED_TRACE(p.parameter.path + ": start " + std::to_string(p.parameter.start) + ", truth " +
                     std::to_string(truth[i]) + ", fitted " + std::to_string(p.value) + ", stderr " +
                     std::to_string(p.stderr_si) + ", " + p.verdict);
        if (p.parameter.path == "ankle_eversion_soft_stop.moment_scale") {
            EXPECT_FALSE(p.identifiable);
            continue;
        }
        if (!p.identifiable) continue;
        ++identifiable;
        EXPECT_NEAR(p.value, truth[i], 0.02 * std::abs(truth[i]));
    }
    EXPECT_GE(identifiable, 6) << res.termination;
    EXPECT_LT(res.cost_after, 0.01 * res.cost_before);
}
