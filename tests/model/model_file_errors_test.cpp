// Bad model files: each test writes a small broken variant of the real left
// model to a temporary directory and checks that reading it (or building a Leg
// from it, for checks that belong to a force element) throws thorlx::Error
// naming the file, the element and the problem -- and, where the reader knows
// it, the line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "thorlx/error.h"
#include "thorlx/leg.h"
#include "thorlx/model_description.h"

namespace fs = std::filesystem;
using namespace thorlx;

namespace {

const std::string kLeft = std::string(THORLX_SOURCE_DIR) + "/models/thorlx_left.urdf";

std::string readText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const thorlx::Error& e) {
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected a thorlx::Error, got another exception: " << e.what();
        return {};
    }
    ADD_FAILURE() << "expected a thorlx::Error, nothing was thrown";
    return {};
}

void expectMentions(const std::string& msg, const std::vector<std::string>& parts) {
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

class ModelFileErrors : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("thorlx_model_errors_" + std::string(info->name()) + "_" + std::to_string(std::random_device{}()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        left_ = readText(kLeft);
        ASSERT_FALSE(left_.empty()) << kLeft;
    }
    void TearDown() override { fs::remove_all(dir_); }

    // The left model with each `from` (which must occur exactly once) replaced by
    // `to`, written to the temporary directory. line() is then the line of the
    // first edit.
    std::string variant(const std::vector<std::pair<std::string, std::string>>& edits) {
        std::string text = left_;
        line_ = 0;
        for (const auto& [from, to] : edits) {
            const std::size_t at = text.find(from);
            if (at == std::string::npos || text.find(from, at + 1) != std::string::npos)
                throw std::logic_error("test setup: '" + from + "' must occur exactly once in the model file");
            if (line_ == 0) line_ = 1 + int(std::count(text.begin(), text.begin() + at, '\n'));
            text.replace(at, from.size(), to);
        }
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        const fs::path p = dir_ / (std::string(info->name()) + ".urdf");
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    std::string variant(const std::string& from, const std::string& to) { return variant({{from, to}}); }
    int line() const { return line_; }
    std::string at(const std::string& file) const { return file + ":" + std::to_string(line_) + ":"; }

    static std::string readError(const std::string& file) {
        return errorOf([&] { readModelFile(file); });
    }
    // The file reads; building the leg (default configuration) fails.
    static std::string buildError(const std::string& file) {
        ModelDescription md;
        try {
            md = readModelFile(file);
        } catch (const std::exception& e) {
            ADD_FAILURE() << "the model file should read, the Leg build should fail; reading failed: " << e.what();
            return {};
        }
        return errorOf([&] { Leg leg(md, LegConfiguration{}); });
    }

    fs::path dir_;
    std::string left_;
    int line_ = 0;
};

}  // namespace

TEST_F(ModelFileErrors, TheRealFileReadsAndBuilds) {
    const std::string f = variant(std::vector<std::pair<std::string, std::string>>{});
    const ModelDescription md = readModelFile(f);
    EXPECT_NO_THROW(Leg(md, LegConfiguration{}));
}

TEST_F(ModelFileErrors, JointChildIsAMissingLink) {
    const std::string f = variant(R"(<child link="ankle_ie_rotor"/>)", R"(<child link="ankle_ie_rotr"/>)");
    expectMentions(readError(f), {f, "<joint> 'ankle_ie'", "child link 'ankle_ie_rotr' does not exist"});
}

TEST_F(ModelFileErrors, JointParentIsAMissingLink) {
    const std::string f = variant(R"(<parent link="ankle_center_block"/>)", R"(<parent link="ankle_centre_block"/>)");
    expectMentions(readError(f), {f, "<joint> 'ankle_eversion'", "parent link 'ankle_centre_block' does not exist"});
}

TEST_F(ModelFileErrors, LinkWithTwoParents) {
    const std::string f = variant(R"(<child link="tibia_skin"/>)", R"(<child link="foot"/>)");
    expectMentions(readError(f), {f, "<joint> 'tibia_skin_mount'", "link 'foot' is already the child of joint 'ankle_eversion'"});
}

TEST_F(ModelFileErrors, NegativeLinkMass) {
    const std::string f = variant(R"(<mass value="0.03878"/>)", R"(<mass value="-0.03878"/>)");
    const std::string msg = readError(f);
    expectMentions(msg, {at(f), "<mass>", "link 'ankle_ie_rotor'", "mass must be positive", "-0.03878"});
}

TEST_F(ModelFileErrors, NegativeComponentMass) {
    const std::string f = variant(R"(name="Heel_Padding" mass="0.0348")", R"(name="Heel_Padding" mass="-0.0348")");
    expectMentions(readError(f), {at(f), "<thorlx:component> 'Heel_Padding'", "must be positive"});
}

TEST_F(ModelFileErrors, UnknownJointType) {
    const std::string f = variant(R"(<joint name="ankle_ie" type="revolute">)", R"(<joint name="ankle_ie" type="revolut">)");
    expectMentions(readError(f), {at(f), "<joint> 'ankle_ie'", "unknown joint type 'revolut'", "expected fixed, revolute or prismatic"});
}

TEST_F(ModelFileErrors, CurveXNotIncreasing) {
    // In the eversion stop's curve, a point whose x goes back.
    const std::string f = variant(R"(<thorlx:point x="24" y="10"/>)", R"(<thorlx:point x="18" y="10"/>)");
    expectMentions(readError(f), {at(f), "<thorlx:point>", "curve 'moment'", "ankle_eversion_soft_stop",
                                  "not monotonic", "x must increase"});
}

TEST_F(ModelFileErrors, CurveValuesDecreaseWhenTheLegIsBuilt) {
    // The Achilles canister's force goes down between 10 and 15 mm.
    const std::string f = variant(R"(<thorlx:point x="15" y="715"/>)", R"(<thorlx:point x="15" y="300"/>)");
    expectMentions(buildError(f), {f, "force element 'achilles_cable'", "curve 'canister'",
                                   "(line " + std::to_string(line() - 5) + ")", "values must not decrease"});
}

TEST_F(ModelFileErrors, CurveNotThroughOriginWhenTheLegIsBuilt) {
    const std::string f = variant(R"(<thorlx:point x="0" y="0"/>
      <thorlx:point x="2" y="26"/>)", R"(<thorlx:point x="0" y="5"/>
      <thorlx:point x="2" y="26"/>)");
    expectMentions(buildError(f), {f, "force element 'achilles_cable'", "curve 'canister'", "must pass through (0, 0)"});
}

TEST_F(ModelFileErrors, MissingUnitAttributeOnAParameter) {
    const std::string f = variant(R"(<thorlx:param name="K0" value="1000" unit="N/mm")", R"(<thorlx:param name="K0" value="1000")");
    expectMentions(readError(f), {at(f), "<thorlx:param> 'K0'", "missing attribute 'unit'"});
}

TEST_F(ModelFileErrors, MissingUnitAttributeOnASite) {
    const std::string f = variant(R"(xyz="30 0 40" unit="mm")", R"(xyz="30 0 40")");
    expectMentions(readError(f), {at(f), "<thorlx:site> 'foot_accelerometer'", "missing attribute 'unit'"});
}

TEST_F(ModelFileErrors, MissingUnitAttributeOnACurve) {
    const std::string f = variant(R"(<thorlx:curve name="canister" x_unit="mm" y_unit="N")", R"(<thorlx:curve name="canister" x_unit="mm")");
    expectMentions(readError(f), {at(f), "<thorlx:curve> 'canister'", "missing attribute 'y_unit'"});
}

TEST_F(ModelFileErrors, UnknownUnit) {
    const std::string f = variant(R"(name="Kinf" value="200" unit="N/mm")", R"(name="Kinf" value="200" unit="N/mmm")");
    expectMentions(readError(f), {at(f), "<thorlx:param> 'Kinf'", "unknown unit 'N/mmm'", "accepted:", "N/mm"});
}

TEST_F(ModelFileErrors, SiteUnitThatIsNotALength) {
    const std::string f = variant(R"(xyz="-55 0 35" unit="mm")", R"(xyz="-55 0 35" unit="deg")");
    expectMentions(readError(f), {at(f), "<thorlx:site> 'heel_post'", "unit 'deg' is not a unit of m"});
}

TEST_F(ModelFileErrors, UnknownAttributeOnAThorlxElement) {
    const std::string f = variant(R"(<thorlx:load_cell name="upper" joint="upper_load_cell"/>)",
                                  R"(<thorlx:load_cell name="upper" joint="upper_load_cell" axis="z"/>)");
    expectMentions(readError(f), {at(f), "<thorlx:load_cell> 'upper'", "unknown attribute 'axis'", "expected one of: name, joint"});
}

TEST_F(ModelFileErrors, UnknownAttributeOnAParameter) {
    const std::string f = variant(R"(<thorlx:param name="beta" value="1000")", R"(<thorlx:param name="beta" valeu="1" value="1000")");
    expectMentions(readError(f), {at(f), "<thorlx:param> 'beta'", "unknown attribute 'valeu'"});
}

TEST_F(ModelFileErrors, UnknownAttributeOnAForceElementWhenTheLegIsBuilt) {
    const std::string f = variant(R"(name="tibia_compliance_spring" joint="tibia_slider">)",
                                  R"(name="tibia_compliance_spring" joint="tibia_slider" jiont="x">)");
    expectMentions(buildError(f), {f, "force element 'tibia_compliance_spring'", "line " + std::to_string(line()),
                                   "unknown attribute 'jiont'"});
}

TEST_F(ModelFileErrors, UnknownThorlxElement) {
    const std::string f = variant(R"(<thorlx:load_cell name="lower")", R"(<thorlx:sensor name="x"/>
  <thorlx:load_cell name="lower")");
    expectMentions(readError(f), {at(f), "<thorlx:sensor>", "unknown extension element"});
}

TEST_F(ModelFileErrors, UnknownElementInsideAForce) {
    const std::string f = variant(R"(<thorlx:param name="Kinf")", R"(<thorlx:parm name="x"/>
    <thorlx:param name="Kinf")");
    expectMentions(readError(f), {at(f), "<thorlx:parm>", "unknown element inside <thorlx:force>"});
}

TEST_F(ModelFileErrors, UnknownParameterNameWhenTheLegIsBuilt) {
    const std::string f = variant(R"(<thorlx:param name="beta" value="1000")", R"(<thorlx:param name="betta" value="1000")");
    expectMentions(buildError(f), {f, "force element 'tibia_compliance_spring'", "unknown parameter 'betta'",
                                   "(line " + std::to_string(line()) + ")", "expected: K0, Kinf, beta"});
}

TEST_F(ModelFileErrors, MissingParameterWhenTheLegIsBuilt) {
    const std::string f = variant(R"(<thorlx:param name="friction" value="0.5" unit="1" source="estimate: rubber on steel"/>
    <thorlx:param name="slip_velocity" value="0.01" unit="m/s" source="regularisation of Coulomb friction"/>
    <thorlx:param name="rate_stiffening" value="0" unit="1" source="catalogue effect (rate-dependent pad stiffness), off"/>
    <thorlx:param name="rate_reference_velocity" value="1" unit="m/s" source="catalogue effect: loading rate at which the stiffening is 76 % of its full value"/>
  </thorlx:force>

  <thorlx:force type="tibia_skin")",
                                  R"(<thorlx:param name="slip_velocity" value="0.01" unit="m/s" source="regularisation of Coulomb friction"/>
    <thorlx:param name="rate_stiffening" value="0" unit="1" source="catalogue effect (rate-dependent pad stiffness), off"/>
    <thorlx:param name="rate_reference_velocity" value="1" unit="m/s" source="catalogue effect: loading rate at which the stiffening is 76 % of its full value"/>
  </thorlx:force>

  <thorlx:force type="tibia_skin")");
    expectMentions(buildError(f), {f, "force element 'ball_of_foot_skin'", "missing parameter 'friction'"});
}

