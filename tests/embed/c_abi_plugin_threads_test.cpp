// Several legs in one process: two legs (left on a ball impact, right on a
// host's sled with a toe-pan load) in two threads give exactly what each gives
// alone, and so do four legs in four threads.

#include <cmath>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "embed_test_support.h"

using namespace thorlx::test;

namespace {

struct LegRun {
    std::vector<std::vector<double>> samples;
    double energies[THORLX_ENERGY_COUNT] = {0};
    double knee_force[3] = {0};
    int status = THORLX_OK;
    std::string error;
};

// The left leg on the Ball 3 scenario, rk3 at 10 us, the host at 100 us.
LegRun ballImpact() {
    LegRun r;
    thorlx_leg* leg = nullptr;
    const std::string path = embedSource("data/scenarios/ball3.json");
    r.status = thorlx_create_leg_from_scenario(THORLX_PLUGIN_ABI_VERSION, path.c_str(), &leg);
    if (r.status != THORLX_OK) return r.error = globalError(), r;
    thorlx_set_solver(leg, "rk3", 1e-5, 1e-5, 0);
    if ((r.status = thorlx_init_leg(leg)) == THORLX_OK)
        for (int k = 1; k <= 400 && r.status == THORLX_OK; ++k) r.status = thorlx_advance(leg, k * 1e-4);
    if (r.status != THORLX_OK) r.error = errorOf(leg);
    r.samples = recordedSamples(leg);
    thorlx_get_energies(leg, r.energies);
    thorlx_get_knee_wrench(leg, nullptr, r.knee_force);
    thorlx_destroy_leg(leg);
    return r;
}

// The right leg on a host's sled (5 m/s, stopping over 40 ms) with a toe-pan
// force at the ball of the foot; the host at 10 us, the leg step 50 us.
LegRun hostSled() {
    LegRun r;
    thorlx_leg* leg = nullptr;
    const std::string model = embedSource("models/thorlx_right.urdf");
    r.status = thorlx_create_leg(THORLX_PLUGIN_ABI_VERSION, model.c_str(), &leg);
    if (r.status != THORLX_OK) return r.error = globalError(), r;
    thorlx_set_knee_mount(leg, THORLX_KNEE_HOST);
    thorlx_set_solver(leg, "rk3", 1e-5, 1e-5, 0);
    thorlx_set_leg_step(leg, 5e-5);
    if ((r.status = thorlx_init_leg(leg)) != THORLX_OK) return r.error = errorOf(leg), r;
    int foot = 0;
    double ball[3];
    thorlx_find_site(leg, "ball_of_foot", &foot, ball);
    const double v0 = 5, T = 0.04, h = 1e-5;
    for (int k = 0; k <= 4000 && r.status == THORLX_OK; ++k) {
        const double t = k * h, tc = std::min(t, T);
        const double x = v0 * (tc - tc * tc / (2 * T)) + 0 * (t - tc), v = v0 * (1 - tc / T);
        const double p[3] = {x, 0, 0}, vel[3] = {v, 0, 0};
        const double f = t > 0.01 && t < 0.03 ? -1500 * std::sin(M_PI * (t - 0.01) / 0.02) : 0;
        const double force[3] = {0, 0, f};
        thorlx_set_knee_motion(leg, t, p, nullptr, vel, nullptr);
        thorlx_set_link_load(leg, foot, ball, force, nullptr);
        r.status = thorlx_advance(leg, t);
    }
    if (r.status != THORLX_OK) r.error = errorOf(leg);
    r.samples = recordedSamples(leg);
    thorlx_get_energies(leg, r.energies);
    thorlx_get_knee_wrench(leg, nullptr, r.knee_force);
    thorlx_destroy_leg(leg);
    return r;
}

void expectIdentical(const LegRun& a, const LegRun& b, const char* what) {
    ASSERT_EQ(a.status, THORLX_OK) << what << ": " << a.error;
    ASSERT_EQ(b.status, THORLX_OK) << what << ": " << b.error;
    ASSERT_EQ(a.samples.size(), b.samples.size()) << what;
    for (std::size_t c = 0; c < a.samples.size(); ++c) EXPECT_EQ(a.samples[c], b.samples[c]) << what << " channel " << c;
    for (int k = 0; k < THORLX_ENERGY_COUNT; ++k) EXPECT_EQ(a.energies[k], b.energies[k]) << what;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.knee_force[k], b.knee_force[k]) << what;
}

}  // namespace

TEST(CAbiPluginThreads, TwoLegsInTwoThreadsEqualOneAtATime) {
    const LegRun ball_alone = ballImpact();
    const LegRun sled_alone = hostSled();
    ASSERT_EQ(sled_alone.status, THORLX_OK) << sled_alone.error;
    ASSERT_GT(sled_alone.samples.at(0).size(), 400u);
    LegRun ball_thread, sled_thread;
    std::thread a([&] { ball_thread = ballImpact(); });
    std::thread b([&] { sled_thread = hostSled(); });
    a.join();
    b.join();
    expectIdentical(ball_alone, ball_thread, "ball3");
    expectIdentical(sled_alone, sled_thread, "host sled");
}

TEST(CAbiPluginThreads, FourLegsInFourThreads) {
    const LegRun ball_alone = ballImpact();
    const LegRun sled_alone = hostSled();
    std::vector<LegRun> runs(4);
    std::vector<std::thread> threads;
    for (int i = 0; i < 4; ++i) threads.emplace_back([&runs, i] { runs[i] = i % 2 ? hostSled() : ballImpact(); });
    for (auto& t : threads) t.join();
    for (int i = 0; i < 4; ++i) expectIdentical(i % 2 ? sled_alone : ball_alone, runs[i], i % 2 ? "host sled" : "ball3");
}
