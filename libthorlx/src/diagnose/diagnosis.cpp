#include "thorlx/diagnose/diagnosis.h"

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Dense>

#include "thorlx/compare/channel_matching.h"
#include "thorlx/compare/totals.h"
#include "thorlx/diagnose/discrepancy_families.h"
#include "thorlx/diagnose/noise_floor.h"
#include "thorlx/error.h"
#include "thorlx/parallel.h"

namespace thorlx::diagnose {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fixed(double x, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, x);
    return buf;
}
using Blocks = std::vector<std::unique_ptr<calibrate::CrashTestResidual>>;

std::vector<const calibrate::ResidualBlock*> view(const Blocks& b) {
    std::vector<const calibrate::ResidualBlock*> v;
    for (const auto& x : b) v.push_back(x.get());
    return v;
}

// All blocks' residuals stacked, the blocks spread over `threads` threads.
std::vector<double> stacked(const Blocks& blocks, const std::vector<double>& values, long& sims, int threads) {
    std::vector<std::vector<double>> parts(blocks.size());
    std::vector<char> ok(blocks.size(), 0);
    parallelFor(threads, blocks.size(), [&](std::size_t k) {
        parts[k].resize(std::size_t(blocks[k]->size()));
        ok[k] = blocks[k]->evaluate(values, parts[k].data());
    });
    std::vector<double> r;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        if (!ok[k]) throw Error("diagnosis: test " + blocks[k]->name() + " cannot be evaluated");
        r.insert(r.end(), parts[k].begin(), parts[k].end());
    }
    sims += long(blocks.size());
    return r;
}

double halfSquares(const std::vector<double>& r) {
    double s = 0;
    for (double x : r) s += x * x;
    return 0.5 * s;
}

calibrate::CalibrationParameter strengthParameter(const CandidateEffect& e, double start) {
    calibrate::CalibrationParameter p;
    p.path = e.strength;
    p.lower = e.lower;
    p.upper = e.upper;
    p.start = std::clamp(start, e.lower, e.upper);
    p.scale = std::max(std::abs(p.start), std::abs(e.probe));
    return p;
}

// The effect's own parameters in a refit: its strength, or (a learned law) its terms,
// each from its located value times the screened strength, the element's strength set
// to 1 in `e` so that they act as fitted.
std::vector<calibrate::CalibrationParameter> effectParameters(CandidateEffect& e, double screened) {
    if (e.refit_parameters.empty()) return {strengthParameter(e, screened)};
    std::vector<calibrate::CalibrationParameter> out;
    const bool strength_refitted = std::any_of(e.refit_parameters.begin(), e.refit_parameters.end(),
                                               [&](const CandidateEffect::RefitParameter& rp) { return rp.path == e.strength; });
    for (auto& fe : e.adds)
        for (auto& [name, prm] : fe.params)
            if (!strength_refitted && ParameterPath{fe.name, name}.str() == e.strength) prm.value = prm.file_value = 1;
    for (const auto& rp : e.refit_parameters) {
        calibrate::CalibrationParameter p;
        p.path = rp.path;
        p.lower = rp.lower;
        p.upper = rp.upper;
        p.start = std::clamp(rp.shape ? rp.value : rp.value * screened, rp.lower, rp.upper);
        p.scale = std::max(std::abs(p.start), 1e-3 * std::max(std::abs(rp.lower), std::abs(rp.upper)));
        out.push_back(p);
    }
    return out;
}

// The scenario with the effect's model option on and the elements it adds (families).
Scenario withEffect(Scenario sc, const CandidateEffect& e) {
    applyEffect(sc.leg, e);
    return sc;
}

// Every test compared at these values (rated).
compare::Comparison compareStep(const Blocks& blocks, const std::vector<double>& values, int threads) {
    compare::Comparison c;
    c.tests.resize(blocks.size());
    parallelFor(threads, blocks.size(), [&](std::size_t k) { c.tests[k] = blocks[k]->compareAt(values); });
    compare::computeTotals(c);
    return c;
}

// An orthonormal basis of the base Jacobian's columns (what the base parameters absorb).
Eigen::MatrixXd baseBasis(const calibrate::CalibrationResult& fit, int n, int p) {
    Eigen::Map<const Eigen::MatrixXd> Jb(fit.jacobian_si.data(), n, p);
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(Jb);
    return qr.householderQ() * Eigen::MatrixXd::Identity(n, p);
}

// A secant sensitivity S = (r(probe) - r0) / probe, projected orthogonal to the
// base Jacobian (basis Q): S_perp, the share of |r0|^2 the best multiple of
// S_perp cancels, and that multiple (the strength that best cancels r0).
struct Projection {
    Eigen::VectorXd S, Sp;
    double share = 0, strength = 0;
};

Projection project(const std::vector<double>& rp, const std::vector<double>& r0, double probe, const Eigen::MatrixXd& Q) {
    const int n = int(r0.size());
    const Eigen::Map<const Eigen::VectorXd> r0v(r0.data(), n), rpv(rp.data(), n);
    Projection p;
    p.S = (rpv - r0v) / probe;
    p.Sp = p.S - Q * (Q.transpose() * p.S);
    const double ss = p.Sp.squaredNorm(), sr = p.Sp.dot(r0v);
    p.strength = ss > 0 ? -sr / ss : 0;
    p.share = (ss > 0 && r0v.squaredNorm() > 0) ? sr * sr / (ss * r0v.squaredNorm()) : 0;
    return p;
}

std::vector<double> startValues(const std::vector<calibrate::CalibrationParameter>& ps) {
    std::vector<double> v;
    for (const auto& p : ps) v.push_back(p.start);
    return v;
}

// The measured channels as leg quantities (channel table), with their largest magnitude.
std::vector<MeasuredQuantity> measuredQuantities(const Blocks& blocks, const ChannelTable& table, const std::string& side) {
    std::vector<MeasuredQuantity> out;
    const std::vector<ChannelSpec> rows = table.forSide(side);
    for (const auto& b : blocks)
        for (const auto& ch : b->channelLayout()) {
            auto row = std::find_if(rows.begin(), rows.end(), [&](const ChannelSpec& r) {
                return compare::matchKey(r.iso_code) == compare::matchKey(ch.code);
            });
            if (row == rows.end()) continue;
            const double peak = ch.weight > 0 ? 1 / ch.weight : 0;  // the residual's normaliser (the peak)
            auto it = std::find_if(out.begin(), out.end(), [&](const MeasuredQuantity& m) { return m.quantity == row->quantity; });
            if (it == out.end()) out.push_back({row->quantity, row->unit, peak});
            else it->peak = std::max(it->peak, peak);
        }
    return out;
}

// A fit serves a verdict: it stops once an iteration lowers the cost by less than
// fit_function_tolerance of it.
calibrate::CalibrationOptions fitOptions(const DiagnosisOptions& o) {
    calibrate::CalibrationOptions f = o.fit;
    f.function_tolerance = std::max(f.function_tolerance, o.fit_function_tolerance);
    return f;
}

// A fit's options that report each iteration through `say` (unless the caller set
// their own progress): a diagnosis is long, and its user sees every step of it.
calibrate::CalibrationOptions withProgress(calibrate::CalibrationOptions f, const std::string& label,
                                           const std::function<void(const std::string&)>& say) {
    if (!f.progress)
        f.progress = [label, say](int it, double cost, double elapsed, const std::vector<double>&) {
            char line[160];
            std::snprintf(line, sizeof line, ": iteration %d, cost %.6g, %.1f s", it, cost, elapsed);
            say(label + line);
        };
    return f;
}

