// One FMU instance over a LegInstance (fmu_component.h).

#include "fmu_component.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "thorlx/channel_table.h"
#include "thorlx/model_description.h"

namespace thorlx::fmu {
namespace {

std::string num(double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
}

const char* stateName(Component::State s) {
    switch (s) {
    case Component::State::Instantiated: return "instantiated";
    case Component::State::InitializationMode: return "initialization mode";
    case Component::State::StepMode: return "step mode";
    case Component::State::Terminated: return "terminated";
    case Component::State::Error: return "error (after a failure of the leg: fmi2Reset or fmi2FreeInstance)";
    }
    return "unknown";
}

const char* const kCategories[] = {"logStatusError", "logStatusWarning", "logCalls"};

// Two communication times are the same point when they differ by rounding only.
bool samePoint(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::max(std::abs(a), std::abs(b))); }

int hexDigit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

}  // namespace

std::string localPathOfUri(const std::string& uri) {
    if (uri.compare(0, 5, "file:") != 0) {
        if (uri.find("://") != std::string::npos)
            throw FmuError("'" + uri + "' is not a file URI (only file: resource locations are supported)");
        return uri;  // a plain path
    }
    std::string rest = uri.substr(5);
    if (rest.compare(0, 2, "//") == 0) {  // file://host/path: the host must be empty or localhost
        rest = rest.substr(2);
        const std::size_t slash = rest.find('/');
        const std::string host = rest.substr(0, slash);
        if (!host.empty() && host != "localhost")
            throw FmuError("'" + uri + "' names the host '" + host + "': only local files are supported");
        rest = slash == std::string::npos ? "/" : rest.substr(slash);
    }
    std::string path;
    for (std::size_t i = 0; i < rest.size(); ++i) {
        if (rest[i] == '%' && i + 2 < rest.size() && hexDigit(rest[i + 1]) >= 0 && hexDigit(rest[i + 2]) >= 0) {
            path += char(hexDigit(rest[i + 1]) * 16 + hexDigit(rest[i + 2]));
            i += 2;
        } else {
            path += rest[i];
        }
    }
    return path;
}

Component::Component(std::string instance_name, std::string resources, const fmi2CallbackFunctions& callbacks,
                     bool logging_on)
    : instance_name_(std::move(instance_name)), resources_(std::move(resources)), callbacks_(callbacks),
      logging_on_(logging_on) {
    for (const char* c : kCategories) categories_.insert(c);
    resetValues();
}

Component::~Component() = default;

// ---- logging ---------------------------------------------------------------------------

void Component::log(fmi2Status status, const std::string& category, const std::string& message) const {
    if (!callbacks_.logger) return;
    // Errors always reach the host (they are its only explanation of an fmi2Error);
    // everything else only with logging on and the category enabled.
    if (status < fmi2Error && (!logging_on_ || !categories_.count(category))) return;
    try {
        // The logger's message is a printf format: a '%' in a path must not be read as one.
        std::string text;
        for (char c : message) text += c == '%' ? std::string("%%") : std::string(1, c);
        callbacks_.logger(callbacks_.componentEnvironment, instance_name_.c_str(), status, category.c_str(),
                          text.c_str());
    } catch (...) {
    }
}

void Component::logCall(const std::string& message) const { log(fmi2OK, "logCalls", message); }

void Component::setDebugLogging(bool on, std::size_t n, const fmi2String categories[]) {
    if (n > 0 && !categories) throw FmuError("'categories' is NULL with nCategories = " + std::to_string(n));
    std::set<std::string> chosen;
    for (std::size_t i = 0; i < n; ++i) {
        if (!categories[i]) throw FmuError("categories[" + std::to_string(i) + "] is NULL");
        bool known = false;
        for (const char* c : kCategories) known = known || categories[i] == std::string(c);
        if (!known)
            throw FmuError(std::string("unknown log category '") + categories[i] +
                           "' (logStatusError, logStatusWarning, logCalls)");
        chosen.insert(categories[i]);
    }
    logging_on_ = on;
    if (n == 0) {  // all categories
        for (const char* c : kCategories) categories_.insert(c);
    } else if (on) {
        categories_ = chosen;
    } else {
        for (const std::string& c : chosen) categories_.erase(c);
        logging_on_ = !categories_.empty();
    }
}

