// Streaming across processes, on loopback only: thorlx-sim --lcm
// tcpq://127.0.0.1:PORT against the Java LCM hub of Debian's liblcm-java
// (java -cp /usr/share/java/lcm.jar lcm.lcm.TCPService PORT), thorlx-monitor
// receiving and recording, lcm-logger and lcm-logplayer. Every process is
// started and stopped here (bounded waits, SIGKILL on timeout), ports are
// chosen free on 127.0.0.1. What is shown: no frame lost at 10 kHz over a
// 120 ms run; the values received equal those of the ISO-MME set thorlx-sim
// writes (and thorlx-compare reads the converted log); malformed and foreign
// messages are counted and skipped; a subscriber that starts late or dies does
// not disturb the simulation; a missing or unreachable URL is a clear error
// within seconds; the calibration streams its progress.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "stream/stream_test_support.h"
#include "thorlx/io/iso_mme.h"
#include "thorlx/stream/lcm_bus.h"
#include "thorlx/stream/lcm_channel_publisher.h"
#include "thorlx/stream/lcm_log.h"
#include "thorlx/stream/stream_decoder.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace stream_test;

namespace {

std::string src(const std::string& rel) { return std::string(THORLX_SOURCE_DIR) + "/" + rel; }
std::string scenario(const std::string& name) { return src("data/scenarios/" + name + ".json"); }

// A fresh folder for the current test.
std::string workDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path d = fs::path(THORLX_TEST_WORK_DIR) / info->name();
    fs::remove_all(d);
    fs::create_directories(d);
    return d.string();
}

struct ToolResult {
    int status = -1;  // -1: timed out (and killed)
    double seconds = 0;
    std::string out, err;
};

// Runs a program to its end, at most timeout_s (then it is killed and status is -1).
ToolResult run(const std::vector<std::string>& argv, const std::string& dir, const std::string& name,
               double timeout_s) {
    const std::string o = dir + "/" + name + ".out", e = dir + "/" + name + ".err";
    const auto t0 = Clock::now();
    ToolResult r;
    {
        Child c(argv, o, e);
        const auto st = c.wait(timeout_s);
        r.seconds = secondsSince(t0);
        if (st) r.status = *st;
        else c.stop(1.0);
    }
    r.out = readFile(o);
    r.err = readFile(e);
    return r;
}

json readJson(const std::string& path) {
    std::ifstream in(path);
    return json::parse(in);
}

// A monitor on the hub, ready once it says so (after its round trip through the hub).
std::unique_ptr<Child> startMonitor(const JavaHub& hub, const std::string& dir, const std::string& name,
                                    std::vector<std::string> extra) {
    std::vector<std::string> argv = {THORLX_MONITOR_EXE, "--lcm", hub.url(), "--plain",
                                     "--summary", dir + "/" + name + ".json"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto m = std::make_unique<Child>(argv, dir + "/" + name + ".out", dir + "/" + name + ".err");
    const std::string err = dir + "/" + name + ".err";
    EXPECT_TRUE(waitFor([&] { return fileContains(err, "listening on") || !m->running(); }, 30.0))
        << "the monitor did not get ready: " << readFile(err);
    EXPECT_TRUE(m->running()) << readFile(err);
    EXPECT_FALSE(fileContains(err, "no round trip")) << readFile(err);
    return m;
}

// Every channel of two ISO-MME data sets: same codes, units, time base, values bit for bit.
void expectSameDataSet(const std::string& a, const std::string& b) {
    const thorlx::ChannelSet x = thorlx::io::readIsoMme(a), y = thorlx::io::readIsoMme(b);
    ASSERT_EQ(x.channels.size(), y.channels.size()) << a << " vs " << b;
    EXPECT_NEAR(x.dt, y.dt, 1e-15);
    EXPECT_NEAR(x.t0, y.t0, 1e-15);
    for (std::size_t k = 0; k < x.channels.size(); ++k) {
        EXPECT_EQ(x.channels[k].iso_code, y.channels[k].iso_code);
        EXPECT_EQ(x.channels[k].unit, y.channels[k].unit);
        ASSERT_EQ(x.channels[k].values.size(), y.channels[k].values.size()) << x.channels[k].iso_code;
        for (std::size_t i = 0; i < x.channels[k].values.size(); ++i)
            ASSERT_EQ(x.channels[k].values[i], y.channels[k].values[i]) << x.channels[k].iso_code << " sample " << i;
    }
}

#define REQUIRE_HUB(hub)                              \
    JavaHub hub(THORLX_JAVA, THORLX_LCM_JAR, dir);    \
    if (!hub.ok()) GTEST_SKIP() << hub.why();

const std::vector<std::string> kFive = {"ball1", "ball2", "ball3", "heel1", "heel2"};

// thorlx-sim of the five scenarios into out (with extra options), at most 120 s.
ToolResult simFive(const std::string& dir, const std::string& name, const std::string& out,
                   std::vector<std::string> extra) {
    std::vector<std::string> argv = {THORLX_SIM_EXE};
    for (const auto& s : kFive) argv.push_back(scenario(s));
    argv.push_back("--out");
    argv.push_back(out);
    argv.insert(argv.end(), extra.begin(), extra.end());
    return run(argv, dir, name, 120.0);
}

void expectUndisturbed(const ToolResult& sim, const std::string& streamed, const std::string& reference) {
    ASSERT_EQ(sim.status, 0) << sim.err;
    for (const auto& s : kFive) {
        EXPECT_NE(sim.err.find(s + ": streamed 1201 of 1201 frames"), std::string::npos) << sim.err;
        expectSameDataSet(streamed + "/" + s + "/iso-mme", reference + "/" + s + "/iso-mme");
    }
    EXPECT_EQ(sim.err.find("warning"), std::string::npos) << sim.err;
    for (std::size_t p = sim.err.find(" dropped)"); p != std::string::npos; p = sim.err.find(" dropped)", p + 1))
        EXPECT_EQ(sim.err.substr(p - 2, 2), "(0") << sim.err;
}

}  // namespace

