// The FMU's variable table (fmu_variables.h).

#include "fmu_variables.h"

#include <cstdio>

namespace thorlx::fmu {
namespace {

// The leg quantities the FMU reports, in this order (names: docs/channels.md; their units
// and descriptions come from the channel table). The main J211 / ISO-MME channels: both
// tibia load cells, the accelerometers, the ankle's angles, rates and moments, the tibia
// compliance, the Achilles cable and the energy ledger.
const char* const kQuantities[] = {
    "upper_load_cell.Fx", "upper_load_cell.Fz", "upper_load_cell.Mx", "upper_load_cell.My",
    "lower_load_cell.Fx", "lower_load_cell.Fy", "lower_load_cell.Fz", "lower_load_cell.Mx", "lower_load_cell.My",
    "tibia_accelerometer.Ax", "tibia_accelerometer.Ay",
    "foot_accelerometer.Ax", "foot_accelerometer.Ay", "foot_accelerometer.Az",
    "ankle_eversion.angle", "ankle_dorsi.angle", "ankle_ie.angle",
    "ankle_eversion.angular_velocity", "ankle_dorsi.angular_velocity", "ankle_ie.angular_velocity",
    "ankle_dorsi.moment_from_lower_load_cell",
    "ankle_dorsi_soft_stop.moment", "ankle_eversion_soft_stop.moment", "ankle_ie_soft_stop.moment",
    "tibia_slider.displacement", "tibia_slider.velocity", "tibia_compliance_spring.force",
    "achilles_cable.tension", "achilles_cable.stretch",
    "energy.kinetic", "energy.stored", "energy.dissipated", "energy.external_work", "energy.balance_error",
};

std::vector<Variable> build() {
    std::vector<Variable> v;
    std::uint32_t next_real = 0, next_string = 0;
    auto add = [&](Variable x) {
        x.value_reference = x.type == Type::Real ? next_real++ : next_string++;
        v.push_back(std::move(x));
    };
    auto param = [&](const char* name, Type type, Role role, const char* unit, const char* start, const char* what) {
        Variable x;
        x.name = name;
        x.type = type;
        x.causality = Causality::Parameter;
        x.role = role;
        x.unit = unit;
        x.start = start;
        x.description = what;
        add(x);
    };
    auto vec = [&](const std::string& prefix, Causality c, Role role, const char* unit, const std::string& what,
                   const char* const* axes) {
        for (int k = 0; k < 3; ++k) {
            Variable x;
            x.name = prefix + axes[k];
            x.causality = c;
            x.role = role;
            x.component = k;
            x.unit = unit;
            if (c == Causality::Input) x.start = "0";
            x.description = what + " (" + (k == 0 ? "X" : k == 1 ? "Y" : "Z") + " in Ground)";
            add(x);
        }
    };

    param("model_file", Type::String, Role::ModelFile, "", "thorlx_left.urdf",
          "Model file (URDF with thorlx extensions). A relative path is taken in the FMU's resources/ folder, "
          "which holds thorlx_left.urdf and thorlx_right.urdf");
    param("foot_load_site", Type::String, Role::FootLoadSite, "", "ball_of_foot",
          "Model site where foot_load acts and whose motion foot_load_point reports (e.g. ball_of_foot, heel_pad)");
    param("solver", Type::String, Role::Solver, "", "rk3",
          "The leg's own integrator: rk-merson, rk3, rk-feldberg, explicit-euler, semi-explicit-euler2, verlet, cpodes");
    param("solver_accuracy", Type::Real, Role::SolverAccuracy, "", "1e-05",
          "Relative accuracy of an error-controlled integrator (unused with a fixed step)");
    param("solver_fixed_step", Type::Real, Role::SolverFixedStep, "s", "1e-05",
          "Fixed integrator step; 0: adaptive, error controlled");
    param("leg_step", Type::Real, Role::LegStep, "s", "0",
          "0: the leg integrates to every communication point. > 0: it advances in whole leg steps only and its "
          "outputs hold in between (sub-cycling for hosts stepping far below the leg's step)");
    param("gravity_z", Type::Real, Role::GravityZ, "m/s**2", "0",
          "Gravity along +Z (J211: down); 9.80665 for a leg standing on Earth");

    const char* const pos_axes[] = {"x", "y", "z"};
    const char* const vel_axes[] = {"vx", "vy", "vz"};
    const char* const force_axes[] = {"Fx", "Fy", "Fz"};
    const char* const moment_axes[] = {"Mx", "My", "Mz"};
    vec("knee.", Causality::Input, Role::KneePosition, "m",
        "Knee clevis origin position at the communication point (orientation fixed as built)", pos_axes);
    vec("knee.", Causality::Input, Role::KneeVelocity, "m/s",
        "Knee clevis origin velocity; the knee moves on at it over the step", vel_axes);
    vec("foot_load.", Causality::Input, Role::FootForce, "N",
        "The host's force on the foot at foot_load_site, held over the step", force_axes);

    vec("knee_wrench.", Causality::Output, Role::KneeMoment, "Nm",
        "Moment the leg applies to the host's knee mount about the clevis origin", moment_axes);
    vec("knee_wrench.", Causality::Output, Role::KneeForce, "N", "Force the leg applies to the host's knee mount",
        force_axes);
    vec("foot_load_point.", Causality::Output, Role::FootPointPosition, "m",
        "Position of foot_load_site (for the host's contact search)", pos_axes);
    vec("foot_load_point.", Causality::Output, Role::FootPointVelocity, "m/s", "Velocity of foot_load_site",
        vel_axes);

    for (const char* q : kQuantities) {
        Variable x;
        x.name = q;
        x.causality = Causality::Output;
        x.role = Role::Quantity;
        add(x);
    }
    return v;
}

// FNV-1a, 64 bit.
std::uint64_t fnv1a(const std::string& s, std::uint64_t h) {
    for (unsigned char c : s) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

}  // namespace

const std::vector<Variable>& variables() {
    static const std::vector<Variable> table = build();
    return table;
}

const Variable* findVariable(Type type, std::uint32_t value_reference) {
    for (const Variable& v : variables())
        if (v.type == type && v.value_reference == value_reference) return &v;
    return nullptr;
}

std::uint32_t variableCount(Type type) {
    std::uint32_t n = 0;
    for (const Variable& v : variables()) n += v.type == type;
    return n;
}

std::string guid() {
    std::string key = std::string(modelIdentifier()) + "|fmi2|cs|";
    for (const Variable& v : variables())
        key += v.name + "," + std::to_string(int(v.type)) + "," + std::to_string(int(v.causality)) + "," +
               std::to_string(v.value_reference) + "," + std::to_string(int(v.role)) + "," +
               std::to_string(v.component) + ";";
    const std::uint64_t a = fnv1a(key, 14695981039346656037ull);
    const std::uint64_t b = fnv1a(key, a ^ 0x9e3779b97f4a7c15ull);
    char text[40];
    std::snprintf(text, sizeof text, "{%08x-%04x-%04x-%04x-%012llx}", unsigned(a >> 32), unsigned((a >> 16) & 0xffff),
                  unsigned(a & 0xffff), unsigned(b >> 48), static_cast<unsigned long long>(b & 0xffffffffffffull));
    return text;
}

}  // namespace thorlx::fmu
