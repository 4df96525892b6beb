// An example effect plugin (thorlx/effect_plugin.h): the viscous damping of the
// tibia's neoprene bushing. The report replaced the bushing by a viscoelastic
// spring (tibia_compliance_spring) whose relaxation is its only loss; a real
// elastomer also dissipates in proportion to its rate of deformation. This
// effect adds that loss on the joint it names:
//   f = -c u      (u the joint rate, m/s or rad/s)
// dissipated power c u^2 >= 0, nothing stored. At c = 0 no element is built,
// so the leg is the base model bit for bit.
//
// A second type, bushing_spring, shows an effect with a curve of its own: the
// bushing's elastic force as a tabulated force-displacement curve F(q) (through
// the origin, non-decreasing), f = -F(q), stored integral_0^q F.
//
// A third, amplifier_saturation, is a sensor effect (ElementType::reading): the
// recorded reading of a quantity clipped at +-limit, as an amplifier's range does;
// limit = 0 is no effect.
//
// A fourth, knee_fixture, adds a degree of freedom at the root (ElementType::root_axis):
// the knee clevis, welded to Ground in the base model, slides along one Ground axis
// on a spring-damper, f = -k x - c dx/dt (x the slide, m); stored k x^2 / 2,
// dissipated c (dx/dt)^2. It reports its slide as the quantity
// "<name>.displacement" (m). k = 0 is the weld, bit for bit.
//
// A fifth, knee_pivot, is its rotational twin (ElementType::root_pivot): the clevis turns
// about a Ground axis through the mount, moment -k q - c dq/dt (q in rad, reported as
// "<name>.displacement").
//
// A sixth, pad_bottoming, is a contact law of its own: a foot pad that stiffens as it is
// compressed (its foam bottoming out), a force f_ref (d / d_ref)^n beside the pad's
// Hertz contact, d the pad sphere's penetration of the impactor's face plane (the pad's
// radius from its pad_contact element, its site named as there), along the face normal; stored
// f_ref d_ref (d / d_ref)^(n+1) / (n+1). f_ref = 0 is no element.
//
// Built as libthorlx_bushing_damper.so; a model file uses it with
//   <thorlx:plugin name="bushing" library="thorlx_bushing_damper" source="..."/>
//   <thorlx:force type="bushing_damper" name="tibia_bushing_damper" joint="tibia_slider">
//     <thorlx:param name="damping" value="0" unit="N*s/m" source="..."/>
//   </thorlx:force>

#include <algorithm>
#include <cmath>

#include "thorlx/effect_plugin.h"

namespace {

using namespace SimTK;

class BushingDamper : public thorlx::ForceElement {
public:
    BushingDamper(std::string name, const MobilizedBody& joint, double damping)
        : ForceElement(std::move(name)), joint_(joint), c_(damping) {}

    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const override {
        joint_.applyOneMobilityForce(s, 0, -c_ * joint_.getOneU(s, 0), mobilityForces);
    }
    Real calcPotentialEnergy(const State&) const override { return 0; }
    Real calcDissipatedPower(const State& s) const override { return c_ * square(joint_.getOneU(s, 0)); }

private:
    MobilizedBody joint_;
    double c_;
};

class BushingSpring : public thorlx::ForceElement {
public:
    BushingSpring(std::string name, const MobilizedBody& joint, thorlx::TabulatedCurve force)
        : ForceElement(std::move(name)), joint_(joint), F_(std::move(force)) {}

    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const override {
        joint_.applyOneMobilityForce(s, 0, -F_.value(joint_.getOneQ(s, 0)), mobilityForces);
    }
    Real calcPotentialEnergy(const State& s) const override { return F_.integralFromZero(joint_.getOneQ(s, 0)); }

private:
    MobilizedBody joint_;
    thorlx::TabulatedCurve F_;
};

class KneeFixture : public thorlx::ForceElement {
public:
    KneeFixture(std::string name, const MobilizedBody& root, double k, double c, bool dissipation)
        : ForceElement(std::move(name)), root_(root), k_(k), c_(dissipation ? c : 0) {}

    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const override {
        root_.applyOneMobilityForce(s, 0, -k_ * root_.getOneQ(s, 0) - c_ * root_.getOneU(s, 0), mobilityForces);
    }
    Real calcPotentialEnergy(const State& s) const override { return 0.5 * k_ * square(root_.getOneQ(s, 0)); }
    Real calcDissipatedPower(const State& s) const override { return c_ * square(root_.getOneU(s, 0)); }
    std::vector<thorlx::ElementQuantity> quantities() const override {
        return {{"displacement", [this](const State& s) { return root_.getOneQ(s, 0); }}};
    }

private:
    MobilizedBody root_;
    double k_, c_;
};

class PadBottoming : public thorlx::ForceElement {
public:
    PadBottoming(std::string name, const MobilizedBody& pad, const Vec3& p_BC, double radius, const MobilizedBody& impactor,
                 double f_ref, double d_ref, double n)
        : ForceElement(std::move(name)), pad_(pad), impactor_(impactor), p_BC_(p_BC), r_(radius), f_(f_ref), d_(d_ref), n_(n) {}

