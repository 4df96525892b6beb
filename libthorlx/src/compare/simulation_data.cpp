#include "thorlx/compare/simulation_data.h"

#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "thorlx/compare/measurement_set.h"
#include "io/json_text.h"
#include "thorlx/error.h"
#include "thorlx/io/channel_csv.h"
#include "thorlx/io/iso_mme.h"

namespace fs = std::filesystem;

namespace thorlx::compare {

SimulationData simulationFromRun(const std::string& scenario_name, const std::string& scenario_file,
                                 const RunResult& run) {
    SimulationData s;
    s.name = scenario_name;
    s.source = scenario_file;
    s.channels = run.channels;
    s.quantities = run.channel_quantities;
    s.quantities.resize(s.channels.channels.size());
    return s;
}

SimulationData readSimulationRun(const std::string& dir, const ChannelTable& table) {
    const fs::path summary = fs::path(dir) / "summary.json";
    if (!std::ifstream(summary))
        throw Error("run folder '" + dir + "': no readable summary.json; expected a thorlx-sim output folder "
                    "(summary.json with channels.csv or iso-mme/)");
    const nlohmann::json j = io::readJsonFile(summary.string(), "run summary");
    if (!j.is_object() || !j.contains("scenario") || !j["scenario"].is_string())
        throw Error("file '" + summary.string() + "': no \"scenario\" name; expected a thorlx-sim summary");
    if (j.contains("completed") && j["completed"].is_boolean() && !j["completed"].get<bool>())
        throw Error("file '" + summary.string() + "': the run did not complete; nothing to compare");
    SimulationData s;
    s.name = j["scenario"].get<std::string>();
    s.source = dir;

    const fs::path mme = fs::path(dir) / "iso-mme";
    const fs::path csv = fs::path(dir) / "channels.csv";
    std::error_code ec;
    if (fs::is_directory(mme, ec))
        s.channels = io::readIsoMme(mme.string());
    else if (fs::is_regular_file(csv, ec))
        s.channels = io::readChannelCsv(csv.string());
    else
        throw Error("run folder '" + dir + "': neither iso-mme/ nor channels.csv; expected thorlx-sim output");
    s.channels.test_name = s.name;

    std::map<std::string, const ChannelSpec*> spec_of;
    std::vector<ChannelSpec> specs = table.forSide("left");
    for (const ChannelSpec& r : table.forSide("right")) specs.push_back(r);
    for (const ChannelSpec& r : specs) spec_of.emplace(r.iso_code, &r);
    for (Channel& c : s.channels.channels) {
        std::string q;
        if (j.contains("channels") && j["channels"].is_object() && j["channels"].contains(c.iso_code)) {
            const auto& cj = j["channels"][c.iso_code];
            if (cj.is_object() && cj.contains("quantity") && cj["quantity"].is_string()) q = cj["quantity"];
        }
        const auto it = spec_of.find(c.iso_code);
        if (q.empty() && it != spec_of.end()) q = it->second->quantity;
        if (c.cfc == 0 && it != spec_of.end()) c.cfc = it->second->cfc;
        if (c.name.empty() && it != spec_of.end()) c.name = it->second->name;
        s.quantities.push_back(q);
    }
    return s;
}

}  // namespace thorlx::compare
