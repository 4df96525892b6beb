#pragma once
/// @file run_outputs.h
/// The files of one completed run, as every writer of runs leaves them
/// (thorlx-sim, thorlx.run(out=...) in Python, a sweep's runs/<key>/), so that
/// thorlx-compare and the ISO-MME readers take any of them:
///
///     <prefix>iso-mme/       the channels as ISO-MME (io/iso_mme.h), SI units, SAE J211 signs
///     <prefix>channels.csv   the same channels as CSV (io/channel_csv.h)
///     <prefix>criteria/      the Tibia Index channels (ISO-MME), from the load cells at CFC 600;
///                            absent when the leg has no tibia load cells
///     <prefix>summary.json   scenario, model, solver, wall time, energy error, warnings,
///                            the Tibia Index maxima and each channel's min/max and when,
///                            with RunOrigin::finer its numerical uncertainty
///
/// Everything is staged in an io::OutputFolder, so it appears together or not at all.

#include <string>

#include "thorlx/channel_set.h"
#include "thorlx/io/output_folder.h"
#include "thorlx/scenario.h"
#include "thorlx/simulation.h"

namespace thorlx {

/// Who wrote a run and what it was made from, as the outputs name it. The
/// scenario's own file and model by default; a writer that ran a temporary copy
/// (Python's thorlx.run) names what its user gave instead.
struct RunOrigin {
    std::string writer;         ///< e.g. "thorlx-sim", "thorlx.run (Python)"
    std::string scenario_file;  ///< "" = the scenario's file
    std::string model_file;     ///< "" = the scenario's model file
    /// The same scenario run at a finer accuracy (validate/validation.h finerScenario), for the
    /// run's numerical uncertainty in summary.json: per channel u_num = |x - x_fine| (largest
    /// and RMS, and the largest over the channel's peak). Null: not stated.
    const RunResult* finer = nullptr;
    std::string finer_what;     ///< e.g. "accuracy 1e-06 (the scenario's 1e-05)"
};

/// The smallest and largest sample of one channel and their times (s).
struct ChannelExtremes {
    double min = 0, max = 0, t_min = 0, t_max = 0;
};
ChannelExtremes extremesOf(const ChannelSet& set, const Channel& channel);

/// Stages the outputs of a completed run @p result of @p scenario under @p prefix
/// ("" or "<name>/") of @p folder; the caller commits. Returns the Tibia Index
/// channels it wrote (empty without tibia load cells), so a caller need not
/// compute them again. @throws thorlx::Error for a run that did not complete (it
/// has no outputs) or a file that cannot be written.
ChannelSet stageRunOutputs(const Scenario& scenario, const RunResult& result, io::OutputFolder& folder,
                           const std::string& prefix, const RunOrigin& origin);

/// The same into folder @p dir on its own, committed.
ChannelSet writeRunOutputs(const Scenario& scenario, const RunResult& result, const std::string& dir,
                           const RunOrigin& origin);

}  // namespace thorlx