// One greedy round's screening and refits over one group of candidates (the named
// catalogue, or the families), against the current base.
class Round {
public:
    Round(const Blocks& base_blocks, const std::vector<calibrate::CalibrationParameter>& base,
          const calibrate::CalibrationResult& fit, const std::vector<double>& r0, const DiagnosisOptions& o, Diagnosis& d)
        : blocks_(base_blocks), base_(base), fit_(fit), r0_(r0), o_(o), d_(d), Q_(baseBasis(fit, int(r0.size()), int(base.size()))),
          sample_variance_(r0.empty() ? 0 : 2 * d.noise_floor / double(r0.size())) {
        for (const auto& b : base) values_.push_back(b.start);
    }

    std::vector<CandidateResult> screen(const std::vector<const CandidateEffect*>& group, int round,
                                        const std::function<void(const std::string&)>& say) {
        std::vector<CandidateResult> screened;
        std::map<std::string, Eigen::VectorXd> sperp;
        for (const CandidateEffect* e : group) {
            say("  screening " + std::to_string(screened.size() + 1) + "/" + std::to_string(group.size()) + ": " + e->name);
            CandidateResult c;
            c.effect = *e;
            c.round = round;
            c.error_after_refit = c.delta_ic = kNaN;
            try {
                std::vector<double> v = values_;
                v.push_back(e->probe);
                const Projection pr = project(stacked(with(*e), v, d_.simulations, o_.fit.threads), r0_, e->probe, Q_);
                judgeScreening(c, pr);
                c.unseen = c.unseen || std::pow(e->probe, 2) * pr.S.squaredNorm() < sample_variance_;
                sperp[e->name] = pr.Sp;
                scanScreening(c, *e, say);
            } catch (const std::exception& ex) {
                c.verdict = Verdict::kCouldNotScreen;
                c.verdict_detail = ex.what();
            }
            screened.push_back(c);
        }
        for (auto& a : screened)  // look-alike pairs
            for (auto& b : screened) {
                if (&a == &b || !sperp.count(a.effect.name) || !sperp.count(b.effect.name)) continue;
                const auto& x = sperp[a.effect.name];
                const auto& y = sperp[b.effect.name];
                if (x.norm() > 0 && y.norm() > 0 && std::abs(x.dot(y)) / (x.norm() * y.norm()) > o_.lookalike_cosine)
                    a.lookalikes.push_back(b.effect.name);
            }
        std::stable_sort(screened.begin(), screened.end(), [](const CandidateResult& a, const CandidateResult& b) {
            const double sa = a.unphysical_sign ? -1 : a.explained_share, sb = b.unphysical_sign ? -1 : b.explained_share;
            return sa > sb;
        });
        return screened;
    }

    // Where a deep scan's base fits start: the base parameters as filed (the first of
    // base_; an accepted effect's at its fitted value). The base fit has taken part of the
    // effect up (a turning fixture's give in the tibia spring and the heel pad), so a fit
    // from there, with the effect added, starts far from where the data are.
    void setDeepStarts(const std::vector<double>& as_filed) {
        deep_base_ = base_;
        for (std::size_t i = 0; i < std::min(as_filed.size(), deep_base_.size()); ++i) deep_base_[i].start = as_filed[i];
    }

    // A deep screening (CandidateEffect::scan_refits): at each scanned strength the base
    // refitted with the effect held there, from the base as filed; the strength that
    // leaves the least cost is the screened one, its share the cost it takes off the
    // base's. A strength where the leg cannot run is skipped.
    std::vector<CandidateResult> deepScreen(const std::vector<const CandidateEffect*>& group, int round,
                                            const std::function<void(const std::string&)>& say) {
        std::vector<CandidateResult> screened;
        const double cost_base = halfSquares(r0_);
        calibrate::CalibrationOptions fo = refitOptions();
        fo.progress = nullptr;
        fo.max_iterations = std::min(fo.max_iterations, 4);  // a scan point's fit ranks it; the refit converges
        for (const CandidateEffect* e : group) {
            CandidateResult c;
            c.effect = *e;
            c.round = round;
            c.error_after_refit = c.delta_ic = kNaN;
            double best = cost_base;
            // Fitted at each strength: the base, and the effect's shape (a damping ratio)
            // where it has one; its size held at the scanned strength.
            std::vector<calibrate::CalibrationParameter> fitted = deep_base_;
            for (const auto& rp : e->refit_parameters)
                if (rp.shape) {
                    calibrate::CalibrationParameter p;
                    p.path = rp.path;
                    p.lower = rp.lower;
                    p.upper = rp.upper;
                    p.start = std::clamp(rp.value, rp.lower, rp.upper);
                    p.scale = std::max(std::abs(p.start), 1e-3 * std::max(std::abs(rp.lower), std::abs(rp.upper)));
                    fitted.push_back(p);
                }
            auto heldAt = [&](double s) { return withParameters(fitted, *e, {{e->strength, s}}); };
            // Unseen: at the largest scanned strength the residual moves by less than one
            // sample's noise (the tests do not excite it; no base fit is spent on it).
            try {
                double largest = 0;
                for (double s : e->scan) largest = std::abs(s) > std::abs(largest) ? s : largest;
                std::vector<double> v = values_;  // at the base fit, the shape as it starts
                for (std::size_t k = deep_base_.size(); k < fitted.size(); ++k) v.push_back(fitted[k].start);
                const std::vector<double> rs = stacked(heldAt(largest), v, d_.simulations, o_.fit.threads);
                double moved = 0;
                for (std::size_t i = 0; i < rs.size(); ++i) moved += (rs[i] - r0_[i]) * (rs[i] - r0_[i]);
                c.unseen = moved < sample_variance_;
            } catch (const std::exception&) {
            }
            if (c.unseen) {
                say("    deep scan " + e->name + ": these tests do not excite it");
                screened.push_back(c);
                continue;
            }
            for (double s : e->scan) {
                if (s < e->lower || s > e->upper || s == 0) continue;
                const Blocks held = heldAt(s);
                try {
                    const calibrate::CalibrationResult f = calibrate::fitParameters(fitted, view(held), fo);
                    d_.simulations += f.evaluations;
                    say("    deep scan " + e->name + " at " + fixed(s, 5) + ": the base refitted leaves " +
                        fixed(100 * f.cost_after / cost_base, 1) + " % of its cost");
                    if (f.cost_after < best) {
                        best = f.cost_after;
                        c.strength = s;
                        std::vector<double>& starts = deep_fitted_[e->name];  // where its refit starts
                        starts.clear();
                        for (std::size_t k = 0; k < deep_base_.size(); ++k) starts.push_back(f.params[k].value);
                        for (std::size_t k = deep_base_.size(); k < f.params.size(); ++k)
                            for (auto& rp : c.effect.refit_parameters)
                                if (rp.path == f.params[k].parameter.path) rp.value = f.params[k].value;
                    }
                } catch (const std::exception& ex) {
                    say("    deep scan " + e->name + " at " + fixed(s, 5) + ": the leg cannot run there (" + ex.what() + ")");
                }
            }
            c.explained_share = cost_base > 0 ? 1 - best / cost_base : 0;
            c.scanned = true;
            if (!(c.explained_share > 0)) {
                c.verdict = Verdict::kExplainsTooLittle;
                c.verdict_detail = "no scanned strength leaves less than the base";
            }
            screened.push_back(c);
        }
        std::stable_sort(screened.begin(), screened.end(),
                         [](const CandidateResult& a, const CandidateResult& b) { return a.explained_share > b.explained_share; });
        return screened;
    }

