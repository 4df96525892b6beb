#pragma once
/// @file discrepancy_families.h
/// Generic discrepancy families, generated from the model's structure: what a
/// diagnosis falls back on when no named effect of the catalogue explains the
/// residual (docs/diagnose.md, "Families"). Each is a CandidateEffect whose
/// element(s) are added to the model at zero strength, where they are exactly
/// no element (tested bit for bit), with a physical probe and bounds:
///   - every moving joint: a parallel spring, damper, Coulomb friction
///     (joint_spring, joint_friction);
///   - the knee mount (welded in the tests): series compliance along each
///     Ground axis (mount_compliance, damping ratio 0.2 held);
///   - every ankle soft stop: free play, a shift of its curve, the scale of each
///     side (soft_stop_deviation);
///   - every link: a mass error, mass and inertia scaled alike (link_mass_error);
///   - every pad contact: its stiffness scale and damping (contact_deviation);
///   - the test set-up: the impactor's mass and speed (impactor_deviation);
///   - every measured channel: gain and offset (sensor_calibration), a lag and
///     an extra first-order low-pass (sensor_dynamics), and cross-talk from each
///     other measured channel of the same transducer (sensor_cross_talk: a
///     six-axis load cell's cross-talk matrix).
/// Names are "<family>:<where>", e.g. "series_compliance:knee_mount_z".

#include <string>
#include <vector>

#include "thorlx/diagnose/candidate_effect.h"
#include "thorlx/model_description.h"

namespace thorlx::diagnose {

/// A measured channel the families may act on.
struct MeasuredQuantity {
    std::string quantity;  ///< the leg quantity it reads (channel table), e.g. "lower_load_cell.My"
    std::string unit;      ///< as the channel table gives it
    double peak = 0;       ///< largest measured magnitude over the tests (sets the offset probe)
};

struct FamilyOptions {
    bool knee_mount_welded = true;  ///< false: some test moves the knee (no series compliance family)
    bool has_impactor = true;       ///< some test has an impactor (the set-up families)
};

std::vector<CandidateEffect> discrepancyFamilies(const ModelDescription& model,
                                                 const std::vector<MeasuredQuantity>& measured,
                                                 const FamilyOptions& options = {});

}  // namespace thorlx::diagnose
