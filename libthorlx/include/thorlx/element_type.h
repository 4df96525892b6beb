#pragma once
/// @file element_type.h
/// What a force element type is: the one registry entry that the library's own
/// types (tibia_compliance_spring, ankle_soft_stop, the diagnosis's families ...)
/// and an effect plugin's types (thorlx/effect_plugin.h) are both written as.
/// The leg builds a model file's <thorlx:force> entries through it alone: it
/// looks the type up, checks the entry against the declared parameters (name
/// and dimension), curves and attributes, then calls the hooks the type sets,
/// each at its stage of building the leg:
///
///   set_up      the test set-up as it was (before anything is built): the impactor
///   mass_scale  a link's mass and inertia factor (while the bodies are merged)
///   inertia_scale  its central inertia's factor where it differs from the mass's
///   root_axis   a degree of freedom at the root: the knee mount slides along
///               this Ground axis instead of being welded (a compliant fixture)
///   root_pivot  or turns about this Ground axis through the mount's origin
///   joint_axis  a rotation of a moving joint's axis in its joint frame (the axis
///               as built, a few degrees off its drawing)
///   attached_body  a part of a link's mass on a slider of its own (a loose part,
///               a ringing bracket): a body the leg adds, moved by `build`'s element
///   build       the force element, or none (nullptr)
///   sensor_law  a linear instrument error on the reading of a quantity
///   reading     a causal filter of the recorded reading of a quantity, per run
///
/// Every hook is optional; a type without any is only checked. Each hook must
/// leave the base model bit for bit at zero strength (return nullptr, a zero
/// axis, a scale of 1, the identity law, an empty filter).

#include <functional>
#include <string>
#include <vector>

#include <Simbody.h>

#include "thorlx/forces/force_element.h"
#include "thorlx/forces/tabulated_curve.h"
#include "thorlx/model_description.h"