    // Refits the most promising; returns the index of the accepted one with the lowest
    // cost (or -1), its fit in `winner_fit`. Fills every screened result's verdict.
    // max_refits < 0: the options' refit_count; 0: verdicts only.
    int refit(std::vector<CandidateResult>& screened, calibrate::CalibrationResult& winner_fit,
              const std::function<void(const std::string&)>& say, int max_refits = -1) {
        int winner = -1, refitted = 0;
        const double cost_base = halfSquares(r0_);
        if (max_refits < 0) max_refits = o_.refit_count;
        for (std::size_t i = 0; i < screened.size(); ++i) {
            CandidateResult& c = screened[i];
            if (refitted >= max_refits) break;
            if (c.unseen || c.unphysical_sign || c.confounded || c.explained_share < o_.min_share || c.verdict != Verdict::kPending)
                continue;
            ++refitted;
            c.refitted = true;
            std::vector<calibrate::CalibrationParameter> params = base_;
            if (deep_fitted_.count(c.effect.name))  // a deep scan's: from its best scanned fit
                for (std::size_t k = 0; k < params.size(); ++k) params[k].start = deep_fitted_.at(c.effect.name)[k];
            const std::vector<calibrate::CalibrationParameter> own =
                effectParameters(c.effect, c.strength != 0 ? c.strength : c.effect.probe);
            params.insert(params.end(), own.begin(), own.end());
            const Blocks blocks = withParameters(params, c.effect);
            say("refitting with " + c.effect.name);
            calibrate::CalibrationResult rf;
            try {
                rf = calibrate::fitParameters(params, view(blocks), withProgress(refitOptions(), "  refit with " + c.effect.name, say));
            } catch (const std::exception& ex) {  // e.g. the screening's strength is where the leg cannot run
                c.verdict = Verdict::kCouldNotRefit;
                c.verdict_detail = ex.what();
                say(c.effect.name + ": " + c.verdictText());
                continue;
            }
            d_.simulations += rf.evaluations;
            c.error_after_refit = rf.cost_after;
            c.delta_ic = fit_.effective_samples * std::log(rf.cost_after / cost_base) + 2.0 * double(own.size());
            if (c.effect.refit_parameters.empty()) {
                c.strength = rf.params.back().value;
                c.strength_stderr = rf.params.back().stderr_si;
                c.strength_identifiable = rf.params.back().identifiable;
            } else {  // a learned law: its terms moved, its scale is 1; or a form's strength and shape
                bool strength_refitted = false;
                for (std::size_t k = base_.size(); k < rf.params.size(); ++k)
                    for (auto& rp : c.effect.refit_parameters)
                        if (rp.path == rf.params[k].parameter.path) {
                            rp.value = rf.params[k].value;
                            if (rp.path == c.effect.strength) {
                                rp.value = 1;  // it starts at 1 times the strength, the fitted one
                                strength_refitted = true;
                                c.strength = rf.params[k].value;
                                c.strength_stderr = rf.params[k].stderr_si;
                                c.strength_identifiable = rf.params[k].identifiable;
                            }
                        }
                if (!strength_refitted) {
                    c.strength = 1;
                    c.strength_stderr = lawScaleStderr(rf, base_.size());
                    c.strength_identifiable = c.strength_stderr <= o_.fit.max_relative_stderr;
                }
            }
            c.held_out_improves = heldOutImproves(c, params, blocks);
            const bool drop = rf.cost_after < (1 - o_.min_error_drop) * cost_base;
            const bool ic = c.delta_ic < -o_.min_delta_ic;
            c.accepted = drop && ic && c.held_out_improves && c.strength_identifiable;
            c.verdict = c.accepted ? Verdict::kAccepted : Verdict::kRejected;
            std::vector<std::string> failed;
            if (!drop) failed.push_back("error falls too little");
            if (!ic) failed.push_back("information criterion");
            if (!c.held_out_improves) failed.push_back("held-out test");
            if (!c.strength_identifiable) failed.push_back("strength not identifiable");
            for (const auto& f : failed) c.verdict_detail += (c.verdict_detail.empty() ? "" : ", ") + f;
            if (c.accepted && (winner < 0 || rf.cost_after < winner_fit.cost_after)) {
                winner = int(i);
                winner_fit = rf;
            }
        }
        for (std::size_t i = 0; i < screened.size(); ++i) {
            CandidateResult& c = screened[i];
            if (c.verdict == Verdict::kPending) {
                c.verdict = c.unseen ? Verdict::kNotSeen : c.unphysical_sign ? Verdict::kUnphysicalSign
                            : c.confounded ? Verdict::kConfounded : Verdict::kExplainsTooLittle;
                if (c.unseen) c.verdict_detail = "these tests do not excite it";
            }
            if (winner >= 0 && int(i) != winner && c.accepted) {
                c.accepted = false;
                c.verdict = Verdict::kOutranked;
                c.verdict_detail = screened[std::size_t(winner)].effect.name + " explained more";
            }
        }
        return winner;
    }

    // A learned law's terms are collinear on a one-signed state (q, q|q|, q^3), so each
    // alone may be unidentifiable while the law is not: what the data identify is its
    // scale, the direction of the fitted terms. Its standard error from the refit's
    // Jacobian: the residual's sensitivity to the scale, J_s = sum_k J_k theta_k over the
    // law's terms, orthogonal to the base parameters' columns; var = sigma^2 / |J_s|^2
    // with sigma^2 = 2 cost / (n_eff - p).
    double lawScaleStderr(const calibrate::CalibrationResult& rf, std::size_t first) const {
        const Eigen::Index n = Eigen::Index(rf.residuals.size()), p = Eigen::Index(rf.params.size());
        if (n == 0 || rf.jacobian_si.size() != std::size_t(n * p)) return kNaN;
        const Eigen::Map<const Eigen::MatrixXd> J(rf.jacobian_si.data(), n, p);
        Eigen::VectorXd js = Eigen::VectorXd::Zero(n);
        for (Eigen::Index k = Eigen::Index(first); k < p; ++k) js += J.col(k) * rf.params[std::size_t(k)].value;
        if (first > 0) {
            Eigen::HouseholderQR<Eigen::MatrixXd> qr(J.leftCols(Eigen::Index(first)));
            const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, Eigen::Index(first));
            js -= Q * (Q.transpose() * js);
        }
        const double dof = rf.effective_samples - double(p);
        if (!(dof > 0) || !(js.squaredNorm() > 0)) return kNaN;
        return std::sqrt(2 * rf.cost_after / dof / js.squaredNorm());
    }

    // The base blocks with the effect on at this strength parameter list (a fast degree of
    // freedom's at a step that follows it: CandidateEffect::check_step, at the params' starts).
    Blocks withParameters(const std::vector<calibrate::CalibrationParameter>& params, const CandidateEffect& e,
                          const std::map<std::string, double>& held = {}) const {
        Blocks out;
        for (const auto& b : blocks_) {
            Scenario sc = withEffect(b->scenario(), e);
            for (const auto& [path, v] : held) sc.leg.parameters[path] = v;
            out.push_back(b->withParameters(params, sc));
            if (e.check_step) out.back()->settleStep(startValues(params));
        }
        return out;
    }

