#pragma once
/// @file leg.h
/// The THOR-LX leg as a Simbody system, built from a model file and a
/// configuration (what a scenario or a host asks for: options switched on,
/// joints locked, the foot positioned, an impactor, applied loads).
///
/// Building: links joined by fixed joints become one rigid body (fewer bodies,
/// faster evaluations), except at load cells, which stay split at their
/// measuring plane and joined by a Weld whose reaction is the cell's wrench. A
/// locked revolute or prismatic joint becomes fixed at its lock value. The knee
/// clevis link (the URDF root) is welded to Ground at the origin.
///
/// Measurements are "quantities" named as in data/channels/thorlx_channels.csv
/// (e.g. "lower_load_cell.Fz"), all in SI with SAE J211 polarity; see
/// getQuantityNames() and docs/channels.md.

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Simbody.h>

#include "thorlx/model_description.h"

namespace thorlx {

class ForceElement;
class AchillesCable;
class HostKneeMount;
class HostLoads;

/// A guided rigid impactor (pendulum face), translating along its travel direction.
struct ImpactorSpec {
    double mass = 5.0;               ///< kg
    double face_diameter = 0.0635;   ///< m
    double speed = 5.0;              ///< initial speed along direction, m/s
    /// The impactor's centre line passes through this point, given in the frame
    /// of the ankle's top (the lower tibia), relative to the ankle centre site, m.
    SimTK::Vec3 aim_offset{0};
    SimTK::UnitVec3 direction{0, 0, -1};  ///< travel direction in Ground (default: up the tibia)
    double initial_gap = 0.001;      ///< distance from the face to the first pad it will hit, m
};

/// A moment applied about a joint's axis, piecewise linear in time (quasi-static tests).
struct AppliedJointMoment {
    std::string joint;
    std::vector<double> time;    ///< s, increasing
    std::vector<double> moment;  ///< N m, on the joint's child about the joint axis (N along a prismatic one)
    /// false: a moment from outside on the child (a test machine; revolute joints only);
    /// true: a generalized force inside the joint, between parent and child, on a revolute
    /// or prismatic joint (how a diagnosis probes a missing force on a mobility).
    bool inside_joint = false;
};

/// A prescribed translation of the knee clevis (a sled, a host's knee motion):
/// displacement of the knee pivot from its built position, in Ground, as a
/// smooth (C1, monotone-cubic per axis) function of time; held beyond the table.
struct KneeMotion {
    std::vector<double> time;               ///< s, increasing, >= 2 points
    std::vector<SimTK::Vec3> displacement;  ///< m
};

struct LegConfiguration {
    std::map<std::string, bool> options;            ///< model options (thorlx:option) switched on/off
    std::map<std::string, double> joint_positions;  ///< initial joint coordinates (rad or m)
    std::map<std::string, double> locked_joints;    ///< joints welded at this coordinate
    std::map<std::string, double> parameters;       ///< overrides by path "element.param", SI
    /// Force elements added to the model file's (SI values), e.g. the generic probes
    /// a diagnosis uses to describe a residual; their names must be new.
    std::vector<ForceElementDescription> extra_forces;
    /// Optional SI dimension of a value above, keyed "parameters.<path>" or
    /// "joints.<joint>" (e.g. "N/m", "rad"): when given, the leg checks it against
    /// the model (a stiffness given in deg is an error, not a silent conversion).
    std::map<std::string, std::string> dimensions;
    bool dissipation = true;       ///< false: every element drops its dissipative part
    SimTK::Vec3 gravity{0};        ///< m/s^2 in Ground (J211: +Z down); zero unless a scenario turns it on
    std::optional<ImpactorSpec> impactor;
    std::vector<AppliedJointMoment> applied_moments;
    /// Without one the knee clevis is welded to Ground.
    std::optional<KneeMotion> knee_motion;
    /// The knee clevis rides a host's mount (embedding, thorlx/embed): six degrees of
    /// freedom whose motion a host prescribes segment by segment (HostKneeMount,
    /// thorlx/host_knee_mount.h). Exclusive with knee_motion.
    bool host_knee_mount = false;
    /// Loads a host applies to the leg's bodies (embedding: its contact forces), held in
    /// the State (HostLoads, thorlx/forces/host_loads.h); their power is external work.
    bool host_loads = false;
};

class Leg {
public:
    Leg(ModelDescription model, LegConfiguration config);
    ~Leg();
    Leg(const Leg&) = delete;
    Leg& operator=(const Leg&) = delete;

