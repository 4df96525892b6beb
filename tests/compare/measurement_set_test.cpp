// Reading measurement sets (ISO-MME in the folder or in iso-mme/, channels.csv),
// the mapping file (by code, by name, '-' negation), matching with the
// simulation's channels, and bad input: every error names file, channel, line.
#include <gtest/gtest.h>

#include "compare_test_support.h"
#include "thorlx/compare/channel_map.h"
#include "thorlx/compare/channel_matching.h"
#include "thorlx/compare/measurement_set.h"
#include "thorlx/io/iso_mme.h"

using namespace thorlx;
using namespace thorlx::compare;
using namespace compare_test;

namespace {

// Two measured channels at 10 kHz, CFC 60 codes.
ChannelSet measuredSet() {
    ChannelSet s;
    s.test_name = "heel9";
    s.t0 = -0.002;
    s.dt = 1e-4;
    s.channels.push_back(channel("11TIBILELOTHFOZD", "N", 50, s.t0, s.dt, [](double t) { return -1e5 * t; }));
    s.channels.push_back(channel("D0IMPA000000ACXD", "m/s**2", 50, s.t0, s.dt, [](double t) { return 3e4 * t; }));
    return s;
}

// The simulation's side: codes ending in 0.
ChannelSet simSet() {
    ChannelSet s;
    s.dt = 1e-4;
    s.channels.push_back(channel("11TIBILELOTHFOZ0", "N", 10, 0, 1e-4, [](double) { return 0.0; }));
    s.channels.push_back(channel("D0IMPA000000ACX0", "m/s**2", 10, 0, 1e-4, [](double) { return 0.0; }));
    s.channels.push_back(channel("11ACHILE00THFOR0", "N", 10, 0, 1e-4, [](double) { return 0.0; }));
    return s;
}

const char* kCsv =
    "time,11TIBILELOTHFOZD,Impactor acc\n"
    "ms,kN,g\n"
    "0,1,1\n"
    "0.1,2,2\n"
    "0.25,3,-1\n";  // not uniform: CSV time columns need not be

}  // namespace

TEST(MeasurementSet, ReadsIsoMmeInTheFolder) {
    TempDir d;
    io::writeIsoMme(measuredSet(), (d / "heel9").string());
    const MeasurementSet m = readMeasurementSet((d / "heel9").string());
    EXPECT_EQ(m.format, "iso-mme");
    EXPECT_EQ(m.test_name, "heel9");
    EXPECT_HAS(m.file, ".mme");
    ASSERT_EQ(m.channels.size(), 2u);
    const MeasuredChannel& c = m.channels[0];
    EXPECT_EQ(c.channel.iso_code, "11TIBILELOTHFOZD");
    EXPECT_EQ(c.measured_code, "11TIBILELOTHFOZD");
    ASSERT_EQ(c.time.size(), 50u);
    EXPECT_DOUBLE_EQ(c.time.front(), -0.002);
    EXPECT_NEAR(c.time[10], -0.001, 1e-15);
    EXPECT_DOUBLE_EQ(c.channel.values[10], -1e5 * c.time[10]);
    EXPECT_FALSE(c.negated);
    EXPECT_HAS(c.file, "Channel");
}

TEST(MeasurementSet, ReadsTheDeclaredDataStatusOfEachChannel) {
    TempDir d;
    io::writeIsoMme(measuredSet(), (d / "heel9").string());
    const fs::path f = d / "heel9" / "Channel" / "heel9.002";
    std::string text = readText(f);
    const std::string from = "Data status                 :ok";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "Data status                 :defect");
    writeText(f, text);
    const MeasurementSet m = readMeasurementSet((d / "heel9").string());
    ASSERT_EQ(m.channels.size(), 2u);
    EXPECT_EQ(m.channels[0].data_status, "ok");
    EXPECT_EQ(m.channels[1].data_status, "defect");
}

