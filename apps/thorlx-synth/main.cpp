// thorlx-synth: measurement-like data from the model, for hidden-effect studies
// and the bundled demo data. Runs scenarios with parameters set (the hidden
// effect), keeps the instrument channels, adds sensor noise and CFC-filters.
//
//   thorlx-synth SCENARIO [SCENARIO ...] --out DIR [--model FILE] [--set PATH=VALUE ...]
//                [--noise FRACTION] [--seed N] [--cfc CLASS]
//
// --model runs every scenario on FILE (with the plugins FILE names) instead of the
// model the scenario names: hidden-effect data from one's own model file.
// PATH is a model parameter path (element.param), VALUE in SI units.
// Each scenario writes an ISO-MME data set to DIR/<scenario name>/.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "common/command_line.h"
#include "common/scenario_overrides.h"
#include "thorlx/channel_table.h"
#include "thorlx/error.h"
#include "thorlx/io/iso_mme.h"
#include "thorlx/io/output_folder.h"
#include "thorlx/model_description.h"
#include "thorlx/scenario.h"
#include "thorlx/simulation.h"
#include "thorlx/synthetic_measurement.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
    return thorlx::cli::runTool("thorlx-synth", [&](bool& inputs_read) -> int {
        std::vector<std::string> scenarios;
        std::vector<std::pair<std::string, double>> sets;
        std::string out, model;
        thorlx::SyntheticMeasurementOptions opt;
        thorlx::cli::CommandLine cl("thorlx-synth", "Measurement-like ISO-MME data from the model: runs scenarios with "
                                                    "parameters set (a hidden effect), keeps the instrument channels, "
                                                    "adds sensor noise and CFC-filters.");
        cl.usage("SCENARIO [SCENARIO ...] --out DIR [options]")
            .positional("SCENARIO", "a scenario file, or the name of a bundled one (ball1, heel2, ...)",
                        [&](const std::string& v) { scenarios.push_back(v); })
            .option("--out", "DIR", "output folder: one ISO-MME data set per scenario, DIR/<scenario name>/; required",
                    [&](const std::string& v) { out = v; })
            .option("--model", "FILE", "run every scenario on this model file (with the plugins it names) instead of "
                                       "the scenario's",
                    [&](const std::string& v) { model = v; })
            .option("--set", "PATH=VALUE", "set a model parameter (element.param, its SI unit): the hidden effect; "
                                           "repeatable",
                    [&](const std::string& v) { sets.push_back(thorlx::cli::assignmentOption("--set", v)); })
            .option("--noise", "FRACTION", "white sensor noise, standard deviation as a fraction of each channel's peak, "
                                           "in [0, 1] (default 0)",
                    [&](const std::string& v) { opt.noise_fraction = thorlx::cli::numberOption("--noise", v, 0, 1); })
            .option("--seed", "N", "noise seed of the first scenario; the k-th uses N + k (default 0)",
                    [&](const std::string& v) {
                        opt.seed = static_cast<unsigned long long>(
                            thorlx::cli::wholeOption("--seed", v, 0, std::numeric_limits<long>::max()));
                    })
            .option("--cfc", "CLASS", "SAE J211 filter class applied to every channel: 0 (none), 60, 180, 600 or 1000 "
                                      "(default 0)",
                    [&](const std::string& v) { opt.cfc = thorlx::cli::numberOption("--cfc", v, 0, 1e5); });
        if (!cl.parse(argc, argv)) return thorlx::cli::kDone;
        if (scenarios.empty() || out.empty()) throw thorlx::Error("need at least one SCENARIO and --out DIR (see --help)");
        const thorlx::ChannelTable table = thorlx::readChannelTable(thorlx::defaultChannelTablePath());
        std::vector<thorlx::Scenario> read;
        for (const std::string& arg : scenarios) {
            read.push_back(thorlx::readScenarioFile(thorlx::findScenarioFile(arg)));
            thorlx::io::checkOutputName(read.back().name, read.back().file + ": field 'name'");
            thorlx::cli::applyOverrides(read.back(), model, sets);
        }
        thorlx::io::OutputFolder folder(out, "thorlx-synth");  // every data set appears together, or none
        inputs_read = true;
        for (std::size_t k = 0; k < read.size(); ++k) {
            const thorlx::Scenario& sc = read[k];
            const thorlx::RunResult r = thorlx::runScenario(sc, table);
            if (!r.completed) throw thorlx::Error(sc.file + ": " + r.failure);
            for (const std::string& w : r.warnings) std::fprintf(stderr, "thorlx-synth: warning: %s: %s\n", sc.name.c_str(), w.c_str());
            thorlx::SyntheticMeasurementOptions o = opt;
            o.seed = opt.seed + k;  // independent noise per test
            const thorlx::ChannelSet m = thorlx::synthesizeMeasurement(r.channels, o);
            thorlx::io::IsoMmeHeader h;
            h.test_number = sc.name;
            h.title = sc.description;
            h.data_source = "transducer";
            thorlx::io::writeIsoMme(m, folder.stage(sc.name), h);
            std::fprintf(stderr, "%s: %zu channels -> %s\n", sc.name.c_str(), m.channels.size(),
                         (fs::path(folder.folder()) / sc.name).c_str());
        }
        folder.commit();
        return thorlx::cli::kDone;
    });
}
