#include "thorlx/simulation.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "sim/checked_element.h"
#include "sim/dense_output.h"
#include "sim/fixed_step_rk3.h"
#include "sim/reading_filters.h"
#include "thorlx/error.h"
#include "thorlx/parallel.h"
#include "thorlx/stream/channel_publisher.h"

namespace thorlx {

using namespace SimTK;

namespace {
// Samples between step ends come from the step-end cubic where, at the interval's
// middle, it differs from the interpolated state's quantities by at most this share
// of each quantity's largest magnitude (dense_output.h; docs/model.md#speed).
constexpr double kStepEndTolerance = 5e-4;
}  // namespace

RunResult simulate(const Leg& leg, const ChannelTable& table, const RunOptions& o) {
    RunResult res;
    if (!(o.duration > 0) || !(o.output_rate > 0)) throw Error("simulate: duration and output rate must be positive");
    if (o.publisher && o.publish_every < 1)
        throw Error("simulate: publish_every must be at least 1 (got " + std::to_string(o.publish_every) + ")");
    const std::string side = leg.getModel().side;
    std::vector<ChannelSpec> specs;
    std::vector<std::string> quantities;
    auto wanted = [&](const ChannelSpec& c) {
        return o.only_channels.empty() ||
               std::find(o.only_channels.begin(), o.only_channels.end(), c.iso_code) != o.only_channels.end();
    };
    for (const ChannelSpec& c : table.forSide(side))
        if (leg.hasQuantity(c.quantity) && wanted(c)) {
            specs.push_back(c);
            quantities.push_back(c.quantity);
        }
    for (const std::string& code : o.only_channels)
        if (std::none_of(specs.begin(), specs.end(), [&](const ChannelSpec& c) { return c.iso_code == code; }))
            throw Error("simulate: no channel " + code + " in the channel table for this leg (only_channels)");
    // The energy balance rides along with the channels, on the same realized states.
    std::vector<std::string> sampled = quantities;
    if (o.check_energy) {
        sampled.push_back("energy.balance_error");
        sampled.push_back("energy.external_work");
    }
    const Leg::Sampler sampler = leg.makeSampler(sampled);

    const double dt = 1.0 / o.output_rate;
    {
        // Refuse a run that could not hold its output or its steps, before allocating anything.
        const double samples = std::floor(o.duration / dt + 1e-9) + 1;
        const double bytes = samples * double(std::max<std::size_t>(1, specs.size())) * sizeof(double);
        if (!(bytes <= o.max_output_bytes))
            throw Error("simulate: the output would be " + std::to_string(long(samples)) + " samples x " +
                        std::to_string(specs.size()) + " channels = " + std::to_string(bytes / 1e9) +
                        " GB, above the limit of " + std::to_string(o.max_output_bytes / 1e9) +
                        " GB: shorten the duration or lower the output rate");
        const double fixed_steps = o.solver.fixed_step > 0 ? o.duration / o.solver.fixed_step : 0;
        if (o.solver.max_steps > 0 && fixed_steps > double(o.solver.max_steps))
        {
            char b[256];
            std::snprintf(b, sizeof b, "simulate: a fixed step of %g s needs %.4g steps for %g s, above solver.max_steps = %ld",
                          o.solver.fixed_step, fixed_steps, o.duration, long(o.solver.max_steps));
            throw Error(b);
        }
    }
    const long n = long(std::floor(o.duration / dt + 1e-9)) + 1;
    res.channels.test_name = "";
    res.channels.t0 = 0;
    res.channels.dt = dt;
    for (const ChannelSpec& c : specs) {
        Channel ch{c.iso_code, c.name, c.unit, c.frame, c.cfc, {}};
        ch.values.reserve(n);
        res.channels.channels.push_back(ch);
    }
    res.channel_quantities = quantities;

    const MultibodySystem& sys = leg.getSystem();
    std::unique_ptr<Integrator> integ = makeIntegrator(sys, o.solver);
    const bool dense = o.solver.usesDenseOutput(dt);
    if (dense) {
        // Steps as long as the accuracy allows; every output sample is interpolated
        // between the two step ends around it (DenseOutput, cubic Hermite in the
        // state, then realized to accelerations).
        integ->setReturnEveryInternalStep(true);
        integ->setAllowInterpolation(false);
    } else {
        // Step exactly to each output time: sampled states are integrated, not
        // interpolated (Simbody's own interpolation copies a whole State per report).
        integ->setAllowInterpolation(false);
        if (o.solver.fixed_step == 0 && o.solver.max_step == 0) integ->setMaximumStepSize(dt);
    }
    integ->initialize(leg.getInitialState());
    // RK3 at a fixed step, stepping to every output time (the calibration's and the
    // diagnosis's residuals): Simbody's own steps without the integrator's bookkeeping,
    // bit for bit (sim/fixed_step_rk3.h).
    std::unique_ptr<sim::FixedStepRk3> rk3;
    if (!dense && o.solver.integrator == "rk3" && o.solver.fixed_step > 0)
        rk3.reset(new sim::FixedStepRk3(sys, integ->getState()));
    auto stepsTaken = [&] { return rk3 ? rk3->steps() : long(integ->getNumStepsTaken()); };
    auto timeReached = [&] { return rk3 ? rk3->state().getTime() : integ->getTime(); };

    // The elements' filters of recorded readings (an instrument's lag and low-pass, a plugin's saturation ...).
    std::vector<std::string> channel_quantities;
    for (const ChannelSpec& c : specs) channel_quantities.push_back(c.quantity);
    sim::ReadingFilters reading_filters(leg, channel_quantities, dt);
    std::vector<double> row(sampled.size());
    double max_balance = 0, max_work = 0;
    sys.realize(integ->getState(), Stage::Velocity);
    const double ke0 = leg.calcKineticEnergy(integ->getState());
    const auto t_start = std::chrono::steady_clock::now();
    long next_progress = 0;
    long next_frame = 0;
    if (o.publisher)
        o.publisher->beginRun(stream::makeRunHeader(res.channels, quantities, n, o.publish_every,
                                                    o.run_id.empty() ? stream::makeRunId(o.scenario) : o.run_id,
                                                    o.scenario, leg.getModel().file));
    // One output sample from its quantities (row): the reading filters, the checks, the
    // channels, the stream, the energy account and progress.
    auto nonFinite = [&](std::size_t k, double t) {
        return Error((k < specs.size() ? "channel " + specs[k].iso_code + " (" + specs[k].quantity + ")"
                                       : "quantity " + sampled[k]) +
                     " became non-finite at t = " + std::to_string(t) + " s");
    };
    auto emit = [&](long i, double t) {
        reading_filters.apply(t, row.data());
        for (std::size_t k = 0; k < specs.size(); ++k) {
            if (!std::isfinite(row[k])) throw nonFinite(k, t);
            res.channels.channels[k].values.push_back(row[k]);
        }
        if (o.publisher && i % o.publish_every == 0) o.publisher->publishFrame(next_frame++, i, t, row.data(), specs.size());
        if (o.check_energy) {
            max_balance = std::max(max_balance, std::abs(row[specs.size()]));
            max_work = std::max(max_work, std::abs(row[specs.size() + 1]));
        }
        if (o.progress && (i >= next_progress || i == n - 1)) {
            o.progress({t, o.duration, stepsTaken()});
            next_progress = i + std::max(1L, n / 100);
        }
    };
    // One output sample of a state: realized to the stage its quantities need (the
    // realization an integrated sample needs is the integrator's next first stage, so
    // it is not extra).
    auto read = [&](const State& s, double* out) {
        sys.realize(s, sampler.stage());
        sampler.sample(s, out);
    };
    auto record = [&](long i, double t, const State& s) {
        read(s, row.data());
        emit(i, t);
    };
    // The work budget (solver.max_steps, solver.wall_limit), checked after every return of the integrator.
    struct BudgetExceeded : std::runtime_error {
        using std::runtime_error::runtime_error;
    };
    auto checkBudget = [&] {
        if (interruptRequested()) throw BudgetExceeded("interrupted at t = " + std::to_string(timeReached()) + " s");
        const long steps = stepsTaken();
        if (o.solver.max_steps > 0 && steps > o.solver.max_steps)
            throw BudgetExceeded("the run took more than solver.max_steps = " + std::to_string(o.solver.max_steps) +
                                 " steps and reached only t = " + std::to_string(timeReached()) + " s of " +
                                 std::to_string(o.duration) + " s");
        if (o.solver.wall_limit > 0) {
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
            if (wall > o.solver.wall_limit)
                throw BudgetExceeded("the run exceeded solver.wall_limit = " + std::to_string(o.solver.wall_limit) +
                                     " s of wall time at t = " + std::to_string(timeReached()) + " s of " +
                                     std::to_string(o.duration) + " s");
        }
    };
    try {
        if (dense && o.solver.dense_samples == SolverOptions::DenseSamples::kStepEnds) {
            // Every quantity read at the step ends (realized to accelerations for the
            // integrator's derivatives anyway), each sample interpolated between them.
            const double t_end = (n - 1) * dt;
            integ->setFinalTime(t_end);
            // A quantity's scale is at least 1e-6 in its SI unit (no smoothness asked of
            // round-off), an energy's at least the impact energy (the balance's reference).
            std::vector<double> floor(sampled.size(), 1e-6);
            for (std::size_t k = 0; k < sampled.size(); ++k)
                if (sampled[k].rfind("energy.", 0) == 0) floor[k] = std::max(1e-6, ke0);
            sim::StepEndSamples ends(sys, read, kStepEndTolerance, floor);
            auto addStepEnd = [&](const State& s) {
                sys.realize(s, Stage::Acceleration);
                sampler.sample(s, row.data());
                for (std::size_t k = 0; k < sampled.size(); ++k)
                    if (!std::isfinite(row[k])) throw nonFinite(k, s.getTime());
                ends.add(s, row.data());
            };
            long i = 0;
            auto emitSettled = [&](bool final) {
                const double before = ends.settledBefore(final);
                for (; i < n && i * dt < before; ++i) {
                    if (ends.smoothAt(i * dt)) {
                        ends.at(i * dt, row.data());
                        emit(i, i * dt);
                    } else {
                        record(i, i * dt, ends.stateAt(i * dt));
                        ++res.samples_from_state;
                    }
                }
            };
            addStepEnd(integ->getState());
            while (i < n) {
                const Integrator::SuccessfulStepStatus st = integ->stepTo(t_end, Infinity);
                checkBudget();
                const State& s = integ->getState();
                addStepEnd(s);
                const bool final = st == Integrator::EndOfSimulation || s.getTime() >= t_end * (1 - 1e-15);
                emitSettled(final);
                if (final && i < n)
                    throw Error("the integrator ended the simulation early at t = " + std::to_string(s.getTime()) + " s");
            }
            res.samples_from_state += ends.checks();
        } else if (dense) {
            const double t_end = (n - 1) * dt;
            integ->setFinalTime(t_end);
            sim::DenseOutput between(sys);
            between.begin(integ->getState());
            record(0, 0.0, integ->getState());
            long i = 1;
            while (i < n) {
                const Integrator::SuccessfulStepStatus st = integ->stepTo(t_end, Infinity);
                checkBudget();
                const State& s = integ->getState();
                const double t1 = s.getTime();
                // Samples strictly inside the step are interpolated; one at its end is the step's own state.
                for (; i < n && i * dt < t1 - 1e-12 * dt; ++i) record(i, i * dt, between.at(s, i * dt)), ++res.samples_from_state;
                if (i < n && std::abs(i * dt - t1) <= 1e-12 * dt) record(i, i * dt, s), ++i;
                else sys.realize(s, Stage::Acceleration);  // the derivatives the next interpolation needs
                between.advance(s);
                if (st == Integrator::EndOfSimulation && i < n)
                    throw Error("the integrator ended the simulation early at t = " + std::to_string(t1) + " s");
            }
        } else if (rk3) {
            // As Simbody's fixed step: a step ends at the output time when it is within
            // 0.95-1.001 of a step away, else a whole step is taken (AbstractIntegratorRep::takeOneStep).
            const double h = o.solver.fixed_step;
            record(0, 0.0, rk3->state());
            for (long i = 1; i < n; ++i) {
                const double t = i * dt;
                while (rk3->state().getTime() < t) {
                    const double t0 = rk3->state().getTime();
                    rk3->stepTo(t < t0 + 0.95 * h ? t : (t > t0 + 1.001 * h ? t0 + h : t));
                    checkBudget();
                }
                sys.realize(rk3->state(), Stage::Acceleration);  // the sample's and the next step's first stage
                record(i, t, rk3->state());
            }
        } else {
            record(0, 0.0, integ->getState());
            for (long i = 1; i < n; ++i) {
                const double t = i * dt;
                Integrator::SuccessfulStepStatus st;
                do st = integ->stepTo(t, Infinity), checkBudget();
                while (st != Integrator::ReachedReportTime && st != Integrator::EndOfSimulation && integ->getTime() < t);
                if (st == Integrator::EndOfSimulation && integ->getTime() < t - 1e-12)
                    throw Error("the integrator ended the simulation early at t = " + std::to_string(integ->getTime()) + " s");
                record(i, t, integ->getState());
            }
        }
        res.completed = true;
    } catch (const BudgetExceeded& e) {
        res.failure = std::string("work budget exceeded: ") + e.what();
    } catch (const sim::ElementFault& e) {
        res.failure = std::string("integration failed: ") + e.what();
    } catch (const std::exception& e) {
        res.failure = std::string("integration failed (") + o.solver.integrator + ", accuracy " +
                      std::to_string(o.solver.accuracy) + "): " + e.what() +
                      " -- a stiff contact with loose accuracy does this: tighten solver.accuracy or set a fixed step";
    } catch (...) {
        res.failure = "integration failed: a force element threw something that is not a std::exception "
                      "(an effect plugin's element?)";
    }
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    res.steps = stepsTaken();
    res.realizations = rk3 ? rk3->evaluations() : integ->getNumRealizations();
    res.energy_reference = ke0 > 0 ? ke0 : (max_work > 0 ? max_work : 1.0);
    res.energy_error = o.check_energy ? max_balance / res.energy_reference : std::nan("");
    if (res.completed && o.check_energy && o.max_energy_error > 0 && !(res.energy_error <= o.max_energy_error)) {
        res.completed = false;
        res.failure = "the energy balance is off by " + std::to_string(res.energy_error) + " of the impact energy (limit " +
                      std::to_string(o.max_energy_error) + "): these channels are not those of a physical leg; tighten " +
                      "solver.accuracy or shorten the fixed step (" + o.solver.integrator + ")";
    }
    if (res.completed && o.check_energy && o.warn_energy_error > 0 && res.energy_error > o.warn_energy_error) {
        char w[320];
        std::snprintf(w, sizeof w,
                      "the energy balance is off by %.2e of the impact energy (above %.0e): the integration is loose; "
                      "tighten solver.accuracy or shorten the fixed step (%s)",
                      res.energy_error, o.warn_energy_error, o.solver.integrator.c_str());
        res.warnings.push_back(w);
    }
    if (o.solver.fixed_step > dt && !dense) {
        char w[320];
        std::snprintf(w, sizeof w,
                      "the fixed step %.3g s is longer than the output interval %.3g s and dense output is off: every "
                      "step was cut to end at the next output time (steps of at most %.3g s)",
                      o.solver.fixed_step, dt, dt);
        res.warnings.push_back(w);
    }
    if (o.publisher) o.publisher->endRun({res.completed, res.failure, long(res.channels.sampleCount()), res.wall_s});
    return res;
}

RunResult runScenario(const Scenario& sc, const ChannelTable& table, std::function<void(const RunProgress&)> progress) {
    return runScenario(sc, table, std::move(progress), nullptr);
}

RunResult runScenario(const Scenario& sc, const ChannelTable& table, std::function<void(const RunProgress&)> progress,
                      stream::ChannelPublisher* publisher, int publish_every) {
    std::unique_ptr<Leg> built;
    try {
        built.reset(new Leg(readModelFile(sc.model_file), sc.leg));
    } catch (const Error& e) {
        // What the scenario asks of the model (locks, options, overrides) fails here: say which scenario.
        throw Error("scenario " + sc.file + ": " + e.what());
    }
    const Leg& leg = *built;
    RunOptions o;
    o.duration = sc.duration;
    o.output_rate = sc.output_rate;
    o.solver = sc.solver;
    o.progress = std::move(progress);
    o.publisher = publisher;
    o.publish_every = publish_every;
    o.scenario = sc.name;
    RunResult r = simulate(leg, table, o);
    r.channels.test_name = sc.name;
    return r;
}

}  // namespace thorlx
