// The elements behind the diagnosis's generic families (discrepancy_families.h):
// at zero strength each is the base model bit for bit; switched on, each changes
// what it should, the energy balance still closes, and bad entries are refused
// by name.

#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

#include "sim_test_support.h"
#include "thorlx/diagnose/discrepancy_families.h"
#include "thorlx/diagnose/discrepancy_locator.h"
#include "thorlx/diagnose/observability.h"
#include "thorlx/error.h"

using namespace thorlx;
using namespace thorlx::test;

namespace {

RunResult runWith(const Scenario& sc, const std::vector<ForceElementDescription>& extra, double duration = 0.04) {
    const ModelDescription m = readModelFile(sourcePath("models/thorlx_left.urdf"));
    LegConfiguration cfg = sc.leg;
    cfg.extra_forces = extra;
    const Leg leg(m, cfg);
    RunOptions o;
    o.duration = duration;
    o.output_rate = sc.output_rate;
    o.solver = sc.solver;
    RunResult r = simulate(leg, bundledTable(), o);
    if (!r.completed) throw Error(r.failure);
    return r;
}

bool bitIdentical(const RunResult& a, const RunResult& b) {
    if (a.channels.channels.size() != b.channels.channels.size()) return false;
    for (std::size_t k = 0; k < a.channels.channels.size(); ++k)
        if (a.channels.channels[k].values != b.channels.channels[k].values) return false;
    return true;
}

ForceElementDescription withStrength(ForceElementDescription fe, const std::string& param, double v) {
    fe.params.at(param).value = v;
    return fe;
}

const diagnose::CandidateEffect& family(const std::vector<diagnose::CandidateEffect>& fs, const std::string& name) {
    for (const auto& f : fs)
        if (f.name == name) return f;
    throw std::runtime_error("no family " + name);
}

std::vector<diagnose::CandidateEffect> families() {
    const ModelDescription m = readModelFile(sourcePath("models/thorlx_left.urdf"));
    return diagnose::discrepancyFamilies(m, {{"lower_load_cell.My", "Nm", 100}, {"lower_load_cell.Fz", "N", 3000},
                                             {"lower_load_cell.Fx", "N", 500}});
}

}  // namespace

TEST(FamilyElements, EveryFamilyAtZeroIsTheBaseModelBitForBit) {
    const Scenario sc = bundledScenario("ball3");
    const RunResult base = runWith(sc, {}, 0.02);
    for (const auto& f : families()) {
        ASSERT_EQ(f.adds.size(), 1u) << f.name;
        EXPECT_TRUE(bitIdentical(base, runWith(sc, f.adds, 0.02))) << f.name;
    }
}

TEST(FamilyElements, EveryFamilyAtItsProbeChangesSomethingAndKeepsTheBalance) {
    const Scenario ball = bundledScenario("ball3");
    const RunResult base = runWith(ball, {}, 0.02);
    for (const auto& f : families()) {
        if (f.family == "stop_free_play" || f.family == "stop_shift" || f.family.rfind("stop_scale", 0) == 0)
            if (f.name.find("dorsi") == std::string::npos) continue;  // the ball test turns the dorsi axis only
        if (f.where.find("tibia_slider") != std::string::npos) continue;  // locked in the ball tests
        // In the ball test the tibia is rigid and welded to Ground: the masses above the
        // lower cell move nothing; the heel pad does not touch; the skin is not fitted.
        if ((f.family == "mass_error" || f.family == "point_mass") && f.where != "link foot" && f.where.find("ankle") == std::string::npos)
            continue;
        if (f.where.find("heel_pad") != std::string::npos) continue;
        if (f.where.find("tibia_skin") != std::string::npos) continue;  // not fitted in the ball tests
        const ForceElementDescription& fe = f.adds.front();
        const std::string param = f.strength.substr(fe.name.size() + 1);
        const RunResult r = runWith(ball, {withStrength(fe, param, f.probe)}, 0.02);
        EXPECT_FALSE(bitIdentical(base, r)) << f.name << " at its probe changed nothing";
        EXPECT_LT(r.energy_error, 1e-3) << f.name;
    }
}

