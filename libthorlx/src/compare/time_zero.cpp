#include "thorlx/compare/time_zero.h"

#include <algorithm>
#include <cmath>

#include "thorlx/error.h"

namespace thorlx::compare {

double onsetTime(const std::vector<double>& t, const std::vector<double>& x, double fraction,
                 const std::string& what) {
    if (t.size() != x.size() || t.empty())
        throw Error(what + ": " + std::to_string(t.size()) + " times and " + std::to_string(x.size()) +
                    " values; expected the same number, at least one");
    // x through a running median of 5 samples (symmetric, shrinking at the ends): one or
    // two bad samples can be neither the peak nor the onset; a monotonic rise is unchanged.
    std::vector<double> m(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
        const std::size_t r = std::min<std::size_t>({2, i, x.size() - 1 - i});
        double w[5];
        std::size_t k = 0;
        for (std::size_t j = i - r; j <= i + r; ++j) w[k++] = x[j];
        std::nth_element(w, w + k / 2, w + k);
        m[i] = w[k / 2];
    }
    double peak = 0, sign = 1;
    for (double v : m)
        if (std::fabs(v) > peak) {
            peak = std::fabs(v);
            sign = v < 0 ? -1 : 1;
        }
    if (!(peak > 0)) throw Error(what + ": zero everywhere, so it has no onset of impact");
    for (double& v : m) v *= sign;  // the pulse positive; what rings the other way stays below
    const double thr = fraction * peak;
    for (std::size_t i = 0; i < m.size(); ++i) {
        const double a = m[i];
        if (a <= thr) continue;
        if (i == 0) return t[0];
        const double b = m[i - 1];  // <= thr < a
        return t[i - 1] + (thr - b) / (a - b) * (t[i] - t[i - 1]);
    }
    return t.back();  // unreachable: the peak itself exceeds thr
}

TimeZero userTimeZero(double t0) {
    TimeZero z;
    z.method = "user";
    z.shift = t0;
    return z;
}

TimeZero onsetTimeZero(const std::vector<OnsetCandidate>& candidates, const std::string& measurement) {
    const OnsetCandidate* pick = nullptr;
    for (const auto& c : candidates)
        if (c.quantity == "impactor.acceleration") {
            pick = &c;
            break;
        }
    if (!pick) {
        double best = -1;
        for (const auto& c : candidates) {
            if (c.unit != "N" || !c.test) continue;
            double peak = 0;
            for (double v : c.test->x) peak = std::max(peak, std::fabs(v));
            if (peak > best) {
                best = peak;
                pick = &c;
            }
        }
    }
    if (!pick)
        throw Error("measurement '" + measurement +
                    "': cannot find time zero: no impactor acceleration and no force channel (unit N) matches "
                    "the simulation; give it with --t0 SECONDS");
    TimeZero z;
    z.method = "onset";
    z.channel = pick->measured_code;
    const std::string where = "file '" + pick->file + "', channel " + pick->measured_code;
    z.test_onset = onsetTime(pick->test->t, pick->test->x, kOnsetFraction, where + " (measured, for time zero)");
    z.sim_onset = onsetTime(pick->sim->t, pick->sim->x, kOnsetFraction,
                            "simulated channel for " + pick->measured_code + " (for time zero)");
    z.shift = z.test_onset - z.sim_onset;
    return z;
}

}  // namespace thorlx::compare
