#pragma once
/// @file measured_crash_test.h
/// A measured crash test (a lab test of the leg, not a unit test) as the fitting
/// tools take it: a measurement set folder named after its scenario (DIR/<test>/
/// pairs with SCENARIO_DIR/<test>.json), the scenario run with a given model file.
/// Repeats (compare/repeats.h): folders named <test>_<n> when there is no scenario of
/// that name are repeats of <test>; the folders of one test are one measured test, the
/// mean of its repeats.

#include <string>
#include <vector>

#include "thorlx/compare/measurement_set.h"
#include "thorlx/compare/repeats.h"
#include "thorlx/scenario.h"

namespace thorlx::calibrate {

struct MeasuredCrashTest {
    Scenario scenario;
    compare::MeasurementSet measurement;  ///< the set, or the mean of its repeats
    compare::Repeats repeats;              ///< its folders, alignment and scatter
};

/// Reads each folder and its scenario (SCENARIO_DIR/<folder name>.json), with
/// model_file as the scenarios' model; folders of one test (repeats) are read as one.
/// Throws thorlx::Error naming the folder for a folder name given twice or a scenario
/// that does not exist.
std::vector<MeasuredCrashTest> readMeasuredCrashTests(const std::vector<std::string>& dirs, const std::string& scenario_dir,
                                            const std::string& model_file);

}  // namespace thorlx::calibrate
