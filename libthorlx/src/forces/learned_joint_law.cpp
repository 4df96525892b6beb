#include "thorlx/forces/learned_joint_law.h"

#include <cmath>

namespace thorlx {

using namespace SimTK;

LearnedJointLaw::LearnedJointLaw(std::string name, const MobilizedBody& joint, const Parameters& p, const ForceElementOptions& o)
    : ForceElement(std::move(name)), joint_(joint), p_(p) {
    if (!o.dissipation) p_.c1 = p_.c2 = p_.c3 = p_.coulomb = 0;
}

Real LearnedJointLaw::getForce(const State& s) const {
    const Real q = joint_.getOneQ(s, 0), u = joint_.getOneU(s, 0), aq = std::abs(q);
    const Real conservative = p_.k1 * q + p_.k2 * q * aq + p_.k3 * q * q * q;
    const Real dissipative = p_.c1 * u + p_.c2 * u * std::abs(u) + p_.c3 * aq * u +
                             (p_.coulomb != 0 ? p_.coulomb * std::tanh(u / p_.slip_velocity) : 0.0);
    return p_.offset - (conservative + dissipative);
}

void LearnedJointLaw::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    const Real f = getForce(s);
    if (f != 0) joint_.applyOneMobilityForce(s, 0, f, mobilityForces);
}

Real LearnedJointLaw::calcPotentialEnergy(const State& s) const {
    const Real q = joint_.getOneQ(s, 0), aq = std::abs(q);
    return 0.5 * p_.k1 * q * q + p_.k2 * aq * aq * aq / 3 + 0.25 * p_.k3 * q * q * q * q - p_.offset * q;
}

Real LearnedJointLaw::calcDissipatedPower(const State& s) const {
    const Real q = joint_.getOneQ(s, 0), u = joint_.getOneU(s, 0);
    return p_.c1 * u * u + p_.c2 * std::abs(u) * u * u + p_.c3 * std::abs(q) * u * u +
           (p_.coulomb != 0 ? p_.coulomb * u * std::tanh(u / p_.slip_velocity) : 0.0);
}

std::vector<ElementQuantity> LearnedJointLaw::quantities() const {
    return {{"force", [this](const State& s) { return getForce(s); }, Stage::Velocity}};
}

}  // namespace thorlx
