#pragma once
// Output samples between two integrator steps: a cubic Hermite interpolant of the
// state through both step ends (values and time derivatives), so the integrator can
// take steps longer than the output interval. Its error is O(h^4) in the step h,
// the order of the integrator's own local error at the scenarios' accuracy
// (docs/model.md#speed gives the largest differences against stepping exactly to
// every output time).
//
// Cost per sample: setting Y and realizing it to Acceleration (what any sample with
// accelerations needs). The interpolated state is one State copied at begin(), since
// a State copy costs about as much as 70 evaluations (every cache entry is cloned):
// its discrete variables stay those of the run's start, true of every leg simulate()
// runs (only an embedding host changes them, between LegInstance's own steps).

#include <Simbody.h>

namespace thorlx::sim {

class DenseOutput {
public:
    explicit DenseOutput(const SimTK::System& system) : system_(system) {}
    /// The run's start; realizes s to Acceleration.
    void begin(const SimTK::State& s);
    /// The state at time t, t0 < t < t1, of the step from the last begin/advance to
    /// `end`; realized to Velocity. Valid until the next call.
    const SimTK::State& at(const SimTK::State& end, double t);
    /// The step that ended at `end` becomes the previous one; realizes it to Acceleration.
    void advance(const SimTK::State& end);

private:
    const SimTK::System& system_;
    double t0_ = 0;
    SimTK::Vector y0_, ydot0_;
    SimTK::State scratch_;
    SimTK::Vector y_;
};

}  // namespace thorlx::sim
