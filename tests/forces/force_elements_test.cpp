// Every force element of the bundled model, in the states of real impacts:
//   power delivered to the bodies + d(stored energy)/dt + dissipated power = 0,
//   dissipated power >= 0, and with dissipation off, dissipated power = 0.
// dV/dt is a central difference along the state's own motion (q, z), so this
// checks each element's force against its own energy function.

#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "thorlx/channel_table.h"
#include "thorlx/forces/force_element.h"
#include "thorlx/leg.h"
#include "thorlx/scenario.h"
#include "thorlx/simulation.h"

using namespace SimTK;

namespace {

struct ElementPower { double delivered = 0, storage_rate = 0, dissipated = 0; };

ElementPower powerOf(const thorlx::Leg& leg, const thorlx::ForceElement& e, const State& s0) {
    const MultibodySystem& sys = leg.getSystem();
    const SimbodyMatterSubsystem& m = leg.getMatter();
    sys.realize(s0, Stage::Acceleration);
    Vector_<SpatialVec> F(m.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
    Vector_<Vec3> particles;
    Vector f(s0.getNU(), 0.0);
    e.calcForce(s0, F, particles, f);
    ElementPower p;
    for (MobilizedBodyIndex b(0); b < m.getNumBodies(); ++b) {
        const SpatialVec& V = m.getMobilizedBody(b).getBodyVelocity(s0);
        p.delivered += ~F[b][0] * V[0] + ~F[b][1] * V[1];
    }
    p.delivered += ~f * s0.getU();
    p.dissipated = e.calcDissipatedPower(s0);
    const double h = 1e-7;
    auto energyAt = [&](double sign) {
        State s = s0;
        s.updQ() += sign * h * s0.getQDot();
        s.updZ() += sign * h * s0.getZDot();
        sys.realize(s, Stage::Velocity);
        return e.calcPotentialEnergy(s);
    };
    p.storage_rate = (energyAt(+1) - energyAt(-1)) / (2 * h);
    return p;
}

void checkScenario(const std::string& name, bool dissipation, double t_probe,
                   const std::map<std::string, double>& overrides = {}) {
    thorlx::Scenario sc = thorlx::readScenarioFile(std::string(THORLX_SOURCE_DIR) + "/data/scenarios/" + name + ".json");
    sc.leg.dissipation = dissipation;
    for (const auto& kv : overrides) sc.leg.parameters[kv.first] = kv.second;
    thorlx::Leg leg(thorlx::readModelFile(sc.model_file), sc.leg);
    RungeKuttaMersonIntegrator integ(leg.getSystem());
    integ.setAccuracy(1e-7);
    TimeStepper ts(leg.getSystem(), integ);
    ts.initialize(leg.getInitialState());
    int checked = 0;
    for (double t = t_probe; t < t_probe + 0.006; t += 0.002) {
        ts.stepTo(t);
        const State& s = integ.getState();
        for (const std::string& n : leg.getForceElementNames()) {
            const thorlx::ForceElement* e = leg.findForceElement(n);
            const ElementPower p = powerOf(leg, *e, s);
            const double scale = 1 + std::abs(p.delivered) + std::abs(p.storage_rate);
            SCOPED_TRACE(name + " / " + n + " at t = " + std::to_string(t));
            EXPECT_NEAR(p.delivered + p.storage_rate + p.dissipated, 0.0, 1e-5 * scale)
                << "delivered " << p.delivered << " W, dV/dt " << p.storage_rate << " W, dissipated " << p.dissipated << " W";
            EXPECT_GE(p.dissipated, -1e-12 * scale);
            if (!dissipation) EXPECT_EQ(p.dissipated, 0.0);
            if (std::abs(p.delivered) > 1e-3) ++checked;
        }
    }
    EXPECT_GT(checked, 3) << "the probe times should find elements under load";
}

}  // namespace

TEST(ForceElements, PowerBalancesInBall3) { checkScenario("ball3", true, 0.004); }
TEST(ForceElements, PowerBalancesInBall3WithoutDissipation) { checkScenario("ball3", false, 0.004); }
TEST(ForceElements, PowerBalancesWithAchillesHysteresis) {
    checkScenario("achilles3", true, 0.004, {{"achilles_cable.hysteresis_force", 150.0}});
    checkScenario("achilles3", true, 0.030, {{"achilles_cable.hysteresis_force", 150.0}});  // unloading
}
// A 1 N hysteresis is a stiff state (s |de/dt| / Fh ~ 1e5 /s): the calibration's fixed
// step of 0.1 ms is far too long for it. The run must still finish with a bounded
// force and a balanced ledger, not turn non-finite (as it did, failing a fit from 0).
TEST(ForceElements, AStiffAchillesHysteresisStaysBoundedOnAFixedStep) {
    thorlx::Scenario sc = thorlx::readScenarioFile(std::string(THORLX_SOURCE_DIR) + "/data/scenarios/achilles1.json");
    sc.solver = thorlx::SolverOptions{"rk3", 1e-6, 1e-4, 0};
    const thorlx::ChannelTable table = thorlx::readChannelTable(std::string(THORLX_SOURCE_DIR) + "/data/channels/thorlx_channels.csv");
    const thorlx::RunResult off = thorlx::runScenario(sc, table);
    sc.leg.parameters["achilles_cable.hysteresis_force"] = 1.0;
    const thorlx::RunResult on = thorlx::runScenario(sc, table);
    ASSERT_TRUE(on.completed);
    EXPECT_LT(on.energy_error, 1e-3);
    const thorlx::Channel* a_off = off.channels.find("11ACHILE00THFOR0");
    const thorlx::Channel* a_on = on.channels.find("11ACHILE00THFOR0");
    ASSERT_TRUE(a_off && a_on);
    double peak_off = 0, peak_on = 0;
    for (double v : a_off->values) peak_off = std::max(peak_off, std::abs(v));
    for (double v : a_on->values) peak_on = std::max(peak_on, std::abs(v));
    EXPECT_GT(peak_off, 100);                      // the cable is loaded
    EXPECT_NEAR(peak_on, peak_off, 0.05 * peak_off);  // 1 N of hysteresis changes little
}

TEST(ForceElements, PowerBalancesWithTheCatalogueEffectsOn) {
    const std::map<std::string, double> on = {
        {"achilles_cable.capstan_friction", 0.3},  {"ankle_dorsi_friction.coulomb", 2.0},
        {"ankle_dorsi_friction.viscous", 1.0},     {"ankle_pin_rubber_supports.stiffness", 20.0},
        {"ankle_pin_rubber_supports.damping", 0.5}, {"ball_of_foot_skin.rate_stiffening", 0.3},
        {"ankle_dorsi_soft_stop.bottoming_stiffness", 200.0}, {"ankle_dorsi_soft_stop.bottoming_angle", 0.2},
        {"tibia_slider_friction.coulomb", 50.0},   {"tibia_slider_friction.viscous", 100.0}};
    checkScenario("ball3", true, 0.004, on);
    checkScenario("ball3", true, 0.030, on);
}
TEST(ForceElements, PowerBalancesInHeel1) { checkScenario("heel1", true, 0.002); }
TEST(ForceElements, PowerBalancesInSkin1) { checkScenario("skin1", true, 0.002); }
