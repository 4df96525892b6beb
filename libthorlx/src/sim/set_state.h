#pragma once
// A state moved to time t and values y, realized to `stage` as Simbody's integrators do
// it (IntegratorRep::setAdvancedStateAndRealize...): a prescribed motion (a moving knee)
// is exact at t.

#include <Simbody.h>

namespace thorlx::sim {

inline const SimTK::State& setStateAndRealize(const SimTK::System& system, SimTK::State& s, double t,
                                              const SimTK::Vector& y, SimTK::Stage stage) {
    s.updY() = y;
    s.updTime() = t;
    system.realize(s, SimTK::Stage::Time);
    system.prescribeQ(s);
    system.realize(s, SimTK::Stage::Position);
    system.prescribeU(s);
    system.realize(s, stage);
    return s;
}

}  // namespace thorlx::sim
