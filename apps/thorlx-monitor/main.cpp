// thorlx-monitor: watch a channel stream live, record it, convert a recording.
//
//   thorlx-monitor --lcm URL [--prefix P] [--run ID] [--record FILE.lcm] [--channels CODE,...]
//                  [--runs N] [--timeout S] [--duration S] [--plain] [--summary FILE.json] [--quiet]
//   thorlx-monitor --log-to-iso LOG --out DIR [--prefix P] [--run ID]
//
// Live: subscribes to P/* (default THORLX/*: docs/streaming.md), shows per
// channel the latest value and the peaks of the run being received
// (refreshing lines on a terminal, plain lines otherwise), warns on lost
// frames (sequence gaps) and counts and skips malformed or foreign messages.
// --record writes every message received on P/* to an LCM log (lcm-logger's
// format). Ends on Ctrl-C or SIGTERM, after N runs ended (--runs), after S
// seconds without a message (--timeout) or in all (--duration); every wait is
// bounded. Exit status: 0 done; 1 the hub was lost, or --runs N runs did not end
// before --timeout or --duration; 2 bad usage or input (a URL refused, a hub
// unreachable at the start).
//
// --log-to-iso: reads an LCM log (this tool's --record, or lcm-logger's) and
// writes each run in it as a thorlx-sim output folder: DIR/iso-mme/ (ISO-MME),
// DIR/channels.csv and DIR/summary.json, which thorlx-compare --runs reads
// (several runs: DIR/<run id>/). A run with lost frames cannot be a data set
// (one time base): it is refused, naming the missing frames (exit status 2).

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/command_line.h"
#include "thorlx/error.h"
#include "thorlx/io/channel_csv.h"
#include "thorlx/io/iso_mme.h"
#include "thorlx/io/output_folder.h"
#include "thorlx/stream/lcm_bus.h"
#include "thorlx/stream/lcm_log.h"
#include "thorlx/stream/stream_decoder.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace thorlx;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

double positive(const std::string& opt, const std::string& v) {
    const double x = thorlx::cli::numberOption(opt, v);
    if (!(x > 0)) throw Error(opt + " expects a positive number, got '" + v + "'");
    return x;
}

// Warnings on stderr, at most 50 (a flood of bad messages must not bury the display).
struct Warnings {
    int shown = 0;
    long suppressed = 0;
    void operator()(const std::string& w) {
        if (shown < 50) {
            std::fprintf(stderr, "thorlx-monitor: warning: %s\n", w.c_str());
            ++shown;
        } else {
            ++suppressed;
        }
    }
};

std::string fmt(double v) {
    char b[32];
    if (!std::isfinite(v)) return "-";
    std::snprintf(b, sizeof b, std::abs(v) >= 1e5 || (v != 0 && std::abs(v) < 1e-3) ? "%.4g" : "%.4f", v);
    return b;
}

std::string secs(double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%g s", s);
    return b;
}

// The lines describing one run: a status line, then one per shown channel.
std::vector<std::string> runLines(const stream::ReceivedRun& r, const std::set<std::string>& only) {
    std::vector<std::string> lines;
    char b[512];
    const std::int64_t expected = r.has_header ? r.header.frameCount() : -1;
    std::snprintf(b, sizeof b, "run %s  scenario %s  t = %.4f s  frames %lld%s  lost %lld  bad %lld%s%s",
                  r.run_id.c_str(), r.has_header && !r.header.scenario.empty() ? r.header.scenario.c_str() : "-",
                  r.last_time, (long long)r.frames, expected >= 0 ? ("/" + std::to_string(expected)).c_str() : "",
                  (long long)r.lost, (long long)r.bad_messages, r.joined_late ? "  (joined late)" : "",
                  r.has_end ? (r.end.completed ? "  [ended]" : "  [failed]") : "");
    lines.push_back(b);
    if (!r.has_header) {
        lines.push_back("  (waiting for the run header to name the channels)");
        return lines;
    }
    std::snprintf(b, sizeof b, "  %-16s %-34s %12s %12s %12s  %s", "code", "name", "value", "min", "max", "unit");
    lines.push_back(b);
    for (std::size_t k = 0; k < r.header.channelCount() && k < r.last.size(); ++k) {
        if (!only.empty() && !only.count(r.header.iso_codes[k])) continue;
        std::snprintf(b, sizeof b, "  %-16s %-34.34s %12s %12s %12s  %s", r.header.iso_codes[k].c_str(),
                      r.header.names[k].c_str(), fmt(r.last[k]).c_str(), fmt(r.min[k]).c_str(), fmt(r.max[k]).c_str(),
                      r.header.units[k].c_str());
        lines.push_back(b);
    }
    return lines;
}