TEST(MeasurementSet, ReadsIsoMmeInAnIsoMmeSubfolderAndPrefersItToCsv) {
    TempDir d;
    io::writeIsoMme(measuredSet(), (d / "run" / "iso-mme").string());
    writeText(d / "run" / "channels.csv", kCsv);  // a thorlx-sim folder holds both
    const MeasurementSet m = readMeasurementSet((d / "run").string());
    EXPECT_EQ(m.format, "iso-mme");
    EXPECT_EQ(m.channels.size(), 2u);
}

TEST(MeasurementSet, ReadsCsvWithUnitsAndItsOwnTimeColumn) {
    TempDir d;
    writeText(d / "t" / "channels.csv", kCsv);
    ChannelMap map;
    map.file = "inline";
    map.entries["Impactor acc"] = {"D0IMPA000000ACXD", false, 1};
    const MeasurementSet m = readMeasurementSet((d / "t").string(), &map);
    EXPECT_EQ(m.format, "csv");
    EXPECT_EQ(m.test_name, "t");
    ASSERT_EQ(m.channels.size(), 2u);
    EXPECT_EQ(m.channels[0].channel.unit, "N");
    EXPECT_DOUBLE_EQ(m.channels[0].channel.values[2], 3000.0);
    EXPECT_DOUBLE_EQ(m.channels[0].time[2], 0.00025);
    EXPECT_EQ(m.channels[1].channel.iso_code, "D0IMPA000000ACXD");
    EXPECT_EQ(m.channels[1].measured_code, "D0IMPA000000ACXD");  // a free-text name takes the mapped code
    EXPECT_EQ(m.channels[1].source_name, "Impactor acc");
    EXPECT_DOUBLE_EQ(m.channels[1].channel.values[1], 2 * 9.80665);
}

TEST(MeasurementSet, MappingFileRenamesByNameAndCodeAndNegatesWithMinus) {
    TempDir d;
    writeText(d / "map.csv",
              "name,iso_code\n"
              "# the lab's impactor channel has the opposite sign\n"
              "Impactor acc, -D0IMPA000000ACXD\n"
              "\"Tibia, lower\",11TIBILELOTHFOZD\n");
    const ChannelMap map = readChannelMap((d / "map.csv").string());
    ASSERT_EQ(map.entries.size(), 2u);
    EXPECT_TRUE(map.entries.at("Impactor acc").negate);
    EXPECT_EQ(map.entries.at("Impactor acc").iso_code, "D0IMPA000000ACXD");
    EXPECT_EQ(map.entries.at("Impactor acc").line, 3);
    EXPECT_FALSE(map.entries.at("Tibia, lower").negate);
    EXPECT_EQ(map.entries.at("Tibia, lower").line, 4);

    writeText(d / "t" / "channels.csv", kCsv);
    const MeasurementSet m = readMeasurementSet((d / "t").string(), &map);
    ASSERT_EQ(m.channels.size(), 2u);
    EXPECT_TRUE(m.channels[1].negated);
    EXPECT_DOUBLE_EQ(m.channels[1].channel.values[1], -2 * 9.80665);
    EXPECT_FALSE(m.channels[0].negated);

    // ISO-MME: a laboratory code renamed (and negated) by code.
    ChannelSet lab = measuredSet();
    lab.channels[0].iso_code = "11TIBILELOXXFOZB";
    io::writeIsoMme(lab, (d / "lab").string());
    writeText(d / "map2.csv", "11TIBILELOXXFOZB,-11TIBILELOTHFOZB\n");
    const ChannelMap map2 = readChannelMap((d / "map2.csv").string());
    const MeasurementSet ml = readMeasurementSet((d / "lab").string(), &map2);
    EXPECT_EQ(ml.channels[0].channel.iso_code, "11TIBILELOTHFOZB");
    EXPECT_EQ(ml.channels[0].measured_code, "11TIBILELOXXFOZB");  // the class letter stays the file's
    EXPECT_TRUE(ml.channels[0].negated);
    EXPECT_DOUBLE_EQ(ml.channels[0].channel.values[10], 1e5 * ml.channels[0].time[10]);
}

