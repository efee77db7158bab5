/*
 * Happy path of the curve operations and constructors added with the list handle:
 * insert_knot, refine, refine_oslo, remove_knot, elevate_degree, split, segment, clamp,
 * unclamp, reverse, reparameterize, to_bezier + kw_nurbs_curve_list (_len/_get/_free), circle,
 * ellipse_arc and conic_arc.
 * Every result is a new handle (distinct from the input, freed exactly once: run under
 * valgrind/ASan for leaks and double frees) and is checked against the input curve:
 *   - operations that keep the curve (insertion, refinement, elevation, clamping and
 *     unclamping, Bezier pieces, split and segment pieces) evaluate like the input on their
 *     domain;
 *   - reverse and reparameterize evaluate like the input at the mapped parameter;
 *   - the counts that follow from the algorithms (control points, degree, knots, domains);
 *   - remove_knot writes *removed and *error; circles, ellipse and conic arcs lie on their
 *     conic.
 * The input curve is compared before and after: operations never modify it. Exit 0 on success.
 */
#include "kw_test.h"

#include <float.h>
#include <math.h>
#include <stdbool.h>

enum { DIM = 3, DEG = 3, NPTS = 6, NKNOTS = NPTS + DEG + 1, NGRID = 65 };

static const double KNOTS[NKNOTS] = {0, 0, 0, 0, 0.25, 0.6, 1, 1, 1, 1};
static const double POINTS[NPTS * DIM] = {
    0, 0, 0, /**/ 1, 2, 0.5, /**/ 2.5, -1, 1, /**/ 3, 0.5, 2, /**/ 4, 1, -1, /**/ 5, 0, 0,
};
/* Weights for which removing the knot 0.25 has a valid (positive-weight) solution; with
 * {1, 0.5, 2, 0.75, 3, 1} the removal would need a weight <= 0 and is refused (tested below). */
static const double WEIGHTS[NPTS] = {1, 2, 2, 1.5, 3, 1};
static const double WEIGHTS_NO_REMOVAL[NPTS] = {1, 0.5, 2, 0.75, 3, 1};
/* Absolute tolerance for "the same curve" (control polygon coordinates are at most 5). */
static const double TOL = 1e-12;

static const char *kind = "";

/* --- small accessors (each failure is reported; results default to 0) --------------------- */

static size_t count_of(const kw_nurbs_curve *c) {
    size_t n = 0;
    (void)KWT_STATUS(kw_nurbs_curve_control_point_count(c, &n), KW_STATUS_OK);
    return n;
}

static size_t degree_of(const kw_nurbs_curve *c) {
    size_t p = 0;
    (void)KWT_STATUS(kw_nurbs_curve_degree(c, &p), KW_STATUS_OK);
    return p;
}

static void domain_of(const kw_nurbs_curve *c, double *a, double *b) {
    *a = *b = 0;
    (void)KWT_STATUS(kw_nurbs_curve_domain(c, a, b), KW_STATUS_OK);
}

/* The knots into buf (at most cap); returns the count. */
static size_t knots_of(const kw_nurbs_curve *c, double *buf, size_t cap) {
    size_t needed = 0;
    if (!KWT_STATUS(kw_nurbs_curve_knots(c, buf, cap, &needed), KW_STATUS_OK)) return 0;
    return needed;
}

static size_t multiplicity(const double *k, size_t n, double u) {
    size_t i, m = 0;
    for (i = 0; i < n; i++) m += k[i] == u;
    return m;
}

static void point_at(const kw_nurbs_curve *c, double t, double p[DIM]) {
    if (!KWT_STATUS(kw_nurbs_curve_evaluate(c, t, p, DIM), KW_STATUS_OK))
        p[0] = p[1] = p[2] = NAN;
}

