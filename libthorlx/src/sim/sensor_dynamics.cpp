#include "sim/sensor_dynamics.h"

#include <cmath>

namespace thorlx::sim {

SensorDynamics::SensorDynamics(double lag, double time_constant, double dt)
    : lag_samples_(lag / dt), alpha_(time_constant > 0 ? 1 - std::exp(-dt / time_constant) : 1.0) {}

double SensorDynamics::next(double x) {
    history_.push_back(x);
    double lagged = x;
    if (lag_samples_ > 0) {
        const double at = double(history_.size() - 1) - lag_samples_;  // fractional index of t - tau
        if (at <= 0) {
            lagged = history_.front();
        } else {
            const std::size_t i = std::size_t(std::floor(at));
            const double f = at - double(i);
            lagged = i + 1 < history_.size() ? (1 - f) * history_[i] + f * history_[i + 1] : history_[i];
        }
    }
    y_ = history_.size() == 1 ? lagged : y_ + alpha_ * (lagged - y_);
    return y_;
}

}  // namespace thorlx::sim
