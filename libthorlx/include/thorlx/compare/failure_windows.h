#pragma once
/// @file failure_windows.h
/// Where the simulation C leaves the ISO/TS 18571 corridors of the test T.
///
/// With M = max|T|, the inner corridor half-width is a0*M, the outer b0*M
/// (a0 = 0.05, b0 = 0.5, as the rating). A sample is outside a corridor when
/// |C - T| > its half-width (the rating's corridor score is 0 for such
/// samples beyond the outer one and below 1 beyond the inner one).
/// Runs of samples outside make windows, from the time of the first sample
/// outside to the time of the last. Then, per corridor:
///  1. windows separated by a gap shorter than 1 ms (next start - previous
///     end < 1 ms) are merged: one excursion that touches the corridor edge
///     in between is one failure, not several;
///  2. windows shorter than 0.5 ms (end - start < 0.5 ms) are dropped: a
///     few samples of noise across the edge are not a failure.
/// (Merging first, so a chattering excursion is judged by its whole length.)
/// Comparisons are made in samples (times / dt rounded, with a 1e-9 margin),
/// so a window exactly 0.5 ms long is kept, a gap of exactly 1 ms is not merged.
/// Each window gets the largest |C - T| in it and the event phase
/// (event_phases.h) of the sample where that largest deviation is. The result
/// holds the inner and outer windows sorted by start time (inner first at equal
/// starts).

#include <string>
#include <vector>

#include "thorlx/compare/comparison.h"

namespace thorlx::compare {

struct FailureWindowOptions {
    double a0 = 0.05;             ///< inner half-width, fraction of max|T|
    double b0 = 0.5;              ///< outer half-width, fraction of max|T|
    double merge_gap_s = 1e-3;    ///< windows closer than this are merged
    double min_length_s = 0.5e-3; ///< windows shorter than this are dropped
};

/// The windows of one corridor of half-width @p half_width (named @p corridor).
/// @p phases has one entry per sample (or is empty: phases are then Loading).
/// @throws thorlx::Error if the curve lengths differ or dt <= 0.
std::vector<FailureWindow> corridorWindows(const std::vector<double>& test, const std::vector<double>& sim,
                                           double t0, double dt, double half_width, Corridor corridor,
                                           const std::vector<EventPhase>& phases,
                                           const FailureWindowOptions& options = {});

/// The inner and outer windows (see the file comment), sorted by start.
std::vector<FailureWindow> failureWindows(const std::vector<double>& test, const std::vector<double>& sim,
                                          double t0, double dt, const std::vector<EventPhase>& phases,
                                          const FailureWindowOptions& options = {});

}  // namespace thorlx::compare
