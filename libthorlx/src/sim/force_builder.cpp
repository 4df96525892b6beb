// Building the force elements a model file describes, through their element
// types alone (built-in or a plugin's: sim/element_types.h). Each type declares
// the exact set of parameters (with their SI dimension), curves and references
// it takes, so a misspelt, missing or mis-dimensioned entry is an error naming
// the element.

#include <map>
#include <string>

#include "sim/checked_element.h"
#include "sim/element_context.h"
#include "sim/element_types.h"
#include "sim/leg_impl.h"
#include "thorlx/error.h"

namespace thorlx {

using namespace SimTK;

void Leg::Impl::resolveElementTypes() {
    const std::map<std::string, const ElementType*> types = sim::elementTypesOf(model);
    for (const ForceElementDescription& fe : model.forces) {
        if (!forceEnabled(fe)) continue;
        sim::LegElementContext context(*this, fe);
        auto it = types.find(fe.type);
        if (it == types.end()) {
            std::string names;
            for (const ElementType& t : sim::builtinElementTypes().types()) names += (names.empty() ? "" : ", ") + t.type;
            for (const auto& kv : types)
                if (!sim::builtinElementTypes().find(kv.first)) names += ", " + kv.first;
            context.fail("unknown force element type (expected " + names +
                         (model.effect_plugins.empty() ? "; or a type of an effect plugin the file names with <thorlx:plugin>)"
                                                : " from the file's plugins)"));
        }
        context.checkDeclaration(*it->second);
        typed_elements.push_back({&fe, it->second});
    }
}

void Leg::Impl::applySetUpHooks() {
    for (const TypedElement& te : typed_elements)
        if (te.type->set_up) {
            sim::LegElementContext context(*this, *te.element);
            context.guarded(*te.type, "set_up", [&] { te.type->set_up(context, config); });
        }
}

void Leg::Impl::buildForces() {
    element_options.dissipation = config.dissipation;
    for (const TypedElement& te : typed_elements) {
        if (!te.type->build) continue;
        sim::LegElementContext context(*this, *te.element);
        ForceElement* e = context.guarded(*te.type, "build", [&] { return te.type->build(context); });
        if (!e) continue;
        // A plugin's element is checked at every evaluation (sim/checked_element.h).
        if (sim::builtinElementTypes().find(te.type->type) != te.type) e = new sim::CheckedElement(e);
        Force::Custom(forces, e);  // Simbody owns the element from here
        elements.push_back(e);
    }
    std::map<std::string, int> applied_count;
    for (const AppliedJointMoment& am : config.applied_moments) {
        auto it = moving_joints.find(am.joint);
        if (it == moving_joints.end() || (!it->second.revolute && !am.inside_joint))
            fail("applied moment: joint '" + am.joint + "' is not a free " + (am.inside_joint ? "" : "revolute ") +
                 "joint of this leg");
        if (am.time.size() < 2 || am.time.size() != am.moment.size())
            fail("applied moment on '" + am.joint + "': needs at least two (time, moment) points of equal count");
        for (std::size_t i = 1; i < am.time.size(); ++i)
            if (!(am.time[i] > am.time[i - 1])) fail("applied moment on '" + am.joint + "': times must increase");
        const MobilizedBody& child = matter.getMobilizedBody(it->second.body);
        const UnitVec3 axis_B(child.getDefaultOutboardFrame().R().z());  // a Pin turns about its M frame's z
        const int nth = applied_count[am.joint + (am.inside_joint ? "/inside" : "")]++;  // names stay unique
        const std::string suffix = nth ? "_" + std::to_string(nth + 1) : "";
        auto* e = am.inside_joint ? new AppliedMoment("applied_force_" + am.joint + suffix, child, am.time, am.moment)
                                  : new AppliedMoment("applied_moment_" + am.joint + suffix, child, axis_B, am.time, am.moment);
        Force::Custom(forces, e);
        applied.push_back(e);
    }
    // Gravity: the scenario's, else the model's catalogue effect (magnitude along
    // +Z, the tibia hanging knee-up as in a seated dummy); none at zero.
    Vec3 g = config.gravity;
    if (g.norm() == 0 && model.globals.count("gravity_magnitude"))
        g = Vec3(0, 0, model.global("gravity_magnitude").value);
    if (g.norm() > 0) Force::Gravity(forces, matter, g);
    gravity = g;

    if (config.host_loads) {  // a host's loads (embedding), zero until it sets them
        auto* h = new HostLoads(matter, forces);
        Force::Custom(forces, h);
        host_loads = h;
    }

    std::vector<const ForceElement*> dissipative(elements.begin(), elements.end());
    auto* l = new sim::EnergyLedger(forces, matter, dissipative, applied, host_loads);
    Force::Custom(forces, l);
    ledger = l;
}

}  // namespace thorlx
