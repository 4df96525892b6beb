#include "thorlx/diagnose/discrepancy_locator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>

#include "sim/element_types.h"
#include "thorlx/compare/channel_matching.h"
#include "thorlx/parallel.h"

namespace thorlx::diagnose {

namespace {

struct Features {
    std::vector<std::string> names;
    std::vector<bool> dissipative;  // a force along -phi takes energy out: its beta must be <= 0
    Eigen::MatrixXd X;  // one row per pulse centre
    double slip_velocity = 0;  // of the sign feature, tanh(u / slip_velocity)
};

// The joint's state at the pulse centres, from the base run's own q and u (the
// simulation's clock, unfiltered: the law acts on the state, not on a reading).
bool stateFeatures(const calibrate::CrashTestResidual& block, const std::vector<double>& values, const JointDescription& j,
                   const std::vector<ChannelSpec>& rows, const std::vector<double>& centres, Features& out) {
    const bool rev = j.type == JointType::Revolute;
    auto codeOf = [&](const std::string& quantity) {
        for (const ChannelSpec& r : rows)
            if (r.quantity == quantity) return r.iso_code;
        return std::string();
    };
    const std::string qc = codeOf(j.name + (rev ? ".angle" : ".displacement")),
                      uc = codeOf(j.name + (rev ? ".angular_velocity" : ".velocity"));
    if (qc.empty() || uc.empty()) return false;
    const RunResult run = block.simulateAt(values, {qc, uc});
    const Channel *qch = run.channels.find(qc), *uch = run.channels.find(uc);
    const std::size_t n = run.channels.sampleCount();
    if (!qch || !uch || n < 2) return false;
    const double t0 = run.channels.timeAt(0), dt = run.channels.timeAt(1) - t0;
    auto at = [&](const std::vector<double>& x, double t) {
        const double f0 = std::clamp((t - t0) / dt, 0.0, double(n - 1));
        const std::size_t i = std::min(std::size_t(f0), n - 2);
        const double f = std::clamp(f0 - double(i), 0.0, 1.0);
        return (1 - f) * x[i] + f * x[i + 1];
    };
    const std::size_t m = centres.size();
    Eigen::VectorXd q(m), u(m);
    for (std::size_t k = 0; k < m; ++k) {
        q[Eigen::Index(k)] = at(qch->values, centres[k]);
        u[Eigen::Index(k)] = at(uch->values, centres[k]);
    }
    const double umax = std::max(u.cwiseAbs().maxCoeff(), 1e-12);
    out.slip_velocity = 0.05 * umax;
    out.names = {"q", "dq/dt", "sign(dq/dt)", "q|q|", "q^3", "1", "dq/dt|dq/dt|", "|q| dq/dt"};
    for (const std::string& f : out.names) out.dissipative.push_back(sim::learnedLawFeatureDissipates(f));
    out.X.resize(Eigen::Index(m), Eigen::Index(out.names.size()));
    for (std::size_t k = 0; k < m; ++k) {
        const Eigen::Index i = Eigen::Index(k);
        out.X.row(i) << q[i], u[i], std::tanh(u[i] / out.slip_velocity), q[i] * std::abs(q[i]), q[i] * q[i] * q[i], 1.0,
            u[i] * std::abs(u[i]), std::abs(q[i]) * u[i];
    }
    return true;
}

// Sparse least squares by forward selection: the term that removes most of |y|^2 is
// added while it removes at least 2 % of it (the state features are collinear, q, q|q|
// and q^3 nearly so for a one-signed q: thresholding a full fit lets them cancel each
// other). Returns the coefficients (0: not selected).
Eigen::VectorXd sparseFit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const std::vector<bool>& dissipative) {
    const Eigen::Index p = X.cols();
    std::vector<Eigen::Index> active;
    Eigen::VectorXd beta = Eigen::VectorXd::Zero(p);
    const double total = y.squaredNorm();
    double cost = total;
    auto fit = [&](const std::vector<Eigen::Index>& idx, Eigen::VectorXd& b) {
        Eigen::MatrixXd A(X.rows(), Eigen::Index(idx.size()));
        for (std::size_t c = 0; c < idx.size(); ++c) A.col(Eigen::Index(c)) = X.col(idx[c]);
        b = A.colPivHouseholderQr().solve(y);
        return (y - A * b).squaredNorm();
    };
    // At most three terms: with a one-signed q, q, q|q| and q^3 are nearly collinear, and
    // more of them fit the regression's linear range with coefficients that cancel, a law
    // that then extrapolates badly once the force it adds moves the joint.
    const Eigen::Index max_terms = std::min<Eigen::Index>(p, 3);
    while (Eigen::Index(active.size()) < max_terms) {
        Eigen::Index best = -1;
        double best_cost = cost;
        for (Eigen::Index j = 0; j < p; ++j) {
            if (std::find(active.begin(), active.end(), j) != active.end() || X.col(j).squaredNorm() == 0) continue;
            std::vector<Eigen::Index> trial = active;
            trial.push_back(j);
            Eigen::VectorXd b;
            const double c = fit(trial, b);
            // A dissipative term only with the sign that takes energy out (a force
            // against the motion): a law that feeds the leg energy is not physics.
            bool physical = true;
            for (std::size_t t = 0; t < trial.size(); ++t)
                if (dissipative[std::size_t(trial[t])] && b[Eigen::Index(t)] > 0) physical = false;
            if (physical && c < best_cost) { best_cost = c; best = j; }
        }
        if (best < 0 || cost - best_cost < 0.02 * total) break;
        active.push_back(best);
        cost = best_cost;
    }
    if (!active.empty()) {
        Eigen::VectorXd b;
        fit(active, b);
        for (std::size_t c = 0; c < active.size(); ++c) beta[active[c]] = b[Eigen::Index(c)];
    }
    return beta;
}

std::string kindOf(const std::string& feature) {
    if (feature == "dq/dt" || feature == "dq/dt|dq/dt|" || feature == "|q| dq/dt") return "damping-like";
    if (feature == "sign(dq/dt)") return "friction-like";
    if (feature == "1") return "offset-like";
    return "stiffness-like";
}

}  // namespace

