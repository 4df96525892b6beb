// Processing before rating: the filter class from the code (and --cfc), a
// measurement already at CFC 60 not filtered twice, resampling from 20 kHz
// and from a shifted base onto the common 10 kHz grid, time zero from the
// onset of impact (impactor first, else the largest force) or from --t0.
#include <gtest/gtest.h>

#include <cmath>

#include "compare_test_support.h"
#include "thorlx/compare/crash_test_comparison.h"
#include "thorlx/compare/processing.h"
#include "thorlx/compare/time_zero.h"
#include "thorlx/compare/totals.h"
#include "thorlx/signal/cfc_filter.h"

using namespace thorlx;
using namespace thorlx::compare;
using namespace compare_test;

namespace {

// A noisy crash pulse (deterministic "noise": a sum of high-frequency sines),
// so that filtering once or twice at CFC 60 makes a visible difference.
double raw(double t) {
    return pulse(t) + 40 * std::sin(2 * M_PI * 900 * t) + 25 * std::sin(2 * M_PI * 2300 * t + 1);
}

template <class F>
MeasuredChannel measured(const std::string& code, const std::string& unit, double t0, double dt, std::size_t n, F f) {
    MeasuredChannel m;
    m.channel = channel(code, unit, n, t0, dt, f);
    m.measured_code = code;
    m.source_name = code;
    m.file = "mem/" + code;
    for (std::size_t i = 0; i < n; ++i) m.time.push_back(t0 + static_cast<double>(i) * dt);
    return m;
}

SimulationData simulation(std::vector<Channel> channels, std::vector<std::string> quantities) {
    SimulationData s;
    s.name = "t";
    s.source = "mem";
    s.channels.t0 = 0;
    s.channels.dt = 1e-4;
    s.channels.channels = std::move(channels);
    s.quantities = std::move(quantities);
    return s;
}

MeasurementSet set(std::vector<MeasuredChannel> ch) {
    MeasurementSet m;
    m.dir = m.file = "mem";
    m.format = "csv";
    m.channels = std::move(ch);
    return m;
}

template <class F>
std::vector<double> sampled(double t0, double dt, std::size_t n, F f) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = f(t0 + static_cast<double>(i) * dt);
    return x;
}

}  // namespace

TEST(FilterClass, FollowsTheLastCharacterOfTheCode) {
    EXPECT_EQ(filterClassFromCode("11TIBILELOTHFOZA", "x"), 1000);
    EXPECT_EQ(filterClassFromCode("11TIBILELOTHFOZB", "x"), 600);
    EXPECT_EQ(filterClassFromCode("11TIBILELOTHFOZC", "x"), 180);
    EXPECT_EQ(filterClassFromCode("11TIBILELOTHFOZD", "x"), 60);
    EXPECT_EQ(filterClassFromCode("11TIBILELOTHFOZ0", "x"), 0);
    const std::string e = errorOf([] { filterClassFromCode("11TIBILELOTHFOZX", "file 'f', channel c"); });
    EXPECT_HAS(e, "file 'f', channel c");
    EXPECT_HAS(e, "'X'");
}

TEST(FilterClass, ChoiceRules) {
    // Already CFC 60: not filtered again; the simulation gets 60.
    FilterChoice f = chooseFilter("11TIBILELOTHFOZD", 600, std::nullopt, "x");
    EXPECT_EQ(f.cfc, 60);
    EXPECT_FALSE(f.filter_test);
    EXPECT_TRUE(f.filter_sim);
    EXPECT_EQ(f.test_prefiltered_cfc, 60);
    // Unfiltered: the channel table's class, both filtered.
    f = chooseFilter("11TIBILELOTHFOZ0", 600, std::nullopt, "x");
    EXPECT_EQ(f.cfc, 600);
    EXPECT_TRUE(f.filter_test);
    EXPECT_TRUE(f.filter_sim);
    // Unfiltered and the table says 0: nothing filtered.
    f = chooseFilter("D0IMPA000000VEX0", 0, std::nullopt, "x");
    EXPECT_EQ(f.cfc, 0);
    EXPECT_FALSE(f.filter_test);
    EXPECT_FALSE(f.filter_sim);
    // --cfc lower than the measurement's class: narrowed to it.
    f = chooseFilter("11TIBILELOTHFOZB", 600, 60, "x");
    EXPECT_EQ(f.cfc, 60);
    EXPECT_TRUE(f.filter_test);
    // --cfc higher than the measurement's class: the measurement cannot be widened.
    f = chooseFilter("11TIBILELOTHFOZD", 600, 180, "x");
    EXPECT_EQ(f.cfc, 60);
    EXPECT_FALSE(f.filter_test);
    EXPECT_TRUE(f.filter_sim);
    // --cfc equal: not filtered twice.
    f = chooseFilter("11TIBILELOTHFOZD", 600, 60, "x");
    EXPECT_FALSE(f.filter_test);
    // --cfc 0: nothing filtered.
    f = chooseFilter("11TIBILELOTHFOZ0", 600, 0, "x");
    EXPECT_EQ(f.cfc, 0);
    EXPECT_FALSE(f.filter_test);
    EXPECT_FALSE(f.filter_sim);
}

