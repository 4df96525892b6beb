// Misuse through the C ABI returns a status and a message, and never crashes:
// NULL handles and arguments, calls out of order, NaN input, a wrong ABI
// version, unknown names, an unknown integrator, a failing integration.

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "embed_test_support.h"

using namespace thorlx::test;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A leg created (and optionally initialized) from the bundled model.
thorlx_leg* makeLeg(bool init, bool host_mount = true) {
    thorlx_leg* leg = nullptr;
    if (thorlx_create_leg(THORLX_PLUGIN_ABI_VERSION, nullptr, &leg) != THORLX_OK) return nullptr;
    if (host_mount) thorlx_set_knee_mount(leg, THORLX_KNEE_HOST);
    thorlx_set_solver(leg, "rk3", 1e-5, 1e-5, 0);
    if (init && thorlx_init_leg(leg) != THORLX_OK) {
        thorlx_destroy_leg(leg);
        return nullptr;
    }
    return leg;
}

// Expects a call to fail with a code and a message mentioning the C function and `part`.
#define EXPECT_FAILS(leg, call, code, part)                                                 \
    do {                                                                                    \
        const int rc_ = (call);                                                             \
        EXPECT_EQ(rc_, code) << #call << " returned " << thorlx_get_status_name(rc_);      \
        const std::string msg_ = (leg) ? errorOf(leg) : globalError();                      \
        EXPECT_TRUE(contains(msg_, part)) << #call << ": message '" << msg_ << "' lacks '" << (part) << "'"; \
    } while (0)

}  // namespace

TEST(CAbiPluginMisuse, VersionAndStatusNames) {
    EXPECT_EQ(thorlx_get_abi_version(), THORLX_PLUGIN_ABI_VERSION);
    EXPECT_STRNE(thorlx_get_version(), "");
    EXPECT_STREQ(thorlx_get_status_name(THORLX_ERR_ORDER), "THORLX_ERR_ORDER");
    EXPECT_STREQ(thorlx_get_status_name(12345), "(not a thorlx status)");
}

TEST(CAbiPluginMisuse, WrongAbiVersionIsRefusedWithBothVersions) {
    thorlx_leg* leg = reinterpret_cast<thorlx_leg*>(0x1);  // must come back NULL
    EXPECT_EQ(thorlx_create_leg(THORLX_PLUGIN_ABI_VERSION + 1, nullptr, &leg), THORLX_ERR_ABI_VERSION);
    EXPECT_EQ(leg, nullptr);
    const std::string m = globalError();
    EXPECT_TRUE(contains(m, "thorlx_create_leg")) << m;
    EXPECT_TRUE(contains(m, "version " + std::to_string(THORLX_PLUGIN_ABI_VERSION + 1))) << m;
    EXPECT_TRUE(contains(m, "version " + std::to_string(THORLX_PLUGIN_ABI_VERSION))) << m;
    EXPECT_EQ(thorlx_create_leg_from_scenario(0, "x.json", &leg), THORLX_ERR_ABI_VERSION);
    EXPECT_EQ(leg, nullptr);
}

TEST(CAbiPluginMisuse, CreationFailuresGoToTheGlobalMessage) {
    thorlx_leg* leg = nullptr;
    EXPECT_FAILS(nullptr, thorlx_create_leg(THORLX_PLUGIN_ABI_VERSION, nullptr, nullptr), THORLX_ERR_NULL_ARGUMENT, "NULL");
    EXPECT_FAILS(nullptr, thorlx_create_leg(THORLX_PLUGIN_ABI_VERSION, "/no/such/model.urdf", &leg), THORLX_ERR_MODEL,
                 "/no/such/model.urdf");
    EXPECT_EQ(leg, nullptr);
    EXPECT_FAILS(nullptr, thorlx_create_leg(THORLX_PLUGIN_ABI_VERSION, "", &leg), THORLX_ERR_INVALID_ARGUMENT, "empty");
    EXPECT_FAILS(nullptr, thorlx_create_leg_from_scenario(THORLX_PLUGIN_ABI_VERSION, nullptr, &leg), THORLX_ERR_NULL_ARGUMENT,
                 "scenario_file");
    EXPECT_FAILS(nullptr, thorlx_create_leg_from_scenario(THORLX_PLUGIN_ABI_VERSION, "/no/such.json", &leg),
                 THORLX_ERR_MODEL, "/no/such.json");
    char small[8];
    EXPECT_EQ(thorlx_get_global_error(small, sizeof small), THORLX_ERR_BUFFER_TOO_SMALL);
    EXPECT_EQ(std::strlen(small), 7u);
    EXPECT_EQ(thorlx_get_global_error(nullptr, 10), THORLX_ERR_NULL_ARGUMENT);
    EXPECT_EQ(thorlx_get_global_error(small, 0), THORLX_ERR_NULL_ARGUMENT);
}

