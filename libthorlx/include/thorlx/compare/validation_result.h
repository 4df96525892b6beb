#pragma once
/// @file validation_result.h
/// The ASME V&V 20-2009 comparison of one channel, one criterion and one test: the
/// comparison error E = S - D (simulation minus data) against the validation
/// uncertainty u_val = sqrt(u_num^2 + u_input^2 + u_D^2). Plain data; computed by
/// validate/validation.h, written by comparison_json.h and the report.
///
/// u_num, the solver's: |S - S_fine|, S_fine the same run at a tenth of the accuracy (a
///   fixed step halved). The finer run's own error is an order smaller, so the difference
///   is the nominal run's error (Richardson, to first order).
/// u_input, the inputs': the parameters' covariance C propagated to the curve, J C J^T,
///   J the sensitivities by central differences at +-1 standard deviation (linearized);
///   and, with samples, the standard deviation of the curves of parameters drawn from
///   N(p, C) by a Latin hypercube (sampled). Where the two differ by more than 25 % of
///   the larger the response is not linear over the inputs' spread: a warning.
/// u_D, the data's: the measured channel's noise as the diagnosis reads it (the spectral
///   floor of the residual; the pre-event scatter where it is larger: hum, drift; the
///   repeats' scatter / sqrt(n) where the test was repeated).
/// Verdict: within the uncertainty when the root mean square of E / u_val over the
/// channel's samples is at most k (2: about 95 % coverage); else a model-form error of
/// about E.

#include <cmath>
#include <string>
#include <vector>

namespace thorlx::compare {

enum class ValidationVerdict {
    kNotAssessed,         ///< no uncertainty computed (or the channel could not be)
    kWithinUncertainty,   ///< |E| within k u_val: validated to that level
    kModelFormError,      ///< |E| beyond k u_val: a model-form error of about E, worth a diagnosis
};
/// "not assessed", "within uncertainty", "model-form error".
const char* toString(ValidationVerdict v);

/// One channel, on the comparison's common base (ChannelComparison::t0, dt).
struct ChannelValidation {
    ValidationVerdict verdict = ValidationVerdict::kNotAssessed;
    std::vector<double> u_num, u_input, u_data, u_val;  ///< standard uncertainties per sample, SI
    std::vector<double> u_input_sampled;  ///< the sampled propagation's (empty without samples)
    double error_rms = 0;                 ///< rms of E = S - D
    double u_num_rms = 0, u_input_rms = 0, u_data_rms = 0, u_val_rms = 0;
    double u_input_sampled_rms = NAN;
    double normalized_rms = 0;            ///< rms of E / u_val: the verdict's statistic
    double coverage = 0;                  ///< share of samples with |E| <= k u_val
    std::string data_method;              ///< how u_D was read: "spectrum", "pre-event", "repeats"
    std::string note;                     ///< why not assessed, or the nonlinearity warning
};

/// One criterion (a peak, the Tibia Index): E = model - test.
struct CriterionValidation {
    ValidationVerdict verdict = ValidationVerdict::kNotAssessed;
    double error = 0;
    double u_num = 0, u_input = 0, u_data = 0, u_val = 0;
    double u_input_sampled = NAN;
    std::string note;
};

/// What a test's validation rests on.
struct TestValidation {
    bool done = false;
    std::string inputs_source;             ///< where the covariance came from
    std::vector<std::string> parameters;   ///< model-file paths propagated
    std::vector<double> sigma;             ///< their standard deviations, SI
    double k = 2;                          ///< coverage factor of the verdicts
    int samples = 0;                       ///< sampled propagation's draws (0: linearized only)
    int simulations = 0;                   ///< runs made for the uncertainty
    std::string numerical;                 ///< the finer run: e.g. "accuracy 1e-06 (the scenario's 1e-05)"
    double wall_s = 0;
    std::vector<std::string> warnings;
};

}  // namespace thorlx::compare
