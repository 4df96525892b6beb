#pragma once
/// @file repeats.h
/// Repeated tests: several measurement sets of one test condition, and what they
/// say together (issue 26): the condition's response (their mean), its noise and
/// the test-to-test scatter, the floor no model of the dummy can beat.
///
/// **Naming rule.** The measurement of test T in a folder DIR is DIR/T if that
/// folder exists; otherwise the repeats DIR/T_1, DIR/T_2, ... (T, an underscore,
/// a whole number; every such folder, in the numbers' order, gaps allowed). A
/// folder given by its own path (thorlx-calibrate, thorlx-diagnose) names its
/// test the same way: "ball3_2" is repeat 2 of ball3 when there is no scenario
/// "ball3_2"; folders of one test are one group.
///
/// **Alignment.** Each repeat is put on the first repeat's clock by the onset of
/// its impactor accelerometer (the code's location IMPA and dimension AC; failing
/// that the force channel with the largest peak, the same code in every repeat),
/// found as time_zero.h finds it, on the channel zeroed and despiked as
/// data_quality.h says, then refined by the whole pulse: the shift within 0.5 ms of
/// the onsets' that minimises the squared difference of the two curves from 2 ms
/// before to 20 ms after the first's onset (to a tenth of a sample; an onset alone
/// moves with the hum and noise at its threshold). A repeat without that channel is
/// an Error naming it.
///
/// **The mean.** Every channel the first repeat has is averaged, sample by sample
/// at the first repeat's instants within the span all repeats cover (the others
/// read there by linear interpolation), over the repeats that have it and do not
/// declare it defect (a channel every repeat declares defect stays defect). The
/// values averaged are as delivered but for spikes, replaced in each repeat first
/// (Repeats::findings; read between samples, a spike would be smeared over two and
/// no longer be one): the comparison of the mean zeroes it as it would one record
/// (zeroing is linear, so the mean's offset is the mean of the offsets).
///
/// **Scatter** (per channel, two repeats or more): the sample standard deviation
/// across repeats of the zeroed, despiked, aligned curves, RMS over t >= 0 (the
/// event, the lab's time zero on); as a fraction of the mean curve's peak; and the
/// ISO/TS 18571 rating of each repeat against each other one, their mean: what a
/// model exact for one test scores against another, so a model's rating above it
/// is not to be asked for. The mean curve's own uncertainty is scatter / sqrt(n).

#include <string>
#include <vector>

#include "thorlx/compare/measurement_set.h"

namespace thorlx::compare {

struct RepeatScatter {
    std::string code;            ///< measured code
    std::string unit;            ///< SI
    int repeats = 0;             ///< repeats that have the channel and do not declare it defect
    double scatter_rms = 0;      ///< SI: RMS over t >= 0 of the across-repeat standard deviation
    double peak = 0;             ///< SI: max |mean| over t >= 0
    double scatter_fraction = 0; ///< scatter_rms / peak (0 when the peak is 0)
    double iso_between = -1;     ///< mean ISO 18571 overall of repeat against repeat (-1: not rated)
};

struct Repeats {
    std::vector<std::string> folders;  ///< the repeats' folders, in order (one: no repeats)
    std::vector<std::string> files;    ///< their data files
    std::string onset_channel;         ///< code that aligned them
    std::vector<double> shifts;        ///< s: repeat k's time t is the first repeat's t + shifts[k]
    std::vector<RepeatScatter> channels;  ///< in the first repeat's channel order; empty with one repeat
    /// Spikes replaced in a repeat before averaging, "folder, code: finding" (data_quality.h).
    std::vector<std::string> findings;
    bool grouped() const { return folders.size() > 1; }
};

/// A test's measurement: one set, or the mean of its repeats, with what the repeats say.
struct RepeatedMeasurement {
    MeasurementSet set;  ///< the single set as read, or the mean (dir and file: the first repeat's; test_name: T)
    Repeats repeats;
};

/// The folders of test @p test in @p dir by the naming rule; empty if there are none.
std::vector<std::string> findRepeatFolders(const std::string& dir, const std::string& test);

/// The test a folder's name names: "ball3_2" -> "ball3" when @p is_test("ball3_2")
/// is false and the name is T_N; else the name itself. (@p is_test says whether a
/// scenario of that name exists.)
template <class IsTest>
std::string testOfFolderName(const std::string& name, const IsTest& is_test);

/// Reads the repeats in @p folders (one or more, of one test) and makes of them the
/// test's measurement (the file comment). @throws thorlx::Error naming the folder
/// for everything readMeasurementSet refuses, a repeat without the aligning channel,
/// or repeats that do not overlap in time.
RepeatedMeasurement readRepeats(const std::vector<std::string>& folders, const std::string& test,
                                const ChannelMap* map = nullptr);

/// "ball3_2" -> {"ball3", 2}; a name that is not T_N -> {name, 0}.
std::pair<std::string, int> splitRepeatName(const std::string& name);

template <class IsTest>
std::string testOfFolderName(const std::string& name, const IsTest& is_test) {
    if (is_test(name)) return name;
    const auto [test, n] = splitRepeatName(name);
    return n > 0 ? test : name;
}

}  // namespace thorlx::compare
