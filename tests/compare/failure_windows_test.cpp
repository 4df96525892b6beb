// Where the simulation fails, on constructed curves with known answers: the
// corridor windows (place, merging, dropping, deviation, phase), the event
// phases of a triangle pulse, the error kinds from sub-scores and from curves
// that are a pure shift, a pure scale and a changed shape.
#include <gtest/gtest.h>

#include <cmath>

#include "compare_test_support.h"
#include "thorlx/compare/channel_rating.h"
#include "thorlx/compare/error_kind.h"
#include "thorlx/compare/event_phases.h"
#include "thorlx/compare/failure_windows.h"

using namespace thorlx;
using namespace thorlx::compare;
using namespace compare_test;

namespace {

constexpr double kDt = 1e-4;

// The triangle pulse of the phase tests, exactly representable ratios:
// 0 up to sample 100, rising to 1 at 200, falling to 0 at 300, a negative
// rebound to -0.2 at 350, 0 again from 400 to 599.
std::vector<double> triangle() {
    std::vector<double> x(600, 0.0);
    for (int i = 100; i <= 200; ++i) x[i] = (i - 100) / 100.0;
    for (int i = 200; i <= 300; ++i) x[i] = (300 - i) / 100.0;
    for (int i = 300; i <= 350; ++i) x[i] = -0.2 * (i - 300) / 50.0;
    for (int i = 350; i <= 400; ++i) x[i] = -0.2 * (400 - i) / 50.0;
    return x;
}

// sim = test + dev on [first, last] (inclusive sample indices).
std::vector<double> withDeviation(std::vector<double> x, int first, int last, double dev) {
    for (int i = first; i <= last; ++i) x[i] += dev;
    return x;
}

}  // namespace

// ------------------------------------------------------------------ phases

TEST(EventPhases, TrianglePulse) {
    const std::vector<EventPhase> p = eventPhases(triangle());
    ASSERT_EQ(p.size(), 600u);
    // onset: first |T| > 5 % (sample 105 is exactly 0.05, not above)
    for (int i = 0; i <= 105; ++i) EXPECT_EQ(p[i], EventPhase::PreImpact) << i;
    for (int i = 106; i < 190; ++i) EXPECT_EQ(p[i], EventPhase::Loading) << i;
    // peak: |T| >= 90 % around the max: samples 190..210
    for (int i = 190; i <= 210; ++i) EXPECT_EQ(p[i], EventPhase::Peak) << i;
    // unloading: until |T| < 5 %: from sample 296 on (295 is exactly 0.05)
    for (int i = 211; i <= 295; ++i) EXPECT_EQ(p[i], EventPhase::Unloading) << i;
    for (int i = 296; i < 600; ++i) EXPECT_EQ(p[i], EventPhase::Rebound) << i;

    const std::vector<PhaseSpan> s = phaseSpans(p);
    ASSERT_EQ(s.size(), 5u);
    EXPECT_EQ(s[1].phase, EventPhase::Loading);
    EXPECT_EQ(s[1].first, 106u);
    EXPECT_EQ(s[1].last, 189u);
    EXPECT_EQ(s[4].phase, EventPhase::Rebound);
    EXPECT_EQ(s[4].last, 599u);
}

TEST(EventPhases, NegativePulsesUseTheMagnitude) {
    std::vector<double> x = triangle();
    for (double& v : x) v = -3 * v;
    const std::vector<EventPhase> p = eventPhases(x);
    EXPECT_EQ(p[105], EventPhase::PreImpact);
    EXPECT_EQ(p[106], EventPhase::Loading);
    EXPECT_EQ(p[200], EventPhase::Peak);
    EXPECT_EQ(p[250], EventPhase::Unloading);
    EXPECT_EQ(p[340], EventPhase::Rebound);
}

TEST(EventPhases, EmptyPhasesAndFlatCurves) {
    // Starts loaded, never unloads: no pre-impact, no rebound.
    std::vector<double> x(100);
    for (int i = 0; i < 100; ++i) x[i] = 0.5 + i / 100.0;  // max at the end
    const std::vector<EventPhase> p = eventPhases(x);
    EXPECT_EQ(p.front(), EventPhase::Loading);
    EXPECT_EQ(p.back(), EventPhase::Peak);
    for (EventPhase q : p) {
        EXPECT_NE(q, EventPhase::PreImpact);
        EXPECT_NE(q, EventPhase::Rebound);
    }
    for (EventPhase q : eventPhases(std::vector<double>(50, 0.0))) EXPECT_EQ(q, EventPhase::PreImpact);
}

// ------------------------------------------------------------------ windows

