// The receiving side without transport: frames, gaps, late joins, the end's
// frame count, and every kind of foreign or malformed message counted and
// skipped (never thrown, never crashing: lcm-gen's decoders would allocate
// without bound on a bad count). Messages are made with the generated types.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include <thorlx_lcm/channel_frame.hpp>
#include <thorlx_lcm/progress.hpp>
#include <thorlx_lcm/run_end.hpp>
#include <thorlx_lcm/run_header.hpp>

#include "thorlx/error.h"
#include "thorlx/stream/stream_decoder.h"

using namespace thorlx;
using namespace thorlx::stream;
using Bytes = std::vector<std::uint8_t>;

namespace {

template <class T>
Bytes encode(const T& m) {
    Bytes b(std::size_t(m.getEncodedSize()));
    EXPECT_EQ(m.encode(b.data(), 0, int(b.size())), int(b.size()));
    return b;
}

thorlx_lcm::run_header header(const std::string& run, int channels, std::int64_t next = 0, int decimation = 1) {
    thorlx_lcm::run_header h;
    h.utime = 1;
    h.run_id = run;
    h.scenario = "ball1";
    h.model_file = "models/thorlx_left.urdf";
    h.source = "test";
    h.sample_rate_hz = 10000;
    h.decimation = decimation;
    h.t0 = 0;
    h.sample_count = 100;
    h.next_sequence = next;
    h.num_channels = channels;
    for (int k = 0; k < channels; ++k) {
        h.iso_codes.push_back("11TIBILELOTHFOZ" + std::to_string(k % 10));
        h.names.push_back("channel " + std::to_string(k));
        h.units.push_back("N");
        h.frames.push_back("lower load cell (J211)");
        h.quantities.push_back("q" + std::to_string(k));
        h.cfc.push_back(600);
    }
    return h;
}

thorlx_lcm::channel_frame frame(const std::string& run, std::int64_t seq, int channels, int decimation = 1) {
    thorlx_lcm::channel_frame f;
    f.utime = 2;
    f.run_id = run;
    f.sequence = seq;
    f.sample_index = seq * decimation;
    f.time = double(seq * decimation) * 1e-4;
    f.num_values = channels;
    for (int k = 0; k < channels; ++k) f.values.push_back(1000.0 * k + double(seq) + 0.125);
    return f;
}

thorlx_lcm::run_end end(const std::string& run, std::int64_t total) {
    thorlx_lcm::run_end e;
    e.utime = 3;
    e.run_id = run;
    e.completed = true;
    e.failure = "";
    e.frames_total = total;
    e.frames_dropped = 0;
    e.samples = total;
    e.wall_s = 0.1;
    return e;
}

MessageKind feed(StreamDecoder& d, const std::string& ch, const Bytes& b) { return d.handle(ch, b.data(), b.size()); }

// Big-endian int32 at byte offset o.
void putI32(Bytes& b, std::size_t o, std::int32_t v) {
    const std::uint32_t u = std::uint32_t(v);
    b[o] = std::uint8_t(u >> 24);
    b[o + 1] = std::uint8_t(u >> 16);
    b[o + 2] = std::uint8_t(u >> 8);
    b[o + 3] = std::uint8_t(u);
}

}  // namespace

