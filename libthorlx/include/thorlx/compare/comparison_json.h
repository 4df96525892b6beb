#pragma once
/// @file comparison_json.h
/// The comparison as JSON (thorlx-compare's comparison.json): every score,
/// sub-score, failure window, the event phases as time spans, totals, the
/// ranking and the missing and unrated channels. Curves are not included
/// (they are in report.html and, with --write-processed, in CSV files).
/// Numbers are written unrounded (shortest text that reads back to the
/// identical double); a value that is not finite (an undefined correlation)
/// is written as null.
///
///     {"format": "libthorlx-comparison-1", "iso_total": .., "cora_total": ..,
///      "tests": [{"test": "ball1", "weight": 1, "iso_total": .., "cora_total": ..,
///                 "measurement": "...", "simulation": "...",
///                 "time_zero": {"method": "onset", "channel": "...", "test_onset_s": ..,
///                               "sim_onset_s": .., "shift_s": ..},
///                 "missing_channels": [...], "unrated_channels": [...],
///                 "data_quality": [{"iso_code", "file", "data_status", "excluded",
///                                   "pre_event_samples", "zeroed", "pre_event_offset",
///                                   "pre_event_noise_rms", "spike_times_s": [...],
///                                   "clipped_samples", "clip_level", "findings": [...]}],
///                 "channels": [{"iso_code", "sim_code", "name", "unit", "quantity",
///                               "measured_file", "negated", "cfc", "test_prefiltered_cfc",
///                               "test_filtered", "sim_referenced_to_rest", "weight",
///                               "time_base": {"t0_s", "dt_s", "n"},
///                               "lab_instants": {"t0_s", "dt_s", "n"} or null (a coarser
///                               measurement: the simulation read at these first),
///                               "iso18571": {"corridor", "phase", "magnitude", "slope",
///                                            "overall", "grade", "shift_samples", "shift_s",
///                                            "correlation", "magnitude_error", "slope_error",
///                                            "overlap_length"},
///                               "cora": {"corridor", "phase", "size", "progression",
///                                        "cross_correlation", "overall", "shift_samples",
///                                        "max_cross_correlation"},
///                               "peak_error", "time_of_peak_error_s", "nrmse", "error_kind",
///                               "corridor_half_width": {"inner", "outer"},
///                               "phases": [{"phase", "t_start_s", "t_end_s"}],
///                               "windows": [{"corridor", "t_start_s", "t_end_s", "phase",
///                                            "max_deviation"}],
///                               "residual_states": ["ankle_dorsi.angle", ...]}]}],
///      "ranking": [{"rank": 1, "test": "...", "iso_code": "...", "iso_overall": ..,
///                   "error_kind": "...", "test_index": 0, "channel_index": 3}]}

#include <string>

#include "thorlx/compare/comparison.h"

namespace thorlx::compare {

/// The JSON text (indented by @p indent spaces; < 0: one line).
std::string comparisonJson(const Comparison& c, int indent = 2);

/// Writes comparisonJson(c) to @p path atomically (temp + rename).
/// @throws thorlx::Error naming the path.
void writeComparisonJson(const Comparison& c, const std::string& path);

}  // namespace thorlx::compare
