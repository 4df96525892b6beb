// ISO-MME data sets: round trips, foreign files, bad input, atomic writes.
#include "thorlx/io/iso_mme.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "thorlx/error.h"

namespace fs = std::filesystem;
using namespace thorlx;
using namespace thorlx::io;

namespace {

std::string readText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void writeText(const fs::path& p, const std::string& s) {
    std::ofstream out(p, std::ios::binary);
    out << s;
}

// Replaces the first line starting with `prefix` by `replacement` (no line
// end); an empty replacement deletes the line. Works on CR/LF files.
void editLine(const fs::path& p, const std::string& prefix, const std::string& replacement) {
    std::string s = readText(p);
    std::size_t pos = 0;
    while (pos < s.size()) {
        std::size_t end = s.find('\n', pos);
        end = end == std::string::npos ? s.size() : end + 1;
        if (s.compare(pos, prefix.size(), prefix) == 0) {
            s.replace(pos, end - pos, replacement.empty() ? std::string() : replacement + "\r\n");
            writeText(p, s);
            return;
        }
        pos = end;
    }
    FAIL() << "no line starting with '" << prefix << "' in " << p;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const thorlx::Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected a thorlx::Error";
    return {};
}

void expectMentions(const std::string& msg, const std::vector<std::string>& parts) {
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

std::vector<std::string> listing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

class IsoMme : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        root_ = fs::temp_directory_path() /
                ("thorlx_io_iso_mme_" + std::string(info->name()) + "_" + std::to_string(std::random_device{}()));
        fs::remove_all(root_);
        fs::create_directories(root_);
    }
    void TearDown() override { fs::remove_all(root_); }

    // Three channels with values that only survive full-precision writing.
    static ChannelSet sample() {
        ChannelSet s;
        s.test_name = "BALL_TEST_1";
        s.t0 = -0.01;
        s.dt = 1e-4;
        std::mt19937_64 rng(7);
        std::uniform_real_distribution<double> u(-5000.0, 5000.0);
        Channel fz{"11TIBILEUPTHFOZ0", "upper tibia load cell Fz", "N", "upper load cell (J211)", 600, {}};
        Channel my{"11TIBILELOTHMOY0", "lower tibia load cell My", "Nm", "lower load cell (J211)", 0, {}};
        Channel an{"11ANKLLE00THANXA", "ankle angle X", "rad", "", 60, {}};
        for (int i = 0; i < 250; ++i) {
            fz.values.push_back(u(rng));
            my.values.push_back(u(rng) / 3.0);
            an.values.push_back(std::sin(0.01 * i) / 7.0);
        }
        fz.values[0] = 0.1;
        fz.values[1] = 1.0 / 3.0;
        fz.values[2] = -0.0;
        my.values[0] = 1e-300;
        my.values[1] = std::numeric_limits<double>::denorm_min();
        my.values[2] = -2.5e17;
        my.values[3] = -std::numeric_limits<double>::max();
        my.values[4] = 123456789012345680.0;
        an.values[0] = std::nextafter(1.0, 2.0);
        s.channels = {fz, my, an};
        return s;
    }

    static IsoMmeHeader header() {
        IsoMmeHeader h;
        h.test_number = "T001";
        h.title = "THOR-LX ball impact";
        h.laboratory_name = "libthorlx";
        h.test_type = "Component test";
        h.test_date = "2024-05-14";
        h.timestamp = "2024-05-14 10:32:45";
        h.fields = {{"Comments", "time zero at ball contact"}, {"Comments", "tibia held rigid"},
                    {"Impact velocity", "5"}};
        return h;
    }

    fs::path root_;
};

void expectSameSet(const ChannelSet& a, const ChannelSet& b) {
    EXPECT_EQ(a.test_name, b.test_name);
    EXPECT_EQ(a.t0, b.t0);
    EXPECT_EQ(a.dt, b.dt);
    ASSERT_EQ(a.channels.size(), b.channels.size());
    for (std::size_t k = 0; k < a.channels.size(); ++k) {
        const Channel& x = a.channels[k];
        const Channel& y = b.channels[k];
        SCOPED_TRACE(x.iso_code);
        EXPECT_EQ(x.iso_code, y.iso_code);
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.unit, y.unit);
        EXPECT_EQ(x.frame, y.frame);
        EXPECT_EQ(x.cfc, y.cfc);
        ASSERT_EQ(x.values.size(), y.values.size());
        for (std::size_t i = 0; i < x.values.size(); ++i) {
            EXPECT_EQ(x.values[i], y.values[i]) << "sample " << i;  // bit-exact, not near
            EXPECT_EQ(std::signbit(x.values[i]), std::signbit(y.values[i])) << "sample " << i;
        }
    }
}

