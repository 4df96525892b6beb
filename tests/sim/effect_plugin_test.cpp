// Effects of one's own (thorlx/effect_plugin.h): the example plugin
// libthorlx_bushing_damper, named by a model file, reduces to the base model at
// zero strength bit for bit, acts and keeps the energy balance when on, is
// found by the tools, survives a model file written elsewhere, and every
// mistake in naming or using it is an error naming the file and line.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "sim_test_support.h"
#include "thorlx/calibrate/model_file_writer.h"
#include "thorlx/error.h"
#include "thorlx/leg.h"

using namespace thorlx;
using namespace thorlx::test;
namespace fs = std::filesystem;

namespace {

std::string readText(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// The bundled left leg with `extra` inserted before </robot>, written to dir/name.
std::string modelWith(const fs::path& dir, const std::string& extra, const std::string& name = "leg.urdf") {
    fs::create_directories(dir);
    std::string text = readText(sourcePath("models/thorlx_left.urdf"));
    text.insert(text.rfind("</robot>"), extra);
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p.string();
}

std::string damperBlock(double damping, const std::string& library = "thorlx_bushing_damper") {
    std::ostringstream os;
    os << "  <thorlx:plugin name=\"bushing\" library=\"" << library << "\" source=\"libthorlx example plugin\"/>\n"
       << "  <thorlx:force type=\"bushing_damper\" name=\"tibia_bushing_damper\" joint=\"tibia_slider\">\n"
       << "    <thorlx:param name=\"damping\" value=\"" << damping << "\" unit=\"N*s/m\" source=\"test\"/>\n"
       << "  </thorlx:force>\n";
    return os.str();
}

RunResult run(const ModelDescription& m, const std::string& test, double duration = 0.04) {
    const Scenario sc = bundledScenario(test);
    const Leg leg(m, sc.leg);
    RunOptions o;
    o.duration = duration;
    o.output_rate = sc.output_rate;
    o.solver = sc.solver;
    return simulate(leg, bundledTable(), o);
}

std::string buildError(const std::string& model_path) {
    try {
        const ModelDescription m = readModelFile(model_path);
        const Leg leg(m, bundledScenario("ball3").leg);
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

// `text` with its first `from` replaced by `to` (the test's own blocks always contain it).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("test setup: '" + from + "' not in the block");
    return text.replace(at, from.size(), to);
}

fs::path tempDir(const std::string& tag) {
    const fs::path d = fs::temp_directory_path() / ("thorlx_effect_plugin_" + tag);
    fs::remove_all(d);
    return d;
}

}  // namespace

TEST(EffectPlugin, ZeroStrengthIsTheBaseModelBitForBit) {
    const ModelDescription base = readModelFile(sourcePath("models/thorlx_left.urdf"));
    const ModelDescription with = readModelFile(modelWith(tempDir("zero"), damperBlock(0)));
    for (const char* test : {"ball3", "heel1"}) {
        const RunResult a = run(base, test), b = run(with, test);
        ASSERT_TRUE(a.completed && b.completed);
        ASSERT_EQ(a.channels.channels.size(), b.channels.channels.size());
        for (std::size_t k = 0; k < a.channels.channels.size(); ++k)
            EXPECT_EQ(a.channels.channels[k].values, b.channels.channels[k].values) << test << " " << a.channels.channels[k].iso_code;
    }
}

TEST(EffectPlugin, DampingActsOnTheTibiaAndTheEnergyBalanceCloses) {
    const ModelDescription base = readModelFile(sourcePath("models/thorlx_left.urdf"));
    const ModelDescription with = readModelFile(modelWith(tempDir("on"), damperBlock(300)));
    const RunResult a = run(base, "heel1", 0.12), b = run(with, "heel1", 0.12);
    ASSERT_TRUE(b.completed) << b.failure;
    // A damper in parallel with the tibia spring: less compression at the peak (compression < 0).
    const double ca = -minOf(channelOf(a, "tibia_slider.displacement")), cb = -minOf(channelOf(b, "tibia_slider.displacement"));
    EXPECT_LT(cb, 0.97 * ca) << "compression " << ca << " -> " << cb;
    EXPECT_LT(b.energy_error, 1e-3);
    // Its loss is in the ledger: more dissipated than the base model.
    EXPECT_GT(maxOf(channelOf(b, "energy.dissipated")), maxOf(channelOf(a, "energy.dissipated")));
}

TEST(EffectPlugin, TheSimulationToolLoadsIt) {
    const fs::path dir = tempDir("tool");
    const std::string model = modelWith(dir, damperBlock(300));
    std::string sc = readText(sourcePath("data/scenarios/ball3.json"));
    sc = std::regex_replace(sc, std::regex("\"model\": \"[^\"]*\""), "\"model\": \"" + model + "\"");
    std::ofstream(dir / "ball3.json") << sc;
    const std::string cmd = std::string("'") + THORLX_SIM_EXE + "' '" + (dir / "ball3.json").string() + "' --out '" +
                            (dir / "out").string() + "' >'" + (dir / "log").string() + "' 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << readText((dir / "log").string());
    EXPECT_TRUE(fs::exists(dir / "out")) << readText((dir / "log").string());
}

TEST(EffectPlugin, AModelFileWrittenElsewhereStillFindsItsPlugin) {
    const fs::path dir = tempDir("moved");
    fs::create_directories(dir / "lib");
    fs::copy_file(THORLX_BUSHING_PLUGIN_FILE, dir / "lib" / "libthorlx_bushing_damper.so");
    const std::string in = modelWith(dir / "model", damperBlock(0, "../lib/libthorlx_bushing_damper.so"));
    fs::create_directories(dir / "out" / "deeper");
    const std::string out = (dir / "out" / "deeper" / "fitted.urdf").string();
    calibrate::writeModelFileWithUpdates(in, {{"tibia_bushing_damper.damping", {250, "fitted (test)"}}}, out);
    const ModelDescription m = readModelFile(out);
    EXPECT_NEAR(m.parameterByPath("tibia_bushing_damper.damping").value, 250, 1e-9);
    EXPECT_EQ(m.effect_plugins.at(0).library, "../../lib/libthorlx_bushing_damper.so");
    EXPECT_NO_THROW(Leg(m, bundledScenario("ball3").leg));
}

TEST(EffectPlugin, MistakesAreErrorsNamingTheFileAndLine) {
    const fs::path dir = tempDir("errors");
    struct Case { std::string block, expect; };
    const std::vector<Case> cases = {
        {damperBlock(0, "no_such_effects"), "plugin 'bushing': library 'no_such_effects' not found (looked for"},
        {damperBlock(0, "./libnot_a_plugin.so"), "cannot load"},
        {damperBlock(0, THORLX_LIBTHORLX_FILE), "is not a libthorlx effect plugin"},
        {replaced(damperBlock(0), "name=\"damping\"", "name=\"dampin\""), "unknown parameter 'dampin'"},
        {replaced(damperBlock(0), "unit=\"N*s/m\"", "unit=\"N/m\""), "is not a unit of N*s/m"},
        {replaced(damperBlock(0), "joint=\"tibia_slider\"", "joint=\"upper_load_cell\""), "is fixed"},
        {replaced(damperBlock(0), "type=\"bushing_damper\"", "type=\"bushing_dampr\""),
         "unknown force element type (expected tibia_compliance_spring, ankle_soft_stop, achilles_cable, pad_contact, "
         "tibia_skin, joint_friction, joint_spring, sensor_calibration, sensor_cross_talk, sensor_dynamics, "
         "soft_stop_deviation, mount_compliance, mount_pivot_compliance, link_mass_error, link_point_mass, attached_oscillator, "
         "contact_deviation, contact_stiffening, impactor_deviation, impactor_scale_error, "
         "joint_axis_tilt, learned_joint_law, "
         "amplifier_saturation, bushing_damper, bushing_spring, knee_fixture, knee_pivot, pad_bottoming "
         "from the file's plugins)"},
        {damperBlock(-5), "outside its valid range"},
    };
    fs::create_directories(dir);
    std::ofstream(dir / "libnot_a_plugin.so") << "not a shared library\n";
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const std::string model = modelWith(dir, cases[i].block, "case" + std::to_string(i) + ".urdf");
        const std::string e = buildError(model);
        EXPECT_NE(e.find(model + ":"), std::string::npos) << "names the file: " << e;
        EXPECT_NE(e.find(cases[i].expect), std::string::npos) << "case " << i << ": " << e;
    }
}

TEST(EffectPlugin, TheSearchPathsOldVariableIsNamedNotSilentlyIgnored) {
    const fs::path dir = tempDir("old_variable");
    const std::string model = modelWith(dir, damperBlock(0, "no_such_effects"));
    ASSERT_EQ(::setenv("THORLX_PLUGIN_PATH", dir.c_str(), 1), 0);
    const std::string e = buildError(model);
    ::unsetenv("THORLX_PLUGIN_PATH");
    EXPECT_NE(e.find("THORLX_PLUGIN_PATH is set, but that is the old name: libthorlx reads THORLX_EFFECT_PLUGIN_PATH"),
              std::string::npos) << e;
    EXPECT_EQ(buildError(model).find("old name"), std::string::npos) << "only when the old variable is set";
}

TEST(EffectPlugin, CandidateDeclarationsAreChecked) {
    const fs::path dir = tempDir("candidates");
    const std::string good = "  <thorlx:candidate name=\"tibia_bushing_damping\" strength=\"tibia_bushing_damper.damping\" "
                             "probe=\"100\" lower=\"0\" upper=\"5000\" unit=\"N*s/m\" kind=\"damping\" where=\"tibia slider\" "
                             "description=\"bushing damping\"/>\n";
    const ModelDescription m = readModelFile(modelWith(dir, damperBlock(0) + good, "good.urdf"));
    ASSERT_EQ(m.candidates.size(), 1u);
    EXPECT_EQ(m.candidates[0].strength, "tibia_bushing_damper.damping");
    EXPECT_DOUBLE_EQ(m.candidates[0].probe, 100);
    struct Case { std::string from, to, expect; };
    const std::vector<Case> cases = {
        {"strength=\"tibia_bushing_damper.damping\"", "strength=\"tibia_bushing_damper.dumping\"", "is not a parameter of this file"},
        {"unit=\"N*s/m\" kind", "unit=\"N/m\" kind", "is not a unit of its strength"},
        {"kind=\"damping\"", "kind=\"sticky\"", "attribute 'kind': expected stiffness"},
        {"probe=\"100\"", "probe=\"9000\"", "attribute 'probe' must be a non-zero strength within"},
        {"lower=\"0\"", "lower=\"10\"", "must bracket zero"},
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const std::string model =
            modelWith(dir, damperBlock(0) + replaced(good, cases[i].from, cases[i].to), "case" + std::to_string(i) + ".urdf");
        std::string e = "(no error)";
        try { readModelFile(model); } catch (const Error& ex) { e = ex.what(); }
        EXPECT_NE(e.find(model + ":"), std::string::npos) << e;
        EXPECT_NE(e.find(cases[i].expect), std::string::npos) << "case " << i << ": " << e;
    }
    // A candidate whose strength is not zero in the base model.
    const std::string nonzero = modelWith(dir, damperBlock(7) + good, "nonzero.urdf");
    try {
        readModelFile(nonzero);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("a candidate must be zero in the base model"), std::string::npos) << e.what();
    }
}

