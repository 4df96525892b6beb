#ifndef THORLX_PLUGIN_H
#define THORLX_PLUGIN_H
/* thorlx_plugin.h: the THOR-LX leg as a plugin, a plain C ABI.
 *
 * Any C, C++ or Fortran code links libthorlx_plugin.so or loads it with dlopen
 * and couples the leg through these functions. Nothing of C++ crosses this
 * boundary: opaque handles, doubles, ints and NUL-terminated strings; every
 * function catches every exception and returns a status code.
 *
 *   Lifecycle   thorlx_create_leg / thorlx_create_leg_from_scenario  (configuring)
 *               thorlx_set_*                                          (configuring)
 *               thorlx_init_leg                                       (ready)
 *               inputs, thorlx_advance or the derivative functions, outputs
 *               thorlx_destroy_leg
 *
 *   Co-simulation (the leg integrates itself): every host step set the inputs
 *     (thorlx_set_knee_motion, thorlx_set_link_load), call thorlx_advance(leg, t)
 *     and read the outputs (thorlx_get_knee_wrench, link and point kinematics,
 *     channels, energies).
 *   Derivative mode (the host integrates): thorlx_get_state_size,
 *     thorlx_get_state, thorlx_set_state, thorlx_calc_state_derivative; same
 *     inputs and outputs. The first thorlx_advance or thorlx_set_state fixes the
 *     mode; mixing them returns THORLX_ERR_ORDER.
 *
 * Units SI (s, m, rad, N, N m, J, Hz). Frame: the leg's Ground (SAE J211: X
 * forward, Y to the right, Z down; the knee clevis at the origin as built).
 * Rotation matrices are 3x3, row-major, R_GK: column j is axis j of the frame
 * expressed in Ground. docs/embedding.md explains every function in context.
 *
 * Errors: a status code (THORLX_OK = 0, the others negative) and, for a leg,
 * a message kept with the handle until its next failure (thorlx_get_error);
 * failures without a handle (creation, NULL handle) leave their message in a
 * per-thread global (thorlx_get_global_error). NULL handles, NULL arrays,
 * NaN or infinite numbers, unknown names and calls out of order are errors,
 * never crashes.
 *
 * Threads: legs share nothing; different legs may be used in parallel
 * threads, one thread per leg at a time.
 *
 * Versioning: THORLX_PLUGIN_ABI_VERSION changes whenever a function, a
 * constant or a meaning changes incompatibly; thorlx_create_leg* refuse a
 * host built against another version (THORLX_ERR_ABI_VERSION). Additions that
 * keep old hosts working do not change it. The shared library's SOVERSION
 * follows the ABI version. */

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define THORLX_PLUGIN_ABI_VERSION 1

#if defined(_WIN32)
#  ifdef THORLX_PLUGIN_BUILD
#    define THORLX_PLUGIN_API __declspec(dllexport)
#  else
#    define THORLX_PLUGIN_API __declspec(dllimport)
#  endif
#else
#  define THORLX_PLUGIN_API __attribute__((visibility("default")))
#endif

/* Status codes. */
#define THORLX_OK                    0
#define THORLX_ERR_NULL_HANDLE      -1  /* the leg handle is NULL */
#define THORLX_ERR_NULL_ARGUMENT    -2  /* a required pointer is NULL */
#define THORLX_ERR_INVALID_ARGUMENT -3  /* not finite, out of range, malformed, unknown integrator */
#define THORLX_ERR_NOT_FOUND        -4  /* unknown link, site, quantity, option, joint or parameter */
#define THORLX_ERR_ORDER            -5  /* call out of order: before init, after init, wrong mode, after a failure */
#define THORLX_ERR_ABI_VERSION      -6  /* the host was built against another THORLX_PLUGIN_ABI_VERSION */
#define THORLX_ERR_MODEL            -7  /* the model or scenario file does not read or build */
#define THORLX_ERR_SOLVER           -8  /* the integration failed; the leg cannot go on */
#define THORLX_ERR_BUFFER_TOO_SMALL -9  /* a text was truncated to fit the caller's buffer */
#define THORLX_ERR_INTERNAL        -10  /* anything else (a bug: please report the message) */

