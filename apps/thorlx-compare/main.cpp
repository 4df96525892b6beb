// thorlx-compare: compare simulations with measurements (ISO/TS 18571, CORA,
// failure windows, residuals against the model's state), print a summary,
// write comparison.json and report.html, and each test's Tibia Index channels,
// measured and simulated, as ISO-MME (criteria/<test>/{measurement,model}/).
// Also rates a plain pair of curves
// and filters a plain CSV, so each step can be used and checked on its own.
//
//   thorlx-compare --scenarios S1.json [S2.json ...] --measurements DIR --out OUTDIR
//                  [--map F] [--weights F] [--cfc N] [--t0 S] [--write-processed DIR]
//                  [--channels TABLE.csv] [--quiet]
//   thorlx-compare --runs RUNDIR --measurements DIR --out OUTDIR [same options]
//   thorlx-compare --pair TEST.csv SIM.csv --json OUT.json [--filter CFC]
//   thorlx-compare --filter CFC --in IN.csv --out OUT.csv
//
// Exit status 0 done, 1 a run or a write failed, 2 bad usage or input; on any
// failure the output folder is left as it was (thorlx/io/output_folder.h).

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/command_line.h"
#include "common/scenario_overrides.h"
#include "thorlx/channel_table.h"
#include "thorlx/compare/channel_map.h"
#include "thorlx/compare/comparison.h"
#include "thorlx/compare/comparison_json.h"
#include "thorlx/compare/crash_test_comparison.h"
#include "thorlx/compare/html_report.h"
#include "thorlx/compare/injury_criteria.h"
#include "thorlx/compare/measurement_set.h"
#include "thorlx/compare/plain_csv.h"
#include "thorlx/compare/processed_curves.h"
#include "thorlx/compare/simulation_data.h"
#include "thorlx/compare/totals.h"
#include "thorlx/error.h"
#include "thorlx/io/iso_mme.h"
#include "thorlx/io/output_folder.h"
#include "thorlx/io/units.h"
#include "thorlx/scenario.h"
#include "thorlx/signal/cfc_filter.h"
#include "thorlx/signal/iso18571.h"
#include "thorlx/simulation.h"
#include "thorlx/validate/validation.h"

namespace fs = std::filesystem;
namespace cmp = thorlx::compare;
namespace io = thorlx::io;
using nlohmann::json;
using thorlx::Error;