TEST(FailureWindows, AWindowAtAKnownPlaceInTheRightPhase) {
    const std::vector<double> t = triangle();  // max |T| = 1: inner 0.05, outer 0.5
    // 0.2 between samples 150 and 170 (loading): outside the inner corridor only.
    // 0.8 between samples 240 and 250 (unloading): outside both.
    std::vector<double> c = withDeviation(withDeviation(t, 150, 170, 0.2), 240, 250, 0.8);
    const std::vector<EventPhase> ph = eventPhases(t);
    const double t0 = 0.002;
    const std::vector<FailureWindow> w = failureWindows(t, c, t0, kDt, ph);
    ASSERT_EQ(w.size(), 3u);
    EXPECT_EQ(w[0].corridor, Corridor::Inner);
    EXPECT_DOUBLE_EQ(w[0].t_start, t0 + 150 * kDt);
    EXPECT_DOUBLE_EQ(w[0].t_end, t0 + 170 * kDt);
    EXPECT_EQ(w[0].phase, EventPhase::Loading);
    EXPECT_NEAR(w[0].max_deviation, 0.2, 1e-12);
    EXPECT_EQ(w[1].corridor, Corridor::Inner);  // inner before outer at the same start
    EXPECT_EQ(w[2].corridor, Corridor::Outer);
    for (int k = 1; k <= 2; ++k) {
        EXPECT_DOUBLE_EQ(w[k].t_start, t0 + 240 * kDt);
        EXPECT_DOUBLE_EQ(w[k].t_end, t0 + 250 * kDt);
        EXPECT_EQ(w[k].phase, EventPhase::Unloading);
        EXPECT_NEAR(w[k].max_deviation, 0.8, 1e-12);
    }
}

TEST(FailureWindows, ThePhaseIsThatOfTheLargestDeviation) {
    const std::vector<double> t = triangle();
    std::vector<double> c = withDeviation(t, 180, 200, 0.1);  // loading into the peak
    c[183] += 0.3;  // the largest deviation is in loading
    const std::vector<FailureWindow> w = corridorWindows(t, c, 0, kDt, 0.05, Corridor::Inner, eventPhases(t));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0].phase, EventPhase::Loading);
    EXPECT_NEAR(w[0].max_deviation, 0.4, 1e-12);
    c[198] += 0.5;  // now in the peak
    EXPECT_EQ(corridorWindows(t, c, 0, kDt, 0.05, Corridor::Inner, eventPhases(t)).at(0).phase, EventPhase::Peak);
}

TEST(FailureWindows, WindowsCloserThan1msAreMerged) {
    const std::vector<double> t(1000, 0.0);
    const std::vector<EventPhase> none;
    // gap of 9 samples (0.9 ms): merged
    std::vector<double> c = withDeviation(withDeviation(t, 100, 120, 1.0), 129, 150, 1.0);
    std::vector<FailureWindow> w = corridorWindows(t, c, 0, kDt, 0.5, Corridor::Inner, none);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_DOUBLE_EQ(w[0].t_start, 100 * kDt);
    EXPECT_DOUBLE_EQ(w[0].t_end, 150 * kDt);
    // gap of exactly 10 samples (1 ms): not merged
    c = withDeviation(withDeviation(t, 100, 120, 1.0), 130, 150, 1.0);
    w = corridorWindows(t, c, 0, kDt, 0.5, Corridor::Inner, none);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_DOUBLE_EQ(w[1].t_start, 130 * kDt);
}

TEST(FailureWindows, WindowsShorterThanHalfAMillisecondAreDropped) {
    const std::vector<double> t(1000, 0.0);
    const std::vector<EventPhase> none;
    // 5 samples: 0.4 ms from first to last: dropped; 6 samples: 0.5 ms: kept.
    std::vector<double> c = withDeviation(withDeviation(t, 100, 104, 1.0), 300, 305, 1.0);
    std::vector<FailureWindow> w = corridorWindows(t, c, 0, kDt, 0.5, Corridor::Outer, none);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_DOUBLE_EQ(w[0].t_start, 300 * kDt);
    EXPECT_DOUBLE_EQ(w[0].t_end, 305 * kDt);
    EXPECT_EQ(w[0].corridor, Corridor::Outer);
    // A single sample: dropped.
    c = withDeviation(t, 500, 500, 9.0);
    EXPECT_TRUE(corridorWindows(t, c, 0, kDt, 0.5, Corridor::Inner, none).empty());
}

TEST(FailureWindows, MergingComesBeforeDropping) {
    // Three runs of 3 samples, 3 apart: each alone would be dropped, together they are 1.4 ms.
    const std::vector<double> t(1000, 0.0);
    std::vector<double> c = t;
    for (int s : {200, 206, 212})
        for (int i = s; i < s + 3; ++i) c[i] = 1.0;
    const std::vector<FailureWindow> w = corridorWindows(t, c, 0, kDt, 0.5, Corridor::Inner, {});
    ASSERT_EQ(w.size(), 1u);
    EXPECT_DOUBLE_EQ(w[0].t_start, 200 * kDt);
    EXPECT_DOUBLE_EQ(w[0].t_end, 214 * kDt);
}