TEST(CAbiPluginMisuse, NullHandleEverywhere) {
    double v[9] = {0};
    int i = 0;
    long n = 0;
    char buf[64];
    struct Case { const char* name; int rc; };
    const std::vector<Case> cases = {
        {"thorlx_set_solver", thorlx_set_solver(nullptr, "rk3", 1e-5, 0, 0)},
        {"thorlx_set_leg_step", thorlx_set_leg_step(nullptr, 0)},
        {"thorlx_set_output_rate", thorlx_set_output_rate(nullptr, 1000)},
        {"thorlx_set_knee_mount", thorlx_set_knee_mount(nullptr, THORLX_KNEE_HOST)},
        {"thorlx_set_model_option", thorlx_set_model_option(nullptr, "tibia_skin", 1)},
        {"thorlx_set_joint", thorlx_set_joint(nullptr, "ankle_dorsi", 0, 0)},
        {"thorlx_set_parameter", thorlx_set_parameter(nullptr, "x.y", 0)},
        {"thorlx_set_gravity", thorlx_set_gravity(nullptr, v)},
        {"thorlx_init_leg", thorlx_init_leg(nullptr)},
        {"thorlx_get_link_count", thorlx_get_link_count(nullptr, &i)},
        {"thorlx_get_link_name", thorlx_get_link_name(nullptr, 0, buf, sizeof buf)},
        {"thorlx_find_link", thorlx_find_link(nullptr, "foot", &i)},
        {"thorlx_find_site", thorlx_find_site(nullptr, "ball_of_foot", &i, v)},
        {"thorlx_find_quantity", thorlx_find_quantity(nullptr, "energy.kinetic", &i)},
        {"thorlx_set_knee_motion", thorlx_set_knee_motion(nullptr, 0, v, nullptr, v, nullptr)},
        {"thorlx_set_link_load", thorlx_set_link_load(nullptr, 0, v, v, nullptr)},
        {"thorlx_clear_loads", thorlx_clear_loads(nullptr)},
        {"thorlx_advance", thorlx_advance(nullptr, 1e-5)},
        {"thorlx_get_state_size", thorlx_get_state_size(nullptr, &i)},
        {"thorlx_get_state", thorlx_get_state(nullptr, v, v, 1)},
        {"thorlx_set_state", thorlx_set_state(nullptr, 0, v, 1)},
        {"thorlx_calc_state_derivative", thorlx_calc_state_derivative(nullptr, v, 1)},
        {"thorlx_get_time", thorlx_get_time(nullptr, v)},
        {"thorlx_get_knee_wrench", thorlx_get_knee_wrench(nullptr, v, v)},
        {"thorlx_get_link_pose", thorlx_get_link_pose(nullptr, 0, v, v)},
        {"thorlx_get_link_velocity", thorlx_get_link_velocity(nullptr, 0, v, v)},
        {"thorlx_get_point_kinematics", thorlx_get_point_kinematics(nullptr, 0, v, v, v)},
        {"thorlx_get_energies", thorlx_get_energies(nullptr, v)},
        {"thorlx_get_quantity", thorlx_get_quantity(nullptr, 0, v)},
        {"thorlx_get_channel_count", thorlx_get_channel_count(nullptr, &i)},
        {"thorlx_get_channel_text", thorlx_get_channel_text(nullptr, 0, 0, buf, sizeof buf)},
        {"thorlx_get_channel_values", thorlx_get_channel_values(nullptr, v, 1)},
        {"thorlx_get_sample_count", thorlx_get_sample_count(nullptr, &n, v)},
        {"thorlx_get_samples", thorlx_get_samples(nullptr, 0, 1, v, 1)},
        {"thorlx_get_error", thorlx_get_error(nullptr, buf, sizeof buf)},
    };
    for (const Case& c : cases) EXPECT_EQ(c.rc, THORLX_ERR_NULL_HANDLE) << c.name;
    // The message names the last function that got a NULL handle.
    EXPECT_TRUE(contains(globalError(), "thorlx_get_error: the leg handle is NULL")) << globalError();
    thorlx_set_solver(nullptr, "rk3", 1e-5, 0, 0);
    EXPECT_TRUE(contains(globalError(), "thorlx_set_solver")) << globalError();
    thorlx_destroy_leg(nullptr);  // ignored
}

