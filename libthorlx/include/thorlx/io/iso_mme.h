#pragma once
/// @file iso_mme.h
/// Reading and writing ISO/TS 13499 (ISO-MME) data sets.
///
/// An ISO-MME data set is a folder:
///
///     <dir>/<test>.mme              test header: "Key<padding>:value" lines
///     <dir>/Channel/<test>.chn      channel list
///     <dir>/Channel/<test>.001      one file per channel: header lines, then
///     <dir>/Channel/<test>.002      one sample value per line
///     ...
///
/// The layout follows the public examples of the format (the pyisomme test
/// data sets, the BASt side-impact headers and channel files quoted in public
/// readers, the sdata ISO-MME exporter): keys are padded with blanks to 28
/// characters, then ':' and the value; "NOVALUE" marks an absent value; items
/// end with CR/LF, as the standard asks.
///
/// What writeIsoMme writes
/// -----------------------
/// <test>.mme, in this order:
///     Data format edition number  :1.6
///     Laboratory name             :<laboratory_name or NOVALUE>
///     Laboratory test ref. number :<test number>
///     Title                       :<title or NOVALUE>
///     Medium No./number of media  :1/1
///     Timestamp                   :<timestamp or NOVALUE>
///     Type of the test            :<test_type or NOVALUE>
///     Date of the test            :<test_date or NOVALUE>
///     Number of test objects      :<distinct test-object digits of the codes>
///     <each of IsoMmeHeader::fields, in order, e.g. "Comments :...">
/// Channel/<test>.chn:
///     Instrumentation standard    :<instrumentation_standard>
///     Number of channels          :<n>
///     Name of channel 001         :<code> / <name>          (or just <code>)
/// Channel/<test>.NNN (NNN = 001, 002, ... in ChannelSet order):
///     Test object number          :<code[0] when a digit, else NOVALUE>
///     Name of the channel         :<name or NOVALUE>
///     Laboratory channel code     :<code>
///     Customer channel code       :NOVALUE
///     Channel code                :<code>
///     Comments                    :thorlx frame: <frame>     (only when frame is set)
///     Direction                   :<code[14]>
///     Dimension                   :<code[12..13]>
///     Channel frequency class     :<cfc, or NOVALUE when 0>
///     Unit                        :<unit as in the Channel>
///     Reference system            :<local when a frame is set, else NOVALUE>
///     Sampling interval           :<dt>
///     Time of first sample        :<t0>
///     Number of samples           :<n>
///     Reference channel           :implicit
///     Data source                 :<data_source>
///     Data status                 :ok
///     First global maximum value  :...   Time of maximum value :...
///     First global minimum value  :...   Time of minimum value :...
///     <one value per line>
/// Numbers are written in the shortest form that reads back to the identical
/// double (std::to_chars; plain decimals such as 0.0001 unless the exponent
/// form is more than two characters shorter), so a round trip is exact. <test> is the test number
/// with characters outside [A-Za-z0-9_.-] replaced by '_'.
///
/// What the readers accept
/// -----------------------
/// - a data-set folder (holding exactly one *.mme at its top level) or the
///   .mme file itself; the channel folder "Channel" (any letter case) beside
///   it; the list "<mme stem>.chn" (any case), or the only *.chn there;
///   channel files "<chn stem>.NNN" with NNN the number in "Name of channel NNN".
/// - "Key:value" lines with any blanks or tabs around key and value; keys
///   compared ignoring case and repeated blanks; LF or CR/LF; a UTF-8 BOM.
/// - Channel files: the header is every line up to the first line without a
///   ':'; from there on each non-blank line is one decimal number. Required
///   header fields: "Time of first sample", "Sampling interval" (> 0), "Unit"
///   (one of units.h, converted to SI), "Number of samples" (must equal the
///   values found). "Channel code" (or, without it, the code in the .chn)
///   must be a 16-character ISO code and the two must agree.
///   "Channel frequency class" sets Channel::cfc (NOVALUE: 0); a
///   "Comments :thorlx frame: ..." line sets Channel::frame (otherwise a
///   "Reference system" value does).
/// - Refused, with an Error naming file, channel, line, the value and what was
///   expected: missing files, fields or channels; explicit time reference
///   channels; unknown units; NaN or Inf (also written "nan", "inf"); values
///   that are not numbers; fewer or more values than "Number of samples";
///   duplicated channel codes; a .chn whose "Number of channels" disagrees with
///   its list.
///
/// Channels of one data set may have different sampling rates or time bases.
/// readIsoMmeChannels returns each channel with its own (t0, dt); readIsoMme
/// needs one common time base and throws naming the first channel that differs.

