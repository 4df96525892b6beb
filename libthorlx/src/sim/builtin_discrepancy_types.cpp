// What the diagnosis adds to a model when the base one misses something
// (docs/diagnose.md, "Families"), as element types: each is the base model bit
// for bit at zero strength. Most are not forces: they act through the other
// hooks of an ElementType (the set-up, a link's mass, the root's mobility, a
// reading), each at its stage of building the leg.

#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "sim/element_types.h"
#include "sim/sensor_dynamics.h"
#include "thorlx/forces/ankle_soft_stop.h"
#include "thorlx/forces/joint_spring.h"
#include "thorlx/forces/learned_joint_law.h"
#include "thorlx/forces/soft_stop_deviation.h"
#include "thorlx/leg.h"

namespace thorlx::sim {

using namespace SimTK;

namespace {

/// The SI dimension (as model files write it) of a leg quantity, read from its name:
/// load-cell Fx..Mz, accelerometer Ax..Az, joint angles, rates and displacements, the
/// impactor's readings, moments, forces, cable stretch and energies; "" where the name
/// does not say (an element's own quantity of another kind).
std::string quantityDimension(const std::string& q) {
    if (q.rfind("energy.", 0) == 0) return "J";
    const std::string leaf = q.substr(q.rfind('.') + 1);
    if (leaf.size() == 2 && leaf[1] >= 'x' && leaf[1] <= 'z') {
        if (leaf[0] == 'F') return "N";
        if (leaf[0] == 'M') return "N*m";
        if (leaf[0] == 'A') return "m/s^2";
    }
    static const std::map<std::string, std::string> by_leaf = {
        {"angle", "rad"}, {"angular_velocity", "rad/s"}, {"displacement", "m"}, {"velocity", "m/s"},
        {"acceleration", "m/s^2"}, {"moment", "N*m"}, {"moment_from_lower_load_cell", "N*m"}, {"force", "N"},
        {"tension", "N"}, {"stretch", "m"}, {"stretch_rate", "m/s"}};
    auto it = by_leaf.find(leaf);
    return it == by_leaf.end() ? "" : it->second;
}

std::string refOf(const ElementContext& c, const std::string& attribute) {
    auto it = c.element().refs.find(attribute);
    return it == c.element().refs.end() ? "" : it->second;
}

/// A parameter in the unit of the quantity it acts on (@p dimension); where that is not
/// known from the quantity's name, any dimension, as written.
ElementParameterSpec inQuantityUnit(const ElementContext& c, const std::string& name, const std::string& dimension) {
    if (!dimension.empty()) return {name, dimension};
    auto it = c.element().params.find(name);
    return {name, it != c.element().params.end() ? it->second.dimension : "1"};
}

/// The dimension of a reading's pick-up of another: quantity's unit per source's unit
/// ("" where one is unknown or the ratio is not one a model file writes).
std::string perDimension(const std::string& x, const std::string& y) {
    if (x.empty() || y.empty()) return "";
    if (x == y) return "1";
    if (x == "N*m" && y == "N") return "m";
    if (x == "N" && y == "N*m") return "1/m";
    return "";
}

ElementType sensorCalibration() {
    ElementType t;
    t.type = "sensor_calibration";
    t.description = "an instrument's offset and gain error: reading = (1 + gain_error) x + offset";
    t.attributes = {"quantity"};
    t.parameters_of = [](const ElementContext& c) -> std::vector<ElementParameterSpec> {
        return {inQuantityUnit(c, "offset", quantityDimension(refOf(c, "quantity"))), {"gain_error", "1"}};
    };
    t.sensor_law = [](const ElementContext& c) {
        SensorLaw law;
        law.gain = 1 + c.parameter("gain_error", -0.5, 0.5);
        law.offset = c.parameter("offset");
        return law;
    };
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        c.parameter("gain_error", -0.5, 0.5);
        c.parameter("offset");
        return nullptr;
    };
    return t;
}

ElementType sensorCrossTalk() {
    ElementType t;
    t.type = "sensor_cross_talk";
    t.description = "part of another reading of the same transducer picked up: reading = x + coefficient y";
    t.attributes = {"quantity", "source"};
    t.parameters_of = [](const ElementContext& c) -> std::vector<ElementParameterSpec> {
        // A reading that picks itself up is refused by its law, by that name, not by its unit.
        const std::string q = refOf(c, "quantity"), src = refOf(c, "source");
        return {inQuantityUnit(c, "coefficient", q == src ? "" : perDimension(quantityDimension(q), quantityDimension(src)))};
    };
    t.sensor_law = [](const ElementContext& c) {
        if (c.element().ref("quantity") == c.element().ref("source"))
            c.fail("a reading cannot pick itself up (quantity and source are both '" + c.element().ref("source") + "')");
        SensorLaw law;
        law.source = c.element().ref("source");
        law.cross_talk = c.parameter("coefficient");
        return law;
    };
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        c.parameter("coefficient");
        return nullptr;
    };
    return t;
}