// --------------------------------------------------------------- round trips

TEST_F(IsoMme, RoundTripIsExact) {
    ChannelSet s = sample();
    s.test_name = "T001";
    const fs::path dir = root_ / "ds";
    writeIsoMme(s, dir.string(), header());
    IsoMmeHeader h;
    const ChannelSet r = readIsoMme(dir.string(), {}, &h);
    expectSameSet(s, r);

    const IsoMmeHeader w = header();
    EXPECT_EQ(h.test_number, w.test_number);
    EXPECT_EQ(h.title, w.title);
    EXPECT_EQ(h.laboratory_name, w.laboratory_name);
    EXPECT_EQ(h.test_type, w.test_type);
    EXPECT_EQ(h.test_date, w.test_date);
    EXPECT_EQ(h.timestamp, w.timestamp);
    EXPECT_EQ(h.data_format_edition, "1.6");
    EXPECT_EQ(h.instrumentation_standard, "SAE J211");
    EXPECT_EQ(h.fields, w.fields);

    // The .mme file itself is accepted as the path too.
    expectSameSet(s, readIsoMme((dir / "T001.mme").string()));
}

TEST_F(IsoMme, TestNameFallsBackToChannelSet) {
    const ChannelSet s = sample();
    writeIsoMme(s, (root_ / "ds").string());
    EXPECT_TRUE(fs::exists(root_ / "ds" / "BALL_TEST_1.mme"));
    expectSameSet(s, readIsoMme((root_ / "ds").string()));
}

TEST_F(IsoMme, LayoutFollowsTheStandard) {
    writeIsoMme(sample(), (root_ / "ds").string(), header());
    const fs::path d = root_ / "ds";
    EXPECT_EQ(listing(d), (std::vector<std::string>{"Channel", "T001.mme"}));
    EXPECT_EQ(listing(d / "Channel"),
              (std::vector<std::string>{"T001.001", "T001.002", "T001.003", "T001.chn"}));

    const std::string mme = readText(d / "T001.mme");
    EXPECT_EQ(mme.rfind("Data format edition number  :1.6\r\n", 0), 0u) << mme;
    expectMentions(mme, {"Laboratory test ref. number :T001\r\n", "Title                       :THOR-LX ball impact\r\n",
                         "Date of the test            :2024-05-14\r\n", "Number of test objects      :1\r\n",
                         "Comments                    :time zero at ball contact\r\n",
                         "Comments                    :tibia held rigid\r\n"});

    const std::string chn = readText(d / "Channel" / "T001.chn");
    expectMentions(chn, {"Number of channels          :3\r\n",
                         "Name of channel 001         :11TIBILEUPTHFOZ0 / upper tibia load cell Fz\r\n"});

    const std::string c1 = readText(d / "Channel" / "T001.001");
    expectMentions(c1, {"Name of the channel         :upper tibia load cell Fz\r\n",
                        "Channel code                :11TIBILEUPTHFOZ0\r\n", "Unit                        :N\r\n",
                        "Time of first sample        :-0.01\r\n", "Sampling interval           :0.0001\r\n",
                        "Number of samples           :250\r\n", "Channel frequency class     :600\r\n",
                        "Dimension                   :FO\r\n", "Direction                   :Z\r\n",
                        "Data source                 :simulation\r\n", "\r\n0.1\r\n0.3333333333333333\r\n-0\r\n"});
    const std::string c3 = readText(d / "Channel" / "T001.003");
    expectMentions(c3, {"Channel frequency class     :60\r\n", "Reference system            :NOVALUE\r\n"});
}

