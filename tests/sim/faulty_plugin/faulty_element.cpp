// A test fixture, not an effect: an effect plugin whose elements misbehave once the
// impact is under way, so the run's failure can be checked to name them.
//   faulty_nan:   returns a NaN mobility force on its joint once the joint moves;
//   faulty_throw: throws an int (not a std::exception) once the joint moves.
// Both take one parameter, "onset" (m/s): the joint rate above which they misbehave.

#include <cmath>
#include <limits>

#include "thorlx/effect_plugin.h"

namespace {

using namespace SimTK;

class Faulty : public thorlx::ForceElement {
public:
    Faulty(std::string name, const MobilizedBody& joint, double onset, bool throws)
        : ForceElement(std::move(name)), joint_(joint), onset_(onset), throws_(throws) {}

    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const override {
        if (std::fabs(joint_.getOneU(s, 0)) <= onset_) return;
        if (throws_) throw 42;
        joint_.applyOneMobilityForce(s, 0, std::numeric_limits<double>::quiet_NaN(), mobilityForces);
    }
    Real calcPotentialEnergy(const State&) const override { return 0; }

private:
    MobilizedBody joint_;
    double onset_;
    bool throws_;
};

}  // namespace

THORLX_EFFECT_PLUGIN(registry) {
    for (const bool throws : {false, true}) {
        thorlx::ElementType t;
        t.type = throws ? "faulty_throw" : "faulty_nan";
        t.description = throws ? "test fixture: throws an int once its joint moves"
                               : "test fixture: a NaN force once its joint moves";
        t.parameters = {{"onset", "m/s"}};
        t.attributes = {"joint"};
        t.build = [throws](const thorlx::ElementBuildContext& c) -> thorlx::ForceElement* {
            const double onset = c.parameter("onset", 0);
            const MobilizedBody* joint = c.jointBody("joint");
            if (!joint) return nullptr;
            return new Faulty(c.element().name, *joint, onset, throws);
        };
        registry.add(t);
    }
}