    const SimTK::MultibodySystem& getSystem() const;
    SimTK::MultibodySystem& updSystem();
    const SimTK::SimbodyMatterSubsystem& getMatter() const;
    /// The positioned leg with the impactor at its initial speed, realized to Velocity.
    const SimTK::State& getInitialState() const;
    /// The model as built: the file's plus the configuration's added elements, overrides applied.
    const ModelDescription& getModel() const;
    const LegConfiguration& getConfiguration() const;
    /// Whether an element of getModel() is part of this leg (its model option is on).
    bool isForceEnabled(const ForceElementDescription& fe) const;
    /// The elements' filters of recorded readings for one run, output interval
    /// @p sample_interval (s): (quantity, filter) pairs, fresh filters each call, in
    /// model-file order (thorlx/element_type.h, ElementType::reading).
    std::vector<std::pair<std::string, std::function<double(double, double)>>> makeReadingFilters(double sample_interval) const;

    /// Total mass of the leg's bodies (impactor excluded), kg.
    double calcLegMass() const;

    // Energies, J (need Stage::Velocity; dissipated and external are integrated states).
    double calcKineticEnergy(const SimTK::State& s) const;
    double calcStoredEnergy(const SimTK::State& s) const;   ///< elastic + gravity
    double calcDissipatedEnergy(const SimTK::State& s) const;
    double calcExternalWork(const SimTK::State& s) const;
    /// Adds work done on the leg outside the integration (a host's knee mount jumping to a
    /// new motion, say a leg set riding a sled) to the external work in s, J.
    void addExternalWork(SimTK::State& s, double work) const;
    /// Energy a run should account for: the initial kinetic energy, or the largest external work.
    std::vector<std::string> getForceElementNames() const;
    const ForceElement* findForceElement(const std::string& name) const;

    /// Names of every quantity this leg can measure (depends on what was built).
    std::vector<std::string> getQuantityNames() const;
    bool hasQuantity(const std::string& name) const;

    /// Evaluates a fixed list of quantities on states realized to Acceleration,
    /// computing shared work (the load-cell reactions) once per state.
    class Sampler {
    public:
        const std::vector<std::string>& names() const { return names_; }
        /// The stage the state must be realized to before sample(): Acceleration when a
        /// quantity reads accelerations, forces or load-cell reactions, else less.
        SimTK::Stage stage() const { return stage_; }
        /// out must hold names().size() values. Not for two threads at once (its scratch).
        void sample(const SimTK::State& s, double* out) const;

    private:
        friend class Leg;
        const Leg* leg_ = nullptr;
        std::vector<std::string> names_;
        std::vector<int> index_;
        bool needs_reactions_ = false;
        SimTK::Stage stage_ = SimTK::Stage::Model;
        mutable SimTK::Vector_<SimTK::SpatialVec> reactions_;  // scratch: no allocation per sample
    };
    /// Throws naming the quantity if this leg does not have it.
    Sampler makeSampler(const std::vector<std::string>& names) const;
    /// One quantity on one state (convenient, not fast).
    double calcQuantity(const SimTK::State& s, const std::string& name) const;

    /// The mobilized body carrying a model link (after merging), and the link
    /// frame in that body's frame.
    const SimTK::MobilizedBody& getBodyOfLink(const std::string& link, SimTK::Transform* X_BL = nullptr) const;
    bool hasLink(const std::string& link) const;
    const SimTK::MobilizedBody* getImpactorBody() const;
    /// The knee clevis body (the root): welded to Ground, on a prescribed translation or on a host's mount.
    const SimTK::MobilizedBody& getKneeMountBody() const;
    /// With host_knee_mount, the mount's Motion (its segment is in the State); else nullptr.
    const HostKneeMount* getHostKneeMount() const;
    /// With host_loads, the force element carrying the host's loads; else nullptr.
    const HostLoads* getHostLoads() const;

    struct Impl;  ///< internal (src/sim/leg_impl.h)

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace thorlx
