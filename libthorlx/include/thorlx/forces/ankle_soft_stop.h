#pragma once
/// @file ankle_soft_stop.h
/// An ankle axis's resistance: the rubber pin supports, the soft stop and its
/// bottoming, all in one tabulated moment-angle curve (as the report's Figure 8
/// represents them), plus linear damping.
///
/// With theta the joint angle (rad, right-hand about the joint axis, 0 at the
/// zero-moment state) and Mr(theta) the tabulated resistive moment (N m,
/// Mr(0) = 0, non-decreasing, so Mr has the sign of theta):
///   moment on the joint's child = -Mr(theta) - c dtheta/dt
///   stored energy = integral_0^theta Mr,   dissipated power = c (dtheta/dt)^2.
/// The curve is monotone-cubic between points and linear beyond the table.
/// Parameters: damping c in N m s/rad (>= 0); moment_scale (1) multiplies the
/// curve, angle_scale (1) stretches it along theta: Mr(theta) = s_m Mr0(theta / s_a);
/// both exist for calibration.

#include "thorlx/forces/force_element.h"
#include "thorlx/forces/tabulated_curve.h"

namespace thorlx {

class AnkleSoftStop : public ForceElement {
public:
    struct Parameters {
        TabulatedCurve moment;    ///< Mr0(theta): rad -> N m
        double damping = 0;       ///< N m s/rad
        double moment_scale = 1;  ///< -
        double angle_scale = 1;   ///< -
        /// Catalogue effect: a stiffer bottoming beyond |theta| > bottoming_angle,
        /// Mb = kb (|theta| - theta_b) sgn(theta) added to Mr; kb = 0 (default) is none.
        double bottoming_stiffness = 0;  ///< N m/rad
        double bottoming_angle = 0;      ///< rad
    };
    AnkleSoftStop(std::string name, const SimTK::MobilizedBody& pin, Parameters p, const ForceElementOptions& o);

    /// The resistive moment Mr(theta) + c dtheta/dt, N m (the joint's reading of the moment).
    SimTK::Real getResistiveMoment(const SimTK::State& s) const;
    SimTK::Real elasticMoment(SimTK::Real theta) const;
    /// Stored energy at angle theta, J: integral_0^theta of elasticMoment.
    SimTK::Real elasticEnergy(SimTK::Real theta) const;
    const SimTK::MobilizedBody& pin() const { return pin_; }

    void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override;
    SimTK::Real calcDissipatedPower(const SimTK::State&) const override;
    /// "moment": the moment the stop applies to the foot about the joint axis, N m
    /// (the negative of getResistiveMoment: the joint reading's sense).
    std::vector<ElementQuantity> quantities() const override {
        return {{"moment", [this](const SimTK::State& s) { return -getResistiveMoment(s); }, SimTK::Stage::Velocity}};
    }

private:
    SimTK::MobilizedBody pin_;
    Parameters p_;
};

}  // namespace thorlx