namespace {
ForceElementDescription entry(const std::string& type, const std::string& name, std::map<std::string, std::string> refs,
                              const std::vector<std::tuple<const char*, double, const char*>>& params) {
    ForceElementDescription fe;
    fe.type = type;
    fe.name = name;
    fe.refs = std::move(refs);
    for (const auto& [n, v, unit] : params) {
        Parameter p;
        p.name = n;
        p.value = p.file_value = v;
        p.unit = p.dimension = unit;
        p.source = "test";
        fe.params[n] = p;
    }
    return fe;
}
ForceElementDescription oscillator(const std::string& link, const std::string& axis, double fraction, double hz, double zeta) {
    return entry("attached_oscillator", "osc", {{"link", link}, {"axis", axis}},
                 {{"mass_fraction", fraction, "1"}, {"frequency", hz, "1/s"}, {"damping_ratio", zeta, "1"}});
}
ForceElementDescription stiffening(const std::string& contact, double s, double d_ref, double power) {
    return entry("contact_stiffening", "stiff", {{"contact", contact}},
                 {{"stiffening", s, "1"}, {"reference_penetration", d_ref, "m"}, {"power", power, "1"}});
}
}  // namespace

// A joint's axis as built (joint_axis_tilt): at zero the axis as drawn, bit for bit; a
// degree off, the dorsi pin turns about another line and the balance still closes.
static ForceElementDescription axisTilt(const std::string& joint, double a, double b) {
    return entry("joint_axis_tilt", "tilt", {{"joint", joint}}, {{"tilt_a", a, "rad"}, {"tilt_b", b, "rad"}});
}

TEST(FamilyElements, AnAxisTiltAtZeroIsTheAxisAsDrawnAndTurnedKeepsTheBalance) {
    const Scenario ball = bundledScenario("ball3");
    const RunResult base = runWith(ball, {}, 0.02);
    EXPECT_TRUE(bitIdentical(base, runWith(ball, {axisTilt("ankle_dorsi", 0, 0)}, 0.02)));
    for (const auto& [a, b] : {std::pair<double, double>{0.02, 0}, {0, 0.02}}) {
        const RunResult r = runWith(ball, {axisTilt("ankle_dorsi", a, b)}, 0.02);
        EXPECT_FALSE(bitIdentical(base, r)) << a << " " << b;
        EXPECT_LT(r.energy_error, 1e-3) << a << " " << b;
    }
}

// A mass at a link's centre of mass (link_point_mass) is the link made heavier with its
// central inertia as filed: the same channels as the model file's foot mass edited, to
// rounding; link_mass_error (mass and inertia alike) is another leg.
TEST(FamilyElements, APointMassIsTheHeavierLinkWithItsInertiaAsFiled) {
    const Scenario sc = bundledScenario("ball3");
    ModelDescription heavier = readModelFile(sourcePath("models/thorlx_left.urdf"));
    for (auto& l : heavier.links)
        if (l.name == "foot") l.mass *= 1.08;
    LegConfiguration cfg = sc.leg;
    RunOptions o;
    o.duration = 0.04;
    o.output_rate = sc.output_rate;
    o.solver = sc.solver;
    const RunResult edited = simulate(Leg(heavier, cfg), bundledTable(), o);
    ASSERT_TRUE(edited.completed) << edited.failure;
    const auto fs = families();
    const RunResult point = runWith(sc, {withStrength(family(fs, "point_mass:foot").adds.front(), "mass_fraction", 0.08)});
    const RunResult density = runWith(sc, {withStrength(family(fs, "mass_error:foot").adds.front(), "scale_error", 0.08)});
    const auto& a = channelOf(edited, "ankle_dorsi.angle");
    const auto& b = channelOf(point, "ankle_dorsi.angle");
    const auto& c = channelOf(density, "ankle_dorsi.angle");
    double peak = 0, d_point = 0, d_density = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        peak = std::max(peak, std::abs(a[i]));
        d_point = std::max(d_point, std::abs(a[i] - b[i]));
        d_density = std::max(d_density, std::abs(a[i] - c[i]));
    }
    EXPECT_LT(d_point, 1e-9 * peak + 1e-12);
    EXPECT_GT(d_density, 1e-4 * peak);  // the inertia scaled too: a different leg
    EXPECT_LT(std::abs(point.energy_error), 1e-3);
}

TEST(FamilyElements, FreePlayLeavesTheStopSilentInsideTheBand) {
    // The quasi-static eversion test: within +-free play the stop's elastic moment is gone.
    const Scenario sc = bundledScenario("cert_inversion_eversion");
    ForceElementDescription fe = family(families(), "stop_free_play:ankle_eversion_soft_stop").adds.front();
    fe.params.at("free_play").value = 0.05;
    const RunResult base = runWith(sc, {}, 0.5), worn = runWith(sc, {fe}, 0.5);
    const auto& a0 = channelOf(base, "ankle_eversion.angle");
    const auto& a1 = channelOf(worn, "ankle_eversion.angle");
    // The same moment history turns the worn ankle further: by the free play, once the stop bears.
    EXPECT_GT(maxOf(a1), maxOf(a0) + 0.04);
    EXPECT_LT(worn.energy_error, 1e-3);
}

