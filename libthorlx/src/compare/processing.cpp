#include "thorlx/compare/processing.h"

#include <algorithm>
#include <cmath>

#include "io/text.h"
#include "thorlx/io/output_folder.h"
#include "thorlx/error.h"
#include "thorlx/signal/cfc_filter.h"

namespace thorlx::compare {

int filterClassFromCode(const std::string& iso_code, const std::string& context) {
    const char c = iso_code.empty() ? '?' : iso_code.back();
    switch (c) {
        case 'A': case 'a': return 1000;
        case 'B': case 'b': return 600;
        case 'C': case 'c': return 180;
        case 'D': case 'd': return 60;
        case '0': return 0;
        default:
            throw Error(context + ": filter class '" + std::string(1, c) + "' (last character of " + iso_code +
                        ") is not one of A (CFC 1000), B (600), C (180), D (60), 0 (unfiltered); "
                        "give the class with --cfc or rename the channel in the mapping file");
    }
}

FilterChoice chooseFilter(const std::string& measured_code, int table_cfc, std::optional<int> override,
                          const std::string& context) {
    FilterChoice f;
    f.test_prefiltered_cfc = filterClassFromCode(measured_code, context);
    if (override && *override < 0)
        throw Error(context + ": --cfc " + std::to_string(*override) + "; expected 0 (no filter) or a class > 0");
    if (override && *override == 0) return f;  // no filtering at all
    const int wanted = override ? *override : (f.test_prefiltered_cfc ? f.test_prefiltered_cfc : table_cfc);
    if (wanted <= 0) return f;
    const int K = f.test_prefiltered_cfc;
    if (K == 0) {
        f.cfc = wanted;
        f.filter_test = true;
    } else if (wanted < K) {
        f.cfc = wanted;  // narrowing an already filtered band is what was asked
        f.filter_test = true;
    } else {
        f.cfc = K;  // never filtered twice at K; a wider class cannot be restored
        f.filter_test = false;
    }
    f.filter_sim = true;
    return f;
}

bool isUniform(const std::vector<double>& t, double* dt_out) {
    const std::size_t n = t.size();
    if (n < 2) return false;
    const double dt = (t.back() - t.front()) / static_cast<double>(n - 1);
    if (!(dt > 0)) return false;
    for (std::size_t i = 0; i < n; ++i)
        if (std::fabs(t[i] - (t.front() + static_cast<double>(i) * dt)) > 1e-6 * dt) return false;
    if (dt_out) *dt_out = dt;
    return true;
}

Curve filterOnOwnBase(Curve c, int cfc, const std::string& context, double grid_dt, double rest_before,
                      Curve* extended) {
    if (cfc <= 0) return c;
    try {
        double dt = 0;
        if (!isUniform(c.t, &dt)) {
            const signal::TimeBase b = signal::commonTimeBase(signal::TimeInterval{c.t.front(), c.t.back()}, grid_dt);
            c.x = signal::resampleLinear(c.t, c.x, b);
            c.t = signal::sampleTimes(b);
            dt = grid_dt;
            rest_before = 0;  // only a uniform simulation is extended
        }
        const std::size_t rest = rest_before > 0 && !c.x.empty() ? std::size_t(std::ceil(rest_before / dt - 1e-9)) : 0;
        if (rest > 0) {
            c.x.insert(c.x.begin(), rest, c.x.front());
            c.x = signal::filterCfc(c.x, dt, cfc);
            if (extended) {
                extended->x = c.x;
                extended->t.resize(c.x.size());
                for (std::size_t i = 0; i < c.x.size(); ++i) extended->t[i] = c.t.front() - double(rest) * dt + double(i) * dt;
            }
            c.x.erase(c.x.begin(), c.x.begin() + long(rest));
        } else {
            c.x = signal::filterCfc(c.x, dt, cfc);
        }
    } catch (const Error& e) {
        throw Error(context + ": CFC " + std::to_string(cfc) + " filter: " + e.what());
    }
    return c;
}

CommonCurves toCommonBase(const Curve& test, double time_shift, const Curve& sim, const std::string& context,
                          double dt) {
    std::vector<double> tt(test.t.size());
    for (std::size_t i = 0; i < tt.size(); ++i) tt[i] = test.t[i] - time_shift;
    CommonCurves out;
    try {
        double dtm = 0;
        if (tt.size() >= 2 && isUniform(tt, &dtm) && dtm > 1.5 * dt && sim.t.size() >= 2) {
            // A coarser lab record: the simulation read at the lab's instants within its span.
            const double tol = 1e-6 * dtm;
            std::size_t a = 0, b = tt.size();
            while (a < b && tt[a] < sim.t.front() - tol) ++a;
            while (b > a && tt[b - 1] > sim.t.back() + tol) --b;
            if (b - a >= 2) {
                out.lab = signal::TimeBase{tt[a], dtm, b - a};
                const std::vector<double> lab_t = signal::sampleTimes(out.lab);
                const std::vector<double> lab_x(test.x.begin() + long(a), test.x.begin() + long(b));
                out.base = signal::commonTimeBase(signal::overlap(lab_t, lab_t), dt);
                if (out.base.t0 == 0) out.base.t0 = 0.0;
                out.test = signal::resampleLinear(lab_t, lab_x, out.base);
                out.sim = simulationOnBase(sim.t, sim.x, out.lab, out.base);
                return out;
            }
        }
        const signal::TimeInterval iv = signal::overlap(tt, sim.t);
        out.base = signal::commonTimeBase(iv, dt);
        if (out.base.t0 == 0) out.base.t0 = 0.0;  // not -0 (k0 = -0 for a start just below 0)
        out.test = signal::resampleLinear(tt, test.x, out.base);
        out.sim = simulationOnBase(sim.t, sim.x, out.lab, out.base);
    } catch (const Error& e) {
        using io::text::formatDouble;
        throw Error(context + ": measurement [" + formatDouble(tt.empty() ? 0 : tt.front()) + ", " +
                    formatDouble(tt.empty() ? 0 : tt.back()) + "] s (after the time shift of " +
                    formatDouble(time_shift) + " s) against simulation [" +
                    formatDouble(sim.t.empty() ? 0 : sim.t.front()) + ", " +
                    formatDouble(sim.t.empty() ? 0 : sim.t.back()) + "] s: " + e.what() +
                    " (check --t0 and the measurement's time zero)");
    }
    return out;
}

std::vector<double> simulationOnBase(const std::vector<double>& sim_t, const std::vector<double>& sim_x,
                                     const signal::TimeBase& lab, const signal::TimeBase& base) {
    if (lab.n == 0) return signal::resampleLinear(sim_t, sim_x, base);
    return signal::resampleLinear(lab, signal::resampleLinear(sim_t, sim_x, lab), base);
}

}  // namespace thorlx::compare
