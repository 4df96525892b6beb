// thorlx-diagnose: find which physical effect the model is missing.
//
//   thorlx-diagnose --model MODEL --measurements DIR [DIR ...] --out OUTDIR
//                   [--base NAME[,NAME...]] [--scenarios SCENARIO_DIR] [--max-effects N] [--lcm URL]
//
// Fits the base model, screens every catalogue effect, refits the most
// promising, accepts what passes (see diagnosis.h), and writes
// OUTDIR/diagnosis.json and OUTDIR/<model>_diagnosed.urdf (the accepted effects
// switched on and calibrated, base parameters refitted), report.html and
// comparison.json, all together or none (thorlx/io/output_folder.h). Exit
// status 0 done, 1 the diagnosis failed, 2 bad usage or input.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/command_line.h"
#include "thorlx/calibrate/calibration_parameter.h"
#include "thorlx/calibrate/measured_crash_test.h"
#include "thorlx/calibrate/model_file_writer.h"
#include "thorlx/channel_table.h"
#include "thorlx/compare/comparison_json.h"
#include "thorlx/compare/html_report.h"
#include "thorlx/compare/measurement_set.h"
#include "thorlx/diagnose/diagnosis.h"
#include "thorlx/diagnose/diagnosis_report.h"
#include "thorlx/error.h"
#include "thorlx/io/output_folder.h"
#include "thorlx/scenario.h"
#include "thorlx/stream/lcm_channel_publisher.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace thorlx;

namespace {
std::string defaultBase() {
    std::string s;
    for (const std::string& p : diagnose::defaultBaseParameters()) s += (s.empty() ? "" : ",") + p;
    return s;
}
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json excited(const std::vector<diagnose::Excitation>& ex) {
    json a = json::array();
    for (const auto& e : ex) a.push_back({{"scenario", e.scenario}, {"channel", e.channel}, {"visibility", e.visibility}});
    return a;
}
}  // namespace