TEST_F(IsoMme, ReadsForeignFileAndConvertsUnits) {
    // Written the way other tools write them: LF line ends, tabs, E-notation,
    // '+' signs, other units, keys in another letter case, extra fields.
    const fs::path d = root_ / "foreign";
    fs::create_directories(d / "CHANNEL");
    writeText(d / "X1.mme", "Data format edition number:\t1.6\nLaboratory name:\tLab\n\nTitle :Sled\n"
                            "Comments :one\nComments :two\n");
    writeText(d / "CHANNEL" / "X1.CHN",
              "Instrumentation standard    :SAEJ211, issued 1992\nNumber of channels          :2\n"
              "Name of channel 001         :11TIBILEUPTHFOZB / Upper tibia Fz\n"
              "Name of channel 002         :11FOOTLE00THACXA\n");
    writeText(d / "CHANNEL" / "X1.001",
              "Channel code                :11TIBILEUPTHFOZB\nName of the channel         :Upper tibia Fz\n"
              "Reference channel           :implicit\nData source                 :transducer\n"
              "Channel frequency class     :600\nSampling interval           :1.000000E-4\n"
              "Unit                        :kN\nTime of first sample        :-1.000000E-2\n"
              "Number of samples           :3\nData status                 :ok\n"
              "+1.500000E+0\n-2.0E-1\n0\n");
    writeText(d / "CHANNEL" / "X1.002",
              "Name of the Channel         :Foot acc X\nsampling interval:0.0001\nUNIT :g\n"
              "Time of first sample : -0.01\nNumber of samples :3\n\n1\n2\n-0.5\n\n");
    IsoMmeHeader h;
    const ChannelSet s = readIsoMme(d.string(), {}, &h);
    EXPECT_EQ(s.test_name, "X1");  // no "Laboratory test ref. number": the file stem
    EXPECT_EQ(h.title, "Sled");
    EXPECT_EQ(h.instrumentation_standard, "SAEJ211, issued 1992");
    EXPECT_EQ(h.fields.size(), 2u);
    ASSERT_EQ(s.channels.size(), 2u);
    EXPECT_DOUBLE_EQ(s.t0, -0.01);
    EXPECT_DOUBLE_EQ(s.dt, 1e-4);
    const Channel& fz = s.channels[0];
    EXPECT_EQ(fz.unit, "N");
    EXPECT_EQ(fz.cfc, 600);
    EXPECT_EQ(fz.values, (std::vector<double>{1500.0, -200.0, 0.0}));
    const Channel& ax = s.channels[1];
    EXPECT_EQ(ax.iso_code, "11FOOTLE00THACXA");
    EXPECT_EQ(ax.name, "Foot acc X");
    EXPECT_EQ(ax.unit, "m/s**2");
    EXPECT_EQ(ax.values, (std::vector<double>{9.80665, 2 * 9.80665, -0.5 * 9.80665}));

    const auto low = readIsoMmeChannels(d.string());
    EXPECT_EQ(low[0].source_unit, "kN");
    EXPECT_EQ(low[0].data_source, "transducer");
    EXPECT_EQ(low[1].source_unit, "g");
}

TEST_F(IsoMme, DifferingTimeBasesAreReturnedFaithfully) {
    ChannelSet s = sample();
    writeIsoMme(s, (root_ / "ds").string(), header());
    // Make channel 2 a 20 kHz channel starting elsewhere.
    const fs::path c2 = root_ / "ds" / "Channel" / "T001.002";
    editLine(c2, "Sampling interval", "Sampling interval           :5e-05");
    editLine(c2, "Time of first sample", "Time of first sample        :-0.005");

    const auto chans = readIsoMmeChannels((root_ / "ds").string());
    ASSERT_EQ(chans.size(), 3u);
    EXPECT_EQ(chans[0].dt, 1e-4);
    EXPECT_EQ(chans[1].dt, 5e-5);
    EXPECT_EQ(chans[1].t0, -0.005);
    EXPECT_EQ(chans[1].timeAt(2), -0.005 + 2 * 5e-5);
    EXPECT_EQ(chans[1].channel.values, s.channels[1].values);

    const std::string m = errorOf([&] { readIsoMme((root_ / "ds").string()); });
    expectMentions(m, {"T001.002", "11TIBILELOTHMOY0", "11TIBILEUPTHFOZ0", "0.00005", "common time base"});
}

TEST_F(IsoMme, SelectsChannelsAndNamesAMissingOne) {
    writeIsoMme(sample(), (root_ / "ds").string(), header());
    IsoMmeReadOptions opt;
    opt.channels = {"11ANKLLE00THANXA", "11TIBILEUPTHFOZ0"};
    const ChannelSet s = readIsoMme((root_ / "ds").string(), opt);
    ASSERT_EQ(s.channels.size(), 2u);
    EXPECT_EQ(s.channels[0].iso_code, "11ANKLLE00THANXA");
    EXPECT_EQ(s.channels[1].iso_code, "11TIBILEUPTHFOZ0");

    opt.channels = {"11FEMRLE00THFOZB"};
    const std::string m = errorOf([&] { readIsoMme((root_ / "ds").string(), opt); });
    expectMentions(m, {"T001.chn", "11FEMRLE00THFOZB", "not in the data set"});
}

