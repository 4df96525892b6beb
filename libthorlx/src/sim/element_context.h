#pragma once
// What an element type's hooks see of the leg being built (thorlx/element_type.h):
// the element's entry, checked against its type's declaration, and the leg's
// bodies. Every failure names the model file, the element and its line.

#include "sim/leg_impl.h"
#include "thorlx/element_type.h"
#include "thorlx/error.h"

namespace thorlx::sim {

class LegElementContext : public ElementBuildContext {
public:
    LegElementContext(const Leg::Impl& leg, const ForceElementDescription& element) : leg_(leg), fe_(element) {}

    /// The entry has exactly the type's parameters (each in a unit of its
    /// dimension), curves and attributes.
    void checkDeclaration(const ElementType& type) const;

    /// Calls one of the type's hooks; an exception other than thorlx::Error (a
    /// plugin's) becomes an Error naming the element and the hook.
    template <class F>
    auto guarded(const ElementType& type, const char* hook, F&& f) const -> decltype(f()) {
        try {
            return f();
        } catch (const Error&) {
            throw;
        } catch (const std::exception& e) {
            fail("the element type '" + type.type + "' failed in its " + hook + " hook: " + e.what());
        } catch (...) {
            fail("the element type '" + type.type + "' threw something that is not a std::exception in its " + hook +
                 " hook");
        }
    }

    const ForceElementDescription& element() const override { return fe_; }
    double parameter(const std::string& name, double lo, double hi) const override;
    TabulatedCurve curve(const std::string& name) const override;
    const ModelDescription& model() const override { return leg_.model; }
    const LegConfiguration& configuration() const override { return leg_.config; }
    bool isEnabled(const ForceElementDescription& other) const override { return leg_.forceEnabled(other); }
    [[noreturn]] void fail(const std::string& what) const override { leg_.fail(fe_.where() + ": " + what); }

    const JointDescription& joint(const std::string& attribute) const override;
    const SimTK::MobilizedBody* jointBody(const std::string& attribute) const override;
    const SimTK::MobilizedBody& siteBody(const std::string& attribute, SimTK::Transform& X_BS) const override;
    const SimTK::MobilizedBody& rootBody() const override;
    const SimTK::MobilizedBody* impactorBody() const override;
    const SimTK::MobilizedBody* attachedBody() const override;
    const ForceElement* builtElement(const std::string& name) const override;
    double legMass() const override { return leg_.leg_mass; }
    SimTK::GeneralForceSubsystem& forces() const override { return const_cast<Leg::Impl&>(leg_).forces; }
    const ForceElementOptions& options() const override { return leg_.element_options; }

private:
    const Leg::Impl& leg_;
    const ForceElementDescription& fe_;
};

}  // namespace thorlx::sim