ElementType sensorDynamics() {
    ElementType t;
    t.type = "sensor_dynamics";
    t.description = "an instrument's own dynamics, on one quantity or on every quantity of a transducer (quantity=\"foot_accelerometer\"): "
                    "a pure lag, then a first-order low-pass (sim/sensor_dynamics.h)";
    t.parameters = {{"lag", "s"}, {"time_constant", "s"}};
    t.attributes = {"quantity"};
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        c.parameter("lag", 0, 0.1);
        c.parameter("time_constant", 0, 0.1);
        return nullptr;
    };
    t.reading = [](const ElementContext& c, double dt) -> ReadingFilter {
        const double lag = c.parameter("lag", 0, 0.1), tc = c.parameter("time_constant", 0, 0.1);
        if (lag == 0 && tc == 0) return {};  // zero strength: the reading itself
        auto d = std::make_shared<SensorDynamics>(lag, tc, dt);
        return [d](double, double x) { return d->next(x); };
    };
    return t;
}

ElementType softStopDeviation() {
    ElementType t;
    t.type = "soft_stop_deviation";
    t.description = "an ankle stop's curve as built: free play, a shift, and each side's scale (forces/soft_stop_deviation.h)";
    t.parameters = {{"free_play", "rad"}, {"shift", "rad"}, {"positive_scale_error", "1"}, {"negative_scale_error", "1"}};
    t.attributes = {"stop"};
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        const ForceElementDescription& fe = c.element();
        SoftStopDeviation::Parameters p{c.parameter("free_play", 0, 1), c.parameter("shift", -1, 1),
                                        c.parameter("positive_scale_error", -0.99), c.parameter("negative_scale_error", -0.99)};
        const ForceElementDescription* stop = c.model().findForce(fe.ref("stop"));
        if (!stop || stop->type != "ankle_soft_stop")
            c.fail("attribute 'stop': '" + fe.ref("stop") + "' is not an ankle_soft_stop of this model");
        if (stop->line > fe.line && fe.line > 0)
            c.fail("attribute 'stop': the stop '" + stop->name + "' must be written before the deviation that changes it");
        const auto* built = dynamic_cast<const AnkleSoftStop*>(c.builtElement(stop->name));
        if (!built || p.isZero()) return nullptr;  // the stop is locked or switched off, or zero strength
        return new SoftStopDeviation(fe.name, *built, p);
    };
    return t;
}

/// The unit axis an element's attribute "axis" names (x, y or z); fails naming what it is for.
Vec3 namedAxis(const ElementContext& c, const char* what) {
    const std::string& axis = c.element().ref("axis");
    if (axis != "x" && axis != "y" && axis != "z")
        c.fail("attribute 'axis' must be x, y or z (" + std::string(what) + "), got '" + axis + "'");
    return axis == "x" ? Vec3(1, 0, 0) : axis == "y" ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
}

ElementType mountCompliance() {
    ElementType t;
    t.type = "mount_compliance";
    t.description = "a compliant knee fixture: the knee slides along one Ground axis on a spring-damper";
    t.parameters = {{"compliance", "m/N"}, {"damping_ratio", "1"}};
    t.attributes = {"axis"};
    t.root_axis = [](const ElementContext& c) -> Vec3 {
        if (c.parameter("compliance", 0) == 0) return Vec3(0);  // zero strength: the weld
        return namedAxis(c, "the Ground axis the fixture gives along");
    };
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        const double compliance = c.parameter("compliance", 0), zeta = c.parameter("damping_ratio", 0, 10);
        if (compliance == 0) return nullptr;
        const double k = 1 / compliance;  // the damping as a ratio of the leg's critical on the fixture
        JointSpring::Parameters p{k, 2 * zeta * std::sqrt(k * c.legMass())};
        return new JointSpring(c.element().name, c.rootBody(), p, c.options());
    };
    return t;
}