TEST_F(ModelFileErrors, ParameterWithTheWrongDimensionWhenTheLegIsBuilt) {
    const std::string f = variant(R"(<thorlx:param name="K0" value="1000" unit="N/mm")", R"(<thorlx:param name="K0" value="1000" unit="deg")");
    expectMentions(buildError(f), {f, "force element 'tibia_compliance_spring'", "parameter 'K0'",
                                   "(line " + std::to_string(line()) + ")", "unit 'deg' is not a unit of N/m"});
}

TEST_F(ModelFileErrors, ParameterOutOfRangeWhenTheLegIsBuilt) {
    const std::string f = variant(R"(<thorlx:param name="friction" value="0.5" unit="1" source="estimate: rubber on steel"/>
    <thorlx:param name="slip_velocity" value="0.01" unit="m/s" source="regularisation of Coulomb friction"/>
    <thorlx:param name="rate_stiffening" value="0" unit="1" source="catalogue effect (rate-dependent pad stiffness), off"/>
    <thorlx:param name="rate_reference_velocity" value="1" unit="m/s" source="catalogue effect: loading rate at which the stiffening is 76 % of its full value"/>
  </thorlx:force>

  <thorlx:force type="pad_contact" name="ball_of_foot_skin")",
                                  R"(<thorlx:param name="friction" value="-0.5" unit="1" source="estimate: rubber on steel"/>
    <thorlx:param name="slip_velocity" value="0.01" unit="m/s" source="regularisation of Coulomb friction"/>
    <thorlx:param name="rate_stiffening" value="0" unit="1" source="catalogue effect (rate-dependent pad stiffness), off"/>
    <thorlx:param name="rate_reference_velocity" value="1" unit="m/s" source="catalogue effect: loading rate at which the stiffening is 76 % of its full value"/>
  </thorlx:force>

  <thorlx:force type="pad_contact" name="ball_of_foot_skin")");
    expectMentions(buildError(f), {f, "force element 'heel_pad'", "parameter 'friction'", "(line " + std::to_string(line()) + ")",
                                   "outside its valid range"});
}

