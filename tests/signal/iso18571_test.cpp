// Tests of the ISO/TS 18571 rating: every sub-score on curves with known
// answers, and agreement with the public reference implementation.

#include "thorlx/signal/iso18571.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "thorlx/error.h"

namespace {

using thorlx::signal::Iso18571Options;
using thorlx::signal::rateIso18571;

constexpr double kPi = 3.14159265358979323846;

double bump(double t, double c, double w) {
    const double u = (t - c) / w;
    return std::exp(-u * u);
}

/// A crash-like channel: a 5 kN pulse at 40 ms and a -1.5 kN rebound at 70 ms.
double pulse(double t) { return 5000.0 * bump(t, 0.04, 0.01) - 1500.0 * bump(t, 0.07, 0.012); }

std::vector<double> sampled(std::size_t n, double (*f)(double), double delay = 0.0, double scale = 1.0,
                            double offset = 0.0) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = scale * f(static_cast<double>(i) * 1e-4 - delay) + offset;
    return x;
}

/// Piecewise-constant blocks of 100 samples: +-1, +-1.5, +-2.
double block(std::size_t i) { return ((i / 100) % 2 == 0 ? 1.0 : -1.0) * (1.0 + 0.5 * static_cast<double>((i / 200) % 3)); }

/// Two small-integer curve pairs (numpy default_rng seeds 1 and 3, values 0..2):
/// many equal accumulated DTW costs, so the predecessor order decides the path.
const std::vector<double> kTieT1 = {1, 1, 2, 2, 0, 0, 2, 2, 0, 0, 2, 1, 0, 2, 0, 1, 1, 1, 0, 0, 2, 2, 2, 1, 2, 0, 1, 2, 0, 0};
const std::vector<double> kTieC1 = {1, 1, 2, 0, 1, 1, 2, 0, 1, 0, 0, 2, 0, 0, 1, 1, 0, 2, 2, 2, 0, 2, 0, 1, 2, 0, 2, 0, 0, 2};
const std::vector<double> kTieT3 = {1, 0, 0, 0, 0, 2, 2, 1, 0, 0, 0, 1, 1, 1, 0, 0, 2, 2, 0, 0, 1, 1, 2, 1, 1, 1, 1, 1, 0, 2};
const std::vector<double> kTieC3 = {1, 2, 2, 0, 0, 1, 1, 2, 2, 0, 2, 0, 0, 2, 2, 0, 0, 0, 0, 2, 1, 1, 0, 1, 0, 2, 1, 0, 0, 2};

/// Index-shifted Gaussian pulse (exactly the same samples, moved).
std::vector<double> indexPulse(std::size_t n, long shift) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double u = (static_cast<double>(static_cast<long>(i) - shift) - 400.0) / 60.0;
        x[i] = 1000.0 * std::exp(-u * u);
    }
    return x;
}

TEST(Iso18571, IdenticalCurvesScoreOne) {
    const auto t = sampled(1200, pulse);
    const auto r = rateIso18571(t, t);
    EXPECT_DOUBLE_EQ(r.corridor, 1.0);
    EXPECT_DOUBLE_EQ(r.phase, 1.0);
    EXPECT_DOUBLE_EQ(r.magnitude, 1.0);
    EXPECT_DOUBLE_EQ(r.slope, 1.0);
    EXPECT_DOUBLE_EQ(r.overall, 1.0);
    EXPECT_EQ(r.shift_samples, 0);
    EXPECT_EQ(r.overlap_length, 1200u);
    EXPECT_NEAR(r.correlation, 1.0, 1e-12);
    EXPECT_STREQ(thorlx::signal::iso18571Grade(r.overall), "excellent");
}

