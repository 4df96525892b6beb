#include "sim/fixed_step_rk3.h"

#include "sim/set_state.h"

namespace thorlx::sim {

using namespace SimTK;

FixedStepRk3::FixedStepRk3(const System& system, const State& start) : system_(system), state_(start) {
    system_.realize(state_, Stage::Acceleration);
}

void FixedStepRk3::stepTo(double t1) {
    system_.realize(state_, Stage::Acceleration);
    const double t0 = state_.getTime(), h = t1 - t0;
    y0_ = state_.getY();
    f0_ = state_.getYDot();
    const int n = y0_.size();
    y_.resize(n);
    // Each line is one of Simbody's Vector expressions, element by element, in its order.
    for (int i = 0; i < n; ++i) y_[i] = y0_[i] + (h / 2) * f0_[i];
    setStateAndRealize(system_, state_, t0 + h / 2, y_, Stage::Acceleration);
    f1_ = state_.getYDot();
    for (int i = 0; i < n; ++i) y_[i] = y0_[i] + h * (2 * f1_[i] - f0_[i]);
    setStateAndRealize(system_, state_, t1, y_, Stage::Acceleration);
    f2_ = state_.getYDot();
    for (int i = 0; i < n; ++i) y_[i] = y0_[i] + (h / 6) * (f0_[i] + 4 * f1_[i] + f2_[i]);
    setStateAndRealize(system_, state_, t1, y_, Stage::Velocity);
    evaluations_ += 2;
    ++steps_;
}

}  // namespace thorlx::sim
