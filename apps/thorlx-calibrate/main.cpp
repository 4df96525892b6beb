// thorlx-calibrate: fit model parameters to measured tests.
//
//   thorlx-calibrate --model MODEL --measurements DIR [DIR ...] --params NAME[,NAME...] --out OUTDIR
//                    [--scenarios SCENARIO_DIR] [--bounds NAME=LOWER:UPPER ...] [--channel-weight CODE=W ...]
//                    [--loss none|huber|cauchy] [--loss-scale S] [--max-iterations N] [--threads N] [--lcm URL]
//
// Each measurement folder is one test; its scenario is SCENARIO_DIR/<test>.json
// (default: the bundled data/scenarios), run with MODEL. Writes the fitted model
// file OUTDIR/<model>_fitted.urdf, OUTDIR/calibration.json, the comparison
// reports before and after (OUTDIR/before/, OUTDIR/after/), and one combined
// report OUTDIR/report.html: the "after" comparison with the "before" simulated
// curves drawn dashed in every overlay and the iterations (ISO total and cost)
// in its Progress section. Ctrl-C stops after the
// current iteration and keeps the best parameters so far. Runs chain: pass the
// fitted model file of one run as --model of the next.

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/command_line.h"
#include "thorlx/calibrate/calibrator.h"
#include "thorlx/calibrate/crash_test_residual.h"
#include "thorlx/calibrate/measured_crash_test.h"
#include "thorlx/calibrate/model_file_writer.h"
#include "thorlx/channel_table.h"
#include "thorlx/compare/channel_matching.h"
#include "thorlx/compare/comparison_json.h"
#include "thorlx/compare/html_report.h"
#include "thorlx/compare/measurement_set.h"
#include "thorlx/compare/totals.h"
#include "thorlx/diagnose/candidate_effect.h"
#include "thorlx/error.h"
#include "thorlx/io/output_folder.h"
#include "thorlx/parallel.h"
#include "thorlx/stream/lcm_channel_publisher.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace thorlx;

namespace {

std::atomic<bool> g_stop{false};
void onSigint(int) { g_stop = true; }

compare::Comparison compareAll(const std::vector<std::unique_ptr<calibrate::CrashTestResidual>>& tests,
                               const std::vector<std::vector<double>>& values_per_test, int threads) {
    compare::Comparison c;
    c.tests.resize(tests.size());
    parallelFor(threads, tests.size(), [&](std::size_t k) { c.tests[k] = tests[k]->compareAt(values_per_test[k]); });
    compare::computeTotals(c);
    return c;
}

void writeReports(const compare::Comparison& c, io::OutputFolder& folder, const std::string& sub, const std::string& title) {
    compare::writeComparisonJson(c, folder.stage(sub + "/comparison.json"));
    compare::HtmlReportOptions o;
    o.title = title;
    compare::writeHtmlReport(c, folder.stage(sub + "/report.html"), o);
}

/// The "after" comparison with each channel's "before calibration" simulated
/// curve as a reference (tests matched by name, channels by ISO code; the
/// time base is the same because time zero is held fixed during the fit) and
/// the calibration's progress.
compare::Comparison combinedReport(const compare::Comparison& before, const compare::Comparison& after,
                                   std::vector<compare::Comparison::ProgressPoint> progress) {
    compare::Comparison c = after;
    for (compare::CrashTestComparison& t : c.tests) {
        const compare::CrashTestComparison* bt = nullptr;
        for (const auto& x : before.tests)
            if (x.test == t.test) bt = &x;
        for (compare::ChannelComparison& ch : t.channels) {
            const compare::ChannelComparison* bc = nullptr;
            if (bt != nullptr)
                for (const auto& x : bt->channels)
                    if (x.iso_code == ch.iso_code) {
                        bc = &x;
                        break;
                    }
            if (bc == nullptr) {
                std::fprintf(stderr, "report.html: %s %s: no channel before calibration to compare with\n",
                             t.test.c_str(), ch.iso_code.c_str());
                continue;
            }
            if (bc->sim.size() != ch.sim.size() || std::fabs(bc->t0 - ch.t0) > 1e-9 ||
                std::fabs(bc->dt - ch.dt) > 1e-12) {
                std::fprintf(stderr,
                             "report.html: %s %s: the curve before calibration is on another time base "
                             "(%zu samples from %g s, against %zu from %g s); not drawn\n",
                             t.test.c_str(), ch.iso_code.c_str(), bc->sim.size(), bc->t0, ch.sim.size(), ch.t0);
                continue;
            }
            ch.sim_references.emplace_back("before calibration", bc->sim);
        }
    }
    c.progress = std::move(progress);
    return c;
}

/// The correlation matrix of the fitted parameters, 2 decimals, NaN as "-".
void printCorrelation(const calibrate::CalibrationResult& r) {
    const std::size_t p = r.params.size();
    if (p == 0 || r.correlation.size() != p) return;
    std::printf("\ncorrelation of the fitted parameters%s:\n", r.covariance_ok ? "" : " (covariance failed)");
    std::printf("%4s", "");
    for (std::size_t j = 0; j < p; ++j) std::printf(" %5zu", j + 1);
    std::printf("\n");
    for (std::size_t i = 0; i < p; ++i) {
        std::printf("%4zu", i + 1);
        for (std::size_t j = 0; j < p; ++j) {
            const double v = j < r.correlation[i].size() ? r.correlation[i][j] : std::nan("");
            if (std::isfinite(v)) std::printf(" %5.2f", v);
            else std::printf(" %5s", "-");
        }
        std::printf("  %s\n", r.params[i].parameter.path.c_str());
    }
}

}  // namespace

