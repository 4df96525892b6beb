#pragma once
/// @file parallel.h
/// The one way libthorlx spreads independent simulations over the cores: a
/// diagnosis's tests, screened candidates and locator pulses, an excitation
/// ranking's scenarios, a calibration's comparisons. Sized by the caller's thread
/// count (thorlx-diagnose and thorlx-calibrate --threads, CalibrationOptions::threads),
/// never by the number of jobs.

#include <cstddef>
#include <functional>

namespace thorlx {

/// Runs job(0) ... job(n - 1), each once, on at most `threads` threads (the caller's
/// among them; 1: in order, on the caller's). Jobs must be independent. Every job
/// runs even when one throws; the first exception (in job order) is then rethrown.
/// Throws thorlx::Error unless 1 <= threads <= 256.
void parallelFor(int threads, std::size_t n, const std::function<void(std::size_t)>& job);

/// A process-wide request to stop long work, for a host whose own signal handling keeps
/// Ctrl-C from reaching it (Python, whose handler runs only between its own bytecodes):
/// every simulation then ends at its next integrator step with the failure
/// "interrupted", so a calibration or diagnosis around it returns within about one step
/// of every thread's run. requestInterrupt is async-signal-safe (a lock-free store).
/// The request holds until clearInterrupt.
void requestInterrupt() noexcept;
void clearInterrupt() noexcept;
bool interruptRequested() noexcept;

}  // namespace thorlx