TEST(CAbiPluginMisuse, CallsOutOfOrder) {
    thorlx_leg* leg = makeLeg(false);
    ASSERT_NE(leg, nullptr);
    double v[3] = {0, 0, 0}, t = 0;
    int i = 0;
    // Before init: no stepping, no inputs, no outputs.
    EXPECT_FAILS(leg, thorlx_advance(leg, 1e-5), THORLX_ERR_ORDER, "thorlx_init_leg");
    EXPECT_FAILS(leg, thorlx_get_time(leg, &t), THORLX_ERR_ORDER, "thorlx_init_leg");
    EXPECT_FAILS(leg, thorlx_set_knee_motion(leg, 0, v, nullptr, v, nullptr), THORLX_ERR_ORDER, "thorlx_init_leg");
    EXPECT_FAILS(leg, thorlx_find_link(leg, "foot", &i), THORLX_ERR_ORDER, "thorlx_init_leg");
    EXPECT_FAILS(leg, thorlx_get_state_size(leg, &i), THORLX_ERR_ORDER, "thorlx_init_leg");
    ASSERT_EQ(thorlx_init_leg(leg), THORLX_OK) << errorOf(leg);
    // After init: no configuration, no second init.
    EXPECT_FAILS(leg, thorlx_set_solver(leg, "rk3", 1e-5, 0, 0), THORLX_ERR_ORDER, "before thorlx_init_leg");
    EXPECT_FAILS(leg, thorlx_set_knee_mount(leg, THORLX_KNEE_FIXED), THORLX_ERR_ORDER, "initialized already");
    EXPECT_FAILS(leg, thorlx_init_leg(leg), THORLX_ERR_ORDER, "initialized already");
    // Modes do not mix: co-simulation first, then derivative mode is refused ...
    ASSERT_EQ(thorlx_advance(leg, 1e-5), THORLX_OK) << errorOf(leg);
    int n = 0;
    ASSERT_EQ(thorlx_get_state_size(leg, &n), THORLX_OK);
    std::vector<double> y(n);
    ASSERT_EQ(thorlx_get_state(leg, &t, y.data(), n), THORLX_OK);
    EXPECT_FAILS(leg, thorlx_set_state(leg, t, y.data(), n), THORLX_ERR_ORDER, "co-simulation mode");
    EXPECT_FAILS(leg, thorlx_calc_state_derivative(leg, y.data(), n), THORLX_ERR_ORDER, "co-simulation mode");
    // ... time never goes back ...
    EXPECT_FAILS(leg, thorlx_advance(leg, 0.5e-5), THORLX_ERR_INVALID_ARGUMENT, "before the leg's time");
    // ... and the leg still works after all this.
    EXPECT_EQ(thorlx_advance(leg, 2e-5), THORLX_OK) << errorOf(leg);
    thorlx_destroy_leg(leg);

    // Derivative mode first, then advancing is refused.
    leg = makeLeg(true);
    ASSERT_NE(leg, nullptr);
    ASSERT_EQ(thorlx_get_state_size(leg, &n), THORLX_OK);
    y.resize(n);
    ASSERT_EQ(thorlx_get_state(leg, &t, y.data(), n), THORLX_OK);
    ASSERT_EQ(thorlx_set_state(leg, 0, y.data(), n), THORLX_OK) << errorOf(leg);
    EXPECT_FAILS(leg, thorlx_advance(leg, 1e-5), THORLX_ERR_ORDER, "derivative mode");
    EXPECT_FAILS(leg, thorlx_set_state(leg, 0, y.data(), n - 1), THORLX_ERR_INVALID_ARGUMENT, "state size");
    thorlx_destroy_leg(leg);

    // Knee motion without the host's mount.
    leg = makeLeg(true, false);
    ASSERT_NE(leg, nullptr);
    EXPECT_FAILS(leg, thorlx_set_knee_motion(leg, 1e-5, v, nullptr, v, nullptr), THORLX_ERR_ORDER, "THORLX_KNEE_HOST");
    thorlx_destroy_leg(leg);
}

