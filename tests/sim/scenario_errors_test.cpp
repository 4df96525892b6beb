// Bad scenario files: each test writes a small broken variant of a real
// scenario to a temporary directory and checks that reading it (or building the
// leg it configures, for what only the model can tell: joint, option and
// parameter names) throws thorlx::Error naming the file, the field and the
// problem.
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
#include "thorlx/scenario.h"

namespace fs = std::filesystem;
using namespace thorlx;

namespace {

const std::string kRoot = THORLX_SOURCE_DIR;
const std::string kModel = fs::path(kRoot + "/models/thorlx_left.urdf").lexically_normal().string();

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

class ScenarioErrors : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("thorlx_scenario_errors_" + std::string(info->name()) + "_" + std::to_string(std::random_device{}()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    // The real scenario data/scenarios/<base>.json, its model path made absolute
    // (the copy lives elsewhere), with each `from` (which must occur exactly
    // once) replaced by `to`. line() is then the line of the first edit.
    std::string variant(const std::string& base, const std::vector<std::pair<std::string, std::string>>& edits) {
        std::string text = readText(kRoot + "/data/scenarios/" + base + ".json");
        const std::string rel = "\"../../models/thorlx_left.urdf\"";
        if (text.find(rel) == std::string::npos) throw std::logic_error("test setup: " + base + " has another model");
        text.replace(text.find(rel), rel.size(), "\"" + kModel + "\"");
        line_ = 0;
        for (const auto& [from, to] : edits) {
            const std::size_t at = text.find(from);
            if (at == std::string::npos || text.find(from, at + 1) != std::string::npos)
                throw std::logic_error("test setup: '" + from + "' must occur exactly once in " + base + ".json");
            if (line_ == 0) line_ = 1 + int(std::count(text.begin(), text.begin() + at, '\n'));
            text.replace(at, from.size(), to);
        }
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        const fs::path p = dir_ / (std::string(info->name()) + ".json");
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    std::string variant(const std::string& base, const std::string& from, const std::string& to) {
        return variant(base, {{from, to}});
    }
    int line() const { return line_; }

    static std::string readError(const std::string& file) {
        return errorOf([&] { readScenarioFile(file); });
    }
    // The scenario reads; building the leg it configures fails.
    static std::string buildError(const std::string& file) {
        Scenario sc;
        ModelDescription md;
        try {
            sc = readScenarioFile(file);
            md = readModelFile(sc.model_file);
        } catch (const std::exception& e) {
            ADD_FAILURE() << "the scenario and its model should read, the Leg build should fail; reading failed: "
                          << e.what();
            return {};
        }
        return errorOf([&] { Leg leg(md, sc.leg); });
    }

    fs::path dir_;
    int line_ = 0;
};

}  // namespace

TEST_F(ScenarioErrors, TheRealScenariosReadAndBuild) {
    for (const char* base : {"skin1", "ball3", "cert_inversion_eversion"}) {
        SCOPED_TRACE(base);
        const std::string f = variant(base, {});
        const Scenario sc = readScenarioFile(f);
        EXPECT_EQ(sc.model_file, kModel);
        EXPECT_NO_THROW(Leg(readModelFile(sc.model_file), sc.leg));
    }
}

// ---- unknown fields ------------------------------------------------------------------

TEST_F(ScenarioErrors, UnknownTopLevelField) {
    const std::string f = variant("skin1", R"("duration_s": 0.12,)", R"("duration_s": 0.12,
  "duraton_s": 0.2,)");
    expectMentions(readError(f), {f, "field 'duraton_s'", "unknown field", "duration_s"});
}

TEST_F(ScenarioErrors, UnknownNestedField) {
    const std::string f = variant("skin1", R"("mass_kg": 5.0,)", R"("mass_kg": 5.0,
    "mas": 5.0,)");
    expectMentions(readError(f), {f, "field 'impactor.mas'", "unknown field", "mass_kg"});
}

TEST_F(ScenarioErrors, UnknownFieldInAJoint) {
    const std::string f = variant("skin1", R"("locked": true)", R"("lock": true)");
    expectMentions(readError(f), {f, "field 'joints.ankle_dorsi.lock'", "unknown field", "locked"});
}

TEST_F(ScenarioErrors, UnknownFieldInTheSolver) {
    const std::string f = variant("skin1", R"("accuracy": 1e-05)", R"("acuracy": 1e-05)");
    expectMentions(readError(f), {f, "field 'solver.acuracy'", "unknown field"});
}

// ---- missing fields --------------------------------------------------------------------

TEST_F(ScenarioErrors, MissingRequiredTopLevelField) {
    const std::string f = variant("skin1", R"("duration_s": 0.12,)", "");
    expectMentions(readError(f), {f, "field 'duration_s'", "missing (required)"});
}

TEST_F(ScenarioErrors, MissingRequiredImpactorField) {
    const std::string f = variant("skin1", R"("speed_m_s": 5.0,)", "");
    expectMentions(readError(f), {f, "field 'impactor.speed_m_s'", "missing (required)"});
}

TEST_F(ScenarioErrors, MissingUnitOfAJointPosition) {
    const std::string f = variant("skin1", R"("unit": "deg",)", "");
    expectMentions(readError(f), {f, "field 'joints.ankle_dorsi'", "missing field 'unit'"});
}

TEST_F(ScenarioErrors, MissingValueOfAParameter) {
    const std::string f = variant("skin1", R"("options": {)", R"("parameters": {
    "tibia_compliance_spring.K0": {"unit": "N/mm"}
  },
  "options": {)");
    expectMentions(readError(f), {f, "field 'parameters.tibia_compliance_spring.K0'", "missing field 'value'"});
}

TEST_F(ScenarioErrors, MissingAppliedMomentJoint) {
    const std::string f = variant("cert_inversion_eversion", R"("joint": "ankle_eversion",)", "");
    expectMentions(readError(f), {f, "field 'applied_moment.joint'", "expected a string"});
}

// ---- wrong types and values ------------------------------------------------------------

TEST_F(ScenarioErrors, NumberGivenAsAString) {
    const std::string f = variant("skin1", R"("duration_s": 0.12,)", R"("duration_s": "0.12",)");
    expectMentions(readError(f), {f, "field 'duration_s'", "expected a number", "\"0.12\""});
}

TEST_F(ScenarioErrors, OptionThatIsNotABoolean) {
    const std::string f = variant("skin1", R"("tibia_skin": true)", R"("tibia_skin": "on")");
    expectMentions(readError(f), {f, "field 'options.tibia_skin'", "expected true or false", "\"on\""});
}

TEST_F(ScenarioErrors, VectorOfTheWrongLength) {
    const std::string f = variant("skin1", R"("direction": [
      0,
      0,
      -1
    ],)",
                                  R"("direction": [0, -1],)");
    expectMentions(readError(f), {f, "field 'impactor.direction'", "expected an array of three numbers"});
}

