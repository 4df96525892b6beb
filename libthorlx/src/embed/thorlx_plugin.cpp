// The C ABI of thorlx_plugin.h over thorlx::embed::LegInstance. Every entry
// point validates its arguments, runs its body inside one try block and turns
// every exception into a status code and a message: nothing C++ crosses it.

#include "thorlx/thorlx_plugin.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <sstream>
#include <string>

#include "thorlx/channel_table.h"
#include "thorlx/embed/leg_instance.h"
#include "thorlx/model_description.h"
#include "thorlx/scenario.h"
#include "thorlx/simulation.h"

#ifndef THORLX_PLUGIN_SOVERSION
#define THORLX_PLUGIN_SOVERSION THORLX_PLUGIN_ABI_VERSION
#endif
static_assert(THORLX_PLUGIN_SOVERSION == THORLX_PLUGIN_ABI_VERSION,
              "the plugin's SOVERSION must follow THORLX_PLUGIN_ABI_VERSION (libthorlx/src/embed/sources.cmake)");
#ifndef THORLX_VERSION_STRING
#define THORLX_VERSION_STRING "unknown"
#endif

using thorlx::embed::EmbedError;
using thorlx::embed::LegInstance;

struct thorlx_leg {
    enum class Phase { Configuring, Ready, Failed };
    Phase phase = Phase::Configuring;
    thorlx::ModelDescription model;
    thorlx::LegConfiguration config;
    LegInstance::Options options;
    std::string scenario_name;
    bool host_mount = false;
    std::unique_ptr<LegInstance> instance;
    mutable std::string error;
};

namespace {

thread_local std::string g_error;  // failures without a handle, per thread

struct Failure {
    int code;
    std::string message;
};

[[noreturn]] void fail(int code, const std::string& message) { throw Failure{code, message}; }

std::string num(double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
}

// "advanceTo: host time ..." -> "host time ...": the C function names itself.
std::string withoutCppPrefix(const std::string& m) {
    const std::size_t colon = m.find(": ");
    if (colon == std::string::npos || colon == 0) return m;
    for (std::size_t i = 0; i < colon; ++i)
        if (!std::isalnum(static_cast<unsigned char>(m[i])) && m[i] != '_') return m;
    return m.substr(colon + 2);
}

int codeOf(EmbedError::Kind k) {
    switch (k) {
    case EmbedError::InvalidArgument: return THORLX_ERR_INVALID_ARGUMENT;
    case EmbedError::NotFound: return THORLX_ERR_NOT_FOUND;
    case EmbedError::WrongOrder: return THORLX_ERR_ORDER;
    case EmbedError::Solver: return THORLX_ERR_SOLVER;
    }
    return THORLX_ERR_INTERNAL;
}

// Runs body for a leg; other_error is the code of a plain thorlx::Error here.
template <class L, class F>
int guarded(L* leg, const char* fn, int other_error, F&& body) {
    if (!leg) {
        g_error = std::string(fn) + ": the leg handle is NULL";
        return THORLX_ERR_NULL_HANDLE;
    }
    try {
        return body();
    } catch (const Failure& f) {
        leg->error = std::string(fn) + ": " + f.message;
        return f.code;
    } catch (const EmbedError& e) {
        leg->error = std::string(fn) + ": " + withoutCppPrefix(e.what());
        if (e.kind() == EmbedError::Solver) const_cast<thorlx_leg*>(static_cast<const thorlx_leg*>(leg))->phase = thorlx_leg::Phase::Failed;
        return codeOf(e.kind());
    } catch (const thorlx::Error& e) {
        leg->error = std::string(fn) + ": " + e.what();
        return other_error;
    } catch (const std::exception& e) {
        leg->error = std::string(fn) + ": internal error: " + e.what();
        return THORLX_ERR_INTERNAL;
    } catch (...) {
        leg->error = std::string(fn) + ": internal error (an unknown exception)";
        return THORLX_ERR_INTERNAL;
    }
}

void need(const void* p, const char* what) {
    if (!p) fail(THORLX_ERR_NULL_ARGUMENT, std::string("'") + what + "' is NULL");
}
void needText(const char* p, const char* what) {
    need(p, what);
    if (!*p) fail(THORLX_ERR_INVALID_ARGUMENT, std::string("'") + what + "' is empty");
}
void finite(double v, const char* what) {
    if (!std::isfinite(v)) fail(THORLX_ERR_INVALID_ARGUMENT, std::string("'") + what + "' is not finite (" + num(v) + ")");
}
// An output about to be returned with THORLX_OK: a non-finite value is the leg's
// failure (a state outside what it can take), returned as an error instead.
void finiteResult(const double* v, std::size_t n, const char* what) {
    for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(v[i]))
            fail(THORLX_ERR_SOLVER, std::string("the result '") + what + "' is not finite (" + num(v[i]) +
                                        "): the leg's state is outside what it can take");
}
void finiteResult(const SimTK::Vec3& v, const char* what) { finiteResult(&v[0], 3, what); }
SimTK::Vec3 vec3(const double* p, const char* what) {
    need(p, what);
    for (int k = 0; k < 3; ++k)
        if (!std::isfinite(p[k]))
            fail(THORLX_ERR_INVALID_ARGUMENT, std::string("'") + what + "[" + std::to_string(k) + "]' is not finite (" + num(p[k]) + ")");
    return SimTK::Vec3(p[0], p[1], p[2]);
}
void toArray(const SimTK::Vec3& v, double* out) {
    if (out)
        for (int k = 0; k < 3; ++k) out[k] = v[k];
}

