#pragma once
/// @file validation.h
/// Validation with its uncertainty (ASME V&V 20-2009; issue 27): for a compared test,
/// the numerical, input and data uncertainty of every channel and criterion and the
/// verdict, model-form error or within the uncertainty (compare/validation_result.h
/// says what each number is).
///
/// Runs, all of the test's scenario, in parallel on `threads`: one at a tenth of the
/// accuracy (u_num); one per uncertain parameter at +1 standard deviation (two, at +-1,
/// with `central`) (u_input, linearized); `samples` drawn from the parameters' normal
/// distribution by a Latin hypercube (u_input, sampled). Each is compared with the measurement exactly as the
/// nominal run was, at the nominal run's time zero (the bands are the model's, not the
/// alignment's). Cost: 1 + p (central: 1 + 2p) + samples simulations a test.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "thorlx/channel_table.h"
#include "thorlx/compare/crash_test_comparison.h"
#include "thorlx/model_description.h"
#include "thorlx/scenario.h"

namespace thorlx::validate {

/// The model inputs' uncertainty: standard deviations (SI) and their correlation.
struct InputUncertainty {
    std::vector<std::string> paths;                ///< model-file parameter paths, "element.param"
    std::vector<double> sigma;                     ///< standard deviations, SI, > 0
    std::vector<std::vector<double>> correlation;  ///< p x p, symmetric, unit diagonal; empty: independent
    std::string source;                            ///< e.g. "calibration.json (covariance of the fit)"
    bool empty() const { return paths.empty(); }
};

/// Every parameter of the model file with a `sigma` attribute, independent.
InputUncertainty inputUncertaintyFromModel(const ModelDescription& model);

/// A thorlx-calibrate result (calibration.json): each fitted parameter's standard error
/// and the fit's correlation matrix. @throws thorlx::Error naming the file and the field
/// (a missing or non-finite standard error, a matrix that is not p x p, symmetric, with a
/// unit diagonal and entries in [-1, 1], or not positive semi-definite).
InputUncertainty readCalibrationUncertainty(const std::string& path);

/// The inputs' uncertainty a tool's --uncertainty (or Python's uncertainty=) names: "model",
/// the sigma attributes of @p model_file; anything else, a calibration.json path.
InputUncertainty readInputUncertainty(const std::string& source, const std::string& model_file);

/// Checks an uncertainty against a model: every path a parameter of it, every sigma
/// finite and > 0, the correlation as readCalibrationUncertainty requires. @throws
/// thorlx::Error naming @p where, the path or the entry.
void checkInputUncertainty(const InputUncertainty& u, const ModelDescription& model, const std::string& where);

struct ValidationOptions {
    InputUncertainty inputs;  ///< may be empty: u_input is then 0 (stated in the result)
    double k = 2;             ///< coverage factor of the verdicts (2: about 95 %)
    int samples = 0;          ///< Latin-hypercube draws for the sampled propagation (0: linearized only)
    /// Runs made elsewhere as the sampled propagation's draws (thorlx-sim output folders: a
    /// Dask sweep's runs/<key>/ with channels, another cluster, another tool), each compared
    /// as a simulated draw would be; instead of `samples` (give one or the other). Their
    /// parameters must be draws from the same uncertainty (Python: thorlx.input_draws).
    std::vector<std::string> sample_runs;
    /// The sensitivities: forward (false: a run at +1 sigma of each parameter against the
    /// nominal, p runs) or central (true: +-1 sigma, 2p runs, second-order exact).
    bool central = false;
    std::uint64_t seed = 1;
    int threads = 2;
    /// The finer run's accuracy is the scenario's divided by this (a fixed step: halved).
    double accuracy_refinement = 10;
    std::function<void(const std::string&)> progress;  ///< one line per finished stage
};

/// Fills @p compared's validation (its channels', its criteria's and its own) for the
/// test simulated by @p scenario and measured by @p measurement, as @p options compared
/// them. @throws thorlx::Error naming the run (the parameter and value) that failed.
void validateCrashTest(compare::CrashTestComparison& compared, const Scenario& scenario,
                       const compare::MeasurementSet& measurement, const ChannelTable& table,
                       const compare::CompareOptions& options, const ValidationOptions& v);

/// A parameter's value in a run of @p scenario: its override there, else the model file's.
double nominalValue(const Scenario& scenario, const ModelDescription& model, const std::string& path);

/// The scenario at a finer accuracy, for u_num: its accuracy divided by @p refinement
/// (> 1), a fixed step halved; @p what (when given) says which, e.g. "accuracy 1e-06 (the
/// scenario's 1e-05)". @throws thorlx::Error for a refinement <= 1.
Scenario finerScenario(const Scenario& scenario, double refinement, std::string* what = nullptr);

/// @p n draws of the parameters' deviations from their nominal values (SI, n x p) from
/// N(0, diag(sigma) R diag(sigma)): a Latin hypercube in the standard normal space (one
/// draw in each of n equally probable strata per parameter, the strata's order shuffled),
/// correlated by a factor of R from its eigen decomposition (a rank-deficient R too).
std::vector<std::vector<double>> parameterDraws(const InputUncertainty& u, int n, std::uint64_t seed);

/// The standard deviation of a quantity from its half differences d_i = (q(+sigma_i) -
/// q(-sigma_i)) / 2: sqrt(d^T R d), R the correlation (identity when empty).
double linearizedSd(const std::vector<double>& half_differences, const InputUncertainty& u);

/// The standard normal quantile (Acklam's rational approximation refined by one Halley
/// step: relative error below 1e-15); p in (0, 1).
double normalQuantile(double p);

}  // namespace thorlx::validate
