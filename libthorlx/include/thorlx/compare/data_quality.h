#pragma once
/// @file data_quality.h
/// What a lab's channel brings with it, found and (where the standards say how)
/// dealt with before anything is compared: one ChannelQuality a measured channel,
/// in the comparison's JSON ("data_quality") and its report.
///
/// - **Declared status.** ISO-MME "Data status": `defect` (any letter case) means
///   the lab itself rejects the channel: it is read and listed, but not rated, not
///   in any total and not in any criterion (the Tibia Index of that cell is then
///   not available). Any other value but `ok` is a finding; the channel is rated.
/// - **Pre-event zeroing** (SAE J211-1, ISO 6487): a transducer channel (physical
///   dimension AC, FO or MO in its ISO code: accelerometers and load cells) with
///   a pre-event segment, at least kMinPreEventSamples samples and 1 ms ending
///   preEventGuard before the lab's time zero (t < -guard in its own clock; a
///   zero-phase filter spreads the event backwards in time), is zeroed by that segment's mean
///   before filtering, and its noise is that segment's standard deviation. Its
///   simulated partner is then referenced to its own first sample (the leg at rest
///   before contact): both curves are changes from rest, so a static load the lab
///   zeroed out (a cable's preload) is not counted as a model error. A segment
///   that is not quiet (it spans more than 5 % of the channel's peak) is not used:
///   a finding, the channel compared as delivered. Angles, displacements and
///   velocities are never zeroed (their level is the measurement).
/// - **Spikes**: a single sample that leaves both its neighbours by more than
///   kSpikeFactor times the larger of their own difference and three times the
///   record's typical sample-to-sample change (at least its quantization step; a cable or triboelectric spike)
///   is replaced by its neighbours' mean before filtering, and its time listed.
///   So one bad sample cannot move time zero (the onset's threshold is 5 % of
///   the peak) or a peak.
/// - **Mains hum**: in a quiet pre-event segment one period long or more, the 50 or 60 Hz
///   sinusoid fitted by least squares (with a mean and a linear drift) whose amplitude
///   is the larger; reported when it stands 5 standard errors above what is left and
///   is 0.1 % of the peak or more (a finding; the diagnosis's floor takes it in through
///   the pre-event scatter).
/// - **Drop-outs**: kDropoutRun or more samples held at one value, not the largest
///   magnitude, entered and left by jumps of 10 typical changes or more (a lost
///   connection or a data-logger fault): a finding, not repaired.
/// - **Suspected polarity** (crash_test_comparison.cpp, once the simulation is there): a
///   measured curve that mirrors its simulated partner (correlation -0.8 or lower): a
///   finding, the lab's sign convention to be checked (a '-' in the mapping file).
/// - **Clipping** (a range limit): the record flat at its largest magnitude for kClipRun
///   samples or more, entered or left by more than 1.5 quantization steps (its smallest
///   non-zero change; a quantized smooth peak dwells in one step): a finding, not repaired.

#include <cstddef>
#include <string>
#include <vector>

namespace thorlx::compare {

struct MeasuredChannel;

constexpr std::size_t kMinPreEventSamples = 10;
constexpr double kSpikeFactor = 10.0;
constexpr std::size_t kClipRun = 5;
constexpr std::size_t kDropoutRun = 3;

struct ChannelQuality {
    std::string code;                   ///< measured code
    std::string file;
    std::string status;                 ///< declared "Data status" as written ("" where the file has none)
    bool excluded = false;              ///< declared defect: not compared
    std::size_t pre_event_samples = 0;  ///< samples before the lab's time zero
    bool zeroed = false;                ///< the pre-event mean was removed (and the simulation referenced to rest)
    double offset = 0;                  ///< SI: the pre-event mean (removed when zeroed)
    double pre_event_noise = -1;        ///< SI: standard deviation of the pre-event segment (-1: no segment)
    std::vector<double> spike_times;    ///< s, the lab's clock: samples replaced by their neighbours' mean
    std::size_t clipped_samples = 0;    ///< samples flat at the largest magnitude (runs of kClipRun or more)
    double clip_level = 0;              ///< SI, signed
    double hum_hz = 0;                  ///< 50 or 60 when mains hum was found in the pre-event segment, else 0
    double hum_amplitude = 0;           ///< SI, its amplitude
    std::vector<double> dropout_times;  ///< s, lab clock: where each drop-out begins
    std::size_t dropout_samples = 0;    ///< samples held in drop-outs
    double polarity_correlation = 0;    ///< with the simulation; <= -0.8: suspected reversed sign (else 0)
    std::vector<std::string> findings;  ///< one sentence each, for the report
};

/// How long before the lab's time zero the pre-event segment ends, s: SAE J211's
/// filter, run forward and backward, spreads the event backwards in time (at CFC 60
/// its response 10 ms ahead of a step is below 0.5 % of it): 0.6 s / CFC, at least
/// 1 ms (also for unfiltered data, @p cfc 0: the trigger's own uncertainty).
double preEventGuard(int cfc);

/// The samples of the pre-event segment of times @p t (increasing) filtered at class
/// @p cfc: those before -preEventGuard(cfc), from the first.
std::size_t preEventSamples(const std::vector<double>& t, int cfc);

/// The channel's quality as the file comment says, and its values as they are to be
/// compared (zeroed, despiked). Throws nothing; a channel with fewer than 3 samples
/// has no spikes and no pre-event segment.
ChannelQuality assessChannel(const MeasuredChannel& mc, std::vector<double>& values);

/// A simulated curve referenced to rest: its first sample subtracted from every sample
/// (what a zeroed measurement is compared with; the residuals do the same, bit for bit).
void referenceToFirstSample(std::vector<double>& x);

}  // namespace thorlx::compare