// ---- state machine ------------------------------------------------------------------------

void Component::requireState(const char* fn, std::initializer_list<State> allowed, const char* what) const {
    for (State s : allowed)
        if (s == state_) return;
    throw FmuError(std::string("not allowed in state ") + stateName(state_) + ": " + what + " (" + fn + ")");
}

void Component::setupExperiment(bool tolerance_defined, double tolerance, double start_time, bool stop_time_defined,
                                double stop_time) {
    requireState("fmi2SetupExperiment", {State::Instantiated}, "call it after fmi2Instantiate or fmi2Reset");
    if (!std::isfinite(start_time)) throw FmuError("startTime is not finite (" + num(start_time) + ")");
    if (stop_time_defined && !(std::isfinite(stop_time) && stop_time >= start_time))
        throw FmuError("stopTime " + num(stop_time) + " is not a finite time at or after startTime " + num(start_time));
    if (tolerance_defined)
        log(fmi2Warning, "logStatusWarning",
            "fmi2SetupExperiment: the tolerance " + num(tolerance) +
                " is not used; the leg's accuracy is the parameter solver_accuracy");
    start_time_ = time_ = start_time;
    stop_time_defined_ = stop_time_defined;
    stop_time_ = stop_time;
}

void Component::enterInitializationMode() {
    requireState("fmi2EnterInitializationMode", {State::Instantiated}, "call it once, after fmi2SetupExperiment");
    time_ = start_time_;
    state_ = State::InitializationMode;
}

void Component::exitInitializationMode() {
    requireState("fmi2ExitInitializationMode", {State::InitializationMode}, "call fmi2EnterInitializationMode first");
    ensureLeg();
    applyInputs(0, 0);  // the knee's initial motion (a leg already riding a sled) and load
    state_ = State::StepMode;
}

void Component::doStep(double tc, double h) {
    requireState("fmi2DoStep", {State::StepMode}, "initialize first (fmi2ExitInitializationMode)");
    if (!std::isfinite(tc) || !std::isfinite(h) || !(h > 0))
        throw FmuError("currentCommunicationPoint " + num(tc) + " and communicationStepSize " + num(h) +
                       " must be finite, the step > 0");
    if (!samePoint(tc, time_))
        throw FmuError("currentCommunicationPoint " + num(tc) + " is not the FMU's time " + num(time_) +
                       ": the leg steps on from where it is (it cannot go back: canGetAndSetFMUstate is false)");
    const double t_end = tc + h;
    if (stop_time_defined_ && t_end > stop_time_ && !samePoint(t_end, stop_time_))
        throw FmuError("the step to " + num(t_end) + " passes stopTime " + num(stop_time_) + " (fmi2SetupExperiment)");
    try {
        applyInputs(t_end - start_time_, h);
        leg_->advanceTo(t_end - start_time_);
    } catch (const embed::EmbedError& e) {
        if (e.kind() == embed::EmbedError::Solver) state_ = State::Error;
        throw;
    }
    time_ = t_end;
}

void Component::terminate() {
    requireState("fmi2Terminate", {State::StepMode, State::Error}, "initialize first");
    state_ = State::Terminated;
}

void Component::reset() {
    leg_.reset();
    leg_stale_ = true;
    state_ = State::Instantiated;
    start_time_ = time_ = stop_time_ = 0;
    stop_time_defined_ = false;
    resetValues();
}

void Component::resetValues() {
    reals_.assign(variableCount(Type::Real), 0.0);
    strings_.assign(variableCount(Type::String), std::string());
    for (const Variable& v : variables()) {
        if (v.causality == Causality::Output) continue;
        if (v.type == Type::Real) reals_[v.value_reference] = std::stod(v.start);
        else strings_[v.value_reference] = v.start;
    }
}

// ---- the leg ------------------------------------------------------------------------------

namespace {
const Variable& byRole(Role role, int component = 0) {
    for (const Variable& v : variables())
        if (v.role == role && v.component == component) return v;
    throw FmuError("internal: no variable of role " + std::to_string(int(role)));
}
}  // namespace

