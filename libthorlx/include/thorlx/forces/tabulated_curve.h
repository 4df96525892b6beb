#pragma once
/// @file tabulated_curve.h
/// A smooth, shape-preserving curve through tabulated points: monotone
/// piecewise-cubic Hermite interpolation (Fritsch-Carlson), C1, no overshoot
/// between points. Beyond the table it continues linearly with the end slope.
/// The exact integral from x = 0 is available, so a force element built on it
/// reports its stored energy without quadrature error.

#include <vector>

namespace thorlx {

class TabulatedCurve {
public:
    TabulatedCurve() = default;
    /// x strictly increasing, at least two points (checked when the model file is read).
    TabulatedCurve(std::vector<double> x, std::vector<double> y);

    double value(double x) const;
    double slope(double x) const;
    /// Second derivative (piecewise linear between points, 0 beyond the table).
    double curvature(double x) const;
    /// Integral of the curve from 0 to x (negative for x < 0 when y > 0 there).
    double integralFromZero(double x) const;
    bool isNonDecreasing() const;

    const std::vector<double>& xs() const { return x_; }
    const std::vector<double>& ys() const { return y_; }

private:
    double integralFromFirst(double x) const;  // from x_[0]
    std::vector<double> x_, y_, m_;  // m_: slopes at the points
    std::vector<double> cum_;        // integral from x_[0] to x_[i]
    double at_zero_ = 0;             // integralFromFirst(0), the stress-free end of every energy
};

}  // namespace thorlx