TEST(StreamDecoder, ReceivesARunInOrderAndMakesItsChannelSet) {
    StreamDecoder d;
    std::vector<std::string> warnings;
    d.on_warning = [&](const std::string& w) { warnings.push_back(w); };
    EXPECT_EQ(feed(d, "THORLX/r1/HEADER", encode(header("r1", 3))), MessageKind::Header);
    for (int i = 0; i < 100; ++i) EXPECT_EQ(feed(d, "THORLX/r1/FRAME", encode(frame("r1", i, 3))), MessageKind::Frame);
    EXPECT_EQ(feed(d, "THORLX/r1/END", encode(end("r1", 100))), MessageKind::End);
    ASSERT_EQ(d.runs().size(), 1u);
    const ReceivedRun& r = d.runs()[0];
    EXPECT_TRUE(r.complete());
    EXPECT_EQ(r.frames, 100);
    EXPECT_EQ(r.lost, 0);
    EXPECT_TRUE(warnings.empty());
    EXPECT_DOUBLE_EQ(r.min[2], 2000.125);
    EXPECT_DOUBLE_EQ(r.max[2], 2099.125);
    EXPECT_DOUBLE_EQ(r.t_max[2], 99e-4);
    const ChannelSet set = toChannelSet(r);
    EXPECT_EQ(set.test_name, "ball1");
    ASSERT_EQ(set.channels.size(), 3u);
    EXPECT_EQ(set.channels[1].iso_code, "11TIBILELOTHFOZ1");
    EXPECT_EQ(set.channels[1].cfc, 600);
    EXPECT_EQ(set.channels[1].frame, "lower load cell (J211)");
    EXPECT_DOUBLE_EQ(set.dt, 1e-4);
    ASSERT_EQ(set.sampleCount(), 100u);
    for (int i = 0; i < 100; ++i) EXPECT_EQ(set.channels[1].values[i], 1000.0 + i + 0.125);
}

TEST(StreamDecoder, GapsAreLostFramesAndNamed) {
    StreamDecoder d;
    std::vector<std::string> warnings;
    d.on_warning = [&](const std::string& w) { warnings.push_back(w); };
    feed(d, "THORLX/r1/HEADER", encode(header("r1", 2)));
    for (int i : {0, 1, 2, 6, 7, 9}) feed(d, "THORLX/r1/FRAME", encode(frame("r1", i, 2)));
    feed(d, "THORLX/r1/END", encode(end("r1", 12)));  // 10 and 11 never came
    const ReceivedRun& r = d.runs()[0];
    EXPECT_EQ(r.lost, 3 + 1 + 2);
    ASSERT_EQ(r.gaps.size(), 3u);
    EXPECT_EQ(r.gaps[0], std::make_pair(std::int64_t(3), std::int64_t(5)));
    EXPECT_EQ(r.gaps[1], std::make_pair(std::int64_t(8), std::int64_t(8)));
    EXPECT_EQ(r.gaps[2], std::make_pair(std::int64_t(10), std::int64_t(11)));
    EXPECT_EQ(d.counts().lost, 6);
    EXPECT_FALSE(r.complete());
    ASSERT_EQ(warnings.size(), 3u);
    EXPECT_NE(warnings[0].find("3 frames lost (sequence 3..5)"), std::string::npos) << warnings[0];
    try {
        toChannelSet(r);
        FAIL() << "a run with gaps must not become a data set";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("6 frames lost (sequence 3..5, 8, 10..11)"), std::string::npos) << e.what();
    }
}

TEST(StreamDecoder, LostBeforeTheFirstFrameCountsFromTheHeader) {
    StreamDecoder d;
    feed(d, "THORLX/r1/HEADER", encode(header("r1", 2)));
    feed(d, "THORLX/r1/FRAME", encode(frame("r1", 4, 2)));
    EXPECT_EQ(d.runs()[0].lost, 4);
    EXPECT_FALSE(d.runs()[0].joined_late);
}

TEST(StreamDecoder, ALateSubscriberJoinedLateAndLostNothing) {
    {  // first message a frame
        StreamDecoder d;
        for (int i = 40; i < 50; ++i) feed(d, "THORLX/r1/FRAME", encode(frame("r1", i, 2)));
        feed(d, "THORLX/r1/HEADER", encode(header("r1", 2, 45)));  // a repeat
        feed(d, "THORLX/r1/END", encode(end("r1", 50)));
        const ReceivedRun& r = d.runs()[0];
        EXPECT_TRUE(r.joined_late);
        EXPECT_EQ(r.lost, 0);
        EXPECT_EQ(r.first_sequence, 40);
        EXPECT_FALSE(r.complete());
        const ChannelSet set = toChannelSet(r);  // a partial but valid data set
        EXPECT_DOUBLE_EQ(set.t0, 40e-4);
        EXPECT_EQ(set.sampleCount(), 10u);
    }
    {  // first message a repeated header
        StreamDecoder d;
        feed(d, "THORLX/r1/HEADER", encode(header("r1", 2, 30)));
        for (int i = 30; i < 50; ++i) feed(d, "THORLX/r1/FRAME", encode(frame("r1", i, 2)));
        EXPECT_TRUE(d.runs()[0].joined_late);
        EXPECT_EQ(d.runs()[0].lost, 0);
    }
}