TEST(MeasurementSet, MappingFileErrorsNameTheFileAndLine) {
    TempDir d;
    const std::string f = (d / "map.csv").string();
    writeText(f, "a,-11TIBILELOTHFOZD\nb,-11TIBI\n");
    std::string e = errorOf([&] { readChannelMap(f); });
    EXPECT_HAS(e, f);
    EXPECT_HAS(e, "line 2");
    EXPECT_HAS(e, "16 letters or digits");
    EXPECT_EQ(e.find(".tmp"), std::string::npos) << e;  // the working copy is not what the user sees

    writeText(f, "a,11TIBILELOTHFOZD\na,-11TIBILELOTHFOXD\n");
    e = errorOf([&] { readChannelMap(f); });
    EXPECT_HAS(e, "line 2");
    EXPECT_HAS(e, "twice");

    e = errorOf([&] { readChannelMap((d / "none.csv").string()); });
    EXPECT_HAS(e, "none.csv");
}

TEST(MeasurementSet, MatchesByCodeIgnoringTheFilterClassAndListsMissingChannels) {
    TempDir d;
    ChannelSet s = measuredSet();
    s.channels.push_back(channel("11KNSLLE00THDSXD", "m", 50, s.t0, s.dt, [](double t) { return t; }));
    io::writeIsoMme(s, (d / "m").string());
    const MeasurementSet m = readMeasurementSet((d / "m").string());
    const MatchResult r = matchChannels(m, simSet());
    ASSERT_EQ(r.matches.size(), 2u);
    EXPECT_EQ(r.matches[0].measured, 0u);
    EXPECT_EQ(r.matches[0].sim, 0u);
    EXPECT_EQ(r.matches[1].sim, 1u);
    ASSERT_EQ(r.missing.size(), 1u);
    EXPECT_EQ(r.missing[0], "11KNSLLE00THDSXD");
    EXPECT_EQ(matchKey("11TIBILELOTHFOZD"), "11TIBILELOTHFOZ");
}

TEST(MeasurementSet, TwoMeasuredChannelsForOneSimulatedOneIsAnError) {
    TempDir d;
    ChannelSet s = measuredSet();
    s.channels.push_back(channel("11TIBILELOTHFOZ0", "N", 50, s.t0, s.dt, [](double t) { return t; }));
    io::writeIsoMme(s, (d / "m").string());
    const MeasurementSet m = readMeasurementSet((d / "m").string());
    const std::string e = errorOf([&] { matchChannels(m, simSet()); });
    EXPECT_HAS(e, "11TIBILELOTHFOZ0");
    EXPECT_HAS(e, "11TIBILELOTHFOZD");
    EXPECT_HAS(e, "Channel");
}

TEST(MeasurementSet, AUnitThatIsNotTheSimulatedQuantityIsAnError) {
    TempDir d;
    ChannelSet s = measuredSet();
    s.channels[0].unit = "Nm";
    io::writeIsoMme(s, (d / "m").string());
    const MeasurementSet m = readMeasurementSet((d / "m").string());
    const std::string e = errorOf([&] { matchChannels(m, simSet()); });
    EXPECT_HAS(e, "11TIBILELOTHFOZD");
    EXPECT_HAS(e, "Nm");
    EXPECT_HAS(e, "mapping file");
}

TEST(MeasurementSet, NoDataOrNoFolderIsAnError) {
    TempDir d;
    fs::create_directories(d / "empty");
    std::string e = errorOf([&] { readMeasurementSet((d / "empty").string()); });
    EXPECT_HAS(e, "empty");
    EXPECT_HAS(e, "channels.csv");
    e = errorOf([&] { readMeasurementSet((d / "nowhere").string()); });
    EXPECT_HAS(e, "nowhere");
    EXPECT_HAS(e, "no such folder");
}

// ------------------------------------------------------------- bad CSV input

struct BadCsv {
    const char* what;
    const char* text;
    const char* expect;  // a part of the message besides the file
    const char* line;
};

class BadCsvInput : public ::testing::TestWithParam<BadCsv> {};

