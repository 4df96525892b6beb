#include "sim/element_types.h"

#include "sim/effect_plugin_loader.h"

namespace thorlx::sim {

const ElementTypeRegistry& builtinElementTypes() {
    static const ElementTypeRegistry registry = [] {
        ElementTypeRegistry r;
        addMechanicsTypes(r);
        addDiscrepancyTypes(r);
        return r;
    }();
    return registry;
}

std::map<std::string, const ElementType*> elementTypesOf(const ModelDescription& model) {
    std::map<std::string, const ElementType*> types = loadEffectPlugins(model);  // refuses built-in names
    for (const ElementType& t : builtinElementTypes().types()) types[t.type] = &t;
    return types;
}

}  // namespace thorlx::sim