TEST(Iso18571, PureShiftLate) {
    const std::size_t n = 1000;
    const auto t = indexPulse(n, 0);
    const auto c = indexPulse(n, 50);  // simulation 50 samples (5 ms) late
    const auto r = rateIso18571(t, c);
    EXPECT_EQ(r.shift_samples, 50);
    EXPECT_EQ(r.overlap_length, 950u);
    EXPECT_DOUBLE_EQ(r.phase, (200.0 - 50.0) / 200.0);  // ((0.2N - |n|)/(0.2N))^1
    EXPECT_LT(r.corridor, 0.95);                          // unshifted curves differ
    EXPECT_NEAR(r.magnitude, 1.0, 1e-12);                 // shifted pair is identical
    EXPECT_NEAR(r.slope, 1.0, 1e-12);
    EXPECT_NEAR(r.overall, 0.4 * r.corridor + 0.2 * 0.75 + 0.2 + 0.2, 1e-12);
    const auto a = thorlx::signal::iso18571Alignment(t, c);
    EXPECT_EQ(a.test_start, 0u);
    EXPECT_EQ(a.sim_start, 50u);
}

TEST(Iso18571, PureShiftEarly) {
    const std::size_t n = 1000;
    const auto t = indexPulse(n, 0);
    const auto c = indexPulse(n, -30);
    const auto r = rateIso18571(t, c);
    EXPECT_EQ(r.shift_samples, -30);
    EXPECT_DOUBLE_EQ(r.phase, (200.0 - 30.0) / 200.0);
    EXPECT_NEAR(r.magnitude, 1.0, 1e-12);
    EXPECT_NEAR(r.slope, 1.0, 1e-12);
    const auto a = thorlx::signal::iso18571Alignment(t, c);
    EXPECT_EQ(a.test_start, 30u);
    EXPECT_EQ(a.sim_start, 0u);
}

TEST(Iso18571, ShiftBeyondLimitScoresZeroPhase) {
    // A shift of 0.2 N or more cannot score: the search stops at floor(0.2 N).
    EXPECT_DOUBLE_EQ(thorlx::signal::iso18571PhaseScore(200, 1000), 0.0);
    EXPECT_DOUBLE_EQ(thorlx::signal::iso18571PhaseScore(-200, 1000), 0.0);
    EXPECT_DOUBLE_EQ(thorlx::signal::iso18571PhaseScore(199, 1000), 1.0 / 200.0);
    EXPECT_DOUBLE_EQ(thorlx::signal::iso18571PhaseScore(0, 1000), 1.0);
    Iso18571Options o;
    o.kp = 2.0;
    EXPECT_DOUBLE_EQ(thorlx::signal::iso18571PhaseScore(100, 1000, o), 0.25);
    const auto r = rateIso18571(indexPulse(1000, 0), indexPulse(1000, 260));
    EXPECT_LE(std::labs(r.shift_samples), 200);
}

TEST(Iso18571, PureScaleOfPiecewiseConstantCurve) {
    // With constant |T| the warping cannot reduce the error: e = scale error.
    const double e = 0.1;
    std::vector<double> t(1000), c(1000);
    for (std::size_t i = 0; i < t.size(); ++i) {
        t[i] = block(i);
        c[i] = (1.0 + e) * t[i];
    }
    const auto r = rateIso18571(t, c);
    EXPECT_EQ(r.shift_samples, 0);
    EXPECT_DOUBLE_EQ(r.phase, 1.0);
    EXPECT_NEAR(r.magnitude_error, e, 1e-12);
    EXPECT_NEAR(r.magnitude, (0.5 - e) / 0.5, 1e-12);  // 0.8
    EXPECT_NEAR(r.slope_error, e, 1e-12);
    EXPECT_NEAR(r.slope, (2.0 - e) / 2.0, 1e-12);      // 0.95
    // Corridor: |C - T| = 0.1 |T| in {0.1, 0.15, 0.2}; max|T| = 2 puts the
    // inner corridor at 0.1 and the outer at 1.0.
    double z = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        const double d = e * std::abs(t[i]), di = 0.05 * 2.0, dout = 0.5 * 2.0;
        z += d < di ? 1.0 : std::pow((dout - d) / (dout - di), 2.0);
    }
    EXPECT_NEAR(r.corridor, z / 1000.0, 1e-12);
}