TEST(FamilyElements, AMountComplianceLetsTheKneeGiveAndStoresEnergy) {
    const Scenario sc = bundledScenario("heel1");
    ForceElementDescription fe = family(families(), "series_compliance:knee_mount_z").adds.front();
    fe.params.at("compliance").value = 5e-7;
    const RunResult r = runWith(sc, {fe});
    EXPECT_LT(r.energy_error, 1e-3);
    const RunResult base = runWith(sc, {});
    // A softer load path: the peak axial force falls.
    EXPECT_LT(std::abs(minOf(channelOf(r, "lower_load_cell.Fz"))), std::abs(minOf(channelOf(base, "lower_load_cell.Fz"))));
}

// The fixture giving in rotation (mount_pivot_compliance, the root a pin about Ground y):
// the upper cell's moment, which the weld took, now turns the leg, the energy balance
// closes, and a second fixture at the root is refused.
static ForceElementDescription pivotAbout(const std::string& axis, double compliance) {
    ForceElementDescription fe;
    fe.type = "mount_pivot_compliance";
    fe.name = "pivot_" + axis;
    fe.refs["axis"] = axis;
    for (const auto& [n, v, u] : {std::tuple<const char*, double, const char*>{"compliance", compliance, "rad/(N*m)"},
                                  {"damping_ratio", 0.2, "1"}}) {
        Parameter p;
        p.name = n;
        p.value = p.file_value = v;
        p.unit = p.dimension = u;
        p.source = "test";
        fe.params[n] = p;
    }
    return fe;
}

TEST(FamilyElements, AMountPivotLetsTheKneeTurnAndKeepsTheBalance) {
    const Scenario sc = bundledScenario("ball3");
    ForceElementDescription fe = pivotAbout("y", 5e-5);  // 20 kN m/rad
    const RunResult r = runWith(sc, {fe});
    EXPECT_LT(r.energy_error, 1e-3);
    const RunResult base = runWith(sc, {});
    double d = 0, peak = 0;
    const auto& a = channelOf(r, "upper_load_cell.My");
    const auto& b = channelOf(base, "upper_load_cell.My");
    for (std::size_t i = 0; i < a.size(); ++i) {
        d = std::max(d, std::abs(a[i] - b[i]));
        peak = std::max(peak, std::abs(b[i]));
    }
    EXPECT_GT(d, 1e-3 * peak) << "the knee's moment changed by " << d << " of a peak " << peak;
    const ForceElementDescription x = pivotAbout("x", 5e-5);
    EXPECT_NO_THROW(runWith(sc, {x}));
    EXPECT_THROW(runWith(sc, {fe, x}), Error);  // one fixture at the root
}

TEST(FamilyElements, CrossTalkAddsTheSourceReading) {
    const Scenario sc = bundledScenario("heel1");
    ForceElementDescription fe = family(families(), "cross_talk:lower_load_cell.My<-Fz").adds.front();
    fe.params.at("coefficient").value = 0.01;
    const RunResult base = runWith(sc, {}), r = runWith(sc, {fe});
    const auto& my0 = channelOf(base, "lower_load_cell.My");
    const auto& my1 = channelOf(r, "lower_load_cell.My");
    const auto& fz = channelOf(base, "lower_load_cell.Fz");
    for (std::size_t i = 0; i < my0.size(); i += 50) EXPECT_NEAR(my1[i], my0[i] + 0.01 * fz[i], 1e-9 * (1 + std::abs(fz[i])));
}

