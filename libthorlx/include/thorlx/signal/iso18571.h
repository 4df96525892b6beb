#pragma once
/// @file iso18571.h
/// ISO/TS 18571 objective rating of a simulated curve C against a test curve T.
///
/// Both curves are on one uniform time base (10 kHz is what the standard
/// expects), same length N >= 3, finite values. All sub-scores and the overall
/// rating are in [0, 1], 1 meaning identical.
///
///  - Corridor Z (on the unshifted curves): delta_i = a0*max|T|,
///    delta_o = b0*max|T|; per sample d = |C - T|, c = 1 if d < delta_i,
///    0 if d > delta_o, else ((delta_o - d)/(delta_o - delta_i))^kz; Z = mean c.
///  - Phase EP: C is shifted against T by m = 1 .. floor(f*N) samples (f = the
///    maximum shift fraction, 0.2) in both directions, truncating to the
///    overlap; the shift with the largest Pearson correlation of the truncated
///    pair is kept. Search order: m = 0 first, then for m = 1, 2, ...: C late
///    (pair T[i] with C[i+m]) before C early (pair T[i+m] with C[i]); a later
///    candidate replaces the current best only if its correlation is larger by
///    more than 1e-12 (ties keep the earlier, smaller shift).
///    EP = 1 at m = 0, 0 for |m| >= f*N, else ((f*N - |m|)/(f*N))^kp.
///  - Magnitude EM, on the shifted (truncated) pair of length n: dynamic time
///    warping with squared local cost (C_i - T_j)^2, steps (i-1,j), (i,j-1),
///    (i-1,j-1) with unit weights, restricted to a Sakoe-Chiba band
///    |i - j| < r with r = ceil(0.1*n) (clamped to 1..n); at equal accumulated
///    cost the predecessor is chosen in the order (i-1,j), (i,j-1), (i-1,j-1)
///    (i indexes C, j indexes T). Over the warping path,
///    e = sum|C_w - T_w| / sum|T_w|; EM = 1 if e = 0, 0 if e > eps_m, else
///    ((eps_m - e)/eps_m)^km.
///  - Slope ES, on the shifted pair: derivatives by central differences
///    (one-sided first differences at the two ends), each smoothed by a centred
///    moving average of 2h+1 points with h = min(4, i, n-1-i) (9 points inside,
///    1, 3, 5, 7 points at the four samples nearest each end);
///    e = sum|C' - T'| / sum|T'|; ES = clamp((eps_s - e)/eps_s, 0, 1).
///    (The sampling interval cancels in e, so none is needed.)
///  - Overall R = w_z*Z + w_p*EP + w_m*EM + w_s*ES (0.4, 0.2, 0.2, 0.2).
///
/// Reference implementation followed (for the shifted pair, the band
/// convention, the tie orders and the slope end windows): the public
/// repository github.com/yeonsoo-p/ISO18571 -- its dtwalign-based Python
/// rating (rating_original.py) and its C++ scorer (src/iso18571/
/// scorer_impl.hpp), which that repository credits to the TU Graz / OpenVT
/// "Objective Rating Metric ISO18571" work and documents as reproducing the
/// standard's Annex scores to 0.001. This implementation agrees with that
/// Python rating to about 1e-10 on the cases in tests/signal/iso18571_test.cpp.
/// ISO/TS 18571's "band radius ceil(0.1 n)" is read, as there, as
/// |i - j| < ceil(0.1 n).
///
/// Degenerate inputs (the standard is silent; choices here): max|T| = 0 gives
/// Z = fraction of samples with C == T; an undefined correlation (a constant
/// curve over the compared part) never wins the shift search, and if it is
/// undefined at zero shift the zero shift is kept (as numpy's NaN does in the
/// reference); sum|T_w| = 0 (or sum|T'| = 0) gives EM (ES) = 1 if the numerator
/// is 0 too, else 0.

#include <cstddef>
#include <vector>