TEST(Processing, AMeasurementAlreadyAtCfc60IsNotFilteredTwice) {
    const std::size_t n = 1200;
    // The measurement: the raw curve filtered CFC 60 by the "lab" (code ...D).
    MeasuredChannel m = measured("11TIBILELOTHFOZD", "N", 0, 1e-4, n, raw);
    m.channel.values = signal::filterCfc(m.channel.values, 1e-4, 60);
    // The simulation: the same raw curve, unfiltered (code ...0, table CFC 600).
    Channel s = channel("11TIBILELOTHFOZ0", "N", n, 0, 1e-4, raw, 600);
    CompareOptions o;
    o.t0 = 0;
    const CrashTestComparison tc = compareCrashTest(set({m}), simulation({s}, {"lower_load_cell.Fz"}), o);
    ASSERT_EQ(tc.channels.size(), 1u);
    const ChannelComparison& c = tc.channels[0];
    EXPECT_EQ(c.cfc, 60);
    EXPECT_FALSE(c.test_filtered);
    EXPECT_EQ(c.test_prefiltered_cfc, 60);
    ASSERT_EQ(c.test.size(), n);
    const std::vector<double> once = signal::filterCfc(sampled(0, 1e-4, n, raw), 1e-4, 60);
    const std::vector<double> twice = signal::filterCfc(once, 1e-4, 60);
    double max_once = 0, max_twice = 0;
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(c.test[i], once[i]) << i;  // exactly the lab's curve
        EXPECT_NEAR(c.sim[i], once[i], 1e-9 * 1000) << i;  // the simulation filtered once, with the same class
        max_once = std::max(max_once, std::fabs(c.test[i] - once[i]));
        max_twice = std::max(max_twice, std::fabs(twice[i] - once[i]));
    }
    EXPECT_GT(max_twice, 1.0);  // filtering twice would have been visible
    EXPECT_GT(c.iso.overall, 0.999);
}

TEST(Processing, AnUnfilteredMeasurementIsFilteredWithTheTableClass) {
    const std::size_t n = 1200;
    MeasuredChannel m = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, n, raw);
    Channel s = channel("11TIBILELOTHFOZ0", "N", n, 0, 1e-4, [](double t) { return pulse(t); }, 60);
    CompareOptions o;
    o.t0 = 0;
    const CrashTestComparison tc = compareCrashTest(set({m}), simulation({s}, {"lower_load_cell.Fz"}), o);
    const ChannelComparison& c = tc.channels.at(0);
    EXPECT_EQ(c.cfc, 60);
    EXPECT_TRUE(c.test_filtered);
    const std::vector<double> want = signal::filterCfc(sampled(0, 1e-4, n, raw), 1e-4, 60);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(c.test[i], want[i]);
}

TEST(Processing, ResamplesA20kHzMeasurementOntoThe10kHzBase) {
    // 20 kHz, 60 ms, no filtering: every second sample is a 10 kHz grid point.
    MeasuredChannel m = measured("11TIBILELOTHFOZ0", "N", 0, 5e-5, 1201, [](double t) { return pulse(t); });
    Channel s = channel("11TIBILELOTHFOZ0", "N", 1200, 0, 1e-4, [](double t) { return pulse(t); }, 0);
    CompareOptions o;
    o.t0 = 0;
    o.cfc = 0;
    const ChannelComparison c = compareCrashTest(set({m}), simulation({s}, {"q"}), o).channels.at(0);
    EXPECT_DOUBLE_EQ(c.dt, 1e-4);
    EXPECT_EQ(c.t0, 0.0);
    ASSERT_EQ(c.test.size(), 601u);  // the overlap: 0 .. 60 ms
    for (std::size_t i = 0; i < c.test.size(); ++i) EXPECT_NEAR(c.test[i], pulse(1e-4 * i), 1e-9) << i;
    EXPECT_GT(c.iso.overall, 0.9999);
}