TEST(StreamDecoder, DuplicatesAndOldFramesAreSkipped) {
    StreamDecoder d;
    feed(d, "THORLX/r1/HEADER", encode(header("r1", 2)));
    for (int i : {0, 1, 2, 2, 1, 3}) feed(d, "THORLX/r1/FRAME", encode(frame("r1", i, 2)));
    EXPECT_EQ(d.runs()[0].frames, 4);
    EXPECT_EQ(d.runs()[0].out_of_order, 2);
    EXPECT_EQ(d.runs()[0].lost, 0);
}

TEST(StreamDecoder, DecimatedRunsHaveTheirTimeBase) {
    StreamDecoder d;
    feed(d, "THORLX/r1/HEADER", encode(header("r1", 1, 0, 10)));
    for (int i = 0; i < 10; ++i) feed(d, "THORLX/r1/FRAME", encode(frame("r1", i, 1, 10)));
    const ChannelSet set = toChannelSet(d.runs()[0]);
    EXPECT_DOUBLE_EQ(set.dt, 1e-3);
    EXPECT_EQ(set.sampleCount(), 10u);
}

TEST(StreamDecoder, OtherChannelsAreIgnoredAndOtherRunsKeptApart) {
    DecoderOptions o;
    o.run_id = "r2";
    StreamDecoder d(o);
    EXPECT_EQ(feed(d, "SOMETHING_ELSE", Bytes{1, 2, 3}), MessageKind::Ignored);
    EXPECT_EQ(feed(d, "THORLX_MONITOR/1/PING", Bytes{0}), MessageKind::Ignored);
    EXPECT_EQ(feed(d, "THORLX/r1/FRAME", encode(frame("r1", 0, 2))), MessageKind::Ignored);
    EXPECT_EQ(feed(d, "THORLX/r2/FRAME", encode(frame("r2", 0, 2))), MessageKind::Frame);
    EXPECT_EQ(d.counts().ignored, 3);
    EXPECT_EQ(d.counts().foreign + d.counts().malformed, 0);
    ASSERT_EQ(d.runs().size(), 1u);
    EXPECT_EQ(d.runs()[0].run_id, "r2");
}

TEST(StreamDecoder, ForeignMessagesAreCountedAndSkipped) {
    StreamDecoder d;
    int warned = 0;
    d.on_warning = [&](const std::string&) { ++warned; };
    feed(d, "THORLX/r1/HEADER", encode(header("r1", 2)));
    // Another LCM type on the frame channel, a frame on the header channel,
    // random bytes, an unknown kind, a channel without run or kind.
    EXPECT_EQ(feed(d, "THORLX/r1/FRAME", encode(end("r1", 3))), MessageKind::Foreign);
    EXPECT_EQ(feed(d, "THORLX/r1/HEADER", encode(frame("r1", 0, 2))), MessageKind::Foreign);
    EXPECT_EQ(feed(d, "THORLX/r1/FRAME", Bytes{0xde, 0xad, 0xbe, 0xef, 1, 2, 3, 4, 5, 6, 7}), MessageKind::Foreign);
    EXPECT_EQ(feed(d, "THORLX/r1/FRAME", Bytes{}), MessageKind::Foreign);
    EXPECT_EQ(feed(d, "THORLX/r1/STATUS", encode(frame("r1", 0, 2))), MessageKind::Foreign);
    EXPECT_EQ(feed(d, "THORLX/r1", encode(frame("r1", 0, 2))), MessageKind::Foreign);
    EXPECT_EQ(feed(d, "THORLX/a/b/FRAME", encode(frame("a", 0, 2))), MessageKind::Foreign);
    EXPECT_EQ(feed(d, "THORLX/r1/PROGRESS", encode(frame("r1", 0, 2))), MessageKind::Foreign);
    EXPECT_EQ(d.counts().foreign, 8);
    EXPECT_EQ(warned, 8);
    EXPECT_NE(d.lastProblem().find("THORLX/r1/PROGRESS"), std::string::npos) << d.lastProblem();
    // The run goes on.
    for (int i = 0; i < 3; ++i) feed(d, "THORLX/r1/FRAME", encode(frame("r1", i, 2)));
    feed(d, "THORLX/r1/END", encode(end("r1", 3)));
    EXPECT_TRUE(d.findRun("r1")->complete());
}