TEST(FailureWindows, TheHalfWidthIsExclusiveAndRelativeToMaxAbsT) {
    std::vector<double> t = triangle();
    for (double& v : t) v *= -200;  // max |T| = 200: inner 10, outer 100
    std::vector<double> c = withDeviation(t, 100, 200, 10.0);  // exactly on the inner edge: inside
    EXPECT_TRUE(failureWindows(t, c, 0, kDt, eventPhases(t)).empty());
    c = withDeviation(t, 100, 200, -10.5);
    const std::vector<FailureWindow> w = failureWindows(t, c, 0, kDt, eventPhases(t));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0].corridor, Corridor::Inner);
}

TEST(FailureWindows, LengthsMustAgree) {
    EXPECT_HAS(errorOf([] { corridorWindows({1, 2, 3}, {1, 2}, 0, kDt, 0.1, Corridor::Inner, {}); }), "samples");
}

// -------------------------------------------------------------- error kinds

TEST(ErrorKind, FromSubScores) {
    signal::Iso18571Result r;
    r.overall = 0.95;
    r.phase = 0.5;  // excellent overall: no kind, whatever the sub-scores
    EXPECT_EQ(errorKind(r), ErrorKind::None);
    r.overall = 0.94;  // not above 0.94
    r.phase = 0.6;
    r.magnitude = 0.9;
    r.slope = 0.8;
    EXPECT_EQ(errorKind(r), ErrorKind::Phase);
    r.phase = 0.9;
    r.magnitude = 0.3;
    EXPECT_EQ(errorKind(r), ErrorKind::Magnitude);
    r.magnitude = 0.9;
    r.slope = 0.1;
    EXPECT_EQ(errorKind(r), ErrorKind::Shape);
    // ties: phase, magnitude, shape
    r.phase = r.magnitude = r.slope = 0.5;
    EXPECT_EQ(errorKind(r), ErrorKind::Phase);
    r.phase = 0.9;
    EXPECT_EQ(errorKind(r), ErrorKind::Magnitude);
    // all sub-scores perfect, corridor low: magnitude
    r.phase = r.magnitude = r.slope = 1.0;
    r.overall = 0.7;
    EXPECT_EQ(errorKind(r), ErrorKind::Magnitude);
    EXPECT_STREQ(toString(ErrorKind::Shape), "shape");
    EXPECT_STREQ(toString(EventPhase::PreImpact), "pre-impact");
}

namespace {

ChannelComparison rated(double (*test)(double), double (*sim)(double)) {
    ChannelComparison c;
    c.iso_code = "11TIBILELOTHFOZD";
    c.t0 = 0;
    c.dt = kDt;
    for (int i = 0; i < 1200; ++i) {
        c.test.push_back(test(i * kDt));
        c.sim.push_back(sim(i * kDt));
    }
    rateChannel(c);
    return c;
}

double base(double t) { return pulse(t, 0.01, 1000, 0.012); }

}  // namespace

TEST(ErrorKind, FromCurves) {
    const ChannelComparison same = rated(base, base);
    EXPECT_NEAR(same.iso.overall, 1.0, 1e-12);
    EXPECT_EQ(same.error_kind, ErrorKind::None);
    EXPECT_TRUE(same.windows.empty());

    const ChannelComparison late = rated(base, [](double t) { return base(t - 0.012); });
    EXPECT_EQ(late.error_kind, ErrorKind::Phase) << late.iso.phase << " " << late.iso.magnitude << " " << late.iso.slope;
    EXPECT_GT(late.time_of_peak_error, 0.011);

    const ChannelComparison small = rated(base, [](double t) { return 0.6 * base(t); });
    EXPECT_EQ(small.error_kind, ErrorKind::Magnitude)
        << small.iso.phase << " " << small.iso.magnitude << " " << small.iso.slope;
    EXPECT_NEAR(small.peak_error, -0.4, 1e-12);

    const ChannelComparison wiggly =
        rated(base, [](double t) { return base(t) + 60 * std::sin(2 * M_PI * 400 * t) * (t > 0.01); });
    EXPECT_EQ(wiggly.error_kind, ErrorKind::Shape)
        << wiggly.iso.phase << " " << wiggly.iso.magnitude << " " << wiggly.iso.slope;

    // rateChannel fills the per-sample data the report draws.
    EXPECT_EQ(small.phases.size(), 1200u);
    EXPECT_EQ(small.inner_half_width.size(), 1200u);
    double m = 0;
    for (double v : small.test) m = std::max(m, std::fabs(v));
    EXPECT_DOUBLE_EQ(small.inner_half_width[0], 0.05 * m);
    EXPECT_DOUBLE_EQ(small.outer_half_width[0], 0.5 * m);
    ASSERT_FALSE(small.windows.empty());
    EXPECT_EQ(small.windows.front().corridor, Corridor::Inner);
}
