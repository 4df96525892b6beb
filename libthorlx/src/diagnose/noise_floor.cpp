#include "thorlx/diagnose/noise_floor.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>
#include <string>

#include "thorlx/error.h"
#include "thorlx/signal/cfc_filter.h"

namespace thorlx::diagnose {

namespace {

// Impulse response of the zero-phase CFC filter (centred), long enough to have decayed.
std::vector<double> impulseResponse(double dt, int cfc) {
    const std::size_t n = 8193;
    std::vector<double> x(n, 0.0);
    x[n / 2] = 1.0;
    return signal::filterCfc(x, dt, cfc);
}

// |sum_n h_n exp(-i 2 pi f n dt)|^2: the filter's power gain at f.
double powerGain(const std::vector<double>& h, double f, double dt) {
    std::complex<double> s = 0;
    const std::complex<double> step = std::polar(1.0, -2 * M_PI * f * dt);
    std::complex<double> z = 1;
    for (double v : h) {
        s += v * z;
        z *= step;
    }
    return std::norm(s);
}

// sum_j A_ij^2 for the filter as applied to an n-sample record (A: filterCfc, padding
// included), i.e. the variance at each sample of unit white noise after it. Computed
// column by column, once per (n, dt, cfc): the records of a diagnosis share one length.
std::vector<double> processingGain(std::size_t n, double dt, int cfc) {
    if (cfc <= 0) return std::vector<double>(n, 1.0);
    static std::mutex m;
    static std::map<std::tuple<std::size_t, double, int>, std::vector<double>> cache;
    const auto key = std::make_tuple(n, dt, cfc);
    {
        std::lock_guard<std::mutex> lock(m);
        auto it = cache.find(key);
        if (it != cache.end()) return it->second;
    }
    std::vector<double> gain(n, 0.0), e(n, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
        e[j] = 1;
        const std::vector<double> col = signal::filterCfc(e, dt, cfc);
        e[j] = 0;
        for (std::size_t i = 0; i < n; ++i) gain[i] += col[i] * col[i];
    }
    std::lock_guard<std::mutex> lock(m);
    return cache.emplace(key, std::move(gain)).first->second;
}

}  // namespace

double NoiseEstimate::sumOfSquares() const {
    double s = 0;
    for (double v : variance) s += v;
    return s;
}

namespace {

// What estimateNoise needs of one noise shape for one record length, interval and class,
// computed once (a diagnosis reads every channel of every test at one length): the band
// of bins read, the shape's power gain at each, its noise gain sum h^2, the effective
// sample count and the variance each sample has after the processing.
// decimation k = 1: white noise at the record's own rate through the filter there;
// k > 1: white noise at k times the rate through the filter there, then every k-th
// sample kept (a record filtered at a finer rate and decimated: its spectrum is that
// filter's, aliased, and has no zero at the record's Nyquist frequency).
struct FilterBand {
    double lo = 0, hi = 0, h2 = 1, effective_samples = 0;
    std::size_t k0 = 0;
    std::vector<double> gain;      // power gain at bins k0, k0 + 1, ...
    std::vector<double> variance;  // per sample, for unit white noise before the filter
};

const FilterBand& filterBand(std::size_t n, double dt, int cfc, int k) {
    static std::mutex m;
    static std::map<std::tuple<std::size_t, double, int, int>, FilterBand> cache;
    const auto key = std::make_tuple(n, dt, cfc, k);
    {
        std::lock_guard<std::mutex> lock(m);
        auto it = cache.find(key);
        if (it != cache.end()) return it->second;
    }
    FilterBand b;
    const double fs = 1 / dt, df = fs / double(n), fine_dt = dt / double(k);
    std::vector<double> h;
    b.lo = fs / 8;
    b.hi = fs / 2;
    b.effective_samples = double(n);
    // The shape's gain at f: the filter's power gain at every frequency of the fine rate that
    // aliases to f, over k (so that its mean over [0, fs/2] is sum h^2 at the fine rate).
    auto shape = [&](double f) {
        if (cfc <= 0) return 1.0;
        if (k == 1) return powerGain(h, f, dt);
        double g = powerGain(h, f, fine_dt);  // the aliases of f: j fs -+ f up to the fine Nyquist frequency
        for (int j = 1; j <= k; ++j)
            for (double a : {j * fs - f, j * fs + f})
                if (a <= 0.5 / fine_dt) g += powerGain(h, a, fine_dt);
        return g / double(k);
    };
    if (cfc > 0) {
        h = impulseResponse(fine_dt, cfc);
        b.h2 = 0;
        for (double v : h) b.h2 += v * v;
        b.lo = 2 * (5.0 / 3.0) * cfc;  // J211: the CFC's -3 dB corner is 5/3 CFC Hz
        // Upper edge: where the gain has fallen to 1e-8 (beyond, the record's rounding dominates).
        b.hi = b.lo;
        while (b.hi + df < fs / 2 && shape(b.hi) > 1e-8) b.hi += df;
        // n / sum_m rho_m^2 with rho the normalized autocorrelation of the kept samples
        double r0 = 0, sum = 0;
        for (double v : h) r0 += v * v;
        for (std::size_t lag = 0; lag < h.size(); lag += std::size_t(k)) {
            double rk = 0;
            for (std::size_t i = 0; i + lag < h.size(); ++i) rk += h[i] * h[i + lag];
            const double rho = rk / r0;
            sum += (lag == 0 ? 1 : 2) * rho * rho;
            if (lag > 0 && std::abs(rho) < 1e-6) break;
        }
        b.effective_samples = std::min(double(n), double(n) / sum);
    }
    b.k0 = std::size_t(std::ceil(b.lo / df));
    for (std::size_t j = b.k0; double(j) * df <= b.hi && j < n / 2; ++j) b.gain.push_back(shape(double(j) * df));
    if (k == 1) {
        b.variance = processingGain(n, dt, cfc);
    } else {
        const std::vector<double> fine = processingGain(n * std::size_t(k), fine_dt, cfc);
        b.variance.resize(n);
        for (std::size_t i = 0; i < n; ++i) b.variance[i] = fine[i * std::size_t(k)];
    }
    std::lock_guard<std::mutex> lock(m);
    return cache.emplace(key, std::move(b)).first->second;
}

// The record's spectrum over one shape's band: P/G at each bin.
std::vector<double> whitened(const std::vector<double>& x, double wsum2, const FilterBand& band) {
    const std::size_t n = x.size();
    std::vector<double> ratio;
    for (std::size_t j = 0; j < band.gain.size(); ++j) {
        const std::size_t k = band.k0 + j;
        std::complex<double> s = 0;
        const std::complex<double> step = std::polar(1.0, -2 * M_PI * double(k) / double(n));
        std::complex<double> z = 1;
        for (std::size_t i = 0; i < n; ++i) {
            s += x[i] * z;
            z *= step;
        }
        const double p = std::norm(s) / wsum2;  // E[p] = sigma_w^2 G(f) for noise white before the filter
        ratio.push_back(p / band.gain[j]);
    }
    return ratio;
}

double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// How far the whitened spectrum is from flat: |log| of the ratio of its upper half's
// median to its lower half's (0 for the noise's own shape, within its scatter).
double tilt(const std::vector<double>& ratio) {
    const std::size_t h = ratio.size() / 2;
    if (h < 2) return 0;
    const double lo = median(std::vector<double>(ratio.begin(), ratio.begin() + long(h)));
    const double hi = median(std::vector<double>(ratio.begin() + long(h), ratio.end()));
    return lo > 0 && hi > 0 ? std::fabs(std::log(hi / lo)) : std::numeric_limits<double>::infinity();
}

}  // namespace

NoiseEstimate estimateNoise(const std::vector<double>& residual, double dt, int cfc, double fine_dt) {
    const std::size_t n = residual.size();
    if (n < 64) throw Error("noise floor: needs at least 64 samples, got " + std::to_string(n));
    if (!(dt > 0)) throw Error("noise floor: the sampling interval must be positive");
    for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(residual[i]))
            throw Error("noise floor: sample " + std::to_string(i) + " is not finite");
    // Detrend (least-squares line), then a Hann window.
    double st = 0, sx = 0, stt = 0, stx = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double t = double(i);
        st += t; sx += residual[i]; stt += t * t; stx += t * residual[i];
    }
    const double slope = (n * stx - st * sx) / (n * stt - st * st), icpt = (sx - slope * st) / n;
    std::vector<double> x(n);
    double wsum2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double w = 0.5 - 0.5 * std::cos(2 * M_PI * double(i) / double(n - 1));
        x[i] = w * (residual[i] - icpt - slope * double(i));
        wsum2 += w * w;
    }
    // The shapes the noise may have: filtered at this rate, or (a record coarser than a
    // finer base) filtered there and decimated. The flattest whitened spectrum is the one.
    std::vector<int> shapes = {1};
    const int k = fine_dt > 0 ? int(std::lround(dt / fine_dt)) : 1;
    if (cfc > 0 && k >= 2 && std::fabs(dt / fine_dt - k) < 1e-6 * k) shapes.push_back(k);
    const FilterBand* band = nullptr;
    std::vector<double> ratio;
    double best_tilt = std::numeric_limits<double>::infinity();
    int chosen = 1;
    for (int s : shapes) {
        const FilterBand& b = filterBand(n, dt, cfc, s);
        std::vector<double> r = whitened(x, wsum2, b);
        const double tl = r.size() >= kMinNoiseBins ? tilt(r) : std::numeric_limits<double>::infinity();
        if (!band || tl < best_tilt) {
            band = &b;
            ratio = std::move(r);
            best_tilt = tl;
            chosen = s;
        }
    }
    if (ratio.size() < kMinNoiseBins) {
        const double fs = 1 / dt;
        throw Error("noise floor: " + std::to_string(n) + " samples at " + std::to_string(int(std::round(fs))) +
                    " Hz leave " + std::to_string(ratio.size()) + " spectral bins where the noise is read (" +
                    std::to_string(int(band->lo)) + " Hz, twice the filter's corner, to " +
                    std::to_string(int(std::min(band->hi, fs / 2))) + " Hz); at least " + std::to_string(kMinNoiseBins) +
                    " are needed: the record is too " +
                    (band->lo >= 0.4 * fs ? "coarse (its Nyquist frequency is below the band)" : "short") +
                    " to tell its noise from a model error; give a longer or finer record");
    }
    const double white_var = median(ratio) / std::log(2.0);
    NoiseEstimate e;
    e.white_sigma = std::sqrt(white_var);
    e.sigma = e.white_sigma * std::sqrt(band->h2);
    e.band_low_hz = band->lo;
    e.band_high_hz = band->hi;
    e.bins = int(ratio.size());
    e.effective_samples = band->effective_samples;
    e.decimation = chosen;
    e.variance = band->variance;
    for (double& v : e.variance) v *= white_var;
    return e;
}

