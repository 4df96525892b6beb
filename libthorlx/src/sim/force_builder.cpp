// Building the force elements a model file describes. Each type declares the
// exact set of parameters (with their SI dimension) and references it takes, so
// a misspelt, missing or mis-dimensioned entry is an error naming the element.

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/effect_plugin_loader.h"
#include "sim/leg_impl.h"
#include "thorlx/effect_plugin.h"
#include "thorlx/error.h"

namespace thorlx {

using namespace SimTK;

namespace {

using ParamSpec = EffectParameterSpec;

class ElementReader {
public:
    ElementReader(const Leg::Impl& leg, const ForceElementDescription& fe) : leg_(leg), fe_(fe) {}

    [[noreturn]] void fail(const std::string& what) const { leg_.fail(fe_.where() + ": " + what); }

    void expect(const std::vector<ParamSpec>& params, const std::vector<std::string>& curves,
                const std::vector<std::string>& refs) const {
        for (const auto& kv : fe_.params) {
            auto it = std::find_if(params.begin(), params.end(), [&](const ParamSpec& p) { return kv.first == p.name; });
            if (it == params.end())
                fail("unknown parameter '" + kv.first + "' (line " + std::to_string(kv.second.line) +
                     "); expected: " + list(params));
            if (kv.second.dimension != it->dimension)
                fail("parameter '" + kv.first + "' (line " + std::to_string(kv.second.line) + "): unit '" +
                     kv.second.unit + "' is not a unit of " + it->dimension);
        }
        for (const ParamSpec& p : params)
            if (!fe_.params.count(p.name)) fail(std::string("missing parameter '") + p.name + "' [" + p.dimension + "]");
        for (const auto& kv : fe_.curves)
            if (std::find(curves.begin(), curves.end(), kv.first) == curves.end()) fail("unknown curve '" + kv.first + "'");
        for (const std::string& c : curves)
            if (!fe_.curves.count(c)) fail("missing curve '" + c + "'");
        for (const auto& kv : fe_.refs)
            if (std::find(refs.begin(), refs.end(), kv.first) == refs.end()) fail("unknown attribute '" + kv.first + "'");
        for (const std::string& r : refs)
            if (!fe_.refs.count(r)) fail("missing attribute '" + r + "'");
    }

    double get(const std::string& name, double lo = -Infinity, double hi = Infinity) const {
        const Parameter& p = fe_.param(name);
        if (!(p.value >= lo && p.value <= hi)) {
            std::ostringstream os;
            os << "parameter '" << name << "' (line " << p.line << ") = " << p.file_value << " " << p.unit
               << " is outside its valid range [" << lo << ", " << hi << "] (SI)";
            fail(os.str());
        }
        return p.value;
    }

    TabulatedCurve curve(const char* name, bool through_origin) const {
        const CurveTable& c = fe_.curve(name);
        TabulatedCurve t(c.x, c.y);
        if (!t.isNonDecreasing())
            fail("curve '" + std::string(name) + "' (line " + std::to_string(c.line) +
                 ") is not monotonic: its values must not decrease (a stop resists more as it deforms)");
        if (through_origin && std::abs(t.value(0)) > 1e-9 * (1 + std::abs(c.y.back())))
            fail("curve '" + std::string(name) + "' (line " + std::to_string(c.line) +
                 ") must pass through (0, 0): its zero is the stress-free state");
        return t;
    }

    const MovingJoint* joint(JointType type) const {
        const std::string& name = fe_.ref("joint");
        const JointDescription* j = leg_.model.findJoint(name);
        if (!j) fail("joint '" + name + "' does not exist");
        if (j->type != type)
            fail("joint '" + name + "' must be " + (type == JointType::Revolute ? "revolute" : "prismatic"));
        auto it = leg_.moving_joints.find(name);
        return it == leg_.moving_joints.end() ? nullptr : &it->second;  // null: locked in this configuration
    }

    /// A revolute or prismatic joint (named by attribute `attribute`); `type` tells which. Null when locked.
    const MovingJoint* anyJoint(JointType& type, const std::string& attribute = "joint") const {
        const std::string& name = fe_.ref(attribute);
        const JointDescription* j = leg_.model.findJoint(name);
        if (!j) fail("joint '" + name + "' does not exist");
        if (j->type == JointType::Fixed) fail("joint '" + name + "' is fixed: it has no coordinate to act on");
        type = j->type;
        auto it = leg_.moving_joints.find(name);
        return it == leg_.moving_joints.end() ? nullptr : &it->second;
    }