namespace {

struct Args {
    std::vector<std::string> scenarios;
    std::string runs, measurements, out, map, weights, write_processed, table, in, json_out, model;
    std::vector<std::pair<std::string, double>> sets;
    std::vector<std::string> pair;
    std::optional<int> cfc;
    std::optional<double> t0, filter;
    bool quiet = false;
    std::string uncertainty;  // "model" or a calibration.json
    std::string uncertainty_runs;  // the draws as runs made elsewhere
    int uncertainty_samples = 0, threads = 2;
};

thorlx::cli::CommandLine commandLine(Args& a) {
    thorlx::cli::CommandLine cl("thorlx-compare",
                                "Compares simulations with measurements (ISO/TS 18571, CORA, injury criteria, failure "
                                "windows, residuals against the model's state): prints a summary, writes comparison.json "
                                "and report.html. Also rates one plain pair of curves, and filters a plain CSV.");
    cl.usage("--scenarios S1.json [S2.json ...] --measurements DIR --out OUTDIR [options]")
        .usage("--runs RUNDIR --measurements DIR --out OUTDIR [options]")
        .usage("--pair TEST.csv SIM.csv --json OUT.json [--filter CFC]")
        .usage("--filter CFC --in IN.csv --out OUT.csv")
        .list("--scenarios", "SCENARIO", "scenario files or bundled names to run and compare",
              [&](const std::string& v) { a.scenarios.push_back(v); })
        .option("--runs", "RUNDIR", "thorlx-sim outputs RUNDIR/<name>/ (summary.json + iso-mme/ or channels.csv)",
                [&](const std::string& v) { a.runs = v; })
        .option("--measurements", "DIR", "measurement sets DIR/<test name>/, or its repeats DIR/<test name>_1/, _2/, ... "
                "(ISO-MME *.mme, iso-mme/*.mme, or channels.csv)",
                [&](const std::string& v) { a.measurements = v; })
        .option("--out", "OUTDIR", "output folder (comparison.json, report.html, criteria/); with --in: the filtered CSV file",
                [&](const std::string& v) { a.out = v; })
        .option("--model", "FILE", "run the --scenarios with this model file instead of the one they name",
                [&](const std::string& v) { a.model = v; })
        .option("--set", "PATH=VALUE", "override a model parameter of the --scenarios runs (element.param, SI); repeatable",
                [&](const std::string& v) { a.sets.push_back(thorlx::cli::assignmentOption("--set", v)); })
        .option("--map", "FILE", "measured name or code -> ISO code ('-' before the code: negate)",
                [&](const std::string& v) { a.map = v; })
        .option("--weights", "FILE", "lines 'test weight' or 'test/ISO_CODE weight' (default: weights 1)",
                [&](const std::string& v) { a.weights = v; })
        .option("--cfc", "N", "one CFC class for every channel, 0 = no filtering (default: from each code's last letter)",
                [&](const std::string& v) { a.cfc = int(thorlx::cli::wholeOption("--cfc", v, 0, 100000)); })
        .option("--t0", "S", "the measurement's time S (s) is the simulation's time 0 (default: the impact onset)",
                [&](const std::string& v) { a.t0 = thorlx::cli::numberOption("--t0", v); })
        .option("--write-processed", "DIR", "also write the rated curves as DIR/<test>/<code>.csv (time,test,sim)",
                [&](const std::string& v) { a.write_processed = v; })
        .option("--channels", "TABLE.csv", "channel table (default: the bundled one)",
                [&](const std::string& v) { a.table = v; })
        .option("--uncertainty", "model|CALIBRATION.json",
                "the V&V 20 validation uncertainty of every channel and criterion (numerical, input, data) and its "
                "verdict; inputs from the model file's sigma attributes ('model') or a thorlx-calibrate result "
                "(its standard errors and correlation); needs --scenarios",
                [&](const std::string& v) { a.uncertainty = v; })
        .option("--uncertainty-samples", "N",
                "also propagate the inputs by N Latin-hypercube draws and compare with the linearized bands (default 0)",
                [&](const std::string& v) { a.uncertainty_samples = int(thorlx::cli::wholeOption("--uncertainty-samples", v, 0, 100000)); })
        .option("--uncertainty-runs", "DIR",
                "the sampled draws as runs made elsewhere: thorlx-sim folders below DIR (a thorlx.sweep's runs/ with "
                "channels=True over thorlx.input_draws), each test's own; instead of --uncertainty-samples",
                [&](const std::string& v) { a.uncertainty_runs = v; })
        .option("--threads", "N", "simulations in parallel for --uncertainty (default 2)",
                [&](const std::string& v) { a.threads = int(thorlx::cli::wholeOption("--threads", v, 1, 256)); })
        .flag("--quiet", "no progress lines on stderr", [&] { a.quiet = true; })
        .list("--pair", "TEST.csv SIM.csv", "ISO/TS 18571 of one curve pair (a time column and one value column each)",
              [&](const std::string& v) { a.pair.push_back(v); })
        .option("--json", "OUT.json", "where --pair writes its rating", [&](const std::string& v) { a.json_out = v; })
        .option("--filter", "CFC", "filter the --pair curves, or (with --in and --out) a plain CSV, at this class (> 0)",
                [&](const std::string& v) { a.filter = thorlx::cli::numberOption("--filter", v, 1e-300); })
        .option("--in", "IN.csv", "the plain CSV --filter filters", [&](const std::string& v) { a.in = v; });
    return cl;
}

// ------------------------------------------------------------------ --pair

std::vector<double> onlyColumn(const cmp::PlainCsv& c) {
    if (c.columns.size() != 1)
        throw Error("file '" + c.file + "': " + std::to_string(c.columns.size()) +
                    " value columns; expected exactly one (a time column and one value column)");
    return c.columns.front();
}

int runPair(const Args& a) {
    if (a.pair.size() != 2) throw Error("--pair needs two files, TEST.csv SIM.csv; got " + std::to_string(a.pair.size()));
    if (a.json_out.empty()) throw Error("--pair needs --json OUT.json");
    const cmp::PlainCsv test = cmp::readPlainCsv(a.pair[0]);
    const cmp::PlainCsv sim = cmp::readPlainCsv(a.pair[1]);
    std::vector<double> t = onlyColumn(test), s = onlyColumn(sim);
    if (t.size() != s.size())
        throw Error("files '" + test.file + "' and '" + sim.file + "': " + std::to_string(t.size()) + " and " +
                    std::to_string(s.size()) + " samples; expected both on one time base");
    const double dt = t.size() > 1 ? (test.time.back() - test.time.front()) / double(t.size() - 1) : 1.0;
    for (std::size_t i = 0; i < t.size(); ++i)
        if (std::fabs(test.time[i] - sim.time[i]) > 1e-6 * dt)
            throw Error("file '" + sim.file + "', line " + std::to_string(sim.lines[i]) + ": time " +
                        std::to_string(sim.time[i]) + " s differs from '" + test.file + "' line " +
                        std::to_string(test.lines[i]) + " (" + std::to_string(test.time[i]) +
                        " s); expected both curves on one time base");
    // Units: both files name them or neither does (raw numbers against a declared unit
    // could be mm against m); if both do and they differ, compare in SI.
    if (test.units.empty() != sim.units.empty()) {
        const cmp::PlainCsv& with = test.units.empty() ? sim : test;
        const cmp::PlainCsv& without = test.units.empty() ? test : sim;
        throw Error("file '" + without.file + "' declares no units but '" + with.file + "' does (" + with.units[1] +
                    "): give both a units line, or neither");
    }
    if (!test.units.empty() && !sim.units.empty() && test.units[1] != sim.units[1]) {
        const thorlx::io::SiUnit ut = thorlx::io::toSi(test.units[1], "file '" + test.file + "', value column");
        const thorlx::io::SiUnit us = thorlx::io::toSi(sim.units[1], "file '" + sim.file + "', value column");
        if (ut.unit != us.unit)
            throw Error("files '" + test.file + "' (" + test.units[1] + ") and '" + sim.file + "' (" + sim.units[1] +
                        "): different quantities; expected the same unit");
        for (double& v : t) v *= ut.scale;
        for (double& v : s) v *= us.scale;
    }
    if (a.filter) {
        const double step = cmp::uniformStep(test);
        t = thorlx::signal::filterCfc(t, step, *a.filter);
        s = thorlx::signal::filterCfc(s, step, *a.filter);
    }
    const thorlx::signal::Iso18571Result r = thorlx::signal::rateIso18571(t, s);
    const json j = {{"iso18571",
                     {{"corridor", r.corridor},
                      {"phase", r.phase},
                      {"magnitude", r.magnitude},
                      {"slope", r.slope},
                      {"overall", r.overall}}}};
    io::writeFileAtomically(a.json_out, j.dump(2) + "\n", "rating JSON");
    std::printf("corridor %.6f  phase %.6f  magnitude %.6f  slope %.6f  overall %.6f (%s)\n", r.corridor, r.phase,
                r.magnitude, r.slope, r.overall, thorlx::signal::iso18571Grade(r.overall));
    return 0;
}

// ---------------------------------------------------------------- --filter

int runFilter(const Args& a) {
    if (!a.filter) throw Error("--in needs --filter CFC");
    if (a.out.empty()) throw Error("--filter --in IN.csv needs --out OUT.csv");
    cmp::PlainCsv csv = cmp::readPlainCsv(a.in);
    const double dt = cmp::uniformStep(csv);
    for (std::size_t k = 0; k < csv.columns.size(); ++k) {
        try {
            csv.columns[k] = thorlx::signal::filterCfc(csv.columns[k], dt, *a.filter);
        } catch (const Error& e) {
            throw Error("file '" + a.in + "', column " + std::to_string(k + 2) + " \"" + csv.names[k + 1] + "\": " +
                        e.what());
        }
    }
    cmp::writePlainCsv(csv, a.out);
    return 0;
}

// ------------------------------------------------------------ comparison

std::string ms(double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f", s * 1e3);
    return b;
}

std::string windowText(const cmp::ChannelComparison& ch) {
    const cmp::FailureWindow* inner = nullptr;
    const cmp::FailureWindow* outer = nullptr;
    for (const auto& w : ch.windows) {
        if (!inner && w.corridor == cmp::Corridor::Inner) inner = &w;
        if (!outer && w.corridor == cmp::Corridor::Outer) outer = &w;
    }
    if (!inner) return "inside the inner corridor throughout";
    // The phase named is where the window's largest deviation is (FailureWindow::phase).
    std::string s = "first outside inner " + ms(inner->t_start) + "-" + ms(inner->t_end) + " ms (worst in " +
                    toString(inner->phase) + ")";
    if (outer)
        s += ", outer " + ms(outer->t_start) + "-" + ms(outer->t_end) + " ms (worst in " + toString(outer->phase) + ")";
    return s;
}

void printSummary(const cmp::Comparison& c) {
    std::printf("\n%-12s %5s %7s %9s %7s  %-18s %6s  %s\n", "test", "rated", "missing", "ISO 18571", "CORA",
                "worst channel", "ISO", "error");
    for (const auto& t : c.tests) {
        const cmp::ChannelComparison* worst = nullptr;
        for (const auto& ch : t.channels)
            if (!worst || ch.iso.overall < worst->iso.overall) worst = &ch;
        std::printf("%-12s %5zu %7zu %9.3f %7.3f  %-18s %6.3f  %s\n", t.test.c_str(), t.channels.size(),
                    t.missing_channels.size(), t.iso_total, t.cora_total, worst ? worst->iso_code.c_str() : "-",
                    worst ? worst->iso.overall : 0.0, worst ? toString(worst->error_kind) : "-");
    }
    std::printf("%-12s %5s %7s %9.3f %7.3f  (%s)\n", "overall", "", "", c.iso_total, c.cora_total,
                thorlx::signal::iso18571Grade(c.iso_total));
    std::printf("\ninjury criteria (measured / model, the model's error):\n");
    for (const auto& t : c.tests)
        for (const auto& k : t.criteria)
            if (k.available) {
                char err[32] = "    (measured 0)";
                if (std::isfinite(k.error_percent)) std::snprintf(err, sizeof err, "%+7.1f %%", k.error_percent);
                std::printf("  %-10s %-40s %10.4g / %-10.4g %-3s %s\n", t.test.c_str(), k.name.c_str(), k.test, k.model,
                            k.unit == "1" ? "" : k.unit.c_str(), err);
            }
    std::printf("\nworst channels:\n");
    for (std::size_t r = 0; r < c.ranking.size() && r < 5; ++r) {
        const auto& t = c.tests[static_cast<std::size_t>(c.ranking[r].first)];
        const auto& ch = t.channels[static_cast<std::size_t>(c.ranking[r].second)];
        std::printf("  %zu. %-10s %s %-34s ISO %.3f (%s, %s): %s\n", r + 1, t.test.c_str(), ch.iso_code.c_str(),
                    ch.name.substr(0, 34).c_str(), ch.iso.overall, thorlx::signal::iso18571Grade(ch.iso.overall),
                    toString(ch.error_kind), windowText(ch).c_str());
    }
    for (const auto& t : c.tests)
        for (const auto& m : t.missing_channels)
            std::printf("  (%s: measured %s has no simulated channel; not rated)\n", t.test.c_str(), m.c_str());
    // Unrated channels, grouped by reason ("code: reason"), one line a test and reason.
    for (const auto& t : c.tests) {
        std::vector<std::pair<std::string, std::string>> groups;  // reason, codes
        for (const auto& u : t.unrated_channels) {
            const auto colon = u.find(": ");
            const std::string code = u.substr(0, colon);
            const std::string why = colon == std::string::npos ? std::string("?") : u.substr(colon + 2);
            auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& x) { return x.first == why; });
            if (g == groups.end()) groups.emplace_back(why, code);
            else g->second += " " + code;
        }
        for (const auto& [why, codes] : groups)
            std::printf("  (%s: not rated, %s: %s)\n", t.test.c_str(), why.c_str(), codes.c_str());
    }
    // Repeats (repeats.h): the scatter and what a model exact for one test scores against another.
    for (const auto& t : c.tests) {
        if (!t.repeats.grouped()) continue;
        std::printf("\n%s: the mean of %zu repeats; test-to-test scatter (RMS over the event, %% of peak) and ISO "
                    "18571 of repeat against repeat (the most a model can be asked for):\n",
                    t.test.c_str(), t.repeats.folders.size());
        for (const auto& s : t.repeats.channels)
            if (s.peak > 0)  // a channel zero throughout has no scatter to show
                std::printf("  %-16s %2d repeats  scatter %6.2f %%  ISO between %s\n", s.code.c_str(), s.repeats,
                        100 * s.scatter_fraction, s.iso_between < 0 ? "  -  " : std::to_string(s.iso_between).substr(0, 5).c_str());
        for (const std::string& f : t.repeats.findings) std::printf("  (%s)\n", f.c_str());
    }
    // What the data brought with them (data_quality.h), one line a channel with a finding.
    for (const auto& t : c.tests)
        for (const auto& q : t.data_quality)
            for (const auto& f : q.findings) std::printf("  (%s, data quality, %s: %s)\n", t.test.c_str(), q.code.c_str(), f.c_str());
    // V&V 20 (validation_result.h): E against u_val, per channel and criterion.
    for (const auto& t : c.tests) {
        if (!t.validation.done) continue;
        std::printf("\n%s: validation uncertainty (ASME V&V 20; inputs %s; %s; k = %g; %d runs, %.1f s)\n",
                    t.test.c_str(), t.validation.inputs_source.c_str(), t.validation.numerical.c_str(), t.validation.k,
                    t.validation.simulations, t.validation.wall_s);
        std::printf("  %-16s %-6s %10s %10s %10s %10s %10s %8s %8s  %s\n", "channel", "unit", "E rms", "u_num", "u_input",
                    "u_D", "u_val", "E/u_val", "covered", "verdict");
        for (const auto& ch : t.channels) {
            const auto& v = ch.validation;
            if (v.verdict == cmp::ValidationVerdict::kNotAssessed) {
                std::printf("  %-16s %s\n", ch.iso_code.c_str(), v.note.c_str());
                continue;
            }
            std::printf("  %-16s %-6s %10.4g %10.3g %10.3g %10.3g %10.3g %8.2f %7.1f%%  %s\n", ch.iso_code.c_str(),
                        ch.unit.c_str(), v.error_rms, v.u_num_rms, v.u_input_rms, v.u_data_rms, v.u_val_rms, v.normalized_rms,
                        100 * v.coverage, toString(v.verdict));
        }
        for (const auto& k : t.criteria) {
            const auto& v = k.validation;
            if (!k.available || v.verdict == cmp::ValidationVerdict::kNotAssessed) continue;
            std::printf("  %-42s E %+10.4g  u_num %.3g  u_input %.3g  u_D %.3g  u_val %.3g %s  %s\n", k.name.c_str(), v.error,
                        v.u_num, v.u_input, v.u_data, v.u_val, k.unit == "1" ? "" : k.unit.c_str(), toString(v.verdict));
        }
        for (const auto& w : t.validation.warnings) std::printf("  (warning: %s)\n", w.c_str());
    }
}

