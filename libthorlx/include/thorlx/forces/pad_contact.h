#pragma once
/// @file pad_contact.h
/// Compliant viscoelastic contact of a foot pad (heel pad, ball-of-foot skin),
/// modelled as a sphere on the foot, with the impactor's flat circular face.
///
/// Penetration d = R - (distance from the sphere centre c to the face disk): over
/// the face that is R - (c - f).n (f the face centre, n the face normal out of the
/// impactor); beyond the face radius it is measured to the rim, and the normal
/// turns toward the rim point, so a pad sliding off the edge keeps the contact
/// conservative. Contact while d > 0. Hunt-Crossley normal force
///   fn = max(0, fe (1 + 1.5 cd dd/dt)),  fe = k d^1.5 (1 + s (d / d_s)^p),
/// the elastic part Hertz's with a stiffening term (s = 0, the default, is Hertz
/// alone, bit for bit: the model file's contact_stiffening element sets it),
/// regularised Coulomb friction ft = -mu fn tanh(|vt|/v_eps) vt/|vt| on the slip
/// velocity vt. Stored energy k (d^2.5 / 2.5 + s d^(2.5+p) / ((2.5+p) d_s^p)), the
/// integral of fe; dissipated power (fn - fe) dd/dt - ft.vt >= 0. The impactor is guided (it translates),
/// so the face normal is constant and dd/dt is exact.
/// Parameters: radius R (m), stiffness k (N/m^1.5), damping cd (s/m), friction mu (-),
/// slip_velocity v_eps (m/s); stiffening s (-, >= 0: fe stays >= 0 and the energy its
/// integral), its reference penetration d_s (m) and power p (-, > 0).

#include "thorlx/forces/force_element.h"

namespace thorlx {

class PadContact : public ForceElement {
public:
    struct Parameters {
        double radius = 0.03;
        double stiffness = 1e6;
        double damping = 0;
        double friction = 0;
        double slip_velocity = 0.01;
        /// Catalogue effect: rate-dependent stiffness while loading,
        /// k d^1.5 (1 + beta tanh(max(0, dd/dt) / v_r)); beta = 0 (default) is none.
        double rate_stiffening = 0;          ///< beta, -
        double rate_reference_velocity = 1;  ///< v_r, m/s
        double stiffening = 0;               ///< s, -: the elastic force (1 + s) times Hertz's at d = d_s
        double stiffening_penetration = 0.005;  ///< d_s, m
        double stiffening_power = 1.5;       ///< p, -: 1.5 is a cubic term beside Hertz
        /// The elastic force fe(d) and its integral, the stored energy (d > 0).
        SimTK::Real elasticForce(SimTK::Real d) const;
        SimTK::Real storedEnergy(SimTK::Real d) const;
    };
    /// The pad: sphere centre p_BC on body pad. The face: centre p_IF and normal
    /// n_I on the impactor body, face_radius in m.
    PadContact(std::string name, const SimTK::MobilizedBody& pad, const SimTK::Vec3& p_BC,
               const SimTK::MobilizedBody& impactor, const SimTK::Vec3& p_IF, const SimTK::UnitVec3& n_I,
               double face_radius, const Parameters& p, const ForceElementOptions& o);

    /// Normal force, N (>= 0).
    SimTK::Real getNormalForce(const SimTK::State& s) const;
    SimTK::Real getPenetration(const SimTK::State& s) const;

    void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector&) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override;
    SimTK::Real calcDissipatedPower(const SimTK::State&) const override;
    /// "force" (N, >= 0) and "penetration" (m).
    std::vector<ElementQuantity> quantities() const override {
        return {{"force", [this](const SimTK::State& s) { return getNormalForce(s); }, SimTK::Stage::Velocity},
                {"penetration", [this](const SimTK::State& s) { return getPenetration(s); }, SimTK::Stage::Velocity}};
    }

private:
    struct Contact {
        bool active = false;
        SimTK::Real d = 0, ddot = 0, fn = 0;
        SimTK::Vec3 p_G{0}, n_G{0}, ft_G{0}, vt_G{0};
    };
    Contact evaluate(const SimTK::State& s) const;
    SimTK::MobilizedBody pad_, impactor_;
    SimTK::Vec3 p_BC_, p_IF_;
    SimTK::UnitVec3 n_I_;
    double face_radius_;
    Parameters p_;
};

}  // namespace thorlx
