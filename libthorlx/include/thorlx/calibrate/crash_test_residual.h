#pragma once
/// @file crash_test_residual.h
/// One measured crash test as a calibration residual block: run the scenario with
/// the trial parameters, process both sides exactly as thorlx-compare does
/// (SAE J211 filtering, the common 10 kHz base), and stack
///     r = w (simulation - measurement) / max|measurement|
/// over the channels the two have in common (w: the user's channel weight,
/// default 1; dividing by the measured peak is the default normalisation, floored
/// at 5 % of the largest peak among the test's channels of the same unit so that
/// a channel that is only noise in this test does not dominate).
///
/// The baseline run (start values) fixes everything the residual's shape
/// depends on: the channel list, time zero (onset found once, then held), the
/// common base and the normalisation, so the residual is a smooth function of
/// the parameters. The simulation runs with a fixed step (SolverOptions) for
/// the same reason.
///
/// Prepared once, evaluated many times: the measured side (matching, filtering,
/// time shift, resampling to the common base) is processed at the baseline and
/// kept; an evaluation runs the leg recording only the residual's channels and
/// processes just the simulated side, exactly as compareCrashTest does (the residual
/// is bit for bit the one of a full comparison: tests/calibrate/calibrator_test.cpp).
/// The leg itself is built anew per evaluation from the parsed model: 0.2-0.3 ms
/// against a 120 ms run of 10-25 ms (docs/model.md#speed), and a fresh build is
/// the one way every parameter (masses, curves, a zero strength that removes an
/// element) is exactly what a model file with those values gives.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "thorlx/calibrate/calibrator.h"
#include "thorlx/channel_table.h"
#include "thorlx/compare/comparison.h"
#include "thorlx/compare/measurement_set.h"
#include "thorlx/model_description.h"
#include "thorlx/scenario.h"
#include "thorlx/signal/resample.h"
#include "thorlx/simulation.h"

namespace thorlx::calibrate {

struct CrashTestResidualOptions {
    /// The solver inside the loop: fixed step, so the residual is smooth.
    SolverOptions solver{"rk3", 1e-6, 1e-4, 0};
    /// Channel weights by ISO code (the last character, the filter class, is ignored).
    std::map<std::string, double> channel_weights;
};

class CrashTestResidual : public ResidualBlock {
public:
    /// Runs the baseline. Throws thorlx::Error if the test has no channel in
    /// common with the simulation, or the baseline run fails.
    CrashTestResidual(const ModelDescription& model, Scenario scenario, compare::MeasurementSet measurement,
                 std::vector<CalibrationParameter> params, const ChannelTable& table,
                 const CrashTestResidualOptions& options = {});

    std::string name() const override { return scenario_.name; }
    const Scenario& scenario() const { return scenario_; }
    const std::vector<CalibrationParameter>& parameters() const { return params_; }
    int size() const override { return size_; }
    bool evaluate(const std::vector<double>& values_si, double* residuals) const override;
    std::vector<std::pair<int, int>> channelSegments() const override;

    /// The same test (same channels, time zero, weights: residuals comparable
    /// entry by entry) with another parameter list and scenario (e.g. a candidate
    /// effect switched on). No baseline run.
    std::unique_ptr<CrashTestResidual> withParameters(std::vector<CalibrationParameter> params, Scenario scenario) const;

    /// The full comparison (ratings, windows, residuals) at these values.
    compare::CrashTestComparison compareAt(const std::vector<double>& values_si) const;
    const compare::CrashTestComparison& baseline() const { return baseline_; }
    /// Codes of the channels in the residual, in order.
    const std::vector<std::string>& channels() const { return codes_; }

    /// One channel's place in the residual and how it was sampled and filtered:
    /// what reading its noise (thorlx/diagnose/noise_floor.h) needs.
    struct ChannelLayout {
        std::string code;       ///< measured ISO code
        int offset = 0, length = 0;
        signal::TimeBase base;  ///< the common base (time zero held from the baseline)
        int cfc = 0;            ///< the class both curves were filtered with (0: none)
        double weight = 0;      ///< residual = weight (simulation - measurement)
        /// A measurement coarser than the base: its own instants (n = 0 otherwise); the
        /// residual between them is interpolated and carries no noise of its own.
        signal::TimeBase lab{0, 0, 0};
        /// The noise the measurement shows before its time zero, in residual units (weight
        /// times the processed curve's standard deviation there); -1 where there is none.
        double pre_event_sigma = -1;
        /// The measurement is the mean of repeats: its uncertainty (scatter / sqrt(n)) in
        /// residual units; -1 otherwise.
        double repeat_sigma = -1;
    };
    std::vector<ChannelLayout> channelLayout() const;

    /// The residual as a full comparison gives it (compareCrashTest on both sides, nothing
    /// kept from the baseline but time zero): what evaluate() must equal bit for bit.
    bool evaluateByFullComparison(const std::vector<double>& values_si, double* residuals) const;

    /// Halves the fixed step of this block's solver (and of the blocks made from it) until
    /// a run at half of it changes the residual at these values by at most `tolerance` of
    /// the channels' peaks (residual units), at most `max_halvings` times: for a model whose
    /// own dynamics the default 0.1 ms RK3 step cannot follow (a knee fixture that turns:
    /// foot Ax 420 times its peak off in Heel 1, and only 9.4e-3 of the impact energy
    /// unbalanced, so the energy check does not see it). Returns the step. Throws as
    /// evaluate() fails.
    double settleStep(const std::vector<double>& values_si, double tolerance = 1e-3, int max_halvings = 3);

    /// The test simulated at these values, recording only these channels (simulation
    /// codes; all when empty), on the simulation's own clock. Throws when it fails.
    RunResult simulateAt(const std::vector<double>& values_si, const std::vector<std::string>& only_channels) const;

private:
    /// One channel of the residual: the measured side on the common base, processed once.
    struct PreparedChannel {
        std::string measured_code, sim_code;
        int cfc = 0;                 // the class the simulated curve is filtered with (0: none)
        bool referenced = false;     // the simulated curve referenced to its first sample (a zeroed measurement)
        double rest_before = 0;      // s the simulated curve is extended at rest before filtering
        signal::TimeBase base;       // the common base of the baseline comparison
        signal::TimeBase lab{0, 0, 0};  // the lab's instants the simulation is read at first (n = 0: none)
        double pre_event_sigma = -1;    // SI, the processed measurement before time zero (-1: none)
        double repeat_sigma = -1;       // SI, the mean of repeats' uncertainty (-1: one record)
        std::vector<double> test;    // measured values on it
        double weight = 0;           // w / max|measurement|
        int offset = 0;              // into the residual vector
    };
    CrashTestResidual(const CrashTestResidual& layout, std::vector<CalibrationParameter> params, Scenario scenario);
    compare::CrashTestComparison run(const std::vector<double>& values_si, bool rate) const;
    ModelDescription model_;
    Scenario scenario_;
    compare::MeasurementSet measurement_;
    std::vector<CalibrationParameter> params_;
    const ChannelTable& table_;
    CrashTestResidualOptions options_;
    double time_shift_ = 0;
    std::vector<PreparedChannel> prepared_;
    std::vector<std::string> codes_;      // measured codes, in residual order
    std::vector<std::string> sim_codes_;  // the simulated channels they need
    int size_ = 0;
    compare::CrashTestComparison baseline_;
};

}  // namespace thorlx::calibrate