void requireConfiguring(const thorlx_leg* leg) {
    if (leg->phase != thorlx_leg::Phase::Configuring)
        fail(THORLX_ERR_ORDER, "the leg is initialized already: configure it before thorlx_init_leg");
}
const LegInstance& ready(const thorlx_leg* leg) {
    if (leg->phase == thorlx_leg::Phase::Configuring || !leg->instance)
        fail(THORLX_ERR_ORDER, "the leg is not initialized: call thorlx_init_leg first");
    return *leg->instance;
}
LegInstance& running(thorlx_leg* leg) {
    ready(leg);
    if (leg->phase == thorlx_leg::Phase::Failed)
        fail(THORLX_ERR_ORDER, "the leg's integration failed earlier (thorlx_advance said why); it cannot go on: destroy it");
    return *leg->instance;
}
void requireLink(const LegInstance& inst, int link) {
    const int n = int(inst.getLinkNames().size());
    if (link < 0 || link >= n)
        fail(THORLX_ERR_INVALID_ARGUMENT,
             "link index " + std::to_string(link) + " is out of range [0, " + std::to_string(n) + ") (thorlx_find_link)");
}

// Copies text into a caller's buffer: always NUL-terminated, truncated to size - 1.
int copyText(const std::string& text, char* buffer, std::size_t size) {
    if (!buffer || size == 0) return THORLX_ERR_NULL_ARGUMENT;
    const std::size_t n = std::min(text.size(), size - 1);
    std::memcpy(buffer, text.data(), n);
    buffer[n] = '\0';
    return n < text.size() ? THORLX_ERR_BUFFER_TOO_SMALL : THORLX_OK;
}
int copyTextOrFail(const std::string& text, char* buffer, std::size_t size) {
    need(buffer, "buffer");
    if (size == 0) fail(THORLX_ERR_BUFFER_TOO_SMALL, "the buffer size is 0");
    const int rc = copyText(text, buffer, size);
    if (rc == THORLX_ERR_BUFFER_TOO_SMALL)
        fail(rc, "a buffer of " + std::to_string(size) + " bytes is too small for '" + text + "' (" +
                     std::to_string(text.size() + 1) + " bytes)");
    return rc;
}

