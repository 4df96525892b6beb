// The calibrator on problems with known answers, and its parameter handling.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <random>

#include <gtest/gtest.h>

#include "thorlx/calibrate/calibrator.h"
#include "thorlx/calibrate/crash_test_residual.h"
#include "thorlx/calibrate/model_file_writer.h"
#include "thorlx/compare/measurement_set.h"
#include "thorlx/error.h"
#include "thorlx/io/iso_mme.h"

using namespace thorlx;
using namespace thorlx::calibrate;

namespace {

// y(t) = f(values) sampled at n points with fixed noise.
class ToyBlock : public ResidualBlock {
public:
    using Model = std::function<double(const std::vector<double>&, double)>;
    ToyBlock(Model m, std::vector<double> truth, double noise, int n = 400) : m_(std::move(m)), n_(n) {
        std::mt19937 rng(7);
        std::normal_distribution<double> nd(0, noise);
        for (int i = 0; i < n; ++i) y_.push_back(m_(truth, t(i)) + nd(rng));
    }
    std::string name() const override { return "toy"; }
    int size() const override { return n_; }
    bool evaluate(const std::vector<double>& v, double* r) const override {
        for (int i = 0; i < n_; ++i) r[i] = m_(v, t(i)) - y_[i];
        return true;
    }
    static double t(int i) { return 0.01 * i; }

private:
    Model m_;
    int n_;
    std::vector<double> y_;
};

CalibrationParameter param(const std::string& name, double start) {
    return {name, start, start / 3, start * 3, std::abs(start), "1"};
}

}  // namespace

TEST(Calibrator, RecoversALinearModelWithTheTextbookStandardError) {
    const double noise = 0.05;
    ToyBlock block([](const std::vector<double>& v, double t) { return v[0] * t + v[1]; }, {2.0, 0.5}, noise);
    const CalibrationResult r = fitParameters({param("a", 1.5), param("b", 0.7)}, {&block}, {});
    ASSERT_TRUE(r.covariance_ok) << r.termination;
    EXPECT_NEAR(r.params[0].value, 2.0, 0.02);
    EXPECT_NEAR(r.params[1].value, 0.5, 0.02);
    // White noise: n_eff ~ n, so stderr(a) ~ noise / sqrt(sum (t - mean)^2).
    double mean = 0, sxx = 0;
    for (int i = 0; i < 400; ++i) mean += ToyBlock::t(i) / 400;
    for (int i = 0; i < 400; ++i) sxx += std::pow(ToyBlock::t(i) - mean, 2);
    EXPECT_NEAR(r.params[0].stderr_si, noise / std::sqrt(sxx), 0.25 * noise / std::sqrt(sxx));
    EXPECT_TRUE(r.params[0].identifiable);
    EXPECT_TRUE(r.params[1].identifiable);
    EXPECT_LT(r.cost_after, r.cost_before);
    EXPECT_GT(r.evaluations, 4);
}

TEST(Calibrator, ReportsAParameterTheDataCannotSee) {
    ToyBlock block([](const std::vector<double>& v, double t) { return v[0] * std::sin(t); }, {2.0, 1.0}, 0.01);
    const CalibrationResult r = fitParameters({param("a", 1.5), param("ignored", 1.0)}, {&block}, {});
    EXPECT_TRUE(r.params[0].identifiable) << r.params[0].verdict;
    EXPECT_FALSE(r.params[1].identifiable);
    EXPECT_NE(r.params[1].verdict.find("do not respond"), std::string::npos) << r.params[1].verdict;
}

// A model resolved to 1e-6 (as a simulation is, to its integration error): at x = 0
// Ceres' relative step would be sqrt(eps), below that resolution, and the fit would
// see no slope. Started from 0 it must still find b.
TEST(Calibrator, FitsAParameterStartingAtZero) {
    ToyBlock block([](const std::vector<double>& v, double t) { return std::round((v[0] * t + v[1]) * 1e6) / 1e6; },
                   {2.0, 0.3}, 0.01);
    CalibrationParameter b{"b", 0.0, -1.0, 1.0, 2.0, "1"};  // scale: the width of its bounds
    const CalibrationResult r = fitParameters({param("a", 1.5), b}, {&block}, {});
    ASSERT_TRUE(r.failure.empty()) << r.failure;
    EXPECT_NEAR(r.params[1].value, 0.3, 0.01) << r.termination;
    EXPECT_TRUE(r.params[1].identifiable) << r.params[1].verdict;
}

