#include "thorlx/forces/achilles_cable.h"

#include <algorithm>
#include <cmath>

namespace thorlx {

using namespace SimTK;

AchillesCable::AchillesCable(std::string name, GeneralForceSubsystem& forces, const MobilizedBody& foot,
                             const Vec3& p_FH, const MobilizedBody& tibia, const PulleyPathGeometry& pulley_T,
                             const Vec3& p_TQ, Parameters p, const ForceElementOptions& o)
    : ForceElement(std::move(name)), forces_(forces), foot_(foot), tibia_(tibia), p_FH_(p_FH), p_TQ_(p_TQ),
      pulley_(pulley_T), p_(std::move(p)) {
    if (!o.dissipation) { p_.damping = 0; p_.hysteresis_force = 0; p_.capstan_friction = 0; }
}

void AchillesCable::realizeTopology(State& s) const {
    z_ = s.allocateZ(forces_.getMySubsystemIndex(), Vector(1, 0.0));
    path_cache_ = s.allocateLazyCacheEntry(forces_.getMySubsystemIndex(), Stage::Position, new Value<Snapshot>());
}

Real AchillesCable::getHysteresisForce(const State& s) const { return s.getZ(forces_.getMySubsystemIndex())[z_]; }

// The Dahl law keeps |h| <= Fh; only a step too long for its stiffness s |de/dt| / Fh
// (a fixed step and a small Fh) can push the state beyond. The law then acts on h
// clamped to [-Fh, Fh]: the state stops outside (no rate outward) and the force stays
// bounded, where the raw law would run away. Inside the bounds it is the Dahl law unchanged.
Real AchillesCable::boundedHysteresis(Real h) const {
    return std::clamp(h, -p_.hysteresis_force, p_.hysteresis_force);
}

Real AchillesCable::hysteresisRate(Real e, Real edot, Real h) const {
    if (p_.hysteresis_force == 0) return 0;
    const Real k = p_.hysteresis_stiffness, hb = boundedHysteresis(h);
    if (e <= 0) return -k * std::abs(edot) * hb / p_.hysteresis_force;  // relaxes toward 0 while slack
    const Real sgn = edot > 0 ? 1 : (edot < 0 ? -1 : 0);
    return k * edot * (1 - hb / p_.hysteresis_force * sgn);
}

void AchillesCable::realizeAcceleration(const State& s) const {
    const Snapshot& snap = path(s);
    s.updZDot(forces_.getMySubsystemIndex())[z_] =
        hysteresisRate(snap.path.length - p_.free_length, rate(s, snap), getHysteresisForce(s));
}

const AchillesCable::Snapshot& AchillesCable::path(const State& s) const {
    const SubsystemIndex sub = forces_.getMySubsystemIndex();
    if (!s.isCacheValueRealized(sub, path_cache_)) {
        // The heel post expressed in the tibia frame: the path depends only on it.
        const Vec3 p_GH = foot_.findStationLocationInGround(s, p_FH_);
        const Vec3 p_TH = tibia_.findStationAtGroundPoint(s, p_GH);
        Value<Snapshot>::updDowncast(s.updCacheEntry(sub, path_cache_)) = Snapshot{calcPulleyPath(pulley_, p_TH, p_TQ_), p_TH};
        s.markCacheValueRealized(sub, path_cache_);
    }
    return Value<Snapshot>::downcast(s.getCacheEntry(sub, path_cache_));
}

Real AchillesCable::rate(const State& s, const Snapshot& snap) const {
    // dL/dt = -dir . (velocity of the heel post relative to the tibia), in the tibia frame.
    const Vec3 v_rel_G = foot_.findStationVelocityInGround(s, p_FH_) - tibia_.findStationVelocityInGround(s, snap.p_TH);
    const Vec3 v_rel_T = tibia_.getBodyRotation(s).transpose() * v_rel_G;
    return -(~Vec3(snap.path.dir_from_P) * v_rel_T);
}

Real AchillesCable::getLength(const State& s) const { return path(s).path.length; }
Real AchillesCable::getWrapAngle(const State& s) const { return path(s).path.wrap_angle; }
Real AchillesCable::getStretchRate(const State& s) const { return rate(s, path(s)); }

Real AchillesCable::elasticTension(Real e) const {
    if (e <= 0) return 0;
    const Real e1 = p_.preload / p_.take_up_stiffness;
    if (e <= e1) return p_.take_up_stiffness * e;
    return p_.preload + p_.force_scale * p_.canister.value(e - e1);
}

Real AchillesCable::tension(Real e, Real edot, Real h) const {
    if (e <= 0) return 0;
    return std::max(Real(0), elasticTension(e) + p_.damping * edot + boundedHysteresis(h));
}

Real AchillesCable::getTension(const State& s) const {
    const Snapshot& snap = path(s);
    return tension(snap.path.length - p_.free_length, rate(s, snap), getHysteresisForce(s));
}

void AchillesCable::calcForce(const State& s, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&, Vector&) const {
    const Snapshot& snap = path(s);
    const Real edot = rate(s, snap);
    const Real T = tension(snap.path.length - p_.free_length, edot, getHysteresisForce(s));
    if (T == 0) return;
    const Vec3 F_G = tibia_.getBodyRotation(s) * (heelTension(T, edot, snap.path.wrap_angle) * Vec3(snap.path.dir_from_P));
    foot_.applyForceToBodyPoint(s, p_FH_, F_G, bodyForces);
    tibia_.applyForceToBodyPoint(s, snap.p_TH, -F_G, bodyForces);
}

Real AchillesCable::calcPotentialEnergy(const State& s) const {
    const Real h = getHysteresisForce(s);
    const Real Vh = p_.hysteresis_force > 0 ? h * h / (2 * p_.hysteresis_stiffness) : 0;
    const Real e = getStretch(s);
    if (e <= 0) return Vh;
    const Real k = p_.take_up_stiffness, e1 = p_.preload / k;
    if (e <= e1) return Vh + 0.5 * k * e * e;
    return Vh + 0.5 * p_.preload * e1 + p_.preload * (e - e1) + p_.force_scale * p_.canister.integralFromZero(e - e1);
}

Real AchillesCable::heelTension(Real T, Real edot, Real wrap) const {
    if (p_.capstan_friction == 0) return T;
    return T * std::exp(p_.capstan_friction * wrap * std::tanh(edot / p_.capstan_slip_velocity));
}

Real AchillesCable::calcDissipatedPower(const State& s) const {
    const Snapshot& snap = path(s);
    const Real e = snap.path.length - p_.free_length, edot = rate(s, snap), h = getHysteresisForce(s);
    // Work into the cable (at the heel) minus the rate of what it stores (elastic and hysteretic).
    const Real Vh_rate = p_.hysteresis_force > 0 ? h * hysteresisRate(e, edot, h) / p_.hysteresis_stiffness : 0;
    const Real T = tension(e, edot, h);
    return (heelTension(T, edot, snap.path.wrap_angle) - elasticTension(e)) * edot - Vh_rate;
}

}  // namespace thorlx
