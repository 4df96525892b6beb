#pragma once
/// @file certification.h
/// The THOR-LX certification corridors (the manufacturer's mandatory requirements for
/// the physical leg; docs/reference.md section 1) run on the model, and each corridor's
/// probability of being met under the model inputs' uncertainty (issue 27):
///
///   quasi-static inversion/eversion (cert_inversion_eversion): the ankle angle at 6 N m,
///     17.5 to 21.3 deg, and at 23 N m, 29.3 to 35.9 deg, in inversion and in eversion;
///   dynamic ball-of-foot impact (ball1, the report's Ball Test 1 taken as the certification
///     test): peak lower tibia compression 3058 to 3738 N, peak ankle resistive moment
///     76.2 to 93.2 N m.
///
/// Linearized: the value's standard deviation from runs at +-1 sigma of each parameter
/// (with their correlation), and P = Phi((upper - v)/s) - Phi((lower - v)/s). Sampled:
/// the share of Latin-hypercube draws whose value lies inside. Both are given; where
/// they differ by more than 0.1 the value is not linear over the inputs' spread.

#include <string>
#include <vector>

#include "thorlx/channel_table.h"
#include "thorlx/simulation.h"
#include "thorlx/validate/validation.h"

namespace thorlx::validate {

struct CertificationCorridor {
    std::string id;        ///< e.g. "ie_angle_at_6Nm_inversion"
    std::string name;      ///< e.g. "ankle angle at 6 N m, inversion"
    std::string scenario;  ///< the bundled scenario it is run in
    std::string unit;      ///< of the value and the bounds
    double lower = 0, upper = 0;
    std::string source;
};

/// The six corridor checks (the two angle corridors in both directions).
const std::vector<CertificationCorridor>& certificationCorridors();

/// The corridor's value in a completed run of its scenario. @throws thorlx::Error naming
/// the corridor and the channel the run lacks, or the moment the run never reached.
double corridorValue(const CertificationCorridor& c, const RunResult& run);

struct CorridorProbability {
    CertificationCorridor corridor;
    double nominal = 0;                    ///< the model's value
    double sd = 0;                         ///< its standard deviation, linearized
    double probability_linearized = 0;     ///< of lower <= value <= upper
    double probability_sampled = NAN;      ///< NaN without samples
    double sampled_mean = NAN, sampled_sd = NAN;
    int samples = 0;                       ///< draws that completed
};

struct CertificationOptions {
    std::string model_file;      ///< empty: each scenario's own
    InputUncertainty inputs;     ///< may be empty: sd 0, probabilities 0 or 1
    int samples = 0;
    std::uint64_t seed = 1;
    int threads = 2;
    std::function<void(const std::string&)> progress;
};

/// Every corridor of certificationCorridors(), its value and probabilities. @throws
/// thorlx::Error naming the run (scenario, parameter and value) that failed.
std::vector<CorridorProbability> certificationProbabilities(const ChannelTable& table, const CertificationOptions& o);

/// The result as certification.json ("libthorlx-certification-1": the inputs, their
/// sigma, the draws, and per corridor its bounds, source, value and probabilities; null
/// where a figure is not a number). The one serializer thorlx-sim and Python use.
std::string certificationJson(const std::vector<CorridorProbability>& result, const CertificationOptions& o);

}  // namespace thorlx::validate