std::string Component::resolveModelFile() const {
    const std::string s = strings_[byRole(Role::ModelFile).value_reference];
    if (s.empty()) throw FmuError("the parameter model_file is empty (thorlx_left.urdf: the bundled left leg)");
    const std::string path = localPathOfUri(s);
    if (std::filesystem::path(path).is_absolute()) return path;
    return resources_ + "/" + path;  // relative: in the FMU's resources/
}

embed::LegInstance& Component::ensureLeg() {
    if (leg_ && !leg_stale_) return *leg_;
    leg_.reset();
    const std::string model_file = resolveModelFile();
    if (!std::filesystem::is_regular_file(model_file))
        throw FmuError("model_file: no such file '" + model_file + "'" +
                       (std::filesystem::path(strings_[byRole(Role::ModelFile).value_reference]).is_absolute()
                            ? std::string()
                            : " (a relative model_file is taken in the FMU's resources folder " + resources_ + ")"));
    ModelDescription model = readModelFile(model_file);
    LegConfiguration config;
    config.host_knee_mount = true;
    config.gravity = SimTK::Vec3(0, 0, reals_[byRole(Role::GravityZ).value_reference]);
    embed::LegInstance::Options options;
    options.solver.integrator = strings_[byRole(Role::Solver).value_reference];
    options.solver.accuracy = reals_[byRole(Role::SolverAccuracy).value_reference];
    options.solver.fixed_step = reals_[byRole(Role::SolverFixedStep).value_reference];
    options.leg_step = reals_[byRole(Role::LegStep).value_reference];
    options.output_rate = 0;  // the host samples the outputs; nothing recorded inside
    std::string why = options.solver.validate();
    if (why.empty()) why = options.validate();
    if (!why.empty()) throw FmuError("a parameter is out of range: " + why);
    const ChannelTable table = readChannelTable(resources_ + "/thorlx_channels.csv");
    std::unique_ptr<embed::LegInstance> leg(new embed::LegInstance(std::move(model), config, table, options));

    const std::string& site = strings_[byRole(Role::FootLoadSite).value_reference];
    foot_link_ = leg->findSite(site, foot_point_);
    quantity_index_.assign(variableCount(Type::Real), -1);
    for (const Variable& v : variables())
        if (v.role == Role::Quantity) quantity_index_[v.value_reference] = leg->findQuantity(v.name);
    leg_ = std::move(leg);
    leg_stale_ = false;
    log(fmi2OK, "logCalls", "built the leg of " + model_file);
    return *leg_;
}

void Component::applyInputs(double t_end_leg, double step) {
    embed::LegInstance& leg = ensureLeg();
    SimTK::Vec3 p, v, f;
    for (int k = 0; k < 3; ++k) {
        p[k] = reals_[byRole(Role::KneePosition, k).value_reference];
        v[k] = reals_[byRole(Role::KneeVelocity, k).value_reference];
        f[k] = reals_[byRole(Role::FootForce, k).value_reference];
    }
    // The inputs are the knee's state at the communication point; over the step the knee
    // moves on at its velocity (first-order hold), reaching p + v h at the step's end.
    leg.setKneeTarget(t_end_leg, SimTK::Transform(p + v * step), SimTK::Vec3(0), v);
    leg.setLinkLoad(foot_link_, foot_point_, f);
}

double Component::output(const Variable& v) const {
    const embed::LegInstance& leg = *leg_;
    switch (v.role) {
    case Role::KneeMoment: return leg.getKneeWrench()[0][v.component];
    case Role::KneeForce: return leg.getKneeWrench()[1][v.component];
    case Role::FootPointPosition:
    case Role::FootPointVelocity: {
        SimTK::Vec3 p, vel;
        leg.findPointKinematics(foot_link_, foot_point_, p, vel);
        return v.role == Role::FootPointPosition ? p[v.component] : vel[v.component];
    }
    case Role::Quantity: return leg.getQuantity(quantity_index_[v.value_reference]);
    default: break;
    }
    throw FmuError("internal: '" + v.name + "' is not an output");
}

