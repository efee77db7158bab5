/*
 * Exact-math checks through the C ABI, against closed forms computed here (independent of the
 * library):
 *  1. the 9-point rational quadratic full circle (The NURBS Book Ex. 7.1) and a 3-point 90 degree
 *     arc, both of radius 1 about a non-origin centre: |C(t) - centre| = 1 within 1e-14 on a
 *     dense grid, tangent perpendicular to the radius within 1e-13, curvature 1, and the
 *     parametrization sweeps exactly the expected angle;
 *  2. a clamped cubic with interior knots (one double) whose control points come from the polar
 *     form (blossom) of a known cubic polynomial: C(t) = p(t) within 1e-13 and derivatives 1..3
 *     equal p', p'', p''' within 1e-13, derivatives 4 and 5 are exactly zero. Also as a NURBS
 *     with constant weights 3 (exercises the rational quotient rule; there w^(k) = sum N^(k) w_i
 *     is only zero up to rounding, so derivatives get 1e-12 and those above the degree too).
 * Prints the maximum errors; exits 1 if any exceeds its tolerance.
 */
#include "kw_test.h"

#include <math.h>

#define PI 3.14159265358979323846

static const double CX = 2.5, CY = -1.25; /* centre */

typedef struct {
    double radius, tangent, curvature, sweep;
} circle_errors;

/* Checks a planar arc of radius 1 about (CX, CY) sampled at `n` uniform parameters. */
static circle_errors check_arc(const char *name, const kw_nurbs_curve *c, size_t n,
                               double expected_sweep) {
    circle_errors e = {0, 0, 0, 0};
    double t0, t1, prev_angle = 0, sweep = 0;
    double *params = malloc(n * sizeof *params), *pts = malloc(2 * n * sizeof *pts);
    size_t i;
    if (!params || !pts) {
        KWT_FAIL("out of memory");
        exit(1);
    }
    if (!KWT_STATUS(kw_nurbs_curve_domain(c, &t0, &t1), KW_STATUS_OK)) exit(1);
    for (i = 0; i < n; i++) params[i] = i + 1 == n ? t1 : t0 + (t1 - t0) * (double)i / (double)(n - 1);
    if (!KWT_STATUS(kw_nurbs_curve_evaluate_many(c, params, n, pts, 2 * n), KW_STATUS_OK)) exit(1);
    for (i = 0; i < n; i++) {
        double d[3 * 2], one[2];
        double x = pts[2 * i] - CX, y = pts[2 * i + 1] - CY;
        double r = hypot(x, y);
        double dx, dy, ddx, ddy, speed, cosang, kappa, angle;
        if (fabs(r - 1.0) > e.radius) e.radius = fabs(r - 1.0);

        if (!KWT_STATUS(kw_nurbs_curve_evaluate(c, params[i], one, 2), KW_STATUS_OK)) exit(1);
        if (one[0] != pts[2 * i] || one[1] != pts[2 * i + 1])
            KWT_FAIL("%s: evaluate and evaluate_many differ at t = %.17g", name, params[i]);

        if (!KWT_STATUS(kw_nurbs_curve_derivatives(c, params[i], 2, d, 6), KW_STATUS_OK)) exit(1);
        dx = d[2], dy = d[3], ddx = d[4], ddy = d[5];
        speed = hypot(dx, dy);
        cosang = fabs(x * dx + y * dy) / (r * speed); /* cos of the angle radius/tangent */
        if (cosang > e.tangent) e.tangent = cosang;
        kappa = fabs(dx * ddy - dy * ddx) / (speed * speed * speed);
        if (fabs(kappa - 1.0) > e.curvature) e.curvature = fabs(kappa - 1.0);
        /* counter-clockwise: the tangent is the radius turned by +90 degrees */
        if (x * dy - y * dx <= 0)
            KWT_FAIL("%s: not counter-clockwise at t = %.17g", name, params[i]);

        angle = atan2(y, x);
        if (i > 0) {
            double step = angle - prev_angle;
            if (step < -PI) step += 2 * PI;
            if (step > PI) step -= 2 * PI;
            if (step <= 0) KWT_FAIL("%s: angle not increasing at t = %.17g", name, params[i]);
            sweep += step;
        }
        prev_angle = angle;
    }
    e.sweep = fabs(sweep - expected_sweep);
    printf("%-28s %6zu params: max |r-1| = %.3e, max |cos(radius,tangent)| = %.3e, "
           "max |kappa-1| = %.3e, |sweep error| = %.3e\n",
           name, n, e.radius, e.tangent, e.curvature, e.sweep);
    if (e.radius > 1e-14) KWT_FAIL("%s: radius error %.3e > 1e-14", name, e.radius);
    if (e.tangent > 1e-13) KWT_FAIL("%s: tangent not perpendicular: %.3e > 1e-13", name, e.tangent);
    if (e.curvature > 1e-12) KWT_FAIL("%s: curvature error %.3e > 1e-12", name, e.curvature);
    if (e.sweep > 1e-12) KWT_FAIL("%s: swept angle off by %.3e", name, e.sweep);
    free(params);
    free(pts);
    return e;
}

