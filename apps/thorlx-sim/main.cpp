// thorlx-sim: run scenarios and write their channels (ISO-MME and CSV) and a
// JSON summary. With several scenarios it also prints a table of peaks.
//
//   thorlx-sim SCENARIO [SCENARIO ...] --out DIR [--solver NAME] [--accuracy A]
//              [--fixed-step S] [--channels TABLE.csv] [--quiet] [--lcm URL [--lcm-every K]]
//
// One scenario writes into DIR; several write into DIR/<scenario name>/.
// Outputs follow the output protocol (thorlx/io/output_folder.h): all runs'
// files appear together when every run succeeded; a run that fails leaves DIR
// as it was and exits with status 1 (bad usage or input: 2).
// --lcm streams every K-th output sample of each run as LCM messages
// (docs/streaming.md); a URL that is refused or unreachable is an error before
// anything runs.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/option_values.h"
#include "thorlx/channel_table.h"
#include "thorlx/error.h"
#include "thorlx/io/channel_csv.h"
#include "thorlx/io/iso_mme.h"
#include "thorlx/io/output_folder.h"
#include "thorlx/scenario.h"
#include "thorlx/simulation.h"
#include "thorlx/stream/lcm_channel_publisher.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void usage() {
    std::cerr << "usage: thorlx-sim SCENARIO [SCENARIO ...] --out DIR [--solver NAME] [--accuracy A]\n"
                 "                  [--fixed-step S] [--channels TABLE.csv] [--quiet] [--lcm URL [--lcm-every K]]\n"
                 "  --solver      integrator: rk-merson (default), rk3, rk-feldberg, explicit-euler,\n"
                 "                semi-explicit-euler2, verlet, cpodes\n"
                 "  --accuracy    relative accuracy of an adaptive integrator (default: the scenario's)\n"
                 "  --fixed-step  fixed step in seconds (0: adaptive)\n"
                 "  --lcm         stream the channels as LCM messages: memq://, tcpq://127.0.0.1:PORT (a hub:\n"
                 "                java -cp /usr/share/java/lcm.jar lcm.lcm.TCPService PORT) or file:///PATH?mode=w;\n"
                 "                udpm:// and non-loopback addresses are refused (docs/streaming.md)\n"
                 "  --lcm-every   stream every K-th output sample (default 1: every sample)\n";
}

struct Peak { double min = INFINITY, max = -INFINITY, t_min = 0, t_max = 0; };

Peak peakOf(const thorlx::ChannelSet& set, const thorlx::Channel& c) {
    Peak p;
    for (std::size_t i = 0; i < c.values.size(); ++i) {
        if (c.values[i] < p.min) { p.min = c.values[i]; p.t_min = set.timeAt(i); }
        if (c.values[i] > p.max) { p.max = c.values[i]; p.t_max = set.timeAt(i); }
    }
    return p;
}

json summaryOf(const thorlx::Scenario& sc, const thorlx::RunResult& r) {
    json ch = json::object();
    for (std::size_t k = 0; k < r.channels.channels.size(); ++k) {
        const thorlx::Channel& c = r.channels.channels[k];
        const Peak p = peakOf(r.channels, c);
        ch[c.iso_code] = {{"name", c.name}, {"unit", c.unit}, {"quantity", r.channel_quantities[k]},
                          {"min", p.min}, {"max", p.max}, {"t_min_s", p.t_min}, {"t_max_s", p.t_max}};
    }
    return {{"scenario", sc.name},
            {"scenario_file", sc.file},
            {"model", sc.model_file},
            {"completed", r.completed},
            {"duration_s", sc.duration},
            {"output_rate_hz", sc.output_rate},
            {"solver", {{"integrator", sc.solver.integrator}, {"accuracy", sc.solver.accuracy},
                        {"fixed_step_s", sc.solver.fixed_step}}},
            {"wall_s", r.wall_s},
            {"real_time_factor", r.wall_s / sc.duration},
            {"steps", r.steps},
            {"realizations", r.realizations},
            {"energy_reference_J", r.energy_reference},
            {"energy_error", r.energy_error},
            {"channels", ch}};
}