TEST(CAbiPluginMisuse, NaNAndInfiniteInputs) {
    thorlx_leg* leg = makeLeg(false);
    ASSERT_NE(leg, nullptr);
    EXPECT_FAILS(leg, thorlx_set_solver(leg, "rk3", kNaN, 0, 0), THORLX_ERR_INVALID_ARGUMENT, "accuracy");
    EXPECT_FAILS(leg, thorlx_set_solver(leg, "rk3", 1e-5, kInf, 0), THORLX_ERR_INVALID_ARGUMENT, "fixed_step");
    EXPECT_FAILS(leg, thorlx_set_leg_step(leg, kNaN), THORLX_ERR_INVALID_ARGUMENT, "leg_step");
    EXPECT_FAILS(leg, thorlx_set_leg_step(leg, -1e-5), THORLX_ERR_INVALID_ARGUMENT, ">= 0");
    EXPECT_FAILS(leg, thorlx_set_output_rate(leg, kNaN), THORLX_ERR_INVALID_ARGUMENT, "rate");
    // fuzz_c_abi found 655 MHz: a 2 ms advance then records 1.3 million samples (minutes of work).
    EXPECT_FAILS(leg, thorlx_set_output_rate(leg, 655360054.0), THORLX_ERR_INVALID_ARGUMENT, "rate must lie in [0, 1000000] Hz");
    EXPECT_FAILS(leg, thorlx_set_joint(leg, "ankle_dorsi", kNaN, 0), THORLX_ERR_INVALID_ARGUMENT, "position");
    const double g[3] = {0, kNaN, 0};
    EXPECT_FAILS(leg, thorlx_set_gravity(leg, g), THORLX_ERR_INVALID_ARGUMENT, "gravity[1]");
    ASSERT_EQ(thorlx_init_leg(leg), THORLX_OK) << errorOf(leg);

    const double ok[3] = {0, 0, 0}, bad[3] = {0, 0, kNaN};
    EXPECT_FAILS(leg, thorlx_advance(leg, kNaN), THORLX_ERR_INVALID_ARGUMENT, "'t'");
    EXPECT_FAILS(leg, thorlx_advance(leg, kInf), THORLX_ERR_INVALID_ARGUMENT, "'t'");
    EXPECT_FAILS(leg, thorlx_set_knee_motion(leg, kNaN, ok, nullptr, ok, nullptr), THORLX_ERR_INVALID_ARGUMENT, "'t'");
    EXPECT_FAILS(leg, thorlx_set_knee_motion(leg, 1e-5, bad, nullptr, ok, nullptr), THORLX_ERR_INVALID_ARGUMENT, "position[2]");
    EXPECT_FAILS(leg, thorlx_set_knee_motion(leg, 1e-5, ok, nullptr, ok, bad), THORLX_ERR_INVALID_ARGUMENT, "angular_velocity[2]");
    const double R_nan[9] = {1, 0, 0, 0, kNaN, 0, 0, 0, 1}, R_skew[9] = {1, 0.1, 0, 0, 1, 0, 0, 0, 1},
                 R_mirror[9] = {1, 0, 0, 0, 1, 0, 0, 0, -1};
    EXPECT_FAILS(leg, thorlx_set_knee_motion(leg, 1e-5, ok, R_nan, ok, nullptr), THORLX_ERR_INVALID_ARGUMENT, "rotation[4]");
    EXPECT_FAILS(leg, thorlx_set_knee_motion(leg, 1e-5, ok, R_skew, ok, nullptr), THORLX_ERR_INVALID_ARGUMENT, "not a proper rotation");
    EXPECT_FAILS(leg, thorlx_set_knee_motion(leg, 1e-5, ok, R_mirror, ok, nullptr), THORLX_ERR_INVALID_ARGUMENT, "det");
    EXPECT_FAILS(leg, thorlx_set_link_load(leg, 0, ok, bad, nullptr), THORLX_ERR_INVALID_ARGUMENT, "force[2]");
    EXPECT_FAILS(leg, thorlx_set_link_load(leg, 0, bad, ok, nullptr), THORLX_ERR_INVALID_ARGUMENT, "point[2]");
    EXPECT_FAILS(leg, thorlx_set_link_load(leg, 0, ok, ok, bad), THORLX_ERR_INVALID_ARGUMENT, "moment[2]");
    double p[3];
    EXPECT_FAILS(leg, thorlx_get_point_kinematics(leg, 0, bad, p, p), THORLX_ERR_INVALID_ARGUMENT, "point[2]");
    // None of it reached the leg: it steps on, at rest.
    EXPECT_EQ(thorlx_advance(leg, 1e-4), THORLX_OK) << errorOf(leg);
    double e[THORLX_ENERGY_COUNT];
    ASSERT_EQ(thorlx_get_energies(leg, e), THORLX_OK);
    EXPECT_EQ(e[THORLX_ENERGY_KINETIC], 0.0);

    // Derivative mode: NaN in y.
    thorlx_leg* d = makeLeg(true);
    ASSERT_NE(d, nullptr);
    int n = 0;
    thorlx_get_state_size(d, &n);
    std::vector<double> y(n, 0.0);
    double t = 0;
    thorlx_get_state(d, &t, y.data(), n);
    y[n / 2] = kNaN;
    EXPECT_FAILS(d, thorlx_set_state(d, 0, y.data(), n), THORLX_ERR_INVALID_ARGUMENT, "y[" + std::to_string(n / 2) + "]");
    EXPECT_FAILS(d, thorlx_set_state(d, kNaN, y.data(), n), THORLX_ERR_INVALID_ARGUMENT, "'t'");
    thorlx_destroy_leg(d);
    thorlx_destroy_leg(leg);
}

