// Signs proven (issue 24, item 4): for every generic family, data made with that
// family's own element at twice its probe strength (1 % noise, CFC 60, the base at its
// truth) are read by the screening's projection with the sign of the truth and close to
// its size. The projection is the diagnosis's first look at a candidate (the strength
// that best explains the residual, linearized at the probe); a family whose element and
// projection disagree on the sign (a lag read as a lead) would be rejected as
// "unphysical" before any refit could put it right. A family whose response is far from
// linear (a tilted axis, a fixture's compliance) scans strengths as well, as the diagnosis
// does (CandidateEffect::scan).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include <unistd.h>

#include <gtest/gtest.h>

#include "diagnose_test_support.h"
#include "thorlx/compare/channel_matching.h"
#include "thorlx/diagnose/discrepancy_families.h"
#include "thorlx/parallel.h"

using namespace thorlx;
using namespace thorlx::test;
namespace fs = std::filesystem;

namespace {

struct Read {
    // visibility: the truth's RMS change of the residual, in units of 1 % of each
    // channel's peak (the noise before the CFC filter)
    double truth = 0, estimate = 0, visibility = 0;
};

// The projection of the residual at zero strength onto the change the probe makes.
Read readBack(const ModelDescription& model, const ChannelTable& table, const diagnose::CandidateEffect& f,
              const std::string& test, const fs::path& dir, std::uint64_t seed) {
    Read out;
    out.truth = std::min(2 * f.probe, f.upper);
    Scenario sc = testScenario(test);
    Scenario truth = sc;
    diagnose::applyEffect(truth.leg, f);
    truth.leg.parameters[f.strength] = out.truth;
    const RunResult r = runScenario(truth, table);
    if (!r.completed) throw Error(f.name + " in " + test + ": " + r.failure);
    SyntheticMeasurementOptions so;
    so.seed = seed;
    io::IsoMmeHeader h;
    h.test_number = test;
    io::writeIsoMme(synthesizeMeasurement(r.channels, so), (dir / test).string(), h);
    diagnose::applyEffect(sc.leg, f);
    calibrate::CalibrationParameter p;
    p.path = f.strength;
    p.start = 0;
    p.scale = f.probe;
    p.lower = f.lower;
    p.upper = f.upper;
    calibrate::CrashTestResidual block(model, sc, compare::readMeasurementSet((dir / test).string()), {p}, table);
    if (f.check_step) block.settleStep({f.probe});  // as the diagnosis builds its blocks (a fast degree of freedom)
    std::vector<double> r0(std::size_t(block.size())), rp(r0.size());
    if (!block.evaluate({0.0}, r0.data()) || !block.evaluate({f.probe}, rp.data()))
        throw Error(f.name + " in " + test + ": a residual could not be evaluated");
    double dd = 0, dr = 0;
    for (std::size_t i = 0; i < r0.size(); ++i) {
        const double d = rp[i] - r0[i];
        dd += d * d;
        dr += d * r0[i];
    }
    // A residual sample is weighted by 1 / its channel's peak.
    out.visibility = std::sqrt(dd) * out.truth / f.probe / (0.01 * std::sqrt(double(r0.size())));
    out.estimate = dd > 0 ? -f.probe * dr / dd : 0;
    // A family that scans (its response far from linear in the strength) is read as the
    // diagnosis reads it: the scanned strength that leaves the least residual, where it
    // explains more than the linear read-out (no base parameters here to absorb any).
    double r00 = 0;
    for (double v : r0) r00 += v * v;
    double best = dd > 0 && r00 > 0 ? dr * dr / (dd * r00) : 0;
    const bool linear_in_bounds = out.estimate >= f.lower && out.estimate <= f.upper;
    bool scanned = false;
    for (double s : f.scan) {
        std::vector<double> rs(r0.size());
        if (!block.evaluate({s}, rs.data())) continue;
        double ss = 0;
        for (double v : rs) ss += v * v;
        const double share = 1 - ss / r00;
        if (share > best || (!linear_in_bounds && !scanned && share > 0)) {
            best = share;
            out.estimate = s;
            scanned = true;
        }
    }
    return out;
}

}  // namespace