static double dist3(const double *a, const double *b) {
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* Largest |d(map(t)) - c(t)| over NGRID parameters of [t0, t1] (a sub-range of c's domain),
 * with map(t) = s0 + (t - t0) (s1 - s0) / (t1 - t0) (s0 > s1 reverses). */
static double deviation(const kw_nurbs_curve *c, const kw_nurbs_curve *d, double t0, double t1,
                        double s0, double s1) {
    double worst = 0;
    size_t i;
    for (i = 0; i < NGRID; i++) {
        double f = (double)i / (NGRID - 1);
        double t = i + 1 == NGRID ? t1 : t0 + (t1 - t0) * f;
        double s = i == 0 ? s0 : i + 1 == NGRID ? s1 : s0 + (s1 - s0) * f;
        double p[DIM], q[DIM];
        point_at(c, t, p);
        point_at(d, s, q);
        worst = fmax(worst, isnan(dist3(p, q)) ? INFINITY : dist3(p, q));
    }
    return worst;
}

/* d evaluates like c over [t0, t1]. */
static void same_curve(const char *what, const kw_nurbs_curve *c, const kw_nurbs_curve *d,
                       double t0, double t1, double tol) {
    double dev = deviation(c, d, t0, t1, t0, t1);
    if (!(dev <= tol))
        KWT_FAIL("%s (%s): deviates from the input by %g on [%g, %g] (tolerance %g)", what, kind,
                 dev, t0, t1, tol);
}

static void expect_domain(const char *what, const kw_nurbs_curve *c, double a, double b) {
    double s, e;
    domain_of(c, &s, &e);
    if (s != a || e != b)
        KWT_FAIL("%s (%s): domain [%.17g, %.17g], expected [%.17g, %.17g]", what, kind, s, e, a, b);
}

static void expect_size(const char *what, const char *quantity, size_t got, size_t want) {
    if (got != want) KWT_FAIL("%s (%s): %s %zu, expected %zu", what, kind, quantity, got, want);
}

/* A successful operation's handle: non-NULL, not the sentinel, not the input. */
static int new_handle(const char *what, const kw_nurbs_curve *in, const kw_nurbs_curve *out) {
    if (out == NULL || out == KWT_SENTINEL_HANDLE) {
        KWT_FAIL("%s (%s): no handle written", what, kind);
        return 0;
    }
    if (out == in) {
        KWT_FAIL("%s (%s): returned the input handle (it must be a new one)", what, kind);
        return 0;
    }
    return 1;
}

#define RUN_OP(what, call, in, out) \
    (KWT_STATUS((call), KW_STATUS_OK) && new_handle((what), (in), (out)))

/* --- operations ------------------------------------------------------------------------- */

static void check_insert_and_refine(const kw_nurbs_curve *c) {
    kw_nurbs_curve *o = KWT_SENTINEL_HANDLE;
    double k[64];
    size_t nk;
    if (RUN_OP("insert_knot(0.5, 2)", kw_nurbs_curve_insert_knot(c, 0.5, 2, &o), c, o)) {
        expect_size("insert_knot(0.5, 2)", "control points", count_of(o), NPTS + 2);
        nk = knots_of(o, k, 64);
        expect_size("insert_knot(0.5, 2)", "knots", nk, NKNOTS + 2);
        expect_size("insert_knot(0.5, 2)", "multiplicity of 0.5", multiplicity(k, nk, 0.5), 2);
        expect_size("insert_knot(0.5, 2)", "degree", degree_of(o), DEG);
        expect_domain("insert_knot(0.5, 2)", o, 0.0, 1.0);
        same_curve("insert_knot(0.5, 2)", c, o, 0.0, 1.0, TOL);
        kw_nurbs_curve_free(o);
    }
    o = KWT_SENTINEL_HANDLE;
    if (RUN_OP("insert_knot(0.25, 2)", kw_nurbs_curve_insert_knot(c, 0.25, 2, &o), c, o)) {
        nk = knots_of(o, k, 64);
        expect_size("insert_knot(0.25, 2)", "multiplicity of 0.25", multiplicity(k, nk, 0.25), 3);
        same_curve("insert_knot(0.25, 2)", c, o, 0.0, 1.0, TOL);
        kw_nurbs_curve_free(o);
    }
    o = KWT_SENTINEL_HANDLE;
    if (RUN_OP("insert_knot(0.5, 0)", kw_nurbs_curve_insert_knot(c, 0.5, 0, &o), c, o)) {
        expect_size("insert_knot(0.5, 0)", "control points", count_of(o), NPTS);
        same_curve("insert_knot(0.5, 0)", c, o, 0.0, 1.0, 0.0);
        kw_nurbs_curve_free(o);
    }
    {
        const double x[4] = {0.1, 0.5, 0.5, 0.8};
        o = KWT_SENTINEL_HANDLE;
        if (RUN_OP("refine", kw_nurbs_curve_refine(c, x, 4, &o), c, o)) {
            expect_size("refine", "control points", count_of(o), NPTS + 4);
            nk = knots_of(o, k, 64);
            expect_size("refine", "knots", nk, NKNOTS + 4);
            expect_size("refine", "multiplicity of 0.5", multiplicity(k, nk, 0.5), 2);
            expect_size("refine", "multiplicity of 0.1", multiplicity(k, nk, 0.1), 1);
            same_curve("refine", c, o, 0.0, 1.0, TOL);
            kw_nurbs_curve_free(o);
        }
        o = KWT_SENTINEL_HANDLE;
        if (RUN_OP("refine_oslo", kw_nurbs_curve_refine_oslo(c, x, 4, &o), c, o)) {
            double k2[64];
            size_t nk2;
            kw_nurbs_curve *r = KWT_SENTINEL_HANDLE;
            expect_size("refine_oslo", "control points", count_of(o), NPTS + 4);
            nk2 = knots_of(o, k2, 64);
            expect_size("refine_oslo", "knots", nk2, NKNOTS + 4);
            same_curve("refine_oslo", c, o, 0.0, 1.0, TOL);
            /* the same knots as refine (A5.4), control points to rounding */
            if (RUN_OP("refine", kw_nurbs_curve_refine(c, x, 4, &r), c, r)) {
                double pa[64], pb[64];
                size_t na = 0, nb = 0, i;
                if (knots_of(r, k, 64) != nk2 || memcmp(k, k2, nk2 * sizeof k[0]) != 0)
                    KWT_FAIL("refine_oslo (%s): knots differ from refine", kind);
                (void)KWT_STATUS(kw_nurbs_curve_control_points(o, pa, 64, &na), KW_STATUS_OK);
                (void)KWT_STATUS(kw_nurbs_curve_control_points(r, pb, 64, &nb), KW_STATUS_OK);
                if (na != nb) KWT_FAIL("refine_oslo (%s): %zu coordinates vs %zu", kind, na, nb);
                for (i = 0; i < na && i < nb; i++)
                    if (!(fabs(pa[i] - pb[i]) <= TOL))
                        KWT_FAIL("refine_oslo (%s): coordinate %zu is %.17g, refine gives %.17g",
                                 kind, i, pa[i], pb[i]);
                kw_nurbs_curve_free(r);
            }
            kw_nurbs_curve_free(o);
        }
        o = KWT_SENTINEL_HANDLE;
        if (RUN_OP("refine (empty)", kw_nurbs_curve_refine(c, x, 0, &o), c, o)) {
            expect_size("refine (empty)", "control points", count_of(o), NPTS);
            kw_nurbs_curve_free(o);
        }
    }
}

static void check_remove(const kw_nurbs_curve *c) {
    kw_nurbs_curve *ins = NULL, *o;
    size_t removed;
    double error;
    /* an inserted knot comes out again, within rounding */
    if (RUN_OP("insert_knot(0.5, 1)", kw_nurbs_curve_insert_knot(c, 0.5, 1, &ins), c, ins)) {
        o = KWT_SENTINEL_HANDLE;
        removed = KWT_SENTINEL_SIZE;
        error = KWT_SENTINEL_DOUBLE;
        if (RUN_OP("remove_knot(inserted 0.5)",
                   kw_nurbs_curve_remove_knot(ins, 0.5, 1, 1e-9, &o, &removed, &error), ins, o)) {
            expect_size("remove_knot(inserted 0.5)", "removed", removed, 1);
            if (!(error >= 0.0 && error <= 1e-9))
                KWT_FAIL("remove_knot(inserted 0.5) (%s): error %g", kind, error);
            expect_size("remove_knot(inserted 0.5)", "control points", count_of(o), NPTS);
            same_curve("remove_knot(inserted 0.5)", c, o, 0.0, 1.0, 1e-9);
            kw_nurbs_curve_free(o);
        }
        kw_nurbs_curve_free(ins);
    }
    /* an original knot is not removable within 1e-12: removed 0, error 0, a copy */
    o = KWT_SENTINEL_HANDLE;
    removed = KWT_SENTINEL_SIZE;
    error = KWT_SENTINEL_DOUBLE;
    if (RUN_OP("remove_knot(0.25, tight)",
               kw_nurbs_curve_remove_knot(c, 0.25, 1, 1e-12, &o, &removed, &error), c, o)) {
        expect_size("remove_knot(0.25, tight)", "removed", removed, 0);
        if (error != 0.0) KWT_FAIL("remove_knot(0.25, tight) (%s): error %g, expected 0", kind, error);
        expect_size("remove_knot(0.25, tight)", "control points", count_of(o), NPTS);
        same_curve("remove_knot(0.25, tight)", c, o, 0.0, 1.0, 0.0);
        kw_nurbs_curve_free(o);
    }
    /* with a loose tolerance it goes, and the deviation is reported */
    o = KWT_SENTINEL_HANDLE;
    removed = KWT_SENTINEL_SIZE;
    error = KWT_SENTINEL_DOUBLE;
    if (RUN_OP("remove_knot(0.25, loose)",
               kw_nurbs_curve_remove_knot(c, 0.25, 1, 1e3, &o, &removed, &error), c, o)) {
        double dev;
        expect_size("remove_knot(0.25, loose)", "removed", removed, 1);
        expect_size("remove_knot(0.25, loose)", "control points", count_of(o), NPTS - 1);
        dev = deviation(c, o, 0.0, 1.0, 0.0, 1.0);
        if (!(error > 0.0 && error <= 1e3))
            KWT_FAIL("remove_knot(0.25, loose) (%s): error %g", kind, error);
        /* *error is measured on a grid: it cannot be far below the deviation on ours */
        if (!(dev <= 2.0 * error))
            KWT_FAIL("remove_knot(0.25, loose) (%s): *error %g but the curve moved by %g", kind,
                     error, dev);
        printf("  remove_knot(0.25, tol 1e3): removed %zu, error %g (grid deviation %g)\n",
               removed, error, dev);
        kw_nurbs_curve_free(o);
    }
}

static void check_elevate(const kw_nurbs_curve *c) {
    kw_nurbs_curve *o = KWT_SENTINEL_HANDLE;
    if (RUN_OP("elevate_degree(1)", kw_nurbs_curve_elevate_degree(c, 1, &o), c, o)) {
        expect_size("elevate_degree(1)", "degree", degree_of(o), DEG + 1);
        /* 3 Bezier segments, one more point each */
        expect_size("elevate_degree(1)", "control points", count_of(o), NPTS + 3);
        expect_domain("elevate_degree(1)", o, 0.0, 1.0);
        same_curve("elevate_degree(1)", c, o, 0.0, 1.0, TOL);
        kw_nurbs_curve_free(o);
    }
    o = KWT_SENTINEL_HANDLE;
    if (RUN_OP("elevate_degree(22)", kw_nurbs_curve_elevate_degree(c, 22, &o), c, o)) {
        expect_size("elevate_degree(22)", "degree", degree_of(o), 25);
        same_curve("elevate_degree(22)", c, o, 0.0, 1.0, 1e-9);
        kw_nurbs_curve_free(o);
    }
    o = KWT_SENTINEL_HANDLE;
    if (RUN_OP("elevate_degree(0)", kw_nurbs_curve_elevate_degree(c, 0, &o), c, o)) {
        expect_size("elevate_degree(0)", "degree", degree_of(o), DEG);
        kw_nurbs_curve_free(o);
    }
}

static void check_split_and_segment(const kw_nurbs_curve *c) {
    const double at[2] = {0.4, 0.25}; /* inside a span, at a knot */
    size_t i;
    for (i = 0; i < 2; i++) {
        kw_nurbs_curve *l = KWT_SENTINEL_HANDLE, *r = KWT_SENTINEL_HANDLE;
        const double t = at[i];
        if (!KWT_STATUS(kw_nurbs_curve_split(c, t, &l, &r), KW_STATUS_OK)) continue;
        if (new_handle("split left", c, l) && new_handle("split right", c, r) && l != r) {
            double pl[DIM], pr[DIM], pc[DIM];
            expect_domain("split left", l, 0.0, t);
            expect_domain("split right", r, t, 1.0);
            same_curve("split left", c, l, 0.0, t, TOL);
            same_curve("split right", c, r, t, 1.0, TOL);
            point_at(l, t, pl);
            point_at(r, t, pr);
            point_at(c, t, pc);
            if (!(dist3(pl, pc) <= TOL && dist3(pr, pc) <= TOL))
                KWT_FAIL("split at %g (%s): the pieces do not meet at C(t)", t, kind);
            /* clamped at t: the pieces interpolate their end control points there */
            expect_size("split left", "degree", degree_of(l), DEG);
            expect_size("split right", "degree", degree_of(r), DEG);
        } else {
            KWT_FAIL("split at %g (%s): left %p, right %p", t, kind, (void *)l, (void *)r);
        }
        if (l != KWT_SENTINEL_HANDLE) kw_nurbs_curve_free(l);
        if (r != KWT_SENTINEL_HANDLE && r != l) kw_nurbs_curve_free(r);
    }
    {
        kw_nurbs_curve *o = KWT_SENTINEL_HANDLE;
        if (RUN_OP("segment(0.2, 0.7)", kw_nurbs_curve_segment(c, 0.2, 0.7, &o), c, o)) {
            expect_domain("segment(0.2, 0.7)", o, 0.2, 0.7);
            same_curve("segment(0.2, 0.7)", c, o, 0.2, 0.7, TOL);
            kw_nurbs_curve_free(o);
        }
        o = KWT_SENTINEL_HANDLE;
        if (RUN_OP("segment(0, 1)", kw_nurbs_curve_segment(c, 0.0, 1.0, &o), c, o)) {
            expect_domain("segment(0, 1)", o, 0.0, 1.0);
            same_curve("segment(0, 1)", c, o, 0.0, 1.0, TOL);
            kw_nurbs_curve_free(o);
        }
    }
}

static void check_clamp(const kw_nurbs_curve *c, const double *weights) {
    /* the same control points on the uniform knots 0..9: domain [3, 6] */
    const double ku[NKNOTS] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    kw_nurbs_curve *u = NULL, *o;
    double k[64];
    size_t nk, i;
    if (!KWT_STATUS(kw_nurbs_curve_new(DIM, DEG, ku, NKNOTS, POINTS, NPTS, weights,
                                       weights ? NPTS : 0, &u),
                    KW_STATUS_OK))
        return;
    o = KWT_SENTINEL_HANDLE;
    if (RUN_OP("clamp(unclamped)", kw_nurbs_curve_clamp(u, &o), u, o)) {
        expect_domain("clamp(unclamped)", o, 3.0, 6.0);
        nk = knots_of(o, k, 64);
        if (nk < 2 * (DEG + 1)) {
            KWT_FAIL("clamp (%s): only %zu knots", kind, nk);
        } else {
            for (i = 0; i <= DEG; i++)
                if (k[i] != 3.0 || k[nk - 1 - i] != 6.0)
                    KWT_FAIL("clamp (%s): knot vector not clamped at index %zu", kind, i);
        }
        expect_size("clamp(unclamped)", "knots - control points", nk - count_of(o), DEG + 1);
        same_curve("clamp(unclamped)", u, o, 3.0, 6.0, TOL);
        kw_nurbs_curve_free(o);
    }
    /* the other operations accept unclamped input too */
    o = KWT_SENTINEL_HANDLE;
    if (RUN_OP("elevate_degree(unclamped)", kw_nurbs_curve_elevate_degree(u, 1, &o), u, o)) {
        expect_domain("elevate_degree(unclamped)", o, 3.0, 6.0);
        same_curve("elevate_degree(unclamped)", u, o, 3.0, 6.0, TOL);
        kw_nurbs_curve_free(o);
    }
    {
        kw_nurbs_curve_list *l = KWT_SENTINEL_LIST;
        size_t n = 0;
        if (KWT_STATUS(kw_nurbs_curve_to_bezier(u, &l), KW_STATUS_OK) && l != KWT_SENTINEL_LIST) {
            if (KWT_STATUS(kw_nurbs_curve_list_len(l, &n), KW_STATUS_OK))
                expect_size("to_bezier(unclamped)", "segments", n, 3);
            kw_nurbs_curve_list_free(l);
        }
    }
    kw_nurbs_curve_free(u);
    o = KWT_SENTINEL_HANDLE;
    if (RUN_OP("clamp(clamped)", kw_nurbs_curve_clamp(c, &o), c, o)) {
        expect_size("clamp(clamped)", "control points", count_of(o), NPTS);
        same_curve("clamp(clamped)", c, o, 0.0, 1.0, 0.0);
        kw_nurbs_curve_free(o);
    }
    /* unclamp: same domain and curve, end knots spread out; clamping again gives it back */
    o = KWT_SENTINEL_HANDLE;
    if (RUN_OP("unclamp", kw_nurbs_curve_unclamp(c, &o), c, o)) {
        kw_nurbs_curve *back = KWT_SENTINEL_HANDLE;
        expect_domain("unclamp", o, 0.0, 1.0);
        expect_size("unclamp", "control points", count_of(o), NPTS);
        nk = knots_of(o, k, 64);
        expect_size("unclamp", "knots", nk, NKNOTS);
        /* the fixture's interior knots are simple, so all knots are now distinct */
        for (i = 0; i + 1 < nk && nk == NKNOTS; i++)
            if (!(k[i] < k[i + 1]))
                KWT_FAIL("unclamp (%s): knots %zu, %zu not increasing (%g, %g)", kind, i, i + 1,
                         k[i], k[i + 1]);
        same_curve("unclamp", c, o, 0.0, 1.0, TOL);
        if (RUN_OP("clamp(unclamp)", kw_nurbs_curve_clamp(o, &back), o, back)) {
            double kb[64];
            size_t nkb = knots_of(back, kb, 64);
            if (nkb != NKNOTS || memcmp(kb, KNOTS, sizeof KNOTS) != 0)
                KWT_FAIL("clamp(unclamp) (%s): knots differ from the input", kind);
            same_curve("clamp(unclamp)", c, back, 0.0, 1.0, TOL);
            kw_nurbs_curve_free(back);
        }
        kw_nurbs_curve_free(o);
    }
}

static void check_reverse_and_reparameterize(const kw_nurbs_curve *c) {
    kw_nurbs_curve *o = KWT_SENTINEL_HANDLE, *back = KWT_SENTINEL_HANDLE;
    double dev;
    if (RUN_OP("reverse", kw_nurbs_curve_reverse(c, &o), c, o)) {
        expect_domain("reverse", o, 0.0, 1.0);
        dev = deviation(c, o, 0.0, 1.0, 1.0, 0.0); /* C'(t) = C(a + b - t) */
        if (!(dev <= TOL)) KWT_FAIL("reverse (%s): C'(1 - t) deviates from C(t) by %g", kind, dev);
        if (RUN_OP("reverse twice", kw_nurbs_curve_reverse(o, &back), o, back)) {
            same_curve("reverse twice", c, back, 0.0, 1.0, TOL);
            kw_nurbs_curve_free(back);
        }
        kw_nurbs_curve_free(o);
    }
    o = KWT_SENTINEL_HANDLE;
    if (RUN_OP("reparameterize(2, 5)", kw_nurbs_curve_reparameterize(c, 2.0, 5.0, &o), c, o)) {
        double k[64];
        size_t nk = knots_of(o, k, 64);
        expect_domain("reparameterize(2, 5)", o, 2.0, 5.0);
        expect_size("reparameterize(2, 5)", "knots", nk, NKNOTS);
        if (nk == NKNOTS && fabs(k[4] - 2.75) > 1e-15)
            KWT_FAIL("reparameterize (%s): knot 0.25 mapped to %.17g, expected 2.75", kind, k[4]);
        dev = deviation(c, o, 0.0, 1.0, 2.0, 5.0);
        if (!(dev <= TOL))
            KWT_FAIL("reparameterize (%s): C'(2 + 3t) deviates from C(t) by %g", kind, dev);
        kw_nurbs_curve_free(o);
    }
}

static void check_to_bezier(const kw_nurbs_curve *c) {
    /* breakpoints of the fixture's domain: one Bezier piece per non-empty knot interval */
    const double br[4] = {0.0, 0.25, 0.6, 1.0};
    kw_nurbs_curve_list *l = KWT_SENTINEL_LIST;
    kw_nurbs_curve *seg[3] = {NULL, NULL, NULL};
    size_t n = KWT_SENTINEL_SIZE, i;
    if (!KWT_STATUS(kw_nurbs_curve_to_bezier(c, &l), KW_STATUS_OK)) return;
    if (l == NULL || l == KWT_SENTINEL_LIST) {
        KWT_FAIL("to_bezier (%s): no list written", kind);
        return;
    }
    if (!KWT_STATUS(kw_nurbs_curve_list_len(l, &n), KW_STATUS_OK) || n != 3) {
        KWT_FAIL("to_bezier (%s): %zu segments, expected 3 (the knot intervals)", kind, n);
        kw_nurbs_curve_list_free(l);
        return;
    }
    for (i = 0; i < 3; i++) {
        if (!KWT_STATUS(kw_nurbs_curve_list_get(l, i, &seg[i]), KW_STATUS_OK) ||
            !new_handle("list_get", c, seg[i]))
            seg[i] = NULL;
    }
    kw_nurbs_curve_list_free(l); /* the pieces outlive the list */
    for (i = 0; i < 3; i++) {
        char what[32];
        double k[16];
        size_t nk, j;
        if (seg[i] == NULL) continue;
        snprintf(what, sizeof what, "Bezier piece %zu", i);
        expect_domain(what, seg[i], br[i], br[i + 1]);
        expect_size(what, "degree", degree_of(seg[i]), DEG);
        expect_size(what, "control points", count_of(seg[i]), DEG + 1);
        nk = knots_of(seg[i], k, 16);
        expect_size(what, "knots", nk, 2 * (DEG + 1));
        for (j = 0; j < nk && j < 16; j++)
            if (k[j] != (j <= DEG ? br[i] : br[i + 1]))
                KWT_FAIL("%s (%s): knot %zu is %g", what, kind, j, k[j]);
        same_curve(what, c, seg[i], br[i], br[i + 1], TOL);
        kw_nurbs_curve_free(seg[i]);
    }
}

static void run(const double *weights) {
    kw_nurbs_curve *c = NULL;
    double before[NGRID * DIM], after[NGRID * DIM], params[NGRID];
    size_t i;
    kind = weights ? "rational" : "polynomial";
    printf("%s curve\n", kind);
    if (!KWT_STATUS(kw_nurbs_curve_new(DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, weights,
                                       weights ? NPTS : 0, &c),
                    KW_STATUS_OK))
        return;
    for (i = 0; i < NGRID; i++) params[i] = (double)i / (NGRID - 1);
    (void)KWT_STATUS(kw_nurbs_curve_evaluate_many(c, params, NGRID, before, NGRID * DIM),
                     KW_STATUS_OK);
    check_insert_and_refine(c);
    check_remove(c);
    check_elevate(c);
    check_split_and_segment(c);
    check_clamp(c, weights);
    check_reverse_and_reparameterize(c);
    check_to_bezier(c);
    /* the input is immutable */
    (void)KWT_STATUS(kw_nurbs_curve_evaluate_many(c, params, NGRID, after, NGRID * DIM),
                     KW_STATUS_OK);
    if (memcmp(before, after, sizeof before) != 0) KWT_FAIL("%s: the input curve changed", kind);
    expect_size("input", "control points", count_of(c), NPTS);
    kw_nurbs_curve_free(c);
}

/* --- conics ------------------------------------------------------------------------------ */

static void check_circle(kw_vec3 center, kw_vec3 normal, double r, const double start[3]) {
    kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
    const double ctr[3] = {center.x, center.y, center.z};
    const double nl = sqrt(normal.x * normal.x + normal.y * normal.y + normal.z * normal.z);
    const double n[3] = {normal.x / nl, normal.y / nl, normal.z / nl};
    double p[DIM], worst_r = 0, worst_plane = 0;
    size_t i, v = 0;
    bool rational = false;
    kind = "circle";
    if (!RUN_OP("circle", kw_nurbs_curve_circle(center, normal, r, &c), NULL, c)) return;
    expect_domain("circle", c, 0.0, 1.0);
    expect_size("circle", "control points", count_of(c), 9);
    expect_size("circle", "degree", degree_of(c), 2);
    (void)KWT_STATUS(kw_nurbs_curve_dimension(c, &v), KW_STATUS_OK);
    expect_size("circle", "dimension", v, 3);
    if (KWT_STATUS(kw_nurbs_curve_is_rational(c, &rational), KW_STATUS_OK) && !rational)
        KWT_FAIL("circle: not rational");
    for (i = 0; i < 257; i++) {
        double d[3];
        point_at(c, (double)i / 256, p);
        d[0] = p[0] - ctr[0], d[1] = p[1] - ctr[1], d[2] = p[2] - ctr[2];
        worst_r = fmax(worst_r, fabs(sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - r) / r);
        worst_plane = fmax(worst_plane, fabs(d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / r);
    }
    if (!(worst_r <= 1e-14 && worst_plane <= 1e-14))
        KWT_FAIL("circle: off the circle by %g (relative), off the plane by %g", worst_r,
                 worst_plane);
    point_at(c, 0.0, p);
    {
        const double want[3] = {ctr[0] + r * start[0], ctr[1] + r * start[1], ctr[2] + r * start[2]};
        if (!(dist3(p, want) <= 1e-14 * r))
            KWT_FAIL("circle: C(0) = (%.17g, %.17g, %.17g), expected (%.17g, %.17g, %.17g)", p[0],
                     p[1], p[2], want[0], want[1], want[2]);
    }
    {
        /* counter-clockwise seen from the normal: (C(0) - c) x (C(1/4) - c) points along n */
        double q[DIM], a[3], b[3], x[3];
        point_at(c, 0.0, p);
        point_at(c, 0.25, q);
        for (i = 0; i < 3; i++) a[i] = p[i] - ctr[i], b[i] = q[i] - ctr[i];
        x[0] = a[1] * b[2] - a[2] * b[1];
        x[1] = a[2] * b[0] - a[0] * b[2];
        x[2] = a[0] * b[1] - a[1] * b[0];
        if (!(x[0] * n[0] + x[1] * n[1] + x[2] * n[2] > 0.5 * r * r))
            KWT_FAIL("circle: not counter-clockwise about the normal");
    }
    printf("circle r %g: radius error %g, plane error %g\n", r, worst_r, worst_plane);
    kw_nurbs_curve_free(c);
}

static void check_ellipse(void) {
    const kw_vec3 center = {1, -2, 0.5};
    /* non-unit axes: normalized by the library; y along -z */
    const kw_vec3 xa = {2, 0, 0}, ya = {0, 0, -5};
    const double rx = 3.0, ry = 0.5, half_pi = 1.5707963267948966;
    kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
    double p[DIM], worst = 0;
    size_t i;
    kind = "ellipse arc";
    if (!RUN_OP("ellipse_arc",
                kw_nurbs_curve_ellipse_arc(center, xa, ya, rx, ry, 0.0, half_pi, &c), NULL, c))
        return;
    expect_domain("ellipse_arc", c, 0.0, 1.0);
    expect_size("ellipse_arc", "degree", degree_of(c), 2);
    for (i = 0; i < 129; i++) {
        double u, v, f;
        point_at(c, (double)i / 128, p);
        u = (p[0] - center.x) / rx;
        v = -(p[2] - center.z) / ry;
        f = u * u + v * v;
        worst = fmax(worst, fabs(f - 1.0));
        if (fabs(p[1] - center.y) > 1e-15) KWT_FAIL("ellipse arc leaves its plane at %zu", i);
        if (!(u >= -1e-15 && v >= -1e-15)) KWT_FAIL("ellipse arc leaves the first quadrant");
    }
    if (!(worst <= 1e-14)) KWT_FAIL("ellipse arc: implicit equation off by %g", worst);
    point_at(c, 0.0, p);
    if (!(fabs(p[0] - (center.x + rx)) <= 1e-15 && fabs(p[2] - center.z) <= 1e-15))
        KWT_FAIL("ellipse arc: C(0) = (%g, %g, %g)", p[0], p[1], p[2]);
    point_at(c, 1.0, p);
    if (!(fabs(p[0] - center.x) <= 1e-15 && fabs(p[2] - (center.z - ry)) <= 1e-15))
        KWT_FAIL("ellipse arc: C(1) = (%g, %g, %g)", p[0], p[1], p[2]);
    printf("ellipse arc: implicit equation error %g\n", worst);
    kw_nurbs_curve_free(c);
    /* a full ellipse and an arc over more than half a turn */
    c = KWT_SENTINEL_HANDLE;
    if (RUN_OP("ellipse_arc(full)",
               kw_nurbs_curve_ellipse_arc(center, xa, ya, rx, ry, 0.0, 4 * half_pi, &c), NULL, c))
        kw_nurbs_curve_free(c);
    c = KWT_SENTINEL_HANDLE;
    if (RUN_OP("ellipse_arc(-1, 2.5)",
               kw_nurbs_curve_ellipse_arc(center, xa, ya, rx, rx, -1.0, 2.5, &c), NULL, c)) {
        point_at(c, 1.0, p);
        if (!(fabs(p[0] - (center.x + rx * cos(2.5))) <= 1e-14 &&
              fabs(p[2] - (center.z - rx * sin(2.5))) <= 1e-14))
            KWT_FAIL("circular arc to 2.5 rad ends at (%g, %g, %g)", p[0], p[1], p[2]);
        kw_nurbs_curve_free(c);
    }
}

/* conic_arc through p0 = (1, 0, 0), p2 = (0, 1, 0) with the tangent lines meeting at (1, 1, 0):
 * through the 45-degree point of the unit circle it is that quarter circle (middle weight
 * cos 45°); through (0.75, 0.75) a parabola (weight 1); closer to the apex a hyperbola. */
static void check_conic_arc(void) {
    const kw_vec3 p0 = {1, 0, 0}, t0 = {0, 1, 0}, p2 = {0, 1, 0}, t2 = {-1, 0, 0};
    const kw_vec3 through[3] = {{0.70710678118654757, 0.70710678118654757, 0},
                                {0.75, 0.75, 0},
                                {0.9, 0.9, 0}};
    const char *names[3] = {"conic_arc (circle)", "conic_arc (parabola)", "conic_arc (hyperbola)"};
    size_t j;
    kind = "conic arc";
    for (j = 0; j < 3; j++) {
        kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
        double w[8], d[2 * DIM], p[DIM], best = INFINITY;
        size_t nw = 0, i;
        if (!RUN_OP(names[j], kw_nurbs_curve_conic_arc(p0, t0, p2, t2, through[j], &c), NULL, c))
            continue;
        expect_domain(names[j], c, 0.0, 1.0);
        expect_size(names[j], "degree", degree_of(c), 2);
        expect_size(names[j], "control points", count_of(c), 3);
        if (KWT_STATUS(kw_nurbs_curve_weights(c, w, 8, &nw), KW_STATUS_OK) && nw == 3) {
            if (j == 0 && !(fabs(w[1] - 0.70710678118654757) <= 1e-15))
                KWT_FAIL("%s: middle weight %.17g, expected cos 45°", names[j], w[1]);
            if (j == 1 && !(fabs(w[1] - 1.0) <= 1e-15))
                KWT_FAIL("%s: middle weight %.17g, expected 1", names[j], w[1]);
            if (j == 2 && !(w[1] > 1.0))
                KWT_FAIL("%s: middle weight %.17g, expected > 1", names[j], w[1]);
        }
        /* end points and end tangents */
        point_at(c, 0.0, p);
        if (!(fabs(p[0] - 1) <= 1e-15 && fabs(p[1]) <= 1e-15 && fabs(p[2]) <= 1e-15))
            KWT_FAIL("%s: C(0) = (%g, %g, %g)", names[j], p[0], p[1], p[2]);
        point_at(c, 1.0, p);
        if (!(fabs(p[0]) <= 1e-15 && fabs(p[1] - 1) <= 1e-15 && fabs(p[2]) <= 1e-15))
            KWT_FAIL("%s: C(1) = (%g, %g, %g)", names[j], p[0], p[1], p[2]);
        if (KWT_STATUS(kw_nurbs_curve_derivatives(c, 0.0, 1, d, 2 * DIM), KW_STATUS_OK) &&
            !(fabs(d[3]) <= 1e-14 && d[4] > 0 && fabs(d[5]) <= 1e-14))
            KWT_FAIL("%s: C'(0) = (%g, %g, %g) not along t0", names[j], d[3], d[4], d[5]);
        if (KWT_STATUS(kw_nurbs_curve_derivatives(c, 1.0, 1, d, 2 * DIM), KW_STATUS_OK) &&
            !(d[3] < 0 && fabs(d[4]) <= 1e-14 && fabs(d[5]) <= 1e-14))
            KWT_FAIL("%s: C'(1) = (%g, %g, %g) not along t2", names[j], d[3], d[4], d[5]);
        /* through the given point (symmetric set-up: at u = 1/2) */
        for (i = 0; i <= 256; i++) {
            point_at(c, (double)i / 256, p);
            best = fmin(best, dist3(p, (const double[3]){through[j].x, through[j].y, through[j].z}));
            if (j == 0 && !(fabs(sqrt(p[0] * p[0] + p[1] * p[1]) - 1.0) <= 1e-15 * 4))
                KWT_FAIL("%s: C(%g) off the unit circle by %g", names[j], (double)i / 256,
                         sqrt(p[0] * p[0] + p[1] * p[1]) - 1.0);
        }
        if (!(best <= 1e-14))
            KWT_FAIL("%s: does not pass through the given point (closest %g)", names[j], best);
        kw_nurbs_curve_free(c);
    }
}

int main(void) {
    run(NULL);
    run(WEIGHTS);
    {
        /* These weights make the removal need a weight <= 0: refused, input returned. */
        kw_nurbs_curve *c = NULL, *o = NULL;
        size_t removed = 99;
        double error = -1;
        if (kw_nurbs_curve_new(DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, WEIGHTS_NO_REMOVAL, NPTS, &c) !=
                KW_STATUS_OK ||
            kw_nurbs_curve_remove_knot(c, 0.25, 1, 1e3, &o, &removed, &error) != KW_STATUS_OK)
            KWT_FAIL("remove_knot with WEIGHTS_NO_REMOVAL failed: %s", kwt_last_error());
        else if (removed != 0 || error != 0.0)
            KWT_FAIL("remove_knot needing a weight <= 0: removed %zu, error %g", removed, error);
        kw_nurbs_curve_free(o);
        kw_nurbs_curve_free(c);
    }
    {
        const kw_vec3 center = {1, -2, 0.5}, nz = {0, 0, 2}, n123 = {1, 2, 3};
        /* normal along z: the least aligned axis is x, x̂ = ẑ × x̂ = ŷ */
        const double start_z[3] = {0, 1, 0};
        /* normal (1, 2, 3): least aligned axis x, x̂ = n × x / |n × x| = (0, 3, -2) / √13 */
        const double start_123[3] = {0, 3 / sqrt(13.0), -2 / sqrt(13.0)};
        check_circle(center, nz, 2.5, start_z);
        check_circle(center, n123, 0.75, start_123);
    }
    check_ellipse();
    check_conic_arc();
    kw_nurbs_curve_list_free(NULL);
    if (kwt_failures) {
        fprintf(stderr, "%d failures\n", kwt_failures);
        return 1;
    }
    puts("ops lifecycle: all checks passed");
    return 0;
}