// The leg's moment of inertia about a Ground axis through the knee mount (the root
// link's origin), the links at q = 0 as the model file draws them: what a rotational
// fixture's damping ratio is a ratio of.
double inertiaAboutMount(const ModelDescription& m, const Vec3& axis) {
    std::map<std::string, Transform> X;  // link frame in the root link's frame
    for (const LinkDescription& l : m.links) {
        bool child = false;
        for (const JointDescription& j : m.joints) child = child || j.child == l.name;
        if (!child) X[l.name] = Transform();
    }
    for (bool grew = true; grew;) {
        grew = false;
        for (const JointDescription& j : m.joints)
            if (X.count(j.parent) && !X.count(j.child)) {
                X[j.child] = X[j.parent] * j.X_PJ;
                grew = true;
            }
    }
    double I = 0;
    for (const LinkDescription& l : m.links) {
        if (!X.count(l.name) || !(l.mass > 0)) continue;
        const Transform& T = X[l.name];
        const Vec3 r = T * l.com;
        const Mat33 Ic = T.R().asMat33() * l.inertia * ~T.R().asMat33();
        I += ~axis * (Ic * axis) + l.mass * (r.normSqr() - square(~axis * r));
    }
    return I;
}

// A knee fixture that gives in rotation: the knee clevis turns about one Ground axis
// through the mount's origin on a torsion spring, moment -q / compliance - c dq/dt, the
// damping a ratio of the critical for the leg's inertia about that axis (as drawn).
ElementType mountPivotCompliance() {
    ElementType t;
    t.type = "mount_pivot_compliance";
    t.description = "a knee fixture compliant in rotation: the knee turns about one Ground axis through the mount on a "
                    "torsion spring-damper";
    t.parameters = {{"compliance", "rad/(N*m)"}, {"damping_ratio", "1"}};
    t.attributes = {"axis"};
    auto axisOf = [](const ElementContext& c) { return namedAxis(c, "the Ground axis the fixture turns about"); };
    t.root_pivot = [axisOf](const ElementContext& c) -> Vec3 {
        if (c.parameter("compliance", 0, 1) == 0) return Vec3(0);  // zero strength: the weld
        return axisOf(c);
    };
    t.build = [axisOf](const ElementBuildContext& c) -> ForceElement* {
        const double compliance = c.parameter("compliance", 0, 1), zeta = c.parameter("damping_ratio", 0, 10);
        if (compliance == 0) return nullptr;
        const double k = 1 / compliance, I = inertiaAboutMount(c.model(), axisOf(c));
        JointSpring::Parameters p{k, 2 * zeta * std::sqrt(k * I)};
        return new JointSpring(c.element().name, c.rootBody(), p, c.options());
    };
    return t;
}

// A part of a link that rings (a loose mass, a bracket on a flexible arm): a share of the
// link's mass on a slider of its own through the link's centre of mass along one of the
// link's axes, held by a spring-damper tuned to a frequency: k = m (2 pi f)^2,
// c = 2 zeta m (2 pi f), m that share's mass (the link keeps the rest, so the leg weighs
// as filed). Stored k x^2 / 2, dissipated c (dx/dt)^2. mass_fraction 0: no body, the link
// as filed, bit for bit.
ElementType attachedOscillator() {
    ElementType t;
    t.type = "attached_oscillator";
    t.description = "a share of a link's mass on a spring-damper of its own along one of the link's axes (a ringing part)";
    t.parameters = {{"mass_fraction", "1"}, {"frequency", "1/s"}, {"damping_ratio", "1"}};
    t.attributes = {"link", "axis"};
    auto axisOf = [](const ElementContext& c) { return namedAxis(c, "the link's axis the part moves along"); };
    t.attached_body = [axisOf](const ElementContext& c) {
        AttachedBody a;
        a.link = c.element().ref("link");
        a.mass_fraction = c.parameter("mass_fraction", 0, 0.9);
        if (a.mass_fraction > 0) a.axis = axisOf(c);
        return a;
    };
    t.build = [axisOf](const ElementBuildContext& c) -> ForceElement* {
        const double fraction = c.parameter("mass_fraction", 0, 0.9), f = c.parameter("frequency", 1, 1e5),
                     zeta = c.parameter("damping_ratio", 0, 10);
        axisOf(c);
        if (!c.model().findLink(c.element().ref("link")))
            c.fail("attribute 'link': no link '" + c.element().ref("link") + "' in this model");
        const MobilizedBody* part = c.attachedBody();
        if (fraction == 0 || !part) return nullptr;
        const double m = part->getBody().getDefaultRigidBodyMassProperties().getMass(), w = 2 * Pi * f;
        JointSpring::Parameters p{m * w * w, 2 * zeta * m * w};
        return new JointSpring(c.element().name, *part, p, c.options());
    };
    return t;
}

