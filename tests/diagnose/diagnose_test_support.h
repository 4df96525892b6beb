#pragma once
// Hidden-effect cases for the diagnosis tests: synthetic measurements from a
// "truth" model (an effect switched on, base parameters a few percent off),
// 1 % noise and CFC 60 as the measurement synthesizer applies them, then a
// diagnosis of those measurements with the model one believes in.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "thorlx/diagnose/diagnosis.h"
#include "thorlx/error.h"
#include "thorlx/io/iso_mme.h"
#include "thorlx/simulation.h"
#include "thorlx/synthetic_measurement.h"

namespace thorlx::test {

inline std::string src(const std::string& rel) { return std::string(THORLX_SOURCE_DIR) + "/" + rel; }

struct HiddenCase {
    std::map<std::string, double> hidden;  ///< effect strength(s) and base perturbations, SI
    std::vector<std::string> tests;
    std::string truth_model = src("models/thorlx_left.urdf");     ///< the measurements come from this file
    std::string believed_model = src("models/thorlx_left.urdf");  ///< the diagnosis starts from this one
    std::uint64_t seed = 7;
    int max_effects = 2;
};

// Base parameters a few percent off, as a real dummy would be.
inline const std::map<std::string, double>& perturbedBase() {
    static const std::map<std::string, double> p = {{"tibia_compliance_spring.K0", 1.03e6},
                                                    {"ankle_dorsi_soft_stop.moment_scale", 0.98},
                                                    {"heel_pad.stiffness", 0.95e6}};
    return p;
}

inline const std::vector<std::string>& baseParameters() {
    static const std::vector<std::string> b = {"tibia_compliance_spring.K0", "heel_pad.stiffness",
                                               "ball_of_foot_skin.stiffness", "ankle_dorsi_soft_stop.moment_scale",
                                               "achilles_cable.force_scale", "achilles_cable.damping"};
    return b;
}

inline diagnose::Diagnosis runHiddenCase(const HiddenCase& c, const std::string& tag) {
    const ModelDescription believed = readModelFile(c.believed_model);
    const ChannelTable table = readChannelTable(src("data/channels/thorlx_channels.csv"));
    const auto dir = std::filesystem::temp_directory_path() / ("thorlx_diagnose_" + tag);
    std::filesystem::remove_all(dir);
    std::vector<diagnose::DiagnosisTest> tests;
    std::uint64_t seed = c.seed;
    for (const auto& name : c.tests) {
        Scenario sc = readScenarioFile(src("data/scenarios/" + name + ".json"));
        sc.solver = calibrate::TestResidualOptions().solver;
        Scenario truth = sc;
        truth.model_file = c.truth_model;
        for (const auto& kv : c.hidden) truth.leg.parameters[kv.first] = kv.second;
        const RunResult r = runScenario(truth, table);
        if (!r.completed) throw Error(r.failure);
        SyntheticMeasurementOptions so;
        so.seed = seed++;
        io::IsoMmeHeader h;
        h.test_number = name;
        io::writeIsoMme(synthesizeMeasurement(r.channels, so), (dir / name).string(), h);
        sc.model_file = c.believed_model;
        tests.push_back({sc, compare::readMeasurementSet((dir / name).string())});
    }
    diagnose::DiagnosisOptions o;
    o.base_parameters = baseParameters();
    o.fit.max_iterations = 12;
    o.max_effects = c.max_effects;
    const diagnose::Diagnosis d = diagnose::diagnose(believed, tests, diagnose::catalogueFor(believed), table, o);
    std::filesystem::remove_all(dir);
    return d;
}

inline const diagnose::CandidateResult& candidate(const diagnose::Diagnosis& d, const std::string& name) {
    for (const auto& c : d.candidates)
        if (c.effect.name == name) return c;
    throw std::runtime_error("no candidate " + name);
}

}  // namespace thorlx::test
