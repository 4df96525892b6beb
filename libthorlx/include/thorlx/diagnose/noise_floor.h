#pragma once
/// @file noise_floor.h
/// The noise of a residual, measured from the residual itself: what a model
/// error cannot be told apart from, so that "noise" is said only of a residual
/// at this floor (docs/diagnose.md, "The noise floor").
///
/// Method (a whitened spectral floor): sensor noise is taken as white before
/// the SAE J211 filter the data passed (its class is in the ISO code), so its
/// spectrum after the filter is sigma_w^2 G(f), G = |H(f)|^2 of that filter
/// (computed from the library's own filter's impulse response). A model error
/// is a response of the leg's dynamics and of the same filter; its spectrum
/// falls steeply above the dynamics' band. The periodogram P(f) of the
/// detrended, Hann-windowed residual, divided by G(f), is therefore flat at
/// sigma_w^2 in the upper band (from twice the filter's corner to where G is
/// 1e-8, or fs/8..fs/2 unfiltered) and lies above it where a model error
/// remains. The median of P/G over that band, divided by ln 2 (the median of
/// an exponential variable is ln 2 times its mean), estimates sigma_w^2; the
/// noise's standard deviation after the filter is sigma_w sqrt(sum h_n^2).
/// An error with much power in the upper band (a step, a kink at speed) raises
/// the estimate: the floor is then conservative, never lower than the noise.
///
/// The noise is not stationary at the ends of a record: J211's end padding
/// (mirrored about the end value) carries the end samples' unfiltered noise
/// into the first and last few milliseconds, several times the interior's. The
/// floor therefore uses the variance each sample's noise has after the filter
/// as applied (filterCfc with its padding, a linear map A on the record:
/// var_i = sigma_w^2 sum_j A_ij^2), so that the floor is the cost noise alone
/// leaves, ends included.
/// Assumptions written down: noise white before the filter, stationary over
/// the record; a lab with pre-event samples or repeated tests can measure it
/// there instead (noise_sigma in the diagnosis options overrides the estimate).

#include <cstddef>
#include <vector>

namespace thorlx::diagnose {

struct NoiseEstimate {
    double sigma = 0;        ///< standard deviation of the noise as it is in the residual (its units)
    double white_sigma = 0;  ///< standard deviation before the filter (sigma_w)
    double band_low_hz = 0, band_high_hz = 0;  ///< the band the floor was read in
    int bins = 0;            ///< periodogram bins in that band (the estimate's spread: about 1.44 / sqrt(bins))
    /// The number of independent samples the noise's sum of squares is worth: n / sum_k rho_k^2,
    /// rho the filter's autocorrelation (n for unfiltered noise). Pure noise's sum of squares S
    /// then has Var S = 2 E[S]^2 / effective_samples.
    double effective_samples = 0;
    /// Variance of the noise at each sample, after the filter with its end padding
    /// (residual units squared); its sum is the expected sum of squares of pure noise.
    std::vector<double> variance;
    double sumOfSquares() const;
};

/// The noise in @p residual (uniform samples, period @p dt_s), which passed an
/// SAE J211 filter of class @p cfc (0: none). Throws thorlx::Error for fewer
/// than 64 samples, dt_s <= 0 or a non-finite sample.
NoiseEstimate estimateNoise(const std::vector<double>& residual, double dt_s, int cfc);

}  // namespace thorlx::diagnose