ElementType linkMassError() {
    ElementType t;
    t.type = "link_mass_error";
    t.description = "a link's mass and inertia scaled by 1 + scale_error";
    t.parameters = {{"scale_error", "1"}};
    t.attributes = {"link"};
    t.mass_scale = [](const ElementContext& c, const std::string& link) {
        return c.element().ref("link") == link ? 1 + c.parameter("scale_error", -0.95, 10) : 1.0;
    };
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        c.parameter("scale_error", -0.95, 10);
        if (!c.model().findLink(c.element().ref("link")))
            c.fail("attribute 'link': no link '" + c.element().ref("link") + "' in this model");
        return nullptr;
    };
    return t;
}

// A mass added at a link's centre of mass (instrumentation, a glued block, a part that
// weighs more than drawn with its shape as drawn): the mass scaled, the inertia about
// the centre of mass as filed. link_mass_error is the other form (a density error).
ElementType linkPointMass() {
    ElementType t;
    t.type = "link_point_mass";
    t.description = "a mass of mass_fraction times a link's mass added at its centre of mass (central inertia unchanged)";
    t.parameters = {{"mass_fraction", "1"}};
    t.attributes = {"link"};
    t.mass_scale = [](const ElementContext& c, const std::string& link) {
        return c.element().ref("link") == link ? 1 + c.parameter("mass_fraction", -0.95, 10) : 1.0;
    };
    t.inertia_scale = [](const ElementContext&, const std::string&) { return 1.0; };
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        c.parameter("mass_fraction", -0.95, 10);
        if (!c.model().findLink(c.element().ref("link")))
            c.fail("attribute 'link': no link '" + c.element().ref("link") + "' in this model");
        return nullptr;
    };
    return t;
}

ElementType contactDeviation() {
    ElementType t;
    t.type = "contact_deviation";
    t.description = "a pad contact's law as built: stiffness scaled by 1 + stiffness_scale_error, damping + damping_error";
    t.parameters = {{"stiffness_scale_error", "1"}, {"damping_error", "s/m"}};
    t.attributes = {"contact"};
    t.build = [](const ElementBuildContext& c) -> ForceElement* {  // the pad_contact applies it where it is built
        c.parameter("stiffness_scale_error", -0.95, 10);
        c.parameter("damping_error", -10, 10);
        const ForceElementDescription* pad = c.model().findForce(c.element().ref("contact"));
        if (!pad || pad->type != "pad_contact")
            c.fail("attribute 'contact': '" + c.element().ref("contact") + "' is not a pad_contact of this model");
        return nullptr;
    };
    return t;
}

ElementType contactStiffening() {
    ElementType t;
    t.type = "contact_stiffening";
    t.description = "a pad contact stiffening with its compression: the elastic force k d^1.5 (1 + stiffening "
                    "(d / reference_penetration)^power) (thorlx/forces/pad_contact.h)";
    t.parameters = {{"stiffening", "1"}, {"reference_penetration", "m"}, {"power", "1"}};
    t.attributes = {"contact"};
    t.build = [](const ElementBuildContext& c) -> ForceElement* {  // the pad_contact applies it where it is built
        c.parameter("stiffening", 0, 100);
        c.parameter("reference_penetration", 1e-5, 0.1);
        c.parameter("power", 0.25, 6);
        const ForceElementDescription* pad = c.model().findForce(c.element().ref("contact"));
        if (!pad || pad->type != "pad_contact")
            c.fail("attribute 'contact': '" + c.element().ref("contact") + "' is not a pad_contact of this model");
        return nullptr;
    };
    return t;
}