// The run folders of --runs: RUNDIR itself if it is one, else its subfolders
// holding summary.json, by name.
std::vector<std::string> runFolders(const std::string& dir, const std::string& option = "--runs") {
    std::error_code ec;
    if (fs::is_regular_file(fs::path(dir) / "summary.json", ec)) return {dir};
    if (!fs::is_directory(dir, ec)) throw Error(option + " '" + dir + "': no such folder");
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_directory() && fs::is_regular_file(e.path() / "summary.json", ec)) out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    if (out.empty())
        throw Error(option + " '" + dir + "': no thorlx-sim run (a folder with summary.json) in it or below it");
    return out;
}

// A failure of the work itself (a simulation that did not finish, an output that
// could not be written): exit status 1; any other error is the input's (2).
struct RunFailed : Error {
    using Error::Error;
};

int runComparison(const Args& a) {
    if (a.scenarios.empty() == a.runs.empty()) throw Error("give either --scenarios or --runs (see --help)");
    if (a.measurements.empty()) throw Error("missing --measurements DIR");
    if (a.out.empty()) throw Error("missing --out OUTDIR");
    // All outputs appear together or not at all; a failed comparison leaves OUTDIR as it was.
    io::OutputFolder folder(a.out, "thorlx-compare");
    std::unique_ptr<io::OutputFolder> processed;  // --write-processed elsewhere: its own transaction
    if (!a.write_processed.empty() &&
        fs::absolute(a.write_processed).lexically_normal() != fs::absolute(a.out).lexically_normal())
        processed = std::make_unique<io::OutputFolder>(a.write_processed, "thorlx-compare");
    const fs::path json_path = fs::path(folder.folder()) / "comparison.json",
                   html_path = fs::path(folder.folder()) / "report.html";

    const thorlx::ChannelTable table =
        thorlx::readChannelTable(a.table.empty() ? thorlx::defaultChannelTablePath() : a.table);
    std::optional<cmp::ChannelMap> map;
    if (!a.map.empty()) map = cmp::readChannelMap(a.map);
    std::optional<cmp::Weights> weights;
    if (!a.weights.empty()) weights = cmp::readWeights(a.weights);
    cmp::CompareOptions opt;
    opt.t0 = a.t0;
    opt.cfc = a.cfc;

    const bool tty = isatty(2);
    auto note = [&](const std::string& s) {
        if (!a.quiet) std::fprintf(stderr, "%s\n", s.c_str());
    };
    if (!a.uncertainty.empty() && a.scenarios.empty())
        throw Error("--uncertainty needs --scenarios: the runs at other parameters and a finer accuracy are simulated");
    if (a.uncertainty_samples == 1) throw Error("--uncertainty-samples 1: give 0 (linearized only) or at least 2");
    if (a.uncertainty_samples > 0 && a.uncertainty.empty()) throw Error("--uncertainty-samples needs --uncertainty");
    if (!a.uncertainty_runs.empty() && a.uncertainty.empty()) throw Error("--uncertainty-runs needs --uncertainty");
    if (!a.uncertainty_runs.empty() && a.uncertainty_samples > 0)
        throw Error("give --uncertainty-samples (simulated here) or --uncertainty-runs (made elsewhere), not both");
    const std::vector<std::string> sample_runs =
        a.uncertainty_runs.empty() ? std::vector<std::string>{} : runFolders(a.uncertainty_runs, "--uncertainty-runs");
    std::optional<thorlx::validate::InputUncertainty> inputs;  // a calibration's, read once (the model's: per scenario)
    if (!a.uncertainty.empty() && a.uncertainty != "model") inputs = thorlx::validate::readInputUncertainty(a.uncertainty, "");

    cmp::Comparison c;
    auto compareOne = [&](const cmp::SimulationData& sim, const thorlx::Scenario* sc) {
        const std::vector<std::string> folders = cmp::findRepeatFolders(a.measurements, sim.name);
        if (folders.empty())
            throw Error("--measurements " + a.measurements + ": no measurement of test '" + sim.name + "' (looked for " +
                        (fs::path(a.measurements) / sim.name).string() + "/ and its repeats " + sim.name + "_1/, " +
                        sim.name + "_2/, ...)");
        cmp::RepeatedMeasurement rm = cmp::readRepeats(folders, sim.name, map ? &*map : nullptr);
        const cmp::MeasurementSet& m = rm.set;
        cmp::CrashTestComparison t = cmp::compareCrashTest(m, sim, opt);
        t.repeats = std::move(rm.repeats);
        if (!a.uncertainty.empty()) {
            thorlx::validate::ValidationOptions vo;
            vo.inputs = inputs ? *inputs : thorlx::validate::readInputUncertainty("model", sc->model_file);
            vo.samples = a.uncertainty_samples;
            vo.sample_runs = sample_runs;
            vo.threads = a.threads;
            vo.progress = note;
            thorlx::validate::validateCrashTest(t, *sc, m, table, opt, vo);
        }
        if (t.repeats.grouped())
            note(sim.name + ": the mean of " + std::to_string(t.repeats.folders.size()) + " repeats, aligned by " +
                 t.repeats.onset_channel);
        // The Tibia Index of both sides, each on its own clock (the measurement's, the run's),
        // the model's at the measurement's filter class (CFC 600 unless its data are coarser).
        thorlx::ChannelSet measured_ti = cmp::measuredTibiaIndexChannels(m);
        const int ti_cfc = measured_ti.channels.empty() ? 600 : measured_ti.channels.front().cfc;
        const std::pair<const char*, thorlx::ChannelSet> criteria[] = {
            {"measurement", std::move(measured_ti)}, {"model", cmp::tibiaIndexChannels(sim.channels, ti_cfc)}};
        for (const auto& [side, ti] : criteria) {
            if (ti.channels.empty()) continue;
            io::IsoMmeHeader h;
            h.test_number = sim.name;
            h.data_source = side == std::string("model") ? "simulation" : "measurement";
            h.fields.push_back({"Comments", std::string("Tibia Index of the ") + side + " (" +
                                                (side == std::string("model") ? sim.source : m.file) +
                                                ") by libthorlx thorlx-compare, Euro NCAP critical values"});
            io::writeIsoMme(ti, folder.stage("criteria/" + sim.name + "/" + side), h);
        }
        char line[256];
        std::snprintf(line, sizeof line, "%s: %zu channels rated, %zu missing, time shift %.3f ms (%s)",
                      sim.name.c_str(), t.channels.size(), t.missing_channels.size(), t.time_shift * 1e3,
                      t.time_zero_method.c_str());
        note(line);
        c.tests.push_back(std::move(t));
    };
    if (!a.scenarios.empty()) {
        std::vector<thorlx::Scenario> read;
        for (const std::string& arg : a.scenarios) {
            read.push_back(thorlx::readScenarioFile(thorlx::findScenarioFile(arg)));
            thorlx::cli::applyOverrides(read.back(), a.model, a.sets);
        }
        for (const thorlx::Scenario& sc : read) {
            int last_quarter = -1;
            auto progress = [&](const thorlx::RunProgress& p) {
                if (a.quiet) return;
                const int pct = int(100 * p.time / p.duration + 0.5);
                if (tty) {
                    std::fprintf(stderr, "\r%-10s simulating %3d %%", sc.name.c_str(), pct);
                } else if (pct / 25 != last_quarter) {
                    last_quarter = pct / 25;
                    std::fprintf(stderr, "%s: simulating, %d %%\n", sc.name.c_str(), pct);
                }
            };
            const thorlx::RunResult r = thorlx::runScenario(sc, table, progress);
            if (tty && !a.quiet) std::fprintf(stderr, "\n");
            if (!r.completed) throw RunFailed("scenario '" + sc.file + "': the run failed: " + r.failure);
            for (const std::string& w : r.warnings) std::fprintf(stderr, "thorlx-compare: warning: %s: %s\n", sc.name.c_str(), w.c_str());
            compareOne(cmp::simulationFromRun(sc.name, sc.file, r), &sc);
        }
    } else {
        for (const std::string& dir : runFolders(a.runs)) {
            note("reading run " + dir);
            compareOne(cmp::readSimulationRun(dir, table), nullptr);
        }
    }
    for (std::size_t i = 0; i < c.tests.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (c.tests[i].test == c.tests[j].test)
                throw Error("test '" + c.tests[i].test + "' given twice (" + c.tests[j].simulation + ", " +
                            c.tests[i].simulation + ")");
    if (weights) cmp::applyWeights(c, *weights);
    cmp::computeTotals(c);

    try {
        if (!a.write_processed.empty())
            cmp::writeProcessedCurves(c, processed ? processed->stagingRoot() : folder.stagingRoot());
        note("writing " + html_path.string());
        cmp::writeHtmlReport(c, folder.stage("report.html"));
        cmp::writeComparisonJson(c, folder.stage("comparison.json"));
        folder.commit();
        if (processed) processed->commit();
    } catch (const Error& e) {
        throw RunFailed(e.what());
    }
    if (!a.write_processed.empty()) note("processed curves -> " + a.write_processed);
    printSummary(c);
    std::printf("\n%s\n%s\n", json_path.c_str(), html_path.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        Args a;
        const thorlx::cli::CommandLine cl = commandLine(a);
        if (argc < 2) {
            std::fputs(cl.help().c_str(), stderr);
            return thorlx::cli::kBadInput;
        }
        if (!cl.parse(argc, argv)) return thorlx::cli::kDone;
        if (!a.pair.empty()) return runPair(a);
        if (!a.in.empty()) return runFilter(a);
        if (a.filter && a.scenarios.empty() && a.runs.empty())
            throw Error("--filter CFC needs --in IN.csv --out OUT.csv, or --pair (see --help)");
        if (a.filter) throw Error("--filter applies to --pair and --in only; use --cfc N for a comparison");
        return runComparison(a);
    } catch (const RunFailed& e) {
        std::cerr << "thorlx-compare: " << e.what() << "\n";
        return thorlx::cli::kFailed;
    } catch (const std::exception& e) {
        std::cerr << "thorlx-compare: " << e.what() << "\n";
        return thorlx::cli::kBadInput;
    }
}