std::vector<LocatedDiscrepancy> locateDiscrepancy(const calibrate::CrashTestResidual& block, const ModelDescription& model,
                                                  const std::vector<double>& values, const std::vector<double>& r0v,
                                                  double noise_sum_squares, const std::vector<std::vector<double>>& nuisance,
                                                  const ChannelTable& table, const LocatorOptions& o, long* simulations) {
    std::vector<LocatedDiscrepancy> out;
    const Scenario& sc = block.scenario();
    const std::vector<ChannelSpec> rows = table.forSide(model.side);
    const int n = block.size();
    const Eigen::Map<const Eigen::VectorXd> r0(r0v.data(), n);
    std::vector<double> centres;
    for (double t = 0; t <= sc.duration + 1e-12; t += o.pulse_spacing) centres.push_back(t);
    const std::size_t m = centres.size();

    for (const JointDescription& j : model.joints) {
        if (j.type == JointType::Fixed || sc.leg.locked_joints.count(j.name)) continue;
        const bool rev = j.type == JointType::Revolute;
        Features feats;
        try {
            if (!stateFeatures(block, values, j, rows, centres, feats)) continue;
        } catch (const std::exception&) {
            continue;
        }
        if (simulations) ++*simulations;
        const double a = rev ? 1.0 : 200.0;  // N m or N: a pulse small against the leg's loads
        // One column of G per pulse, the runs spread over the threads.
        Eigen::MatrixXd G(n, Eigen::Index(m));
        std::vector<std::vector<double>> cols(m, std::vector<double>(std::size_t(n)));
        std::vector<char> done(m, 0);
        parallelFor(o.threads, m, [&](std::size_t k) {
            Scenario pulsed = sc;
            AppliedJointMoment pulse;
            pulse.joint = j.name;
            pulse.inside_joint = true;
            pulse.time = {centres[k] - o.pulse_spacing, centres[k], centres[k] + o.pulse_spacing};
            pulse.moment = {0, a, 0};
            pulsed.leg.applied_moments.push_back(pulse);
            try {
                done[k] = block.withParameters(block.parameters(), pulsed)->evaluate(values, cols[k].data());
            } catch (const std::exception&) {
                done[k] = 0;
            }
        });
        if (simulations) *simulations += long(m);
        if (!std::all_of(done.begin(), done.end(), [](char c) { return c != 0; })) continue;
        for (std::size_t k = 0; k < m; ++k) G.col(Eigen::Index(k)) = (Eigen::Map<const Eigen::VectorXd>(cols[k].data(), n) - r0) / a;
        // What the base parameters can absorb is not the force's to explain: G projected
        // orthogonal to their Jacobian columns (refitting them with the force, eliminated).
        if (!nuisance.empty()) {
            Eigen::MatrixXd J(n, Eigen::Index(nuisance.size()));
            for (std::size_t c = 0; c < nuisance.size(); ++c)
                if (nuisance[c].size() == std::size_t(n)) J.col(Eigen::Index(c)) = Eigen::Map<const Eigen::VectorXd>(nuisance[c].data(), n);
                else J.col(Eigen::Index(c)).setZero();
            Eigen::HouseholderQR<Eigen::MatrixXd> qr(J);
            const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, J.cols());
            G -= Q * (Q.transpose() * G);
        }
        // Regularised least squares with a second-difference penalty (a smooth force).
        Eigen::MatrixXd D = Eigen::MatrixXd::Zero(Eigen::Index(m > 2 ? m - 2 : 0), Eigen::Index(m));
        for (Eigen::Index k = 0; k + 2 < Eigen::Index(m); ++k) D.row(k).segment(k, 3) << 1, -2, 1;
        // lambda by the discrepancy principle: the smoothest force that leaves no more than the
        // noise (or, when no force on this mobility gets there, 5 % above the least it leaves).
        const Eigen::MatrixXd GtG = G.transpose() * G, DtD = D.transpose() * D;
        const Eigen::VectorXd Gtr = -G.transpose() * r0;
        const double scale = GtG.trace() / std::max(DtD.trace(), 1e-300);
        const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(Eigen::Index(m), Eigen::Index(m));
        auto solve = [&](double lambda) {
            return Eigen::VectorXd((GtG + lambda * DtD + 1e-12 * GtG.trace() / double(m) * I).ldlt().solve(Gtr));
        };
        std::vector<std::pair<double, Eigen::VectorXd>> path;  // lambda from small to large
        for (double e = -9; e <= 3; e += 0.5) path.push_back({scale * std::pow(10.0, e), Eigen::VectorXd()});
        double least = std::numeric_limits<double>::infinity();
        std::vector<double> misfit;
        for (auto& [lambda, f] : path) {
            f = solve(lambda);
            misfit.push_back((r0 + G * f).squaredNorm());
            least = std::min(least, misfit.back());
        }
        const double target = std::max(noise_sum_squares, 1.05 * least);
        std::size_t chosen = 0;
        for (std::size_t k = 0; k < path.size(); ++k)
            if (misfit[k] <= target) chosen = k;
        const Eigen::VectorXd f = path[chosen].second;
        LocatedDiscrepancy ld;
        ld.test = block.name();
        ld.joint = j.name;
        ld.explained_share = r0.squaredNorm() > 0 ? 1 - (r0 + G * f).squaredNorm() / r0.squaredNorm() : 0;
        ld.time = centres;
        ld.force.assign(f.data(), f.data() + f.size());
        // The law, regressed through the model's response rather than on the ill-posed f:
        // a force sum_k beta_k phi_k(t) of the joint's state features changes the residual
        // by G phi beta, so beta is the sparse least squares of -r0 on the columns G phi_k.
        const Eigen::MatrixXd A = G * feats.X;
        const Eigen::VectorXd y = -r0;
        const Eigen::VectorXd beta = sparseFit(A, y, feats.dissipative);
        ld.slip_velocity = feats.slip_velocity;
        ld.law_r2 = r0.squaredNorm() > 0 ? 1 - (y - A * beta).squaredNorm() / r0.squaredNorm() : 0;
        // Intervals: a moving-block bootstrap of the residual's samples (5 ms blocks: the
        // residual is correlated over the filter's time scale).
        const Eigen::Index block_len = std::min<Eigen::Index>(50, n), blocks = std::max<Eigen::Index>(1, n / block_len);
        std::mt19937 rng(o.seed);
        std::uniform_int_distribution<Eigen::Index> pick(0, n - block_len);
        std::vector<std::vector<double>> boot(std::size_t(beta.size()));
        for (int bs = 0; bs < o.bootstrap; ++bs) {
            Eigen::MatrixXd Ab(blocks * block_len, A.cols());
            Eigen::VectorXd yb(blocks * block_len);
            for (Eigen::Index k = 0; k < blocks; ++k) {
                const Eigen::Index from = pick(rng);
                Ab.middleRows(k * block_len, block_len) = A.middleRows(from, block_len);
                yb.segment(k * block_len, block_len) = y.segment(from, block_len);
            }
            const Eigen::VectorXd bb = sparseFit(Ab, yb, feats.dissipative);
            for (Eigen::Index t = 0; t < bb.size(); ++t) boot[std::size_t(t)].push_back(bb[t]);
        }
        std::vector<std::pair<double, LawTerm>> terms;
        for (Eigen::Index t = 0; t < beta.size(); ++t) {
            if (beta[t] == 0) continue;
            std::vector<double>& v = boot[std::size_t(t)];
            std::sort(v.begin(), v.end());
            const double contribution = (beta[t] * A.col(t)).norm();
            terms.push_back({contribution, {feats.names[std::size_t(t)], beta[t], v[std::size_t(0.05 * (v.size() - 1))],
                                            v[std::size_t(0.95 * (v.size() - 1))]}});
        }
        std::sort(terms.begin(), terms.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
        for (const auto& t : terms) ld.law.push_back(t.second);
        if (!ld.law.empty() && ld.law_r2 > 0.5) ld.kind = kindOf(ld.law.front().feature);
        out.push_back(std::move(ld));
    }
    std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.explained_share > y.explained_share; });
    return out;
}

