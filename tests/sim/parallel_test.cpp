// parallelFor (thorlx/parallel.h): every job once, never more threads than asked, the
// first failure in job order rethrown after every job ran.

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "thorlx/error.h"
#include "thorlx/parallel.h"

using namespace thorlx;

TEST(ParallelFor, RunsEveryJobOnceOnAtMostTheThreadsAsked) {
    for (int threads : {1, 2, 3, 8})
        for (std::size_t n : {0u, 1u, 2u, 7u, 17u}) {
            std::vector<std::atomic<int>> runs(n);
            std::atomic<int> running{0}, most{0};
            parallelFor(threads, n, [&](std::size_t k) {
                const int now = ++running;
                for (int m = most; now > m && !most.compare_exchange_weak(m, now);) {}
                // The first two jobs meet (for at most 5 s): with two threads or more
                // they run at once, however loaded the machine.
                if (threads >= 2 && n >= 2 && k < 2)
                    for (auto t0 = std::chrono::steady_clock::now();
                         most < 2 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5);)
                        std::this_thread::sleep_for(std::chrono::microseconds(100));
                ++runs[k];
                --running;
            });
            for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(runs[k], 1) << threads << " threads, job " << k;
            EXPECT_LE(most, threads);
            if (n >= 2 && threads >= 2) EXPECT_GE(most, 2) << "the work was not spread (" << threads << ", " << n << ")";
        }
}

TEST(ParallelFor, OneThreadRunsTheJobsInOrderOnTheCaller) {
    std::vector<std::size_t> order;
    const std::thread::id caller = std::this_thread::get_id();
    parallelFor(1, 5, [&](std::size_t k) {
        EXPECT_EQ(std::this_thread::get_id(), caller);
        order.push_back(k);
    });
    EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
}

TEST(ParallelFor, EveryJobRunsAndTheFirstFailureInJobOrderIsRethrown) {
    std::atomic<int> ran{0};
    try {
        parallelFor(2, 6, [&](std::size_t k) {
            ++ran;
            if (k == 4) throw std::runtime_error("job 4");
            if (k == 2) throw std::runtime_error("job 2");
        });
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "job 2");
    }
    EXPECT_EQ(ran, 6);
}

TEST(ParallelFor, RefusesAThreadCountOutsideOneTo256) {
    for (int threads : {0, -1, 257}) {
        try {
            parallelFor(threads, 3, [](std::size_t) {});
            FAIL() << threads;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("threads must lie in [1, 256], got " + std::to_string(threads)),
                      std::string::npos);
        }
    }
}