static void expect_point(const char *name, const kw_nurbs_curve *c, double t, double x, double y) {
    double p[2];
    if (!KWT_STATUS(kw_nurbs_curve_evaluate(c, t, p, 2), KW_STATUS_OK)) return;
    if (fabs(p[0] - x) > 1e-15 * 4 || fabs(p[1] - y) > 1e-15 * 4)
        KWT_FAIL("%s: C(%g) = (%.17g, %.17g), expected (%.17g, %.17g)", name, t, p[0], p[1], x, y);
}

static void circles(void) {
    const double s = sqrt(2.0) / 2.0;
    const double u[9][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0},
                            {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
    const double knots[12] = {0, 0, 0, .25, .25, .5, .5, .75, .75, 1, 1, 1};
    const double w[9] = {1, s, 1, s, 1, s, 1, s, 1};
    double pts[18];
    kw_nurbs_curve *c = NULL;
    size_t i;
    for (i = 0; i < 9; i++) pts[2 * i] = CX + u[i][0], pts[2 * i + 1] = CY + u[i][1];

    if (!KWT_STATUS(kw_nurbs_curve_new(2, 2, knots, 12, pts, 9, w, 9, &c), KW_STATUS_OK)) exit(1);
    check_arc("full circle (9 points)", c, 10001, 2 * PI);
    expect_point("full circle", c, 0.0, CX + 1, CY);
    expect_point("full circle", c, 0.25, CX, CY + 1);
    expect_point("full circle", c, 0.5, CX - 1, CY);
    expect_point("full circle", c, 0.75, CX, CY - 1);
    expect_point("full circle", c, 1.0, CX + 1, CY);
    kw_nurbs_curve_free(c);

    c = NULL;
    {
        const double k3[6] = {0, 0, 0, 1, 1, 1};
        const double w3[3] = {1, s, 1};
        if (!KWT_STATUS(kw_nurbs_curve_new(2, 2, k3, 6, pts, 3, w3, 3, &c), KW_STATUS_OK)) exit(1);
    }
    check_arc("quarter arc (3 points)", c, 10001, PI / 2);
    expect_point("quarter arc", c, 0.5, CX + s, CY + s);
    kw_nurbs_curve_free(c);
}

/* ---------------------------------------------------------------------------------------- */
/* Polynomial reproduction.                                                                  */

enum { PDIM = 3, PDEG = 3, PN = 8, PK = PN + PDEG + 1 };

/* p_d(t) = A[d][0] + A[d][1] t + A[d][2] t^2 + A[d][3] t^3 */
static const double A[PDIM][4] = {
    {0.5, -1.25, 0.75, 0.3},
    {-2.0, 0.5, -1.5, 1.0},
    {1.0, 2.0, 0.25, -0.6},
};

/* k-th derivative of p_d at t (k = 0..5). */
static double poly(int d, int k, double t) {
    const double *a = A[d];
    switch (k) {
    case 0: return a[0] + t * (a[1] + t * (a[2] + t * a[3]));
    case 1: return a[1] + t * (2 * a[2] + t * 3 * a[3]);
    case 2: return 2 * a[2] + 6 * a[3] * t;
    case 3: return 6 * a[3];
    default: return 0.0;
    }
}

/* Polar form (blossom) of p_d: symmetric, multi-affine, f(t, t, t) = p_d(t). The control
 * point i of a degree-3 B-spline is f(u_{i+1}, u_{i+2}, u_{i+3}) (The NURBS Book 2.8; de Boor). */
static double blossom(int d, double u1, double u2, double u3) {
    const double *a = A[d];
    return a[0] + a[1] * (u1 + u2 + u3) / 3.0 + a[2] * (u1 * u2 + u1 * u3 + u2 * u3) / 3.0 +
           a[3] * u1 * u2 * u3;
}

static void polynomial(int rational) {
    const double knots[PK] = {-1, -1, -1, -1, -0.25, 0.5, 0.5, 1.25, 2, 2, 2, 2};
    double pts[PN * PDIM], w[PN];
    double err[6] = {0, 0, 0, 0, 0, 0};
    const char *name = rational ? "cubic, NURBS w = 3" : "cubic polynomial";
    kw_nurbs_curve *c = NULL;
    enum { NT = 3001, NEXTRA = 3 * PK };
    double ts[NT + NEXTRA];
    size_t i, nt = 0, nonzero = 0;
    int d, k;
    for (i = 0; i < PN; i++) {
        for (d = 0; d < PDIM; d++)
            pts[i * PDIM + d] = blossom(d, knots[i + 1], knots[i + 2], knots[i + 3]);
        w[i] = 3.0;
    }
    if (!KWT_STATUS(kw_nurbs_curve_new(PDIM, PDEG, knots, PK, pts, PN, rational ? w : NULL,
                                       rational ? PN : 0, &c),
                    KW_STATUS_OK))
        exit(1);
    for (i = 0; i < NT; i++) ts[nt++] = i + 1 == NT ? 2.0 : -1.0 + 3.0 * (double)i / (NT - 1);
    for (i = 0; i < PK; i++) { /* every knot, exactly, and one ulp either side */
        ts[nt++] = knots[i];
        if (knots[i] > knots[0]) ts[nt++] = nextafter(knots[i], -INFINITY);
        if (knots[i] < knots[PK - 1]) ts[nt++] = nextafter(knots[i], INFINITY);
    }

    for (i = 0; i < nt; i++) {
        double der[6 * PDIM], pt[PDIM];
        if (!KWT_STATUS(kw_nurbs_curve_derivatives(c, ts[i], 5, der, 6 * PDIM), KW_STATUS_OK))
            exit(1);
        if (!KWT_STATUS(kw_nurbs_curve_evaluate(c, ts[i], pt, PDIM), KW_STATUS_OK)) exit(1);
        for (d = 0; d < PDIM; d++) {
            double e0 = fabs(pt[d] - poly(d, 0, ts[i]));
            if (e0 > err[0]) err[0] = e0;
            for (k = 0; k <= 5; k++) {
                double e = fabs(der[k * PDIM + d] - poly(d, k, ts[i]));
                if (e > err[k]) err[k] = e;
                /* above the degree: structurally zero for a polynomial B-spline; for the NURBS
                 * the quotient rule carries the rounding of w^(k) = sum N^(k) w_i (not exactly 0) */
                if (k > PDEG && !rational && der[k * PDIM + d] != 0.0 && nonzero++ < 5)
                    KWT_FAIL("%s: derivative %d at t = %.17g is %.3e, not 0", name, k, ts[i],
                             der[k * PDIM + d]);
            }
        }
    }
    printf("%-28s %6zu params: max error C %.3e, C' %.3e, C'' %.3e, C''' %.3e, C'''' %.3e, "
           "C^(5) %.3e\n",
           name, nt, err[0], err[1], err[2], err[3], err[4], err[5]);
    for (k = 0; k <= 5; k++) {
        /* rational: the same polynomial through the quotient rule, with rounding in w^(k) */
        const double tol = rational && k > 0 ? 1e-12 : 1e-13;
        if (err[k] > tol) KWT_FAIL("%s: derivative %d max error %.3e > %.0e", name, k, err[k], tol);
    }
    if (nonzero > 5) KWT_FAIL("%s: %zu more non-zero derivatives above the degree", name, nonzero - 5);
    kw_nurbs_curve_free(c);
}

int main(void) {
    circles();
    polynomial(0);
    polynomial(1);
    if (kwt_failures) {
        fprintf(stderr, "%d failures\n", kwt_failures);
        return 1;
    }
    puts("exact math: all checks passed");
    return 0;
}
