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

#include "common/option_values.h"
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
    std::vector<std::string> scenarios;
    std::vector<std::pair<std::string, double>> sets;
    std::string out, model;
    thorlx::SyntheticMeasurementOptions opt;
    bool inputs_read = false;  // after: a failure is the run's (exit 1), before: the input's (2)
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            auto next = [&]() -> std::string {
                if (i + 1 >= argc) throw thorlx::Error("option " + a + " needs a value");
                return argv[++i];
            };
            if (a == "--out") out = next();
            else if (a == "--model") model = next();
            else if (a == "--noise") opt.noise_fraction = thorlx::cli::numberOption(a, next(), 0, 1);
            else if (a == "--seed") opt.seed = static_cast<unsigned long long>(thorlx::cli::wholeOption(a, next(), 0, std::numeric_limits<long>::max()));
            else if (a == "--cfc") opt.cfc = thorlx::cli::numberOption(a, next(), 0, 1e5);
            else if (a == "--set") {
                const std::string kv = next();
                const auto eq = kv.find('=');
                if (eq == std::string::npos) throw thorlx::Error("--set expects PATH=VALUE (SI), got '" + kv + "'");
                sets.emplace_back(kv.substr(0, eq), thorlx::cli::numberOption("--set " + kv.substr(0, eq), kv.substr(eq + 1)));
            } else if (a == "-h" || a == "--help") {
                std::cout << "usage: thorlx-synth SCENARIO [SCENARIO ...] --out DIR [--model FILE] [--set PATH=VALUE ...] "
                             "[--noise FRACTION] [--seed N] [--cfc CLASS]\n";
                return 0;
            } else if (!a.empty() && a[0] == '-') throw thorlx::Error("unknown option " + a);
            else scenarios.push_back(a);
        }
        if (scenarios.empty() || out.empty()) throw thorlx::Error("need at least one scenario and --out DIR (see --help)");
        if (!model.empty()) {
            if (!fs::is_regular_file(model)) throw thorlx::Error("--model " + model + ": no such file");
            (void)thorlx::readModelFile(model);  // a bad model file is reported once, by its own name
        }
        const thorlx::ChannelTable table = thorlx::readChannelTable(thorlx::defaultChannelTablePath());
        std::vector<thorlx::Scenario> read;
        for (const std::string& path : scenarios) {
            read.push_back(thorlx::readScenarioFile(path));
            thorlx::io::checkOutputName(read.back().name, path + ": field 'name'");
        }
        thorlx::io::OutputFolder folder(out, "thorlx-synth");  // every data set appears together, or none
        inputs_read = true;
        for (std::size_t k = 0; k < read.size(); ++k) {
            thorlx::Scenario sc = read[k];
            if (!model.empty()) sc.model_file = fs::absolute(model).string();
            for (const auto& [path, value] : sets) sc.leg.parameters[path] = value;
            const thorlx::RunResult r = thorlx::runScenario(sc, table);
            if (!r.completed) throw thorlx::Error(sc.file + ": " + r.failure);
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
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "thorlx-synth: " << e.what() << "\n";
        return inputs_read ? 1 : 2;
    }
}