// A plugin's effect with a curve of its own (the example's bushing_spring): the force
// follows the curve, the energy balance closes, and a missing curve is refused by name.
TEST(EffectPlugin, AnEffectTakesACurveOfItsOwn) {
    auto block = [](bool with_curve) {
        std::string b =
            "  <thorlx:plugin name=\"bushing\" library=\"thorlx_bushing_damper\" source=\"libthorlx example plugin\"/>\n"
            "  <thorlx:force type=\"bushing_spring\" name=\"tibia_bushing_spring\" joint=\"tibia_slider\">\n"
            "    <thorlx:param name=\"scale\" value=\"1\" unit=\"1\" source=\"test\"/>\n";
        if (with_curve)
            b += "    <thorlx:curve name=\"force\" x_unit=\"mm\" y_unit=\"N\" source=\"test\">\n"
                 "      <thorlx:point x=\"-5\" y=\"-2000\"/><thorlx:point x=\"0\" y=\"0\"/><thorlx:point x=\"5\" y=\"2000\"/>\n"
                 "    </thorlx:curve>\n";
        return b + "  </thorlx:force>\n";
    };
    const ModelDescription base = readModelFile(sourcePath("models/thorlx_left.urdf"));
    const ModelDescription with = readModelFile(modelWith(tempDir("curve"), block(true)));
    const RunResult a = run(base, "heel1"), b = run(with, "heel1");
    ASSERT_TRUE(a.completed && b.completed) << b.failure;
    EXPECT_LT(b.energy_error, 1e-3);
    // A stiffer tibia: less compression at its peak.
    EXPECT_GT(minOf(channelOf(b, "tibia_slider.displacement")), minOf(channelOf(a, "tibia_slider.displacement")));
    EXPECT_NE(buildError(modelWith(tempDir("nocurve"), block(false))).find("missing curve 'force'"), std::string::npos);
}

