/*
 * Happy path of the curve handle: create, clone, evaluate, read every accessor on both handles,
 * free both (run under valgrind/ASan: no leaks, no invalid access). Exit 0 on success.
 */
#include "kw_test.h"

#include <float.h>
#include <math.h>
#include <stdbool.h>

enum { DIM = 3, DEG = 3, NPTS = 6, NKNOTS = NPTS + DEG + 1 };

/* |a - b| within a few ulps of b (control points come back as (w x) / w). */
static int close_ulps(double a, double b) {
    return fabs(a - b) <= 4.0 * DBL_EPSILON * fmax(fabs(b), DBL_MIN);
}

static int arrays_equal(const double *a, const double *b, size_t n, int exact) {
    size_t i;
    for (i = 0; i < n; i++)
        if (exact ? a[i] != b[i] : !close_ulps(a[i], b[i])) return 0;
    return 1;
}

/* Two evaluations of the same point by different algorithms (evaluate uses per-span Bezier
 * forms, derivatives the basis functions) agree to rounding relative to the size of the
 * control polygon (largest coordinate magnitude 5 here), not to the size of each coordinate. */
static const double SCALE = 5.0;
static int same_point(const double *a, const double *b, size_t n) {
    size_t i;
    for (i = 0; i < n; i++)
        if (fabs(a[i] - b[i]) > 16.0 * DBL_EPSILON * SCALE) return 0;
    return 1;
}

/* Reads every accessor of `c` and compares with the definition. */
static void check_accessors(const char *name, const kw_nurbs_curve *c, const double *knots,
                            const double *points, const double *weights) {
    size_t v = 0, needed = 0;
    bool rational = !weights;
    double start = 0, end = 0, buf[64];
    printf("%s\n", name);
    if (KWT_STATUS(kw_nurbs_curve_degree(c, &v), KW_STATUS_OK) && v != DEG)
        KWT_FAIL("%s: degree %zu", name, v);
    if (KWT_STATUS(kw_nurbs_curve_dimension(c, &v), KW_STATUS_OK) && v != DIM)
        KWT_FAIL("%s: dimension %zu", name, v);
    if (KWT_STATUS(kw_nurbs_curve_control_point_count(c, &v), KW_STATUS_OK) && v != NPTS)
        KWT_FAIL("%s: control point count %zu", name, v);
    if (KWT_STATUS(kw_nurbs_curve_is_rational(c, &rational), KW_STATUS_OK) &&
        rational != (weights != NULL))
        KWT_FAIL("%s: is_rational %d", name, (int)rational);
    if (KWT_STATUS(kw_nurbs_curve_domain(c, &start, &end), KW_STATUS_OK) &&
        (start != knots[DEG] || end != knots[NPTS]))
        KWT_FAIL("%s: domain [%g, %g]", name, start, end);

    /* two-call pattern: query the size, then fetch */
    (void)KWT_STATUS(kw_nurbs_curve_knots(c, NULL, 0, &needed), KW_STATUS_BUFFER_TOO_SMALL);
    if (needed != NKNOTS) KWT_FAIL("%s: knots needed %zu", name, needed);
    if (KWT_STATUS(kw_nurbs_curve_knots(c, buf, needed, &needed), KW_STATUS_OK) &&
        !arrays_equal(buf, knots, NKNOTS, 1))
        KWT_FAIL("%s: knots differ", name);

    (void)KWT_STATUS(kw_nurbs_curve_control_points(c, NULL, 0, &needed),
                     KW_STATUS_BUFFER_TOO_SMALL);
    if (needed != NPTS * DIM) KWT_FAIL("%s: control points needed %zu", name, needed);
    if (KWT_STATUS(kw_nurbs_curve_control_points(c, buf, needed, &needed), KW_STATUS_OK) &&
        !arrays_equal(buf, points, NPTS * DIM, weights == NULL))
        KWT_FAIL("%s: control points differ", name);

    (void)KWT_STATUS(kw_nurbs_curve_weights(c, NULL, 0, &needed), KW_STATUS_BUFFER_TOO_SMALL);
    if (needed != NPTS) KWT_FAIL("%s: weights needed %zu", name, needed);
    if (KWT_STATUS(kw_nurbs_curve_weights(c, buf, needed, &needed), KW_STATUS_OK)) {
        size_t i;
        for (i = 0; i < NPTS; i++)
            if (buf[i] != (weights ? weights[i] : 1.0))
                KWT_FAIL("%s: weight %zu is %g", name, i, buf[i]);
    }
}

/* Evaluation on a grid: evaluate and evaluate_many agree bit for bit, derivatives(order 0) to
 * rounding; clamped ends interpolate the end control points. Results go to `grid`. */
