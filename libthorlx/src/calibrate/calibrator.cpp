#include "thorlx/calibrate/calibrator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <type_traits>

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include "thorlx/error.h"
#include "thorlx/parallel.h"

namespace thorlx::calibrate {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The latest evaluations of one block. With bounds, Ceres' trust region searches along
// the projected step and evaluates the Jacobian at the point it accepts (centre and one
// perturbation per parameter); then the minimizer evaluates the Jacobian there again; a
// forward Jacobian at the optimum is the last accepted point's, and a central one starts
// from its centre. Each repeat is a copy of a residual already computed, not a
// simulation: the block is deterministic.
// A block is evaluated by one thread at a time; the mutex only guards the ring.
struct RecentEvaluations {
    struct Entry {
        std::vector<double> x, residuals;
        bool ok = false;
    };
    std::mutex mutex;
    std::vector<Entry> ring;  // the last ring.size() distinct points
    std::size_t next = 0;
};

// Why the last failed evaluation failed, for the message of a failed fit.
struct LastError {
    std::mutex mutex;
    std::string text;
};

// Ceres sees scaled parameters; this functor maps them to SI and runs the block.
struct BlockFunctor {
    const ResidualBlock* block;
    const std::vector<CalibrationParameter>* params;
    const std::vector<double>* shift;  // x = value / scale + shift
    std::atomic<long>* evaluations;
    RecentEvaluations* recent;
    LastError* last_error;

    bool operator()(double const* const* x, double* residuals) const {
        const std::size_t n = params->size(), m = std::size_t(block->size());
        {
            std::lock_guard<std::mutex> lock(recent->mutex);
            for (const RecentEvaluations::Entry& e : recent->ring)
                if (e.x.size() == n && std::equal(e.x.begin(), e.x.end(), x[0])) {
                    std::copy(e.residuals.begin(), e.residuals.end(), residuals);
                    return e.ok;
                }
        }
        std::vector<double> v(n);
        for (std::size_t i = 0; i < n; ++i) v[i] = (x[0][i] - (*shift)[i]) * (*params)[i].scale;
        ++*evaluations;
        bool ok = false;
        try {
            ok = block->evaluate(v, residuals);
        } catch (const std::exception& e) {
            ok = false;  // e.g. a probe outside a parameter's valid range: Ceres steps back
            std::lock_guard<std::mutex> lock(last_error->mutex);
            last_error->text = block->name() + ": " + e.what();
        }
        std::lock_guard<std::mutex> lock(recent->mutex);
        RecentEvaluations::Entry& e = recent->ring[recent->next];
        recent->next = (recent->next + 1) % recent->ring.size();
        e.x.assign(x[0], x[0] + n);
        e.residuals.assign(residuals, residuals + m);
        e.ok = ok;
        return ok;
    }
};

class Progress : public ceres::IterationCallback {
public:
    Progress(const CalibrationOptions& o, std::chrono::steady_clock::time_point t0, bool* stopped,
             const std::vector<double>* x, const std::vector<double>* shift, const std::vector<CalibrationParameter>* params)
        : o_(o), t0_(t0), stopped_(stopped), x_(x), shift_(shift), params_(params) {}
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
        if (o_.progress) {
            std::vector<double> v(x_->size());
            for (std::size_t i = 0; i < v.size(); ++i) v[i] = ((*x_)[i] - (*shift_)[i]) * (*params_)[i].scale;
            o_.progress(s.iteration, s.cost, el, v);
        }
        if ((o_.stop && o_.stop->load()) || interruptRequested()) {
            *stopped_ = true;
            return ceres::SOLVER_TERMINATE_SUCCESSFULLY;  // keeps the parameters reached so far
        }
        return ceres::SOLVER_CONTINUE;
    }

private:
    const CalibrationOptions& o_;
    std::chrono::steady_clock::time_point t0_;
    bool* stopped_;
    const std::vector<double>* x_;
    const std::vector<double>* shift_;
    const std::vector<CalibrationParameter>* params_;
};

