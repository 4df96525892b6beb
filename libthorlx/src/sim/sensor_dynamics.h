#pragma once
// An instrument's own dynamics on its recorded channel (element type
// sensor_dynamics, the diagnosis's families sensor_lag and sensor_lowpass): a
// pure lag tau (the reading at t is the quantity at t - tau, the first value
// held before the record starts), then a first-order low-pass of time
// constant T (exact for a quantity held between samples:
// y_i = y_{i-1} + (1 - exp(-dt / T)) (x_i - y_{i-1}), y_0 = x_0). Causal, sample
// by sample on the output grid, so a live stream shows what the record holds.
// The element's `quantity` names one quantity (foot_accelerometer.Ax) or a transducer
// (foot_accelerometer: each of its quantities, with a filter of its own).
// tau = T = 0 is the reading itself, bit for bit.

#include <vector>

namespace thorlx::sim {

class SensorDynamics {
public:
    SensorDynamics(double lag_s, double time_constant_s, double dt_s);
    /// The reading for the next output sample, given the quantity there.
    double next(double x);

private:
    double lag_samples_, alpha_;
    std::vector<double> history_;
    double y_ = 0;
};

}  // namespace thorlx::sim