enum { NGRID = 101 };
static void check_evaluation(const char *name, const kw_nurbs_curve *c, const double *points,
                             double grid[NGRID * DIM]) {
    double params[NGRID], one[DIM], ders[2 * DIM];
    size_t i;
    for (i = 0; i < NGRID; i++) params[i] = (double)i / (NGRID - 1);
    if (!KWT_STATUS(kw_nurbs_curve_evaluate_many(c, params, NGRID, grid, NGRID * DIM),
                    KW_STATUS_OK))
        return;
    for (i = 0; i < NGRID; i++) {
        if (!KWT_STATUS(kw_nurbs_curve_evaluate(c, params[i], one, DIM), KW_STATUS_OK)) return;
        if (!arrays_equal(one, grid + i * DIM, DIM, 1))
            KWT_FAIL("%s: evaluate and evaluate_many differ at t = %g", name, params[i]);
        if (!KWT_STATUS(kw_nurbs_curve_derivatives(c, params[i], 1, ders, 2 * DIM), KW_STATUS_OK))
            return;
        if (!same_point(one, ders, DIM))
            KWT_FAIL("%s: derivatives[0] and evaluate differ at t = %g", name, params[i]);
    }
    if (!same_point(grid, points, DIM) ||
        !same_point(grid + (NGRID - 1) * DIM, points + (NPTS - 1) * DIM, DIM))
        KWT_FAIL("%s: clamped curve does not interpolate its end points", name);
    /* an empty batch is valid */
    (void)KWT_STATUS(kw_nurbs_curve_evaluate_many(c, params, 0, one, 0), KW_STATUS_OK);
}

static void run(const double *weights) {
    double knots[NKNOTS] = {0, 0, 0, 0, 0.25, 0.6, 1, 1, 1, 1};
    double points[NPTS * DIM] = {
        0, 0, 0, /**/ 1, 2, 0.5, /**/ 2.5, -1, 1, /**/ 3, 0.5, 2, /**/ 4, 1, -1, /**/ 5, 0, 0,
    };
    const double knots0[NKNOTS] = {0, 0, 0, 0, 0.25, 0.6, 1, 1, 1, 1};
    double points0[NPTS * DIM];
    double w[NPTS];
    double g1[NGRID * DIM], g2[NGRID * DIM], g3[NGRID * DIM];
    kw_nurbs_curve *c = NULL, *d = NULL;
    const char *kind = weights ? "rational" : "polynomial";
    memcpy(points0, points, sizeof points);
    if (weights) memcpy(w, weights, sizeof w);

    if (!KWT_STATUS(kw_nurbs_curve_new(DIM, DEG, knots, NKNOTS, points, NPTS, weights ? w : NULL,
                                       weights ? NPTS : 0, &c),
                    KW_STATUS_OK) ||
        c == NULL)
        return;
    /* the curve owns a copy: scribbling over the inputs changes nothing */
    memset(knots, 0, sizeof knots);
    memset(points, 0, sizeof points);
    memset(w, 0, sizeof w);

    if (!KWT_STATUS(kw_nurbs_curve_clone(c, &d), KW_STATUS_OK) || d == NULL) {
        kw_nurbs_curve_free(c);
        return;
    }
    if (c == d) KWT_FAIL("clone returned the same handle");
    printf("%s curve: original %p, clone %p\n", kind, (void *)c, (void *)d);

    check_accessors("  original", c, knots0, points0, weights);
    check_accessors("  clone", d, knots0, points0, weights);
    check_evaluation("original", c, points0, g1);
    check_evaluation("clone", d, points0, g2);
    if (!arrays_equal(g1, g2, NGRID * DIM, 1)) KWT_FAIL("clone evaluates differently");

    /* handles are independent: the original stays valid after the clone is freed */
    kw_nurbs_curve_free(d);
    check_evaluation("original after freeing the clone", c, points0, g3);
    if (!arrays_equal(g1, g3, NGRID * DIM, 1)) KWT_FAIL("original changed after freeing clone");
    check_accessors("  original after freeing the clone", c, knots0, points0, weights);
    kw_nurbs_curve_free(c);
    printf("  C(0.5) = (%.17g, %.17g, %.17g)\n", g1[50 * DIM], g1[50 * DIM + 1], g1[50 * DIM + 2]);
}

int main(void) {
    const double weights[NPTS] = {1, 0.5, 2, 0.75, 3, 1};
    run(NULL);
    run(weights);
    kw_nurbs_curve_free(NULL);
    if (kwt_failures) {
        fprintf(stderr, "%d failures\n", kwt_failures);
        return 1;
    }
    puts("lifecycle: all checks passed");
    return 0;
}