int create(int abi_version, const char* fn, thorlx_leg** out, const std::function<void(thorlx_leg&)>& setup) {
    if (!out) {
        g_error = std::string(fn) + ": 'leg' (the output handle) is NULL";
        return THORLX_ERR_NULL_ARGUMENT;
    }
    *out = nullptr;
    if (abi_version != THORLX_PLUGIN_ABI_VERSION) {
        g_error = std::string(fn) + ": the host was built against thorlx_plugin ABI version " + std::to_string(abi_version) +
                  ", this plugin implements version " + std::to_string(THORLX_PLUGIN_ABI_VERSION) +
                  ": rebuild the host with this plugin's thorlx_plugin.h, or load the matching plugin";
        return THORLX_ERR_ABI_VERSION;
    }
    try {
        std::unique_ptr<thorlx_leg> leg(new thorlx_leg);
        setup(*leg);
        *out = leg.release();
        return THORLX_OK;
    } catch (const Failure& f) {
        g_error = std::string(fn) + ": " + f.message;
        return f.code;
    } catch (const thorlx::Error& e) {
        g_error = std::string(fn) + ": " + e.what();
        return THORLX_ERR_MODEL;
    } catch (const std::exception& e) {
        g_error = std::string(fn) + ": internal error: " + e.what();
        return THORLX_ERR_INTERNAL;
    } catch (...) {
        g_error = std::string(fn) + ": internal error (an unknown exception)";
        return THORLX_ERR_INTERNAL;
    }
}

}  // namespace