TEST(StreamProcesses, NoFrameLostAt10kHzAndTheValuesAreThoseOfTheIsoMmeSet) {
    const std::string dir = workDir();
    REQUIRE_HUB(hub);
    auto monitor = startMonitor(hub, dir, "monitor", {"--runs", "1", "--timeout", "60", "--record", dir + "/rec.lcm"});
    const ToolResult sim =
        run({THORLX_SIM_EXE, scenario("ball1"), "--out", dir + "/sim", "--lcm", hub.url(), "--lcm-every", "1"}, dir,
            "sim", 120.0);
    ASSERT_EQ(sim.status, 0) << sim.err;
    EXPECT_NE(sim.err.find("ball1: streamed 1201 of 1201 frames on " + hub.url() + " (0 dropped)"), std::string::npos)
        << sim.err;
    const auto st = monitor->wait(60.0);
    ASSERT_TRUE(st.has_value()) << "the monitor did not end";
    EXPECT_EQ(*st, 0) << readFile(dir + "/monitor.err");

    const json j = readJson(dir + "/monitor.json");
    ASSERT_EQ(j["runs"].size(), 1u) << j.dump(2);
    const json& r = j["runs"][0];
    EXPECT_EQ(r["scenario"], "ball1");
    EXPECT_EQ(r["frames"], 1201);
    EXPECT_EQ(r["frames_expected"], 1201);
    EXPECT_EQ(r["frames_total"], 1201);
    EXPECT_EQ(r["lost"], 0);
    EXPECT_EQ(r["joined_late"], false);
    EXPECT_EQ(r["complete"], true);
    EXPECT_EQ(j["counts"]["malformed"], 0);
    EXPECT_EQ(j["counts"]["foreign"], 0);
    // The peaks the monitor showed are those of the data set.
    const thorlx::ChannelSet written = thorlx::io::readIsoMme(dir + "/sim/iso-mme");
    for (const auto& c : written.channels) {
        EXPECT_EQ(r["peaks"][c.iso_code]["min"].get<double>(), *std::min_element(c.values.begin(), c.values.end()));
        EXPECT_EQ(r["peaks"][c.iso_code]["max"].get<double>(), *std::max_element(c.values.begin(), c.values.end()));
    }
    // The plain display: the final lines of the run.
    EXPECT_NE(readFile(dir + "/monitor.out").find("frames 1201/1201  lost 0  bad 0  [ended]"), std::string::npos)
        << readFile(dir + "/monitor.out");

    // The recording, back as a data set: the same values, and thorlx-compare reads it.
    const ToolResult conv =
        run({THORLX_MONITOR_EXE, "--log-to-iso", dir + "/rec.lcm", "--out", dir + "/conv"}, dir, "conv", 60.0);
    ASSERT_EQ(conv.status, 0) << conv.err;
    expectSameDataSet(dir + "/conv/iso-mme", dir + "/sim/iso-mme");
    const json s = readJson(dir + "/conv/summary.json");
    EXPECT_EQ(s["scenario"], "ball1");
    EXPECT_EQ(s["completed"], true);
    const ToolResult cmp = run({THORLX_COMPARE_EXE, "--runs", dir + "/conv", "--measurements",
                                src("data/measurements"), "--out", dir + "/compare", "--quiet"},
                               dir, "compare", 120.0);
    ASSERT_EQ(cmp.status, 0) << cmp.err;
    const json c = readJson(dir + "/compare/comparison.json");
    EXPECT_NE(c.dump().find("ball1"), std::string::npos);
}

