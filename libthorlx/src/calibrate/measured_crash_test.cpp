#include "thorlx/calibrate/measured_crash_test.h"

#include <filesystem>
#include <set>

#include "thorlx/error.h"

namespace fs = std::filesystem;

namespace thorlx::calibrate {

std::vector<MeasuredCrashTest> readMeasuredCrashTests(const std::vector<std::string>& dirs, const std::string& scenario_dir,
                                            const std::string& model_file) {
    std::vector<MeasuredCrashTest> out;
    std::set<std::string> names;
    for (const std::string& dir : dirs) {
        const fs::path p(dir);
        const std::string name = p.filename().empty() ? p.parent_path().filename().string() : p.filename().string();
        if (!names.insert(name).second) throw Error("--measurements: test '" + name + "' given twice");
        const std::string sc_file = scenario_dir + "/" + name + ".json";
        if (!fs::exists(sc_file))
            throw Error("--measurements " + dir + ": no scenario " + sc_file + " for test '" + name +
                        "' (name the folder after its scenario, or pass --scenarios DIR)");
        Scenario sc = readScenarioFile(sc_file);
        sc.model_file = model_file;
        out.push_back({sc, compare::readMeasurementSet(dir)});
    }
    return out;
}

}  // namespace thorlx::calibrate
