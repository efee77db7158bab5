/*
 * One function per bad-input rule of the knotwork C ABI. Each rule is its own ctest entry:
 *     test_errors RULE        runs one rule (exit 0 on success, 1 on any mismatch)
 *     test_errors --list      prints the rule names
 * CMake reads the RULE(...) lines of the table at the bottom to register the tests.
 *
 * Every failing call is checked for: the exact status; a non-empty message set by that very
 * call (a different error is recorded just before it, see prime()); where it matters, what the
 * message names; and that no output was written (buffers and out-pointers are pre-filled with
 * sentinels and compared afterwards). Rules also check the nearest valid input succeeds, so a
 * rule cannot pass by rejecting everything.
 */
#include "kw_test.h"

#include <float.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>

/* ---------------------------------------------------------------------------------------- */
/* Fixtures: a clamped quadratic in 3D with 5 control points (knots 0 0 0 .3 .6 1 1 1).      */

enum { DIM = 3, DEG = 2, NPTS = 5, NKNOTS = NPTS + DEG + 1 };

static const double KNOTS[NKNOTS] = {0, 0, 0, 0.3, 0.6, 1, 1, 1};
static const double POINTS[NPTS * DIM] = {
    0, 0, 0, /**/ 1, 2, 0, /**/ 2, -1, 1, /**/ 3, 0.5, 2, /**/ 4, 1, -1,
};
static const double WEIGHTS[NPTS] = {1, 0.5, 2, 0.75, 1};

static kw_nurbs_curve *make(const double *weights) {
    kw_nurbs_curve *c = NULL;
    kw_status st = kw_nurbs_curve_new(DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, weights,
                                      weights ? NPTS : 0, &c);
    if (st != KW_STATUS_OK || c == NULL) {
        KWT_FAIL("fixture kw_nurbs_curve_new failed: %s: %s", kw_status_str(st), kwt_last_error());
        exit(1);
    }
    return c;
}
static kw_nurbs_curve *make_bspline(void) { return make(NULL); }
static kw_nurbs_curve *make_nurbs(void) { return make(WEIGHTS); }

/* ---------------------------------------------------------------------------------------- */
/* Error expectations.                                                                       */

static int checks = 0;
static char primed[4096];

/* Records a known, different error so that the next call's message is provably its own. */
static void prime(void) {
    kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
    kw_status st = kw_nurbs_curve_new(7, 1, NULL, 0, NULL, 0, NULL, 0, &c);
    if (st != KW_STATUS_INVALID_DIMENSION || c != KWT_SENTINEL_HANDLE) {
        KWT_FAIL("priming call returned %s", kw_status_str(st));
        exit(1);
    }
    snprintf(primed, sizeof primed, "%s", kwt_last_error());
    if (strstr(primed, "7") == NULL) {
        KWT_FAIL("priming message does not name the dimension: \"%s\"", primed);
        exit(1);
    }
}

/* Checks one failing call; returns its message (static storage, valid until the next call). */
static const char *expect_error(const char *file, int line, const char *what, kw_status got,
                                kw_status want, const char *substr) {
    static char msg[4096];
    checks++;
    snprintf(msg, sizeof msg, "%s", kwt_last_error());
    if (got != want) {
        kwt_fail(file, line, "%s\n    returned %s (%d), expected %s (%d); message \"%s\"", what,
                 kw_status_str((int32_t)got), (int)got, kw_status_str((int32_t)want), (int)want,
                 msg);
        return msg;
    }
    if (msg[0] == '\0') {
        kwt_fail(file, line, "%s: empty error message", what);
    } else if (strcmp(msg, primed) == 0) {
        kwt_fail(file, line, "%s: message not set by this call (still \"%s\")", what, msg);
    } else if (substr != NULL && strstr(msg, substr) == NULL) {
        kwt_fail(file, line, "%s: message \"%s\" does not contain \"%s\"", what, msg, substr);
    } else {
        printf("  ok  %-34s \"%s\"\n", kw_status_str((int32_t)got), msg);
    }
    return msg;
}

