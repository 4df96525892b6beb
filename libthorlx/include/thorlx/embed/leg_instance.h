#pragma once
/// @file leg_instance.h
/// The leg inside a host code (a crash code, a multibody code, a test rig):
/// one LegInstance owns a Leg, its integrator and its current State.
///
/// Two ways to couple it (docs/embedding.md):
///
/// - Co-simulation: the leg integrates itself. Each host step the host sets its
///   inputs (setKneeTarget: the knee clevis pose and twist; setLinkLoad: its
///   contact forces on named links), calls advanceTo(host time) and reads the
///   outputs (getKneeWrench, link poses and velocities for its contact search,
///   channels, energies). The leg integrates with its own integrator (chosen by
///   name in SolverOptions) and its own step: with Options::leg_step = 0 it
///   integrates to every host time; with leg_step > 0 it advances in whole leg
///   steps only (a host stepping at 1 us pays for a leg step every 10 to 100 of
///   its steps), and between them its outputs hold.
/// - Derivative mode: the host integrates. It reads the state vector y
///   (getStateSize, getState), sets it (setState) and asks for its derivative
///   (calcStateDerivative: Simbody's realize to Acceleration, then ydot); inputs
///   and outputs are the same functions. advanceTo is not used.
/// The first advanceTo or setState fixes the mode; mixing them is an error.
///
/// Inputs are held: a knee target, a link load stays until set again. Set
/// between calls, they take effect where the leg next integrates (co-simulation:
/// the start of the next integration; derivative mode: the next setState or
/// calcStateDerivative). Everything is SI, Ground frame of the leg (J211: X
/// forward, Z down; the knee clevis at the origin as built).
///
/// Threads: a LegInstance has no shared or global state; independent instances
/// may run in parallel threads, one thread per instance at a time.
///
/// Errors are thrown as EmbedError (a thorlx::Error) whose kind() says what
/// went wrong; the C ABI (thorlx_plugin.h) turns them into codes.

#include <memory>
#include <string>
#include <vector>

#include <Simbody.h>

#include "thorlx/channel_set.h"
#include "thorlx/channel_table.h"
#include "thorlx/error.h"
#include "thorlx/leg.h"
#include "thorlx/model_description.h"
#include "thorlx/scenario.h"
#include "thorlx/solver_options.h"

namespace thorlx::embed {

class EmbedError : public Error {
public:
    enum Kind {
        InvalidArgument,  ///< a value that is not finite, out of range or malformed
        NotFound,         ///< an unknown link, site, quantity or channel
        WrongOrder,       ///< a call that does not fit the leg's mode or configuration
        Solver,           ///< the integration failed (the instance is unusable afterwards)
    };
    EmbedError(Kind kind, const std::string& what) : Error(what), kind_(kind) {}
    Kind kind() const { return kind_; }

private:
    Kind kind_;
};

/// The leg's energies, J (see Leg): kinetic + stored + dissipated = initial + external work + balance error.
struct Energies {
    double kinetic = 0;
    double stored = 0;         ///< elastic + gravity
    double dissipated = 0;
    double external_work = 0;  ///< by the knee mount's prescribed motion, the host's loads, applied moments
    double balance_error = 0;
};

class LegInstance {
public:
    struct Options {
        /// The integrator by name and its settings. For a host stepping at a few microseconds
        /// a fixed step (e.g. rk3 at the leg step) is cheapest and makes runs repeatable.
        SolverOptions solver;
        /// s. 0: the leg integrates to every host time given to advanceTo. > 0: it advances
        /// in whole leg steps only: after advanceTo(t) its time is the last multiple of
        /// leg_step not after t, and its outputs hold until the next multiple is reached.
        double leg_step = 0;
        /// Hz. The channel row is recorded at t = i / output_rate (the leg stops its
        /// integrator exactly there, as thorlx-sim does); 0 records nothing.
        double output_rate = 10000;
        /// Empty when valid, else the reason naming the field.
        std::string validate() const;
    };

    /// Builds the leg. config.host_loads is switched on (the host's loads start at zero);
    /// config.host_knee_mount decides whether the host moves the knee. The channels are the
    /// table's rows for the model's side that this leg has. Throws thorlx::Error for a
    /// model that does not build, EmbedError(InvalidArgument) for bad options.
    LegInstance(ModelDescription model, LegConfiguration config, const ChannelTable& table, Options options);
    /// The scenario's model, configuration, solver and output rate.
    static std::unique_ptr<LegInstance> fromScenario(const Scenario& scenario, const ChannelTable& table);
    ~LegInstance();
    LegInstance(const LegInstance&) = delete;
    LegInstance& operator=(const LegInstance&) = delete;

    const Leg& getLeg() const;
    const Options& getOptions() const;

