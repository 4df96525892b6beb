#include "thorlx/calibrate/crash_test_residual.h"

#include <algorithm>
#include <cmath>

#include "thorlx/compare/channel_matching.h"
#include "thorlx/compare/crash_test_comparison.h"
#include "thorlx/compare/data_quality.h"
#include "thorlx/compare/processing.h"
#include "thorlx/compare/simulation_data.h"
#include "thorlx/error.h"
#include "thorlx/leg.h"
#include "thorlx/simulation.h"

namespace thorlx::calibrate {

CrashTestResidual::CrashTestResidual(const ModelDescription& model, Scenario scenario, compare::MeasurementSet measurement,
                           std::vector<CalibrationParameter> params, const ChannelTable& table,
                           const CrashTestResidualOptions& options)
    : model_(model), scenario_(std::move(scenario)), measurement_(std::move(measurement)), params_(std::move(params)),
      table_(table), options_(options) {
    scenario_.solver = options_.solver;
    std::vector<double> start;
    for (const auto& p : params_) start.push_back(p.start);
    // Baseline: time zero by onset, found once and then held.
    baseline_ = run(start, true);
    time_shift_ = baseline_.time_shift;
    // A channel that barely responds in this test (the Achilles force of a heel
    // impact, a shear that is only noise) must not be blown up by its own tiny
    // peak: the normaliser is floored at 5 % of the largest peak of the same unit.
    std::map<std::string, double> unit_peak;
    auto peakOf = [](const std::vector<double>& v) {
        double m = 0;
        for (double x : v) m = std::max(m, std::abs(x));
        return m;
    };
    for (const auto& c : baseline_.channels) unit_peak[c.unit] = std::max(unit_peak[c.unit], peakOf(c.test));
    for (const auto& c : baseline_.channels) {
        const double peak = std::max(peakOf(c.test), 0.05 * unit_peak[c.unit]);
        if (!(peak > 0)) continue;  // a flat measurement cannot normalise a residual
        double w = 1;
        for (const auto& [code, cw] : options_.channel_weights)
            if (compare::matchKey(code) == compare::matchKey(c.iso_code)) w = cw;
        if (w == 0) continue;
        PreparedChannel pc;
        pc.measured_code = c.iso_code;
        pc.sim_code = c.sim_code;
        pc.cfc = c.cfc;  // compareCrashTest filters the simulated curve whenever the class is > 0
        pc.referenced = c.sim_referenced;
        pc.rest_before = c.sim_rest_before;
        pc.base = signal::TimeBase{c.t0, c.dt, c.test.size()};
        pc.lab = c.lab;
        pc.pre_event_sigma = c.pre_event_sigma;
        pc.repeat_sigma = c.repeat_sigma;
        pc.test = c.test;
        pc.weight = w / peak;
        pc.offset = size_;
        codes_.push_back(c.iso_code);
        sim_codes_.push_back(c.sim_code);
        size_ += int(c.test.size());
        prepared_.push_back(std::move(pc));
    }
    if (size_ == 0)
        throw Error("test " + scenario_.name + " (" + measurement_.file +
                    "): no channel in common with the simulation to fit (check the ISO codes or the mapping file)");
}

CrashTestResidual::CrashTestResidual(const CrashTestResidual& l, std::vector<CalibrationParameter> params, Scenario scenario)
    : model_(l.model_), scenario_(std::move(scenario)), measurement_(l.measurement_), params_(std::move(params)),
      table_(l.table_), options_(l.options_), time_shift_(l.time_shift_), prepared_(l.prepared_), codes_(l.codes_),
      sim_codes_(l.sim_codes_), size_(l.size_), baseline_(l.baseline_) {
    scenario_.solver = options_.solver;
}

std::unique_ptr<CrashTestResidual> CrashTestResidual::withParameters(std::vector<CalibrationParameter> params, Scenario sc) const {
    return std::unique_ptr<CrashTestResidual>(new CrashTestResidual(*this, std::move(params), std::move(sc)));
}

RunResult CrashTestResidual::simulateAt(const std::vector<double>& values, const std::vector<std::string>& only) const {
    LegConfiguration cfg = scenario_.leg;
    for (std::size_t i = 0; i < params_.size(); ++i) cfg.parameters[params_[i].path] = values[i];
    const Leg leg(model_, cfg);
    RunOptions o;
    o.duration = scenario_.duration;
    o.output_rate = scenario_.output_rate;
    o.solver = scenario_.solver;
    o.only_channels = only;
    o.check_energy = only.empty();  // residual evaluations: the channels only
    RunResult r = simulate(leg, table_, o);
    if (!r.completed) throw Error("test " + scenario_.name + ": " + r.failure);
    return r;
}

compare::CrashTestComparison CrashTestResidual::run(const std::vector<double>& values, bool rate) const {
    const RunResult r = simulateAt(values, {});
    compare::CompareOptions co;
    // After the baseline, hold time zero. A test without an impactor is driven by a
    // load history in the lab's own clock (the scenario's times): no onset to find,
    // and an onset would move with the very effects being fitted (friction delays it).
    if (!codes_.empty() || !scenario_.leg.impactor) co.t0 = time_shift_;
    co.rate = rate;
    return compare::compareCrashTest(measurement_, compare::simulationFromRun(scenario_.name, scenario_.file, r), co);
}

std::vector<std::pair<int, int>> CrashTestResidual::channelSegments() const {
    std::vector<std::pair<int, int>> out;
    for (const PreparedChannel& pc : prepared_) out.push_back({pc.offset, int(pc.test.size())});
    return out;
}

std::vector<CrashTestResidual::ChannelLayout> CrashTestResidual::channelLayout() const {
    std::vector<ChannelLayout> out;
    for (const PreparedChannel& pc : prepared_)
        out.push_back({pc.measured_code, pc.offset, int(pc.test.size()), pc.base, pc.cfc, pc.weight, pc.lab,
                       pc.pre_event_sigma > 0 ? pc.weight * pc.pre_event_sigma : -1,
                       pc.repeat_sigma > 0 ? pc.weight * pc.repeat_sigma : -1});
    return out;
}

compare::CrashTestComparison CrashTestResidual::compareAt(const std::vector<double>& values) const { return run(values, true); }

double CrashTestResidual::settleStep(const std::vector<double>& values, double tolerance, int max_halvings) {
    std::vector<double> a(static_cast<std::size_t>(size_)), b(a.size());
    if (!evaluate(values, a.data())) throw Error("test " + scenario_.name + ": a residual could not be evaluated");
    for (int k = 0; k < max_halvings && options_.solver.fixed_step > 0; ++k) {
        const double h = options_.solver.fixed_step;
        scenario_.solver.fixed_step = h / 2;
        if (!evaluate(values, b.data())) throw Error("test " + scenario_.name + ": a residual could not be evaluated");
        double worst = 0;
        for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
        if (worst <= tolerance) {
            scenario_.solver.fixed_step = h;  // h was fine already
            break;
        }
        options_.solver.fixed_step = h / 2;
        a.swap(b);
    }
    return options_.solver.fixed_step;
}

bool CrashTestResidual::evaluate(const std::vector<double>& values, double* residuals) const {
    const RunResult r = simulateAt(values, sim_codes_);
    const ChannelSet& S = r.channels;
    std::vector<double> t(S.sampleCount());
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = S.timeAt(i);
    for (const PreparedChannel& pc : prepared_) {
        const Channel* ch = S.find(pc.sim_code);
        if (!ch) return false;
        // The simulated side exactly as compareCrashTest processes it.
        const std::string where = "simulation '" + scenario_.name + "', channel " + pc.sim_code;
        compare::Curve raw{t, ch->values};
        if (pc.referenced) compare::referenceToFirstSample(raw.x);
        const compare::Curve sim = compare::filterOnOwnBase(std::move(raw), pc.cfc, where, 1e-4, pc.rest_before);
        const std::vector<double> x = compare::simulationOnBase(sim.t, sim.x, pc.lab, pc.base);
        double* out = residuals + pc.offset;
        for (std::size_t i = 0; i < x.size(); ++i) out[i] = pc.weight * (x[i] - pc.test[i]);
    }
    return true;
}

bool CrashTestResidual::evaluateByFullComparison(const std::vector<double>& values, double* residuals) const {
    const compare::CrashTestComparison tc = run(values, false);
    for (const PreparedChannel& pc : prepared_) {
        auto it = std::find_if(tc.channels.begin(), tc.channels.end(),
                               [&](const compare::ChannelComparison& c) { return c.iso_code == pc.measured_code; });
        if (it == tc.channels.end() || it->test.size() != pc.test.size()) return false;
        double* out = residuals + pc.offset;
        for (std::size_t i = 0; i < it->test.size(); ++i) out[i] = pc.weight * (it->sim[i] - it->test[i]);
    }
    return true;
}

}  // namespace thorlx::calibrate