json runJson(const stream::ReceivedRun& r) {
    json gaps = json::array();
    for (const auto& g : r.gaps) gaps.push_back({g.first, g.second});
    json j = {{"run_id", r.run_id},
              {"scenario", r.has_header ? r.header.scenario : ""},
              {"has_header", r.has_header},
              {"has_end", r.has_end},
              {"completed", r.has_end && r.end.completed},
              {"complete", r.complete()},
              {"frames", r.frames},
              {"frames_expected", r.has_header ? r.header.frameCount() : -1},
              {"frames_total", r.end_frames_total},
              {"frames_dropped_by_publisher", r.end_frames_dropped},
              {"first_sequence", r.first_sequence},
              {"last_sequence", r.last_sequence},
              {"joined_late", r.joined_late},
              {"lost", r.lost},
              {"gaps", gaps},
              {"out_of_order", r.out_of_order},
              {"bad_messages", r.bad_messages},
              {"last_time_s", r.last_time}};
    if (r.has_header) {
        json peaks = json::object();
        for (std::size_t k = 0; k < r.header.channelCount() && k < r.min.size(); ++k)
            peaks[r.header.iso_codes[k]] = {{"min", r.min[k]}, {"max", r.max[k]}, {"last", r.last[k]}};
        j["peaks"] = peaks;
    }
    return j;
}

json countsJson(const stream::DecoderCounts& c) {
    return {{"messages", c.messages}, {"headers", c.headers},   {"frames", c.frames},
            {"ends", c.ends},         {"progress", c.progress}, {"foreign", c.foreign},
            {"malformed", c.malformed}, {"ignored", c.ignored}, {"lost", c.lost},
            {"out_of_order", c.out_of_order}};
}

struct LiveArgs {
    std::string url, prefix = "THORLX", run, record, summary;
    std::set<std::string> channels;
    long runs = 0;
    double timeout = 0, duration = 0;
    bool plain = false, quiet = false;
};