TEST(Calibrator, AFitNoParameterReachesIsAFailureWithItsCause) {
    ToyBlock block([](const std::vector<double>&, double t) { return std::sin(t); }, {1.0}, 0.01);
    const CalibrationResult r = fitParameters({param("ignored", 1.0)}, {&block}, {});
    EXPECT_NE(r.failure.find("do not respond to any"), std::string::npos) << r.failure;
}

// The bundled Achilles tests hide 150 N of hysteresis (data/measurements/make_measurements.sh): the
// model's hysteresis_force is 0, and the fit from 0 within the catalogue's [0, 1000] N finds it.
TEST(Calibrator, FitsTheHiddenAchillesHysteresisFromZero) {
    const std::string src = THORLX_SOURCE_DIR;
    const ModelDescription m = readModelFile(src + "/models/thorlx_left.urdf");
    ASSERT_EQ(m.parameterByPath("achilles_cable.hysteresis_force").value, 0.0);
    const ChannelTable table = readChannelTable(src + "/data/channels/thorlx_channels.csv");
    const auto params = makeParameters(m, {"achilles_cable.hysteresis_force"}, {{"achilles_cable.hysteresis_force", {0, 1000}}});
    EXPECT_EQ(params[0].scale, 1000);
    std::vector<std::unique_ptr<CrashTestResidual>> tests;
    std::vector<const ResidualBlock*> blocks;
    for (const char* t : {"achilles1", "achilles2"}) {
        tests.push_back(std::make_unique<CrashTestResidual>(m, readScenarioFile(src + "/data/scenarios/" + std::string(t) + ".json"),
                                                       compare::readMeasurementSet(src + "/data/measurements/" + t), params,
                                                       table));
        blocks.push_back(tests.back().get());
    }
    CalibrationOptions o;
    o.max_iterations = 15;
    const CalibrationResult r = fitParameters(params, blocks, o);
    ASSERT_TRUE(r.failure.empty()) << r.failure;
    EXPECT_NEAR(r.params[0].value, 150, 15) << r.termination;
    EXPECT_LT(r.cost_after, 0.5 * r.cost_before);
}

TEST(Calibrator, ReportsACollinearPair) {
    ToyBlock block([](const std::vector<double>& v, double t) { return (v[0] + v[1]) * t; }, {1.0, 1.0}, 0.01);
    const CalibrationResult r = fitParameters({param("a", 1.2), param("b", 1.1)}, {&block}, {});
    EXPECT_FALSE(r.params[0].identifiable);
    EXPECT_FALSE(r.params[1].identifiable);
    EXPECT_NEAR(r.params[0].value + r.params[1].value, 2.0, 0.01);  // the combination the data see is fitted
}

TEST(Calibrator, StopsOnRequestKeepingTheBestSoFar) {
    ToyBlock block([](const std::vector<double>& v, double t) { return v[0] * std::exp(-v[1] * t); }, {2.0, 0.8}, 0.01);
    std::atomic<bool> stop{true};
    CalibrationOptions o;
    o.stop = &stop;
    const CalibrationResult r = fitParameters({param("a", 1.0), param("k", 1.5)}, {&block}, o);
    EXPECT_TRUE(r.stopped);
    EXPECT_LE(r.cost_after, r.cost_before);
}

