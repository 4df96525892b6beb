#include "thorlx/forces/pad_contact.h"

#include <algorithm>
#include <cmath>

namespace thorlx {

using namespace SimTK;

PadContact::PadContact(std::string name, const MobilizedBody& pad, const Vec3& p_BC, const MobilizedBody& impactor,
                       const Vec3& p_IF, const UnitVec3& n_I, double face_radius, const Parameters& p,
                       const ForceElementOptions& o)
    : ForceElement(std::move(name)), pad_(pad), impactor_(impactor), p_BC_(p_BC), p_IF_(p_IF), n_I_(n_I),
      face_radius_(face_radius), p_(p) {
    if (!o.dissipation) { p_.damping = 0; p_.friction = 0; p_.rate_stiffening = 0; }
}

Real PadContact::Parameters::elasticForce(Real d) const {
    const Real hertz = stiffness * std::pow(d, 1.5);
    return stiffening == 0 ? hertz : hertz * (1 + stiffening * std::pow(d / stiffening_penetration, stiffening_power));
}

Real PadContact::Parameters::storedEnergy(Real d) const {
    const Real e = stiffness * std::pow(d, 2.5) / 2.5;
    if (stiffening == 0) return e;
    const Real q = 2.5 + stiffening_power;
    return e + stiffness * stiffening * std::pow(d, q) / (q * std::pow(stiffening_penetration, stiffening_power));
}

PadContact::Contact PadContact::evaluate(const State& s) const {
    Contact c;
    const Vec3 c_G = pad_.findStationLocationInGround(s, p_BC_);
    const Vec3 f_G = impactor_.findStationLocationInGround(s, p_IF_);
    const Vec3 n_G = impactor_.getBodyRotation(s) * Vec3(n_I_);
    // Distance from the sphere centre to the face disk: to its plane over the
    // face, to its rim beyond it. One distance function for both keeps the
    // contact conservative when a pad slides off the edge.
    const Vec3 r = c_G - f_G;
    const Real h = ~r * n_G;
    const Vec3 lateral = r - h * n_G;
    const Real rho = lateral.norm();
    Vec3 normal = n_G;
    if (rho <= face_radius_) {
        c.d = p_.radius - h;
    } else {
        if (h <= 0) return c;  // beside or behind the impactor
        const Vec3 v = r - lateral * (face_radius_ / rho);  // from the rim point to the centre
        const Real dist = v.norm();
        c.d = p_.radius - dist;
        normal = v / dist;
    }
    if (c.d <= 0) return c;
    c.active = true;
    c.n_G = normal;
    c.p_G = c_G - (p_.radius - c.d / 2) * normal;  // midway into the overlap
    const Vec3 v_rel = pad_.findStationVelocityInGround(s, pad_.findStationAtGroundPoint(s, c.p_G)) -
                       impactor_.findStationVelocityInGround(s, impactor_.findStationAtGroundPoint(s, c.p_G));
    c.ddot = -(~v_rel * normal);
    const Real fe = p_.elasticForce(c.d);
    const Real rate = p_.rate_stiffening == 0 || c.ddot <= 0
                          ? 0
                          : p_.rate_stiffening * std::tanh(c.ddot / p_.rate_reference_velocity);
    c.fn = std::max(Real(0), fe * (1 + 1.5 * p_.damping * c.ddot + rate));
    c.vt_G = v_rel + c.ddot * normal;
    const Real vt = c.vt_G.norm();
    if (p_.friction > 0 && vt > 0)
        c.ft_G = -(p_.friction * c.fn * std::tanh(vt / p_.slip_velocity) / vt) * c.vt_G;
    return c;
}

Real PadContact::getNormalForce(const State& s) const { return evaluate(s).fn; }
Real PadContact::getPenetration(const State& s) const { return std::max(Real(0), evaluate(s).d); }

void PadContact::calcForce(const State& s, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&, Vector&) const {
    const Contact c = evaluate(s);
    if (!c.active) return;
    const Vec3 F_G = c.fn * c.n_G + c.ft_G;  // on the pad
    pad_.applyForceToBodyPoint(s, pad_.findStationAtGroundPoint(s, c.p_G), F_G, bodyForces);
    impactor_.applyForceToBodyPoint(s, impactor_.findStationAtGroundPoint(s, c.p_G), -F_G, bodyForces);
}

Real PadContact::calcPotentialEnergy(const State& s) const {
    const Contact c = evaluate(s);
    return c.active ? p_.storedEnergy(c.d) : 0;
}

Real PadContact::calcDissipatedPower(const State& s) const {
    const Contact c = evaluate(s);
    if (!c.active) return 0;
    return (c.fn - p_.elasticForce(c.d)) * c.ddot - ~c.ft_G * c.vt_G;
}

}  // namespace thorlx
