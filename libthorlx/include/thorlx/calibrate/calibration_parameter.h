#pragma once
/// @file calibration_parameter.h
/// A model parameter chosen for fitting: its path in the model file, start
/// value, bounds and scale. The solver sees x = value / scale, so every
/// unknown is of order one (Ceres' numeric step is relative to |x|, and a raw
/// zero would get a meaningless step).

#include <map>
#include <string>
#include <vector>

#include "thorlx/model_description.h"

namespace thorlx::calibrate {

struct CalibrationParameter {
    std::string path;        ///< "element.param" as in the model file
    double start = 0;        ///< SI, the model file's value
    double lower = 0, upper = 0;  ///< SI bounds
    double scale = 1;        ///< SI value of x = 1
    std::string unit;        ///< SI dimension, for reports
};

/// Builds the parameters at `paths` ("element.param", in order) from the model:
/// start = the file's value; bounds from `bounds` (path -> [lower, upper], SI) or,
/// by default, [start/2, 2 start] for a positive start ([2 start, start/2] for a
/// negative one); a zero start has no size to scale by and needs its bounds given
/// (an error otherwise). scale = |start|, or the width of the bounds when start is 0
/// (the fit then sees x = 1 + value / scale, calibrator.h). Throws thorlx::Error for an unknown name
/// (listing the file's parameters), a duplicate, or bounds that exclude the start;
/// the errors begin with `source`, where the names came from (e.g. an option, "--params").
std::vector<CalibrationParameter> makeParameters(const ModelDescription& model, const std::vector<std::string>& paths,
                                                 const std::map<std::string, std::pair<double, double>>& bounds = {},
                                                 const std::string& source = "--params");

}  // namespace thorlx::calibrate