TEST(CAbiPluginMisuse, UnknownNamesAndIntegrator) {
    thorlx_leg* leg = makeLeg(false);
    ASSERT_NE(leg, nullptr);
    EXPECT_FAILS(leg, thorlx_set_solver(leg, "runge-kutta-99", 1e-5, 0, 0), THORLX_ERR_INVALID_ARGUMENT, "rk-merson");
    EXPECT_FAILS(leg, thorlx_set_solver(leg, nullptr, 1e-5, 0, 0), THORLX_ERR_NULL_ARGUMENT, "integrator");
    EXPECT_FAILS(leg, thorlx_set_solver(leg, "rk3", 2.0, 0, 0), THORLX_ERR_INVALID_ARGUMENT, "accuracy");
    EXPECT_FAILS(leg, thorlx_set_model_option(leg, "rocket_boots", 1), THORLX_ERR_NOT_FOUND, "tibia_skin");
    EXPECT_FAILS(leg, thorlx_set_joint(leg, "hip", 0, 1), THORLX_ERR_NOT_FOUND, "ankle_dorsi");
    EXPECT_FAILS(leg, thorlx_set_parameter(leg, "no_element.K0", 1), THORLX_ERR_NOT_FOUND, "no_element");
    EXPECT_FAILS(leg, thorlx_set_knee_mount(leg, 7), THORLX_ERR_INVALID_ARGUMENT, "THORLX_KNEE_HOST");
    ASSERT_EQ(thorlx_init_leg(leg), THORLX_OK) << errorOf(leg);

    int i = -1;
    double p[3];
    EXPECT_FAILS(leg, thorlx_find_link(leg, "toe", &i), THORLX_ERR_NOT_FOUND, "foot");
    EXPECT_FAILS(leg, thorlx_find_link(leg, "", &i), THORLX_ERR_INVALID_ARGUMENT, "empty");
    EXPECT_FAILS(leg, thorlx_find_link(leg, "foot", nullptr), THORLX_ERR_NULL_ARGUMENT, "'link'");
    EXPECT_FAILS(leg, thorlx_find_site(leg, "big_toe", &i, p), THORLX_ERR_NOT_FOUND, "ball_of_foot");
    EXPECT_FAILS(leg, thorlx_find_quantity(leg, "foot.colour", &i), THORLX_ERR_NOT_FOUND, "foot.colour");
    // The tibia skin is off by default: its link is not part of this leg.
    EXPECT_FAILS(leg, thorlx_find_link(leg, "tibia_skin", &i), THORLX_ERR_NOT_FOUND, "tibia_skin");
    int links = 0;
    ASSERT_EQ(thorlx_get_link_count(leg, &links), THORLX_OK);
    const double zero[3] = {0, 0, 0};
    EXPECT_FAILS(leg, thorlx_set_link_load(leg, links, zero, zero, nullptr), THORLX_ERR_INVALID_ARGUMENT, "out of range");
    EXPECT_FAILS(leg, thorlx_set_link_load(leg, -1, zero, zero, nullptr), THORLX_ERR_INVALID_ARGUMENT, "out of range");
    EXPECT_FAILS(leg, thorlx_get_link_pose(leg, 99, p, nullptr), THORLX_ERR_INVALID_ARGUMENT, "out of range");
    EXPECT_FAILS(leg, thorlx_get_link_pose(leg, 0, nullptr, nullptr), THORLX_ERR_NULL_ARGUMENT, "NULL");
    EXPECT_FAILS(leg, thorlx_get_quantity(leg, 100000, p), THORLX_ERR_INVALID_ARGUMENT, "out of range");
    int nc = 0;
    ASSERT_EQ(thorlx_get_channel_count(leg, &nc), THORLX_OK);
    char buf[64];
    EXPECT_FAILS(leg, thorlx_get_channel_text(leg, nc, THORLX_CHANNEL_ISO_CODE, buf, sizeof buf), THORLX_ERR_INVALID_ARGUMENT, "out of range");
    EXPECT_FAILS(leg, thorlx_get_channel_text(leg, 0, 42, buf, sizeof buf), THORLX_ERR_INVALID_ARGUMENT, "THORLX_CHANNEL_");
    EXPECT_FAILS(leg, thorlx_get_channel_values(leg, p, nc + 1), THORLX_ERR_INVALID_ARGUMENT, "channel count");
    std::vector<double> rows(nc * 4);
    EXPECT_FAILS(leg, thorlx_get_samples(leg, 0, 4, rows.data(), nc), THORLX_ERR_INVALID_ARGUMENT, "recorded");
    // A buffer too small: truncated, NUL-terminated, and said so.
    char tiny[3];
    EXPECT_FAILS(leg, thorlx_get_link_name(leg, 0, tiny, sizeof tiny), THORLX_ERR_BUFFER_TOO_SMALL, "too small");
    EXPECT_EQ(std::strlen(tiny), 2u);
    // The message stays until the next failure; a failure's message replaces it.
    int foot = -1;
    ASSERT_EQ(thorlx_find_link(leg, "foot", &foot), THORLX_OK);
    EXPECT_TRUE(contains(errorOf(leg), "too small"));
    thorlx_destroy_leg(leg);
}

