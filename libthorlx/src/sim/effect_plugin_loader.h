#pragma once
// Loading the effect plugins a model file names (thorlx/effect_plugin.h).

#include <map>
#include <string>
#include <vector>

#include "thorlx/effect_plugin.h"
#include "thorlx/model_description.h"

namespace thorlx::sim {

/// The types every plugin of @p model registers, by type name. A library is
/// loaded once per process and never unloaded (the elements Simbody owns run
/// its code). Throws an Error naming the model file, the <thorlx:plugin> line
/// and what went wrong (not found: where it looked; not a plugin; another ABI
/// version; a type registered twice or named like a built-in type: sim/element_types.h).
std::map<std::string, const ElementType*> loadEffectPlugins(const ModelDescription& model);

}  // namespace thorlx::sim
