#pragma once
/// @file cfc_filter.h
/// SAE J211-1 channel frequency class (CFC) filter: the standard crash-data
/// low-pass filter.
///
/// A two-pole Butterworth low-pass section is run forward over the signal and
/// then backward over the reversed output, so the result has zero phase and
/// four poles in all (the magnitude response is that of one pass, squared).
/// With T the sample period (s):
///
///     wd = 2*pi * CFC * 2.0775                      (rad/s)
///     wa = tan(wd * T / 2)
///     a0 = wa^2 / (1 + sqrt(2)*wa + wa^2),  a1 = 2*a0,  a2 = a0
///     b1 = -2*(wa^2 - 1) / (1 + sqrt(2)*wa + wa^2)
///     b2 = (-1 + sqrt(2)*wa - wa^2) / (1 + sqrt(2)*wa + wa^2)
///     y[i] = a0*x[i] + a1*x[i-1] + a2*x[i-2] + b1*y[i-1] + b2*y[i-2]
///
/// The -3 dB point of the complete (forward + backward) filter is close to
/// 1.667 * CFC Hz (e.g. about 100 Hz for CFC 60, 300 Hz for CFC 180); the DC
/// gain is exactly 1.
///
/// End handling (the standard asks for at least 10 ms of data beyond the
/// region of interest; implementations differ): this implementation pads each
/// end with P samples mirrored about the end value (an odd, "point"
/// reflection), with
///
///     P = min(N - 1, max(ceil(0.010 s / T), ceil(10 * tau / T))),
///     tau = sqrt(2) / (2*pi * 2.0775 * CFC)
///
/// i.e. at least 10 ms and at least ten time constants tau of the poles'
/// envelope (18 ms for CFC 60, so the start-up transient has decayed to
/// e^-10 by the first real sample; 10 ms governs from about CFC 108 up):
///
///     before x[0]:    x[-k]      = 2*x[0]   - x[k]          k = 1..P
///     after x[N-1]:   x[N-1+k]   = 2*x[N-1] - x[N-1-k]      k = 1..P
///
/// which continues the local level and slope through each end (a straight line
/// is extended as the same straight line). Each pass starts from the filter's
/// steady state for its first input sample (as if that value had been present
/// for ever), so a constant signal is returned unchanged. The padding is
/// removed from the result, which has the length of the input.

#include <cstddef>
#include <vector>

namespace thorlx {
struct ChannelSet;
}

namespace thorlx::signal {

/// Coefficients of one two-pole pass (see the file comment for the formulas).
struct CfcCoefficients {
    double a0 = 0.0;
    double a1 = 0.0;
    double a2 = 0.0;
    double b1 = 0.0;
    double b2 = 0.0;
};

/// The SAE J211-1 coefficients for sample period @p dt_s (s) and class @p cfc
/// (any positive value; the standard classes are 60, 180, 600, 1000).
/// @throws thorlx::Error if dt_s <= 0, cfc <= 0 (or either is not finite), or
///         the design frequency 2.0775*CFC is not below the Nyquist frequency
///         1/(2*dt_s), where the bilinear pre-warping breaks down.
CfcCoefficients cfcCoefficients(double dt_s, double cfc);

/// Whether class @p cfc can filter samples @p dt_s apart: its design frequency
/// 2.0775*CFC below the Nyquist frequency (what cfcCoefficients requires).
bool cfcSupported(double dt_s, double cfc);

/// Number P of mirrored samples added at each end of an @p n sample signal
/// with period @p dt_s filtered at class @p cfc (formula in the file comment;
/// 0 for n <= 1).
/// @throws thorlx::Error for dt_s <= 0 or cfc <= 0.
std::size_t cfcPadLength(std::size_t n, double dt_s, double cfc);

/// Filters @p x (uniformly sampled with period @p dt_s seconds) with SAE J211-1
/// class @p cfc, zero phase, mirror padding as described in the file comment.
/// Units of the output are those of the input. An empty input gives an empty
/// output.
/// @throws thorlx::Error for dt_s <= 0, cfc <= 0, a CFC at or above the Nyquist
///         limit (see cfcCoefficients), or a non-finite sample (the message
///         names the first such sample index and its value).
std::vector<double> filterCfc(const std::vector<double>& x, double dt_s, double cfc);

/// Filters, in place, every channel of @p set whose `cfc` member is not 0 with
/// that class, using the set's sampling interval. Channels with cfc == 0 are
/// left as they are.
/// @throws thorlx::Error as filterCfc (a negative cfc included); the message
///         names the channel.
void filterChannelSet(ChannelSet& set);

/// The ISO/TS 13499 filter-class letter of a channel filtered at `cfc` (the code's
/// last character): '0' unfiltered, D 60, C 180, B 600, A 1000.
/// @throws thorlx::Error for any other class.
char cfcClassLetter(double cfc);

}  // namespace thorlx::signal
