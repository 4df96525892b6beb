// thorlx-sim: run scenarios and write their channels (ISO-MME and CSV) and a
// JSON summary. With several scenarios it also prints a table of peaks.
//
//   thorlx-sim SCENARIO [SCENARIO ...] --out DIR [--model FILE] [--set PATH=VALUE ...]
//              [--solver NAME] [--accuracy A] [--fixed-step S] [--channels TABLE.csv] [--quiet]
//              [--lcm URL [--lcm-every K]]        (thorlx-sim --help: every option)
//
// A SCENARIO is a file or the name of a bundled one (ball1, heel2, ...). One
// scenario writes into DIR; several write into DIR/<scenario name>/. Each run
// also writes its Tibia Index channels (criteria/, ISO-MME, from CFC 600 loads).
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

#include "common/command_line.h"
#include "common/scenario_overrides.h"
#include "thorlx/channel_table.h"
#include "thorlx/error.h"
#include "thorlx/io/output_folder.h"
#include "thorlx/run_outputs.h"
#include "thorlx/scenario.h"
#include "thorlx/simulation.h"
#include "thorlx/stream/lcm_channel_publisher.h"
#include "thorlx/validate/certification.h"

namespace fs = std::filesystem;

namespace {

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
            const thorlx::ChannelExtremes p = thorlx::extremesOf(r.channels, r.channels.channels[k]);
            std::printf(" %11.1f", (c.use_min ? p.min : p.max) * c.scale);
        }
        std::printf("\n");
    }
    std::printf("(peaks: most negative for impactor acc., Fz, dorsi moment and compression; J211 signs)\n");
}

}  // namespace

// --certification: the certification corridors run on the model, each one's value and
// its probability of being met under the inputs' uncertainty (validate/certification.h).
int runCertification(const thorlx::ChannelTable& table, const std::string& out, const std::string& model_path,
                     const std::string& uncertainty, int samples, int threads, bool quiet, bool& inputs_read) {
    namespace v = thorlx::validate;
    v::CertificationOptions o;
    o.model_file = model_path;
    if (!uncertainty.empty())
        o.inputs = v::readInputUncertainty(
            uncertainty, model_path.empty() ? thorlx::readScenarioFile(thorlx::findScenarioFile("ball1")).model_file : model_path);
    if (samples > 0 && o.inputs.empty()) throw thorlx::Error("--uncertainty-samples needs --uncertainty with at least one parameter");
    o.samples = samples;
    o.threads = threads;
    if (!quiet) o.progress = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
    thorlx::io::OutputFolder folder(out, "thorlx-sim");
    inputs_read = true;  // from here, a failure is the runs' (exit status 1)
    const std::vector<v::CorridorProbability> r = v::certificationProbabilities(table, o);
    std::printf("%-52s %-5s %9s %9s %9s %9s %12s %10s\n", "certification corridor", "unit", "lower", "upper", "model", "sd",
                "P (linear.)", "P (sampled)");
    for (const auto& c : r)
        std::printf("%-52s %-5s %9.4g %9.4g %9.4g %9.3g %12.3f %10s\n", c.corridor.name.c_str(), c.corridor.unit.c_str(),
                    c.corridor.lower, c.corridor.upper, c.nominal, c.sd, c.probability_linearized,
                    std::isfinite(c.probability_sampled) ? std::to_string(c.probability_sampled).substr(0, 5).c_str() : "-");
    std::printf("inputs: %s (%zu parameters)\n", o.inputs.empty() ? "none" : o.inputs.source.c_str(), o.inputs.paths.size());
    folder.write("certification.json", v::certificationJson(r, o));
    folder.commit();
    return thorlx::cli::kDone;
}

