#include "thorlx/run_outputs.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "thorlx/compare/injury_criteria.h"
#include "thorlx/error.h"
#include "thorlx/io/channel_csv.h"
#include "thorlx/io/iso_mme.h"

namespace thorlx {

using nlohmann::json;

ChannelExtremes extremesOf(const ChannelSet& set, const Channel& c) {
    ChannelExtremes e;
    if (c.values.empty()) return e;
    e.min = e.max = c.values[0];
    e.t_min = e.t_max = set.timeAt(0);
    for (std::size_t i = 1; i < c.values.size(); ++i) {
        if (c.values[i] < e.min) e.min = c.values[i], e.t_min = set.timeAt(i);
        if (c.values[i] > e.max) e.max = c.values[i], e.t_max = set.timeAt(i);
    }
    return e;
}

namespace {

// @p origin with its defaults filled in: the scenario's own file and model.
RunOrigin resolved(RunOrigin origin, const Scenario& sc) {
    if (origin.scenario_file.empty()) origin.scenario_file = sc.file;
    if (origin.model_file.empty()) origin.model_file = sc.model_file;
    return origin;
}

json summaryOf(const Scenario& sc, const RunResult& r, const ChannelSet& tibia_index, const RunOrigin& origin) {
    json criteria = json::object();
    for (const Channel& c : tibia_index.channels) {
        const ChannelExtremes e = extremesOf(tibia_index, c);
        criteria[c.iso_code] = {{"name", c.name}, {"max", e.max}, {"t_max_s", e.t_max}, {"cfc", c.cfc},
                                {"critical_values", compare::TibiaIndexLimits{}.source}};
    }
    json ch = json::object();
    for (std::size_t k = 0; k < r.channels.channels.size(); ++k) {
        const Channel& c = r.channels.channels[k];
        const ChannelExtremes e = extremesOf(r.channels, c);
        ch[c.iso_code] = {{"name", c.name}, {"unit", c.unit}, {"quantity", r.channel_quantities[k]},
                          {"min", e.min}, {"max", e.max}, {"t_min_s", e.t_min}, {"t_max_s", e.t_max}};
    }
    json overrides = json::object();
    for (const auto& [path, value] : sc.leg.parameters) overrides[path] = value;
    json numerical = nullptr;
    if (origin.finer) {
        const RunResult& f = *origin.finer;
        double largest = 0;
        std::string where;
        for (std::size_t k = 0; k < r.channels.channels.size(); ++k) {
            const Channel& c = r.channels.channels[k];
            const Channel* fc = nullptr;
            for (const Channel& x : f.channels.channels)
                if (x.iso_code == c.iso_code) fc = &x;
            if (!fc || fc->values.size() != c.values.size())
                throw Error("scenario " + sc.name + ": the finer run lacks channel " + c.iso_code + " or its samples");
            double mx = 0, sq = 0, peak = 0;
            for (std::size_t i = 0; i < c.values.size(); ++i) {
                const double d = std::fabs(c.values[i] - fc->values[i]);
                mx = std::max(mx, d);
                sq += d * d;
                peak = std::max(peak, std::fabs(c.values[i]));
            }
            const double of_peak = peak > 0 ? mx / peak : 0;
            ch[c.iso_code]["u_num"] = {{"max", mx}, {"rms", c.values.empty() ? 0.0 : std::sqrt(sq / double(c.values.size()))},
                                       {"max_of_peak", of_peak}};
            if (of_peak > largest && r.channel_quantities[k].rfind("energy.", 0) != 0) {
                largest = of_peak;
                where = c.iso_code;
            }
        }
        numerical = {{"finer_run", origin.finer_what}, {"largest_of_peak", largest}, {"channel", where},
                     {"method", "u_num = |x - x_fine| per sample, x_fine the scenario at the finer accuracy (energies "
                                "left out of the largest)"}};
    }
    return {{"scenario", sc.name},
            {"scenario_file", origin.scenario_file},
            {"model", origin.model_file},
            {"parameter_overrides", overrides},
            {"writer", origin.writer},
            {"completed", r.completed},
            {"duration_s", sc.duration},
            {"output_rate_hz", sc.output_rate},
            {"solver", {{"integrator", sc.solver.integrator}, {"accuracy", sc.solver.accuracy},
                        {"fixed_step_s", sc.solver.fixed_step}}},
            {"wall_s", r.wall_s},
            {"real_time_factor", r.wall_s > 0 ? json(sc.duration / r.wall_s) : json(nullptr)},  // simulated over wall time
            {"steps", r.steps},
            {"realizations", r.realizations},
            {"energy_reference_J", r.energy_reference},
            {"energy_error", r.energy_error},
            {"warnings", r.warnings},
            {"tibia_index", criteria},
            {"numerical_uncertainty", numerical},
            {"channels", ch}};
}

}  // namespace

ChannelSet stageRunOutputs(const Scenario& sc, const RunResult& r, io::OutputFolder& out, const std::string& prefix,
                           const RunOrigin& given) {
    if (!r.completed)
        throw Error("scenario " + sc.name + ": the run did not complete (" + r.failure + "); it has no outputs to write");
    const RunOrigin origin = resolved(given, sc);
    io::IsoMmeHeader h;
    h.test_number = sc.name;
    h.title = sc.description;
    h.data_source = "simulation";
    h.fields.push_back({"Comments", "libthorlx " + origin.writer + ", scenario " + origin.scenario_file + ", model " +
                                        origin.model_file});
    io::writeIsoMme(r.channels, out.stage(prefix + "iso-mme"), h);
    io::writeChannelCsv(r.channels, out.stage(prefix + "channels.csv"));
    std::string ti_note;
    const ChannelSet ti = compare::runTibiaIndex(r.channels, ti_note);
    if (!ti.channels.empty()) {
        h.fields.push_back({"Comments", "Tibia Index from the load cells' Fz, Mx, My at CFC 600 (Euro NCAP protocol)"});
        io::writeIsoMme(ti, out.stage(prefix + "criteria"), h);
    }
    json summary = summaryOf(sc, r, ti, origin);
    if (!ti_note.empty()) summary["tibia_index_note"] = ti_note;
    out.write(prefix + "summary.json", summary.dump(2) + "\n");
    return ti;
}

ChannelSet writeRunOutputs(const Scenario& sc, const RunResult& r, const std::string& dir, const RunOrigin& origin) {
    io::OutputFolder folder(dir, origin.writer);
    ChannelSet ti = stageRunOutputs(sc, r, folder, "", origin);
    folder.commit();
    return ti;
}

}  // namespace thorlx
