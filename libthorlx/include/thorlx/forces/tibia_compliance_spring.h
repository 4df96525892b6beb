#pragma once
/// @file tibia_compliance_spring.h
/// The tibia compliance spring: a standard linear solid acting along the tibia
/// slider (the report replaces the neoprene tibia bushing by a translational
/// joint and a discrete viscoelastic spring, Table 1 "Tibia_Bushing_Spring").
///
/// Relaxation stiffness K(t) = Kinf + (K0 - Kinf) exp(-beta t), realised as a
/// spring Kinf in parallel with a Maxwell branch (spring k1 = K0 - Kinf in series
/// with a dashpot c = k1 / beta). With q the slider coordinate (m, + when the
/// lower tibia moves away from the knee, i.e. extension; compression is q < 0)
/// and qd the dashpot's deflection (an internal state variable, m):
///   F    = Kinf q + k1 (q - qd)          spring force, N (+ in tension)
///   dqd/dt = beta (q - qd)
///   mobility force on q = -F
///   stored energy = Kinf q^2/2 + k1 (q - qd)^2/2,  dissipated power = k1 beta (q - qd)^2.
/// Parameters: K0, Kinf in N/m (K0 >= Kinf >= 0), beta in 1/s (> 0).

#include "thorlx/forces/force_element.h"

namespace thorlx {

class TibiaComplianceSpring : public ForceElement {
public:
    struct Parameters {
        double K0 = 1.0e6;    ///< short-term stiffness, N/m (seed Table 1: 1000 N/mm)
        double Kinf = 2.0e5;  ///< long-term stiffness, N/m (seed Table 1: 200 N/mm)
        double beta = 1000;   ///< decay constant, 1/s (seed Table 1)
    };
    TibiaComplianceSpring(std::string name, SimTK::GeneralForceSubsystem& forces,
                          const SimTK::MobilizedBody& slider, const Parameters& p,
                          const ForceElementOptions& options);

    /// Spring force F, N (+ tension, - compression).
    SimTK::Real getSpringForce(const SimTK::State& s) const;
    SimTK::Real getDashpotDeflection(const SimTK::State& s) const;

    void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override;
    SimTK::Real calcDissipatedPower(const SimTK::State&) const override;
    /// "force": the spring force, N (getSpringForce).
    std::vector<ElementQuantity> quantities() const override {
        return {{"force", [this](const SimTK::State& s) { return getSpringForce(s); }, SimTK::Stage::Velocity}};
    }
    void realizeTopology(SimTK::State&) const override;
    void realizeAcceleration(const SimTK::State&) const override;

private:
    SimTK::Real q(const SimTK::State& s) const { return slider_.getOneQ(s, 0); }
    const SimTK::GeneralForceSubsystem& forces_;
    SimTK::MobilizedBody slider_;
    double Kinf_, k1_, beta_;
    mutable SimTK::ZIndex z_;  // set once, at topology realization
};

}  // namespace thorlx