namespace thorlx {

struct LegConfiguration;  // thorlx/leg.h

/// What a hook sees of its element and the model. Every accessor checks its
/// input and throws an Error naming the model file, the element and its line.
class ElementContext {
public:
    virtual ~ElementContext() = default;
    /// The element as the model file describes it (name, parameters, attributes).
    virtual const ForceElementDescription& element() const = 0;
    /// A declared parameter in SI, checked against [lo, hi].
    virtual double parameter(const std::string& name, double lo = -SimTK::Infinity,
                             double hi = SimTK::Infinity) const = 0;
    /// A declared curve of the element (<thorlx:curve name=...> inside it), in SI, as
    /// the library's monotone-cubic table (thorlx/forces/tabulated_curve.h).
    virtual TabulatedCurve curve(const std::string& name) const = 0;
    /// The whole model (the file's elements, parameters and curves, overrides
    /// applied): an element may read another element's entry, e.g. a stop's curve.
    virtual const ModelDescription& model() const = 0;
    /// The test being built (impactor, knee motion, options), set_up hooks applied.
    virtual const LegConfiguration& configuration() const = 0;
    /// Whether an element of the model is part of this configuration (enabled,
    /// not switched off by an option).
    virtual bool isEnabled(const ForceElementDescription& other) const = 0;
    /// Throws an Error naming the file, element and line, followed by `what`.
    [[noreturn]] virtual void fail(const std::string& what) const = 0;
};

/// What `build` sees besides: the leg's bodies, as built.
class ElementBuildContext : public ElementContext {
public:
    /// The joint the element's attribute `attribute` names (it exists and moves:
    /// revolute or prismatic; the element checks which kind it needs).
    virtual const JointDescription& joint(const std::string& attribute) const = 0;
    /// The body that joint moves, its coordinate the joint's q; nullptr when the
    /// joint is locked in this configuration (the element has nothing to act on).
    virtual const SimTK::MobilizedBody* jointBody(const std::string& attribute) const = 0;
    /// The body a site (named by attribute `attribute`) is fixed on, and the site's frame on it.
    virtual const SimTK::MobilizedBody& siteBody(const std::string& attribute, SimTK::Transform& X_BS) const = 0;
    /// The root body (the knee clevis). Its mobilizer is a weld to Ground, or,
    /// when an element's root_axis is set, a slider along that axis (one q, m).
    virtual const SimTK::MobilizedBody& rootBody() const = 0;
    /// The body the element's attached_body hook added (a slider on its link, one q in m),
    /// nullptr when it added none (zero strength, or the type has no such hook).
    virtual const SimTK::MobilizedBody* attachedBody() const = 0;
    /// The impactor's body (a slider along its travel), nullptr when the test has none.
    virtual const SimTK::MobilizedBody* impactorBody() const = 0;
    /// An element built before this one (model-file order), nullptr if none of
    /// that name was built (switched off, zero strength, or not yet written).
    virtual const ForceElement* builtElement(const std::string& name) const = 0;
    /// The leg's total mass, kg (to state a damping as a ratio of critical).
    virtual double legMass() const = 0;
    virtual SimTK::GeneralForceSubsystem& forces() const = 0;
    virtual const ForceElementOptions& options() const = 0;
};

/// One parameter an element type takes: its name and canonical SI unit, e.g.
/// {"damping", "N*s/m"}; the file may use any unit of that dimension.
struct ElementParameterSpec {
    std::string name;
    std::string dimension;
};

/// A reading effect's filter for one run: the recorded value of its quantity at
/// output time t (s) from the value the leg gives, sample by sample in time order
/// (causal; it may keep state: a fresh one is made for every run).
using ReadingFilter = std::function<double(double t, double value)>;

/// A linear instrument error on the reading x of the element's quantity:
///   reading = gain (x + cross_talk y) + offset,
/// y the raw reading of `source`, another quantity of the same transducer
/// (empty: none). Applied before anything is derived from the reading, so a
/// channel computed from it (the dorsi moment from the lower cell) carries it.
struct SensorLaw {
    double gain = 1;
    double offset = 0;          ///< in the quantity's SI unit
    std::string source;
    double cross_talk = 0;      ///< quantity's unit per source's unit
    bool isIdentity() const { return gain == 1 && offset == 0 && cross_talk == 0; }
};

/// A part of a link's mass that moves on its own (ElementType::attached_body): a point
/// mass on a slider at the link's centre of mass along `axis` (the link's frame); the
/// link keeps the rest of its mass, its inertia as filed, so the leg's mass is unchanged.
struct AttachedBody {
    std::string link;
    double mass_fraction = 0;  ///< of the link's mass, in [0, 0.9]; 0 is none
    SimTK::Vec3 axis{1, 0, 0};
};

/// A force element type: what a model file's type="..." means.
struct ElementType {
    std::string type;                              ///< the model file's type="..."
    std::string description;
    std::vector<ElementParameterSpec> parameters;  ///< exactly these, no others
    std::vector<std::string> attributes;           ///< exactly these references (joint, site ...)
    /// Builds the element (Simbody owns it from then on), or returns nullptr when
    /// it has no force (zero strength, nothing to act on, or a type that acts
    /// through another hook). Also where the element's values are range-checked:
    /// it is called for every enabled element of the type.
    std::function<ForceElement*(const ElementBuildContext&)> build;
    std::vector<std::string> curves;               ///< exactly these curves (none if empty)
    /// A sensor effect (an amplifier's saturation, a drift, a lag ...): makes the
    /// run's filter of the recorded reading of the quantity its attribute
    /// "quantity" names (declare it in `attributes`), given the output interval
    /// (s); an empty filter is none.
    std::function<ReadingFilter(const ElementContext&, double sample_interval)> reading;
    /// When the parameters' dimensions depend on the element (a joint's kind, the
    /// quantity's unit): the spec for this element, used instead of `parameters`.
    std::function<std::vector<ElementParameterSpec>(const ElementContext&)> parameters_of;
    /// Changes the test set-up (the impactor's mass, speed, aim) before the leg is built.
    std::function<void(const ElementContext&, LegConfiguration&)> set_up;
    /// The factor on a link's mass and inertia (1: unchanged); factors of several elements multiply.
    std::function<double(const ElementContext&, const std::string& link)> mass_scale;
    /// The factor on a link's inertia about its centre of mass where it is not the mass's
    /// (a type that sets mass_scale alone scales both alike): 1 for a mass added at the
    /// centre of mass. Used only beside mass_scale.
    std::function<double(const ElementContext&, const std::string& link)> inertia_scale;
    /// A new degree of freedom at the root: the unit Ground axis the knee mount
    /// slides along (zero: welded, as in the base model). One element per leg may
    /// set it, and only while the knee is mounted on Ground; `build` then acts on
    /// rootBody() (a spring, a damper, a stop).
    std::function<SimTK::Vec3(const ElementContext&)> root_axis;
    /// The rotational twin of root_axis: the knee mount turns about this Ground axis
    /// through its origin (the knee clevis frame, where the weld was) instead of being
    /// welded (zero: welded). One root degree of freedom per leg, of either kind, under
    /// the same rules; `build` then acts on rootBody() (its one coordinate in rad).
    std::function<SimTK::Vec3(const ElementContext&)> root_pivot;
    /// The rotation of a moving joint's axis, in the joint frame (identity: as drawn);
    /// rotations of several elements compose, in model-file order.
    std::function<SimTK::Rotation(const ElementContext&, const JointDescription& joint)> joint_axis;
    /// A linear instrument error on the quantity its attribute "quantity" names.
    std::function<SensorLaw(const ElementContext&)> sensor_law;
    /// A part of a link's mass on a slider of its own (mass_fraction 0: none, the link as
    /// filed, bit for bit); `build` then acts on attachedBody().
    std::function<AttachedBody(const ElementContext&)> attached_body;
};

/// A set of element types: the library's built-ins, or what one plugin registers.
class ElementTypeRegistry {
public:
    void add(ElementType t) { types_.push_back(std::move(t)); }
    const ElementType* find(const std::string& type) const {
        for (const ElementType& t : types_)
            if (t.type == type) return &t;
        return nullptr;
    }
    const std::vector<ElementType>& types() const { return types_; }

private:
    std::vector<ElementType> types_;
};

}  // namespace thorlx
