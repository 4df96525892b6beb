#include "thorlx/forces/soft_stop_deviation.h"

#include <cmath>

namespace thorlx {

using namespace SimTK;

SoftStopDeviation::SoftStopDeviation(std::string name, const AnkleSoftStop& stop, const Parameters& p)
    : ForceElement(std::move(name)), stop_(stop), p_(p) {}

Real SoftStopDeviation::changedAngle(Real theta) const {
    const Real x = theta - p_.shift;
    const Real m = std::max(std::abs(x) - p_.free_play, 0.0);
    return x < 0 ? -m : m;
}

Real SoftStopDeviation::sideGain(Real changed) const {
    return 1 + (changed > 0 ? p_.positive_scale_error : changed < 0 ? p_.negative_scale_error : 0.0);
}

Real SoftStopDeviation::extraMoment(Real theta) const {
    const Real c = changedAngle(theta);
    return sideGain(c) * stop_.elasticMoment(c) - stop_.elasticMoment(theta);
}

void SoftStopDeviation::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    stop_.pin().applyOneMobilityForce(s, 0, -extraMoment(stop_.pin().getOneQ(s, 0)), mobilityForces);
}

Real SoftStopDeviation::calcPotentialEnergy(const State& s) const {
    const Real theta = stop_.pin().getOneQ(s, 0), c = changedAngle(theta);
    return sideGain(c) * stop_.elasticEnergy(c) - stop_.elasticEnergy(theta);
}

}  // namespace thorlx
