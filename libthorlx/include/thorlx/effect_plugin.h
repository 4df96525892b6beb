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
/// libN.so in: the directories of $THORLX_EFFECT_PLUGIN_PATH, the model file's
/// directory, libthorlx's own plugin directory (build tree, then install).
///
/// In the plugin (see libthorlx/effect_plugins/bushing_damper/bushing_damper.cpp for a complete one):
///   THORLX_EFFECT_PLUGIN(registry) {
///       registry.add({"my_damper", "a viscous damper on a joint", {{"damping", "N*s/m"}}, {"joint"},
///                     [](const thorlx::ElementBuildContext& c) -> thorlx::ForceElement* { ... }});
///   }
/// An effect must reduce exactly to the base model at zero strength: return
/// nullptr from `build` then (no element: the system, its state and so the
/// integrator's steps stay those of the base model). Its element reports
/// stored energy (calcPotentialEnergy) and dissipated power
/// (calcDissipatedPower) so that the leg's energy balance still closes.
///
/// An effect type may take curves (`curves`, read with ElementContext::curve),
/// read the whole model (ElementContext::model), add a degree of freedom at the
/// root (`root_axis`, then act on ElementBuildContext::rootBody), change the
/// set-up (`set_up`), scale a link's mass (`mass_scale`) and act on a measured
/// channel instead of the mechanics (`sensor_law`, `reading`). Out of tree, build it
/// with the installed package's thorlx_add_effect_plugin(NAME sources...)
/// (docs/diagnose.md, "Effects of your own").
///
/// Compatibility: a plugin is C++ and must be built against the same libthorlx
/// headers (THORLX_EFFECT_PLUGIN_ABI_VERSION) and the same Simbody with the
/// same compiler; the loader refuses another ABI version by name.

#include "thorlx/element_type.h"

/// Changes whenever this header or thorlx/element_type.h changes incompatibly.
#define THORLX_EFFECT_PLUGIN_ABI_VERSION 5  // 5: attached_body (ElementType) and attachedBody (ElementBuildContext); 4: joint_axis, inertia_scale, root_pivot

/// Defines a plugin's two entry points; the body registers its types:
///   THORLX_EFFECT_PLUGIN(registry) { registry.add({...}); }
#define THORLX_EFFECT_PLUGIN(registry_name)                                                          \
    extern "C" __attribute__((visibility("default"))) int thorlx_effect_plugin_abi_version() {        \
        return THORLX_EFFECT_PLUGIN_ABI_VERSION;                                                       \
    }                                                                                                 \
    extern "C" __attribute__((visibility("default"))) void thorlx_register_effects(                  \
        thorlx::ElementTypeRegistry& registry_name)
