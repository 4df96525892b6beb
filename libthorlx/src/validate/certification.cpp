#include "thorlx/validate/certification.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "message_number.h"
#include "thorlx/error.h"
#include "thorlx/parallel.h"
#include "thorlx/scenario.h"

namespace thorlx::validate {

namespace {

std::string num(double v) { return messageNumber(v); }


const char* kSource = "THOR-LX certification (manufacturer's mandatory requirements), docs/reference.md section 1";

const std::vector<double>& channel(const RunResult& r, const std::string& quantity, const CertificationCorridor& c) {
    for (std::size_t i = 0; i < r.channel_quantities.size() && i < r.channels.channels.size(); ++i)
        if (r.channel_quantities[i] == quantity) return r.channels.channels[i].values;
    throw Error("certification corridor '" + c.id + "': the run of " + c.scenario + " has no channel of " + quantity);
}

// The ankle angle (deg, positive) where the applied moment first crosses `target` (N m).
double angleAt(const RunResult& r, double target, const CertificationCorridor& c) {
    const auto& m = channel(r, "applied_moment_ankle_eversion.moment", c);
    const auto& a = channel(r, "ankle_eversion.angle", c);
    for (std::size_t i = 1; i < m.size() && i < a.size(); ++i)
        if ((m[i - 1] - target) * (m[i] - target) <= 0 && m[i] != m[i - 1]) {
            const double w = (target - m[i - 1]) / (m[i] - m[i - 1]);
            return std::fabs(((1 - w) * a[i - 1] + w * a[i]) * 180 / M_PI);
        }
    throw Error("certification corridor '" + c.id + "': the applied moment never reached " + num(target) + " N m");
}

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

}  // namespace

const std::vector<CertificationCorridor>& certificationCorridors() {
    static const std::vector<CertificationCorridor> all = {
        {"ie_angle_at_6Nm_inversion", "ankle angle at 6 N m, inversion", "cert_inversion_eversion", "deg", 17.5, 21.3, kSource},
        {"ie_angle_at_6Nm_eversion", "ankle angle at 6 N m, eversion", "cert_inversion_eversion", "deg", 17.5, 21.3, kSource},
        {"ie_angle_at_23Nm_inversion", "ankle angle at 23 N m, inversion", "cert_inversion_eversion", "deg", 29.3, 35.9, kSource},
        {"ie_angle_at_23Nm_eversion", "ankle angle at 23 N m, eversion", "cert_inversion_eversion", "deg", 29.3, 35.9, kSource},
        {"ball_lower_tibia_compression", "peak lower tibia compression, ball-of-foot impact", "ball1", "N", 3058, 3738, kSource},
        {"ball_ankle_resistive_moment", "peak ankle resistive moment, ball-of-foot impact", "ball1", "N*m", 76.2, 93.2, kSource},
    };
    return all;
}

double corridorValue(const CertificationCorridor& c, const RunResult& r) {
    if (c.id == "ie_angle_at_6Nm_inversion") return angleAt(r, +6, c);
    if (c.id == "ie_angle_at_6Nm_eversion") return angleAt(r, -6, c);
    if (c.id == "ie_angle_at_23Nm_inversion") return angleAt(r, +23, c);
    if (c.id == "ie_angle_at_23Nm_eversion") return angleAt(r, -23, c);
    if (c.id == "ball_lower_tibia_compression") {
        const auto& f = channel(r, "lower_load_cell.Fz", c);
        return -*std::min_element(f.begin(), f.end());
    }
    if (c.id == "ball_ankle_resistive_moment") {
        const auto& m = channel(r, "ankle_dorsi.moment_from_lower_load_cell", c);
        return -*std::min_element(m.begin(), m.end());
    }
    throw Error("certification corridor '" + c.id + "': no such corridor");
}

std::vector<CorridorProbability> certificationProbabilities(const ChannelTable& table, const CertificationOptions& o) {
    const InputUncertainty& in = o.inputs;
    const std::size_t p = in.paths.size();
    if (o.samples < 0 || o.samples == 1)
        throw Error("certification: " + std::to_string(o.samples) + " samples, expected 0 (linearized only) or at least 2");
    std::vector<std::string> scenarios;
    for (const auto& c : certificationCorridors())
        if (std::find(scenarios.begin(), scenarios.end(), c.scenario) == scenarios.end()) scenarios.push_back(c.scenario);

    // Runs: per scenario the nominal, +-1 sigma per parameter, the draws (the same for both).
    struct Run {
        std::string scenario, label;
        Scenario sc;
        RunResult result;
    };
    std::vector<Run> runs;
    const auto draws = p > 0 && o.samples > 0 ? parameterDraws(in, o.samples, o.seed) : std::vector<std::vector<double>>{};
    for (const std::string& name : scenarios) {
        Scenario sc = readScenarioFile(findScenarioFile(name));
        if (!o.model_file.empty()) sc.model_file = o.model_file;
        const ModelDescription model = readModelFile(sc.model_file);
        checkInputUncertainty(in, model, "certification, inputs from " + in.source);
        std::vector<double> nominal(p);
        for (std::size_t i = 0; i < p; ++i) nominal[i] = nominalValue(sc, model, in.paths[i]);
        runs.push_back({name, "nominal", sc, {}});
        for (std::size_t i = 0; i < p; ++i)
            for (int sgn : {+1, -1}) {
                Run r{name, "", sc, {}};
                const double x = nominal[i] + sgn * in.sigma[i];
                r.sc.leg.parameters[in.paths[i]] = x;
                r.label = in.paths[i] + " = " + num(x);
                runs.push_back(std::move(r));
            }
        for (std::size_t s = 0; s < draws.size(); ++s) {
            Run r{name, "sample " + std::to_string(s + 1), sc, {}};
            for (std::size_t i = 0; i < p; ++i) r.sc.leg.parameters[in.paths[i]] = nominal[i] + draws[s][i];
            runs.push_back(std::move(r));
        }
    }
    if (o.progress)
        o.progress("certification: " + std::to_string(runs.size()) + " runs (" + std::to_string(scenarios.size()) +
                   " scenarios: nominal, " + std::to_string(2 * p) + " at +-1 sigma, " + std::to_string(draws.size()) +
                   " sampled)");
    parallelFor(std::max(1, o.threads), runs.size(), [&](std::size_t i) { runs[i].result = runScenario(runs[i].sc, table); });

    std::vector<CorridorProbability> out;
    for (const auto& c : certificationCorridors()) {
        const Run* base = nullptr;
        std::vector<const Run*> pm, samples;
        for (const Run& r : runs) {
            if (r.scenario != c.scenario) continue;
            const bool is_sample = r.label.rfind("sample ", 0) == 0;
            if (!r.result.completed && !is_sample)
                throw Error("certification corridor '" + c.id + "': the run of " + c.scenario + " at " + r.label +
                            " failed: " + r.result.failure);
            if (r.label == "nominal") base = &r;
            else if (is_sample) {
                if (r.result.completed) samples.push_back(&r);
            } else pm.push_back(&r);
        }
        CorridorProbability cp;
        cp.corridor = c;
        cp.nominal = corridorValue(c, base->result);
        std::vector<double> half(p);
        for (std::size_t i = 0; i < p; ++i) half[i] = 0.5 * (corridorValue(c, pm[2 * i]->result) - corridorValue(c, pm[2 * i + 1]->result));
        cp.sd = linearizedSd(half, in);
        cp.probability_linearized = cp.sd > 0 ? normalCdf((c.upper - cp.nominal) / cp.sd) - normalCdf((c.lower - cp.nominal) / cp.sd)
                                              : double(cp.nominal >= c.lower && cp.nominal <= c.upper);
        if (samples.size() >= 2) {
            double inside = 0, mean = 0, sq = 0;
            std::vector<double> v;
            for (const Run* r : samples) v.push_back(corridorValue(c, r->result));
            for (double x : v) {
                inside += x >= c.lower && x <= c.upper;
                mean += x;
            }
            mean /= double(v.size());
            for (double x : v) sq += (x - mean) * (x - mean);
            cp.probability_sampled = inside / double(v.size());
            cp.sampled_mean = mean;
            cp.sampled_sd = std::sqrt(sq / double(v.size() - 1));
            cp.samples = int(v.size());
        }
        out.push_back(cp);
    }
    return out;
}

std::string certificationJson(const std::vector<CorridorProbability>& result, const CertificationOptions& o) {
    using nlohmann::json;
    auto n = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
    json rows = json::array();
    for (const auto& c : result)
        rows.push_back({{"id", c.corridor.id}, {"name", c.corridor.name}, {"scenario", c.corridor.scenario},
                        {"unit", c.corridor.unit}, {"lower", c.corridor.lower}, {"upper", c.corridor.upper},
                        {"source", c.corridor.source}, {"model", n(c.nominal)}, {"sd_linearized", n(c.sd)},
                        {"probability_linearized", n(c.probability_linearized)},
                        {"probability_sampled", n(c.probability_sampled)}, {"sampled_mean", n(c.sampled_mean)},
                        {"sampled_sd", n(c.sampled_sd)}, {"samples", c.samples}});
    const json j = {{"format", "libthorlx-certification-1"}, {"model", o.model_file}, {"inputs", o.inputs.source},
                    {"parameters", o.inputs.paths},          {"sigma", o.inputs.sigma},
                    {"samples", o.samples},                  {"corridors", rows}};
    return j.dump(2) + "\n";
}

}  // namespace thorlx::validate
