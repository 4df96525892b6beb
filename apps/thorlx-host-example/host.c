/* thorlx-host-example: a small crash-code host that couples the THOR-LX leg
 * through the C plugin ABI, loaded with dlopen.
 *
 * The coupling: the knee rides a decelerating sled (the host prescribes the
 * knee clevis motion every host step) while a toe-pan intrudes and pushes on
 * the ball of the foot (the host's own penalty contact, from the foot's
 * position and velocity that the leg reports, applied back as an external
 * force). The host steps at 10 us for 120 ms; the leg sub-cycles with its own
 * integrator. Writes the leg's channels at 10 kHz plus the host's view (knee
 * force, toe-pan force and intrusion) as CSV.
 *
 *   thorlx-host-example [--plugin PATH] [--model FILE.urdf] [--out FILE.csv]
 *                       [--host-step S] [--leg-step S] [--duration S]
 *
 * The plugin: --plugin, else $THORLX_PLUGIN, else libthorlx_plugin.so.1 on
 * the library path, else the build tree's. C99, no C++. */

#define _POSIX_C_SOURCE 200809L /* dlopen, with -std=c99 */

#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "thorlx/thorlx_plugin.h"

#ifndef THORLX_PLUGIN_BUILD_PATH
#define THORLX_PLUGIN_BUILD_PATH ""
#endif

/* The functions this host uses, resolved with dlsym. */
struct api {
    thorlx_get_abi_version_fn get_abi_version;
    thorlx_get_error_fn get_error;
    thorlx_get_global_error_fn get_global_error;
    thorlx_get_status_name_fn get_status_name;
    thorlx_create_leg_fn create_leg;
    thorlx_destroy_leg_fn destroy_leg;
    thorlx_set_solver_fn set_solver;
    thorlx_set_leg_step_fn set_leg_step;
    thorlx_set_output_rate_fn set_output_rate;
    thorlx_set_knee_mount_fn set_knee_mount;
    thorlx_init_leg_fn init_leg;
    thorlx_find_site_fn find_site;
    thorlx_set_knee_motion_fn set_knee_motion;
    thorlx_set_link_load_fn set_link_load;
    thorlx_advance_fn advance;
    thorlx_get_time_fn get_time;
    thorlx_get_knee_wrench_fn get_knee_wrench;
    thorlx_get_point_kinematics_fn get_point_kinematics;
    thorlx_get_energies_fn get_energies;
    thorlx_get_channel_count_fn get_channel_count;
    thorlx_get_channel_text_fn get_channel_text;
    thorlx_get_channel_values_fn get_channel_values;
};

static void* load_symbol(void* lib, const char* name) {
    void* p = dlsym(lib, name);
    if (!p) fprintf(stderr, "thorlx-host-example: the plugin lacks %s: %s\n", name, dlerror());
    return p;
}

