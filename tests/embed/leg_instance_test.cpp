// The C++ embedding API: the host's knee mount, the host's loads, sub-cycling
// and derivative mode, each against physics or an equivalent existing path.

#include <cmath>
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include "embed_test_support.h"
#include "thorlx/embed/leg_instance.h"
#include "thorlx/host_knee_mount.h"
#include "thorlx/knee_motion_prescription.h"
#include "thorlx/scenario.h"

using namespace thorlx;
using namespace thorlx::embed;
using namespace thorlx::test;
using SimTK::Rotation;
using SimTK::SpatialVec;
using SimTK::Transform;
using SimTK::Vec3;
using SimTK::Vec6;

namespace {

const ChannelTable& table() {
    static const ChannelTable t = readChannelTable(embedSource("data/channels/thorlx_channels.csv"));
    return t;
}
Scenario scenario(const std::string& name) { return readScenarioFile(embedSource("data/scenarios/" + name + ".json")); }
ModelDescription leftModel() { return readModelFile(embedSource("models/thorlx_left.urdf")); }

LegInstance::Options rk3(double step, double leg_step = 0, double rate = 10000) {
    LegInstance::Options o;
    o.solver.integrator = "rk3";
    o.solver.fixed_step = step;
    o.leg_step = leg_step;
    o.output_rate = rate;
    return o;
}

const std::vector<double>& recorded(const LegInstance& leg, const std::string& quantity) {
    for (std::size_t k = 0; k < leg.getChannels().size(); ++k)
        if (leg.getChannels()[k].quantity == quantity) return leg.getRecordedChannels().channels[k].values;
    throw std::runtime_error("no channel for " + quantity);
}

}  // namespace

// ---- the mount's motion ----------------------------------------------------------------

TEST(HostKneeMount, SegmentMeetsItsEndsAndItsDerivativesAreExact) {
    HostKneeMount::Segment g;
    g.t0 = 0.010;
    g.t1 = 0.012;
    g.q0 = Vec6(0.1, -0.2, 0.3, 0.01, 0.02, -0.03);
    g.qdot0 = Vec6(1, 2, -3, 4, -5, 0.5);
    g.q1 = Vec6(0.11, -0.19, 0.29, 0.02, 0.01, -0.02);
    g.qdot1 = Vec6(-1, 0.5, 2, 3, 1, -2);
    Vec6 q, r, a;
    HostKneeMount::evaluate(g, g.t0, &q, &r, nullptr);
    EXPECT_LT((q - g.q0).norm(), 1e-15);
    EXPECT_LT((r - g.qdot0).norm(), 1e-12);
    HostKneeMount::evaluate(g, g.t1, &q, &r, nullptr);
    EXPECT_LT((q - g.q1).norm(), 1e-15);
    EXPECT_LT((r - g.qdot1).norm(), 1e-12);
    const double h = 1e-8;
    for (double t : {0.0105, 0.011, 0.0117, 0.009, 0.013}) {  // inside, and the constant-rate ends
        Vec6 qp, qm, rp, rm;
        HostKneeMount::evaluate(g, t, &q, &r, &a);
        HostKneeMount::evaluate(g, t + h, &qp, &rp, nullptr);
        HostKneeMount::evaluate(g, t - h, &qm, &rm, nullptr);
        EXPECT_LT(((qp - qm) / (2 * h) - r).norm(), 1e-5 * (1 + r.norm())) << t;
        EXPECT_LT(((rp - rm) / (2 * h) - a).norm(), 1e-4 * (1 + a.norm())) << t;
    }
}

TEST(HostKneeMount, CoordinatesAndRatesOfAPoseAndTwist) {
    const Rotation R(SimTK::BodyRotationSequence, 0.3, SimTK::XAxis, -0.4, SimTK::YAxis, 0.5, SimTK::ZAxis);
    const Vec3 p(0.01, -0.02, 0.03), w(2, -1, 3), v(5, 0, -1);
    const Vec6 q = HostKneeMount::coordinatesOf(Transform(R, p));
    EXPECT_NEAR(q[0], 0.3, 1e-12);
    EXPECT_NEAR(q[1], -0.4, 1e-12);
    EXPECT_NEAR(q[2], 0.5, 1e-12);
    EXPECT_EQ(Vec3(q[3], q[4], q[5]), p);
    // The rates carry the rotation along w: R(q + qdot h) = exp(w h) R(q) to first order.
    const Vec6 r = HostKneeMount::ratesOf(q, w, v);
    const double h = 1e-7;
    const Rotation Rh(SimTK::BodyRotationSequence, q[0] + r[0] * h, SimTK::XAxis, q[1] + r[1] * h, SimTK::YAxis,
                      q[2] + r[2] * h, SimTK::ZAxis);
    const Rotation dR = Rh * ~R;  // about w h
    const Vec3 wh = dR.convertRotationToAngleAxis().getSubVec<3>(1) * dR.convertRotationToAngleAxis()[0];
    EXPECT_LT((wh / h - w).norm(), 1e-5 * w.norm());
    EXPECT_EQ(Vec3(r[3], r[4], r[5]), v);
    // Pitched a quarter turn: refused, naming the singularity.
    const Rotation bad(SimTK::BodyRotationSequence, 0, SimTK::XAxis, SimTK::Pi / 2, SimTK::YAxis, 0, SimTK::ZAxis);
    try {
        HostKneeMount::coordinatesOf(Transform(bad, p));
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("singularity"), std::string::npos) << e.what();
    }
}