// Hidden-effect data from one's own model file in one command: thorlx-synth --model
// runs the bundled scenario on that file with its plugin, the hidden strength set.
TEST(EffectPlugin, TheSynthesizerRunsOnOnesOwnModel) {
    const fs::path dir = tempDir("synth");
    const std::string model = modelWith(dir, damperBlock(0));
    auto synth = [&](const std::string& model_arg, const std::string& out) {
        const std::string cmd = std::string("'") + THORLX_SYNTH_EXE + "' '" + sourcePath("data/scenarios/heel1.json") +
                                "' --model '" + model_arg + "' --set tibia_bushing_damper.damping=150 --out '" +
                                (dir / out).string() + "' >'" + (dir / "log").string() + "' 2>&1";
        return std::system(cmd.c_str());
    };
    EXPECT_EQ(synth(model, "data"), 0) << readText((dir / "log").string());
    EXPECT_TRUE(fs::exists(dir / "data" / "heel1" / "heel1.mme")) << readText((dir / "log").string());
    // On the bundled model the hidden parameter does not exist: an error naming it.
    EXPECT_NE(synth(sourcePath("models/thorlx_left.urdf"), "wrong"), 0);
    EXPECT_NE(readText((dir / "log").string()).find("tibia_bushing_damper"), std::string::npos) << readText((dir / "log").string());
    EXPECT_NE(synth((dir / "no_such.urdf").string(), "none"), 0);
    EXPECT_NE(readText((dir / "log").string()).find("no_such.urdf"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "none"));
}

