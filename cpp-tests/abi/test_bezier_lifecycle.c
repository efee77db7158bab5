/*
 * Happy path of kw_bezier_curve: create (polynomial and rational), clone, every accessor,
 * evaluate / evaluate_many / derivatives / blossom, split, segment, elevate, reduce, the NURBS
 * conversions both ways and the basis conversions. Every handle is created and freed exactly
 * once (run under valgrind/ASan for leaks and double frees), and every result is checked
 * against the input: pieces and elevated / converted curves evaluate like it, a reduction of
 * an elevated curve gives it back, end points and end derivatives follow from the control
 * points. Exit 0 on success.
 */
#include "kw_test.h"

#include <math.h>
#include <stdbool.h>

enum { DIM = 3, N = 5, DEG = N - 1, NGRID = 33 };

static const double P[N * DIM] = {
    0, 0, 0, /**/ 1, 2, 0.5, /**/ 2.5, -1, 1, /**/ 3, 0.5, 2, /**/ 4, 1, -1,
};
static const double W[N] = {1, 2, 0.5, 1.5, 1};
static const double TOL = 1e-12;

static double dist(const double *a, const double *b) {
    double s = 0;
    size_t i;
    for (i = 0; i < DIM; i++) s += (a[i] - b[i]) * (a[i] - b[i]);
    return sqrt(s);
}

static void eval(const kw_bezier_curve *c, double t, double *out) {
    (void)KWT_STATUS(kw_bezier_curve_evaluate(c, t, out, DIM), KW_STATUS_OK);
}

/* max |a(t) - b(map(t))| over a grid, with map(t) = lo + (hi - lo) t */
static double gap(const kw_bezier_curve *a, const kw_bezier_curve *b, double lo, double hi) {
    double worst = 0, p[DIM], q[DIM];
    size_t k;
    for (k = 0; k < NGRID; k++) {
        double t = (double)k / (NGRID - 1);
        eval(a, t, p);
        eval(b, lo + (hi - lo) * t, q);
        if (dist(p, q) > worst) worst = dist(p, q);
    }
    return worst;
}

static void check_curve(const double *weights) {
    kw_bezier_curve *c = NULL, *cl = NULL, *l = NULL, *r = NULL, *s = NULL, *e = NULL, *red = NULL,
                    *back = NULL;
    kw_nurbs_curve *n = NULL;
    size_t v = 0, needed = 0, k;
    bool rat = !weights;
    double buf[N * DIM], ts[NGRID], many[NGRID * DIM], d[3 * DIM], p[DIM], err = -1;
    double args[DEG];

    if (!KWT_STATUS(kw_bezier_curve_new(DIM, P, N, weights, weights ? N : 0, &c), KW_STATUS_OK))
        return;
    KWT_CHECK(KWT_STATUS(kw_bezier_curve_degree(c, &v), KW_STATUS_OK) && v == DEG);
    KWT_CHECK(KWT_STATUS(kw_bezier_curve_dimension(c, &v), KW_STATUS_OK) && v == DIM);
    KWT_CHECK(KWT_STATUS(kw_bezier_curve_is_rational(c, &rat), KW_STATUS_OK) && rat == !!weights);
    KWT_CHECK(KWT_STATUS(kw_bezier_curve_control_points(c, buf, N * DIM, &needed), KW_STATUS_OK) &&
              needed == N * DIM);
    for (k = 0; k < N * DIM; k++) KWT_CHECK(fabs(buf[k] - P[k]) <= 1e-15);
    KWT_CHECK(KWT_STATUS(kw_bezier_curve_weights(c, buf, N, &needed), KW_STATUS_OK) && needed == N);
    for (k = 0; k < N; k++) KWT_CHECK(buf[k] == (weights ? weights[k] : 1.0));

    (void)KWT_STATUS(kw_bezier_curve_clone(c, &cl), KW_STATUS_OK);
    KWT_CHECK(cl != NULL && cl != c && gap(c, cl, 0, 1) == 0.0);

    /* end points and end derivatives: C(0) = P0, C'(0) = n w1/w0 (P1 - P0) */
    eval(c, 0.0, p);
    KWT_CHECK(dist(p, P) <= 1e-15);
    eval(c, 1.0, p);
    KWT_CHECK(dist(p, P + DEG * DIM) <= 1e-14);
    (void)KWT_STATUS(kw_bezier_curve_derivatives(c, 0.0, 2, d, 3 * DIM), KW_STATUS_OK);
    for (k = 0; k < DIM; k++) {
        double ratio = weights ? weights[1] / weights[0] : 1.0;
        KWT_CHECK(fabs(d[DIM + k] - DEG * ratio * (P[DIM + k] - P[k])) <= 1e-12);
    }

    for (k = 0; k < NGRID; k++) ts[k] = (double)k / (NGRID - 1);
    (void)KWT_STATUS(kw_bezier_curve_evaluate_many(c, ts, NGRID, many, NGRID * DIM), KW_STATUS_OK);
    for (k = 0; k < NGRID; k++) {
        eval(c, ts[k], p);
        KWT_CHECK(dist(p, many + k * DIM) == 0.0);
    }

    /* the blossom on the diagonal is the curve */
    for (k = 0; k < DEG; k++) args[k] = 0.3;
    (void)KWT_STATUS(kw_bezier_curve_blossom(c, args, DEG, buf, DIM), KW_STATUS_OK);
    eval(c, 0.3, p);
    KWT_CHECK(dist(buf, p) <= 1e-14);

    if (KWT_STATUS(kw_bezier_curve_split(c, 0.4, &l, &r), KW_STATUS_OK)) {
        KWT_CHECK(gap(l, c, 0.0, 0.4) <= TOL);
        KWT_CHECK(gap(r, c, 0.4, 1.0) <= TOL);
    }
    if (KWT_STATUS(kw_bezier_curve_segment(c, 0.1, 0.8, &s), KW_STATUS_OK))
        KWT_CHECK(gap(s, c, 0.1, 0.8) <= TOL);
    if (KWT_STATUS(kw_bezier_curve_elevate(c, 3, &e), KW_STATUS_OK)) {
        KWT_CHECK(KWT_STATUS(kw_bezier_curve_degree(e, &v), KW_STATUS_OK) && v == DEG + 3);
        KWT_CHECK(gap(e, c, 0, 1) <= TOL);
        if (KWT_STATUS(kw_bezier_curve_reduce(e, 3, &red, &err), KW_STATUS_OK)) {
            KWT_CHECK(err >= 0 && err <= TOL);
            KWT_CHECK(gap(red, c, 0, 1) <= TOL);
        }
    }
    if (KWT_STATUS(kw_bezier_curve_to_nurbs(c, &n), KW_STATUS_OK)) {
        double q[DIM];
        for (k = 0; k < NGRID; k++) {
            eval(c, ts[k], p);
            (void)KWT_STATUS(kw_nurbs_curve_evaluate(n, ts[k], q, DIM), KW_STATUS_OK);
            KWT_CHECK(dist(p, q) <= TOL);
        }
        if (KWT_STATUS(kw_nurbs_curve_to_bezier_curve(n, &back), KW_STATUS_OK))
            KWT_CHECK(gap(back, c, 0, 1) <= TOL);
    }
    kw_bezier_curve_free(back);
    kw_nurbs_curve_free(n);
    kw_bezier_curve_free(red);
    kw_bezier_curve_free(e);
    kw_bezier_curve_free(s);
    kw_bezier_curve_free(r);
    kw_bezier_curve_free(l);
    kw_bezier_curve_free(cl);
    kw_bezier_curve_free(c);
}