TEST_P(BadCsvInput, NamesFileLineAndChannel) {
    TempDir d;
    writeText(d / "t" / "channels.csv", GetParam().text);
    const std::string e = errorOf([&] { readMeasurementSet((d / "t").string()); });
    ASSERT_FALSE(e.empty()) << GetParam().what;
    EXPECT_HAS(e, "channels.csv") << GetParam().what;
    EXPECT_HAS(e, GetParam().expect) << GetParam().what;
    EXPECT_HAS(e, GetParam().line) << GetParam().what;
}

INSTANTIATE_TEST_SUITE_P(
    Compare, BadCsvInput,
    ::testing::Values(
        BadCsv{"unknown unit", "time,11TIBILELOTHFOZD\ns,furlong\n0,1\n1,2\n", "furlong", "line 2"},
        BadCsv{"non-monotonic time", "time,11TIBILELOTHFOZD\ns,N\n0,1\n0.2,2\n0.1,3\n", "monotonic", "line 5"},
        BadCsv{"duplicated time", "time,11TIBILELOTHFOZD\ns,N\n0,1\n0.1,2\n0.1,3\n", "duplicated", "line 5"},
        BadCsv{"NaN", "time,11TIBILELOTHFOZD\ns,N\n0,1\n0.1,nan\n", "11TIBILELOTHFOZD", "line 4"},
        BadCsv{"Inf", "time,11TIBILELOTHFOZD\ns,N\n0,1\n0.1,inf\n", "infinite", "line 4"},
        BadCsv{"truncated last row", "time,11TIBILELOTHFOZD,11TIBILELOTHFOXD\ns,N,N\n0,1,2\n0.1,2\n", "short row",
               "line 4"},
        BadCsv{"lengths disagree (a long row)", "time,11TIBILELOTHFOZD\ns,N\n0,1\n0.1,2,3\n", "fields", "line 4"},
        BadCsv{"one sample", "time,11TIBILELOTHFOZD\ns,N\n0,1\n", "at least 2", "11TIBILELOTHFOZD"},
        BadCsv{"no units row", "time,11TIBILELOTHFOZD\n0,1\n0.1,2\n", "no units row", "line 2"}));

// ---------------------------------------------------------- bad ISO-MME input

namespace {

// A valid data set in d/"m"; returns the path of its first channel file.
fs::path writeGood(const TempDir& d) {
    io::writeIsoMme(measuredSet(), (d / "m").string());
    for (const auto& e : fs::directory_iterator(d / "m" / "Channel"))
        if (e.path().extension() == ".001") return e.path();
    return {};
}

void replaceInFile(const fs::path& p, const std::string& from, const std::string& to) {
    std::string s = readText(p);
    const auto pos = s.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    s.replace(pos, from.size(), to);
    writeText(p, s);
}

}  // namespace

TEST(MeasurementSetIsoMme, UnknownUnitNamesFileChannelAndLine) {
    TempDir d;
    const fs::path f = writeGood(d);
    replaceInFile(f, "Unit                        :N", "Unit                        :furlong");
    const std::string e = errorOf([&] { readMeasurementSet((d / "m").string()); });
    EXPECT_HAS(e, f.filename().string());
    EXPECT_HAS(e, "furlong");
    EXPECT_HAS(e, "line");
}

TEST(MeasurementSetIsoMme, NanValueNamesTheLine) {
    TempDir d;
    const fs::path f = writeGood(d);
    std::string s = readText(f);
    const auto pos = s.rfind("\r\n", s.size() - 3);  // the last value
    s = s.substr(0, pos + 2) + "NaN\r\n";
    writeText(f, s);
    const std::string e = errorOf([&] { readMeasurementSet((d / "m").string()); });
    EXPECT_HAS(e, f.filename().string());
    EXPECT_HAS(e, "11TIBILELOTHFOZD");
    EXPECT_HAS(e, "line");
    EXPECT_HAS(e, "NaN");
}

