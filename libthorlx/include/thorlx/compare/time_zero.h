#pragma once
/// @file time_zero.h
/// Time zero of a measurement: where its clock sits against the simulation's.
///
/// Given by the user (`--t0 S`): the measurement's time S is the simulation's
/// time 0, i.e. the measurement is compared at t - S (S = 0 takes its times
/// as they are).
///
/// Otherwise from the onset of impact, found the same way in both curves of
/// one channel: the onset is the first time |x| exceeds 5 % of max |x|, both
/// read on a 5-sample running median of |x| (so one or two bad samples can be
/// neither the peak nor the onset; a monotonic rise is unchanged by it),
/// interpolated linearly between the last sample below and the first above
/// (so the alignment is not quantised to the sampling interval). The channel
/// is the measured impactor acceleration (the simulated channel's quantity
/// "impactor.acceleration"), failing that the measured force channel (unit N)
/// with the largest peak magnitude. The measurement is shifted so that the
/// two onsets coincide: shift = onset(measurement) - onset(simulation).
/// Both curves are taken after filtering to the same class (processing.h), so
/// a filtered measurement is not aligned against a raw, sharper simulation; the
/// simulation with its extension at rest where the measurement has a pre-event
/// (processing.h filterOnOwnBase), so an onset the zero-phase filter moves to
/// before t = 0 is found there in both curves, not clamped to t = 0 in one.

#include <string>
#include <vector>

#include "thorlx/compare/processing.h"

namespace thorlx::compare {

/// Fraction of the peak magnitude that marks the onset.
constexpr double kOnsetFraction = 0.05;

/// First time s x > fraction * max|x|, s the sign of x at its largest magnitude (the
/// pulse's own sign: the opposite-signed pre-ringing a zero-phase filter puts before a
/// sharp onset, 7 % of the peak for an Achilles test's impactor at CFC 60, is no onset),
/// on a 5-sample running median, interpolated between samples; t[0] if x[0] already
/// exceeds it. @throws thorlx::Error (naming @p what) if t and x
/// differ in length, are empty, or x is zero everywhere (no onset).
double onsetTime(const std::vector<double>& t, const std::vector<double>& x, double fraction = kOnsetFraction,
                 const std::string& what = "curve");

/// One matched channel as the time-zero search sees it (filtered, own times).
struct OnsetCandidate {
    std::string measured_code;
    std::string quantity;      ///< the simulated channel's quantity
    std::string unit;          ///< SI
    std::string file;          ///< the measured channel's file
    const Curve* test = nullptr;
    const Curve* sim = nullptr;
};

struct TimeZero {
    std::string method;        ///< "user" or "onset"
    std::string channel;       ///< measured code used ("onset")
    double test_onset = 0;     ///< s, measurement clock
    double sim_onset = 0;      ///< s
    double shift = 0;          ///< s: the measurement is compared at t - shift
};

/// The user's time zero.
TimeZero userTimeZero(double t0);

/// The onset rule of the file comment over the candidates.
/// @throws thorlx::Error naming @p measurement when there is neither an
///         impactor acceleration nor a force channel, or the chosen curves
///         have no onset (zero everywhere).
TimeZero onsetTimeZero(const std::vector<OnsetCandidate>& candidates, const std::string& measurement);

}  // namespace thorlx::compare
