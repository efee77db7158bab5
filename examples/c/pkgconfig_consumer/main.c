/* Minimal application using an installed knotwork through pkg-config:
 *   cc main.c $(pkg-config --cflags --libs knotwork) \
 *      -Wl,-rpath,$(pkg-config --variable=libdir knotwork)
 * (PKG_CONFIG_PATH=PREFIX/lib/pkgconfig if the prefix is not a system one.) */
#include <knotwork.h>

#include <stdio.h>

int main(void) {
    const double s = 0.70710678118654752440; /* sqrt(1/2): weight of the corners */
    const double knots[] = {0, 0, 0, .25, .25, .5, .5, .75, .75, 1, 1, 1};
    const double points[] = {1, 0, 1, 1, 0, 1, -1, 1, -1, 0, -1, -1, 0, -1, 1, -1, 1, 0};
    const double weights[] = {1, s, 1, s, 1, s, 1, s, 1};
    kw_nurbs_curve *circle = NULL;
    double p[2];

    if (kw_abi_version() != KW_ABI_VERSION) {
        fprintf(stderr, "knotwork ABI %u, built against %u\n", (unsigned)kw_abi_version(),
                (unsigned)KW_ABI_VERSION);
        return 1;
    }
    kw_status st = kw_nurbs_curve_new(2, 2, knots, 12, points, 9, weights, 9, &circle);
    if (st == KW_STATUS_OK) st = kw_nurbs_curve_evaluate(circle, 0.125, p, 2);
    if (st != KW_STATUS_OK) {
        char msg[256];
        kw_last_error_message(msg, sizeof msg, NULL);
        fprintf(stderr, "knotwork: %s: %s\n", kw_status_str(st), msg);
        kw_nurbs_curve_free(circle);
        return 1;
    }
    printf("knotwork %s: C(0.125) = (%.6f, %.6f)\n", kw_version_string(), p[0], p[1]);
    kw_nurbs_curve_free(circle);
    return 0;
}
