#pragma once
/// @file diagnosis.h
/// Finding the physical effect the model is missing (reference.md section 5):
///   1. fit the base model's parameters; keep the residual r0 and Jacobian Jb;
///   2. screen every candidate: its secant sensitivity S (a run with a small
///      physical probe strength, minus r0, over the probe), projected orthogonal
///      to Jb (what the base parameters cannot already absorb); score by the
///      share of r0 it explains; flag it confounded when little of S survives
///      the projection; reject an unphysical sign (a strength the bounds forbid);
///      flag look-alike pairs (projected sensitivities nearly parallel);
///   3. refit the most promising in full (base parameters and strength);
///   4. accept when the error falls materially, the information criterion
///      (effective sample size: correlated samples) favours it, a held-out test
///      improves, and the strength is identifiable;
///   5. repeat greedily until nothing passes.
/// What remains is described (stiffness-, damping-, friction-, hysteresis-,
/// inertia- or offset-like, and where) by the generic signature that explains
/// most of it: a spring, a damper and Coulomb friction on every joint, screened
/// like the candidates, and the candidates themselves; when none explains 30 %,
/// by regressing the residual on the model's own states where it is largest.

#include <memory>
#include <string>
#include <vector>

#include "thorlx/calibrate/calibrator.h"
#include "thorlx/calibrate/measured_test.h"
#include "thorlx/calibrate/test_residual.h"
#include "thorlx/compare/comparison.h"
#include "thorlx/diagnose/candidate_effect.h"

namespace thorlx::diagnose {

struct DiagnosisOptions {
    std::vector<std::string> base_parameters;  ///< paths fitted as the base model
    int refit_count = 3;                 ///< candidates refitted in full per round
    double min_share = 0.05;             ///< screening: share of the residual a candidate must explain to be refitted
    double min_error_drop = 0.2;         ///< accept: cost must fall by at least this fraction
    double min_delta_ic = 10;            ///< accept: the information criterion must fall by at least this
    double confounded_survival = 0.1;    ///< |S_perp| / |S| below this: confounded with the base parameters
    double lookalike_cosine = 0.95;      ///< |cos(S_perp,a, S_perp,b)| above this: look-alike pair
    int max_effects = 3;
    calibrate::CalibrationOptions fit;   ///< for the base fit and the refits
    std::function<void(const std::string&)> progress;  ///< a line per step
};

struct CandidateResult {
    CandidateEffect effect;
    double explained_share = 0;       ///< of the base residual, after projection
    double survival = 0;              ///< |S_perp| / |S|
    bool confounded = false;
    bool unseen = false;              ///< the tests do not respond to it at all (S = 0)
    bool unphysical_sign = false;
    std::vector<std::string> lookalikes;  ///< candidates whose signature looks alike
    bool refitted = false;
    double error_after_refit = 0;     ///< cost after the full refit (NaN when not refitted)
    double delta_ic = 0;              ///< change of the information criterion (NaN when not refitted)
    double strength = 0, strength_stderr = 0;
    bool strength_identifiable = false;
    bool held_out_improves = false;
    std::string held_out_test;
    bool accepted = false;
    int round = 0;                    ///< the greedy round it was screened in (last)
    std::string verdict;
    /// Where the evidence lies: the tests and channels carrying most of the
    /// explained residual, strongest first.
    std::vector<std::string> evidence_tests, evidence_channels;
};

struct ResidualDescription {
    std::string kind;   ///< stiffness-, damping-, friction-, hysteresis-, inertia-, offset-like, or "noise"
    std::string where;  ///< joint or element, whether the model lacks or overdoes it, and the test/channel
    double share = 0;   ///< of the residual the description explains (projected share, or R^2 of the regression)
};

struct DiagnosisStep {
    std::string label;  ///< "base", then each accepted effect
    double cost = 0;
    double iso_total = 0;
};

struct Diagnosis {
    std::vector<std::string> accepted;        ///< effect names, in order of acceptance
    std::vector<CandidateResult> candidates;  ///< last screening of every candidate, best first
    /// Per greedy round, the candidates in screening order (best score first).
    std::vector<std::vector<std::string>> screening_order;
    ResidualDescription residual_kind;        ///< what remains
    std::vector<DiagnosisStep> steps;
    /// The final model against the measurements, rated; each earlier step's
    /// simulation drawn as a reference ("base", "+ effect"), and the steps as
    /// progress (ISO total and cost): the error falling step by step.
    compare::Comparison report;
    std::vector<calibrate::ParameterResult> final_parameters;  ///< base + accepted strengths
    double effective_samples = 0;
    long simulations = 0;
    double wall_s = 0;
};

/// One measured test for the diagnosis.
using DiagnosisTest = calibrate::MeasuredTest;

Diagnosis diagnose(const ModelDescription& model, const std::vector<DiagnosisTest>& tests,
                   const std::vector<CandidateEffect>& catalogue, const ChannelTable& table,
                   const DiagnosisOptions& options);

}  // namespace thorlx::diagnose
