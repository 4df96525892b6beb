#pragma once
/// @file applied_joint_moment.h
/// An external moment on a joint's child body about the joint axis, piecewise
/// linear in time: the slowly applied moment of a quasi-static certification
/// test. It is a body torque from outside (the fixture), not a mobility force,
/// so its reaction runs through the leg to the knee mount and the load cells
/// see it. Its power M (axis . w_child) is external work.
/// Inside a joint (the second constructor) it is the joint's generalized force
/// instead, between parent and child (N m on a pin, N on a slider), power M u.

#include <vector>

#include "thorlx/forces/force_element.h"

namespace thorlx {

class AppliedMoment : public ForceElement {
public:
    /// time (s, increasing) and moment (N m) points; held at the end values outside.
    /// joint: the joint's child body; axis_B: the joint axis in that body's frame.
    AppliedMoment(std::string name, const SimTK::MobilizedBody& joint, const SimTK::UnitVec3& axis_B,
                  std::vector<double> time, std::vector<double> moment);
    /// A generalized force on the one mobility of `joint` (a Pin or a Slider).
    AppliedMoment(std::string name, const SimTK::MobilizedBody& joint, std::vector<double> time, std::vector<double> force);

    SimTK::Real getMoment(const SimTK::State& s) const { return momentAt(s.getTime()); }
    SimTK::Real momentAt(double t) const;
    /// External power delivered to the leg, W.
    SimTK::Real calcExternalPower(const SimTK::State& s) const;

    void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector&) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    SimTK::MobilizedBody joint_;
    SimTK::UnitVec3 axis_B_;
    bool inside_ = false;
    std::vector<double> t_, m_;
};

}  // namespace thorlx