int main(int argc, char** argv) {
    std::string model_path, out, scenario_dir = dataRoot() + "/data/scenarios", lcm_url;
    bool lcm = false;
    std::vector<std::string> measurement_dirs, param_paths;
    std::map<std::string, std::pair<double, double>> bounds;
    calibrate::CrashTestResidualOptions tro;
    calibrate::CalibrationOptions co;
    // A failure once the inputs are read is the run's (exit 1), before it the input's (2).
    return cli::runTool("thorlx-calibrate", [&](bool& inputs_read) -> int {
        cli::CommandLine cl("thorlx-calibrate",
                            "Fits model parameters to measured tests with Ceres (Levenberg-Marquardt, simulations in the "
                            "loop) and reports each fitted value with its standard error and identifiability. Ctrl-C stops "
                            "after the current iteration and keeps the best parameters so far.");
        cl.usage("--model MODEL --measurements DIR [DIR ...] --params NAME[,NAME...] --out OUTDIR [options]")
            .option("--model", "MODEL", "the model file to fit; required", [&](const std::string& v) { model_path = v; })
            .list("--measurements", "DIR", "measurement sets, one test each (its scenario: SCENARIO_DIR/<test>.json); required",
                  [&](const std::string& v) { measurement_dirs.push_back(v); })
            .option("--params", "NAME[,NAME...]", "the parameters to fit, element.param as in the model file; required",
                    [&](const std::string& v) {
                        std::stringstream list(v);  // NAME[,NAME...]: the paths, split here once
                        for (std::string path; std::getline(list, path, ',');) param_paths.push_back(path);
                    })
            .option("--out", "OUTDIR", "output folder (fitted model, calibration.json, reports); required",
                    [&](const std::string& v) { out = v; })
            .option("--scenarios", "SCENARIO_DIR", "where the tests' scenarios are (default: the bundled data/scenarios)",
                    [&](const std::string& v) { scenario_dir = v; })
            .option("--bounds", "NAME=LOWER:UPPER", "bounds of a parameter, SI (default: [start/2, 2 start]; a parameter "
                                                    "starting at 0: a catalogue effect's range, else required); repeatable",
                    [&](const std::string& b) {
                        const auto eq = b.find('='), colon = b.find(':', eq == std::string::npos ? 0 : eq);
                        if (eq == std::string::npos || colon == std::string::npos)
                            throw Error("--bounds expects NAME=LOWER:UPPER (SI), got '" + b + "'");
                        bounds[b.substr(0, eq)] = {
                            cli::numberOption("--bounds " + b.substr(0, eq) + " (lower)", b.substr(eq + 1, colon - eq - 1)),
                            cli::numberOption("--bounds " + b.substr(0, eq) + " (upper)", b.substr(colon + 1))};
                    })
            .option("--channel-weight", "CODE=W", "weight of a measured channel (ISO code, filter letter ignored), W >= 0, "
                                                  "0 drops it (default 1); repeatable",
                    [&](const std::string& w) {
                        const auto [code, weight] = cli::assignmentOption("--channel-weight", w);
                        if (weight < 0) throw Error("option --channel-weight " + code + ": the weight must be >= 0");
                        tro.channel_weights[code] = weight;
                    })
            .option("--loss", "none|huber|cauchy", "robust loss on each test's residuals (default none)",
                    [&](const std::string& v) { co.loss = calibrate::parseLoss(v); })
            .option("--loss-scale", "S", "scale of the robust loss, > 0 (default 1)",
                    [&](const std::string& v) { co.loss_scale = cli::numberOption("--loss-scale", v, 1e-300); })
            .option("--max-iterations", "N", "most Levenberg-Marquardt iterations, 0-100000 (default 25)",
                    [&](const std::string& v) { co.max_iterations = int(cli::wholeOption("--max-iterations", v, 0, 100000)); })
            .option("--threads", "N", "tests simulated in parallel, 1-256 (default 2)",
                    [&](const std::string& v) { co.threads = int(cli::wholeOption("--threads", v, 1, 256)); })
            .option("--lcm", "URL", "stream each iteration as an LCM progress message (docs/streaming.md)",
                    [&](const std::string& v) { lcm_url = v, lcm = true; });
        if (!cl.parse(argc, argv)) return cli::kDone;
        if (model_path.empty() || param_paths.empty() || out.empty() || measurement_dirs.empty())
            throw Error("need --model, --measurements, --params and --out (see --help)");

        std::unique_ptr<stream::LcmChannelPublisher> publisher;
        const std::string stream_id = stream::makeRunId("calibrate");
        if (lcm) {
            stream::LcmPublisherOptions po;
            po.url = lcm_url;
            po.on_warning = [](const std::string& w) { std::fprintf(stderr, "thorlx-calibrate: warning: %s\n", w.c_str()); };
            publisher = std::make_unique<stream::LcmChannelPublisher>(po);
        }
        const ModelDescription model = readModelFile(model_path);
        // A parameter starting at 0 has no size of its own to scale by: its bounds come from
        // --bounds or, for the strength of a catalogue effect, from the catalogue's range.
        const std::vector<std::string> all = model.parameterPaths();
        for (const std::string& path : param_paths) {
            if (bounds.count(path) || std::find(all.begin(), all.end(), path) == all.end()) continue;
            if (model.parameterByPath(path).value != 0) continue;
            for (const diagnose::CandidateEffect& c : diagnose::catalogueFor(model))
                if (c.strength == path) {
                    bounds[path] = {c.lower, c.upper};
                    std::fprintf(stderr, "%s starts at 0: bounds [%g, %g] %s from the catalogue effect %s\n", path.c_str(),
                                 c.lower, c.upper, model.parameterByPath(path).dimension.c_str(), c.name.c_str());
                    break;
                }
        }
        const std::vector<calibrate::CalibrationParameter> params = calibrate::makeParameters(model, param_paths, bounds);
        const ChannelTable table = readChannelTable(defaultChannelTablePath());

        std::vector<std::unique_ptr<calibrate::CrashTestResidual>> tests;
        for (calibrate::MeasuredCrashTest& t : calibrate::readMeasuredCrashTests(measurement_dirs, scenario_dir, model_path)) {
            std::fprintf(stderr, "baseline %s ...\n", t.scenario.name.c_str());
            tests.push_back(std::make_unique<calibrate::CrashTestResidual>(model, t.scenario, std::move(t.measurement), params,
                                                                      table, tro));
        }
        // A weight on a code no test measures is a typo, not a channel to ignore.
        for (const auto& [code, w] : tro.channel_weights) {
            std::set<std::string> known;
            bool found = false;
            for (const auto& t : tests)
                for (const auto& c : t->baseline().channels) {
                    known.insert(c.iso_code);
                    found = found || compare::matchKey(c.iso_code) == compare::matchKey(code);
                }
            if (!found) {
                std::string list;
                for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
                throw Error("--channel-weight " + code + ": no test measures a channel of that ISO code (they measure: " +
                            list + ")");
            }
        }
        io::OutputFolder folder(out, "thorlx-calibrate");  // a second writer is refused before the fit
        inputs_read = true;
        std::vector<const calibrate::ResidualBlock*> blocks;
        for (const auto& t : tests) blocks.push_back(t.get());
        std::vector<double> start;
        for (const auto& p : params) start.push_back(p.start);

        std::signal(SIGINT, onSigint);
        co.stop = &g_stop;
        std::vector<compare::Comparison::ProgressPoint> progress;
        co.progress = [&](int it, double cost, double el, const std::vector<double>& v) {
            const compare::Comparison c = compareAll(tests, std::vector<std::vector<double>>(tests.size(), v), co.threads);
            std::fprintf(stderr, "iteration %3d  cost %.6e  ISO total %.4f  elapsed %.1f s\n", it, cost, c.iso_total, el);
            progress.push_back({it, "iteration " + std::to_string(it), cost, c.iso_total, el});
            if (publisher) {
                stream::ProgressReport pr{stream_id, "thorlx-calibrate", "iteration", it, -1, el, {"cost", "iso_total"},
                                          {cost, c.iso_total}, ""};
                for (std::size_t k = 0; k < params.size() && k < v.size(); ++k) {
                    pr.names.push_back(params[k].path);
                    pr.values.push_back(v[k]);
                }
                publisher->publishProgress(pr);
            }
        };
        std::fprintf(stderr, "fitting %zu parameters to %zu tests (Ctrl-C stops and keeps the best so far)\n",
                     params.size(), tests.size());
        const calibrate::CalibrationResult r = calibrate::fitParameters(params, blocks, co);
        if (!r.failure.empty())  // no fitted model: the start values would look like a result
            throw Error("the fit failed after " + std::to_string(r.iterations) + " iterations: " + r.failure);
        if (!r.converged && !r.stopped)
            std::fprintf(stderr, "thorlx-calibrate: warning: not converged within %d iterations (%s); the result is the "
                                 "best reached\n", r.iterations, r.termination.c_str());
        std::vector<double> fitted;
        for (const auto& p : r.params) fitted.push_back(p.value);

        // Before and after, rated like thorlx-compare.
        compare::Comparison before, after;
        for (const auto& t : tests) before.tests.push_back(t->baseline());
        compare::computeTotals(before);
        after = compareAll(tests, std::vector<std::vector<double>>(tests.size(), fitted), co.threads);

        std::string test_list, channel_list;
        for (const auto& t : tests) test_list += (test_list.empty() ? "" : ", ") + t->name();
        std::map<std::string, calibrate::ParameterUpdate> updates;
        for (const auto& p : r.params)
            updates[p.parameter.path] = {p.value, "fitted by thorlx-calibrate to " + test_list + " (" +
                                                      (p.identifiable ? "identifiable" : p.verdict) + ")"};
        const std::string stem = fs::path(model_path).stem().string();
        const fs::path fitted_model = fs::path(folder.folder()) / (stem + "_fitted.urdf");
        calibrate::writeModelFileWithUpdates(model_path, updates, folder.stage(stem + "_fitted.urdf"));
        writeReports(before, folder, "before", "before calibration");
        writeReports(after, folder, "after", "after calibration");
        {
            compare::HtmlReportOptions o;
            o.title = "calibration to " + test_list + ": after, with before dashed";
            compare::writeHtmlReport(combinedReport(before, after, progress), folder.stage("report.html"), o);
        }

        json jp = json::object();
        for (const auto& p : r.params)
            jp[p.parameter.path] = {{"start", p.parameter.start}, {"value", p.value},
                                    {"stderr", std::isfinite(p.stderr_si) ? json(p.stderr_si) : json(nullptr)},
                                    {"identifiable", p.identifiable}, {"verdict", p.verdict},
                                    {"collinearity", std::isfinite(p.collinearity) ? json(p.collinearity) : json(nullptr)},
                                    {"lower", p.parameter.lower}, {"upper", p.parameter.upper}, {"unit", p.parameter.unit}};
        auto isoOf = [](const compare::Comparison& c) {
            json per = json::object();
            for (const auto& t : c.tests) {
                json ch = json::object();
                for (const auto& x : t.channels) ch[x.iso_code] = x.iso.overall;
                per[t.test] = {{"total", t.iso_total}, {"channels", ch}};
            }
            return json{{"total", c.iso_total}, {"tests", per}};
        };
        json corr = json::array();
        for (const auto& row : r.correlation) {
            json jr = json::array();
            for (double v : row) jr.push_back(std::isfinite(v) ? json(v) : json(nullptr));
            corr.push_back(jr);
        }
        json names_j = json::array();
        for (const auto& p : r.params) names_j.push_back(p.parameter.path);
        const json j = {{"model", model_path}, {"model_out", fitted_model.string()}, {"tests", test_list},
                        {"params", jp}, {"correlation", {{"params", names_j}, {"matrix", corr}}},
                        {"iso_before", isoOf(before)}, {"iso_after", isoOf(after)},
                        {"cost_before", r.cost_before}, {"cost_after", r.cost_after}, {"iterations", r.iterations},
                        {"simulations", r.evaluations}, {"effective_samples", r.effective_samples},
                        {"wall_s", r.wall_s}, {"stopped_by_user", r.stopped}, {"converged", r.converged}, {"termination", r.termination}};
        folder.write("calibration.json", j.dump(2) + "\n");
        folder.commit();

        std::printf("\n%-42s %13s %13s %11s %8s  %s\n", "parameter", "start", "fitted", "std.err", "collin.", "verdict");
        for (const auto& p : r.params)
            std::printf("%-42s %13.6g %13.6g %11.3g %8.3g  %s\n", p.parameter.path.c_str(), p.parameter.start, p.value,
                        p.stderr_si, p.collinearity, p.verdict.c_str());
        printCorrelation(r);
        std::printf("\nISO/TS 18571 total: before %.4f, after %.4f   (%ld simulations, %d iterations, %.1f s%s)\n",
                    before.iso_total, after.iso_total, r.evaluations, r.iterations, r.wall_s,
                    r.stopped ? ", stopped by the user" : "");
        std::printf("fitted model: %s\n", fitted_model.c_str());
        return 0;
    });
}
