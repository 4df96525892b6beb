// Benchmark (not a test): wall time and real-time factor of each bundled
// scenario, best of N runs, on whatever core it is pinned to (run it under
// `taskset -c 0`). Prints where the time goes: reading the model, building the
// leg, integrator evaluations versus output samples.
//
//   sim_benchmark [--repeats N] [--integrator NAME] [--fixed-step S] [--max-step S]
//                 [--accuracy A] [--stepped] [--tests a,b,...]
//
// --stepped steps exactly to every output time (solver.dense_output = false), the
// way runs sampled before dense output.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

#include "sim_test_support.h"

using namespace thorlx;
using namespace thorlx::test;

namespace {

double seconds(std::chrono::steady_clock::time_point a) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

[[noreturn]] void usage(const char* why) {
    std::fprintf(stderr, "sim_benchmark: %s\nusage: sim_benchmark [--repeats N] [--integrator NAME] [--fixed-step S] "
                         "[--max-step S] [--accuracy A] [--stepped] [--tests a,b,...]\n", why);
    std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
    int repeats = 5;
    std::string integrator;
    double fixed = -1, max_step = -1, accuracy = -1;
    bool stepped = false;
    std::vector<std::string> tests(std::begin(kCorrelationTests), std::end(kCorrelationTests));
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        auto value = [&]() -> std::string {
            if (a + 1 >= argc) usage(("missing value after " + arg).c_str());
            return argv[++a];
        };
        auto number = [&]() {
            const std::string v = value();
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            if (v.empty() || *end) usage((arg + " expects a number, got '" + v + "'").c_str());
            return x;
        };
        if (arg == "--repeats") repeats = std::max(1, int(number()));
        else if (arg == "--integrator") integrator = value();
        else if (arg == "--fixed-step") fixed = number();
        else if (arg == "--max-step") max_step = number();
        else if (arg == "--accuracy") accuracy = number();
        else if (arg == "--stepped") stepped = true;
        else if (arg == "--tests") {
            tests.clear();
            std::stringstream ss(value());
            for (std::string t; std::getline(ss, t, ',');) tests.push_back(t);
        } else usage(("unknown argument '" + arg + "'").c_str());
    }
    std::printf("%-10s %9s %9s %9s %7s %7s %7s %8s %10s %9s\n", "scenario", "read[ms]", "build[ms]", "run[ms]", "RTF",
                "steps", "evals", "realized", "us/eval*", "E err");
    double total_run = 0, total_build = 0;
    for (const std::string& name : tests) {
        Scenario sc = bundledScenario(name);
        if (!integrator.empty()) sc.solver.integrator = integrator;
        if (fixed >= 0) sc.solver.fixed_step = fixed;
        if (max_step >= 0) sc.solver.max_step = max_step;
        if (accuracy > 0) sc.solver.accuracy = accuracy;
        if (stepped) sc.solver.dense_output = false;
        double best_read = 1e30, best_build = 1e30;
        for (int i = 0; i < repeats; ++i) {
            auto t0 = std::chrono::steady_clock::now();
            const ModelDescription model = readModelFile(sc.model_file);
            best_read = std::min(best_read, seconds(t0));
            t0 = std::chrono::steady_clock::now();
            const Leg leg(model, sc.leg);
            best_build = std::min(best_build, seconds(t0));
        }
        const Leg leg(readModelFile(sc.model_file), sc.leg);
        RunOptions o;
        o.duration = sc.duration;
        o.output_rate = sc.output_rate;
        o.solver = sc.solver;
        RunResult best;
        best.wall_s = 1e30;
        for (int i = 0; i < repeats; ++i) {
            RunResult r = simulate(leg, bundledTable(), o);
            if (!r.completed) { std::fprintf(stderr, "%s: %s\n", name.c_str(), r.failure.c_str()); return 2; }
            if (r.wall_s < best.wall_s) best = std::move(r);
        }
        const long samples = long(best.channels.sampleCount());
        total_run += best.wall_s;
        total_build += best_build;
        const long realized = stepped ? samples : best.samples_from_state;
        std::printf("%-10s %9.2f %9.2f %9.1f %7.2f %7ld %7ld %8ld %10.2f %9.1e\n", name.c_str(), best_read * 1e3,
                    best_build * 1e3, best.wall_s * 1e3, sc.duration / best.wall_s, best.steps, best.realizations,
                    realized, best.wall_s * 1e6 / double(best.realizations + realized), best.energy_error);
    }
    std::printf("all: run %.1f ms, build %.1f ms\n", total_run * 1e3, total_build * 1e3);
    std::printf("RTF: real-time factor, simulated over wall time (higher is faster)\n"
                "realized: output samples realized from a state (the rest interpolated between step ends)\n"
                "* wall time of the run per evaluation, counting each realized sample as one evaluation\n");
    return 0;
}
