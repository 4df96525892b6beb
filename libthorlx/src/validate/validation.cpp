#include "thorlx/validate/validation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <random>

#include <Eigen/Dense>

#include "../io/json_text.h"
#include "thorlx/compare/channel_matching.h"
#include "thorlx/compare/simulation_data.h"
#include "thorlx/diagnose/noise_floor.h"
#include "message_number.h"
#include "thorlx/error.h"
#include "thorlx/parallel.h"
#include "thorlx/simulation.h"

namespace thorlx::validate {

namespace cmp = thorlx::compare;

double normalQuantile(double p) {
    if (!(p > 0 && p < 1)) throw Error("normalQuantile: p = " + std::to_string(p) + ", expected 0 < p < 1");
    static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                               1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
    static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                               6.680131188771972e+01,  -1.328068155288572e+01};
    static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                               -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
    static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                               3.754408661907416e+00};
    const double lo = 0.02425;
    double x;
    if (p < lo) {
        const double q = std::sqrt(-2 * std::log(p));
        x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    } else if (p <= 1 - lo) {
        const double q = p - 0.5, r = q * q;
        x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
            (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
    } else {
        const double q = std::sqrt(-2 * std::log(1 - p));
        x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    }
    // One Halley step on Phi(x) - p.
    const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
    const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
    return x - u / (1 + x * u / 2);
}

namespace {

std::string num(double v) { return messageNumber(v); }


// The correlation matrix's checks, shared by the calibration reader and the model check.
void checkCorrelation(const std::vector<std::vector<double>>& r, std::size_t p, const std::string& where) {
    if (r.empty()) return;
    if (r.size() != p) throw Error(where + ": the correlation matrix has " + std::to_string(r.size()) + " rows, expected " + std::to_string(p));
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(Eigen::Index(p), Eigen::Index(p));
    for (std::size_t i = 0; i < p; ++i) {
        if (r[i].size() != p)
            throw Error(where + ": correlation row " + std::to_string(i + 1) + " has " + std::to_string(r[i].size()) +
                        " entries, expected " + std::to_string(p));
        for (std::size_t j = 0; j < p; ++j) {
            const double v = r[i][j];
            if (!std::isfinite(v) || std::fabs(v) > 1 + 1e-9)
                throw Error(where + ": correlation [" + std::to_string(i + 1) + "][" + std::to_string(j + 1) + "] = " +
                            num(v) + ", expected a finite number in [-1, 1]");
            m(Eigen::Index(i), Eigen::Index(j)) = v;
        }
        if (std::fabs(r[i][i] - 1) > 1e-6)
            throw Error(where + ": correlation [" + std::to_string(i + 1) + "][" + std::to_string(i + 1) + "] = " +
                        num(r[i][i]) + ", expected 1 on the diagonal");
    }
    if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-6) throw Error(where + ": the correlation matrix is not symmetric");
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
    if (es.eigenvalues().minCoeff() < -1e-6)
        throw Error(where + ": the correlation matrix is not positive semi-definite (smallest eigenvalue " +
                    num(es.eigenvalues().minCoeff()) + ")");
}

// A factor L with L L^T = R (R positive semi-definite): from the eigen decomposition, which
// a rank-deficient R (two parameters a fit could not tell apart) still has.
Eigen::MatrixXd correlationFactor(const std::vector<std::vector<double>>& r, std::size_t p) {
    if (r.empty()) return Eigen::MatrixXd::Identity(Eigen::Index(p), Eigen::Index(p));
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(Eigen::Index(p), Eigen::Index(p));
    for (std::size_t i = 0; i < p; ++i)
        for (std::size_t j = 0; j < p; ++j) m(Eigen::Index(i), Eigen::Index(j)) = r[i][j];
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
    const Eigen::VectorXd ev = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    return es.eigenvectors() * ev.asDiagonal();
}

double rms(const std::vector<double>& x) {
    if (x.empty()) return 0;
    double s = 0;
    for (double v : x) s += v * v;
    return std::sqrt(s / double(x.size()));
}

// One run of the scenario, compared as the nominal run was.
struct Variant {
    std::string label;                       // for errors: "accuracy 1e-06", "K0 = 1.1e6"
    Scenario scenario;
    std::map<std::string, std::vector<double>> sim;  // by measured code, on the common base
    std::map<std::string, double> criteria;          // by id
    bool ok = false;
    std::string failure;
    std::string run_folder;  // a run made elsewhere (ValidationOptions::sample_runs)
    bool other_test = false;  // such a run of another scenario: not a draw of this test
};