#define LOAD(field, name)                                                  \
    do {                                                                   \
        *(void**)(&a->field) = load_symbol(lib, #name);                    \
        if (!a->field) return 0;                                           \
    } while (0)

static int load_api(void* lib, struct api* a) {
    LOAD(get_abi_version, thorlx_get_abi_version);
    LOAD(get_error, thorlx_get_error);
    LOAD(get_global_error, thorlx_get_global_error);
    LOAD(get_status_name, thorlx_get_status_name);
    LOAD(create_leg, thorlx_create_leg);
    LOAD(destroy_leg, thorlx_destroy_leg);
    LOAD(set_solver, thorlx_set_solver);
    LOAD(set_leg_step, thorlx_set_leg_step);
    LOAD(set_output_rate, thorlx_set_output_rate);
    LOAD(set_knee_mount, thorlx_set_knee_mount);
    LOAD(init_leg, thorlx_init_leg);
    LOAD(find_site, thorlx_find_site);
    LOAD(set_knee_motion, thorlx_set_knee_motion);
    LOAD(set_link_load, thorlx_set_link_load);
    LOAD(advance, thorlx_advance);
    LOAD(get_time, thorlx_get_time);
    LOAD(get_knee_wrench, thorlx_get_knee_wrench);
    LOAD(get_point_kinematics, thorlx_get_point_kinematics);
    LOAD(get_energies, thorlx_get_energies);
    LOAD(get_channel_count, thorlx_get_channel_count);
    LOAD(get_channel_text, thorlx_get_channel_text);
    LOAD(get_channel_values, thorlx_get_channel_values);
    return 1;
}

static void* open_plugin(const char* path) {
    const char* env = getenv("THORLX_PLUGIN");
    const char* tries[4];
    int n = 0, i;
    if (path) tries[n++] = path;
    else {
        if (env && *env) tries[n++] = env;
        tries[n++] = "libthorlx_plugin.so.1";
        if (*THORLX_PLUGIN_BUILD_PATH) tries[n++] = THORLX_PLUGIN_BUILD_PATH;
    }
    for (i = 0; i < n; ++i) {
        void* lib = dlopen(tries[i], RTLD_NOW | RTLD_LOCAL);
        if (lib) return lib;
    }
    for (i = 0; i < n; ++i) { /* none loaded: say why for each */
        dlopen(tries[i], RTLD_NOW | RTLD_LOCAL);
        fprintf(stderr, "thorlx-host-example: dlopen(%s): %s\n", tries[i], dlerror());
    }
    fprintf(stderr, "thorlx-host-example: no plugin: give --plugin PATH or set THORLX_PLUGIN\n");
    return NULL;
}

/* A failed call: the plugin's message, then leave. */
static int check(const struct api* a, const thorlx_leg* leg, int rc, const char* what) {
    char msg[1024];
    if (rc == THORLX_OK) return 1;
    if (leg) a->get_error(leg, msg, sizeof msg);
    else a->get_global_error(msg, sizeof msg);
    fprintf(stderr, "thorlx-host-example: %s failed (%s): %s\n", what, a->get_status_name(rc), msg);
    return 0;
}

/* ---- the host's own model: a decelerating sled and an intruding toe-pan ---- */

static const double PI = 3.14159265358979323846;

/* The sled (and the knee clevis on it) moves forward (+X) at 5 m/s and stops
 * with a half-sine deceleration pulse between 10 and 50 ms (peak 19.6 g); the
 * leg rides along from the start. */
static const double sled_v0 = 5.0, sled_t0 = 0.010, sled_T = 0.040;

static void sled(double t, double* x, double* v) {
    const double w = PI / sled_T;
    if (t <= sled_t0) {
        *x = sled_v0 * t;
        *v = sled_v0;
    } else if (t <= sled_t0 + sled_T) {
        const double s = t - sled_t0; /* v = v0 (1 + cos(w s)) / 2 */
        *x = sled_v0 * sled_t0 + 0.5 * sled_v0 * (s + sin(w * s) / w);
        *v = 0.5 * sled_v0 * (1 + cos(w * s));
    } else {
        *x = sled_v0 * sled_t0 + 0.5 * sled_v0 * sled_T;
        *v = 0;
    }
}

/* The toe-pan: a plane normal to Z that starts 2 mm below the ball of the foot
 * and intrudes 60 mm upward (-Z, toward the knee) along a smooth ramp from 20 to
 * 50 ms; it rides the sled in X (no friction, so X does not matter). */
static const double pan_gap = 0.002, pan_travel = 0.060, pan_t0 = 0.020, pan_T = 0.030;
static const double pan_k = 2.0e6, pan_c = 400.0; /* N/m, N s/m: a stiff padded pan */

static double pan_intrusion(double t, double* rate) {
    if (t <= pan_t0) { *rate = 0; return 0; }
    if (t >= pan_t0 + pan_T) { *rate = 0; return pan_travel; }
    {
        const double s = (t - pan_t0) / pan_T;
        *rate = pan_travel * PI / (2 * pan_T) * sin(PI * s);
        return pan_travel * (1 - cos(PI * s)) / 2;
    }
}

int main(int argc, char** argv) {
    const char* plugin = NULL;
    const char* model = NULL;
    const char* out_path = NULL; /* no --out: run and report, write nothing (a bare run leaves no file behind) */
    double host_step = 1e-5, leg_step = 0, duration = 0.120;
    struct api a;
    void* lib;
    thorlx_leg* leg = NULL;
    FILE* out = NULL;
    int i, nc = 0, foot = 0, status = 1;
    long k, steps;
    double ball[3], ball0[3], vball[3], pan_surface0, peak_pan = 0, peak_knee = 0, e[THORLX_ENERGY_COUNT];
    double* row = NULL;
    long every;
    char text[64];

    for (i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--plugin") && i + 1 < argc) plugin = argv[++i];
        else if (!strcmp(argv[i], "--model") && i + 1 < argc) model = argv[++i];
        else if (!strcmp(argv[i], "--out") && i + 1 < argc) out_path = argv[++i];
        else if (!strcmp(argv[i], "--host-step") && i + 1 < argc) host_step = atof(argv[++i]);
        else if (!strcmp(argv[i], "--leg-step") && i + 1 < argc) leg_step = atof(argv[++i]);
        else if (!strcmp(argv[i], "--duration") && i + 1 < argc) duration = atof(argv[++i]);
        else {
            fprintf(stderr, "usage: %s [--plugin PATH] [--model FILE.urdf] [--out FILE.csv] [--host-step S] "
                            "[--leg-step S] [--duration S]\n", argv[0]);
            return 2;
        }
    }
    if (!(host_step > 0) || !(duration > 0) || !(leg_step >= 0)) {
        fprintf(stderr, "thorlx-host-example: --host-step and --duration must be positive, --leg-step >= 0\n");
        return 2;
    }

    lib = open_plugin(plugin);
    if (!lib || !load_api(lib, &a)) return 1;
    if (a.get_abi_version() != THORLX_PLUGIN_ABI_VERSION)
        fprintf(stderr, "thorlx-host-example: the plugin implements ABI %d, this host ABI %d\n", a.get_abi_version(),
                THORLX_PLUGIN_ABI_VERSION);

    /* The leg: the bundled model (NULL) unless given, the knee on the host's mount,
     * RK3 at the host step (or the leg step), channels at 10 kHz. */
    if (!check(&a, NULL, a.create_leg(THORLX_PLUGIN_ABI_VERSION, model, &leg), "thorlx_create_leg")) goto done;
    if (!check(&a, leg, a.set_knee_mount(leg, THORLX_KNEE_HOST), "thorlx_set_knee_mount") ||
        !check(&a, leg, a.set_solver(leg, "rk3", 1e-5, leg_step > 0 ? leg_step : host_step, 0), "thorlx_set_solver") ||
        !check(&a, leg, a.set_leg_step(leg, leg_step), "thorlx_set_leg_step") ||
        !check(&a, leg, a.set_output_rate(leg, 10000), "thorlx_set_output_rate") ||
        !check(&a, leg, a.init_leg(leg), "thorlx_init_leg") ||
        !check(&a, leg, a.find_site(leg, "ball_of_foot", &foot, ball), "thorlx_find_site") ||
        !check(&a, leg, a.get_channel_count(leg, &nc), "thorlx_get_channel_count"))
        goto done;

    out = fopen(out_path ? out_path : "/dev/null", "w");
    if (!out) {
        fprintf(stderr, "thorlx-host-example: cannot write %s\n", out_path ? out_path : "/dev/null");
        goto done;
    }
    row = (double*)malloc(sizeof(double) * (size_t)nc);
    fprintf(out, "time_s,knee_Fx_N,knee_Fz_N,toe_pan_force_N,toe_pan_intrusion_m");
    for (i = 0; i < nc; ++i) {
        a.get_channel_text(leg, i, THORLX_CHANNEL_ISO_CODE, text, sizeof text);
        fprintf(out, ",%s", text);
    }
    fprintf(out, "\n");

    /* The leg starts riding the sled: the knee's initial motion, at t = 0. */
    {
        double x, v, p[3] = {0, 0, 0}, vel[3] = {0, 0, 0};
        sled(0, &x, &v);
        p[0] = x;
        vel[0] = v;
        if (!check(&a, leg, a.set_knee_motion(leg, 0, p, NULL, vel, NULL), "thorlx_set_knee_motion")) goto close;
    }
    a.get_point_kinematics(leg, foot, ball, ball0, vball);
    pan_surface0 = ball0[2] + pan_gap; /* J211: +Z down, the pan is below the foot */

    steps = (long)floor(duration / host_step + 0.5);
    every = (long)floor(1e-4 / host_step + 0.5); /* host steps per 100 us row */
    if (every < 1) every = 1;
    for (k = 0; k <= steps; ++k) {
        const double t = k * host_step, t_next = (k + 1) * host_step;
        double p[3], pv[3], x, v, rate, pen, pen_rate, f = 0, knee_m[3], knee_f[3];
        double knee_p[3] = {0, 0, 0}, knee_v[3] = {0, 0, 0}, force[3] = {0, 0, 0};

        /* Contact search at t: where is the ball of the foot against the pan? */
        a.get_point_kinematics(leg, foot, ball, p, pv);
        {
            const double surface = pan_surface0 - pan_intrusion(t, &rate);
            pen = p[2] - surface;        /* > 0: the foot is in the pan */
            pen_rate = pv[2] + rate;     /* the surface moves at -rate */
            if (pen > 0) f = pan_k * pen + pan_c * pen_rate;
            if (f < 0) f = 0;
        }
        a.get_knee_wrench(leg, knee_m, knee_f);
        if (f > peak_pan) peak_pan = f;
        if (fabs(knee_f[0]) > peak_knee) peak_knee = fabs(knee_f[0]);

        /* Every 100 us: the host's view and the leg's channel row. */
        if (k % every == 0) {
            if (!check(&a, leg, a.get_channel_values(leg, row, nc), "thorlx_get_channel_values")) goto close;
            fprintf(out, "%.6f,%.6g,%.6g,%.6g,%.6g", t, knee_f[0], knee_f[2], f, pan_intrusion(t, &rate));
            for (i = 0; i < nc; ++i) fprintf(out, ",%.9g", row[i]);
            fprintf(out, "\n");
        }
        if (k == steps) break;

        /* Inputs for [t, t_next]: the toe-pan force (up the tibia) at the ball of the
         * foot, the knee where the sled will be at t_next; then advance the leg. */
        force[2] = -f;
        sled(t_next, &x, &v);
        knee_p[0] = x;
        knee_v[0] = v;
        if (!check(&a, leg, a.set_link_load(leg, foot, ball, force, NULL), "thorlx_set_link_load") ||
            !check(&a, leg, a.set_knee_motion(leg, t_next, knee_p, NULL, knee_v, NULL), "thorlx_set_knee_motion") ||
            !check(&a, leg, a.advance(leg, t_next), "thorlx_advance"))
            goto close;
    }
    a.get_energies(leg, e);
    printf("thorlx-host-example: %.0f ms at a %.0f us host step; peak toe-pan force %.0f N, peak knee Fx %.0f N; "
           "energy: kinetic %.3f J, stored %.3f J, dissipated %.3f J, external work %.3f J, balance error %.2e J\n",
           duration * 1e3, host_step * 1e6, peak_pan, peak_knee, e[THORLX_ENERGY_KINETIC], e[THORLX_ENERGY_STORED],
           e[THORLX_ENERGY_DISSIPATED], e[THORLX_ENERGY_EXTERNAL_WORK], e[THORLX_ENERGY_BALANCE_ERROR]);
    if (out_path) printf("thorlx-host-example: wrote %s (%d channels + the host's 4 columns)\n", out_path, nc);
    else printf("thorlx-host-example: no --out FILE.csv given: the %d channels were not written\n", nc);
    status = 0;
close:
    free(row);
    fclose(out);
done:
    if (leg) a.destroy_leg(leg);
    dlclose(lib);
    return status;
}