TEST(Processing, A20kHzMeasurementIsFilteredAtItsOwnRateBeforeResampling) {
    MeasuredChannel m = measured("11TIBILELOTHFOZ0", "N", 0, 5e-5, 2400, raw);
    Channel s = channel("11TIBILELOTHFOZ0", "N", 1200, 0, 1e-4, [](double t) { return pulse(t); }, 180);
    CompareOptions o;
    o.t0 = 0;
    const ChannelComparison c = compareCrashTest(set({m}), simulation({s}, {"q"}), o).channels.at(0);
    EXPECT_EQ(c.cfc, 180);
    const std::vector<double> at20 = signal::filterCfc(sampled(0, 5e-5, 2400, raw), 5e-5, 180);
    ASSERT_EQ(c.test.size(), 1200u);
    for (std::size_t i = 0; i < c.test.size(); ++i) EXPECT_NEAR(c.test[i], at20[2 * i], 1e-9) << i;
}

TEST(Processing, ResamplesFromAShiftedBaseOverTheOverlap) {
    // Measurement samples at 0.03 ms + k*0.1 ms, from -5 ms to 80 ms; the simulation 0..119.9 ms.
    const double t0 = -0.005 + 3e-5;
    MeasuredChannel m = measured("11TIBILELOTHFOZ0", "N", t0, 1e-4, 850, [](double t) { return pulse(t); });
    Channel s = channel("11TIBILELOTHFOZ0", "N", 1200, 0, 1e-4, [](double t) { return pulse(t); }, 0);
    CompareOptions o;
    o.t0 = 0;
    o.cfc = 0;
    const ChannelComparison c = compareCrashTest(set({m}), simulation({s}, {"q"}), o).channels.at(0);
    // The common base: grid times k*0.1 ms inside [0, t0 + 849*0.1 ms = 79.93 ms].
    EXPECT_EQ(c.t0, 0.0);
    EXPECT_EQ(c.test.size(), 800u);  // 0 .. 79.9 ms
    // Linear interpolation of a smooth curve: error below h^2/8 max|f''| (h = 0.1 ms).
    for (std::size_t i = 0; i < c.test.size(); ++i) EXPECT_NEAR(c.test[i], pulse(1e-4 * i), 0.5) << i;
    for (std::size_t i = 0; i < c.test.size(); ++i) EXPECT_EQ(c.sim[i], pulse(1e-4 * i)) << i;
}

TEST(Processing, CurvesThatDoNotOverlapAreAnErrorNamingTheChannelAndT0) {
    MeasuredChannel m = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 100, [](double t) { return pulse(t); });
    Channel s = channel("11TIBILELOTHFOZ0", "N", 100, 0, 1e-4, [](double t) { return pulse(t); }, 0);
    CompareOptions o;
    o.t0 = 1.0;  // the measurement is compared at t - 1 s: no overlap
    const std::string e = errorOf([&] { compareCrashTest(set({m}), simulation({s}, {"q"}), o); });
    EXPECT_HAS(e, "mem/11TIBILELOTHFOZ0");
    EXPECT_HAS(e, "--t0");
}

// ------------------------------------------------------------------ time zero

TEST(TimeZero, OnsetIsInterpolatedBetweenSamples) {
    // |x| = 0, 0, 2, 6, 10 (peak 10, threshold 0.5): crossing between t = 1 and 2 at 1 + 0.5/2.
    const std::vector<double> t = {0, 1, 2, 3, 4};
    EXPECT_DOUBLE_EQ(onsetTime(t, {0, 0, -2, -6, -10}), 1.25);
    EXPECT_DOUBLE_EQ(onsetTime(t, {3, 4, 6, 8, 10}), 0.0);  // already above at the start
    EXPECT_HAS(errorOf([&] { onsetTime(t, {0, 0, 0, 0, 0}, 0.05, "chan X"); }), "chan X");
}