TEST(CalibrationParameters, ComeFromTheModelFileWithDefaultBoundsAndScale) {
    const ModelDescription m = readModelFile(std::string(THORLX_SOURCE_DIR) + "/models/thorlx_left.urdf");
    const auto ps = makeParameters(m, {"tibia_compliance_spring.K0", "ankle_dorsi_soft_stop.moment_scale"});
    ASSERT_EQ(ps.size(), 2u);
    EXPECT_DOUBLE_EQ(ps[0].start, 1e6);
    EXPECT_DOUBLE_EQ(ps[0].scale, 1e6);
    EXPECT_DOUBLE_EQ(ps[0].lower, 5e5);
    EXPECT_DOUBLE_EQ(ps[0].upper, 2e6);
    EXPECT_EQ(ps[0].unit, "N/m");
}

TEST(CalibrationParameters, BadNamesAndBoundsAreClearErrors) {
    const ModelDescription m = readModelFile(std::string(THORLX_SOURCE_DIR) + "/models/thorlx_left.urdf");
    try {
        makeParameters(m, {"tibia_compliance_spring.K9"});
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("unknown parameter 'tibia_compliance_spring.K9'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("tibia_compliance_spring.K0"), std::string::npos) << e.what();
    }
    try {
        makeParameters(m, {"tibia_compliance_spring.K0"}, {{"tibia_compliance_spring.K0", {2e6, 3e6}}});
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("contain its start value"), std::string::npos) << e.what();
    }
    EXPECT_THROW(makeParameters(m, {"achilles_cable.preload"}), Error);  // starts at 0: needs bounds
    EXPECT_NO_THROW(makeParameters(m, {"achilles_cable.preload"}, {{"achilles_cable.preload", {0, 200}}}));
}

TEST(ModelFileWriter, ChangesOnlyTheFittedValuesAndTheirSource) {
    const std::string in = std::string(THORLX_SOURCE_DIR) + "/models/thorlx_left.urdf";
    const std::string out = (std::filesystem::temp_directory_path() / "thorlx_writer_test.urdf").string();
    writeModelFileWithUpdates(in, {{"tibia_compliance_spring.K0", {1.25e6, "fitted to heel1 (test)"}},
                                   {"achilles_cable.preload", {42.0, "fitted to achilles1 (test)"}}},
                              out);
    const ModelDescription m = readModelFile(out);
    EXPECT_DOUBLE_EQ(m.parameterByPath("tibia_compliance_spring.K0").value, 1.25e6);
    EXPECT_EQ(m.parameterByPath("tibia_compliance_spring.K0").unit, "N/mm");  // written back in the file's unit
    EXPECT_EQ(m.parameterByPath("tibia_compliance_spring.K0").source, "fitted to heel1 (test)");
    EXPECT_DOUBLE_EQ(m.parameterByPath("achilles_cable.preload").value, 42.0);
    // Every other line is untouched.
    std::ifstream a(in), b(out);
    int differing = 0;
    for (std::string la, lb; std::getline(a, la) && std::getline(b, lb);) differing += la != lb;
    EXPECT_EQ(differing, 2);
}

