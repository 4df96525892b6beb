#pragma once
/// @file observability.h
/// Which test would show an effect the given tests cannot: each scenario (the
/// bundled ones, typically) is run with and without the effect at its probe
/// strength, and ranked by how visible the difference is in the instrument
/// channels a lab records.
///
/// Visibility of an effect in a scenario = the largest, over its instrument
/// channels, of rms(with - without) / (1 % of the channel's peak without, floored
/// at 5 % of the largest peak of its unit, as the residual's normaliser): 1 % of
/// the peak is the noise of the bundled data, so a visibility above 1 is a
/// difference a test with that noise shows. Runs use the residual's fixed step,
/// so an added element moves no integrator step.

#include <string>
#include <vector>

#include "thorlx/channel_table.h"
#include "thorlx/diagnose/candidate_effect.h"
#include "thorlx/model_description.h"
#include "thorlx/scenario.h"
#include "thorlx/simulation.h"

namespace thorlx::diagnose {

struct Excitation {
    std::string scenario;
    std::string channel;       ///< ISO code where it shows most
    double visibility = 0;     ///< see the file comment
};

class ExcitationRanker {
public:
    /// Runs every scenario once on @p model (the base), @p threads at a time (parallel.h),
    /// as rank() does. A scenario that cannot run on this model is left out (its reason in skipped()).
    ExcitationRanker(const ModelDescription& model, std::vector<Scenario> scenarios, const ChannelTable& table,
                     int threads = 2);
    /// The scenarios by the effect's visibility, largest first.
    std::vector<Excitation> rank(const CandidateEffect& effect, long* simulations = nullptr) const;
    const std::vector<std::string>& skipped() const { return skipped_; }

private:
    RunResult run(const Scenario& sc, const CandidateEffect* effect) const;
    const ModelDescription& model_;
    std::vector<Scenario> scenarios_;
    const ChannelTable& table_;
    int threads_;
    std::vector<RunResult> base_;
    std::vector<std::string> skipped_;
};

}  // namespace thorlx::diagnose
