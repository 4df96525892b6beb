#include "sim/dense_output.h"

#include <algorithm>
#include <limits>

#include "sim/set_state.h"

namespace thorlx::sim {

using namespace SimTK;

namespace {

// The cubic Hermite interpolant of y between (t0, y0, ydot0) and (t1, y1, ydot1) at t.
void hermite(double t0, const Vector& y0, const Vector& ydot0, double t1, const Vector& y1, const Vector& ydot1,
             double t, Vector& y) {
    const double h = t1 - t0, th = (t - t0) / h;
    const double th2 = th * th, th3 = th2 * th;
    const double h00 = 2 * th3 - 3 * th2 + 1, h10 = (th3 - 2 * th2 + th) * h, h01 = -2 * th3 + 3 * th2,
                 h11 = (th3 - th2) * h;
    y.resize(y1.size());
    for (int k = 0; k < y1.size(); ++k) y[k] = h00 * y0[k] + h10 * ydot0[k] + h01 * y1[k] + h11 * ydot1[k];
}

// Lagrange weights at t over the nodes ts[0..n).
void lagrange(const double* ts, int n, double t, double* w) {
    for (int a = 0; a < n; ++a) {
        w[a] = 1;
        for (int b = 0; b < n; ++b)
            if (b != a) w[a] *= (t - ts[b]) / (ts[a] - ts[b]);
    }
}

}  // namespace

StepEndSamples::StepEndSamples(const System& system, Read read, double tolerance, std::vector<double> floor)
    : system_(system), read_(std::move(read)), width_(floor.size()), tolerance_(tolerance), scale_(std::move(floor)) {}

void StepEndSamples::add(const State& end, const double* row) {
    const double t = end.getTime();
    if (count_ > 0 && t <= ends_[count_ - 1].t) --count_;  // a return without a step (an interval's start): replaced
    if (count_ == 4) {
        std::rotate(ends_, ends_ + 1, ends_ + 4);
        count_ = 3;
    }
    End& e = ends_[count_++];
    e.t = t;
    e.row.assign(row, row + width_);
    e.y = end.getY();
    e.ydot = end.getYDot();
    for (std::size_t k = 0; k < width_; ++k) scale_[k] = std::max(scale_[k], std::abs(row[k]));
    if (scratch_.getNumSubsystems() == 0) scratch_ = end;  // one State copy a run
    smooth_for_ = -1;
}

double StepEndSamples::settledBefore(bool final) const {
    if (count_ == 0) return -std::numeric_limits<double>::infinity();
    if (final) return std::nextafter(ends_[count_ - 1].t, std::numeric_limits<double>::infinity());
    // The first intervals wait for the fourth step end, so that their cubic is a cubic too.
    return count_ == 4 ? ends_[2].t : -std::numeric_limits<double>::infinity();
}

int StepEndSamples::intervalOf(double t) const {
    int a = 0;
    while (a + 2 < count_ && t >= ends_[a + 1].t) ++a;
    return a;
}

bool StepEndSamples::smoothAt(double t) {
    if (count_ < 4) return count_ == 1;  // a run of fewer than three steps: from the state
    const int a = intervalOf(t);
    if (smooth_for_ == a) return smooth_;
    // The interval's middle both ways: the cubic through the step ends and the
    // quantities of the interpolated state. Where they differ by more than the
    // tolerance (a contact closing, a cable going slack inside the interval), the
    // interval's samples come from the state.
    const double tm = 0.5 * (ends_[a].t + ends_[a + 1].t);
    check_.resize(width_);
    cubic_.resize(width_);
    read_(stateAt(tm), check_.data());
    at(tm, cubic_.data());
    bool smooth = true;
    for (std::size_t k = 0; k < width_ && smooth; ++k) smooth = std::abs(cubic_[k] - check_[k]) <= tolerance_ * scale_[k];
    ++checks_;
    smooth_for_ = a;
    return smooth_ = smooth;
}

void StepEndSamples::at(double t, double* out) const {
    double ts[4], w[4];
    for (int k = 0; k < count_; ++k) ts[k] = ends_[k].t;
    lagrange(ts, count_, t, w);
    for (std::size_t k = 0; k < width_; ++k) {
        double v = 0;
        for (int a = 0; a < count_; ++a) v += w[a] * ends_[a].row[k];
        out[k] = v;
    }
}

const State& StepEndSamples::stateAt(double t) {
    const int a = intervalOf(t);
    const End& e0 = ends_[a];
    if (count_ == 1 || t == e0.t) y_ = e0.y;
    else hermite(e0.t, e0.y, e0.ydot, ends_[a + 1].t, ends_[a + 1].y, ends_[a + 1].ydot, t, y_);
    return setStateAndRealize(system_, scratch_, t, y_, Stage::Velocity);
}

void DenseOutput::begin(const State& s) {
    scratch_ = s;
    advance(s);
}

void DenseOutput::advance(const State& end) {
    system_.realize(end, Stage::Acceleration);
    t0_ = end.getTime();
    y0_ = end.getY();
    ydot0_ = end.getYDot();
}

const State& DenseOutput::at(const State& end, double t) {
    system_.realize(end, Stage::Acceleration);
    hermite(t0_, y0_, ydot0_, end.getTime(), end.getY(), end.getYDot(), t, y_);
    return setStateAndRealize(system_, scratch_, t, y_, Stage::Velocity);
}

}  // namespace thorlx::sim