// ----------------------------------------------------------------- bad input

class IsoMmeBad : public IsoMme {
protected:
    void SetUp() override {
        IsoMme::SetUp();
        reset();
    }
    // A fresh, valid data set (replacing the previous one).
    void reset() { writeIsoMme(sample(), dir().string(), header()); }
    fs::path dir() const { return root_ / "ds"; }
    fs::path chan(int k) const { return dir() / "Channel" / ("T001.00" + std::to_string(k)); }
    std::string readError() const {
        return errorOf([&] { readIsoMme(dir().string()); });
    }
    // Line number (1-based) of the first line starting with prefix.
    static std::size_t lineOf(const fs::path& p, const std::string& prefix) {
        std::istringstream in(readText(p));
        std::string l;
        for (std::size_t n = 1; std::getline(in, l); ++n)
            if (l.rfind(prefix, 0) == 0) return n;
        return 0;
    }
    // Line number of the i-th value (0-based) of a channel file we wrote.
    std::size_t valueLine(int k, std::size_t i) const { return lineOf(chan(k), "Time of minimum value") + 1 + i; }
    void setValue(int k, std::size_t i, const std::string& text) {
        std::string s = readText(chan(k));
        std::size_t pos = 0;
        for (std::size_t n = 1; n < valueLine(k, i); ++n) pos = s.find('\n', pos) + 1;
        s.replace(pos, s.find('\n', pos) - pos + 1, text + "\r\n");
        writeText(chan(k), s);
    }
};

TEST_F(IsoMmeBad, NanAndInfLiteralsAreRefused) {
    for (const std::string lit : {"nan", "NaN", "inf", "-Inf", "infinity"}) {
        reset();
        setValue(2, 7, lit);
        const std::string m = readError();
        expectMentions(m, {"T001.002", "11TIBILELOTHMOY0", "line " + std::to_string(valueLine(2, 7)),
                           "\"" + lit + "\"", "finite"});
    }
}

TEST_F(IsoMmeBad, NonNumberIsRefused) {
    setValue(1, 3, "12,5");
    expectMentions(readError(), {"T001.001", "11TIBILEUPTHFOZ0", "line " + std::to_string(valueLine(1, 3)),
                                 "\"12,5\"", "not a number"});
}

TEST_F(IsoMmeBad, OutOfRangeIsRefused) {
    setValue(1, 0, "1e999");
    expectMentions(readError(), {"T001.001", "line " + std::to_string(valueLine(1, 0)), "1e999"});
}

TEST_F(IsoMmeBad, TruncatedFileIsRefused) {
    std::string s = readText(chan(3));
    s.resize(s.size() - 2);  // drop the last CR/LF ...
    s.resize(s.rfind('\n') + 1);  // ... and the last value
    writeText(chan(3), s);
    expectMentions(readError(), {"T001.003", "11ANKLLE00THANXA", "truncated", "250", "249",
                                 "line " + std::to_string(lineOf(chan(3), "Number of samples"))});
}

TEST_F(IsoMmeBad, ExtraValuesAreRefused) {
    writeText(chan(3), readText(chan(3)) + "1.5\r\n");
    expectMentions(readError(), {"T001.003", "11ANKLLE00THANXA", "more values", "line " + std::to_string(valueLine(3, 250))});
}

TEST_F(IsoMmeBad, MissingHeaderFieldsAreRefused) {
    for (const std::string key : {"Sampling interval", "Time of first sample", "Unit", "Number of samples"}) {
        reset();
        editLine(chan(2), key, "");
        expectMentions(readError(), {"T001.002", "11TIBILELOTHMOY0", "'" + key + "'", "line "});
    }
}

TEST_F(IsoMmeBad, NoValueInARequiredFieldIsRefused) {
    editLine(chan(1), "Unit", "Unit                        :NOVALUE");
    expectMentions(readError(), {"T001.001", "11TIBILEUPTHFOZ0", "'Unit'"});
}

TEST_F(IsoMmeBad, UnknownUnitIsRefused) {
    editLine(chan(2), "Unit", "Unit                        :kgf*m");
    expectMentions(readError(), {"T001.002", "11TIBILELOTHMOY0", "\"kgf*m\"",
                                 "line " + std::to_string(lineOf(chan(2), "Unit"))});
}