TEST_F(ModelFileErrors, ParameterGivenTwice) {
    const std::string f = variant(R"(<thorlx:param name="Kinf")", R"(<thorlx:param name="K0" value="1" unit="N/mm" source="x"/>
    <thorlx:param name="Kinf")");
    expectMentions(readError(f), {at(f), "<thorlx:param> 'K0'", "given twice"});
}

TEST_F(ModelFileErrors, CurveGivenTwice) {
    const std::string f = variant(R"(<thorlx:curve name="canister")", R"(<thorlx:curve name="canister" x_unit="mm" y_unit="N" source="x">
      <thorlx:point x="0" y="0"/>
      <thorlx:point x="1" y="1"/>
    </thorlx:curve>
    <thorlx:curve name="canister")");
    // The first curve (the inserted one) is kept; the second, the file's, is the repeat.
    line_ += 4;
    expectMentions(readError(f), {at(f), "<thorlx:curve> 'canister'", "given twice"});
}

TEST_F(ModelFileErrors, MassBreakdownDoesNotAddUp) {
    const std::string f = variant(R"(name="Tibia_Guard" mass="0.243")", R"(name="Tibia_Guard" mass="0.253")");
    line_ -= 6;  // the <thorlx:link> element
    expectMentions(readError(f), {at(f), "<thorlx:link> 'lower_tibia'", "link mass 0.88569 kg differs from the sum of its components"});
}

