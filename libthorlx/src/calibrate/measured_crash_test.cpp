#include "thorlx/calibrate/measured_crash_test.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "thorlx/error.h"

namespace fs = std::filesystem;

namespace thorlx::calibrate {

std::vector<MeasuredCrashTest> readMeasuredCrashTests(const std::vector<std::string>& dirs, const std::string& scenario_dir,
                                            const std::string& model_file) {
    std::set<std::string> names;
    std::vector<std::pair<std::string, std::vector<std::string>>> groups;  // test, its folders
    const auto isScenario = [&](const std::string& n) { return fs::exists(scenario_dir + "/" + n + ".json"); };
    for (const std::string& dir : dirs) {
        const fs::path p(dir);
        const std::string name = p.filename().empty() ? p.parent_path().filename().string() : p.filename().string();
        if (!names.insert(name).second) throw Error("--measurements: test '" + name + "' given twice");
        const std::string test = compare::testOfFolderName(name, isScenario);
        if (!isScenario(test))
            throw Error("--measurements " + dir + ": no scenario " + scenario_dir + "/" + test + ".json for test '" +
                        test + "' (name the folder after its scenario, <scenario>_<n> for a repeat, or pass --scenarios DIR)");
        auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& x) { return x.first == test; });
        if (g == groups.end()) groups.push_back({test, {dir}});
        else g->second.push_back(dir);
    }
    std::vector<MeasuredCrashTest> out;
    for (const auto& [test, folders] : groups) {
        Scenario sc = readScenarioFile(scenario_dir + "/" + test + ".json");
        sc.model_file = model_file;
        compare::RepeatedMeasurement m = compare::readRepeats(folders, test);
        out.push_back({sc, std::move(m.set), std::move(m.repeats)});
    }
    return out;
}

}  // namespace thorlx::calibrate