#define EXPECT_ERROR(call, want, substr) \
    expect_error(__FILE__, __LINE__, #call, (prime(), (call)), (want), (substr))

#define EXPECT_OK(call)                  \
    do {                                 \
        checks++;                        \
        (void)KWT_STATUS((call), KW_STATUS_OK); \
    } while (0)

/* kw_nurbs_curve_new that must fail with `want`; checks *out is left alone. */
#define EXPECT_NEW_FAILS(want, substr, dim, deg, knots, nk, pts, np, w, nw)                    \
    do {                                                                                    \
        kw_nurbs_curve *out_ = KWT_SENTINEL_HANDLE;                                         \
        EXPECT_ERROR(kw_nurbs_curve_new((dim), (deg), (knots), (nk), (pts), (np), (w), (nw), \
                                        &out_),                                             \
                     (want), (substr));                                                     \
        if (out_ != KWT_SENTINEL_HANDLE) {                                                  \
            KWT_FAIL("kw_nurbs_curve_new wrote *out (%p) on failure", (void *)out_);        \
            if (out_ != NULL) kw_nurbs_curve_free(out_);                                    \
        }                                                                                   \
    } while (0)

/* kw_nurbs_curve_new that must succeed (the valid neighbour of a rejected input). */
#define EXPECT_NEW_OK(dim, deg, knots, nk, pts, np, w, nw)                                      \
    do {                                                                                    \
        kw_nurbs_curve *out_ = NULL;                                                        \
        EXPECT_OK(kw_nurbs_curve_new((dim), (deg), (knots), (nk), (pts), (np), (w), (nw), &out_)); \
        if (out_ == NULL) KWT_FAIL("kw_nurbs_curve_new succeeded without a handle");        \
        kw_nurbs_curve_free(out_);                                                          \
    } while (0)

/* A size_t / bool out-value must still hold its sentinel. */
#define EXPECT_SIZE_UNTOUCHED(v) \
    do { if ((v) != KWT_SENTINEL_SIZE) KWT_FAIL("%s written (%zu) by a failing call", #v, (v)); } while (0)

static void fill_bool(bool *b) { memset(b, 0x5A, sizeof *b); }
static int bool_untouched(const bool *b) {
    unsigned char c;
    memcpy(&c, b, 1);
    return c == 0x5A;
}

/* ---------------------------------------------------------------------------------------- */
/* NULL pointers.                                                                            */

static void rule_null_new(void) {
    EXPECT_NEW_FAILS(KW_STATUS_NULL_POINTER, "knots", DIM, DEG, NULL, NKNOTS, POINTS, NPTS, NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_NULL_POINTER, "points", DIM, DEG, KNOTS, NKNOTS, NULL, NPTS, NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_NULL_POINTER, "knots", DIM, DEG, NULL, NKNOTS, POINTS, NPTS, WEIGHTS, NPTS);
    EXPECT_NEW_FAILS(KW_STATUS_NULL_POINTER, "points", DIM, DEG, KNOTS, NKNOTS, NULL, NPTS, WEIGHTS, NPTS);
    /* weights NULL is only allowed together with weight_count == 0 */
    EXPECT_NEW_FAILS(KW_STATUS_NULL_POINTER, "weights", DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, NULL, NPTS);
    EXPECT_ERROR(kw_nurbs_curve_new(DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, NULL, 0, NULL),
                 KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_nurbs_curve_new(DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, WEIGHTS, NPTS, NULL),
                 KW_STATUS_NULL_POINTER, "out");
    EXPECT_NEW_OK(DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, NULL, 0);
    EXPECT_NEW_OK(DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, WEIGHTS, NPTS);
}

static void rule_null_free(void) {
    char before[512];
    prime();
    snprintf(before, sizeof before, "%s", kwt_last_error());
    kw_nurbs_curve_free(NULL); /* no-op: must not crash nor record an error */
    checks++;
    if (strcmp(before, kwt_last_error()) != 0)
        KWT_FAIL("kw_nurbs_curve_free(NULL) changed the last error to \"%s\"", kwt_last_error());
}

static void rule_null_clone(void) {
    kw_nurbs_curve *c = make_nurbs();
    kw_nurbs_curve *out = KWT_SENTINEL_HANDLE;
    EXPECT_ERROR(kw_nurbs_curve_clone(NULL, &out), KW_STATUS_NULL_POINTER, "curve");
    if (out != KWT_SENTINEL_HANDLE) KWT_FAIL("clone wrote *out on failure");
    EXPECT_ERROR(kw_nurbs_curve_clone(c, NULL), KW_STATUS_NULL_POINTER, "out");
    out = NULL;
    EXPECT_OK(kw_nurbs_curve_clone(c, &out));
    kw_nurbs_curve_free(out);
    kw_nurbs_curve_free(c);
}

static void rule_null_evaluate(void) {
    kw_nurbs_curve *c = make_nurbs();
    double out[DIM];
    kwt_fill(out, DIM);
    EXPECT_ERROR(kw_nurbs_curve_evaluate(NULL, 0.5, out, DIM), KW_STATUS_NULL_POINTER, "curve");
    KWT_UNTOUCHED(out, DIM);
    EXPECT_ERROR(kw_nurbs_curve_evaluate(c, 0.5, NULL, DIM), KW_STATUS_NULL_POINTER, "out");
    EXPECT_OK(kw_nurbs_curve_evaluate(c, 0.5, out, DIM));
    kw_nurbs_curve_free(c);
}

static void rule_null_evaluate_many(void) {
    kw_nurbs_curve *c = make_nurbs();
    const double params[2] = {0.25, 0.75};
    double out[2 * DIM];
    kwt_fill(out, 2 * DIM);
    EXPECT_ERROR(kw_nurbs_curve_evaluate_many(NULL, params, 2, out, 2 * DIM),
                 KW_STATUS_NULL_POINTER, "curve");
    KWT_UNTOUCHED(out, 2 * DIM);
    EXPECT_ERROR(kw_nurbs_curve_evaluate_many(c, NULL, 2, out, 2 * DIM), KW_STATUS_NULL_POINTER,
                 "params");
    KWT_UNTOUCHED(out, 2 * DIM);
    EXPECT_ERROR(kw_nurbs_curve_evaluate_many(c, params, 2, NULL, 2 * DIM),
                 KW_STATUS_NULL_POINTER, "out");
    EXPECT_OK(kw_nurbs_curve_evaluate_many(c, params, 2, out, 2 * DIM));
    kw_nurbs_curve_free(c);
}

static void rule_null_derivatives(void) {
    kw_nurbs_curve *c = make_nurbs();
    double out[3 * DIM];
    kwt_fill(out, 3 * DIM);
    EXPECT_ERROR(kw_nurbs_curve_derivatives(NULL, 0.5, 2, out, 3 * DIM), KW_STATUS_NULL_POINTER,
                 "curve");
    KWT_UNTOUCHED(out, 3 * DIM);
    EXPECT_ERROR(kw_nurbs_curve_derivatives(c, 0.5, 2, NULL, 3 * DIM), KW_STATUS_NULL_POINTER,
                 "out");
    EXPECT_OK(kw_nurbs_curve_derivatives(c, 0.5, 2, out, 3 * DIM));
    kw_nurbs_curve_free(c);
}

static void rule_null_scalar_accessors(void) {
    kw_nurbs_curve *c = make_nurbs();
    size_t v = KWT_SENTINEL_SIZE;
    bool b;
    double start = KWT_SENTINEL_DOUBLE, end = KWT_SENTINEL_DOUBLE;

    EXPECT_ERROR(kw_nurbs_curve_degree(NULL, &v), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_SIZE_UNTOUCHED(v);
    EXPECT_ERROR(kw_nurbs_curve_degree(c, NULL), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_nurbs_curve_dimension(NULL, &v), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_SIZE_UNTOUCHED(v);
    EXPECT_ERROR(kw_nurbs_curve_dimension(c, NULL), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_nurbs_curve_control_point_count(NULL, &v), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_SIZE_UNTOUCHED(v);
    EXPECT_ERROR(kw_nurbs_curve_control_point_count(c, NULL), KW_STATUS_NULL_POINTER, "out");

    fill_bool(&b);
    EXPECT_ERROR(kw_nurbs_curve_is_rational(NULL, &b), KW_STATUS_NULL_POINTER, "curve");
    if (!bool_untouched(&b)) KWT_FAIL("is_rational wrote *out on failure");
    EXPECT_ERROR(kw_nurbs_curve_is_rational(c, NULL), KW_STATUS_NULL_POINTER, "out");

    EXPECT_ERROR(kw_nurbs_curve_domain(NULL, &start, &end), KW_STATUS_NULL_POINTER, "curve");
    KWT_UNTOUCHED(&start, 1);
    KWT_UNTOUCHED(&end, 1);
    EXPECT_ERROR(kw_nurbs_curve_domain(c, NULL, &end), KW_STATUS_NULL_POINTER, "start");
    KWT_UNTOUCHED(&end, 1); /* both or neither */
    EXPECT_ERROR(kw_nurbs_curve_domain(c, &start, NULL), KW_STATUS_NULL_POINTER, "end");
    KWT_UNTOUCHED(&start, 1);

    EXPECT_OK(kw_nurbs_curve_degree(c, &v));
    KWT_CHECK(v == DEG);
    EXPECT_OK(kw_nurbs_curve_is_rational(c, &b));
    KWT_CHECK(b);
    EXPECT_OK(kw_nurbs_curve_domain(c, &start, &end));
    KWT_CHECK(start == 0.0 && end == 1.0);
    kw_nurbs_curve_free(c);
}

typedef kw_status (*array_accessor)(const kw_nurbs_curve *, double *, size_t, size_t *);
static const struct {
    const char *name;
    array_accessor fn;
    size_t count;
} ARRAY_ACCESSORS[] = {
    {"kw_nurbs_curve_knots", kw_nurbs_curve_knots, NKNOTS},
    {"kw_nurbs_curve_control_points", kw_nurbs_curve_control_points, NPTS * DIM},
    {"kw_nurbs_curve_weights", kw_nurbs_curve_weights, NPTS},
};
enum { N_ARRAY_ACCESSORS = sizeof ARRAY_ACCESSORS / sizeof ARRAY_ACCESSORS[0] };

static void rule_null_array_accessors(void) {
    kw_nurbs_curve *c = make_nurbs();
    size_t k;
    for (k = 0; k < N_ARRAY_ACCESSORS; k++) {
        array_accessor fn = ARRAY_ACCESSORS[k].fn;
        size_t n = ARRAY_ACCESSORS[k].count;
        double buf[32];
        size_t needed = KWT_SENTINEL_SIZE;
        printf(" %s\n", ARRAY_ACCESSORS[k].name);
        kwt_fill(buf, 32);
        EXPECT_ERROR(fn(NULL, buf, 32, &needed), KW_STATUS_NULL_POINTER, "curve");
        EXPECT_SIZE_UNTOUCHED(needed);
        KWT_UNTOUCHED(buf, 32);
        EXPECT_ERROR(fn(c, buf, 32, NULL), KW_STATUS_NULL_POINTER, "needed");
        KWT_UNTOUCHED(buf, 32);
        EXPECT_OK(fn(c, buf, 32, &needed));
        KWT_CHECK(needed == n);
    }
    kw_nurbs_curve_free(c);
}

/* `out == NULL` with a length large enough for the result: the caller claims a buffer it does
 * not pass. That is a NULL pointer error, and like every error it must not write `*needed`. */
static void rule_null_array_out(void) {
    kw_nurbs_curve *c = make_nurbs();
    size_t k;
    for (k = 0; k < N_ARRAY_ACCESSORS; k++) {
        array_accessor fn = ARRAY_ACCESSORS[k].fn;
        size_t n = ARRAY_ACCESSORS[k].count;
        size_t needed = KWT_SENTINEL_SIZE;
        printf(" %s\n", ARRAY_ACCESSORS[k].name);
        EXPECT_ERROR(fn(c, NULL, n, &needed), KW_STATUS_NULL_POINTER, "out");
        EXPECT_SIZE_UNTOUCHED(needed);
        needed = KWT_SENTINEL_SIZE;
        EXPECT_ERROR(fn(c, NULL, n + 10, &needed), KW_STATUS_NULL_POINTER, "out");
        EXPECT_SIZE_UNTOUCHED(needed);
    }
    kw_nurbs_curve_free(c);
}

static void rule_null_last_error_message(void) {
    char before[512];
    size_t needed = KWT_SENTINEL_SIZE;
    prime();
    snprintf(before, sizeof before, "%s", kwt_last_error());
    checks++;
    {
        kw_status st = kw_last_error_message(NULL, 16, &needed);
        if (st != KW_STATUS_NULL_POINTER)
            KWT_FAIL("kw_last_error_message(NULL, 16, &needed) returned %s, expected "
                     "KW_STATUS_NULL_POINTER", kw_status_str(st));
    }
    EXPECT_SIZE_UNTOUCHED(needed);
    /* this call never replaces the stored message */
    if (strcmp(before, kwt_last_error()) != 0)
        KWT_FAIL("kw_last_error_message replaced the stored message with \"%s\"", kwt_last_error());
    /* `needed` may be NULL */
    {
        char buf[512];
        checks++;
        if (!KWT_STATUS(kw_last_error_message(buf, sizeof buf, NULL), KW_STATUS_OK)) return;
        KWT_CHECK(strcmp(buf, before) == 0);
    }
}

/* ---------------------------------------------------------------------------------------- */
/* Dimension, degree, counts.                                                                */

static void rule_dimension_zero(void) {
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_DIMENSION, "dimension 0", 0, DEG, KNOTS, NKNOTS, POINTS,
                     NPTS, NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_DIMENSION, "dimension 0", 0, DEG, KNOTS, NKNOTS, POINTS,
                     NPTS, WEIGHTS, NPTS);
    EXPECT_NEW_OK(1, DEG, KNOTS, NKNOTS, POINTS, NPTS, NULL, 0); /* lowest valid */
}

static void rule_dimension_five(void) {
    double pts[NPTS * 5] = {0};
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_DIMENSION, "dimension 5", 5, DEG, KNOTS, NKNOTS, pts, NPTS,
                     NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_DIMENSION, "dimension 5", 5, DEG, KNOTS, NKNOTS, pts, NPTS,
                     WEIGHTS, NPTS);
    EXPECT_NEW_OK(4, DEG, KNOTS, NKNOTS, pts, NPTS, WEIGHTS, NPTS); /* highest valid */
}

static void rule_degree_zero(void) {
    /* 5 points, degree 0: 6 knots */
    const double k[6] = {0, 0.2, 0.4, 0.6, 0.8, 1};
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_DEGREE, "degree 0", DIM, 0, k, 6, POINTS, NPTS, NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_DEGREE, "degree 0", DIM, 0, k, 6, POINTS, NPTS, WEIGHTS,
                     NPTS);
    {
        const double k1[7] = {0, 0, 0.3, 0.5, 0.7, 1, 1}; /* degree 1, lowest valid */
        EXPECT_NEW_OK(DIM, 1, k1, 7, POINTS, NPTS, NULL, 0);
    }
}

static void rule_degree_26(void) {
    enum { P = 26, N = P + 1 };
    double k[N + P + 1], pts[N], w[N];
    size_t i;
    for (i = 0; i < N + P + 1; i++) k[i] = i < N ? 0.0 : 1.0;
    for (i = 0; i < N; i++) pts[i] = (double)i, w[i] = 1.0;
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_DEGREE, "degree 26", 1, P, k, N + P + 1, pts, N, NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_DEGREE, "degree 26", 1, P, k, N + P + 1, pts, N, w, N);
    {
        /* degree 25 (highest valid), 26 points, Bezier knots */
        double k25[52];
        for (i = 0; i < 52; i++) k25[i] = i < 26 ? 0.0 : 1.0;
        EXPECT_NEW_OK(1, 25, k25, 52, pts, 26, w, 26);
    }
}

static void rule_knot_count_mismatch(void) {
    double k[NKNOTS + 2] = {0, 0, 0, 0.3, 0.6, 1, 1, 1, 1, 1};
    kw_nurbs_curve *out = KWT_SENTINEL_HANDLE;
    const char *m;
    m = EXPECT_ERROR(kw_nurbs_curve_new(DIM, DEG, k, NKNOTS - 1, POINTS, NPTS, NULL, 0, &out),
                     KW_STATUS_KNOT_COUNT_MISMATCH, NULL);
    KWT_CHECK(out == KWT_SENTINEL_HANDLE);
    if (!kwt_has_number(m, NKNOTS - 1) || !kwt_has_number(m, NKNOTS))
        KWT_FAIL("message \"%s\" should give both the count given (7) and required (8)", m);
    EXPECT_NEW_FAILS(KW_STATUS_KNOT_COUNT_MISMATCH, NULL, DIM, DEG, k, NKNOTS - 1, POINTS, NPTS,
                     NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_KNOT_COUNT_MISMATCH, NULL, DIM, DEG, k, NKNOTS + 1, POINTS, NPTS,
                     NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_KNOT_COUNT_MISMATCH, NULL, DIM, DEG, k, NKNOTS + 2, POINTS, NPTS,
                     WEIGHTS, NPTS);
    EXPECT_NEW_FAILS(KW_STATUS_KNOT_COUNT_MISMATCH, NULL, DIM, DEG, k, 0, POINTS, NPTS, NULL, 0);
    EXPECT_NEW_OK(DIM, DEG, k, NKNOTS, POINTS, NPTS, NULL, 0);
}

static void rule_too_few_control_points(void) {
    /* degree 3 needs 4 points; 3 given (with the matching 7 knots) */
    const double k3[7] = {0, 0, 0, 0, 1, 1, 1};
    const double k2[5] = {0, 0, 0, 1, 1};
    EXPECT_NEW_FAILS(KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL, DIM, 3, k3, 7, POINTS, 3, NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL, DIM, 2, k2, 5, POINTS, 2, WEIGHTS, 2);
    EXPECT_NEW_FAILS(KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL, DIM, 2, k2, 5, POINTS, 0, NULL, 0);
    {
        const double k33[8] = {0, 0, 0, 0, 1, 1, 1, 1}; /* 4 points: a cubic Bezier, valid */
        EXPECT_NEW_OK(DIM, 3, k33, 8, POINTS, 4, NULL, 0);
    }
}

/* ---------------------------------------------------------------------------------------- */
/* Knot values.                                                                              */

static void rule_knots_decreasing(void) {
    const double k4[NKNOTS] = {0, 0, 0, 0.6, 0.3, 1, 1, 1};
    const double k7[NKNOTS] = {0, 0, 0, 0.3, 0.6, 1, 1, 0.9};
    const double k1[NKNOTS] = {0.1, 0, 0, 0.3, 0.6, 1, 1, 1};
    EXPECT_NEW_FAILS(KW_STATUS_KNOTS_DECREASING, "index 4", DIM, DEG, k4, NKNOTS, POINTS, NPTS,
                     NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_KNOTS_DECREASING, "index 7", DIM, DEG, k7, NKNOTS, POINTS, NPTS,
                     WEIGHTS, NPTS);
    EXPECT_NEW_FAILS(KW_STATUS_KNOTS_DECREASING, "index 1", DIM, DEG, k1, NKNOTS, POINTS, NPTS,
                     NULL, 0);
    {
        /* -0.0 == 0.0: equal, not decreasing */
        const double kz[NKNOTS] = {0, -0.0, 0, 0.3, 0.6, 1, 1, 1};
        EXPECT_NEW_OK(DIM, DEG, kz, NKNOTS, POINTS, NPTS, NULL, 0);
    }
}

static void nonfinite_values(double bad[3]) {
    bad[0] = NAN;
    bad[1] = INFINITY;
    bad[2] = -INFINITY;
}

static void rule_nonfinite_knots(void) {
    double bad[3];
    const size_t at[3] = {3, NKNOTS - 1, 0};
    size_t i;
    nonfinite_values(bad);
    for (i = 0; i < 3; i++) {
        double k[NKNOTS];
        char want[64];
        memcpy(k, KNOTS, sizeof k);
        k[at[i]] = bad[i];
        snprintf(want, sizeof want, "knot at index %zu", at[i]);
        EXPECT_NEW_FAILS(KW_STATUS_NON_FINITE, want, DIM, DEG, k, NKNOTS, POINTS, NPTS, NULL, 0);
        EXPECT_NEW_FAILS(KW_STATUS_NON_FINITE, want, DIM, DEG, k, NKNOTS, POINTS, NPTS, WEIGHTS,
                         NPTS);
    }
}

static void rule_nonfinite_points(void) {
    double bad[3];
    const size_t at[3] = {4, NPTS * DIM - 1, 0};
    size_t i;
    nonfinite_values(bad);
    for (i = 0; i < 3; i++) {
        double p[NPTS * DIM];
        char want[64];
        memcpy(p, POINTS, sizeof p);
        p[at[i]] = bad[i];
        snprintf(want, sizeof want, "index %zu", at[i]);
        EXPECT_NEW_FAILS(KW_STATUS_NON_FINITE, want, DIM, DEG, KNOTS, NKNOTS, p, NPTS, NULL, 0);
        EXPECT_NEW_FAILS(KW_STATUS_NON_FINITE, want, DIM, DEG, KNOTS, NKNOTS, p, NPTS, WEIGHTS,
                         NPTS);
    }
    {
        /* finite inputs whose homogeneous coordinate w * x overflows */
        double p[NPTS * DIM], w[NPTS];
        memcpy(p, POINTS, sizeof p);
        memcpy(w, WEIGHTS, sizeof w);
        p[7] = DBL_MAX;
        w[2] = 2.0;
        EXPECT_NEW_FAILS(KW_STATUS_NON_FINITE, NULL, DIM, DEG, KNOTS, NKNOTS, p, NPTS, w, NPTS);
        EXPECT_NEW_OK(DIM, DEG, KNOTS, NKNOTS, p, NPTS, NULL, 0); /* fine without weights */
    }
}

static void rule_nonfinite_weights(void) {
    double bad[3];
    const size_t at[3] = {2, NPTS - 1, 0};
    size_t i;
    nonfinite_values(bad);
    for (i = 0; i < 3; i++) {
        double w[NPTS];
        char want[64];
        memcpy(w, WEIGHTS, sizeof w);
        w[at[i]] = bad[i];
        snprintf(want, sizeof want, "weight at index %zu", at[i]);
        EXPECT_NEW_FAILS(KW_STATUS_NON_FINITE, want, DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, w, NPTS);
    }
}

static void rule_interior_multiplicity(void) {
    /* degree 2, 6 points: the interior knot 0.5 three times (at most 2 allowed) */
    const double k[9] = {0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1};
    const double ok[9] = {0, 0, 0, 0.5, 0.5, 0.7, 1, 1, 1};
    double pts[6 * DIM] = {0};
    EXPECT_NEW_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 3", DIM, 2, k, 9, pts, 6, NULL, 0);
    {
        /* degree 1: any repeated interior knot */
        const double k1[6] = {0, 0, 0.5, 0.5, 1, 1};
        EXPECT_NEW_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 2", DIM, 1, k1, 6, pts, 4,
                         NULL, 0);
    }
    EXPECT_NEW_OK(DIM, 2, ok, 9, pts, 6, NULL, 0);
}

static void rule_end_multiplicity(void) {
    /* degree 2: the end values at most 3 times */
    const double kstart[8] = {0, 0, 0, 0, 0.5, 1, 1, 1};
    const double kend[8] = {0, 0, 0, 0.5, 1, 1, 1, 1};
    EXPECT_NEW_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 4", DIM, DEG, kstart, 8, POINTS,
                     NPTS, NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 4", DIM, DEG, kend, 8, POINTS,
                     NPTS, WEIGHTS, NPTS);
    {
        /* degree 1, 3 points: 0 0 0 1 1 */
        const double k1[5] = {0, 0, 0, 1, 1};
        EXPECT_NEW_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 3", DIM, 1, k1, 5, POINTS, 3,
                         NULL, 0);
    }
    EXPECT_NEW_OK(DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, NULL, 0); /* exactly degree + 1 */
}