// ---- the mount against the knee table ----------------------------------------------------

// The sled scenario twice: the knee on its motion table, and on a host's mount
// that the host moves to the table's pose and velocity every 10 us. The table is
// a monotone cubic per interval and the host's Hermite segments between its
// samples reproduce it, so both legs see the same knee motion. Over the first
// 8 ms (before the table's first inner knot, where its acceleration steps) the
// host-driven leg at 10 us agrees with the table-driven leg at a fine step.
// (The table-driven leg converges only at first order in the step with rk3,
// about 3e-3 relative at 10 us: hence its fine step here; docs/embedding.md.)
TEST(LegInstanceHostMount, HostDrivenSledMatchesTheKneeTable) {
    const Scenario sc = scenario("sled_deceleration");
    LegInstance table_leg(readModelFile(sc.model_file), sc.leg, table(), rk3(2.5e-7));
    LegConfiguration cfg = sc.leg;
    cfg.knee_motion.reset();
    cfg.host_knee_mount = true;
    LegInstance host_leg(readModelFile(sc.model_file), cfg, table(), rk3(1e-5));
    ASSERT_TRUE(host_leg.hasHostKneeMount());
    ASSERT_FALSE(table_leg.hasHostKneeMount());

    const KneeMotionPrescription knee(*sc.leg.knee_motion);
    host_leg.setKneeTarget(0, Transform(knee.position(0)), Vec3(0), knee.velocity(0));  // already riding at 5 m/s
    const double h = 1e-5;
    double worst_wrench = 0, peak_wrench = 0;
    for (int k = 1; k <= 800; ++k) {
        const double t = k * h;
        host_leg.setKneeTarget(t, Transform(knee.position(t)), Vec3(0), knee.velocity(t));
        host_leg.advanceTo(t);
        table_leg.advanceTo(t);
        EXPECT_LT((host_leg.getLinkPose(0).p() - table_leg.getLinkPose(0).p()).norm(), 1e-12) << t;
        if (k % 50 == 0) {
            const SpatialVec a = host_leg.getKneeWrench(), b = table_leg.getKneeWrench();
            worst_wrench = std::max(worst_wrench, (a[1] - b[1]).norm());
            peak_wrench = std::max(peak_wrench, b[1].norm());
        }
    }
    EXPECT_GT(peak_wrench, 100.0);  // the sled does push the leg
    EXPECT_LT(worst_wrench, 1e-4 * peak_wrench);
    double worst = 0;
    std::string worst_q;
    for (std::size_t c = 0; c < host_leg.getChannels().size(); ++c) {
        // The balance error is a round-off residual; the host's leg books its initial motion
        // (the jump onto the moving sled) as the mount's external work, the table's leg as
        // initial energy.
        const std::string& q = host_leg.getChannels()[c].quantity;
        if (q == "energy.balance_error" || q == "energy.external_work") continue;
        const double d = relativeDifference(host_leg.getRecordedChannels().channels[c].values,
                                            table_leg.getRecordedChannels().channels[c].values);
        if (d > worst) worst = d, worst_q = host_leg.getChannels()[c].quantity;
    }
    EXPECT_LT(worst, 2e-4) << worst_q;
    const double ke0 = table_leg.getRecordedChannels().channels[0].values.size() ? 0.5 * host_leg.getLeg().calcLegMass() * 25 : 0;
    EXPECT_NEAR(recorded(host_leg, "energy.external_work").front(), ke0, 1e-9 * ke0);  // riding at 5 m/s from t = 0
    std::printf("host mount vs knee table: worst channel %.3g relative (%s), knee force %.3g N of %.3g N\n", worst,
                worst_q.c_str(), worst_wrench, peak_wrench);
}

