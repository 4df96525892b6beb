#include "thorlx/diagnose/candidate_effect.h"

#include "thorlx/error.h"

namespace thorlx::diagnose {

void applyEffect(LegConfiguration& cfg, const CandidateEffect& e) {
    if (!e.option.empty()) cfg.options[e.option] = true;
    for (const ForceElementDescription& fe : e.adds) cfg.extra_forces.push_back(fe);
}

std::vector<CandidateEffect> builtinCatalogue() {
    // Look-alike pairs from reference.md section 5: sensor offset vs preload,
    // joint damping vs rate-dependent stiffness, added mass vs sensor gain.
    return {
        {"achilles_hysteresis", "Dahl hysteresis of the Achilles canister (foam, neoprene)", "achilles_cable.hysteresis_force",
         50, 0, 1000, "", "hysteresis", "Achilles cable", {"capstan_friction"}},
        {"capstan_friction", "capstan friction of the cable on the slip-ring pulley", "achilles_cable.capstan_friction",
         0.1, 0, 1.5, "", "friction", "Achilles cable", {"achilles_hysteresis"}},
        {"achilles_preload", "preload of the Achilles canister spring", "achilles_cable.preload", 50, 0, 1000, "",
         "offset", "Achilles cable", {"achilles_cell_offset"}},
        {"ankle_dorsi_coulomb", "Coulomb friction in the dorsi-plantar pin", "ankle_dorsi_friction.coulomb", 1, 0, 30, "",
         "friction", "ankle dorsi axis", {}},
        {"ankle_dorsi_viscous", "viscous friction in the dorsi-plantar pin", "ankle_dorsi_friction.viscous", 0.5, 0, 20, "",
         "damping", "ankle dorsi axis", {"ball_rate_stiffening"}},
        {"ankle_eversion_coulomb", "Coulomb friction in the eversion pin", "ankle_eversion_friction.coulomb", 0.5, 0, 20, "",
         "friction", "ankle eversion axis", {}},
        {"ankle_ie_coulomb", "Coulomb friction in the internal/external pin", "ankle_ie_friction.coulomb", 0.5, 0, 20, "",
         "friction", "ankle I/E axis", {}},
        {"tibia_slider_coulomb", "Coulomb friction of the tibia plunger in its bushing", "tibia_slider_friction.coulomb",
         20, 0, 1000, "", "friction", "tibia slider", {}},
        {"ankle_pin_rubber_supports", "rubber supports at the ends of the dorsi pin (left out by the report)",
         "ankle_pin_rubber_supports.stiffness", 10, 0, 2000, "", "stiffness", "ankle dorsi axis", {}},
        {"heel_rate_stiffening", "rate-dependent heel pad stiffness", "heel_pad.rate_stiffening", 0.1, 0, 3, "",
         "damping", "heel pad", {}},
        {"ball_rate_stiffening", "rate-dependent ball-of-foot skin stiffness", "ball_of_foot_skin.rate_stiffening", 0.1, 0,
         3, "", "damping", "ball of the foot", {"ankle_dorsi_viscous"}},
        {"dorsi_bottoming", "earlier, stiffer bottoming of the dorsi soft stop", "ankle_dorsi_soft_stop.bottoming_stiffness",
         50, 0, 5000, "", "stiffness", "ankle dorsi axis", {}},
        {"gravity", "gravity along the tibia (knee up)", "gravity_magnitude", 2, 0, 20, "", "offset", "whole leg", {}},
        {"tibia_skin", "the tibia skin fitted (its whole sleeve, scaled)", "tibia_skin.force_scale", 0.1, 0, 3, "tibia_skin", "stiffness",
         "tibia (parallel to the compliance spring)", {}},
        {"lower_cell_offset", "offset of the lower tibia load cell Fz", "lower_cell_fz_calibration.offset", 20, -1000, 1000,
         "", "offset", "lower tibia load cell Fz", {"achilles_preload"}},
        {"lower_cell_gain", "gain error of the lower tibia load cell Fz", "lower_cell_fz_calibration.gain_error", 0.01,
         -0.3, 0.3, "", "gain", "lower tibia load cell Fz", {}},
        {"achilles_cell_offset", "offset of the Achilles load cell", "achilles_cell_calibration.offset", 20, -1000, 1000, "",
         "offset", "Achilles load cell", {"achilles_preload"}},
        {"achilles_cell_gain", "gain error of the Achilles load cell", "achilles_cell_calibration.gain_error", 0.01, -0.3,
         0.3, "", "gain", "Achilles load cell", {}},
    };
}

std::vector<CandidateEffect> catalogueFor(const ModelDescription& model) {
    std::vector<CandidateEffect> all = builtinCatalogue();
    const std::size_t builtin = all.size();
    for (const CandidateDescription& c : model.candidates) {
        for (std::size_t i = 0; i < builtin; ++i)
            if (all[i].name == c.name)
                throw Error(model.file + ":" + std::to_string(c.line) + ": candidate '" + c.name +
                            "' has the name of a built-in candidate: give it another");
        all.push_back({c.name, c.description, c.strength, c.probe, c.lower, c.upper, c.option, c.kind, c.where,
                       c.lookalikes});
    }
    return all;
}

}  // namespace thorlx::diagnose
