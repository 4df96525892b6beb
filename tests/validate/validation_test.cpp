// Validation with its uncertainty (issue 27): on synthetic data with a known parameter
// scatter (parameters drawn from a stated covariance, the data synthesized from them with
// 1 % noise, then the nominal model validated), the stated bands cover the data at their
// nominal rate; linearized and sampled bands agree where the response is near-linear; a
// hidden effect is called a model-form error; bad uncertainty inputs are named.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "thorlx/compare/crash_test_comparison.h"
#include "thorlx/compare/measurement_set.h"
#include "thorlx/compare/simulation_data.h"
#include "thorlx/error.h"
#include "thorlx/io/iso_mme.h"
#include "thorlx/run_outputs.h"
#include "thorlx/simulation.h"
#include "thorlx/synthetic_measurement.h"
#include "thorlx/validate/certification.h"
#include "thorlx/validate/validation.h"

using namespace thorlx;
namespace fs = std::filesystem;

namespace {

std::string src(const std::string& rel) { return std::string(THORLX_SOURCE_DIR) + "/" + rel; }

const ChannelTable& table() {
    static const ChannelTable t = readChannelTable(defaultChannelTablePath());
    return t;
}

// Two parameters with 5 % standard deviations, correlated 0.3: the tibia spring's
// short-term stiffness and the ball-of-foot skin's.
validate::InputUncertainty inputs() {
    validate::InputUncertainty u;
    u.paths = {"tibia_compliance_spring.K0", "ball_of_foot_skin.stiffness"};
    u.sigma = {0.05 * 1e6, 0.05 * 5e6};
    u.correlation = {{1, 0.3}, {0.3, 1}};
    u.source = "the test's stated covariance";
    return u;
}

struct Replicate {
    compare::CrashTestComparison compared;
};

// Data of `scenario` made with `truth` parameter values (and elements), 1 % noise, CFC 60;
// compared with the nominal model and validated.
compare::CrashTestComparison validatedReplicate(const std::string& test, const std::map<std::string, double>& truth,
                                                std::uint64_t seed, const validate::ValidationOptions& vo,
                                                double k = 2) {
    Scenario sc = readScenarioFile(src("data/scenarios/" + test + ".json"));
    Scenario t = sc;
    for (const auto& [p, v] : truth) t.leg.parameters[p] = v;
    const RunResult r = runScenario(t, table());
    if (!r.completed) throw Error(r.failure);
    SyntheticMeasurementOptions so;
    so.seed = seed;
    const fs::path dir = fs::temp_directory_path() / ("thorlx_validation_" + std::to_string(::getpid()) + "_" +
                                                     std::to_string(seed)) / test;
    fs::remove_all(dir.parent_path());
    io::IsoMmeHeader h;
    h.test_number = test;
    io::writeIsoMme(synthesizeMeasurement(r.channels, so), dir.string(), h);
    const compare::MeasurementSet m = compare::readMeasurementSet(dir.string());
    fs::remove_all(dir.parent_path());
    const RunResult nominal = runScenario(sc, table());
    compare::CompareOptions co;
    compare::CrashTestComparison c = compare::compareCrashTest(m, compare::simulationFromRun(sc.name, sc.file, nominal), co);
    validate::ValidationOptions o = vo;
    o.k = k;
    validate::validateCrashTest(c, sc, m, table(), co, o);
    return c;
}

std::string writeFile(const std::string& name, const std::string& text) {
    const fs::path p = fs::temp_directory_path() / ("thorlx_validation_" + std::to_string(::getpid()) + "_" + name);
    std::ofstream(p) << text;
    return p.string();
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Validation, BandsCoverTheDataAtTheirNominalRate) {
    // 24 tests' worth of parameters drawn from the stated covariance (Ball 3): each
    // replicate's data, validated with the nominal model, and the share of samples
    // (every assessed channel) with |E| <= 1.96 u_val, over all replicates.
    const validate::InputUncertainty u = inputs();
    validate::ValidationOptions vo;
    vo.inputs = u;
    std::mt19937_64 rng(27);
    std::normal_distribution<double> normal;
    const double rho = u.correlation[0][1];
    double covered = 0, samples = 0;
    int model_form = 0, channels = 0;
    for (int rep = 0; rep < 24; ++rep) {
        const double z1 = normal(rng), z2 = rho * z1 + std::sqrt(1 - rho * rho) * normal(rng);
        const std::map<std::string, double> truth = {{u.paths[0], 1e6 + u.sigma[0] * z1},
                                                     {u.paths[1], 5e6 + u.sigma[1] * z2}};
        const compare::CrashTestComparison c = validatedReplicate("ball3", truth, 100 + rep, vo, 1.96);
        ASSERT_TRUE(c.validation.done);
        for (const auto& ch : c.channels) {
            const auto& v = ch.validation;
            if (v.verdict == compare::ValidationVerdict::kNotAssessed) continue;
            covered += v.coverage * double(v.u_val.size());
            samples += double(v.u_val.size());
            ++channels;
            model_form += v.verdict == compare::ValidationVerdict::kModelFormError;
        }
    }
    const double rate = covered / samples;
    std::printf("coverage of the 95 %% bands: %.2f %% of %.0f samples in %d channels; %d model-form verdicts\n",
                100 * rate, samples, channels, model_form);
    EXPECT_NEAR(rate, 0.95, 0.03);
    EXPECT_LE(model_form, channels / 20) << "a model with only its parameters' scatter is no model-form error";
}

TEST(Validation, LinearizedAndSampledBandsAgreeWhereTheResponseIsNearLinear) {
    validate::ValidationOptions vo;
    vo.inputs = inputs();
    vo.samples = 48;
    const compare::CrashTestComparison c = validatedReplicate("ball3", {}, 7, vo);  // forward differences
    EXPECT_EQ(c.validation.samples, 48);
    EXPECT_EQ(c.validation.simulations, 1 + 2 + 48);
    vo.central = true;
    vo.samples = 0;
    const compare::CrashTestComparison central = validatedReplicate("ball3", {}, 7, vo);
    EXPECT_EQ(central.validation.simulations, 1 + 4);
    int compared = 0;
    for (std::size_t i = 0; i < c.channels.size(); ++i) {
        const auto& v = c.channels[i].validation;
        if (v.verdict == compare::ValidationVerdict::kNotAssessed || !(v.u_input_rms > 2 * v.u_data_rms)) continue;
        ++compared;
        EXPECT_NEAR(v.u_input_sampled_rms / v.u_input_rms, 1.0, 0.15) << c.channels[i].iso_code;
        EXPECT_NEAR(central.channels[i].validation.u_input_rms / v.u_input_rms, 1.0, 0.1) << c.channels[i].iso_code;
    }
    EXPECT_GE(compared, 3) << "channels whose input uncertainty dominates";
}

TEST(Validation, AHiddenEffectIsAModelFormErrorWhereItActsAndTheNullIsNot) {
    validate::ValidationOptions vo;
    vo.inputs = inputs();
    const compare::CrashTestComparison null = validatedReplicate("ball3", {}, 11, vo);
    for (const auto& ch : null.channels)
        EXPECT_NE(ch.validation.verdict, compare::ValidationVerdict::kModelFormError)
            << ch.iso_code << ": E/u_val " << ch.validation.normalized_rms;
    const compare::CrashTestComparison hidden =
        validatedReplicate("ball3", {{"achilles_cable.hysteresis_force", 150}}, 11, vo);
    bool achilles = false;
    for (const auto& ch : hidden.channels)
        if (ch.iso_code.rfind("11ACHILE00THFOR", 0) == 0) {
            achilles = true;
            EXPECT_EQ(ch.validation.verdict, compare::ValidationVerdict::kModelFormError) << ch.validation.normalized_rms;
        }
    EXPECT_TRUE(achilles);
    for (const auto& k : hidden.criteria)
        if (k.id == "achilles_force") EXPECT_EQ(k.validation.verdict, compare::ValidationVerdict::kModelFormError);
}

TEST(Validation, NumericalUncertaintyIsTheFinerRunsDifference) {
    validate::ValidationOptions vo;  // no inputs: u_input 0
    const compare::CrashTestComparison c = validatedReplicate("heel1", {}, 3, vo);
    EXPECT_EQ(c.validation.simulations, 1);
    EXPECT_NE(c.validation.numerical.find("accuracy 1e-06"), std::string::npos) << c.validation.numerical;
    std::size_t moved = 0;
    for (const auto& ch : c.channels) {
        EXPECT_EQ(ch.validation.u_input_rms, 0);
        // The scenarios' accuracy (1e-5) leaves the solver's error far below the data's noise.
        EXPECT_LT(ch.validation.u_num_rms, 0.05 * ch.validation.u_data_rms) << ch.iso_code;
        moved += ch.validation.u_num_rms > 0;  // not where nothing moves (Heel 1's dorsi angle: 0 in both)
    }
    EXPECT_GE(moved, c.channels.size() - 1);
}

TEST(Validation, BadUncertaintyInputsAreNamed) {
    const ModelDescription model = readModelFile(src("models/thorlx_left.urdf"));
    validate::InputUncertainty u = inputs();
    u.paths[1] = "ball_of_foot_skin.stiffnes";
    EXPECT_NE(errorOf([&] { validate::checkInputUncertainty(u, model, "here"); }).find("ball_of_foot_skin.stiffnes"),
              std::string::npos);
    u = inputs();
    u.sigma[0] = -1;
    EXPECT_NE(errorOf([&] { validate::checkInputUncertainty(u, model, "here"); }).find("expected a finite number > 0"),
              std::string::npos);
    u = inputs();
    u.correlation = {{1, 1.2}, {1.2, 1}};
    EXPECT_NE(errorOf([&] { validate::checkInputUncertainty(u, model, "here"); }).find("[-1, 1]"), std::string::npos);
    u.correlation = {{1, 0.9, 0.9}, {0.9, 1, -0.9}, {0.9, -0.9, 1}};
    u.paths.push_back("heel_pad.stiffness");
    u.sigma.push_back(1e4);
    EXPECT_NE(errorOf([&] { validate::checkInputUncertainty(u, model, "here"); }).find("not positive semi-definite"),
              std::string::npos);

    // calibration.json: a failed covariance (stderr null), a matrix of the wrong size.
    const std::string failed = writeFile("failed.json", R"({"params": {"a.b": {"value": 1, "stderr": null}}})");
    EXPECT_NE(errorOf([&] { validate::readCalibrationUncertainty(failed); }).find("\"params\".\"a.b\".\"stderr\""),
              std::string::npos);
    const std::string wrong = writeFile(
        "wrong.json",
        R"({"params": {"a.b": {"stderr": 1}, "c.d": {"stderr": 2}}, "correlation": {"params": ["a.b", "c.d"], "matrix": [[1, 0]]}})");
    EXPECT_NE(errorOf([&] { validate::readCalibrationUncertainty(wrong); }).find("1 rows, expected 2"), std::string::npos);
    const std::string good = writeFile(
        "good.json",
        R"({"params": {"a.b": {"stderr": 1}, "c.d": {"stderr": 2}}, "correlation": {"params": ["c.d", "a.b"], "matrix": [[1, 0.5], [0.5, 1]]}})");
    const validate::InputUncertainty g = validate::readCalibrationUncertainty(good);
    ASSERT_EQ(g.paths.size(), 2u);
    EXPECT_EQ(g.paths[0], "c.d");  // in the correlation's order
    EXPECT_EQ(g.sigma[0], 2);
    EXPECT_EQ(g.correlation[0][1], 0.5);

    // The model file's sigma: in the value's unit, positive, named by line.
    std::string text;
    {
        std::ifstream in(src("models/thorlx_left.urdf"));
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::string k0 = R"(<thorlx:param name="K0" value="1000" unit="N/mm" )";
    ASSERT_NE(text.find(k0), std::string::npos);
    std::string with = text;
    with.replace(with.find(k0), k0.size(), k0 + R"(sigma="50" )");
    const fs::path dir = fs::temp_directory_path() / ("thorlx_validation_model_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    for (const auto& e : fs::directory_iterator(fs::path(src("models"))))
        if (e.is_regular_file()) fs::copy_file(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
    std::ofstream(dir / "thorlx_left.urdf") << with;
    const validate::InputUncertainty m = validate::inputUncertaintyFromModel(readModelFile((dir / "thorlx_left.urdf").string()));
    ASSERT_EQ(m.paths.size(), 1u);
    EXPECT_EQ(m.paths[0], "tibia_compliance_spring.K0");
    EXPECT_DOUBLE_EQ(m.sigma[0], 50e3);  // 50 N/mm
    std::string negative = text;
    negative.replace(negative.find(k0), k0.size(), k0 + R"(sigma="-5" )");
    std::ofstream(dir / "thorlx_left.urdf") << negative;
    const std::string e = errorOf([&] { readModelFile((dir / "thorlx_left.urdf").string()); });
    EXPECT_NE(e.find("sigma"), std::string::npos) << e;
    EXPECT_NE(e.find(":237:"), std::string::npos) << e;
    fs::remove_all(dir);
}

TEST(Validation, NormalQuantileInvertsTheNormalDistribution) {
    for (double p : {1e-10, 0.001, 0.025, 0.3, 0.5, 0.8, 0.975, 0.999999}) {
        const double x = validate::normalQuantile(p);
        EXPECT_NEAR(0.5 * std::erfc(-x / std::sqrt(2.0)), p, 1e-14 + 1e-12 * p) << p;
    }
    EXPECT_NEAR(validate::normalQuantile(0.975), 1.959963984540054, 1e-12);
    EXPECT_THROW(validate::normalQuantile(0), Error);
}

TEST(Certification, CorridorProbabilitiesOfTheBundledModel) {
    validate::CertificationOptions o;
    o.inputs = inputs();
    o.samples = 40;
    const std::vector<validate::CorridorProbability> r = validate::certificationProbabilities(table(), o);
    ASSERT_EQ(r.size(), 6u);
    for (const auto& c : r) {
        std::printf("%-52s %9.4g (sd %.3g) in [%g, %g]: P %.3f linearized, %.3f sampled\n", c.corridor.name.c_str(),
                    c.nominal, c.sd, c.corridor.lower, c.corridor.upper, c.probability_linearized, c.probability_sampled);
        // The bundled model meets every corridor (tests/sim/leg_physics_test.cpp, Certification).
        EXPECT_GE(c.nominal, c.corridor.lower) << c.corridor.id;
        EXPECT_LE(c.nominal, c.corridor.upper) << c.corridor.id;
        EXPECT_EQ(c.samples, 40);
        EXPECT_NEAR(c.probability_linearized, c.probability_sampled, 0.1) << c.corridor.id;
        EXPECT_NEAR(c.sampled_sd, c.sd, 0.25 * c.sd + 1e-6) << c.corridor.id;
    }
    // The ball test's compression rises with the tibia spring: its spread is visible, the
    // inversion/eversion angles (no tibia load) do not move.
    EXPECT_GT(r[4].sd, 10.0);
    EXPECT_LT(r[0].sd, 1e-3);

    // A spread as wide as the corridor: the probability falls below one, and the two agree.
    o.inputs.sigma = {0.3 * 1e6, 0.3 * 5e6};
    o.samples = 60;
    const std::vector<validate::CorridorProbability> wide = validate::certificationProbabilities(table(), o);
    EXPECT_LT(wide[4].probability_linearized, 0.95);
    EXPECT_NEAR(wide[4].probability_linearized, wide[4].probability_sampled, 0.15);
}

TEST(Validation, ARunStatesItsNumericalUncertaintyInItsSummary) {
    const Scenario sc = readScenarioFile(src("data/scenarios/ball3.json"));
    std::string what;
    const Scenario fine = validate::finerScenario(sc, 10, &what);
    EXPECT_EQ(fine.solver.accuracy, sc.solver.accuracy / 10);
    EXPECT_NE(what.find("the scenario's 1e-05"), std::string::npos) << what;
    const RunResult r = runScenario(sc, table()), f = runScenario(fine, table());
    ASSERT_TRUE(r.completed && f.completed);
    const fs::path dir = fs::temp_directory_path() / ("thorlx_validation_unum_" + std::to_string(::getpid()));
    RunOrigin origin{"test", "", ""};
    origin.finer = &f;
    origin.finer_what = what;
    writeRunOutputs(sc, r, dir.string(), origin);
    std::ifstream in(dir / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    fs::remove_all(dir);
    const auto& n = j.at("numerical_uncertainty");
    EXPECT_EQ(n.at("finer_run"), what);
    // Dense output at 1e-5 holds every channel within 2e-3 of its peak (docs/model.md#speed).
    EXPECT_GT(n.at("largest_of_peak").get<double>(), 0);
    EXPECT_LT(n.at("largest_of_peak").get<double>(), 2e-3);
    const auto& fz = j.at("channels").at("11TIBILELOTHFOZ0").at("u_num");
    EXPECT_GT(fz.at("max").get<double>(), 0);
    EXPECT_LE(fz.at("rms").get<double>(), fz.at("max").get<double>());
    EXPECT_THROW(validate::finerScenario(sc, 1), Error);
}

TEST(Validation, ATransducersStatedAccuracyEntersTheDataUncertainty) {
    // The lab states the lower load cell's Fz to 1 % of the reading ("Sensor accuracy", a
    // line libthorlx reads in an ISO-MME channel file): u_D^2 grows by (0.01 D)^2 there only.
    const Scenario sc = readScenarioFile(src("data/scenarios/ball3.json"));
    const RunResult r = runScenario(sc, table());
    ASSERT_TRUE(r.completed);
    const fs::path dir = fs::temp_directory_path() / ("thorlx_validation_acc_" + std::to_string(::getpid())) / "ball3";
    io::IsoMmeHeader h;
    h.test_number = "ball3";
    io::writeIsoMme(synthesizeMeasurement(r.channels, SyntheticMeasurementOptions{}), dir.string(), h);
    auto validate = [&] {
        const compare::MeasurementSet m = compare::readMeasurementSet(dir.string());
        compare::CrashTestComparison c = compare::compareCrashTest(m, compare::simulationFromRun(sc.name, sc.file, r));
        validate::validateCrashTest(c, sc, m, table(), {}, validate::ValidationOptions{});
        return c;
    };
    const compare::CrashTestComparison before = validate();
    std::string fz_file;
    for (const auto& e : fs::directory_iterator(dir / "Channel")) {
        std::ifstream in(e.path());
        const std::string text((std::istreambuf_iterator<char>(in)), {});
        if (text.find("11TIBILELOTHFOZ") != std::string::npos && e.path().extension() != ".chn") fz_file = e.path().string();
    }
    ASSERT_FALSE(fz_file.empty());
    auto withLine = [&](const std::string& line) {
        std::ifstream in(fz_file);
        std::string text((std::istreambuf_iterator<char>(in)), {});
        if (const std::size_t old = text.find("Sensor accuracy"); old != std::string::npos)  // one statement a file
            text.erase(old, text.find('\n', old) + 1 - old);
        const std::size_t at = text.find("Data status");
        std::string out = text.substr(0, at) + line + "\n" + text.substr(at);
        std::ofstream(fz_file + ".tmp") << out;
        fs::rename(fz_file + ".tmp", fz_file);
    };
    withLine("Sensor accuracy             :1 %");
    const compare::CrashTestComparison after = validate();
    for (std::size_t i = 0; i < before.channels.size(); ++i) {
        const auto& a = after.channels[i];
        const auto& b = before.channels[i];
        if (a.iso_code.rfind("11TIBILELOTHFOZ", 0) == 0) {
            EXPECT_NE(a.validation.data_method.find("stated sensor accuracy"), std::string::npos);
            double expect = 0;
            for (std::size_t t = 0; t < a.test.size(); ++t)
                expect += std::pow(b.validation.u_data[t], 2) + std::pow(0.01 * a.test[t], 2);
            EXPECT_NEAR(a.validation.u_data_rms, std::sqrt(expect / double(a.test.size())), 1e-9 * a.validation.u_data_rms);
        } else {
            EXPECT_EQ(a.validation.u_data_rms, b.validation.u_data_rms) << a.iso_code;
        }
    }
    withLine("Sensor accuracy             :2 m");  // not a force: named with its file and line
    const std::string e = errorOf([&] { compare::readMeasurementSet(dir.string()); });
    EXPECT_NE(e.find(fs::path(fz_file).filename().string()), std::string::npos) << e;
    EXPECT_NE(e.find("Sensor accuracy"), std::string::npos) << e;
    fs::remove_all(dir.parent_path());
}
