#pragma once
/// @file diagnosis.h
/// Finding the physical effect the model is missing (reference.md section 5,
/// docs/diagnose.md):
///   1. fit the base model's parameters; keep the residual r0 and Jacobian Jb;
///      read each channel's noise from r0 (noise_floor.h): the noise floor, the
///      cost noise alone would leave, against which every cost is stated;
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
///   5. the named catalogue first; when none of it passes, the generic
///      discrepancy families of the model's structure (discrepancy_families.h)
///      the same way; an accepted effect or family becomes part of the base
///      (a nuisance term for the next round), so an uncatalogued effect cannot
///      mask a catalogue one; repeat until nothing passes or the cost is at the
///      noise floor;
///   6. when neither list passes, or what passes leaves the cost above the floor: a
///      law learned where the locator finds the missing force (a learned_joint_law
///      entry, discrepancy_locator.h), refitted term by term and accepted the same way;
///      it replaces the lists' winner only when it leaves far less (replace_cost_ratio).
/// What remains is called noise only at the floor (cost within the noise threshold
/// of it: noise_multiple, or what noise alone reaches with these data, the larger);
/// above, it is "systematic": described by the family or candidate
/// that explains most of it, or, when none explains 30 %, as systematic and
/// not described, with its test, channel, time window and size in noise units.
#include <memory>
#include <string>
#include <vector>

#include "thorlx/calibrate/calibrator.h"
#include "thorlx/calibrate/crash_test_residual.h"
#include "thorlx/calibrate/measured_crash_test.h"
#include "thorlx/compare/comparison.h"
#include "thorlx/diagnose/candidate_effect.h"
#include "thorlx/diagnose/discrepancy_locator.h"
#include "thorlx/diagnose/observability.h"

namespace thorlx::diagnose {

/// The base parameters a diagnosis refits with every candidate unless told
/// otherwise: the bundled model's stiffnesses and scales the tests identify
/// (tibia K0, heel pad and ball-of-foot stiffness, dorsi moment scale, Achilles
/// force scale and damping).
std::vector<std::string> defaultBaseParameters();

struct DiagnosisOptions {
    std::vector<std::string> base_parameters;  ///< paths fitted as the base model
    int refit_count = 3;                 ///< candidates refitted in full per round
    double min_share = 0.05;             ///< screening: share of the residual a candidate must explain to be refitted
    double min_error_drop = 0.2;         ///< accept: cost must fall by at least this fraction
    double min_delta_ic = 10;            ///< accept: the information criterion must fall by at least this
    double confounded_survival = 0.1;    ///< |S_perp| / |S| below this: confounded with the base parameters
    double lookalike_cosine = 0.95;      ///< |cos(S_perp,a, S_perp,b)| above this: look-alike pair
    int max_effects = 3;
    bool families = true;                ///< fall back on the generic discrepancy families
    /// A cost within this multiple of the noise floor is at the floor: nothing more is
    /// looked for, and what remains is called noise. The multiple used is the larger of this
    /// and what noise alone can reach with these data, 1 + noise_confidence_z standard
    /// deviations of cost / floor (Diagnosis::noise_threshold).
    double noise_multiple = 1.5;
    double noise_confidence_z = 2.33;  ///< one-sided 99 %
    /// Scenarios to name when an effect cannot be seen in the tests given (the bundled
    /// ones, typically): ranked by how visible the effect is in each (observability.h).
    std::vector<Scenario> excitation_scenarios;
    /// When what remains is systematic: estimate the missing generalized force on every
    /// free joint of the test where it is largest, and its law (discrepancy_locator.h).
    bool locate = true;
    /// When neither the catalogue nor the families pass: turn what the locator finds
    /// into a learned law (a learned_joint_law entry, discrepancy_locator.h), screened,
    /// refitted and accepted as a family is.
    bool learn_laws = true;
    /// Where the lists leave the cost above the floor: screen the deep-scan families
    /// (CandidateEffect::scan_refits: a base fit at each scanned strength, the most
    /// expensive step of a diagnosis).
    bool deep_scans = true;
    /// The catalogue's winner against the families (a family is refitted to challenge it):
    /// when the family's share is above `challenge_share_ratio` times the winner's and
    /// `challenge_share_margin` above it, or when the winner leaves more than
    /// `challenge_floor_multiple` times noise_multiple times the floor and the family
    /// explains at least `challenge_half_share` of the winner's share. The family then
    /// replaces the winner only when its refit leaves below `replace_cost_ratio` of the cost.
    double challenge_share_ratio = 1.5;
    double challenge_share_margin = 0.1;
    double challenge_floor_multiple = 2;
    double challenge_half_share = 0.5;
    double replace_cost_ratio = 0.7;
    /// What remains is described by the best candidate or located force when it explains
    /// at least this share of it.
    double describe_share = 0.3;
    /// A test or channel is evidence for a candidate when it carries at least this share
    /// of the residual the candidate explains.
    double evidence_share = 0.05;
    /// Learned laws: the places (best located first) turned into candidates, and the least
    /// share of the test's residual a law must remove (R^2) to be one.
    int learned_law_places = 2;
    double learned_law_min_r2 = 0.5;
    /// The base fit and each candidate's refit stop once an iteration lowers the cost by
    /// less than this fraction of it (fit.function_tolerance when that is looser): a
    /// verdict does not need more, and the noise floor is a hundred times coarser.
    double fit_function_tolerance = 1e-4;
    /// For the base fit and the refits. The Jacobian at each optimum is forward
    /// (CalibrationOptions::optimum_differences): the last iteration's, no new simulations.
    calibrate::CalibrationOptions fit = [] {
        calibrate::CalibrationOptions f;
        f.optimum_differences = calibrate::Differences::kForward;
        return f;
    }();
    std::function<void(const std::string&)> progress;  ///< a line per step