static void rule_weight_zero(void) {
    double w[NPTS];
    memcpy(w, WEIGHTS, sizeof w);
    w[2] = 0.0;
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_WEIGHT, "index 2", DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, w,
                     NPTS);
    w[2] = -0.0;
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_WEIGHT, "index 2", DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, w,
                     NPTS);
    w[2] = DBL_TRUE_MIN; /* smallest positive weight is valid */
    EXPECT_NEW_OK(DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, w, NPTS);
}

static void rule_weight_negative(void) {
    double w[NPTS];
    memcpy(w, WEIGHTS, sizeof w);
    w[4] = -1.0;
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_WEIGHT, "index 4", DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, w,
                     NPTS);
    w[4] = -DBL_TRUE_MIN;
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_WEIGHT, "index 4", DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, w,
                     NPTS);
    w[0] = -2.0; /* first offending index is reported */
    EXPECT_NEW_FAILS(KW_STATUS_INVALID_WEIGHT, "index 0", DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, w,
                     NPTS);
}

static void rule_empty_domain(void) {
    /* unclamped degree 2, 3 points: domain [u2, u3] = [2, 2] */
    const double k2[6] = {0, 1, 2, 2, 3, 4};
    /* unclamped degree 3, 4 points: domain [u3, u4] = [3, 3] */
    const double k3[8] = {0, 1, 2, 3, 3, 4, 5, 6};
    EXPECT_NEW_FAILS(KW_STATUS_EMPTY_DOMAIN, NULL, DIM, 2, k2, 6, POINTS, 3, NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_EMPTY_DOMAIN, NULL, DIM, 3, k3, 8, POINTS, 4, WEIGHTS, 4);
    {
        const double ok[6] = {0, 1, 2, 2.5, 3, 4}; /* domain [2, 2.5] */
        EXPECT_NEW_OK(DIM, 2, ok, 6, POINTS, 3, NULL, 0);
    }
}