// A transducer's lag: each of its channels late by the lag (5 samples), each with
// a filter of its own; every other channel untouched, bit for bit.
TEST(FamilyElements, ATransducerLagDelaysEachOfItsChannelsAndNothingElse) {
    const Scenario sc = bundledScenario("heel1");
    ForceElementDescription fe = family(families(), "sensor_lag:lower_load_cell").adds.front();
    EXPECT_EQ(fe.refs.at("quantity"), "lower_load_cell");
    fe.params.at("lag").value = 5e-4;
    const RunResult base = runWith(sc, {}), r = runWith(sc, {fe});
    int late = 0;
    for (std::size_t k = 0; k < base.channels.channels.size(); ++k) {
        const Channel& b = base.channels.channels[k];
        const Channel& c = r.channels.channels[k];
        if (b.iso_code.find("LOTHFO") == std::string::npos && b.iso_code.find("LOTHMO") == std::string::npos) {
            if (b.iso_code.find("ENRG") == std::string::npos) EXPECT_EQ(c.values, b.values) << b.iso_code;
            continue;
        }
        ++late;
        double peak = 0;
        for (double v : b.values) peak = std::max(peak, std::abs(v));
        for (std::size_t i = 0; i < b.values.size(); ++i)  // 5e-4 / 1e-4 is 5 to within an ulp
            EXPECT_NEAR(c.values[i], b.values[i < 5 ? 0 : i - 5], 1e-9 * peak) << b.iso_code << " sample " << i;
    }
    EXPECT_EQ(late, 5) << "Fx, Fy, Fz, Mx, My of the lower cell";
}

TEST(FamilyElements, BadEntriesAreRefusedByName) {
    const Scenario sc = bundledScenario("heel1");
    const auto fs = families();
    auto expectError = [&](ForceElementDescription fe, const std::string& fragment) {
        try {
            runWith(sc, {fe}, 0.001);
            ADD_FAILURE() << "accepted: " << fragment;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(fe.name), std::string::npos) << e.what();
        }
    };
    ForceElementDescription mount = family(fs, "series_compliance:knee_mount_z").adds.front();
    mount.params.at("compliance").value = 1e-7;
    mount.refs["axis"] = "w";
    expectError(mount, "attribute 'axis' must be x, y or z");
    ForceElementDescription stop = family(fs, "stop_free_play:ankle_dorsi_soft_stop").adds.front();
    stop.refs["stop"] = "heel_pad";
    expectError(stop, "is not an ankle_soft_stop");
    ForceElementDescription play = family(fs, "stop_free_play:ankle_dorsi_soft_stop").adds.front();
    play.params.at("free_play").value = -0.1;
    expectError(play, "free_play");
    ForceElementDescription ct = family(fs, "cross_talk:lower_load_cell.My<-Fz").adds.front();
    ct.refs["source"] = "lower_load_cell.My";
    ct.params.at("coefficient").value = 0.01;
    expectError(ct, "cannot pick itself up");
    // A sensor entry's unit is that of its quantity: an offset on a force in N*m or mm is
    // not taken as N; a moment's pick-up of a force is a length, not a ratio.
    for (const char* dim : {"N*m", "m"}) {
        ForceElementDescription off = family(fs, "sensor_offset:lower_load_cell.Fz").adds.front();
        off.params.at("offset").value = 10;
        off.params.at("offset").dimension = dim;
        off.params.at("offset").unit = std::string(dim) == "m" ? "mm" : dim;
        expectError(off, "is not a unit of N");
    }
    ForceElementDescription lever = family(fs, "cross_talk:lower_load_cell.My<-Fz").adds.front();
    EXPECT_EQ(lever.params.at("coefficient").dimension, "m");
    lever.params.at("coefficient").value = 0.01;
    lever.params.at("coefficient").dimension = "1";
    lever.params.at("coefficient").unit = "1";
    expectError(lever, "is not a unit of m");
    ForceElementDescription lag = family(fs, "sensor_lag:lower_load_cell").adds.front();
    lag.refs["quantity"] = "lower_cell";
    lag.params.at("lag").value = 1e-4;
    expectError(lag, "'lower_cell' is neither a quantity nor a transducer of this model");
    expectError(axisTilt("lower_load_cell", 0.01, 0), "'lower_load_cell' is not a revolute or prismatic joint");
    expectError(axisTilt("ankle_dorsi", 0, 0.7), "tilt_b");
    // A compliant fixture on a test that moves the knee.
    Scenario sled = bundledScenario("sled_deceleration");
    mount.refs["axis"] = "x";
    const ModelDescription m = readModelFile(sourcePath("models/thorlx_left.urdf"));
    LegConfiguration cfg = sled.leg;
    cfg.extra_forces = {mount};
    try {
        const Leg leg(m, cfg);
        ADD_FAILURE() << "a compliant fixture on a moving knee was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("moves the knee"), std::string::npos) << e.what();
    }
}

