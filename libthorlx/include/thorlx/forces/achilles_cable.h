#pragma once
/// @file achilles_cable.h
/// The Achilles cable: from the heel post on the foot, over the slip-ring
/// pulley on the lower tibia, to the canister on the lower tibia (so it
/// bypasses the lower tibia load cell, as in the dummy). The canister's foam,
/// coil spring and neoprene bushing act together as one law of the stretch.
///
/// Stretch e = L - L0 (m), L the path length (pulley_path.h), L0 the free length.
/// Elastic tension Te(e), N:
///   e <= 0                        : 0 (slack)
///   0 < e <= e1 = F_pre / k_take  : k_take e          (taking up the preloaded canister)
///   e > e1                        : F_pre + F(e - e1) (F the tabulated canister curve, F(0) = 0)
/// Tension T = max(0, Te + c de/dt + h) while taut, else 0; Achilles cell reads T.
/// h is the canister's hysteresis (foam and neoprene), a Dahl element with one
/// state: dh/dt = s de/dt (1 - (h/Fh) sgn(de/dt)), so |h| <= Fh and the loop is
/// rate-independent; it relaxes at the same rate toward 0 while the cable is
/// slack. (A step too long for the state's stiffness s |de/dt| / Fh could push h past
/// Fh: the law acts on h clamped to [-Fh, Fh], so it stays bounded.)
/// Stored h^2/(2 s); dissipated |de/dt| h^2 / Fh. Fh = 0 (the default)
/// turns it off and leaves the base law bit for bit (h stays exactly 0).
/// Forces: T along the cable at the heel post on the foot, the opposite on the
/// tibia at the coincident point (exact for a frictionless pulley and canister on
/// one body). Stored energy = integral of Te; dissipated power = (T - Te) de/dt >= 0.
/// Parameters: free_length L0 (m; set by the leg from the positioned geometry plus
/// slack_at_position), damping c (N s/m), preload F_pre (N, >= 0), take_up_stiffness
/// (N/m, > 0), force_scale (1, multiplies F for calibration), hysteresis_force Fh (N, >= 0),
/// hysteresis_stiffness s (N/m, > 0).

#include "thorlx/forces/force_element.h"
#include "thorlx/forces/pulley_path.h"
#include "thorlx/forces/tabulated_curve.h"

namespace thorlx {

class AchillesCable : public ForceElement {
public:
    struct Parameters {
        TabulatedCurve canister;      ///< F(e): m -> N, F(0) = 0, non-decreasing
        double free_length = 0;       ///< m (set by the leg: adoptInitialPose)
        double slack_at_position = 0; ///< m, added to the positioned path length
        double damping = 0;           ///< N s/m
        double preload = 0;           ///< N
        double take_up_stiffness = 1e7; ///< N/m
        double force_scale = 1;       ///< -
        double hysteresis_force = 0;  ///< N; 0 = no hysteresis
        double hysteresis_stiffness = 1e6;  ///< N/m
        /// Catalogue effect: capstan friction of the cable on the pulley. The heel
        /// side carries T_heel = T exp(mu phi tanh(de/dt / v)) (phi the wrap angle):
        /// more while the cable is drawn out, less while it returns; the canister
        /// cell still reads T. mu = 0 (default) is none.
        double capstan_friction = 0;        ///< mu, -
        double capstan_slip_velocity = 0.01;  ///< m/s
    };
    /// heel: the foot body and the heel-post station on it; tibia: the body that
    /// carries the pulley and the canister anchor (all stations in that body's frame).
    AchillesCable(std::string name, SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& foot,
                  const SimTK::Vec3& p_FH,
                  const SimTK::MobilizedBody& tibia, const PulleyPathGeometry& pulley_T, const SimTK::Vec3& p_TQ,
                  Parameters p, const ForceElementOptions& o);

    /// Path length for the current positions, m.
    SimTK::Real getLength(const SimTK::State& s) const;
    SimTK::Real getStretch(const SimTK::State& s) const { return getLength(s) - p_.free_length; }
    SimTK::Real getStretchRate(const SimTK::State& s) const;
    SimTK::Real getWrapAngle(const SimTK::State& s) const;
    /// Tension at the canister, N (>= 0).
    SimTK::Real getTension(const SimTK::State& s) const;
    SimTK::Real elasticTension(SimTK::Real e) const;
    void setFreeLength(double L0) { p_.free_length = L0; }
    double getFreeLength() const { return p_.free_length; }

    void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector&) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override;
    SimTK::Real calcDissipatedPower(const SimTK::State&) const override;
    /// "tension" (N), "stretch" (m), "stretch_rate" (m/s), "wrap_angle" (rad).
    std::vector<ElementQuantity> quantities() const override {
        return {{"tension", [this](const SimTK::State& s) { return getTension(s); }, SimTK::Stage::Velocity},
                {"stretch", [this](const SimTK::State& s) { return getStretch(s); }, SimTK::Stage::Velocity},
                {"stretch_rate", [this](const SimTK::State& s) { return getStretchRate(s); }, SimTK::Stage::Velocity},
                {"wrap_angle", [this](const SimTK::State& s) { return getWrapAngle(s); }, SimTK::Stage::Velocity}};
    }
    /// Re-routed for the positioned foot (Appendix II): the free length is the
    /// positioned path plus slack_at_position.
    void adoptInitialPose(const SimTK::State& s) override { setFreeLength(getLength(s) + p_.slack_at_position); }
    void realizeTopology(SimTK::State&) const override;
    void realizeAcceleration(const SimTK::State&) const override;
    /// The hysteresis force h, N.
    SimTK::Real getHysteresisForce(const SimTK::State& s) const;

private:
    struct Snapshot { PulleyPath path; SimTK::Vec3 p_TH; };
    /// The path of this state's positions, computed once per state (a lazy cache
    /// entry of Stage::Position: force, rates, energies and channels all need it).
    const Snapshot& path(const SimTK::State& s) const;
    SimTK::Real rate(const SimTK::State& s, const Snapshot& snap) const;
    SimTK::Real tension(SimTK::Real e, SimTK::Real edot, SimTK::Real h) const;
    SimTK::Real hysteresisRate(SimTK::Real e, SimTK::Real edot, SimTK::Real h) const;
    SimTK::Real boundedHysteresis(SimTK::Real h) const;  // h clamped to [-Fh, Fh]
    SimTK::Real heelTension(SimTK::Real T, SimTK::Real edot, SimTK::Real wrap) const;
    const SimTK::GeneralForceSubsystem& forces_;
    mutable SimTK::ZIndex z_;  // the hysteresis force h, set at topology realization
    mutable SimTK::CacheEntryIndex path_cache_;  // Snapshot, allocated at topology realization
    SimTK::MobilizedBody foot_, tibia_;
    SimTK::Vec3 p_FH_, p_TQ_;
    PulleyPathGeometry pulley_;
    Parameters p_;
};

}  // namespace thorlx
