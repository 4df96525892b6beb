#include "thorlx/solver_options.h"

#include <algorithm>
#include <cmath>

#include <Simbody.h>

#include "thorlx/error.h"

namespace thorlx {

using namespace SimTK;

std::vector<std::string> SolverOptions::integratorNames() {
    return {"rk-merson", "rk3", "rk-feldberg", "explicit-euler", "semi-explicit-euler2", "verlet", "cpodes"};
}

SolverOptions::DenseSamples SolverOptions::parseDenseSamples(const std::string& name) {
    if (name == "step_ends") return DenseSamples::kStepEnds;
    if (name == "state") return DenseSamples::kState;
    throw Error("solver.dense_samples: unknown value '" + name + "' (expected step_ends or state)");
}

std::string SolverOptions::validate() const {
    const auto names = integratorNames();
    if (std::find(names.begin(), names.end(), integrator) == names.end()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        return "solver.integrator: unknown integrator '" + integrator + "' (expected one of: " + list + ")";
    }
    if (!(accuracy > 0 && accuracy < 1)) return "solver.accuracy: must lie in (0, 1), got " + std::to_string(accuracy);
    if (!(fixed_step >= 0) || !std::isfinite(fixed_step)) return "solver.fixed_step: must be >= 0 s";
    if (!(max_step >= 0) || !std::isfinite(max_step)) return "solver.max_step: must be >= 0 s";
    if (fixed_step > 0 && fixed_step < 1e-12) return "solver.fixed_step: must be 0 (adaptive) or at least 1e-12 s";
    if (max_steps < 0) return "solver.max_steps: must be >= 0 (0: no limit)";
    if (!(min_step > 0 && min_step <= 1e-3)) return "solver.min_step: must lie in (0, 1e-3] s";
    if (max_step > 0 && max_step < min_step) return "solver.max_step: must be at least solver.min_step";
    if (!(wall_limit >= 0) || !std::isfinite(wall_limit)) return "solver.wall_limit: must be >= 0 s (0: none)";
    return "";
}

std::unique_ptr<Integrator> makeIntegrator(const MultibodySystem& sys, const SolverOptions& o) {
    const std::string why = o.validate();
    if (!why.empty()) throw Error(why);
    std::unique_ptr<Integrator> in;
    if (o.integrator == "rk-merson") in.reset(new RungeKuttaMersonIntegrator(sys));
    else if (o.integrator == "rk3") in.reset(new RungeKutta3Integrator(sys));
    else if (o.integrator == "rk-feldberg") in.reset(new RungeKuttaFeldbergIntegrator(sys));
    else if (o.integrator == "explicit-euler") in.reset(new ExplicitEulerIntegrator(sys));
    else if (o.integrator == "semi-explicit-euler2") in.reset(new SemiExplicitEuler2Integrator(sys));
    else if (o.integrator == "verlet") in.reset(new VerletIntegrator(sys));
    else in.reset(new CPodesIntegrator(sys));
    in->setAccuracy(o.accuracy);
    if (o.fixed_step > 0) in->setFixedStepSize(o.fixed_step);
    if (o.max_step > 0) in->setMaximumStepSize(o.max_step);
    if (o.fixed_step == 0) in->setMinimumStepSize(o.min_step);
    // Return to the caller at least every 1000 internal steps, so the run checks its budget.
    in->setInternalStepLimit(1000);
    // Our event-free system: let the integrator interpolate to report times.
    in->setAllowInterpolation(true);
    in->setProjectEveryStep(false);
    return in;
}

}  // namespace thorlx
