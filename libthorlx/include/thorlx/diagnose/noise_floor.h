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
/// the record. A record that leaves fewer than kMinNoiseBins bins in the band
/// (too short, or too coarse: the band lies above its Nyquist frequency) is
/// refused, not guessed (the estimate's spread would be over 36 %). A
/// measurement coarser than the common base is read at its own instants
/// (diagnosis.cpp: channelNoiseOf): between them the residual is interpolated.
/// Such a record may have been filtered at its own rate (the bilinear J211
/// filter then has a zero at its Nyquist frequency: at 1 kHz, CFC 60 is down to
/// 1e-8 by 420 Hz) or filtered at a finer rate and decimated (no such zero:
/// 1.6e-5 at 490 Hz); whitening by the wrong one reads the floor tens of times
/// off, so both are tried and the flatter whitened spectrum decides.

#include <cstddef>
#include <string>
#include <vector>

#include "thorlx/signal/resample.h"

namespace thorlx::diagnose {

/// The fewest periodogram bins a floor is read from (the estimate's spread about 1.44 / sqrt(bins)).
constexpr std::size_t kMinNoiseBins = 16;

struct NoiseEstimate {
    double sigma = 0;        ///< standard deviation of the noise as it is in the residual (its units)
    double white_sigma = 0;  ///< standard deviation before the filter (sigma_w)
    double band_low_hz = 0, band_high_hz = 0;  ///< the band the floor was read in
    int bins = 0;            ///< periodogram bins in that band (the estimate's spread: about 1.44 / sqrt(bins))
    /// The number of independent samples the noise's sum of squares is worth: n / sum_k rho_k^2,
    /// rho the filter's autocorrelation (n for unfiltered noise). Pure noise's sum of squares S
    /// then has Var S = 2 E[S]^2 / effective_samples.
    double effective_samples = 0;
    /// The noise's shape: 1, white at the record's rate through the filter there; k > 1,
    /// filtered at k times the rate and every k-th sample kept (estimateNoise).
    int decimation = 1;
    /// The floor is the measurement's pre-event scatter (well above the white floor the
    /// spectrum shows: hum, drift), not the spectral estimate (diagnosis.cpp).
    bool from_pre_event = false;
    /// Variance of the noise at each sample, after the filter with its end padding
    /// (residual units squared); its sum is the expected sum of squares of pure noise.
    std::vector<double> variance;
    double sumOfSquares() const;
};

/// The noise in @p residual (uniform samples, period @p dt_s), which passed an
/// SAE J211 filter of class @p cfc (0: none). With @p fine_dt_s > 0 dividing dt_s
/// (a record coarser than the common base), the record may also have been filtered
/// at that finer interval and decimated: both shapes are tried and the one whose
/// whitened spectrum is flattest across the band is used (NoiseEstimate::decimation).
/// Throws thorlx::Error for fewer than 64 samples or kMinNoiseBins bins, dt_s <= 0
/// or a non-finite sample.
NoiseEstimate estimateNoise(const std::vector<double>& residual, double dt_s, int cfc, double fine_dt_s = 0);

/// Where the measurement has a quiet pre-event segment whose scatter is more than this
/// many times the spectral floor (mains hum, drift, noise that is not white), the floor is
/// that scatter: what the lab's own record shows the channel does with no load on it.
constexpr double kPreEventExcess = 1.5;

/// One channel's noise as the diagnosis's floor and the validation's u_D read it: the
/// spectral floor of @p residual on @p base (filter class @p cfc); a measurement coarser
/// than the base (@p lab, n > 0) read at its own instants, each base sample given its
/// nearest lab instant's variance; raised to @p pre_event_sigma where that exceeds
/// kPreEventExcess times the spectral floor, and to @p repeat_sigma (the mean of repeats
/// is no surer than their scatter / sqrt(n)) where that exceeds it (both -1: none).
/// @p method, when given, says which: "spectrum", "spectrum, decimated", "pre-event",
/// "repeats". Throws as estimateNoise does.
NoiseEstimate channelNoise(const std::vector<double>& residual, const signal::TimeBase& base, int cfc,
                           const signal::TimeBase& lab, double pre_event_sigma, double repeat_sigma,
                           std::string* method = nullptr);

}  // namespace thorlx::diagnose