extern "C" {

// ---- version and errors -------------------------------------------------------------

int thorlx_get_abi_version(void) { return THORLX_PLUGIN_ABI_VERSION; }
const char* thorlx_get_version(void) { return THORLX_VERSION_STRING; }

const char* thorlx_get_status_name(int status) {
    switch (status) {
    case THORLX_OK: return "THORLX_OK";
    case THORLX_ERR_NULL_HANDLE: return "THORLX_ERR_NULL_HANDLE";
    case THORLX_ERR_NULL_ARGUMENT: return "THORLX_ERR_NULL_ARGUMENT";
    case THORLX_ERR_INVALID_ARGUMENT: return "THORLX_ERR_INVALID_ARGUMENT";
    case THORLX_ERR_NOT_FOUND: return "THORLX_ERR_NOT_FOUND";
    case THORLX_ERR_ORDER: return "THORLX_ERR_ORDER";
    case THORLX_ERR_ABI_VERSION: return "THORLX_ERR_ABI_VERSION";
    case THORLX_ERR_MODEL: return "THORLX_ERR_MODEL";
    case THORLX_ERR_SOLVER: return "THORLX_ERR_SOLVER";
    case THORLX_ERR_BUFFER_TOO_SMALL: return "THORLX_ERR_BUFFER_TOO_SMALL";
    case THORLX_ERR_INTERNAL: return "THORLX_ERR_INTERNAL";
    default: return "(not a thorlx status)";
    }
}

int thorlx_get_error(const thorlx_leg* leg, char* buffer, size_t size) {
    if (!leg) {
        g_error = "thorlx_get_error: the leg handle is NULL";
        return THORLX_ERR_NULL_HANDLE;
    }
    try {
        return copyText(leg->error, buffer, size);
    } catch (...) {
        return THORLX_ERR_INTERNAL;
    }
}

int thorlx_get_global_error(char* buffer, size_t size) {
    try {
        return copyText(g_error, buffer, size);
    } catch (...) {
        return THORLX_ERR_INTERNAL;
    }
}

// ---- lifecycle ----------------------------------------------------------------------

int thorlx_create_leg(int abi_version, const char* model_file, thorlx_leg** out) {
    return create(abi_version, "thorlx_create_leg", out, [&](thorlx_leg& leg) {
        const std::string path = model_file ? std::string(model_file) : thorlx::dataRoot() + "/models/thorlx_left.urdf";
        if (model_file && !*model_file) fail(THORLX_ERR_INVALID_ARGUMENT, "'model_file' is empty (NULL: the bundled left leg)");
        leg.model = thorlx::readModelFile(path);
    });
}

int thorlx_create_leg_from_scenario(int abi_version, const char* scenario_file, thorlx_leg** out) {
    return create(abi_version, "thorlx_create_leg_from_scenario", out, [&](thorlx_leg& leg) {
        needText(scenario_file, "scenario_file");
        const thorlx::Scenario sc = thorlx::readScenarioFile(scenario_file);
        leg.model = thorlx::readModelFile(sc.model_file);
        leg.config = sc.leg;
        leg.options.solver = sc.solver;
        leg.options.output_rate = sc.output_rate;
        leg.scenario_name = sc.name;
    });
}

void thorlx_destroy_leg(thorlx_leg* leg) {
    try {
        delete leg;
    } catch (...) {
    }
}

int thorlx_set_solver(thorlx_leg* leg, const char* integrator, double accuracy, double fixed_step, double max_step) {
    return guarded(leg, "thorlx_set_solver", THORLX_ERR_INVALID_ARGUMENT, [&] {
        requireConfiguring(leg);
        needText(integrator, "integrator");
        finite(accuracy, "accuracy");
        finite(fixed_step, "fixed_step");
        finite(max_step, "max_step");
        thorlx::SolverOptions s;
        s.integrator = integrator;
        s.accuracy = accuracy;
        s.fixed_step = fixed_step;
        s.max_step = max_step;
        const std::string why = s.validate();
        if (!why.empty()) fail(THORLX_ERR_INVALID_ARGUMENT, why);
        leg->options.solver = s;
        return THORLX_OK;
    });
}

int thorlx_set_leg_step(thorlx_leg* leg, double leg_step) {
    return guarded(leg, "thorlx_set_leg_step", THORLX_ERR_INVALID_ARGUMENT, [&] {
        requireConfiguring(leg);
        finite(leg_step, "leg_step");
        if (leg_step < 0) fail(THORLX_ERR_INVALID_ARGUMENT, "leg_step must be >= 0 s, got " + num(leg_step));
        leg->options.leg_step = leg_step;
        return THORLX_OK;
    });
}

int thorlx_set_output_rate(thorlx_leg* leg, double rate) {
    return guarded(leg, "thorlx_set_output_rate", THORLX_ERR_INVALID_ARGUMENT, [&] {
        requireConfiguring(leg);
        finite(rate, "rate");
        if (rate < 0 || rate > thorlx::kMaxOutputRate)
            fail(THORLX_ERR_INVALID_ARGUMENT, "rate must lie in [0, " + num(thorlx::kMaxOutputRate) +
                                                  "] Hz (SAE J211 channels are sampled at up to about 100 kHz), got " + num(rate));
        leg->options.output_rate = rate;
        return THORLX_OK;
    });
}

int thorlx_set_knee_mount(thorlx_leg* leg, int mount) {
    return guarded(leg, "thorlx_set_knee_mount", THORLX_ERR_INVALID_ARGUMENT, [&] {
        requireConfiguring(leg);
        if (mount != THORLX_KNEE_FIXED && mount != THORLX_KNEE_HOST)
            fail(THORLX_ERR_INVALID_ARGUMENT, "mount " + std::to_string(mount) + " is neither THORLX_KNEE_FIXED (0) nor THORLX_KNEE_HOST (1)");
        if (mount == THORLX_KNEE_HOST && leg->config.knee_motion)
            fail(THORLX_ERR_INVALID_ARGUMENT, "the scenario prescribes the knee with a motion table (knee_motion): it cannot "
                                              "also ride the host's mount");
        leg->host_mount = mount == THORLX_KNEE_HOST;
        return THORLX_OK;
    });
}

int thorlx_set_model_option(thorlx_leg* leg, const char* option, int on) {
    return guarded(leg, "thorlx_set_model_option", THORLX_ERR_INVALID_ARGUMENT, [&] {
        requireConfiguring(leg);
        needText(option, "option");
        if (!leg->model.findOption(option)) {
            std::string list;
            for (const auto& o : leg->model.options) list += (list.empty() ? "" : ", ") + o.name;
            fail(THORLX_ERR_NOT_FOUND, std::string("the model has no option '") + option + "' (its options: " + list + ")");
        }
        leg->config.options[option] = on != 0;
        return THORLX_OK;
    });
}

int thorlx_set_joint(thorlx_leg* leg, const char* joint, double position, int locked) {
    return guarded(leg, "thorlx_set_joint", THORLX_ERR_INVALID_ARGUMENT, [&] {
        requireConfiguring(leg);
        needText(joint, "joint");
        finite(position, "position");
        if (!leg->model.findJoint(joint)) {
            std::string list;
            for (const auto& j : leg->model.joints) list += (list.empty() ? "" : ", ") + j.name;
            fail(THORLX_ERR_NOT_FOUND, std::string("the model has no joint '") + joint + "' (its joints: " + list + ")");
        }
        if (locked) {
            leg->config.locked_joints[joint] = position;
            leg->config.joint_positions.erase(joint);
        } else {
            leg->config.joint_positions[joint] = position;
            leg->config.locked_joints.erase(joint);
        }
        return THORLX_OK;
    });
}

int thorlx_set_parameter(thorlx_leg* leg, const char* path, double value) {
    return guarded(leg, "thorlx_set_parameter", THORLX_ERR_NOT_FOUND, [&] {
        requireConfiguring(leg);
        needText(path, "path");
        finite(value, "value");
        (void)static_cast<const thorlx::ModelDescription&>(leg->model).parameterByPath(path);  // throws naming it
        leg->config.parameters[path] = value;
        return THORLX_OK;
    });
}

int thorlx_set_gravity(thorlx_leg* leg, const double gravity[3]) {
    return guarded(leg, "thorlx_set_gravity", THORLX_ERR_INVALID_ARGUMENT, [&] {
        requireConfiguring(leg);
        leg->config.gravity = vec3(gravity, "gravity");
        return THORLX_OK;
    });
}

int thorlx_init_leg(thorlx_leg* leg) {
    return guarded(leg, "thorlx_init_leg", THORLX_ERR_MODEL, [&] {
        requireConfiguring(leg);
        thorlx::LegConfiguration config = leg->config;
        config.host_knee_mount = leg->host_mount;
        const thorlx::ChannelTable table = thorlx::readChannelTable(thorlx::defaultChannelTablePath());
        leg->instance.reset(new LegInstance(leg->model, config, table, leg->options));
        leg->phase = thorlx_leg::Phase::Ready;
        return THORLX_OK;
    });
}

// ---- links, sites, quantities -----------------------------------------------------------

int thorlx_get_link_count(const thorlx_leg* leg, int* count) {
    return guarded(leg, "thorlx_get_link_count", THORLX_ERR_INTERNAL, [&] {
        need(count, "count");
        *count = int(ready(leg).getLinkNames().size());
        return THORLX_OK;
    });
}

int thorlx_get_link_name(const thorlx_leg* leg, int link, char* buffer, size_t size) {
    return guarded(leg, "thorlx_get_link_name", THORLX_ERR_INTERNAL, [&] {
        const LegInstance& inst = ready(leg);
        requireLink(inst, link);
        return copyTextOrFail(inst.getLinkNames()[link], buffer, size);
    });
}

int thorlx_find_link(const thorlx_leg* leg, const char* name, int* link) {
    return guarded(leg, "thorlx_find_link", THORLX_ERR_NOT_FOUND, [&] {
        needText(name, "name");
        need(link, "link");
        *link = ready(leg).findLink(name);
        return THORLX_OK;
    });
}

int thorlx_find_site(const thorlx_leg* leg, const char* name, int* link, double point[3]) {
    return guarded(leg, "thorlx_find_site", THORLX_ERR_NOT_FOUND, [&] {
        needText(name, "name");
        need(link, "link");
        need(point, "point");
        SimTK::Vec3 p;
        *link = ready(leg).findSite(name, p);
        toArray(p, point);
        return THORLX_OK;
    });
}

int thorlx_find_quantity(const thorlx_leg* leg, const char* name, int* quantity) {
    return guarded(leg, "thorlx_find_quantity", THORLX_ERR_NOT_FOUND, [&] {
        needText(name, "name");
        need(quantity, "quantity");
        *quantity = ready(leg).findQuantity(name);
        return THORLX_OK;
    });
}

// ---- inputs ------------------------------------------------------------------------------

int thorlx_set_knee_motion(thorlx_leg* leg, double t, const double position[3], const double rotation[9],
                           const double velocity[3], const double angular_velocity[3]) {
    return guarded(leg, "thorlx_set_knee_motion", THORLX_ERR_INVALID_ARGUMENT, [&] {
        LegInstance& inst = running(leg);
        finite(t, "t");
        const SimTK::Vec3 p = vec3(position, "position");
        const SimTK::Vec3 v = vec3(velocity, "velocity");
        const SimTK::Vec3 w = angular_velocity ? vec3(angular_velocity, "angular_velocity") : SimTK::Vec3(0);
        SimTK::Rotation R;
        if (rotation) {
            SimTK::Mat33 m;
            for (int i = 0; i < 9; ++i) {
                if (!std::isfinite(rotation[i]))
                    fail(THORLX_ERR_INVALID_ARGUMENT, "'rotation[" + std::to_string(i) + "]' is not finite (" + num(rotation[i]) + ")");
                m(i / 3, i % 3) = rotation[i];
            }
            const SimTK::Mat33 e = m * ~m - SimTK::Mat33(1);
            double worst = 0;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(e(i, j)));
            if (worst > 1e-6 || SimTK::det(m) < 0)
                fail(THORLX_ERR_INVALID_ARGUMENT, "'rotation' is not a proper rotation matrix (max |R R^T - I| = " + num(worst) +
                                                      ", det = " + num(SimTK::det(m)) + "; row-major, orthonormal, det +1)");
            R = SimTK::Rotation(m, true);
        }
        inst.setKneeTarget(t, SimTK::Transform(R, p), w, v);
        return THORLX_OK;
    });
}