TEST(TimeZero, MeasurementIsShiftedSoThatTheImpactorOnsetsCoincide) {
    // The measurement's clock runs 2.37 ms ahead: the impact starts at 12.37 ms in it, at 10 ms in the simulation.
    const double lead = 0.00237;
    auto force = [](double t) { return 3 * pulse(t - 0.004); };
    MeasuredChannel mi = measured("D0IMPA000000ACX0", "m/s**2", 0, 1e-4, 1300, [&](double t) { return pulse(t - lead); });
    MeasuredChannel mf = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 1300, [&](double t) { return force(t - lead); });
    Channel si = channel("D0IMPA000000ACX0", "m/s**2", 1200, 0, 1e-4, [](double t) { return pulse(t); }, 0);
    Channel sf = channel("11TIBILELOTHFOZ0", "N", 1200, 0, 1e-4, force, 0);
    CompareOptions o;
    o.cfc = 0;
    const CrashTestComparison tc =
        compareCrashTest(set({mf, mi}), simulation({sf, si}, {"lower_load_cell.Fz", "impactor.acceleration"}), o);
    EXPECT_EQ(tc.time_zero_method, "onset");
    EXPECT_EQ(tc.onset_channel, "D0IMPA000000ACX0");  // the impactor, although the force is larger
    EXPECT_NEAR(tc.time_shift, lead, 2e-6);
    EXPECT_NEAR(tc.test_onset - tc.sim_onset, tc.time_shift, 1e-15);
    for (const ChannelComparison& c : tc.channels) EXPECT_GT(c.iso.overall, 0.99) << c.iso_code;
}

TEST(TimeZero, WithoutAnImpactorTheLargestForceChannelIsUsed) {
    MeasuredChannel small = measured("11TIBILELOTHFOX0", "N", 0, 1e-4, 1200, [](double t) { return 0.2 * pulse(t - 0.003); });
    MeasuredChannel big = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 1200, [](double t) { return -5 * pulse(t - 0.001); });
    MeasuredChannel moment = measured("11TIBILELOTHMOY0", "Nm", 0, 1e-4, 1200, [](double t) { return 50 * pulse(t); });
    Channel sx = channel("11TIBILELOTHFOX0", "N", 1200, 0, 1e-4, [](double t) { return 0.2 * pulse(t); }, 0);
    Channel sz = channel("11TIBILELOTHFOZ0", "N", 1200, 0, 1e-4, [](double t) { return -5 * pulse(t); }, 0);
    Channel sm = channel("11TIBILELOTHMOY0", "Nm", 1200, 0, 1e-4, [](double t) { return 50 * pulse(t); }, 0);
    CompareOptions o;
    o.cfc = 0;
    const CrashTestComparison tc = compareCrashTest(set({small, big, moment}), simulation({sx, sz, sm}, {"a", "b", "c"}), o);
    EXPECT_EQ(tc.onset_channel, "11TIBILELOTHFOZ0");
    EXPECT_NEAR(tc.time_shift, 0.001, 2e-6);
}

TEST(TimeZero, UserT0ShiftsTheMeasurement) {
    MeasuredChannel m = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 1300, [](double t) { return pulse(t - 0.005); });
    Channel s = channel("11TIBILELOTHFOZ0", "N", 1200, 0, 1e-4, [](double t) { return pulse(t); }, 0);
    CompareOptions o;
    o.cfc = 0;
    o.t0 = 0.005;
    const CrashTestComparison tc = compareCrashTest(set({m}), simulation({s}, {"q"}), o);
    EXPECT_EQ(tc.time_zero_method, "user");
    EXPECT_EQ(tc.time_shift, 0.005);
    const ChannelComparison& c = tc.channels.at(0);
    EXPECT_EQ(c.t0, 0.0);
    for (std::size_t i = 0; i < c.test.size(); ++i) EXPECT_NEAR(c.test[i], pulse(1e-4 * i), 1e-3);  // pulse() steps by 1e-4 at its onset
}

TEST(TimeZero, NoImpactorAndNoForceIsAnErrorAskingForT0) {
    MeasuredChannel m = measured("11ANKLLE00THANY0", "rad", 0, 1e-4, 100, [](double t) { return pulse(t); });
    Channel s = channel("11ANKLLE00THANY0", "rad", 100, 0, 1e-4, [](double t) { return pulse(t); }, 0);
    const std::string e = errorOf([&] { compareCrashTest(set({m}), simulation({s}, {"ankle_dorsi.angle"})); });
    EXPECT_HAS(e, "--t0");
    EXPECT_HAS(e, "mem");
}