static void check_bases(void) {
    double a[N * DIM], b[N * DIM], m[N * N], inv[N * N], h[4 * DIM], g[4 * DIM];
    double hm[16], bm[16];
    size_t i, j, k;
    /* power form: Horner equals the Bernstein sum at t = 0.7 */
    if (KWT_STATUS(kw_bezier_to_power(P, N, DIM, a, N * DIM), KW_STATUS_OK)) {
        kw_bezier_curve *c = NULL;
        double p[DIM], q[DIM] = {0, 0, 0};
        const double t = 0.7;
        for (j = N; j-- > 0;)
            for (k = 0; k < DIM; k++) q[k] = q[k] * t + a[j * DIM + k];
        if (KWT_STATUS(kw_bezier_curve_new(DIM, P, N, NULL, 0, &c), KW_STATUS_OK)) {
            eval(c, t, p);
            KWT_CHECK(dist(p, q) <= 1e-12);
        }
        kw_bezier_curve_free(c);
        (void)KWT_STATUS(kw_power_to_bezier(a, N, DIM, b, N * DIM), KW_STATUS_OK);
        for (k = 0; k < N * DIM; k++) KWT_CHECK(fabs(b[k] - P[k]) <= 1e-12);
    }
    /* the matrices are inverse */
    (void)KWT_STATUS(kw_bezier_power_matrix(DEG, m, N * N), KW_STATUS_OK);
    (void)KWT_STATUS(kw_power_bezier_matrix(DEG, inv, N * N), KW_STATUS_OK);
    for (i = 0; i < N; i++)
        for (j = 0; j < N; j++) {
            double s = 0;
            for (k = 0; k < N; k++) s += m[i * N + k] * inv[k * N + j];
            KWT_CHECK(fabs(s - (i == j ? 1.0 : 0.0)) <= 1e-12);
        }
    (void)KWT_STATUS(kw_hermite_bezier_matrix(hm, 16), KW_STATUS_OK);
    (void)KWT_STATUS(kw_bezier_hermite_matrix(bm, 16), KW_STATUS_OK);
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            double s = 0;
            for (k = 0; k < 4; k++) s += hm[i * 4 + k] * bm[k * 4 + j];
            KWT_CHECK(fabs(s - (i == j ? 1.0 : 0.0)) <= 1e-15);
        }
    /* Hermite round trip of the first four points */
    if (KWT_STATUS(kw_bezier_to_hermite(P, 4, DIM, h, 4 * DIM), KW_STATUS_OK) &&
        KWT_STATUS(kw_hermite_to_bezier(h, 4, DIM, g, 4 * DIM), KW_STATUS_OK))
        for (k = 0; k < 4 * DIM; k++) KWT_CHECK(fabs(g[k] - P[k]) <= 1e-14);
}

int main(void) {
    check_curve(NULL);
    check_curve(W);
    check_bases();
    if (kwt_failures) {
        fprintf(stderr, "%d failures\n", kwt_failures);
        return 1;
    }
    puts("bezier lifecycle: all checks passed");
    return 0;
}