TEST(StreamProcesses, MalformedAndForeignMessagesAreCountedAndSkipped) {
    const std::string dir = workDir();
    REQUIRE_HUB(hub);
    auto monitor = startMonitor(hub, dir, "monitor", {"--runs", "1", "--timeout", "60"});
    {
        thorlx::stream::LcmBus bus(hub.url());
        const std::vector<unsigned char> junk = {0xde, 0xad, 0xbe, 0xef, 0, 1, 2, 3, 4, 5, 6, 7, 8};
        ASSERT_TRUE(bus.publish("THORLX/junk-00000001/FRAME", junk.data(), junk.size()));     // foreign
        ASSERT_TRUE(bus.publish("THORLX/junk-00000001/STATUS", junk.data(), junk.size()));    // foreign
        // A real frame, made by a publisher of our own on memq://, then cut
        // short, and sent again under another run's channel: both malformed.
        std::vector<unsigned char> cut;
        {
            auto memq = std::make_shared<thorlx::stream::LcmBus>("memq://");
            std::vector<unsigned char> frame;
            memq->subscribe("THORLX/.*/FRAME", [&](const thorlx::stream::RawMessage& m) {
                if (frame.empty()) frame.assign((const unsigned char*)m.data, (const unsigned char*)m.data + m.size);
            });
            thorlx::stream::LcmPublisherOptions o;
            thorlx::stream::LcmChannelPublisher pub(memq, o);
            thorlx::stream::RunHeader h;
            h.run_id = "probe-00000001";
            h.sample_rate_hz = 10000;
            h.sample_count = 1;
            h.iso_codes = {"11TIBILELOTHFOZ0"};
            h.names = {"c"};
            h.units = {"N"};
            h.frames = {""};
            h.quantities = {""};
            h.cfc = {0};
            pub.beginRun(h);
            const double v = 1.0;
            pub.publishFrame(0, 0, 0.0, &v, 1);
            pub.endRun({true, "", 1, 0.0});
            while (memq->handle(0) > 0) {
            }
            ASSERT_GT(frame.size(), 8u);
            cut.assign(frame.begin(), frame.begin() + 12);
            ASSERT_TRUE(bus.publish("THORLX/probe-00000001/FRAME", cut.data(), cut.size()));  // malformed
            ASSERT_TRUE(bus.publish("THORLX/other-00000002/FRAME", frame.data(), frame.size()));  // wrong run id: malformed
        }
    }
    const ToolResult sim = run({THORLX_SIM_EXE, scenario("heel1"), "--out", dir + "/sim", "--lcm", hub.url()}, dir,
                               "sim", 120.0);
    ASSERT_EQ(sim.status, 0) << sim.err;
    const auto st = monitor->wait(60.0);
    ASSERT_TRUE(st.has_value());
    EXPECT_EQ(*st, 0);
    const json j = readJson(dir + "/monitor.json");
    EXPECT_EQ(j["counts"]["foreign"], 2) << j.dump(2);
    EXPECT_EQ(j["counts"]["malformed"], 2) << j.dump(2);
    bool found = false;
    for (const json& r : j["runs"])
        if (r["scenario"] == "heel1") {
            found = true;
            EXPECT_EQ(r["complete"], true);
            EXPECT_EQ(r["lost"], 0);
            EXPECT_EQ(r["frames"], 1201);
        }
    EXPECT_TRUE(found) << j.dump(2);
    const std::string err = readFile(dir + "/monitor.err");
    EXPECT_NE(err.find("foreign message on THORLX/junk-00000001/FRAME"), std::string::npos) << err;
    EXPECT_NE(err.find("malformed message on THORLX/probe-00000001/FRAME"), std::string::npos) << err;
}