namespace thorlx::signal {

/// Parameters of the rating; the defaults are those of ISO/TS 18571.
struct Iso18571Options {
    double a0 = 0.05;                 ///< inner corridor half width, fraction of max|T|
    double b0 = 0.5;                  ///< outer corridor half width, fraction of max|T| (> a0)
    double kz = 2.0;                  ///< corridor exponent (> 0)
    double kp = 1.0;                  ///< phase exponent (> 0)
    double km = 1.0;                  ///< magnitude exponent (> 0)
    double eps_m = 0.5;               ///< magnitude error at which EM reaches 0 (> 0)
    double eps_s = 2.0;               ///< slope error at which ES reaches 0 (> 0)
    double max_shift_fraction = 0.2;  ///< largest phase shift searched, fraction of N, in (0, 1)
    double dtw_band_fraction = 0.1;   ///< Sakoe-Chiba band, fraction of the shifted length, in (0, 1]
    double w_corridor = 0.4;          ///< weight of Z   (weights >= 0, summing to 1)
    double w_phase = 0.2;             ///< weight of EP
    double w_magnitude = 0.2;         ///< weight of EM
    double w_slope = 0.2;             ///< weight of ES
};

/// The shift found by the phase search.
struct Iso18571Alignment {
    /// Signed shift in samples. Positive: the simulation is late, the pair
    /// compared is T[i] with C[i + shift]; negative: the simulation is early,
    /// the pair is T[i - shift] with C[i]. Seconds: shift * dt.
    long shift = 0;
    double correlation = 0.0;    ///< Pearson correlation of the chosen pair (NaN if undefined)
    std::size_t test_start = 0;  ///< first index of T in the pair
    std::size_t sim_start = 0;   ///< first index of C in the pair
    std::size_t length = 0;      ///< length n of the pair (N - |shift|)
};

/// All sub-scores of one rating.
struct Iso18571Result {
    double corridor = 0.0;         ///< Z
    double phase = 0.0;            ///< EP
    double magnitude = 0.0;        ///< EM
    double slope = 0.0;            ///< ES
    double overall = 0.0;          ///< R
    long shift_samples = 0;        ///< chosen shift (sign convention of Iso18571Alignment::shift)
    double correlation = 0.0;      ///< Pearson correlation at the chosen shift
    double magnitude_error = 0.0;  ///< e of the magnitude score
    double slope_error = 0.0;      ///< e of the slope score
    std::size_t overlap_length = 0;  ///< length n of the shifted pair
};

/// The full rating of simulation @p sim against test @p test.
/// @throws thorlx::Error if the lengths differ, N < 3, a sample is not finite
///         (curve and index named), or an option is out of range (named).
Iso18571Result rateIso18571(const std::vector<double>& test, const std::vector<double>& sim,
                            const Iso18571Options& options = {});

/// The Pearson correlation of two curves of one length (the unshifted pair the phase
/// search starts from); NaN when a variance is zero or the lengths differ.
double pearsonCorrelation(const std::vector<double>& a, const std::vector<double>& b);

/// Checks @p options. @throws thorlx::Error naming the first bad field.
void checkIso18571Options(const Iso18571Options& options);

/// Corridor score Z of the unshifted curves (same checks as rateIso18571).
double iso18571Corridor(const std::vector<double>& test, const std::vector<double>& sim,
                        const Iso18571Options& options = {});

/// The phase search (same checks as rateIso18571).
Iso18571Alignment iso18571Alignment(const std::vector<double>& test, const std::vector<double>& sim,
                                    const Iso18571Options& options = {});

/// Phase score EP for a shift of @p shift samples in curves of @p n samples.
double iso18571PhaseScore(long shift, std::size_t n, const Iso18571Options& options = {});

/// Magnitude error e of an already aligned pair (same length >= 1, finite):
/// the DTW described in the file comment with band fraction @p band_fraction.
double iso18571MagnitudeError(const std::vector<double>& test, const std::vector<double>& sim,
                              double band_fraction = 0.1);

/// Slope error e of an already aligned pair (same length >= 2, finite).
double iso18571SlopeError(const std::vector<double>& test, const std::vector<double>& sim);

/// The smoothed derivative used by the slope score, in units of x per sample
/// (divide by dt for x per second): central differences, one-sided at the
/// ends, then the 9-point centred moving average with shorter symmetric
/// windows at the ends. @p x needs >= 2 samples.
std::vector<double> iso18571SmoothedSlope(const std::vector<double>& x);

/// Grade commonly quoted for an overall rating (unconfirmed in the standard's
/// public summaries): "excellent" (R > 0.94), "good" (R > 0.80),
/// "fair" (R > 0.58), else "poor".
const char* iso18571Grade(double overall);

}  // namespace thorlx::signal