/* Knee mounts (thorlx_set_knee_mount). */
#define THORLX_KNEE_FIXED 0  /* welded to Ground, or the scenario's knee motion table */
#define THORLX_KNEE_HOST  1  /* the host moves the knee: thorlx_set_knee_motion every step */

/* Energies (thorlx_get_energies), J: kinetic + stored + dissipated = initial + external + balance error. */
#define THORLX_ENERGY_KINETIC       0
#define THORLX_ENERGY_STORED        1  /* elastic + gravity */
#define THORLX_ENERGY_DISSIPATED    2
#define THORLX_ENERGY_EXTERNAL_WORK 3  /* by the knee mount, the host's loads, applied moments */
#define THORLX_ENERGY_BALANCE_ERROR 4
#define THORLX_ENERGY_COUNT         5

/* Channel texts (thorlx_get_channel_text). */
#define THORLX_CHANNEL_ISO_CODE 0  /* 16-character ISO/TS 13499 code */
#define THORLX_CHANNEL_NAME     1
#define THORLX_CHANNEL_QUANTITY 2  /* the leg quantity behind it (thorlx_find_quantity) */
#define THORLX_CHANNEL_UNIT     3

typedef struct thorlx_leg thorlx_leg; /* opaque */

/* ---- version and errors ------------------------------------------------------ */

/* The ABI version this plugin implements (compare with THORLX_PLUGIN_ABI_VERSION). */
THORLX_PLUGIN_API int thorlx_get_abi_version(void);
/* The library version, e.g. "0.1.0" (a static string). */
THORLX_PLUGIN_API const char* thorlx_get_version(void);
/* A static English name of a status code, e.g. "THORLX_ERR_ORDER". */
THORLX_PLUGIN_API const char* thorlx_get_status_name(int status);
/* The message of the last failure on this leg ("" if none), truncated to size - 1. */
THORLX_PLUGIN_API int thorlx_get_error(const thorlx_leg* leg, char* buffer, size_t size);
/* The message of this thread's last failure without a handle (creation, NULL handle). */
THORLX_PLUGIN_API int thorlx_get_global_error(char* buffer, size_t size);

/* ---- lifecycle -------------------------------------------------------------- */

/* A leg of a model file (NULL: the bundled left leg, models/thorlx_left.urdf), to be
 * configured. abi_version: pass THORLX_PLUGIN_ABI_VERSION. Defaults: knee welded,
 * rk-merson at accuracy 1e-6, no leg step, channels at 10 kHz. On failure *leg is NULL. */
THORLX_PLUGIN_API int thorlx_create_leg(int abi_version, const char* model_file, thorlx_leg** leg);
/* A leg as a scenario file sets it up (model, options, joints, impactor, knee motion,
 * solver, output rate); thorlx_set_* may still change it before thorlx_init_leg. */
THORLX_PLUGIN_API int thorlx_create_leg_from_scenario(int abi_version, const char* scenario_file, thorlx_leg** leg);
/* Frees everything of the leg; NULL is ignored. */
THORLX_PLUGIN_API void thorlx_destroy_leg(thorlx_leg* leg);

/* Configuration: before thorlx_init_leg only (else THORLX_ERR_ORDER). */
/* integrator: rk-merson, rk3, rk-feldberg, explicit-euler, semi-explicit-euler2, verlet,
 * cpodes; accuracy in (0, 1) for error control; fixed_step s (0: adaptive);
 * max_step s (0: no limit beyond the output interval). */
THORLX_PLUGIN_API int thorlx_set_solver(thorlx_leg* leg, const char* integrator, double accuracy, double fixed_step,
                                        double max_step);
