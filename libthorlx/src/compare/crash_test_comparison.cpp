#include "thorlx/compare/crash_test_comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "thorlx/compare/channel_matching.h"
#include "thorlx/compare/data_quality.h"
#include "thorlx/compare/processing.h"
#include "thorlx/compare/residuals.h"
#include "thorlx/compare/time_zero.h"
#include "thorlx/error.h"

namespace thorlx::compare {

namespace {

/// The run's energy ledger, by the channels' quantities; empty unless all five are there.
EnergyCurves energyCurves(const SimulationData& sim) {
    EnergyCurves e;
    const std::pair<const char*, std::vector<double>*> parts[] = {
        {"energy.kinetic", &e.kinetic},       {"energy.stored", &e.stored},
        {"energy.dissipated", &e.dissipated}, {"energy.external_work", &e.external_work},
        {"energy.balance_error", &e.balance_error}};
    for (const auto& [quantity, curve] : parts) {
        for (std::size_t k = 0; k < sim.quantities.size() && k < sim.channels.channels.size(); ++k)
            if (sim.quantities[k] == quantity) *curve = sim.channels.channels[k].values;
        if (curve->empty()) return {};
    }
    e.t0 = sim.channels.t0;
    e.dt = sim.channels.dt;
    return e;
}

// The standard deviation of a processed (filtered at class cfc) measured curve in its
// pre-event segment (data_quality.h): its noise there, hum and drift included (-1: too few samples).
double preEventSigma(const Curve& c, int cfc) {
    const std::size_t m = preEventSamples(c.t, cfc);
    if (m < kMinPreEventSamples) return -1;
    double mean = 0, var = 0;
    for (std::size_t i = 0; i < m; ++i) mean += c.x[i];
    mean /= double(m);
    for (std::size_t i = 0; i < m; ++i) var += (c.x[i] - mean) * (c.x[i] - mean);
    return std::sqrt(var / double(m - 1));
}

// A measured curve that mirrors its simulated partner: a suspected reversed sign
// (data_quality.h), a finding on the channel's data-quality entry.
void notePolarity(const ChannelComparison& c, std::vector<ChannelQuality>& quality) {
    const double r = signal::pearsonCorrelation(c.test, c.sim);
    if (!(r <= -0.8)) return;  // NaN (a constant curve) included
    for (ChannelQuality& q : quality)
        if (q.code == c.iso_code) {
            q.polarity_correlation = r;
            char b[64];
            std::snprintf(b, sizeof b, "%.2f", r);
            q.findings.push_back(std::string("suspected polarity: the measured curve mirrors the simulation (correlation ") +
                                 b + "): check the lab's sign convention (SAE J211; a '-' before the code in the mapping file)");
        }
}

}  // namespace

CrashTestComparison compareCrashTest(const MeasurementSet& m, const SimulationData& sim, const CompareOptions& o) {
    const MatchResult match = matchChannels(m, sim.channels);
    if (match.matches.empty()) {
        std::string codes;
        for (std::size_t k = 0; k < m.channels.size() && k < 5; ++k) codes += " " + m.channels[k].measured_code;
        throw Error("measurement '" + m.file + "': none of its " + std::to_string(m.channels.size()) +
                    " channels (" + codes + (m.channels.size() > 5 ? " ..." : "") + " ) matches a channel of " +
                    "simulation '" + sim.name + "'; expected ISO codes equal but for the last character "
                    "(check the side LE/RI, or give a mapping file with --map)");
    }
    CrashTestComparison tc;
    tc.test = sim.name;
    tc.measurement = m.file;
    tc.simulation = sim.source;
    tc.missing_channels = match.missing;

    // 2. Filter each curve on its own base.
    struct Work {
        const MeasuredChannel* mc;
        const Channel* sc;
        std::string quantity;
        FilterChoice filter;
        Curve test, sim;
        Curve sim_onset_curve;  // the filtered simulation with its rest extension (empty: none): where its event begins
        std::string where;
        bool sim_referenced = false;
        double sim_rest_before = 0;
        double pre_event_sigma = -1;
    };
    std::vector<Work> work;
    work.reserve(match.matches.size());
    const ChannelSet& S = sim.channels;
    for (const ChannelMatch& mt : match.matches) {
        Work w;
        w.mc = &m.channels[mt.measured];
        // 1. The channel as the lab delivered it: declared status, spikes, pre-event zero.
        std::vector<double> values;
        ChannelQuality q = assessChannel(*w.mc, values);
        const bool excluded = q.excluded, zeroed = q.zeroed;
        tc.data_quality.push_back(std::move(q));
        if (excluded) {
            tc.unrated_channels.push_back(w.mc->measured_code + ": declared 'Data status: defect' by the lab");
            continue;
        }
        w.sc = &S.channels[mt.sim];
        w.quantity = mt.sim < sim.quantities.size() ? sim.quantities[mt.sim] : std::string();
        w.where = "file '" + w.mc->file + "', channel " + w.mc->measured_code;
        w.filter = chooseFilter(w.mc->measured_code, w.sc->cfc, o.cfc, w.where);
        w.test = Curve{w.mc->time, std::move(values)};
        w.sim.t.resize(w.sc->values.size());
        for (std::size_t i = 0; i < w.sim.t.size(); ++i) w.sim.t[i] = S.timeAt(i);
        w.sim.x = w.sc->values;
        if (w.sim.t.size() < 2)
            throw Error("simulation '" + sim.name + "', channel " + w.sc->iso_code + ": fewer than 2 samples");
        w.sim_referenced = zeroed;
        if (zeroed) referenceToFirstSample(w.sim.x);
        if (w.filter.filter_test) w.test = filterOnOwnBase(std::move(w.test), w.filter.cfc, w.where, o.dt);
        if (zeroed) {
            const int k = w.filter.test_prefiltered_cfc, f = w.filter.filter_test ? w.filter.cfc : 0;
            w.pre_event_sigma = preEventSigma(w.test, k > 0 && f > 0 ? std::min(k, f) : std::max(k, f));
        }
        // A record that began before its time zero was filtered from rest: so is the simulation.
        w.sim_rest_before = std::max(0.0, -w.mc->time.front());
        if (w.filter.filter_sim)
            w.sim = filterOnOwnBase(std::move(w.sim), w.filter.cfc,
                                    "simulation '" + sim.name + "', channel " + w.sc->iso_code, o.dt, w.sim_rest_before,
                                    &w.sim_onset_curve);
        work.push_back(std::move(w));
    }

    // 3. Time zero.
    TimeZero z;
    if (o.t0) {
        z = userTimeZero(*o.t0);
    } else {
        std::vector<OnsetCandidate> cands;
        for (const Work& w : work)
            cands.push_back({w.mc->measured_code, w.quantity, w.mc->channel.unit, w.mc->file, &w.test,
                             w.sim_onset_curve.t.empty() ? &w.sim : &w.sim_onset_curve});
        z = onsetTimeZero(cands, m.file);
    }
    tc.time_zero_method = z.method;
    tc.onset_channel = z.channel;
    tc.test_onset = z.test_onset;
    tc.sim_onset = z.sim_onset;
    tc.time_shift = z.shift;

    // 4., 5. Common base, rating, residuals; every channel's curves (the unrated
    // too: a constant Mx still enters the Tibia Index) kept for the criteria.
    std::map<std::string, CriterionCurves::Pair> criterion_pairs;
    CriterionCurves criterion_curves;
    std::string side;
    for (Work& w : work) {
        ChannelComparison c;
        c.iso_code = w.mc->measured_code;
        c.sim_code = w.sc->iso_code;
        c.name = w.sc->name.empty() ? w.mc->source_name : w.sc->name;
        c.unit = w.sc->unit;
        c.quantity = w.quantity;
        c.measured_file = w.mc->file;
        c.negated = w.mc->negated;
        c.cfc = w.filter.cfc;
        c.test_prefiltered_cfc = w.filter.test_prefiltered_cfc;
        c.test_filtered = w.filter.filter_test;
        c.sim_referenced = w.sim_referenced;
        c.sim_rest_before = w.sim_rest_before;
        c.pre_event_sigma = w.pre_event_sigma;
        c.repeat_sigma = w.mc->repeat_sigma;
        c.accuracy_fraction = w.mc->accuracy_fraction;
        c.accuracy = w.mc->accuracy;
        CommonCurves cc = toCommonBase(w.test, z.shift, w.sim, w.where, o.dt);
        c.t0 = cc.base.t0;
        c.lab = cc.lab;
        c.dt = cc.base.dt;
        c.test = std::move(cc.test);
        c.sim = std::move(cc.sim);
        if (o.rate || o.criteria) {
            criterion_pairs[matchKey(c.iso_code)] = {c.test, c.sim, c.cfc, c.t0};
            criterion_curves.dt = c.dt;
            const std::string fine1 = c.iso_code.size() == 16 ? c.iso_code.substr(6, 2) : "";
            if (side.empty() && (fine1 == "LE" || fine1 == "RI")) side = fine1;
        }
        if (const std::string why = unratableReason(c.test, c.sim); !why.empty()) {
            tc.unrated_channels.push_back(c.iso_code + ": " + why);
            continue;
        }
        if (o.rate) {
            rateChannel(c, o.rating);
            c.residuals = stateResiduals(c, S, sim.quantities);
            notePolarity(c, tc.data_quality);
        }
        tc.channels.push_back(std::move(c));
    }
    if ((o.rate || o.criteria) && !side.empty()) {
        criterion_curves.find = [&](const std::string& k) -> const CriterionCurves::Pair* {
            auto it = criterion_pairs.find(k);
            return it == criterion_pairs.end() ? nullptr : &it->second;
        };
        tc.criteria = injuryCriteria(criterion_curves, side);
    }
    if (o.rate) tc.energy = energyCurves(sim);
    return tc;
}

}  // namespace thorlx::compare