// A diagnosis's accepted family comes out as a new entry at its fitted value; the
// file's own lines still change only where a value changed.
TEST(ModelFileWriter, AppendsAddedElementsAtTheirFittedValues) {
    const std::string in = std::string(THORLX_SOURCE_DIR) + "/models/thorlx_left.urdf";
    const std::string out = (std::filesystem::temp_directory_path() / "thorlx_writer_added.urdf").string();
    ForceElementDescription fe;
    fe.type = "soft_stop_deviation";
    fe.name = "worn_eversion_stop";
    fe.refs["stop"] = "ankle_eversion_soft_stop";
    for (const char* n : {"free_play", "shift"}) fe.params[n] = Parameter{n, 0, 0, "rad", "rad", "family", 0};
    for (const char* n : {"positive_scale_error", "negative_scale_error"}) fe.params[n] = Parameter{n, 0, 0, "1", "1", "family", 0};
    writeModelFileWithUpdates(in, {{"worn_eversion_stop.free_play", {0.031, "fitted by thorlx-diagnose (test)"}},
                                   {"achilles_cable.preload", {42.0, "fitted (test)"}}},
                              out, {fe});
    const ModelDescription m = readModelFile(out);
    EXPECT_DOUBLE_EQ(m.parameterByPath("worn_eversion_stop.free_play").value, 0.031);
    EXPECT_EQ(m.parameterByPath("worn_eversion_stop.free_play").source, "fitted by thorlx-diagnose (test)");
    EXPECT_EQ(m.findForce("worn_eversion_stop")->refs.at("stop"), "ankle_eversion_soft_stop");
    std::ifstream a(in), b(out);
    int differing = 0, lines_in = 0, lines_out = 0;
    std::vector<std::string> la, lb;
    for (std::string l; std::getline(a, l);) la.push_back(l);
    for (std::string l; std::getline(b, l);) lb.push_back(l);
    lines_in = int(la.size());
    lines_out = int(lb.size());
    EXPECT_EQ(lines_out, lines_in + 6);  // the element: its opening, four parameters, its closing
    for (int i = 0; i + 1 < lines_in; ++i) differing += la[std::size_t(i)] != lb[std::size_t(i)];
    EXPECT_EQ(differing, 1);  // the preload
    EXPECT_NE(lb.back().find("</robot>"), std::string::npos);
    // A name the file already has is refused.
    fe.name = "achilles_cable";
    EXPECT_THROW(writeModelFileWithUpdates(in, {}, out, {fe}), Error);
}

TEST(CrashTestResidual, ATestWithNoChannelInCommonIsAClearError) {
    const std::string src = THORLX_SOURCE_DIR;
    const ModelDescription m = readModelFile(src + "/models/thorlx_left.urdf");
    const ChannelTable table = readChannelTable(src + "/data/channels/thorlx_channels.csv");
    ChannelSet foreign;
    foreign.test_name = "heel1";
    foreign.dt = 1e-4;
    Channel c{"11KNSLLE00THDSXD", "knee slider", "m", "", 60, std::vector<double>(1201, 0.0)};
    for (std::size_t i = 0; i < c.values.size(); ++i) c.values[i] = 1e-3 * std::sin(0.01 * double(i));
    foreign.channels.push_back(c);
    const auto dir = std::filesystem::temp_directory_path() / "thorlx_no_common_channel" / "heel1";
    std::filesystem::remove_all(dir.parent_path());
    io::writeIsoMme(foreign, dir.string(), {});
    try {
        calibrate::CrashTestResidual tr(m, readScenarioFile(src + "/data/scenarios/heel1.json"),
                                   compare::readMeasurementSet(dir.string()), makeParameters(m, {"tibia_compliance_spring.K0"}),
                                   table);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        const std::string w = e.what();
        EXPECT_TRUE(w.find("heel1") != std::string::npos) << w;
        EXPECT_TRUE(w.find("match") != std::string::npos || w.find("in common") != std::string::npos) << w;
    }
    std::filesystem::remove_all(dir.parent_path());
}

// Prepared once, evaluated many: the residual from the kept measured side equals, bit for
// bit, the one a full comparison of both sides gives, at other parameter values and with
// another configuration of the same test (a candidate effect switched on).
TEST(CrashTestResidual, ThePreparedResidualIsExactlyThatOfAFullComparison) {
    const std::string src = THORLX_SOURCE_DIR;
    const ModelDescription m = readModelFile(src + "/models/thorlx_left.urdf");
    const ChannelTable table = readChannelTable(src + "/data/channels/thorlx_channels.csv");
    for (const char* test : {"heel1", "ball3"}) {
        const calibrate::CrashTestResidual tr(m, readScenarioFile(src + "/data/scenarios/" + std::string(test) + ".json"),
                                         compare::readMeasurementSet(src + "/data/measurements/" + test),
                                         makeParameters(m, {"heel_pad.stiffness", "ankle_dorsi_soft_stop.moment_scale"}), table);
        ASSERT_GT(tr.size(), 1000);
        const std::vector<double> at = {1.3 * m.parameterByPath("heel_pad.stiffness").value,
                                        0.8 * m.parameterByPath("ankle_dorsi_soft_stop.moment_scale").value};
        std::vector<double> prepared(tr.size()), full(tr.size());
        ASSERT_TRUE(tr.evaluate(at, prepared.data()));
        ASSERT_TRUE(tr.evaluateByFullComparison(at, full.data()));
        EXPECT_EQ(prepared, full) << test;
        double norm = 0;
        for (double r : prepared) norm += r * r;
        EXPECT_GT(norm, 0) << test;  // not a trivially equal pair of zeros

        Scenario with_friction = tr.scenario();
        with_friction.leg.parameters["ankle_dorsi_friction.coulomb"] = 0.5;
        const auto other = tr.withParameters(makeParameters(m, {"heel_pad.stiffness", "ankle_dorsi_soft_stop.moment_scale"}),
                                             with_friction);
        ASSERT_TRUE(other->evaluate(at, prepared.data()));
        ASSERT_TRUE(other->evaluateByFullComparison(at, full.data()));
        EXPECT_EQ(prepared, full) << test << " with dorsi friction";
    }
}

