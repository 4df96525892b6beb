// What the leg can measure: every quantity, in SI and SAE J211 polarity.
//
// Load cells report the wrench that the distal side (toward the foot) applies
// to the proximal side, in the cell frame (J211 axes of the tibia), about the
// measuring plane's centre: axial compression reads as negative Fz.
// Accelerometers report specific force (acceleration minus gravity) in their
// site frame. Joint angles are right-hand rotations about the joint axis from
// the zero-moment state.

#include <algorithm>
#include <cmath>

#include "sim/element_context.h"
#include "sim/leg_impl.h"
#include "thorlx/error.h"

namespace thorlx {

using namespace SimTK;

void Leg::Impl::addQuantity(const std::string& name, Probe p, Stage stage, bool needs_reactions) {
    quantity_names.push_back(name);
    probes.push_back(std::move(p));
    probe_needs_reactions.push_back(needs_reactions);
    probe_stage.push_back(needs_reactions ? Stage::Acceleration : stage);
}

int Leg::Impl::quantityIndex(const std::string& name) const {
    auto it = std::find(quantity_names.begin(), quantity_names.end(), name);
    return it == quantity_names.end() ? -1 : int(it - quantity_names.begin());
}

void Leg::Impl::checkQuantityName(const ElementContext& c, const std::string& name, const char* attribute) const {
    // A name this configuration lacks may still be a quantity of the model (a
    // removed load cell, a locked joint): its part before the dot names something.
    const std::size_t dot = name.find('.');
    const std::string part = name.substr(0, dot), what = dot == std::string::npos ? "" : name.substr(dot + 1);
    auto oneOf = [&](std::initializer_list<const char*> names) {
        return std::any_of(names.begin(), names.end(), [&](const char* n) { return what == n; });
    };
    bool known = part == "energy" || model.findForce(part);  // an element's quantities are its own
    if (part == "impactor") known = oneOf({"acceleration", "velocity", "displacement"});
    if (const JointDescription* j = model.findJoint(part))
        known = j->type == JointType::Revolute ? oneOf({"angle", "angular_velocity"}) || what.rfind("moment_from_", 0) == 0
                                               : oneOf({"displacement", "velocity"});
    for (const LoadCellDescription& lc : model.load_cells)
        if (part == lc.name + "_load_cell") known = oneOf({"Fx", "Fy", "Fz", "Mx", "My", "Mz"});
    for (const Site& st : model.sites)
        if (part == st.name) known = oneOf({"Ax", "Ay", "Az"});
    if (!known || dot == std::string::npos)
        c.fail("attribute '" + std::string(attribute) + "': '" + name +
               "' is not a quantity of this model (expected <load cell>_load_cell.Fz, <joint>.angle, "
               "<site>.Ax, impactor.acceleration, <element>.force ... as thorlx-sim's channels name them)");
}

void Leg::Impl::buildQuantities() {
    const SimbodyMatterSubsystem& m = matter;

    for (const LoadCellPlacement& lc : load_cells) {
        auto wrench = [this, lc](const State& s, const SampleInputs& in) {
            const Rotation R_GF = matter.getMobilizedBody(lc.parent).getBodyRotation(s) * lc.X_PF.R();
            const SpatialVec& W = in.reactions[lc.child];  // by parent on child, at M, in G
            return SpatialVec(~R_GF * -W[0], ~R_GF * -W[1]);
        };
        const std::string p = lc.name + "_load_cell.";
        for (int k = 0; k < 3; ++k) {
            addQuantity(p + "F" + char('x' + k), [wrench, k](const State& s, const SampleInputs& in) { return wrench(s, in)[1][k]; }, Stage::Acceleration, true);
            addQuantity(p + "M" + char('x' + k), [wrench, k](const State& s, const SampleInputs& in) { return wrench(s, in)[0][k]; }, Stage::Acceleration, true);
        }
    }

    for (const Site& site : model.sites) {
        const std::string suffix = "_accelerometer";
        if (site.name.size() < suffix.size() || site.name.compare(site.name.size() - suffix.size(), suffix.size(), suffix))
            continue;
        if (!links.count(site.link)) continue;
        Transform X_BS;
        const MobilizedBody& b = siteOn(site.name, X_BS);
        const Vec3 g = gravity;
        for (int k = 0; k < 3; ++k)
            addQuantity(site.name + ".A" + char('x' + k), [&b, X_BS, g, k](const State& s, const SampleInputs&) {
                const Vec3 a_G = b.findStationAccelerationInGround(s, X_BS.p()) - g;
                return (~(b.getBodyRotation(s) * X_BS.R()) * a_G)[k];
            }, Stage::Acceleration);
    }

    for (const JointDescription& j : model.joints) {
        if (j.type == JointType::Fixed || !linkPresent(j.child)) continue;
        const bool rev = j.type == JointType::Revolute;
        const std::string qn = j.name + (rev ? ".angle" : ".displacement");
        const std::string un = j.name + (rev ? ".angular_velocity" : ".velocity");
        auto mj = moving_joints.find(j.name);
        if (mj != moving_joints.end()) {
            const MobilizedBody& b = m.getMobilizedBody(mj->second.body);
            addQuantity(qn, [&b](const State& s, const SampleInputs&) { return b.getOneQ(s, 0); }, Stage::Position);
            addQuantity(un, [&b](const State& s, const SampleInputs&) { return b.getOneU(s, 0); }, Stage::Velocity);
        } else {
            const double q = locked_joints.at(j.name);
            addQuantity(qn, [q](const State&, const SampleInputs&) { return q; }, Stage::Model);
            addQuantity(un, [](const State&, const SampleInputs&) { return 0.0; }, Stage::Model);
        }
    }

    for (const ForceElement* e : elements)
        for (ElementQuantity q : e->quantities())
            addQuantity(e->name() + "." + q.name, [read = std::move(q.read)](const State& s, const SampleInputs&) { return read(s); },
                        q.stage);
    for (const AppliedMoment* am : applied)
        addQuantity(am->name() + ".moment", [am](const State& s, const SampleInputs&) { return am->getMoment(s); }, Stage::Velocity);

    // The impactor's readings (its accelerometer is an instrument like the others).
    if (impactor.isValid()) {
        const MobilizedBody& b = m.getMobilizedBody(impactor);
        const double q0 = b.getOneQ(initial_state, 0);
        addQuantity("impactor.acceleration", [&b](const State& s, const SampleInputs&) { return b.getOneUDot(s, 0); },
                    Stage::Acceleration);
        addQuantity("impactor.velocity", [&b](const State& s, const SampleInputs&) { return b.getOneU(s, 0); }, Stage::Velocity);
        addQuantity("impactor.displacement", [&b, q0](const State& s, const SampleInputs&) { return b.getOneQ(s, 0) - q0; },
                    Stage::Position);
    }

    // Instrument errors (element types' sensor_law: sensor_calibration,
    // sensor_cross_talk): reading = gain (x + c y) + offset, y another reading of
    // the same transducer as recorded (raw), applied before anything is derived
    // from it. First every cross-talk term, then every gain and offset.
    struct Law { int quantity; SensorLaw law; };
    std::vector<Law> laws;
    for (const TypedElement& te : typed_elements) {
        if (!te.type->sensor_law) continue;
        sim::LegElementContext context(*this, *te.element);
        const SensorLaw law = context.guarded(*te.type, "sensor_law", [&] { return te.type->sensor_law(context); });
        const int i = quantityIndex(te.element->ref("quantity"));
        if (i < 0) {
            checkQuantityName(context, te.element->ref("quantity"), "quantity");
            continue;  // an instrument that is not part of this configuration
        }
        if (!law.source.empty() && quantityIndex(law.source) < 0) checkQuantityName(context, law.source, "source");
        if (law.isIdentity()) continue;  // zero strength: the reading is untouched, bit for bit
        laws.push_back({i, law});
    }
    const std::vector<Probe> raw_probes = probes;
    for (const Law& l : laws) {
        if (l.law.cross_talk == 0) continue;
        const int j = quantityIndex(l.law.source);
        if (j < 0) continue;  // the source is not part of this configuration
        Probe x = probes[l.quantity], y = raw_probes[j];
        const double c = l.law.cross_talk;
        probes[l.quantity] = [x, y, c](const State& s, const SampleInputs& in) { return x(s, in) + c * y(s, in); };
        probe_needs_reactions[l.quantity] = probe_needs_reactions[l.quantity] || probe_needs_reactions[j];
        probe_stage[l.quantity] = std::max(probe_stage[l.quantity], probe_stage[j]);
    }
    for (const Law& l : laws) {
        const double g = l.law.gain, off = l.law.offset;
        if (g == 1 && off == 0) continue;
        Probe raw = probes[l.quantity];
        probes[l.quantity] = [raw, g, off](const State& s, const SampleInputs& in) { return g * raw(s, in) + off; };
    }

    // The report's dorsi moment from the lower cell: M = -My - Fx H, with H the
    // signed offset of the cell from the dorsi axis along the tibia's +Z (J211,
    // down): the cell sits above the joint, so H < 0 and M is the moment the
    // leg applies to the foot about +Y, the same sense as the joint's reading.
    const int my = quantityIndex("lower_load_cell.My"), fx = quantityIndex("lower_load_cell.Fx");
    if (my >= 0 && model.globals.count("lower_cell_to_dorsi_axis_z")) {
        const double H = model.global("lower_cell_to_dorsi_axis_z").value;
        Probe pMy = probes[my], pFx = probes[fx];
        addQuantity("ankle_dorsi.moment_from_lower_load_cell", [pMy, pFx, H](const State& s, const SampleInputs& in) {
            return -pMy(s, in) - pFx(s, in) * H;
        }, Stage::Acceleration, true);
    }

    // Kinetic and stored energy once per state: the channels and the balance share them.
    const double E0 = initial_energy;
    addQuantity("energy.kinetic", [](const State& s, const SampleInputs& in) { return in.kinetic(s); }, Stage::Velocity);
    addQuantity("energy.stored", [](const State& s, const SampleInputs& in) { return in.potential(s); }, Stage::Velocity);
    addQuantity("energy.dissipated", [this](const State& s, const SampleInputs&) { return ledger->getTotalDissipatedEnergy(s); },
                Stage::Velocity);
    addQuantity("energy.external_work", [this](const State& s, const SampleInputs&) { return ledger->getExternalWork(s); },
                Stage::Velocity);
    addQuantity("energy.balance_error", [this, E0](const State& s, const SampleInputs& in) {
        return in.kinetic(s) + in.potential(s) + ledger->getTotalDissipatedEnergy(s) - E0 - ledger->getExternalWork(s);
    }, Stage::Velocity);
    for (std::size_t i = 0; i < elements.size(); ++i) {
        const ForceElement* e = elements[i];
        addQuantity("energy.stored." + e->name(), [e](const State& s, const SampleInputs&) { return e->calcPotentialEnergy(s); },
                    Stage::Velocity);
        addQuantity("energy.dissipated." + e->name(), [this, i](const State& s, const SampleInputs&) {
            return ledger->getDissipatedEnergy(s, i);
        }, Stage::Velocity);
    }
}

// ---- public sampling API ----------------------------------------------------------

std::vector<std::string> Leg::getQuantityNames() const { return impl_->quantity_names; }
bool Leg::hasQuantity(const std::string& n) const { return impl_->quantityIndex(n) >= 0; }

Leg::Sampler Leg::makeSampler(const std::vector<std::string>& names) const {
    Sampler smp;
    smp.leg_ = this;
    smp.names_ = names;
    for (const std::string& n : names) {
        const int i = impl_->quantityIndex(n);
        if (i < 0) impl_->fail("this leg has no quantity '" + n + "' (is its instrument or element part of the configuration?)");
        smp.index_.push_back(i);
        smp.needs_reactions_ = smp.needs_reactions_ || impl_->probe_needs_reactions[i];
        smp.stage_ = std::max(smp.stage_, impl_->probe_stage[i]);
    }
    return smp;
}

double Leg::Impl::SampleInputs::kinetic(const State& s) const {
    if (std::isnan(kinetic_)) kinetic_ = system.calcKineticEnergy(s);
    return kinetic_;
}

double Leg::Impl::SampleInputs::potential(const State& s) const {
    if (std::isnan(potential_)) potential_ = system.calcPotentialEnergy(s);
    return potential_;
}

void Leg::Sampler::sample(const State& s, double* out) const {
    Impl::SampleInputs in(leg_->impl_->system, reactions_);
    if (needs_reactions_) leg_->getMatter().calcMobilizerReactionForces(s, reactions_);
    for (std::size_t k = 0; k < index_.size(); ++k) out[k] = leg_->impl_->probes[index_[k]](s, in);
}

double Leg::calcQuantity(const State& s, const std::string& name) const {
    double v = 0;
    makeSampler({name}).sample(s, &v);
    return v;
}

}  // namespace thorlx