TEST(CAbiPluginMisuse, ABadModelParameterFailsInitAndLeavesTheLegConfigurable) {
    thorlx_leg* leg = makeLeg(false, false);
    ASSERT_NE(leg, nullptr);
    ASSERT_EQ(thorlx_set_parameter(leg, "tibia_compliance_spring.K0", -5), THORLX_OK) << errorOf(leg);
    const int rc = thorlx_init_leg(leg);
    EXPECT_EQ(rc, THORLX_ERR_MODEL) << thorlx_get_status_name(rc);
    EXPECT_TRUE(contains(errorOf(leg), "K0")) << errorOf(leg);
    double t = 0;
    EXPECT_EQ(thorlx_get_time(leg, &t), THORLX_ERR_ORDER);
    ASSERT_EQ(thorlx_set_parameter(leg, "tibia_compliance_spring.K0", 1e6), THORLX_OK) << errorOf(leg);
    EXPECT_EQ(thorlx_init_leg(leg), THORLX_OK) << errorOf(leg);
    thorlx_destroy_leg(leg);
}

// An integration that blows up (a host that throws the knee at 1e300 m/s)
// reports THORLX_ERR_SOLVER once; the leg then refuses to go on but still
// answers its getters and is destroyed cleanly.
TEST(CAbiPluginMisuse, FailedIntegrationStopsTheLegCleanly) {
    thorlx_leg* leg = makeLeg(true);
    ASSERT_NE(leg, nullptr);
    const double p[3] = {0, 0, 0}, v[3] = {1e300, 0, 0};
    ASSERT_EQ(thorlx_set_knee_motion(leg, 1e-4, p, nullptr, v, nullptr), THORLX_OK) << errorOf(leg);
    int rc = THORLX_OK;
    for (int k = 1; k <= 20 && rc == THORLX_OK; ++k) rc = thorlx_advance(leg, k * 1e-4);
    EXPECT_EQ(rc, THORLX_ERR_SOLVER) << thorlx_get_status_name(rc);
    EXPECT_TRUE(contains(errorOf(leg), "thorlx_advance")) << errorOf(leg);
    EXPECT_FAILS(leg, thorlx_advance(leg, 1.0), THORLX_ERR_ORDER, "failed earlier");
    const double zero[3] = {0, 0, 0};
    EXPECT_FAILS(leg, thorlx_set_link_load(leg, 0, zero, zero, nullptr), THORLX_ERR_ORDER, "failed earlier");
    double t = -1;
    EXPECT_EQ(thorlx_get_time(leg, &t), THORLX_OK);
    EXPECT_GE(t, 0);
    thorlx_destroy_leg(leg);
}

