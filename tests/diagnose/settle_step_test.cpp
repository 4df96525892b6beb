// The residual's fixed step for a fast degree of freedom (CrashTestResidual::settleStep):
// a knee fixture that turns (mount_pivot_compliance, 25 urad/(N m)) is beyond what RK3 at
// the residuals' 0.1 ms can follow, and the balance does not say so. Data made at a step
// a tenth as long are matched at the truth only once the block's step is settled; the
// base model's block keeps its 0.1 ms.

#include <cmath>
#include <filesystem>

#include <unistd.h>

#include <gtest/gtest.h>

#include "diagnose_test_support.h"

using namespace thorlx;
using namespace thorlx::test;
namespace fs = std::filesystem;

namespace {

double largest(const std::vector<double>& r) {
    double m = 0;
    for (double v : r) m = std::max(m, std::abs(v));
    return m;
}

}  // namespace

TEST(SettleStep, ATurningFixtureGetsAStepThatFollowsItAndTheBaseKeepsItsOwn) {
    const ModelDescription model = readModelFile(src("models/thorlx_left.urdf"));
    const ChannelTable table = readChannelTable(src("data/channels/thorlx_channels.csv"));
    const ForceElementDescription pivot = siElement("mount_pivot_compliance", "pivot", {{"axis", "y"}},
                                                    {{"compliance", 2.5e-5, "rad/(N*m)"}, {"damping_ratio", 0.2, "1"}});
    Scenario truth = testScenario("heel1");
    truth.leg.extra_forces = {pivot};
    truth.solver.fixed_step = 1e-5;
    const RunResult r = runScenario(truth, table);
    ASSERT_TRUE(r.completed) << r.failure;
    const fs::path dir = fs::temp_directory_path() / ("thorlx_settle_step_" + std::to_string(::getpid()));
    io::IsoMmeHeader h;
    h.test_number = "heel1";
    io::writeIsoMme(r.channels, (dir / "heel1").string(), h);
    const compare::MeasurementSet m = compare::readMeasurementSet((dir / "heel1").string());

    calibrate::CalibrationParameter k;
    k.path = "tibia_compliance_spring.K0";
    k.start = model.parameterByPath("tibia_compliance_spring.K0").value;
    k.scale = k.start;
    k.lower = k.start / 2;
    k.upper = 2 * k.start;
    Scenario with_pivot = testScenario("heel1");
    with_pivot.leg.extra_forces = {pivot};
    calibrate::CrashTestResidual block(model, with_pivot, m, {k}, table);
    std::vector<double> before(std::size_t(block.size())), after(before.size());
    ASSERT_TRUE(block.evaluate({k.start}, before.data()));
    const double step = block.settleStep({k.start});
    ASSERT_TRUE(block.evaluate({k.start}, after.data()));
    EXPECT_LT(step, 1e-4);
    EXPECT_GT(largest(before), 1.0) << "at 0.1 ms the turning fixture's run should be far off";
    EXPECT_LT(largest(after), 0.02) << "settled at " << step << " s, the truth should match its data";
    // Blocks made from it keep the settled step.
    std::vector<double> copy(before.size());
    ASSERT_TRUE(block.withParameters({k}, with_pivot)->evaluate({k.start}, copy.data()));
    EXPECT_EQ(copy, after);

    Scenario base = testScenario("heel1");
    calibrate::CrashTestResidual plain(model, base, m, {k}, table);
    EXPECT_EQ(plain.settleStep({k.start}), 1e-4);
    fs::remove_all(dir);
}
