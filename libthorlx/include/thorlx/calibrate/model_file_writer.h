#pragma once
/// @file model_file_writer.h
/// Writes a copy of a model file with some parameters changed, touching only
/// the value and source attributes of those parameters' elements: the rest of
/// the file (comments, order, formatting) stays byte for byte, so a diff shows
/// exactly what a calibration changed.

#include <map>
#include <string>
#include <vector>

#include "thorlx/model_description.h"

namespace thorlx::calibrate {

struct ParameterUpdate {
    double value_si = 0;   ///< new value, SI (written back in the file's own unit)
    std::string source;    ///< new provenance, e.g. "fitted to ball1, ball2 (lower tibia Fz, ...)"
};

/// Reads `in_file`, applies the updates (keyed by parameter path) and writes
/// `out_file` atomically. Throws thorlx::Error naming the path when a parameter
/// is not in the file (nor in `additions`).
///
/// `additions`: force elements to append (before </robot>), each as a
/// <thorlx:force> entry with its parameters in SI and their sources, e.g. the
/// generic families a diagnosis accepted; an update whose path names one of
/// their parameters sets its value there. The file's own lines still change
/// only in values and sources.
void writeModelFileWithUpdates(const std::string& in_file, const std::map<std::string, ParameterUpdate>& updates,
                               const std::string& out_file,
                               const std::vector<ForceElementDescription>& additions = {});

/// One force element as a model-file entry (a <thorlx:force> block, SI values).
std::string forceElementXml(const ForceElementDescription& fe, const std::string& indent = "  ");

}  // namespace thorlx::calibrate