TEST(Iso18571, PureScaleOfSmoothCurve) {
    // Slope is exactly (eps_s - e)/eps_s; the magnitude error over the warped
    // pair is below the scale error (DTW pairs samples of equal value), so EM is
    // at least (eps_m - e)/eps_m.
    const double e = 0.1;
    const auto t = sampled(1200, pulse);
    const auto c = sampled(1200, pulse, 0.0, 1.0 - e);
    const auto r = rateIso18571(t, c);
    EXPECT_EQ(r.shift_samples, 0);
    EXPECT_NEAR(r.slope, (2.0 - e) / 2.0, 1e-12);
    EXPECT_GE(r.magnitude, (0.5 - e) / 0.5);
    EXPECT_LT(r.magnitude, 1.0);
}

TEST(Iso18571, ConstantOffsetCorridorHasKnownValue) {
    // |C - T| = d everywhere, max|T| = 5000: inner 250, outer 2500.
    const auto t = sampled(1200, pulse);
    const double tmax = 5000.0 * bump(0.04, 0.04, 0.01) - 1500.0 * bump(0.04, 0.07, 0.012);
    {
        const auto c = sampled(1200, pulse, 0.0, 1.0, 1000.0);
        const double di = 0.05 * tmax, dout = 0.5 * tmax;
        const double want = std::pow((dout - 1000.0) / (dout - di), 2.0);
        EXPECT_NEAR(thorlx::signal::iso18571Corridor(t, c), want, 1e-9);
        const auto r = rateIso18571(t, c);
        EXPECT_NEAR(r.corridor, want, 1e-9);
        EXPECT_EQ(r.shift_samples, 0);  // Pearson correlation ignores offsets
    }
    {
        const auto c = sampled(1200, pulse, 0.0, 1.0, 200.0);  // inside the inner corridor
        EXPECT_DOUBLE_EQ(thorlx::signal::iso18571Corridor(t, c), 1.0);
    }
    {
        const auto c = sampled(1200, pulse, 0.0, 1.0, 3000.0);  // outside the outer corridor
        EXPECT_DOUBLE_EQ(thorlx::signal::iso18571Corridor(t, c), 0.0);
    }
    Iso18571Options o;
    o.kz = 1.0;
    const auto c = sampled(1200, pulse, 0.0, 1.0, 1000.0);
    EXPECT_NEAR(thorlx::signal::iso18571Corridor(t, c, o), (0.5 * tmax - 1000.0) / (0.45 * tmax), 1e-9);
}

TEST(Iso18571, NoiseLowersSlopeMostly) {
    // 1 % of peak deterministic "noise": corridor stays ~1, phase 1, but the
    // derivative of noise is large, so slope drops the most.
    const auto t = sampled(1200, pulse);
    std::vector<double> c = t;
    unsigned long s = 12345;
    for (double& v : c) {
        s = s * 6364136223846793005UL + 1442695040888963407UL;
        v += 50.0 * (static_cast<double>(s >> 11) / 9007199254740992.0 - 0.5) * 2.0;
    }
    const auto r = rateIso18571(t, c);
    EXPECT_EQ(r.shift_samples, 0);
    EXPECT_DOUBLE_EQ(r.phase, 1.0);
    EXPECT_GT(r.corridor, 0.999);
    EXPECT_GT(r.magnitude, 0.9);
    EXPECT_LT(r.slope, r.magnitude);
    EXPECT_LT(r.slope, 0.9);
    EXPECT_GT(r.overall, 0.8);
    EXPECT_LT(r.overall, 1.0);
}

TEST(Iso18571, DtwHandCase) {
    // C is T one sample late: full-band DTW aligns them perfectly (e = 0); a
    // one-cell band (diagonal only) gives the plain point-wise error.
    const std::vector<double> t = {0, 1, 2, 1, 0, 0};
    const std::vector<double> c = {0, 0, 1, 2, 1, 0};
    EXPECT_DOUBLE_EQ(thorlx::signal::iso18571MagnitudeError(t, c, 1.0), 0.0);
    EXPECT_DOUBLE_EQ(thorlx::signal::iso18571MagnitudeError(t, c, 0.1), 4.0 / 4.0);  // r = ceil(0.6) = 1
    // Band r = ceil(0.2 * 6) = 2: |i - j| < 2 permits the one-sample warp.
    EXPECT_DOUBLE_EQ(thorlx::signal::iso18571MagnitudeError(t, c, 0.2), 0.0);
}

