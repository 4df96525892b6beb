#include "thorlx/diagnose/noise_floor.h"

#include <algorithm>
#include <cmath>
#include <complex>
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

// What estimateNoise needs of the filter for one record length, interval and class,
// computed once (a diagnosis reads every channel of every test at one length): the band
// of bins read, the filter's power gain at each, its noise gain sum h^2 and the
// effective sample count.
struct FilterBand {
    double lo = 0, hi = 0, h2 = 1, effective_samples = 0;
    std::size_t k0 = 0;
    std::vector<double> gain;  // power gain at bins k0, k0 + 1, ...
};

const FilterBand& filterBand(std::size_t n, double dt, int cfc) {
    static std::mutex m;
    static std::map<std::tuple<std::size_t, double, int>, FilterBand> cache;
    const auto key = std::make_tuple(n, dt, cfc);
    {
        std::lock_guard<std::mutex> lock(m);
        auto it = cache.find(key);
        if (it != cache.end()) return it->second;
    }
    FilterBand b;
    const double fs = 1 / dt, df = fs / double(n);
    std::vector<double> h;
    b.lo = fs / 8;
    b.hi = fs / 2;
    b.effective_samples = double(n);
    if (cfc > 0) {
        h = impulseResponse(dt, cfc);
        b.h2 = 0;
        for (double v : h) b.h2 += v * v;
        b.lo = 2 * (5.0 / 3.0) * cfc;  // J211: the CFC's -3 dB corner is 5/3 CFC Hz
        // Upper edge: where the gain has fallen to 1e-8 (beyond, the record's rounding dominates).
        b.hi = b.lo;
        while (b.hi + df < fs / 2 && powerGain(h, b.hi, dt) > 1e-8) b.hi += df;
        // n / sum_k rho_k^2 with rho the filter's normalized autocorrelation
        double r0 = 0, sum = 0;
        for (double v : h) r0 += v * v;
        for (std::size_t k = 0; k < h.size(); ++k) {
            double rk = 0;
            for (std::size_t i = 0; i + k < h.size(); ++i) rk += h[i] * h[i + k];
            const double rho = rk / r0;
            sum += (k == 0 ? 1 : 2) * rho * rho;
            if (k > 0 && std::abs(rho) < 1e-6) break;
        }
        b.effective_samples = std::min(double(n), double(n) / sum);
    }
    b.k0 = std::size_t(std::ceil(b.lo / df));
    for (std::size_t k = b.k0; double(k) * df <= b.hi && k < n / 2; ++k)
        b.gain.push_back(cfc > 0 ? powerGain(h, double(k) * df, dt) : 1.0);
    std::lock_guard<std::mutex> lock(m);
    return cache.emplace(key, std::move(b)).first->second;
}

}  // namespace

NoiseEstimate estimateNoise(const std::vector<double>& residual, double dt, int cfc) {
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
    const FilterBand& band = filterBand(n, dt, cfc);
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
    if (ratio.size() < 8)
        throw Error("noise floor: the record is too short (" + std::to_string(n) + " samples) to read the noise above " +
                    std::to_string(int(band.lo)) + " Hz");
    std::nth_element(ratio.begin(), ratio.begin() + long(ratio.size() / 2), ratio.end());
    const double white_var = ratio[ratio.size() / 2] / std::log(2.0);
    NoiseEstimate e;
    e.white_sigma = std::sqrt(white_var);
    e.sigma = e.white_sigma * std::sqrt(band.h2);
    e.band_low_hz = band.lo;
    e.band_high_hz = band.hi;
    e.bins = int(ratio.size());
    e.effective_samples = band.effective_samples;
    e.variance = processingGain(n, dt, cfc);
    for (double& v : e.variance) v *= white_var;
    return e;
}

}  // namespace thorlx::diagnose
