#pragma once
/// @file learned_joint_law.h
/// A generalized force on one joint coordinate learned by the diagnosis from the
/// residual (docs/diagnose.md, "Learned laws"): a sparse sum over a documented
/// library of the joint's own state q (angle, rad, or displacement, m) and u = dq/dt,
///   f = offset - (k1 q + k2 q|q| + k3 q^3 + c1 u + c2 u|u| + c3 |q| u + coulomb tanh(u / slip_velocity)),
/// applied on the joint's mobility (N m about a revolute axis, N along a prismatic
/// one). Positive coefficients resist motion: k1..k3 are springs (hardening for
/// k2, k3), c1..c3 dampers (c3: a damping that grows with deflection, as a
/// contact's), coulomb a regularized friction.
/// Energy: stored V = k1 q^2/2 + k2 |q|^3/3 + k3 q^4/4 - offset q (the
/// conservative terms have this potential, reported to Simbody), dissipated
/// P = c1 u^2 + c2 |u|^3 + c3 |q| u^2 + coulomb u tanh(u / slip_velocity) >= 0:
/// the dissipative coefficients are >= 0 (checked where it is built), so the law
/// can only take energy out of the leg through them.
/// Bounded: every coefficient lies in its declared range (the learned_joint_law
/// type, builtin_discrepancy_types.cpp: learnedJointLawRange). A stiffness term
/// may be negative, a softening of what the joint's other elements resist with,
/// within that range.
/// The model entry (type learned_joint_law) carries the coefficients as the
/// diagnosis located them and a `scale` (1, >= 0) it refitted: the element is
/// built with every coefficient times the scale. A scale of 0, or every
/// coefficient 0, is exactly no element: it is not built.

#include "thorlx/forces/force_element.h"

namespace thorlx {

class LearnedJointLaw : public ForceElement {
public:
    struct Parameters {
        double offset = 0;
        double k1 = 0, k2 = 0, k3 = 0;
        double c1 = 0, c2 = 0, c3 = 0;
        double coulomb = 0, slip_velocity = 0.05;
        bool isZero() const { return offset == 0 && k1 == 0 && k2 == 0 && k3 == 0 && c1 == 0 && c2 == 0 && c3 == 0 && coulomb == 0; }
    };
    LearnedJointLaw(std::string name, const SimTK::MobilizedBody& joint, const Parameters& p, const ForceElementOptions& o);
    /// The generalized force, N m or N (needs Stage::Velocity).
    SimTK::Real getForce(const SimTK::State& s) const;

    void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;
    SimTK::Real calcDissipatedPower(const SimTK::State& s) const override;
    std::vector<ElementQuantity> quantities() const override;

private:
    SimTK::MobilizedBody joint_;
    Parameters p_;
};

}  // namespace thorlx