double effectiveSamples(const std::vector<double>& r, const std::vector<const ResidualBlock*>& blocks) {
    double n_eff = 0;
    int offset = 0;
    for (const ResidualBlock* b : blocks) {
        for (const auto& [start, len] : b->channelSegments()) {
            const double* x = r.data() + offset + start;
            double s0 = 0, s1 = 0;
            for (int i = 0; i < len; ++i) s0 += x[i] * x[i];
            for (int i = 0; i + 1 < len; ++i) s1 += x[i] * x[i + 1];
            const double rho = s0 > 0 ? std::clamp(s1 / s0, -0.99, 0.99) : 0.0;
            n_eff += std::clamp(len * (1 - rho) / (1 + rho), 1.0, double(len));
        }
        offset += b->size();
    }
    return n_eff;
}

}  // namespace

Loss parseLoss(const std::string& name) {
    if (name == "none") return Loss::kNone;
    if (name == "huber") return Loss::kHuber;
    if (name == "cauchy") return Loss::kCauchy;
    throw Error("--loss: unknown loss '" + name + "' (expected none, huber or cauchy)");
}

CalibrationResult fitParameters(const std::vector<CalibrationParameter>& params,
                            const std::vector<const ResidualBlock*>& blocks, const CalibrationOptions& o) {
    if (params.empty()) throw Error("calibrate: no parameters");
    if (blocks.empty()) throw Error("calibrate: no tests to fit");
    // Ceres aborts the process on some of these: refuse them by name first.
    if (o.threads < 1 || o.threads > 256)
        throw Error("calibrate: threads must lie in [1, 256], got " + std::to_string(o.threads));
    if (o.max_iterations < 0) throw Error("calibrate: max_iterations must be >= 0, got " + std::to_string(o.max_iterations));
    if (!(o.loss_scale > 0) || !std::isfinite(o.loss_scale))
        throw Error("calibrate: loss_scale must be a positive finite number, got " + std::to_string(o.loss_scale));
    if (!(o.relative_step > 0 && o.relative_step < 1))
        throw Error("calibrate: relative_step must lie in (0, 1), got " + std::to_string(o.relative_step));
    if (!(o.function_tolerance > 0 && o.function_tolerance < 1))
        throw Error("calibrate: function_tolerance must lie in (0, 1), got " + std::to_string(o.function_tolerance));
    for (const CalibrationParameter& q : params)
        if (!std::isfinite(q.start) || !std::isfinite(q.scale) || q.scale == 0 || !(q.lower <= q.upper) ||
            std::isnan(q.lower) || std::isnan(q.upper))
            throw Error("calibrate: parameter '" + q.path + "': start, scale and bounds must be finite numbers (scale != 0, lower <= upper)");
    const auto t0 = std::chrono::steady_clock::now();
    const int p = int(params.size());
    // x = value / scale, but x = 1 + value / scale for a parameter starting at 0:
    // Ceres' difference step is relative to |x| (sqrt(eps) at x = 0, far below a
    // simulation's resolution), so the start must sit at |x| ~ 1.
    std::vector<double> x(p), shift(p, 0.0);
    for (int i = 0; i < p; ++i) {
        if (params[i].start == 0) shift[i] = 1;
        x[i] = params[i].start / params[i].scale + shift[i];
    }

    std::atomic<long> evaluations{0};
    LastError last_error;
    std::vector<RecentEvaluations> recent(blocks.size());
    for (RecentEvaluations& r : recent) r.ring.resize(2 * (std::size_t(p) + 1));  // two Jacobians' points
    // Two problems over the same x: the iterations differentiate forward (p + 1
    // simulations per test and Jacobian) or centrally (2p + 1), as chosen, and so does
    // the Jacobian at the optimum, which the standard errors and a diagnosis's
    // projections rest on (forward there only when the iterations are forward: then
    // every point it needs is among the recent evaluations).
    auto makeProblem = [&](auto method_tag, ceres::Problem& problem) {
        constexpr ceres::NumericDiffMethodType method = decltype(method_tag)::value;
        ceres::NumericDiffOptions nd;
        nd.relative_step_size = o.relative_step;
        for (std::size_t k = 0; k < blocks.size(); ++k) {
            const ResidualBlock* b = blocks[k];
            auto* cost = new ceres::DynamicNumericDiffCostFunction<BlockFunctor, method>(
                new BlockFunctor{b, &params, &shift, &evaluations, &recent[k], &last_error}, ceres::TAKE_OWNERSHIP, nd);
            cost->AddParameterBlock(p);
            cost->SetNumResiduals(b->size());
            ceres::LossFunction* loss = nullptr;
            if (o.loss == Loss::kHuber) loss = new ceres::HuberLoss(o.loss_scale);
            else if (o.loss == Loss::kCauchy) loss = new ceres::CauchyLoss(o.loss_scale);
            problem.AddResidualBlock(cost, loss, x.data());
        }
        for (int i = 0; i < p; ++i) {
            const double a = params[i].lower / params[i].scale + shift[i], b = params[i].upper / params[i].scale + shift[i];
            problem.SetParameterLowerBound(x.data(), i, std::min(a, b));
            problem.SetParameterUpperBound(x.data(), i, std::max(a, b));
        }
    };
    using Central = std::integral_constant<ceres::NumericDiffMethodType, ceres::CENTRAL>;
    using Forward = std::integral_constant<ceres::NumericDiffMethodType, ceres::FORWARD>;
    ceres::Problem central_problem, forward_problem;
    makeProblem(Central{}, central_problem);
    const bool forward = o.iteration_differences == Differences::kForward;
    if (forward) makeProblem(Forward{}, forward_problem);
    ceres::Problem& optimum_problem =
        forward && o.optimum_differences == Differences::kForward ? forward_problem : central_problem;
    ceres::Problem& problem = forward ? forward_problem : central_problem;

    CalibrationResult res;
    ceres::Problem::EvaluateOptions eo;
    eo.num_threads = o.threads;
    double cost0 = 0;
    if (!problem.Evaluate(eo, &cost0, nullptr, nullptr, nullptr))
        throw Error("calibrate: the model cannot be evaluated at the start values (see the scenarios' messages)");
    res.cost_before = cost0;

    ceres::Solver::Options so;
    so.minimizer_type = ceres::TRUST_REGION;
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.linear_solver_type = ceres::DENSE_QR;
    so.num_threads = o.threads;
    so.max_num_iterations = o.max_iterations;
    so.function_tolerance = o.function_tolerance;
    // The projected line search keeps its cubic interpolation, which evaluates the Jacobian
    // at each trial point. Quadratic needs only the cost there, but a step that ends on a
    // bound then passes, and the minimizer's Jacobian fails there (a difference step past
    // a bound the element refuses: Diagnose.FindsAHiddenAchillesHysteresis failed so).
    so.minimizer_progress_to_stdout = false;
    so.logging_type = ceres::SILENT;
    Progress cb(o, t0, &res.stopped, &x, &shift, &params);
    so.callbacks.push_back(&cb);
    so.update_state_every_iteration = true;  // the callback sees (and Ctrl-C keeps) the current parameters
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    res.termination = summary.BriefReport();
    res.iterations = std::max(0, int(summary.iterations.size()) - 1);
    res.cost_after = summary.final_cost;
    res.converged = summary.termination_type == ceres::CONVERGENCE;
    if (summary.termination_type == ceres::FAILURE || summary.termination_type == ceres::USER_FAILURE)
        res.failure = "Ceres ended in " + std::string(ceres::TerminationTypeToString(summary.termination_type)) + ": " +
                      summary.message + (last_error.text.empty() ? "" : " (the last failed simulation: " + last_error.text + ")");

    // Uncertainty from the Jacobian at the optimum (dense: p is small).
    double cost1 = 0;
    std::vector<double> r;
    ceres::CRSMatrix jac;
    const bool ok = optimum_problem.Evaluate(eo, &cost1, &r, nullptr, &jac);
    const int n = int(r.size());
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, p);
    if (ok)
        for (int row = 0; row < jac.num_rows; ++row)
            for (int k = jac.rows[row]; k < jac.rows[row + 1]; ++k) J(row, jac.cols[k]) = jac.values[k];
    res.effective_samples = ok ? effectiveSamples(r, blocks) : 0;
    const double dof = res.effective_samples - p;
    const double sigma2 = dof > 0 ? 2 * cost1 / dof : kNaN;

    // Covariance over the parameters the data respond to; the others have none.
    const Eigen::VectorXd norms = J.colwise().norm();
    const double tiny = 1e-9 * (norms.maxCoeff() > 0 ? norms.maxCoeff() : 1.0);
    std::vector<int> seen;
    for (int i = 0; i < p; ++i)
        if (norms(i) > tiny) seen.push_back(i);
    const int q = int(seen.size());
    if (q == 0 && res.failure.empty())
        res.failure = ok ? "the data do not respond to any of the parameters (is an option they need off?)"
                         : "the model cannot be evaluated around the result";
    Eigen::MatrixXd Js(n, q);
    for (int k = 0; k < q; ++k) Js.col(k) = J.col(seen[k]);
    const Eigen::MatrixXd JtJ = Js.transpose() * Js;
    Eigen::MatrixXd C = Eigen::MatrixXd::Constant(p, p, kNaN);
    res.covariance_ok = false;
    if (ok && q > 0 && std::isfinite(sigma2)) {
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(JtJ);
        const double smax = svd.singularValues()(0), smin = svd.singularValues()(q - 1);
        if (smin > 1e-12 * smax) {
            const Eigen::MatrixXd Cs = sigma2 * JtJ.inverse();
            for (int a = 0; a < q; ++a)
                for (int b = 0; b < q; ++b) C(seen[a], seen[b]) = Cs(a, b);
            res.covariance_ok = true;
        }
    }

    // Collinearity: the variance inflation of each normalised sensitivity column
    // (among the parameters the data respond to).
    std::vector<double> collinearity(p, std::numeric_limits<double>::infinity());
    if (q > 0) {
        Eigen::MatrixXd S = Js;
        for (int k = 0; k < q; ++k) S.col(k) /= S.col(k).norm();
        Eigen::JacobiSVD<Eigen::MatrixXd> svdS(S.transpose() * S, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const Eigen::VectorXd sv = svdS.singularValues();
        if (sv(q - 1) > 1e-12 * sv(0)) {
            const Eigen::MatrixXd inv = svdS.matrixV() * sv.cwiseInverse().asDiagonal() * svdS.matrixU().transpose();
            for (int k = 0; k < q; ++k) collinearity[seen[k]] = std::sqrt(std::max(0.0, inv(k, k)));
        }
    }

    res.correlation.assign(p, std::vector<double>(p, kNaN));
    for (int i = 0; i < p; ++i) {
        ParameterResult pr;
        pr.parameter = params[i];
        pr.value = (x[i] - shift[i]) * params[i].scale;
        pr.stderr_si = std::isfinite(C(i, i)) ? std::sqrt(C(i, i)) * params[i].scale : kNaN;
        pr.collinearity = collinearity[i];
        const double rel = std::abs(pr.value) > 0 ? pr.stderr_si / std::abs(pr.value) : kNaN;
        if (norms(i) <= tiny) pr.verdict = "not identifiable: the data do not respond to it";
        else if (!std::isfinite(pr.stderr_si)) pr.verdict = "not identifiable: the covariance does not exist (rank-deficient sensitivities)";
        else if (pr.collinearity > o.collinearity_limit) pr.verdict = "not identifiable: collinear with other parameters";
        else if (!(rel <= o.max_relative_stderr)) pr.verdict = "not identifiable: standard error too large";
        else { pr.identifiable = true; pr.verdict = "identifiable"; }
        for (int k = 0; k < p; ++k) res.correlation[i][k] = C(i, k) / std::sqrt(C(i, i) * C(k, k));
        res.params.push_back(pr);
    }
    res.residuals = r;
    res.jacobian_si.assign(std::size_t(n) * std::size_t(p), 0.0);
    for (int c = 0; c < p; ++c)
        for (int row = 0; row < n; ++row) res.jacobian_si[std::size_t(c) * n + row] = J(row, c) / params[c].scale;
    res.evaluations = evaluations.load();
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
}

}  // namespace thorlx::calibrate