int main(int argc, char** argv) {
    return thorlx::cli::runTool("thorlx-sim", [&](bool& inputs_read) -> int {
        std::vector<std::string> scenarios;
        std::string out, table_path = thorlx::defaultChannelTablePath(), solver, lcm_url, model_path;
        std::vector<std::pair<std::string, double>> sets;
        int lcm_every = 1;
        bool lcm = false;  // --lcm given (an empty URL is then an error, not "no streaming")
        double accuracy = -1, fixed_step = -1;
        bool quiet = false, certification = false, numerical = false;
        std::string uncertainty;
        int samples = 0, threads = 2;
        thorlx::cli::CommandLine cl("thorlx-sim", "Runs scenarios and writes each run's channels (ISO-MME and CSV), its "
                                                  "Tibia Index channels and a JSON summary.");
        cl.usage("SCENARIO [SCENARIO ...] --out DIR [options]")
            .positional("SCENARIO", "a scenario file, or the name of a bundled one (ball1, heel2, achilles3, ...)",
                        [&](const std::string& v) { scenarios.push_back(v); })
            .option("--out", "DIR", "output folder (one scenario: DIR; several: DIR/<name>/); required",
                    [&](const std::string& v) { out = v; })
            .option("--model", "FILE", "run this model file instead of the one each scenario names",
                    [&](const std::string& v) { model_path = v; })
            .option("--set", "PATH=VALUE", "override a model parameter (element.param, SI unit of the parameter); "
                                           "repeatable",
                    [&](const std::string& v) { sets.push_back(thorlx::cli::assignmentOption("--set", v)); })
            .option("--solver", "NAME", "integrator: rk-merson, rk3, rk-feldberg, explicit-euler, semi-explicit-euler2, "
                                        "verlet, cpodes (default: the scenario's)",
                    [&](const std::string& v) { solver = v; })
            .option("--accuracy", "A", "relative accuracy of an adaptive integrator, in (0, 1) (default: the scenario's)",
                    [&](const std::string& v) { accuracy = thorlx::cli::numberOption("--accuracy", v, 1e-300, 0.999); })
            .option("--fixed-step", "S", "fixed integrator step, s, 0 = adaptive (default: the scenario's)",
                    [&](const std::string& v) { fixed_step = thorlx::cli::numberOption("--fixed-step", v, 0, 1); })
            .option("--channels", "TABLE.csv", "channel table (default: the bundled one)",
                    [&](const std::string& v) { table_path = v; })
            .flag("--quiet", "no progress or result lines on stderr (warnings still)", [&] { quiet = true; })
            .flag("--numerical-uncertainty", "also run each scenario at a tenth of its accuracy (a fixed step halved) and "
                                             "state each channel's u_num = |x - x_fine| in summary.json (docs/validation.md)",
                  [&] { numerical = true; })
            .flag("--certification", "instead of SCENARIOs: run the certification corridors (inversion/eversion angles, "
                                     "Ball 1 peaks), print each one's value and probability of being met under "
                                     "--uncertainty, write DIR/certification.json",
                  [&] { certification = true; })
            .option("--uncertainty", "model|CALIBRATION.json", "with --certification: the inputs' uncertainty, from the model "
                                                                "file's sigma attributes or a thorlx-calibrate result",
                    [&](const std::string& v) { uncertainty = v; })
            .option("--uncertainty-samples", "N", "with --certification: also N Latin-hypercube draws (default 0)",
                    [&](const std::string& v) { samples = int(thorlx::cli::wholeOption("--uncertainty-samples", v, 0, 100000)); })
            .option("--threads", "N", "with --certification: runs in parallel (default 2)",
                    [&](const std::string& v) { threads = int(thorlx::cli::wholeOption("--threads", v, 1, 256)); })
            .option("--lcm", "URL", "stream the channels as LCM messages: memq://, tcpq://127.0.0.1:PORT (a hub: java -cp "
                                    "/usr/share/java/lcm.jar lcm.lcm.TCPService PORT) or file:///PATH?mode=w; udpm:// and "
                                    "non-loopback addresses are refused (docs/streaming.md)",
                    [&](const std::string& v) { lcm_url = v, lcm = true; })
            .option("--lcm-every", "K", "stream every K-th output sample (default 1: every sample)",
                    [&](const std::string& v) { lcm_every = int(thorlx::cli::wholeOption("--lcm-every", v, 1, 1000000000)); });
        if (!cl.parse(argc, argv)) return thorlx::cli::kDone;
        if (certification) {
            if (!scenarios.empty()) throw thorlx::Error("--certification runs its own scenarios: give no SCENARIO");
            if (out.empty()) throw thorlx::Error("--certification needs --out DIR (certification.json)");
            if (samples == 1) throw thorlx::Error("--uncertainty-samples 1: give 0 (linearized only) or at least 2");
            const thorlx::ChannelTable table = thorlx::readChannelTable(table_path);
            return runCertification(table, out, model_path, uncertainty, samples, threads, quiet, inputs_read);
        }
        if (!uncertainty.empty() || samples) throw thorlx::Error("--uncertainty applies to --certification only");
        if (scenarios.empty() || out.empty()) throw thorlx::Error("need at least one SCENARIO and --out DIR (see --help)");

        const thorlx::ChannelTable table = thorlx::readChannelTable(table_path);
        std::unique_ptr<thorlx::stream::LcmChannelPublisher> publisher;
        if (lcm) {
            thorlx::stream::LcmPublisherOptions po;
            po.url = lcm_url;
            po.on_warning = [](const std::string& w) { std::fprintf(stderr, "thorlx-sim: warning: %s\n", w.c_str()); };
            publisher = std::make_unique<thorlx::stream::LcmChannelPublisher>(po);
        }
        std::vector<thorlx::Scenario> read;
        for (const std::string& arg : scenarios) {
            read.push_back(thorlx::readScenarioFile(thorlx::findScenarioFile(arg)));
            thorlx::Scenario& sc = read.back();
            if (scenarios.size() > 1) thorlx::io::checkOutputName(sc.name, sc.file + ": field 'name'");
            thorlx::cli::applyOverrides(sc, model_path, sets);
            if (!solver.empty()) sc.solver.integrator = solver;
            if (accuracy > 0) sc.solver.accuracy = accuracy;
            if (fixed_step >= 0) sc.solver.fixed_step = fixed_step;
            const std::string why = sc.solver.validate();
            if (!why.empty()) throw thorlx::Error(why);
        }
        thorlx::io::OutputFolder folder(out, "thorlx-sim");  // refuses a second writer before anything runs
        inputs_read = true;  // from here, a failure is the run's (exit status 1), not the input's
        std::vector<std::pair<thorlx::Scenario, thorlx::RunResult>> runs;
        int failures = 0;
        const bool tty = isatty(2);
        for (thorlx::Scenario& sc : read) {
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
            for (const std::string& w : r.warnings) std::fprintf(stderr, "thorlx-sim: warning: %s: %s\n", sc.name.c_str(), w.c_str());
            const std::string prefix = scenarios.size() == 1 ? "" : sc.name + "/";
            thorlx::RunOrigin origin{"thorlx-sim", "", ""};
            thorlx::RunResult finer;
            if (numerical) {
                const thorlx::Scenario f = thorlx::validate::finerScenario(sc, 10, &origin.finer_what);
                finer = thorlx::runScenario(f, table);
                if (!finer.completed) {
                    std::cerr << "thorlx-sim: " << sc.file << ": the run at " << origin.finer_what << " failed: " << finer.failure << "\n";
                    ++failures;
                    continue;
                }
                origin.finer = &finer;
            }
            thorlx::stageRunOutputs(sc, r, folder, prefix, origin);
            if (!quiet)
                std::fprintf(stderr, "%s: %zu channels, %ld steps, %.1f ms wall (real-time factor %.3g), energy error %.2e -> %s\n",
                             sc.name.c_str(), r.channels.channels.size(), r.steps, r.wall_s * 1e3,
                             r.wall_s > 0 ? sc.duration / r.wall_s : 0.0,
                             r.energy_error, (fs::path(folder.folder()) / prefix).c_str());
            if (numerical && !quiet)
                std::fprintf(stderr, "%s: numerical uncertainty against a run at %s: in summary.json\n", sc.name.c_str(),
                             origin.finer_what.c_str());
            runs.emplace_back(std::move(sc), std::move(r));
        }
        if (failures) {
            std::cerr << "thorlx-sim: " << failures << " of " << scenarios.size() << " runs failed: nothing written, '"
                      << out << "' is as it was\n";
            return thorlx::cli::kFailed;
        }
        folder.commit();
        if (runs.size() > 1) printPeaks(runs);
        return thorlx::cli::kDone;
    });
}
