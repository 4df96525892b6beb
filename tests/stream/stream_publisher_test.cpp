// Publishing inside one process: the run loop's hook (with the mock), the
// LCM publisher on memq:// against a subscriber on the same bus, the URL
// policy (nothing but loopback), and every transport failure bounded: a
// refused port, a server that never answers, one that is not an LCM hub, a
// hub that stops reading, one that hangs up. The run is never disturbed.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "sim/sim_test_support.h"
#include "stream/stream_test_support.h"
#include "thorlx/error.h"
#include "thorlx/stream/lcm_bus.h"
#include "thorlx/stream/lcm_channel_publisher.h"
#include "thorlx/stream/mock_channel_publisher.h"
#include "thorlx/stream/stream_decoder.h"

using namespace thorlx;
using namespace thorlx::stream;
using thorlx::test::bundledScenario;
using thorlx::test::bundledTable;
using stream_test::Clock;
using stream_test::secondsSince;

namespace {

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

void expectSameChannels(const ChannelSet& a, const ChannelSet& b) {
    ASSERT_EQ(a.channels.size(), b.channels.size());
    for (std::size_t k = 0; k < a.channels.size(); ++k) {
        EXPECT_EQ(a.channels[k].iso_code, b.channels[k].iso_code);
        ASSERT_EQ(a.channels[k].values.size(), b.channels[k].values.size()) << a.channels[k].iso_code;
        for (std::size_t i = 0; i < a.channels[k].values.size(); ++i)
            ASSERT_EQ(a.channels[k].values[i], b.channels[k].values[i]) << a.channels[k].iso_code << " sample " << i;
    }
}

// A loopback TCP server for the failure cases: accepts every connection and
// does what `mode` says with it.
class FakeServer {
public:
    enum Mode { Silent, NotLcm, Stall, HangUp };
    explicit FakeServer(Mode mode) : mode_(mode) {
        fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
        const int small = 4096;
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
        sockaddr_in sa{};
        sa.sin_family = AF_INET;
        sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        ::bind(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa);
        socklen_t len = sizeof sa;
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&sa), &len);
        port_ = ntohs(sa.sin_port);
        ::listen(fd_, 8);
        if (mode_ != Silent) thread_ = std::thread([this] { serve(); });
    }
    ~FakeServer() {
        stop_ = true;
        ::shutdown(fd_, SHUT_RDWR);
        if (thread_.joinable()) thread_.join();
        for (int c : clients_) ::close(c);
        ::close(fd_);
    }
    std::string url() const { return "tcpq://127.0.0.1:" + std::to_string(port_); }

private:
    void serve() {
        while (!stop_) {
            pollfd pf{fd_, POLLIN, 0};
            if (::poll(&pf, 1, 50) != 1) continue;
            const int c = ::accept(fd_, nullptr, nullptr);
            if (c < 0) continue;
            if (mode_ == NotLcm) {
                const char reply[] = "HTTP/1.0 200 OK\r\n\r\n";
                ::send(c, reply, sizeof reply - 1, MSG_NOSIGNAL);
                ::close(c);
                continue;
            }
            unsigned char hello[8];
            std::size_t got = 0;
            while (got < 8) {
                pollfd pc{c, POLLIN, 0};
                if (::poll(&pc, 1, 2000) != 1) break;
                const ssize_t k = ::recv(c, hello + got, 8 - got, 0);
                if (k <= 0) break;
                got += std::size_t(k);
            }
            const std::uint32_t reply[2] = {htonl(0x287617fau), htonl(0x0100u)};
            ::send(c, reply, sizeof reply, MSG_NOSIGNAL);
            if (mode_ == HangUp && ++accepted_ == 2) {  // the probe's connection is the first
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
                ::close(c);
                continue;
            }
            const int small = 4096;
            ::setsockopt(c, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
            clients_.push_back(c);  // Stall: never read from it
        }
    }
    Mode mode_;
    int fd_ = -1, port_ = 0, accepted_ = 0;
    std::atomic<bool> stop_{false};
    std::thread thread_;
    std::vector<int> clients_;
};

}  // namespace

