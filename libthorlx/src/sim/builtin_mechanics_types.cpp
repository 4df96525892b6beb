// The seed model's force elements as element types: what each entry of the
// model file takes (parameters with their SI dimension, curves, attributes),
// the ranges its values must keep, and how the element is built. The force
// laws themselves, with units and signs, are in the elements' headers.

#include <cmath>
#include <string>

#include "sim/element_types.h"
#include "thorlx/forces/achilles_cable.h"
#include "thorlx/forces/ankle_soft_stop.h"
#include "thorlx/forces/joint_friction.h"
#include "thorlx/forces/joint_spring.h"
#include "thorlx/forces/pad_contact.h"
#include "thorlx/forces/tibia_compliance_spring.h"
#include "thorlx/forces/tibia_skin.h"
#include "thorlx/leg.h"

namespace thorlx::sim {

using namespace SimTK;

bool revoluteJoint(const ElementContext& c) {
    const std::string& name = c.element().ref("joint");
    const JointDescription* j = c.model().findJoint(name);
    if (!j) c.fail("joint '" + name + "' does not exist");
    if (j->type == JointType::Fixed) c.fail("joint '" + name + "' is fixed: it has no coordinate to act on");
    return j->type == JointType::Revolute;
}

namespace {

/// A stop's or canister's law: non-decreasing, and through (0, 0), its stress-free state.
TabulatedCurve lawCurve(const ElementContext& c, const std::string& name) {
    const CurveTable& table = c.element().curve(name);
    TabulatedCurve t = c.curve(name);
    if (!t.isNonDecreasing())
        c.fail("curve '" + name + "' (line " + std::to_string(table.line) +
               ") is not monotonic: its values must not decrease (a stop resists more as it deforms)");
    if (std::abs(t.value(0)) > 1e-9 * (1 + std::abs(table.y.back())))
        c.fail("curve '" + name + "' (line " + std::to_string(table.line) +
               ") must pass through (0, 0): its zero is the stress-free state");
    return t;
}

/// The joint the attribute names, which must be of `type`; its body or null when locked.
const MobilizedBody* jointOfKind(const ElementBuildContext& c, JointType type) {
    const JointDescription& j = c.joint("joint");
    if (j.type != type)
        c.fail("joint '" + j.name + "' must be " + (type == JointType::Revolute ? "revolute" : "prismatic"));
    return c.jointBody("joint");
}

ElementType tibiaComplianceSpring() {
    ElementType t;
    t.type = "tibia_compliance_spring";
    t.description = "the tibia's viscoelastic compliance on its slider (K0, Kinf, beta)";
    t.parameters = {{"K0", "N/m"}, {"Kinf", "N/m"}, {"beta", "1/s"}};
    t.attributes = {"joint"};
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        const MobilizedBody* slider = jointOfKind(c, JointType::Prismatic);
        TibiaComplianceSpring::Parameters p;
        p.Kinf = c.parameter("Kinf", 0);
        p.K0 = c.parameter("K0", p.Kinf);
        p.beta = c.parameter("beta", 1e-9);
        if (!slider) return nullptr;
        return new TibiaComplianceSpring(c.element().name, c.forces(), *slider, p, c.options());
    };
    return t;
}

ElementType ankleSoftStop() {
    ElementType t;
    t.type = "ankle_soft_stop";
    t.description = "an ankle axis's soft stop: a tabulated moment-angle curve, damping and bottoming";
    t.parameters = {{"damping", "N*m*s/rad"}, {"moment_scale", "1"}, {"angle_scale", "1"},
                    {"bottoming_stiffness", "N*m/rad"}, {"bottoming_angle", "rad"}};
    t.curves = {"moment"};
    t.attributes = {"joint"};
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        const MobilizedBody* pin = jointOfKind(c, JointType::Revolute);
        AnkleSoftStop::Parameters p;
        p.bottoming_stiffness = c.parameter("bottoming_stiffness", 0);
        p.bottoming_angle = c.parameter("bottoming_angle", 0);
        p.moment = lawCurve(c, "moment");
        p.damping = c.parameter("damping", 0);
        p.moment_scale = c.parameter("moment_scale", 1e-6);
        p.angle_scale = c.parameter("angle_scale", 1e-6);
        if (!pin) return nullptr;
        return new AnkleSoftStop(c.element().name, *pin, p, c.options());
    };
    return t;
}