TEST(Iso18571, DtwTieOrderMatchesReference) {
    // dtwalign (reference) on these pairs: 0.307692..., 0.514285...; the order
    // (i,j-1) before (i-1,j) would give 0.292683 and 0.461538 instead.
    EXPECT_NEAR(thorlx::signal::iso18571MagnitudeError(kTieT1, kTieC1), 0.307692307692308, 1e-12);
    EXPECT_NEAR(thorlx::signal::iso18571MagnitudeError(kTieT3, kTieC3), 0.514285714285714, 1e-12);
}

TEST(Iso18571, SmoothedSlopeWindows) {
    // x = i^2: central differences 2i inside, 1 and 2n-3 at the ends; the
    // centred 9-point averages of the linear part are exact (i = 5 .. 14).
    std::vector<double> x(20);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i * i);
    const auto s = thorlx::signal::iso18571SmoothedSlope(x);
    ASSERT_EQ(s.size(), 20u);
    EXPECT_DOUBLE_EQ(s[0], 1.0);                       // 1-point window
    EXPECT_DOUBLE_EQ(s[1], (1.0 + 2.0 + 4.0) / 3.0);   // 3-point window
    EXPECT_DOUBLE_EQ(s[2], (1.0 + 2 + 4 + 6 + 8) / 5.0);
    EXPECT_DOUBLE_EQ(s[3], (1.0 + 2 + 4 + 6 + 8 + 10 + 12) / 7.0);
    EXPECT_DOUBLE_EQ(s[4], (1.0 + 2 + 4 + 6 + 8 + 10 + 12 + 14 + 16) / 9.0);  // 9 points, g[0] = 1
    for (std::size_t i = 5; i < 15; ++i) EXPECT_DOUBLE_EQ(s[i], 2.0 * static_cast<double>(i)) << i;
    EXPECT_DOUBLE_EQ(s[19], 37.0);                     // (19^2 - 18^2)
    EXPECT_DOUBLE_EQ(s[18], (34.0 + 36.0 + 37.0) / 3.0);
}

TEST(Iso18571, InvertedCurveRatesPoor) {
    const auto t = sampled(1200, pulse);
    const auto c = sampled(1200, pulse, 0.0, -0.5);
    const auto r = rateIso18571(t, c);
    EXPECT_LT(r.overall, 0.58);
    EXPECT_STREQ(thorlx::signal::iso18571Grade(r.overall), "poor");
}

TEST(Iso18571, Grades) {
    EXPECT_STREQ(thorlx::signal::iso18571Grade(0.95), "excellent");
    EXPECT_STREQ(thorlx::signal::iso18571Grade(0.94), "good");
    EXPECT_STREQ(thorlx::signal::iso18571Grade(0.81), "good");
    EXPECT_STREQ(thorlx::signal::iso18571Grade(0.80), "fair");
    EXPECT_STREQ(thorlx::signal::iso18571Grade(0.59), "fair");
    EXPECT_STREQ(thorlx::signal::iso18571Grade(0.58), "poor");
}

TEST(Iso18571, Errors) {
    const std::vector<double> t = {1, 2, 3, 4};
    auto mentions = [](auto f, const std::string& part) {
        try {
            f();
            ADD_FAILURE() << "no exception; expected one mentioning '" << part << "'";
        } catch (const thorlx::Error& e) {
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
        }
    };
    mentions([&] { rateIso18571(t, std::vector<double>{1, 2, 3}); }, "4 samples, simulation curve 3");
    mentions([&] { rateIso18571({1, 2}, {1, 2}); }, "at least 3");
    mentions([&] { rateIso18571(t, std::vector<double>{1, 2, NAN, 4}); }, "simulation curve sample 2");
    mentions([&] { rateIso18571(std::vector<double>{1, INFINITY, 3, 4}, t); }, "test curve sample 1");
    Iso18571Options o;
    o.w_slope = 0.3;
    mentions([&] { rateIso18571(t, t, o); }, "sum to");
    o = {};
    o.b0 = 0.01;
    mentions([&] { rateIso18571(t, t, o); }, "b0");
    o = {};
    o.max_shift_fraction = 1.5;
    mentions([&] { rateIso18571(t, t, o); }, "max_shift_fraction");
}