TEST_F(ScenarioErrors, ZeroImpactorDirection) {
    const std::string f = variant("skin1", R"("direction": [
      0,
      0,
      -1
    ],)",
                                  R"("direction": [0, 0, 0],)");
    expectMentions(readError(f), {f, "field 'impactor.direction'", "must not be zero"});
}

TEST_F(ScenarioErrors, ObjectExpected) {
    const std::string f = variant("skin1", R"("options": {
    "tibia_skin": true
  })",
                                  R"("options": ["tibia_skin"])");
    expectMentions(readError(f), {f, "field 'options'", "expected an object"});
}

TEST_F(ScenarioErrors, TopLevelIsNotAnObject) {
    const std::string f = (dir_ / "array.json").string();
    std::ofstream(f) << "[1, 2, 3]\n";
    const std::string msg = readError(f);
    expectMentions(msg, {f, "expected a JSON object at the top level"});
    EXPECT_EQ(msg.find("field ''"), std::string::npos) << msg;
}

TEST_F(ScenarioErrors, NegativeImpactorMass) {
    const std::string f = variant("skin1", R"("mass_kg": 5.0,)", R"("mass_kg": -5.0,)");
    expectMentions(readError(f), {f, "field 'impactor.mass_kg'", "must be positive", "-5.0"});
}