// Observability: an effect the impact tests cannot see is named for the test that
// shows it (the eversion stop's free play: the inversion/eversion certification).
TEST(FamilyElements, TheScenarioThatShowsAnEffectIsRankedFirst) {
    const ModelDescription m = readModelFile(sourcePath("models/thorlx_left.urdf"));
    const diagnose::ExcitationRanker ranker(
        m, {bundledScenario("ball3"), bundledScenario("heel1"), bundledScenario("cert_inversion_eversion")}, bundledTable());
    EXPECT_TRUE(ranker.skipped().empty());
    diagnose::CandidateEffect e = family(families(), "stop_free_play:ankle_eversion_soft_stop");
    e.probe = 0.02;
    const std::vector<diagnose::Excitation> r = ranker.rank(e);
    ASSERT_EQ(r.size(), 3u);
    EXPECT_EQ(r[0].scenario, "cert_inversion_eversion");
    EXPECT_GT(r[0].visibility, 1.0);
    EXPECT_LT(r[1].visibility, 0.1 * r[0].visibility);
    // Zero strength is invisible everywhere.
    e.probe = 0;
    for (const auto& x : ranker.rank(e)) EXPECT_EQ(x.visibility, 0.0) << x.scenario;
}

// The learned joint law (thorlx/forces/learned_joint_law.h), as the diagnosis writes it
// from a located law: at scale 0 (and with every coefficient 0) it is the base model bit
// for bit; at scale 1 it acts, its energy is in the ledger; a law that would feed energy
// into the leg is refused by name.
namespace {

ForceElementDescription learnedLaw(const std::string& joint, std::vector<diagnose::LawTerm> law, double scale) {
    diagnose::LocatedDiscrepancy l;
    l.test = "heel1";
    l.joint = joint;
    l.law = std::move(law);
    l.law_r2 = 0.9;
    l.slip_velocity = 0.01;
    const ModelDescription m = readModelFile(sourcePath("models/thorlx_left.urdf"));
    const auto e = diagnose::learnedLawEffect(l, m);
    if (!e) throw std::runtime_error("no learned law");
    ForceElementDescription fe = e->adds.front();
    fe.params.at("scale").value = scale;
    return fe;
}

}  // namespace

TEST(LearnedJointLaw, AtScaleZeroIsTheBaseModelAndAtOneKeepsTheBalance) {
    const Scenario sc = bundledScenario("heel1");
    // A hardening spring, a damper and friction on the tibia slider (forces added: beta < 0 resists).
    const std::vector<diagnose::LawTerm> law = {{"q^3", -2e9, 0, 0}, {"dq/dt", -150, 0, 0}, {"sign(dq/dt)", -20, 0, 0}};
    const RunResult base = runWith(sc, {});
    EXPECT_TRUE(bitIdentical(base, runWith(sc, {learnedLaw("tibia_slider", law, 0)})));
    const ForceElementDescription on = learnedLaw("tibia_slider", law, 1);
    EXPECT_EQ(on.params.at("k3").value, 2e9);  // written as a resisting coefficient
    EXPECT_EQ(on.params.at("c1").value, 150);
    EXPECT_EQ(on.params.at("coulomb").value, 20);
    EXPECT_EQ(on.params.at("k1").value, 0);
    const RunResult r = runWith(sc, {on});
    EXPECT_FALSE(bitIdentical(base, r));
    EXPECT_LT(r.energy_error, 1e-3);
    // Resisting the slide: the peak compression falls.
    EXPECT_GT(minOf(channelOf(r, "tibia_slider.displacement")), minOf(channelOf(base, "tibia_slider.displacement")));
    // A rotary law on the dorsi pin (the ball test turns it).
    const Scenario ball = bundledScenario("ball3");
    const RunResult rb = runWith(ball, {learnedLaw("ankle_dorsi", {{"q|q|", -50, 0, 0}, {"|q| dq/dt", -2, 0, 0}}, 1)}, 0.02);
    EXPECT_LT(rb.energy_error, 1e-3);
}

TEST(LearnedJointLaw, ALawThatFeedsEnergyInIsRefusedByName) {
    const Scenario sc = bundledScenario("heel1");
    ForceElementDescription fe = learnedLaw("tibia_slider", {{"dq/dt", -150, 0, 0}}, 1);
    fe.params.at("c1").value = -150;  // a negative damper
    try {
        runWith(sc, {fe}, 0.001);
        ADD_FAILURE() << "a negative damping was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("c1"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(fe.name), std::string::npos) << e.what();
    }
    // A located law outside what the element may carry is no candidate at all.
    diagnose::LocatedDiscrepancy l;
    l.joint = "tibia_slider";
    l.law = {{"dq/dt", 1e9, 0, 0}};
    l.law_r2 = 0.9;
    EXPECT_FALSE(diagnose::learnedLawEffect(l, readModelFile(sourcePath("models/thorlx_left.urdf"))).has_value());
}

