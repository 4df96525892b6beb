// thorlx._core: the C++ side of the Python package (python/thorlx). Thin on
// purpose: it reads a scenario and a model file, runs, and hands back the
// channels as one block of doubles (NumPy wraps it in Python, so the module does
// not depend on NumPy's C ABI, which NumPy 2 changed); descriptions, sweeps and sensitivity are Python
// (python/thorlx/*.py). The GIL is released while the leg runs, so threads (and
// a Dask worker's other tasks) go on; thorlx::Error becomes thorlx.Error with
// the library's message.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <csignal>
#include <optional>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "thorlx/validate/validation.h"
#include "thorlx/calibrate/calibration_parameter.h"
#include "thorlx/calibrate/calibrator.h"
#include "thorlx/calibrate/crash_test_residual.h"
#include "thorlx/calibrate/measured_crash_test.h"
#include "thorlx/calibrate/model_file_writer.h"
#include "thorlx/channel_table.h"
#include "thorlx/compare/crash_test_comparison.h"
#include "thorlx/compare/html_report.h"
#include "thorlx/compare/injury_criteria.h"
#include "thorlx/compare/measurement_set.h"
#include "thorlx/compare/repeats.h"
#include "thorlx/compare/simulation_data.h"
#include "thorlx/compare/totals.h"
#include "thorlx/diagnose/candidate_effect.h"
#include "thorlx/diagnose/diagnosis.h"
#include "thorlx/error.h"
#include "thorlx/model_description.h"
#include "thorlx/parallel.h"
#include "thorlx/run_outputs.h"
#include "thorlx/scenario.h"
#include "thorlx/simulation.h"

namespace py = pybind11;