TEST_F(IsoMmeBad, NonPositiveSamplingIntervalIsRefused) {
    editLine(chan(1), "Sampling interval", "Sampling interval           :0");
    expectMentions(readError(), {"T001.001", "11TIBILEUPTHFOZ0", "positive",
                                 "line " + std::to_string(lineOf(chan(1), "Sampling interval"))});
}

TEST_F(IsoMmeBad, ExplicitTimeReferenceIsRefused) {
    editLine(chan(1), "Reference channel ", "Reference channel           :explicit");
    expectMentions(readError(), {"T001.001", "explicit", "line "});
}

TEST_F(IsoMmeBad, MissingChannelFileIsRefused) {
    fs::remove(chan(2));
    expectMentions(readError(), {"T001.chn", "line 4", "11TIBILELOTHMOY0", "T001.002", "missing"});
}

TEST_F(IsoMmeBad, ChannelCountDisagreeingWithListIsRefused) {
    const fs::path chn = dir() / "Channel" / "T001.chn";
    editLine(chn, "Number of channels", "Number of channels          :4");
    expectMentions(readError(), {"T001.chn", "line 2", "4", "3"});
}

TEST_F(IsoMmeBad, CodesThatDisagreeAreRefused) {
    editLine(chan(1), "Channel code", "Channel code                :11TIBILEUPTHFOZB");
    expectMentions(readError(), {"T001.001", "11TIBILEUPTHFOZB", "11TIBILEUPTHFOZ0",
                                 "line " + std::to_string(lineOf(chan(1), "Channel code"))});
}

TEST_F(IsoMmeBad, DuplicatedCodesInTheListAreRefused) {
    const fs::path chn = dir() / "Channel" / "T001.chn";
    editLine(chn, "Name of channel 002", "Name of channel 002         :11TIBILEUPTHFOZ0");
    expectMentions(readError(), {"T001.chn", "line 4", "11TIBILEUPTHFOZ0", "twice"});
}

TEST_F(IsoMmeBad, HeaderLineInsideTheDataIsRefused) {
    setValue(1, 5, "Unit :N");
    expectMentions(readError(), {"T001.001", "line " + std::to_string(valueLine(1, 5))});
}

TEST_F(IsoMmeBad, MalformedTestHeaderIsRefused) {
    const std::string mme = readText(dir() / "T001.mme");
    const auto line = std::count(mme.begin(), mme.end(), '\n') + 1;
    writeText(dir() / "T001.mme", mme + "just words\r\n");
    expectMentions(readError(), {"T001.mme", "line " + std::to_string(line), "just words"});
}

TEST_F(IsoMme, UnreadablePathsAreRefused) {
    expectMentions(errorOf([&] { readIsoMme((root_ / "nowhere").string()); }), {"nowhere", "no such file"});
    fs::create_directories(root_ / "empty");
    expectMentions(errorOf([&] { readIsoMme((root_ / "empty").string()); }), {"empty", "no *.mme"});
    fs::create_directories(root_ / "lonely");
    writeText(root_ / "lonely" / "A.mme", "Title :x\n");
    expectMentions(errorOf([&] { readIsoMme((root_ / "lonely").string()); }), {"A.mme", "Channel"});
    fs::create_directories(root_ / "lonely" / "Channel");
    expectMentions(errorOf([&] { readIsoMme((root_ / "lonely").string()); }), {"A.chn"});
}

// -------------------------------------------------------------- writer checks

TEST_F(IsoMme, WriterRefusesBadSets) {
    const std::string d = (root_ / "ds").string();
    {
        ChannelSet s = sample();
        s.channels[1].iso_code = "TIBIA";
        expectMentions(errorOf([&] { writeIsoMme(s, d); }), {"channel 2", "TIBIA", "16"});
    }
    {
        ChannelSet s = sample();
        s.channels[2].iso_code = s.channels[0].iso_code;
        expectMentions(errorOf([&] { writeIsoMme(s, d); }), {"channel 3", "11TIBILEUPTHFOZ0", "unique"});
    }
    {
        ChannelSet s = sample();
        s.channels[1].values.pop_back();
        expectMentions(errorOf([&] { writeIsoMme(s, d); }), {"11TIBILELOTHMOY0", "249", "250"});
    }
    {
        ChannelSet s = sample();
        s.channels[0].unit = "slug";
        expectMentions(errorOf([&] { writeIsoMme(s, d); }), {"11TIBILEUPTHFOZ0", "\"slug\""});
    }
    {
        ChannelSet s = sample();
        s.dt = 0;
        expectMentions(errorOf([&] { writeIsoMme(s, d); }), {"dt"});
    }
    {
        IsoMmeHeader h = header();
        h.fields.push_back({"Title", "again"});
        expectMentions(errorOf([&] { writeIsoMme(sample(), d, h); }), {"Title", "member"});
    }
    {
        ChannelSet s = sample();
        s.channels[0].name = "two\nlines";
        expectMentions(errorOf([&] { writeIsoMme(s, d); }), {"11TIBILEUPTHFOZ0", "line break"});
    }
    EXPECT_TRUE(listing(root_).empty());
}