// A ringing part (attached_oscillator): a share of the link's mass moves on its own
// spring, so the leg weighs as filed; its ring shows in the foot's acceleration; the
// balance closes (its spring's energy stored, its damper's dissipated); a link the model
// lacks is refused by name.
TEST(FamilyElements, AnAttachedOscillatorKeepsTheLegsMassRingsAndKeepsTheBalance) {
    const Scenario ball = bundledScenario("ball3");
    const ModelDescription m = readModelFile(sourcePath("models/thorlx_left.urdf"));
    LegConfiguration cfg = ball.leg;
    const double mass = Leg(m, cfg).calcLegMass();
    cfg.extra_forces = {oscillator("foot", "z", 0.2, 250, 0.05)};
    EXPECT_NEAR(Leg(m, cfg).calcLegMass(), mass, 1e-12 * mass);
    const RunResult base = runWith(ball, {}, 0.04), r = runWith(ball, {oscillator("foot", "z", 0.2, 250, 0.05)}, 0.04);
    EXPECT_FALSE(bitIdentical(base, r));
    EXPECT_LT(r.energy_error, 1e-4);
    double d = 0, peak = 0;
    for (std::size_t k = 0; k < base.channels.channels.size(); ++k)
        if (base.channels.channels[k].iso_code.find("FOOT") != std::string::npos &&
            base.channels.channels[k].iso_code.find("ACZ") != std::string::npos)
            for (std::size_t i = 0; i < base.channels.channels[k].values.size(); ++i) {
                d = std::max(d, std::abs(r.channels.channels[k].values[i] - base.channels.channels[k].values[i]));
                peak = std::max(peak, std::abs(base.channels.channels[k].values[i]));
            }
    EXPECT_GT(d, 0.02 * peak) << "a fifth of the foot's mass ringing at 250 Hz barely shows in its Az";
    try {
        runWith(ball, {oscillator("no_such_link", "z", 0.2, 250, 0.05)});
        ADD_FAILURE() << "an oscillator on a link the model lacks was built";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("no_such_link"), std::string::npos) << e.what();
    }
    try {
        runWith(ball, {oscillator("foot", "w", 0.2, 250, 0.05)});
        ADD_FAILURE() << "an oscillator along axis w was built";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("axis"), std::string::npos) << e.what();
    }
}

// A contact stiffening with compression (contact_stiffening): the pad pushes harder at
// the same speed, the balance closes (its energy stored as the integral of its force),
// and a softening (a negative stiffening, which would make the force negative deep in)
// is refused by name.
TEST(FamilyElements, AContactStiffeningPushesHarderAndKeepsTheBalance) {
    const Scenario ball = bundledScenario("ball3");
    const RunResult base = runWith(ball, {}, 0.04), r = runWith(ball, {stiffening("ball_of_foot_skin", 0.5, 0.005, 1.5)}, 0.04);
    EXPECT_FALSE(bitIdentical(base, r));
    EXPECT_LT(r.energy_error, 1e-4);
    double fb = 0, fs = 0;
    for (std::size_t k = 0; k < base.channels.channels.size(); ++k)
        if (base.channels.channels[k].iso_code.find("LOTHFOZ") != std::string::npos)
            for (std::size_t i = 0; i < base.channels.channels[k].values.size(); ++i) {
                fb = std::max(fb, std::abs(base.channels.channels[k].values[i]));
                fs = std::max(fs, std::abs(r.channels.channels[k].values[i]));
            }
    EXPECT_GT(fs, 1.01 * fb) << "a stiffer skin left the peak lower-tibia force at " << fs << " N (" << fb << " N without)";
    try {
        runWith(ball, {stiffening("ball_of_foot_skin", -0.5, 0.005, 1.5)});
        ADD_FAILURE() << "a negative stiffening was built";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("stiffening"), std::string::npos) << e.what();
    }
    try {
        runWith(ball, {stiffening("tibia_skin", 0.5, 0.005, 1.5)});
        ADD_FAILURE() << "a stiffening of an element that is no pad_contact was built";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("pad_contact"), std::string::npos) << e.what();
    }
}