// Index arithmetic that would overflow (issue 13): refused, never an out-of-bounds read.
TEST(CAbiPluginMisuse, SampleRangesThatWouldOverflowAreRefused) {
    thorlx_leg* leg = makeLeg(false);
    ASSERT_NE(leg, nullptr);
    ASSERT_EQ(thorlx_set_output_rate(leg, 10000), THORLX_OK) << errorOf(leg);
    ASSERT_EQ(thorlx_init_leg(leg), THORLX_OK) << errorOf(leg);
    ASSERT_EQ(thorlx_advance(leg, 1e-3), THORLX_OK) << errorOf(leg);
    int nc = 0;
    ASSERT_EQ(thorlx_get_channel_count(leg, &nc), THORLX_OK);
    long n = 0;
    ASSERT_EQ(thorlx_get_sample_count(leg, &n, nullptr), THORLX_OK);
    ASSERT_GT(n, 2);
    std::vector<double> row(std::size_t(nc) * 2);
    const long big = std::numeric_limits<long>::max();
    EXPECT_FAILS(leg, thorlx_get_samples(leg, 1, big, row.data(), nc), THORLX_ERR_INVALID_ARGUMENT, "recorded");
    EXPECT_FAILS(leg, thorlx_get_samples(leg, big, 1, row.data(), nc), THORLX_ERR_INVALID_ARGUMENT, "recorded");
    EXPECT_FAILS(leg, thorlx_get_samples(leg, n, 1, row.data(), nc), THORLX_ERR_INVALID_ARGUMENT, "recorded");
    EXPECT_FAILS(leg, thorlx_get_samples(leg, -1, 1, row.data(), nc), THORLX_ERR_INVALID_ARGUMENT, "recorded");
    EXPECT_EQ(thorlx_get_samples(leg, n - 2, 2, row.data(), nc), THORLX_OK) << errorOf(leg);
    thorlx_destroy_leg(leg);
}

// A recording that could not fit in memory is refused before the advance allocates it.
TEST(CAbiPluginMisuse, AnOutputSizeBeyondMemoryIsRefusedBeforeAllocating) {
    thorlx_leg* leg = makeLeg(false);
    ASSERT_NE(leg, nullptr);
    ASSERT_EQ(thorlx_set_output_rate(leg, 1e6), THORLX_OK) << errorOf(leg);  // the highest rate: 10 s are > 2 GB
    ASSERT_EQ(thorlx_init_leg(leg), THORLX_OK) << errorOf(leg);
    EXPECT_FAILS(leg, thorlx_advance(leg, 10.0), THORLX_ERR_INVALID_ARGUMENT, "GB");
    thorlx_destroy_leg(leg);
}

// A state no leg can be in gives non-finite derivatives: an error, not OK with NaN in ydot.
TEST(CAbiPluginMisuse, NonFiniteDerivativesAreAnError) {
    thorlx_leg* leg = makeLeg(true);
    ASSERT_NE(leg, nullptr);
    int n = 0;
    ASSERT_EQ(thorlx_get_state_size(leg, &n), THORLX_OK);
    std::vector<double> y(static_cast<std::size_t>(n)), ydot(static_cast<std::size_t>(n));
    double t = 0;
    ASSERT_EQ(thorlx_get_state(leg, &t, y.data(), n), THORLX_OK);
    for (double& v : y) v = 1e300;  // finite, but every force law overflows
    ASSERT_EQ(thorlx_set_state(leg, t, y.data(), n), THORLX_OK) << errorOf(leg);
    const int rc = thorlx_calc_state_derivative(leg, ydot.data(), n);
    EXPECT_NE(rc, THORLX_OK);
    EXPECT_TRUE(contains(errorOf(leg), "not finite")) << errorOf(leg);
    thorlx_destroy_leg(leg);
}