    /// Throws an Error naming the first field out of its range (shares in [0, 1], ratios
    /// and multiples positive, counts >= 0).
    void validate() const;
};

/// What a diagnosis concluded about a candidate (CandidateResult::verdict), with the
/// particulars in CandidateResult::verdict_detail.
enum class Verdict {
    kPending,            ///< not judged yet: never left in a finished diagnosis
    kAccepted,
    kRejected,           ///< refitted, and failed an acceptance test (detail: which)
    kNotSeen,            ///< the tests do not excite it (detail: the scenario that would)
    kUnphysicalSign,     ///< the strength that cancels the residual lies outside its bounds
    kConfounded,         ///< the base parameters absorb it
    kExplainsTooLittle,  ///< below min_share, or not among the refit_count best
    kCouldNotScreen,     ///< its run failed (detail: why)
    kCouldNotRefit,      ///< its refit failed (detail: why)
    kOutranked,          ///< passed, but another was taken (detail: which, and why)
};

/// The verdict's name as diagnosis.json writes it ("accepted", "not seen", ...).
const char* verdictName(Verdict v);

struct CandidateResult {
    CandidateEffect effect;
    double explained_share = 0;       ///< of the base residual, after projection
    double survival = 0;              ///< |S_perp| / |S|
    bool confounded = false;
    /// The tests cannot see it: at its probe strength it changes the residual by less
    /// than the noise of one sample (|probe S|^2 below the mean noise variance).
    bool unseen = false;
    /// For an unseen one: the scenarios that would show it, most visible first (at most 3).
    std::vector<Excitation> excited_by;
    bool unphysical_sign = false;
    /// Its share and strength are the best of its scan (CandidateEffect::scan), not the
    /// probe's linear read-out.
    bool scanned = false;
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
    Verdict verdict = Verdict::kPending;
    std::string verdict_detail;
    /// The verdict in words: its name, then the detail ("rejected: held-out test").
    std::string verdictText() const;
    /// Where the evidence lies: the tests and channels carrying most of the
    /// explained residual, strongest first.
    std::vector<std::string> evidence_tests, evidence_channels;
};

struct ResidualDescription {
    /// "noise" (at the floor), "<kind>-like" (a family or candidate explains 30 % or more),
    /// or "systematic, not described".
    std::string kind;
    std::string where;  ///< joint, element or channel, whether the model lacks or overdoes it
    double share = 0;   ///< of the residual the description explains (projected share)
    double floor_multiple = 0;  ///< the final cost over the noise floor
    /// The final cost over the validation floor (Diagnosis::validation_floor): at or below
    /// 1 + the noise's own spread, what remains is within the validation uncertainty.
    double validation_multiple = 0;
    /// Where the residual is largest against its own noise: test, channel, the time
    /// window (s, on the comparison's base) and its mean square there in noise units.
    std::string test, channel;
    double window_start = 0, window_end = 0, window_multiple = 0;
};

/// One channel's noise as read from the base residual (noise_floor.h).
struct ChannelNoise {
    std::string test, channel;  ///< test name, measured ISO code
    double sigma = 0;           ///< standard deviation of the noise, channel units (SI)
    int samples = 0;
    double band_low_hz = 0, band_high_hz = 0;
    int bins = 0;                  ///< periodogram bins the estimate rests on
    double effective_samples = 0;  ///< independent samples its sum of squares is worth (noise_floor.h)
    /// The noise's variance at each sample (residual units squared), the filter's
    /// end effects included: what noise alone leaves, sample by sample.
    std::vector<double> variance;
    /// Where the floor was read: "spectrum" (white noise above the dynamics' band),
    /// "spectrum, decimated" (a coarser record filtered finer and decimated) or
    /// "pre-event" (its scatter before time zero: noise that is not white) or
    /// "repeats" (the measurement is the mean of repeats, no surer than their scatter /
    /// sqrt(n); compare/repeats.h).
    std::string method = "spectrum";
};

struct DiagnosisStep {
    std::string label;  ///< "base", then each accepted effect
    double cost = 0;
    double iso_total = 0;
    double floor_multiple = 0;  ///< cost / noise floor
    double elapsed_s = 0;       ///< wall time from the start of the diagnosis to the step's model, s
};

/// One greedy round: every candidate screened against the base of that round, in
/// screening order (the catalogue, then the families if they were screened), as
/// the round left it (refitted, accepted, verdict).
struct DiagnosisRound {
    int round = 0;                         ///< 1, 2, ...
    std::vector<CandidateResult> screened;
    std::string accepted;                  ///< the effect it added; empty: nothing passed
    double elapsed_s = 0;                  ///< wall time from the start of the diagnosis to the round's end, s
};

struct Diagnosis {
    std::vector<std::string> accepted;        ///< effect names, in order of acceptance
    /// The accepted effects as entries (families with the elements they add and,
    /// in `strength`'s parameter, the fitted value), in order of acceptance.
    std::vector<CandidateEffect> accepted_effects;
    std::vector<ChannelNoise> noise;          ///< per test and channel
    /// Where a generalized force would explain what remains, and its law (largest share
    /// first; empty when what remains is noise or locate is off).
    std::vector<LocatedDiscrepancy> located;
    double noise_floor = 0;                   ///< the cost noise alone leaves (sum of n sigma^2 / 2)
    /// The cost the validation uncertainty leaves (ASME V&V 20; validate/validation.h): the
    /// noise floor (u_D) plus the final fit's parameter uncertainty (u_input: its covariance
    /// through the Jacobian at the optimum, trace(J C J^T) / 2; for parameters fitted to
    /// these very data about p noise variances). The residuals' fixed-step solver error
    /// (u_num) is not in it: thorlx-compare --uncertainty measures it per run.
    double validation_floor = 0;
    /// The spread of cost / floor that noise alone gives, one standard deviation: the
    /// noise's own chi-square spread (each channel's effective samples) and the floor's
    /// estimation error (each channel's periodogram bins), sqrt(sum_c F_c^2 (2 / n_c +
    /// 1.44^2 / b_c)) / F.
    double floor_ratio_sd = 0;
    /// What remains is called noise at or below this multiple of the floor: the larger of
    /// noise_multiple and 1 + noise_confidence_z x floor_ratio_sd (a statistical statement).
    double noise_threshold = 0;
    std::vector<CandidateResult> candidates;  ///< last screening of every candidate, best first
    /// Every greedy round's screening (the last one accepts nothing, unless the
    /// rounds ran out or the noise floor was reached).
    std::vector<DiagnosisRound> rounds;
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

Diagnosis diagnose(const ModelDescription& model, const std::vector<calibrate::MeasuredCrashTest>& tests,
                   const std::vector<CandidateEffect>& catalogue, const ChannelTable& table,
                   const DiagnosisOptions& options);

}  // namespace thorlx::diagnose