    // The penetration of the face plane (the impactor's x = 0 plane, normal +x) and the
    // contact point on the face.
    Real penetration(const State& s, Vec3& p_G, Vec3& n_G) const {
        n_G = impactor_.getBodyRotation(s) * Vec3(1, 0, 0);
        const Vec3 c_G = pad_.findStationLocationInGround(s, p_BC_);
        const Real h = ~(c_G - impactor_.getBodyOriginLocation(s)) * n_G;
        p_G = c_G - h * n_G;
        return r_ - h;
    }
    void calcForce(const State& s, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&, Vector&) const override {
        Vec3 p_G, n_G;
        const Real d = penetration(s, p_G, n_G);
        if (d <= 0) return;
        const Vec3 F = f_ * std::pow(d / d_, n_) * n_G;  // on the pad, away from the face
        pad_.applyForceToBodyPoint(s, pad_.findStationAtGroundPoint(s, p_G), F, bodyForces);
        impactor_.applyForceToBodyPoint(s, impactor_.findStationAtGroundPoint(s, p_G), -F, bodyForces);
    }
    Real calcPotentialEnergy(const State& s) const override {
        Vec3 p_G, n_G;
        const Real d = penetration(s, p_G, n_G);
        return d <= 0 ? 0 : f_ * d_ * std::pow(d / d_, n_ + 1) / (n_ + 1);
    }

private:
    MobilizedBody pad_, impactor_;
    Vec3 p_BC_;
    double r_, f_, d_, n_;
};

}  // namespace

