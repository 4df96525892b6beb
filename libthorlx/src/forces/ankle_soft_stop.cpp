#include "thorlx/forces/ankle_soft_stop.h"

#include <cmath>

namespace thorlx {

using namespace SimTK;

AnkleSoftStop::AnkleSoftStop(std::string name, const MobilizedBody& pin, Parameters p, const ForceElementOptions& o)
    : ForceElement(std::move(name)), pin_(pin), p_(std::move(p)) {
    if (!o.dissipation) p_.damping = 0;
}

Real AnkleSoftStop::elasticMoment(Real theta) const {
    Real m = p_.moment_scale * p_.moment.value(theta / p_.angle_scale);
    if (p_.bottoming_stiffness != 0 && std::abs(theta) > p_.bottoming_angle)
        m += p_.bottoming_stiffness * (std::abs(theta) - p_.bottoming_angle) * (theta > 0 ? 1 : -1);
    return m;
}

Real AnkleSoftStop::getResistiveMoment(const State& s) const {
    return elasticMoment(pin_.getOneQ(s, 0)) + p_.damping * pin_.getOneU(s, 0);
}

void AnkleSoftStop::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    pin_.applyOneMobilityForce(s, 0, -getResistiveMoment(s), mobilityForces);
}

Real AnkleSoftStop::calcPotentialEnergy(const State& s) const { return elasticEnergy(pin_.getOneQ(s, 0)); }

Real AnkleSoftStop::elasticEnergy(Real theta) const {
    Real V = p_.moment_scale * p_.angle_scale * p_.moment.integralFromZero(theta / p_.angle_scale);
    if (p_.bottoming_stiffness != 0 && std::abs(theta) > p_.bottoming_angle) {
        const Real e = std::abs(theta) - p_.bottoming_angle;
        V += 0.5 * p_.bottoming_stiffness * e * e;
    }
    return V;
}

Real AnkleSoftStop::calcDissipatedPower(const State& s) const {
    const Real w = pin_.getOneU(s, 0);
    return p_.damping * w * w;
}

}  // namespace thorlx