ElementType achillesCable() {
    ElementType t;
    t.type = "achilles_cable";
    t.description = "the Achilles cable from the heel over the pulley to the canister";
    t.parameters = {{"pulley_radius", "m"}, {"wrap_sense", "1"}, {"slack_at_position", "m"}, {"damping", "N*s/m"},
                    {"preload", "N"}, {"take_up_stiffness", "N/m"}, {"force_scale", "1"},
                    {"hysteresis_force", "N"}, {"hysteresis_stiffness", "N/m"},
                    {"capstan_friction", "1"}, {"capstan_slip_velocity", "m/s"}};
    t.curves = {"canister"};
    t.attributes = {"heel_site", "pulley_site", "canister_site"};
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        Transform X_FH, X_TP, X_TQ;
        const MobilizedBody& foot = c.siteBody("heel_site", X_FH);
        const MobilizedBody& tibia = c.siteBody("pulley_site", X_TP);
        const MobilizedBody& tibia2 = c.siteBody("canister_site", X_TQ);
        if (tibia.getMobilizedBodyIndex() != tibia2.getMobilizedBodyIndex())
            c.fail("the pulley and the canister must sit on one rigid body (both on the lower tibia)");
        PulleyPathGeometry g;
        g.center = X_TP.p();
        g.axis = UnitVec3(X_TP.R().y());
        g.radius = c.parameter("pulley_radius", 1e-6);
        // The cable leaves the pulley along a tangent toward the canister: none exists from
        // a pulley that reaches the canister's site (a radius in m written as mm, say).
        if (const double reach = (X_TQ.p() - X_TP.p()).norm(); !(g.radius < reach))
            c.fail("parameter 'pulley_radius' = " + std::to_string(g.radius) + " m is not smaller than the distance from "
                   "the pulley to the canister site (" + std::to_string(reach) + " m): no cable can leave the pulley toward it");
        const double sense = c.parameter("wrap_sense", -1, 1);
        if (sense != 1 && sense != -1) c.fail("parameter 'wrap_sense' must be +1 or -1");
        g.wrap_sense = int(sense);
        AchillesCable::Parameters p;
        p.canister = lawCurve(c, "canister");
        p.damping = c.parameter("damping", 0);
        p.preload = c.parameter("preload", 0);
        p.take_up_stiffness = c.parameter("take_up_stiffness", 1);
        p.force_scale = c.parameter("force_scale", 1e-6);
        p.hysteresis_force = c.parameter("hysteresis_force", 0);
        p.hysteresis_stiffness = c.parameter("hysteresis_stiffness", 1);
        p.capstan_friction = c.parameter("capstan_friction", 0, 2);
        p.capstan_slip_velocity = c.parameter("capstan_slip_velocity", 1e-9);
        p.slack_at_position = c.parameter("slack_at_position");
        return new AchillesCable(c.element().name, c.forces(), foot, X_FH.p(), tibia, g, X_TQ.p(), p, c.options());
    };
    return t;
}

ElementType padContact() {
    ElementType t;
    t.type = "pad_contact";
    t.description = "a padded sphere of the leg against the impactor's flat face (Hunt-Crossley)";
    t.parameters = {{"radius", "m"}, {"stiffness", "N/m^1.5"}, {"damping", "s/m"}, {"friction", "1"},
                    {"slip_velocity", "m/s"}, {"rate_stiffening", "1"}, {"rate_reference_velocity", "m/s"}};
    t.attributes = {"site", "target"};
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        const ForceElementDescription& fe = c.element();
        if (fe.ref("target") != "impactor") c.fail("attribute 'target': the only contact target is 'impactor'");
        PadContact::Parameters p;
        p.radius = c.parameter("radius", 1e-6);
        p.stiffness = c.parameter("stiffness", 0);
        p.damping = c.parameter("damping", 0);
        // Its contact_deviation elements (the diagnosis's families) change the law where it is built.
        for (const ForceElementDescription& d : c.model().forces)
            if (d.type == "contact_deviation" && c.isEnabled(d) && d.refs.count("contact") &&
                d.refs.at("contact") == fe.name && d.params.count("stiffness_scale_error") && d.params.count("damping_error")) {
                p.stiffness *= 1 + d.value("stiffness_scale_error");
                p.damping += d.value("damping_error");
            }
        // Its contact_stiffening element (one at most), checked by its own type.
        for (const ForceElementDescription& d : c.model().forces)
            if (d.type == "contact_stiffening" && c.isEnabled(d) && d.refs.count("contact") && d.refs.at("contact") == fe.name &&
                d.params.count("stiffening") && d.params.count("reference_penetration") && d.params.count("power")) {
                if (p.stiffening != 0 && d.value("stiffening") != 0)
                    c.fail("two contact_stiffening elements act on it (one law of compression per contact)");
                if (d.value("stiffening") == 0) continue;
                p.stiffening = d.value("stiffening");
                p.stiffening_penetration = d.value("reference_penetration");
                p.stiffening_power = d.value("power");
            }
        if (p.damping < 0)
            c.fail("its contact_deviation elements make the damping negative (" + std::to_string(p.damping) + " s/m)");
        p.friction = c.parameter("friction", 0, 5);
        p.slip_velocity = c.parameter("slip_velocity", 1e-9);
        p.rate_stiffening = c.parameter("rate_stiffening", 0);
        p.rate_reference_velocity = c.parameter("rate_reference_velocity", 1e-9);
        Transform X_BS;
        const MobilizedBody& pad = c.siteBody("site", X_BS);
        const MobilizedBody* impactor = c.impactorBody();
        if (!impactor) return nullptr;  // a test without an impactor
        return new PadContact(fe.name, pad, X_BS.p(), *impactor, Vec3(0), UnitVec3(1, 0, 0),
                              c.configuration().impactor->face_diameter / 2, p, c.options());
    };
    return t;
}