/* ---------------------------------------------------------------------------------------- */
/* Evaluation parameters.                                                                    */

/* Parameters just outside [0, 1], far outside, NaN and infinities. */
static size_t bad_params(double t[8]) {
    t[0] = nextafter(0.0, -1.0);
    t[1] = nextafter(1.0, 2.0);
    t[2] = -1.0;
    t[3] = 2.0;
    t[4] = NAN;
    t[5] = INFINITY;
    t[6] = -INFINITY;
    t[7] = -DBL_TRUE_MIN;
    return 8;
}

static void rule_param_evaluate(void) {
    kw_nurbs_curve *curves[2];
    double bad[8];
    size_t nbad = bad_params(bad), i, j;
    curves[0] = make_bspline();
    curves[1] = make_nurbs();
    for (j = 0; j < 2; j++) {
        double out[DIM];
        for (i = 0; i < nbad; i++) {
            kwt_fill(out, DIM);
            EXPECT_ERROR(kw_nurbs_curve_evaluate(curves[j], bad[i], out, DIM),
                         KW_STATUS_PARAMETER_OUT_OF_DOMAIN, isnan(bad[i]) ? "NaN" : NULL);
            KWT_UNTOUCHED(out, DIM);
        }
        EXPECT_OK(kw_nurbs_curve_evaluate(curves[j], 0.0, out, DIM));
        EXPECT_OK(kw_nurbs_curve_evaluate(curves[j], 1.0, out, DIM));
        kw_nurbs_curve_free(curves[j]);
    }
    {
        /* unclamped: knots 0..7, degree 2, 5 points, domain [u2, u5] = [2, 5] */
        const double k[8] = {0, 1, 2, 3, 4, 5, 6, 7};
        kw_nurbs_curve *c = NULL;
        double out[DIM];
        if (!KWT_STATUS(kw_nurbs_curve_new(DIM, 2, k, 8, POINTS, NPTS, NULL, 0, &c), KW_STATUS_OK))
            return;
        kwt_fill(out, DIM);
        EXPECT_ERROR(kw_nurbs_curve_evaluate(c, 1.0, out, DIM), KW_STATUS_PARAMETER_OUT_OF_DOMAIN,
                     NULL); /* inside the knot range, outside the domain */
        EXPECT_ERROR(kw_nurbs_curve_evaluate(c, 6.0, out, DIM), KW_STATUS_PARAMETER_OUT_OF_DOMAIN,
                     NULL);
        EXPECT_ERROR(kw_nurbs_curve_evaluate(c, nextafter(2.0, 0.0), out, DIM),
                     KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL);
        KWT_UNTOUCHED(out, DIM);
        EXPECT_OK(kw_nurbs_curve_evaluate(c, 2.0, out, DIM));
        EXPECT_OK(kw_nurbs_curve_evaluate(c, 5.0, out, DIM));
        kw_nurbs_curve_free(c);
    }
}