TEST(StreamPublisher, TheRunLoopPublishesEverySampleToTheMock) {
    const Scenario sc = bundledScenario("ball1");
    MockChannelPublisher mock;
    const RunResult r = runScenario(sc, bundledTable(), {}, &mock, 1);
    ASSERT_TRUE(r.completed) << r.failure;
    EXPECT_TRUE(mock.misuse().empty());
    ASSERT_EQ(mock.runs().size(), 1u);
    const auto& run = mock.runs()[0];
    const RunHeader& h = run.header;
    EXPECT_EQ(h.validate(), "");
    EXPECT_EQ(h.scenario, "ball1");
    EXPECT_EQ(h.model_file, sc.model_file);
    EXPECT_EQ(h.run_id.rfind("ball1-", 0), 0u) << h.run_id;
    EXPECT_DOUBLE_EQ(h.sample_rate_hz, 10000);
    EXPECT_EQ(h.sample_count, std::int64_t(r.channels.sampleCount()));
    EXPECT_EQ(h.quantities, r.channel_quantities);
    ASSERT_EQ(h.channelCount(), r.channels.channels.size());
    for (std::size_t k = 0; k < h.channelCount(); ++k) {
        EXPECT_EQ(h.iso_codes[k], r.channels.channels[k].iso_code);
        EXPECT_EQ(h.units[k], r.channels.channels[k].unit);
        EXPECT_EQ(h.cfc[k], r.channels.channels[k].cfc);
    }
    ASSERT_EQ(run.frames.size(), r.channels.sampleCount());
    for (std::size_t i = 0; i < run.frames.size(); ++i) {
        ASSERT_EQ(run.frames[i].sequence, std::int64_t(i));
        ASSERT_EQ(run.frames[i].sample_index, std::int64_t(i));
        ASSERT_EQ(run.frames[i].time, r.channels.timeAt(i));
        for (std::size_t k = 0; k < h.channelCount(); ++k)
            ASSERT_EQ(run.frames[i].values[k], r.channels.channels[k].values[i]);
    }
    ASSERT_TRUE(run.end.has_value());
    EXPECT_TRUE(run.end->completed);
    EXPECT_EQ(run.end->samples, std::int64_t(r.channels.sampleCount()));

    // Without a publisher the run is the same, bit for bit.
    const RunResult plain = runScenario(sc, bundledTable());
    expectSameChannels(plain.channels, r.channels);
}

TEST(StreamPublisher, DecimationPublishesEveryKthSample) {
    MockChannelPublisher mock;
    const RunResult r = runScenario(bundledScenario("heel1"), bundledTable(), {}, &mock, 7);
    ASSERT_TRUE(r.completed);
    const auto& run = mock.runs().at(0);
    EXPECT_EQ(run.header.decimation, 7);
    EXPECT_EQ(std::int64_t(run.frames.size()), run.header.frameCount());
    EXPECT_EQ(run.frames.size(), (r.channels.sampleCount() + 6) / 7);
    for (std::size_t j = 0; j < run.frames.size(); ++j) {
        EXPECT_EQ(run.frames[j].sequence, std::int64_t(j));
        EXPECT_EQ(run.frames[j].sample_index, std::int64_t(7 * j));
        EXPECT_EQ(run.frames[j].values[3], r.channels.channels[3].values[7 * j]);
    }
    EXPECT_NE(errorOf([] {
                  MockChannelPublisher m;
                  runScenario(bundledScenario("heel1"), bundledTable(), {}, &m, 0);
              }).find("publish_every must be at least 1 (got 0)"),
              std::string::npos);
}

