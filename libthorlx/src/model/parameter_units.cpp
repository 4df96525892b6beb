#include "model/parameter_units.h"

#include <cmath>
#include <utility>
#include <vector>

namespace thorlx::model {
namespace {

struct Row { const char* unit; double factor; const char* dimension; };

const double kDeg = M_PI / 180.0;

// Kept as one flat table so a reader sees every accepted spelling at once.
const std::vector<Row>& table() {
    static const std::vector<Row> rows = {
        {"1", 1.0, "1"}, {"-", 1.0, "1"},
        {"m", 1.0, "m"}, {"mm", 1e-3, "m"}, {"cm", 1e-2, "m"},
        {"kg", 1.0, "kg"}, {"g", 1e-3, "kg"}, {"t", 1e3, "kg"},
        {"s", 1.0, "s"}, {"ms", 1e-3, "s"},
        {"1/s", 1.0, "1/s"}, {"Hz", 1.0, "1/s"}, {"kHz", 1e3, "1/s"}, {"1/m", 1.0, "1/m"}, {"1/mm", 1e3, "1/m"},
        {"m/N", 1.0, "m/N"}, {"mm/N", 1e-3, "m/N"}, {"mm/kN", 1e-6, "m/N"},
        {"rad/(N*m)", 1.0, "rad/(N*m)"}, {"deg/(N*m)", kDeg, "rad/(N*m)"},
        {"rad", 1.0, "rad"}, {"deg", kDeg, "rad"},
        {"N", 1.0, "N"}, {"kN", 1e3, "N"},
        {"N*m", 1.0, "N*m"}, {"Nm", 1.0, "N*m"}, {"N.m", 1.0, "N*m"},
        {"N/m", 1.0, "N/m"}, {"N/mm", 1e3, "N/m"}, {"kN/m", 1e3, "N/m"}, {"kN/mm", 1e6, "N/m"},
        {"N/m^1.5", 1.0, "N/m^1.5"}, {"N/mm^1.5", std::pow(1e-3, -1.5), "N/m^1.5"},
        {"N*s/m", 1.0, "N*s/m"}, {"N*s/mm", 1e3, "N*s/m"},
        {"s/m", 1.0, "s/m"},
        {"m/s", 1.0, "m/s"}, {"mm/s", 1e-3, "m/s"},
        {"m/s^2", 1.0, "m/s^2"}, {"m/s**2", 1.0, "m/s^2"}, {"g0", 9.80665, "m/s^2"},
        {"rad/s", 1.0, "rad/s"}, {"deg/s", kDeg, "rad/s"},
        {"N*m/rad", 1.0, "N*m/rad"}, {"N*m/deg", 1.0 / kDeg, "N*m/rad"},
        {"N*m*s/rad", 1.0, "N*m*s/rad"}, {"N*m*s/deg", 1.0 / kDeg, "N*m*s/rad"},
        // The learned joint law's coefficients (thorlx/forces/learned_joint_law.h): SI only.
        {"N*m/rad^2", 1.0, "N*m/rad^2"}, {"N*m/rad^3", 1.0, "N*m/rad^3"}, {"N/m^2", 1.0, "N/m^2"}, {"N/m^3", 1.0, "N/m^3"},
        {"N*m*s/rad^2", 1.0, "N*m*s/rad^2"}, {"N*s/m^2", 1.0, "N*s/m^2"},
        {"N*m*s^2/rad^2", 1.0, "N*m*s^2/rad^2"}, {"N*s^2/m^2", 1.0, "N*s^2/m^2"},
        {"Pa", 1.0, "Pa"}, {"MPa", 1e6, "Pa"},
        {"kg*m^2", 1.0, "kg*m^2"}, {"kg*mm^2", 1e-6, "kg*m^2"},
        {"J", 1.0, "J"},
    };
    return rows;
}

}  // namespace

bool lookupUnit(const std::string& unit, SiUnit& out) {
    for (const auto& r : table())
        if (unit == r.unit) { out = {r.factor, r.dimension}; return true; }
    return false;
}

std::string acceptedUnitsFor(const std::string& dimension) {
    std::string s;
    for (const auto& r : table())
        if (dimension.empty() || dimension == r.dimension) {
            if (!s.empty()) s += ", ";
            s += r.unit;
        }
    return s;
}

}  // namespace thorlx::model