int thorlx_set_link_load(thorlx_leg* leg, int link, const double point[3], const double force[3], const double moment[3]) {
    return guarded(leg, "thorlx_set_link_load", THORLX_ERR_INVALID_ARGUMENT, [&] {
        LegInstance& inst = running(leg);
        requireLink(inst, link);
        const SimTK::Vec3 p = vec3(point, "point"), f = vec3(force, "force");
        const SimTK::Vec3 m = moment ? vec3(moment, "moment") : SimTK::Vec3(0);
        inst.setLinkLoad(link, p, f, m);
        return THORLX_OK;
    });
}

int thorlx_clear_loads(thorlx_leg* leg) {
    return guarded(leg, "thorlx_clear_loads", THORLX_ERR_INTERNAL, [&] {
        running(leg).clearLoads();
        return THORLX_OK;
    });
}

// ---- co-simulation -------------------------------------------------------------------------

int thorlx_advance(thorlx_leg* leg, double t) {
    return guarded(leg, "thorlx_advance", THORLX_ERR_SOLVER, [&] {
        LegInstance& inst = running(leg);
        finite(t, "t");
        inst.advanceTo(t);
        return THORLX_OK;
    });
}

// ---- derivative mode -----------------------------------------------------------------------

namespace {
void requireSize(const LegInstance& inst, int size) {
    if (size != inst.getStateSize())
        fail(THORLX_ERR_INVALID_ARGUMENT,
             "size " + std::to_string(size) + " is not the state size " + std::to_string(inst.getStateSize()) + " (thorlx_get_state_size)");
}
}  // namespace

