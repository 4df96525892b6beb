#pragma once
/// @file discrepancy_locator.h
/// Locating a missing effect without a list: the SINDy idea applied to the
/// discrepancy (docs/diagnose.md, "Locating without a list").
///
/// 1. Where: for every free joint of a test, the missing generalized force on
///    its mobility is estimated as a time history f(t) from the test's residual
///    r0 through the model's response: f is a sum of hat pulses (every 4 ms),
///    each pulse's effect on the residual is simulated once (a column of G), and
///    f solves the regularised least squares min |r0 + G f + Jb d|^2 + lambda |D2 f|^2
///    (Jb d: the base parameters refitted with it; a second-difference penalty:
///    a smooth force), lambda by the discrepancy
///    principle: the largest that leaves no more than the test's noise (its
///    floor), or 5 % above the least any lambda leaves when the floor is out of
///    reach. The share of |r0|^2 it explains says how much of the residual a
///    force on that mobility can account for at all.
/// 2. What law: a force sum_k beta_k phi_k(t) of features of the joint's own
///    state in the base run (q, dq/dt, sign of dq/dt, q|q|, q^3, a constant,
///    dq/dt|dq/dt|, |q| dq/dt; a dissipative term only with the sign that takes
///    energy out)
///    changes the residual by G phi beta; beta is the sparse least squares of
///    -r0 on those columns by forward selection (at most three terms; a term enters while it removes
///    at least 2 % of |r0|^2; q, q|q| and q^3 are nearly collinear for a
///    one-signed q, so a thresholded full fit lets them cancel): regressed through the model's response, not on
///    the estimate of f, which the J211 filter leaves ill-determined above its
///    band. A moving-block bootstrap of the residual (5 ms blocks, 200 resamples)
///    gives each term's 90 % interval; law_r2 is the share of |r0|^2 the law removes.
/// The joint with the largest share is where; its law says what (stiffness-,
/// damping-, friction-like ...). The features are read from the base run itself
/// (the joint's q and u as the channel table names them), measured or not.
/// 3. As a model entry (learnedLawEffect): the law as a learned_joint_law element
///    (thorlx/forces/learned_joint_law.h) whose strength is its scale, 0 (no
///    element) in the base, 1 the law as located: the diagnosis screens, refits and
///    accepts it like a family, and the diagnosed model file carries it.

#include <string>
#include <vector>

#include <optional>

#include "thorlx/calibrate/crash_test_residual.h"
#include "thorlx/channel_table.h"
#include "thorlx/diagnose/candidate_effect.h"

namespace thorlx::diagnose {

struct LawTerm {
    std::string feature;   ///< "q", "dq/dt", "sign(dq/dt)", "q|q|", "q^3", "1", "dq/dt|dq/dt|", "|q| dq/dt"
    double coefficient = 0;   ///< SI: generalized force per unit of the feature
    double low = 0, high = 0; ///< bootstrap 90 % interval
};

struct LocatedDiscrepancy {
    std::string test, joint;
    double explained_share = 0;          ///< of the test's |r0|^2 by a force on this mobility
    std::vector<double> time, force;     ///< the estimated missing generalized force (s; N m or N)
    std::vector<LawTerm> law;            ///< the sparse law, largest contribution first
    double law_r2 = 0;                   ///< share of the test's |r0|^2 the law removes
    std::string kind;                    ///< stiffness-, damping-, friction-, offset-like, or "" (no law)
    double slip_velocity = 0;            ///< of the sign feature tanh(dq/dt / slip_velocity), rad/s or m/s
};

struct LocatorOptions {
    double pulse_spacing = 0.001;   ///< s (an impact lasts a few ms)
    int bootstrap = 200;
    unsigned seed = 1;
    int threads = 2;                ///< pulsed runs in parallel (parallel.h)
};

/// For every free joint of @p block's test, at parameter values @p values, with its
/// residual @p r0 there and the sum of squares noise alone leaves in it
/// (@p noise_sum_squares, twice its floor): the estimated missing force, its
/// share and its law, largest share first. @p nuisance_columns: the base
/// parameters' Jacobian over this test's residual (one column each), refitted
/// with the force (what they absorb is not the force's). @p simulations counts
/// the runs.
std::vector<LocatedDiscrepancy> locateDiscrepancy(const calibrate::CrashTestResidual& block, const ModelDescription& model,
                                                  const std::vector<double>& values, const std::vector<double>& r0,
                                                  double noise_sum_squares,
                                                  const std::vector<std::vector<double>>& nuisance_columns,
                                                  const ChannelTable& table, const LocatorOptions& options,
                                                  long* simulations = nullptr);

/// The located law as a candidate a diagnosis can screen and refit: a
/// learned_joint_law element on the joint with the law's coefficients (a force
/// against the motion written with a positive coefficient) and its `scale` the
/// strength (1: the law as located; probe 0.1, a secant in the range the law was
/// regressed in; 0 ... 5). @p tag makes the names unique
/// (a second law at one joint). None when the law is empty or explains too little
/// (law_r2 below @p min_r2).
std::optional<CandidateEffect> learnedLawEffect(const LocatedDiscrepancy& located, const ModelDescription& model,
                                                const std::string& tag = "", double min_r2 = 0.5);

}  // namespace thorlx::diagnose
