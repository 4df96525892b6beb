#pragma once
/// @file measured_crash_test.h
/// A measured crash test (a lab test of the leg, not a unit test) as the fitting
/// tools take it: a measurement set folder named after its scenario (DIR/<test>/
/// pairs with SCENARIO_DIR/<test>.json), the scenario run with a given model file.

#include <string>
#include <vector>

#include "thorlx/compare/measurement_set.h"
#include "thorlx/scenario.h"

namespace thorlx::calibrate {

struct MeasuredCrashTest {
    Scenario scenario;
    compare::MeasurementSet measurement;
};

/// Reads each folder and its scenario (SCENARIO_DIR/<folder name>.json), with
/// model_file as the scenarios' model. Throws thorlx::Error naming the folder for a
/// test given twice or a scenario that does not exist.
std::vector<MeasuredCrashTest> readMeasuredCrashTests(const std::vector<std::string>& dirs, const std::string& scenario_dir,
                                            const std::string& model_file);

}  // namespace thorlx::calibrate