ElementType tibiaSkin() {
    ElementType t;
    t.type = "tibia_skin";
    t.description = "the tibia's skin sleeve: a spring-damper between two sites";
    t.parameters = {{"stiffness", "N/m"}, {"damping", "N*s/m"}, {"force_scale", "1"}};
    t.attributes = {"top_site", "bottom_site"};
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        // force_scale scales the whole sleeve (the diagnosis's tibia_skin effect); at 0
        // no element is built, so the fitted-but-unloaded skin is the leg without it.
        const double scale = c.parameter("force_scale", 0);
        TibiaSkin::Parameters p;
        p.stiffness = scale * c.parameter("stiffness", 0);
        p.damping = scale * c.parameter("damping", 0);
        Transform X_A, X_B;
        const MobilizedBody& top = c.siteBody("top_site", X_A);
        const MobilizedBody& bottom = c.siteBody("bottom_site", X_B);
        if (scale == 0) return nullptr;
        return new TibiaSkin(c.element().name, top, X_A.p(), bottom, X_B.p(), p, c.options());
    };
    return t;
}

ElementType jointFriction() {
    ElementType t;
    t.type = "joint_friction";
    t.description = "Coulomb and viscous friction on a revolute or prismatic joint";
    t.attributes = {"joint"};
    t.parameters_of = [](const ElementContext& c) -> std::vector<ElementParameterSpec> {
        const bool rev = revoluteJoint(c);
        return {{"coulomb", rev ? "N*m" : "N"}, {"viscous", rev ? "N*m*s/rad" : "N*s/m"},
                {"slip_velocity", rev ? "rad/s" : "m/s"}};
    };
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        c.joint("joint");
        JointFriction::Parameters p{c.parameter("coulomb", 0), c.parameter("viscous", 0), c.parameter("slip_velocity", 1e-9)};
        const MobilizedBody* body = c.jointBody("joint");
        // At zero strength the element is not built at all: the system, its
        // state vector and so the integrator's steps stay those of the base model.
        if (!body || (p.coulomb == 0 && p.viscous == 0)) return nullptr;
        return new JointFriction(c.element().name, *body, p, c.options());
    };
    return t;
}

ElementType jointSpring() {
    ElementType t;
    t.type = "joint_spring";
    t.description = "a linear spring and damper in parallel with a revolute or prismatic joint";
    t.attributes = {"joint"};
    t.parameters_of = [](const ElementContext& c) -> std::vector<ElementParameterSpec> {
        const bool rev = revoluteJoint(c);
        return {{"stiffness", rev ? "N*m/rad" : "N/m"}, {"damping", rev ? "N*m*s/rad" : "N*s/m"}};
    };
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        c.joint("joint");
        JointSpring::Parameters p{c.parameter("stiffness", 0), c.parameter("damping", 0)};
        const MobilizedBody* body = c.jointBody("joint");
        if (!body || (p.stiffness == 0 && p.damping == 0)) return nullptr;  // zero strength: none (see joint_friction)
        return new JointSpring(c.element().name, *body, p, c.options());
    };
    return t;
}

}  // namespace

void addMechanicsTypes(ElementTypeRegistry& registry) {
    registry.add(tibiaComplianceSpring());
    registry.add(ankleSoftStop());
    registry.add(achillesCable());
    registry.add(padContact());
    registry.add(tibiaSkin());
    registry.add(jointFriction());
    registry.add(jointSpring());
}

}  // namespace thorlx::sim