/* s, >= 0. 0: the leg integrates to every host time. > 0: it advances in whole leg
 * steps (after thorlx_advance(t) its time is the last multiple of leg_step not after t). */
THORLX_PLUGIN_API int thorlx_set_leg_step(thorlx_leg* leg, double leg_step);
/* Hz, in [0, 1e6]: the channel row is recorded at i / rate (thorlx_get_samples); 0: not recorded. */
THORLX_PLUGIN_API int thorlx_set_output_rate(thorlx_leg* leg, double rate);
/* THORLX_KNEE_FIXED or THORLX_KNEE_HOST. */
THORLX_PLUGIN_API int thorlx_set_knee_mount(thorlx_leg* leg, int mount);
/* A model option (<thorlx:option>, e.g. "tibia_skin") on (1) or off (0). */
THORLX_PLUGIN_API int thorlx_set_model_option(thorlx_leg* leg, const char* option, int on);
/* Initial position of a revolute (rad) or prismatic (m) joint; locked != 0 welds it there. */
THORLX_PLUGIN_API int thorlx_set_joint(thorlx_leg* leg, const char* joint, double position, int locked);
/* A model parameter by path "element.param", SI (docs/model.md). */
THORLX_PLUGIN_API int thorlx_set_parameter(thorlx_leg* leg, const char* path, double value);
/* m/s^2 in Ground (J211: +Z down); zero unless set. */
THORLX_PLUGIN_API int thorlx_set_gravity(thorlx_leg* leg, const double gravity[3]);

/* Builds the leg, its integrator and its initial state (t = 0). A model that does not
 * build returns THORLX_ERR_MODEL and leaves the leg configurable. */
THORLX_PLUGIN_API int thorlx_init_leg(thorlx_leg* leg);

/* ---- links, sites, quantities (after init) ---------------------------------------- */

THORLX_PLUGIN_API int thorlx_get_link_count(const thorlx_leg* leg, int* count);
THORLX_PLUGIN_API int thorlx_get_link_name(const thorlx_leg* leg, int link, char* buffer, size_t size);
/* Index of a link by name (e.g. "foot"); THORLX_ERR_NOT_FOUND lists the links in the message. */
THORLX_PLUGIN_API int thorlx_find_link(const thorlx_leg* leg, const char* name, int* link);
/* A model site (e.g. "ball_of_foot") as its link and position in the link frame, m. */
THORLX_PLUGIN_API int thorlx_find_site(const thorlx_leg* leg, const char* name, int* link, double point[3]);
/* Index of any quantity of the leg (e.g. "lower_load_cell.Fz", docs/channels.md). */
THORLX_PLUGIN_API int thorlx_find_quantity(const thorlx_leg* leg, const char* name, int* quantity);

/* ---- inputs (both modes) ---------------------------------------------------------- */

/* The knee clevis shall be at this pose and twist at time t (needs THORLX_KNEE_HOST):
 * position of its origin (m), rotation R_GK (row-major; NULL: as built), velocity of its
 * origin (m/s), angular velocity (rad/s, NULL: zero), all in Ground. From where the leg
 * next integrates it moves there along a cubic per coordinate, then on at these rates.
 * Call it every host step with the knee's state at the time you will advance to. */
THORLX_PLUGIN_API int thorlx_set_knee_motion(thorlx_leg* leg, double t, const double position[3],
                                             const double rotation[9], const double velocity[3],
                                             const double angular_velocity[3]);
/* The host's load on a link: force (N, Ground) at a point fixed on the link (m, link
 * frame) and a moment (N m, Ground; NULL: zero). Replaces the link's previous load and
 * holds until set again or cleared. */
THORLX_PLUGIN_API int thorlx_set_link_load(thorlx_leg* leg, int link, const double point[3], const double force[3],
                                           const double moment[3]);
THORLX_PLUGIN_API int thorlx_clear_loads(thorlx_leg* leg);

