// The FMU's binary as an FMI importer sees it: thorlx_leg.so loaded with dlopen from the
// unpacked FMU (build/.../fmu/thorlx_leg), driven through the fmi2* functions only.
// Misuse must give fmi2Error and a message through the logger, never a crash.

#include <dlfcn.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fmi2/fmi2FunctionTypes.h"
#include "thorlx/leg.h"
#include "thorlx/model_description.h"

namespace {

struct Fmi2 {
    void* lib = nullptr;
    fmi2GetVersionTYPE* getVersion = nullptr;
    fmi2GetTypesPlatformTYPE* getTypesPlatform = nullptr;
    fmi2SetDebugLoggingTYPE* setDebugLogging = nullptr;
    fmi2InstantiateTYPE* instantiate = nullptr;
    fmi2FreeInstanceTYPE* freeInstance = nullptr;
    fmi2SetupExperimentTYPE* setupExperiment = nullptr;
    fmi2EnterInitializationModeTYPE* enterInit = nullptr;
    fmi2ExitInitializationModeTYPE* exitInit = nullptr;
    fmi2TerminateTYPE* terminate = nullptr;
    fmi2ResetTYPE* reset = nullptr;
    fmi2GetRealTYPE* getReal = nullptr;
    fmi2SetRealTYPE* setReal = nullptr;
    fmi2GetIntegerTYPE* getInteger = nullptr;
    fmi2SetBooleanTYPE* setBoolean = nullptr;
    fmi2GetStringTYPE* getString = nullptr;
    fmi2SetStringTYPE* setString = nullptr;
    fmi2DoStepTYPE* doStep = nullptr;
    fmi2CancelStepTYPE* cancelStep = nullptr;
    fmi2GetFMUstateTYPE* getFMUstate = nullptr;
    fmi2GetDirectionalDerivativeTYPE* getDirectionalDerivative = nullptr;
    fmi2GetRealStatusTYPE* getRealStatus = nullptr;
    fmi2GetBooleanStatusTYPE* getBooleanStatus = nullptr;
    fmi2GetStatusTYPE* getStatus = nullptr;
};

template <class F>
void load(void* lib, F*& f, const char* name) {
    f = reinterpret_cast<F*>(dlsym(lib, name));
    ASSERT_NE(f, nullptr) << name << " is not exported: " << dlerror();
}

std::string fmuDir() { return THORLX_FMU_DIR; }

// The guid attribute of the FMU's modelDescription.xml.
std::string guidOfModelDescription() {
    std::ifstream in(fmuDir() + "/modelDescription.xml");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string xml = ss.str();
    const std::size_t a = xml.find("guid=\"");
    if (a == std::string::npos) return "";
    return xml.substr(a + 6, xml.find('"', a + 6) - a - 6);
}

// The value reference of a variable in modelDescription.xml (by name).
unsigned valueReference(const std::string& name) {
    std::ifstream in(fmuDir() + "/modelDescription.xml");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string xml = ss.str();
    const std::size_t a = xml.find("name=\"" + name + "\"");
    if (a == std::string::npos) {
        ADD_FAILURE() << "no variable " << name;
        return 0;
    }
    const std::size_t v = xml.find("valueReference=\"", a);
    return unsigned(std::stoul(xml.substr(v + 16)));
}

struct Log {
    std::vector<std::string> messages;
    std::string all() const {
        std::string s;
        for (const auto& m : messages) s += m + "\n";
        return s;
    }
};

void logger(fmi2ComponentEnvironment env, fmi2String, fmi2Status status, fmi2String category, fmi2String message, ...) {
    char text[4096];
    va_list args;
    va_start(args, message);
    std::vsnprintf(text, sizeof text, message, args);
    va_end(args);
    static_cast<Log*>(env)->messages.push_back(std::string(category) + " [" + std::to_string(int(status)) + "] " + text);
}

class FmuApi : public ::testing::Test {
protected:
    void SetUp() override {
        const std::string so = fmuDir() + "/binaries/linux64/thorlx_leg.so";
        api.lib = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
        ASSERT_NE(api.lib, nullptr) << "dlopen(" << so << "): " << dlerror();
        load(api.lib, api.getVersion, "fmi2GetVersion");
        load(api.lib, api.getTypesPlatform, "fmi2GetTypesPlatform");
        load(api.lib, api.setDebugLogging, "fmi2SetDebugLogging");
        load(api.lib, api.instantiate, "fmi2Instantiate");
        load(api.lib, api.freeInstance, "fmi2FreeInstance");
        load(api.lib, api.setupExperiment, "fmi2SetupExperiment");
        load(api.lib, api.enterInit, "fmi2EnterInitializationMode");
        load(api.lib, api.exitInit, "fmi2ExitInitializationMode");
        load(api.lib, api.terminate, "fmi2Terminate");
        load(api.lib, api.reset, "fmi2Reset");
        load(api.lib, api.getReal, "fmi2GetReal");
        load(api.lib, api.setReal, "fmi2SetReal");
        load(api.lib, api.getInteger, "fmi2GetInteger");
        load(api.lib, api.setBoolean, "fmi2SetBoolean");
        load(api.lib, api.getString, "fmi2GetString");
        load(api.lib, api.setString, "fmi2SetString");
        load(api.lib, api.doStep, "fmi2DoStep");
        load(api.lib, api.cancelStep, "fmi2CancelStep");
        load(api.lib, api.getFMUstate, "fmi2GetFMUstate");
        load(api.lib, api.getDirectionalDerivative, "fmi2GetDirectionalDerivative");
        load(api.lib, api.getRealStatus, "fmi2GetRealStatus");
        load(api.lib, api.getBooleanStatus, "fmi2GetBooleanStatus");
        load(api.lib, api.getStatus, "fmi2GetStatus");
        callbacks.logger = logger;
        callbacks.componentEnvironment = &log;
        guid = guidOfModelDescription();
        resources = "file://" + fmuDir() + "/resources";
    }
    void TearDown() override {
        if (api.lib) dlclose(api.lib);
    }
    fmi2Component make(fmi2Boolean logging = fmi2False) {
        return api.instantiate("leg", fmi2CoSimulation, guid.c_str(), resources.c_str(), &callbacks, fmi2False, logging);
    }
    Fmi2 api;
    Log log;
    fmi2CallbackFunctions callbacks{};
    std::string guid, resources;
};

TEST_F(FmuApi, VersionPlatformAndOnlyFmi2SymbolsExported) {
    EXPECT_STREQ(api.getVersion(), "2.0");
    EXPECT_STREQ(api.getTypesPlatform(), "default");
    // LegInstance and the component stay inside (version script).
    EXPECT_EQ(dlsym(api.lib, "_ZN6thorlx3fmu4guidB5cxx11Ev"), nullptr);
    EXPECT_EQ(dlsym(api.lib, "thorlx_create_leg"), nullptr);
}

TEST_F(FmuApi, InstantiateRefusesAWrongGuidTypeOrResources) {
    EXPECT_FALSE(guid.empty());
    EXPECT_EQ(api.instantiate("leg", fmi2CoSimulation, "{not-the-guid}", resources.c_str(), &callbacks, fmi2False,
                              fmi2False),
              nullptr);
    EXPECT_NE(log.all().find("{not-the-guid}"), std::string::npos) << log.all();
    EXPECT_NE(log.all().find(guid), std::string::npos) << log.all();
    EXPECT_EQ(api.instantiate("leg", fmi2ModelExchange, guid.c_str(), resources.c_str(), &callbacks, fmi2False, fmi2False),
              nullptr);
    EXPECT_NE(log.all().find("co-simulation"), std::string::npos) << log.all();
    EXPECT_EQ(api.instantiate("leg", fmi2CoSimulation, guid.c_str(), "file:///nonexistent/resources", &callbacks,
                              fmi2False, fmi2False),
              nullptr);
    EXPECT_NE(log.all().find("/nonexistent/resources"), std::string::npos) << log.all();
    EXPECT_EQ(api.instantiate("leg", fmi2CoSimulation, guid.c_str(), nullptr, &callbacks, fmi2False, fmi2False), nullptr);
    EXPECT_EQ(api.instantiate(nullptr, fmi2CoSimulation, guid.c_str(), resources.c_str(), nullptr, fmi2False, fmi2False),
              nullptr);
    // The correct one works, with a plain path as well as a file URI.
    fmi2Component c = api.instantiate("leg", fmi2CoSimulation, guid.c_str(), (fmuDir() + "/resources/").c_str(),
                                      &callbacks, fmi2False, fmi2False);
    EXPECT_NE(c, nullptr) << log.all();
    api.freeInstance(c);
}

TEST_F(FmuApi, ANullComponentIsAnErrorEverywhere) {
    const fmi2ValueReference vr = 0;
    double x = 0;
    fmi2String s = nullptr;
    fmi2Integer i = 0;
    fmi2Boolean b = fmi2False;
    EXPECT_EQ(api.setDebugLogging(nullptr, fmi2True, 0, nullptr), fmi2Error);
    EXPECT_EQ(api.setupExperiment(nullptr, fmi2False, 0, 0, fmi2False, 0), fmi2Error);
    EXPECT_EQ(api.enterInit(nullptr), fmi2Error);
    EXPECT_EQ(api.exitInit(nullptr), fmi2Error);
    EXPECT_EQ(api.doStep(nullptr, 0, 1e-4, fmi2True), fmi2Error);
    EXPECT_EQ(api.getReal(nullptr, &vr, 1, &x), fmi2Error);
    EXPECT_EQ(api.setReal(nullptr, &vr, 1, &x), fmi2Error);
    EXPECT_EQ(api.getString(nullptr, &vr, 1, &s), fmi2Error);
    EXPECT_EQ(api.getInteger(nullptr, &vr, 1, &i), fmi2Error);
    EXPECT_EQ(api.setBoolean(nullptr, &vr, 1, &b), fmi2Error);
    EXPECT_EQ(api.terminate(nullptr), fmi2Error);
    EXPECT_EQ(api.reset(nullptr), fmi2Error);
    EXPECT_EQ(api.cancelStep(nullptr), fmi2Error);
    EXPECT_EQ(api.getRealStatus(nullptr, fmi2LastSuccessfulTime, &x), fmi2Error);
    api.freeInstance(nullptr);  // ignored
}

TEST_F(FmuApi, CallsOutOfOrderAndBadValuesAreErrorsWithMessages) {
    fmi2Component c = make();
    ASSERT_NE(c, nullptr) << log.all();
    const fmi2ValueReference out = valueReference("lower_load_cell.Fz");
    const fmi2ValueReference step_vr = valueReference("leg_step");
    double x = 0;
    EXPECT_EQ(api.doStep(c, 0, 1e-4, fmi2True), fmi2Error);
    EXPECT_NE(log.all().find("fmi2DoStep"), std::string::npos) << log.all();
    EXPECT_EQ(api.exitInit(c), fmi2Error);
    EXPECT_EQ(api.getReal(c, &out, 1, &x), fmi2Error);  // no outputs before initialization
    EXPECT_NE(log.all().find("lower_load_cell.Fz"), std::string::npos) << log.all();
    const fmi2ValueReference unknown = 100000;
    EXPECT_EQ(api.getReal(c, &unknown, 1, &x), fmi2Error);
    EXPECT_NE(log.all().find("100000"), std::string::npos) << log.all();
    EXPECT_EQ(api.getReal(c, &out, 1, nullptr), fmi2Error);
    const double nan = std::nan("");
    EXPECT_EQ(api.setReal(c, &step_vr, 1, &nan), fmi2Error);
    EXPECT_EQ(api.setReal(c, &out, 1, &x), fmi2Error);  // an output
    fmi2Integer i = 0;
    EXPECT_EQ(api.getInteger(c, &unknown, 1, &i), fmi2Error);
    EXPECT_EQ(api.getInteger(c, &unknown, 0, &i), fmi2OK);  // nothing asked
    fmi2FMUstate state = nullptr;
    EXPECT_EQ(api.getFMUstate(c, &state), fmi2Error);
    EXPECT_NE(log.all().find("canGetAndSetFMUstate"), std::string::npos) << log.all();
    EXPECT_EQ(api.getDirectionalDerivative(c, nullptr, 0, nullptr, 0, nullptr, nullptr), fmi2Error);
    const char* bogus = "logEverything";
    EXPECT_EQ(api.setDebugLogging(c, fmi2True, 1, &bogus), fmi2Error);

    // After all that the instance still initializes and steps.
    EXPECT_EQ(api.setupExperiment(c, fmi2False, 0, 0, fmi2True, 1e-3), fmi2OK) << log.all();
    EXPECT_EQ(api.enterInit(c), fmi2OK) << log.all();
    EXPECT_EQ(api.exitInit(c), fmi2OK) << log.all();
    EXPECT_EQ(api.setReal(c, &step_vr, 1, &x), fmi2Error);  // fixed parameter in step mode
    EXPECT_NE(log.all().find("fixed parameter"), std::string::npos) << log.all();
    EXPECT_EQ(api.doStep(c, 0.5, 1e-4, fmi2True), fmi2Error);  // not the FMU's time
    EXPECT_EQ(api.doStep(c, 0, -1e-4, fmi2True), fmi2Error);
    EXPECT_EQ(api.doStep(c, 0, 2e-3, fmi2True), fmi2Error);  // past stopTime
    EXPECT_EQ(api.doStep(c, 0, 1e-4, fmi2True), fmi2OK) << log.all();
    double t = 0;
    EXPECT_EQ(api.getRealStatus(c, fmi2LastSuccessfulTime, &t), fmi2OK);
    EXPECT_DOUBLE_EQ(t, 1e-4);
    fmi2Boolean terminated = fmi2True;
    EXPECT_EQ(api.getBooleanStatus(c, fmi2Terminated, &terminated), fmi2OK);
    EXPECT_EQ(terminated, fmi2False);
    fmi2Status st;
    EXPECT_EQ(api.getStatus(c, fmi2DoStepStatus, &st), fmi2Error);
    EXPECT_EQ(api.terminate(c), fmi2OK);
    EXPECT_EQ(api.doStep(c, 1e-4, 1e-4, fmi2True), fmi2Error);  // after terminate
    api.freeInstance(c);
}

TEST_F(FmuApi, AMissingModelFileIsAnErrorNamingTheFile) {
    fmi2Component c = make();
    ASSERT_NE(c, nullptr) << log.all();
    const fmi2ValueReference model_vr = valueReference("model_file");
    const char* missing = "/nonexistent/dir/no_such_leg.urdf";
    EXPECT_EQ(api.setString(c, &model_vr, 1, &missing), fmi2OK);
    EXPECT_EQ(api.setupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
    EXPECT_EQ(api.enterInit(c), fmi2OK);
    EXPECT_EQ(api.exitInit(c), fmi2Error);
    EXPECT_NE(log.all().find("/nonexistent/dir/no_such_leg.urdf"), std::string::npos) << log.all();
    EXPECT_EQ(api.doStep(c, 0, 1e-4, fmi2True), fmi2Error);
    // A relative name is taken in resources/: the right leg is there.
    const char* right = "thorlx_right.urdf";
    EXPECT_EQ(api.setString(c, &model_vr, 1, &right), fmi2OK) << log.all();
    EXPECT_EQ(api.exitInit(c), fmi2OK) << log.all();
    fmi2String back = nullptr;
    EXPECT_EQ(api.getString(c, &model_vr, 1, &back), fmi2OK);
    EXPECT_STREQ(back, "thorlx_right.urdf");
    api.freeInstance(c);
}

TEST_F(FmuApi, AnUnknownSolverOrSiteNamesTheChoices) {
    fmi2Component c = make();
    ASSERT_NE(c, nullptr);
    const fmi2ValueReference solver_vr = valueReference("solver"), site_vr = valueReference("foot_load_site");
    const char* bad = "runge-kutta-99";
    EXPECT_EQ(api.setString(c, &solver_vr, 1, &bad), fmi2OK);
    EXPECT_EQ(api.enterInit(c), fmi2OK);
    EXPECT_EQ(api.exitInit(c), fmi2Error);
    EXPECT_NE(log.all().find("runge-kutta-99"), std::string::npos) << log.all();
    EXPECT_NE(log.all().find("rk3"), std::string::npos) << log.all();
    EXPECT_EQ(api.reset(c), fmi2OK);  // back to the start values
    const char* nowhere = "nowhere";
    EXPECT_EQ(api.setString(c, &site_vr, 1, &nowhere), fmi2OK);
    EXPECT_EQ(api.enterInit(c), fmi2OK);
    log.messages.clear();
    EXPECT_EQ(api.exitInit(c), fmi2Error);
    EXPECT_NE(log.all().find("nowhere"), std::string::npos) << log.all();
    EXPECT_NE(log.all().find("ball_of_foot"), std::string::npos) << log.all();
    api.freeInstance(c);
}

// The leg hanging from a fixed knee in gravity: the knee carries its weight once the
// motion has died down, and every output stays finite. Reset starts it over identically.
TEST_F(FmuApi, AHangingLegPutsItsWeightOnTheKneeAndResetRepeatsTheRun) {
    fmi2Component c = make();
    ASSERT_NE(c, nullptr);
    const fmi2ValueReference g_vr = valueReference("gravity_z");
    const fmi2ValueReference fz_vr = valueReference("knee_wrench.Fz");
    const double g = 9.80665;
    std::vector<double> finals;
    for (int run = 0; run < 2; ++run) {
        ASSERT_EQ(api.setReal(c, &g_vr, 1, &g), fmi2OK) << log.all();
        ASSERT_EQ(api.setupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
        ASSERT_EQ(api.enterInit(c), fmi2OK);
        ASSERT_EQ(api.exitInit(c), fmi2OK) << log.all();
        const double h = 1e-3;
        for (int k = 0; k < 300; ++k) ASSERT_EQ(api.doStep(c, k * h, h, fmi2True), fmi2OK) << log.all();
        double fz = 0;
        ASSERT_EQ(api.getReal(c, &fz_vr, 1, &fz), fmi2OK);
        finals.push_back(fz);
        // Every Real of the table reads finite.
        for (fmi2ValueReference vr = 0; vr < 200; ++vr) {
            double x = 0;
            if (api.getReal(c, &vr, 1, &x) != fmi2OK) break;
            EXPECT_TRUE(std::isfinite(x)) << "value reference " << vr;
        }
        ASSERT_EQ(api.terminate(c), fmi2OK);
        ASSERT_EQ(api.reset(c), fmi2OK);
    }
    // The leg's weight (its mass from libthorlx directly), to within what motion is left after 0.3 s (measured: 1e-7 of it).
    thorlx::LegConfiguration config;
    config.host_knee_mount = true;
    const double weight =
        thorlx::Leg(thorlx::readModelFile(fmuDir() + "/resources/thorlx_left.urdf"), config).calcLegMass() * g;
    std::printf("knee Fz after 0.3 s hanging: %.6f N; the leg's weight %.6f N\n", finals[0], weight);
    EXPECT_NEAR(finals[0], weight, 1e-4 * weight);
    EXPECT_EQ(finals[0], finals[1]);
    api.freeInstance(c);
}

// The leg's own clock starts at fmi2SetupExperiment's startTime: a run from t = 5 s is the
// run from 0 shifted (the same inputs), up to the rounding of the shifted times.
TEST_F(FmuApi, AStartTimeShiftsTheRunAndNothingElse) {
    const fmi2ValueReference x_in = valueReference("knee.x"), vx = valueReference("knee.vx");
    const fmi2ValueReference fz_in = valueReference("foot_load.Fz");
    const fmi2ValueReference fz = valueReference("lower_load_cell.Fz");
    std::vector<std::vector<double>> runs;
    for (double t0 : {0.0, 5.0}) {
        fmi2Component c = make();
        ASSERT_NE(c, nullptr);
        ASSERT_EQ(api.setupExperiment(c, fmi2False, 0, t0, fmi2False, 0), fmi2OK);
        ASSERT_EQ(api.enterInit(c), fmi2OK);
        const double v = 2.0;
        ASSERT_EQ(api.setReal(c, &vx, 1, &v), fmi2OK);
        ASSERT_EQ(api.exitInit(c), fmi2OK) << log.all();
        std::vector<double> out;
        const double h = 1e-4;
        for (int k = 0; k < 100; ++k) {
            const double push = k >= 20 ? -1000.0 : 0.0, x = v * k * h;  // the knee at 2 m/s, in the leg's time
            ASSERT_EQ(api.setReal(c, &fz_in, 1, &push), fmi2OK);
            ASSERT_EQ(api.setReal(c, &x_in, 1, &x), fmi2OK);
            ASSERT_EQ(api.doStep(c, t0 + k * h, h, fmi2True), fmi2OK) << log.all();
            double f = 0;
            ASSERT_EQ(api.getReal(c, &fz, 1, &f), fmi2OK);
            out.push_back(f);
        }
        runs.push_back(out);
        api.freeInstance(c);
    }
    double peak = 0, worst = 0;
    for (std::size_t i = 0; i < runs[0].size(); ++i) {
        peak = std::max(peak, std::abs(runs[0][i]));
        worst = std::max(worst, std::abs(runs[0][i] - runs[1][i]));
    }
    std::printf("lower Fz peak %.3f N; run from 5 s vs from 0: largest difference %.3g N\n", peak, worst);
    EXPECT_GT(peak, 100.0);  // the push loads the tibia
    EXPECT_LE(worst, 1e-9 * peak) << "peak " << peak << " N";
}

}  // namespace
