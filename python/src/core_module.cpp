// thorlx._core: the C++ side of the Python package (python/thorlx). Thin on
// purpose: it reads a scenario and a model file, runs, and hands back the
// channels as one NumPy array; descriptions, sweeps and sensitivity are Python
// (python/thorlx/*.py). The GIL is released while the leg runs, so threads (and
// a Dask worker's other tasks) go on; thorlx::Error becomes thorlx.Error with
// the library's message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <map>
#include <string>

#include "thorlx/channel_table.h"
#include "thorlx/compare/injury_criteria.h"
#include "thorlx/error.h"
#include "thorlx/model_description.h"
#include "thorlx/scenario.h"
#include "thorlx/simulation.h"

namespace py = pybind11;

namespace {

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

py::dict runScenario(const std::string& scenario_path, const std::string& model_path,
                     const std::map<std::string, double>& parameters) {
    thorlx::RunResult r;
    thorlx::ChannelSet ti;
    std::string name;
    {
        py::gil_scoped_release release;  // nothing below touches Python
        const thorlx::Scenario sc = prepared(scenario_path, model_path, parameters);
        name = sc.name;
        static const thorlx::ChannelTable table = thorlx::readChannelTable(thorlx::defaultChannelTablePath());
        r = thorlx::runScenario(sc, table);
        if (r.completed) ti = thorlx::compare::tibiaIndexChannels(r.channels);
    }
    const std::size_t n_ch = r.channels.channels.size(), n = r.channels.sampleCount();
    py::array_t<double> values({n_ch, n});  // C order: one row a channel
    double* out = values.mutable_data();
    py::list codes, names, units;
    for (std::size_t c = 0; c < n_ch; ++c) {
        const thorlx::Channel& ch = r.channels.channels[c];
        std::memcpy(out + c * n, ch.values.data(), n * sizeof(double));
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
    d["values"] = values;
    d["t0"] = r.channels.t0;
    d["dt"] = r.channels.dt;
    d["energy_error"] = r.energy_error;
    d["steps"] = r.steps;
    d["wall_s"] = r.wall_s;
    d["tibia_index"] = tibia;
    return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
    m.doc() = "libthorlx's C++ core (see the thorlx package)";
    // thorlx.Error, a RuntimeError: the library's bad-input and failure messages.
    py::register_exception<thorlx::Error>(m, "Error", PyExc_RuntimeError);
    m.def("run_scenario", &runScenario, py::arg("scenario_path"), py::arg("model_path") = "",
          py::arg("parameters") = std::map<std::string, double>{},
          "Runs the scenario file (with model_path as its model if given, and the parameter overrides, "
          "model-file paths to SI values); returns the channels and figures as a dict.");
    m.def("find_scenario_file", &thorlx::findScenarioFile, py::arg("name_or_path"),
          "The scenario file a path or a bundled scenario name (\"ball1\") stands for.");
    m.def("parameter_paths", [](const std::string& model_path) {
        const thorlx::ModelDescription model = thorlx::readModelFile(model_path);
        std::vector<std::string> out;
        for (const auto& p : model.parameterPaths()) out.push_back(p);
        return out;
    }, py::arg("model_path"), "Every parameter path of a model file (what parameters= may set).");
    m.attr("version") = THORLX_VERSION;
}