TEST_F(ScenarioErrors, ZeroDuration) {
    const std::string f = variant("skin1", R"("duration_s": 0.12,)", R"("duration_s": 0,)");
    expectMentions(readError(f), {f, "field 'duration_s'", "must be positive"});
}

TEST_F(ScenarioErrors, UnknownUnit) {
    const std::string f = variant("skin1", R"("unit": "deg",)", R"("unit": "degree",)");
    expectMentions(readError(f), {f, "field 'joints.ankle_dorsi.unit'", "unknown unit 'degree'", "deg"});
}

TEST_F(ScenarioErrors, UnknownIntegrator) {
    const std::string f = variant("skin1", R"("integrator": "rk-merson",)", R"("integrator": "rk-mersen",)");
    expectMentions(readError(f), {f, "solver.integrator", "unknown integrator 'rk-mersen'", "rk-merson"});
}

TEST_F(ScenarioErrors, AccuracyOutOfRange) {
    const std::string f = variant("skin1", R"("accuracy": 1e-05)", R"("accuracy": 2)");
    expectMentions(readError(f), {f, "solver.accuracy", "must lie in (0, 1)"});
}

TEST_F(ScenarioErrors, UnknownDenseSamples) {
    const std::string f = variant("skin1", R"("integrator": "rk-merson",)", R"("integrator": "rk-merson", "dense_samples": "steps",)");
    expectMentions(readError(f), {f, "solver.dense_samples", "expected \"step_ends\" or \"state\", got \"steps\""});
}

TEST_F(ScenarioErrors, AppliedMomentWithUnequalPoints) {
    const std::string f = variant("cert_inversion_eversion", R"(      0,
      30,
      0,
      -30
    ])",
                                  R"(      0,
      30,
      0
    ])");
    expectMentions(readError(f), {f, "field 'applied_moment'", "the same number"});
}

TEST_F(ScenarioErrors, MissingModelFile) {
    const std::string f = variant("skin1", "\"" + kModel + "\"", "\"no_such_model.urdf\"");
    expectMentions(readError(f), {f, "field 'model'", "no_such_model.urdf", "does not exist"});
}

// ---- JSON syntax -----------------------------------------------------------------------

TEST_F(ScenarioErrors, JsonSyntaxErrorInsideALine) {
    const std::string f = variant("skin1", R"("speed_m_s": 5.0,)", R"("speed_m_s": 5.0.1,)");
    expectMentions(readError(f), {f + ":" + std::to_string(line()) + ":", "JSON syntax error"});
}

TEST_F(ScenarioErrors, JsonSyntaxErrorMissingComma) {
    // The parser sees the next key, on the next line, where it expected ',' or '}'.
    const std::string f = variant("skin1", R"("mass_kg": 5.0,)", R"("mass_kg": 5.0)");
    expectMentions(readError(f), {f + ":" + std::to_string(line() + 1) + ":", "JSON syntax error"});
}

TEST_F(ScenarioErrors, JsonSyntaxErrorUnterminatedString) {
    // The string runs into the end of its line: the error is on that line, not the next.
    const std::string f = variant("skin1", R"("name": "skin1",)", R"("name": "skin1,)");
    expectMentions(readError(f), {f + ":" + std::to_string(line()) + ":", "JSON syntax error"});
}

TEST_F(ScenarioErrors, JsonSyntaxErrorAtTheEnd) {
    const std::string f = (dir_ / "truncated.json").string();
    std::ofstream(f) << "{\n  \"name\": \"x\",\n";
    expectMentions(readError(f), {f + ":3:", "JSON syntax error"});
}

TEST_F(ScenarioErrors, MissingFile) {
    const std::string f = (dir_ / "no_such_scenario.json").string();
    expectMentions(readError(f), {f, "cannot open scenario file"});
}

// ---- names only the model knows (checked when the leg is built) --------------------