    const MobilizedBody& site(const std::string& ref, Transform& X_BS) const {
        const std::string& name = fe_.ref(ref);
        try {
            return leg_.siteOn(name, X_BS);
        } catch (const Error& e) {
            std::string why = e.what();  // drop the model file's name: fail() puts it in front
            const std::string file = leg_.model.file + ": ";
            if (why.compare(0, file.size(), file) == 0) why.erase(0, file.size());
            fail("attribute '" + ref + "': " + why);
        }
    }

    const Leg::Impl& leg() const { return leg_; }
    const ForceElementDescription& element() const { return fe_; }

private:
    static std::string list(const std::vector<ParamSpec>& ps) {
        std::string s;
        for (const auto& p : ps) s += std::string(s.empty() ? "" : ", ") + p.name;
        return s;
    }
    const Leg::Impl& leg_;
    const ForceElementDescription& fe_;
};

// What a plugin's effect sees while it is built: the checks of ElementReader.
class PluginBuildContext : public EffectBuildContext {
public:
    PluginBuildContext(const ElementReader& r, GeneralForceSubsystem& forces, const SimbodyMatterSubsystem& matter,
                       const ForceElementOptions& o)
        : r_(r), forces_(forces), matter_(matter), o_(o) {}
    const ForceElementDescription& element() const override { return r_.element(); }
    double parameter(const std::string& name, double lo, double hi) const override {
        if (!r_.element().params.count(name)) r_.fail("the plugin asked for parameter '" + name + "', which it did not declare");
        return r_.get(name, lo, hi);
    }
    const MobilizedBody* jointBody(const std::string& attribute) const override {
        JointType type;
        const MovingJoint* j = r_.anyJoint(type, attribute);
        return j ? &matter_.getMobilizedBody(j->body) : nullptr;
    }
    const MobilizedBody& siteBody(const std::string& attribute, Transform& X_BS) const override {
        return r_.site(attribute, X_BS);
    }
    TabulatedCurve curve(const std::string& name) const override {
        if (!r_.element().curves.count(name)) r_.fail("the plugin asked for curve '" + name + "', which it did not declare");
        const CurveTable& c = r_.element().curve(name);
        return TabulatedCurve(c.x, c.y);
    }
    const ModelDescription& model() const override { return r_.leg().model; }
    GeneralForceSubsystem& forces() const override { return forces_; }
    const ForceElementOptions& options() const override { return o_; }
    [[noreturn]] void fail(const std::string& what) const override { r_.fail(what); }

private:
    const ElementReader& r_;
    GeneralForceSubsystem& forces_;
    const SimbodyMatterSubsystem& matter_;
    const ForceElementOptions& o_;
};

}  // namespace

namespace sim {
const std::vector<std::string>& builtinForceElementTypes() {
    static const std::vector<std::string> types = {"tibia_compliance_spring", "ankle_soft_stop", "achilles_cable",
                                                   "pad_contact", "tibia_skin", "joint_friction", "joint_spring",
                                                   "sensor_calibration", "sensor_cross_talk", "sensor_dynamics",
                                                   "soft_stop_deviation", "mount_compliance", "link_mass_error",
                                                   "contact_deviation", "impactor_deviation"};
    return types;
}
}  // namespace sim

void Leg::Impl::buildForces() {
    ForceElementOptions opt;
    opt.dissipation = config.dissipation;
    auto add = [&](ForceElement* e) {
        Force::Custom(forces, e);  // Simbody owns the element from here
        elements.push_back(e);
    };
    const std::map<std::string, const EffectType*> plugin_types = sim::loadEffectPlugins(model);
    for (const ForceElementDescription& fe : model.forces) {
        if (!forceEnabled(fe)) continue;
        ElementReader r(*this, fe);
        if (fe.type == "tibia_compliance_spring") {
            r.expect({{"K0", "N/m"}, {"Kinf", "N/m"}, {"beta", "1/s"}}, {}, {"joint"});
            const MovingJoint* j = r.joint(JointType::Prismatic);
            TibiaComplianceSpring::Parameters p;
            p.Kinf = r.get("Kinf", 0);
            p.K0 = r.get("K0", p.Kinf);
            p.beta = r.get("beta", 1e-9);
            if (j) add(new TibiaComplianceSpring(fe.name, forces, matter.getMobilizedBody(j->body), p, opt));
        } else if (fe.type == "ankle_soft_stop") {
            r.expect({{"damping", "N*m*s/rad"}, {"moment_scale", "1"}, {"angle_scale", "1"},
                      {"bottoming_stiffness", "N*m/rad"}, {"bottoming_angle", "rad"}},
                     {"moment"}, {"joint"});
            const MovingJoint* j = r.joint(JointType::Revolute);
            AnkleSoftStop::Parameters p;
            p.bottoming_stiffness = r.get("bottoming_stiffness", 0);
            p.bottoming_angle = r.get("bottoming_angle", 0);
            p.moment = r.curve("moment", true);
            p.damping = r.get("damping", 0);
            p.moment_scale = r.get("moment_scale", 1e-6);
            p.angle_scale = r.get("angle_scale", 1e-6);
            if (j) add(new AnkleSoftStop(fe.name, matter.getMobilizedBody(j->body), p, opt));
        } else if (fe.type == "achilles_cable") {
            r.expect({{"pulley_radius", "m"}, {"wrap_sense", "1"}, {"slack_at_position", "m"}, {"damping", "N*s/m"},
                      {"preload", "N"}, {"take_up_stiffness", "N/m"}, {"force_scale", "1"},
                      {"hysteresis_force", "N"}, {"hysteresis_stiffness", "N/m"},
                      {"capstan_friction", "1"}, {"capstan_slip_velocity", "m/s"}},
                     {"canister"}, {"heel_site", "pulley_site", "canister_site"});
            Transform X_FH, X_TP, X_TQ;
            const MobilizedBody& foot = r.site("heel_site", X_FH);
            const MobilizedBody& tibia = r.site("pulley_site", X_TP);
            const MobilizedBody& tibia2 = r.site("canister_site", X_TQ);
            if (tibia.getMobilizedBodyIndex() != tibia2.getMobilizedBodyIndex())
                r.fail("the pulley and the canister must sit on one rigid body (both on the lower tibia)");
            PulleyPathGeometry g;
            g.center = X_TP.p();
            g.axis = UnitVec3(X_TP.R().y());
            g.radius = r.get("pulley_radius", 1e-6);
            const double sense = r.get("wrap_sense", -1, 1);
            if (sense != 1 && sense != -1) r.fail("parameter 'wrap_sense' must be +1 or -1");
            g.wrap_sense = int(sense);
            AchillesCable::Parameters p;
            p.canister = r.curve("canister", true);
            p.damping = r.get("damping", 0);
            p.preload = r.get("preload", 0);
            p.take_up_stiffness = r.get("take_up_stiffness", 1);
            p.force_scale = r.get("force_scale", 1e-6);
            p.hysteresis_force = r.get("hysteresis_force", 0);
            p.hysteresis_stiffness = r.get("hysteresis_stiffness", 1);
            p.capstan_friction = r.get("capstan_friction", 0, 2);
            p.capstan_slip_velocity = r.get("capstan_slip_velocity", 1e-9);
            r.get("slack_at_position");
            add(new AchillesCable(fe.name, forces, foot, X_FH.p(), tibia, g, X_TQ.p(), p, opt));
        } else if (fe.type == "pad_contact") {
            r.expect({{"radius", "m"}, {"stiffness", "N/m^1.5"}, {"damping", "s/m"}, {"friction", "1"},
                      {"slip_velocity", "m/s"}, {"rate_stiffening", "1"}, {"rate_reference_velocity", "m/s"}},
                     {}, {"site", "target"});
            if (fe.ref("target") != "impactor") r.fail("attribute 'target': the only contact target is 'impactor'");
            PadContact::Parameters p;
            p.radius = r.get("radius", 1e-6);
            p.stiffness = r.get("stiffness", 0);
            p.damping = r.get("damping", 0);
            for (const ForceElementDescription& d : model.forces)  // contact_deviation elements naming it
                if (d.type == "contact_deviation" && forceEnabled(d) && d.refs.count("contact") && d.refs.at("contact") == fe.name &&
                    d.params.count("stiffness_scale_error") && d.params.count("damping_error")) {
                    p.stiffness *= 1 + d.value("stiffness_scale_error");
                    p.damping += d.value("damping_error");
                }
            if (p.damping < 0) r.fail("its contact_deviation elements make the damping negative (" + std::to_string(p.damping) + " s/m)");
            p.friction = r.get("friction", 0, 5);
            p.slip_velocity = r.get("slip_velocity", 1e-9);
            p.rate_stiffening = r.get("rate_stiffening", 0);
            p.rate_reference_velocity = r.get("rate_reference_velocity", 1e-9);
            Transform X_BS;
            const MobilizedBody& pad = r.site("site", X_BS);
            if (impactor.isValid())
                add(new PadContact(fe.name, pad, X_BS.p(), matter.getMobilizedBody(impactor), Vec3(0), UnitVec3(1, 0, 0),
                                   config.impactor->face_diameter / 2, p, opt));
        } else if (fe.type == "tibia_skin") {
            r.expect({{"stiffness", "N/m"}, {"damping", "N*s/m"}, {"force_scale", "1"}}, {}, {"top_site", "bottom_site"});
            // force_scale scales the whole sleeve (the diagnosis's tibia_skin effect); at 0
            // no element is built, so the fitted-but-unloaded skin is the leg without it.
            const double scale = r.get("force_scale", 0);
            TibiaSkin::Parameters p;
            p.stiffness = scale * r.get("stiffness", 0);
            p.damping = scale * r.get("damping", 0);
            Transform X_A, X_B;
            const MobilizedBody& top = r.site("top_site", X_A);
            const MobilizedBody& bottom = r.site("bottom_site", X_B);
            if (scale != 0) add(new TibiaSkin(fe.name, top, X_A.p(), bottom, X_B.p(), p, opt));
        } else if (fe.type == "joint_friction" || fe.type == "joint_spring") {
            JointType jt;
            const MovingJoint* j = r.anyJoint(jt);
            const bool rev = jt == JointType::Revolute;
            if (fe.type == "joint_friction") {
                r.expect({{"coulomb", rev ? "N*m" : "N"}, {"viscous", rev ? "N*m*s/rad" : "N*s/m"},
                          {"slip_velocity", rev ? "rad/s" : "m/s"}},
                         {}, {"joint"});
                JointFriction::Parameters p{r.get("coulomb", 0), r.get("viscous", 0), r.get("slip_velocity", 1e-9)};
                // At zero strength the element is not built at all: the system, its
                // state vector and so the integrator's steps stay those of the base model.
                if (j && (p.coulomb != 0 || p.viscous != 0))
                    add(new JointFriction(fe.name, matter.getMobilizedBody(j->body), p, opt));
            } else {
                r.expect({{"stiffness", rev ? "N*m/rad" : "N/m"}, {"damping", rev ? "N*m*s/rad" : "N*s/m"}}, {}, {"joint"});
                JointSpring::Parameters p{r.get("stiffness", 0), r.get("damping", 0)};
                if (j && (p.stiffness != 0 || p.damping != 0))  // zero strength: not built (see joint_friction)
                    add(new JointSpring(fe.name, matter.getMobilizedBody(j->body), p, opt));
            }
        } else if (fe.type == "soft_stop_deviation") {
            r.expect({{"free_play", "rad"}, {"shift", "rad"}, {"positive_scale_error", "1"}, {"negative_scale_error", "1"}},
                     {}, {"stop"});
            SoftStopDeviation::Parameters p{r.get("free_play", 0, 1), r.get("shift", -1, 1),
                                            r.get("positive_scale_error", -0.99), r.get("negative_scale_error", -0.99)};
            const ForceElementDescription* stop = model.findForce(fe.ref("stop"));
            if (!stop || stop->type != "ankle_soft_stop")
                r.fail("attribute 'stop': '" + fe.ref("stop") + "' is not an ankle_soft_stop of this model");
            if (stop->line > fe.line && fe.line > 0)
                r.fail("attribute 'stop': the stop '" + stop->name + "' must be written before the deviation that changes it");
            const AnkleSoftStop* built = findElement<AnkleSoftStop>(stop->name);
            if (built && !p.isZero()) add(new SoftStopDeviation(fe.name, *built, p));  // none: locked or switched off
        } else if (fe.type == "mount_compliance") {
            // The mobilizer itself was made in buildBodies (a slider instead of the weld); here its spring.
            r.expect({{"compliance", "m/N"}, {"damping_ratio", "1"}}, {}, {"axis"});
            const double compliance = r.get("compliance", 0), zeta = r.get("damping_ratio", 0, 10);
            if (compliance > 0) {
                const double k = 1 / compliance;
                JointSpring::Parameters p{k, 2 * zeta * std::sqrt(k * leg_mass)};
                add(new JointSpring(fe.name, matter.getMobilizedBody(knee_mount), p, opt));
            }
        } else if (fe.type == "sensor_cross_talk") {
            // Not a force: part of one reading picked up by another channel of the same
            // transducer, applied when the measurements are built (leg_quantities.cpp).
            r.expect({{"coefficient", fe.params.count("coefficient") ? fe.params.at("coefficient").dimension.c_str() : "1"}},
                     {}, {"quantity", "source"});
            r.get("coefficient");
        } else if (fe.type == "sensor_dynamics") {
            // Not a force: the instrument's lag and low-pass, applied as channels are recorded (simulation.cpp).
            r.expect({{"lag", "s"}, {"time_constant", "s"}}, {}, {"quantity"});
            r.get("lag", 0, 0.1);
            r.get("time_constant", 0, 0.1);
        } else if (fe.type == "link_mass_error") {
            // Not a force: the link's mass and inertia scaled by 1 + scale_error (buildBodies).
            r.expect({{"scale_error", "1"}}, {}, {"link"});
            r.get("scale_error", -0.95, 10);
            if (!model.findLink(fe.ref("link"))) r.fail("attribute 'link': no link '" + fe.ref("link") + "' in this model");
        } else if (fe.type == "contact_deviation") {
            // Not a force: changes the named pad_contact's law where it is built.
            r.expect({{"stiffness_scale_error", "1"}, {"damping_error", "s/m"}}, {}, {"contact"});
            r.get("stiffness_scale_error", -0.95, 10);
            r.get("damping_error", -10, 10);
            const ForceElementDescription* c = model.findForce(fe.ref("contact"));
            if (!c || c->type != "pad_contact") r.fail("attribute 'contact': '" + fe.ref("contact") + "' is not a pad_contact of this model");
        } else if (fe.type == "impactor_deviation") {
            // Not a force: the impactor as it was (applied before the leg is built, leg.cpp).
            r.expect({{"mass_error", "kg"}, {"speed_error", "m/s"}, {"aim_offset_x", "m"}, {"aim_offset_y", "m"}}, {}, {});
            if (config.impactor) {  // config.impactor already carries the errors: the scenario's values are these less them
                const double mass = config.impactor->mass - fe.value("mass_error");
                const double speed = config.impactor->speed - fe.value("speed_error");
                r.get("mass_error", -0.9 * mass, 100);  // at least a tenth of the mass remains
                r.get("speed_error", -speed, 100);      // the impactor still moves toward the leg
            }
            r.get("aim_offset_x", -0.1, 0.1);
            r.get("aim_offset_y", -0.1, 0.1);
        } else if (fe.type == "sensor_calibration") {
            // Not a force: an instrument's offset and gain error, applied to its quantity
            // when the leg's measurements are built (leg_quantities.cpp).
            r.expect({{"offset", fe.params.count("offset") ? fe.params.at("offset").dimension.c_str() : "1"},
                      {"gain_error", "1"}},
                     {}, {"quantity"});
            r.get("gain_error", -0.5, 0.5);
        } else if (auto it = plugin_types.find(fe.type); it != plugin_types.end()) {
            const EffectType& t = *it->second;
            r.expect(t.parameters, t.curves, t.attributes);
            PluginBuildContext context(r, forces, matter, opt);
            ForceElement* e = nullptr;
            try {
                e = t.build(context);
            } catch (const Error&) {
                throw;
            } catch (const std::exception& ex) {
                r.fail(std::string("the plugin's effect type '") + t.type + "' failed to build: " + ex.what());
            }
            if (e) add(e);
            if (t.reading) {
                if (std::find(t.attributes.begin(), t.attributes.end(), "quantity") == t.attributes.end())
                    r.fail("the plugin's reading effect '" + t.type + "' must declare the attribute 'quantity'");
                plugin_readings.push_back({fe.ref("quantity"), &fe, &t});
            }
        } else {
            std::string types;
            for (const std::string& t : sim::builtinForceElementTypes()) types += (types.empty() ? "" : ", ") + t;
            for (const auto& kv : plugin_types) types += ", " + kv.first;
            r.fail("unknown force element type (expected " + types +
                   (model.plugins.empty() ? "; or a type of an effect plugin the file names with <thorlx:plugin>)"
                                          : " from the file's plugins)"));
        }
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
