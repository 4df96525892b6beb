#include "thorlx/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "thorlx/error.h"

namespace thorlx {

void parallelFor(int threads, std::size_t n, const std::function<void(std::size_t)>& job) {
    if (threads < 1 || threads > 256) throw Error("threads must lie in [1, 256], got " + std::to_string(threads));
    std::vector<std::exception_ptr> errors(n);
    std::atomic<std::size_t> next{0};
    auto work = [&] {
        for (std::size_t k; (k = next.fetch_add(1)) < n;) {
            try {
                job(k);
            } catch (...) {
                errors[k] = std::current_exception();
            }
        }
    };
    std::vector<std::thread> helpers;
    const std::size_t extra = std::min<std::size_t>(std::size_t(threads), n) - (n > 0 ? 1 : 0);
    for (std::size_t t = 0; t < extra; ++t) helpers.emplace_back(work);
    work();
    for (std::thread& t : helpers) t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

namespace {
std::atomic<bool> g_interrupt{false};
static_assert(std::atomic<bool>::is_always_lock_free, "requestInterrupt must be async-signal-safe");
}  // namespace

void requestInterrupt() noexcept { g_interrupt.store(true, std::memory_order_relaxed); }
void clearInterrupt() noexcept { g_interrupt.store(false, std::memory_order_relaxed); }
bool interruptRequested() noexcept { return g_interrupt.load(std::memory_order_relaxed); }

}  // namespace thorlx