ElementType impactorDeviation() {
    ElementType t;
    t.type = "impactor_deviation";
    t.description = "the impactor as it was, not as the scenario says: mass, speed and aim errors";
    t.parameters = {{"mass_error", "kg"}, {"speed_error", "m/s"}, {"aim_offset_x", "m"}, {"aim_offset_y", "m"}};
    t.set_up = [](const ElementContext& c, LegConfiguration& config) {
        const double dx = c.parameter("aim_offset_x", -0.1, 0.1), dy = c.parameter("aim_offset_y", -0.1, 0.1);
        if (!config.impactor) {
            c.parameter("mass_error");
            c.parameter("speed_error");
            return;
        }
        ImpactorSpec& sp = *config.impactor;
        sp.mass += c.parameter("mass_error", -0.9 * sp.mass, 100);  // at least a tenth of the mass remains
        sp.speed += c.parameter("speed_error", -sp.speed, 100);     // the impactor still moves toward the leg
        sp.aim_offset += Vec3(dx, dy, 0);
    };
    return t;
}

// The two axes perpendicular to a joint's axis the tilts turn about: e1 the coordinate
// axis of the joint frame least aligned with it (the first of a tie), made perpendicular;
// e2 = axis x e1. (A y axis: e1 = x, e2 = -z; an x axis: e1 = y, e2 = z.)
void tiltAxes(const UnitVec3& axis, UnitVec3& e1, UnitVec3& e2) {
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (std::abs(axis[i]) < std::abs(axis[k])) k = i;
    Vec3 ref(0);
    ref[k] = 1;
    e1 = UnitVec3(ref - (~ref * Vec3(axis)) * Vec3(axis));
    e2 = UnitVec3(Vec3(axis) % Vec3(e1));
}

ElementType jointAxisTilt() {
    ElementType t;
    t.type = "joint_axis_tilt";
    t.description = "a moving joint's axis as built: turned by tilt_a about e1, then tilt_b about e2, the two axes "
                    "perpendicular to it in the joint frame (e1: the frame's coordinate axis least aligned with the axis, "
                    "made perpendicular; e2 = axis x e1)";
    t.parameters = {{"tilt_a", "rad"}, {"tilt_b", "rad"}};
    t.attributes = {"joint"};
    t.joint_axis = [](const ElementContext& c, const JointDescription& j) -> Rotation {
        if (c.element().ref("joint") != j.name) return Rotation();
        const double a = c.parameter("tilt_a", -0.5, 0.5), b = c.parameter("tilt_b", -0.5, 0.5);
        if (a == 0 && b == 0) return Rotation();  // zero strength: the axis as drawn
        UnitVec3 e1, e2;
        tiltAxes(j.axis, e1, e2);
        return Rotation(a, e1) * Rotation(b, e2);
    };
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        c.parameter("tilt_a", -0.5, 0.5);
        c.parameter("tilt_b", -0.5, 0.5);
        const JointDescription* j = c.model().findJoint(c.element().ref("joint"));
        if (!j || j->type == JointType::Fixed)
            c.fail("attribute 'joint': '" + c.element().ref("joint") + "' is not a revolute or prismatic joint of this model");
        return nullptr;
    };
    return t;
}

// The same set-up error as a fraction of each test's own value: a scale that was
// read wrong, a launcher that overshoots by a proportion, the same in every test
// whatever its impactor mass or speed (where impactor_deviation's kg and m/s would
// need one value per test).
ElementType impactorScaleError() {
    ElementType t;
    t.type = "impactor_scale_error";
    t.description = "the impactor as it was, as fractions of the scenario's values: mass x (1 + mass_fraction), "
                    "speed x (1 + speed_fraction)";
    t.parameters = {{"mass_fraction", "1"}, {"speed_fraction", "1"}};
    t.set_up = [](const ElementContext& c, LegConfiguration& config) {
        const double fm = c.parameter("mass_fraction", -0.9, 10), fv = c.parameter("speed_fraction", -0.9, 10);
        if (!config.impactor) return;
        config.impactor->mass *= 1 + fm;  // at least a tenth of the mass and the speed remain
        config.impactor->speed *= 1 + fv;
    };
    return t;
}

}  // namespace