// The host-driven leg converges fast in its step (a third-order method on smooth
// segments): 10 us and 2.5 us agree closely up to the table's first inner knot.
TEST(LegInstanceHostMount, HostDrivenSledConvergesInTheHostStep) {
    const Scenario sc = scenario("sled_deceleration");
    LegConfiguration cfg = sc.leg;
    cfg.knee_motion.reset();
    cfg.host_knee_mount = true;
    const KneeMotionPrescription knee(*sc.leg.knee_motion);
    std::vector<std::unique_ptr<LegInstance>> legs;
    for (double h : {1e-5, 2.5e-6}) {
        legs.emplace_back(new LegInstance(readModelFile(sc.model_file), cfg, table(), rk3(h)));
        LegInstance& leg = *legs.back();
        leg.setKneeTarget(0, Transform(knee.position(0)), Vec3(0), knee.velocity(0));
        const int n = int(std::lround(0.008 / h));
        for (int k = 1; k <= n; ++k) {
            const double t = k * h;
            leg.setKneeTarget(t, Transform(knee.position(t)), Vec3(0), knee.velocity(t));
            leg.advanceTo(t);
        }
    }
    // The instruments (load cells, accelerometers, joint readings) converge fast; the
    // energy ledgers of elements that go slack (the Achilles cable) more slowly.
    double worst = 0, worst_all = 0;
    std::string worst_q;
    for (std::size_t c = 0; c < legs[0]->getChannels().size(); ++c) {
        const std::string& q = legs[0]->getChannels()[c].quantity;
        if (q == "energy.balance_error") continue;  // a round-off residual
        const double d = relativeDifference(legs[0]->getRecordedChannels().channels[c].values,
                                            legs[1]->getRecordedChannels().channels[c].values);
        worst_all = std::max(worst_all, d);
        if (q.rfind("energy.", 0) == 0) continue;
        if (d > worst) worst = d, worst_q = q;
    }
    EXPECT_LT(worst, 1e-5) << worst_q;
    EXPECT_LT(worst_all, 1e-3);
    std::printf("host mount, 10 us against 2.5 us over 8 ms: worst instrument %.3g relative (%s), any channel %.3g\n",
                worst, worst_q.c_str(), worst_all);
}

TEST(LegInstanceHostMount, KneeFollowsARotatingTargetAndTheWrenchBalancesMomentum) {
    LegConfiguration cfg;
    cfg.host_knee_mount = true;
    LegInstance leg(leftModel(), cfg, table(), rk3(1e-5));
    const int foot = leg.findLink("foot");
    Vec3 ball;
    ASSERT_EQ(leg.findSite("ball_of_foot", ball), foot);
    // The knee swings about Y (a leg rotating forward) and translates, a toe load pushes.
    const double h = 1e-5, w = 20;  // rad/s about Y
    for (int k = 1; k <= 2000; ++k) {
        const double t = k * h, a = 0.5 * w * t * t / 0.02;  // spin-up over 20 ms
        const double wt = w * t / 0.02;
        leg.setKneeTarget(t, Transform(Rotation(a, SimTK::YAxis), Vec3(2 * t, 0, 0)), Vec3(0, wt, 0), Vec3(2, 0, 0));
        leg.setLinkLoad(foot, ball, Vec3(0, 0, -300 * std::sin(t / 0.02 * SimTK::Pi)));
        leg.advanceTo(t);
        if (k % 250 == 0) {
            const Transform X = leg.getLinkPose(leg.findLink("knee_clevis"));
            EXPECT_LT((X.p() - Vec3(2 * t, 0, 0)).norm(), 1e-12);
            EXPECT_LT(std::abs(X.R().convertRotationToAngleAxis()[0] - a), 1e-12);
            EXPECT_LT((leg.getLinkVelocity(0)[0] - Vec3(0, wt, 0)).norm(), 1e-9);
            // Newton for the whole leg: the mount's force on it plus the host's load is
            // the rate of its momentum (no gravity in this configuration).
            const Vec3 F = -leg.getKneeWrench()[1] + Vec3(0, 0, -300 * std::sin(t / 0.02 * SimTK::Pi));
            const SimTK::State& s = leg.getCurrentState();  // realized to accelerations by getKneeWrench
            const auto& matter = leg.getLeg().getMatter();
            const Vec3 ma = matter.calcSystemMass(s) * matter.calcSystemMassCenterAccelerationInGround(s);
            EXPECT_LT((F - ma).norm(), 1e-6 * (1 + ma.norm())) << "t = " << t;
        }
    }
    // Work done by the mount and the load is accounted for.
    const Energies e = leg.getEnergies();
    EXPECT_GT(std::abs(e.external_work), 0.1);
    EXPECT_LT(std::abs(e.balance_error), 1e-4 * std::abs(e.external_work));
}

