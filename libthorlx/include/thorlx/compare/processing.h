#pragma once
/// @file processing.h
/// Bringing a measured and a simulated curve onto common ground before they
/// are rated: the same SAE J211 filter class, one 10 kHz time base over the
/// interval both cover. (SI units and J211 polarity are settled on reading:
/// io converts units, the mapping file's "-" flips a measurement's sign, and
/// the simulation is J211 by construction.)
///
/// Filter class of a channel
/// -------------------------
/// The class is, in this order: `--cfc N` (CompareOptions::cfc) for every
/// channel; else the last character of the measured code (A = CFC 1000,
/// B = 600, C = 180, D = 60); else, for '0' (unfiltered), the channel
/// table's cfc of the simulated channel (0 there: no filtering). Other
/// letters are an Error naming the file and channel.
/// A measured channel whose code says it is already filtered at class K is
/// never filtered at K again. If the class asked for is lower than K, it is
/// filtered at that lower class (that narrows the band, which is what was
/// asked); if it is higher, the measurement cannot be widened, so the class
/// used for both curves is K. `--cfc 0` switches filtering off for both.
/// The simulation is always filtered with the class finally used.
///
/// Order of the steps
/// ------------------
/// Each curve is filtered on its own time base over its whole record (so the
/// filter's end effects fall outside the compared interval wherever a record
/// is longer than the overlap, and a faster-sampled measurement is low-passed
/// before it is decimated, as SAE J211 asks). A curve whose times are not
/// uniform (a CSV time column may not be) is first resampled linearly onto
/// the 10 kHz grid within its own span. Then time zero is applied to the
/// measurement (time_zero.h) and both are resampled linearly
/// (signal::resampleLinear) onto signal::commonTimeBase of the overlap: the
/// grid k * 0.1 ms, so curves already sampled there are not interpolated.
/// A uniform measurement sampled coarser than the base (a 1 kHz set) carries
/// nothing between its samples: the simulation is then first read at the lab's
/// own instants and both curves are interpolated onto the base the same way, so
/// the residual is the lab-rate residual interpolated (not the simulated
/// signal's content between the lab's samples, which a linear interpolation of
/// the measurement cannot have), and the base spans the lab instants at which
/// the simulation can be read (CommonCurves::lab).

#include <optional>
#include <string>
#include <vector>

#include "thorlx/signal/resample.h"

namespace thorlx::compare {

/// A sampled curve with its own times (s, strictly increasing).
struct Curve {
    std::vector<double> t;
    std::vector<double> x;
};

/// The class the last character of @p iso_code says the data were filtered
/// with: A 1000, B 600, C 180, D 60, '0' 0 (unfiltered).
/// @throws thorlx::Error for another character; @p context (file, channel) is named.
int filterClassFromCode(const std::string& iso_code, const std::string& context);

/// What to do with the two curves of one channel.
struct FilterChoice {
    int cfc = 0;                   ///< class both curves end up with (0: none)
    int test_prefiltered_cfc = 0;  ///< class the measured code says the data have
    bool filter_test = false;      ///< filter the measurement here at `cfc`
    bool filter_sim = false;       ///< filter the simulation at `cfc`
};

/// The rules of the file comment. @p table_cfc is the channel table's class of
/// the simulated channel; @p override the user's --cfc.
FilterChoice chooseFilter(const std::string& measured_code, int table_cfc, std::optional<int> override,
                          const std::string& context);

/// True (and the step in @p dt) when t[i] = t[0] + i*dt to 1e-6 dt for every i (needs >= 2 samples).
bool isUniform(const std::vector<double>& t, double* dt = nullptr);

/// Filters @p c with SAE J211 class @p cfc on its own base (filterCfc); a
/// non-uniform curve is first resampled onto the @p grid_dt grid within its
/// span. cfc 0 returns @p c unchanged. With @p rest_before > 0 (s) a uniform curve is
/// first extended back that long at its first value, filtered, and cut back to its
/// own span: a simulation, which starts at rest, filtered as the lab filtered a record
/// that began that long before time zero (its filter started from rest, not from the
/// mirror image of the impact that filterCfc's end padding would put before t0).
/// @p extended, if given, receives the filtered curve before it is cut back (times
/// before t0 included: where the filtered event begins, which may be before t0); it is
/// left as it was when there is no extension.
/// @throws thorlx::Error as signal::filterCfc, prefixed with @p context.
Curve filterOnOwnBase(Curve c, int cfc, const std::string& context, double grid_dt = 1e-4, double rest_before = 0,
                      Curve* extended = nullptr);

/// Both curves on one base: the measurement at times t - @p time_shift, the
/// base signal::commonTimeBase of the overlap with interval @p dt.
struct CommonCurves {
    signal::TimeBase base;
    std::vector<double> test, sim;
    /// The lab's sample instants (on the simulation's clock) the simulation was read
    /// at, for a measurement coarser than the base; n = 0 otherwise.
    signal::TimeBase lab{0, 0, 0};
};

/// The simulated curve (@p sim_t, @p sim_x) on @p base as toCommonBase puts it there:
/// read at @p lab first when lab.n > 0. What a residual evaluation repeats bit for bit.
std::vector<double> simulationOnBase(const std::vector<double>& sim_t, const std::vector<double>& sim_x,
                                     const signal::TimeBase& lab, const signal::TimeBase& base);

/// @throws thorlx::Error naming @p context and both time ranges when the
///         curves do not overlap (usually a wrong --t0).
CommonCurves toCommonBase(const Curve& test, double time_shift, const Curve& sim, const std::string& context,
                          double dt = 1e-4);

}  // namespace thorlx::compare