TEST_F(ModelFileErrors, MalformedXmlNamesTheLine) {
    // An unclosed <mass> element: the parser stops at the end tag that does not
    // match, </inertial>, two lines further down; that is the line it names.
    const std::string f = variant(R"(<mass value="0.80908"/>)", R"(<mass value="0.80908">)");
    line_ += 2;
    expectMentions(readError(f), {at(f), "XML error"});
}

TEST_F(ModelFileErrors, MalformedAttributeNamesTheLine) {
    const std::string f = variant(R"(<thorlx:site name="heel_pad" link="foot")", R"(<thorlx:site name="heel_pad" link="foot)");
    const std::string msg = readError(f);
    expectMentions(msg, {at(f), "XML error"});
}

TEST_F(ModelFileErrors, LoadCellOnAMovingJoint) {
    const std::string f = variant(R"(<thorlx:load_cell name="lower" joint="lower_load_cell"/>)",
                                  R"(<thorlx:load_cell name="lower" joint="ankle_dorsi"/>)");
    expectMentions(readError(f), {at(f), "load cell 'lower'", "joint 'ankle_dorsi' must be fixed"});
}

TEST_F(ModelFileErrors, LoadCellOnAMissingJoint) {
    const std::string f = variant(R"(<thorlx:load_cell name="lower" joint="lower_load_cell"/>)",
                                  R"(<thorlx:load_cell name="lower" joint="lower_loadcell"/>)");
    expectMentions(readError(f), {at(f), "load cell 'lower'", "joint 'lower_loadcell' does not exist"});
}