TEST(TimeZero, NoMatchingChannelAtAllIsAnError) {
    MeasuredChannel m = measured("11ANKLRI00THANY0", "rad", 0, 1e-4, 100, [](double t) { return pulse(t); });
    Channel s = channel("11ANKLLE00THANY0", "rad", 100, 0, 1e-4, [](double t) { return pulse(t); }, 0);
    const std::string e = errorOf([&] { compareCrashTest(set({m}), simulation({s}, {"ankle_dorsi.angle"})); });
    EXPECT_HAS(e, "none of its 1 channels");
    EXPECT_HAS(e, "11ANKLRI00THANY0");
}

TEST(Processing, AFlatMeasuredChannelIsListedAsUnratedNotDropped) {
    MeasuredChannel f = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 1200, [](double t) { return pulse(t); });
    MeasuredChannel flat = measured("11TIBILELOTHFOY0", "N", 0, 1e-4, 1200, [](double) { return 0.0; });
    Channel s1 = channel("11TIBILELOTHFOZ0", "N", 1200, 0, 1e-4, [](double t) { return pulse(t); }, 0);
    Channel s2 = channel("11TIBILELOTHFOY0", "N", 1200, 0, 1e-4, [](double) { return 1.0; }, 0);
    CompareOptions o;
    o.t0 = 0;
    const CrashTestComparison tc = compareCrashTest(set({f, flat}), simulation({s1, s2}, {"a", "b"}), o);
    EXPECT_EQ(tc.channels.size(), 1u);
    ASSERT_EQ(tc.unrated_channels.size(), 1u);
    EXPECT_HAS(tc.unrated_channels[0], "11TIBILELOTHFOY0");
    EXPECT_HAS(tc.unrated_channels[0], "constant");
}

// ------------------------------------------------------------------ data quality (data_quality.h)

TEST(DataQuality, ASingleBadSampleIsReplacedAndListedAndMovesNothing) {
    auto imp = [](double t) { return pulse(t); };
    auto force = [](double t) { return 3 * pulse(t - 0.002); };
    MeasuredChannel mi = measured("D0IMPA000000ACX0", "m/s**2", 0, 1e-4, 1200, imp);
    MeasuredChannel mf = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 1200, force);
    mi.channel.values[50] = -1e5;  // 5 ms, before the onset: 100 times the peak
    mf.channel.values[600] += 4e4;  // 60 ms, on the curve
    Channel si = channel("D0IMPA000000ACX0", "m/s**2", 1200, 0, 1e-4, imp, 0);
    Channel sf = channel("11TIBILELOTHFOZ0", "N", 1200, 0, 1e-4, force, 0);
    CompareOptions o;
    o.cfc = 0;
    const CrashTestComparison tc =
        compareCrashTest(set({mi, mf}), simulation({si, sf}, {"impactor.acceleration", "lower_load_cell.Fz"}), o);
    EXPECT_NEAR(tc.time_shift, 0.0, 2e-6);  // the glitch did not become time zero
    ASSERT_EQ(tc.data_quality.size(), 2u);
    ASSERT_EQ(tc.data_quality[0].spike_times.size(), 1u);
    EXPECT_NEAR(tc.data_quality[0].spike_times[0], 0.005, 1e-12);
    ASSERT_EQ(tc.data_quality[1].spike_times.size(), 1u);
    EXPECT_NEAR(tc.data_quality[1].spike_times[0], 0.060, 1e-12);
    EXPECT_HAS(tc.data_quality[1].findings.at(0), "60 ms");
    for (const ChannelComparison& c : tc.channels) EXPECT_GT(c.iso.overall, 0.99) << c.iso_code;
}

TEST(DataQuality, SmoothNoisyAndQuantizedRecordsHaveNoSpikes) {
    // A crash pulse with 900 and 2300 Hz content at 10 kHz, and a record quantized to 5 N steps.
    MeasuredChannel noisy = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 1200, raw);
    std::vector<double> x;
    EXPECT_TRUE(assessChannel(noisy, x).spike_times.empty());
    MeasuredChannel steps = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 1200,
                                     [](double t) { return 5 * std::round((0.2 * pulse(t) + 3 * std::sin(400 * t)) / 5); });
    const ChannelQuality q = assessChannel(steps, x);
    EXPECT_TRUE(q.spike_times.empty());
    EXPECT_EQ(x, steps.channel.values);  // nothing changed
    EXPECT_TRUE(q.findings.empty());
}

