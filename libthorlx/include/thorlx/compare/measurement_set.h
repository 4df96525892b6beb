#pragma once
/// @file measurement_set.h
/// A measurement set: the channels of one physical test, as a folder.
///
/// Where the data are (first match wins, so a thorlx-sim run folder, which
/// holds both, reads its ISO-MME data set):
///  1. an ISO-MME data set in the folder itself (a *.mme at its top level);
///  2. an ISO-MME data set in its subfolder `iso-mme/`;
///  3. `channels.csv` in the folder (io/channel_csv.h: time column, one
///     column per channel, units row).
/// Anything else is an Error naming the folder and what was looked for.
///
/// Channels keep their own time bases (ISO-MME channels may differ in rate and
/// start; a CSV time column need not be uniform): each MeasuredChannel has its
/// own time vector, in the measurement's clock (time zero is applied later,
/// time_zero.h). Values are SI (io/units.h), negated where the mapping file
/// says so (channel_map.h). ISO-MME "Channel frequency class" is not used: the
/// filter class a measurement already has is read from its code (processing.h).
///
/// Errors (thorlx::Error naming file, channel and line): everything io refuses
/// (unknown unit, NaN/Inf, non-monotonic or duplicated time, short or long
/// rows, fewer or more values than "Number of samples", missing channel
/// files, ...), plus: a channel with fewer than 2 samples, two measured
/// channels that map to the same code.

#include <string>
#include <vector>

#include "thorlx/channel_set.h"
#include "thorlx/compare/channel_map.h"

namespace thorlx::compare {

struct MeasuredChannel {
    /// Code to match with the simulation (the mapped code, else the file's),
    /// name, SI unit and SI values (sign flipped when `negated`).
    Channel channel;
    std::string measured_code;  ///< the code the measurement writes (mapped code for a non-code CSV name)
    std::string source_name;    ///< the channel's name in the file (ISO-MME name, CSV column header)
    std::vector<double> time;   ///< s, strictly increasing, the measurement's own clock
    bool negated = false;       ///< "-" in the mapping file
    std::string file;           ///< the file it was read from
    std::string data_status;    ///< ISO-MME "Data status" as written ("" for CSV, NOVALUE or none; data_quality.h)
    /// The mean of repeated tests (repeats.h): its own uncertainty, the repeats' scatter /
    /// sqrt(n), SI; -1 for one record.
    double repeat_sigma = -1;
    /// The transducer's stated standard uncertainty (io/iso_mme.h "Sensor accuracy"): a
    /// fraction of the reading and an absolute SI value; -1 when not stated.
    double accuracy_fraction = -1, accuracy = -1;
};

struct MeasurementSet {
    std::string dir;       ///< the folder given
    std::string format;    ///< "iso-mme" or "csv"
    std::string file;      ///< the .mme or channels.csv read
    std::string test_name; ///< ISO-MME test number, else the folder name
    std::vector<MeasuredChannel> channels;
};

/// Reads the measurement set in folder @p dir (see the file comment), with the
/// mapping file @p map if given. @throws thorlx::Error (file, channel, line).
MeasurementSet readMeasurementSet(const std::string& dir, const ChannelMap* map = nullptr);

/// The data file readMeasurementSet would read in @p dir (the .mme's folder or
/// channels.csv), or empty if there is none.
std::string findMeasurementData(const std::string& dir);

}  // namespace thorlx::compare
