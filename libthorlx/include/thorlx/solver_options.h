#pragma once
/// @file solver_options.h
/// Which Simbody integrator advances the leg, and how accurately.

#include <memory>
#include <string>
#include <vector>

namespace SimTK {
class Integrator;
class MultibodySystem;
}  // namespace SimTK

namespace thorlx {

struct SolverOptions {
    /// rk-merson (default; 4th order, error controlled), rk3, rk-feldberg,
    /// explicit-euler, semi-explicit-euler2, verlet, cpodes.
    std::string integrator = "rk-merson";
    /// Relative accuracy for error-controlled integrators (ignored with a fixed step).
    double accuracy = 1e-6;
    /// Fixed step, s; 0 = adaptive. A fixed step makes results a smooth function of the
    /// parameters (what calibration's finite differences need).
    double fixed_step = 0;
    /// Largest step an adaptive integrator may take, s; 0 = no limit beyond the output interval.
    double max_step = 0;
    /// Output samples: true lets the integrator's steps grow past the output interval
    /// (an adaptive step as the accuracy allows, or a fixed step longer than it) and
    /// interpolates each sample between the step ends (cubic Hermite in the state, then
    /// realized to accelerations); false steps exactly to every output time, so an
    /// adaptive step is at most the output interval and a longer fixed step is cut to it.
    bool dense_output = true;
    /// With dense output, how a sample between two step ends is made.
    /// kStepEnds (default): every recorded quantity is read at the step ends, where
    /// the integrator realized the state to accelerations for its own derivatives,
    /// and interpolated to the output time by the cubic through the four step ends
    /// around it: no realization per sample. kState: the state is interpolated
    /// (cubic Hermite in the values and their derivatives) and realized to the stage
    /// the recorded quantities need (accelerations and load-cell reactions: a full
    /// evaluation per sample). docs/model.md#speed gives both's largest differences.
    enum class DenseSamples { kStepEnds, kState };
    DenseSamples dense_samples = DenseSamples::kStepEnds;
    /// "step_ends" or "state" (scenario files' solver.dense_samples).
    static DenseSamples parseDenseSamples(const std::string& name);

    // The work budget: a run that cannot finish within it fails with a clear
    // error (RunResult::failure) instead of running on, whatever the input.
    /// Most integrator steps a run may take (0: no limit). A fixed step that needs
    /// more for the duration is refused before the run starts.
    long max_steps = 20'000'000;
    /// Smallest step an adaptive integrator may take, s: below it the run fails
    /// as "unable to advance" (a stiffness the accuracy cannot follow).
    double min_step = 1e-12;
    /// Wall-clock limit of one run, s (0: none).
    double wall_limit = 0;

    /// Whether a run with this output interval (s) interpolates its samples.
    bool usesDenseOutput(double output_interval) const {
        return dense_output && (fixed_step == 0 || fixed_step > output_interval);
    }

    /// Empty when valid, else the reason (naming the field).
    std::string validate() const;
    static std::vector<std::string> integratorNames();
};

/// Makes the configured integrator for a system. Throws thorlx::Error for an unknown name.
std::unique_ptr<SimTK::Integrator> makeIntegrator(const SimTK::MultibodySystem& system, const SolverOptions& o);

}  // namespace thorlx