// ---- loads -------------------------------------------------------------------------------

TEST(LegInstanceLoads, ToePanForceCompressesTheTibiaAndIsExternalWork) {
    LegConfiguration cfg;
    LegInstance leg(leftModel(), cfg, table(), rk3(1e-5));
    Vec3 ball;
    const int foot = leg.findSite("ball_of_foot", ball);
    leg.setLinkLoad(foot, ball, Vec3(0, 0, -2000));  // up the tibia, N
    for (int k = 1; k <= 300; ++k) leg.advanceTo(k * 1e-4);
    const double fz = leg.getQuantity(leg.findQuantity("lower_load_cell.Fz"));
    EXPECT_LT(fz, -500) << "lower tibia axial force " << fz << " N (J211: compression negative)";
    const Energies e = leg.getEnergies();
    EXPECT_GT(e.external_work, 0);
    EXPECT_LT(std::abs(e.balance_error), 1e-4 * e.external_work);
    // Cleared: no more work is done.
    leg.clearLoads();
    leg.advanceTo(0.0301);
    const double w0 = leg.getEnergies().external_work;
    leg.advanceTo(0.035);
    EXPECT_NEAR(leg.getEnergies().external_work, w0, 1e-12 * std::abs(w0));
}

// A reading effect (an instrument's lag) acts on the embedded leg's channels as on
// thorlx::simulate's: the recorded Fz is the one without it, 3 samples (0.3 ms) late; every
// other channel is untouched; the live value holds the last recorded one; without a
// recording the leg is refused by name.
TEST(LegInstanceReadings, AnInstrumentLagDelaysTheRecordedChannelAsInSimulate) {
    ForceElementDescription lag;
    lag.type = "sensor_dynamics";
    lag.name = "slow_cell";
    lag.refs["quantity"] = "lower_load_cell.Fz";
    for (const auto& [n, v] : {std::pair<const char*, double>{"lag", 3e-4}, {"time_constant", 0}}) {
        Parameter p;
        p.name = n;
        p.value = p.file_value = v;
        p.unit = p.dimension = "s";
        p.source = "test";
        lag.params[n] = p;
    }
    auto run = [&](bool with_lag) {
        LegConfiguration cfg;
        if (with_lag) cfg.extra_forces = {lag};
        auto leg = std::make_unique<LegInstance>(leftModel(), cfg, table(), rk3(1e-5));
        Vec3 ball;
        leg->setLinkLoad(leg->findSite("ball_of_foot", ball), ball, Vec3(0, 0, -2000));
        for (int k = 1; k <= 100; ++k) leg->advanceTo(k * 1e-4);
        return leg;
    };
    const auto plain = run(false);
    const auto lagged = run(true);
    const std::vector<double>& a = recorded(*plain, "lower_load_cell.Fz");
    const std::vector<double>& b = recorded(*lagged, "lower_load_cell.Fz");
    ASSERT_EQ(a.size(), b.size());
    double peak = 0;
    for (double v : a) peak = std::max(peak, std::abs(v));
    ASSERT_GT(peak, 100);
    for (std::size_t i = 3; i < a.size(); ++i) ASSERT_NEAR(b[i], a[i - 3], 1e-9 * peak) << "sample " << i;
    for (std::size_t k = 0; k < plain->getChannels().size(); ++k)
        if (plain->getChannels()[k].quantity != "lower_load_cell.Fz")
            EXPECT_EQ(plain->getRecordedChannels().channels[k].values, lagged->getRecordedChannels().channels[k].values)
                << plain->getChannels()[k].quantity;
    std::vector<double> row(lagged->getChannels().size());
    lagged->getChannelValues(row.data());
    for (std::size_t k = 0; k < row.size(); ++k)
        if (lagged->getChannels()[k].quantity == "lower_load_cell.Fz") EXPECT_EQ(row[k], b.back());
    LegConfiguration cfg;
    cfg.extra_forces = {lag};
    try {
        LegInstance none(leftModel(), cfg, table(), rk3(1e-5, 0, 0));
        ADD_FAILURE() << "a reading effect without a recording was accepted";
    } catch (const EmbedError& e) {
        EXPECT_EQ(e.kind(), EmbedError::InvalidArgument);
        EXPECT_NE(std::string(e.what()).find("reading effects"), std::string::npos) << e.what();
    }
}

// ---- sub-cycling ---------------------------------------------------------------------------