private:
    calibrate::CalibrationOptions refitOptions() const { return fitOptions(o_); }

    Blocks with(const CandidateEffect& e) const {
        std::vector<calibrate::CalibrationParameter> params = base_;
        params.push_back(strengthParameter(e, e.probe));
        return withParameters(params, e);
    }

    // An effect far from linear in its strength (CandidateEffect::scan): the residual at
    // each scanned strength, less what the base parameters absorb (to first order: its
    // part in their columns' span), against the base residual. The best strength replaces
    // the linear read-out when it explains more; a failed run at a scanned strength (the
    // leg cannot run there) is skipped.
    void scanScreening(CandidateResult& c, const CandidateEffect& e, const std::function<void(const std::string&)>& say) {
        const Eigen::Map<const Eigen::VectorXd> r0v(r0_.data(), Eigen::Index(r0_.size()));
        const double base = r0v.squaredNorm();
        if (e.scan.empty() || !(base > 0)) return;
        const Blocks blocks = with(e);
        for (double s : e.scan) {
            if (s < e.lower || s > e.upper || s == 0) continue;
            std::vector<double> v = values_;
            v.push_back(s);
            std::vector<double> rs;
            try {
                rs = stacked(blocks, v, d_.simulations, o_.fit.threads);
            } catch (const std::exception& ex) {
                say("    scan " + e.name + " at " + fixed(s, 4) + ": the leg cannot run there (" + ex.what() + ")");
                continue;
            }
            Eigen::Map<const Eigen::VectorXd> rv(rs.data(), Eigen::Index(rs.size()));
            const Eigen::VectorXd rp = rv - Q_ * (Q_.transpose() * rv);
            const double share = 1 - rp.squaredNorm() / base;
            say("    scan " + e.name + " at " + fixed(s, 4) + ": explains " + fixed(100 * share, 1) + " %");
            const bool better = share > c.explained_share || (c.unphysical_sign && share > 0);
            if (!better) continue;
            c.explained_share = share;
            c.strength = s;
            c.scanned = true;
            c.unphysical_sign = c.confounded = c.unseen = false;
        }
    }

    void judgeScreening(CandidateResult& c, const Projection& pr) const {
        const Eigen::VectorXd& Sp = pr.Sp;
        c.survival = pr.S.norm() > 0 ? Sp.norm() / pr.S.norm() : 0;
        c.unseen = pr.S.norm() == 0;
        c.confounded = !c.unseen && c.survival < o_.confounded_survival;
        const double alpha = pr.strength, ss = Sp.squaredNorm();
        c.explained_share = pr.share;
        c.strength = alpha;
        c.unphysical_sign = alpha < c.effect.lower || alpha > c.effect.upper;
        // Evidence: where alpha * S_perp cancels most of r0.
        std::vector<std::pair<double, std::string>> per_test;
        int off = 0;
        for (const auto& b : blocks_) {
            const int len = b->size();
            per_test.push_back({alpha * alpha * Sp.segment(off, len).squaredNorm(), b->name()});
            const auto segs = b->channelSegments();
            for (std::size_t ch = 0; ch < segs.size(); ++ch) {
                const double en = alpha * alpha * Sp.segment(off + segs[ch].first, segs[ch].second).squaredNorm();
                if (en > o_.evidence_share * alpha * alpha * ss) c.evidence_channels.push_back(b->name() + "/" + b->channels()[ch]);
            }
            off += len;
        }
        std::sort(per_test.rbegin(), per_test.rend());
        for (const auto& [en, t] : per_test)
            if (en > o_.evidence_share * alpha * alpha * ss) c.evidence_tests.push_back(t);
        if (!c.evidence_tests.empty()) c.held_out_test = c.evidence_tests.front();
    }

    // The strength fitted without the test carrying most evidence (base parameters held
    // at their base fit: the held-out test saw none of this fit) must improve that test.
    bool heldOutImproves(CandidateResult& c, const std::vector<calibrate::CalibrationParameter>& params, const Blocks& blocks) {
        if (blocks.size() < 2) {
            c.held_out_test = "(single test: no held-out check)";
            return true;
        }
        std::size_t h = 0;
        for (std::size_t k = 0; k < blocks.size(); ++k)
            if (blocks[k]->name() == c.held_out_test) h = k;
        Blocks others;
        const std::vector<calibrate::CalibrationParameter> strength_only(params.begin() + long(base_.size()), params.end());
        // (A deep scan's effect: the base as filed, since the base fit took part of the effect up.)
        const auto& held_base = deep_fitted_.count(c.effect.name) ? deep_base_ : base_;
        for (std::size_t k = 0; k < blocks.size(); ++k)
            if (k != h) {
                Scenario sc = blocks[k]->scenario();
                for (const auto& b : held_base) sc.leg.parameters[b.path] = b.start;
                others.push_back(blocks[k]->withParameters(strength_only, sc));
            }
        calibrate::CalibrationOptions ho = refitOptions();
        ho.progress = nullptr;
        // Central differences: this fit of the effect alone (the base held where it absorbed
        // part of the effect) ends in a flat valley, often without converging; the
        // verdict rests on where it ends, and forward steps end it elsewhere.
        ho.iteration_differences = calibrate::Differences::kCentral;
        const calibrate::CalibrationResult hf = calibrate::fitParameters(strength_only, view(others), ho);
        d_.simulations += hf.evaluations;
        std::vector<double> vb = startValues(held_base), vh = vb;
        for (const auto& fp : hf.params) {  // the effect taken away: its size 0, its shape as fitted
            bool shape = false;
            for (const auto& rp : c.effect.refit_parameters) shape = shape || (rp.path == fp.parameter.path && rp.shape);
            vb.push_back(shape ? fp.value : 0.0);
            vh.push_back(fp.value);
        }
        Blocks one;
        one.push_back(blocks[h]->withParameters(params, blocks[h]->scenario()));
        return halfSquares(stacked(one, vh, d_.simulations, o_.fit.threads)) <
               halfSquares(stacked(one, vb, d_.simulations, o_.fit.threads));
    }

    const Blocks& blocks_;
    const std::vector<calibrate::CalibrationParameter>& base_;
    const calibrate::CalibrationResult& fit_;
    const std::vector<double>& r0_;
    const DiagnosisOptions& o_;
    Diagnosis& d_;
    Eigen::MatrixXd Q_;
    double sample_variance_;  // the mean noise variance of one residual sample
    std::vector<double> values_;
    std::vector<calibrate::CalibrationParameter> deep_base_;  // setDeepStarts
    std::map<std::string, std::vector<double>> deep_fitted_;  // a deep scan's best base fit, by effect
};

// The cost the fitted parameters' uncertainty leaves: 1/2 trace(J C J^T), C = D R D from
// the fit's standard errors and correlation (0 when its covariance failed).
double inputUncertaintyCost(const calibrate::CalibrationResult& fit) {
    const std::size_t p = fit.params.size();
    if (!fit.covariance_ok || p == 0 || fit.jacobian_si.empty() || fit.correlation.size() != p) return 0;
    const Eigen::Index n = Eigen::Index(fit.jacobian_si.size() / p);
    const Eigen::Map<const Eigen::MatrixXd> J(fit.jacobian_si.data(), n, Eigen::Index(p));
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(Eigen::Index(p), Eigen::Index(p));
    for (std::size_t i = 0; i < p; ++i)
        for (std::size_t j = 0; j < p; ++j) {
            const double c = fit.correlation[i][j] * fit.params[i].stderr_si * fit.params[j].stderr_si;
            if (!std::isfinite(c)) return 0;
            C(Eigen::Index(i), Eigen::Index(j)) = c;
        }
    return 0.5 * (C * (J.transpose() * J)).trace();  // trace(J C J^T), without the n x n matrix
}

