/* The installed plugin as a C host sees it: thorlx::thorlx_plugin from
 * find_package(thorlx), linked directly (no dlopen); a leg of the installed
 * model on a host's knee mount, a few steps, a load cell reading. */
#include <stdio.h>
#include <string.h>

#include <thorlx/thorlx_plugin.h>

int main(void) {
    const char* model = THORLX_INSTALLED_DATA "/models/thorlx_left.urdf";
    thorlx_leg* leg = NULL;
    char msg[1024];
    int foot = 0, q = 0, k;
    double ball[3], force[3] = {0, 0, -1000}, fz = 0, t = 0;
    if (thorlx_get_abi_version() != THORLX_PLUGIN_ABI_VERSION) return 1;
    if (thorlx_create_leg(THORLX_PLUGIN_ABI_VERSION, model, &leg) != THORLX_OK) {
        thorlx_get_global_error(msg, sizeof msg);
        fprintf(stderr, "%s\n", msg);
        return 1;
    }
    if (thorlx_set_solver(leg, "rk3", 1e-5, 1e-5, 0) || thorlx_init_leg(leg) ||
        thorlx_find_site(leg, "ball_of_foot", &foot, ball) || thorlx_find_quantity(leg, "lower_load_cell.Fz", &q) ||
        thorlx_set_link_load(leg, foot, ball, force, NULL)) {
        thorlx_get_error(leg, msg, sizeof msg);
        fprintf(stderr, "%s\n", msg);
        return 1;
    }
    for (k = 1; k <= 200; ++k)
        if (thorlx_advance(leg, k * 1e-4) != THORLX_OK) return 1;
    thorlx_get_quantity(leg, q, &fz);
    thorlx_get_time(leg, &t);
    thorlx_destroy_leg(leg);
    printf("installed thorlx_plugin %s (ABI %d): 1 kN under the ball, lower tibia Fz %.0f N at %.0f ms\n",
           thorlx_get_version(), thorlx_get_abi_version(), fz, t * 1e3);
    return fz < -100 ? 0 : 1; /* compression reads negative */
}