TEST(StreamPublisher, MemqInOneProcessDeliversEveryFrameExactly) {
    auto bus = std::make_shared<LcmBus>("memq://");
    StreamDecoder decoder;
    bus->subscribe("THORLX/.*", [&](const RawMessage& m) { decoder.handle(m.channel, m.data, m.size); });
    LcmChannelPublisher pub(bus, LcmPublisherOptions{});
    const RunResult r = runScenario(bundledScenario("ball1"), bundledTable(), {}, &pub, 1);
    ASSERT_TRUE(r.completed);
    ProgressReport p{"calibrate-0000abcd", "test", "iteration", 3, 0.5, 1.25, {"cost", "iso_total"}, {2.5, 0.9}, "hi"};
    pub.publishProgress(p);
    // Let the sender thread pass the progress message on, then take everything in
    // until the progress message (sent last) has arrived: under load the queue's
    // wake-up may lag the sender's count, so one drain is not enough.
    stream_test::waitFor([&] { return pub.stats().messages_sent >= 1204; }, 5.0);
    stream_test::waitFor(
        [&] {
            while (bus->handle(0) > 0) {
            }
            return !decoder.progress().empty();
        },
        5.0);
    const PublisherStats st = pub.stats();
    EXPECT_EQ(st.frames_offered, 1201);
    EXPECT_EQ(st.frames_sent, 1201);
    EXPECT_EQ(st.frames_dropped, 0);
    EXPECT_EQ(st.error, "");
    ASSERT_EQ(decoder.runs().size(), 1u);
    const ReceivedRun& got = decoder.runs()[0];
    EXPECT_TRUE(got.complete());
    EXPECT_EQ(got.header.scenario, "ball1");
    EXPECT_EQ(decoder.counts().malformed + decoder.counts().foreign, 0);
    ChannelSet received = toChannelSet(got);
    expectSameChannels(received, r.channels);
    EXPECT_EQ(received.dt, r.channels.dt);
    ASSERT_EQ(decoder.progress().size(), 1u);
    EXPECT_EQ(decoder.progress()[0].names, p.names);
    EXPECT_EQ(decoder.progress()[0].values, p.values);
    EXPECT_EQ(decoder.progress()[0].iteration, 3);
    EXPECT_EQ(decoder.progress()[0].message, "hi");
}

TEST(StreamPublisher, OnlyLoopbackUrlsAreAccepted) {
    for (const char* ok : {"memq://", "tcpq://127.0.0.1:7700", "tcpq://127.1.2.3:1", "tcpq://", "file:///tmp/x.lcm?mode=w"})
        EXPECT_EQ(checkLcmUrl(ok), "") << ok;
    const std::vector<std::pair<std::string, std::string>> refused = {
        {"", "no LCM URL given"},
        {"udpm://239.255.76.67:7667", "udpm:// (UDP multicast) is refused"},
        {"udpm://127.0.0.1:7667?ttl=0", "udpm:// (UDP multicast) is refused"},
        {"udpm://", "udpm:// (UDP multicast) is refused"},
        {"tcpq://10.0.0.1:7700", "only to a literal loopback address"},
        {"tcpq://192.168.1.5", "only to a literal loopback address"},
        {"tcpq://localhost:7700", "only to a literal loopback address"},
        {"tcpq://127.0.0.1:99999", "not a number from 1 to 65535"},
        {"tcpq://127.0.0.1:80?x=1", "takes no options"},
        {"memq://somewhere", "memq:// takes no address"},
        {"mpudpm://239.255.76.67:7667", "unknown or refused provider"},
        {"127.0.0.1:7700", "expected PROVIDER://"},
    };
    for (const auto& [url, why] : refused) {
        EXPECT_NE(checkLcmUrl(url).find(why), std::string::npos) << url << ": " << checkLcmUrl(url);
        const std::string e = errorOf([&] { LcmBus bus(url); });
        EXPECT_NE(e.find(why), std::string::npos) << url << ": " << e;
        LcmPublisherOptions o;
        o.url = url;
        EXPECT_NE(errorOf([&] { LcmChannelPublisher p(o); }).find(why), std::string::npos) << url;
    }
    EXPECT_NE(checkLcmUrl("udpm://239.255.76.67:7667").find("tcpq://127.0.0.1:PORT"), std::string::npos);
}

TEST(StreamPublisher, NothingListeningIsAClearErrorAtOnce) {
    const int port = stream_test::freeLoopbackPort();
    const auto t0 = Clock::now();
    const std::string e = errorOf([&] { LcmBus bus("tcpq://127.0.0.1:" + std::to_string(port)); });
    EXPECT_LT(secondsSince(t0), 1.0);
    EXPECT_NE(e.find("Connection refused"), std::string::npos) << e;
    EXPECT_NE(e.find("lcm.lcm.TCPService " + std::to_string(port)), std::string::npos) << e;
}

TEST(StreamPublisher, AServerThatNeverAnswersTimesOut) {
    FakeServer silent(FakeServer::Silent);  // listens, never accepts
    const auto t0 = Clock::now();
    const std::string e = errorOf([&] { LcmBus bus(silent.url(), 0.4); });
    EXPECT_LT(secondsSince(t0), 2.0);
    EXPECT_GE(secondsSince(t0), 0.35);
    EXPECT_NE(e.find("did not answer the LCM handshake"), std::string::npos) << e;
}