static void rule_param_evaluate_many(void) {
    kw_nurbs_curve *c = make_nurbs();
    double bad[8];
    size_t nbad = bad_params(bad), i, pos;
    enum { NP = 5 };
    for (i = 0; i < nbad; i++) {
        for (pos = 0; pos < NP; pos += 2) { /* bad value first, in the middle, last */
            double params[NP] = {0.0, 0.25, 0.5, 0.75, 1.0};
            double out[NP * DIM];
            params[pos] = bad[i];
            kwt_fill(out, NP * DIM);
            EXPECT_ERROR(kw_nurbs_curve_evaluate_many(c, params, NP, out, NP * DIM),
                         KW_STATUS_PARAMETER_OUT_OF_DOMAIN, isnan(bad[i]) ? "NaN" : NULL);
            KWT_UNTOUCHED(out, NP * DIM); /* all checked before anything is written */
        }
    }
    {
        const double params[NP] = {0.0, 0.25, 0.5, 0.75, 1.0};
        double out[NP * DIM];
        EXPECT_OK(kw_nurbs_curve_evaluate_many(c, params, NP, out, NP * DIM));
    }
    kw_nurbs_curve_free(c);
}

static void rule_param_derivatives(void) {
    kw_nurbs_curve *c = make_nurbs();
    double bad[8];
    size_t nbad = bad_params(bad), i;
    double out[4 * DIM];
    for (i = 0; i < nbad; i++) {
        kwt_fill(out, 4 * DIM);
        EXPECT_ERROR(kw_nurbs_curve_derivatives(c, bad[i], 3, out, 4 * DIM),
                     KW_STATUS_PARAMETER_OUT_OF_DOMAIN, isnan(bad[i]) ? "NaN" : NULL);
        KWT_UNTOUCHED(out, 4 * DIM);
        kwt_fill(out, 4 * DIM);
        EXPECT_ERROR(kw_nurbs_curve_derivatives(c, bad[i], 0, out, 4 * DIM),
                     KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL);
        KWT_UNTOUCHED(out, 4 * DIM);
    }
    EXPECT_OK(kw_nurbs_curve_derivatives(c, 0.0, 3, out, 4 * DIM));
    EXPECT_OK(kw_nurbs_curve_derivatives(c, 1.0, 3, out, 4 * DIM));
    kw_nurbs_curve_free(c);
}