// Each channel's noise, read from the base residual.
std::vector<ChannelNoise> channelNoise(const Blocks& blocks, const std::vector<double>& r0) {
    std::vector<ChannelNoise> out;
    int off = 0;
    for (const auto& b : blocks) {
        for (const auto& ch : b->channelLayout()) {
            const std::vector<double> seg(r0.begin() + off + ch.offset, r0.begin() + off + ch.offset + ch.length);
            NoiseEstimate e;
            std::string method;
            try {
                e = diagnose::channelNoise(seg, ch.base, ch.cfc, ch.lab, ch.pre_event_sigma, ch.repeat_sigma, &method);
            } catch (const Error& x) {
                throw Error("test " + b->name() + ", channel " + ch.code + ": " + x.what());
            }
            out.push_back({b->name(), ch.code, ch.weight > 0 ? e.sigma / ch.weight : 0, ch.length, e.band_low_hz,
                           e.band_high_hz, e.bins, e.effective_samples, e.variance,
                           method});
        }
        off += b->size();
    }
    return out;
}

// Where the residual is largest against its noise: the channel with the largest excess
// (sum of (r/sigma)^2 - n), and in it the window where a 5 ms running mean of (r/sigma)^2
// stays above a quarter of its peak around the peak.
void locateWorst(const Blocks& blocks, const std::vector<double>& r, const std::vector<ChannelNoise>& noise,
                 ResidualDescription& out) {
    double best = -std::numeric_limits<double>::infinity();  // a channel below its noise still has a place
    int off = 0;
    std::size_t n_index = 0;
    for (const auto& b : blocks) {
        for (const auto& ch : b->channelLayout()) {
            const std::vector<double>& var = noise[n_index++].variance;
            if (var.size() != std::size_t(ch.length) || !(var[var.size() / 2] > 0)) continue;
            std::vector<double> z(std::size_t(ch.length));
            double excess = 0;
            for (int i = 0; i < ch.length; ++i) {
                z[std::size_t(i)] = std::pow(r[std::size_t(off + ch.offset + i)], 2) / var[std::size_t(i)];
                excess += z[std::size_t(i)] - 1;
            }
            if (excess <= best) continue;
            best = excess;
            const int w = std::max(1, int(std::round(0.005 / ch.base.dt)));
            std::vector<double> m(z.size(), 0.0);
            double acc = 0;
            for (std::size_t i = 0; i < z.size(); ++i) {
                acc += z[i];
                if (i >= std::size_t(w)) acc -= z[i - std::size_t(w)];
                m[i] = acc / double(std::min<std::size_t>(i + 1, std::size_t(w)));
            }
            const std::size_t peak = std::size_t(std::max_element(m.begin(), m.end()) - m.begin());
            std::size_t a = peak, e = peak;
            while (a > 0 && m[a - 1] > 0.25 * m[peak]) --a;
            while (e + 1 < m.size() && m[e + 1] > 0.25 * m[peak]) ++e;
            a = a >= std::size_t(w - 1) ? a - std::size_t(w - 1) : 0;  // the running mean lags by its width
            double mean = 0;
            for (std::size_t i = a; i <= e; ++i) mean += z[i];
            out.test = b->name();
            out.channel = ch.code;
            out.window_start = ch.base.timeAt(a);
            out.window_end = ch.base.timeAt(e);
            out.window_multiple = mean / double(e - a + 1);
        }
        off += b->size();
    }
}

// The locator on test `test` of the current base: a force on each of its free joints
// and that force's law (discrepancy_locator.h), what the base parameters absorb removed.
std::vector<LocatedDiscrepancy> locateIn(const std::string& test, const Blocks& blocks, const std::vector<double>& r0,
                                         const calibrate::CalibrationResult& fit, const std::vector<double>& values,
                                         const std::vector<ChannelNoise>& noise, const ModelDescription& model,
                                         const ChannelTable& table, int threads, long& simulations) {
    int off = 0;
    for (const auto& b : blocks) {
        if (b->name() == test) {
            const std::vector<double> seg(r0.begin() + off, r0.begin() + off + b->size());
            double noise_ss = 0;
            for (const ChannelNoise& n : noise)
                if (n.test == test)
                    for (double v : n.variance) noise_ss += v;
            std::vector<std::vector<double>> jb(values.size());  // this test's rows of the base Jacobian
            const Eigen::Map<const Eigen::MatrixXd> J(fit.jacobian_si.data(), Eigen::Index(r0.size()), Eigen::Index(values.size()));
            for (std::size_t c = 0; c < values.size(); ++c)
                for (int i = 0; i < b->size(); ++i) jb[c].push_back(J(off + i, Eigen::Index(c)));
            LocatorOptions locator;
            locator.threads = threads;
            return locateDiscrepancy(*b, model, values, seg, noise_ss, jb, table, locator, &simulations);
        }
        off += b->size();
    }
    return {};
}

}  // namespace

const char* verdictName(Verdict v) {
    switch (v) {
        case Verdict::kPending: return "pending";
        case Verdict::kAccepted: return "accepted";
        case Verdict::kRejected: return "rejected";
        case Verdict::kNotSeen: return "not seen";
        case Verdict::kUnphysicalSign: return "rejected: unphysical sign";
        case Verdict::kConfounded: return "rejected: confounded with the base parameters";
        case Verdict::kExplainsTooLittle: return "not refitted: explains too little";
        case Verdict::kCouldNotScreen: return "could not be screened";
        case Verdict::kCouldNotRefit: return "could not be refitted";
        case Verdict::kOutranked: return "passed, but outranked";
    }
    return "?";
}

std::string CandidateResult::verdictText() const {
    return verdict_detail.empty() ? verdictName(verdict) : std::string(verdictName(verdict)) + ": " + verdict_detail;
}

void DiagnosisOptions::validate() const {
    auto need = [](bool ok, const char* field, double v, const char* rule) {
        if (!ok) throw Error(std::string("diagnosis options: ") + field + " = " + std::to_string(v) + "; expected " + rule);
    };
    auto share = [&](double v, const char* field) { need(v >= 0 && v <= 1, field, v, "a share in [0, 1]"); };
    auto positive = [&](double v, const char* field) { need(v > 0 && std::isfinite(v), field, v, "a finite number > 0"); };
    need(refit_count >= 0, "refit_count", refit_count, "a count >= 0");
    need(max_effects >= 0, "max_effects", max_effects, "a count >= 0");
    need(learned_law_places >= 0, "learned_law_places", learned_law_places, "a count >= 0");
    share(min_share, "min_share");
    share(min_error_drop, "min_error_drop");
    share(confounded_survival, "confounded_survival");
    share(lookalike_cosine, "lookalike_cosine");
    share(challenge_share_margin, "challenge_share_margin");
    share(challenge_half_share, "challenge_half_share");
    share(describe_share, "describe_share");
    share(evidence_share, "evidence_share");
    share(learned_law_min_r2, "learned_law_min_r2");
    need(fit_function_tolerance > 0 && fit_function_tolerance < 1, "fit_function_tolerance", fit_function_tolerance,
         "a number in (0, 1)");
    need(min_delta_ic >= 0 && std::isfinite(min_delta_ic), "min_delta_ic", min_delta_ic, "a finite number >= 0");
    positive(noise_multiple, "noise_multiple");
    need(noise_confidence_z >= 0 && std::isfinite(noise_confidence_z), "noise_confidence_z", noise_confidence_z, "a finite number >= 0");
    positive(challenge_share_ratio, "challenge_share_ratio");
    positive(challenge_floor_multiple, "challenge_floor_multiple");
    positive(replace_cost_ratio, "replace_cost_ratio");
}

