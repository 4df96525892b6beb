#pragma once
/// @file candidate_effect.h
/// The catalogue of candidate effects a diagnosis screens: each is one or more
/// model-file parameters that are zero in the base model (where the effect
/// reduces exactly to the base model, tested bit for bit) and a physical probe
/// strength for the secant sensitivity (friction and free play have no
/// derivative at zero).

#include <string>
#include <vector>

#include "thorlx/leg.h"
#include "thorlx/model_description.h"

namespace thorlx::diagnose {

struct CandidateEffect {
    std::string name;          ///< e.g. "achilles_hysteresis"
    std::string description;
    std::string strength;      ///< the parameter path that is the effect's strength
    double probe = 0;          ///< SI, a small physical strength for screening
    double lower = 0, upper = 0;  ///< SI bounds of the strength
    std::string option;        ///< a model option it needs switched on ("" if none)
    std::string kind;          ///< stiffness, damping, friction, hysteresis, inertia, offset, gain
    std::string where;         ///< joint or channel it acts at
    std::vector<std::string> lookalikes;  ///< documented look-alike effects
    /// Generic discrepancy families (discrepancy_families.h): the family's name
    /// ("series compliance", "stop free play" ...; "" for a named effect) and the
    /// elements it adds to the model, at zero strength (none for a named effect,
    /// whose parameter the model file already has).
    std::string family;
    std::vector<ForceElementDescription> adds;
    /// Parameters refitted in place of the strength (empty: the strength alone): a
    /// learned law's coefficients, which the refit moves independently, its scale (the
    /// strength, screened) then held at 1. Each starts at value times the screened
    /// strength, within [lower, upper] (SI).
    struct RefitParameter {
        std::string path;
        double value = 0, lower = 0, upper = 0;
        /// A shape parameter (a frequency, a damping ratio, where the strength is the form's
        /// size): the refit starts at value itself, not times the screened strength, and
        /// where the effect is taken away (its strength 0) it keeps its value.
        bool shape = false;
    };
    std::vector<RefitParameter> refit_parameters;
    /// Strengths (SI, within [lower, upper]) screened beside the probe, for an effect
    /// whose response is far from linear in its strength: a compliance whose resonance
    /// moves with it, a tilted axis (the residual even in the tilt to first order). Each
    /// costs one simulation a test; the one that leaves the least residual after what the
    /// base parameters absorb seeds the refit when it explains more than the probe's
    /// linear read-out. Empty: the probe alone.
    std::vector<double> scan;
    /// A deep scan: the base is refitted at each scanned strength (the effect's give taken
    /// up by the base parameters far from linearly, e.g. a fixture turning, which a fit
    /// without it puts into the tibia spring and the heel pad; a tilted axis, whose
    /// residual is rugged in the tilt). Each scanned strength costs a base fit, so such an
    /// effect is screened only where the catalogue and the other families leave the cost
    /// above the noise floor.
    bool scan_refits = false;
    /// The effect adds a fast degree of freedom (the knee fixture's): its residuals' fixed
    /// step is halved where half of it changes them (CrashTestResidual::settleStep).
    bool check_step = false;
};

/// The leg configuration with the effect present: its model option on and the
/// elements it adds (at the strengths they carry). The strength itself is a
/// parameter override the caller sets (configuration.parameters[e.strength]).
void applyEffect(LegConfiguration& configuration, const CandidateEffect& e);

/// The built-in catalogue (see docs/diagnose.md for each effect's physics).
std::vector<CandidateEffect> builtinCatalogue();

/// The built-in catalogue followed by the candidates @p model declares
/// (<thorlx:candidate>, typically effects of its plugins). Throws an Error
/// naming the line when a declared candidate reuses a built-in name.
std::vector<CandidateEffect> catalogueFor(const ModelDescription& model);

}  // namespace thorlx::diagnose
