#pragma once
/// @file calibrator.h
/// Fitting model parameters to measured tests with Ceres (Levenberg-Marquardt),
/// a simulation in the loop, and honest uncertainty.
///
/// One residual block per test, evaluated in parallel; numeric differences on
/// the scaled parameters x = value / scale (x = 1 + value / scale for a parameter
/// starting at 0, so that the relative difference step is relative_step x scale,
/// not sqrt(eps)) (forward in the iterations, central at
/// the optimum unless CalibrationOptions::optimum_differences says forward). Simulations in the
/// loop must be smooth in the parameters: use a fixed integrator step (or an
/// accuracy far tighter than the difference step).
///
/// Uncertainty: the covariance of x from Ceres (DENSE_SVD, robust to rank
/// deficiency) scaled by sigma^2 = 2 cost / (n_eff - p), with n_eff the
/// effective sample size: time samples are correlated, so each channel counts
/// n (1 - rho1) / (1 + rho1) samples (rho1 its residual's lag-1 autocorrelation).
/// A parameter is identifiable when the covariance exists, its collinearity
/// index (sqrt of the variance inflation of its normalised sensitivity column)
/// is at most `collinearity_limit`, and its relative standard error is at most
/// `max_relative_stderr`.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "thorlx/calibrate/calibration_parameter.h"

namespace thorlx::calibrate {

/// What the calibrator fits: a test's weighted residuals as a function of the
/// parameters (SI values, in the order of the parameter list).
class ResidualBlock {
public:
    virtual ~ResidualBlock() = default;
    virtual std::string name() const = 0;
    /// Number of residuals (fixed for the whole fit).
    virtual int size() const = 0;
    /// Fills `residuals`; false when the model cannot be evaluated there
    /// (integrator failure, an invalid value): Ceres then shortens its step.
    virtual bool evaluate(const std::vector<double>& values_si, double* residuals) const = 0;
    /// [offset, length) of each channel inside the residual vector, for the
    /// effective sample size.
    virtual std::vector<std::pair<int, int>> channelSegments() const { return {{0, size()}}; }
};

/// How the iterations differentiate the residual numerically.
enum class Differences {
    kForward,  ///< (r(x + h) - r(x)) / h: p + 1 simulations per test and Jacobian
    kCentral,  ///< (r(x + h) - r(x - h)) / 2h: 2p + 1, a second-order derivative error
};

/// The robust loss on each test's block (Ceres' loss functions, scaled by loss_scale).
enum class Loss { kNone, kHuber, kCauchy };
/// "none", "huber" or "cauchy"; throws thorlx::Error naming the value and the choices.
Loss parseLoss(const std::string& name);

struct CalibrationOptions {
    int max_iterations = 25;
    int threads = 2;                     ///< residual blocks evaluated in parallel
    Loss loss = Loss::kNone;
    double loss_scale = 1.0;
    double relative_step = 1e-3;         ///< difference step on x (x ~ 1)
    /// The iterations' Jacobians. Forward halves the simulations per iteration and leads
    /// Levenberg-Marquardt to the same optimum (the cost, not the Jacobian, defines it).
    Differences iteration_differences = Differences::kForward;
    /// The Jacobian at the optimum (standard errors, CalibrationResult::jacobian_si).
    /// Central (2p + 1 new simulations a test) for a calibration's reported errors;
    /// forward when the iterations are forward too costs nothing new: it is the Jacobian
    /// the last accepted iteration computed, read back from the blocks' recent
    /// evaluations, with a first-order error of about relative_step in each column
    /// (a diagnosis's choice: its errors need two digits, its projections one).
    Differences optimum_differences = Differences::kCentral;
    double function_tolerance = 1e-7;
    double collinearity_limit = 20;
    double max_relative_stderr = 0.5;
    /// Called after every iteration (and once before the first, iteration 0),
    /// with the parameters reached (SI).
    std::function<void(int iteration, double cost, double elapsed_s, const std::vector<double>& values_si)> progress;
    /// Set to true (e.g. from a SIGINT handler) to stop after the current
    /// iteration, keeping the best parameters so far.
    const std::atomic<bool>* stop = nullptr;
};

struct ParameterResult {
    CalibrationParameter parameter;
    double value = 0;        ///< fitted, SI
    double stderr_si = 0;    ///< standard error, SI (NaN when the covariance failed)
    double collinearity = 0; ///< collinearity index
    bool identifiable = false;
    std::string verdict;     ///< why (not) identifiable
};

struct CalibrationResult {
    std::vector<ParameterResult> params;
    std::vector<std::vector<double>> correlation;  ///< p x p (NaN when the covariance failed)
    bool covariance_ok = false;
    double cost_before = 0, cost_after = 0;        ///< 0.5 sum r^2
    int iterations = 0;
    long evaluations = 0;                          ///< residual-block evaluations (one simulation each)
    double effective_samples = 0;
    double wall_s = 0;
    bool stopped = false;                          ///< by the user (Ctrl-C)
    std::string termination;                       ///< Ceres' message
    bool converged = false;                        ///< Ceres reached a tolerance (not the iteration limit)
    /// Why the fit failed, empty when it did not: Ceres' FAILURE or USER_FAILURE (every
    /// step refused, e.g. simulations failing around the start), or no parameter the
    /// data respond to. A failed fit's parameters are not a result.
    std::string failure;
    /// At the optimum: the stacked residuals of all blocks (block order) and the
    /// Jacobian with respect to the SI values, column-major (n x p); what a
    /// diagnosis projects candidate effects against.
    std::vector<double> residuals;
    std::vector<double> jacobian_si;
};

CalibrationResult fitParameters(const std::vector<CalibrationParameter>& params,
                            const std::vector<const ResidualBlock*>& blocks, const CalibrationOptions& options);

}  // namespace thorlx::calibrate
