#pragma once
// Hidden-effect cases for the diagnosis tests: synthetic measurements from a
// "truth" model (an effect switched on, base parameters a few percent off),
// 1 % noise and CFC 60 as the measurement synthesizer applies them, then a
// diagnosis of those measurements with the model one believes in.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include "thorlx/diagnose/diagnosis.h"
#include "thorlx/error.h"
#include "thorlx/io/iso_mme.h"
#include "thorlx/signal/cfc_filter.h"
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
    std::map<std::string, bool> truth_options;  ///< model options on in the truth only (e.g. tibia_skin)
    /// Elements only the truth has (effects no model entry describes), at their hidden strength, SI.
    std::vector<ForceElementDescription> truth_elements;
    bool families = true;  ///< the diagnosis may fall back on the generic families
    bool learn_laws = true;  ///< and learn a law where the locator finds the missing force
    bool deep_scans = true;  ///< and deep-scan the turning fixture where the lists fall short
    double min_error_drop = diagnose::DiagnosisOptions().min_error_drop;
    /// What the instruments did to the readings (a late amplifier, an analogue filter),
    /// written into the data, not into any model: applied to each test's noisy readings
    /// before the lab's CFC filter, where an instrument's dynamics act (a lag of the
    /// filtered record is another thing where the impact begins within the filter's
    /// start-up: 6 times the floor for a 0.33 ms lag of the foot accelerometer).
    std::function<void(ChannelSet&)> post_process;
    /// What the lab's recorder did after its filter (kept every 10th sample: a 1 kHz set).
    std::function<void(ChannelSet&)> lab_record;
};

/// A force element in SI, for truth_elements.
inline ForceElementDescription siElement(const std::string& type, const std::string& name,
                                         std::map<std::string, std::string> refs,
                                         const std::vector<std::tuple<std::string, double, std::string>>& params) {
    ForceElementDescription fe;
    fe.type = type;
    fe.name = name;
    fe.refs = std::move(refs);
    for (const auto& [n, v, dim] : params) {
        Parameter p;
        p.name = n;
        p.value = p.file_value = v;
        p.unit = p.dimension = dim;
        p.source = "hidden effect (test)";
        fe.params[n] = p;
    }
    return fe;
}

// A bundled scenario by name, or a short quasi-static certification-like test:
//   quick_inversion_eversion  the inversion/eversion certification ten times faster (0.3 s)
//   quick_internal_external   the same moment history about the internal/external axis (+-15 N m)
//   quick_inversion_eversion_low  the quick inversion/eversion test at 60 % of its moment
inline Scenario testScenario(const std::string& name) {
    const bool quick = name.rfind("quick_", 0) == 0;
    Scenario sc = readScenarioFile(src("data/scenarios/" + (quick ? "cert_inversion_eversion" : name) + ".json"));
    if (quick) {
        sc.name = name;
        sc.duration *= 0.1;
        for (auto& am : sc.leg.applied_moments)
            for (double& t : am.time) t *= 0.1;
        if (name == "quick_internal_external") {
            auto& am = sc.leg.applied_moments.at(0);
            am.joint = "ankle_ie";
            for (double& m : am.moment) m *= 0.5;
        } else if (name == "quick_inversion_eversion_low") {
            for (double& m : sc.leg.applied_moments.at(0).moment) m *= 0.6;
        } else if (name != "quick_inversion_eversion") {
            throw Error("no test scenario " + name);
        }
    }
    sc.solver = calibrate::CrashTestResidualOptions().solver;
    return sc;
}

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

/// The noise floor: the cost the diagnosis's residual has at the truth itself
/// (every hidden value and option as in the truth), i.e. what noise alone leaves.
inline double noiseFloorCost(const HiddenCase& c, const ModelDescription& believed,
                             const std::vector<calibrate::MeasuredCrashTest>& tests, const ChannelTable& table) {
    std::vector<calibrate::CalibrationParameter> params = calibrate::makeParameters(believed, baseParameters());
    for (const auto& [path, value] : c.hidden) {  // the hidden strengths (zero in the file: no default scale)
        if (std::any_of(params.begin(), params.end(), [&](const auto& p) { return p.path == path; })) continue;
        calibrate::CalibrationParameter p;
        p.path = path;
        p.lower = -1e30;
        p.upper = 1e30;
        p.start = value;
        p.scale = std::abs(value) > 0 ? std::abs(value) : 1;
        params.push_back(p);
    }
    std::vector<double> values;
    for (const auto& p : params) values.push_back(c.hidden.count(p.path) ? c.hidden.at(p.path) : p.start);
    double cost = 0;
    for (const auto& t : tests) {
        Scenario sc = t.scenario;
        for (const auto& kv : c.truth_options) sc.leg.options[kv.first] = kv.second;
        for (const auto& fe : c.truth_elements) sc.leg.extra_forces.push_back(fe);
        const calibrate::CrashTestResidual block(believed, sc, t.measurement, params, table);
        std::vector<double> r(std::size_t(block.size()));
        if (!block.evaluate(values, r.data())) throw Error("noise floor: " + t.scenario.name + " does not run");
        for (double x : r) cost += 0.5 * x * x;
    }
    return cost;
}