static void rule_derivative_order(void) {
    kw_nurbs_curve *c = make_nurbs();
    enum { MAXO = 64 };
    static double out[(MAXO + 2) * DIM];
    kwt_fill(out, (MAXO + 2) * DIM);
    EXPECT_ERROR(kw_nurbs_curve_derivatives(c, 0.5, MAXO + 1, out, (MAXO + 2) * DIM),
                 KW_STATUS_INVALID_ARGUMENT, "65");
    KWT_UNTOUCHED(out, (MAXO + 2) * DIM);
    EXPECT_ERROR(kw_nurbs_curve_derivatives(c, 0.5, SIZE_MAX, out, (MAXO + 2) * DIM),
                 KW_STATUS_INVALID_ARGUMENT, NULL);
    KWT_UNTOUCHED(out, (MAXO + 2) * DIM);
    EXPECT_OK(kw_nurbs_curve_derivatives(c, 0.5, MAXO, out, (MAXO + 1) * DIM));
    if (kwt_first_written(out + (MAXO + 1) * DIM, DIM) != DIM)
        KWT_FAIL("derivatives wrote past (order + 1) * dimension");
    kw_nurbs_curve_free(c);
}

/* Valid input at the limits of the double range: results that overflow are errors, and
 * nothing is written. A line from 0 to 1e300 over [0, 1e-100] has slope 1e400. */
static void rule_result_not_finite(void) {
    const double knots[] = {0, 0, 1e-100, 1e-100};
    const double pts[] = {0, 1e300};
    kw_nurbs_curve *c = NULL;
    double out[4];
    EXPECT_OK(kw_nurbs_curve_new(1, 1, knots, 4, pts, 2, NULL, 0, &c));
    if (c == NULL) return;
    EXPECT_OK(kw_nurbs_curve_evaluate(c, 5e-101, out, 1));
    kwt_fill(out, 4);
    EXPECT_ERROR(kw_nurbs_curve_derivatives(c, 5e-101, 1, out, 4), KW_STATUS_RESULT_NOT_FINITE,
                 "derivative");
    KWT_UNTOUCHED(out, 4);
    kw_nurbs_curve_free(c);
    {
        /* Weights at the smallest subnormal: 1 / w(t) overflows for every point. */
        const double k2[] = {0, 0, 1, 1};
        const double p2[] = {1, 2};
        const double w2[] = {4.9406564584124654e-324, 4.9406564584124654e-324};
        const double ts[] = {0.0, 0.5};
        EXPECT_OK(kw_nurbs_curve_new(1, 1, k2, 4, p2, 2, w2, 2, &c));
        if (c == NULL) return;
        kwt_fill(out, 4);
        EXPECT_ERROR(kw_nurbs_curve_evaluate_many(c, ts, 2, out, 2), KW_STATUS_RESULT_NOT_FINITE,
                     "point");
        KWT_UNTOUCHED(out, 4);
        EXPECT_ERROR(kw_nurbs_curve_evaluate(c, 0.5, out, 1), KW_STATUS_RESULT_NOT_FINITE, NULL);
        KWT_UNTOUCHED(out, 4);
        kw_nurbs_curve_free(c);
    }
}

/* ---------------------------------------------------------------------------------------- */
/* Output buffers too small.                                                                 */

static void expect_needed_in_message(const char *msg, size_t needed) {
    if (!kwt_has_number(msg, needed))
        KWT_FAIL("message \"%s\" does not give the needed size %zu", msg, needed);
}

static void rule_buffer_evaluate(void) {
    kw_nurbs_curve *c = make_nurbs();
    double out[DIM + 1];
    size_t len;
    for (len = 0; len < DIM; len++) {
        const char *m;
        kwt_fill(out, DIM + 1);
        m = EXPECT_ERROR(kw_nurbs_curve_evaluate(c, 0.5, out, len), KW_STATUS_BUFFER_TOO_SMALL,
                         NULL);
        expect_needed_in_message(m, DIM);
        KWT_UNTOUCHED(out, DIM + 1);
    }
    kwt_fill(out, DIM + 1);
    EXPECT_OK(kw_nurbs_curve_evaluate(c, 0.5, out, DIM + 1));
    KWT_CHECK(kwt_first_written(out, DIM + 1) == 0);
    KWT_UNTOUCHED(out + DIM, 1); /* exactly dimension values */
    kw_nurbs_curve_free(c);
}

static void rule_buffer_evaluate_many(void) {
    kw_nurbs_curve *c = make_nurbs();
    enum { NP = 5, NEED = NP * DIM };
    const double params[NP] = {0.0, 0.1, 0.5, 0.9, 1.0};
    double out[NEED + 1];
    const size_t lens[4] = {0, 1, NEED - DIM, NEED - 1};
    size_t i;
    for (i = 0; i < 4; i++) {
        const char *m;
        kwt_fill(out, NEED + 1);
        m = EXPECT_ERROR(kw_nurbs_curve_evaluate_many(c, params, NP, out, lens[i]),
                         KW_STATUS_BUFFER_TOO_SMALL, NULL);
        expect_needed_in_message(m, NEED);
        KWT_UNTOUCHED(out, NEED + 1);
    }
    kwt_fill(out, NEED + 1);
    EXPECT_OK(kw_nurbs_curve_evaluate_many(c, params, NP, out, NEED + 1));
    KWT_CHECK(kwt_first_written(out, NEED) == 0);
    KWT_UNTOUCHED(out + NEED, 1);
    kw_nurbs_curve_free(c);
}

