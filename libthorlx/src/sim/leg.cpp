// Building the leg: model tree -> merged rigid bodies, mobilizers and welds.

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "sim/element_context.h"
#include "sim/leg_impl.h"
#include "thorlx/forces/pad_contact.h"
#include "thorlx/host_knee_mount.h"
#include "thorlx/knee_motion_prescription.h"
#include "thorlx/error.h"

namespace thorlx {

using namespace SimTK;

namespace {

Transform jointMotion(const JointDescription& j, double q) {
    if (j.type == JointType::Revolute) return Transform(Rotation(q, j.axis), Vec3(0));
    if (j.type == JointType::Prismatic) return Transform(Rotation(), q * Vec3(j.axis));
    return Transform();
}

// Parallel-axis shift of a central inertia to the body origin, re-expressed in
// body axes: I_O = R I_c R^T + m (|c|^2 1 - c c^T).
Mat33 inertiaAboutOrigin(const Mat33& Ic_L, double m, const Transform& X_BL, const Vec3& com_L, Vec3& com_B) {
    com_B = X_BL * com_L;
    const Mat33 R = X_BL.R().asMat33();
    const Mat33 Ic_B = R * Ic_L * ~R;
    const Mat33 shift = m * ((~com_B * com_B) * Mat33(1) - com_B * ~com_B);
    return Ic_B + shift;
}

}  // namespace

void Leg::Impl::fail(const std::string& what) const { throw Error(model.file + ": " + what); }

bool Leg::Impl::optionOn(const std::string& name) const {
    const ModelOption* o = model.findOption(name);
    auto it = config.options.find(name);
    return it != config.options.end() ? it->second : (o && o->default_on);
}

bool Leg::Impl::linkPresent(const std::string& link) const {
    for (const ModelOption& o : model.options)
        if (std::count(o.links.begin(), o.links.end(), link) && !optionOn(o.name)) return false;
    return true;
}

bool Leg::Impl::forceEnabled(const ForceElementDescription& fe) const {
    if (!fe.enabled) return false;
    for (const ModelOption& o : model.options)
        if (std::count(o.forces.begin(), o.forces.end(), fe.name) && !optionOn(o.name)) return false;
    return true;
}

const MobilizedBody& Leg::Impl::bodyOf(const std::string& link, Transform* X_BL) const {
    auto it = links.find(link);
    if (it == links.end()) fail("link '" + link + "' is not part of this leg (removed by an option, or misspelt)");
    if (X_BL) *X_BL = it->second.X_BL;
    return matter.getMobilizedBody(it->second.body);
}

const MobilizedBody& Leg::Impl::siteOn(const std::string& name, Transform& X_BS) const {
    const Site& s = model.site(name);
    Transform X_BL;
    const MobilizedBody& b = bodyOf(s.link, &X_BL);
    X_BS = X_BL * Transform(s.R_LS, s.p_LS);
    return b;
}

void Leg::Impl::buildBodies() {
    for (const auto& kv : config.options)
        if (!model.findOption(kv.first)) fail("unknown option '" + kv.first + "' (the model file defines its options with <thorlx:option>)");
    for (const auto& kv : config.locked_joints) {
        const JointDescription* j = model.findJoint(kv.first);
        if (!j) fail("cannot lock joint '" + kv.first + "': no such joint");
        locked_joints[kv.first] = kv.second;
    }
    auto isLoadCell = [&](const std::string& joint) {
        for (const auto& lc : model.load_cells)
            if (lc.joint == joint) return &lc;
        return static_cast<const LoadCellDescription*>(nullptr);
    };
    // A locked load cell ("removed", as in the report's Ball 1) merges like any fixed joint.
    auto mergesIntoParent = [&](const JointDescription& j) {
        if (locked_joints.count(j.name)) return true;
        return j.type == JointType::Fixed && !isLoadCell(j.name);
    };
    // A degree of freedom at the root (an element type's root_axis, e.g. a
    // compliant knee fixture): the knee slides along that Ground axis instead of
    // the weld. One per leg, and only while the knee is mounted on Ground.
    // (root_pivot: the knee turns about that axis through the mount's origin instead.)
    const ForceElementDescription* root_dof = nullptr;
    UnitVec3 root_axis(1, 0, 0);
    bool root_turns = false;
    for (const TypedElement& te : typed_elements)
        for (const bool pivot : {false, true}) {
            const auto& hook = pivot ? te.type->root_pivot : te.type->root_axis;
            if (!hook) continue;
            sim::LegElementContext context(*this, *te.element);
            const Vec3 axis = context.guarded(*te.type, pivot ? "root_pivot" : "root_axis", [&] { return hook(context); });
            if (axis.norm() == 0) continue;  // zero strength: the weld
            if (!std::isfinite(axis.norm())) context.fail("its root axis is not finite");
            if (root_dof)
                context.fail("a second degree of freedom at the root (the first is " + root_dof->where() + "): the knee has one fixture");
            if (config.knee_motion || config.host_knee_mount)
                context.fail("a degree of freedom at the root needs the knee mounted on Ground; this test moves the knee (knee motion or a host's mount)");
            root_axis = UnitVec3(axis);
            root_turns = pivot;
            root_dof = te.element;
        }
    // A moving joint's axis as built: its elements' joint_axis rotations (none: as drawn, bit for bit).
    for (JointDescription& j : model.joints) {
        if (j.type == JointType::Fixed) continue;
        Rotation R;
        bool turned = false;
        for (const TypedElement& te : typed_elements)
            if (te.type->joint_axis) {
                sim::LegElementContext context(*this, *te.element);
                const Rotation r = context.guarded(*te.type, "joint_axis", [&] { return te.type->joint_axis(context, j); });
                if ((r.asMat33() - Mat33(1)).norm() == 0) continue;
                R = R * r;
                turned = true;
            }
        if (turned) j.axis = UnitVec3(R * Vec3(j.axis));
    }
    // A link's mass factor and central inertia factor: the products of its elements'
    // mass_scale hooks (and inertia_scale, where a type sets it; else its mass_scale).
    struct MassScale { double mass = 1, inertia = 1; };
    auto massScale = [&](const std::string& link) {
        MassScale s;
        for (const TypedElement& te : typed_elements)
            if (te.type->mass_scale) {
                sim::LegElementContext context(*this, *te.element);
                const double m = context.guarded(*te.type, "mass_scale", [&] { return te.type->mass_scale(context, link); });
                s.mass *= m;
                s.inertia *= te.type->inertia_scale
                                 ? context.guarded(*te.type, "inertia_scale", [&] { return te.type->inertia_scale(context, link); })
                                 : m;
            }
        if (!(s.mass > 0.05)) fail("link '" + link + "': its mass errors leave " + std::to_string(s.mass) + " of its mass (at least 5 % must remain)");
        if (!(s.inertia > 0.05))
            fail("link '" + link + "': its inertia errors leave " + std::to_string(s.inertia) + " of its inertia (at least 5 % must remain)");
        return s;
    };
    // Parts of links on sliders of their own (attached_body hooks; none: the links as filed).
    struct Attached { const ForceElementDescription* element; AttachedBody body; };
    std::map<std::string, std::vector<Attached>> attached;  // by link
    for (const TypedElement& te : typed_elements) {
        if (!te.type->attached_body) continue;
        sim::LegElementContext context(*this, *te.element);
        AttachedBody a = context.guarded(*te.type, "attached_body", [&] { return te.type->attached_body(context); });
        if (a.mass_fraction == 0) continue;
        if (!(a.mass_fraction > 0 && a.mass_fraction <= 0.9))
            context.fail("its attached body takes " + std::to_string(a.mass_fraction) + " of the link's mass (expected (0, 0.9])");
        const LinkDescription* ld = model.findLink(a.link);
        if (!ld) context.fail("its attached body's link '" + a.link + "' is not a link of this model");
        if (!linkPresent(a.link)) continue;  // a part switched off in this test (the skin): nothing rings there
        if (!(ld->mass > 0)) context.fail("its attached body's link '" + a.link + "' has no mass");
        if (!(a.axis.norm() > 0) || !std::isfinite(a.axis.norm())) context.fail("its attached body's axis is zero or not finite");
        attached[a.link].push_back({te.element, a});
    }
    auto attachedShare = [&](const std::string& link) {
        double f = 0;
        if (attached.count(link))
            for (const Attached& a : attached.at(link)) f += a.body.mass_fraction;
        if (f > 0.9) fail("link '" + link + "': its attached bodies take " + std::to_string(f) + " of its mass (at most 0.9)");
        return f;
    };
    std::map<std::string, std::vector<const JointDescription*>> children;
    for (const auto& j : model.joints) children[j.parent].push_back(&j);

    // Grow each body from its root link over merging joints, accumulating mass
    // properties in the root link's frame; recurse into moving joints and welds.
    struct Pending { const JointDescription* joint; std::string parent_link; };

    std::function<void(const std::string&, const MobilizedBody*, const JointDescription*)> addBody =
        [&](const std::string& root_link, const MobilizedBody* parent, const JointDescription* via) {
            // Collect the links of this body.
            std::vector<std::pair<std::string, Transform>> members{{root_link, Transform()}};
            std::vector<Pending> outgoing;
            for (std::size_t k = 0; k < members.size(); ++k) {
                const auto [link, X_BL] = members[k];
                for (const JointDescription* j : children[link]) {
                    if (!linkPresent(j->child)) continue;
                    if (mergesIntoParent(*j)) {
                        const double q = locked_joints.count(j->name) ? locked_joints[j->name] : 0.0;
                        members.push_back({j->child, X_BL * j->X_PJ * jointMotion(*j, q)});
                    } else {
                        outgoing.push_back({j, link});
                    }
                }
            }
            double m = 0;
            Vec3 mc(0);
            Mat33 I(0);
            for (const auto& [link, X_BL] : members) {
                const LinkDescription* ld = model.findLink(link);
                const MassScale s = massScale(link);  // link_mass_error: alike; link_point_mass: the mass alone
                const double kept = 1 - attachedShare(link);  // the rest moves on its attached bodies
                Vec3 c_B;
                I += inertiaAboutOrigin(s.inertia * ld->inertia, kept * s.mass * ld->mass, X_BL, ld->com, c_B);
                m += kept * s.mass * ld->mass;
                mc += kept * s.mass * ld->mass * c_B;
            }
            const Vec3 com = mc / m;
            const MassProperties mp(m, com, Inertia(I));
            leg_mass += m;
            Body::Rigid body(mp);

            MobilizedBodyIndex index;
            if (!parent && config.host_knee_mount) {
                // A host moves the knee (embedding): six prescribed coordinates, at q = 0 the welded pose.
                MobilizedBody::Bushing mb(matter.updGround(), Transform(), body, Transform());
                auto* motion = new HostKneeMount(matter);
                Motion::Custom(mb, motion);
                host_mount = motion;
                index = mb.getMobilizedBodyIndex();
                knee_mount = index;
            } else if (!parent && config.knee_motion) {
                // The knee rides a prescribed translation (no rotation), e.g. a sled.
                MobilizedBody::Translation mb(matter.updGround(), Transform(), body, Transform());
                Motion::Custom(mb, new KneeMotionPrescription(*config.knee_motion));
                index = mb.getMobilizedBodyIndex();
                knee_mount = index;
            } else if (!parent && root_dof && root_turns) {
                // A rotational degree of freedom at the root: the knee turns about one
                // Ground axis through the mount's origin.
                const Rotation R_GZ(root_axis, ZAxis);  // Pin turns about Z
                MobilizedBody::Pin mb(matter.updGround(), Transform(R_GZ), body, Transform(R_GZ));
                index = mb.getMobilizedBodyIndex();
                knee_mount = index;
            } else if (!parent && root_dof) {
                // A degree of freedom at the root: the knee slides along one Ground axis.
                const Rotation R_GX(root_axis, XAxis);  // Slider moves along X
                MobilizedBody::Slider mb(matter.updGround(), Transform(R_GX), body, Transform(R_GX));
                index = mb.getMobilizedBodyIndex();
                knee_mount = index;
            } else if (!parent) {
                MobilizedBody::Weld mb(matter.updGround(), Transform(), body, Transform());
                index = mb.getMobilizedBodyIndex();
                knee_mount = index;
            } else {
                Transform X_PL;
                const MobilizedBody& pb = bodyOf(via->parent, &X_PL);
                const Transform X_PF = X_PL * via->X_PJ;
                if (via->type == JointType::Fixed) {  // a load cell
                    MobilizedBody::Weld mb(matter.updMobilizedBody(pb.getMobilizedBodyIndex()), X_PF, body, Transform());
                    index = mb.getMobilizedBodyIndex();
                    load_cells.push_back({isLoadCell(via->name)->name, index, pb.getMobilizedBodyIndex(), X_PF});
                } else if (via->type == JointType::Revolute) {
                    const Rotation R_JZ(via->axis, ZAxis);  // Pin turns about Z
                    MobilizedBody::Pin mb(matter.updMobilizedBody(pb.getMobilizedBodyIndex()), X_PF * Transform(R_JZ),
                                          body, Transform(R_JZ));
                    index = mb.getMobilizedBodyIndex();
                    moving_joints[via->name] = {via, index, true};
                } else {
                    const Rotation R_JX(via->axis, XAxis);  // Slider moves along X
                    MobilizedBody::Slider mb(matter.updMobilizedBody(pb.getMobilizedBodyIndex()),
                                             X_PF * Transform(R_JX), body, Transform(R_JX));
                    index = mb.getMobilizedBodyIndex();
                    moving_joints[via->name] = {via, index, false};
                }
            }
            for (const auto& [link, X_BL] : members) links[link] = {index, X_BL};
            // Each attached part: a point mass (a 5 mm sphere's inertia) on a slider through
            // its link's centre of mass, along its axis in the link's frame.
            for (const auto& [link, X_BL] : members) {
                if (!attached.count(link)) continue;
                const LinkDescription* ld = model.findLink(link);
                for (const Attached& a : attached.at(link)) {
                    const double ma = a.body.mass_fraction * massScale(link).mass * ld->mass;
                    const Rotation R_LX(UnitVec3(a.body.axis), XAxis);  // Slider moves along X
                    const Transform X_BF = X_BL * Transform(R_LX, ld->com);
                    Body::Rigid part(MassProperties(ma, Vec3(0), ma * UnitInertia::sphere(0.005)));
                    MobilizedBody::Slider mb(matter.updMobilizedBody(index), X_BF, part, Transform());
                    attached_bodies[a.element->name] = mb.getMobilizedBodyIndex();
                    leg_mass += ma;
                }
            }
            for (const Pending& p : outgoing) addBody(p.joint->child, &matter.getMobilizedBody(index), p.joint);
        };
    addBody(model.root_link, nullptr, nullptr);
}

Transform Leg::Impl::linkInGroundAtZero(const std::string& link) const {
    if (link == model.root_link) return Transform();
    for (const auto& j : model.joints)
        if (j.child == link) {
            auto lock = locked_joints.find(j.name);
            return linkInGroundAtZero(j.parent) * j.X_PJ * jointMotion(j, lock == locked_joints.end() ? 0 : lock->second);
        }
    fail("link '" + link + "' is not connected to the root link '" + model.root_link + "'");
}

void Leg::Impl::buildImpactor() {
    if (!config.impactor) return;
    const ImpactorSpec& sp = *config.impactor;
    if (!(sp.mass > 0)) fail("impactor mass must be positive, got " + std::to_string(sp.mass) + " kg");
    if (!(sp.face_diameter > 0)) fail("impactor face diameter must be positive");
    // A steel cylinder of the face's diameter (its inertia never matters: it translates).
    const double r = sp.face_diameter / 2, len = sp.mass / (7850 * M_PI * r * r);
    const Inertia I = sp.mass * UnitInertia::cylinderAlongX(r, len / 2);
    Body::Rigid body(MassProperties(sp.mass, Vec3(0), I));
    // The guide: a slider whose line passes through the aim point (ankle centre
    // plus offset, in the model's as-built geometry) along the travel direction.
    const Site& centre = model.site("ankle_center");
    const Vec3 aim_G = linkInGroundAtZero(centre.link) * (centre.p_LS + centre.R_LS * sp.aim_offset);
    const Vec3 u = Vec3(sp.direction);
    impactor_line_origin = aim_G - (~aim_G * u) * u;
    const Rotation R_GF(sp.direction, XAxis);
    MobilizedBody::Slider mb(matter.updGround(), Transform(R_GF, impactor_line_origin), body, Transform());
    impactor = mb.getMobilizedBodyIndex();
}

Leg::Leg(ModelDescription model, LegConfiguration config) : impl_(new Impl) {
    Impl& m = *impl_;
    m.model = std::move(model);
    m.config = std::move(config);
    if (m.config.host_knee_mount && m.config.knee_motion)
        m.fail("knee motion: a host's knee mount and a knee motion table exclude each other (choose one)");
    if (const auto& km = m.config.knee_motion) {
        if (km->time.size() < 2 || km->time.size() != km->displacement.size())
            m.fail("knee motion: needs at least two (time, displacement) points of equal count");
        for (std::size_t i = 1; i < km->time.size(); ++i)
            if (!(km->time[i] > km->time[i - 1])) m.fail("knee motion: times must increase strictly");
    }
    for (const ForceElementDescription& fe : m.config.extra_forces) {
        if (m.model.findForce(fe.name)) m.fail("added force element '" + fe.name + "': the model already has one of that name");
        m.model.forces.push_back(fe);
    }
    for (const auto& kv : m.config.parameters) {
        Parameter& p = m.model.parameterByPath(kv.first);
        auto d = m.config.dimensions.find("parameters." + kv.first);
        if (d != m.config.dimensions.end() && d->second != p.dimension)
            m.fail("override of parameter '" + kv.first + "': given in a unit of " + d->second + ", but the parameter (line " +
                   std::to_string(p.line) + ") is in " + p.dimension);
        p.value = kv.second;
        p.source = "override";
    }
    for (const auto& kv : m.config.dimensions) {
        if (kv.first.rfind("joints.", 0) != 0) continue;
        const JointDescription* j = m.model.findJoint(kv.first.substr(7));
        if (!j) continue;  // reported where the joint is used
        const char* want = j->type == JointType::Revolute ? "rad" : j->type == JointType::Prismatic ? "m" : kv.second.c_str();
        if (kv.second != want)
            m.fail("position of joint '" + j->name + "': given in a unit of " + kv.second + ", the joint needs " + want);
    }
    m.resolveElementTypes();
    m.applySetUpHooks();  // the test set-up as it was, not as the scenario says
    m.buildBodies();
    m.buildImpactor();
    m.buildForces();
    m.system.realizeTopology();
    m.positionInitialState();
    m.buildQuantities();
}

Leg::~Leg() = default;

void Leg::Impl::positionInitialState() {
    State s = system.getDefaultState();
    for (const auto& kv : config.joint_positions) {
        auto it = moving_joints.find(kv.first);
        if (it == moving_joints.end()) {
            if (locked_joints.count(kv.first)) continue;  // positioned by its lock
            fail("cannot position joint '" + kv.first + "': not a free revolute or prismatic joint of this leg");
        }
        matter.getMobilizedBody(it->second.body).setOneQ(s, 0, kv.second);
    }
    system.realize(s, Stage::Position);

    // Rest states that follow the positioned leg (the re-routed Achilles cable,
    // Appendix II; the skin sleeve).
    for (ForceElement* e : elements) e->adoptInitialPose(s);

    if (impactor.isValid()) {
        // Place the face initial_gap short of the first pad along the travel line.
        const ImpactorSpec& sp = *config.impactor;
        Transform X_BC;
        const MobilizedBody& ankle_body = siteOn("ankle_center", X_BC);
        const Vec3 aim_G = ankle_body.findFrameTransformInGround(s, X_BC) * sp.aim_offset;
        const Vec3 u = Vec3(sp.direction);
        double reach = Infinity;  // travel from the aim point's plane to first contact
        for (const ForceElement* e : elements)
            if (auto* pad = dynamic_cast<const PadContact*>(e)) {
                const ForceElementDescription& fd = *model.findForce(pad->name());
                Transform X_BS;
                const MobilizedBody& b = siteOn(fd.ref("site"), X_BS);
                const Vec3 c_G = b.findStationLocationInGround(s, X_BS.p());
                const Vec3 lateral = (c_G - aim_G) - (~(c_G - aim_G) * u) * u;
                if (lateral.norm() > sp.face_diameter / 2) continue;
                reach = std::min(reach, ~(c_G - aim_G) * u - fd.value("radius"));
            }
        if (reach == Infinity) fail("the impactor's face (diameter " + std::to_string(sp.face_diameter) +
                                    " m) meets no pad contact along its line: check the aim offset");
        const Vec3 start = aim_G + (reach - sp.initial_gap) * u;
        const MobilizedBody& imp = matter.getMobilizedBody(impactor);
        imp.setOneQ(s, 0, ~(start - impactor_line_origin) * u);
        imp.setOneU(s, 0, sp.speed);
    }
    initial_state = s;
    system.prescribe(initial_state);  // a moving knee: its q and u at t = 0
    system.realize(initial_state, Stage::Velocity);
    initial_energy = system.calcKineticEnergy(initial_state) + system.calcPotentialEnergy(initial_state);
}

// ---- accessors ----------------------------------------------------------------

const MultibodySystem& Leg::getSystem() const { return impl_->system; }
MultibodySystem& Leg::updSystem() { return impl_->system; }
const SimbodyMatterSubsystem& Leg::getMatter() const { return impl_->matter; }
const State& Leg::getInitialState() const { return impl_->initial_state; }
const ModelDescription& Leg::getModel() const { return impl_->model; }
bool Leg::isForceEnabled(const ForceElementDescription& fe) const { return impl_->forceEnabled(fe); }

std::vector<std::pair<std::string, std::function<double(double, double)>>> Leg::makeReadingFilters(double sample_interval) const {
    std::vector<std::pair<std::string, std::function<double(double, double)>>> out;
    for (const Impl::TypedElement& te : impl_->typed_elements) {
        if (!te.type->reading) continue;
        sim::LegElementContext context(*impl_, *te.element);
        // A quantity, or a transducer (the part before the dot): each of its quantities
        // gets a filter of its own (a reading filter keeps the state of one channel).
        const std::string& q = te.element->ref("quantity");
        std::vector<std::string> targets;
        if (impl_->quantityIndex(q) >= 0) targets.push_back(q);
        else
            for (const std::string& n : impl_->quantity_names)
                if (n.size() > q.size() + 1 && n.compare(0, q.size(), q) == 0 && n[q.size()] == '.') targets.push_back(n);
        if (targets.empty() && q.find('.') == std::string::npos)
            context.fail("attribute 'quantity': '" + q + "' is neither a quantity nor a transducer of this model (expected "
                         "<site>.Ax, <load cell>_load_cell.Fz ... or a transducer for all its channels: foot_accelerometer, "
                         "lower_load_cell ...)");
        if (targets.empty()) impl_->checkQuantityName(context, q, "quantity");
        for (const std::string& target : targets) {
            ReadingFilter f = context.guarded(*te.type, "reading", [&] { return te.type->reading(context, sample_interval); });
            if (!f) break;  // zero strength: the readings themselves
            out.push_back({target, std::move(f)});
        }
    }
    return out;
}
const LegConfiguration& Leg::getConfiguration() const { return impl_->config; }
double Leg::calcLegMass() const { return impl_->leg_mass; }
bool Leg::hasLink(const std::string& l) const { return impl_->links.count(l) > 0; }
const MobilizedBody& Leg::getBodyOfLink(const std::string& l, Transform* X_BL) const { return impl_->bodyOf(l, X_BL); }
const MobilizedBody& Leg::getKneeMountBody() const { return impl_->matter.getMobilizedBody(impl_->knee_mount); }
const HostKneeMount* Leg::getHostKneeMount() const { return impl_->host_mount; }
const HostLoads* Leg::getHostLoads() const { return impl_->host_loads; }
const MobilizedBody* Leg::getImpactorBody() const {
    return impl_->impactor.isValid() ? &impl_->matter.getMobilizedBody(impl_->impactor) : nullptr;
}

double Leg::calcKineticEnergy(const State& s) const { return impl_->system.calcKineticEnergy(s); }
double Leg::calcStoredEnergy(const State& s) const { return impl_->system.calcPotentialEnergy(s); }
double Leg::calcDissipatedEnergy(const State& s) const { return impl_->ledger->getTotalDissipatedEnergy(s); }
double Leg::calcExternalWork(const State& s) const { return impl_->ledger->getExternalWork(s); }
void Leg::addExternalWork(State& s, double work) const { impl_->ledger->addExternalWork(s, work); }

std::vector<std::string> Leg::getForceElementNames() const {
    std::vector<std::string> out;
    for (const ForceElement* e : impl_->elements) out.push_back(e->name());
    return out;
}

const ForceElement* Leg::findForceElement(const std::string& name) const {
    for (const ForceElement* e : impl_->elements)
        if (e->name() == name) return e;
    return nullptr;
}

}  // namespace thorlx
