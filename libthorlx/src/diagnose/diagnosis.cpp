#include "thorlx/diagnose/diagnosis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <limits>
#include <map>

#include <Eigen/Dense>

#include "thorlx/compare/totals.h"
#include "thorlx/error.h"

namespace thorlx::diagnose {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
using Blocks = std::vector<std::unique_ptr<calibrate::TestResidual>>;

std::vector<const calibrate::ResidualBlock*> view(const Blocks& b) {
    std::vector<const calibrate::ResidualBlock*> v;
    for (const auto& x : b) v.push_back(x.get());
    return v;
}

// All blocks' residuals stacked, two blocks at a time (the machine's cores).
std::vector<double> stacked(const Blocks& blocks, const std::vector<double>& values, long& sims) {
    std::vector<std::vector<double>> parts(blocks.size());
    std::vector<std::future<bool>> jobs;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        parts[k].resize(std::size_t(blocks[k]->size()));
        jobs.push_back(std::async(std::launch::async, [&, k] { return blocks[k]->evaluate(values, parts[k].data()); }));
    }
    std::vector<double> r;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        if (!jobs[k].get()) throw Error("diagnosis: test " + blocks[k]->name() + " cannot be evaluated");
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

Scenario withOption(Scenario sc, const CandidateEffect& e) {
    if (!e.option.empty()) sc.leg.options[e.option] = true;
    return sc;
}

// Describes a residual by the single state feature that explains most of it.
ResidualDescription describe(const compare::TestComparison& tc) {
    ResidualDescription best{"noise", "", 0};
    double best_energy = 0;
    for (const auto& c : tc.channels) {
        double energy = 0;
        for (std::size_t i = 0; i < c.test.size(); ++i) energy += std::pow(c.sim[i] - c.test[i], 2);
        if (energy <= best_energy || c.residuals.empty()) continue;
        best_energy = energy;
        const std::vector<double>& r = c.residuals.front().residual;
        const std::vector<double>& x = c.residuals.front().state;
        const std::vector<double>& v = c.residuals.size() > 1 ? c.residuals[1].state : c.residuals.front().state;
        const std::size_t n = r.size();
        std::vector<std::pair<std::string, std::vector<double>>> features;
        std::vector<double> sx(n), sv(n), sfric(n), shyst(n), sacc(n), sone(n, 1.0);
        for (std::size_t i = 0; i < n; ++i) {
            sx[i] = x[i];
            sv[i] = v[i];
            sfric[i] = std::tanh(v[i] / (1e-3 + 0.05 * std::abs(*std::max_element(v.begin(), v.end(), [](double a, double b) { return std::abs(a) < std::abs(b); }))));
            shyst[i] = sfric[i] * std::abs(x[i]);
            sacc[i] = (i > 0 && i + 1 < n) ? (x[i + 1] - 2 * x[i] + x[i - 1]) : 0.0;
        }
        features = {{"stiffness-like", sx}, {"damping-like", sv}, {"friction-like", sfric},
                    {"hysteresis-like", shyst}, {"inertia-like", sacc}, {"offset-like", sone}};
        double rr = 0;
        for (double a : r) rr += a * a;
        for (const auto& [kind, f] : features) {
            double fr = 0, ff = 0;
            for (std::size_t i = 0; i < n; ++i) { fr += f[i] * r[i]; ff += f[i] * f[i]; }
            const double r2 = (ff > 0 && rr > 0) ? fr * fr / (ff * rr) : 0;
            if (r2 >= best.share) {
                // Name the state the feature is built from: the rate for damping and friction.
                const bool rate = (kind == "damping-like" || kind == "friction-like") && c.residuals.size() > 1;
                const std::string& state = (rate ? c.residuals[1] : c.residuals.front()).state_quantity;
                best = {kind, tc.test + " " + c.iso_code + " (" + c.name + ") against " + state, r2};
            }
        }
    }
    // One smooth feature fits low-passed noise by chance to R^2 ~ 0.3-0.4 (measured on
    // the bundled data at its noise floor): below 0.5 the residual has no shape to name.
    if (best.share < 0.5) best.kind = "unexplained (none of stiffness, damping, friction, hysteresis, inertia, offset fits; " +
                                      std::string("looks like noise or a shape the features miss)");
    return best;
}

// A generic signature: a spring, damper or friction on one joint, added to the
// leg for screening only. It describes a residual no candidate explains.
struct Signature {
    std::string kind, where;
    ForceElementDescription element;
    double probe = 0;
};

Parameter siParameter(const std::string& name, double value, const std::string& dimension) {
    Parameter p;
    p.name = name;
    p.value = p.file_value = value;
    p.unit = p.dimension = dimension;
    p.source = "diagnosis: generic signature probe";
    return p;
}

std::vector<Signature> genericSignatures(const ModelDescription& m) {
    std::vector<Signature> out;
    for (const JointDescription& j : m.joints) {
        if (j.type == JointType::Fixed) continue;
        const bool rev = j.type == JointType::Revolute;
        // Probes small against the leg's loads (a few N m / N), as for the candidates.
        const double k = rev ? 5.0 : 5e4, c = rev ? 0.2 : 50, f = rev ? 0.5 : 20;
        const std::string where = "joint " + j.name;
        const std::string stiffness = rev ? "N*m/rad" : "N/m", damping = rev ? "N*m*s/rad" : "N*s/m";
        auto add = [&](const std::string& kind, const std::string& type, const std::string& what,
                       std::vector<Parameter> params, double probe) {
            ForceElementDescription fe;
            fe.type = type;
            fe.name = "signature_" + j.name + "_" + what;
            fe.refs["joint"] = j.name;
            for (Parameter& p : params) fe.params[p.name] = p;
            out.push_back({kind, where, fe, probe});
        };
        add("stiffness-like", "joint_spring", "stiffness",
            {siParameter("stiffness", k, stiffness), siParameter("damping", 0, damping)}, k);
        add("damping-like", "joint_spring", "damping",
            {siParameter("stiffness", 0, stiffness), siParameter("damping", c, damping)}, c);
        add("friction-like", "joint_friction", "friction",
            {siParameter("coulomb", f, rev ? "N*m" : "N"), siParameter("viscous", 0, damping),
             siParameter("slip_velocity", rev ? 0.05 : 0.005, rev ? "rad/s" : "m/s")},
            f);
    }
    return out;
}

// Every test compared at these values (rated).
compare::Comparison compareStep(const Blocks& blocks, const std::vector<double>& values) {
    compare::Comparison c;
    std::vector<std::future<compare::TestComparison>> jobs;
    for (const auto& b : blocks) jobs.push_back(std::async(std::launch::async, [&b, &values] { return b->compareAt(values); }));
    for (auto& j : jobs) c.tests.push_back(j.get());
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

// The test and channel where a signature's correction `delta` is largest.
std::string strongestChannel(const Blocks& blocks, const Eigen::VectorXd& delta) {
    std::string best;
    double best_energy = -1;
    int off = 0;
    for (const auto& b : blocks) {
        const auto segs = b->channelSegments();
        for (std::size_t ch = 0; ch < segs.size(); ++ch) {
            const double e = delta.segment(off + segs[ch].first, segs[ch].second).squaredNorm();
            if (e > best_energy) { best_energy = e; best = b->name() + "/" + b->channels()[ch]; }
        }
        off += b->size();
    }
    return best;
}

std::vector<double> startValues(const std::vector<calibrate::CalibrationParameter>& ps) {
    std::vector<double> v;
    for (const auto& p : ps) v.push_back(p.start);
    return v;
}

}  // namespace

Diagnosis diagnose(const ModelDescription& model, const std::vector<DiagnosisTest>& tests,
                   const std::vector<CandidateEffect>& catalogue, const ChannelTable& table, const DiagnosisOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    auto say = [&](const std::string& s) { if (o.progress) o.progress(s); };
    if (tests.empty()) throw Error("diagnose: no measured tests");
    Diagnosis d;

    std::vector<calibrate::CalibrationParameter> base = calibrate::makeParameters(model, o.base_parameters);

    // Every candidate reuses the base blocks' layout (channels, time zero, weights),
    // so residual vectors compare entry by entry.
    say("fitting the base model (" + std::to_string(base.size()) + " parameters, " + std::to_string(tests.size()) + " tests)");
    Blocks base_blocks;
    for (const auto& t : tests)
        base_blocks.push_back(std::make_unique<calibrate::TestResidual>(model, t.scenario, t.measurement, base, table));
    calibrate::CalibrationResult fit = calibrate::fitParameters(base, view(base_blocks), o.fit);
    d.simulations += fit.evaluations + long(tests.size());
    d.effective_samples = fit.effective_samples;
    std::vector<double> r0 = fit.residuals;
    double cost_base = halfSquares(r0);
    for (std::size_t i = 0; i < base.size(); ++i) base[i].start = fit.params[i].value;
    std::vector<compare::Comparison> step_reports{compareStep(base_blocks, startValues(base))};
    d.steps.push_back({"base", cost_base, step_reports.back().iso_total});
    d.final_parameters = fit.params;

    std::vector<const CandidateEffect*> remaining;
    for (const auto& e : catalogue) remaining.push_back(&e);
    std::map<std::string, CandidateResult> last;
    bool screened_at_final_base = false;  // the last screening saw the final base model

    for (int round = 1; round <= o.max_effects && !remaining.empty(); ++round) {
        const int n = int(r0.size()), p = int(base.size());
        const Eigen::MatrixXd Q = baseBasis(fit, n, p);
        std::vector<double> base_values;
        for (const auto& b : base) base_values.push_back(b.start);

        // 2. Screening.
        std::vector<CandidateResult> screened;
        std::map<std::string, Eigen::VectorXd> sperp;
        for (const CandidateEffect* e : remaining) {
            CandidateResult c;
            c.effect = *e;
            c.round = round;
            c.error_after_refit = c.delta_ic = kNaN;
            std::vector<calibrate::CalibrationParameter> params = base;
            params.push_back(strengthParameter(*e, e->probe));
            Blocks blocks;
            try {
                for (std::size_t k = 0; k < base_blocks.size(); ++k)
                    blocks.push_back(base_blocks[k]->withParameters(params, withOption(tests[k].scenario, *e)));
                std::vector<double> v = base_values;
                v.push_back(e->probe);
                const Projection pr = project(stacked(blocks, v, d.simulations), r0, e->probe, Q);
                const Eigen::VectorXd& Sp = pr.Sp;
                c.survival = pr.S.norm() > 0 ? Sp.norm() / pr.S.norm() : 0;
                c.unseen = pr.S.norm() == 0;
                c.confounded = !c.unseen && c.survival < o.confounded_survival;
                const double alpha = pr.strength, ss = Sp.squaredNorm();
                c.explained_share = pr.share;
                c.strength = alpha;
                c.unphysical_sign = alpha < e->lower || alpha > e->upper;
                sperp[e->name] = Sp;
                // Evidence: where alpha * S_perp cancels most of r0.
                std::vector<std::pair<double, std::string>> per_test;
                int off = 0;
                for (std::size_t k = 0; k < base_blocks.size(); ++k) {
                    const int len = base_blocks[k]->size();
                    per_test.push_back({std::pow(alpha, 2) * Sp.segment(off, len).squaredNorm(), base_blocks[k]->name()});
                    const auto segs = base_blocks[k]->channelSegments();
                    for (std::size_t ch = 0; ch < segs.size(); ++ch) {
                        const double en = std::pow(alpha, 2) * Sp.segment(off + segs[ch].first, segs[ch].second).squaredNorm();
                        if (en > 0.05 * std::pow(alpha, 2) * ss)
                            c.evidence_channels.push_back(base_blocks[k]->name() + "/" + base_blocks[k]->channels()[ch]);
                    }
                    off += len;
                }
                std::sort(per_test.rbegin(), per_test.rend());
                for (const auto& [en, t] : per_test)
                    if (en > 0.05 * std::pow(alpha, 2) * ss) c.evidence_tests.push_back(t);
                if (!c.evidence_tests.empty()) c.held_out_test = c.evidence_tests.front();
            } catch (const std::exception& ex) {
                c.verdict = std::string("could not be screened: ") + ex.what();
            }
            screened.push_back(c);
        }
        // Look-alike pairs.
        for (auto& a : screened)
            for (auto& b : screened) {
                if (&a == &b || !sperp.count(a.effect.name) || !sperp.count(b.effect.name)) continue;
                const auto& x = sperp[a.effect.name];
                const auto& y = sperp[b.effect.name];
                if (x.norm() > 0 && y.norm() > 0 && std::abs(x.dot(y)) / (x.norm() * y.norm()) > o.lookalike_cosine)
                    a.lookalikes.push_back(b.effect.name);
            }
        std::sort(screened.begin(), screened.end(), [](const CandidateResult& a, const CandidateResult& b) {
            const double sa = a.unphysical_sign ? -1 : a.explained_share, sb = b.unphysical_sign ? -1 : b.explained_share;
            return sa > sb;
        });
        d.screening_order.emplace_back();
        for (const auto& c : screened) d.screening_order.back().push_back(c.effect.name);
        std::string line = "round " + std::to_string(round) + " screening:";
        for (std::size_t i = 0; i < std::min<std::size_t>(5, screened.size()); ++i)
            line += " " + screened[i].effect.name + " " + std::to_string(int(std::round(100 * screened[i].explained_share))) + "%";
        say(line);

        // 3.-4. Refit the most promising and test each for acceptance.
        const CandidateResult* winner = nullptr;
        calibrate::CalibrationResult winner_fit;
        int refitted = 0;
        for (auto& c : screened) {
            if (refitted >= o.refit_count) break;
            if (c.unseen || c.unphysical_sign || c.confounded || c.explained_share < o.min_share || !c.verdict.empty()) continue;
            ++refitted;
            c.refitted = true;
            std::vector<calibrate::CalibrationParameter> params = base;
            params.push_back(strengthParameter(c.effect, c.strength != 0 ? c.strength : c.effect.probe));
            Blocks blocks;
            for (std::size_t k = 0; k < base_blocks.size(); ++k)
                blocks.push_back(base_blocks[k]->withParameters(params, withOption(tests[k].scenario, c.effect)));
            say("refitting with " + c.effect.name);
            calibrate::CalibrationResult rf = calibrate::fitParameters(params, view(blocks), o.fit);
            d.simulations += rf.evaluations;
            c.error_after_refit = rf.cost_after;
            c.delta_ic = fit.effective_samples * std::log(rf.cost_after / cost_base) + 2.0;
            c.strength = rf.params.back().value;
            c.strength_stderr = rf.params.back().stderr_si;
            c.strength_identifiable = rf.params.back().identifiable;
            // Held-out: the strength fitted without the test carrying most evidence must improve that test.
            if (blocks.size() < 2) {
                c.held_out_improves = true;
                c.held_out_test = "(single test: no held-out check)";
            } else {
                std::size_t h = 0;
                for (std::size_t k = 0; k < blocks.size(); ++k)
                    if (blocks[k]->name() == c.held_out_test) h = k;
                // Strength only, base parameters at their base fit (the held-out test saw none of this fit).
                Blocks others_full;
                std::vector<calibrate::CalibrationParameter> strength_only{params.back()};
                for (std::size_t k = 0; k < blocks.size(); ++k)
                    if (k != h) {
                        Scenario sc = withOption(tests[k].scenario, c.effect);
                        for (const auto& b : base) sc.leg.parameters[b.path] = b.start;
                        others_full.push_back(blocks[k]->withParameters(strength_only, sc));
                    }
                calibrate::CalibrationOptions ho = o.fit;
                ho.progress = nullptr;
                // Central differences: this one-parameter fit (the base held where it absorbed
                // part of the effect) ends in a flat valley, often without converging; the
                // verdict rests on where it ends, and forward steps end it elsewhere.
                ho.iteration_differences = calibrate::Differences::kCentral;
                const calibrate::CalibrationResult hf = calibrate::fitParameters(strength_only, view(others_full), ho);
                d.simulations += hf.evaluations;
                std::vector<double> vb = base_values, vh = base_values;
                vb.push_back(0.0);
                vh.push_back(hf.params.back().value);
                long dummy = 0;
                Blocks one;
                one.push_back(blocks[h]->withParameters(params, withOption(tests[h].scenario, c.effect)));
                const double before = halfSquares(stacked(one, vb, dummy)), after = halfSquares(stacked(one, vh, dummy));
                d.simulations += dummy;
                c.held_out_improves = after < before;
            }
            const bool drop = rf.cost_after < (1 - o.min_error_drop) * cost_base;
            const bool ic = c.delta_ic < -o.min_delta_ic;
            c.accepted = drop && ic && c.held_out_improves && c.strength_identifiable;
            c.verdict = c.accepted ? "accepted"
                                   : std::string("rejected:") + (drop ? "" : " error falls too little") +
                                         (ic ? "" : " information criterion") + (c.held_out_improves ? "" : " held-out test") +
                                         (c.strength_identifiable ? "" : " strength not identifiable");
            if (c.accepted && (!winner || rf.cost_after < winner_fit.cost_after)) {
                winner = &c;
                winner_fit = rf;
            }
        }
        for (auto& c : screened) {
            if (c.verdict.empty()) c.verdict = c.unseen ? "not seen: these tests do not excite it"
                                               : c.unphysical_sign ? "rejected: unphysical sign"
                                               : c.confounded     ? "rejected: confounded with the base parameters"
                                                                  : "not refitted: explains too little";
            if (winner && &c != winner && c.accepted) { c.accepted = false; c.verdict = "passed, but another explained more"; }
            last[c.effect.name] = c;
        }
        if (!winner) {
            screened_at_final_base = true;
            break;
        }

        // 5. Accept and continue with the effect as part of the base.
        d.accepted.push_back(winner->effect.name);
        say("accepted " + winner->effect.name + " (strength " + std::to_string(winner->strength) + ")");
        calibrate::CalibrationParameter sp = strengthParameter(winner->effect, winner->strength);
        base.push_back(sp);
        for (std::size_t i = 0; i < base.size(); ++i) base[i].start = winner_fit.params[i].value;
        Blocks next;
        for (std::size_t k = 0; k < base_blocks.size(); ++k)
            next.push_back(base_blocks[k]->withParameters(base, withOption(tests[k].scenario, winner->effect)));
        base_blocks = std::move(next);
        fit = winner_fit;
        r0 = fit.residuals;
        cost_base = halfSquares(r0);
        step_reports.push_back(compareStep(base_blocks, startValues(base)));
        d.steps.push_back({"+ " + winner->effect.name, cost_base, step_reports.back().iso_total});
        d.final_parameters = fit.params;
        remaining.erase(std::remove_if(remaining.begin(), remaining.end(),
                                       [&](const CandidateEffect* e) { return e->name == winner->effect.name; }),
                        remaining.end());
    }

    for (auto& kv : last) d.candidates.push_back(kv.second);
    std::sort(d.candidates.begin(), d.candidates.end(), [](const CandidateResult& a, const CandidateResult& b) {
        if (a.accepted != b.accepted) return a.accepted;
        return a.explained_share > b.explained_share;
    });
    // What remains: the signature that explains most of the final residual,
    // among generic springs, dampers and friction on every joint and the
    // candidates last screened at this base (projected as in the screening).
    // When none explains much, the residual is regressed on the model's states
    // in the test where it is largest.
    std::vector<double> final_values = startValues(base);
    {
        const Eigen::MatrixXd Q = baseBasis(fit, int(r0.size()), int(base.size()));
        ResidualDescription best{"", "", 0};
        for (const Signature& sig : genericSignatures(model)) {
            Blocks blocks;
            for (const auto& b : base_blocks) {
                Scenario sc = b->scenario();
                sc.leg.extra_forces.push_back(sig.element);
                blocks.push_back(b->withParameters(base, sc));
            }
            const Projection pr = project(stacked(blocks, final_values, d.simulations), r0, sig.probe, Q);
            if (pr.share > best.share)
                best = {sig.kind,
                        sig.where + (pr.strength > 0 ? " (the model lacks it)" : " (the model has too much)") +
                            ", strongest in " + strongestChannel(base_blocks, pr.strength * pr.Sp),
                        pr.share};
        }
        if (screened_at_final_base)
            for (const auto& [name, c] : last)
                if (!c.accepted && c.explained_share > best.share && !c.evidence_tests.empty())
                    best = {c.effect.kind + "-like",
                            c.effect.where + " (like candidate " + name + (c.unphysical_sign ? ", with the opposite sign" : "") +
                                "), strongest in " + c.evidence_tests.front(),
                            c.explained_share};
        if (best.share >= 0.3) {
            d.residual_kind = best;
        } else {
            std::size_t worst = 0;
            double worst_cost = -1;
            int off = 0;
            for (std::size_t k = 0; k < base_blocks.size(); ++k) {
                double c = 0;
                for (int i = 0; i < base_blocks[k]->size(); ++i) c += r0[off + i] * r0[off + i];
                if (c > worst_cost) { worst_cost = c; worst = k; }
                off += base_blocks[k]->size();
            }
            d.residual_kind = describe(base_blocks[worst]->compareAt(final_values));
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
        d.report.progress.push_back({int(s), d.steps[s].label, d.steps[s].cost, d.steps[s].iso_total, 0});
    // ISO totals per step: base fit and after each acceptance are what the steps record.
    d.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return d;
}

}  // namespace thorlx::diagnose
