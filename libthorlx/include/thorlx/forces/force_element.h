#pragma once
/// @file force_element.h
/// The base of every libthorlx force element: a Simbody Force::Custom
/// implementation that also reports the power it dissipates, so the run can
/// close the energy balance (kinetic + stored + dissipated = initial + external).
///
/// Stored energy is calcPotentialEnergy() (Simbody sums it into the system's
/// potential energy). Dissipated power must be >= 0 in every state; the leg
/// integrates it in a state variable per element, so dissipated energy is as
/// accurate as the motion itself.

#include <functional>
#include <string>
#include <vector>

#include <Simbody.h>

namespace thorlx {

/// One quantity an element reports, e.g. {"tension", ...}: the leg lists it as
/// "<element>.<name>", in SI and SAE J211 polarity, read from a state realized
/// to `stage`. The default, Acceleration, is always safe; an element whose
/// reading is a function of the state alone (positions, velocities, its own
/// state variables: every built-in one) declares Velocity, so a sample that
/// records no acceleration is realized no further.
struct ElementQuantity {
    std::string name;
    std::function<double(const SimTK::State&)> read;
    SimTK::Stage stage = SimTK::Stage::Acceleration;
};

class ForceElement : public SimTK::Force::Custom::Implementation {
public:
    explicit ForceElement(std::string name) : name_(std::move(name)) {}
    const std::string& name() const { return name_; }

    /// Power turned into heat by this element, W (>= 0). Needs Stage::Velocity.
    virtual SimTK::Real calcDissipatedPower(const SimTK::State&) const { return 0; }

    /// The quantities this element reports (channels may record them). The
    /// element must outlive the readers (Simbody owns it with the leg).
    virtual std::vector<ElementQuantity> quantities() const { return {}; }

    /// Called once the leg is positioned (its initial state realized to
    /// Position): an element whose rest state follows the positioned leg (the
    /// re-routed Achilles cable, the skin sleeve) takes it here.
    virtual void adoptInitialPose(const SimTK::State&) {}

private:
    std::string name_;
};

/// Shared knobs every element reads when it is built.
struct ForceElementOptions {
    /// false: elements drop their dissipative parts (damping, friction, the
    /// viscous branch of viscoelastic laws) so the system is conservative.
    bool dissipation = true;
};

}  // namespace thorlx
