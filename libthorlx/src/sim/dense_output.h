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

#include <cstddef>
#include <functional>
#include <vector>

#include <Simbody.h>

namespace thorlx::sim {

/// Recorded quantities between step ends, from the step ends alone: each quantity
/// is read where the integrator realized the state anyway (to accelerations, for
/// its derivatives), and an output time between two step ends gets the cubic
/// through the four step ends around it (Lagrange, so a step end itself is exact;
/// O(h^4) in the step h for a smooth quantity). The cubic needs the next step end,
/// so samples come one step late.
///
/// Each interval is checked once, at its middle, against the quantities of the
/// interpolated state (cubic Hermite, as kState samples): where any differs by more
/// than `tolerance` of its largest magnitude so far (or of its `floor`, if larger),
/// as where a contact closes or a cable goes slack inside the interval, every sample
/// of the interval is taken from the state instead (smoothAt(), stateAt()).
class StepEndSamples {
public:
    /// Realizes a state to the stage the quantities need and reads them into out.
    using Read = std::function<void(const SimTK::State&, double*)>;
    StepEndSamples(const SimTK::System& system, Read read, double tolerance, std::vector<double> floor);
    /// A step end (realized to Acceleration), in increasing time; `row` holds the quantities.
    void add(const SimTK::State& end, const double* row);
    /// Output times below this can be made now: the second-to-last step end (its
    /// interval and both neighbours known); after the last step (final), all.
    double settledBefore(bool final) const;
    /// Whether the cubic serves output time t (else stateAt(t) must be sampled).
    bool smoothAt(double t);
    /// The quantities at t by the cubic; out holds one value per quantity.
    void at(double t, double* out) const;
    /// The state at t (cubic Hermite between the step ends around it), realized to Velocity.
    const SimTK::State& stateAt(double t);
    /// Intervals checked against the state so far (one realization each).
    long checks() const { return checks_; }

private:
    int intervalOf(double t) const;  // a with t_a <= t <= t_a+1 among those held
    const SimTK::System& system_;
    Read read_;
    std::size_t width_;
    double tolerance_;
    struct End {
        double t = 0;
        std::vector<double> row;
        SimTK::Vector y, ydot;
    };
    End ends_[4];
    int count_ = 0;                // step ends held, the newest last (at most 4)
    std::vector<double> scale_;    // largest |value| of each quantity at the step ends so far
    int smooth_for_ = -1;          // the interval whose check is cached (add() forgets it)
    bool smooth_ = true;
    long checks_ = 0;
    std::vector<double> check_, cubic_;
    SimTK::State scratch_;
    SimTK::Vector y_;
};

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
