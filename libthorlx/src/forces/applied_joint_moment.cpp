#include "thorlx/forces/applied_joint_moment.h"

#include <algorithm>

namespace thorlx {

using namespace SimTK;

AppliedMoment::AppliedMoment(std::string name, const MobilizedBody& joint, const UnitVec3& axis_B,
                             std::vector<double> time, std::vector<double> moment)
    : ForceElement(std::move(name)), joint_(joint), axis_B_(axis_B), t_(std::move(time)), m_(std::move(moment)) {}

AppliedMoment::AppliedMoment(std::string name, const MobilizedBody& joint, std::vector<double> time, std::vector<double> force)
    : ForceElement(std::move(name)), joint_(joint), axis_B_(1, 0, 0), inside_(true), t_(std::move(time)), m_(std::move(force)) {}

Real AppliedMoment::momentAt(double t) const {
    if (t <= t_.front()) return m_.front();
    if (t >= t_.back()) return m_.back();
    const std::size_t i = std::upper_bound(t_.begin(), t_.end(), t) - t_.begin() - 1;
    const double a = (t - t_[i]) / (t_[i + 1] - t_[i]);
    return (1 - a) * m_[i] + a * m_[i + 1];
}

Real AppliedMoment::calcExternalPower(const State& s) const {
    if (inside_) return getMoment(s) * joint_.getOneU(s, 0);
    const Vec3 axis_G = joint_.getBodyRotation(s) * Vec3(axis_B_);
    return getMoment(s) * (~axis_G * joint_.getBodyAngularVelocity(s));
}

void AppliedMoment::calcForce(const State& s, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&, Vector& mobilityForces) const {
    if (inside_) {
        joint_.applyOneMobilityForce(s, 0, getMoment(s), mobilityForces);
        return;
    }
    joint_.applyBodyTorque(s, getMoment(s) * (joint_.getBodyRotation(s) * Vec3(axis_B_)), bodyForces);
}

}  // namespace thorlx