// A plugin's sensor effect acts on the recorded channel (the example's amplifier
// saturation): the lower cell's Fz clipped at 1 kN; at zero limit, bit for bit.
TEST(EffectPlugin, ASensorEffectActsOnTheRecordedReading) {
    auto block = [](double limit) {
        std::ostringstream os;
        os << "  <thorlx:plugin name=\"bushing\" library=\"thorlx_bushing_damper\" source=\"libthorlx example plugin\"/>\n"
           << "  <thorlx:force type=\"amplifier_saturation\" name=\"fz_amplifier\" quantity=\"lower_load_cell.Fz\">\n"
           << "    <thorlx:param name=\"limit\" value=\"" << limit << "\" unit=\"N\" source=\"test\"/>\n"
           << "  </thorlx:force>\n";
        return os.str();
    };
    const ModelDescription base = readModelFile(sourcePath("models/thorlx_left.urdf"));
    const RunResult a = run(base, "heel1");
    const RunResult b = run(readModelFile(modelWith(tempDir("saturation"), block(1000))), "heel1");
    const RunResult z = run(readModelFile(modelWith(tempDir("saturation0"), block(0))), "heel1");
    ASSERT_TRUE(a.completed && b.completed && z.completed);
    EXPECT_LT(minOf(channelOf(a, "lower_load_cell.Fz")), -1500.0);
    EXPECT_DOUBLE_EQ(minOf(channelOf(b, "lower_load_cell.Fz")), -1000.0);
    EXPECT_EQ(channelOf(a, "lower_load_cell.Fz"), channelOf(z, "lower_load_cell.Fz"));
    // The mechanics are untouched: the tibia compresses as before.
    EXPECT_EQ(channelOf(a, "tibia_slider.displacement"), channelOf(b, "tibia_slider.displacement"));
}