int main(int argc, char** argv) {
    std::string model_path, out, base = defaultBase(), scenario_dir = dataRoot() + "/data/scenarios", lcm_url;
    std::string excite_dir = dataRoot() + "/data/scenarios";  // scenarios to name for what the tests cannot see
    bool families = true, lcm = false;
    std::vector<std::string> dirs;
    diagnose::DiagnosisOptions o;
    // A failure once the inputs are read is the run's (exit 1), before it the input's (2).
    return cli::runTool("thorlx-diagnose", [&](bool& inputs_read) -> int {
        cli::CommandLine cl("thorlx-diagnose",
                            "Finds which physical effect the model is missing: fits the base model, screens every "
                            "catalogue effect and discrepancy family, refits the most promising, accepts what passes, "
                            "and says what remains (noise or a systematic residual, with its window).");
        cl.usage("--model MODEL --measurements DIR [DIR ...] --out OUTDIR [options]")
            .option("--model", "MODEL", "the model file to diagnose; required", [&](const std::string& v) { model_path = v; })
            .list("--measurements", "DIR", "measurement sets, one test each (its scenario: SCENARIO_DIR/<test>.json); required",
                  [&](const std::string& v) { dirs.push_back(v); })
            .option("--out", "OUTDIR", "output folder (diagnosis.json, the diagnosed model, report.html); required",
                    [&](const std::string& v) { out = v; })
            .option("--base", "NAME[,NAME...]", "base parameters refitted with every candidate (default: " + defaultBase() + ")",
                    [&](const std::string& v) { base = v; })
            .option("--scenarios", "DIR", "where the tests' scenarios are (default: the bundled data/scenarios)",
                    [&](const std::string& v) { scenario_dir = v; })
            .option("--max-effects", "N", "most effects accepted, 0-100 (default 3)",
                    [&](const std::string& v) { o.max_effects = int(cli::wholeOption("--max-effects", v, 0, 100)); })
            .flag("--no-families", "the named catalogue only (no generic discrepancy families)", [&] { families = false; })
            .option("--excite", "DIR", "scenarios to rank for effects the tests cannot see (default: the bundled ones)",
                    [&](const std::string& v) { excite_dir = v; })
            .flag("--no-excite", "do not rank scenarios for unseen effects", [&] { excite_dir.clear(); })
            .option("--threads", "N", "simulations run in parallel (tests, candidates, pulses), 1-256 (default 2)",
                    [&](const std::string& v) { o.fit.threads = int(cli::wholeOption("--threads", v, 1, 256)); })
            .option("--lcm", "URL", "stream each step as an LCM progress message (docs/streaming.md)",
                    [&](const std::string& v) { lcm_url = v, lcm = true; });
        if (!cl.parse(argc, argv)) return cli::kDone;
        if (model_path.empty() || out.empty() || dirs.empty()) throw Error("need --model, --measurements and --out (see --help)");
        const ModelDescription model = readModelFile(model_path);
        const ChannelTable table = readChannelTable(defaultChannelTablePath());
        const std::vector<calibrate::MeasuredCrashTest> tests = calibrate::readMeasuredCrashTests(dirs, scenario_dir, model_path);
        std::stringstream ss(base);
        for (std::string n; std::getline(ss, n, ',');) o.base_parameters.push_back(n);
        (void)calibrate::makeParameters(model, o.base_parameters, {}, "--base");  // a typo is bad input (exit 2)
        o.fit.max_iterations = 15;
        o.families = families;
        if (!excite_dir.empty()) {
            if (!fs::is_directory(excite_dir)) throw Error("--excite " + excite_dir + ": no such directory");
            std::vector<fs::path> files;
            for (const auto& e : fs::directory_iterator(excite_dir))
                if (e.path().extension() == ".json") files.push_back(e.path());
            std::sort(files.begin(), files.end());
            for (const auto& f : files) o.excitation_scenarios.push_back(readScenarioFile(f.string()));
        }
        std::unique_ptr<stream::LcmChannelPublisher> publisher;
        const std::string stream_id = stream::makeRunId("diagnose");
        if (lcm) {
            stream::LcmPublisherOptions po;
            po.url = lcm_url;
            po.on_warning = [](const std::string& w) { std::fprintf(stderr, "thorlx-diagnose: warning: %s\n", w.c_str()); };
            publisher = std::make_unique<stream::LcmChannelPublisher>(po);
        }
        io::OutputFolder folder(out, "thorlx-diagnose");  // a second writer is refused before the long work
        inputs_read = true;
        const auto t_start = std::chrono::steady_clock::now();
        int step = 0;
        o.progress = [&](const std::string& s) {
            std::fprintf(stderr, "%s\n", s.c_str());
            if (publisher) {
                const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
                publisher->publishProgress({stream_id, "thorlx-diagnose", "step", step++, -1, el, {}, {}, s});
            }
        };
        const diagnose::Diagnosis d = diagnose::diagnose(model, tests, diagnose::catalogueFor(model), table, o);

        std::map<std::string, calibrate::ParameterUpdate> updates;
        for (const auto& p : d.final_parameters)
            updates[p.parameter.path] = {p.value, "fitted by thorlx-diagnose (" + std::string(p.identifiable ? "identifiable" : p.verdict) + ")"};
        const std::string model_name = fs::path(model_path).stem().string() + "_diagnosed.urdf";
        const fs::path model_out = fs::path(folder.folder()) / model_name;
        std::vector<ForceElementDescription> additions;  // the accepted families' elements
        json entries = json::array();
        for (const auto& e : d.accepted_effects) {
            for (const auto& fe : e.adds) {
                additions.push_back(fe);
                entries.push_back({{"effect", e.name}, {"model_entry", calibrate::forceElementXml(fe)}});
            }
        }
        // Staged beside the folder at its depth, so relative plugin paths come out as they will be read.
        calibrate::writeModelFileWithUpdates(model_path, updates, folder.stage(model_name), additions);

        json cands = json::array();
        // The terminal shows what was refitted and the best screened; diagnosis.json has them all.
        const std::size_t shown_max = 20;
        std::size_t shown = 0;
        std::printf("\n%-40s %8s %8s %12s %10s %12s %11s  %s\n", "candidate", "share%", "surv.", "err.refit", "dIC",
                    "strength", "stderr", "verdict");
        for (const auto& c : d.candidates) {
            if (c.refitted || c.accepted || shown < shown_max) {
                ++shown;
                std::printf("%-40s %8.1f %8.2f %12.4g %10.4g %12.4g %11.3g  %s\n", c.effect.name.c_str(), 100 * c.explained_share,
                            c.survival, c.error_after_refit, c.delta_ic, c.strength, c.strength_stderr, c.verdictText().c_str());
            }
            cands.push_back({{"effect", c.effect.name}, {"explained_share", c.explained_share},
                             {"error_after_refit", num(c.error_after_refit)}, {"delta_ic", num(c.delta_ic)},
                             {"strength", num(c.strength)}, {"strength_stderr", c.refitted ? num(c.strength_stderr) : json(nullptr)},
                             {"accepted", c.accepted}, {"verdict", c.verdictText()},
                             {"verdict_kind", diagnose::verdictName(c.verdict)}, {"confounded", c.confounded},
                             {"survival", c.survival}, {"unphysical_sign", c.unphysical_sign}, {"unseen", c.unseen},
                             {"scanned", c.scanned}, {"refitted", c.refitted},
                             {"lookalikes", c.lookalikes}, {"documented_lookalikes", c.effect.lookalikes},
                             {"kind", c.effect.kind}, {"where", c.effect.where},
                             {"evidence", {{"tests", c.evidence_tests}, {"channels", c.evidence_channels}}},
                             {"held_out_test", c.held_out_test}, {"held_out_improves", c.held_out_improves},
                             {"family", c.effect.family}, {"excited_by", excited(c.excited_by)}});
        }
        if (shown < d.candidates.size())
            std::printf("(%zu more screened, in diagnosis.json)\n", d.candidates.size() - shown);
        json steps = json::array();
        for (const auto& s : d.steps)
            steps.push_back({{"label", s.label}, {"cost", s.cost}, {"iso_total", s.iso_total}, {"floor_multiple", num(s.floor_multiple)},
                             {"elapsed_s", s.elapsed_s}});
        json located = json::array();
        for (const auto& l : d.located) {
            json law = json::array();
            for (const auto& t : l.law)
                law.push_back({{"feature", t.feature}, {"coefficient", t.coefficient}, {"interval_90", {t.low, t.high}}});
            located.push_back({{"test", l.test}, {"joint", l.joint}, {"explained_share", l.explained_share}, {"kind", l.kind},
                               {"law", law}, {"law_r2", l.law_r2}, {"time_s", l.time}, {"force", l.force}});
        }
        json noise = json::array();
        for (const auto& n : d.noise)
            noise.push_back({{"test", n.test}, {"channel", n.channel}, {"sigma", n.sigma}, {"samples", n.samples},
                             {"band_hz", {n.band_low_hz, n.band_high_hz}}, {"method", n.method}});
        compare::writeComparisonJson(d.report, folder.stage("comparison.json"));
        compare::HtmlReportOptions ro;
        ro.title = "libthorlx diagnosis: the error step by step";
        ro.sections = {diagnose::diagnosisReportSection(d)};
        compare::writeHtmlReport(d.report, folder.stage("report.html"), ro);
        const json j = {{"accepted", d.accepted}, {"candidates", cands},
                        {"residual_kind", {{"kind", d.residual_kind.kind}, {"where", d.residual_kind.where},
                                           {"share", d.residual_kind.share},
                                           {"floor_multiple", num(d.residual_kind.floor_multiple)},
                                           {"validation_multiple", num(d.residual_kind.validation_multiple)},
                                           {"test", d.residual_kind.test}, {"channel", d.residual_kind.channel},
                                           {"window_s", {d.residual_kind.window_start, d.residual_kind.window_end}},
                                           {"window_multiple", num(d.residual_kind.window_multiple)}}},
                        {"noise_floor", d.noise_floor}, {"validation_floor", d.validation_floor},
                        {"noise_threshold", d.noise_threshold},
                        {"floor_ratio_sd", d.floor_ratio_sd}, {"noise", noise}, {"model_entries", entries}, {"located", located},
                        {"model_out", model_out.string()}, {"steps", steps}, {"simulations", d.simulations},
                        {"effective_samples", d.effective_samples}, {"wall_s", d.wall_s}};
        folder.write("diagnosis.json", j.dump(2) + "\n");
        folder.commit();
        std::printf("\nnoise floor (cost noise alone leaves, read from the data): %.6g\n", d.noise_floor);
        std::printf("\n%-40s %14s %12s %12s\n", "step", "cost", "x floor", "ISO total");
        for (const auto& s : d.steps)
            std::printf("%-40s %14.6g %12.2f %12.4f\n", s.label.c_str(), s.cost, s.floor_multiple, s.iso_total);
        std::printf("\naccepted: %s\n", d.accepted.empty() ? "nothing (no candidate passed)" : "");
        for (const auto& a : d.accepted) std::printf("  %s\n", a.c_str());
        for (const auto& e : entries)
            std::printf("model entry for %s (in the diagnosed model file):\n%s", e["effect"].get<std::string>().c_str(),
                        e["model_entry"].get<std::string>().c_str());
        std::printf("what remains: %s: %s\n", d.residual_kind.kind.c_str(), d.residual_kind.where.c_str());
        std::printf("final cost against the validation uncertainty (ASME V&V 20: the noise floor %.6g plus the fitted "
                    "parameters' uncertainty %.6g): %.2f times it\n",
                    d.noise_floor, d.validation_floor - d.noise_floor, d.residual_kind.validation_multiple);
        for (std::size_t i = 0; i < std::min<std::size_t>(3, d.located.size()); ++i) {
            const auto& l = d.located[i];
            std::printf("  a force on joint %-16s explains %5.1f %% of %s's residual%s%s\n", l.joint.c_str(), 100 * l.explained_share,
                        l.test.c_str(), l.kind.empty() ? "" : ", ", l.kind.c_str());
        }
        std::printf("model with the accepted effects: %s   (%ld simulations, %.1f s)\n", model_out.c_str(), d.simulations, d.wall_s);
        return 0;
    });
}