// ---- values ---------------------------------------------------------------------------------

const Variable& Component::lookup(Type type, fmi2ValueReference vr, const char* fn) const {
    if (const Variable* v = findVariable(type, vr)) return *v;
    throw FmuError(std::string(fn) + ": no " + (type == Type::Real ? "Real" : "String") + " variable has value reference " +
                   std::to_string(vr) + " (they are 0.." + std::to_string(variableCount(type) - 1) +
                   ", modelDescription.xml)");
}

void Component::setReal(const fmi2ValueReference vr[], std::size_t n, const fmi2Real value[]) {
    if (n == 0) return;
    if (!vr || !value) throw FmuError("'vr' or 'value' is NULL with nvr = " + std::to_string(n));
    requireState("fmi2SetReal", {State::Instantiated, State::InitializationMode, State::StepMode},
                 "set values between fmi2Instantiate and fmi2Terminate");
    for (std::size_t i = 0; i < n; ++i) {  // check all first: a failed call changes nothing
        const Variable& v = lookup(Type::Real, vr[i], "fmi2SetReal");
        if (v.causality == Causality::Output) throw FmuError("'" + v.name + "' is an output: it cannot be set");
        if (v.causality == Causality::Parameter && state_ == State::StepMode)
            throw FmuError("'" + v.name + "' is a fixed parameter: set it before fmi2ExitInitializationMode");
        if (!std::isfinite(value[i])) throw FmuError("the value of '" + v.name + "' is not finite (" + num(value[i]) + ")");
    }
    for (std::size_t i = 0; i < n; ++i) {
        const Variable& v = *findVariable(Type::Real, vr[i]);
        if (v.causality == Causality::Parameter && reals_[vr[i]] != value[i]) leg_stale_ = true;
        reals_[vr[i]] = value[i];
    }
}

void Component::getReal(const fmi2ValueReference vr[], std::size_t n, fmi2Real value[]) {
    if (n == 0) return;
    if (!vr || !value) throw FmuError("'vr' or 'value' is NULL with nvr = " + std::to_string(n));
    for (std::size_t i = 0; i < n; ++i) {
        const Variable& v = lookup(Type::Real, vr[i], "fmi2GetReal");
        if (v.causality != Causality::Output) {
            value[i] = reals_[vr[i]];
            continue;
        }
        if (state_ == State::Instantiated)
            throw FmuError("the output '" + v.name + "' is available from fmi2EnterInitializationMode on");
        if (state_ == State::InitializationMode) {
            ensureLeg();
            applyInputs(0, 0);
        }
        if (!leg_) throw FmuError("the output '" + v.name + "' is not available: the leg was never built");
        value[i] = output(v);
    }
}

void Component::setString(const fmi2ValueReference vr[], std::size_t n, const fmi2String value[]) {
    if (n == 0) return;
    if (!vr || !value) throw FmuError("'vr' or 'value' is NULL with nvr = " + std::to_string(n));
    requireState("fmi2SetString", {State::Instantiated, State::InitializationMode},
                 "the String variables are fixed parameters: set them before fmi2ExitInitializationMode");
    for (std::size_t i = 0; i < n; ++i) {
        const Variable& v = lookup(Type::String, vr[i], "fmi2SetString");
        if (!value[i]) throw FmuError("the value of '" + v.name + "' is NULL");
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (strings_[vr[i]] != value[i]) leg_stale_ = true;
        strings_[vr[i]] = value[i];
    }
}

void Component::getString(const fmi2ValueReference vr[], std::size_t n, fmi2String value[]) {
    if (n == 0) return;
    if (!vr || !value) throw FmuError("'vr' or 'value' is NULL with nvr = " + std::to_string(n));
    for (std::size_t i = 0; i < n; ++i) lookup(Type::String, vr[i], "fmi2GetString");
    returned_.assign(n, std::string());
    for (std::size_t i = 0; i < n; ++i) returned_[i] = strings_[vr[i]];
    for (std::size_t i = 0; i < n; ++i) value[i] = returned_[i].c_str();
}

}  // namespace thorlx::fmu