TEST(Iso18571, DegenerateCurves) {
    // Zero test curve: corridor counts equal samples; constant curves keep zero shift.
    const std::vector<double> zero(50, 0.0);
    const auto r = rateIso18571(zero, zero);
    EXPECT_DOUBLE_EQ(r.corridor, 1.0);
    EXPECT_EQ(r.shift_samples, 0);
    EXPECT_DOUBLE_EQ(r.magnitude, 1.0);
    EXPECT_DOUBLE_EQ(r.slope, 1.0);
    const std::vector<double> ones(50, 1.0);
    const auto q = rateIso18571(zero, ones);
    EXPECT_DOUBLE_EQ(q.corridor, 0.0);
    EXPECT_DOUBLE_EQ(q.magnitude, 0.0);
}

// Agreement with the public reference implementation: the Python rating
// rating_original.py of github.com/yeonsoo-p/ISO18571 (credited there to the
// TU Graz / OpenVT ISO18571 work: numpy corrcoef phase search, dtwalign DTW
// with unit symmetric steps and a Sakoe-Chiba window ceil(0.1 n) - 1,
// numpy.gradient slope). The expected values below were produced by running
// that code's logic (numpy 2.4, scipy 1.17, dtwalign 0.1.1) on the same curves.
struct RefCase {
    const char* name;
    double R, Z, EP, EM, ES;
    long shift;
};

const RefCase kRef[] = {
    {"late_scaled_offset", 0.8851362311, 0.8538103662, 0.8750000000, 0.8930604234, 0.9500000000, 30},
    {"different_shape", 0.8181701412, 0.8434891638, 0.8958333333, 0.9078471557, 0.6001918895, 25},
    {"ringing", 0.9264149810, 0.9996788792, 1.0000000000, 0.9387576236, 0.6939595229, 0},
    {"early_scaled", 0.8958405603, 0.8621932932, 0.8958333333, 0.9339828815, 0.9250000000, -25},
    {"inverted", 0.3332992276, 0.5945050122, 0.0000000000, 0.0000000000, 0.4774861135, 240},
    {"noise", 0.9185770460, 1.0000000000, 1.0000000000, 0.9051543674, 0.6877308625, 0},
    {"pure_scale_0.9", 0.973648499958, 0.981797056884, 1.0, 0.954648386022, 0.95, 0},
    {"square_scale_1.1", 0.915925925926, 0.914814814815, 1.0, 0.8, 0.95, 0},
    {"n1001_late41", 0.855152458392, 0.762727457050, 0.795204795205, 0.980102582657, 0.975, 41},
    {"n777_late155", 0.572270961806, 0.429390403229, 0.002574002574, 1.0, 1.0, 155},
    {"n64_early3", 0.730592763681, 0.499213345255, 0.765625, 0.913912127896, 0.975, -3},
    {"n12_hand", 0.805298639450, 0.791730967078, 1.0, 0.642857142857, 0.800174120235, 0},
    {"integer_ties_1", 0.283564852424, 0.4, 0.166666666667, 0.125, 0.326157595451, -5},
    {"integer_ties_3", 0.306666666667, 0.4, 0.666666666667, 0.066666666667, 0.0, 2},
};