/* ---- co-simulation -------------------------------------------------------------- */

/* Integrates to host time t (>= the leg's time), sub-cycling with the leg's own
 * integrator, recording the channel row at each output time passed. THORLX_ERR_SOLVER
 * when the integration fails (the leg is unusable afterwards). */
THORLX_PLUGIN_API int thorlx_advance(thorlx_leg* leg, double t);

/* ---- derivative mode ------------------------------------------------------------ */

/* Length of the state vector y (coordinates, speeds, auxiliary states, Simbody order). */
THORLX_PLUGIN_API int thorlx_get_state_size(const thorlx_leg* leg, int* size);
/* The current time and y (size must equal thorlx_get_state_size). */
THORLX_PLUGIN_API int thorlx_get_state(const thorlx_leg* leg, double* t, double* y, int size);
/* Sets the time and y; the knee mount's coordinates are overwritten from its motion. */
THORLX_PLUGIN_API int thorlx_set_state(thorlx_leg* leg, double t, const double* y, int size);
/* dy/dt at the current state and inputs. */
THORLX_PLUGIN_API int thorlx_calc_state_derivative(thorlx_leg* leg, double* ydot, int size);

/* ---- outputs (both modes, at the leg's current time) ----------------------------------- */

THORLX_PLUGIN_API int thorlx_get_time(const thorlx_leg* leg, double* t);
/* The wrench the leg applies to the host's knee mount at the clevis origin, in Ground:
 * moment (N m) and force (N); apply it to your model (NULL for a part not wanted). */
THORLX_PLUGIN_API int thorlx_get_knee_wrench(const thorlx_leg* leg, double moment[3], double force[3]);
/* Pose of a link frame in Ground: origin (m) and R_GK (row-major; NULL if not wanted). */
THORLX_PLUGIN_API int thorlx_get_link_pose(const thorlx_leg* leg, int link, double position[3], double rotation[9]);
/* Angular velocity (rad/s) and velocity of the frame origin (m/s) of a link, in Ground. */
THORLX_PLUGIN_API int thorlx_get_link_velocity(const thorlx_leg* leg, int link, double angular[3], double linear[3]);
/* Position and velocity in Ground of a point fixed on a link (point in the link frame). */
THORLX_PLUGIN_API int thorlx_get_point_kinematics(const thorlx_leg* leg, int link, const double point[3],
                                                  double position[3], double velocity[3]);
/* THORLX_ENERGY_COUNT values, J. */
THORLX_PLUGIN_API int thorlx_get_energies(const thorlx_leg* leg, double energies[THORLX_ENERGY_COUNT]);
THORLX_PLUGIN_API int thorlx_get_quantity(const thorlx_leg* leg, int quantity, double* value);

/* Channels: the rows of the bundled channel table this leg has (ISO codes, SI, J211). */
THORLX_PLUGIN_API int thorlx_get_channel_count(const thorlx_leg* leg, int* count);
/* what: THORLX_CHANNEL_ISO_CODE, _NAME, _QUANTITY or _UNIT. */
THORLX_PLUGIN_API int thorlx_get_channel_text(const thorlx_leg* leg, int channel, int what, char* buffer, size_t size);
/* The channel row now (count = thorlx_get_channel_count values). */
THORLX_PLUGIN_API int thorlx_get_channel_values(const thorlx_leg* leg, double* values, int count);
/* Rows recorded at the output rate so far; sample i is at t = i * interval. */
THORLX_PLUGIN_API int thorlx_get_sample_count(const thorlx_leg* leg, long* count, double* interval);
/* Rows first .. first + rows - 1, row-major: values[r * channels + c]; channels must equal the count. */
THORLX_PLUGIN_API int thorlx_get_samples(const thorlx_leg* leg, long first, long rows, double* values, int channels);

/* ---- function pointer types, for hosts that dlopen the plugin --------------------------- */