static void rule_buffer_derivatives(void) {
    kw_nurbs_curve *c = make_nurbs();
    enum { ORDER = 3, NEED = (ORDER + 1) * DIM };
    double out[NEED + 1];
    const size_t lens[3] = {0, DIM, NEED - 1};
    size_t i;
    for (i = 0; i < 3; i++) {
        const char *m;
        kwt_fill(out, NEED + 1);
        m = EXPECT_ERROR(kw_nurbs_curve_derivatives(c, 0.3, ORDER, out, lens[i]),
                         KW_STATUS_BUFFER_TOO_SMALL, NULL);
        expect_needed_in_message(m, NEED);
        KWT_UNTOUCHED(out, NEED + 1);
    }
    kwt_fill(out, NEED + 1);
    EXPECT_OK(kw_nurbs_curve_derivatives(c, 0.3, ORDER, out, NEED + 1));
    KWT_CHECK(kwt_first_written(out, NEED) == 0);
    KWT_UNTOUCHED(out + NEED, 1);
    kw_nurbs_curve_free(c);
}

/* Two-call pattern: size query, too-small buffer (needed reported, nothing copied), exact and
 * larger buffers (exactly `needed` values copied). */
static void check_two_call(size_t which, int rational) {
    kw_nurbs_curve *c = rational ? make_nurbs() : make_bspline();
    array_accessor fn = ARRAY_ACCESSORS[which].fn;
    const size_t n = ARRAY_ACCESSORS[which].count;
    double buf[32];
    size_t needed, len, i;
    const size_t short_lens[3] = {0, 1, n - 1};
    const char *m;
    printf(" %s (%s)\n", ARRAY_ACCESSORS[which].name, rational ? "rational" : "polynomial");

    needed = KWT_SENTINEL_SIZE;
    m = EXPECT_ERROR(fn(c, NULL, 0, &needed), KW_STATUS_BUFFER_TOO_SMALL, NULL);
    expect_needed_in_message(m, n);
    if (needed != n) KWT_FAIL("size query: needed = %zu, expected %zu", needed, n);
    for (i = 0; i < 3; i++) {
        len = short_lens[i];
        needed = KWT_SENTINEL_SIZE;
        kwt_fill(buf, 32);
        m = EXPECT_ERROR(fn(c, buf, len, &needed), KW_STATUS_BUFFER_TOO_SMALL, NULL);
        expect_needed_in_message(m, n);
        if (needed != n) KWT_FAIL("out_len %zu: needed = %zu, expected %zu", len, needed, n);
        KWT_UNTOUCHED(buf, 32);
    }
    for (len = n; len <= n + 1; len++) {
        needed = KWT_SENTINEL_SIZE;
        kwt_fill(buf, 32);
        EXPECT_OK(fn(c, buf, len, &needed));
        if (needed != n) KWT_FAIL("success: needed = %zu, expected %zu", needed, n);
        KWT_CHECK(kwt_first_written(buf, n) == 0);
        KWT_UNTOUCHED(buf + n, 32 - n);
    }
    kw_nurbs_curve_free(c);
}

static void rule_buffer_knots(void) {
    check_two_call(0, 1);
    check_two_call(0, 0);
}
static void rule_buffer_control_points(void) {
    check_two_call(1, 1);
    check_two_call(1, 0);
}
static void rule_buffer_weights(void) {
    check_two_call(2, 1);
    check_two_call(2, 0);
}

static void rule_buffer_last_error_message(void) {
    char buf[512], stored[512];
    size_t needed, len, msg_len;
    kw_nurbs_curve *out = KWT_SENTINEL_HANDLE;
    /* record a message of known content */
    (void)kw_nurbs_curve_new(DIM, DEG, NULL, NKNOTS, POINTS, NPTS, NULL, 0, &out);
    snprintf(stored, sizeof stored, "%s", kwt_last_error());
    msg_len = strlen(stored);
    checks++;
    if (msg_len == 0) {
        KWT_FAIL("no message recorded");
        return;
    }
    /* 1st call: size query */
    needed = KWT_SENTINEL_SIZE;
    (void)KWT_STATUS(kw_last_error_message(NULL, 0, &needed), KW_STATUS_BUFFER_TOO_SMALL);
    if (needed != msg_len + 1) KWT_FAIL("size query: needed = %zu, expected %zu", needed, msg_len + 1);
    /* every too-small length: status, needed, and nothing written into buf */
    for (len = 1; len <= msg_len; len++) {
        needed = KWT_SENTINEL_SIZE;
        memset(buf, '#', sizeof buf);
        (void)KWT_STATUS(kw_last_error_message(buf, len, &needed), KW_STATUS_BUFFER_TOO_SMALL);
        if (needed != msg_len + 1) KWT_FAIL("len %zu: needed = %zu", len, needed);
        {
            size_t i;
            for (i = 0; i < sizeof buf; i++)
                if (buf[i] != '#') {
                    KWT_FAIL("len %zu: buf[%zu] written on BUFFER_TOO_SMALL", len, i);
                    break;
                }
        }
    }
    (void)KWT_STATUS(kw_last_error_message(NULL, 0, NULL), KW_STATUS_BUFFER_TOO_SMALL);
    /* 2nd call with the reported size */
    memset(buf, '#', sizeof buf);
    needed = KWT_SENTINEL_SIZE;
    if (KWT_STATUS(kw_last_error_message(buf, msg_len + 1, &needed), KW_STATUS_OK)) {
        KWT_CHECK(needed == msg_len + 1);
        KWT_CHECK(strcmp(buf, stored) == 0);
        KWT_CHECK(buf[msg_len + 1] == '#');
    }
    /* the stored message survives all of the above */
    KWT_CHECK(strcmp(kwt_last_error(), stored) == 0);
    printf("  ok  two-call pattern over \"%s\"\n", stored);
}

/* ---------------------------------------------------------------------------------------- */
/* Counts whose byte size overflows, or beyond the resource limits: an error, not a crash.   */

static void rule_size_overflow_new(void) {
    double w[NPTS];
    memcpy(w, WEIGHTS, sizeof w);
    /* point_count * dimension overflows size_t */
    EXPECT_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, NULL, 3, DEG, KNOTS, NKNOTS, POINTS, SIZE_MAX / 2,
                     NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, NULL, 4, DEG, KNOTS, NKNOTS, POINTS, SIZE_MAX / 4 + 1,
                     w, NPTS);
    /* the element count fits, its byte size does not */
    EXPECT_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, NULL, 1, DEG, KNOTS, NKNOTS, POINTS, SIZE_MAX / 4,
                     NULL, 0);
    /* knot and weight counts */
    EXPECT_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, NULL, DIM, DEG, KNOTS, SIZE_MAX / 4, POINTS, NPTS,
                     NULL, 0);
    EXPECT_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, NULL, DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, w,
                     SIZE_MAX / 4);
    /* above the control point limit (2^28), byte size fine: rejected before any point is read */
    EXPECT_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, NULL, 1, DEG, KNOTS, NKNOTS, POINTS,
                     ((size_t)1 << 28) + 1, NULL, 0);
}