// The same for a set as labs may hand it over: recorded at 1 kHz (the simulation read at the
// lab's instants) with 20 ms before time zero and an offset the lab's zeroing removes (the
// simulation referenced to rest).
TEST(CrashTestResidual, ThePreparedResidualIsExactlyThatOfAFullComparisonForA1kHzSetWithAPreEvent) {
    const std::string src = THORLX_SOURCE_DIR;
    const ModelDescription m = readModelFile(src + "/models/thorlx_left.urdf");
    const ChannelTable table = readChannelTable(src + "/data/channels/thorlx_channels.csv");
    compare::MeasurementSet ms = compare::readMeasurementSet(src + "/data/measurements/heel1");
    for (compare::MeasuredChannel& mc : ms.channels) {
        std::vector<double> t, x;
        for (int i = -20; i < 0; ++i) {
            t.push_back(mc.time.front() + 1e-3 * i);
            x.push_back(mc.channel.values.front() + 30);
        }
        for (std::size_t i = 0; i < mc.time.size(); i += 10) {
            t.push_back(mc.time[i]);
            x.push_back(mc.channel.values[i] + 30);
        }
        mc.time = t;
        mc.channel.values = x;
    }
    const std::vector<std::string> names = {"heel_pad.stiffness", "ankle_dorsi_soft_stop.moment_scale"};
    const calibrate::CrashTestResidual tr(m, readScenarioFile(src + "/data/scenarios/heel1.json"), ms,
                                          makeParameters(m, names), table);
    bool coarse = false, referenced = false;
    for (const auto& c : tr.baseline().channels) {
        coarse = coarse || (c.lab.n > 0 && c.lab.dt > 9e-4);
        referenced = referenced || c.sim_referenced;
    }
    EXPECT_TRUE(coarse);
    EXPECT_TRUE(referenced);
    const std::vector<double> at = {1.3 * m.parameterByPath("heel_pad.stiffness").value,
                                    0.8 * m.parameterByPath("ankle_dorsi_soft_stop.moment_scale").value};
    std::vector<double> prepared(tr.size()), full(tr.size());
    ASSERT_TRUE(tr.evaluate(at, prepared.data()));
    ASSERT_TRUE(tr.evaluateByFullComparison(at, full.data()));
    EXPECT_EQ(prepared, full);
}

namespace {
// A toy block that records every point it is evaluated at.
class RecordingBlock : public ToyBlock {
public:
    using ToyBlock::ToyBlock;
    bool evaluate(const std::vector<double>& v, double* r) const override {
        std::lock_guard<std::mutex> lock(m_);
        points_.push_back(v);
        return ToyBlock::evaluate(v, r);
    }
    std::vector<std::vector<double>> points() const { return points_; }

private:
    mutable std::mutex m_;
    mutable std::vector<std::vector<double>> points_;
};
}  // namespace