TEST(FamilySigns, EveryFamilyReadsItsOwnElementWithItsSign) {
    const ModelDescription model = readModelFile(src("models/thorlx_left.urdf"));
    const ChannelTable table = readChannelTable(src("data/channels/thorlx_channels.csv"));
    const std::vector<std::string> tests = {"heel1", "ball3", "achilles1"};
    // The measured quantities as a diagnosis of these tests has them.
    std::vector<diagnose::MeasuredQuantity> measured;
    const auto rows = table.forSide("left");
    for (const auto& name : tests) {
        const RunResult r = runScenario(testScenario(name), table);
        for (const Channel& ch : r.channels.channels) {
            if (!isInstrumentChannel(ch)) continue;
            for (const ChannelSpec& row : rows)
                if (compare::matchKey(row.iso_code) == compare::matchKey(ch.iso_code)) {
                    double peak = 0;
                    for (double v : ch.values) peak = std::max(peak, std::abs(v));
                    auto it = std::find_if(measured.begin(), measured.end(), [&](const auto& m) { return m.quantity == row.quantity; });
                    if (it == measured.end()) measured.push_back({row.quantity, row.unit, peak});
                    else it->peak = std::max(it->peak, peak);
                }
        }
    }
    diagnose::FamilyOptions fo;
    const std::vector<diagnose::CandidateEffect> families = diagnose::discrepancyFamilies(model, measured, fo);
    ASSERT_GT(families.size(), 60u);
    const fs::path dir = fs::temp_directory_path() / ("thorlx_family_signs_" + std::to_string(::getpid()));
    std::vector<std::vector<Read>> reads(families.size(), std::vector<Read>(tests.size()));
    std::vector<std::string> failures(families.size());
    parallelFor(2, families.size(), [&](std::size_t k) {
        const fs::path own = dir / std::to_string(k);
        fs::create_directories(own);
        try {
            for (std::size_t t = 0; t < tests.size(); ++t)
                reads[k][t] = readBack(model, table, families[k], tests[t], own, 100 + t);
        } catch (const std::exception& e) {
            failures[k] = e.what();
        }
    });
    fs::remove_all(dir);
    int checked = 0, beyond_10 = 0;
    for (std::size_t k = 0; k < families.size(); ++k) {
        const diagnose::CandidateEffect& f = families[k];
        if (!failures[k].empty()) {
            // A family that does not apply to a test (a fixture on a moving knee) says so by name.
            EXPECT_NE(failures[k].find(f.adds.front().name), std::string::npos) << f.name << ": " << failures[k];
            continue;
        }
        // The test that sees the family best decides: where it barely shows, noise reads it.
        std::size_t best = 0;
        for (std::size_t t = 1; t < tests.size(); ++t)
            if (reads[k][t].visibility > reads[k][best].visibility) best = t;
        const Read& r = reads[k][best];
        std::printf("  %-48s %-10s truth %-10.4g read %-10.4g (%+6.1f %%)  visibility %.3g\n", f.name.c_str(),
                    tests[best].c_str(), r.truth, r.estimate, 100 * (r.estimate / r.truth - 1), r.visibility);
        if (r.visibility < 0.3) continue;  // the tests hardly see it: observability's business
        ++checked;
        EXPECT_GT(r.estimate * r.truth, 0) << f.name << " in " << tests[best] << ": read " << r.estimate
                                           << " for a truth of " << r.truth << " (the sign turned)";
        // The size: a linear read-out from the probe of a truth at twice it. Where the
        // family's element is strongly nonlinear in its strength (a stop's shift moves
        // where the stop engages), the refit, not the projection, gets it right: the
        // bound is the one the projection must keep to be screened at all.
        EXPECT_NEAR(r.estimate / r.truth, 1.0, 0.6) << f.name << " in " << tests[best];
        if (std::abs(r.estimate / r.truth - 1) > 0.1) ++beyond_10;
    }
    std::printf("  %d of %zu families visible and checked, %d read more than 10 %% off (nonlinear in the strength)\n",
                checked, families.size(), beyond_10);
    EXPECT_GT(checked, 60);
}