/// @p measured: where to keep the measured tests the diagnosis saw (scenarios as believed).
inline diagnose::Diagnosis runHiddenCase(const HiddenCase& c, const std::string& tag, double* noise_floor = nullptr,
                                         std::vector<calibrate::MeasuredCrashTest>* measured = nullptr) {
    const ModelDescription believed = readModelFile(c.believed_model);
    const ChannelTable table = readChannelTable(src("data/channels/thorlx_channels.csv"));
    // This process's own folder: the matrices' CI subset and their full set (two
    // executables, tests.cmake) run the same cases, side by side under `ctest -j`.
    const auto dir = std::filesystem::temp_directory_path() / ("thorlx_diagnose_" + tag + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::vector<calibrate::MeasuredCrashTest> tests;
    std::uint64_t seed = c.seed;
    for (const auto& name : c.tests) {
        Scenario sc = testScenario(name);
        Scenario truth = sc;
        truth.model_file = c.truth_model;
        for (const auto& kv : c.truth_options) truth.leg.options[kv.first] = kv.second;
        for (const auto& kv : c.hidden) truth.leg.parameters[kv.first] = kv.second;
        for (const auto& fe : c.truth_elements) truth.leg.extra_forces.push_back(fe);
        const RunResult r = runScenario(truth, table);
        if (!r.completed) throw Error(r.failure);
        SyntheticMeasurementOptions so;
        so.seed = seed++;
        io::IsoMmeHeader h;
        h.test_number = name;
        const double cfc = so.cfc;
        if (c.post_process) so.cfc = 0;
        ChannelSet noisy = synthesizeMeasurement(r.channels, so);
        if (c.post_process) {
            c.post_process(noisy);
            for (Channel& m : noisy.channels) {  // then the lab's filter, as synthesizeMeasurement applies it
                m.values = signal::filterCfc(m.values, noisy.dt, cfc);
                m.iso_code[15] = signal::cfcClassLetter(cfc);
                m.cfc = int(cfc);
            }
        }
        if (c.lab_record) c.lab_record(noisy);
        io::writeIsoMme(noisy, (dir / name).string(), h);
        sc.model_file = c.believed_model;
        tests.push_back({sc, compare::readMeasurementSet((dir / name).string())});
    }
    diagnose::DiagnosisOptions o;
    o.base_parameters = baseParameters();
    o.fit.max_iterations = 12;
    o.max_effects = c.max_effects;
    o.families = c.families;
    o.learn_laws = c.learn_laws;
    o.deep_scans = c.deep_scans;
    o.min_error_drop = c.min_error_drop;
    if (noise_floor) *noise_floor = noiseFloorCost(c, believed, tests, table);
    const diagnose::Diagnosis d = diagnose::diagnose(believed, tests, diagnose::catalogueFor(believed), table, o);
    if (!std::getenv("THORLX_KEEP_CASE_DATA")) std::filesystem::remove_all(dir);  // kept to inspect a case
    if (measured) *measured = tests;
    return d;
}

inline const diagnose::CandidateResult& candidate(const diagnose::Diagnosis& d, const std::string& name) {
    for (const auto& c : d.candidates)
        if (c.effect.name == name) return c;
    throw std::runtime_error("no candidate " + name);
}

// The matrix cases this executable runs: every case, or the ones its build names in
// THORLX_CASES (comma-separated: the CI subset, tests/diagnose/tests.cmake). A name
// that is no case throws while the tests are listed, so the subset cannot vanish.
template <class Case, class Id>
std::vector<Case> selectedCases(const std::vector<Case>& all, Id id) {
#ifdef THORLX_CASES
    std::vector<Case> out;
    std::stringstream names(THORLX_CASES);
    for (std::string name; std::getline(names, name, ',');) {
        auto it = std::find_if(all.begin(), all.end(), [&](const Case& c) { return id(c) == name; });
        if (it == all.end()) throw std::logic_error("THORLX_CASES names no case '" + name + "'");
        out.push_back(*it);
    }
    return out;
#else
    return all;
#endif
}

}  // namespace thorlx::test
