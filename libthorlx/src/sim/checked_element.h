#pragma once
// An effect plugin's force element, checked at every evaluation: a non-finite force,
// energy or dissipated power, or an exception of any type, becomes an ElementFault
// naming the element and the time, which ends the run with that as its failure (not
// the solver's guess that a contact was stiff). The library's own elements are not
// wrapped (their laws are finite by construction and their cost is the run's).
// Everything else is forwarded: the wrapper is the element as Simbody sees it.

#include <cmath>
#include <memory>
#include <string>

#include "thorlx/error.h"
#include "thorlx/forces/force_element.h"

namespace thorlx::sim {

/// A plugin element's fault, raised inside an evaluation (simulate() catches it by type).
struct ElementFault : Error {
    using Error::Error;
};

class CheckedElement : public ForceElement {
public:
    explicit CheckedElement(ForceElement* inner) : ForceElement(inner->name()), inner_(inner) {}

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodies, SimTK::Vector_<SimTK::Vec3>& particles,
                   SimTK::Vector& mobilities) const override {
        const bool before = finite(bodies, particles, mobilities);
        guard(s, "force", [&] { inner_->calcForce(s, bodies, particles, mobilities); return 0.0; });
        if (before && !finite(bodies, particles, mobilities)) fault(s, "returned a non-finite force");
    }
    SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
        return checked(s, "stored energy", [&] { return inner_->calcPotentialEnergy(s); });
    }
    SimTK::Real calcDissipatedPower(const SimTK::State& s) const override {
        return checked(s, "dissipated power", [&] { return inner_->calcDissipatedPower(s); });
    }
    std::vector<ElementQuantity> quantities() const override { return inner_->quantities(); }
    void adoptInitialPose(const SimTK::State& s) override { inner_->adoptInitialPose(s); }
    bool dependsOnlyOnPositions() const override { return inner_->dependsOnlyOnPositions(); }
    bool shouldBeParallelIfPossible() const override { return inner_->shouldBeParallelIfPossible(); }
    void realizeTopology(SimTK::State& s) const override { inner_->realizeTopology(s); }
    void realizeModel(SimTK::State& s) const override { inner_->realizeModel(s); }
    void realizeInstance(const SimTK::State& s) const override { inner_->realizeInstance(s); }
    void realizeTime(const SimTK::State& s) const override { inner_->realizeTime(s); }
    void realizePosition(const SimTK::State& s) const override { inner_->realizePosition(s); }
    void realizeVelocity(const SimTK::State& s) const override { inner_->realizeVelocity(s); }
    void realizeDynamics(const SimTK::State& s) const override { inner_->realizeDynamics(s); }
    void realizeAcceleration(const SimTK::State& s) const override { inner_->realizeAcceleration(s); }
    void realizeReport(const SimTK::State& s) const override { inner_->realizeReport(s); }

    const ForceElement& inner() const { return *inner_; }

private:
    [[noreturn]] void fault(const SimTK::State& s, const std::string& what) const {
        throw ElementFault("force element '" + name() + "' (an effect plugin's) " + what + " at t = " +
                           std::to_string(s.getTime()) + " s");
    }
    template <class F>
    double guard(const SimTK::State& s, const char* what, F&& f) const {
        try {
            return f();
        } catch (const ElementFault&) {
            throw;
        } catch (const std::exception& e) {
            fault(s, std::string("threw in its ") + what + ": " + e.what());
        } catch (...) {
            fault(s, std::string("threw something that is not a std::exception in its ") + what);
        }
    }
    template <class F>
    double checked(const SimTK::State& s, const char* what, F&& f) const {
        const double v = guard(s, what, f);
        if (!std::isfinite(v)) fault(s, std::string("returned a non-finite ") + what);
        return v;
    }
    static bool finite(const SimTK::Vector_<SimTK::SpatialVec>& b, const SimTK::Vector_<SimTK::Vec3>& p,
                       const SimTK::Vector& m) {
        for (int i = 0; i < b.size(); ++i)
            for (int k = 0; k < 2; ++k)
                for (int j = 0; j < 3; ++j)
                    if (!std::isfinite(b[i][k][j])) return false;
        for (int i = 0; i < p.size(); ++i)
            for (int j = 0; j < 3; ++j)
                if (!std::isfinite(p[i][j])) return false;
        for (int i = 0; i < m.size(); ++i)
            if (!std::isfinite(m[i])) return false;
        return true;
    }

    std::unique_ptr<ForceElement> inner_;
};

}  // namespace thorlx::sim
