#include "sim/dense_output.h"

namespace thorlx::sim {

using namespace SimTK;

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
    const double t1 = end.getTime(), h = t1 - t0_, th = (t - t0_) / h;
    const double th2 = th * th, th3 = th2 * th;
    const double h00 = 2 * th3 - 3 * th2 + 1, h10 = (th3 - 2 * th2 + th) * h, h01 = -2 * th3 + 3 * th2,
                 h11 = (th3 - th2) * h;
    const Vector& y1 = end.getY();
    const Vector& ydot1 = end.getYDot();
    y_.resize(y1.size());
    for (int k = 0; k < y1.size(); ++k) y_[k] = h00 * y0_[k] + h10 * ydot0_[k] + h01 * y1[k] + h11 * ydot1[k];
    scratch_.updTime() = t;
    scratch_.updY() = y_;
    // As Simbody's own interpolation: a prescribed motion (a moving knee) is exact at t.
    system_.realize(scratch_, Stage::Time);
    system_.prescribeQ(scratch_);
    system_.realize(scratch_, Stage::Position);
    system_.prescribeU(scratch_);
    system_.realize(scratch_, Stage::Velocity);
    return scratch_;
}

}  // namespace thorlx::sim