// Forward differences in the iterations reach the optimum central ones reach, with
// fewer simulations, and the final Jacobian (the standard errors) is central either
// way. With bounds, Ceres asks for the points of a Jacobian twice (its projected search
// accepts a point, then the minimizer differentiates there again): the calibrator
// answers the repeats from what it computed, so no point is simulated twice within the
// span of two Jacobians.
TEST(Calibrator, ForwardIterationsReachTheCentralOptimumSimulatingNoPointTwice) {
    auto model = [](const std::vector<double>& v, double t) { return v[0] * std::exp(-v[1] * t) + 0.1 * v[1]; };
    CalibrationResult res[2];
    std::size_t points[2];
    for (int k = 0; k < 2; ++k) {
        RecordingBlock block(model, {2.0, 0.8}, 0.02);
        CalibrationOptions o;
        o.iteration_differences = k == 0 ? Differences::kForward : Differences::kCentral;
        res[k] = fitParameters({{"a", 1.0, 0.5, 3.0, 1.0, "1"}, {"b", 0.5, 0.1, 2.0, 0.5, "1"}}, {&block}, o);
        ASSERT_TRUE(res[k].covariance_ok) << res[k].termination;
        const auto seen = block.points();
        points[k] = seen.size();
        EXPECT_EQ(long(points[k]), res[k].evaluations);
        const std::size_t window = 2 * (2 + 1);
        for (std::size_t i = 0; i < seen.size(); ++i)
            for (std::size_t j = i + 1; j < std::min(seen.size(), i + window); ++j)
                EXPECT_NE(seen[i], seen[j]) << "simulated twice: evaluations " << i << " and " << j;
    }
    for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(res[0].params[i].value, res[1].params[i].value, 1e-5 * res[1].params[i].value);
        EXPECT_NEAR(res[0].params[i].stderr_si, res[1].params[i].stderr_si, 1e-3 * res[1].params[i].stderr_si);
    }
    EXPECT_NEAR(res[0].params[0].value, 2.0, 0.05);
    EXPECT_NEAR(res[0].cost_after, res[1].cost_after, 1e-8 * res[1].cost_after);
    EXPECT_LT(points[0], points[1]);
}

TEST(Calibrator, LossNamesAreParsedOnceAndAMisspeltOneIsAClearError) {
    EXPECT_EQ(parseLoss("none"), Loss::kNone);
    EXPECT_EQ(parseLoss("huber"), Loss::kHuber);
    EXPECT_EQ(parseLoss("cauchy"), Loss::kCauchy);
    try {
        parseLoss("hubber");
        FAIL() << "expected an error";
    } catch (const Error& e) {
        const std::string w = e.what();
        EXPECT_NE(w.find("'hubber'"), std::string::npos) << w;
        EXPECT_NE(w.find("huber"), std::string::npos) << w;
    }
}

// Options Ceres would abort the process on (issue 13) are refused by name first.
TEST(Calibrator, OptionsCeresWouldAbortOnAreRefusedByName) {
    ToyBlock block([](const std::vector<double>& v, double t) { return v[0] * t; }, {2.0}, 0.05);
    auto errorOf = [&](CalibrationOptions o, std::vector<CalibrationParameter> p = {}) {
        if (p.empty()) p = {param("a", 1.5)};
        try {
            fitParameters(p, {&block}, o);
        } catch (const thorlx::Error& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    CalibrationOptions o;
    o.threads = 0;
    EXPECT_NE(errorOf(o).find("threads must lie in [1, 256], got 0"), std::string::npos) << errorOf(o);
    o.threads = -4;
    EXPECT_NE(errorOf(o).find("got -4"), std::string::npos);
    o = {};
    o.loss_scale = std::nan("");
    EXPECT_NE(errorOf(o).find("loss_scale"), std::string::npos);
    o = {};
    o.relative_step = 0;
    EXPECT_NE(errorOf(o).find("relative_step"), std::string::npos);
    CalibrationParameter p = param("a", 1.5);
    p.scale = 0;
    EXPECT_NE(errorOf({}, {p}).find("parameter 'a'"), std::string::npos);
}
