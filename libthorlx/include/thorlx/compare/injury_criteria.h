#pragma once
/// @file injury_criteria.h
/// The values a test lab decides with, for the measurement and for the model:
/// the THOR-LX Tibia Index of the upper and lower tibia load cells and the peaks
/// labs report (tibia Fz, ankle rotations, Achilles force, dorsi moment).
///
/// Tibia Index (Euro NCAP data acquisition and injury calculation protocol, as
/// pyisomme 1.1 implements it; reference.md section 7):
///   TI(t) = |M_R(t) / M_Rc| + |F_Z(t) / F_Zc|,  M_R = sqrt(Mx^2 + My^2)
/// with Fz, Mx, My of one load cell, and the force term only while F_Z is
/// compressive (J211: F_Z < 0); in tension it is 0. Critical values for THOR
/// (the Hybrid III 50th's): M_Rc = 225 N m, F_Zc = 35.9 kN. The criterion is
/// max_t TI(t). The protocol filters tibia loads at CFC 600; the criteria here are
/// computed on the curves as compared (both sides at the comparison's filter
/// class, the measurement's own where its codes give one), and each criterion
/// says the class it was computed at.
///
/// ISO-MME codes of the Tibia Index channel: 11TIIN{S}{UP|LO}TH000{F}: main
/// location TIIN, fine locations side and cell and TH (THOR), dimension 00
/// (dimensionless), direction 0, filter class F of its inputs.
///
/// Units are SI, except the rotations, reported in degrees (as labs report them).

#include <functional>
#include <string>
#include <vector>

#include "thorlx/compare/validation_result.h"

#include "thorlx/channel_set.h"
#include "thorlx/compare/measurement_set.h"

namespace thorlx::compare {

struct TibiaIndexLimits {
    double moment = 225.0;    ///< M_Rc, N m
    double force = 35.9e3;    ///< F_Zc, N
    std::string source = "Euro NCAP THOR critical values (Hybrid III 50th): M_Rc 225 N m, F_Zc 35.9 kN";
};

/// TI(t) sample by sample from one load cell's Fz (N), Mx and My (N m), all on one
/// time base. @throws thorlx::Error when the lengths differ or a limit is not positive.
std::vector<double> tibiaIndex(const std::vector<double>& fz, const std::vector<double>& mx,
                               const std::vector<double>& my, const TibiaIndexLimits& limits = {});

/// The code of the Tibia Index channel of one cell: `side` "LE" or "RI", `cell` "UP"
/// or "LO", `filter_class` the ISO filter letter of its inputs (e.g. 'D' for CFC 60).
std::string tibiaIndexCode(const std::string& side, const std::string& cell, char filter_class);

/// One criterion of one test: the measurement's value, the model's, and the model's error.
struct CriterionComparison {
    std::string id;            ///< e.g. "tibia_index_lower", "lower_tibia_fz"
    std::string name;          ///< e.g. "Tibia Index, lower tibia"
    std::string unit;          ///< "1", "N", "N*m", "deg"
    std::string how;           ///< e.g. "max TI(t)", "minimum (peak compression, J211 -)"
    std::string channels;      ///< the ISO codes it is computed from, as text
    std::vector<std::string> inputs;  ///< the same as channel keys (matchKey), in order
    int cfc = 0;               ///< the filter class the inputs were at (0: unfiltered)
    bool available = false;    ///< false: `note` says why (a channel the measurement lacks)
    double test = 0, model = 0;            ///< the criterion's value
    double test_time = 0, model_time = 0;  ///< s, when it occurs (common time base)
    double error_percent = 0;  ///< 100 (model - test) / |test|
    std::string note;
    CriterionValidation validation;  ///< V&V 20 (validate/validation.h); not assessed by default
};

/// Curves on the common grid k dt by the measured-code key (compare::matchKey): the
/// measurement's and the model's, the filter class they were processed at, and where
/// each pair starts (channels of other rates or record lengths cover other spans of
/// the grid; a criterion of several channels is taken over the span all cover).
struct CriterionCurves {
    double dt = 1e-4;
    struct Pair {
        std::vector<double> test, sim;
        int cfc = 0;
        double t0 = 0;  ///< s, the pair's first sample
    };
    /// Finds the pair for an ISO code (any filter character); nullptr when absent.
    std::function<const Pair*(const std::string& key)> find;
};

/// The Tibia Index channels of a run (or an unfiltered measurement): for each load
/// cell whose Fz, Mx and My are in `run` (codes 11TIBI{S}{UP|LO}THFOZ/MOX/MOY, any
/// filter class), TI(t) from the three filtered at CFC `cfc` (600, the Euro NCAP
/// protocol's class for tibia loads), coded tibiaIndexCode. Same time base as `run`.
ChannelSet tibiaIndexChannels(const ChannelSet& run, double cfc = 600, const TibiaIndexLimits& limits = {});

/// A run's Tibia Index as thorlx-sim writes it: tibiaIndexChannels at CFC 600, or,
/// where the run is sampled too slowly for CFC 600 (an output rate below 2493 Hz, a
/// quasi-static certification test at 1 kHz), none, with the reason in @p note (else
/// empty): the index is defined on CFC 600 loads, so it is not computed at another class.
ChannelSet runTibiaIndex(const ChannelSet& run, std::string& note);

/// The Tibia Index channels of a measurement (the lab's side of thorlx-sim's
/// criteria/): for each load cell whose Fz, Mx and My the set has (measured codes
/// 11TIBI{S}{UP|LO}THFOZ/MOX/MOY), TI(t) at CFC 600 as tibiaIndexChannels does.
/// Inputs the code says are already filtered at CFC 600 or coarser (C, D: 180,
/// 60) are used as they are, and the channel's code carries their class: a
/// measurement filtered at CFC 60 gives a CFC 60 Tibia Index, not one that
/// pretends to be 600. Each cell's Mx and My are put on its Fz's time base by
/// linear interpolation (a data acquisition system records them on one clock),
/// never extrapolated; the set's base is the first cell's (upper, then lower, as in tibiaIndexChannels), and a
/// cell whose span does not cover it is left out, as is one whose three inputs
/// disagree in filter class. Empty when no cell is complete.
/// @throws thorlx::Error for a code whose filter character is not a class (processing.h).
ChannelSet measuredTibiaIndexChannels(const MeasurementSet& m, const TibiaIndexLimits& limits = {});

/// The criteria for one test with side `side` ("LE" or "RI"), in the order an engineer
/// reads them: the Tibia Index (upper, lower), tibia Fz (upper, lower), Achilles force,
/// dorsi moment, ankle rotations (X, Y, Z).
std::vector<CriterionComparison> injuryCriteria(const CriterionCurves& curves, const std::string& side,
                                                const TibiaIndexLimits& limits = {});

}  // namespace thorlx::compare
