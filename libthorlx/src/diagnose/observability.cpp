#include "thorlx/diagnose/observability.h"

#include <algorithm>
#include <cmath>
#include <map>


#include "thorlx/leg.h"
#include "thorlx/parallel.h"
#include "thorlx/synthetic_measurement.h"

namespace thorlx::diagnose {

namespace {
const double kRankingAccuracy = 1e-6;
}

ExcitationRanker::ExcitationRanker(const ModelDescription& model, std::vector<Scenario> scenarios, const ChannelTable& table,
                                   int threads)
    : model_(model), table_(table), threads_(threads) {
    std::vector<RunResult> runs(scenarios.size());
    parallelFor(threads_, scenarios.size(), [&](std::size_t k) { runs[k] = run(scenarios[k], nullptr); });
    for (std::size_t k = 0; k < scenarios.size(); ++k) {
        RunResult& r = runs[k];
        if (!r.completed) {
            skipped_.push_back(scenarios[k].name + ": " + r.failure);
            continue;
        }
        scenarios_.push_back(scenarios[k]);
        base_.push_back(std::move(r));
    }
}

RunResult ExcitationRanker::run(const Scenario& sc, const CandidateEffect* e) const {
    try {
        LegConfiguration cfg = sc.leg;
        if (e) {
            applyEffect(cfg, *e);
            cfg.parameters[e->strength] = e->probe;
        }
        const Leg leg(model_, cfg);
        RunOptions o;
        o.duration = sc.duration;
        o.output_rate = sc.output_rate;
        // The scenario's own integrator at an accuracy of at least 1e-6: an added element
        // (and the state it brings) moves an adaptive integrator's steps, a difference of
        // its own, but one of about the accuracy, a thousandth of the 1 % a visibility of
        // 1 means. The residual's fixed 0.1 ms step would cost 30,000 steps for the 3 s
        // of cert_inversion_eversion, 7 times the adaptive run (docs/model.md#speed).
        o.solver = sc.solver;
        if (!(o.solver.fixed_step > 0)) o.solver.accuracy = std::min(o.solver.accuracy, kRankingAccuracy);
        o.check_energy = false;
        return simulate(leg, table_, o);
    } catch (const std::exception& ex) {  // the effect does not apply here (a fixture on a moving knee ...)
        RunResult r;
        r.failure = ex.what();
        return r;
    }
}

std::vector<Excitation> ExcitationRanker::rank(const CandidateEffect& effect, long* simulations) const {
    std::vector<RunResult> runs(scenarios_.size());
    parallelFor(threads_, scenarios_.size(), [&](std::size_t k) { runs[k] = run(scenarios_[k], &effect); });
    std::vector<Excitation> out;
    for (std::size_t k = 0; k < scenarios_.size(); ++k) {
        const RunResult& r = runs[k];
        if (simulations) ++*simulations;
        if (!r.completed) continue;
        Excitation best{scenarios_[k].name, "", 0};
        // A channel's scale: its peak, floored at 5 % of the largest peak of its unit (as the
        // residual's normaliser), so a channel that is all but zero in a test is not blown up.
        std::map<std::string, double> unit_peak;
        for (const Channel& b : base_[k].channels.channels)
            for (double v : b.values) unit_peak[b.unit] = std::max(unit_peak[b.unit], std::abs(v));
        for (const Channel& b : base_[k].channels.channels) {
            if (!isInstrumentChannel(b)) continue;
            const Channel* c = r.channels.find(b.iso_code);
            if (!c || c->values.size() != b.values.size()) continue;
            double peak = 0, ss = 0;
            for (std::size_t i = 0; i < b.values.size(); ++i) {
                peak = std::max(peak, std::abs(b.values[i]));
                ss += std::pow(c->values[i] - b.values[i], 2);
            }
            peak = std::max(peak, 0.05 * unit_peak[b.unit]);
            if (!(peak > 0)) continue;
            const double v = std::sqrt(ss / double(b.values.size())) / (0.01 * peak);
            if (v > best.visibility) best = {scenarios_[k].name, b.iso_code, v};
        }
        out.push_back(best);
    }
    std::sort(out.begin(), out.end(), [](const Excitation& a, const Excitation& b) { return a.visibility > b.visibility; });
    return out;
}

}  // namespace thorlx::diagnose
