// ISO/TS 18571 objective rating. See iso18571.h for the formulas.
//
// Reference followed: the public repository github.com/yeonsoo-p/ISO18571
// (credited there to the TU Graz / OpenVT ISO18571 work): its Python rating
// rating_original.py (numpy corrcoef for the phase search, dtwalign with a
// symmetric unit-weight step pattern, squared Euclidean local cost and a
// Sakoe-Chiba window of ceil(0.1 n) - 1 for the magnitude, numpy.gradient and
// 1/3/5/7/9-point moving averages for the slope) and the DTW predecessor
// order of its C++ scorer (src/iso18571/scorer_impl.hpp). This is an
// independent implementation; no code was copied.

#include "thorlx/signal/iso18571.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

#include "thorlx/error.h"

namespace thorlx::signal {

namespace {

/// A later shift candidate must beat the best correlation by more than this.
constexpr double kCorrelationTieTolerance = 1e-12;

std::string num(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

// Beyond this magnitude the rating's sums of squares and products overflow to
// infinity (1e150 squared is 1e300, near the largest double): such a curve is
// refused, it is not a measurement of anything.
constexpr double kLargestRatedValue = 1e150;
// The DTW keeps one byte per cell of its band (n x 2r): longer curves are refused
// before allocating, with what to do about it.
constexpr double kMaxDtwBytes = 512.0 * 1024 * 1024;

void checkCurve(const std::vector<double>& x, const char* what) {
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (!std::isfinite(x[i]))
            throw Error(std::string("ISO 18571: ") + what + " sample " + std::to_string(i) + " is " + num(x[i]) +
                        " (all samples must be finite)");
        if (std::abs(x[i]) > kLargestRatedValue)
            throw Error(std::string("ISO 18571: ") + what + " sample " + std::to_string(i) + " is " + num(x[i]) +
                        " (beyond +-1e150 the rating's sums overflow: check the channel's unit and scale)");
    }
}

void checkPair(const std::vector<double>& test, const std::vector<double>& sim, std::size_t min_n) {
    if (test.size() != sim.size())
        throw Error("ISO 18571: test curve has " + std::to_string(test.size()) + " samples, simulation curve " +
                    std::to_string(sim.size()) + " (both must be on the same time base)");
    if (test.size() < min_n)
        throw Error("ISO 18571: curves have " + std::to_string(test.size()) + " samples (at least " +
                    std::to_string(min_n) + " are needed)");
    checkCurve(test, "test curve");
    checkCurve(sim, "simulation curve");
}

void requireFinite(double v, const char* name) {
    if (!std::isfinite(v)) throw Error(std::string("ISO 18571 option ") + name + " = " + num(v) + " (must be finite)");
}

/// Running sums of a curve and of its square, for O(1) sums over any window.
struct PrefixSums {
    std::vector<double> s, ss;  // s[k] = sum of v[0..k), ss[k] = sum of v^2
    explicit PrefixSums(const std::vector<double>& v) : s(v.size() + 1, 0.0), ss(v.size() + 1, 0.0) {
        for (std::size_t i = 0; i < v.size(); ++i) {
            s[i + 1] = s[i] + v[i];
            ss[i + 1] = ss[i] + v[i] * v[i];
        }
    }
    double sum(std::size_t a, std::size_t len) const { return s[a + len] - s[a]; }
    double sumSq(std::size_t a, std::size_t len) const { return ss[a + len] - ss[a]; }
};

/// Two-pass Pearson correlation of x[0..len) and y[0..len); NaN if a variance is zero.
double directCorrelation(const double* x, const double* y, std::size_t len) {
    double mx = 0.0, my = 0.0;
    for (std::size_t i = 0; i < len; ++i) {
        mx += x[i];
        my += y[i];
    }
    mx /= static_cast<double>(len);
    my /= static_cast<double>(len);
    double sxx = 0.0, syy = 0.0, sxy = 0.0;
    for (std::size_t i = 0; i < len; ++i) {
        const double a = x[i] - mx, b = y[i] - my;
        sxx += a * a;
        syy += b * b;
        sxy += a * b;
    }
    if (!(sxx > 0.0) || !(syy > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

/// Pearson correlation of x[xs .. xs+len) and y[ys .. ys+len), from the prefix
/// sums of the (globally centred) curves plus one pass for the cross product;
/// NaN if a variance is zero.
double shiftedCorrelation(const std::vector<double>& x, const PrefixSums& px, std::size_t xs,
                          const std::vector<double>& y, const PrefixSums& py, std::size_t ys, std::size_t len) {
    const double* xp = x.data() + xs;
    const double* yp = y.data() + ys;
    // Four partial sums: lets the compiler vectorise without reassociation flags.
    double p0 = 0.0, p1 = 0.0, p2 = 0.0, p3 = 0.0;
    std::size_t i = 0;
    for (; i + 4 <= len; i += 4) {
        p0 += xp[i] * yp[i];
        p1 += xp[i + 1] * yp[i + 1];
        p2 += xp[i + 2] * yp[i + 2];
        p3 += xp[i + 3] * yp[i + 3];
    }
    for (; i < len; ++i) p0 += xp[i] * yp[i];
    const double sxy = (p0 + p1) + (p2 + p3);
    const double n = static_cast<double>(len);
    const double sx = px.sum(xs, len), sy = py.sum(ys, len);
    const double sxx = px.sumSq(xs, len), syy = py.sumSq(ys, len);
    const double vx = sxx - sx * sx / n;
    const double vy = syy - sy * sy / n;
    // Cancellation guard: where a variance is below 1e-4 of its sum of squares
    // the subtraction could lose more than ~1e-12 of relative accuracy, so the
    // correlation is recomputed directly (this also decides constant parts).
    if (!(vx > 1e-4 * sxx) || !(vy > 1e-4 * syy)) return directCorrelation(xp, yp, len);
    return std::clamp((sxy - sx * sy / n) / std::sqrt(vx * vy), -1.0, 1.0);
}

void checkDtwSize(std::size_t n, double band_fraction) {
    const double r = std::min(static_cast<double>(n), std::max(1.0, std::ceil(band_fraction * static_cast<double>(n))));
    const double bytes = static_cast<double>(n) * (2 * r - 1);
    if (bytes > kMaxDtwBytes)
        throw Error("ISO 18571: curves of " + std::to_string(n) + " samples need " + num(bytes / 1e9) +
                    " GB for the DTW band (limit 0.54 GB, about 50,000 samples at the standard's 10 % band): "
                    "rate a shorter window or resample to a lower rate");
}

/// Magnitude error: DTW over the band |i - j| < r of the pair (c = sim,
/// t = test), i indexing c, j indexing t. Rows are kept in band coordinates
/// k = j - i + r - 1 (0 <= k < 2r - 1), stored at k + 1 with +inf borders and
/// +inf for cells outside 0 <= j < n, so the inner loop needs no band tests;
/// an out-of-band predecessor is +inf and is never chosen.
double dtwMagnitudeError(const double* c, const double* t, std::size_t n, double band_fraction) {
    const double inf = std::numeric_limits<double>::infinity();
    std::size_t r = n;
    if (band_fraction < 1.0) {
        const double raw = std::ceil(band_fraction * static_cast<double>(n));
        r = std::min<std::size_t>(n, std::max<std::size_t>(1, static_cast<std::size_t>(raw)));
    }
    const std::size_t width = 2 * r - 1;
    checkDtwSize(n, band_fraction);
    enum : std::uint8_t { kUp = 1, kLeft = 2, kDiag = 3 };  // from (i-1,j), (i,j-1), (i-1,j-1)
    std::vector<std::uint8_t> dir(n * width, 0);
    std::vector<double> prev(width + 2, inf), cur(width + 2, inf);
    prev[r] = 0.0;  // virtual D(-1,-1) = 0: cell (0,0) then costs its local cost alone

    for (std::size_t i = 0; i < n; ++i) {
        // Valid band columns: 0 <= j = i + k - (r - 1) < n.
        const std::size_t kmin = i >= r - 1 ? 0 : r - 1 - i;
        const std::size_t kmax = std::min(width, n + r - 1 - i);
        std::fill(cur.begin(), cur.end(), inf);
        const double ci = c[i];
        const double* tj = t + (i + kmin - (r - 1));
        std::uint8_t* di = dir.data() + i * width;
        for (std::size_t k = kmin; k < kmax; ++k, ++tj) {
            const double d = ci - *tj;
            // Predecessor order at equal cost: (i-1,j), then (i,j-1), then (i-1,j-1).
            double best = prev[k + 2];
            std::uint8_t step = kUp;
            if (cur[k] < best) {
                best = cur[k];
                step = kLeft;
            }
            if (prev[k + 1] < best) {
                best = prev[k + 1];
                step = kDiag;
            }
            cur[k + 1] = best + d * d;
            di[k] = step;
        }
        std::swap(prev, cur);
    }

    double num_sum = 0.0, den_sum = 0.0;
    std::size_t i = n - 1, j = n - 1;
    for (;;) {
        num_sum += std::abs(c[i] - t[j]);
        den_sum += std::abs(t[j]);
        if (i == 0 && j == 0) break;
        switch (dir[i * width + (j + r - 1 - i)]) {
            case kUp: --i; break;
            case kLeft: --j; break;
            case kDiag: --i; --j; break;
            default: throw Error("ISO 18571: DTW found no warping path (internal error)");
        }
    }
    if (den_sum == 0.0) return num_sum == 0.0 ? 0.0 : inf;
    return num_sum / den_sum;
}

std::vector<double> smoothedSlope(const double* x, std::size_t n) {
    std::vector<double> g(n);
    g[0] = x[1] - x[0];
    for (std::size_t i = 1; i + 1 < n; ++i) g[i] = 0.5 * (x[i + 1] - x[i - 1]);
    g[n - 1] = x[n - 1] - x[n - 2];
    std::vector<double> s(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t h = std::min<std::size_t>({4, i, n - 1 - i});
        double sum = 0.0;
        for (std::size_t k = i - h; k <= i + h; ++k) sum += g[k];
        s[i] = sum / static_cast<double>(2 * h + 1);
    }
    return s;
}

double slopeError(const double* t, const double* c, std::size_t n) {
    const std::vector<double> st = smoothedSlope(t, n);
    const std::vector<double> sc = smoothedSlope(c, n);
    double num_sum = 0.0, den_sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        num_sum += std::abs(sc[i] - st[i]);
        den_sum += std::abs(st[i]);
    }
    if (den_sum == 0.0) return num_sum == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
    return num_sum / den_sum;
}

double magnitudeScore(double e, const Iso18571Options& o) {
    if (e == 0.0) return 1.0;
    if (e > o.eps_m) return 0.0;
    return std::pow((o.eps_m - e) / o.eps_m, o.km);
}

double slopeScore(double e, const Iso18571Options& o) {
    if (e <= 0.0) return 1.0;
    if (e >= o.eps_s) return 0.0;
    return (o.eps_s - e) / o.eps_s;
}

double corridorUnchecked(const std::vector<double>& test, const std::vector<double>& sim,
                         const Iso18571Options& o) {
    const std::size_t n = test.size();
    double tmax = 0.0;
    for (double v : test) tmax = std::max(tmax, std::abs(v));
    double sum = 0.0;
    if (tmax == 0.0) {
        for (std::size_t i = 0; i < n; ++i) sum += (sim[i] == test[i]) ? 1.0 : 0.0;
        return sum / static_cast<double>(n);
    }
    const double di = o.a0 * tmax, dout = o.b0 * tmax;
    for (std::size_t i = 0; i < n; ++i) {
        const double d = std::abs(sim[i] - test[i]);
        if (d < di)
            sum += 1.0;
        else if (d <= dout)
            sum += std::pow((dout - d) / (dout - di), o.kz);
    }
    return sum / static_cast<double>(n);
}

Iso18571Alignment alignmentUnchecked(const std::vector<double>& test, const std::vector<double>& sim,
                                     const Iso18571Options& o) {
    const std::size_t n = test.size();
    Iso18571Alignment best;
    best.length = n;
    // Centre globally (Pearson correlation is shift invariant) to keep the
    // prefix-sum formulas well conditioned.
    double mt = 0.0, mc = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        mt += test[i];
        mc += sim[i];
    }
    mt /= static_cast<double>(n);
    mc /= static_cast<double>(n);
    std::vector<double> t(n), c(n);
    for (std::size_t i = 0; i < n; ++i) {
        t[i] = test[i] - mt;
        c[i] = sim[i] - mc;
    }
    const PrefixSums pt(t), pc(c);
    best.correlation = shiftedCorrelation(t, pt, 0, c, pc, 0, n);
    if (std::isnan(best.correlation)) return best;  // reference: NaN at zero shift keeps zero shift

    // Same expression as the reference: floor(N * f) shifts each way.
    const double max_shift = std::floor(static_cast<double>(n) * o.max_shift_fraction);
    const std::size_t m_max = std::min<std::size_t>(static_cast<std::size_t>(max_shift), n - 1);
    for (std::size_t m = 1; m <= m_max; ++m) {
        const std::size_t len = n - m;
        if (len < 2) break;
        // Simulation late: T[i] with C[i+m].
        const double late = shiftedCorrelation(t, pt, 0, c, pc, m, len);
        if (late > best.correlation + kCorrelationTieTolerance) {
            best.shift = static_cast<long>(m);
            best.correlation = late;
            best.test_start = 0;
            best.sim_start = m;
            best.length = len;
        }
        // Simulation early: T[i+m] with C[i].
        const double early = shiftedCorrelation(t, pt, m, c, pc, 0, len);
        if (early > best.correlation + kCorrelationTieTolerance) {
            best.shift = -static_cast<long>(m);
            best.correlation = early;
            best.test_start = m;
            best.sim_start = 0;
            best.length = len;
        }
    }
    return best;
}

}  // namespace

void checkIso18571Options(const Iso18571Options& o) {
    requireFinite(o.a0, "a0");
    requireFinite(o.b0, "b0");
    requireFinite(o.kz, "kz");
    requireFinite(o.kp, "kp");
    requireFinite(o.km, "km");
    requireFinite(o.eps_m, "eps_m");
    requireFinite(o.eps_s, "eps_s");
    requireFinite(o.max_shift_fraction, "max_shift_fraction");
    requireFinite(o.dtw_band_fraction, "dtw_band_fraction");
    if (o.a0 < 0.0) throw Error("ISO 18571 option a0 = " + num(o.a0) + " (must be >= 0)");
    if (!(o.b0 > o.a0))
        throw Error("ISO 18571 option b0 = " + num(o.b0) + " (must be > a0 = " + num(o.a0) + ")");
    if (!(o.kz > 0.0)) throw Error("ISO 18571 option kz = " + num(o.kz) + " (must be > 0)");
    if (!(o.kp > 0.0)) throw Error("ISO 18571 option kp = " + num(o.kp) + " (must be > 0)");
    if (!(o.km > 0.0)) throw Error("ISO 18571 option km = " + num(o.km) + " (must be > 0)");
    if (!(o.eps_m > 0.0)) throw Error("ISO 18571 option eps_m = " + num(o.eps_m) + " (must be > 0)");
    if (!(o.eps_s > 0.0)) throw Error("ISO 18571 option eps_s = " + num(o.eps_s) + " (must be > 0)");
    if (!(o.max_shift_fraction > 0.0 && o.max_shift_fraction < 1.0))
        throw Error("ISO 18571 option max_shift_fraction = " + num(o.max_shift_fraction) + " (must be in (0, 1))");
    if (!(o.dtw_band_fraction > 0.0 && o.dtw_band_fraction <= 1.0))
        throw Error("ISO 18571 option dtw_band_fraction = " + num(o.dtw_band_fraction) + " (must be in (0, 1])");
    const double w[4] = {o.w_corridor, o.w_phase, o.w_magnitude, o.w_slope};
    const char* names[4] = {"w_corridor", "w_phase", "w_magnitude", "w_slope"};
    double sum = 0.0;
    for (int k = 0; k < 4; ++k) {
        requireFinite(w[k], names[k]);
        if (w[k] < 0.0) throw Error(std::string("ISO 18571 option ") + names[k] + " = " + num(w[k]) + " (must be >= 0)");
        sum += w[k];
    }
    if (std::abs(sum - 1.0) > 1e-9)
        throw Error("ISO 18571 options: the weights w_corridor + w_phase + w_magnitude + w_slope sum to " + num(sum) +
                    " (must sum to 1)");
}

double iso18571Corridor(const std::vector<double>& test, const std::vector<double>& sim,
                        const Iso18571Options& options) {
    checkIso18571Options(options);
    checkPair(test, sim, 3);
    return corridorUnchecked(test, sim, options);
}

Iso18571Alignment iso18571Alignment(const std::vector<double>& test, const std::vector<double>& sim,
                                    const Iso18571Options& options) {
    checkIso18571Options(options);
    checkPair(test, sim, 3);
    return alignmentUnchecked(test, sim, options);
}

double iso18571PhaseScore(long shift, std::size_t n, const Iso18571Options& o) {
    if (shift == 0) return 1.0;
    const double limit = static_cast<double>(n) * o.max_shift_fraction;
    const double m = std::abs(static_cast<double>(shift));
    if (m >= limit) return 0.0;
    return std::pow((limit - m) / limit, o.kp);
}

double iso18571MagnitudeError(const std::vector<double>& test, const std::vector<double>& sim,
                              double band_fraction) {
    checkPair(test, sim, 1);
    if (!(band_fraction > 0.0 && band_fraction <= 1.0))
        throw Error("ISO 18571: DTW band fraction = " + num(band_fraction) + " (must be in (0, 1])");
    return dtwMagnitudeError(sim.data(), test.data(), test.size(), band_fraction);
}

double iso18571SlopeError(const std::vector<double>& test, const std::vector<double>& sim) {
    checkPair(test, sim, 2);
    return slopeError(test.data(), sim.data(), test.size());
}

std::vector<double> iso18571SmoothedSlope(const std::vector<double>& x) {
    if (x.size() < 2)
        throw Error("ISO 18571: slope of a curve of " + std::to_string(x.size()) + " samples (at least 2 needed)");
    checkCurve(x, "curve");
    return smoothedSlope(x.data(), x.size());
}

Iso18571Result rateIso18571(const std::vector<double>& test, const std::vector<double>& sim,
                            const Iso18571Options& o) {
    checkIso18571Options(o);
    checkPair(test, sim, 3);
    const std::size_t n = test.size();
    checkDtwSize(n, o.dtw_band_fraction);  // before the phase search, whose work grows as n^2 too

    Iso18571Result r;
    r.corridor = corridorUnchecked(test, sim, o);
    const Iso18571Alignment a = alignmentUnchecked(test, sim, o);
    r.shift_samples = a.shift;
    r.correlation = a.correlation;
    r.overlap_length = a.length;
    r.phase = iso18571PhaseScore(a.shift, n, o);

    const double* tp = test.data() + a.test_start;
    const double* cp = sim.data() + a.sim_start;
    r.magnitude_error = dtwMagnitudeError(cp, tp, a.length, o.dtw_band_fraction);
    r.magnitude = magnitudeScore(r.magnitude_error, o);
    r.slope_error = slopeError(tp, cp, a.length);
    r.slope = slopeScore(r.slope_error, o);
    r.overall = o.w_corridor * r.corridor + o.w_phase * r.phase + o.w_magnitude * r.magnitude + o.w_slope * r.slope;
    return r;
}

const char* iso18571Grade(double overall) {
    if (overall > 0.94) return "excellent";
    if (overall > 0.80) return "good";
    if (overall > 0.58) return "fair";
    return "poor";
}

double pearsonCorrelation(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size() || a.size() < 2) return std::numeric_limits<double>::quiet_NaN();
    return directCorrelation(a.data(), b.data(), a.size());
}

}  // namespace thorlx::signal