TEST(StreamDecoder, MalformedMessagesAreCountedAndSkipped) {
    StreamDecoder d;
    feed(d, "THORLX/r1/HEADER", encode(header("r1", 2)));
    const Bytes good = encode(frame("r1", 0, 2));
    // Offsets in an encoded frame: hash 0, utime 8, run_id length 16, "r1\0" 20,
    // sequence 23, sample_index 31, time 39, num_values 47, values 51.
    std::vector<Bytes> bad;
    bad.push_back(Bytes(good.begin(), good.end() - 1));              // truncated
    bad.push_back(Bytes(good.begin(), good.begin() + 30));           // truncated inside a field
    Bytes longer = good;
    longer.push_back(0);
    bad.push_back(longer);                                            // a byte too many
    Bytes neg = good;
    putI32(neg, 47, -1);
    bad.push_back(neg);                                               // negative count
    Bytes huge = good;
    putI32(huge, 47, 0x7fffffff);
    bad.push_back(huge);                                              // a count lcm-gen would allocate
    Bytes s0 = good;
    putI32(s0, 16, 0);
    bad.push_back(s0);                                                // string length 0
    Bytes sneg = good;
    putI32(sneg, 16, -5);
    bad.push_back(sneg);                                              // negative string length
    Bytes shuge = good;
    putI32(shuge, 16, 1 << 30);
    bad.push_back(shuge);                                             // string past the end
    Bytes nonul = good;
    nonul[22] = 'x';
    bad.push_back(nonul);                                             // string without its NUL
    bad.push_back(encode(frame("other", 1, 2)));                     // run id of another run
    bad.push_back(encode(frame("r1", 1, 3)));                        // 3 values for 2 channels
    thorlx_lcm::channel_frame nan = frame("r1", 1, 2);
    nan.values[1] = std::nan("");
    bad.push_back(encode(nan));                                       // not finite
    thorlx_lcm::channel_frame negseq = frame("r1", -3, 2);
    bad.push_back(encode(negseq));
    for (std::size_t i = 0; i < bad.size(); ++i)
        EXPECT_EQ(feed(d, "THORLX/r1/FRAME", bad[i]), MessageKind::Malformed) << "case " << i << ": " << d.lastProblem();
    EXPECT_EQ(d.counts().malformed, std::int64_t(bad.size()));

    // Headers and ends too.
    Bytes h = encode(header("r1", 2));
    Bytes hcut(h.begin(), h.end() - 2);
    EXPECT_EQ(feed(d, "THORLX/r1/HEADER", hcut), MessageKind::Malformed);
    thorlx_lcm::run_header changed = header("r1", 3);
    EXPECT_EQ(feed(d, "THORLX/r1/HEADER", encode(changed)), MessageKind::Malformed) << d.lastProblem();
    thorlx_lcm::run_header zero_rate = header("r1", 2);
    zero_rate.sample_rate_hz = 0;
    EXPECT_EQ(feed(d, "THORLX/r1/HEADER", encode(zero_rate)), MessageKind::Malformed);
    Bytes e = encode(end("r1", 3));
    EXPECT_EQ(feed(d, "THORLX/r1/END", Bytes(e.begin(), e.end() - 1)), MessageKind::Malformed);
    thorlx_lcm::progress p;
    p.run_id = "r1";
    p.num_values = 1;
    p.names = {"cost"};
    p.values = {1.0};
    Bytes pb = encode(p);
    EXPECT_EQ(feed(d, "THORLX/r1/PROGRESS", pb), MessageKind::Progress);
    EXPECT_EQ(feed(d, "THORLX/r1/PROGRESS", Bytes(pb.begin(), pb.end() - 1)), MessageKind::Malformed);

    // None of it touched the run.
    for (int i = 0; i < 3; ++i) EXPECT_EQ(feed(d, "THORLX/r1/FRAME", encode(frame("r1", i, 2))), MessageKind::Frame);
    feed(d, "THORLX/r1/END", encode(end("r1", 3)));
    const ReceivedRun& r = *d.findRun("r1");
    EXPECT_TRUE(r.complete());
    EXPECT_EQ(r.header.channelCount(), 2u);
    EXPECT_GT(r.bad_messages, 0);
}