int thorlx_get_state_size(const thorlx_leg* leg, int* size) {
    return guarded(leg, "thorlx_get_state_size", THORLX_ERR_INTERNAL, [&] {
        need(size, "size");
        *size = ready(leg).getStateSize();
        return THORLX_OK;
    });
}

int thorlx_get_state(const thorlx_leg* leg, double* t, double* y, int size) {
    return guarded(leg, "thorlx_get_state", THORLX_ERR_INTERNAL, [&] {
        need(t, "t");
        need(y, "y");
        const LegInstance& inst = ready(leg);
        requireSize(inst, size);
        inst.getState(*t, y);
        return THORLX_OK;
    });
}

int thorlx_set_state(thorlx_leg* leg, double t, const double* y, int size) {
    return guarded(leg, "thorlx_set_state", THORLX_ERR_INVALID_ARGUMENT, [&] {
        need(y, "y");
        LegInstance& inst = running(leg);
        requireSize(inst, size);
        finite(t, "t");
        inst.setState(t, y);
        return THORLX_OK;
    });
}

int thorlx_calc_state_derivative(thorlx_leg* leg, double* ydot, int size) {
    return guarded(leg, "thorlx_calc_state_derivative", THORLX_ERR_INVALID_ARGUMENT, [&] {
        need(ydot, "ydot");
        LegInstance& inst = running(leg);
        requireSize(inst, size);
        inst.calcStateDerivative(ydot);
        return THORLX_OK;
    });
}