const std::vector<LearnedLawTerm>& learnedJointLawTerms() {
    // name, the element's field, feature (as the locator names it), revolute and prismatic unit, range (revolute; prismatic),
    // dissipative (its coefficient >= 0).
    static const std::vector<LearnedLawTerm> terms = {
        {"offset", &LearnedJointLaw::Parameters::offset, "1", "N*m", "N", -100, 100, -1e4, 1e4, false},
        {"k1", &LearnedJointLaw::Parameters::k1, "q", "N*m/rad", "N/m", -1e4, 1e4, -1e8, 1e8, false},
        {"k2", &LearnedJointLaw::Parameters::k2, "q|q|", "N*m/rad^2", "N/m^2", -1e5, 1e5, -1e11, 1e11, false},
        {"k3", &LearnedJointLaw::Parameters::k3, "q^3", "N*m/rad^3", "N/m^3", -1e6, 1e6, -1e14, 1e14, false},
        {"c1", &LearnedJointLaw::Parameters::c1, "dq/dt", "N*m*s/rad", "N*s/m", 0, 100, 0, 1e5, true},
        {"c2", &LearnedJointLaw::Parameters::c2, "dq/dt|dq/dt|", "N*m*s^2/rad^2", "N*s^2/m^2", 0, 1e3, 0, 1e5, true},
        {"c3", &LearnedJointLaw::Parameters::c3, "|q| dq/dt", "N*m*s/rad^2", "N*s/m^2", 0, 1e4, 0, 1e8, true},
        {"coulomb", &LearnedJointLaw::Parameters::coulomb, "sign(dq/dt)", "N*m", "N", 0, 100, 0, 1e4, true},
    };
    return terms;
}

bool learnedLawFeatureDissipates(const std::string& feature) {
    for (const LearnedLawTerm& term : learnedJointLawTerms())
        if (feature == term.feature) return term.dissipative;
    return false;
}

namespace {

ElementType learnedJointLaw() {
    ElementType t;
    t.type = "learned_joint_law";
    t.description = "a generalized force on a joint learned from the residual: scale x (offset - (k1 q + k2 q|q| + k3 q^3 + c1 u + "
                    "c2 u|u| + c3 |q| u + coulomb tanh(u / slip_velocity))) (forces/learned_joint_law.h)";
    t.attributes = {"joint"};
    t.parameters_of = [](const ElementContext& c) -> std::vector<ElementParameterSpec> {
        const bool rev = revoluteJoint(c);
        std::vector<ElementParameterSpec> out{{"scale", "1"}};
        for (const LearnedLawTerm& term : learnedJointLawTerms()) out.push_back({term.name, rev ? term.revolute_unit : term.prismatic_unit});
        out.push_back({"slip_velocity", rev ? "rad/s" : "m/s"});
        return out;
    };
    t.build = [](const ElementBuildContext& c) -> ForceElement* {
        const bool rev = c.joint("joint").type == JointType::Revolute;
        const double scale = c.parameter("scale", 0, 10);  // >= 0: the dissipative terms stay dissipative
        LearnedJointLaw::Parameters p;
        for (const LearnedLawTerm& term : learnedJointLawTerms())
            p.*term.field = scale * (rev ? c.parameter(term.name, term.revolute_low, term.revolute_high)
                                         : c.parameter(term.name, term.prismatic_low, term.prismatic_high));
        p.slip_velocity = c.parameter("slip_velocity", rev ? 1e-4 : 1e-6, rev ? 10 : 1);
        const MobilizedBody* body = c.jointBody("joint");
        if (!body || p.isZero()) return nullptr;  // zero strength (or a locked joint): no element
        return new LearnedJointLaw(c.element().name, *body, p, c.options());
    };
    return t;
}

}  // namespace

void addDiscrepancyTypes(ElementTypeRegistry& registry) {
    registry.add(sensorCalibration());
    registry.add(sensorCrossTalk());
    registry.add(sensorDynamics());
    registry.add(softStopDeviation());
    registry.add(mountCompliance());
    registry.add(mountPivotCompliance());
    registry.add(linkMassError());
    registry.add(linkPointMass());
    registry.add(attachedOscillator());
    registry.add(contactDeviation());
    registry.add(contactStiffening());
    registry.add(impactorDeviation());
    registry.add(impactorScaleError());
    registry.add(jointAxisTilt());
    registry.add(learnedJointLaw());
}

}  // namespace thorlx::sim