#include <string>
#include <utility>
#include <vector>

#include "thorlx/channel_set.h"

namespace thorlx::io {

/// Test-level information of a data set (the .mme file and set-wide settings).
struct IsoMmeHeader {
    std::string test_number;      ///< "Laboratory test ref. number" and file stem; empty: ChannelSet::test_name
    std::string title;            ///< "Title"
    std::string laboratory_name;  ///< "Laboratory name"
    std::string test_type;        ///< "Type of the test"
    std::string test_date;        ///< "Date of the test", e.g. "2024-05-14"
    std::string timestamp;        ///< "Timestamp" (when the data set was made)
    std::string data_format_edition = "1.6";  ///< "Data format edition number"
    std::string instrumentation_standard = "SAE J211";  ///< .chn "Instrumentation standard"
    /// "Data source" written into every channel file: one of the standard's
    /// transducer, calculation, camera, simulation, parameter. Readers report
    /// it per channel (SampledChannel::data_source), not here.
    std::string data_source = "simulation";
    /// Further .mme lines in order, e.g. {"Comments", "time zero at ball contact"};
    /// keys may repeat. Keys written from the members above are refused here.
    std::vector<std::pair<std::string, std::string>> fields;
};

/// One channel with its own time base, as stored (values converted to SI).
struct SampledChannel {
    Channel channel;          ///< code, name, SI unit, cfc, frame and values
    double t0 = 0.0;          ///< "Time of first sample", s
    double dt = 0.0;          ///< "Sampling interval", s
    std::string source_unit;  ///< the unit as written in the file
    std::string data_source;  ///< "Data source" (empty when NOVALUE or absent)
    std::string data_status;  ///< "Data status" as written, e.g. "ok", "defect" (empty when NOVALUE or absent)
    /// "Sensor accuracy" (not an ISO/TS 13499 field; libthorlx reads it when a lab writes it):
    /// the transducer's stated standard uncertainty, "0.5 %" (of the reading: a fraction here)
    /// or "2 N" (a value in a unit of the channel's dimension: SI here); -1 when absent.
    double accuracy_fraction = -1, accuracy = -1;
    std::string file;         ///< the channel file read
    double timeAt(std::size_t i) const { return t0 + static_cast<double>(i) * dt; }
};

/// Which channels to read.
struct IsoMmeReadOptions {
    /// ISO codes to read, in this order; empty: all, in .chn order. A code not
    /// in the data set is an Error naming the code and the .chn file.
    std::vector<std::string> channels;
};

/// Writes `set` as an ISO-MME data set in folder `dir`.
/// The data set is built in a temporary sibling folder and renamed to `dir`
/// at the end, so a failed write never leaves a partial data set under `dir`
/// (nor its temporary folder). An existing `dir` is replaced, but only when it
/// is empty or holds a *.mme at its top level; anything else is refused, so a
/// wrong path cannot delete an unrelated folder. (The C++ standard library has
/// no fsync: this protects against failures of the writer, not power loss.)
/// Throws thorlx::Error for: t0 or dt not finite or dt <= 0, a code that is not
/// 16 letters/digits, duplicated codes, channels whose length differs from the
/// first, an unknown or empty unit, NaN/Inf values, text with line breaks,
/// file system failures.
void writeIsoMme(const ChannelSet& set, const std::string& dir, const IsoMmeHeader& header = {});

/// Reads the test header (.mme, plus "Instrumentation standard" of the .chn
/// when present). Known keys fill the members; all other lines go to `fields`
/// in order ("Medium No./number of media" and "Number of test objects", which
/// the writer derives, are dropped). NOVALUE reads as an empty string;
/// test_number falls back to the .mme file stem.
IsoMmeHeader readIsoMmeHeader(const std::string& dir_or_mme_file);

/// Reads channels each with its own time base (the low level: resample as needed).
std::vector<SampledChannel> readIsoMmeChannels(const std::string& dir_or_mme_file,
                                               const IsoMmeReadOptions& options = {});

/// Reads a data set whose channels share one time base: same number of
/// samples, dt equal to 1e-9 relative, t0 equal to 1e-9 of max(|t0|, dt).
/// Otherwise throws naming the channel (use readIsoMmeChannels and resample).
/// test_name is the header's test number. When `header` is given it receives
/// readIsoMmeHeader's result.
ChannelSet readIsoMme(const std::string& dir_or_mme_file, const IsoMmeReadOptions& options = {},
                      IsoMmeHeader* header = nullptr);

}  // namespace thorlx::io
