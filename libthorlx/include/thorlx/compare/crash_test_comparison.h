#pragma once
/// @file crash_test_comparison.h
/// Comparing one crash test: a measurement set against a simulation of the same
/// test. The steps, each in its own header:
///   1. match channels by ISO code (channel_matching.h); measured channels
///      the simulation lacks go to missing_channels;
///   2. choose the filter class and filter each curve on its own base
///      (processing.h);
///   3. find time zero (time_zero.h: --t0, else the onset of impact);
///   4. resample both onto the common 10 kHz base of their overlap;
///   5. rate (channel_rating.h), and the residuals against the model's
///      state (residuals.h).
/// Channels that cannot be rated (unratableReason) go to unrated_channels.
/// Weights and totals are left to totals.h (weight 1, totals 0 here).

#include <optional>
#include <string>

#include "thorlx/compare/channel_rating.h"
#include "thorlx/compare/comparison.h"
#include "thorlx/compare/measurement_set.h"
#include "thorlx/compare/simulation_data.h"

namespace thorlx::compare {

struct CompareOptions {
    std::optional<double> t0;   ///< --t0: the measurement's time that is the simulation's 0 (else: onset)
    std::optional<int> cfc;     ///< --cfc: one class for every channel (0: no filtering)
    double dt = 1e-4;           ///< the common base's interval, s (10 kHz)
    RatingOptions rating;
    /// false: stop after processing (curves on the common base, no ratings,
    /// windows or residuals): what a calibration's inner loop needs.
    bool rate = true;
    /// With rate false: the injury criteria all the same (a validation's variant runs).
    bool criteria = false;
};

/// @throws thorlx::Error (file, channel, line) for a measurement none of whose
///         channels matches the simulation, and as the steps above do.
CrashTestComparison compareCrashTest(const MeasurementSet& measurement, const SimulationData& sim,
                           const CompareOptions& options = {});

}  // namespace thorlx::compare