int live(const LiveArgs& a) {
    Warnings warnings;
    stream::DecoderOptions dopt;
    dopt.channel_prefix = a.prefix;
    dopt.keep_samples = false;
    dopt.run_id = a.run;
    stream::StreamDecoder decoder(dopt);
    decoder.on_warning = [&](const std::string& w) { warnings(w); };

    stream::LcmBus bus(a.url);
    std::unique_ptr<stream::LcmLogWriter> log;
    if (!a.record.empty()) log = std::make_unique<stream::LcmLogWriter>(a.record);

    auto last_message = Clock::now();
    bus.subscribe(a.prefix + "/.*", [&](const stream::RawMessage& m) {
        last_message = Clock::now();
        if (log) log->write(m);
        decoder.handle(m.channel, m.data, m.size);
    });

    // A round trip through the hub: once our own message comes back, the hub
    // has our subscription and nothing published from now on is missed.
    if (a.url.rfind("tcpq://", 0) == 0) {
        const std::string ping = a.prefix + "_MONITOR/" + std::to_string(getpid()) + "/PING";
        bool echoed = false;
        bus.subscribe(ping, [&](const stream::RawMessage&) { echoed = true; });
        const char byte = 0;
        bus.publish(ping, &byte, 1);
        const auto until = Clock::now() + std::chrono::seconds(3);
        while (!echoed && Clock::now() < until && !g_stop) bus.handle(50);
        if (!echoed) warnings("no round trip through the hub at " + a.url + " within 3 s: the first messages may be missed");
    }
    std::fprintf(stderr, "thorlx-monitor: listening on %s (channels %s/*)%s\n", a.url.c_str(), a.prefix.c_str(),
                 log ? (", recording to " + a.record).c_str() : "");

    const bool tty = !a.plain && !a.quiet && isatty(1);
    const auto start = Clock::now();
    auto next_draw = start;
    std::size_t drawn = 0;  // lines on screen (tty)
    std::set<std::string> ended;
    std::size_t progress_seen = 0;
    int status = 0;
    std::string stop_reason = "stopped";
    auto heartbeat = start;

    auto draw = [&]() {
        if (a.quiet) return;
        const stream::ReceivedRun* cur = nullptr;
        for (const auto& r : decoder.runs())
            if (r.frames > 0 || r.has_header) cur = &r;
        std::vector<std::string> lines;
        if (cur) lines = runLines(*cur, a.channels);
        const auto& pr = decoder.progress();
        if (!pr.empty()) {
            const stream::ProgressReport& p = pr.back();
            std::string l = "progress " + p.run_id + " (" + p.source + "): " + p.stage;
            if (p.iteration >= 0) l += " " + std::to_string(p.iteration);
            for (std::size_t k = 0; k < p.names.size() && k < 4; ++k) l += "  " + p.names[k] + " " + fmt(p.values[k]);
            lines.push_back(l);
        }
        const auto& c = decoder.counts();
        lines.push_back("messages " + std::to_string(c.messages) + "  lost frames " + std::to_string(c.lost) +
                        "  foreign " + std::to_string(c.foreign) + "  malformed " + std::to_string(c.malformed));
        std::string out;
        if (drawn) out += "\033[" + std::to_string(drawn) + "A";
        for (const auto& l : lines) out += "\033[2K" + l + "\n";
        out += "\033[J";
        std::fputs(out.c_str(), stdout);
        std::fflush(stdout);
        drawn = lines.size();
    };

    while (!g_stop) {
        try {
            bus.handle(20);
            while (bus.handle(0) > 0 && !g_stop) {
            }
        } catch (const Error& e) {
            stop_reason = e.what();
            status = 1;  // the stream was lost during the work
            break;
        }
        const auto now = Clock::now();
        // Runs that ended: their final lines (plain), and the --runs count.
        for (const auto& r : decoder.runs()) {
            if (!r.has_end || ended.count(r.run_id)) continue;
            ended.insert(r.run_id);
            if (!tty && !a.quiet) {
                for (const auto& l : runLines(r, a.channels)) std::printf("%s\n", l.c_str());
                std::fflush(stdout);
            }
        }
        if (!tty && !a.quiet) {
            const auto& pr = decoder.progress();
            for (; progress_seen < pr.size(); ++progress_seen) {
                const stream::ProgressReport& p = pr[progress_seen];
                std::string l = "progress " + p.run_id + " (" + p.source + "): " + p.stage;
                if (p.iteration >= 0) l += " " + std::to_string(p.iteration);
                for (std::size_t k = 0; k < p.names.size(); ++k) l += "  " + p.names[k] + " " + fmt(p.values[k]);
                std::printf("%s\n", l.c_str());
            }
            if (now - heartbeat >= std::chrono::seconds(1)) {
                heartbeat = now;
                for (const auto& r : decoder.runs())
                    if (!r.has_end && r.frames > 0)
                        std::printf("run %s: t = %.4f s, frames %lld, lost %lld\n", r.run_id.c_str(), r.last_time,
                                    (long long)r.frames, (long long)r.lost);
            }
            std::fflush(stdout);
        }
        if (tty && now >= next_draw) {
            draw();
            next_draw = now + std::chrono::milliseconds(100);
        }
        if (a.runs > 0 && long(ended.size()) >= a.runs) {
            stop_reason = std::to_string(ended.size()) + (ended.size() == 1 ? " run ended" : " runs ended");
            break;
        }
        if (a.timeout > 0 && now - last_message >= std::chrono::duration<double>(a.timeout)) {
            stop_reason = "no message for " + secs(a.timeout);
            if (a.runs > 0) status = 1;
            break;
        }
        if (a.duration > 0 && now - start >= std::chrono::duration<double>(a.duration)) {
            stop_reason = "duration of " + secs(a.duration) + " reached";
            if (a.runs > 0) status = 1;
            break;
        }
    }
    if (tty) draw();
    if (log) log->flush();
    if (warnings.suppressed) std::fprintf(stderr, "thorlx-monitor: %ld further warnings not shown\n", warnings.suppressed);
    const auto& c = decoder.counts();
    std::fprintf(stderr,
                 "thorlx-monitor: %s; %lld messages, %zu runs, %lld frames, %lld lost, %lld foreign, %lld malformed%s\n",
                 stop_reason.c_str(), (long long)c.messages, decoder.runs().size(), (long long)c.frames,
                 (long long)c.lost, (long long)c.foreign, (long long)c.malformed,
                 log ? (", " + std::to_string(log->events()) + " recorded to " + a.record).c_str() : "");
    if (!a.summary.empty()) {
        json runs = json::array();
        for (const auto& r : decoder.runs()) runs.push_back(runJson(r));
        const json j = {{"url", a.url},
                        {"prefix", a.prefix},
                        {"stopped", stop_reason},
                        {"runs", runs},
                        {"counts", countsJson(c)},
                        {"recorded", log ? log->events() : 0},
                        {"last_problem", decoder.lastProblem()}};
        io::writeFileAtomically(a.summary, j.dump(2) + "\n", "monitor summary");
    }
    return status;
}