TEST(LegInstanceSubCycling, LegStepHoldsBetweenBoundariesAndEqualsAHostAtThatStep) {
    LegConfiguration cfg;
    Vec3 ball;
    // Host at 10 us, leg step 100 us; against a host stepping at 100 us.
    LegInstance sub(leftModel(), cfg, table(), rk3(1e-5, 1e-4));
    LegInstance ref(leftModel(), cfg, table(), rk3(1e-5));
    const int foot = sub.findSite("ball_of_foot", ball);
    for (int k = 1; k <= 2000; ++k) {
        const double t = k * 1e-5;
        const Vec3 f(0, 0, -1000 * std::sin(SimTK::Pi * (std::floor(t / 1e-4 + 1e-9) * 1e-4) / 0.02));
        sub.setLinkLoad(foot, ball, f);
        sub.advanceTo(t);
        EXPECT_NEAR(sub.getTime(), std::floor(t / 1e-4 + 1e-9) * 1e-4, 1e-15) << k;
        if (k % 10 == 0) {
            ref.setLinkLoad(foot, ball, f);
            ref.advanceTo(t);
        }
    }
    for (std::size_t c = 0; c < sub.getChannels().size(); ++c)
        EXPECT_EQ(sub.getRecordedChannels().channels[c].values, ref.getRecordedChannels().channels[c].values)
            << sub.getChannels()[c].quantity;
}

// ---- derivative mode -------------------------------------------------------------------------

// The host integrates ball3 with its own classical RK4 at 5 us; the leg's own
// rk-merson at tight accuracy is the reference.
TEST(LegInstanceDerivativeMode, HostRk4MatchesTheLegsOwnIntegrator) {
    const Scenario sc = scenario("ball3");
    LegInstance::Options tight;
    tight.solver.accuracy = 1e-9;
    LegInstance own(readModelFile(sc.model_file), sc.leg, table(), tight);
    LegInstance host(readModelFile(sc.model_file), sc.leg, table(), tight);
    const int n = host.getStateSize();
    std::vector<double> y(n), k1(n), k2(n), k3(n), k4(n), tmp(n);
    double t = 0;
    host.getState(t, y.data());
    const double h = 5e-6;
    auto f = [&](double tt, const std::vector<double>& yy, std::vector<double>& out) {
        host.setState(tt, yy.data());
        host.calcStateDerivative(out.data());
    };
    for (int step = 0; step < 2000; ++step) {  // 10 ms: the impact's loading phase
        f(t, y, k1);
        for (int i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
        f(t + 0.5 * h, tmp, k2);
        for (int i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
        f(t + 0.5 * h, tmp, k3);
        for (int i = 0; i < n; ++i) tmp[i] = y[i] + h * k3[i];
        f(t + h, tmp, k4);
        for (int i = 0; i < n; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        t = (step + 1) * h;
    }
    host.setState(t, y.data());
    own.advanceTo(t);
    const int fz = host.findQuantity("lower_load_cell.Fz");
    const double a = host.getQuantity(fz), b = own.getQuantity(fz);
    EXPECT_GT(std::abs(b), 100.0);
    EXPECT_NEAR(a, b, 1e-5 * std::abs(b)) << "host RK4 " << a << " N, leg's rk-merson " << b << " N";
    EXPECT_LT(std::abs(host.getEnergies().balance_error), 1e-6 * 0.5 * 5 * 3.17 * 3.17);
    // The modes do not mix.
    EXPECT_THROW(host.advanceTo(t + 1e-5), EmbedError);
    EXPECT_THROW(own.setState(t, y.data()), EmbedError);
}

TEST(LegInstanceDerivativeMode, KneeCoordinatesComeFromTheMountNotFromY) {
    LegConfiguration cfg;
    cfg.host_knee_mount = true;
    LegInstance leg(leftModel(), cfg, table(), rk3(1e-5, 0, 0));
    std::vector<double> y(leg.getStateSize()), yd(leg.getStateSize());
    double t = 0;
    leg.getState(t, y.data());
    leg.setKneeTarget(0.001, Transform(Vec3(0.01, 0, 0)), Vec3(0), Vec3(10, 0, 0));
    const int qx = leg.getLeg().getKneeMountBody().getFirstQIndex(leg.getCurrentState()) + 3;  // px
    y[qx] = 123;  // the host's integration of a prescribed coordinate is overwritten
    leg.setState(0.001, y.data());
    leg.calcStateDerivative(yd.data());
    leg.getState(t, y.data());
    EXPECT_NEAR(y[qx], 0.01, 1e-15);
    EXPECT_NEAR(yd[qx], 10, 1e-12);
    EXPECT_NEAR(leg.getLinkPose(0).p()[0], 0.01, 1e-15);
}