TEST(StreamProcesses, ASubscriberThatStartsLateDoesNotDisturbTheSimulation) {
    const std::string dir = workDir();
    REQUIRE_HUB(hub);
    const ToolResult ref = simFive(dir, "reference", dir + "/reference", {"--quiet"});
    ASSERT_EQ(ref.status, 0) << ref.err;
    // The simulation first; the monitor once the first run has been streamed.
    std::unique_ptr<Child> sim = std::make_unique<Child>(
        std::vector<std::string>{THORLX_SIM_EXE, scenario("ball1"), scenario("ball2"), scenario("ball3"),
                                 scenario("heel1"), scenario("heel2"), "--out", dir + "/streamed", "--lcm", hub.url()},
        dir + "/sim.out", dir + "/sim.err");
    ASSERT_TRUE(waitFor([&] { return fileContains(dir + "/sim.err", "ball1: streamed") || !sim->running(); }, 60.0));
    auto monitor = std::make_unique<Child>(
        std::vector<std::string>{THORLX_MONITOR_EXE, "--lcm", hub.url(), "--plain", "--timeout", "30", "--summary",
                                 dir + "/monitor.json"},
        dir + "/monitor.out", dir + "/monitor.err");
    const auto st = sim->wait(120.0);
    ASSERT_TRUE(st.has_value()) << "thorlx-sim did not end";
    ToolResult r;
    r.status = *st;
    r.err = readFile(dir + "/sim.err");
    expectUndisturbed(r, dir + "/streamed", dir + "/reference");
    // The monitor is fine too: whatever it received, nothing was lost or bad.
    ASSERT_TRUE(waitFor([&] { return fileContains(dir + "/monitor.err", "listening on") || !monitor->running(); }, 30.0));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(monitor->stop(10.0), 0) << readFile(dir + "/monitor.err");
    const json j = readJson(dir + "/monitor.json");
    EXPECT_EQ(j["counts"]["lost"], 0) << j.dump(2);
    EXPECT_EQ(j["counts"]["malformed"], 0);
    for (const json& run : j["runs"])
        if (run["has_header"] == true && run["joined_late"] == false) EXPECT_EQ(run["complete"], true) << run.dump(2);
}

TEST(StreamProcesses, ASubscriberThatDiesDoesNotDisturbTheSimulation) {
    const std::string dir = workDir();
    REQUIRE_HUB(hub);
    const ToolResult ref = simFive(dir, "reference", dir + "/reference", {"--quiet"});
    ASSERT_EQ(ref.status, 0) << ref.err;
    auto monitor = startMonitor(hub, dir, "monitor", {"--timeout", "60"});
    std::unique_ptr<Child> sim = std::make_unique<Child>(
        std::vector<std::string>{THORLX_SIM_EXE, scenario("ball1"), scenario("ball2"), scenario("ball3"),
                                 scenario("heel1"), scenario("heel2"), "--out", dir + "/streamed", "--lcm", hub.url()},
        dir + "/sim.out", dir + "/sim.err");
    // Kill the monitor in the middle of the second run's stream, or as soon as
    // the first has been streamed.
    ASSERT_TRUE(waitFor([&] { return fileContains(dir + "/sim.err", "ball1: streamed") || !sim->running(); }, 60.0));
    monitor->signal(SIGKILL);
    EXPECT_EQ(monitor->wait(10.0).value_or(-1), 128 + SIGKILL);
    const auto st = sim->wait(120.0);
    ASSERT_TRUE(st.has_value()) << "thorlx-sim did not end";
    ToolResult r;
    r.status = *st;
    r.err = readFile(dir + "/sim.err");
    expectUndisturbed(r, dir + "/streamed", dir + "/reference");
    EXPECT_TRUE(hub.process().running()) << "the hub died with its subscriber";
}

