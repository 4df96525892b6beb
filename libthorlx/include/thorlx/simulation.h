#pragma once
/// @file simulation.h
/// Running a leg: integrate, sample every channel of the table at the output
/// rate, and account for energy. The result says whether the run completed;
/// an integrator failure is reported, never passed off as a result.

#include <functional>
#include <string>
#include <vector>

#include "thorlx/channel_set.h"
#include "thorlx/channel_table.h"
#include "thorlx/leg.h"
#include "thorlx/scenario.h"
#include "thorlx/solver_options.h"

namespace thorlx {

namespace stream {
class ChannelPublisher;
}

struct RunProgress {
    double time = 0;      ///< simulated time reached, s
    double duration = 0;  ///< s
    long steps = 0;
};

/// The highest output rate a run or an embedded leg records at, Hz: SAE J211 channels
/// are sampled at up to about 100 kHz; far beyond it a short advance means millions of
/// samples (work, not information).
inline constexpr double kMaxOutputRate = 1e6;

struct RunOptions {
    double duration = 0.120;     ///< s
    double output_rate = 10000;  ///< Hz
    SolverOptions solver;
    /// Called about every 1 % of the run (and at the end); may be empty.
    std::function<void(const RunProgress&)> progress;
    /// Live stream of the channels (thorlx/stream/channel_publisher.h): beginRun,
    /// a frame every publish_every-th output sample, endRun. Not owned; null: no stream.
    stream::ChannelPublisher* publisher = nullptr;
    /// Publish every k-th output sample: 1 streams every sample (10 kHz at the default rate); >= 1.
    int publish_every = 1;
    /// The stream's run id (empty: stream::makeRunId of the scenario) and scenario name.
    std::string run_id, scenario;
    /// ISO codes of the channels to record; empty: every channel of the table the leg has.
    /// A loop that needs a few channels (a calibration's residual) skips the others' probes.
    std::vector<std::string> only_channels;
    /// Account for energy at every sample (RunResult::energy_error); false skips it
    /// (a loop that evaluates residuals, not a run anyone reads the balance of).
    bool check_energy = true;
    /// Largest output the run may allocate (samples x channels x 8 bytes); a run
    /// that would need more is refused before it starts.
    double max_output_bytes = 2e9;
    /// A run whose energy balance error exceeds this fraction of the impact energy
    /// fails (its channels are not those of any physical leg); 0: no limit. Only
    /// with check_energy.
    double max_energy_error = 0.05;
    /// Above this fraction of the impact energy (and below max_energy_error) a run
    /// completes with a warning (RunResult::warnings): trust its channels less.
    double warn_energy_error = 1e-3;
};

struct RunResult {
    bool completed = false;
    std::string failure;        ///< why not, when !completed
    ChannelSet channels;        ///< channels of the table this leg has, at the output rate
    std::vector<std::string> channel_quantities;  ///< the leg quantity behind each channel
    long steps = 0;             ///< integrator steps taken
    long realizations = 0;      ///< derivative evaluations (realize to Acceleration)
    /// Output samples realized from the interpolated state (dense output's kStepEnds:
    /// where a quantity is not smooth between two step ends; kState: every one between).
    long samples_from_state = 0;
    double wall_s = 0;          ///< wall time of the integration and sampling, s
    double energy_reference = 0;  ///< J: initial kinetic energy, else the largest |external work|
    double energy_error = 0;    ///< max |balance error| over the run / energy_reference (NaN: not checked)
    /// What a completed run's user should know: an energy balance error above
    /// RunOptions::warn_energy_error, a fixed step cut to the output interval.
    std::vector<std::string> warnings;
};

/// Runs a built leg from its initial state.
RunResult simulate(const Leg& leg, const ChannelTable& table, const RunOptions& options);

/// Reads the scenario's model, builds the leg and runs it.
RunResult runScenario(const Scenario& scenario, const ChannelTable& table,
                      std::function<void(const RunProgress&)> progress = {});
/// The same, streaming the run to @p publisher (may be null) every @p publish_every-th output sample.
RunResult runScenario(const Scenario& scenario, const ChannelTable& table,
                      std::function<void(const RunProgress&)> progress, stream::ChannelPublisher* publisher,
                      int publish_every = 1);

}  // namespace thorlx