void runVariant(Variant& v, const cmp::MeasurementSet& m, const ChannelTable& table, const cmp::CompareOptions& co,
                const cmp::CrashTestComparison& nominal) {
    cmp::SimulationData sim;
    if (!v.run_folder.empty()) {  // made elsewhere: read, not simulated
        try {
            sim = cmp::readSimulationRun(v.run_folder, table);
        } catch (const std::exception& e) {
            v.failure = e.what();
            return;
        }
        if (sim.name != v.scenario.name) {  // another test's draw: not this one's
            v.other_test = true;
            return;
        }
    } else {
        const RunResult r = runScenario(v.scenario, table);
        if (!r.completed) {
            v.failure = r.failure;
            return;
        }
        sim = cmp::simulationFromRun(v.scenario.name, v.scenario.file, r);
    }
    const cmp::CrashTestComparison c = cmp::compareCrashTest(m, sim, co);
    for (const auto& ch : c.channels) v.sim[ch.iso_code] = ch.sim;
    for (const auto& k : c.criteria)
        if (k.available) v.criteria[k.id] = k.model;
    for (const auto& ch : nominal.channels) {
        auto it = v.sim.find(ch.iso_code);
        if (it == v.sim.end() || it->second.size() != ch.sim.size()) {
            v.failure = "channel " + ch.iso_code + " is not on the nominal run's base (" +
                        (it == v.sim.end() ? std::string("missing") : std::to_string(it->second.size()) + " samples") + ")";
            return;
        }
    }
    v.ok = true;
}

// Latin hypercube in the standard normal space: per dimension one draw in each of the n
// strata of probability, the strata's order shuffled.
std::vector<std::vector<double>> latinHypercubeNormal(std::size_t n, std::size_t p, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<std::vector<double>> z(n, std::vector<double>(p));
    for (std::size_t j = 0; j < p; ++j) {
        std::vector<std::size_t> order(n);
        std::iota(order.begin(), order.end(), 0);
        std::shuffle(order.begin(), order.end(), rng);
        for (std::size_t i = 0; i < n; ++i) {
            double q = (double(order[i]) + u(rng)) / double(n);
            q = std::clamp(q, 1e-12, 1 - 1e-12);
            z[i][j] = normalQuantile(q);
        }
    }
    return z;
}

}  // namespace

std::vector<std::vector<double>> parameterDraws(const InputUncertainty& u, int n, std::uint64_t seed) {
    const std::size_t p = u.paths.size();
    const Eigen::MatrixXd L = correlationFactor(u.correlation, p);
    std::vector<std::vector<double>> out;
    for (const auto& z : latinHypercubeNormal(std::size_t(std::max(0, n)), p, seed)) {
        const Eigen::VectorXd y = L * Eigen::Map<const Eigen::VectorXd>(z.data(), Eigen::Index(p));
        std::vector<double> d(p);
        for (std::size_t i = 0; i < p; ++i) d[i] = u.sigma[i] * y(Eigen::Index(i));
        out.push_back(d);
    }
    return out;
}

double linearizedSd(const std::vector<double>& half, const InputUncertainty& u) {
    double s = 0;
    for (std::size_t i = 0; i < half.size(); ++i)
        for (std::size_t j = 0; j < half.size(); ++j)
            s += half[i] * half[j] * (u.correlation.empty() ? double(i == j) : u.correlation[i][j]);
    return std::sqrt(std::max(0.0, s));
}

double nominalValue(const Scenario& sc, const ModelDescription& model, const std::string& path) {
    auto it = sc.leg.parameters.find(path);
    return it != sc.leg.parameters.end() ? it->second : model.parameterByPath(path).value;
}