namespace {

/// @p n doubles as a bytearray (mutable: np.frombuffer on it gives a writable array).
py::object doubles(const double* v, std::size_t n) {
    PyObject* b = PyByteArray_FromStringAndSize(reinterpret_cast<const char*>(v), Py_ssize_t(n * sizeof(double)));
    if (!b) throw py::error_already_set();
    return py::reinterpret_steal<py::object>(b);
}

const thorlx::ChannelTable& channelTable() {
    static const thorlx::ChannelTable table = thorlx::readChannelTable(thorlx::defaultChannelTablePath());
    return table;
}

// The scenario at @p scenario_path with @p model_path (if not empty) as its model
// and @p parameters as overrides, each checked against the model before anything runs.
thorlx::Scenario prepared(const std::string& scenario_path, const std::string& model_path,
                          const std::map<std::string, double>& parameters) {
    thorlx::Scenario sc = thorlx::readScenarioFile(scenario_path);
    if (!model_path.empty()) sc.model_file = model_path;
    if (!parameters.empty()) {
        const thorlx::ModelDescription model = thorlx::readModelFile(sc.model_file);
        for (const auto& [path, value] : parameters) {
            try {
                (void)model.parameterByPath(path);
            } catch (const thorlx::Error& e) {
                throw thorlx::Error("parameter " + path + ": " + e.what());
            }
            sc.leg.parameters[path] = value;
        }
    }
    return sc;
}

// With @p out given, a completed run's files are written there as thorlx-sim writes
// them (run_outputs.h), naming @p origin's scenario and model rather than the temporary copies.

// Ctrl-C while C++ works with the GIL released: Python's own handler would run only when the
// call returns (16 s into a calibration). For the call's length, on Python's main thread,
// SIGINT asks libthorlx to stop (thorlx::requestInterrupt: every run ends at its next step);
// the call then raises KeyboardInterrupt (raiseIfInterrupted, and the translator below for
// the error the stopped work throws). Members: the handler first, the GIL released last.
class Interruptible {
public:
    Interruptible() : main_(onMainThread()) {
        thorlx::clearInterrupt();
        if (!main_) return;
        struct sigaction sa {};
        sa.sa_handler = [](int) { thorlx::requestInterrupt(); };
        sigemptyset(&sa.sa_mask);
        installed_ = sigaction(SIGINT, &sa, &old_) == 0;
        release_.emplace();
    }
    ~Interruptible() {
        release_.reset();
        if (installed_) sigaction(SIGINT, &old_, nullptr);
    }
    Interruptible(const Interruptible&) = delete;
    Interruptible& operator=(const Interruptible&) = delete;

private:
    static bool onMainThread() {
        const py::module_ threading = py::module_::import("threading");
        return threading.attr("current_thread")().is(threading.attr("main_thread")());
    }
    bool main_ = false, installed_ = false;
    struct sigaction old_ {};
    std::optional<py::gil_scoped_release> release_;
};

// After an Interruptible block (GIL held): Ctrl-C came, so the result is not one.
void raiseIfInterrupted() {
    if (!thorlx::interruptRequested()) return;
    thorlx::clearInterrupt();
    PyErr_SetString(PyExc_KeyboardInterrupt, "interrupted: the C++ work stopped at its next step");
    throw py::error_already_set();
}

py::dict runScenario(const std::string& scenario_path, const std::string& model_path,
                     const std::map<std::string, double>& parameters, const std::string& out,
                     const std::string& scenario_origin, const std::string& model_origin) {
    thorlx::RunResult r;
    thorlx::ChannelSet ti;
    std::string name, ti_note;
    {
        Interruptible released;  // nothing below touches Python
        const thorlx::Scenario sc = prepared(scenario_path, model_path, parameters);
        name = sc.name;
        r = thorlx::runScenario(sc, channelTable());
        if (r.completed)
            ti = out.empty() ? thorlx::compare::runTibiaIndex(r.channels, ti_note)
                             : thorlx::writeRunOutputs(sc, r, out, {"thorlx.run (Python)", scenario_origin, model_origin});
        if (r.completed && ti.channels.empty()) thorlx::compare::runTibiaIndex(r.channels, ti_note);  // the reason, if any
    }
    raiseIfInterrupted();
    const std::size_t n_ch = r.channels.channels.size(), n = r.channels.sampleCount();
    std::vector<double> block(n_ch * n);  // C order: one row a channel
    py::list codes, names, units;
    for (std::size_t c = 0; c < n_ch; ++c) {
        const thorlx::Channel& ch = r.channels.channels[c];
        std::memcpy(block.data() + c * n, ch.values.data(), n * sizeof(double));
        codes.append(ch.iso_code);
        names.append(ch.name);
        units.append(ch.unit);
    }
    py::dict tibia;
    for (const thorlx::Channel& c : ti.channels) {
        double m = 0;
        for (double v : c.values) m = std::max(m, v);
        tibia[py::str(c.iso_code)] = m;
    }
    py::dict d;
    d["name"] = name;
    d["completed"] = r.completed;
    d["failure"] = r.failure;
    d["warnings"] = r.warnings;
    d["codes"] = codes;
    d["names"] = names;
    d["units"] = units;
    d["quantities"] = r.channel_quantities;
    d["values"] = doubles(block.data(), block.size());
    d["shape"] = py::make_tuple(n_ch, n);
    d["t0"] = r.channels.t0;
    d["dt"] = r.channels.dt;
    d["energy_error"] = r.energy_error;
    d["steps"] = r.steps;
    d["wall_s"] = r.wall_s;
    d["tibia_index"] = tibia;
    d["tibia_index_note"] = ti_note;
    return d;
}

// Plain values of the comparison (what Python tabulates); the report, if asked, written as the tools write it.
// uncertainty: "" (none), "model" (the model file's sigma attributes), "sigmas" (the map,
// independent) or a thorlx-calibrate calibration.json (validate/validation.h).
py::dict compareWithMeasurement(const std::string& scenario_path, const std::string& model_path,
                                const std::map<std::string, double>& parameters,
                                const std::vector<std::string>& measurement_dirs,
                                const std::string& report_path, const std::string& uncertainty,
                                const std::map<std::string, double>& sigmas, int samples, int threads) {
    thorlx::compare::Comparison c;
    {
        Interruptible released;
        const thorlx::Scenario sc = prepared(scenario_path, model_path, parameters);
        const thorlx::RunResult r = thorlx::runScenario(sc, channelTable());
        if (!r.completed) throw thorlx::Error("scenario '" + sc.name + "': the run failed: " + r.failure);
        // One folder, or a test's repeats (compare/repeats.h: aligned, averaged, their scatter).
        thorlx::compare::RepeatedMeasurement rm = thorlx::compare::readRepeats(measurement_dirs, sc.name);
        const thorlx::compare::MeasurementSet& m = rm.set;
        c.tests.push_back(thorlx::compare::compareCrashTest(m, thorlx::compare::simulationFromRun(sc.name, sc.file, r)));
        c.tests.back().repeats = std::move(rm.repeats);
        if (!uncertainty.empty()) {
            thorlx::validate::ValidationOptions vo;
            if (uncertainty == "sigmas") {
                vo.inputs.source = "thorlx.compare(uncertainty=...) (independent)";
                for (const auto& [path, sd] : sigmas) {
                    vo.inputs.paths.push_back(path);
                    vo.inputs.sigma.push_back(sd);
                }
            } else {
                vo.inputs = thorlx::validate::readInputUncertainty(uncertainty, sc.model_file);
            }
            vo.samples = samples;
            vo.threads = threads;
            thorlx::validate::validateCrashTest(c.tests.back(), sc, m, channelTable(), {}, vo);
        }
        thorlx::compare::computeTotals(c);
        if (!report_path.empty()) thorlx::compare::writeHtmlReport(c, report_path);
    }
    raiseIfInterrupted();
    const thorlx::compare::CrashTestComparison& t = c.tests.front();
    py::list channels, criteria;
    using thorlx::compare::ValidationVerdict;
    for (const auto& ch : t.channels) {
        py::dict d(py::arg("code") = ch.iso_code, py::arg("name") = ch.name, py::arg("unit") = ch.unit,
                   py::arg("iso18571") = ch.iso.overall, py::arg("cora") = ch.cora.overall,
                   py::arg("cfc") = ch.cfc, py::arg("test") = doubles(ch.test.data(), ch.test.size()),
                   py::arg("sim") = doubles(ch.sim.data(), ch.sim.size()), py::arg("t0") = ch.t0,
                   py::arg("dt") = ch.dt);
        const auto& v = ch.validation;
        if (t.validation.done)
            d["validation"] = py::dict(
                py::arg("verdict") = thorlx::compare::toString(v.verdict), py::arg("note") = v.note,
                py::arg("error_rms") = v.error_rms, py::arg("u_num_rms") = v.u_num_rms, py::arg("u_input_rms") = v.u_input_rms,
                py::arg("u_input_sampled_rms") = v.u_input_sampled_rms, py::arg("u_data_rms") = v.u_data_rms,
                py::arg("u_val_rms") = v.u_val_rms, py::arg("normalized_rms") = v.normalized_rms,
                py::arg("coverage") = v.coverage, py::arg("data_method") = v.data_method,
                py::arg("u_num") = doubles(v.u_num.data(), v.u_num.size()),
                py::arg("u_input") = doubles(v.u_input.data(), v.u_input.size()),
                py::arg("u_data") = doubles(v.u_data.data(), v.u_data.size()),
                py::arg("u_val") = doubles(v.u_val.data(), v.u_val.size()));
        channels.append(d);
    }
    for (const auto& k : t.criteria) {
        py::dict d(py::arg("id") = k.id, py::arg("name") = k.name, py::arg("unit") = k.unit,
                   py::arg("available") = k.available, py::arg("measured") = k.test, py::arg("model") = k.model,
                   py::arg("error_percent") = k.error_percent, py::arg("cfc") = k.cfc, py::arg("note") = k.note);
        const auto& v = k.validation;
        if (t.validation.done)
            d["validation"] = py::dict(py::arg("verdict") = thorlx::compare::toString(v.verdict), py::arg("note") = v.note,
                                       py::arg("error") = v.error, py::arg("u_num") = v.u_num, py::arg("u_input") = v.u_input,
                                       py::arg("u_input_sampled") = v.u_input_sampled, py::arg("u_data") = v.u_data,
                                       py::arg("u_val") = v.u_val);
        criteria.append(d);
    }
    py::dict out(py::arg("test") = t.test, py::arg("iso18571") = t.iso_total, py::arg("cora") = t.cora_total,
                 py::arg("channels") = channels, py::arg("criteria") = criteria,
                 py::arg("missing_channels") = t.missing_channels, py::arg("unrated_channels") = t.unrated_channels);
    if (t.repeats.grouped()) {
        py::list scatter;
        for (const auto& rs : t.repeats.channels)
            scatter.append(py::dict(py::arg("code") = rs.code, py::arg("unit") = rs.unit, py::arg("repeats") = rs.repeats,
                                    py::arg("scatter_rms") = rs.scatter_rms, py::arg("scatter_fraction") = rs.scatter_fraction,
                                    py::arg("iso_between") = rs.iso_between));
        out["repeats"] = py::dict(py::arg("folders") = t.repeats.folders, py::arg("onset_channel") = t.repeats.onset_channel,
                                  py::arg("shifts_s") = t.repeats.shifts, py::arg("channels") = scatter,
                                  py::arg("findings") = t.repeats.findings);
    }
    if (t.validation.done)
        out["validation"] = py::dict(py::arg("inputs") = t.validation.inputs_source, py::arg("parameters") = t.validation.parameters,
                                     py::arg("sigma") = t.validation.sigma, py::arg("k") = t.validation.k,
                                     py::arg("samples") = t.validation.samples, py::arg("simulations") = t.validation.simulations,
                                     py::arg("numerical") = t.validation.numerical, py::arg("warnings") = t.validation.warnings);
    return out;
}

py::list parameterResults(const std::vector<thorlx::calibrate::ParameterResult>& params) {
    py::list out;
    for (const auto& p : params)
        out.append(py::dict(py::arg("path") = p.parameter.path, py::arg("start") = p.parameter.start,
                            py::arg("value") = p.value, py::arg("stderr") = p.stderr_si, py::arg("unit") = p.parameter.unit,
                            py::arg("identifiable") = p.identifiable, py::arg("verdict") = p.verdict));
    return out;
}

// The fit thorlx-calibrate makes (defaults: its own), without files: the fitted values as data.
py::dict calibrateModel(const std::string& model_path, const std::vector<std::string>& measurement_dirs,
                        const std::vector<std::string>& paths, const std::string& scenario_dir, int max_iterations) {
    thorlx::calibrate::CalibrationResult r;
    {
        Interruptible released;
        const thorlx::ModelDescription model = thorlx::readModelFile(model_path);
        const auto params = thorlx::calibrate::makeParameters(model, paths, {});
        std::vector<std::unique_ptr<thorlx::calibrate::CrashTestResidual>> tests;
        for (auto& t : thorlx::calibrate::readMeasuredCrashTests(
                 measurement_dirs, scenario_dir.empty() ? thorlx::dataRoot() + "/data/scenarios" : scenario_dir, model_path))
            tests.push_back(std::make_unique<thorlx::calibrate::CrashTestResidual>(model, t.scenario, std::move(t.measurement),
                                                                              params, channelTable()));
        std::vector<const thorlx::calibrate::ResidualBlock*> blocks;
        for (const auto& t : tests) blocks.push_back(t.get());
        thorlx::calibrate::CalibrationOptions o;
        if (max_iterations > 0) o.max_iterations = max_iterations;
        r = thorlx::calibrate::fitParameters(params, blocks, o);
    }
    raiseIfInterrupted();
    return py::dict(py::arg("parameters") = parameterResults(r.params), py::arg("cost_before") = r.cost_before,
                    py::arg("cost_after") = r.cost_after, py::arg("converged") = r.converged,
                    py::arg("failure") = r.failure, py::arg("termination") = r.termination,
                    py::arg("iterations") = r.iterations, py::arg("simulations") = r.evaluations,
                    py::arg("wall_s") = r.wall_s);
}

// The diagnosis thorlx-diagnose makes (its defaults), as data.
py::dict diagnoseModel(const std::string& model_path, const std::vector<std::string>& measurement_dirs,
                       std::vector<std::string> base, const std::string& scenario_dir, int max_effects, bool families) {
    thorlx::diagnose::Diagnosis d;
    {
        Interruptible released;
        const thorlx::ModelDescription model = thorlx::readModelFile(model_path);
        const auto tests = thorlx::calibrate::readMeasuredCrashTests(
            measurement_dirs, scenario_dir.empty() ? thorlx::dataRoot() + "/data/scenarios" : scenario_dir, model_path);
        thorlx::diagnose::DiagnosisOptions o;
        o.base_parameters = base.empty() ? thorlx::diagnose::defaultBaseParameters() : std::move(base);
        o.max_effects = max_effects;
        o.families = families;
        o.fit.max_iterations = 15;  // as thorlx-diagnose
        d = thorlx::diagnose::diagnose(model, tests, thorlx::diagnose::catalogueFor(model), channelTable(), o);
    }
    raiseIfInterrupted();
    py::list steps, rounds;
    for (const auto& s : d.steps)
        steps.append(py::dict(py::arg("label") = s.label, py::arg("cost") = s.cost, py::arg("iso18571") = s.iso_total,
                              py::arg("floor_multiple") = s.floor_multiple, py::arg("elapsed_s") = s.elapsed_s));
    for (const auto& r : d.rounds) {
        py::list cands;
        for (const auto& c : r.screened)
            cands.append(py::dict(py::arg("effect") = c.effect.name, py::arg("kind") = c.effect.kind,
                                  py::arg("explained_share") = c.explained_share, py::arg("refitted") = c.refitted,
                                  py::arg("delta_ic") = c.delta_ic, py::arg("strength") = c.strength,
                                  py::arg("strength_stderr") = c.strength_stderr, py::arg("accepted") = c.accepted,
                                  py::arg("lookalikes") = c.lookalikes, py::arg("verdict") = c.verdictText()));
        rounds.append(py::dict(py::arg("round") = r.round, py::arg("accepted") = r.accepted, py::arg("candidates") = cands));
    }
    return py::dict(py::arg("accepted") = d.accepted, py::arg("steps") = steps, py::arg("rounds") = rounds,
                    py::arg("remains") = d.residual_kind.kind, py::arg("where") = d.residual_kind.where,
                    py::arg("noise_floor") = d.noise_floor, py::arg("validation_floor") = d.validation_floor,
                    py::arg("parameters") = parameterResults(d.final_parameters),
                    py::arg("simulations") = d.simulations, py::arg("wall_s") = d.wall_s);
}

}  // namespace

