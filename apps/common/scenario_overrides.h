#pragma once
// --model FILE and --set PATH=VALUE applied to a scenario the way every tool does:
// the model file replaces the scenario's, and each path is checked against that
// model before anything runs (a typo is bad input, exit status 2, not a failed run).

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "thorlx/error.h"
#include "thorlx/model_description.h"
#include "thorlx/scenario.h"

namespace thorlx::cli {

inline void applyOverrides(Scenario& sc, const std::string& model_path,
                           const std::vector<std::pair<std::string, double>>& sets) {
    if (!model_path.empty()) {
        if (!std::filesystem::is_regular_file(model_path)) throw Error("--model " + model_path + ": no such file");
        sc.model_file = std::filesystem::absolute(model_path).string();
    }
    if (sets.empty() && model_path.empty()) return;
    const ModelDescription model = readModelFile(sc.model_file);  // a bad model file: bad input, by its own name
    for (const auto& [path, value] : sets) {
        try {
            (void)model.parameterByPath(path);
        } catch (const Error& e) {
            throw Error("--set " + path + ": " + e.what());
        }
        sc.leg.parameters[path] = value;
    }
}

}  // namespace thorlx::cli
