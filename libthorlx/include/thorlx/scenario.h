#pragma once
/// @file scenario.h
/// A correlation test or certification test as data: which model file, what
/// is changed in it, the impactor or applied load, the duration, the solver
/// and the output rate. Scenario files are JSON (data/scenarios/*.json);
/// docs/scenarios.md lists every field. Nothing about a test lives in code.

#include <string>

#include "thorlx/leg.h"
#include "thorlx/solver_options.h"

namespace thorlx {

struct Scenario {
    std::string file;          ///< the scenario file it was read from
    std::string name;          ///< e.g. "ball1"
    std::string description;
    std::string model_file;    ///< resolved path of the model file
    LegConfiguration leg;      ///< options, locks, positions, impactor, loads (SI)
    double duration = 0.120;   ///< s
    double output_rate = 10000;  ///< Hz
    SolverOptions solver;
};

/// Reads a scenario file. Relative model paths are relative to the scenario
/// file. Throws thorlx::Error naming the file, the field and the problem
/// (unknown fields are errors: a misspelt field must not be silently ignored).
Scenario readScenarioFile(const std::string& path);

/// The scenario file a tool's argument names: the path itself when it is a file,
/// else, for a bare name ("ball1", no '/'), the bundled scenario of that name
/// (<data root>/data/scenarios/NAME.json, channel_table.h dataRoot).
/// @throws thorlx::Error naming the argument and listing the bundled names.
std::string findScenarioFile(const std::string& name_or_path);

}  // namespace thorlx