Scenario finerScenario(const Scenario& sc, double refinement, std::string* what) {
    if (!(refinement > 1) || !std::isfinite(refinement))
        throw Error("scenario '" + sc.name + "': accuracy refinement " + num(refinement) + ", expected a number > 1");
    Scenario f = sc;
    std::string w;
    if (f.solver.fixed_step > 0) {
        f.solver.fixed_step /= 2;
        w = "fixed step " + num(f.solver.fixed_step) + " s (the scenario's " + num(sc.solver.fixed_step) + " s)";
    } else {
        f.solver.accuracy /= refinement;
        w = "accuracy " + num(f.solver.accuracy) + " (the scenario's " + num(sc.solver.accuracy) + ")";
    }
    if (what) *what = w;
    return f;
}

InputUncertainty inputUncertaintyFromModel(const ModelDescription& model) {
    InputUncertainty u;
    u.source = "model file " + model.file + " (sigma attributes, independent)";
    for (const std::string& path : model.parameterPaths()) {
        const Parameter& p = model.parameterByPath(path);
        if (p.sigma > 0) {
            u.paths.push_back(path);
            u.sigma.push_back(p.sigma);
        }
    }
    return u;
}

InputUncertainty readCalibrationUncertainty(const std::string& path) {
    const nlohmann::json j = io::readJsonFile(path, "calibration result");
    const std::string where = "calibration result '" + path + "'";
    if (!j.is_object() || !j.contains("params") || !j["params"].is_object())
        throw Error(where + ": no \"params\" object (expected thorlx-calibrate's calibration.json)");
    InputUncertainty u;
    u.source = path + " (standard errors and correlation of the fit)";
    std::vector<std::string> order;
    if (j.contains("correlation") && j["correlation"].is_object() && j["correlation"].contains("params"))
        for (const auto& n : j["correlation"]["params"]) {
            if (!n.is_string()) throw Error(where + ": \"correlation\".\"params\" holds a non-string");
            order.push_back(n.get<std::string>());
        }
    else
        for (auto it = j["params"].begin(); it != j["params"].end(); ++it) order.push_back(it.key());
    for (const std::string& name : order) {
        if (!j["params"].contains(name)) throw Error(where + ": the correlation names '" + name + "', which \"params\" lacks");
        const nlohmann::json& e = j["params"][name];
        const std::string field = where + ": \"params\".\"" + name + "\".\"stderr\"";
        if (!e.is_object() || !e.contains("stderr")) throw Error(field + " is missing");
        if (!e["stderr"].is_number())
            throw Error(field + " is " + e["stderr"].dump() +
                        ", expected a number (the fit's covariance failed: the parameter has no standard error)");
        const double s = e["stderr"].get<double>();
        if (!std::isfinite(s) || !(s > 0)) throw Error(field + " = " + num(s) + ", expected a finite number > 0");
        u.paths.push_back(name);
        u.sigma.push_back(s);
    }
    if (j.contains("correlation") && j["correlation"].is_object() && j["correlation"].contains("matrix")) {
        const nlohmann::json& m = j["correlation"]["matrix"];
        if (!m.is_array()) throw Error(where + ": \"correlation\".\"matrix\" is not an array of rows");
        for (const auto& row : m) {
            if (!row.is_array()) throw Error(where + ": \"correlation\".\"matrix\" holds a row that is not an array");
            std::vector<double> r;
            for (const auto& x : row) {
                if (!x.is_number())
                    throw Error(where + ": \"correlation\".\"matrix\" holds " + x.dump() +
                                ", expected numbers (a failed covariance has none)");
                r.push_back(x.get<double>());
            }
            u.correlation.push_back(r);
        }
        checkCorrelation(u.correlation, u.paths.size(), where);
    }
    if (u.paths.empty()) throw Error(where + ": no parameter in \"params\"");
    return u;
}

InputUncertainty readInputUncertainty(const std::string& source, const std::string& model_file) {
    return source == "model" ? inputUncertaintyFromModel(readModelFile(model_file)) : readCalibrationUncertainty(source);
}

void checkInputUncertainty(const InputUncertainty& u, const ModelDescription& model, const std::string& where) {
    if (u.sigma.size() != u.paths.size())
        throw Error(where + ": " + std::to_string(u.paths.size()) + " parameters but " + std::to_string(u.sigma.size()) +
                    " standard deviations");
    for (std::size_t i = 0; i < u.paths.size(); ++i) {
        try {
            model.parameterByPath(u.paths[i]);
        } catch (const Error& e) {
            throw Error(where + ": parameter '" + u.paths[i] + "': " + e.what());
        }
        if (!std::isfinite(u.sigma[i]) || !(u.sigma[i] > 0))
            throw Error(where + ": parameter '" + u.paths[i] + "': standard deviation " + num(u.sigma[i]) +
                        ", expected a finite number > 0");
        for (std::size_t j = 0; j < i; ++j)
            if (u.paths[j] == u.paths[i]) throw Error(where + ": parameter '" + u.paths[i] + "' given twice");
    }
    checkCorrelation(u.correlation, u.paths.size(), where);
}