PYBIND11_MODULE(_core, m) {
    m.doc() = "libthorlx's C++ core (see the thorlx package)";
    // thorlx.Error, a RuntimeError: the library's bad-input and failure messages.
    py::register_exception<thorlx::Error>(m, "Error", PyExc_RuntimeError);
    py::register_exception_translator([](std::exception_ptr p) {  // tried before the one above
        try {
            if (p) std::rethrow_exception(p);
        } catch (const thorlx::Error& e) {
            if (!thorlx::interruptRequested()) throw;
            thorlx::clearInterrupt();
            PyErr_SetString(PyExc_KeyboardInterrupt, (std::string("interrupted: ") + e.what()).c_str());
        }
    });
    m.def("run_scenario", &runScenario, py::arg("scenario_path"), py::arg("model_path") = "",
          py::arg("parameters") = std::map<std::string, double>{}, py::arg("out") = "",
          py::arg("scenario_origin") = "", py::arg("model_origin") = "",
          "Runs the scenario file (with model_path as its model if given, and the parameter overrides, "
          "model-file paths to SI values); returns the channels and figures as a dict. With out, a "
          "completed run's files go there as thorlx-sim writes them, naming the origins given.");
    m.def("compare", &compareWithMeasurement, py::arg("scenario_path"), py::arg("model_path"), py::arg("parameters"),
          py::arg("measurement_dirs"), py::arg("report_path") = "", py::arg("uncertainty") = "",
          py::arg("sigmas") = std::map<std::string, double>{}, py::arg("samples") = 0, py::arg("threads") = 2,
          "Runs the scenario and compares it with the measurement set (ISO/TS 18571, CORA, injury criteria).");
    m.def("calibrate", &calibrateModel, py::arg("model_path"), py::arg("measurement_dirs"), py::arg("parameters"),
          py::arg("scenario_dir") = "", py::arg("max_iterations") = 0,
          "Fits the parameters (model-file paths) to the measured tests, as thorlx-calibrate does.");
    m.def("diagnose", &diagnoseModel, py::arg("model_path"), py::arg("measurement_dirs"),
          py::arg("base") = std::vector<std::string>{}, py::arg("scenario_dir") = "", py::arg("max_effects") = 3,
          py::arg("families") = true, "Which physical effect the model is missing, as thorlx-diagnose finds it.");
    m.def("write_model_with", [](const std::string& in_path, const std::map<std::string, double>& values,
                                 const std::string& out_path, const std::string& source) {
        std::map<std::string, thorlx::calibrate::ParameterUpdate> updates;
        for (const auto& [path, v] : values) updates[path] = {v, source};
        py::gil_scoped_release release;
        thorlx::calibrate::writeModelFileWithUpdates(in_path, updates, out_path);
    }, py::arg("in_path"), py::arg("values"), py::arg("out_path"), py::arg("source"),
          "Writes a copy of the model file with these parameters (paths to SI values) changed, their source set.");
    m.def("default_model_path", [] { return thorlx::readScenarioFile(thorlx::findScenarioFile("ball1")).model_file; },
          "The bundled model file (the one the bundled scenarios name).");
    // The inputs' uncertainty as the validation reads it, and draws from it (validate/validation.h).
    m.def("input_uncertainty", [](const std::string& source, const std::string& model_path) {
        const thorlx::validate::InputUncertainty u = thorlx::validate::readInputUncertainty(source, model_path);
        return py::make_tuple(u.paths, u.sigma, u.correlation, u.source);
    }, py::arg("source"), py::arg("model_path"),
          "(paths, sigma, correlation, source) from 'model' (the model file's sigma attributes) or a calibration.json.");
    m.def("parameter_draws", [](const std::vector<std::string>& paths, const std::vector<double>& sigma,
                                const std::vector<std::vector<double>>& correlation, const std::string& model_path,
                                int n, std::uint64_t seed) {
        thorlx::validate::InputUncertainty u;
        u.paths = paths;
        u.sigma = sigma;
        u.correlation = correlation;
        u.source = "thorlx.input_draws";
        thorlx::validate::checkInputUncertainty(u, thorlx::readModelFile(model_path), "thorlx.input_draws");
        if (n < 2) throw thorlx::Error("thorlx.input_draws: n = " + std::to_string(n) + ", expected at least 2");
        return thorlx::validate::parameterDraws(u, n, seed);
    }, py::arg("paths"), py::arg("sigma"), py::arg("correlation"), py::arg("model_path"), py::arg("n"), py::arg("seed"),
          "n Latin-hypercube draws of the parameters' deviations (SI), correlated, as the validation draws them.");
    m.def("find_scenario_file", &thorlx::findScenarioFile, py::arg("name_or_path"),
          "The scenario file a path or a bundled scenario name (\"ball1\") stands for.");
    m.def("model_parameters", [](const std::string& model_path) {
        const thorlx::ModelDescription model = thorlx::readModelFile(model_path);
        py::dict out;
        for (const std::string& path : model.parameterPaths()) {
            const thorlx::Parameter& p = model.parameterByPath(path);
            out[py::str(path)] = py::dict(py::arg("value") = p.value, py::arg("unit") = p.dimension,
                                          py::arg("source") = p.source, py::arg("line") = p.line);
        }
        return out;
    }, py::arg("model_path"), "Every parameter of a model file by path: SI value, SI unit, provenance, line.");
    m.attr("version") = THORLX_VERSION;
}
