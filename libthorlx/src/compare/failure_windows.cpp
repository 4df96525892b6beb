#include "thorlx/compare/failure_windows.h"

#include <algorithm>
#include <cmath>

#include "thorlx/error.h"

namespace thorlx::compare {
namespace {

struct Run {
    std::size_t first, last;  // inclusive sample indices
};

// The smallest whole number of samples k with k * dt >= seconds: a span of g
// samples is shorter than `seconds` exactly when g < k. The margin keeps
// 0.5 ms / 0.1 ms = 5.000000001 at 5.
std::size_t samples(double seconds, double dt) {
    return static_cast<std::size_t>(std::max(0.0, std::ceil(seconds / dt - 1e-9)));
}

}  // namespace

std::vector<FailureWindow> corridorWindows(const std::vector<double>& test, const std::vector<double>& sim,
                                           double t0, double dt, double half_width, Corridor corridor,
                                           const std::vector<EventPhase>& phases,
                                           const FailureWindowOptions& o) {
    if (test.size() != sim.size())
        throw Error("failure windows: test has " + std::to_string(test.size()) + " samples, simulation " +
                    std::to_string(sim.size()) + "; expected the same");
    if (!(dt > 0)) throw Error("failure windows: dt must be > 0");
    const std::size_t n = test.size();
    std::vector<Run> runs;
    for (std::size_t i = 0; i < n; ++i) {
        if (!(std::fabs(sim[i] - test[i]) > half_width)) continue;
        if (!runs.empty() && runs.back().last + 1 == i)
            runs.back().last = i;
        else
            runs.push_back({i, i});
    }
    // 1. merge: gap (next.first - prev.last) * dt < merge_gap
    const std::size_t merge = samples(o.merge_gap_s, dt);
    std::vector<Run> merged;
    for (const Run& r : runs) {
        if (!merged.empty() && r.first - merged.back().last < merge)
            merged.back().last = r.last;
        else
            merged.push_back(r);
    }
    // 2. drop: (last - first) * dt < min_length
    const std::size_t min_len = samples(o.min_length_s, dt);
    std::vector<FailureWindow> out;
    for (const Run& r : merged) {
        if (r.last - r.first < min_len) continue;
        FailureWindow w;
        w.corridor = corridor;
        w.t_start = t0 + static_cast<double>(r.first) * dt;
        w.t_end = t0 + static_cast<double>(r.last) * dt;
        std::size_t imax = r.first;
        for (std::size_t i = r.first; i <= r.last; ++i)
            if (std::fabs(sim[i] - test[i]) > std::fabs(sim[imax] - test[imax])) imax = i;
        w.max_deviation = std::fabs(sim[imax] - test[imax]);
        w.phase = imax < phases.size() ? phases[imax] : EventPhase::Loading;
        out.push_back(w);
    }
    return out;
}

std::vector<FailureWindow> failureWindows(const std::vector<double>& test, const std::vector<double>& sim,
                                          double t0, double dt, const std::vector<EventPhase>& phases,
                                          const FailureWindowOptions& o) {
    double m = 0;
    for (double v : test) m = std::max(m, std::fabs(v));
    std::vector<FailureWindow> w = corridorWindows(test, sim, t0, dt, o.a0 * m, Corridor::Inner, phases, o);
    std::vector<FailureWindow> outer = corridorWindows(test, sim, t0, dt, o.b0 * m, Corridor::Outer, phases, o);
    w.insert(w.end(), outer.begin(), outer.end());
    std::stable_sort(w.begin(), w.end(), [](const FailureWindow& a, const FailureWindow& b) {
        if (a.t_start != b.t_start) return a.t_start < b.t_start;
        return a.corridor == Corridor::Inner && b.corridor != Corridor::Inner;
    });
    return w;
}

}  // namespace thorlx::compare