TEST_F(ModelFileErrors, SiteOnAMissingLink) {
    const std::string f = variant(R"(<thorlx:site name="heel_post" link="foot")", R"(<thorlx:site name="heel_post" link="feet")");
    expectMentions(readError(f), {at(f), "site 'heel_post'", "link 'feet' does not exist"});
}

TEST_F(ModelFileErrors, ForceElementOnAMissingSiteWhenTheLegIsBuilt) {
    const std::string f = variant(R"(heel_site="heel_post")", R"(heel_site="heel_posts")");
    const std::string msg = buildError(f);
    expectMentions(msg, {f, "force element 'achilles_cable'", "attribute 'heel_site'", "site 'heel_posts' is not defined"});
    EXPECT_EQ(msg.find(f), msg.rfind(f)) << "the file is named once: " << msg;
}

TEST_F(ModelFileErrors, NotANumber) {
    const std::string f = variant(R"(name="beta" value="1000")", R"(name="beta" value="1e3x")");
    expectMentions(readError(f), {at(f), "<thorlx:param> 'beta'", "attribute 'value': expected a finite number, got '1e3x'"});
}

TEST_F(ModelFileErrors, MissingFile) {
    const std::string f = (dir_ / "no_such_model.urdf").string();
    expectMentions(readError(f), {f, "cannot open model file"});
}

// ---- what urdfdom would accept silently, and structure it cannot see (issue 13) ----

TEST_F(ModelFileErrors, ANonFiniteInertiaIsRefused) {
    const std::string f = variant(R"(<inertia ixx="0.000348074" ixy="0" ixz="0" iyy="0.000348074" iyz="0" izz="0.000298349"/>)",
                                  R"(<inertia ixx="nan" ixy="0" ixz="0" iyy="0.000348074" iyz="0" izz="0.000298349"/>)");
    const std::string msg = readError(f);
    expectMentions(msg, {f, "inertia"});
}

TEST_F(ModelFileErrors, AnInertiaNoRigidBodyHasIsRefused) {
    const std::string f = variant(R"(<inertia ixx="0.000348074" ixy="0" ixz="0" iyy="0.000348074" iyz="0" izz="0.000298349"/>)",
                                  R"(<inertia ixx="0.000348074" ixy="0" ixz="0" iyy="0.000348074" iyz="0" izz="0.01"/>)");
    expectMentions(readError(f), {f, "not that of a rigid body", "izz 0.01"});
}

TEST_F(ModelFileErrors, ASecondModelElementIsRefused) {
    const std::string f = variant(R"(<thorlx:model side="left" root="knee_clevis"/>)",
                                  "<thorlx:model side=\"left\" root=\"knee_clevis\"/>\n  <thorlx:model side=\"right\" root=\"knee_clevis\"/>");
    expectMentions(readError(f), {f + ":11:", "a second <thorlx:model>", "line 10"});
}

TEST_F(ModelFileErrors, AJointCycleIsRefusedNotRecursedInto) {
    // tibia_skin hangs from itself: no path to the root.
    const std::string f = variant("    <parent link=\"knee_clevis\"/>\n    <child link=\"tibia_skin\"/>",
                                  "    <parent link=\"tibia_skin\"/>\n    <child link=\"tibia_skin\"/>");
    expectMentions(readError(f), {f, "tibia_skin"});
}

TEST_F(ModelFileErrors, ASensorElementOnNoQuantityIsRefused) {
    const std::string f = variant(R"(name="lower_cell_fz_calibration" quantity="lower_load_cell.Fz")",
                                  R"(name="lower_cell_fz_calibration" quantity="lower_load_cell.Fzz")");
    expectMentions(buildError(f), {f, "lower_cell_fz_calibration", "'lower_load_cell.Fzz' is not a quantity of this model"});
    const std::string g = variant(R"(name="lower_cell_fz_calibration" quantity="lower_load_cell.Fz")",
                                  R"(name="lower_cell_fz_calibration" quantity="lower_loadcell.Fz")");
    expectMentions(buildError(g), {g, "'lower_loadcell.Fz' is not a quantity"});
}