// ------------------------------------------------------------- atomic writes

TEST_F(IsoMme, FailedWriteLeavesNothingBehind) {
    ChannelSet s = sample();
    s.channels[2].values[100] = std::numeric_limits<double>::quiet_NaN();  // found mid-write, in the last file
    const std::string m = errorOf([&] { writeIsoMme(s, (root_ / "ds").string(), header()); });
    expectMentions(m, {"11ANKLLE00THANXA", "sample 100", "nan"});
    EXPECT_TRUE(listing(root_).empty()) << "left behind: " << (listing(root_).empty() ? "" : listing(root_)[0]);
}

TEST_F(IsoMme, FailedRewriteKeepsThePreviousDataSet) {
    const fs::path d = root_ / "ds";
    const ChannelSet first = sample();
    writeIsoMme(first, d.string(), header());
    ChannelSet bad = sample();
    bad.channels[0].values.assign(250, 1.0);
    bad.channels[2].values[249] = std::numeric_limits<double>::infinity();
    EXPECT_THROW(writeIsoMme(bad, d.string(), header()), thorlx::Error);
    EXPECT_EQ(listing(root_), (std::vector<std::string>{"ds"}));
    ChannelSet expect = first;
    expect.test_name = "T001";
    expectSameSet(expect, readIsoMme(d.string()));
}

TEST_F(IsoMme, RewriteReplacesTheDataSet) {
    const fs::path d = root_ / "ds";
    writeIsoMme(sample(), d.string(), header());
    ChannelSet second = sample();
    second.channels.resize(1);
    second.channels[0].values.assign(250, 2.5);
    writeIsoMme(second, d.string(), header());
    EXPECT_EQ(listing(root_), (std::vector<std::string>{"ds"}));
    EXPECT_EQ(listing(d / "Channel"), (std::vector<std::string>{"T001.001", "T001.chn"}));
    second.test_name = "T001";
    expectSameSet(second, readIsoMme(d.string()));
}

TEST_F(IsoMme, RefusesToReplaceAFolderThatIsNotADataSet) {
    const fs::path d = root_ / "mine";
    fs::create_directories(d);
    writeText(d / "notes.txt", "keep me");
    expectMentions(errorOf([&] { writeIsoMme(sample(), d.string(), header()); }), {"mine", "refusing"});
    EXPECT_EQ(readText(d / "notes.txt"), "keep me");
    EXPECT_EQ(listing(root_), (std::vector<std::string>{"mine"}));
}

TEST_F(IsoMme, EmptySetRoundTrips) {
    ChannelSet s;
    s.test_name = "EMPTY";
    writeIsoMme(s, (root_ / "ds").string());
    const ChannelSet r = readIsoMme((root_ / "ds").string());
    EXPECT_EQ(r.test_name, "EMPTY");
    EXPECT_TRUE(r.channels.empty());
}

}  // namespace

// A field given twice with two values is refused (which one did the lab mean?); the same
// value twice and repeated comments are read.
TEST_F(IsoMmeBad, AFieldGivenTwiceWithTwoValuesIsRefused) {
    const std::string unit_line = [&] {
        std::istringstream in(readText(chan(2)));
        std::string l;
        while (std::getline(in, l))
            if (l.rfind("Unit", 0) == 0) return l.substr(0, l.find_last_not_of('\r') + 1);
        return std::string();
    }();
    ASSERT_FALSE(unit_line.empty());
    editLine(chan(2), "Unit", unit_line + "\r\n" + unit_line + "\r\nComments                    :one\r\nComments                    :two");
    EXPECT_NO_THROW(readIsoMme(dir().string()));
    reset();
    editLine(chan(2), "Unit", unit_line + "\r\nUnit                        :kN");
    expectMentions(readError(), {"T001.002", "'Unit' given twice", "line " + std::to_string(lineOf(chan(2), "Unit") + 1),
                                 "expected one value"});
}
