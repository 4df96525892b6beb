#pragma once
// Simbody's RungeKutta3Integrator taken at a fixed step, without the integrator: the
// same three stages of Kutta's third-order method (Butcher, 1987, p. 325; Simbody's
// RungeKutta3IntegratorRep::attemptODEStep), the same arithmetic in the same order,
// the same realizations and prescribed motion, so the states are Simbody's bit for bit
// (tests/sim/reference_channels_test.cpp, FixedStepRk3, holds it to that). What it leaves out is what a
// fixed step on this leg never uses: the error estimate and its norm (a fixed step is
// accepted whatever it says), event witnesses (the leg has none), constraint
// projection (it has no constraints), and the vector temporaries of each stage: a
// quarter of a fixed-step run (docs/model.md#speed).
//
// simulate() steps with it when the solver is rk3 at a fixed step no longer than the
// output interval (the calibration's and the diagnosis's residuals): one step a sample.

#include <Simbody.h>

namespace thorlx::sim {

class FixedStepRk3 {
public:
    /// `start` realized to Acceleration (an initialized integrator's state).
    FixedStepRk3(const SimTK::System& system, const SimTK::State& start);
    /// One step from the current state to t1 (> its time); the new state is realized to
    /// Velocity. Realize it to Acceleration before the next step (its derivatives).
    void stepTo(double t1);
    const SimTK::State& state() const { return state_; }
    long steps() const { return steps_; }
    long evaluations() const { return evaluations_; }  ///< derivative evaluations inside the steps

private:
    const SimTK::System& system_;
    SimTK::State state_;
    SimTK::Vector y0_, f0_, f1_, f2_, y_;
    long steps_ = 0, evaluations_ = 0;
};

}  // namespace thorlx::sim
