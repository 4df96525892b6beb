// Repeated tests (repeats.h): the naming rule, the alignment of repeats by their
// impactor onset, the mean, the scatter and the rating of repeat against repeat.
#include <gtest/gtest.h>

#include <cmath>

#include "compare_test_support.h"
#include "thorlx/calibrate/measured_crash_test.h"
#include "thorlx/compare/repeats.h"
#include "thorlx/io/iso_mme.h"

using namespace thorlx;
using namespace thorlx::compare;
using namespace compare_test;

namespace {

constexpr double kPi = 3.14159265358979323846;

// One repeat of a half-sine impact, 20 ms long, starting at `onset` in the lab's
// clock (2 ms of pre-event), its force `gain` times the nominal with an offset.
ChannelSet repeat(double onset, double gain, double offset, double spike_at = -1) {
    ChannelSet s;
    s.test_name = "heel9";
    s.t0 = -0.002;
    s.dt = 1e-4;
    auto pulse = [onset](double t) { return t < onset || t > onset + 0.01 ? 0.0 : std::sin(kPi * (t - onset) / 0.01); };
    s.channels.push_back(channel("11TIBILELOTHFOZD", "N", 200, s.t0, s.dt,
                                 [&](double t) { return offset - 3000 * gain * pulse(t); }));
    s.channels.push_back(channel("D0IMPA000000ACXD", "m/s**2", 200, s.t0, s.dt,
                                 [&](double t) { return -600 * pulse(t); }));
    if (spike_at >= 0) s.channels[1].values[std::size_t(std::lround((spike_at - s.t0) / s.dt))] += 1e5;
    return s;
}

}  // namespace

TEST(Repeats, NamesRepeatsTestUnderscoreNumber) {
    EXPECT_EQ(splitRepeatName("ball3_2"), std::make_pair(std::string("ball3"), 2));
    EXPECT_EQ(splitRepeatName("ball3_lab_12"), std::make_pair(std::string("ball3_lab"), 12));
    EXPECT_EQ(splitRepeatName("ball3").second, 0);
    EXPECT_EQ(splitRepeatName("ball3_").second, 0);
    EXPECT_EQ(splitRepeatName("ball3_0").second, 0);
    EXPECT_EQ(splitRepeatName("ball3_x1").second, 0);
    EXPECT_EQ(testOfFolderName("ball3_2", [](const std::string&) { return false; }), "ball3");
    EXPECT_EQ(testOfFolderName("ball3_2", [](const std::string& n) { return n == "ball3_2"; }), "ball3_2");
}

TEST(Repeats, FindsTheTestsFolderElseItsRepeatsInNumberOrder) {
    TempDir d;
    for (const char* n : {"heel9_10", "heel9_2", "heel9_x", "heel90_1"}) fs::create_directories(d / n);
    const auto f = findRepeatFolders(d.path.string(), "heel9");
    ASSERT_EQ(f.size(), 2u);
    EXPECT_HAS(f[0], "heel9_2");
    EXPECT_HAS(f[1], "heel9_10");
    fs::create_directories(d / "heel9");
    ASSERT_EQ(findRepeatFolders(d.path.string(), "heel9").size(), 1u);
    EXPECT_TRUE(findRepeatFolders(d.path.string(), "ball1").empty());
}