// One run of a log as a thorlx-sim output folder.
void writeRunFolder(const stream::ReceivedRun& r, const std::string& log_path, io::OutputFolder& folder,
                    const std::string& prefix) {
    const ChannelSet set = stream::toChannelSet(r);
    io::IsoMmeHeader h;
    h.test_number = set.test_name;
    h.title = "run " + r.run_id + " from LCM log " + fs::path(log_path).filename().string();
    h.data_source = "simulation";
    h.fields.push_back({"Comments", "libthorlx thorlx-monitor --log-to-iso " + log_path + ", run " + r.run_id +
                                        ", scenario " + (r.header.scenario.empty() ? "-" : r.header.scenario) +
                                        ", model " + (r.header.model_file.empty() ? "-" : r.header.model_file)});
    io::writeIsoMme(set, folder.stage(prefix + "iso-mme"), h);
    io::writeChannelCsv(set, folder.stage(prefix + "channels.csv"));
    json ch = json::object();
    for (std::size_t k = 0; k < set.channels.size(); ++k) {
        const Channel& c = set.channels[k];
        double mn = INFINITY, mx = -INFINITY, tmn = 0, tmx = 0;
        for (std::size_t i = 0; i < c.values.size(); ++i) {
            if (c.values[i] < mn) { mn = c.values[i]; tmn = set.timeAt(i); }
            if (c.values[i] > mx) { mx = c.values[i]; tmx = set.timeAt(i); }
        }
        ch[c.iso_code] = {{"name", c.name}, {"unit", c.unit}, {"quantity", r.header.quantities[k]},
                          {"min", mn},      {"max", mx},      {"t_min_s", tmn},
                          {"t_max_s", tmx}};
    }
    const bool completed = r.has_end && r.end.completed && !r.joined_late && r.lost == 0;
    const json j = {{"scenario", set.test_name},
                    {"run_id", r.run_id},
                    {"model", r.header.model_file},
                    {"completed", completed},
                    {"source", "thorlx-monitor --log-to-iso " + log_path},
                    {"output_rate_hz", r.header.sample_rate_hz},
                    {"decimation", r.header.decimation},
                    {"sample_rate_hz", 1.0 / set.dt},
                    {"t0_s", set.t0},
                    {"frames", r.frames},
                    {"frames_total", r.end_frames_total},
                    {"joined_late", r.joined_late},
                    {"wall_s", r.has_end ? r.end.wall_s : 0.0},
                    {"channels", ch}};
    folder.write(prefix + "summary.json", j.dump(2) + "\n");
}