void makeRefCase(const std::string& name, std::vector<double>& t, std::vector<double>& c) {
    auto fill = [&](std::size_t n) {
        t.assign(n, 0.0);
        c.assign(n, 0.0);
    };
    auto ti = [](std::size_t i) { return static_cast<double>(i) * 1e-4; };
    if (name == "square_scale_1.1") {
        fill(1000);
        for (std::size_t i = 0; i < 1000; ++i) {
            t[i] = block(i);
            c[i] = 1.1 * block(i);
        }
        return;
    }
    if (name == "n64_early3") {
        fill(64);
        for (std::size_t i = 0; i < 64; ++i) {
            const double a = static_cast<double>(i), b = static_cast<double>(i + 3);
            t[i] = std::sin(2 * kPi * a / 40) * std::exp(-a / 50);
            c[i] = 1.05 * std::sin(2 * kPi * b / 40) * std::exp(-b / 50) + 0.01;
        }
        return;
    }
    if (name == "integer_ties_1") {
        t = kTieT1;
        c = kTieC1;
        return;
    }
    if (name == "integer_ties_3") {
        t = kTieT3;
        c = kTieC3;
        return;
    }
    if (name == "n12_hand") {
        t = {0, 1, 3, 6, 8, 7, 5, 2, 0, -1, -1, 0};
        c = {0, 0, 2, 5, 8, 8, 6, 3, 1, 0, -1, -0.5};
        return;
    }
    std::size_t n = 1200;
    if (name == "n1001_late41") n = 1001;
    if (name == "n777_late155") n = 777;
    fill(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double tt = ti(i);
        t[i] = pulse(tt);
        if (name == "late_scaled_offset") c[i] = 0.9 * pulse(tt - 0.003) + 100;
        if (name == "different_shape")
            c[i] = 5200 * bump(tt, 0.042, 0.012) - 1000 * bump(tt, 0.075, 0.01) + 80 * std::sin(2 * kPi * 300 * tt);
        if (name == "ringing") c[i] = t[i] + 300 * std::sin(2 * kPi * 150 * tt) * std::exp(-tt / 0.05);
        if (name == "early_scaled") c[i] = 1.15 * pulse(tt + 0.0025);
        if (name == "inverted") c[i] = -0.5 * t[i];
        if (name == "noise") {
            const double a = static_cast<double>(i);
            c[i] = t[i] + 150 * std::sin(1.7 * a) * std::cos(0.37 * std::pow(a, 1.3));
        }
        if (name == "pure_scale_0.9") c[i] = 0.9 * t[i];
        if (name == "n1001_late41") c[i] = 0.95 * pulse(tt - 0.0041);
        if (name == "n777_late155") c[i] = pulse(tt - 0.0155);
    }
}

TEST(Iso18571, AgreesWithReferenceImplementation) {
    double worst = 0.0;
    for (const RefCase& rc : kRef) {
        SCOPED_TRACE(rc.name);
        std::vector<double> t, c;
        makeRefCase(rc.name, t, c);
        const auto r = rateIso18571(t, c);
        EXPECT_EQ(r.shift_samples, rc.shift);
        // The standard's target is 0.001; this implementation agrees to ~1e-10.
        EXPECT_NEAR(r.overall, rc.R, 1e-6);
        EXPECT_NEAR(r.corridor, rc.Z, 1e-6);
        EXPECT_NEAR(r.phase, rc.EP, 1e-6);
        EXPECT_NEAR(r.magnitude, rc.EM, 1e-6);
        EXPECT_NEAR(r.slope, rc.ES, 1e-6);
        for (double d : {r.overall - rc.R, r.corridor - rc.Z, r.phase - rc.EP, r.magnitude - rc.EM, r.slope - rc.ES})
            worst = std::max(worst, std::abs(d));
    }
    RecordProperty("worst_abs_difference", std::to_string(worst));
}

}  // namespace

// Curves the rating cannot hold (issue 13): values whose squares overflow, and
// curves whose DTW band would not fit in memory, are errors saying what to do
// (never a crash or a bad_alloc).
TEST(Iso18571, HugeValuesAndOverlongCurvesAreClearErrors) {
    std::vector<double> t(200), s(200);
    for (int i = 0; i < 200; ++i) t[i] = s[i] = std::sin(0.05 * i);
    s[17] = 1e155;
    try {
        rateIso18571(t, s);
        FAIL() << "1e155 must not be rated";
    } catch (const thorlx::Error& e) {
        EXPECT_NE(std::string(e.what()).find("simulation curve sample 17"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("overflow"), std::string::npos) << e.what();
    }
    std::vector<double> a(300000), b(300000);
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = b[i] = std::sin(1e-4 * double(i));
    try {
        rateIso18571(a, b);
        FAIL() << "300,000 samples must be refused, not allocated";
    } catch (const thorlx::Error& e) {
        EXPECT_NE(std::string(e.what()).find("300000 samples"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("resample"), std::string::npos) << e.what();
    }
}