// A plugin's degree of freedom at the root (the example's knee_fixture): the knee
// clevis slides on a spring instead of the weld. At zero stiffness, bit for bit;
// on, the clevis moves, the slide is a quantity and the energy balance closes.
TEST(EffectPlugin, AnEffectAddsADegreeOfFreedomAtTheRoot) {
    auto block = [](double stiffness) {
        std::ostringstream os;
        os << "  <thorlx:plugin name=\"bushing\" library=\"thorlx_bushing_damper\" source=\"libthorlx example plugin\"/>\n"
           << "  <thorlx:force type=\"knee_fixture\" name=\"knee_fixture\" axis=\"x\">\n"
           << "    <thorlx:param name=\"stiffness\" value=\"" << stiffness << "\" unit=\"N/m\" source=\"test\"/>\n"
           << "    <thorlx:param name=\"damping\" value=\"200\" unit=\"N*s/m\" source=\"test\"/>\n"
           << "  </thorlx:force>\n";
        return os.str();
    };
    const ModelDescription base = readModelFile(sourcePath("models/thorlx_left.urdf"));
    const ModelDescription zero = readModelFile(modelWith(tempDir("root0"), block(0)));
    const ModelDescription on = readModelFile(modelWith(tempDir("root1"), block(2e5)));
    const RunResult a = run(base, "ball3"), z = run(zero, "ball3"), b = run(on, "ball3");
    ASSERT_TRUE(a.completed && z.completed && b.completed) << b.failure;
    for (std::size_t k = 0; k < a.channels.channels.size(); ++k)
        EXPECT_EQ(a.channels.channels[k].values, z.channels.channels[k].values) << a.channels.channels[k].iso_code;
    const Leg leg(on, bundledScenario("ball3").leg);
    ASSERT_TRUE(leg.hasQuantity("knee_fixture.displacement"));
    EXPECT_EQ(leg.getKneeMountBody().getNumU(leg.getInitialState()), 1);
    EXPECT_FALSE(Leg(zero, bundledScenario("ball3").leg).hasQuantity("knee_fixture.displacement"));
    // The impact pushes the knee along x; the tibia's load changes with it.
    SimTK::RungeKuttaMersonIntegrator integ(leg.getSystem());
    integ.setAccuracy(1e-6);
    SimTK::TimeStepper ts(leg.getSystem(), integ);
    ts.initialize(leg.getInitialState());
    ts.stepTo(0.01);
    SimTK::State s = integ.getState();
    leg.getSystem().realize(s, SimTK::Stage::Acceleration);
    EXPECT_GT(std::abs(leg.calcQuantity(s, "knee_fixture.displacement")), 1e-5);
    EXPECT_NE(channelOf(a, "lower_load_cell.Fz"), channelOf(b, "lower_load_cell.Fz"));
    EXPECT_LT(b.energy_error, 1e-3);
    // The root takes one such degree of freedom, and only with the knee on Ground.
    const std::string two = modelWith(tempDir("root2"), block(2e5) + replaced(replaced(block(1e5), "name=\"knee_fixture\"",
                                                                             "name=\"second_fixture\""),
                                                                    "<thorlx:plugin name=\"bushing\" library=\"thorlx_bushing_damper\" source=\"libthorlx example plugin\"/>\n", ""));
    EXPECT_NE(buildError(two).find("a second degree of freedom at the root"), std::string::npos) << buildError(two);
    EXPECT_NE(buildError(two).find("second_fixture"), std::string::npos) << buildError(two);
}

// An element that returns a NaN force, or throws something that is no exception, once the
// impact moves its joint: the run fails (no crash, no hang) and its failure names the element,
// not the solver's "stiff contact".
TEST(EffectPlugin, AnElementReturningNaNOrThrowingIsNamedInTheFailure) {
    for (const char* type : {"faulty_nan", "faulty_throw"}) {
        const std::string block = std::string("  <thorlx:plugin name=\"faulty\" library=\"") + THORLX_FAULTY_PLUGIN_FILE +
                                  "\" source=\"test fixture\"/>\n  <thorlx:force type=\"" + type +
                                  "\" name=\"bad_" + type + "\" joint=\"ankle_dorsi\">\n"
                                  "    <thorlx:param name=\"onset\" value=\"0.01\" unit=\"m/s\" source=\"test\"/>\n"
                                  "  </thorlx:force>\n";
        const ModelDescription m = readModelFile(modelWith(tempDir(type), block));
        const RunResult r = run(m, "ball3");
        EXPECT_FALSE(r.completed) << type;
        EXPECT_NE(r.failure.find(std::string("force element 'bad_") + type + "'"), std::string::npos) << r.failure;
        EXPECT_EQ(r.failure.find("stiff contact"), std::string::npos) << r.failure;
    }
}
