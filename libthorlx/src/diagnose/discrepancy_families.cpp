#include "thorlx/diagnose/discrepancy_families.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "model/parameter_units.h"

namespace thorlx::diagnose {

namespace {

Parameter siParameter(const std::string& name, double value, const std::string& dimension) {
    Parameter p;
    p.name = name;
    p.value = p.file_value = value;
    p.unit = p.dimension = dimension;
    p.source = "diagnosis: generic discrepancy family";
    return p;
}

ForceElementDescription element(const std::string& type, const std::string& name,
                                std::map<std::string, std::string> refs, const std::vector<Parameter>& params) {
    ForceElementDescription fe;
    fe.type = type;
    fe.name = name;
    fe.refs = std::move(refs);
    for (const Parameter& p : params) fe.params[p.name] = p;
    return fe;
}

// The canonical parameter dimension of a channel unit ("Nm" -> "N*m").
std::string dimensionOf(const std::string& unit) {
    model::SiUnit u;
    return model::lookupUnit(unit, u) ? u.dimension : unit;
}

// A reading's transducer: the quantity's prefix ("lower_load_cell" of "lower_load_cell.My").
std::string transducer(const std::string& quantity) { return quantity.substr(0, quantity.rfind('.')); }

// Coefficient dimension of y picked up by x: unit(x)/unit(y) for load-cell forces and moments.
bool crossTalkDimension(const std::string& x, const std::string& y, std::string& dim, double& probe, double& bound) {
    const bool xm = x == "N*m", ym = y == "N*m", xf = x == "N", yf = y == "N";
    if (!(xm || xf) || !(ym || yf)) return false;
    if (xm == ym) { dim = "1"; probe = 0.01; bound = 0.3; }          // force from force, moment from moment
    else if (xm) { dim = "m"; probe = 1e-3; bound = 0.05; }          // a moment reading picking up a force: lever arm
    else { dim = "1/m"; probe = 0.1; bound = 20; }                   // a force reading picking up a moment
    return true;
}

}  // namespace

std::vector<CandidateEffect> discrepancyFamilies(const ModelDescription& model,
                                                 const std::vector<MeasuredQuantity>& measured,
                                                 const FamilyOptions& o) {
    std::vector<CandidateEffect> out;
    auto add = [&](const std::string& family, const std::string& where_id, const std::string& description,
                   ForceElementDescription fe, const std::string& param, double probe, double lower, double upper,
                   const std::string& kind, const std::string& where) {
        CandidateEffect e;
        e.name = family + ":" + where_id;
        e.description = description;
        e.strength = ParameterPath{fe.name, param}.str();
        e.probe = probe;
        e.lower = lower;
        e.upper = upper;
        e.kind = kind;
        e.where = where;
        e.family = family;
        e.adds.push_back(std::move(fe));
        out.push_back(std::move(e));
    };

    // Parallel spring, damper and Coulomb friction at every moving joint. Probes small
    // against the leg's loads (a few N m / N), as for the catalogue's effects.
    for (const JointDescription& j : model.joints) {
        if (j.type == JointType::Fixed) continue;
        const bool rev = j.type == JointType::Revolute;
        const std::string k = rev ? "N*m/rad" : "N/m", c = rev ? "N*m*s/rad" : "N*s/m", f = rev ? "N*m" : "N";
        const std::string where = "joint " + j.name;
        add("parallel_stiffness", j.name, "a spring in parallel with " + where,
            element("joint_spring", "family_" + j.name + "_stiffness", {{"joint", j.name}},
                    {siParameter("stiffness", 0, k), siParameter("damping", 0, c)}),
            "stiffness", rev ? 5.0 : 5e4, 0.0, rev ? 2000.0 : 2e7, "stiffness", where);  // joint_spring refuses k < 0
        add("parallel_damping", j.name, "a damper in parallel with " + where,
            element("joint_spring", "family_" + j.name + "_damping", {{"joint", j.name}},
                    {siParameter("stiffness", 0, k), siParameter("damping", 0, c)}),
            "damping", rev ? 0.2 : 50, 0, rev ? 50.0 : 5e4, "damping", where);
        add("coulomb_friction", j.name, "Coulomb friction in " + where,
            element("joint_friction", "family_" + j.name + "_friction", {{"joint", j.name}},
                    {siParameter("coulomb", 0, f), siParameter("viscous", 0, c),
                     siParameter("slip_velocity", rev ? 0.05 : 0.005, rev ? "rad/s" : "m/s")}),
            "coulomb", rev ? 0.5 : 20, 0, rev ? 50.0 : 2000.0, "friction", where);
    }

    // (A joint's axis as built, joint_axis_tilt, is no family. Its residual is far from
    // linear in the tilt and rugged: for the dorsi axis 4.3 deg off, every scanned tilt of
    // +-0.015, +-0.04 and +-0.1 rad about e1 and e2 left more residual than the base, and
    // even a deep scan (the base refitted at each tilt, fourteenth session) of +-0.03 and
    // +-0.08 rad found 0.08 about e1 best at 70 % of the base cost, and the refit of both
    // angles from there stopped at 21 % (1,025 times the floor, 0.0799 rad for a truth of
    // 0.075): the eversion and I/E pins, driven off their stops by the tilt, ring out of
    // phase with the data except within a few mrad of the truth. Nine such families cost
    // 36 base fits, 4 minutes a diagnosis. docs/diagnose.md, "Generic discrepancy families".)

    // Series compliance of the knee fixture: a stiff spring (10 MN/m at the probe)
    // between Ground and the knee clevis along each axis, lightly damped.
    if (o.knee_mount_welded)
        for (const char* axis : {"x", "y", "z"}) {
            const std::string a(axis);
            add("series_compliance", "knee_mount_" + a,
                "a compliant knee fixture along Ground " + a + " (spring-damper in series with the mount)",
                element("mount_compliance", "family_knee_mount_" + a, {{"axis", a}},
                        {siParameter("compliance", 0, "m/N"), siParameter("damping_ratio", 0.2, "1")}),
                "compliance", 1e-7, 0, 1e-5, "series stiffness", "knee mount (" + a + ")");
            // The fixture's mode moves with its compliance (about 240 Hz at the probe, 55 Hz
            // at 2e-6 m/N with the leg's 4.3 kg): a response far from linear.
            out.back().scan = {3e-7, 1e-6, 3e-6};
            out.back().check_step = true;
        }
    // The same fixture giving in rotation (mount_pivot_compliance): the knee clevis turns
    // about a Ground axis through the mount on a torsion spring. A fit without it takes
    // the give up in the tibia spring and the heel pad (+50 %, -40 % in the zoo's pivot_y):
    // a deep scan, the base refitted at each compliance; and the 0.1 ms RK3 step of the
    // residuals cannot follow it (check_step: CrashTestResidual::settleStep).
    if (o.knee_mount_welded)
        for (const char* axis : {"x", "y", "z"}) {
            const std::string a(axis);
            add("pivot_compliance", "knee_mount_r" + a,
                "a knee fixture turning about Ground " + a + " (a torsion spring-damper in series with the mount)",
                element("mount_pivot_compliance", "family_knee_mount_r" + a, {{"axis", a}},
                        {siParameter("compliance", 0, "rad/(N*m)"), siParameter("damping_ratio", 0.2, "1")}),
                "compliance", 1e-5, 0, 1e-3, "series stiffness", "knee mount (r" + a + ")");
            out.back().scan = {1e-5, 3e-5, 1e-4};
            out.back().scan_refits = true;
            out.back().check_step = true;
            // Its damping ratio a shape parameter (a clamp's losses are not known): fitted at
            // each scanned compliance and in the refit.
            const std::string name = "family_knee_mount_r" + a;
            out.back().refit_parameters = {{ParameterPath{name, "compliance"}.str(), 1, 0, 1e-3, false},
                                           {ParameterPath{name, "damping_ratio"}.str(), 0.2, 0.01, 2, true}};
        }

    // Ankle stops: free play, a shift of the curve, each side's scale.
    for (const ForceElementDescription& fe : model.forces) {
        if (fe.type != "ankle_soft_stop") continue;
        const std::string joint = fe.refs.count("joint") ? fe.refs.at("joint") : fe.name;
        auto deviation = [&](const std::string& what) {
            return element("soft_stop_deviation", "family_" + fe.name + "_" + what, {{"stop", fe.name}},
                           {siParameter("free_play", 0, "rad"), siParameter("shift", 0, "rad"),
                            siParameter("positive_scale_error", 0, "1"), siParameter("negative_scale_error", 0, "1")});
        };
        const std::string where = "stop " + fe.name + " (joint " + joint + ")";
        add("stop_free_play", fe.name, "free play (a dead band) before " + where + " engages", deviation("free_play"),
            "free_play", 0.01, 0, 0.2, "free play", where);
        add("stop_shift", fe.name, "the zero of " + where + " shifted", deviation("shift"), "shift", 0.01, -0.2, 0.2,
            "offset", where);
        add("stop_scale_positive", fe.name, "the positive side of " + where + " stiffer or softer",
            deviation("positive_scale"), "positive_scale_error", 0.05, -0.9, 3, "stiffness", where + ", positive side");
        add("stop_scale_negative", fe.name, "the negative side of " + where + " stiffer or softer",
            deviation("negative_scale"), "negative_scale_error", 0.05, -0.9, 3, "stiffness", where + ", negative side");
    }

    // Bodies: a mass error of every link, in two forms: mass and inertia scaled alike (a
    // density error), and the mass alone (a mass at the centre of mass).
    for (const LinkDescription& l : model.links) {
        if (!(l.mass > 0)) continue;
        add("mass_error", l.name, "the mass (and inertia) of link " + l.name + " off",
            element("link_mass_error", "family_" + l.name + "_mass", {{"link", l.name}}, {siParameter("scale_error", 0, "1")}),
            "scale_error", 0.05, -0.5, 1, "inertia", "link " + l.name);
        add("point_mass", l.name, "a mass added at the centre of mass of link " + l.name + " (its inertia as filed)",
            element("link_point_mass", "family_" + l.name + "_point_mass", {{"link", l.name}}, {siParameter("mass_fraction", 0, "1")}),
            "mass_fraction", 0.05, -0.5, 1, "inertia", "link " + l.name);
    }

    // Bodies that ring: a share of a link's mass on a spring-damper of its own along each
    // of the link's axes (a loose part, a bracket on a flexible arm), in two bands of
    // frequency (a resonance far from linear in its frequency: the refit moves the
    // frequency and the damping from the band's, the screened share the start of the mass).
    for (const LinkDescription& l : model.links) {
        if (!(l.mass >= 0.05)) continue;  // a part of a few grams does not ring in these channels
        for (const char* axis : {"x", "y", "z"})
            for (const double band : {120.0, 400.0}) {
                const std::string id = l.name + "_" + axis + "_" + std::to_string(int(band)) + "hz";
                const ForceElementDescription fe =
                    element("attached_oscillator", "family_" + id + "_oscillator", {{"link", l.name}, {"axis", axis}},
                            {siParameter("mass_fraction", 0, "1"), siParameter("frequency", band, "1/s"),
                             siParameter("damping_ratio", 0.1, "1")});
                add("attached_oscillator", id,
                    "a part of link " + l.name + " ringing along its " + axis + " axis (about " + std::to_string(int(band)) + " Hz)",
                    fe, "mass_fraction", 0.05, 0, 0.9, "oscillator", "link " + l.name + " (" + axis + ")");
                // Away from the band the linear read-out of the share overshoots (a share
                // of 3.9 for a true 0.27 at 169 Hz in the 400 Hz band): two shares scanned.
                out.back().scan = {0.1, 0.3};
                out.back().refit_parameters = {
                    {ParameterPath{fe.name, "mass_fraction"}.str(), 1, 0, 0.9, false},  // the size
                    {ParameterPath{fe.name, "frequency"}.str(), band, band / 3, band * 3, true},
                    {ParameterPath{fe.name, "damping_ratio"}.str(), 0.1, 0.005, 1, true}};
            }
    }

    // Contacts: the stiffness scale and the damping of every pad.
    for (const ForceElementDescription& fe : model.forces) {
        if (fe.type != "pad_contact") continue;
        auto deviation = [&](const std::string& what) {
            return element("contact_deviation", "family_" + fe.name + "_" + what, {{"contact", fe.name}},
                           {siParameter("stiffness_scale_error", 0, "1"), siParameter("damping_error", 0, "s/m")});
        };
        add("contact_stiffness", fe.name, "the stiffness of contact " + fe.name + " off", deviation("stiffness"),
            "stiffness_scale_error", 0.05, -0.8, 4, "stiffness", "contact " + fe.name);
        add("contact_damping", fe.name, "the damping of contact " + fe.name + " off", deviation("damping"), "damping_error",
            0.02, -0.5, 2, "damping", "contact " + fe.name);
        // A law of compression stiffer than Hertz's: a term in d^3 beside k d^1.5 (a pad
        // that bottoms out, a rubber's hyperelastic stiffening), its strength the force's
        // increase at 5 mm, where the bundled tests' pads are compressed most.
        // The refit moves the power too (from 1.5, a d^3 term, within 0.5 ... 4: d^2 ... d^5.5):
        // a law of compression, not one form of it.
        const std::string sname = "family_" + fe.name + "_stiffening";
        add("contact_stiffening", fe.name, "contact " + fe.name + " stiffening with its compression (a d^(1.5+p) term)",
            element("contact_stiffening", sname, {{"contact", fe.name}},
                    {siParameter("stiffening", 0, "1"), siParameter("reference_penetration", 0.005, "m"),
                     siParameter("power", 1.5, "1")}),
            "stiffening", 0.05, 0, 20, "stiffening", "contact " + fe.name);
        out.back().refit_parameters = {{ParameterPath{sname, "stiffening"}.str(), 1, 0, 20, false},
                                       {ParameterPath{sname, "power"}.str(), 1.5, 0.5, 4, true}};
    }

    // The test set-up: the impactor's mass and speed. (Not the impact point: the face is
    // flat and wider than the pads, so a shift along it changes nothing the leg feels.)
    if (o.has_impactor) {
        auto deviation = [&](const std::string& what) {
            return element("impactor_deviation", "family_impactor_" + what, {},
                           {siParameter("mass_error", 0, "kg"), siParameter("speed_error", 0, "m/s"),
                            siParameter("aim_offset_x", 0, "m"), siParameter("aim_offset_y", 0, "m")});
        };
        add("setup", "impactor_mass", "the impactor's mass off", deviation("mass"), "mass_error", 0.05, -2, 5, "inertia",
            "impactor (test set-up)");
        add("setup", "impactor_speed", "the impact speed off", deviation("speed"), "speed_error", 0.05, -1, 1, "offset",
            "impactor (test set-up)");
        // The same errors as fractions of each test's own mass and speed: one value for
        // tests with different impactors (a scale read 2 % high weighs every mass 2 % high).
        auto fraction = [&](const std::string& what) {
            return element("impactor_scale_error", "family_impactor_" + what + "_fraction", {},
                           {siParameter("mass_fraction", 0, "1"), siParameter("speed_fraction", 0, "1")});
        };
        add("setup", "impactor_mass_fraction", "the impactor's mass off by the same fraction in every test",
            fraction("mass"), "mass_fraction", 0.01, -0.5, 1, "inertia", "impactor (test set-up)");
        add("setup", "impactor_speed_fraction", "the impact speed off by the same fraction in every test",
            fraction("speed"), "speed_fraction", 0.01, -0.3, 0.3, "offset", "impactor (test set-up)");
    }

    // A transducer's own dynamics on all its channels at once (a triaxial accelerometer's
    // lag is one lag of its three axes, its low-pass one low-pass): one parameter where
    // the per-channel families below need one for each axis, and so look worse by the
    // information criterion even when they reach the same cost.
    std::map<std::string, int> channels_of;
    for (const MeasuredQuantity& m : measured)
        if (m.quantity.find("_from_") == std::string::npos && m.quantity.find('.') != std::string::npos)
            ++channels_of[transducer(m.quantity)];
    for (const auto& entry : channels_of) {
        const std::string& tr = entry.first;  // a name, not a structured binding: a lambda below captures it (clang 14)
        if (entry.second < 2) continue;
        const std::string where = "transducer " + tr + " (every channel)";
        auto dynamics = [&](const std::string& what) {
            return element("sensor_dynamics", "family_" + tr + "_" + what, {{"quantity", tr}},
                           {siParameter("lag", 0, "s"), siParameter("time_constant", 0, "s")});
        };
        add("sensor_lag", tr, "a lag of every channel of " + tr, dynamics("lag"), "lag", 1e-4, 0, 0.01, "lag", where);
        add("sensor_lowpass", tr, "an extra low-pass on every channel of " + tr, dynamics("lowpass"), "time_constant",
            2e-4, 0, 0.02, "low-pass", where);
    }

    // Instruments: gain and offset of every measured channel, cross-talk within a transducer.
    for (const MeasuredQuantity& m : measured) {
        // A reading computed from others (the dorsi moment from the lower cell) carries
        // their errors; it has no instrument of its own.
        if (m.quantity.find("_from_") != std::string::npos) continue;
        const std::string id = m.quantity, dim = dimensionOf(m.unit), where = "channel " + m.quantity;
        const std::string safe = [&] { std::string s = id; std::replace(s.begin(), s.end(), '.', '_'); return s; }();
        auto calibration = [&](const std::string& what) {
            return element("sensor_calibration", "family_" + safe + "_" + what, {{"quantity", m.quantity}},
                           {siParameter("offset", 0, dim), siParameter("gain_error", 0, "1")});
        };
        add("sensor_gain", id, "a gain error of " + where, calibration("gain"), "gain_error", 0.01, -0.3, 0.3, "gain", where);
        auto dynamics = [&](const std::string& what) {
            return element("sensor_dynamics", "family_" + safe + "_" + what, {{"quantity", m.quantity}},
                           {siParameter("lag", 0, "s"), siParameter("time_constant", 0, "s")});
        };
        add("sensor_lag", id, "a lag of " + where, dynamics("lag"), "lag", 1e-4, 0, 0.01, "lag", where);
        add("sensor_lowpass", id, "an extra low-pass on " + where, dynamics("lowpass"), "time_constant", 2e-4, 0, 0.02,
            "low-pass", where);
        const double peak = m.peak > 0 ? m.peak : 1;
        add("sensor_offset", id, "an offset of " + where, calibration("offset"), "offset", 0.01 * peak, -0.3 * peak,
            0.3 * peak, "offset", where);
        for (const MeasuredQuantity& s : measured) {
            if (&s == &m || transducer(s.quantity) != transducer(m.quantity)) continue;
            std::string cdim;
            double probe = 0, bound = 0;
            if (!crossTalkDimension(dim, dimensionOf(s.unit), cdim, probe, bound)) continue;
            const std::string src = s.quantity.substr(s.quantity.rfind('.') + 1);
            add("cross_talk", id + "<-" + src, "part of " + s.quantity + " read by " + m.quantity,
                element("sensor_cross_talk", "family_" + safe + "_from_" + src, {{"quantity", m.quantity}, {"source", s.quantity}},
                        {siParameter("coefficient", 0, cdim)}),
                "coefficient", probe, -bound, bound, "cross-talk", where + " (from " + s.quantity + ")");
        }
    }
    return out;
}

}  // namespace thorlx::diagnose