    // ---- links and sites --------------------------------------------------------------
    /// The model's links that are part of this leg, in model order; an index is a position here.
    const std::vector<std::string>& getLinkNames() const;
    /// Throws EmbedError(NotFound) listing the links.
    int findLink(const std::string& link) const;
    /// A model site as (link index, position in the link frame, m). Throws EmbedError(NotFound).
    int findSite(const std::string& site, SimTK::Vec3& p_L) const;

    // ---- inputs (both modes) ------------------------------------------------------------
    /// True when the knee rides a host's mount (LegConfiguration::host_knee_mount).
    bool hasHostKneeMount() const;
    /// The knee clevis shall have pose X_GK and twist (w_GK, v_GK: angular velocity and
    /// velocity of its origin, in Ground) at time t. From where the leg next integrates, the
    /// knee moves from its current pose and rate to this one along a cubic per coordinate,
    /// then on at the target's rates (HostKneeMount). A target at or before the leg's current
    /// time takes effect at once (co-simulation mode): the knee jumps to it, the rest of the
    /// leg keeps its motion relative to the knee; before the first advanceTo this sets the
    /// initial knee motion (a leg already riding a sled). Needs the host mount (else WrongOrder).
    void setKneeTarget(double t, const SimTK::Transform& X_GK, const SimTK::Vec3& w_GK, const SimTK::Vec3& v_GK);
    /// The host's load on a link: force_G (N, Ground) at the point p_L (m, link frame,
    /// fixed on the link) and a moment moment_G (N m, Ground). Replaces the link's previous
    /// load; held until set again or cleared.
    void setLinkLoad(int link, const SimTK::Vec3& p_L, const SimTK::Vec3& force_G,
                     const SimTK::Vec3& moment_G = SimTK::Vec3(0));
    void clearLoads();

    // ---- co-simulation mode ---------------------------------------------------------------
    /// Integrates to host time t (or to the last leg step boundary not after it), recording
    /// the channel row at every output time passed. t earlier than the leg's time is an
    /// error; equal (or not yet at the next leg step) does nothing. An integrator failure
    /// throws EmbedError(Solver) and leaves the instance unusable.
    void advanceTo(double t);

    // ---- derivative mode ---------------------------------------------------------------
    /// Length of y: the generalized coordinates, speeds and auxiliary states (the tibia's
    /// viscoelastic state, the energy ledger) in Simbody's order.
    int getStateSize() const;
    /// The current time and state vector (y must hold getStateSize() values).
    void getState(double& t, double* y) const;
    /// Sets the current time and state. The knee mount's coordinates are prescribed: their
    /// entries of y are overwritten from the mount's motion at t.
    void setState(double t, const double* y);
    /// ydot at the current state (with the inputs as set): getStateSize() values.
    void calcStateDerivative(double* ydot);

    // ---- outputs (both modes; at the leg's current time) -------------------------------------
    double getTime() const;
    /// The wrench the leg applies to the host's knee mount at the clevis origin, in Ground:
    /// moment (N m) then force (N). Apply it to the host's model; it is minus the mount's
    /// reaction on the leg (Simbody's mobilizer reaction of the knee body).
    SimTK::SpatialVec getKneeWrench() const;
    /// Pose of a link frame in Ground.
    SimTK::Transform getLinkPose(int link) const;
    /// Angular velocity of a link and velocity of its frame origin, in Ground.
    SimTK::SpatialVec getLinkVelocity(int link) const;
    /// Position and velocity in Ground of a point fixed on a link (p_L in the link frame).
    void findPointKinematics(int link, const SimTK::Vec3& p_L, SimTK::Vec3& p_G, SimTK::Vec3& v_G) const;
    Energies getEnergies() const;

    /// The channels (table rows) this leg writes, in order.
    const std::vector<ChannelSpec>& getChannels() const;
    /// The channel row at the current time (getChannels().size() values). A channel the
    /// model gives an instrument's dynamics (a reading effect: sensor_dynamics, a
    /// plugin's reading) holds its last recorded value: the filter advances at the
    /// output samples, as in thorlx::simulate. The recording needs output_rate > 0 then.
    void getChannelValues(double* row) const;
    /// The rows recorded at the output rate so far (co-simulation mode).
    const ChannelSet& getRecordedChannels() const;
    /// Any quantity of the leg (Leg::getQuantityNames) by index; findQuantity throws NotFound.
    int findQuantity(const std::string& name) const;
    double getQuantity(int index) const;

    /// The current State (realized as far as the last call needed).
    const SimTK::State& getCurrentState() const;
    /// Integrator statistics: steps taken and derivative evaluations.
    long getStepCount() const;
    long getRealizationCount() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace thorlx::embed
