#pragma once
/// @file soft_stop_deviation.h
/// How a real ankle stop may differ from its tabulated curve: free play (a dead
/// band of worn rubber supports), a shift of the curve's zero, and a different
/// scale on each side. Written as the difference it makes to an existing
/// AnkleSoftStop (the element `stop` names), so that the stop and this element
/// together are the stop with the changed curve, and all strengths at zero are
/// exactly no element (the diagnosis's generic "stop curve" family).
///
/// With Mr(theta) and V(theta) the stop's elastic moment and stored energy
/// (N m, J), theta the joint angle (rad), and
///   theta' = db(theta - shift),  db(x) = sgn(x) max(|x| - free_play, 0),
///   g = 1 + positive_scale_error  (theta' > 0),  1 + negative_scale_error (theta' < 0),
/// the changed stop is M'(theta) = g Mr(theta'), stored g V(theta'); this element
/// adds the difference:
///   moment on the joint's child = -(g Mr(theta') - Mr(theta)),
///   stored energy = g V(theta') - V(theta)   (conservative: no dissipation).
/// Parameters: free_play (rad, >= 0), shift (rad), positive_scale_error and
/// negative_scale_error (1, > -1).

#include "thorlx/forces/ankle_soft_stop.h"

namespace thorlx {

class SoftStopDeviation : public ForceElement {
public:
    struct Parameters {
        double free_play = 0;             ///< rad
        double shift = 0;                 ///< rad
        double positive_scale_error = 0;  ///< -
        double negative_scale_error = 0;  ///< -
        bool isZero() const {
            return free_play == 0 && shift == 0 && positive_scale_error == 0 && negative_scale_error == 0;
        }
    };
    /// @p stop must outlive this element (both are owned by the same system).
    SoftStopDeviation(std::string name, const AnkleSoftStop& stop, const Parameters& p);

    /// The extra resistive moment g Mr(theta') - Mr(theta), N m.
    SimTK::Real extraMoment(SimTK::Real theta) const;

    void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;

private:
    SimTK::Real changedAngle(SimTK::Real theta) const;
    SimTK::Real sideGain(SimTK::Real changed) const;
    const AnkleSoftStop& stop_;
    Parameters p_;
};

}  // namespace thorlx