// Stages every output of one run under `prefix` ("" or "<scenario>/") of the tool's output folder.
void writeRun(const thorlx::Scenario& sc, const thorlx::RunResult& r, thorlx::io::OutputFolder& out,
              const std::string& prefix) {
    thorlx::io::IsoMmeHeader h;
    h.test_number = sc.name;
    h.title = sc.description;
    h.data_source = "simulation";
    h.fields.push_back({"Comments", "libthorlx thorlx-sim, scenario " + sc.file + ", model " + sc.model_file});
    thorlx::io::writeIsoMme(r.channels, out.stage(prefix + "iso-mme"), h);
    thorlx::io::writeChannelCsv(r.channels, out.stage(prefix + "channels.csv"));
    out.write(prefix + "summary.json", summaryOf(sc, r).dump(2) + "\n");
}

struct TableColumn { const char* header; const char* quantity; double scale; bool use_min; };

void printPeaks(const std::vector<std::pair<thorlx::Scenario, thorlx::RunResult>>& runs) {
    // The peaks a correlation engineer looks at first (SI scaled for reading).
    const TableColumn cols[] = {
        {"imp.acc[g]", "impactor.acceleration", 1 / 9.80665, true},
        {"LTib Fz[N]", "lower_load_cell.Fz", 1, true},
        {"UTib Fz[N]", "upper_load_cell.Fz", 1, true},
        {"LTib My[Nm]", "lower_load_cell.My", 1, false},
        {"dorsi[deg]", "ankle_dorsi.angle", 180 / M_PI, false},
        {"M_dorsi[Nm]", "ankle_dorsi.moment_from_lower_load_cell", 1, true},
        {"Achil[N]", "achilles_cable.tension", 1, false},
        {"comp[mm]", "tibia_slider.displacement", 1e3, true},
        {"E err", "", 1, false},
        {"wall[ms]", "", 1, false},
    };
    std::printf("\n%-10s", "test");
    for (const auto& c : cols) std::printf(" %11s", c.header);
    std::printf("\n");
    for (const auto& [sc, r] : runs) {
        std::printf("%-10s", sc.name.c_str());
        for (const auto& c : cols) {
            if (std::string(c.header) == "E err") { std::printf(" %11.1e", r.energy_error); continue; }
            if (std::string(c.header) == "wall[ms]") { std::printf(" %11.1f", r.wall_s * 1e3); continue; }
            std::size_t k = 0;
            while (k < r.channel_quantities.size() && r.channel_quantities[k] != c.quantity) ++k;
            if (k == r.channel_quantities.size()) { std::printf(" %11s", "-"); continue; }
            const Peak p = peakOf(r.channels, r.channels.channels[k]);
            std::printf(" %11.1f", (c.use_min ? p.min : p.max) * c.scale);
        }
        std::printf("\n");
    }
    std::printf("(peaks: most negative for impactor acc., Fz, dorsi moment and compression; J211 signs)\n");
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> scenarios;
    std::string out, table_path = thorlx::defaultChannelTablePath(), solver, lcm_url;
    int lcm_every = 1;
    bool lcm = false;
    double accuracy = -1, fixed_step = -1;
    bool quiet = false;
    bool inputs_read = false;
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            auto next = [&]() -> std::string {
                if (i + 1 >= argc) throw thorlx::Error("option " + a + " needs a value");
                return argv[++i];
            };
            if (a == "--out") out = next();
            else if (a == "--solver") solver = next();
            else if (a == "--accuracy") accuracy = thorlx::cli::numberOption(a, next(), 1e-300, 0.999);
            else if (a == "--fixed-step") fixed_step = thorlx::cli::numberOption(a, next(), 0, 1);
            else if (a == "--channels") table_path = next();
            else if (a == "--quiet") quiet = true;
            else if (a == "--lcm") lcm_url = next(), lcm = true;
            else if (a == "--lcm-every") {
                lcm_every = int(thorlx::cli::wholeOption(a, next(), 1, 1000000000));
            }
            else if (a == "-h" || a == "--help") { usage(); return 0; }
            else if (!a.empty() && a[0] == '-') throw thorlx::Error("unknown option " + a);
            else scenarios.push_back(a);
        }
        if (scenarios.empty() || out.empty()) { usage(); return 2; }

        const thorlx::ChannelTable table = thorlx::readChannelTable(table_path);
        std::unique_ptr<thorlx::stream::LcmChannelPublisher> publisher;
        if (lcm) {
            thorlx::stream::LcmPublisherOptions po;
            po.url = lcm_url;
            po.on_warning = [](const std::string& w) { std::fprintf(stderr, "thorlx-sim: warning: %s\n", w.c_str()); };
            publisher = std::make_unique<thorlx::stream::LcmChannelPublisher>(po);
        }
        std::vector<thorlx::Scenario> read;
        for (const std::string& path : scenarios) {
            read.push_back(thorlx::readScenarioFile(path));
            if (scenarios.size() > 1) thorlx::io::checkOutputName(read.back().name, path + ": field 'name'");
        }
        thorlx::io::OutputFolder folder(out, "thorlx-sim");  // refuses a second writer before anything runs
        inputs_read = true;  // from here, a failure is the run's (exit status 1), not the input's
        std::vector<std::pair<thorlx::Scenario, thorlx::RunResult>> runs;
        int failures = 0;
        const bool tty = isatty(2);
        for (thorlx::Scenario& sc : read) {
            if (!solver.empty()) sc.solver.integrator = solver;
            if (accuracy > 0) sc.solver.accuracy = accuracy;
            if (fixed_step >= 0) sc.solver.fixed_step = fixed_step;
            const std::string why = sc.solver.validate();
            if (!why.empty()) throw thorlx::Error(why);
            int last_quarter = -1;
            auto progress = [&](const thorlx::RunProgress& p) {
                if (quiet) return;
                const int pct = int(100 * p.time / p.duration + 0.5);
                if (tty) {
                    std::fprintf(stderr, "\r%-10s %3d %%  t = %7.4f s  steps %ld", sc.name.c_str(), pct, p.time, p.steps);
                } else if (pct / 25 != last_quarter) {
                    last_quarter = pct / 25;
                    std::fprintf(stderr, "%s: %d %% (t = %.4f s, %ld steps)\n", sc.name.c_str(), pct, p.time, p.steps);
                }
            };
            const thorlx::stream::PublisherStats before = publisher ? publisher->stats() : thorlx::stream::PublisherStats{};
            thorlx::RunResult r = thorlx::runScenario(sc, table, progress, publisher.get(), lcm_every);
            if (tty && !quiet) std::fprintf(stderr, "\n");
            if (publisher && !quiet) {
                const thorlx::stream::PublisherStats st = publisher->stats();
                std::fprintf(stderr, "%s: streamed %lld of %lld frames on %s (%lld dropped)\n", sc.name.c_str(),
                             (long long)(st.frames_sent - before.frames_sent),
                             (long long)(st.frames_offered - before.frames_offered), lcm_url.c_str(),
                             (long long)(st.frames_dropped - before.frames_dropped));
            }
            if (!r.completed) {
                std::cerr << "thorlx-sim: " << sc.file << ": " << r.failure << "\n";
                ++failures;
                continue;
            }
            const std::string prefix = scenarios.size() == 1 ? "" : sc.name + "/";
            writeRun(sc, r, folder, prefix);
            if (!quiet)
                std::fprintf(stderr, "%s: %zu channels, %ld steps, %.1f ms wall (%.3g x real time), energy error %.2e -> %s\n",
                             sc.name.c_str(), r.channels.channels.size(), r.steps, r.wall_s * 1e3, r.wall_s / sc.duration,
                             r.energy_error, (fs::path(folder.folder()) / prefix).c_str());
            runs.emplace_back(std::move(sc), std::move(r));
        }
        if (failures) {
            std::cerr << "thorlx-sim: " << failures << " of " << scenarios.size() << " runs failed: nothing written, '"
                      << out << "' is as it was\n";
            return 1;
        }
        folder.commit();
        if (runs.size() > 1) printPeaks(runs);
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "thorlx-sim: " << e.what() << "\n";
        return inputs_read ? 1 : 2;
    }
}