/* A knot count far above any valid curve (above MAX_CONTROL_POINTS + MAX_DEGREE + 1) but whose
 * byte size fits: "exceeds a resource limit" (SIZE_OVERFLOW), or at least the knot count
 * mismatch it also is. Either way it must be rejected before anything of that size is
 * allocated or read: not ALLOCATION_FAILED after attempting the allocation (which aborts under
 * ASan and, for a count whose allocation succeeds, reads past the caller's array). */
static void rule_size_limit_knot_count(void) {
    const size_t counts[2] = {SIZE_MAX / 16, ((size_t)1 << 40) + 3};
    size_t i;
    for (i = 0; i < 2; i++) {
        kw_nurbs_curve *out = KWT_SENTINEL_HANDLE;
        kw_status st;
        prime();
        st = kw_nurbs_curve_new(DIM, DEG, KNOTS, counts[i], POINTS, NPTS, NULL, 0, &out);
        checks++;
        if (st != KW_STATUS_SIZE_OVERFLOW && st != KW_STATUS_KNOT_COUNT_MISMATCH)
            KWT_FAIL("knot_count %zu with %d points: %s (\"%s\"), expected KW_STATUS_SIZE_OVERFLOW "
                     "or KW_STATUS_KNOT_COUNT_MISMATCH", counts[i], (int)NPTS, kw_status_str(st),
                     kwt_last_error());
        else
            (void)expect_error(__FILE__, __LINE__, "kw_nurbs_curve_new(huge knot_count)", st, st,
                               NULL);
        KWT_CHECK(out == KWT_SENTINEL_HANDLE);
    }
}

static void rule_size_overflow_evaluate_many(void) {
    kw_nurbs_curve *c = make_nurbs();
    const double params[4] = {0.0, 0.5, 1.0, 0.25};
    double out[4 * DIM];
    kwt_fill(out, 4 * DIM);
    /* param_count * sizeof(double) overflows */
    EXPECT_ERROR(kw_nurbs_curve_evaluate_many(c, params, SIZE_MAX / 4, out, 4 * DIM),
                 KW_STATUS_SIZE_OVERFLOW, NULL);
    KWT_UNTOUCHED(out, 4 * DIM);
    EXPECT_ERROR(kw_nurbs_curve_evaluate_many(c, params, SIZE_MAX, out, 4 * DIM),
                 KW_STATUS_SIZE_OVERFLOW, NULL);
    KWT_UNTOUCHED(out, 4 * DIM);
    /* the parameters' byte size fits, param_count * dimension does not */
    EXPECT_ERROR(kw_nurbs_curve_evaluate_many(c, params, SIZE_MAX / 16, out, 4 * DIM),
                 KW_STATUS_SIZE_OVERFLOW, NULL);
    KWT_UNTOUCHED(out, 4 * DIM);
    /* an output length whose byte size overflows */
    EXPECT_ERROR(kw_nurbs_curve_evaluate_many(c, params, 4, out, SIZE_MAX / 4),
                 KW_STATUS_SIZE_OVERFLOW, NULL);
    KWT_UNTOUCHED(out, 4 * DIM);
    EXPECT_OK(kw_nurbs_curve_evaluate_many(c, params, 4, out, 4 * DIM));
    kw_nurbs_curve_free(c);
}

/* ---------------------------------------------------------------------------------------- */
/* Weights count.                                                                            */

static void rule_weights_count_mismatch(void) {
    double w[NPTS + 1] = {1, 1, 1, 1, 1, 1};
    const char *m;
    kw_nurbs_curve *out = KWT_SENTINEL_HANDLE;
    m = EXPECT_ERROR(kw_nurbs_curve_new(DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, w, NPTS - 1, &out),
                     KW_STATUS_COUNT_MISMATCH, "weights");
    if (!kwt_has_number(m, NPTS - 1) || !kwt_has_number(m, NPTS))
        KWT_FAIL("message \"%s\" should give the count given (4) and required (5)", m);
    KWT_CHECK(out == KWT_SENTINEL_HANDLE);
    EXPECT_NEW_FAILS(KW_STATUS_COUNT_MISMATCH, "weights", DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, w,
                     NPTS + 1);
    /* a non-NULL weights pointer with count 0 is not "no weights" */
    EXPECT_NEW_FAILS(KW_STATUS_COUNT_MISMATCH, "weights", DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, w,
                     0);
    EXPECT_NEW_OK(DIM, DEG, KNOTS, NKNOTS, POINTS, NPTS, w, NPTS);
}

/* ---------------------------------------------------------------------------------------- */

#define RULE(name) {#name, rule_##name}
static const struct {
    const char *name;
    void (*fn)(void);
} RULES[] = {
    RULE(null_new),
    RULE(null_free),
    RULE(null_clone),
    RULE(null_evaluate),
    RULE(null_evaluate_many),
    RULE(null_derivatives),
    RULE(null_scalar_accessors),
    RULE(null_array_accessors),
    RULE(null_array_out),
    RULE(null_last_error_message),
    RULE(dimension_zero),
    RULE(dimension_five),
    RULE(degree_zero),
    RULE(degree_26),
    RULE(knot_count_mismatch),
    RULE(too_few_control_points),
    RULE(knots_decreasing),
    RULE(nonfinite_knots),
    RULE(nonfinite_points),
    RULE(nonfinite_weights),
    RULE(interior_multiplicity),
    RULE(end_multiplicity),
    RULE(weight_zero),
    RULE(weight_negative),
    RULE(empty_domain),
    RULE(param_evaluate),
    RULE(param_evaluate_many),
    RULE(param_derivatives),
    RULE(derivative_order),
    RULE(result_not_finite),
    RULE(buffer_evaluate),
    RULE(buffer_evaluate_many),
    RULE(buffer_derivatives),
    RULE(buffer_knots),
    RULE(buffer_control_points),
    RULE(buffer_weights),
    RULE(buffer_last_error_message),
    RULE(size_overflow_new),
    RULE(size_overflow_evaluate_many),
    RULE(size_limit_knot_count),
    RULE(weights_count_mismatch),
};
enum { N_RULES = sizeof RULES / sizeof RULES[0] };

int main(int argc, char **argv) {
    size_t i;
    if (argc != 2) {
        fprintf(stderr, "usage: %s RULE | --list\n", argv[0]);
        return 2;
    }
    if (strcmp(argv[1], "--list") == 0) {
        for (i = 0; i < N_RULES; i++) puts(RULES[i].name);
        return 0;
    }
    for (i = 0; i < N_RULES; i++) {
        if (strcmp(argv[1], RULES[i].name) == 0) {
            printf("rule %s\n", RULES[i].name);
            RULES[i].fn();
            if (checks == 0) KWT_FAIL("rule %s checked nothing", RULES[i].name);
            printf("%s: %d checks, %d failures\n", RULES[i].name, checks, kwt_failures);
            return kwt_failures == 0 ? 0 : 1;
        }
    }
    fprintf(stderr, "unknown rule \"%s\" (see --list)\n", argv[1]);
    return 2;
}