TEST(StreamDecoder, RandomDamageNeverCrashesAndIsClassified) {
    // Flipped bytes and cuts of valid messages: each is taken (if it still
    // makes sense), foreign or malformed; never an exception, a crash or a
    // runaway allocation.
    std::mt19937 rng(7);
    const std::vector<std::pair<std::string, Bytes>> originals = {
        {"THORLX/r1/HEADER", encode(header("r1", 5))},
        {"THORLX/r1/FRAME", encode(frame("r1", 0, 5))},
        {"THORLX/r1/END", encode(end("r1", 1))},
    };
    long classified = 0;
    for (int trial = 0; trial < 6000; ++trial) {
        StreamDecoder d;
        const auto& [ch, orig] = originals[trial % 3];
        Bytes b = orig;
        if (trial % 2) {
            b.resize(rng() % (b.size() + 1));
        } else {
            for (int k = 0; k < 1 + int(rng() % 4); ++k) b[rng() % b.size()] = std::uint8_t(rng());
        }
        MessageKind kind = MessageKind::Ignored;
        ASSERT_NO_THROW(kind = feed(d, ch, b));
        EXPECT_NE(kind, MessageKind::Ignored);
        if (kind == MessageKind::Malformed || kind == MessageKind::Foreign) ++classified;
    }
    EXPECT_GT(classified, 3000);
}

// A sequence number no run can reach (issue 13) is one malformed message, not
// billions of lost frames: beyond the header's frame count, or, before any header,
// a jump of more than a million frames.
TEST(StreamDecoder, AnImpossibleSequenceNumberIsOneMalformedMessage) {
    StreamDecoder d;
    feed(d, "THORLX/r1/HEADER", encode(header("r1", 2)));  // 100 samples: frames 0..99
    for (int i = 0; i < 3; ++i) feed(d, "THORLX/r1/FRAME", encode(frame("r1", i, 2)));
    EXPECT_EQ(feed(d, "THORLX/r1/FRAME", encode(frame("r1", 4000000000LL, 2))), MessageKind::Malformed);
    feed(d, "THORLX/r1/FRAME", encode(frame("r1", 3, 2)));
    EXPECT_EQ(d.runs()[0].lost, 0);
    EXPECT_EQ(d.counts().malformed, 1);
    EXPECT_EQ(feed(d, "THORLX/r1/END", encode(end("r1", 1LL << 40))), MessageKind::Malformed);
    EXPECT_EQ(d.counts().lost, 0);

    StreamDecoder bare;  // frames without a header
    feed(bare, "THORLX/r2/FRAME", encode(frame("r2", 0, 2)));
    EXPECT_EQ(feed(bare, "THORLX/r2/FRAME", encode(frame("r2", 5000000000LL, 2))), MessageKind::Malformed);
    EXPECT_EQ(bare.counts().lost, 0);
}
