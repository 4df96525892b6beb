// Fuzz target: call sequences through the C ABI (thorlx/thorlx_plugin.h), as a
// host with bugs would make them. The input is a list of operations: an opcode
// byte, then its arguments read from the following bytes (ints, longs and
// doubles taken raw, so huge, negative, NaN and infinite values all occur).
// Every call returns a status; none may crash, hang, read or write out of
// bounds, or return THORLX_OK with a non-finite result. The buffers the harness
// passes are as large as the call is told they are (a host's own contract).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "thorlx/thorlx_plugin.h"

namespace {

struct Input {
    const std::uint8_t* p;
    std::size_t n;
    template <class T> T take() {
        T v{};
        const std::size_t k = std::min(sizeof(T), n);
        std::memcpy(&v, p, k);
        p += k;
        n -= k;
        return v;
    }
    std::string text() {
        const std::size_t len = std::min<std::size_t>(take<std::uint8_t>() % 32, n);
        std::string s(reinterpret_cast<const char*>(p), len);
        p += len;
        n -= len;
        return s;
    }
};

void requireFinite(int rc, const double* v, int k) {
    if (rc != THORLX_OK) return;
    for (int i = 0; i < k; ++i)
        if (!std::isfinite(v[i])) __builtin_trap();  // OK with a non-finite result: a finding
}

// A positive step below 0.1 us is raised to it: such a step is valid, and its many
// millions of steps per advance are the work budget's to stop (tests/sim/work_budget_test),
// minutes under the sanitizers -- a fuzz timeout, not a finding. Zero, negative, NaN and
// huge steps pass through unchanged, for the validation to see.
double longStep(double v) { return v > 0 && v < 1e-7 ? 1e-7 : v; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Input in{data, size};
    thorlx_leg* leg = nullptr;
    if (thorlx_create_leg(THORLX_PLUGIN_ABI_VERSION, THORLX_FUZZ_MODEL, &leg) != THORLX_OK) return 0;
    int ops = 0;
    while (in.n > 0 && ops++ < 24) {
        const std::uint8_t op = in.take<std::uint8_t>() % 20;
        double v[16] = {0};
        switch (op) {
            case 0: thorlx_set_solver(leg, in.take<std::uint8_t>() % 2 ? "rk3" : "rk-merson", in.take<double>(),
                                      longStep(in.take<double>()), longStep(in.take<double>())); break;
            case 1: thorlx_set_output_rate(leg, in.take<double>()); break;
            case 2: thorlx_set_knee_mount(leg, in.take<int>()); break;
            case 3: { const std::string s = in.text(); thorlx_set_parameter(leg, s.c_str(), in.take<double>()); } break;
            case 4: { const std::string s = in.text(); thorlx_set_joint(leg, s.c_str(), in.take<double>(), in.take<int>()); } break;
            case 5: thorlx_init_leg(leg); break;
            case 6: { const double t = in.take<double>(); thorlx_advance(leg, std::fmod(std::abs(t), 2e-3)); } break;
            case 7: { for (int k = 0; k < 9; ++k) v[k] = in.take<double>();
                      thorlx_set_link_load(leg, in.take<int>(), v, v + 3, v + 6); } break;
            case 8: { const int link = in.take<int>(); requireFinite(thorlx_get_link_pose(leg, link, v, v + 3), v, 12); } break;
            case 9: { const int q = in.take<int>(); requireFinite(thorlx_get_quantity(leg, q, v), v, 1); } break;
            case 10: { char buf[16]; thorlx_get_channel_text(leg, in.take<int>(), in.take<int>(), buf, in.take<std::uint8_t>() % 17); } break;
            case 11: {
                long count = 0;
                int nc = 0;
                if (thorlx_get_sample_count(leg, &count, nullptr) != THORLX_OK || thorlx_get_channel_count(leg, &nc) != THORLX_OK) break;
                std::vector<double> buf(std::size_t(std::max(0L, count)) * std::size_t(std::max(0, nc)) + 1);
                const long first = in.take<long>(), rows = in.take<long>();
                thorlx_get_samples(leg, first, rows, buf.data(), nc + in.take<std::int8_t>() % 2);
            } break;
            case 12: {
                int n = 0;
                if (thorlx_get_state_size(leg, &n) != THORLX_OK || n <= 0 || n > 4096) break;
                std::vector<double> y(static_cast<std::size_t>(n));
                double t = 0;
                if (thorlx_get_state(leg, &t, y.data(), n) != THORLX_OK) break;
                const int k = int(in.take<std::uint16_t>() % std::uint16_t(n));
                y[std::size_t(k)] = in.take<double>();
                thorlx_set_state(leg, in.take<double>(), y.data(), n);
            } break;
            case 13: {
                int n = 0;
                if (thorlx_get_state_size(leg, &n) != THORLX_OK || n <= 0 || n > 4096) break;
                std::vector<double> yd(static_cast<std::size_t>(n));
                requireFinite(thorlx_calc_state_derivative(leg, yd.data(), n), yd.data(), n);
            } break;
            case 14: { for (int k = 0; k < 12; ++k) v[k] = in.take<double>();
                       thorlx_set_knee_motion(leg, in.take<double>(), v, nullptr, v + 3, nullptr); } break;
            case 15: requireFinite(thorlx_get_energies(leg, v), v, THORLX_ENERGY_COUNT); break;
            case 16: requireFinite(thorlx_get_knee_wrench(leg, v, v + 3), v, 6); break;
            case 17: { const std::string s = in.text(); int i = 0; thorlx_find_quantity(leg, s.c_str(), &i); } break;
            case 18: { for (int k = 0; k < 3; ++k) v[k] = in.take<double>(); thorlx_set_gravity(leg, v); } break;
            case 19: { char buf[64]; thorlx_get_error(leg, buf, in.take<std::uint8_t>() % 65); } break;
        }
    }
    thorlx_destroy_leg(leg);
    return 0;
}
