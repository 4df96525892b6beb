#pragma once
// The element types a model file may use: the library's own, registered as
// ElementType entries exactly as a plugin's are (thorlx/element_type.h), and
// those of the plugins the file names.

#include <map>
#include <string>
#include <vector>

#include "thorlx/element_type.h"
#include "thorlx/forces/learned_joint_law.h"
#include "thorlx/model_description.h"

namespace thorlx::sim {

/// The mechanics of the seed's model: tibia_compliance_spring, ankle_soft_stop,
/// achilles_cable, pad_contact, tibia_skin, joint_friction, joint_spring
/// (builtin_mechanics_types.cpp).
void addMechanicsTypes(ElementTypeRegistry& registry);

/// What the diagnosis adds to a model: instrument errors, stop and contact
/// deviations, mass errors, the compliant fixture, the set-up's errors
/// (builtin_discrepancy_types.cpp).
void addDiscrepancyTypes(ElementTypeRegistry& registry);

/// Whether the joint the element's attribute `joint` names is revolute (false:
/// prismatic); fails naming the element when it does not exist or is fixed.
bool revoluteJoint(const ElementContext& c);

/// One term of the learned joint law (thorlx/forces/learned_joint_law.h): its
/// parameter, the locator's feature it multiplies, its unit and range on a
/// revolute and on a prismatic joint, and whether it dissipates (>= 0).
struct LearnedLawTerm {
    const char* name;
    double LearnedJointLaw::Parameters::*field;  ///< where the element keeps its coefficient
    const char* feature;
    const char* revolute_unit;
    const char* prismatic_unit;
    double revolute_low, revolute_high, prismatic_low, prismatic_high;
    bool dissipative;
};
const std::vector<LearnedLawTerm>& learnedJointLawTerms();
/// Whether the learned law's feature (the locator's name, e.g. "dq/dt") is a dissipative term.
bool learnedLawFeatureDissipates(const std::string& feature);

/// The library's own types, registered once.
const ElementTypeRegistry& builtinElementTypes();

/// Every type @p model's elements may use, by name: the built-ins and the types
/// of the plugins it names (loaded on first use; errors as loadEffectPlugins).
std::map<std::string, const ElementType*> elementTypesOf(const ModelDescription& model);

}  // namespace thorlx::sim