TEST(DataQuality, ARecordFlatAtItsLargestMagnitudeIsReportedAsClipped) {
    MeasuredChannel m = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 1200, [](double t) { return std::min(pulse(t), 700.0); });
    std::vector<double> x;
    const ChannelQuality q = assessChannel(m, x);
    EXPECT_GE(q.clipped_samples, kClipRun);
    EXPECT_DOUBLE_EQ(q.clip_level, 700.0);
    ASSERT_EQ(q.findings.size(), 1u);
    EXPECT_HAS(q.findings[0], "clipped");
    EXPECT_EQ(x, m.channel.values);  // reported, not repaired
}

TEST(DataQuality, AChannelTheLabDeclaredDefectIsListedUnratedAndOutOfTheTotals) {
    MeasuredChannel f = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 1200, [](double t) { return pulse(t); });
    MeasuredChannel bad = measured("11TIBILELOTHFOX0", "N", 0, 1e-4, 1200, [](double t) { return 0.3 * pulse(t); });
    bad.data_status = "DEFECT";
    Channel s1 = channel("11TIBILELOTHFOZ0", "N", 1200, 0, 1e-4, [](double t) { return pulse(t); }, 0);
    Channel s2 = channel("11TIBILELOTHFOX0", "N", 1200, 0, 1e-4, [](double t) { return -0.3 * pulse(t); }, 0);
    CompareOptions o;
    o.t0 = 0;
    const CrashTestComparison tc = compareCrashTest(set({f, bad}), simulation({s1, s2}, {"a", "b"}), o);
    ASSERT_EQ(tc.channels.size(), 1u);
    EXPECT_EQ(tc.channels[0].iso_code, "11TIBILELOTHFOZ0");
    ASSERT_EQ(tc.unrated_channels.size(), 1u);
    EXPECT_HAS(tc.unrated_channels[0], "11TIBILELOTHFOX0");
    EXPECT_HAS(tc.unrated_channels[0], "defect");
    ASSERT_EQ(tc.data_quality.size(), 2u);
    EXPECT_TRUE(tc.data_quality[1].excluded);
    Comparison all;
    all.tests.push_back(tc);
    computeTotals(all);
    EXPECT_GT(all.iso_total, 0.99);  // the sign-flipped defect channel is not in the total
    // Any other declared status is a finding, and the channel is rated.
    bad.data_status = "questionable";
    const CrashTestComparison tq = compareCrashTest(set({f, bad}), simulation({s1, s2}, {"a", "b"}), o);
    EXPECT_EQ(tq.channels.size(), 2u);
    EXPECT_HAS(tq.data_quality[1].findings.at(0), "questionable");
}