TEST_F(ScenarioErrors, UnknownJointToLock) {
    const std::string f = variant("skin1", R"("ankle_dorsi": {)", R"("ankle_dorsy": {)");
    expectMentions(buildError(f), {kModel, "cannot lock joint 'ankle_dorsy'", "no such joint"});
}

TEST_F(ScenarioErrors, UnknownJointToPosition) {
    const std::string f = variant("skin1", R"("locked": true)", R"("locked": false
    },
    "ankle_eversio": {
      "position": 2,
      "unit": "deg")");
    expectMentions(buildError(f), {kModel, "cannot position joint 'ankle_eversio'"});
}

TEST_F(ScenarioErrors, UnknownOption) {
    const std::string f = variant("skin1", R"("tibia_skin": true)", R"("tibia_skn": true)");
    expectMentions(buildError(f), {kModel, "unknown option 'tibia_skn'"});
}

TEST_F(ScenarioErrors, UnknownParameterElement) {
    const std::string f = variant("skin1", R"("options": {)", R"("parameters": {
    "tibia_spring.K0": {"value": 900, "unit": "N/mm"}
  },
  "options": {)");
    expectMentions(buildError(f), {kModel, "no parameter 'tibia_spring.K0'"});
}

TEST_F(ScenarioErrors, UnknownParameterName) {
    const std::string f = variant("skin1", R"("options": {)", R"("parameters": {
    "tibia_compliance_spring.K00": {"value": 900, "unit": "N/mm"}
  },
  "options": {)");
    expectMentions(buildError(f), {kModel, "no parameter 'tibia_compliance_spring.K00'"});
}

TEST_F(ScenarioErrors, AppliedMomentOnAnUnknownJoint) {
    const std::string f = variant("cert_inversion_eversion", R"("joint": "ankle_eversion",)", R"("joint": "ankle_eversio",)");
    expectMentions(buildError(f), {kModel, "applied moment", "joint 'ankle_eversio'"});
}

// ---- a field given twice (issue 13): an error naming it, not the last one silently ----

TEST_F(ScenarioErrors, AFieldGivenTwiceIsAnError) {
    const std::string f = variant("skin1", R"("duration_s": 0.12,)", R"("duration_s": 0.12,
  "duration_s": 0.2,)");
    const std::string msg = readError(f);
    expectMentions(msg, {f + ":", "field 'duration_s' is given twice"});
    const std::string g = variant("skin1", R"("mass_kg": 5.0,)", R"("mass_kg": 5.0,
    "mass_kg": 6.0,)");
    expectMentions(readError(g), {g + ":", "field 'impactor.mass_kg' is given twice"});
}

TEST_F(ScenarioErrors, IllFormedUtf8IsASyntaxErrorWithItsLine) {
    const std::string f = variant("skin1", R"("duration_s": 0.12,)", "\"duration_s\": 0.12,\n  \"note\": \"caf\xC3\x28\",");
    expectMentions(readError(f), {f + ":", "JSON syntax error"});
}

// ---- values outside what a test lab can set up (issue 13) ----

TEST_F(ScenarioErrors, AnImpactorStartingInsideTheFootIsRefused) {
    const std::string f = variant("ball1", R"("initial_gap_mm": 1.0)", R"("initial_gap_mm": -1000.0)");
    expectMentions(readError(f), {f, "field 'impactor.initial_gap_mm'", "inside the foot", "-1000"});
}

TEST_F(ScenarioErrors, ImpossibleSpeedsRatesAndDurationsAreRefused) {
    std::string f = variant("ball1", R"("speed_m_s": 5.0)", R"("speed_m_s": 1e6)");
    expectMentions(readError(f), {f, "field 'impactor.speed_m_s'", "must lie in [-50, 50]"});
    f = variant("ball1", R"("duration_s": 0.12)", R"("duration_s": 1e9)");
    expectMentions(readError(f), {f, "field 'duration_s'", "must lie in"});
    f = variant("ball1", R"("output_rate_hz": 10000)", R"("output_rate_hz": 1e12)");
    expectMentions(readError(f), {f, "field 'output_rate_hz'", "must lie in"});
}