TEST(StreamProcesses, AMissingOrUnreachableUrlIsAClearErrorQuickly) {
    const std::string dir = workDir();
    const std::string refused = "tcpq://127.0.0.1:" + std::to_string(freeLoopbackPort());
    struct Case {
        std::vector<std::string> argv;
        std::string expect;
    };
    const std::vector<Case> cases = {
        {{THORLX_SIM_EXE, scenario("ball1"), "--out", dir + "/out1", "--lcm", refused}, "Connection refused"},
        {{THORLX_SIM_EXE, scenario("ball1"), "--out", dir + "/out2", "--lcm", "udpm://239.255.76.67:7667"},
         "udpm:// (UDP multicast) is refused"},
        {{THORLX_SIM_EXE, scenario("ball1"), "--out", dir + "/out3", "--lcm", "tcpq://10.1.2.3:7700"},
         "only to a literal loopback address"},
        {{THORLX_SIM_EXE, scenario("ball1"), "--out", dir + "/out4", "--lcm", ""}, "no LCM URL given"},
        {{THORLX_SIM_EXE, scenario("ball1"), "--out", dir + "/out5", "--lcm", "memq://", "--lcm-every", "0"},
         "option --lcm-every: 0 is outside [1,"},
        {{THORLX_MONITOR_EXE, "--lcm", refused, "--timeout", "30"}, "Connection refused"},
        {{THORLX_MONITOR_EXE, "--lcm", "udpm://239.255.76.67:7667"}, "udpm:// (UDP multicast) is refused"},
        {{THORLX_CALIBRATE_EXE, "--model", src("models/thorlx_left.urdf"), "--measurements",
          src("data/measurements/ball1"), "--params", "tibia_compliance_spring.K0", "--out", dir + "/cal", "--lcm",
          refused},
         "Connection refused"},
    };
    int i = 0;
    for (const Case& c : cases) {
        const ToolResult r = run(c.argv, dir, "case" + std::to_string(i++), 20.0);
        EXPECT_EQ(r.status, 2) << c.argv[0] << " " << c.argv.back() << ": " << r.err;
        EXPECT_LT(r.seconds, 5.0) << r.err;
        EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    }
    EXPECT_NE(readFile(dir + "/case0.err").find("lcm.lcm.TCPService"), std::string::npos) << readFile(dir + "/case0.err");
    for (const char* out : {"/out1", "/out2", "/out3", "/out4", "/out5", "/cal"})
        EXPECT_FALSE(fs::exists(dir + out)) << out << " was written";

    // A server that accepts but never answers the handshake: an error after the connect timeout.
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0);
    socklen_t len = sizeof sa;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len);
    ::listen(fd, 4);
    const std::string silent = "tcpq://127.0.0.1:" + std::to_string(ntohs(sa.sin_port));
    for (const std::vector<std::string>& argv :
         {std::vector<std::string>{THORLX_SIM_EXE, scenario("ball1"), "--out", dir + "/out6", "--lcm", silent},
          std::vector<std::string>{THORLX_MONITOR_EXE, "--lcm", silent, "--timeout", "30"}}) {
        const ToolResult r = run(argv, dir, "silent", 20.0);
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_LT(r.seconds, 6.0);
        EXPECT_NE(r.err.find("did not answer the LCM handshake"), std::string::npos) << r.err;
    }
    ::close(fd);
}