TEST(DataQuality, APreEventOffsetIsZeroedAndTheSimulationReferencedToRest) {
    // The lab's record starts 20 ms before its time zero and carries a 35 N offset (a preload
    // the lab zeroes out); the simulation starts at rest with 12 N of static load.
    auto force = [](double t) { return pulse(t) + 2 * std::sin(2 * M_PI * 700 * t); };
    MeasuredChannel m = measured("11TIBILELOTHFOZ0", "N", -0.020, 1e-4, 1400, [&](double t) { return force(t) + 35; });
    Channel s = channel("11TIBILELOTHFOZ0", "N", 1200, 0, 1e-4, [&](double t) { return force(t) + 12; }, 0);
    CompareOptions o;
    o.cfc = 0;
    o.t0 = 0;
    const CrashTestComparison tc = compareCrashTest(set({m}), simulation({s}, {"lower_load_cell.Fz"}), o);
    ASSERT_EQ(tc.data_quality.size(), 1u);
    const ChannelQuality& q = tc.data_quality[0];
    EXPECT_NEAR(double(q.pre_event_samples), 190, 1);  // 20 ms less the 1 ms guard of unfiltered data
    EXPECT_TRUE(q.zeroed);
    EXPECT_NEAR(q.offset, 35, 0.2);
    EXPECT_NEAR(q.pre_event_noise, 2 * std::sqrt(0.5), 0.1);
    ASSERT_EQ(tc.channels.size(), 1u);
    EXPECT_TRUE(tc.channels[0].sim_referenced);
    EXPECT_GT(tc.channels[0].iso.overall, 0.98);
    // An angle is never zeroed: its level is the measurement.
    MeasuredChannel a = measured("11ANKLLE00THANY0", "rad", -0.020, 1e-4, 1400, [](double t) { return 0.1 + 1e-4 * pulse(t); });
    std::vector<double> x;
    const ChannelQuality qa = assessChannel(a, x);
    EXPECT_NEAR(double(qa.pre_event_samples), 190, 1);
    EXPECT_FALSE(qa.zeroed);
    EXPECT_EQ(x, a.channel.values);
    // A pre-event segment that is not quiet (the impact already under way) is not used.
    MeasuredChannel early = measured("11TIBILELOTHFOZ0", "N", -0.020, 1e-4, 1400, [](double t) { return pulse(t, -0.015); });
    const ChannelQuality qe = assessChannel(early, x);
    EXPECT_FALSE(qe.zeroed);
    EXPECT_HAS(qe.findings.at(0), "not quiet");
    // A filtered record's segment ends where the zero-phase filter's response to the event
    // has died out: 10 ms ahead at CFC 60, 1 ms at CFC 600 and for raw data.
    EXPECT_DOUBLE_EQ(preEventGuard(60), 0.010);
    EXPECT_DOUBLE_EQ(preEventGuard(600), 0.001);
    EXPECT_DOUBLE_EQ(preEventGuard(0), 0.001);
    MeasuredChannel d = measured("11TIBILELOTHFOZD", "N", -0.020, 1e-4, 1400, [](double t) { return pulse(t, 0.0) + 35; });
    const ChannelQuality qd = assessChannel(d, x);
    EXPECT_NEAR(double(qd.pre_event_samples), 100, 1);
    EXPECT_TRUE(qd.zeroed);
}

// A 1 kHz lab record of the very curve the simulation gives at 10 kHz: the simulation is read
// at the lab's instants, so nothing but the lab's own sampling differs (before, the residual
// was the curve's content between the lab's samples, which its interpolation cannot have).
TEST(Processing, ACoarserMeasurementIsComparedWithTheSimulationReadAtItsInstants) {
    auto f = [](double t) { return pulse(t) + 80 * std::sin(2 * M_PI * 230 * t); };
    MeasuredChannel m = measured("11TIBILELOTHFOZ0", "N", 0, 1e-3, 121, f);
    Channel s = channel("11TIBILELOTHFOZ0", "N", 1201, 0, 1e-4, f, 0);
    CompareOptions o;
    o.cfc = 0;
    o.t0 = 0;
    const CrashTestComparison tc = compareCrashTest(set({m}), simulation({s}, {"lower_load_cell.Fz"}), o);
    const ChannelComparison& c = tc.channels.at(0);
    EXPECT_EQ(c.lab.n, 121u);
    EXPECT_DOUBLE_EQ(c.lab.dt, 1e-3);
    EXPECT_EQ(c.dt, 1e-4);  // still rated on the 10 kHz base (ISO/TS 18571)
    double worst = 0;
    for (std::size_t i = 0; i < c.test.size(); ++i) worst = std::max(worst, std::fabs(c.sim[i] - c.test[i]));
    EXPECT_LT(worst, 1e-9);
    EXPECT_GT(c.iso.overall, 0.999);
    // At the base rate itself nothing changes.
    MeasuredChannel fine = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 1201, f);
    EXPECT_EQ(compareCrashTest(set({fine}), simulation({s}, {"q"}), o).channels.at(0).lab.n, 0u);
}

// pulse() at 10 kHz over 120 ms.
static void pulseRecord(std::vector<double>& t, std::vector<double>& x) {
    for (int i = 0; i < 1200; ++i) {
        t.push_back(1e-4 * i);
        x.push_back(pulse(1e-4 * i));
    }
}

TEST(TimeZero, TwoBadSamplesAreNeitherThePeakNorTheOnset) {
    std::vector<double> t, x;
    pulseRecord(t, x);
    const double clean = onsetTime(t, x);
    x[300] = x[301] = -1e5;  // 30 ms: two samples 100 times the peak, before the impact's own peak
    EXPECT_DOUBLE_EQ(onsetTime(t, x), clean);
    EXPECT_NEAR(clean, 0.01108, 1e-4);  // pulse(): 5 % of its peak 1.08 ms after t_on = 10 ms
}

