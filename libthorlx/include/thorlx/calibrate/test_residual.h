#pragma once
/// @file test_residual.h
/// One measured test as a calibration residual block: run the scenario with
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

namespace thorlx::calibrate {

struct TestResidualOptions {
    /// The solver inside the loop: fixed step, so the residual is smooth.
    SolverOptions solver{"rk3", 1e-6, 1e-4, 0};
    /// Channel weights by ISO code (the last character, the filter class, is ignored).
    std::map<std::string, double> channel_weights;
};

class TestResidual : public ResidualBlock {
public:
    /// Runs the baseline. Throws thorlx::Error if the test has no channel in
    /// common with the simulation, or the baseline run fails.
    TestResidual(const ModelDescription& model, Scenario scenario, compare::MeasurementSet measurement,
                 std::vector<CalibrationParameter> params, const ChannelTable& table,
                 const TestResidualOptions& options = {});

    std::string name() const override { return scenario_.name; }
    const Scenario& scenario() const { return scenario_; }
    int size() const override { return size_; }
    bool evaluate(const std::vector<double>& values_si, double* residuals) const override;
    std::vector<std::pair<int, int>> channelSegments() const override { return segments_; }

    /// The same test (same channels, time zero, weights: residuals comparable
    /// entry by entry) with another parameter list and scenario (e.g. a candidate
    /// effect switched on). No baseline run.
    std::unique_ptr<TestResidual> withParameters(std::vector<CalibrationParameter> params, Scenario scenario) const;

    /// The full comparison (ratings, windows, residuals) at these values.
    compare::TestComparison compareAt(const std::vector<double>& values_si) const;
    const compare::TestComparison& baseline() const { return baseline_; }
    /// Codes of the channels in the residual, in order.
    const std::vector<std::string>& channels() const { return codes_; }

private:
    TestResidual(const TestResidual& layout, std::vector<CalibrationParameter> params, Scenario scenario);
    compare::TestComparison run(const std::vector<double>& values_si, bool rate) const;
    ModelDescription model_;
    Scenario scenario_;
    compare::MeasurementSet measurement_;
    std::vector<CalibrationParameter> params_;
    const ChannelTable& table_;
    TestResidualOptions options_;
    double time_shift_ = 0;
    std::vector<std::string> codes_;
    std::vector<double> weights_;   // w / max|measurement| per channel
    std::vector<std::pair<int, int>> segments_;
    int size_ = 0;
    compare::TestComparison baseline_;
};

}  // namespace thorlx::calibrate