THORLX_EFFECT_PLUGIN(registry) {
    thorlx::ElementType bottoming;
    bottoming.type = "pad_bottoming";
    bottoming.description = "a foot pad stiffening as it is compressed: f_ref (d / d_ref)^n beside its contact";
    bottoming.parameters = {{"force_at_reference", "N"}, {"reference_penetration", "m"}, {"exponent", "1"}};
    bottoming.attributes = {"contact", "site"};
    bottoming.build = [](const thorlx::ElementBuildContext& c) -> thorlx::ForceElement* {
        const double f = c.parameter("force_at_reference", 0), d = c.parameter("reference_penetration", 1e-6, 0.1),
                     n = c.parameter("exponent", 1, 10);
        const thorlx::ForceElementDescription* pad = c.model().findForce(c.element().ref("contact"));
        if (!pad || pad->type != "pad_contact")
            c.fail("attribute 'contact': '" + c.element().ref("contact") + "' is not a pad_contact of this model");
        const MobilizedBody* impactor = c.impactorBody();
        if (f == 0 || !impactor) return nullptr;
        // The pad's sphere: at its site (the pad_contact's site), of its radius.
        if (c.element().ref("site") != pad->ref("site"))
            c.fail("attribute 'site': '" + c.element().ref("site") + "' is not the site of contact '" + pad->name + "' (" +
                   pad->ref("site") + ")");
        Transform X_BS;
        const MobilizedBody& body = c.siteBody("site", X_BS);
        return new PadBottoming(c.element().name, body, X_BS.p(), pad->value("radius"), *impactor, f, d, n);
    };
    registry.add(bottoming);

    thorlx::ElementType fixture;
    fixture.type = "knee_fixture";
    fixture.description = "a compliant knee fixture: the knee slides along a Ground axis on a spring-damper";
    fixture.parameters = {{"stiffness", "N/m"}, {"damping", "N*s/m"}};
    fixture.attributes = {"axis"};
    fixture.root_axis = [](const thorlx::ElementContext& c) -> Vec3 {
        if (c.parameter("stiffness", 0) == 0) return Vec3(0);  // zero strength: welded
        const std::string& axis = c.element().ref("axis");
        if (axis != "x" && axis != "y" && axis != "z") c.fail("attribute 'axis' must be x, y or z, got '" + axis + "'");
        return axis == "x" ? Vec3(1, 0, 0) : axis == "y" ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
    };
    fixture.build = [](const thorlx::ElementBuildContext& c) -> thorlx::ForceElement* {
        const double k = c.parameter("stiffness", 0), damping = c.parameter("damping", 0);
        if (k == 0) return nullptr;
        return new KneeFixture(c.element().name, c.rootBody(), k, damping, c.options().dissipation);
    };
    registry.add(fixture);

    // A fifth, knee_pivot: the same fixture turning about a Ground axis through the mount
    // (ElementType::root_pivot): moment -k q - c dq/dt, q in rad; k = 0 is the weld.
    thorlx::ElementType pivot;
    pivot.type = "knee_pivot";
    pivot.description = "a knee fixture that turns: the knee clevis rotates about a Ground axis on a torsion spring-damper";
    pivot.parameters = {{"stiffness", "N*m/rad"}, {"damping", "N*m*s/rad"}};
    pivot.attributes = {"axis"};
    pivot.root_pivot = [](const thorlx::ElementContext& c) -> Vec3 {
        if (c.parameter("stiffness", 0) == 0) return Vec3(0);  // zero strength: welded
        const std::string& axis = c.element().ref("axis");
        if (axis != "x" && axis != "y" && axis != "z") c.fail("attribute 'axis' must be x, y or z, got '" + axis + "'");
        return axis == "x" ? Vec3(1, 0, 0) : axis == "y" ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
    };
    pivot.build = [](const thorlx::ElementBuildContext& c) -> thorlx::ForceElement* {
        const double k = c.parameter("stiffness", 0), damping = c.parameter("damping", 0);
        if (k == 0) return nullptr;
        return new KneeFixture(c.element().name, c.rootBody(), k, damping, c.options().dissipation);
    };
    registry.add(pivot);

    thorlx::ElementType spring;
    spring.type = "bushing_spring";
    spring.description = "the elastic force of a bushing on a joint, a tabulated curve: f = -F(q)";
    spring.parameters = {{"scale", "1"}};
    spring.attributes = {"joint"};
    spring.curves = {"force"};
    spring.build = [](const thorlx::ElementBuildContext& c) -> thorlx::ForceElement* {
        const double scale = c.parameter("scale", 0);
        thorlx::TabulatedCurve F = c.curve("force");
        if (!F.isNonDecreasing() || std::abs(F.value(0)) > 1e-9) c.fail("curve 'force' must pass through (0, 0) and not decrease");
        const MobilizedBody* joint = c.jointBody("joint");
        if (scale == 0 || !joint) return nullptr;  // zero strength or a locked joint: none
        const thorlx::CurveTable& t = c.element().curve("force");
        std::vector<double> y = t.y;
        for (double& v : y) v *= scale;
        return new BushingSpring(c.element().name, *joint, thorlx::TabulatedCurve(t.x, y));
    };
    registry.add(spring);

    thorlx::ElementType saturation;
    saturation.type = "amplifier_saturation";
    saturation.description = "a channel's amplifier saturating: the recorded reading clipped at +-limit";
    saturation.parameters = {{"limit", "N"}};
    saturation.attributes = {"quantity"};
    saturation.build = [](const thorlx::ElementBuildContext& c) -> thorlx::ForceElement* {
        c.parameter("limit", 0);  // checked when the leg is built; the effect is on the reading
        return nullptr;
    };
    saturation.reading = [](const thorlx::ElementContext& c, double) -> thorlx::ReadingFilter {
        const double limit = c.parameter("limit", 0);
        if (limit == 0) return {};  // zero strength: the reading itself
        return [limit](double, double v) { return std::clamp(v, -limit, limit); };
    };
    registry.add(saturation);

    thorlx::ElementType damper;
    damper.type = "bushing_damper";
    damper.description = "viscous damping of an elastomer bushing on a joint: f = -c u";
    damper.parameters = {{"damping", "N*s/m"}};
    damper.attributes = {"joint"};
    damper.build = [](const thorlx::ElementBuildContext& c) -> thorlx::ForceElement* {
        const double damping = c.parameter("damping", 0);
        const MobilizedBody* joint = c.jointBody("joint");
        // Zero strength, a locked joint or a conservative run: no element at all.
        if (damping == 0 || !joint || !c.options().dissipation) return nullptr;
        return new BushingDamper(c.element().name, *joint, damping);
    };
    registry.add(damper);
}
