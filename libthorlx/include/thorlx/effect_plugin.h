#pragma once
/// @file effect_plugin.h
/// Effects of your own, without changing the library: a shared library (an
/// "effect plugin") adds force element types that a model file then uses like
/// the built-in ones. Every tool (thorlx-sim, -compare, -calibrate, -diagnose,
/// the embedding API) loads the plugins a model file names when it builds the
/// leg, so the same file works everywhere.
///
/// In the model file (docs/diagnose.md, "Effects of your own"):
///   <thorlx:plugin name="my_effects" library="my_effects" source="..."/>
///   <thorlx:force type="my_damper" name="tibia_bushing_damper" joint="tibia_slider">
///     <thorlx:param name="damping" value="0" unit="N*s/m" source="..."/>
///   </thorlx:force>
///   <thorlx:candidate name="tibia_bushing_damping" strength="tibia_bushing_damper.damping"
///                     probe="200" lower="0" upper="5000" unit="N*s/m" kind="damping"
///                     where="tibia slider" description="..."/>
/// `library` is a path (relative to the model file) or a bare name N, found as
/// libN.so in: the directories of $THORLX_PLUGIN_PATH, the model file's
/// directory, libthorlx's own plugin directory (build tree, then install).
///
/// In the plugin (see libthorlx/plugins/bushing_damper/bushing_damper.cpp for a complete one):
///   THORLX_EFFECT_PLUGIN(registry) {
///       registry.add({"my_damper", "a viscous damper on a joint", {{"damping", "N*s/m"}}, {"joint"},
///                     [](const thorlx::EffectBuildContext& c) -> thorlx::ForceElement* { ... }});
///   }
/// An effect must reduce exactly to the base model at zero strength: return
/// nullptr from `build` then (no element: the system, its state and so the
/// integrator's steps stay those of the base model). Its element reports
/// stored energy (calcPotentialEnergy) and dissipated power
/// (calcDissipatedPower) so that the leg's energy balance still closes.
///
/// An effect type may take curves (`curves`, read with EffectBuildContext::curve),
/// read the whole model (EffectBuildContext::model), and act on a measured
/// channel instead of the mechanics (`reading`). Out of tree, build it
/// with the installed package's thorlx_add_effect_plugin(NAME sources...)
/// (docs/diagnose.md, "Effects of your own").
///
/// Compatibility: a plugin is C++ and must be built against the same libthorlx
/// headers (THORLX_EFFECT_PLUGIN_ABI_VERSION) and the same Simbody with the
/// same compiler; the loader refuses another ABI version by name.

#include <functional>
#include <string>
#include <vector>

#include <Simbody.h>

#include "thorlx/forces/force_element.h"
#include "thorlx/forces/tabulated_curve.h"
#include "thorlx/model_description.h"

/// Changes whenever this header changes incompatibly.
#define THORLX_EFFECT_PLUGIN_ABI_VERSION 2

namespace thorlx {

/// What an effect sees of the leg while it is built. Every accessor checks its
/// input and throws an Error naming the model file, the element and its line.
class EffectBuildContext {
public:
    virtual ~EffectBuildContext() = default;
    /// The element as the model file describes it (name, parameters, attributes).
    virtual const ForceElementDescription& element() const = 0;
    /// A declared parameter in SI, checked against [lo, hi].
    virtual double parameter(const std::string& name, double lo = -SimTK::Infinity,
                             double hi = SimTK::Infinity) const = 0;
    /// The body a revolute or prismatic joint moves (named by the element's
    /// attribute `attribute`), its coordinate that joint's q; nullptr when the
    /// joint is locked in this configuration (the effect then has nothing to act on).
    virtual const SimTK::MobilizedBody* jointBody(const std::string& attribute) const = 0;
    /// The body a site (named by attribute `attribute`) is fixed on, and the site's frame on it.
    virtual const SimTK::MobilizedBody& siteBody(const std::string& attribute, SimTK::Transform& X_BS) const = 0;
    /// A declared curve of the element (<thorlx:curve name=...> inside it), in SI, as
    /// the library's monotone-cubic table (thorlx/forces/tabulated_curve.h).
    virtual TabulatedCurve curve(const std::string& name) const = 0;
    /// The whole model as built (the file's elements, parameters and curves, overrides
    /// applied): an effect may read another element's curve, e.g. a stop's.
    virtual const ModelDescription& model() const = 0;
    virtual SimTK::GeneralForceSubsystem& forces() const = 0;
    virtual const ForceElementOptions& options() const = 0;
    /// Throws an Error naming the file, element and line, followed by `what`.
    [[noreturn]] virtual void fail(const std::string& what) const = 0;
};

/// One parameter an effect type takes: its name and canonical SI unit, e.g.
/// {"damping", "N*s/m"}; the file may use any unit of that dimension.
struct EffectParameterSpec {
    std::string name;
    std::string dimension;
};

/// A reading effect's filter for one run: the recorded value of its quantity at
/// output time t (s) from the value the leg gives, sample by sample in time order
/// (causal; it may keep state: a fresh one is made for every run).
using ReadingFilter = std::function<double(double t, double value)>;

/// A force element type a plugin adds.
struct EffectType {
    std::string type;                             ///< the model file's type="..."
    std::string description;
    std::vector<EffectParameterSpec> parameters;  ///< exactly these, no others
    std::vector<std::string> attributes;          ///< exactly these references (joint, site ...)
    /// Builds the element (Simbody owns it from then on), or returns nullptr
    /// when it has no effect (zero strength, or nothing to act on).
    std::function<ForceElement*(const EffectBuildContext&)> build;
    std::vector<std::string> curves;              ///< exactly these curves (none if empty)
    /// A sensor effect (an amplifier's saturation, a drift ...): given the element as
    /// built (SI values), makes the run's filter of the recorded reading of the quantity
    /// its attribute "quantity" names (declare it in `attributes`); an empty filter is
    /// none (zero strength). `build` still checks the element and returns nullptr.
    std::function<ReadingFilter(const ForceElementDescription& element)> reading;
};

/// The types one plugin registers.
class EffectRegistry {
public:
    void add(EffectType t) { types_.push_back(std::move(t)); }
    const EffectType* find(const std::string& type) const {
        for (const EffectType& t : types_)
            if (t.type == type) return &t;
        return nullptr;
    }
    const std::vector<EffectType>& types() const { return types_; }

private:
    std::vector<EffectType> types_;
};

}  // namespace thorlx

/// Defines a plugin's two entry points; the body registers its types:
///   THORLX_EFFECT_PLUGIN(registry) { registry.add({...}); }
#define THORLX_EFFECT_PLUGIN(registry_name)                                                          \
    extern "C" __attribute__((visibility("default"))) int thorlx_effect_plugin_abi_version() {        \
        return THORLX_EFFECT_PLUGIN_ABI_VERSION;                                                       \
    }                                                                                                 \
    extern "C" __attribute__((visibility("default"))) void thorlx_register_effects(                  \
        thorlx::EffectRegistry& registry_name)
