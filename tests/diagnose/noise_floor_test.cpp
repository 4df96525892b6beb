// The noise floor read from a residual: white noise filtered CFC 60 (what the
// synthesizer and a lab's J211 processing give) is measured without bias (the
// mean over 20 records within 5 % of the noise's standard deviation, each record
// within 30 %: a 120 ms record of 100 Hz noise holds only some 25 independent
// values), with or without a smooth model error 40 times larger on top; a smooth
// error alone reads far below its own size; bad input is refused by name.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "thorlx/diagnose/noise_floor.h"
#include "thorlx/error.h"
#include "thorlx/signal/cfc_filter.h"

using thorlx::diagnose::estimateNoise;

namespace {

const double kDt = 1e-4;

std::vector<double> filteredNoise(std::size_t n, double sigma_w, unsigned seed, int cfc, double dt = kDt) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    std::vector<double> x(n);
    for (double& v : x) v = sigma_w * normal(rng);
    return cfc > 0 ? thorlx::signal::filterCfc(x, dt, cfc) : x;
}

// Standard deviation of white noise of sigma_w after the zero-phase CFC filter.
double filteredSigma(double sigma_w, int cfc) {
    std::vector<double> h(8193, 0.0);
    h[4096] = 1;
    h = thorlx::signal::filterCfc(h, kDt, cfc);
    double s = 0;
    for (double v : h) s += v * v;
    return sigma_w * std::sqrt(s);
}

double stdev(const std::vector<double>& x) {
    double m = 0, s = 0;
    for (double v : x) m += v;
    m /= double(x.size());
    for (double v : x) s += (v - m) * (v - m);
    return std::sqrt(s / double(x.size()));
}

// A model error as the leg makes one: a damped 40 Hz response to a 5 ms pulse, filtered.
std::vector<double> smoothError(std::size_t n, double amplitude) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double t = double(i) * kDt;
        x[i] = amplitude * (std::exp(-t / 0.02) * std::sin(2 * M_PI * 40 * t) + std::exp(-std::pow((t - 0.03) / 0.005, 2)));
    }
    return thorlx::signal::filterCfc(x, kDt, 60);
}

}  // namespace

TEST(NoiseFloor, MeasuresFilteredWhiteNoise) {
    const double truth = filteredSigma(25.0, 60);
    double mean = 0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
        const auto e = estimateNoise(filteredNoise(1201, 25.0, seed, 60), kDt, 60);
        EXPECT_NEAR(e.sigma / truth, 1.0, 0.3) << "seed " << seed;
        EXPECT_GT(e.bins, 30);
        mean += e.sigma / 20;
    }
    EXPECT_NEAR(mean / truth, 1.0, 0.05);
}

TEST(NoiseFloor, MeasuresUnfilteredWhiteNoise) {
    const std::vector<double> r = filteredNoise(1201, 3.0, 11, 0);
    EXPECT_NEAR(estimateNoise(r, kDt, 0).sigma / 3.0, 1.0, 0.15);
}

TEST(NoiseFloor, ASmoothModelErrorDoesNotRaiseIt) {
    // An error 40 times the noise: the floor stays that of the noise.
    const double truth = filteredSigma(25.0, 60);
    double clean = 0, with_error = 0;
    for (unsigned seed = 1; seed <= 10; ++seed) {
        const std::vector<double> noise = filteredNoise(1201, 25.0, seed, 60);
        std::vector<double> r = smoothError(1201, 40 * truth);
        for (std::size_t i = 0; i < r.size(); ++i) r[i] += noise[i];
        clean += estimateNoise(noise, kDt, 60).sigma / 10;
        with_error += estimateNoise(r, kDt, 60).sigma / 10;
    }
    EXPECT_NEAR(with_error / clean, 1.0, 0.1);
    EXPECT_NEAR(with_error / truth, 1.0, 0.1);
}

TEST(NoiseFloor, ASmoothErrorAloneIsNotNoise) {
    const std::vector<double> r = smoothError(1201, 100.0);
    EXPECT_LT(estimateNoise(r, kDt, 60).sigma, 0.01 * stdev(r));
}

TEST(NoiseFloor, RefusesBadInput) {
    EXPECT_THROW(estimateNoise(std::vector<double>(10, 0.0), kDt, 60), thorlx::Error);
    std::vector<double> r = filteredNoise(500, 1.0, 1, 60);
    r[7] = std::nan("");
    try {
        estimateNoise(r, kDt, 60);
        FAIL() << "a NaN was accepted";
    } catch (const thorlx::Error& e) {
        EXPECT_NE(std::string(e.what()).find("sample 7"), std::string::npos) << e.what();
    }
    EXPECT_THROW(estimateNoise(filteredNoise(500, 1.0, 1, 60), 0.0, 60), thorlx::Error);
}

// A 1 kHz record: filtered there (the bilinear filter's zero at 500 Hz) or filtered at
// 10 kHz and decimated (no zero). Each is read right by its own shape, and the flatter
// whitened spectrum picks it; the wrong shape would be far off.
TEST(NoiseFloor, ReadsA1kHzRecordFilteredThereOrFilteredFinerAndDecimated) {
    double native = 0, decimated = 0, decimated_wrong_shape = 0;
    const double native_truth = stdev(filteredNoise(400000, 25.0, 99, 60, 1e-3));
    const double fine_truth = filteredSigma(25.0, 60);
    for (unsigned seed = 1; seed <= 10; ++seed) {
        const auto a = estimateNoise(filteredNoise(600, 25.0, seed, 60, 1e-3), 1e-3, 60, kDt);
        EXPECT_EQ(a.decimation, 1) << "seed " << seed;
        native += a.sigma / native_truth / 10;
        const std::vector<double> fine = filteredNoise(6000, 25.0, seed, 60);
        std::vector<double> every10;
        for (std::size_t i = 0; i < fine.size(); i += 10) every10.push_back(fine[i]);
        const auto b = estimateNoise(every10, 1e-3, 60, kDt);
        EXPECT_EQ(b.decimation, 10) << "seed " << seed;
        decimated += b.sigma / fine_truth / 10;
        decimated_wrong_shape += estimateNoise(every10, 1e-3, 60).sigma / fine_truth / 10;
    }
    EXPECT_NEAR(native, 1.0, 0.12);
    EXPECT_NEAR(decimated, 1.0, 0.12);
    EXPECT_GT(decimated_wrong_shape, 2.0);
}

TEST(NoiseFloor, RefusesARecordTooShortOrTooCoarseToReadItsNoise) {
    try {  // 10 ms at 10 kHz, CFC 60: 8 bins between 200 and 1000 Hz
        estimateNoise(filteredNoise(100, 1.0, 3, 60), kDt, 60);
        FAIL() << "a 10 ms record was read";
    } catch (const thorlx::Error& e) {
        EXPECT_NE(std::string(e.what()).find("too short"), std::string::npos) << e.what();
    }
    try {  // 1 kHz, CFC 180: the band starts at 600 Hz, above the Nyquist frequency
        estimateNoise(filteredNoise(2000, 1.0, 3, 0), 1e-3, 180);
        FAIL() << "a record too coarse for its class was read";
    } catch (const thorlx::Error& e) {
        EXPECT_NE(std::string(e.what()).find("too coarse"), std::string::npos) << e.what();
    }
}
