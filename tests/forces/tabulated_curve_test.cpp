#include <cmath>

#include <gtest/gtest.h>

#include "thorlx/forces/tabulated_curve.h"

using thorlx::TabulatedCurve;

namespace {
TabulatedCurve stop() { return TabulatedCurve({-0.6, -0.3, 0, 0.2, 0.4, 0.6}, {-90, -10, 0, 6, 40, 150}); }
}

TEST(TabulatedCurve, PassesThroughItsPoints) {
    const TabulatedCurve c = stop();
    for (std::size_t i = 0; i < c.xs().size(); ++i) EXPECT_NEAR(c.value(c.xs()[i]), c.ys()[i], 1e-12);
}

TEST(TabulatedCurve, MonotoneDataGiveAMonotoneCurveWithoutOvershoot) {
    const TabulatedCurve c = stop();
    double prev = c.value(-0.6);
    for (double x = -0.6; x <= 0.6; x += 1e-4) {
        const double v = c.value(x);
        EXPECT_GE(v, prev - 1e-12) << "at x = " << x;
        prev = v;
    }
    EXPECT_GE(c.slope(0.1), 0);
}

TEST(TabulatedCurve, IsC1AtTheKnots) {
    const TabulatedCurve c = stop();
    for (double k : {-0.3, 0.0, 0.2, 0.4}) EXPECT_NEAR(c.slope(k - 1e-9), c.slope(k + 1e-9), 1e-5 * (1 + std::abs(c.slope(k))));
}

TEST(TabulatedCurve, SlopeIsTheDerivativeOfValue) {
    const TabulatedCurve c = stop();
    for (double x : {-0.7, -0.45, -0.1, 0.1, 0.3, 0.55, 0.8}) {
        const double h = 1e-6;
        EXPECT_NEAR(c.slope(x), (c.value(x + h) - c.value(x - h)) / (2 * h), 1e-4 * (1 + std::abs(c.slope(x))));
    }
}

TEST(TabulatedCurve, IntegralFromZeroMatchesQuadratureInsideAndBeyondTheTable) {
    const TabulatedCurve c = stop();
    for (double x : {-0.8, -0.5, -0.2, 0.0, 0.15, 0.35, 0.6, 0.9}) {
        // Simpson with many panels.
        const int n = 20000;
        const double h = x / n;
        double s = 0;
        for (int i = 0; i <= n; ++i) s += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * c.value(i * h);
        s *= h / 3;
        EXPECT_NEAR(c.integralFromZero(x), s, 1e-8 * (1 + std::abs(s))) << "x = " << x;
    }
}

TEST(TabulatedCurve, ContinuesLinearlyBeyondTheTable) {
    const TabulatedCurve c = stop();
    const double m = c.slope(0.6);
    EXPECT_NEAR(c.value(0.7), 150 + 0.1 * m, 1e-9);
    EXPECT_NEAR(c.slope(2.0), m, 1e-12);
}

TEST(TabulatedCurve, DetectsDecreasingData) {
    EXPECT_TRUE(stop().isNonDecreasing());
    EXPECT_FALSE(TabulatedCurve({0, 1, 2}, {0, 2, 1}).isNonDecreasing());
}

// A state gone bad (NaN, say from a host throwing the knee at 1e300 m/s) gives NaN, the
// integrator's signal to fail the step, never an index computed from it (Simbody Release
// builds do not check their states for NaN before the force elements see them).
TEST(TabulatedCurve, ANaNArgumentGivesNaN) {
    const TabulatedCurve c({0.0, 1.0, 2.0}, {0.0, 1.0, 4.0});
    const double nan = std::nan("");
    EXPECT_TRUE(std::isnan(c.value(nan)));
    EXPECT_TRUE(std::isnan(c.slope(nan)));
    EXPECT_TRUE(std::isnan(c.curvature(nan)));
    EXPECT_TRUE(std::isnan(c.integralFromZero(nan)));
}