// ---- outputs ---------------------------------------------------------------------------------

int thorlx_get_time(const thorlx_leg* leg, double* t) {
    return guarded(leg, "thorlx_get_time", THORLX_ERR_INTERNAL, [&] {
        need(t, "t");
        *t = ready(leg).getTime();
        return THORLX_OK;
    });
}

int thorlx_get_knee_wrench(const thorlx_leg* leg, double moment[3], double force[3]) {
    return guarded(leg, "thorlx_get_knee_wrench", THORLX_ERR_INTERNAL, [&] {
        if (!moment && !force) fail(THORLX_ERR_NULL_ARGUMENT, "'moment' and 'force' are both NULL");
        const SimTK::SpatialVec W = ready(leg).getKneeWrench();
        finiteResult(W[0], "moment");
        finiteResult(W[1], "force");
        toArray(W[0], moment);
        toArray(W[1], force);
        return THORLX_OK;
    });
}

int thorlx_get_link_pose(const thorlx_leg* leg, int link, double position[3], double rotation[9]) {
    return guarded(leg, "thorlx_get_link_pose", THORLX_ERR_INTERNAL, [&] {
        if (!position && !rotation) fail(THORLX_ERR_NULL_ARGUMENT, "'position' and 'rotation' are both NULL");
        const LegInstance& inst = ready(leg);
        requireLink(inst, link);
        const SimTK::Transform X = inst.getLinkPose(link);
        finiteResult(X.p(), "position");
        toArray(X.p(), position);
        if (rotation)
            for (int i = 0; i < 9; ++i) rotation[i] = X.R().asMat33()(i / 3, i % 3);
        return THORLX_OK;
    });
}

int thorlx_get_link_velocity(const thorlx_leg* leg, int link, double angular[3], double linear[3]) {
    return guarded(leg, "thorlx_get_link_velocity", THORLX_ERR_INTERNAL, [&] {
        if (!angular && !linear) fail(THORLX_ERR_NULL_ARGUMENT, "'angular' and 'linear' are both NULL");
        const LegInstance& inst = ready(leg);
        requireLink(inst, link);
        const SimTK::SpatialVec V = inst.getLinkVelocity(link);
        finiteResult(V[0], "angular");
        finiteResult(V[1], "linear");
        toArray(V[0], angular);
        toArray(V[1], linear);
        return THORLX_OK;
    });
}

int thorlx_get_point_kinematics(const thorlx_leg* leg, int link, const double point[3], double position[3],
                                double velocity[3]) {
    return guarded(leg, "thorlx_get_point_kinematics", THORLX_ERR_INTERNAL, [&] {
        if (!position && !velocity) fail(THORLX_ERR_NULL_ARGUMENT, "'position' and 'velocity' are both NULL");
        const LegInstance& inst = ready(leg);
        requireLink(inst, link);
        SimTK::Vec3 p, v;
        inst.findPointKinematics(link, vec3(point, "point"), p, v);
        finiteResult(p, "position");
        finiteResult(v, "velocity");
        toArray(p, position);
        toArray(v, velocity);
        return THORLX_OK;
    });
}

int thorlx_get_energies(const thorlx_leg* leg, double energies[THORLX_ENERGY_COUNT]) {
    return guarded(leg, "thorlx_get_energies", THORLX_ERR_INTERNAL, [&] {
        need(energies, "energies");
        const thorlx::embed::Energies e = ready(leg).getEnergies();
        const double all[] = {e.kinetic, e.stored, e.dissipated, e.external_work, e.balance_error};
        finiteResult(all, 5, "energies");
        energies[THORLX_ENERGY_KINETIC] = e.kinetic;
        energies[THORLX_ENERGY_STORED] = e.stored;
        energies[THORLX_ENERGY_DISSIPATED] = e.dissipated;
        energies[THORLX_ENERGY_EXTERNAL_WORK] = e.external_work;
        energies[THORLX_ENERGY_BALANCE_ERROR] = e.balance_error;
        return THORLX_OK;
    });
}

