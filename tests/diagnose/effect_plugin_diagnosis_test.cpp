// A hidden effect outside the catalogue, written as a plugin (the example
// libthorlx_bushing_damper: viscous damping of the tibia bushing). Diagnosed
// with the built-in catalogue, no named effect is it; the generic families
// name it: a damper in parallel with the tibia slider, at its strength. With
// the plugin's candidate declared in the model file, the same diagnosis
// accepts the named candidate first (the catalogue comes before the families).

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "diagnose_test_support.h"

using namespace thorlx;
using namespace thorlx::test;
namespace fs = std::filesystem;

namespace {

const double kHiddenDamping = 150;  // N s/m: about 400 N at the heel tests' peak compression rate

// The bundled leg with the plugin's damper (at zero) and, optionally, its candidate.
std::string pluginModel(bool with_candidate) {
    // A folder of this process's own: ctest runs this file's tests side by side, and one
    // truncating the file another is reading made that one fail at once.
    const fs::path dir = fs::temp_directory_path() / ("thorlx_diagnose_plugin_models_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ifstream in(src("models/thorlx_left.urdf"));
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    std::string extra =
        "  <thorlx:plugin name=\"bushing\" library=\"thorlx_bushing_damper\" source=\"libthorlx example plugin\"/>\n"
        "  <thorlx:force type=\"bushing_damper\" name=\"tibia_bushing_damper\" joint=\"tibia_slider\">\n"
        "    <thorlx:param name=\"damping\" value=\"0\" unit=\"N*s/m\" source=\"candidate effect, off\"/>\n"
        "  </thorlx:force>\n";
    if (with_candidate)
        extra += "  <thorlx:candidate name=\"tibia_bushing_damping\" strength=\"tibia_bushing_damper.damping\" "
                 "probe=\"50\" lower=\"0\" upper=\"3000\" unit=\"N*s/m\" kind=\"damping\" where=\"tibia slider\" "
                 "description=\"viscous damping of the tibia bushing (plugin)\"/>\n";
    s.insert(s.rfind("</robot>"), extra);
    const fs::path p = dir / (with_candidate ? "with_candidate.urdf" : "plugin_only.urdf");
    std::ofstream(p) << s;
    return p.string();
}

HiddenCase bushingCase() {
    HiddenCase c{perturbedBase(), {"heel1", "heel2", "ball3"}};
    c.hidden["tibia_bushing_damper.damping"] = kHiddenDamping;
    c.truth_model = pluginModel(false);
    c.max_effects = 1;
    return c;
}

}  // namespace

TEST(DiagnoseEffectPlugin, NamesTheKindAndPlaceOfAnEffectOutsideTheCatalogue) {
    const diagnose::Diagnosis d = runHiddenCase(bushingCase(), "plugin_unknown");
    ASSERT_FALSE(d.accepted.empty()) << d.residual_kind.kind << " at " << d.residual_kind.where;
    EXPECT_EQ(d.accepted.front(), "parallel_damping:tibia_slider");
    EXPECT_EQ(d.accepted_effects.front().kind, "damping");
    EXPECT_NEAR(candidate(d, "parallel_damping:tibia_slider").strength, kHiddenDamping, 0.2 * kHiddenDamping);
}

TEST(DiagnoseEffectPlugin, DescribesTheKindAndPlaceWhenTheFamilyIsNotAccepted) {
    // With the families screened but nothing accepted (a 90 % error drop demanded),
    // what remains is described by the family that explains most of it.
    HiddenCase c = bushingCase();
    c.min_error_drop = 0.9;
    c.deep_scans = false;  // nothing can pass: the turning fixture's base fits would only cost time (125 -> 57 s)
    const diagnose::Diagnosis d = runHiddenCase(c, "plugin_described");
    EXPECT_TRUE(d.accepted.empty());
    EXPECT_EQ(d.residual_kind.kind, "damping-like") << d.residual_kind.where;
    EXPECT_NE(d.residual_kind.where.find("joint tibia_slider"), std::string::npos) << d.residual_kind.where;
    EXPECT_GT(d.residual_kind.share, 0.5);
}

TEST(DiagnoseEffectPlugin, AcceptsThePluginEffectOnceItIsACandidate) {
    HiddenCase c = bushingCase();
    c.believed_model = pluginModel(true);
    const diagnose::Diagnosis d = runHiddenCase(c, "plugin_candidate");
    ASSERT_FALSE(d.accepted.empty()) << "nothing accepted";
    EXPECT_EQ(d.accepted.front(), "tibia_bushing_damping");
    EXPECT_NEAR(candidate(d, "tibia_bushing_damping").strength, kHiddenDamping, 0.2 * kHiddenDamping);
    EXPECT_LT(d.steps.back().cost, 0.5 * d.steps.front().cost);
}

// Without the families (and without learning a law from it), the locator finds where
// and what from the residual alone: a missing force on the tibia slider proportional to
// its rate (f = -c dq/dt).
TEST(DiagnoseEffectPlugin, LocatesTheMissingForceAndItsLawWithoutAList) {
    HiddenCase c = bushingCase();
    c.families = false;
    c.learn_laws = false;
    const diagnose::Diagnosis d = runHiddenCase(c, "plugin_located");
    ASSERT_FALSE(d.located.empty()) << d.residual_kind.kind << " at " << d.residual_kind.where;
    const diagnose::LocatedDiscrepancy& l = d.located.front();
    EXPECT_EQ(l.joint, "tibia_slider");
    EXPECT_GT(l.explained_share, 0.5);
    EXPECT_EQ(l.kind, "damping-like") << d.residual_kind.where;
    ASSERT_FALSE(l.law.empty());
    EXPECT_EQ(l.law.front().feature, "dq/dt");
    EXPECT_NEAR(l.law.front().coefficient, -kHiddenDamping, 0.2 * kHiddenDamping);
    EXPECT_LT(l.law.front().low, l.law.front().coefficient);
    EXPECT_GT(l.law.front().high, l.law.front().coefficient);
    EXPECT_NE(d.residual_kind.where.find("joint tibia_slider"), std::string::npos) << d.residual_kind.where;
}

// Without the families, the law the locator finds becomes the model entry: a
// learned_joint_law on the tibia slider, damping-like, its c1 the hidden 150 N s/m,
// refitted with the base, and the cost at the noise floor.
TEST(DiagnoseEffectPlugin, LearnsTheLawWithoutAListAndReachesTheFloor) {
    HiddenCase c = bushingCase();
    c.families = false;
    const diagnose::Diagnosis d = runHiddenCase(c, "plugin_learned");
    ASSERT_EQ(d.accepted.size(), 1u) << d.residual_kind.kind << " at " << d.residual_kind.where;
    const diagnose::CandidateEffect& e = d.accepted_effects.front();
    EXPECT_EQ(e.family, "learned law");
    EXPECT_EQ(e.where, "joint tibia_slider");
    EXPECT_EQ(e.kind, "damping");
    ASSERT_EQ(e.adds.size(), 1u);
    const ForceElementDescription& fe = e.adds.front();
    EXPECT_EQ(fe.type, "learned_joint_law");
    EXPECT_EQ(fe.params.at("scale").value, 1.0);
    EXPECT_NEAR(fe.params.at("c1").value, kHiddenDamping, 0.2 * kHiddenDamping);
    EXPECT_LE(d.steps.back().floor_multiple, 1.5);
    EXPECT_EQ(d.residual_kind.kind, "noise");
    EXPECT_GT(d.steps.back().iso_total, d.steps.front().iso_total);
    std::printf("learned: c1 = %.1f N s/m (hidden %.0f), %.1f -> %.2f times the floor, ISO %.4f -> %.4f, %.0f s\n",
                fe.params.at("c1").value, kHiddenDamping, d.steps.front().floor_multiple, d.steps.back().floor_multiple,
                d.steps.front().iso_total, d.steps.back().iso_total, d.wall_s);
}