TEST(TimeZero, PreRingingOfTheOtherSignIsNoOnset) {
    // A zero-phase CFC 60 filter puts a lobe of the opposite sign before a sharp onset (7 % of
    // the peak ahead of an Achilles test's impactor pulse): the onset is the pulse's own.
    std::vector<double> t, x;
    pulseRecord(t, x);
    const double clean = onsetTime(t, x);
    double peak = 0;
    for (double v : x) peak = std::max(peak, std::fabs(v));
    const double sign = pulse(0.02) < 0 ? -1 : 1;
    for (std::size_t i = 0; i < t.size(); ++i)  // a lobe of 8 % of the peak, 5 to 1 ms before the onset
        if (t[i] > 0.005 && t[i] < 0.009) x[i] -= sign * 0.08 * peak * std::sin(M_PI * (t[i] - 0.005) / 0.004);
    EXPECT_NEAR(onsetTime(t, x), clean, 1e-9);
}

TEST(DataQuality, MainsHumInThePreEventSegmentIsFoundAndMeasured) {
    // 40 ms before time zero: a 35 N offset, 3 N of 50 Hz hum and 0.5 N of noise, then the impact.
    unsigned seed = 7;
    auto noise = [&seed] {
        seed = seed * 1103515245u + 12345u;
        return (double((seed >> 8) & 0xffff) / 65535.0 - 0.5) * std::sqrt(12.0) * 0.5;
    };
    MeasuredChannel m = measured("11TIBILELOTHFOZ0", "N", -0.040, 1e-4, 1600, [&](double t) {
        return 35 + 3 * std::sin(2 * M_PI * 50 * t + 0.3) + noise() + pulse(t);
    });
    std::vector<double> x;
    const ChannelQuality q = assessChannel(m, x);
    EXPECT_EQ(q.hum_hz, 50);
    EXPECT_NEAR(q.hum_amplitude, 3, 0.3);
    bool said = false;
    for (const auto& f : q.findings) said |= f.find("mains hum: 50 Hz") != std::string::npos;
    EXPECT_TRUE(said);
    // Without the hum nothing is said of it.
    MeasuredChannel quiet = measured("11TIBILELOTHFOZ0", "N", -0.040, 1e-4, 1600, [&](double t) { return 35 + noise() + pulse(t); });
    EXPECT_EQ(assessChannel(quiet, x).hum_hz, 0);
}

TEST(DataQuality, ADropOutIsReportedNotRepaired) {
    MeasuredChannel m = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 1200, [](double t) { return pulse(t); });
    for (std::size_t i = 150; i < 154; ++i) m.channel.values[i] = 0;  // 15.0-15.3 ms: the signal lost
    std::vector<double> x;
    const ChannelQuality q = assessChannel(m, x);
    ASSERT_EQ(q.dropout_times.size(), 1u);
    EXPECT_NEAR(q.dropout_times[0], 0.015, 1e-12);
    EXPECT_EQ(q.dropout_samples, 4u);
    EXPECT_EQ(x, m.channel.values);
}

TEST(DataQuality, AMeasurementThatMirrorsTheSimulationIsASuspectedPolarity) {
    MeasuredChannel f = measured("11TIBILELOTHFOZ0", "N", 0, 1e-4, 1200, [](double t) { return pulse(t); });
    Channel s = channel("11TIBILELOTHFOZ0", "N", 1200, 0, 1e-4, [](double t) { return -0.9 * pulse(t); }, 0);
    CompareOptions o;
    o.t0 = 0;
    const CrashTestComparison tc = compareCrashTest(set({f}), simulation({s}, {"lower_load_cell.Fz"}), o);
    ASSERT_EQ(tc.data_quality.size(), 1u);
    EXPECT_LT(tc.data_quality[0].polarity_correlation, -0.99);
    EXPECT_HAS(tc.data_quality[0].findings.back(), "suspected polarity");
    // The same sign: nothing said.
    Channel same = channel("11TIBILELOTHFOZ0", "N", 1200, 0, 1e-4, [](double t) { return 0.9 * pulse(t); }, 0);
    EXPECT_EQ(compareCrashTest(set({f}), simulation({same}, {"q"}), o).data_quality[0].polarity_correlation, 0);
}