TEST(StreamPublisher, AServerThatIsNotAnLcmHubIsRefused) {
    FakeServer other(FakeServer::NotLcm);
    const auto t0 = Clock::now();
    const std::string e = errorOf([&] { LcmBus bus(other.url(), 2.0); });
    EXPECT_LT(secondsSince(t0), 2.5);
    EXPECT_NE(e.find("not as an LCM TCP hub"), std::string::npos) << e;
}

TEST(StreamPublisher, AHubThatStopsReadingCostsFramesNotTheRun) {
    FakeServer stalled(FakeServer::Stall);
    LcmPublisherOptions o;
    o.url = stalled.url();
    o.queue_frames = 1000;
    o.flush_timeout_s = 0.5;
    std::mutex wm;
    std::vector<std::string> warnings;
    o.on_warning = [&](const std::string& w) {
        std::lock_guard<std::mutex> lk(wm);
        warnings.push_back(w);
    };
    LcmChannelPublisher pub(o);
    RunHeader h;
    h.run_id = "stall-00000001";
    h.sample_rate_hz = 10000;
    h.sample_count = 100000;
    for (int k = 0; k < 40; ++k) {
        h.iso_codes.push_back("11TIBILELOTHFOZ0");
        h.names.push_back("c");
        h.units.push_back("N");
        h.frames.push_back("");
        h.quantities.push_back("");
        h.cfc.push_back(0);
    }
    std::vector<double> v(40, 1.5);
    const auto t0 = Clock::now();
    pub.beginRun(h);
    // 100000 frames of 40 values (some 35 MB) in 200 bursts: the sender fills the
    // socket buffers, then blocks on the hub that does not read.
    double longest_call = 0;
    for (int i = 0; i < 100000; ++i) {
        const auto c0 = Clock::now();
        pub.publishFrame(i, i, i * 1e-4, v.data(), v.size());
        longest_call = std::max(longest_call, secondsSince(c0));
        if (i % 500 == 499) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    const double publishing = secondsSince(t0);
    pub.endRun({true, "", 100000, 1.0});
    const double total = secondsSince(t0);
    EXPECT_LT(publishing, 5.0) << "publishFrame waited on the transport";
    EXPECT_LT(longest_call, 0.05) << "publishFrame waited on the transport";
    EXPECT_LT(total, publishing + 0.5 + 2.5) << "endRun waited longer than flush_timeout_s";
    const PublisherStats st = pub.stats();
    EXPECT_EQ(st.frames_offered, 100000);
    EXPECT_GT(st.frames_dropped, 0);
    EXPECT_EQ(st.frames_sent + st.frames_dropped, 100000);
    EXPECT_NE(st.error.find("gave up after waiting"), std::string::npos) << st.error;
    std::lock_guard<std::mutex> lk(wm);
    ASSERT_EQ(warnings.size(), 2u);  // one for the first dropped frame, one for giving up (either order)
    const std::string both = warnings[0] + "\n" + warnings[1];
    EXPECT_NE(both.find("the sender fell behind"), std::string::npos) << both;
    EXPECT_NE(both.find("gave up after waiting 0.5"), std::string::npos) << both;
    EXPECT_NE(both.find("the run goes on without streaming"), std::string::npos) << both;
}

TEST(StreamPublisher, AHubThatHangsUpIsOneWarningAndTheRunGoesOn) {
    FakeServer hangup(FakeServer::HangUp);
    LcmPublisherOptions o;
    o.url = hangup.url();
    o.flush_timeout_s = 2.0;
    std::atomic<int> warnings{0};
    o.on_warning = [&](const std::string&) { ++warnings; };
    LcmChannelPublisher pub(o);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the hub has hung up
    MockChannelPublisher reference;
    const RunResult r = runScenario(bundledScenario("heel2"), bundledTable(), {}, &pub, 1);
    ASSERT_TRUE(r.completed) << r.failure;
    const RunResult plain = runScenario(bundledScenario("heel2"), bundledTable());
    expectSameChannels(plain.channels, r.channels);
    const PublisherStats st = pub.stats();
    EXPECT_NE(st.error, "");
    EXPECT_GT(st.frames_dropped, 0);
    EXPECT_EQ(st.frames_sent + st.frames_dropped, st.frames_offered);
    EXPECT_EQ(warnings, 1);
}
