#pragma once
/// @file tibia_skin.h
/// The tibia skin's load path: the elastic skin (seed Table 1: elastic) is held
/// by the knee bumper at the top and slides on the tibia guard below, so in
/// axial loading it acts as an elastic sleeve parallel to the tibia compliance
/// spring and the upper load cell. It is modelled as a spring-damper between a
/// point on the knee link and a point on the lower tibia:
///   f = k (l - l0) + c dl/dt  along the line between the points (+ pulls them together),
/// stored energy k (l - l0)^2 / 2, dissipated power c (dl/dt)^2. l0 is the distance
/// in the positioned leg (the skin is fitted unloaded). The skin's mass is a link
/// of its own in the model file.
/// Parameters: stiffness k (N/m, >= 0), damping c (N s/m, >= 0).

#include "thorlx/forces/force_element.h"

namespace thorlx {

class TibiaSkin : public ForceElement {
public:
    struct Parameters {
        double stiffness = 0;
        double damping = 0;
        double rest_length = 0;  ///< m, set by the leg
    };
    TibiaSkin(std::string name, const SimTK::MobilizedBody& top, const SimTK::Vec3& p_A,
              const SimTK::MobilizedBody& bottom, const SimTK::Vec3& p_B, const Parameters& p,
              const ForceElementOptions& o);

    SimTK::Real getLength(const SimTK::State& s) const;
    /// Skin force along its line, N (+ tension).
    SimTK::Real getForce(const SimTK::State& s) const;
    void setRestLength(double l0) { p_.rest_length = l0; }

    void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector&) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override;
    SimTK::Real calcDissipatedPower(const SimTK::State&) const override;
    /// "force": the sleeve's axial force, N.
    std::vector<ElementQuantity> quantities() const override {
        return {{"force", [this](const SimTK::State& s) { return getForce(s); }, SimTK::Stage::Velocity}};
    }
    /// The sleeve is stress-free in the positioned leg.
    void adoptInitialPose(const SimTK::State& s) override { setRestLength(getLength(s)); }

private:
    void geometry(const SimTK::State& s, SimTK::Vec3& d_G, SimTK::Real& l, SimTK::Real& ldot) const;
    SimTK::MobilizedBody top_, bottom_;
    SimTK::Vec3 p_A_, p_B_;
    Parameters p_;
};

}  // namespace thorlx