int thorlx_get_quantity(const thorlx_leg* leg, int quantity, double* value) {
    return guarded(leg, "thorlx_get_quantity", THORLX_ERR_INVALID_ARGUMENT, [&] {
        need(value, "value");
        const double v = ready(leg).getQuantity(quantity);
        finiteResult(&v, 1, "value");
        *value = v;
        return THORLX_OK;
    });
}

int thorlx_get_channel_count(const thorlx_leg* leg, int* count) {
    return guarded(leg, "thorlx_get_channel_count", THORLX_ERR_INTERNAL, [&] {
        need(count, "count");
        *count = int(ready(leg).getChannels().size());
        return THORLX_OK;
    });
}

int thorlx_get_channel_text(const thorlx_leg* leg, int channel, int what, char* buffer, size_t size) {
    return guarded(leg, "thorlx_get_channel_text", THORLX_ERR_INTERNAL, [&] {
        const auto& ch = ready(leg).getChannels();
        if (channel < 0 || channel >= int(ch.size()))
            fail(THORLX_ERR_INVALID_ARGUMENT, "channel index " + std::to_string(channel) + " is out of range [0, " +
                                                  std::to_string(ch.size()) + ")");
        const thorlx::ChannelSpec& c = ch[channel];
        switch (what) {
        case THORLX_CHANNEL_ISO_CODE: return copyTextOrFail(c.iso_code, buffer, size);
        case THORLX_CHANNEL_NAME: return copyTextOrFail(c.name, buffer, size);
        case THORLX_CHANNEL_QUANTITY: return copyTextOrFail(c.quantity, buffer, size);
        case THORLX_CHANNEL_UNIT: return copyTextOrFail(c.unit, buffer, size);
        default:
            fail(THORLX_ERR_INVALID_ARGUMENT, "what = " + std::to_string(what) + " is not a THORLX_CHANNEL_* constant");
        }
    });
}

int thorlx_get_channel_values(const thorlx_leg* leg, double* values, int count) {
    return guarded(leg, "thorlx_get_channel_values", THORLX_ERR_INTERNAL, [&] {
        need(values, "values");
        const LegInstance& inst = ready(leg);
        if (count != int(inst.getChannels().size()))
            fail(THORLX_ERR_INVALID_ARGUMENT, "count " + std::to_string(count) + " is not the channel count " +
                                                  std::to_string(inst.getChannels().size()));
        inst.getChannelValues(values);
        return THORLX_OK;
    });
}

int thorlx_get_sample_count(const thorlx_leg* leg, long* count, double* interval) {
    return guarded(leg, "thorlx_get_sample_count", THORLX_ERR_INTERNAL, [&] {
        need(count, "count");
        const LegInstance& inst = ready(leg);
        const thorlx::ChannelSet& rec = inst.getRecordedChannels();
        *count = inst.getOptions().output_rate > 0 ? long(rec.sampleCount()) : 0;
        if (interval) *interval = inst.getOptions().output_rate > 0 ? rec.dt : 0.0;
        return THORLX_OK;
    });
}

int thorlx_get_samples(const thorlx_leg* leg, long first, long rows, double* values, int channels) {
    return guarded(leg, "thorlx_get_samples", THORLX_ERR_INTERNAL, [&] {
        const LegInstance& inst = ready(leg);
        const thorlx::ChannelSet& rec = inst.getRecordedChannels();
        if (channels != int(rec.channels.size()))
            fail(THORLX_ERR_INVALID_ARGUMENT, "channels " + std::to_string(channels) + " is not the channel count " +
                                                  std::to_string(rec.channels.size()));
        const long n = inst.getOptions().output_rate > 0 ? long(rec.sampleCount()) : 0;
        if (first < 0 || rows < 0 || first > n || rows > n - first)  // no overflow: first <= n before subtracting
            fail(THORLX_ERR_INVALID_ARGUMENT, "rows " + std::to_string(rows) + " from " + std::to_string(first) +
                                                  " are not within the " + std::to_string(n) + " recorded");
        if (rows > 0) need(values, "values");
        for (long r = 0; r < rows; ++r)
            for (int c = 0; c < channels; ++c) values[std::size_t(r) * std::size_t(channels) + std::size_t(c)] =
                                                   rec.channels[std::size_t(c)].values[std::size_t(first + r)];
        return THORLX_OK;
    });
}

}  // extern "C"