NoiseEstimate channelNoise(const std::vector<double>& seg, const signal::TimeBase& base, int cfc,
                           const signal::TimeBase& lab, double pre_event_sigma, double repeat_sigma,
                           std::string* method) {
    NoiseEstimate e;
    double k0 = 0, k1 = -1;  // the lab's instants inside the base
    if (lab.n > 0) {
        k0 = std::ceil((base.t0 - lab.t0) / lab.dt - 1e-9);
        k1 = std::floor((base.timeAt(base.n - 1) - lab.t0) / lab.dt + 1e-9);
    }
    if (!(k1 >= k0)) {
        e = estimateNoise(seg, base.dt, cfc);
    } else {
        const signal::TimeBase in{lab.t0 + k0 * lab.dt, lab.dt, std::size_t(k1 - k0) + 1};
        e = estimateNoise(signal::resampleLinear(base, seg, in), lab.dt, cfc, base.dt);
        std::vector<double> v(base.n);
        for (std::size_t i = 0; i < v.size(); ++i) {
            const double j = std::round((base.timeAt(i) - in.t0) / in.dt);
            v[i] = e.variance[std::size_t(std::clamp(j, 0.0, double(in.n - 1)))];
        }
        e.variance = std::move(v);
    }
    std::string how = e.decimation > 1 ? "spectrum, decimated" : "spectrum";
    const auto raiseTo = [&e](double sigma) {
        const double scale = std::pow(sigma / e.sigma, 2);
        for (double& v : e.variance) v *= scale;
        e.white_sigma *= std::sqrt(scale);
        e.sigma = sigma;
    };
    if (pre_event_sigma > kPreEventExcess * e.sigma && e.sigma > 0) {
        raiseTo(pre_event_sigma);
        e.from_pre_event = true;
        how = "pre-event";
    }
    if (repeat_sigma > e.sigma && e.sigma > 0) {
        raiseTo(repeat_sigma);
        how = "repeats";
    }
    if (method) *method = how;
    return e;
}

}  // namespace thorlx::diagnose
