#pragma once
/// @file fmu_component.h
/// One FMU instance (an fmi2Component): the FMI 2.0 co-simulation state machine over a
/// thorlx::embed::LegInstance, its parameters and inputs, and its logger.
///
/// Every method that fmi2_functions.cpp calls may throw: thorlx::Error and EmbedError for
/// the leg's failures, FmuError for misuse (wrong state, unknown value reference, bad
/// value). The C layer catches them all and reports them through the logger.

#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "fmi2/fmi2Functions.h"
#include "fmu_variables.h"
#include "thorlx/embed/leg_instance.h"

namespace thorlx::fmu {

/// Misuse of the FMI interface: the message names the function and says what to do instead.
class FmuError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class Component {
public:
    enum class State { Instantiated, InitializationMode, StepMode, Terminated, Error };

    /// resources: the FMU's resources/ folder as a local path (fmuResourceLocation decoded).
    Component(std::string instance_name, std::string resources, const fmi2CallbackFunctions& callbacks,
              bool logging_on);
    ~Component();

    // ---- logging -----------------------------------------------------------------------
    /// Through the host's logger; errors always, warnings and calls when their category is on.
    void log(fmi2Status status, const std::string& category, const std::string& message) const;
    void logCall(const std::string& message) const;
    void setDebugLogging(bool on, std::size_t n, const fmi2String categories[]);

    // ---- the state machine ---------------------------------------------------------------
    State state() const { return state_; }
    /// After a failure inside the leg: only fmi2Get*, fmi2Reset and fmi2FreeInstance make sense.
    void enterErrorState() { state_ = State::Error; }
    void setupExperiment(bool tolerance_defined, double tolerance, double start_time, bool stop_time_defined,
                         double stop_time);
    void enterInitializationMode();
    void exitInitializationMode();
    void doStep(double current_communication_point, double communication_step_size);
    void terminate();
    /// Back to the state after fmi2Instantiate: parameters and inputs at their start values.
    void reset();

    // ---- values ------------------------------------------------------------------------
    void setReal(const fmi2ValueReference vr[], std::size_t n, const fmi2Real value[]);
    void getReal(const fmi2ValueReference vr[], std::size_t n, fmi2Real value[]);
    void setString(const fmi2ValueReference vr[], std::size_t n, const fmi2String value[]);
    /// The pointers stay valid until the next call on this instance.
    void getString(const fmi2ValueReference vr[], std::size_t n, fmi2String value[]);

    /// The time of the last communication point reached (fmi2LastSuccessfulTime).
    double time() const { return time_; }

private:
    void resetValues();
    /// The leg for the current parameters, built when missing or after a parameter changed.
    embed::LegInstance& ensureLeg();
    /// The inputs as the leg's knee target (for leg time t_end, moving on at the input
    /// velocity) and foot load.
    void applyInputs(double t_end_leg, double step);
    double output(const Variable& v) const;
    std::string resolveModelFile() const;
    const Variable& lookup(Type type, fmi2ValueReference vr, const char* fn) const;
    void requireState(const char* fn, std::initializer_list<State> allowed, const char* what) const;

    std::string instance_name_;
    std::string resources_;
    fmi2CallbackFunctions callbacks_;
    bool logging_on_;
    std::set<std::string> categories_;  // enabled besides logStatusError

    State state_ = State::Instantiated;
    double start_time_ = 0, time_ = 0, stop_time_ = 0;
    bool stop_time_defined_ = false;

    std::vector<double> reals_;          // parameters and inputs by value reference; outputs unused
    std::vector<std::string> strings_;   // by value reference
    std::vector<std::string> returned_;  // fmi2GetString's storage

    std::unique_ptr<embed::LegInstance> leg_;
    bool leg_stale_ = true;  // a parameter changed since leg_ was built
    int foot_link_ = -1;
    SimTK::Vec3 foot_point_{0};
    std::vector<int> quantity_index_;  // per variable (table order): LegInstance quantity, or -1
};

/// The path of a file: URI (file:///a/b, file:/a/b, file://localhost/a/b, percent-escapes
/// decoded) as a local path; a plain path is returned as is. Throws FmuError for another scheme.
std::string localPathOfUri(const std::string& uri);

}  // namespace thorlx::fmu