TEST(MeasurementSetIsoMme, TruncatedChannelFileIsRefused) {
    TempDir d;
    const fs::path f = writeGood(d);
    std::string s = readText(f);
    s.resize(s.size() - 40);  // the last values lost
    writeText(f, s);
    const std::string e = errorOf([&] { readMeasurementSet((d / "m").string()); });
    EXPECT_HAS(e, f.filename().string());
    EXPECT_HAS(e, "Number of samples");
}

TEST(MeasurementSetIsoMme, MissingChannelFileIsRefused) {
    TempDir d;
    const fs::path f = writeGood(d);
    fs::remove(f);
    const std::string e = errorOf([&] { readMeasurementSet((d / "m").string()); });
    EXPECT_HAS(e, f.filename().string());
}

TEST(MeasurementSetIsoMme, NonPositiveSamplingIntervalIsRefused) {
    TempDir d;
    const fs::path f = writeGood(d);
    replaceInFile(f, "Sampling interval           :0.0001", "Sampling interval           :-0.0001");
    const std::string e = errorOf([&] { readMeasurementSet((d / "m").string()); });
    EXPECT_HAS(e, f.filename().string());
    EXPECT_HAS(e, "Sampling interval");
}

// Line ends as other systems write them: CR LF (Windows) and a lone CR (old Macintosh
// exports) read as LF does, in the ISO-MME files and in a CSV.
TEST(MeasurementSet, ReadsCrLfAndLoneCrLineEnds) {
    TempDir d;
    io::writeIsoMme(measuredSet(), (d / "heel9").string());
    const MeasurementSet lf = readMeasurementSet((d / "heel9").string());
    for (const char* end : {"\r\n", "\r"}) {
        for (const auto& e : fs::recursive_directory_iterator(d / "heel9")) {
            if (!e.is_regular_file()) continue;
            std::string text = readText(e.path()), out;
            for (char ch : text) out += ch == '\n' ? std::string(end) : std::string(1, ch);
            writeText(e.path(), out);
            text = out;
        }
        const MeasurementSet m = readMeasurementSet((d / "heel9").string());
        ASSERT_EQ(m.channels.size(), lf.channels.size()) << "line end " << (end[1] ? "CR LF" : "CR");
        for (std::size_t i = 0; i < m.channels.size(); ++i) {
            EXPECT_EQ(m.channels[i].channel.values, lf.channels[i].channel.values);
            EXPECT_EQ(m.channels[i].time, lf.channels[i].time);
        }
        // Back to LF for the next round.
        io::writeIsoMme(measuredSet(), (d / "heel9").string());
    }
    writeText(d / "c" / "channels.csv", "time,11TIBILELOTHFOZD\rms,kN\r0,1\r0.1,2\r0.25,3\r");
    const MeasurementSet c = readMeasurementSet((d / "c").string());
    ASSERT_EQ(c.channels.size(), 1u);
    EXPECT_EQ(c.channels[0].channel.values, (std::vector<double>{1000, 2000, 3000}));
}

// A mapping file with CR LF or lone CR line ends (a lab's spreadsheet export): every line's
// '-' is found (a lone CR hid the second line's before), line numbers as an LF file's.
TEST(MeasurementSet, MappingFileWithCrOrCrLfLineEndsNegatesEveryLine) {
    TempDir d;
    for (const std::string end : {"\r\n", "\r"}) {
        writeText(d / "map.csv", "name,iso_code" + end + "Impactor acc, -D0IMPA000000ACXD" + end +
                                     "\"Tibia, lower\",-11TIBILELOTHFOZD" + end);
        const ChannelMap map = readChannelMap((d / "map.csv").string());
        ASSERT_EQ(map.entries.size(), 2u);
        EXPECT_TRUE(map.entries.at("Impactor acc").negate);
        EXPECT_TRUE(map.entries.at("Tibia, lower").negate) << (end == "\r" ? "CR" : "CRLF");
        EXPECT_EQ(map.entries.at("Tibia, lower").line, 3);
        EXPECT_EQ(map.entries.at("Tibia, lower").iso_code, "11TIBILELOTHFOZD");
    }
}