TEST(StreamProcesses, LcmLoggerRecordsAndLcmLogplayerReplaysIntoTheMonitor) {
    const std::string dir = workDir();
    if (!executable(THORLX_LCM_LOGGER) || !executable(THORLX_LCM_LOGPLAYER))
        GTEST_SKIP() << "lcm-logger or lcm-logplayer missing: install liblcm-bin";
    REQUIRE_HUB(hub);
    const std::string log = dir + "/logger.lcm";
    // Debian's lcm-logger 1.3.1 takes --lcm-url=URL (not -l URL).
    auto logger = std::make_unique<Child>(
        std::vector<std::string>{THORLX_LCM_LOGGER, "--lcm-url=" + hub.url(), "-f", "-q", "--flush-interval=10", log},
        dir + "/logger.out", dir + "/logger.err");
    // The logger is recording once a probe of ours shows up in its file. (It
    // flushes its file only when a message arrives after --flush-interval: the
    // probes also push the run's last messages out.)
    thorlx::stream::LcmBus bus(hub.url());
    const char probe = 1;
    {
        ASSERT_TRUE(waitFor(
            [&] {
                bus.publish("THORLX_TEST_PROBE", &probe, 1);
                std::error_code ec;
                return fs::exists(log, ec) && fs::file_size(log, ec) > 0;
            },
            30.0, 0.1))
            << "lcm-logger did not record: " << readFile(dir + "/logger.err");
    }
    const ToolResult sim = run({THORLX_SIM_EXE, scenario("ball2"), "--out", dir + "/sim", "--lcm", hub.url()}, dir,
                               "sim", 120.0);
    ASSERT_EQ(sim.status, 0) << sim.err;
    // Wait for the run's end in the log, then stop the logger.
    ASSERT_TRUE(waitFor(
        [&] {
            bus.publish("THORLX_TEST_PROBE", &probe, 1);
            thorlx::stream::StreamDecoder d;
            thorlx::stream::readLcmLog(log, [&](const thorlx::stream::RawMessage& m) { d.handle(m.channel, m.data, m.size); });
            return !d.runs().empty() && d.runs()[0].has_end;
        },
        30.0, 0.1));
    logger->signal(SIGINT);
    EXPECT_EQ(logger->wait(10.0).value_or(-1), 0) << readFile(dir + "/logger.err");

    const ToolResult conv = run({THORLX_MONITOR_EXE, "--log-to-iso", log, "--out", dir + "/from_logger"}, dir, "conv",
                                60.0);
    ASSERT_EQ(conv.status, 0) << conv.err;
    expectSameDataSet(dir + "/from_logger/iso-mme", dir + "/sim/iso-mme");

    // lcm-logplayer replays the log into a monitor that records it again.
    auto monitor = startMonitor(hub, dir, "monitor", {"--runs", "1", "--timeout", "60", "--record", dir + "/replayed.lcm"});
    const ToolResult player = run({THORLX_LCM_LOGPLAYER, "--lcm-url=" + hub.url(), log}, dir, "player", 60.0);
    EXPECT_EQ(player.status, 0) << player.err;
    const auto st = monitor->wait(60.0);
    ASSERT_TRUE(st.has_value());
    EXPECT_EQ(*st, 0) << readFile(dir + "/monitor.err");
    const json j = readJson(dir + "/monitor.json");
    ASSERT_EQ(j["runs"].size(), 1u) << j.dump(2);
    EXPECT_EQ(j["runs"][0]["complete"], true);
    EXPECT_EQ(j["runs"][0]["lost"], 0);
    EXPECT_EQ(j["runs"][0]["frames"], 1201);
    const ToolResult conv2 = run({THORLX_MONITOR_EXE, "--log-to-iso", dir + "/replayed.lcm", "--out", dir + "/replayed"},
                                 dir, "conv2", 60.0);
    ASSERT_EQ(conv2.status, 0) << conv2.err;
    expectSameDataSet(dir + "/replayed/iso-mme", dir + "/sim/iso-mme");
}

TEST(StreamProcesses, CalibrationStreamsItsProgress) {
    const std::string dir = workDir();
    REQUIRE_HUB(hub);
    auto monitor = startMonitor(hub, dir, "monitor", {"--timeout", "60"});
    // A parameter Ball 1 responds to (its tibia slider is locked: K0 would be a failed fit, exit 1).
    const ToolResult cal = run({THORLX_CALIBRATE_EXE, "--model", src("models/thorlx_left.urdf"), "--measurements",
                                src("data/measurements/ball1"), "--params", "ankle_dorsi_soft_stop.moment_scale",
                                "--max-iterations", "2", "--out", dir + "/cal", "--lcm", hub.url()},
                               dir, "calibrate", 300.0);
    ASSERT_EQ(cal.status, 0) << cal.err;
    ASSERT_TRUE(waitFor([&] { return fileContains(dir + "/monitor.out", "progress calibrate-"); }, 10.0))
        << readFile(dir + "/monitor.out");
    EXPECT_EQ(monitor->stop(10.0), 0);
    const json j = readJson(dir + "/monitor.json");
    EXPECT_GE(j["counts"]["progress"].get<int>(), 1) << j.dump(2);
    const std::string out = readFile(dir + "/monitor.out");
    EXPECT_NE(out.find("(thorlx-calibrate): iteration 0  cost "), std::string::npos) << out;
    EXPECT_NE(out.find("ankle_dorsi_soft_stop.moment_scale"), std::string::npos) << out;
}