std::optional<CandidateEffect> learnedLawEffect(const LocatedDiscrepancy& l, const ModelDescription& model,
                                                const std::string& tag, double min_r2) {
    const JointDescription* j = model.findJoint(l.joint);
    if (!j || j->type == JointType::Fixed || l.law.empty() || !(l.law_r2 >= min_r2)) return std::nullopt;
    const bool rev = j->type == JointType::Revolute;
    ForceElementDescription fe;
    fe.type = "learned_joint_law";
    fe.name = "learned_" + l.joint + "_law" + tag;
    fe.refs = {{"joint", l.joint}};
    auto param = [&](const std::string& name, double value, const std::string& unit) {
        Parameter p;
        p.name = name;
        p.value = p.file_value = value;
        p.unit = p.dimension = unit;
        p.source = "diagnosis: law learned from the residual of " + l.test + " (R^2 " + std::to_string(l.law_r2) + ")";
        fe.params[name] = p;
    };
    param("scale", 0, "1");
    param("slip_velocity", l.slip_velocity > 0 ? l.slip_velocity : (rev ? 0.05 : 0.005), rev ? "rad/s" : "m/s");
    std::string law;
    std::vector<CandidateEffect::RefitParameter> refit;
    for (const sim::LearnedLawTerm& term : sim::learnedJointLawTerms()) {
        double beta = 0;
        for (const LawTerm& t : l.law)
            if (t.feature == term.feature) beta = t.coefficient;
        // The element writes a force against the motion with a positive coefficient (f = offset - k phi).
        const double value = std::string(term.name) == "offset" ? beta : -beta;
        const double lo = rev ? term.revolute_low : term.prismatic_low, hi = rev ? term.revolute_high : term.prismatic_high;
        if (value < lo || value > hi) return std::nullopt;  // outside what the element may carry
        param(term.name, value, rev ? term.revolute_unit : term.prismatic_unit);
        if (value != 0) refit.push_back({ParameterPath{fe.name, term.name}.str(), value, lo, hi});
        if (value != 0) law += (law.empty() ? "" : ", ") + std::string(term.name) + " = " + std::to_string(value) + " " +
                               (rev ? term.revolute_unit : term.prismatic_unit);
    }
    CandidateEffect e;
    e.name = "learned_law:" + l.joint + tag;
    e.family = "learned law";
    e.description = "a generalized force on joint " + l.joint + " learned from the residual of " + l.test + " (" + law + ")";
    e.strength = ParameterPath{fe.name, "scale"}.str();
    // Screened at a tenth of the law (a secant in the linear range the law was regressed
    // in); the strength that cancels the residual is then near 1 when the law is right.
    e.probe = 0.1;
    e.lower = 0;
    e.upper = 5;
    e.kind = l.kind.empty() ? "learned" : l.kind.substr(0, l.kind.rfind("-like"));
    e.where = "joint " + l.joint;
    e.adds.push_back(std::move(fe));
    e.refit_parameters = std::move(refit);  // the refit moves each term, the scale held at 1
    return e;
}

}  // namespace thorlx::diagnose