std::vector<std::string> defaultBaseParameters() {
    return {"tibia_compliance_spring.K0",          "heel_pad.stiffness",       "ball_of_foot_skin.stiffness",
            "ankle_dorsi_soft_stop.moment_scale", "achilles_cable.force_scale", "achilles_cable.damping"};
}

Diagnosis diagnose(const ModelDescription& model, const std::vector<calibrate::MeasuredCrashTest>& tests,
                   const std::vector<CandidateEffect>& catalogue, const ChannelTable& table, const DiagnosisOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    auto say = [&](const std::string& s) { if (o.progress) o.progress(s); };
    if (tests.empty()) throw Error("diagnose: no measured tests");
    o.validate();
    Diagnosis d;

    std::vector<calibrate::CalibrationParameter> base = calibrate::makeParameters(model, o.base_parameters, {}, "base parameters");
    // The base parameters as filed: where a deep scan's fits start (Round::deepScreen).
    std::vector<double> as_filed;
    for (const auto& p : base) as_filed.push_back(p.start);

    // Every candidate reuses the base blocks' layout (channels, time zero, weights),
    // so residual vectors compare entry by entry.
    say("fitting the base model (" + std::to_string(base.size()) + " parameters, " + std::to_string(tests.size()) + " tests)");
    Blocks base_blocks;
    for (const auto& t : tests)
        base_blocks.push_back(std::make_unique<calibrate::CrashTestResidual>(model, t.scenario, t.measurement, base, table));
    calibrate::CalibrationResult fit = calibrate::fitParameters(base, view(base_blocks), withProgress(fitOptions(o), "  base fit", say));
    d.simulations += fit.evaluations + long(tests.size());
    d.effective_samples = fit.effective_samples;
    std::vector<double> r0 = fit.residuals;
    double cost_base = halfSquares(r0);
    for (std::size_t i = 0; i < base.size(); ++i) base[i].start = fit.params[i].value;

    // 1. The noise floor, read from the base residual and held: a property of the data.
    d.noise = channelNoise(base_blocks, r0);
    for (const ChannelNoise& n : d.noise)
        for (double v : n.variance) d.noise_floor += 0.5 * v;
    auto multiple = [&](double cost) { return d.noise_floor > 0 ? cost / d.noise_floor : kNaN; };
    {  // how far above the floor noise alone reaches, with these channels and this floor estimate
        double var = 0;
        for (const ChannelNoise& n : d.noise) {
            double f = 0;
            for (double v : n.variance) f += 0.5 * v;
            if (n.effective_samples > 0) var += f * f * 2 / n.effective_samples;
            if (n.bins > 0) var += f * f * 1.44 * 1.44 / n.bins;
        }
        d.floor_ratio_sd = d.noise_floor > 0 ? std::sqrt(var) / d.noise_floor : 0;
        d.noise_threshold = std::max(o.noise_multiple, 1 + o.noise_confidence_z * d.floor_ratio_sd);
    }
    const double at_floor = d.noise_threshold;
    say("noise floor " + std::to_string(d.noise_floor) + " (cost of noise alone; noise alone reaches " +
        fixed(d.noise_threshold, 2) + " times it); base cost " + fixed(multiple(cost_base), 1) + " times it");

    std::vector<compare::Comparison> step_reports{compareStep(base_blocks, startValues(base), o.fit.threads)};
    d.steps.push_back({"base", cost_base, step_reports.back().iso_total, multiple(cost_base), elapsed()});
    d.final_parameters = fit.params;

    std::vector<CandidateEffect> families;
    if (o.families) {
        FamilyOptions fo;
        fo.has_impactor = false;
        for (const auto& t : tests) {
            fo.knee_mount_welded = fo.knee_mount_welded && !t.scenario.leg.knee_motion;
            fo.has_impactor = fo.has_impactor || t.scenario.leg.impactor.has_value();
        }
        families = discrepancyFamilies(model, measuredQuantities(base_blocks, table, model.side), fo);
    }
    std::vector<const CandidateEffect*> named, generic, deep;
    for (const auto& e : catalogue) named.push_back(&e);
    for (const auto& e : families) (e.scan_refits ? deep : generic).push_back(&e);
    std::map<std::string, CandidateResult> last;
    std::vector<CandidateResult> final_screening;  // the families (and named) screened at the final base
    bool at_final_base = false;
    int learned_count = 0;  // learned laws accepted so far (their names stay unique)
    std::vector<LocatedDiscrepancy> located;  // the locator's last run, on located_test at the then base
    std::string located_test;

    for (int round = 1; round <= o.max_effects; ++round) {
        if (cost_base <= at_floor * d.noise_floor) {
            say("at the noise floor (" + fixed(multiple(cost_base), 2) + " times it): nothing more to find");
            at_final_base = true;
            break;
        }
        Round r(base_blocks, base, fit, r0, o, d);
        r.setDeepStarts(as_filed);
        std::vector<CandidateResult> screened;
        int winner = -1;
        calibrate::CalibrationResult winner_fit;
        // The named catalogue first; the families when none of it passes, or when the
        // catalogue's winner leaves the cost above the floor and one of them explains far
        // more (a faster impactor is not an Achilles cell's gain error just because the
        // gain comes first).
        auto screenGroup = [&](const std::vector<const CandidateEffect*>& group, const char* label) {
            std::vector<CandidateResult> g = r.screen(group, round, say);
            std::string line = "round " + std::to_string(round) + " " + label + ":";
            for (std::size_t i = 0; i < std::min<std::size_t>(5, g.size()); ++i)
                line += " " + g[i].effect.name + " " + std::to_string(int(std::round(100 * g[i].explained_share))) + "%";
            say(line);
            return g;
        };
        auto bestShare = [](const std::vector<CandidateResult>& g) {
            for (const auto& c : g)
                if (!c.unseen && !c.unphysical_sign && !c.confounded && c.verdict == Verdict::kPending) return c.explained_share;
            return 0.0;
        };
        std::vector<CandidateResult> gn, gf;
        calibrate::CalibrationResult fit_n, fit_f;
        const int wn = named.empty() ? -1 : r.refit(gn = screenGroup(named, "catalogue"), fit_n, say);
        int wf = -1;
        // A catalogue winner that takes the cost to the floor leaves nothing for a family to claim.
        const bool winner_at_floor = wn >= 0 && fit_n.cost_after <= at_floor * d.noise_floor;
        if (!generic.empty() && !winner_at_floor) {
            gf = screenGroup(generic, "families");
            const double sn = wn >= 0 ? gn[std::size_t(wn)].explained_share : 0, sf = bestShare(gf);
            // A family is refitted against the catalogue's winner when it explains far more,
            // or when the winner leaves the cost well above the floor and the family explains
            // at least half as much (a shifted stop is not Coulomb friction because both
            // offset the moment while the joint turns one way); its refit cost then decides.
            const bool winner_short = wn >= 0 && fit_n.cost_after > o.challenge_floor_multiple * at_floor * d.noise_floor;
            const bool challenge = wn < 0 || (sf > o.challenge_share_ratio * sn && sf > sn + o.challenge_share_margin) ||
                                   (winner_short && sf >= o.challenge_half_share * sn);
            wf = r.refit(gf, fit_f, say, challenge ? -1 : 0);
            if (wn >= 0 && wf >= 0 && !(fit_f.cost_after < o.replace_cost_ratio * fit_n.cost_after)) {  // the catalogue's stays
                gf[std::size_t(wf)].accepted = false;
                gf[std::size_t(wf)].verdict = Verdict::kOutranked;
                gf[std::size_t(wf)].verdict_detail = "the catalogue's " + gn[std::size_t(wn)].effect.name + " comes first";
                wf = -1;
            } else if (wf >= 0 && wn >= 0) {
                gn[std::size_t(wn)].accepted = false;
                gn[std::size_t(wn)].verdict = Verdict::kOutranked;
                gn[std::size_t(wn)].verdict_detail = "family " + gf[std::size_t(wf)].effect.name + " explains far more";
            }
        }
        // When what the lists accept leaves the cost above the floor (or nothing passes):
        // the deep scans (CandidateEffect::scan_refits), each scanned strength a base fit.
        // Their winner replaces the lists' only when it leaves below replace_cost_ratio of
        // that winner's cost.
        std::vector<CandidateResult> gd;
        calibrate::CalibrationResult fit_d;
        int wd = -1;
        {
            const double cost_lists = wf >= 0 ? fit_f.cost_after : wn >= 0 ? fit_n.cost_after : kNaN;
            if (o.deep_scans && !deep.empty() && !(cost_lists <= at_floor * d.noise_floor)) {
                say("round " + std::to_string(round) + ": the lists leave the cost above the floor; deep scans of " +
                    std::to_string(deep.size()) + " effects (the base refitted at each strength)");
                gd = r.deepScreen(deep, round, say);
                wd = r.refit(gd, fit_d, say);
                if (wd >= 0 && std::isfinite(cost_lists) && !(fit_d.cost_after < o.replace_cost_ratio * cost_lists)) {
                    gd[std::size_t(wd)].accepted = false;
                    gd[std::size_t(wd)].verdict = Verdict::kOutranked;
                    gd[std::size_t(wd)].verdict_detail = "a list's winner leaves nearly as little";
                    wd = -1;
                } else if (wd >= 0) {
                    for (auto* g : {&gn, &gf})
                        for (auto& c : *g)
                            if (c.accepted) {
                                c.accepted = false;
                                c.verdict = Verdict::kOutranked;
                                c.verdict_detail = "the deep scan's " + gd[std::size_t(wd)].effect.name + " explains far more";
                            }
                }
            }
        }
        // When nothing of either list passes, or what passes leaves the cost above the
        // floor: learn a law where the locator finds the missing force (the worst test's
        // free joints), as a model entry screened and refitted the same way
        // (discrepancy_locator.h, learnedLawEffect). It replaces the lists' winner only
        // when its refit leaves below replace_cost_ratio of that winner's cost (a free law
        // is a weaker claim than a named form: it must earn its place by far).
        std::vector<CandidateEffect> learned;
        std::vector<CandidateResult> gl;
        calibrate::CalibrationResult fit_l;
        int wl = -1;
        const double list_cost = wd >= 0 ? fit_d.cost_after : wf >= 0 ? fit_f.cost_after : wn >= 0 ? fit_n.cost_after : kNaN;
        const bool list_short = !(list_cost <= at_floor * d.noise_floor);  // NaN (no winner): short
        if (list_short && o.locate && o.learn_laws) {
            ResidualDescription worst;
            locateWorst(base_blocks, r0, d.noise, worst);
            say("learning a law: locating the missing force in " + worst.test);
            located_test = worst.test;
            located = locateIn(worst.test, base_blocks, r0, fit, startValues(base), d.noise, model, table, o.fit.threads, d.simulations);
            const std::string tag = learned_count ? "_" + std::to_string(learned_count + 1) : "";
            for (std::size_t k = 0; k < located.size() && int(learned.size()) < o.learned_law_places; ++k)
                if (auto e = learnedLawEffect(located[k], model, tag, o.learned_law_min_r2)) {
                    say("  " + located[k].joint + ": a force there explains " + fixed(100 * located[k].explained_share, 0) +
                        " %, its law " + fixed(100 * located[k].law_r2, 0) + " % (" + e->description + ")");
                    learned.push_back(*e);
                }
            if (!learned.empty()) {
                std::vector<const CandidateEffect*> group;
                for (const auto& e : learned) group.push_back(&e);
                wl = r.refit(gl = screenGroup(group, "learned laws"), fit_l, say);
            }
            if (wl >= 0 && std::isfinite(list_cost) && !(fit_l.cost_after < o.replace_cost_ratio * list_cost)) {
                const std::string& list_winner = wd >= 0   ? gd[std::size_t(wd)].effect.name
                                                 : wf >= 0 ? gf[std::size_t(wf)].effect.name
                                                           : gn[std::size_t(wn)].effect.name;
                gl[std::size_t(wl)].accepted = false;
                gl[std::size_t(wl)].verdict = Verdict::kOutranked;
                gl[std::size_t(wl)].verdict_detail = list_winner + " leaves nearly as little (a named form comes first)";
                wl = -1;
            } else if (wl >= 0) {
                for (auto* g : {&gn, &gf, &gd})
                    for (auto& c : *g)
                        if (c.accepted) {
                            c.accepted = false;
                            c.verdict = Verdict::kOutranked;
                            c.verdict_detail = "the learned law " + gl[std::size_t(wl)].effect.name + " explains far more";
                        }
            }
        }
        for (const auto& c : gn) last[c.effect.name] = c;
        for (const auto& c : gf) last[c.effect.name] = c;
        for (const auto& c : gl) last[c.effect.name] = c;
        for (const auto& c : gd) last[c.effect.name] = c;
        screened = gn;
        screened.insert(screened.end(), gf.begin(), gf.end());
        screened.insert(screened.end(), gl.begin(), gl.end());
        screened.insert(screened.end(), gd.begin(), gd.end());
        if (wl >= 0) {
            winner = int(gn.size() + gf.size()) + wl;
            winner_fit = fit_l;
            ++learned_count;
        } else if (wd >= 0) {
            winner = int(gn.size() + gf.size() + gl.size()) + wd;
            winner_fit = fit_d;
        } else if (wf >= 0) {
            winner = int(gn.size()) + wf;
            winner_fit = fit_f;
        } else if (wn >= 0) {
            winner = wn;
            winner_fit = fit_n;
        }
        d.rounds.push_back({round, screened, winner >= 0 ? screened[std::size_t(winner)].effect.name : "", elapsed()});
        if (winner < 0) {
            final_screening = screened;
            at_final_base = true;
            break;
        }

        // Accept and continue with the effect as part of the base.
        located_test.clear();  // the base changes: the locator's last run no longer describes it
        const CandidateResult& win = screened[std::size_t(winner)];
        d.accepted.push_back(win.effect.name);
        d.accepted_effects.push_back(win.effect);
        say("accepted " + win.effect.name + " (strength " + std::to_string(win.strength) + ")");
        CandidateEffect entered = win.effect;  // a learned law: its strength (scale) set to 1 here
        const std::vector<calibrate::CalibrationParameter> own = effectParameters(entered, win.strength);
        base.insert(base.end(), own.begin(), own.end());
        for (std::size_t i = 0; i < base.size(); ++i) base[i].start = winner_fit.params[i].value;
        d.accepted_effects.back() = entered;
        base_blocks = r.withParameters(base, entered);
        fit = winner_fit;
        r0 = fit.residuals;
        cost_base = halfSquares(r0);
        step_reports.push_back(compareStep(base_blocks, startValues(base), o.fit.threads));
        d.steps.push_back({"+ " + win.effect.name, cost_base, step_reports.back().iso_total, multiple(cost_base), elapsed()});
        d.final_parameters = fit.params;
        auto drop = [&](std::vector<const CandidateEffect*>& v) {
            v.erase(std::remove_if(v.begin(), v.end(), [&](const CandidateEffect* e) { return e->name == win.effect.name; }), v.end());
        };
        drop(named);
        drop(generic);
        drop(deep);
    }
    for (auto& e : d.accepted_effects)  // the fitted strengths (a learned law's terms) into the entries
        for (auto& fe : e.adds)
            for (auto& [name, p] : fe.params)
                for (const auto& fp : d.final_parameters)
                    if (fp.parameter.path == ParameterPath{fe.name, name}.str()) p.value = p.file_value = fp.value;

    // Observability: for what the tests cannot see, the scenarios that would show it.
    if (!o.excitation_scenarios.empty()) {
        std::vector<CandidateResult*> unseen;
        for (auto& kv : last)
            if (kv.second.unseen) unseen.push_back(&kv.second);
        if (!unseen.empty()) {
            say("observability: ranking " + std::to_string(o.excitation_scenarios.size()) + " scenarios for " +
                std::to_string(unseen.size()) + " effects the tests cannot see");
            const ExcitationRanker ranker(model, o.excitation_scenarios, table, o.fit.threads);
            d.simulations += long(o.excitation_scenarios.size());
            for (CandidateResult* c : unseen) {
                std::vector<Excitation> r = ranker.rank(c->effect, &d.simulations);
                r.erase(std::remove_if(r.begin(), r.end(), [](const Excitation& x) { return x.visibility <= 1; }), r.end());
                if (r.size() > 3) r.resize(3);
                c->excited_by = r;
                c->verdict = Verdict::kNotSeen;
                c->verdict_detail = "these tests do not excite it; " +
                             (r.empty() ? std::string("no scenario given would (none shows it above 1 % noise)")
                                        : r.front().scenario + " would (" + fixed(r.front().visibility, 1) + " times 1 % noise in " +
                                              r.front().channel + ")");
            }
        }
    }
    for (auto& kv : last) d.candidates.push_back(kv.second);
    std::sort(d.candidates.begin(), d.candidates.end(), [](const CandidateResult& a, const CandidateResult& b) {
        if (a.accepted != b.accepted) return a.accepted;
        return a.explained_share > b.explained_share;
    });

    // What remains: noise only at the floor; else described by what explains most of it.
    ResidualDescription& rk = d.residual_kind;
    rk.floor_multiple = multiple(cost_base);
    d.validation_floor = d.noise_floor + inputUncertaintyCost(fit);
    rk.validation_multiple = d.validation_floor > 0 ? cost_base / d.validation_floor : kNaN;
    locateWorst(base_blocks, r0, d.noise, rk);
    const std::string size = rk.test + " " + rk.channel + ", t = " + fixed(1e3 * rk.window_start, 1) + "-" +
                             fixed(1e3 * rk.window_end, 1) + " ms, " + fixed(rk.window_multiple, 1) + " times its noise";
    if (rk.floor_multiple <= at_floor) {
        rk.kind = "noise";
        rk.where = "at the noise floor (cost " + fixed(rk.floor_multiple, 2) + " times it); largest in " + size;
    } else {
        const CandidateResult* best = nullptr;
        if (at_final_base)
            for (const auto& c : final_screening)
                if (!c.accepted && !c.unseen && c.verdict != Verdict::kCouldNotScreen && c.verdict != Verdict::kCouldNotRefit &&
                    (!best || c.explained_share > best->explained_share))
                    best = &c;
        if (best && best->explained_share >= o.describe_share) {
            rk.kind = best->effect.kind + "-like";
            rk.where = best->effect.where + (best->unphysical_sign ? " (like " + best->effect.name + ", with a sign its bounds forbid)"
                                                                   : " (like " + best->effect.name + ", not accepted: " + best->verdictText() + ")") +
                       "; systematic, " + fixed(rk.floor_multiple, 1) + " times the noise floor, largest in " + size;
            rk.share = best->explained_share;
        } else {
            rk.kind = "systematic, not described";
            rk.where = "no candidate or family explains " + fixed(100 * o.describe_share, 0) + " % of it" + std::string(at_final_base ? "" : " (not screened at the final base)") +
                       "; " + fixed(rk.floor_multiple, 1) + " times the noise floor, largest in " + size;
            rk.share = best ? best->explained_share : 0;
        }
    }

    // Without a list: a generalized force on each free joint of the worst test, and its law.
    if (o.locate && rk.kind != "noise") {
        if (at_final_base && located_test == rk.test) {
            d.located = located;  // the last round's, at this very base
        } else {
            say("locating the discrepancy in " + rk.test + " (a force on each free joint)");
            d.located = locateIn(rk.test, base_blocks, r0, fit, startValues(base), d.noise, model, table, o.fit.threads, d.simulations);
        }
        if (!d.located.empty() && d.located.front().explained_share >= o.describe_share) {
            const LocatedDiscrepancy& l = d.located.front();
            std::string law;
            for (const LawTerm& t : l.law) {
                char term[96];
                std::snprintf(term, sizeof term, "%s%.4g %s", law.empty() ? "" : " + ", t.coefficient, t.feature.c_str());
                law += term;
            }
            rk.where += "; a generalized force on joint " + l.joint + " explains " + fixed(100 * l.explained_share, 0) + " % of " +
                        l.test + "'s residual" + (l.kind.empty() ? " (no law of its state fits it)" :
                                                  ", " + l.kind + ": f = " + law + " (R^2 " + fixed(l.law_r2, 2) + ")");
        }
    }

    // The report: the last step, earlier steps as dashed references, the steps as progress.
    d.report = step_reports.back();
    for (std::size_t s = 0; s + 1 < step_reports.size(); ++s)
        for (std::size_t t = 0; t < d.report.tests.size(); ++t)
            for (auto& ch : d.report.tests[t].channels)
                for (const auto& old : step_reports[s].tests[t].channels)
                    if (old.iso_code == ch.iso_code && old.sim.size() == ch.sim.size())
                        ch.sim_references.push_back({d.steps[s].label, old.sim});
    for (std::size_t s = 0; s < d.steps.size(); ++s)
        d.report.progress.push_back({int(s), d.steps[s].label, d.steps[s].cost, d.steps[s].iso_total, d.steps[s].elapsed_s});
    d.wall_s = elapsed();
    return d;
}

}  // namespace thorlx::diagnose