TEST(Repeats, AlignsRepeatsByTheirOnsetAveragesThemAndMeasuresTheScatter) {
    TempDir d;
    // The second repeat starts 0.35 ms later, 4 % stronger, with another offset and a spike.
    io::writeIsoMme(repeat(0.0010, 1.00, 40), (d / "heel9_1").string());
    io::writeIsoMme(repeat(0.00135, 1.04, -20, 0.008), (d / "heel9_2").string());
    const RepeatedMeasurement r = readRepeats(findRepeatFolders(d.path.string(), "heel9"), "heel9");
    ASSERT_TRUE(r.repeats.grouped());
    EXPECT_EQ(r.set.test_name, "heel9");
    EXPECT_EQ(r.repeats.onset_channel, "D0IMPA000000ACXD");
    ASSERT_EQ(r.repeats.shifts.size(), 2u);
    EXPECT_DOUBLE_EQ(r.repeats.shifts[0], 0.0);
    EXPECT_NEAR(r.repeats.shifts[1], -0.00035, 2e-5);  // its time t is the first's t + 0.35 ms
    // The mean force: the mean offset (10 N) before the event, 1.02 x nominal at the peak.
    const MeasuredChannel& fz = r.set.channels[0];
    EXPECT_NEAR(fz.channel.values.front(), 10.0, 1e-9);
    double lo = 0;
    for (double v : fz.channel.values) lo = std::min(lo, v);
    EXPECT_NEAR(lo, 10 - 3000 * 1.02, 3000 * 0.004);
    // Scatter: the 4 % gain difference (offsets are zeroed, not scatter): the std of two
    // curves a 0.04 x 3000 N apart at the peak is 0.04 x 3000 / sqrt(2) there.
    ASSERT_EQ(r.repeats.channels.size(), 2u);
    const RepeatScatter& s = r.repeats.channels[0];
    EXPECT_EQ(s.repeats, 2);
    EXPECT_GT(s.scatter_fraction, 0.005);
    EXPECT_LT(s.scatter_fraction, 0.04 / std::sqrt(2.0));
    EXPECT_GT(s.iso_between, 0.7);
    EXPECT_LT(s.iso_between, 1.0);
    // The aligned impactor channels agree but for the spike, replaced in its repeat before
    // the scatter and before the mean (where, read between samples, it would be smeared).
    EXPECT_LT(r.repeats.channels[1].scatter_fraction, 0.01);
    double imp = 0;
    for (double v : r.set.channels[1].channel.values) imp = std::max(imp, std::fabs(v));
    EXPECT_LT(imp, 601);
    ASSERT_EQ(r.repeats.findings.size(), 1u);
    EXPECT_HAS(r.repeats.findings[0], "heel9_2, D0IMPA000000ACXD: 1 single-sample spike");
}

TEST(Repeats, OneFolderIsTheSetAsItIs) {
    TempDir d;
    io::writeIsoMme(repeat(0.001, 1, 0), (d / "heel9").string());
    const RepeatedMeasurement r = readRepeats({(d / "heel9").string()}, "heel9");
    EXPECT_FALSE(r.repeats.grouped());
    EXPECT_TRUE(r.repeats.channels.empty());
    EXPECT_EQ(r.set.channels[0].channel.values.size(), 200u);
}

TEST(Repeats, ARepeatWithoutTheAligningChannelIsRefusedByName) {
    TempDir d;
    io::writeIsoMme(repeat(0.001, 1, 0), (d / "heel9_1").string());
    ChannelSet other = repeat(0.001, 1, 0);
    other.channels.pop_back();
    io::writeIsoMme(other, (d / "heel9_2").string());
    const std::string e = errorOf([&] { readRepeats(findRepeatFolders(d.path.string(), "heel9"), "heel9"); });
    EXPECT_HAS(e, "heel9_2");
    EXPECT_HAS(e, "D0IMPA000000ACXD");
}

// The fitting tools' reading (thorlx-calibrate, thorlx-diagnose, Python): folders
// ball3_1 and ball3_2 are one test, ball3, its measurement their mean.
TEST(Repeats, TheFittingToolsReadRepeatFoldersAsOneTest) {
    TempDir d;
    io::writeIsoMme(repeat(0.0010, 1.00, 0), (d / "ball3_1").string());
    io::writeIsoMme(repeat(0.0012, 1.02, 0), (d / "ball3_2").string());
    io::writeIsoMme(repeat(0.0010, 1.00, 0), (d / "heel1").string());
    const std::string scenarios = std::string(THORLX_SOURCE_DIR) + "/data/scenarios";
    const auto tests = calibrate::readMeasuredCrashTests(
        {(d / "ball3_1").string(), (d / "heel1").string(), (d / "ball3_2").string()}, scenarios, "model.urdf");
    ASSERT_EQ(tests.size(), 2u);
    EXPECT_EQ(tests[0].scenario.name, "ball3");
    EXPECT_EQ(tests[0].repeats.folders.size(), 2u);
    EXPECT_GT(tests[0].measurement.channels[0].repeat_sigma, 0);
    EXPECT_EQ(tests[1].scenario.name, "heel1");
    EXPECT_FALSE(tests[1].repeats.grouped());
    EXPECT_LT(tests[1].measurement.channels[0].repeat_sigma, 0);
    // A folder named like a repeat of a test that has no scenario is refused by name.
    io::writeIsoMme(repeat(0.001, 1, 0), (d / "ball9_1").string());
    const std::string e = errorOf([&] { calibrate::readMeasuredCrashTests({(d / "ball9_1").string()}, scenarios, "m.urdf"); });
    EXPECT_HAS(e, "ball9");
    EXPECT_HAS(e, "_<n> for a repeat");
}