typedef int (*thorlx_get_abi_version_fn)(void);
typedef const char* (*thorlx_get_version_fn)(void);
typedef const char* (*thorlx_get_status_name_fn)(int);
typedef int (*thorlx_get_error_fn)(const thorlx_leg*, char*, size_t);
typedef int (*thorlx_get_global_error_fn)(char*, size_t);
typedef int (*thorlx_create_leg_fn)(int, const char*, thorlx_leg**);
typedef int (*thorlx_create_leg_from_scenario_fn)(int, const char*, thorlx_leg**);
typedef void (*thorlx_destroy_leg_fn)(thorlx_leg*);
typedef int (*thorlx_set_solver_fn)(thorlx_leg*, const char*, double, double, double);
typedef int (*thorlx_set_leg_step_fn)(thorlx_leg*, double);
typedef int (*thorlx_set_output_rate_fn)(thorlx_leg*, double);
typedef int (*thorlx_set_knee_mount_fn)(thorlx_leg*, int);
typedef int (*thorlx_set_model_option_fn)(thorlx_leg*, const char*, int);
typedef int (*thorlx_set_joint_fn)(thorlx_leg*, const char*, double, int);
typedef int (*thorlx_set_parameter_fn)(thorlx_leg*, const char*, double);
typedef int (*thorlx_set_gravity_fn)(thorlx_leg*, const double*);
typedef int (*thorlx_init_leg_fn)(thorlx_leg*);
typedef int (*thorlx_get_link_count_fn)(const thorlx_leg*, int*);
typedef int (*thorlx_get_link_name_fn)(const thorlx_leg*, int, char*, size_t);
typedef int (*thorlx_find_link_fn)(const thorlx_leg*, const char*, int*);
typedef int (*thorlx_find_site_fn)(const thorlx_leg*, const char*, int*, double*);
typedef int (*thorlx_find_quantity_fn)(const thorlx_leg*, const char*, int*);
typedef int (*thorlx_set_knee_motion_fn)(thorlx_leg*, double, const double*, const double*, const double*,
                                         const double*);
typedef int (*thorlx_set_link_load_fn)(thorlx_leg*, int, const double*, const double*, const double*);
typedef int (*thorlx_clear_loads_fn)(thorlx_leg*);
typedef int (*thorlx_advance_fn)(thorlx_leg*, double);
typedef int (*thorlx_get_state_size_fn)(const thorlx_leg*, int*);
typedef int (*thorlx_get_state_fn)(const thorlx_leg*, double*, double*, int);
typedef int (*thorlx_set_state_fn)(thorlx_leg*, double, const double*, int);
typedef int (*thorlx_calc_state_derivative_fn)(thorlx_leg*, double*, int);
typedef int (*thorlx_get_time_fn)(const thorlx_leg*, double*);
typedef int (*thorlx_get_knee_wrench_fn)(const thorlx_leg*, double*, double*);
typedef int (*thorlx_get_link_pose_fn)(const thorlx_leg*, int, double*, double*);
typedef int (*thorlx_get_link_velocity_fn)(const thorlx_leg*, int, double*, double*);
typedef int (*thorlx_get_point_kinematics_fn)(const thorlx_leg*, int, const double*, double*, double*);
typedef int (*thorlx_get_energies_fn)(const thorlx_leg*, double*);
typedef int (*thorlx_get_quantity_fn)(const thorlx_leg*, int, double*);
typedef int (*thorlx_get_channel_count_fn)(const thorlx_leg*, int*);
typedef int (*thorlx_get_channel_text_fn)(const thorlx_leg*, int, int, char*, size_t);
typedef int (*thorlx_get_channel_values_fn)(const thorlx_leg*, double*, int);
typedef int (*thorlx_get_sample_count_fn)(const thorlx_leg*, long*, double*);
typedef int (*thorlx_get_samples_fn)(const thorlx_leg*, long, long, double*, int);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* THORLX_PLUGIN_H */