int logToIso(const std::string& log_path, const std::string& out, const std::string& prefix, const std::string& run) {
    Warnings warnings;
    stream::DecoderOptions dopt;
    dopt.channel_prefix = prefix;
    dopt.run_id = run;
    stream::StreamDecoder decoder(dopt);
    decoder.on_warning = [&](const std::string& w) { warnings(w); };
    const stream::LcmLogReadResult rr =
        stream::readLcmLog(log_path, [&](const stream::RawMessage& m) { decoder.handle(m.channel, m.data, m.size); });
    if (rr.truncated)
        warnings("LCM log " + log_path + " ends inside an event at byte " + std::to_string(rr.stopped_at) +
                 " (the recorder was stopped mid-write); the events before it are used");
    std::vector<const stream::ReceivedRun*> runs;
    for (const auto& r : decoder.runs())
        if (r.frames > 0) runs.push_back(&r);
    if (runs.empty())
        throw Error("LCM log " + log_path + ": no frames of a run on " + prefix + "/<run>/FRAME" +
                    (run.empty() ? "" : " for run " + run) + " among its " + std::to_string(rr.events) + " events");
    for (const stream::ReceivedRun* r : runs)
        if (runs.size() > 1) io::checkOutputName(r->run_id, "LCM log " + log_path + ": run id");
    io::OutputFolder folder(out, "thorlx-monitor");  // every run's folder appears together, or none
    try {
        for (const stream::ReceivedRun* r : runs) {
            const std::string prefix = runs.size() == 1 ? "" : r->run_id + "/";
            writeRunFolder(*r, log_path, folder, prefix);
            std::fprintf(stderr, "thorlx-monitor: run %s: %lld frames, %zu channels -> %s%s\n", r->run_id.c_str(),
                         (long long)r->frames, r->header.channelCount(), (fs::path(folder.folder()) / prefix).c_str(),
                         r->complete() ? "" : " (incomplete: no end message, or joined late)");
        }
        folder.commit();
    } catch (const std::exception& e) {  // the conversion failed (a run that makes no data set, a write): status 1
        std::cerr << "thorlx-monitor: " << e.what() << "\n";
        return 1;
    }
    const auto& c = decoder.counts();
    if (c.foreign || c.malformed)
        std::fprintf(stderr, "thorlx-monitor: %lld foreign and %lld malformed messages in the log were skipped\n",
                     (long long)c.foreign, (long long)c.malformed);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    LiveArgs a;
    std::string log_to_iso, out;
    try {
        cli::CommandLine cl("thorlx-monitor", "Shows the channel stream of running tools live (LCM), records it, or "
                                              "converts a recorded log into thorlx-sim output folders.");
        cl.usage("--lcm URL [options]")
            .usage("--log-to-iso LOG --out DIR [--prefix P] [--run ID]")
            .option("--lcm", "URL", "memq://, tcpq://127.0.0.1:PORT (an LCM hub: java -cp /usr/share/java/lcm.jar "
                                    "lcm.lcm.TCPService PORT) or file:///LOG (plays a log); udpm:// is refused",
                    [&](const std::string& v) { a.url = v; })
            .option("--prefix", "P", "channel prefix of the stream, 1-12 letters, digits or '_' (default THORLX)",
                    [&](const std::string& v) { a.prefix = v; })
            .option("--run", "ID", "only this run (default: every run)", [&](const std::string& v) { a.run = v; })
            .option("--record", "FILE.lcm", "write every stream message received to an LCM log",
                    [&](const std::string& v) { a.record = v; })
            .option("--channels", "CODE,...", "ISO codes to show (default: all)",
                    [&](const std::string& v) {
                        std::stringstream ss(v);
                        for (std::string c; std::getline(ss, c, ',');)
                            if (!c.empty()) a.channels.insert(c);
                    })
            .option("--runs", "N", "exit after N runs have ended (default: no limit)",
                    [&](const std::string& v) { a.runs = cli::wholeOption("--runs", v, 1, 1000000000); })
            .option("--timeout", "S", "exit after S seconds without a message, > 0 (default: none)",
                    [&](const std::string& v) { a.timeout = positive("--timeout", v); })
            .option("--duration", "S", "exit after S seconds in all, > 0 (default: none)",
                    [&](const std::string& v) { a.duration = positive("--duration", v); })
            .flag("--plain", "plain lines even on a terminal", [&] { a.plain = true; })
            .flag("--quiet", "no live lines, only the closing summary", [&] { a.quiet = true; })
            .option("--summary", "FILE.json", "write what was received (runs, frames, losses, bad messages) as JSON",
                    [&](const std::string& v) { a.summary = v; })
            .option("--log-to-iso", "LOG", "convert an LCM log into thorlx-sim output folders (ISO-MME, summary.json)",
                    [&](const std::string& v) { log_to_iso = v; })
            .option("--out", "DIR", "where --log-to-iso writes", [&](const std::string& v) { out = v; });
        if (!cl.parse(argc, argv)) return cli::kDone;
        if (!log_to_iso.empty()) {
            if (out.empty()) throw Error("--log-to-iso needs --out DIR");
            return logToIso(log_to_iso, out, a.prefix, a.run);
        }
        if (a.url.empty()) throw Error("need --lcm URL or --log-to-iso LOG (see --help)");
        if (a.prefix.empty() || a.prefix.size() > 12 ||
            a.prefix.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
            throw Error("--prefix '" + a.prefix + "': 1 to 12 letters, digits or '_'");
        std::signal(SIGINT, onSignal);
        std::signal(SIGTERM, onSignal);
        return live(a);
    } catch (const std::exception& e) {
        std::cerr << "thorlx-monitor: " << e.what() << "\n";
        return 2;
    }
}
