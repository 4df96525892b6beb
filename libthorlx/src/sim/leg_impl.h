#pragma once
// Internals of thorlx::Leg shared by the body builder (leg.cpp), the force
// builder (force_builder.cpp) and the quantity table (leg_quantities.cpp).

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/energy_ledger.h"
#include "thorlx/element_type.h"
#include "thorlx/forces/applied_joint_moment.h"
#include "thorlx/forces/host_loads.h"
#include "thorlx/leg.h"

namespace thorlx {

struct LinkPlacement {
    SimTK::MobilizedBodyIndex body;
    SimTK::Transform X_BL;  ///< link frame in the body frame
};

struct LoadCellPlacement {
    std::string name;                  ///< "upper" / "lower"
    SimTK::MobilizedBodyIndex child;   ///< the body below the weld
    SimTK::MobilizedBodyIndex parent;
    SimTK::Transform X_PF;             ///< cell frame (measuring plane) in the parent body
};

struct MovingJoint {
    const JointDescription* joint;
    SimTK::MobilizedBodyIndex body;    ///< the Pin or Slider body
    bool revolute;
};

struct Leg::Impl {
    ModelDescription model;
    LegConfiguration config;
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    SimTK::State initial_state;

    std::map<std::string, LinkPlacement> links;        // present links only
    std::vector<LoadCellPlacement> load_cells;         // active cells
    std::map<std::string, MovingJoint> moving_joints;  // unlocked revolute / prismatic
    std::map<std::string, double> locked_joints;       // joint -> locked coordinate
    SimTK::MobilizedBodyIndex impactor;                // invalid when none
    SimTK::MobilizedBodyIndex knee_mount;              // the root body (welded or prescribed)
    const HostKneeMount* host_mount = nullptr;         // with config.host_knee_mount (owned by Simbody)
    const HostLoads* host_loads = nullptr;             // with config.host_loads (owned by Simbody)
    SimTK::Vec3 impactor_line_origin{0};               // a point of the impactor's guide line, Ground
    double leg_mass = 0;
    std::map<std::string, SimTK::MobilizedBodyIndex> attached_bodies;  // element name -> its attached_body's body

    // The model's enabled force element entries with their types (built-in or a
    // plugin's), in file order, each checked against its type's declaration.
    struct TypedElement {
        const ForceElementDescription* element;
        const ElementType* type;
    };
    std::vector<TypedElement> typed_elements;
    ForceElementOptions element_options;
    // Force elements, owned by Simbody (Force::Custom takes the pointer).
    std::vector<ForceElement*> elements;
    std::vector<const AppliedMoment*> applied;
    const sim::EnergyLedger* ledger = nullptr;
    double initial_energy = 0;
    SimTK::Vec3 gravity{0};  // what the accelerometers subtract

    // Measurements: each probe reads a state realized to its stage and the work
    // several probes share, done at most once per state (SampleInputs).
    struct SampleInputs {
        SampleInputs(const SimTK::MultibodySystem& sys, const SimTK::Vector_<SimTK::SpatialVec>& r)
            : system(sys), reactions(r) {}
        const SimTK::MultibodySystem& system;
        const SimTK::Vector_<SimTK::SpatialVec>& reactions;  // mobilizer reactions, in Ground at each body's M frame
        double kinetic(const SimTK::State& s) const;    // J, computed on first use
        double potential(const SimTK::State& s) const;  // J, computed on first use
    private:
        mutable double kinetic_ = std::numeric_limits<double>::quiet_NaN();
        mutable double potential_ = std::numeric_limits<double>::quiet_NaN();
    };
    using Probe = std::function<double(const SimTK::State&, const SampleInputs&)>;
    std::vector<std::string> quantity_names;
    std::vector<Probe> probes;
    std::vector<bool> probe_needs_reactions;
    std::vector<SimTK::Stage> probe_stage;  // the stage each probe's state must be realized to
    void buildQuantities();  // leg_quantities.cpp
    /// A probe of a function of the state alone needs Velocity; anything that reads
    /// accelerations or forces (reactions: the mobilizer reactions, too), Acceleration.
    void addQuantity(const std::string& name, Probe p, SimTK::Stage stage, bool needs_reactions = false);
    int quantityIndex(const std::string& name) const;
    /// Throws (naming the element) unless `name` could be a quantity of this model.
    void checkQuantityName(const ElementContext& c, const std::string& name, const char* attribute) const;

    bool optionOn(const std::string& option) const;
    bool forceEnabled(const ForceElementDescription& fe) const;
    bool linkPresent(const std::string& link) const;

    const SimTK::MobilizedBody& bodyOf(const std::string& link, SimTK::Transform* X_BL = nullptr) const;
    /// A site as (body, transform of the site frame in the body).
    const SimTK::MobilizedBody& siteOn(const std::string& site, SimTK::Transform& X_BS) const;
    [[noreturn]] void fail(const std::string& what) const;

    void resolveElementTypes();  // force_builder.cpp
    void applySetUpHooks();      // force_builder.cpp
    void buildBodies();
    void buildForces();          // force_builder.cpp
    void buildImpactor();
    SimTK::Transform linkInGroundAtZero(const std::string& link) const;
    void positionInitialState();
};

}  // namespace thorlx
