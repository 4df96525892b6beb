#pragma once
/// @file fmu_variables.h
/// The FMU's variables: the one table both the FMU (fmi2Get/Set*) and the
/// modelDescription.xml generator (thorlx-fmu-describe) read, so the two cannot
/// disagree. Value references are assigned here, per type, in table order.
///
/// Depends on nothing of libthorlx: the generator and the FMU share it as is.

#include <cstdint>
#include <string>
#include <vector>

namespace thorlx::fmu {

enum class Type { Real, String };
enum class Causality { Parameter, Input, Output };

/// What a variable is to the FMU: where fmi2Set* stores it, where fmi2Get* reads it.
enum class Role {
    // parameters (fixed: set before fmi2ExitInitializationMode)
    ModelFile,
    FootLoadSite,
    Solver,
    SolverAccuracy,
    SolverFixedStep,
    LegStep,
    GravityZ,
    // inputs (continuous; component 0..2 = x, y, z)
    KneePosition,
    KneeVelocity,
    FootForce,
    // outputs
    KneeMoment,     ///< component 0..2 of the knee wrench's moment
    KneeForce,      ///< component 0..2 of the knee wrench's force
    FootPointPosition,
    FootPointVelocity,
    Quantity,       ///< a leg quantity by name (docs/channels.md)
};

struct Variable {
    std::uint32_t value_reference = 0;  ///< unique per type
    std::string name;                   ///< FMI "structured" name; for Quantity the quantity's own name
    Type type = Type::Real;
    Causality causality = Causality::Output;
    Role role = Role::Quantity;
    int component = 0;
    std::string unit;         ///< empty for Quantity outputs: the generator takes it from the channel table
    std::string start;        ///< parameters and inputs: the start value as written in the XML
    std::string description;  ///< empty for Quantity outputs: from the channel table
};

/// All variables, in modelDescription.xml order.
const std::vector<Variable>& variables();
/// The variable of a type and value reference, or nullptr.
const Variable* findVariable(Type type, std::uint32_t value_reference);
/// How many variables of a type (their value references are 0 .. count - 1).
std::uint32_t variableCount(Type type);

/// The FMU's modelIdentifier: the shared library's name and the CoSimulation element's.
inline const char* modelIdentifier() { return "thorlx_leg"; }

/// The GUID, a hash of what the binary and its modelDescription.xml must agree on: every
/// variable's name, type, causality, value reference and role. Both the FMU (checking
/// fmi2Instantiate's fmuGUID) and the generator compute it from this table.
std::string guid();

}  // namespace thorlx::fmu