void validateCrashTest(cmp::CrashTestComparison& tc, const Scenario& sc, const cmp::MeasurementSet& m,
                       const ChannelTable& table, const cmp::CompareOptions& options, const ValidationOptions& o) {
    const auto start = std::chrono::steady_clock::now();
    const std::string where = "validation of test '" + tc.test + "'";
    if (!(o.k > 0) || !std::isfinite(o.k)) throw Error(where + ": coverage factor k = " + num(o.k) + ", expected > 0");
    if (o.samples < 0 || o.samples == 1)
        throw Error(where + ": " + std::to_string(o.samples) + " samples, expected 0 (linearized only) or at least 2");
    if (!(o.accuracy_refinement > 1)) throw Error(where + ": accuracy refinement " + num(o.accuracy_refinement) + ", expected > 1");
    const ModelDescription model = readModelFile(sc.model_file);
    const InputUncertainty& in = o.inputs;
    checkInputUncertainty(in, model, where + ", inputs from " + in.source);
    const std::size_t p = in.paths.size();

    cmp::CompareOptions co = options;
    co.t0 = tc.time_shift;  // every variant at the nominal run's time zero
    co.rate = false;        // the curves and the criteria, not the ratings
    co.criteria = true;

    // The runs: the finer one, +1 (and -1) sigma per parameter, the samples.
    const std::size_t runs_per = o.central ? 2 : 1;
    std::vector<Variant> runs;
    {
        Variant fine{"", finerScenario(sc, o.accuracy_refinement, &tc.validation.numerical), {}, {}, false, ""};
        fine.label = "the finer run (" + tc.validation.numerical + ")";
        runs.push_back(std::move(fine));
    }
    std::vector<double> nominal(p);
    for (std::size_t i = 0; i < p; ++i) {
        nominal[i] = nominalValue(sc, model, in.paths[i]);
        for (int sgn : {+1, -1}) {
            if (sgn < 0 && !o.central) continue;
            Variant v{"", sc, {}, {}, false, ""};
            const double x = nominal[i] + sgn * in.sigma[i];
            v.scenario.leg.parameters[in.paths[i]] = x;
            v.label = in.paths[i] + " = " + num(x) + " (nominal " + (sgn > 0 ? "+" : "-") + " 1 sigma)";
            runs.push_back(std::move(v));
        }
    }
    if (o.samples > 0 && !o.sample_runs.empty())
        throw Error(where + ": give either samples to simulate or sample runs made elsewhere, not both");
    for (const std::string& dir : o.sample_runs) {
        Variant v{"sample run " + dir, sc, {}, {}, false, ""};
        v.run_folder = dir;
        runs.push_back(std::move(v));
    }
    if (o.samples > 0 && p > 0) {
        const auto draws = parameterDraws(in, o.samples, o.seed);
        for (int s = 0; s < o.samples; ++s) {
            Variant v{"sample " + std::to_string(s + 1), sc, {}, {}, false, ""};
            for (std::size_t i = 0; i < p; ++i) v.scenario.leg.parameters[in.paths[i]] = nominal[i] + draws[std::size_t(s)][i];
            runs.push_back(std::move(v));
        }
    }
    if (o.progress)
        o.progress(tc.test + ": " + std::to_string(runs.size()) + " runs for the validation uncertainty (1 finer, " +
                   std::to_string(runs_per * p) + (o.central ? " at +-1 sigma, " : " at +1 sigma, ") + std::to_string(o.samples > 0 && p > 0 ? o.samples : 0) + " sampled)");
    parallelFor(std::max(1, o.threads), runs.size(),
                [&](std::size_t i) { runVariant(runs[i], m, table, co, tc); });
    const std::size_t first_sample = 1 + runs_per * p;
    for (std::size_t i = 0; i < first_sample; ++i)
        if (!runs[i].ok) throw Error(where + ": the run at " + runs[i].label + " failed: " + runs[i].failure);
    std::vector<const Variant*> samples;
    std::size_t asked = o.sample_runs.empty() ? std::size_t(p > 0 ? o.samples : 0) : 0;
    for (std::size_t i = first_sample; i < runs.size(); ++i) {
        if (runs[i].other_test) continue;
        asked += !runs[i].run_folder.empty();
        if (runs[i].ok)
            samples.push_back(&runs[i]);
        else
            tc.validation.warnings.push_back(runs[i].label + " failed (" + runs[i].failure + "): left out");
    }
    if (asked > 0 && samples.size() < 2)
        throw Error(where + ": fewer than two of the " + std::to_string(asked) + " sampled runs completed" +
                    (tc.validation.warnings.empty() ? "" : " (" + tc.validation.warnings.front() + ")"));

    Variant nominal_run{"nominal", sc, {}, {}, true, ""};  // the compared run itself, for forward differences
    for (const auto& c : tc.channels) nominal_run.sim[c.iso_code] = c.sim;
    for (const auto& k : tc.criteria)
        if (k.available) nominal_run.criteria[k.id] = k.model;
    // u_input = sqrt(d^T R d), d the response to 1 sigma of each parameter; and the samples' standard deviation.
    auto inputSd = [&](const std::function<double(const Variant&)>& value, double& sampled) {
        std::vector<double> d(p);
        for (std::size_t i = 0; i < p; ++i)
            d[i] = o.central ? 0.5 * (value(runs[1 + 2 * i]) - value(runs[2 + 2 * i])) : value(runs[1 + i]) - value(nominal_run);
        sampled = NAN;
        if (samples.size() >= 2) {
            double mean = 0, sq = 0;
            for (const Variant* v : samples) mean += value(*v);
            mean /= double(samples.size());
            for (const Variant* v : samples) sq += std::pow(value(*v) - mean, 2);
            sampled = std::sqrt(sq / double(samples.size() - 1));
        }
        return linearizedSd(d, in);
    };

    std::map<std::string, const cmp::ChannelComparison*> by_key;
    for (auto& c : tc.channels) {
        cmp::ChannelValidation& v = c.validation;
        by_key[cmp::matchKey(c.iso_code)] = &c;
        const std::size_t n = c.sim.size();
        v.u_num.resize(n);
        v.u_input.resize(n);
        v.u_data.assign(n, 0.0);
        v.u_val.resize(n);
        if (!samples.empty()) v.u_input_sampled.resize(n);
        const std::vector<double>& fine = runs[0].sim.at(c.iso_code);
        std::vector<double> e(n);
        for (std::size_t t = 0; t < n; ++t) {
            e[t] = c.sim[t] - c.test[t];
            v.u_num[t] = std::fabs(fine[t] - c.sim[t]);
            double sampled = NAN;
            v.u_input[t] = inputSd([&](const Variant& r) { return r.sim.at(c.iso_code)[t]; }, sampled);
            if (!samples.empty()) v.u_input_sampled[t] = sampled;
        }
        try {
            const diagnose::NoiseEstimate ne = diagnose::channelNoise(e, signal::TimeBase{c.t0, c.dt, n}, c.cfc, c.lab,
                                                                      c.pre_event_sigma, c.repeat_sigma, &v.data_method);
            // The transducer's stated accuracy beside its noise (independent of it).
            const bool stated = c.accuracy > 0 || c.accuracy_fraction > 0;
            for (std::size_t t = 0; t < n; ++t)
                v.u_data[t] = std::sqrt(std::max(0.0, ne.variance[t]) + std::pow(std::max(0.0, c.accuracy), 2) +
                                        std::pow(std::max(0.0, c.accuracy_fraction) * c.test[t], 2));
            if (stated) v.data_method += " + stated sensor accuracy";
        } catch (const Error& x) {
            v.note = std::string("not assessed: the data's noise cannot be read (") + x.what() + ")";
            continue;
        }
        double z2 = 0;
        std::size_t covered = 0;
        for (std::size_t t = 0; t < n; ++t) {
            v.u_val[t] = std::sqrt(v.u_num[t] * v.u_num[t] + v.u_input[t] * v.u_input[t] + v.u_data[t] * v.u_data[t]);
            const double zt = v.u_val[t] > 0 ? e[t] / v.u_val[t] : (e[t] == 0 ? 0.0 : INFINITY);
            z2 += zt * zt;
            covered += std::fabs(e[t]) <= o.k * v.u_val[t];
        }
        v.error_rms = rms(e);
        v.u_num_rms = rms(v.u_num);
        v.u_input_rms = rms(v.u_input);
        v.u_data_rms = rms(v.u_data);
        v.u_val_rms = rms(v.u_val);
        if (!v.u_input_sampled.empty()) v.u_input_sampled_rms = rms(v.u_input_sampled);
        v.normalized_rms = n ? std::sqrt(z2 / double(n)) : 0;
        v.coverage = n ? double(covered) / double(n) : 0;
        v.verdict = v.normalized_rms <= o.k ? cmp::ValidationVerdict::kWithinUncertainty : cmp::ValidationVerdict::kModelFormError;
        const double larger = std::max(v.u_input_sampled_rms, v.u_input_rms);  // NaN without samples: false below
        if (larger > 0.1 * v.u_val_rms && std::fabs(v.u_input_sampled_rms - v.u_input_rms) > 0.25 * larger) {
            v.note = "linearized and sampled u_input differ (" + num(v.u_input_rms) + " and " + num(v.u_input_sampled_rms) +
                     " rms): the response is not linear over the inputs' spread";
            tc.validation.warnings.push_back(c.iso_code + ": " + v.note);
        }
    }

    // Criteria: u_D from the noise of the channels they are made of, at the measured
    // criterion's instant (a rotation's in degrees; the Tibia Index's terms over its
    // critical values, each term's sensitivity at most 1 / limit).
    const cmp::TibiaIndexLimits limits;
    for (auto& k : tc.criteria) {
        if (!k.available) continue;
        cmp::CriterionValidation& v = k.validation;
        const auto fine = runs[0].criteria.find(k.id);
        bool all = fine != runs[0].criteria.end();
        for (const Variant& r : runs)
            if (r.ok && !r.criteria.count(k.id)) all = false;
        if (!all) {
            v.note = "not assessed: a variant run lacks the criterion";
            continue;
        }
        v.error = k.model - k.test;
        v.u_num = std::fabs(fine->second - k.model);
        v.u_input = inputSd([&](const Variant& r) { return r.criteria.at(k.id); }, v.u_input_sampled);
        double u2 = 0;
        std::string missing;
        const bool ti = k.id.rfind("tibia_index", 0) == 0;
        for (const std::string& key : k.inputs) {
            auto it = by_key.find(key);
            if (it == by_key.end() || it->second->validation.u_data.empty()) {
                missing += (missing.empty() ? "" : ", ") + key;
                continue;
            }
            const cmp::ChannelComparison& ch = *it->second;
            const long i = std::lround((k.test_time - ch.t0) / ch.dt);
            const double ud = ch.validation.u_data[std::size_t(std::clamp<long>(i, 0, long(ch.validation.u_data.size()) - 1))];
            const double scale = ti ? 1.0 / (key.substr(12, 3) == "FOZ" ? limits.force : limits.moment)
                                 : k.unit == "deg" ? 180.0 / M_PI : 1.0;
            u2 += std::pow(ud * scale, 2);
        }
        v.u_data = std::sqrt(u2);
        if (!missing.empty() && !(u2 > 0)) {
            v = cmp::CriterionValidation{};
            v.note = "not assessed: " + missing + " not rated (constant), so the data's noise is not read";
            continue;
        }
        if (!missing.empty()) v.note = "u_D without " + missing + " (not rated: constant, its noise not read)";
        v.u_val = std::sqrt(v.u_num * v.u_num + v.u_input * v.u_input + v.u_data * v.u_data);
        v.verdict = std::fabs(v.error) <= o.k * v.u_val ? cmp::ValidationVerdict::kWithinUncertainty
                                                          : cmp::ValidationVerdict::kModelFormError;
    }
    tc.validation.done = true;
    tc.validation.inputs_source = p ? in.source : "none (u_input = 0)";
    tc.validation.parameters = in.paths;
    tc.validation.sigma = in.sigma;
    tc.validation.k = o.k;
    tc.validation.samples = int(samples.size());
    tc.validation.simulations = int(runs.size());
    tc.validation.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace thorlx::validate
