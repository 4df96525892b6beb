#pragma once
/// @file comparison.h
/// The result of comparing simulated channels with measured ones: per channel
/// the processed curves, every score, where the simulation leaves the ISO/TS
/// 18571 corridors and in which phase of the event, what kind of error it is;
/// per test and over all tests, weighted totals. This is the data the terminal
/// table, the JSON file and the HTML report are made from.

#include <string>
#include <utility>
#include <vector>

#include "thorlx/compare/data_quality.h"
#include "thorlx/compare/injury_criteria.h"
#include "thorlx/compare/repeats.h"
#include "thorlx/compare/validation_result.h"

#include "thorlx/signal/iso18571.h"
#include "thorlx/signal/resample.h"
#include "thorlx/signal/metrics.h"

namespace thorlx::compare {

/// The phase of the event a sample belongs to, found from the signals.
enum class EventPhase { PreImpact, Loading, Peak, Unloading, Rebound };
const char* toString(EventPhase p);

/// The ISO/TS 18571 corridors around the test curve T: inner |C - T| <= a0 max|T|,
/// outer |C - T| <= b0 max|T| (a0 < b0).
enum class Corridor { Inner, Outer };
const char* toString(Corridor c);

/// A stretch of time where the simulation is outside a corridor of the test curve.
struct FailureWindow {
    Corridor corridor = Corridor::Inner;  ///< the corridor the simulation leaves
    double t_start = 0;     ///< s
    double t_end = 0;       ///< s
    EventPhase phase = EventPhase::Loading;  ///< the phase the window's largest deviation falls in
    double max_deviation = 0;  ///< max |C - T| in the window, in the channel's unit
};

/// Which sub-score costs the channel most.
enum class ErrorKind { None, Magnitude, Phase, Shape };
const char* toString(ErrorKind k);

/// The residual (simulation - measurement) of a channel against a state of the
/// model, for residual-against-state plots (hysteresis opens a loop, friction
/// steps at velocity reversal, a stiffness error tilts a line).
struct StateResidual {
    std::string state_quantity;   ///< e.g. "ankle_dorsi.angle"
    std::string state_unit;
    std::vector<double> state;    ///< the model's state on the common time base
    std::vector<double> residual; ///< simulation - measurement, channel unit
};

struct ChannelComparison {
    std::string iso_code;         ///< the measured channel's code (as written by the test)
    std::string name, unit, quantity;
    std::string sim_code;         ///< the simulation channel it was matched with
    std::string measured_file;    ///< the file the measured channel was read from
    bool negated = false;         ///< the mapping file flipped the measurement's sign ("-" prefix)
    int test_prefiltered_cfc = 0; ///< class the measured code says the data already have (0: raw)
    bool test_filtered = false;   ///< whether the measurement was filtered here (false: already filtered)
    int cfc = 0;                  ///< the class both curves were filtered with (0: none)
    /// The measurement was zeroed by its pre-event mean, so the simulated curve is
    /// referenced to its own first sample (the leg at rest) before filtering (data_quality.h).
    bool sim_referenced = false;
    /// The measurement began this long (s) before its time zero, so the simulated curve was
    /// extended at rest that long before it was filtered (processing.h filterOnOwnBase); 0: not.
    double sim_rest_before = 0;
    /// A zeroed measurement: the standard deviation of its processed curve before the
    /// lab's time zero (SI; its noise there, hum and drift included); -1 otherwise.
    double pre_event_sigma = -1;
    /// The measurement is the mean of repeats: its uncertainty, scatter / sqrt(n) (SI; -1 otherwise).
    double repeat_sigma = -1;
    /// The transducer's stated standard uncertainty (measurement_set.h): fraction of the
    /// reading, absolute SI value; -1 when not stated. Part of the validation's u_D.
    double accuracy_fraction = -1, accuracy = -1;
    double weight = 1;            ///< the channel's weight in its test's total
    double t0 = 0, dt = 1e-4;     ///< the common time base
    /// A measurement coarser than the base: the lab's instants the simulation was read
    /// at before both were interpolated onto the base (processing.h); n = 0 otherwise.
    signal::TimeBase lab{0, 0, 0};
    std::vector<double> test, sim;  ///< processed (resampled, filtered, SI, J211) curves
    std::vector<double> inner_half_width, outer_half_width;  ///< ISO 18571 corridor half-widths (constant)
    signal::Iso18571Result iso;
    signal::CoraResult cora;
    double peak_error = 0;        ///< relative
    double time_of_peak_error = 0;  ///< s, + when the simulation is late
    double nrmse = 0;
    std::vector<FailureWindow> windows;  ///< inner and outer, by start time (failure_windows.h)
    ErrorKind error_kind = ErrorKind::None;  ///< error_kind.h
    std::vector<EventPhase> phases;  ///< per sample, from the test curve (event_phases.h)
    std::vector<StateResidual> residuals;
    /// Other simulations of the same channel on the same time base (t0, dt and
    /// length of `sim`), drawn for comparison: (label, curve), e.g.
    /// {"before calibration", curve}. Not rated.
    std::vector<std::pair<std::string, std::vector<double>>> sim_references;
    /// V&V 20: E = sim - test against u_val per sample (validate/validation.h); not assessed by default.
    ChannelValidation validation;
};

/// A run's energy ledger (thorlx/energy.h) as the run wrote it: the five
/// channels 11ENRG00{KI,ST,DI,EW,ER}THEN00 on the simulation's own time base.
struct EnergyCurves {
    double t0 = 0;  ///< s, simulation clock
    double dt = 0;  ///< s
    std::vector<double> kinetic, stored, dissipated, external_work, balance_error;  ///< J
    bool empty() const { return kinetic.empty(); }
};

struct CrashTestComparison {
    std::string test;             ///< scenario name
    /// The injury criteria and peaks, measurement and model (injury_criteria.h);
    /// empty when the comparison was not rated (CompareOptions::rate false).
    std::vector<CriterionComparison> criteria;
    double weight = 1;            ///< the test's weight in the overall total
    std::vector<ChannelComparison> channels;
    double iso_total = 0;         ///< weighted mean of the channels' ISO 18571 overall rating
    double cora_total = 0;
    std::vector<std::string> missing_channels;  ///< measured codes the simulation lacks (reported, not rated)
    /// Matched channels that could not be rated, "code: reason" (e.g. a
    /// measured curve that is zero everywhere: its corridors would be empty).
    std::vector<std::string> unrated_channels;
    /// Every matched measured channel's data quality (declared status, pre-event
    /// offset and noise, spikes, clipping; data_quality.h), in the measurement's order.
    std::vector<ChannelQuality> data_quality;
    /// The repeats the measurement is the mean of, their alignment and scatter (repeats.h);
    /// one folder when the test was not repeated (set by the caller of compareCrashTest).
    Repeats repeats;
    std::string measurement;      ///< the measurement set's data file (.mme or channels.csv)
    std::string simulation;       ///< the scenario file or run folder compared with
    /// Time zero: the measurement's time t is compared at t - time_shift.
    std::string time_zero_method; ///< "user" (--t0) or "onset"
    std::string onset_channel;    ///< measured code whose onset aligned the curves ("onset" only)
    double test_onset = 0;        ///< s, in the measurement's own clock ("onset" only)
    double sim_onset = 0;         ///< s ("onset" only)
    double time_shift = 0;        ///< s
    /// The simulation's energy ledger, for the report's energy-balance plot;
    /// empty when the run has no energy channels or the comparison was not rated.
    EnergyCurves energy;
    /// What the channels' and criteria's validation uncertainty rests on (done false: none computed).
    TestValidation validation;
};

struct Comparison {
    std::vector<CrashTestComparison> tests;
    double iso_total = 0;         ///< weighted mean over tests
    double cora_total = 0;
    /// Every channel of every test, worst ISO rating first: (test index, channel index).
    std::vector<std::pair<int, int>> ranking;
    /// One point of a calibration's iterations, or of a diagnosis's steps
    /// (the base, then each accepted effect).
    struct ProgressPoint {
        int step = 0;             ///< iteration number or step index
        std::string label;        ///< e.g. "iteration 3" (may be empty)
        double cost = 0;          ///< the objective at this point
        double iso_total = 0;     ///< the overall ISO/TS 18571 total at this point
        double elapsed_s = 0;     ///< wall time since the start, s
    };
    /// How the result was reached, in order (empty: not shown).
    std::vector<ProgressPoint> progress;
};

}  // namespace thorlx::compare
