#include "thorlx/forces/tabulated_curve.h"

#include <algorithm>
#include <cmath>

namespace thorlx {

TabulatedCurve::TabulatedCurve(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {
    const std::size_t n = x_.size();
    std::vector<double> d(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) d[i] = (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
    m_.assign(n, 0.0);
    m_[0] = d[0];
    m_[n - 1] = d[n - 2];
    for (std::size_t i = 1; i + 1 < n; ++i) m_[i] = (d[i - 1] * d[i] <= 0) ? 0.0 : 0.5 * (d[i - 1] + d[i]);
    // Fritsch-Carlson limiter: keeps each piece monotone where the data are.
    for (std::size_t i = 0; i + 1 < n; ++i) {
        if (d[i] == 0) { m_[i] = m_[i + 1] = 0; continue; }
        const double a = m_[i] / d[i], b = m_[i + 1] / d[i];
        const double s = a * a + b * b;
        if (s > 9) {
            const double t = 3 / std::sqrt(s);
            m_[i] = t * a * d[i];
            m_[i + 1] = t * b * d[i];
        }
    }
    cum_.assign(n, 0.0);
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const double h = x_[i + 1] - x_[i];
        // Exact integral of the Hermite cubic over a whole piece.
        cum_[i + 1] = cum_[i] + h * (y_[i] + y_[i + 1]) / 2 + h * h * (m_[i] - m_[i + 1]) / 12;
    }
    at_zero_ = integralFromFirst(0.0);
}

namespace {
// Hermite basis on t in [0,1] and their integrals from 0 to t.
struct Piece { double h, y0, y1, m0, m1; };
double evalPiece(const Piece& p, double t) {
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * p.y0 + (t3 - 2 * t2 + t) * p.h * p.m0 + (-2 * t3 + 3 * t2) * p.y1 +
           (t3 - t2) * p.h * p.m1;
}
double slopePiece(const Piece& p, double t) {
    const double t2 = t * t;
    return ((6 * t2 - 6 * t) * p.y0 + (3 * t2 - 4 * t + 1) * p.h * p.m0 + (-6 * t2 + 6 * t) * p.y1 +
            (3 * t2 - 2 * t) * p.h * p.m1) / p.h;
}
double integratePiece(const Piece& p, double t) {
    const double t2 = t * t, t3 = t2 * t, t4 = t3 * t;
    return p.h * ((t4 / 2 - t3 + t) * p.y0 + (t4 / 4 - 2 * t3 / 3 + t2 / 2) * p.h * p.m0 +
                  (-t4 / 2 + t3) * p.y1 + (t4 / 4 - t3 / 3) * p.h * p.m1);
}
}  // namespace

double TabulatedCurve::value(double x) const {
    const std::size_t n = x_.size();
    if (std::isnan(x)) return x;  // a state gone bad: propagate, never index with it
    if (x <= x_[0]) return y_[0] + m_[0] * (x - x_[0]);
    if (x >= x_[n - 1]) return y_[n - 1] + m_[n - 1] * (x - x_[n - 1]);
    const std::size_t i = std::upper_bound(x_.begin(), x_.end(), x) - x_.begin() - 1;
    const Piece p{x_[i + 1] - x_[i], y_[i], y_[i + 1], m_[i], m_[i + 1]};
    return evalPiece(p, (x - x_[i]) / p.h);
}

double TabulatedCurve::slope(double x) const {
    const std::size_t n = x_.size();
    if (std::isnan(x)) return x;
    if (x <= x_[0]) return m_[0];
    if (x >= x_[n - 1]) return m_[n - 1];
    const std::size_t i = std::upper_bound(x_.begin(), x_.end(), x) - x_.begin() - 1;
    const Piece p{x_[i + 1] - x_[i], y_[i], y_[i + 1], m_[i], m_[i + 1]};
    return slopePiece(p, (x - x_[i]) / p.h);
}

double TabulatedCurve::curvature(double x) const {
    const std::size_t n = x_.size();
    if (std::isnan(x)) return x;
    if (x <= x_[0] || x >= x_[n - 1]) return 0;
    const std::size_t i = std::upper_bound(x_.begin(), x_.end(), x) - x_.begin() - 1;
    const double h = x_[i + 1] - x_[i], t = (x - x_[i]) / h;
    return ((12 * t - 6) * y_[i] + (6 * t - 4) * h * m_[i] + (-12 * t + 6) * y_[i + 1] + (6 * t - 2) * h * m_[i + 1]) /
           (h * h);
}

double TabulatedCurve::integralFromFirst(double x) const {
    const std::size_t n = x_.size();
    if (std::isnan(x)) return x;
    if (x <= x_[0]) {
        const double dx = x - x_[0];
        return y_[0] * dx + m_[0] * dx * dx / 2;
    }
    if (x >= x_[n - 1]) {
        const double dx = x - x_[n - 1];
        return cum_[n - 1] + y_[n - 1] * dx + m_[n - 1] * dx * dx / 2;
    }
    const std::size_t i = std::upper_bound(x_.begin(), x_.end(), x) - x_.begin() - 1;
    const Piece p{x_[i + 1] - x_[i], y_[i], y_[i + 1], m_[i], m_[i + 1]};
    return cum_[i] + integratePiece(p, (x - x_[i]) / p.h);
}

double TabulatedCurve::integralFromZero(double x) const { return integralFromFirst(x) - at_zero_; }

bool TabulatedCurve::isNonDecreasing() const {
    for (std::size_t i = 0; i + 1 < y_.size(); ++i)
        if (y_[i + 1] < y_[i]) return false;
    return true;
}

}  // namespace thorlx
