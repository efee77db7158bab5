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
/* mmap/mprotect/sigaction for the guard page of rule size_limit_refine */
#define _DEFAULT_SOURCE
#include "kw_test.h"

#include <float.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <sys/mman.h>
#include <unistd.h>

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

/* Differential geometry: every pointer, bad tolerances, parameters outside the domain,
 * 4D curves, a straight line's missing osculating circle; outputs untouched on error. */
static void rule_geometry(void) {
    kw_nurbs_curve *c = make_nurbs();
    const double lk[] = {0, 0, 1, 1}, lp[] = {0, 0, 0, 1, 2, 3};
    const double p4[] = {0, 0, 0, 0, 1, 1, 1, 1};
    kw_nurbs_curve *line = NULL, *c4 = NULL;
    double out = KWT_SENTINEL_DOUBLE, radius = KWT_SENTINEL_DOUBLE;
    kw_vec3 a = {KWT_SENTINEL_DOUBLE, 0, 0}, b = a, n = a;
    EXPECT_OK(kw_nurbs_curve_new(3, 1, lk, 4, lp, 2, NULL, 0, &line));
    EXPECT_OK(kw_nurbs_curve_new(4, 1, lk, 4, p4, 2, NULL, 0, &c4));
    EXPECT_ERROR(kw_nurbs_curve_arc_length(NULL, 0, 1, 1e-9, &out), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_ERROR(kw_nurbs_curve_arc_length(c, 0, 1, 1e-9, NULL), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_nurbs_curve_arc_length(c, 0, 1, 0.0, &out), KW_STATUS_INVALID_TOLERANCE, "0.0");
    EXPECT_ERROR(kw_nurbs_curve_arc_length(c, 0, 1, NAN, &out), KW_STATUS_INVALID_TOLERANCE, "NaN");
    EXPECT_ERROR(kw_nurbs_curve_arc_length(c, 0, 1.5, 1e-9, &out), KW_STATUS_PARAMETER_OUT_OF_DOMAIN,
                 "1.5");
    EXPECT_ERROR(kw_nurbs_curve_param_at_length(c, -1.0, 1e-9, &out), KW_STATUS_INVALID_ARGUMENT,
                 NULL);
    EXPECT_ERROR(kw_nurbs_curve_param_at_length(c, 1e9, 1e-9, &out), KW_STATUS_INVALID_ARGUMENT,
                 NULL);
    EXPECT_ERROR(kw_nurbs_curve_curvature(c, NAN, &out), KW_STATUS_PARAMETER_OUT_OF_DOMAIN, "NaN");
    EXPECT_ERROR(kw_nurbs_curve_curvature(c4, 0.5, &out), KW_STATUS_INVALID_DIMENSION, "4");
    EXPECT_ERROR(kw_nurbs_curve_torsion(c, 0.5, NULL), KW_STATUS_NULL_POINTER, "out");
    KWT_UNTOUCHED(&out, 1);
    EXPECT_ERROR(kw_nurbs_curve_frame(c, 0.5, &a, &b, NULL), KW_STATUS_NULL_POINTER, "binormal");
    EXPECT_ERROR(kw_nurbs_curve_frame(c, 2.0, &a, &b, &n), KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL);
    EXPECT_ERROR(kw_nurbs_curve_osculating_circle(line, 0.5, &a, &radius), KW_STATUS_INVALID_ARGUMENT,
                 "curvature is 0");
    EXPECT_ERROR(kw_nurbs_curve_osculating_circle(c, 0.5, NULL, &radius), KW_STATUS_NULL_POINTER,
                 "center");
    if (a.x != KWT_SENTINEL_DOUBLE || b.x != KWT_SENTINEL_DOUBLE || n.x != KWT_SENTINEL_DOUBLE)
        KWT_FAIL("a frame output was written on error");
    KWT_UNTOUCHED(&radius, 1);
    /* The happy path: the line's length is |(1, 2, 3)|, its frame orthonormal. */
    EXPECT_OK(kw_nurbs_curve_arc_length(line, 0, 1, 1e-12, &out));
    if (fabs(out - sqrt(14.0)) > 1e-12) KWT_FAIL("line length %.17g", out);
    EXPECT_OK(kw_nurbs_curve_frame(line, 0.5, &a, &b, &n));
    if (fabs(a.x * b.x + a.y * b.y + a.z * b.z) > 1e-15) KWT_FAIL("frame not orthogonal");
    kw_nurbs_curve_free(c4);
    kw_nurbs_curve_free(line);
    kw_nurbs_curve_free(c);
}

/* ---------------------------------------------------------------------------------------- */
/* Generalized Frenet frame and curve-shortening flow.                                       */

/* kw_nurbs_curve_frenet_frame_nd: every pointer, buffer sizes, 1-D curves, parameters outside
 * the domain, a constant curve; both outputs untouched on error; the happy path is
 * orthonormal and agrees with kw_nurbs_curve_curvature / _torsion in 3-D. */
static void rule_frenet_frame_nd(void) {
    kw_nurbs_curve *c = make_nurbs();
    const double lk[] = {0, 0, 1, 1}, p1[] = {0, 1}, pc[] = {1, 2, 1, 2};
    kw_nurbs_curve *one = NULL, *point = NULL;
    double frame[16], curv[3], k = 0, tau = 0;
    int i, j, r;
    EXPECT_OK(kw_nurbs_curve_new(1, 1, lk, 4, p1, 2, NULL, 0, &one));
    EXPECT_OK(kw_nurbs_curve_new(2, 1, lk, 4, pc, 2, NULL, 0, &point));
    kwt_fill(frame, 16);
    kwt_fill(curv, 3);
    EXPECT_ERROR(kw_nurbs_curve_frenet_frame_nd(NULL, 0.5, frame, 9, curv, 2),
                 KW_STATUS_NULL_POINTER, "curve");
    EXPECT_ERROR(kw_nurbs_curve_frenet_frame_nd(c, 0.5, NULL, 9, curv, 2), KW_STATUS_NULL_POINTER,
                 "out_frame");
    EXPECT_ERROR(kw_nurbs_curve_frenet_frame_nd(c, 0.5, frame, 9, NULL, 2), KW_STATUS_NULL_POINTER,
                 "out_curvatures");
    EXPECT_ERROR(kw_nurbs_curve_frenet_frame_nd(c, 0.5, frame, 8, curv, 2),
                 KW_STATUS_BUFFER_TOO_SMALL, "9 elements needed, 8 provided");
    EXPECT_ERROR(kw_nurbs_curve_frenet_frame_nd(c, 0.5, frame, 9, curv, 1),
                 KW_STATUS_BUFFER_TOO_SMALL, "2 elements needed, 1 provided");
    EXPECT_ERROR(kw_nurbs_curve_frenet_frame_nd(c, 1.5, frame, 9, curv, 2),
                 KW_STATUS_PARAMETER_OUT_OF_DOMAIN, "1.5");
    EXPECT_ERROR(kw_nurbs_curve_frenet_frame_nd(c, NAN, frame, 9, curv, 2),
                 KW_STATUS_PARAMETER_OUT_OF_DOMAIN, "NaN");
    EXPECT_ERROR(kw_nurbs_curve_frenet_frame_nd(one, 0.5, frame, 16, curv, 3),
                 KW_STATUS_INVALID_ARGUMENT, ">= 2");
    EXPECT_ERROR(kw_nurbs_curve_frenet_frame_nd(point, 0.5, frame, 16, curv, 3),
                 KW_STATUS_INVALID_ARGUMENT, "no tangent");
    KWT_UNTOUCHED(frame, 16);
    KWT_UNTOUCHED(curv, 3);
    /* The happy path writes exactly n*n and n-1 values. */
    EXPECT_OK(kw_nurbs_curve_frenet_frame_nd(c, 0.5, frame, 16, curv, 3));
    if (kwt_first_written(frame + 9, 7) != 7 || kwt_first_written(curv + 2, 1) != 1)
        KWT_FAIL("frenet frame wrote past n*n or n-1 values");
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double d = 0;
            for (r = 0; r < 3; r++) d += frame[3 * i + r] * frame[3 * j + r];
            if (fabs(d - (i == j)) > 1e-14) KWT_FAIL("frame not orthonormal (%d, %d): %g", i, j, d);
        }
    EXPECT_OK(kw_nurbs_curve_curvature(c, 0.5, &k));
    EXPECT_OK(kw_nurbs_curve_torsion(c, 0.5, &tau));
    if (fabs(curv[0] - k) > 1e-12 * k || fabs(curv[1] - tau) > 1e-11 * fmax(k, fabs(tau)))
        KWT_FAIL("curvatures %.17g %.17g vs %.17g %.17g", curv[0], curv[1], k, tau);
    kw_nurbs_curve_free(point);
    kw_nurbs_curve_free(one);
    kw_nurbs_curve_free(c);
}

/* kw_curve_shortening_flow: pointers, counts, dimensions, non-finite input, bad time,
 * coincident points (also across the closing edge), the step limit, a time past the collapse;
 * out untouched on error; the happy path shrinks a regular octagon. */
static void rule_curve_shortening_flow(void) {
    enum { N = 8 };
    double p[N * 2], q[N * 2], bad[N * 2], out[N * 2 + 1];
    double r0 = 1.0;
    int i;
    for (i = 0; i < N; i++) {
        double a = 2.0 * 3.14159265358979323846 * i / N;
        p[2 * i] = r0 * cos(a);
        p[2 * i + 1] = r0 * sin(a);
    }
    kwt_fill(out, N * 2 + 1);
    EXPECT_ERROR(kw_curve_shortening_flow(NULL, N, 2, 0.1, 0, false, out, 2 * N),
                 KW_STATUS_NULL_POINTER, "points");
    EXPECT_ERROR(kw_curve_shortening_flow(p, N, 2, 0.1, 0, false, NULL, 2 * N),
                 KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_curve_shortening_flow(p, N, 2, 0.1, 0, false, out, 2 * N - 1),
                 KW_STATUS_BUFFER_TOO_SMALL, "16 elements needed, 15 provided");
    EXPECT_ERROR(kw_curve_shortening_flow(p, 2, 2, 0.1, 0, false, out, 2 * N),
                 KW_STATUS_TOO_FEW_CONTROL_POINTS, "at least");
    EXPECT_ERROR(kw_curve_shortening_flow(p, 4, 5, 0.1, 0, false, out, 2 * N),
                 KW_STATUS_INVALID_DIMENSION, "5");
    EXPECT_ERROR(kw_curve_shortening_flow(p, N, 0, 0.1, 0, false, out, 2 * N),
                 KW_STATUS_INVALID_DIMENSION, "0");
    EXPECT_ERROR(kw_curve_shortening_flow(p, N, 1, 0.1, 0, false, out, 2 * N),
                 KW_STATUS_INVALID_ARGUMENT, ">= 2");
    EXPECT_ERROR(kw_curve_shortening_flow(p, N, 2, -0.1, 0, false, out, 2 * N),
                 KW_STATUS_INVALID_ARGUMENT, "time");
    EXPECT_ERROR(kw_curve_shortening_flow(p, N, 2, NAN, 0, false, out, 2 * N),
                 KW_STATUS_INVALID_ARGUMENT, "NaN");
    EXPECT_ERROR(kw_curve_shortening_flow(p, N, 2, INFINITY, 0, false, out, 2 * N),
                 KW_STATUS_INVALID_ARGUMENT, "inf");
    memcpy(bad, p, sizeof p);
    bad[5] = NAN;
    EXPECT_ERROR(kw_curve_shortening_flow(bad, N, 2, 0.1, 0, false, out, 2 * N),
                 KW_STATUS_NON_FINITE, "index 5");
    memcpy(bad, p, sizeof p);
    bad[6] = bad[4];
    bad[7] = bad[5];
    EXPECT_ERROR(kw_curve_shortening_flow(bad, N, 2, 0.1, 0, true, out, 2 * N),
                 KW_STATUS_COINCIDENT_POINTS, "points 2 and 3");
    memcpy(bad, p, sizeof p);
    bad[2 * N - 2] = p[0];
    bad[2 * N - 1] = p[1];
    EXPECT_ERROR(kw_curve_shortening_flow(bad, N, 2, 0.1, 0, false, out, 2 * N),
                 KW_STATUS_COINCIDENT_POINTS, "points 7 and 0");
    EXPECT_ERROR(kw_curve_shortening_flow(p, N, 2, 0.1, ((size_t)1 << 20) + 1, false, out, 2 * N),
                 KW_STATUS_TOO_MANY_LEVELS, "1048577");
    EXPECT_ERROR(kw_curve_shortening_flow(p, N, 2, 0.1, SIZE_MAX, false, out, 2 * N),
                 KW_STATUS_TOO_MANY_LEVELS, NULL);
    EXPECT_ERROR(kw_curve_shortening_flow(p, SIZE_MAX / 2, 2, 0.1, 0, false, out, 2 * N),
                 KW_STATUS_SIZE_OVERFLOW, NULL);
    /* Past the collapse (r0^2 / 2 for a circle): the vertices merge. */
    EXPECT_ERROR(kw_curve_shortening_flow(p, N, 2, 1.0, 0, false, out, 2 * N),
                 KW_STATUS_COINCIDENT_POINTS, "coincide");
    KWT_UNTOUCHED(out, N * 2 + 1);
    /* The happy path: a regular polygon stays regular, radius shrinking like sqrt(r0^2 - 2t)
     * (to the Euler error of the coarse octagon), out written exactly, in place allowed. */
    EXPECT_OK(kw_curve_shortening_flow(p, N, 2, 0.1, 0, false, out, 2 * N + 1));
    if (kwt_first_written(out + 2 * N, 1) != 1) KWT_FAIL("flow wrote past n * dim values");
    for (i = 0; i < N; i++) {
        double r = hypot(out[2 * i], out[2 * i + 1]);
        if (fabs(r - sqrt(r0 * r0 - 0.2)) > 0.02) KWT_FAIL("radius %.17g at %d", r, i);
    }
    memcpy(q, p, sizeof p);
    EXPECT_OK(kw_curve_shortening_flow(q, N, 2, 0.1, 0, false, q, 2 * N));
    if (memcmp(q, out, sizeof q) != 0) KWT_FAIL("in-place flow differs");
}

/* Global interpolation: pointers, option values, degenerate input; the happy path hits every
 * point at its (uniform) parameter. */
static void rule_interpolate(void) {
    const double pts[] = {0, 0, 1, 2, 3, 2.5, 4, 0, 6, 1};
    const double dup[] = {0, 0, 1, 1, 1, 1, 2, 0};
    kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
    EXPECT_ERROR(kw_interpolate(NULL, 5, 2, 3, KW_PARAM_UNIFORM, KW_KNOTS_AVERAGE, &c),
                 KW_STATUS_NULL_POINTER, "points");
    EXPECT_ERROR(kw_interpolate(pts, 5, 2, 3, KW_PARAM_UNIFORM, KW_KNOTS_AVERAGE, NULL),
                 KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_interpolate(pts, 5, 2, 3, 7, KW_KNOTS_AVERAGE, &c), KW_STATUS_INVALID_ARGUMENT,
                 "7");
    EXPECT_ERROR(kw_interpolate(pts, 5, 2, 3, KW_PARAM_UNIFORM, 9, &c), KW_STATUS_INVALID_ARGUMENT,
                 "9");
    EXPECT_ERROR(kw_interpolate(pts, 5, 2, 5, KW_PARAM_UNIFORM, KW_KNOTS_AVERAGE, &c),
                 KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL);
    EXPECT_ERROR(kw_interpolate(dup, 4, 2, 2, KW_PARAM_CHORD_LENGTH, KW_KNOTS_AVERAGE, &c),
                 KW_STATUS_COINCIDENT_POINTS, "1 and 2");
    EXPECT_ERROR(kw_interpolate(pts, 5, 5, 3, KW_PARAM_UNIFORM, KW_KNOTS_AVERAGE, &c),
                 KW_STATUS_INVALID_DIMENSION, NULL);
    EXPECT_ERROR(kw_interpolate(pts, SIZE_MAX / 2, 2, 3, KW_PARAM_UNIFORM, KW_KNOTS_AVERAGE, &c),
                 KW_STATUS_SIZE_OVERFLOW, NULL);
    if (c != KWT_SENTINEL_HANDLE) KWT_FAIL("kw_interpolate wrote *out on failure");
    EXPECT_OK(kw_interpolate(pts, 5, 2, 3, KW_PARAM_UNIFORM, KW_KNOTS_AVERAGE, &c));
    for (int k = 0; k < 5; k++) {
        double p[2];
        EXPECT_OK(kw_nurbs_curve_evaluate(c, k / 4.0, p, 2));
        if (fabs(p[0] - pts[2 * k]) > 1e-12 || fabs(p[1] - pts[2 * k + 1]) > 1e-12)
            KWT_FAIL("interpolant misses point %d", k);
    }
    kw_nurbs_curve_free(c);
}

/* Curve subdivision: every pointer checked, the two-call size convention, limits on levels
 * and output size, masks that are not affine invariant, too-short polygons. */
static void rule_subdivision(void) {
    const double poly[] = {0, 0, 1, 2, 3, 2.5, 4, 0, 6, 1, 7, 3};
    const double bad_mask[] = {0.5, 0.5};
    const double chaikin_mask[] = {0.25, 0.75, 0.75, 0.25};
    double out[64];
    size_t needed = KWT_SENTINEL_SIZE;
    kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
    /* Size query, then a buffer one short, then the real call. */
    EXPECT_ERROR(kw_subdivide_chaikin(poly, 6, 2, 1, false, NULL, 0, &needed),
                 KW_STATUS_BUFFER_TOO_SMALL, "20");
    if (needed != 20) KWT_FAIL("chaikin of 6 open points: needed %zu, want 20", needed);
    kwt_fill(out, 64);
    EXPECT_ERROR(kw_subdivide_chaikin(poly, 6, 2, 1, false, out, 19, &needed),
                 KW_STATUS_BUFFER_TOO_SMALL, "20");
    KWT_UNTOUCHED(out, 64);
    EXPECT_OK(kw_subdivide_chaikin(poly, 6, 2, 1, false, out, 64, &needed));
    if (out[0] != 0.25 || out[1] != 0.5) KWT_FAIL("chaikin first point (%g, %g)", out[0], out[1]);
    /* NULL pointers. */
    kwt_fill(out, 64);
    EXPECT_ERROR(kw_subdivide_chaikin(NULL, 6, 2, 1, false, out, 64, &needed),
                 KW_STATUS_NULL_POINTER, "points");
    EXPECT_ERROR(kw_subdivide_chaikin(poly, 6, 2, 1, false, out, 64, NULL),
                 KW_STATUS_NULL_POINTER, "needed");
    EXPECT_ERROR(kw_subdivide_chaikin(poly, 6, 2, 1, false, NULL, 64, &needed),
                 KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_subdivide_mask(poly, 6, 2, NULL, 4, 1, false, out, 64, &needed),
                 KW_STATUS_NULL_POINTER, "mask");
    EXPECT_ERROR(kw_lane_riesenfeld_limit(NULL, 6, 2, 3, false, &c), KW_STATUS_NULL_POINTER,
                 "points");
    EXPECT_ERROR(kw_lane_riesenfeld_limit(poly, 6, 2, 3, false, NULL), KW_STATUS_NULL_POINTER,
                 "out");
    /* Limits, masks, dimensions, short polygons, non-finite input. */
    EXPECT_ERROR(kw_subdivide_lane_riesenfeld(poly, 6, 2, 3, 31, false, out, 64, &needed),
                 KW_STATUS_TOO_MANY_LEVELS, "31");
    EXPECT_ERROR(kw_subdivide_four_point(poly, 6, 2, 25, 0.0625, true, out, 64, &needed),
                 KW_STATUS_SIZE_OVERFLOW, NULL);
    EXPECT_ERROR(kw_subdivide_chaikin(poly, SIZE_MAX / 2, 3, 1, false, out, 64, &needed),
                 KW_STATUS_SIZE_OVERFLOW, NULL);
    EXPECT_ERROR(kw_subdivide_mask(poly, 6, 2, bad_mask, 2, 1, false, out, 64, &needed),
                 KW_STATUS_INVALID_ARGUMENT, "sum to 1");
    EXPECT_ERROR(kw_subdivide_chaikin(poly, 2, 6, 1, false, out, 64, &needed),
                 KW_STATUS_INVALID_DIMENSION, "6");
    EXPECT_ERROR(kw_subdivide_lane_riesenfeld(poly, 2, 2, 3, 1, false, out, 64, &needed),
                 KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL);
    EXPECT_ERROR(kw_subdivide_lane_riesenfeld(poly, 6, 2, 0, 1, false, out, 64, &needed),
                 KW_STATUS_INVALID_DEGREE, NULL);
    {
        const double nanpoly[] = {0, 0, 1, NAN};
        EXPECT_ERROR(kw_subdivide_chaikin(nanpoly, 2, 2, 1, false, out, 64, &needed),
                     KW_STATUS_NON_FINITE, "3");
    }
    KWT_UNTOUCHED(out, 64);
    if (c != KWT_SENTINEL_HANDLE) KWT_FAIL("kw_lane_riesenfeld_limit wrote *out on failure");
    /* The mask form of Chaikin matches, and the limit curve exists. */
    {
        double a[64], b[64];
        EXPECT_OK(kw_subdivide_chaikin(poly, 6, 2, 2, true, a, 64, &needed));
        EXPECT_OK(kw_subdivide_mask(poly, 6, 2, chaikin_mask, 4, 2, true, b, 64, &needed));
        for (size_t i = 0; i < needed; i++)
            if (fabs(a[i] - b[i]) > 1e-14) KWT_FAIL("chaikin vs mask differ at %zu", i);
        EXPECT_OK(kw_lane_riesenfeld_limit(poly, 6, 2, 3, true, &c));
        kw_nurbs_curve_free(c);
    }
}

/* ---------------------------------------------------------------------------------------- */
/* Interpolation (kw_lagrange_*, kw_neville_*, kw_aitken_evaluate, kw_hermite_*,             */
/* kw_catmull_rom, kw_cubic_spline).                                                        */

/* Lagrange: pointers, empty and repeated parameters, NaN, short buffers; the valid call is a
 * partition of unity and the Bezier form has degree n - 1. */
static void rule_interp_lagrange(void) {
    const double params[] = {0, 0.5, 2, 3};
    const double rep[] = {0, 0.5, 2, 0.5};
    const double pts[] = {0, 0, 1, 1, 2, -1, 3, 0};
    const double ts[] = {0.25, 1.5};
    const double tnan[] = {0.25, NAN};
    double out[8];
    kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
    kwt_fill(out, 8);
    EXPECT_ERROR(kw_lagrange_basis(NULL, 4, ts, 2, out, 8), KW_STATUS_NULL_POINTER, "params");
    EXPECT_ERROR(kw_lagrange_basis(params, 4, NULL, 2, out, 8), KW_STATUS_NULL_POINTER, "ts");
    EXPECT_ERROR(kw_lagrange_basis(params, 4, ts, 2, NULL, 8), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_lagrange_basis(params, 0, ts, 2, out, 8), KW_STATUS_TOO_FEW_CONTROL_POINTS,
                 NULL);
    EXPECT_ERROR(kw_lagrange_basis(rep, 4, ts, 2, out, 8), KW_STATUS_REPEATED_PARAMETER,
                 "parameter 3 repeats the value 0.5");
    EXPECT_ERROR(kw_lagrange_basis(params, 4, tnan, 2, out, 8), KW_STATUS_NON_FINITE, "index 1");
    EXPECT_ERROR(kw_lagrange_basis(params, 4, ts, 2, out, 7), KW_STATUS_BUFFER_TOO_SMALL, "8");
    EXPECT_ERROR(kw_lagrange_basis(params, 4, ts, SIZE_MAX / 2, out, 8), KW_STATUS_SIZE_OVERFLOW,
                 NULL);
    EXPECT_ERROR(kw_lagrange_evaluate(params, NULL, 4, 2, ts, 2, out, 4), KW_STATUS_NULL_POINTER,
                 "points");
    EXPECT_ERROR(kw_lagrange_evaluate(params, pts, 4, 5, ts, 2, out, 8),
                 KW_STATUS_INVALID_DIMENSION, "5");
    EXPECT_ERROR(kw_lagrange_evaluate(rep, pts, 4, 2, ts, 2, out, 4), KW_STATUS_REPEATED_PARAMETER,
                 "parameter 3");
    EXPECT_ERROR(kw_lagrange_evaluate(params, pts, 4, 2, ts, 2, out, 3),
                 KW_STATUS_BUFFER_TOO_SMALL, "4");
    KWT_UNTOUCHED(out, 8);
    EXPECT_ERROR(kw_lagrange_to_bezier(params, pts, 4, 2, NULL), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_lagrange_to_bezier(rep, pts, 4, 2, &c), KW_STATUS_REPEATED_PARAMETER, NULL);
    EXPECT_ERROR(kw_lagrange_to_bezier(params, pts, 1, 2, &c), KW_STATUS_TOO_FEW_CONTROL_POINTS,
                 NULL);
    if (c != KWT_SENTINEL_HANDLE) KWT_FAIL("kw_lagrange_to_bezier wrote *out on failure");
    EXPECT_OK(kw_lagrange_basis(params, 4, ts, 2, out, 8));
    for (int k = 0; k < 2; k++) {
        double s = out[4 * k] + out[4 * k + 1] + out[4 * k + 2] + out[4 * k + 3];
        if (fabs(s - 1.0) > 1e-14) KWT_FAIL("basis at t=%g sums to %.17g", ts[k], s);
    }
    EXPECT_OK(kw_lagrange_to_bezier(params, pts, 4, 2, &c));
    {
        size_t deg = 0;
        EXPECT_OK(kw_nurbs_curve_degree(c, &deg));
        if (deg != 3) KWT_FAIL("Bezier form of 4 points has degree %zu", deg);
    }
    kw_nurbs_curve_free(c);
}

/* Neville and Aitken: pointers, counts, repeated parameters; the handle checks its arguments
 * and a failed push leaves the tableau as it was. */
static void rule_interp_neville(void) {
    const double params[] = {0, 1, 2};
    const double rep[] = {0, 1, 0};
    const double vals[] = {1, 2, 5}; /* 1 + t^2 */
    const double one = 7;
    const double nan_pt = NAN;
    double out[2];
    size_t len = KWT_SENTINEL_SIZE;
    kw_neville *nv = (kw_neville *)KWT_SENTINEL_HANDLE;
    kwt_fill(out, 2);
    EXPECT_ERROR(kw_neville_evaluate(NULL, vals, 3, 1, 0.5, out, 1), KW_STATUS_NULL_POINTER,
                 "params");
    EXPECT_ERROR(kw_aitken_evaluate(params, NULL, 3, 1, 0.5, out, 1), KW_STATUS_NULL_POINTER,
                 "points");
    EXPECT_ERROR(kw_neville_evaluate(params, vals, 3, 1, 0.5, NULL, 1), KW_STATUS_NULL_POINTER,
                 "out");
    EXPECT_ERROR(kw_neville_evaluate(rep, vals, 3, 1, 0.5, out, 1), KW_STATUS_REPEATED_PARAMETER,
                 "parameter 2 repeats the value 0.0");
    EXPECT_ERROR(kw_aitken_evaluate(rep, vals, 3, 1, 0.5, out, 1), KW_STATUS_REPEATED_PARAMETER,
                 "parameter 2");
    EXPECT_ERROR(kw_neville_evaluate(params, vals, 0, 1, 0.5, out, 1),
                 KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL);
    EXPECT_ERROR(kw_aitken_evaluate(params, vals, 3, 1, NAN, out, 1), KW_STATUS_NON_FINITE, NULL);
    EXPECT_ERROR(kw_aitken_evaluate(params, vals, 3, 1, 0.5, out, 0), KW_STATUS_BUFFER_TOO_SMALL,
                 NULL);
    EXPECT_ERROR(kw_neville_evaluate(params, vals, 3, 0, 0.5, out, 1), KW_STATUS_INVALID_DIMENSION,
                 NULL);
    KWT_UNTOUCHED(out, 2);
    EXPECT_ERROR(kw_neville_new(0.5, 0, &nv), KW_STATUS_INVALID_DIMENSION, "0");
    EXPECT_ERROR(kw_neville_new(INFINITY, 1, &nv), KW_STATUS_NON_FINITE, NULL);
    EXPECT_ERROR(kw_neville_new(0.5, 1, NULL), KW_STATUS_NULL_POINTER, "out");
    if (nv != (kw_neville *)KWT_SENTINEL_HANDLE) KWT_FAIL("kw_neville_new wrote *out on failure");
    EXPECT_ERROR(kw_neville_push(NULL, 0, &one, out, 1), KW_STATUS_NULL_POINTER, "neville");
    EXPECT_ERROR(kw_neville_len(NULL, &len), KW_STATUS_NULL_POINTER, "neville");
    EXPECT_SIZE_UNTOUCHED(len);
    kw_neville_free(NULL);
    nv = NULL;
    EXPECT_OK(kw_neville_new(0.5, 1, &nv));
    EXPECT_OK(kw_neville_push(nv, 0, &vals[0], out, 1));
    EXPECT_ERROR(kw_neville_push(nv, 0, &one, out, 1), KW_STATUS_REPEATED_PARAMETER,
                 "parameter 1 repeats");
    EXPECT_ERROR(kw_neville_push(nv, 1, NULL, out, 1), KW_STATUS_NULL_POINTER, "point");
    EXPECT_ERROR(kw_neville_push(nv, 1, &nan_pt, out, 1), KW_STATUS_NON_FINITE, NULL);
    EXPECT_ERROR(kw_neville_push(nv, 1, &vals[1], out, 0), KW_STATUS_BUFFER_TOO_SMALL, NULL);
    EXPECT_ERROR(kw_neville_len(nv, NULL), KW_STATUS_NULL_POINTER, "count");
    EXPECT_OK(kw_neville_len(nv, &len));
    if (len != 1) KWT_FAIL("failed pushes changed the tableau: %zu points", len);
    EXPECT_OK(kw_neville_push(nv, 1, &vals[1], out, 1));
    EXPECT_OK(kw_neville_push(nv, 2, &vals[2], out, 1));
    if (fabs(out[0] - 1.25) > 1e-15) KWT_FAIL("neville push value %.17g, want 1.25", out[0]);
    kw_neville_free(nv);
    EXPECT_OK(kw_aitken_evaluate(params, vals, 3, 1, 0.5, out, 1));
    if (fabs(out[0] - 1.25) > 1e-15) KWT_FAIL("aitken value %.17g, want 1.25", out[0]);
}

/* Hermite: basis buffer and parameter, spline pointers, counts, parameter order. */
static void rule_interp_hermite(void) {
    const double pts[] = {0, 1, 4};
    const double tan[] = {0, 2, 4};
    const double params[] = {0, 1, 2};
    const double rep[] = {0, 1, 1};
    const double dec[] = {0, 2, 1};
    double b[4];
    kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
    kwt_fill(b, 4);
    EXPECT_ERROR(kw_hermite_basis(0.5, 0, b, 3), KW_STATUS_BUFFER_TOO_SMALL, "4");
    EXPECT_ERROR(kw_hermite_basis(0.5, 0, NULL, 4), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_hermite_basis(NAN, 0, b, 4), KW_STATUS_NON_FINITE, NULL);
    KWT_UNTOUCHED(b, 4);
    EXPECT_ERROR(kw_hermite_spline(NULL, tan, 3, 1, params, 3, &c), KW_STATUS_NULL_POINTER,
                 "points");
    EXPECT_ERROR(kw_hermite_spline(pts, NULL, 3, 1, params, 3, &c), KW_STATUS_NULL_POINTER,
                 "tangents");
    EXPECT_ERROR(kw_hermite_spline(pts, tan, 3, 1, NULL, 3, &c), KW_STATUS_NULL_POINTER,
                 "params");
    EXPECT_ERROR(kw_hermite_spline(pts, tan, 3, 1, params, 3, NULL), KW_STATUS_NULL_POINTER,
                 "out");
    EXPECT_ERROR(kw_hermite_spline(pts, tan, 3, 1, params, 2, &c), KW_STATUS_COUNT_MISMATCH,
                 NULL);
    EXPECT_ERROR(kw_hermite_spline(pts, tan, 3, 1, rep, 3, &c), KW_STATUS_REPEATED_PARAMETER,
                 "parameter 2");
    EXPECT_ERROR(kw_hermite_spline(pts, tan, 3, 1, dec, 3, &c), KW_STATUS_KNOTS_DECREASING,
                 "index 2");
    EXPECT_ERROR(kw_hermite_spline(pts, tan, 1, 1, NULL, 0, &c), KW_STATUS_TOO_FEW_CONTROL_POINTS,
                 NULL);
    EXPECT_ERROR(kw_hermite_spline(pts, tan, 3, 5, NULL, 0, &c), KW_STATUS_INVALID_DIMENSION,
                 NULL);
    if (c != KWT_SENTINEL_HANDLE) KWT_FAIL("kw_hermite_spline wrote *out on failure");
    EXPECT_OK(kw_hermite_basis(0.5, 0, b, 4));
    if (b[0] != 0.5 || b[2] != 0.5 || b[1] != 0.125 || b[3] != -0.125)
        KWT_FAIL("hermite basis at 1/2: %g %g %g %g", b[0], b[1], b[2], b[3]);
    EXPECT_OK(kw_hermite_spline(pts, tan, 3, 1, NULL, 0, &c)); /* t^2 on 0, 1, 2 */
    {
        double v;
        EXPECT_OK(kw_nurbs_curve_evaluate(c, 1.5, &v, 1));
        if (fabs(v - 2.25) > 1e-14) KWT_FAIL("hermite t^2 at 1.5 gives %.17g", v);
    }
    kw_nurbs_curve_free(c);
}

/* Catmull-Rom: option values, tension, coincident points (closing pair too), short input. */
static void rule_interp_catmull_rom(void) {
    const double pts[] = {0, 0, 1, 2, 3, 2.5, 4, 0};
    const double dup[] = {0, 0, 1, 1, 1, 1, 2, 0};
    const double back[] = {0, 0, 1, 1, 2, 0, 0, 0};
    kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
    EXPECT_ERROR(kw_catmull_rom(NULL, 4, 2, 0.5, KW_PARAM_CENTRIPETAL, false, &c),
                 KW_STATUS_NULL_POINTER, "points");
    EXPECT_ERROR(kw_catmull_rom(pts, 4, 2, 0.5, KW_PARAM_CENTRIPETAL, false, NULL),
                 KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_catmull_rom(pts, 4, 2, 0.5, 3, false, &c), KW_STATUS_INVALID_ARGUMENT, "3");
    EXPECT_ERROR(kw_catmull_rom(pts, 4, 2, -0.5, KW_PARAM_UNIFORM, false, &c),
                 KW_STATUS_INVALID_ARGUMENT, "tension");
    EXPECT_ERROR(kw_catmull_rom(pts, 4, 2, NAN, KW_PARAM_UNIFORM, false, &c),
                 KW_STATUS_INVALID_ARGUMENT, "tension");
    EXPECT_ERROR(kw_catmull_rom(dup, 4, 2, 0.5, KW_PARAM_CENTRIPETAL, false, &c),
                 KW_STATUS_COINCIDENT_POINTS, "1 and 2");
    EXPECT_ERROR(kw_catmull_rom(back, 4, 2, 0.5, KW_PARAM_CHORD_LENGTH, true, &c),
                 KW_STATUS_COINCIDENT_POINTS, "3 and 0");
    EXPECT_ERROR(kw_catmull_rom(pts, 2, 2, 0.5, KW_PARAM_UNIFORM, true, &c),
                 KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL);
    EXPECT_ERROR(kw_catmull_rom(pts, 1, 2, 0.5, KW_PARAM_UNIFORM, false, &c),
                 KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL);
    EXPECT_ERROR(kw_catmull_rom(pts, SIZE_MAX / 2, 2, 0.5, KW_PARAM_UNIFORM, false, &c),
                 KW_STATUS_SIZE_OVERFLOW, NULL);
    if (c != KWT_SENTINEL_HANDLE) KWT_FAIL("kw_catmull_rom wrote *out on failure");
    EXPECT_OK(kw_catmull_rom(dup, 4, 2, 0.5, KW_PARAM_UNIFORM, false, &c));
    kw_nurbs_curve_free(c);
    EXPECT_OK(kw_catmull_rom(pts, 4, 2, 0.5, KW_PARAM_UNIFORM, false, &c));
    for (int k = 0; k < 4; k++) {
        double p[2];
        EXPECT_OK(kw_nurbs_curve_evaluate(c, k / 3.0, p, 2));
        if (fabs(p[0] - pts[2 * k]) > 1e-14 || fabs(p[1] - pts[2 * k + 1]) > 1e-14)
            KWT_FAIL("catmull-rom misses point %d", k);
    }
    kw_nurbs_curve_free(c);
}

/* Cubic splines: end condition constants, tangents against the end condition, abscissae
 * order, periodic mismatch, too few points, non-finite values. */
static void rule_interp_cubic_spline(void) {
    const double x[] = {0, 1, 2.5, 3, 4};
    const double rep[] = {0, 1, 1, 3, 4};
    const double dec[] = {0, 1, 0.5, 3, 4};
    const double y[] = {0, 1, 0, 2, 0};
    const double ynan[] = {0, 1, NAN, 2, 0};
    const double yp[] = {0, 1, 0, 2, 1};
    const double t0 = 1, t1 = -1;
    kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
    EXPECT_ERROR(kw_cubic_spline(NULL, y, 5, 1, KW_SPLINE_END_NATURAL, NULL, NULL, &c),
                 KW_STATUS_NULL_POINTER, "x");
    EXPECT_ERROR(kw_cubic_spline(x, NULL, 5, 1, KW_SPLINE_END_NATURAL, NULL, NULL, &c),
                 KW_STATUS_NULL_POINTER, "points");
    EXPECT_ERROR(kw_cubic_spline(x, y, 5, 1, KW_SPLINE_END_NATURAL, NULL, NULL, NULL),
                 KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_cubic_spline(x, y, 5, 1, 4, NULL, NULL, &c), KW_STATUS_INVALID_ARGUMENT, "4");
    EXPECT_ERROR(kw_cubic_spline(x, y, 5, 1, KW_SPLINE_END_CLAMPED, &t0, NULL, &c),
                 KW_STATUS_NULL_POINTER, "end_tangent");
    EXPECT_ERROR(kw_cubic_spline(x, y, 5, 1, KW_SPLINE_END_CLAMPED, NULL, &t1, &c),
                 KW_STATUS_NULL_POINTER, "start_tangent");
    EXPECT_ERROR(kw_cubic_spline(x, y, 5, 1, KW_SPLINE_END_NATURAL, &t0, &t1, &c),
                 KW_STATUS_INVALID_ARGUMENT, "CLAMPED");
    EXPECT_ERROR(kw_cubic_spline(rep, y, 5, 1, KW_SPLINE_END_NATURAL, NULL, NULL, &c),
                 KW_STATUS_REPEATED_PARAMETER, "parameter 2");
    EXPECT_ERROR(kw_cubic_spline(dec, y, 5, 1, KW_SPLINE_END_NATURAL, NULL, NULL, &c),
                 KW_STATUS_KNOTS_DECREASING, "index 2");
    EXPECT_ERROR(kw_cubic_spline(x, yp, 5, 1, KW_SPLINE_END_PERIODIC, NULL, NULL, &c),
                 KW_STATUS_INVALID_ARGUMENT, "periodic");
    EXPECT_ERROR(kw_cubic_spline(x, y, 3, 1, KW_SPLINE_END_NOT_A_KNOT, NULL, NULL, &c),
                 KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL);
    EXPECT_ERROR(kw_cubic_spline(x, y, 1, 1, KW_SPLINE_END_NATURAL, NULL, NULL, &c),
                 KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL);
    EXPECT_ERROR(kw_cubic_spline(x, ynan, 5, 1, KW_SPLINE_END_NATURAL, NULL, NULL, &c),
                 KW_STATUS_NON_FINITE, "index 2");
    EXPECT_ERROR(kw_cubic_spline(x, y, 5, 0, KW_SPLINE_END_NATURAL, NULL, NULL, &c),
                 KW_STATUS_INVALID_DIMENSION, NULL);
    if (c != KWT_SENTINEL_HANDLE) KWT_FAIL("kw_cubic_spline wrote *out on failure");
    EXPECT_OK(kw_cubic_spline(x, y, 5, 1, KW_SPLINE_END_PERIODIC, NULL, NULL, &c));
    kw_nurbs_curve_free(c);
    EXPECT_OK(kw_cubic_spline(x, y, 5, 1, KW_SPLINE_END_CLAMPED, &t0, &t1, &c));
    {
        double d[2];
        EXPECT_OK(kw_nurbs_curve_derivatives(c, 0.0, 1, d, 2));
        if (fabs(d[1] - 1.0) > 1e-13) KWT_FAIL("clamped start slope %.17g, want 1", d[1]);
        for (int k = 0; k < 5; k++) {
            double v;
            EXPECT_OK(kw_nurbs_curve_evaluate(c, x[k], &v, 1));
            if (fabs(v - y[k]) > 1e-14) KWT_FAIL("cubic spline misses point %d", k);
        }
    }
    kw_nurbs_curve_free(c);
}

/* ---------------------------------------------------------------------------------------- */
/* Subdivision analysis (kw_subdivision_mask_*) and midpoint refinement.                     */

/* Mask analysis: NULL pointers, bad masks, the two-call convention, nothing written on
 * failure; a valid mask (the cubic B-spline) gives its known results. */
static void rule_mask_analysis(void) {
    const double cubic[] = {0.125, 0.5, 0.75, 0.5, 0.125};
    const double zeros[] = {0, 0, 0};
    const double nanmask[] = {0.5, NAN, 0.5};
    const double divergent[] = {-1, 0, 1.5, 1, 1.5, 0, -1}; /* 4-point, w = 1 */
    double big[65];
    double out[16];
    size_t needed = KWT_SENTINEL_SIZE;
    kw_mask_analysis info, sentinel;
    memset(&sentinel, 0xA5, sizeof sentinel);
    info = sentinel;
    for (size_t i = 0; i < 65; i++) big[i] = i % 2 ? 1.0 / 32 : 1.0 / 33;
    kwt_fill(out, 16);
    EXPECT_ERROR(kw_subdivision_mask_analyze(NULL, 5, &info), KW_STATUS_NULL_POINTER, "mask");
    EXPECT_ERROR(kw_subdivision_mask_analyze(cubic, 5, NULL), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_subdivision_mask_analyze(cubic, 0, &info), KW_STATUS_INVALID_ARGUMENT,
                 "length");
    EXPECT_ERROR(kw_subdivision_mask_analyze(big, 65, &info), KW_STATUS_INVALID_ARGUMENT, "64");
    EXPECT_ERROR(kw_subdivision_mask_analyze(zeros, 3, &info), KW_STATUS_INVALID_ARGUMENT,
                 "zero");
    EXPECT_ERROR(kw_subdivision_mask_analyze(nanmask, 3, &info), KW_STATUS_INVALID_ARGUMENT,
                 "finite");
    if (memcmp(&info, &sentinel, sizeof info) != 0) KWT_FAIL("analyze wrote *out on failure");
    EXPECT_ERROR(kw_subdivision_mask_eigenvalues(NULL, 5, out, 16, &needed),
                 KW_STATUS_NULL_POINTER, "mask");
    EXPECT_ERROR(kw_subdivision_mask_eigenvalues(cubic, 5, out, 16, NULL),
                 KW_STATUS_NULL_POINTER, "needed");
    EXPECT_ERROR(kw_subdivision_mask_limit_mask(cubic, 5, NULL, 16, &needed),
                 KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_subdivision_mask_tangent_mask(nanmask, 3, out, 16, &needed),
                 KW_STATUS_INVALID_ARGUMENT, "finite");
    EXPECT_ERROR(kw_subdivision_mask_neighbourhood(zeros, 3, out, 16, &needed),
                 KW_STATUS_INVALID_ARGUMENT, "zero");
    if (needed != KWT_SENTINEL_SIZE) KWT_FAIL("needed written on a failed analysis");
    /* Size query, one short, then the call: 3 eigenvalues as 6 doubles. */
    EXPECT_ERROR(kw_subdivision_mask_eigenvalues(cubic, 5, NULL, 0, &needed),
                 KW_STATUS_BUFFER_TOO_SMALL, "6");
    if (needed != 6) KWT_FAIL("eigenvalues needed %zu, want 6", needed);
    EXPECT_ERROR(kw_subdivision_mask_eigenvalues(cubic, 5, out, 5, &needed),
                 KW_STATUS_BUFFER_TOO_SMALL, "6");
    KWT_UNTOUCHED(out, 16);
    EXPECT_OK(kw_subdivision_mask_eigenvalues(cubic, 5, out, 16, &needed));
    for (int i = 0; i < 3; i++)
        if (fabs(out[2 * i] - ldexp(1.0, -i)) > 1e-12 || out[2 * i + 1] != 0)
            KWT_FAIL("cubic eigenvalue %d = %g%+gi, want 2^-%d", i, out[2 * i], out[2 * i + 1], i);
    EXPECT_OK(kw_subdivision_mask_analyze(cubic, 5, &info));
    if (info.neighbourhood_size != 3 || info.smoothness != 2 || info.necessary_smoothness != 2 ||
        !info.converges || !info.affine_invariant || !info.primal || !info.has_limit_mask ||
        !info.has_tangent_mask)
        KWT_FAIL("cubic B-spline analysis: N=%zu C^%d", info.neighbourhood_size, info.smoothness);
    EXPECT_OK(kw_subdivision_mask_limit_mask(cubic, 5, out, 16, &needed));
    if (needed != 3 || fabs(out[0] - 1.0 / 6) > 1e-14 || fabs(out[1] - 4.0 / 6) > 1e-14)
        KWT_FAIL("cubic limit mask (%g, %g, %g)", out[0], out[1], out[2]);
    /* A divergent mask is analyzed, with a negative verdict and no masks. */
    EXPECT_OK(kw_subdivision_mask_analyze(divergent, 7, &info));
    if (info.converges || info.smoothness != -1 || info.has_limit_mask)
        KWT_FAIL("4-point w = 1 reported convergent");
    needed = KWT_SENTINEL_SIZE;
    EXPECT_OK(kw_subdivision_mask_limit_mask(divergent, 7, NULL, 0, &needed));
    if (needed != 0) KWT_FAIL("divergent limit mask needed %zu, want 0", needed);
}

/* Midpoint refinement: NULL pointers, the level limit, the size limit, nothing written on
 * failure; one level gives the knots with all midpoints inserted. */
static void rule_refine_midpoints(void) {
    kw_nurbs_curve *c = make_nurbs();
    kw_nurbs_curve *r = KWT_SENTINEL_HANDLE;
    EXPECT_ERROR(kw_nurbs_curve_refine_midpoints(NULL, 1, &r), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_ERROR(kw_nurbs_curve_refine_midpoints(c, 1, NULL), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_nurbs_curve_refine_midpoints(c, 31, &r), KW_STATUS_TOO_MANY_LEVELS, "31");
    /* 5 + (2^30 - 1) * 3 control points exceed the 2^28 limit. */
    EXPECT_ERROR(kw_nurbs_curve_refine_midpoints(c, 30, &r), KW_STATUS_SIZE_OVERFLOW, NULL);
    if (r != KWT_SENTINEL_HANDLE) KWT_FAIL("refine_midpoints wrote *out on failure");
    EXPECT_OK(kw_nurbs_curve_refine_midpoints(c, 1, &r));
    {
        double k[16];
        const double want[] = {0, 0, 0, 0.15, 0.3, 0.45, 0.6, 0.8, 1, 1, 1};
        size_t needed = 0;
        EXPECT_OK(kw_nurbs_curve_knots(r, k, 16, &needed));
        if (needed != 11) KWT_FAIL("refined knot count %zu, want 11", needed);
        for (size_t i = 0; i < needed && i < 11; i++)
            if (fabs(k[i] - want[i]) > 1e-15) KWT_FAIL("refined knot %zu = %g", i, k[i]);
    }
    kw_nurbs_curve_free(r);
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
/* Curve operations, the curve list and the conic constructors.                              */
/* Every failing call leaves every out-pointer alone: *out, *left and *right, *removed and   */
/* *error, *list. A handle written anyway is reported and freed (so the leak checkers stay   */
/* quiet about it).                                                                          */

static void handle_untouched(const char *file, int line, const char *what, kw_nurbs_curve **h) {
    if (*h != KWT_SENTINEL_HANDLE) {
        kwt_fail(file, line, "%s written (%p) by a failing call", what, (void *)*h);
        if (*h != NULL) kw_nurbs_curve_free(*h);
        *h = KWT_SENTINEL_HANDLE;
    }
}
#define EXPECT_HANDLE_UNTOUCHED(h) handle_untouched(__FILE__, __LINE__, #h, &(h))

static void list_untouched(const char *file, int line, const char *what, kw_nurbs_curve_list **l) {
    if (*l != KWT_SENTINEL_LIST) {
        kwt_fail(file, line, "%s written (%p) by a failing call", what, (void *)*l);
        if (*l != NULL) kw_nurbs_curve_list_free(*l);
        *l = KWT_SENTINEL_LIST;
    }
}
#define EXPECT_LIST_UNTOUCHED(l) list_untouched(__FILE__, __LINE__, #l, &(l))

/* The message of the last EXPECT_OP_FAILS / EXPECT_REMOVE_FAILS / EXPECT_SPLIT_FAILS. */
static const char *op_msg = "";

/* `fn(args..., &out)` must fail with `want` (message containing `substr` unless NULL) and
 * leave *out alone. */
#define EXPECT_OP_FAILS(want, substr, fn, ...)                               \
    do {                                                                     \
        kw_nurbs_curve *out_ = KWT_SENTINEL_HANDLE;                          \
        op_msg = EXPECT_ERROR(fn(__VA_ARGS__, &out_), (want), (substr));     \
        EXPECT_HANDLE_UNTOUCHED(out_);                                       \
    } while (0)

/* `fn(args..., &out)` must succeed with a new handle, which is freed (the valid neighbour). */
#define EXPECT_OP_OK(fn, ...)                                                \
    do {                                                                     \
        kw_nurbs_curve *out_ = KWT_SENTINEL_HANDLE;                          \
        EXPECT_OK(fn(__VA_ARGS__, &out_));                                   \
        if (out_ == NULL || out_ == KWT_SENTINEL_HANDLE)                     \
            KWT_FAIL("%s succeeded without writing a handle", #fn);          \
        else                                                                 \
            kw_nurbs_curve_free(out_);                                       \
    } while (0)

#define EXPECT_REMOVE_FAILS(want, substr, c, u, times, tol)                                   \
    do {                                                                                      \
        kw_nurbs_curve *out_ = KWT_SENTINEL_HANDLE;                                           \
        size_t removed_ = KWT_SENTINEL_SIZE;                                                  \
        double error_ = KWT_SENTINEL_DOUBLE;                                                  \
        op_msg = EXPECT_ERROR(                                                                \
            kw_nurbs_curve_remove_knot((c), (u), (times), (tol), &out_, &removed_, &error_),  \
            (want), (substr));                                                                \
        EXPECT_HANDLE_UNTOUCHED(out_);                                                        \
        EXPECT_SIZE_UNTOUCHED(removed_);                                                      \
        KWT_UNTOUCHED(&error_, 1);                                                            \
    } while (0)

/* remove_knot that must succeed: all three outputs written, at most `times` removals. */
#define EXPECT_REMOVE_OK(c, u, times, tol)                                                    \
    do {                                                                                      \
        kw_nurbs_curve *out_ = KWT_SENTINEL_HANDLE;                                           \
        size_t removed_ = KWT_SENTINEL_SIZE;                                                  \
        double error_ = KWT_SENTINEL_DOUBLE;                                                  \
        EXPECT_OK(                                                                            \
            kw_nurbs_curve_remove_knot((c), (u), (times), (tol), &out_, &removed_, &error_)); \
        if (out_ == NULL || out_ == KWT_SENTINEL_HANDLE)                                      \
            KWT_FAIL("remove_knot succeeded without writing *out");                           \
        else                                                                                  \
            kw_nurbs_curve_free(out_);                                                        \
        if (removed_ > (size_t)(times))                                                       \
            KWT_FAIL("remove_knot: *removed = %zu for times = %zu", removed_, (size_t)(times)); \
        if (!(error_ >= 0.0 && error_ <= DBL_MAX))                                            \
            KWT_FAIL("remove_knot: *error = %g not written or not finite", error_);           \
    } while (0)

#define EXPECT_SPLIT_FAILS(want, substr, c, t)                                                \
    do {                                                                                      \
        kw_nurbs_curve *left_ = KWT_SENTINEL_HANDLE, *right_ = KWT_SENTINEL_HANDLE;           \
        op_msg = EXPECT_ERROR(kw_nurbs_curve_split((c), (t), &left_, &right_), (want),        \
                              (substr));                                                      \
        EXPECT_HANDLE_UNTOUCHED(left_);                                                       \
        EXPECT_HANDLE_UNTOUCHED(right_);                                                      \
    } while (0)

#define EXPECT_SPLIT_OK(c, t)                                                                 \
    do {                                                                                      \
        kw_nurbs_curve *left_ = KWT_SENTINEL_HANDLE, *right_ = KWT_SENTINEL_HANDLE;           \
        EXPECT_OK(kw_nurbs_curve_split((c), (t), &left_, &right_));                           \
        if (left_ == NULL || left_ == KWT_SENTINEL_HANDLE || right_ == NULL ||                \
            right_ == KWT_SENTINEL_HANDLE || left_ == right_) {                               \
            KWT_FAIL("split succeeded with left %p, right %p", (void *)left_, (void *)right_); \
        } else {                                                                              \
            kw_nurbs_curve_free(left_);                                                       \
            kw_nurbs_curve_free(right_);                                                      \
        }                                                                                     \
    } while (0)

/* Unclamped quadratic: knots 0..7, 5 points, domain [u2, u5] = [2, 5]. */
static kw_nurbs_curve *make_unclamped(void) {
    static const double k[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    kw_nurbs_curve *c = NULL;
    kw_status st = kw_nurbs_curve_new(DIM, DEG, k, 8, POINTS, NPTS, WEIGHTS, NPTS, &c);
    if (st != KW_STATUS_OK || c == NULL) {
        KWT_FAIL("fixture (unclamped) failed: %s: %s", kw_status_str(st), kwt_last_error());
        exit(1);
    }
    return c;
}

static kw_nurbs_curve_list *make_list(const kw_nurbs_curve *c) {
    kw_nurbs_curve_list *l = NULL;
    kw_status st = kw_nurbs_curve_to_bezier(c, &l);
    if (st != KW_STATUS_OK || l == NULL) {
        KWT_FAIL("fixture kw_nurbs_curve_to_bezier failed: %s: %s", kw_status_str(st),
                 kwt_last_error());
        exit(1);
    }
    return l;
}

static const kw_vec3 V_ZERO = {0, 0, 0}, V_X = {1, 0, 0}, V_Y = {0, 1, 0}, V_Z = {0, 0, 1};
static const kw_vec3 V_CENTER = {1, -2, 0.5};
#define TWO_PI 6.283185307179586
/* conic_arc: the quarter of the unit circle from (1, 0, 0) to (0, 1, 0) through 45 degrees;
 * the tangent lines meet at (1, 1, 0) */
static const kw_vec3 A_P0 = {1, 0, 0}, A_T0 = {0, 1, 0}, A_P2 = {0, 1, 0}, A_T2 = {-1, 0, 0};
static const kw_vec3 A_P = {0.70710678118654757, 0.70710678118654757, 0};

/* --- NULL pointers ------------------------------------------------------------------------ */

/* The operations with one curve in and one handle out: insert_knot, elevate_degree, segment,
 * clamp, unclamp, reverse, reparameterize. */
static void rule_null_unary_ops(void) {
    kw_nurbs_curve *c = make_nurbs(), *u = make_unclamped();
    printf(" kw_nurbs_curve_insert_knot\n");
    EXPECT_OP_FAILS(KW_STATUS_NULL_POINTER, "`curve`", kw_nurbs_curve_insert_knot, NULL, 0.5, 1);
    EXPECT_ERROR(kw_nurbs_curve_insert_knot(c, 0.5, 1, NULL), KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_OP_OK(kw_nurbs_curve_insert_knot, c, 0.5, 1);
    printf(" kw_nurbs_curve_elevate_degree\n");
    EXPECT_OP_FAILS(KW_STATUS_NULL_POINTER, "`curve`", kw_nurbs_curve_elevate_degree, NULL, 1);
    EXPECT_ERROR(kw_nurbs_curve_elevate_degree(c, 1, NULL), KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_OP_OK(kw_nurbs_curve_elevate_degree, c, 1);
    printf(" kw_nurbs_curve_segment\n");
    EXPECT_OP_FAILS(KW_STATUS_NULL_POINTER, "`curve`", kw_nurbs_curve_segment, NULL, 0.2, 0.7);
    EXPECT_ERROR(kw_nurbs_curve_segment(c, 0.2, 0.7, NULL), KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_OP_OK(kw_nurbs_curve_segment, c, 0.2, 0.7);
    printf(" kw_nurbs_curve_clamp\n");
    EXPECT_OP_FAILS(KW_STATUS_NULL_POINTER, "`curve`", kw_nurbs_curve_clamp, NULL);
    EXPECT_ERROR(kw_nurbs_curve_clamp(u, NULL), KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_OP_OK(kw_nurbs_curve_clamp, u);
    printf(" kw_nurbs_curve_unclamp\n");
    EXPECT_OP_FAILS(KW_STATUS_NULL_POINTER, "`curve`", kw_nurbs_curve_unclamp, NULL);
    EXPECT_ERROR(kw_nurbs_curve_unclamp(c, NULL), KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_OP_OK(kw_nurbs_curve_unclamp, c);
    printf(" kw_nurbs_curve_reverse\n");
    EXPECT_OP_FAILS(KW_STATUS_NULL_POINTER, "`curve`", kw_nurbs_curve_reverse, NULL);
    EXPECT_ERROR(kw_nurbs_curve_reverse(c, NULL), KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_OP_OK(kw_nurbs_curve_reverse, c);
    printf(" kw_nurbs_curve_reparameterize\n");
    EXPECT_OP_FAILS(KW_STATUS_NULL_POINTER, "`curve`", kw_nurbs_curve_reparameterize, NULL, 2.0,
                    5.0);
    EXPECT_ERROR(kw_nurbs_curve_reparameterize(c, 2.0, 5.0, NULL), KW_STATUS_NULL_POINTER,
                 "`out`");
    EXPECT_OP_OK(kw_nurbs_curve_reparameterize, c, 2.0, 5.0);
    kw_nurbs_curve_free(c);
    kw_nurbs_curve_free(u);
}

/* kw_nurbs_curve_refine and kw_nurbs_curve_refine_oslo: same inputs, results and errors. */
typedef kw_status (*refine_fn)(const kw_nurbs_curve *, const double *, size_t, kw_nurbs_curve **);
static const char *volatile current_refiner = "";
static void for_each_refiner(void (*check)(refine_fn)) {
    static const struct {
        const char *name;
        refine_fn fn;
    } refiners[2] = {{"kw_nurbs_curve_refine", kw_nurbs_curve_refine},
                     {"kw_nurbs_curve_refine_oslo", kw_nurbs_curve_refine_oslo}};
    size_t i;
    for (i = 0; i < 2; i++) {
        current_refiner = refiners[i].name;
        printf(" %s\n", refiners[i].name);
        fflush(stdout); /* rule size_limit_refine may end in the SIGSEGV handler */
        check(refiners[i].fn);
    }
}

static void check_null_refine(refine_fn refine) {
    kw_nurbs_curve *c = make_nurbs();
    const double k[2] = {0.2, 0.7};
    EXPECT_OP_FAILS(KW_STATUS_NULL_POINTER, "`curve`", refine, NULL, k, 2);
    EXPECT_OP_FAILS(KW_STATUS_NULL_POINTER, "`knots`", refine, c, NULL, 2);
    EXPECT_ERROR(refine(c, k, 2, NULL), KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_OP_OK(refine, c, k, 2);
    kw_nurbs_curve_free(c);
}
static void rule_null_refine(void) { for_each_refiner(check_null_refine); }

/* A removal whose solution needs a weight <= 0 is refused at any tolerance: the fixture's
 * quadratic, knot 0.3, needs weight (0.5 - 0.5 * 1) / 0.5 = 0 for the new first point. */
static void rule_remove_knot_needs_positive_weight(void) {
    kw_nurbs_curve *c = make_nurbs();
    kw_nurbs_curve *out = KWT_SENTINEL_HANDLE;
    size_t removed = KWT_SENTINEL_SIZE;
    double error = KWT_SENTINEL_DOUBLE;
    EXPECT_OK(kw_nurbs_curve_remove_knot(c, 0.3, 1, 1e100, &out, &removed, &error));
    KWT_CHECK(removed == 0);
    KWT_CHECK(error == 0.0);
    if (out != KWT_SENTINEL_HANDLE && out != NULL) {
        size_t n = 0;
        EXPECT_OK(kw_nurbs_curve_control_point_count(out, &n));
        KWT_CHECK(n == NPTS);
        kw_nurbs_curve_free(out);
    }
    kw_nurbs_curve_free(c);
}

static void rule_null_remove_knot(void) {
    /* Polynomial: with the fixture's weights the removal of 0.3 would need a zero weight,
     * which knotwork refuses at any tolerance (see rule remove_knot_needs_positive_weight). */
    kw_nurbs_curve *c = make_bspline();
    kw_nurbs_curve *out = KWT_SENTINEL_HANDLE;
    size_t removed = KWT_SENTINEL_SIZE;
    double error = KWT_SENTINEL_DOUBLE;
    EXPECT_ERROR(kw_nurbs_curve_remove_knot(NULL, 0.3, 1, 100.0, &out, &removed, &error),
                 KW_STATUS_NULL_POINTER, "`curve`");
    EXPECT_HANDLE_UNTOUCHED(out);
    EXPECT_SIZE_UNTOUCHED(removed);
    KWT_UNTOUCHED(&error, 1);
    EXPECT_ERROR(kw_nurbs_curve_remove_knot(c, 0.3, 1, 100.0, NULL, &removed, &error),
                 KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_SIZE_UNTOUCHED(removed);
    KWT_UNTOUCHED(&error, 1);
    EXPECT_ERROR(kw_nurbs_curve_remove_knot(c, 0.3, 1, 100.0, &out, NULL, &error),
                 KW_STATUS_NULL_POINTER, "`removed`");
    EXPECT_HANDLE_UNTOUCHED(out);
    KWT_UNTOUCHED(&error, 1);
    EXPECT_ERROR(kw_nurbs_curve_remove_knot(c, 0.3, 1, 100.0, &out, &removed, NULL),
                 KW_STATUS_NULL_POINTER, "`error`");
    EXPECT_HANDLE_UNTOUCHED(out);
    EXPECT_SIZE_UNTOUCHED(removed);
    /* the valid neighbour: a generous tolerance removes the simple knot 0.3 once */
    EXPECT_OK(kw_nurbs_curve_remove_knot(c, 0.3, 1, 100.0, &out, &removed, &error));
    KWT_CHECK(out != NULL && out != KWT_SENTINEL_HANDLE);
    KWT_CHECK(removed == 1);
    KWT_CHECK(error >= 0.0 && error <= 100.0);
    if (out != KWT_SENTINEL_HANDLE) kw_nurbs_curve_free(out);
    kw_nurbs_curve_free(c);
}

static void rule_null_split(void) {
    kw_nurbs_curve *c = make_nurbs();
    kw_nurbs_curve *left = KWT_SENTINEL_HANDLE, *right = KWT_SENTINEL_HANDLE;
    EXPECT_SPLIT_FAILS(KW_STATUS_NULL_POINTER, "`curve`", NULL, 0.5);
    EXPECT_ERROR(kw_nurbs_curve_split(c, 0.5, NULL, &right), KW_STATUS_NULL_POINTER, "`left`");
    EXPECT_HANDLE_UNTOUCHED(right); /* both or neither */
    EXPECT_ERROR(kw_nurbs_curve_split(c, 0.5, &left, NULL), KW_STATUS_NULL_POINTER, "`right`");
    EXPECT_HANDLE_UNTOUCHED(left);
    EXPECT_ERROR(kw_nurbs_curve_split(c, 0.5, NULL, NULL), KW_STATUS_NULL_POINTER, NULL);
    EXPECT_SPLIT_OK(c, 0.5);
    kw_nurbs_curve_free(c);
}

static void rule_null_to_bezier(void) {
    kw_nurbs_curve *c = make_nurbs();
    kw_nurbs_curve_list *l = KWT_SENTINEL_LIST;
    EXPECT_ERROR(kw_nurbs_curve_to_bezier(NULL, &l), KW_STATUS_NULL_POINTER, "`curve`");
    EXPECT_LIST_UNTOUCHED(l);
    EXPECT_ERROR(kw_nurbs_curve_to_bezier(c, NULL), KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_OK(kw_nurbs_curve_to_bezier(c, &l));
    KWT_CHECK(l != NULL && l != KWT_SENTINEL_LIST);
    if (l != KWT_SENTINEL_LIST) kw_nurbs_curve_list_free(l);
    kw_nurbs_curve_free(c);
}

static void rule_null_list(void) {
    kw_nurbs_curve *c = make_nurbs();
    kw_nurbs_curve_list *l = make_list(c);
    kw_nurbs_curve *h = KWT_SENTINEL_HANDLE;
    size_t n = KWT_SENTINEL_SIZE;
    EXPECT_ERROR(kw_nurbs_curve_list_len(NULL, &n), KW_STATUS_NULL_POINTER, "`list`");
    EXPECT_SIZE_UNTOUCHED(n);
    EXPECT_ERROR(kw_nurbs_curve_list_len(l, NULL), KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_ERROR(kw_nurbs_curve_list_get(NULL, 0, &h), KW_STATUS_NULL_POINTER, "`list`");
    EXPECT_HANDLE_UNTOUCHED(h);
    EXPECT_ERROR(kw_nurbs_curve_list_get(l, 0, NULL), KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_OK(kw_nurbs_curve_list_len(l, &n));
    KWT_CHECK(n == 3);
    EXPECT_OP_OK(kw_nurbs_curve_list_get, l, 0);
    kw_nurbs_curve_list_free(l);
    kw_nurbs_curve_free(c);
}

static void rule_null_list_free(void) {
    char before[512];
    prime();
    snprintf(before, sizeof before, "%s", kwt_last_error());
    kw_nurbs_curve_list_free(NULL); /* no-op: must not crash nor record an error */
    checks++;
    if (strcmp(before, kwt_last_error()) != 0)
        KWT_FAIL("kw_nurbs_curve_list_free(NULL) changed the last error to \"%s\"",
                 kwt_last_error());
}

static void rule_null_conics(void) {
    EXPECT_ERROR(kw_nurbs_curve_circle(V_CENTER, V_Z, 2.0, NULL), KW_STATUS_NULL_POINTER,
                 "`out`");
    EXPECT_OP_OK(kw_nurbs_curve_circle, V_CENTER, V_Z, 2.0);
    EXPECT_ERROR(kw_nurbs_curve_ellipse_arc(V_CENTER, V_X, V_Y, 2.0, 1.0, 0.0, 1.0, NULL),
                 KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_OP_OK(kw_nurbs_curve_ellipse_arc, V_CENTER, V_X, V_Y, 2.0, 1.0, 0.0, 1.0);
    EXPECT_ERROR(kw_nurbs_curve_conic_arc(A_P0, A_T0, A_P2, A_T2, A_P, NULL),
                 KW_STATUS_NULL_POINTER, "`out`");
    EXPECT_OP_OK(kw_nurbs_curve_conic_arc, A_P0, A_T0, A_P2, A_T2, A_P);
}

/* --- the list handle -------------------------------------------------------------------- */

static void rule_list_index_out_of_range(void) {
    kw_nurbs_curve *c = make_nurbs();
    kw_nurbs_curve_list *l = make_list(c);
    const size_t bad[4] = {3, 4, 1000, SIZE_MAX};
    size_t i, n = KWT_SENTINEL_SIZE;
    EXPECT_OK(kw_nurbs_curve_list_len(l, &n));
    if (n != 3) KWT_FAIL("to_bezier of knots 0 0 0 .3 .6 1 1 1 gave %zu segments, expected 3", n);
    for (i = 0; i < 4; i++) {
        EXPECT_OP_FAILS(KW_STATUS_INDEX_OUT_OF_RANGE, NULL, kw_nurbs_curve_list_get, l, bad[i]);
        if (!kwt_has_number(op_msg, bad[i]) || !kwt_has_number(op_msg, 3))
            KWT_FAIL("message \"%s\" should give the index %zu and the length 3", op_msg, bad[i]);
    }
    n = KWT_SENTINEL_SIZE;
    EXPECT_OK(kw_nurbs_curve_list_len(l, &n)); /* the list is unchanged */
    KWT_CHECK(n == 3);
    EXPECT_OP_OK(kw_nurbs_curve_list_get, l, 2); /* the last valid index */
    kw_nurbs_curve_list_free(l);
    kw_nurbs_curve_free(c);
}

/* Handles from _get are independent of the list (and of the curve it came from): they stay
 * valid after both are freed; each _get is a new handle to free (ASan/valgrind check the
 * ownership). */
static void rule_list_get_outlives_list(void) {
    kw_nurbs_curve *c = make_nurbs();
    kw_nurbs_curve_list *l = make_list(c);
    kw_nurbs_curve *h[3] = {NULL, NULL, NULL}, *again = NULL;
    double before[3][DIM], after[3][DIM], a[3], b[3];
    size_t i;
    kw_nurbs_curve_free(c); /* the list does not depend on the curve either */
    for (i = 0; i < 3; i++) {
        EXPECT_OK(kw_nurbs_curve_list_get(l, i, &h[i]));
        if (h[i] == NULL) {
            KWT_FAIL("list_get(%zu) gave NULL", i);
            return;
        }
        EXPECT_OK(kw_nurbs_curve_domain(h[i], &a[i], &b[i]));
        EXPECT_OK(kw_nurbs_curve_evaluate(h[i], 0.5 * (a[i] + b[i]), before[i], DIM));
    }
    EXPECT_OK(kw_nurbs_curve_list_get(l, 1, &again));
    if (again == h[1]) KWT_FAIL("two list_get calls returned the same handle");
    kw_nurbs_curve_list_free(l);
    for (i = 0; i < 3; i++) {
        double s = 0, e = 0;
        EXPECT_OK(kw_nurbs_curve_domain(h[i], &s, &e));
        KWT_CHECK(s == a[i] && e == b[i]);
        EXPECT_OK(kw_nurbs_curve_evaluate(h[i], 0.5 * (a[i] + b[i]), after[i], DIM));
        if (memcmp(before[i], after[i], sizeof before[i]) != 0)
            KWT_FAIL("segment %zu evaluates differently after the list was freed", i);
    }
    KWT_CHECK(a[0] == 0.0 && b[0] == 0.3 && a[1] == 0.3 && b[1] == 0.6 && a[2] == 0.6 &&
              b[2] == 1.0);
    kw_nurbs_curve_free(again);
    for (i = 0; i < 3; i++) kw_nurbs_curve_free(h[i]);
}

/* --- insert_knot / refine ---------------------------------------------------------------- */

static void rule_insert_knot_out_of_domain(void) {
    kw_nurbs_curve *c = make_nurbs(), *u = make_unclamped();
    double bad[8];
    size_t nbad = bad_params(bad), i;
    for (i = 0; i < nbad; i++)
        EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, isnan(bad[i]) ? "NaN" : NULL,
                        kw_nurbs_curve_insert_knot, c, bad[i], 1);
    EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, "1.5", kw_nurbs_curve_insert_knot, c, 1.5,
                    1);
    /* unclamped, domain [2, 5]: inside the knot range is not inside the domain */
    EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, kw_nurbs_curve_insert_knot, u, 1.0, 1);
    EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, kw_nurbs_curve_insert_knot, u, 6.0, 1);
    EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, kw_nurbs_curve_insert_knot, u,
                    nextafter(2.0, 0.0), 1);
    EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, kw_nurbs_curve_insert_knot, u,
                    nextafter(5.0, 6.0), 1);
    EXPECT_OP_OK(kw_nurbs_curve_insert_knot, c, nextafter(0.0, 1.0), 1);
    EXPECT_OP_OK(kw_nurbs_curve_insert_knot, c, nextafter(1.0, 0.0), 2);
    EXPECT_OP_OK(kw_nurbs_curve_insert_knot, u, 2.0, 1);
    EXPECT_OP_OK(kw_nurbs_curve_insert_knot, u, 5.0, 1);
    kw_nurbs_curve_free(c);
    kw_nurbs_curve_free(u);
}

static void rule_insert_knot_multiplicity(void) {
    kw_nurbs_curve *c = make_nurbs(), *u = make_unclamped();
    /* degree 2: an interior knot at most twice */
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 3", kw_nurbs_curve_insert_knot, c,
                    0.5, 3);
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 3", kw_nurbs_curve_insert_knot, c,
                    0.3, 2); /* already once */
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, NULL, kw_nurbs_curve_insert_knot, c, 0.5,
                    (size_t)1 << 40);
    if (!kwt_has_number(op_msg, ((size_t)1 << 40)))
        KWT_FAIL("message \"%s\" should give the resulting multiplicity 1099511627776", op_msg);
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 3", kw_nurbs_curve_insert_knot, u,
                    5.0, 2); /* the domain end of an unclamped curve is an interior knot */
    /* the clamped ends at most degree + 1 = 3 times: already full */
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 4", kw_nurbs_curve_insert_knot, c,
                    0.0, 1);
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 4", kw_nurbs_curve_insert_knot, c,
                    1.0, 1);
    EXPECT_OP_OK(kw_nurbs_curve_insert_knot, c, 0.5, 2);
    EXPECT_OP_OK(kw_nurbs_curve_insert_knot, c, 0.3, 1);
    EXPECT_OP_OK(kw_nurbs_curve_insert_knot, c, 0.0, 0); /* zero insertions: a copy */
    EXPECT_OP_OK(kw_nurbs_curve_insert_knot, u, 5.0, 1);
    kw_nurbs_curve_free(c);
    kw_nurbs_curve_free(u);
}

/* `times` so large that existing multiplicity + times wraps around size_t: still a
 * multiplicity error, not a panic or a silently wrong result. */
static void rule_insert_knot_times_huge(void) {
    kw_nurbs_curve *c = make_nurbs();
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, NULL, kw_nurbs_curve_insert_knot, c, 0.5,
                    SIZE_MAX); /* new knot */
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, NULL, kw_nurbs_curve_insert_knot, c, 0.3,
                    SIZE_MAX); /* multiplicity 1: 1 + SIZE_MAX wraps to 0 */
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, NULL, kw_nurbs_curve_insert_knot, c, 0.0,
                    SIZE_MAX - 2); /* multiplicity 3: wraps to 0 */
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, NULL, kw_nurbs_curve_insert_knot, c, 1.0,
                    SIZE_MAX); /* wraps to 2 */
    kw_nurbs_curve_free(c);
}

static void check_refine_decreasing(refine_fn refine) {
    kw_nurbs_curve *c = make_nurbs();
    const double k1[3] = {0.2, 0.1, 0.5};
    const double k3[4] = {0.1, 0.2, 0.5, 0.4};
    const double k2[3] = {0.5, 0.5, 0.2};
    const double ok[4] = {0.1, 0.1, 0.5, 0.5};
    EXPECT_OP_FAILS(KW_STATUS_KNOTS_DECREASING, "index 1", refine, c, k1, 3);
    EXPECT_OP_FAILS(KW_STATUS_KNOTS_DECREASING, "index 3", refine, c, k3, 4);
    EXPECT_OP_FAILS(KW_STATUS_KNOTS_DECREASING, "index 2", refine, c, k2, 3);
    EXPECT_OP_OK(refine, c, ok, 4);
    kw_nurbs_curve_free(c);
}
static void rule_refine_decreasing(void) { for_each_refiner(check_refine_decreasing); }

static void check_refine_out_of_domain(refine_fn refine) {
    kw_nurbs_curve *c = make_nurbs(), *u = make_unclamped();
    double bad[8];
    size_t nbad = bad_params(bad), i, pos;
    for (i = 0; i < nbad; i++) {
        for (pos = 0; pos < 3; pos++) { /* first, middle, last */
            double k[3] = {0.2, 0.5, 0.7};
            k[pos] = bad[i];
            EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, isnan(bad[i]) ? "NaN" : NULL,
                            refine, c, k, 3);
        }
    }
    {
        const double k[3] = {0.2, 1.5, 1.7};
        const double ku[2] = {1.0, 3.0}; /* inside the knot range, outside the domain [2, 5] */
        const double ku_ok[2] = {2.0, 5.0};
        EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, "1.5", refine, c, k, 3);
        EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, refine, u, ku, 2);
        EXPECT_OP_OK(refine, u, ku_ok, 2);
    }
    kw_nurbs_curve_free(c);
    kw_nurbs_curve_free(u);
}
static void rule_refine_out_of_domain(void) { for_each_refiner(check_refine_out_of_domain); }

static void check_refine_multiplicity(refine_fn refine) {
    kw_nurbs_curve *c = make_nurbs();
    const double k1[2] = {0.3, 0.3}, k2[3] = {0.5, 0.5, 0.5}, k3[1] = {0.0}, k4[2] = {0.2, 1.0};
    const double ok[3] = {0.3, 0.5, 0.5};
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 3", refine, c, k1, 2);
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 3", refine, c, k2, 3);
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 4", refine, c, k3, 1);
    EXPECT_OP_FAILS(KW_STATUS_KNOT_MULTIPLICITY, "multiplicity 4", refine, c, k4, 2);
    EXPECT_OP_OK(refine, c, ok, 3);
    EXPECT_OP_OK(refine, c, ok, 0); /* nothing to insert: a copy */
    kw_nurbs_curve_free(c);
}
static void rule_refine_multiplicity(void) { for_each_refiner(check_refine_multiplicity); }

/* knot_count whose byte size overflows (or exceeds isize): rejected before the array is read. */
static void check_size_overflow_refine(refine_fn refine) {
    kw_nurbs_curve *c = make_nurbs();
    const double k[4] = {0.1, 0.2, 0.5, 0.7};
    const size_t counts[4] = {SIZE_MAX / 4, SIZE_MAX, SIZE_MAX / 8 + 1, SIZE_MAX / 16 + 1};
    size_t i;
    for (i = 0; i < 4; i++)
        EXPECT_OP_FAILS(KW_STATUS_SIZE_OVERFLOW, NULL, refine, c, k, counts[i]);
    EXPECT_OP_OK(refine, c, k, 4);
    kw_nurbs_curve_free(c);
}
static void rule_size_overflow_refine(void) { for_each_refiner(check_size_overflow_refine); }

/* A knot_count whose byte size fits but whose result exceeds the control point limit (2^28):
 * like kw_nurbs_curve_new (rule size_overflow_new), rejected with SIZE_OVERFLOW before the
 * knots are read. The 4 valid knots sit at the end of a page followed by an inaccessible one,
 * so reading past them faults instead of silently reading stack or heap. */
static void segv_handler(int sig) {
    static const char m[] =
        " read past the knots array (a count above the control point limit must be rejected "
        "before the knots are read)\n";
    const char *name = current_refiner;
    (void)sig;
    if (write(2, "\nFAIL: ", 7) < 0 || write(2, name, strlen(name)) < 0 ||
        write(2, m, sizeof m - 1) < 0)
        _exit(1);
    _exit(1);
}

static void check_size_limit_refine(refine_fn refine) {
    kw_nurbs_curve *c = make_nurbs();
    const long page = sysconf(_SC_PAGESIZE);
    unsigned char *mem;
    double *k;
    const size_t counts[2] = {(size_t)1 << 28, ((size_t)1 << 40) + 3};
    struct sigaction sa;
    size_t i;
    mem = mmap(NULL, 2 * (size_t)page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mem == MAP_FAILED || mprotect(mem + page, (size_t)page, PROT_NONE) != 0) {
        KWT_FAIL("mmap/mprotect failed");
        return;
    }
    k = (double *)(void *)(mem + page) - 4;
    k[0] = 0.1, k[1] = 0.2, k[2] = 0.5, k[3] = 0.7;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = segv_handler;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGSEGV, &sa, NULL);
    sigaction(SIGBUS, &sa, NULL);
    EXPECT_OP_OK(refine, c, k, 4); /* the guard is where it should be */
    for (i = 0; i < 2; i++)
        EXPECT_OP_FAILS(KW_STATUS_SIZE_OVERFLOW, NULL, refine, c, k, counts[i]);
    signal(SIGSEGV, SIG_DFL);
    signal(SIGBUS, SIG_DFL);
    munmap(mem, 2 * (size_t)page);
    kw_nurbs_curve_free(c);
}
static void rule_size_limit_refine(void) { for_each_refiner(check_size_limit_refine); }

/* --- remove_knot -------------------------------------------------------------------------- */

static void rule_remove_knot_tolerance(void) {
    kw_nurbs_curve *c = make_nurbs();
    const double bad[6] = {0.0, -0.0, -1e-3, NAN, INFINITY, -INFINITY};
    const char *names[6] = {"tolerance", "tolerance", "tolerance", "NaN", "inf", "inf"};
    size_t i;
    for (i = 0; i < 6; i++) EXPECT_REMOVE_FAILS(KW_STATUS_INVALID_TOLERANCE, names[i], c, 0.3, 1, bad[i]);
    EXPECT_REMOVE_OK(c, 0.3, 1, DBL_TRUE_MIN); /* smallest positive tolerance */
    EXPECT_REMOVE_OK(c, 0.3, 1, DBL_MAX);
    kw_nurbs_curve_free(c);
}

static void rule_remove_knot_not_found(void) {
    kw_nurbs_curve *c = make_nurbs(), *u = make_unclamped();
    const double bad[8] = {0.5, 0.0, 1.0, NAN, -1.0, 2.0, INFINITY, 0.30000000000000004};
    const char *names[8] = {"0.5", NULL, NULL, "NaN", NULL, NULL, NULL, "0.30000000000000004"};
    size_t i;
    for (i = 0; i < 8; i++)
        EXPECT_REMOVE_FAILS(KW_STATUS_KNOT_NOT_FOUND, names[i], c, bad[i], 1, 1e-3);
    /* unclamped, domain [2, 5]: a knot outside the domain, and the domain ends */
    EXPECT_REMOVE_FAILS(KW_STATUS_KNOT_NOT_FOUND, NULL, u, 1.0, 1, 1e9);
    EXPECT_REMOVE_FAILS(KW_STATUS_KNOT_NOT_FOUND, NULL, u, 2.0, 1, 1e9);
    EXPECT_REMOVE_FAILS(KW_STATUS_KNOT_NOT_FOUND, NULL, u, 5.0, 1, 1e9);
    EXPECT_REMOVE_FAILS(KW_STATUS_KNOT_NOT_FOUND, NULL, u, 6.0, 1, 1e9);
    EXPECT_REMOVE_OK(c, 0.3, 1, 1e-3);
    EXPECT_REMOVE_OK(c, 0.6, 1, 1e9);
    EXPECT_REMOVE_OK(u, 3.0, 1, 1e9);
    kw_nurbs_curve_free(c);
    kw_nurbs_curve_free(u);
}

static void rule_remove_knot_multiplicity_exceeded(void) {
    kw_nurbs_curve *c = make_nurbs(), *d = NULL;
    const double kd[8] = {0, 0, 0, 0.5, 0.5, 1, 1, 1};
    EXPECT_REMOVE_FAILS(KW_STATUS_MULTIPLICITY_EXCEEDED, "multiplicity 1", c, 0.3, 2, 1e9);
    EXPECT_REMOVE_FAILS(KW_STATUS_MULTIPLICITY_EXCEEDED, "multiplicity 1", c, 0.3, SIZE_MAX, 1e9);
    if (!kwt_has_number(op_msg, SIZE_MAX))
        KWT_FAIL("message \"%s\" should give the number of removals requested", op_msg);
    EXPECT_OK(kw_nurbs_curve_new(DIM, DEG, kd, 8, POINTS, NPTS, WEIGHTS, NPTS, &d));
    if (d != NULL) {
        EXPECT_REMOVE_FAILS(KW_STATUS_MULTIPLICITY_EXCEEDED, "multiplicity 2", d, 0.5, 3, 1e9);
        EXPECT_REMOVE_OK(d, 0.5, 2, 1e9);
        EXPECT_REMOVE_OK(d, 0.5, 0, 1e-3); /* zero removals: a copy */
        kw_nurbs_curve_free(d);
    }
    EXPECT_REMOVE_OK(c, 0.3, 1, 1e9);
    kw_nurbs_curve_free(c);
}

/* --- elevate_degree ------------------------------------------------------------------------- */

static void rule_elevate_degree_limit(void) {
    kw_nurbs_curve *c = make_nurbs(), *e = NULL;
    size_t degree = 0;
    EXPECT_OP_FAILS(KW_STATUS_INVALID_DEGREE, "26", kw_nurbs_curve_elevate_degree, c, 24);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_DEGREE, "102", kw_nurbs_curve_elevate_degree, c, 100);
    EXPECT_OK(kw_nurbs_curve_elevate_degree(c, 23, &e)); /* degree 25: the highest valid */
    if (e != NULL) {
        EXPECT_OK(kw_nurbs_curve_degree(e, &degree));
        KWT_CHECK(degree == 25);
        EXPECT_OP_FAILS(KW_STATUS_INVALID_DEGREE, "26", kw_nurbs_curve_elevate_degree, e, 1);
        EXPECT_OP_OK(kw_nurbs_curve_elevate_degree, e, 0);
        kw_nurbs_curve_free(e);
    }
    kw_nurbs_curve_free(c);
}

/* degree + times wrapping around size_t is still above 25. */
static void rule_elevate_degree_times_huge(void) {
    kw_nurbs_curve *c = make_nurbs();
    const size_t times[4] = {SIZE_MAX, SIZE_MAX - 1, SIZE_MAX - 2, SIZE_MAX / 2};
    size_t i;
    for (i = 0; i < 4; i++)
        EXPECT_OP_FAILS(KW_STATUS_INVALID_DEGREE, NULL, kw_nurbs_curve_elevate_degree, c,
                        times[i]);
    kw_nurbs_curve_free(c);
}

/* --- split / segment / reparameterize -------------------------------------------------------- */

static void rule_split_out_of_domain(void) {
    kw_nurbs_curve *c = make_nurbs(), *u = make_unclamped();
    double bad[8];
    size_t nbad = bad_params(bad), i;
    /* the domain ends: a piece would be empty */
    EXPECT_SPLIT_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, c, 0.0);
    EXPECT_SPLIT_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, c, 1.0);
    EXPECT_SPLIT_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, c, -0.0);
    for (i = 0; i < nbad; i++)
        EXPECT_SPLIT_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, isnan(bad[i]) ? "NaN" : NULL, c,
                           bad[i]);
    EXPECT_SPLIT_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, "1.5", c, 1.5);
    EXPECT_SPLIT_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, u, 2.0);
    EXPECT_SPLIT_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, u, 5.0);
    EXPECT_SPLIT_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, u, 1.0);
    EXPECT_SPLIT_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, u, 6.0);
    EXPECT_SPLIT_OK(c, 0.3); /* at a knot */
    EXPECT_SPLIT_OK(c, 0.5);
    EXPECT_SPLIT_OK(c, nextafter(0.0, 1.0));
    EXPECT_SPLIT_OK(c, nextafter(1.0, 0.0));
    EXPECT_SPLIT_OK(u, 3.5);
    kw_nurbs_curve_free(c);
    kw_nurbs_curve_free(u);
}

static void rule_segment_empty(void) {
    kw_nurbs_curve *c = make_nurbs();
    const double t[6][2] = {{0.5, 0.5}, {0.6, 0.5}, {1.0, 0.0}, {0.0, 0.0}, {1.0, 1.0}, {0.7, 0.3}};
    size_t i;
    for (i = 0; i < 6; i++)
        EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, NULL, kw_nurbs_curve_segment, c, t[i][0],
                        t[i][1]);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "0.6", kw_nurbs_curve_segment, c, 0.6, 0.5);
    EXPECT_OP_OK(kw_nurbs_curve_segment, c, 0.0, 1.0);
    EXPECT_OP_OK(kw_nurbs_curve_segment, c, 0.3, 0.6);
    EXPECT_OP_OK(kw_nurbs_curve_segment, c, 0.2, nextafter(0.2, 1.0));
    kw_nurbs_curve_free(c);
}

static void rule_segment_out_of_domain(void) {
    kw_nurbs_curve *c = make_nurbs(), *u = make_unclamped();
    double bad[8];
    size_t nbad = bad_params(bad), i;
    for (i = 0; i < nbad; i++) {
        /* bad start with a valid end above it, bad end with a valid start below it */
        EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, isnan(bad[i]) ? "NaN" : NULL,
                        kw_nurbs_curve_segment, c, bad[i], 1.0);
        EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, isnan(bad[i]) ? "NaN" : NULL,
                        kw_nurbs_curve_segment, c, 0.0, bad[i]);
    }
    EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, kw_nurbs_curve_segment, c, -INFINITY,
                    INFINITY);
    EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, kw_nurbs_curve_segment, u, 1.0, 3.0);
    EXPECT_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, kw_nurbs_curve_segment, u, 3.0, 6.0);
    EXPECT_OP_OK(kw_nurbs_curve_segment, u, 2.0, 5.0);
    EXPECT_OP_OK(kw_nurbs_curve_segment, u, 2.5, 4.5);
    kw_nurbs_curve_free(c);
    kw_nurbs_curve_free(u);
}

static void rule_reparameterize_invalid(void) {
    kw_nurbs_curve *c = make_nurbs();
    const double t[10][2] = {{1, 1},     {2, 1},         {0, 0},        {-0.0, 0.0},
                             {NAN, 1},   {0, NAN},       {NAN, NAN},    {0, INFINITY},
                             {-INFINITY, 0}, {INFINITY, INFINITY}};
    size_t i;
    for (i = 0; i < 10; i++) {
        const char *want = NULL;
        if (isnan(t[i][0]) || isnan(t[i][1])) want = "NaN";
        else if (isinf(t[i][0]) || isinf(t[i][1])) want = "inf";
        EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, want, kw_nurbs_curve_reparameterize, c,
                        t[i][0], t[i][1]);
    }
    EXPECT_OP_OK(kw_nurbs_curve_reparameterize, c, -1.0, 1.0);
    EXPECT_OP_OK(kw_nurbs_curve_reparameterize, c, 0.0, 1.0);
    EXPECT_OP_OK(kw_nurbs_curve_reparameterize, c, 1e6, 1e6 + 3.0);
    kw_nurbs_curve_free(c);
}

/* Valid-looking input at the limits of the double range: a subnormal domain length, a span
 * whose length overflows, a domain one ulp wide, unclamping next to a span of 1e-300. Any
 * outcome but a panic is acceptable: a curve that evaluates at its domain ends, or an error
 * with a message of its own and nothing written. */
static void check_extreme(const char *what, kw_status st, kw_nurbs_curve *out) {
    checks++;
    if (st == KW_STATUS_PANIC) {
        KWT_FAIL("%s: KW_STATUS_PANIC (\"%s\")", what, kwt_last_error());
    } else if (st == KW_STATUS_OK) {
        double a = 0, b = 0, p[DIM];
        if (out == NULL || out == KWT_SENTINEL_HANDLE) {
            KWT_FAIL("%s: OK without a handle", what);
            return;
        }
        if (KWT_STATUS(kw_nurbs_curve_domain(out, &a, &b), KW_STATUS_OK)) {
            (void)KWT_STATUS(kw_nurbs_curve_evaluate(out, a, p, DIM), KW_STATUS_OK);
            (void)KWT_STATUS(kw_nurbs_curve_evaluate(out, b, p, DIM), KW_STATUS_OK);
        }
        printf("  ok  %-34s %s: domain [%g, %g]\n", "KW_STATUS_OK", what, a, b);
        kw_nurbs_curve_free(out);
    } else {
        const char *m = kwt_last_error();
        if (m[0] == '\0' || strcmp(m, primed) == 0)
            KWT_FAIL("%s: %s without a message of its own (\"%s\")", what, kw_status_str(st), m);
        if (out != KWT_SENTINEL_HANDLE) KWT_FAIL("%s: *out written on failure", what);
        printf("  ok  %-34s %s: \"%s\"\n", kw_status_str(st), what, m);
    }
}

static void rule_extreme_domains(void) {
    kw_nurbs_curve *c = make_nurbs(), *out;
    const double spans[4][2] = {
        {0.0, 1e-310}, {0.0, 4.9406564584124654e-322}, {-1.7e308, 1.7e308}, {1.0, 1.0000000000000002}};
    size_t i;
    for (i = 0; i < 4; i++) {
        char what[96];
        kw_status st;
        snprintf(what, sizeof what, "reparameterize [%g, %.17g]", spans[i][0], spans[i][1]);
        out = KWT_SENTINEL_HANDLE;
        prime();
        st = kw_nurbs_curve_reparameterize(c, spans[i][0], spans[i][1], &out);
        check_extreme(what, st, out);
    }
    {
        /* unclamping a curve with a span of 1e-300 next to one of length 1: the re-solved end
         * control points overflow */
        const double k[7] = {0, 0, 0, 1e-300, 1, 1, 1};
        kw_nurbs_curve *t = NULL;
        kw_status st;
        EXPECT_OK(kw_nurbs_curve_new(DIM, DEG, k, 7, POINTS, 4, NULL, 0, &t));
        if (t != NULL) {
            out = KWT_SENTINEL_HANDLE;
            prime();
            st = kw_nurbs_curve_unclamp(t, &out);
            check_extreme("unclamp, spans 1e-300 and 1", st, out);
            kw_nurbs_curve_free(t);
        }
    }
    {
        /* the same knots given directly to kw_nurbs_curve_new */
        const double k[NKNOTS] = {0, 0, 0, 3e-321, 6e-321, 1e-320, 1e-320, 1e-320};
        kw_status st;
        out = KWT_SENTINEL_HANDLE;
        prime();
        st = kw_nurbs_curve_new(DIM, DEG, k, NKNOTS, POINTS, NPTS, NULL, 0, &out);
        check_extreme("new, domain [0, 1e-320]", st, out);
    }
    kw_nurbs_curve_free(c);
}

/* --- conics ------------------------------------------------------------------------------------- */

static void rule_circle_invalid(void) {
    const double radii[6] = {0.0, -0.0, -1.0, NAN, INFINITY, -INFINITY};
    const kw_vec3 normals[4] = {{0, 0, 0}, {NAN, 0, 1}, {0, INFINITY, 0}, {-0.0, 0, -0.0}};
    const kw_vec3 centers[3] = {{NAN, 0, 0}, {0, 0, -INFINITY}, {0, INFINITY, NAN}};
    size_t i;
    for (i = 0; i < 6; i++)
        EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "radius", kw_nurbs_curve_circle, V_CENTER,
                        V_Z, radii[i]);
    for (i = 0; i < 4; i++)
        EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "normal", kw_nurbs_curve_circle, V_CENTER,
                        normals[i], 1.0);
    for (i = 0; i < 3; i++)
        EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "center", kw_nurbs_curve_circle, centers[i],
                        V_Z, 1.0);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, NULL, kw_nurbs_curve_circle, V_CENTER, V_ZERO, -1.0);
    EXPECT_OP_OK(kw_nurbs_curve_circle, V_CENTER, V_Z, DBL_TRUE_MIN);
    EXPECT_OP_OK(kw_nurbs_curve_circle, V_CENTER, V_Z, 1e300);
    {
        const kw_vec3 n = {0, 0, -1e-3};
        EXPECT_OP_OK(kw_nurbs_curve_circle, V_CENTER, n, 1.0);
    }
}

static void rule_ellipse_arc_invalid(void) {
    const kw_vec3 xy = {1, 1, 0}, nearly = {1e-9, 1, 0}, inf_axis = {INFINITY, 0, 0};
    const kw_vec3 nan_center = {0, NAN, 0};
    const double sweeps[8][2] = {{1, 1},         {1, 0},        {0, TWO_PI + 1e-9}, {0, 7},
                                 {NAN, 1},       {0, INFINITY}, {-INFINITY, 0},     {0, NAN}};
    const double radii[6][2] = {{0, 1}, {1, 0}, {-1, 1}, {1, NAN}, {INFINITY, 1}, {1, -INFINITY}};
    const char *radius_names[6] = {"rx", "ry", "rx", "ry", "rx", "ry"};
    size_t i;
    /* axes */
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "axis", kw_nurbs_curve_ellipse_arc, V_CENTER,
                    V_ZERO, V_Y, 1.0, 1.0, 0.0, 1.0);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "axis", kw_nurbs_curve_ellipse_arc, V_CENTER, V_X,
                    V_ZERO, 1.0, 1.0, 0.0, 1.0);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "perpendicular", kw_nurbs_curve_ellipse_arc,
                    V_CENTER, V_X, xy, 1.0, 1.0, 0.0, 1.0);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "perpendicular", kw_nurbs_curve_ellipse_arc,
                    V_CENTER, V_X, nearly, 1.0, 1.0, 0.0, 1.0);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "perpendicular", kw_nurbs_curve_ellipse_arc,
                    V_CENTER, V_X, V_X, 1.0, 1.0, 0.0, 1.0);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "axis", kw_nurbs_curve_ellipse_arc, V_CENTER,
                    inf_axis, V_Y, 1.0, 1.0, 0.0, 1.0);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "center", kw_nurbs_curve_ellipse_arc, nan_center,
                    V_X, V_Y, 1.0, 1.0, 0.0, 1.0);
    /* sweep: zero, negative, above 2π, non-finite */
    for (i = 0; i < 8; i++)
        EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "sweep", kw_nurbs_curve_ellipse_arc, V_CENTER,
                        V_X, V_Y, 1.0, 1.0, sweeps[i][0], sweeps[i][1]);
    /* radii */
    for (i = 0; i < 6; i++)
        EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, radius_names[i], kw_nurbs_curve_ellipse_arc,
                        V_CENTER, V_X, V_Y, radii[i][0], radii[i][1], 0.0, 1.0);
    /* valid neighbours */
    EXPECT_OP_OK(kw_nurbs_curve_ellipse_arc, V_CENTER, V_X, V_Y, 1.0, 1.0, 0.0, TWO_PI);
    EXPECT_OP_OK(kw_nurbs_curve_ellipse_arc, V_CENTER, V_X, V_Y, 3.0, 0.5, -TWO_PI / 2,
                 TWO_PI / 2);
    EXPECT_OP_OK(kw_nurbs_curve_ellipse_arc, V_CENTER, V_X, V_Y, 1.0, 1.0, 1.0,
                 nextafter(1.0, 2.0));
    {
        const kw_vec3 almost = {1e-13, 1, 0}; /* |cos| <= 1e-12 */
        EXPECT_OP_OK(kw_nurbs_curve_ellipse_arc, V_CENTER, V_X, almost, 1.0, 2.0, 0.0, 1.0);
    }
    EXPECT_OP_OK(kw_nurbs_curve_ellipse_arc, V_CENTER, V_X, V_Y, DBL_TRUE_MIN, 1.0, 0.0, 1.0);
}

static void rule_conic_arc_invalid(void) {
    const kw_vec3 nan3 = {NAN, 0, 0}, inf3 = {0, INFINITY, 0}, zero = {0, 0, 0};
    const kw_vec3 skew_t2 = {-1, 0, 1};       /* p2 + r (-1, 0, 1) misses the line x = 1, z = 0 */
    const kw_vec3 off_plane = {0.7, 0.7, 0.1}; /* not in the plane z = 0 of the triangle */
    const kw_vec3 outside[4] = {{2, 2, 0},     /* beyond the apex (1, 1, 0) */
                                {0.5, 0.5, 0}, /* on the chord p0 p2 */
                                {1, 1, 0},     /* the apex itself */
                                {1, 0, 0}};    /* p0 */
    size_t i;
    /* non-finite input, in each argument */
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "p0", kw_nurbs_curve_conic_arc, nan3, A_T0, A_P2,
                    A_T2, A_P);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "t0", kw_nurbs_curve_conic_arc, A_P0, inf3, A_P2,
                    A_T2, A_P);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "p2", kw_nurbs_curve_conic_arc, A_P0, A_T0, inf3,
                    A_T2, A_P);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "t2", kw_nurbs_curve_conic_arc, A_P0, A_T0, A_P2,
                    nan3, A_P);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "finite", kw_nurbs_curve_conic_arc, A_P0, A_T0,
                    A_P2, A_T2, nan3);
    /* tangent lines parallel (or a zero tangent), skew */
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "parallel", kw_nurbs_curve_conic_arc, A_P0, A_T0,
                    A_P2, A_T0, A_P);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, NULL, kw_nurbs_curve_conic_arc, A_P0, zero, A_P2,
                    A_T2, A_P);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, NULL, kw_nurbs_curve_conic_arc, A_P0, A_T0, A_P2,
                    zero, A_P);
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "intersect", kw_nurbs_curve_conic_arc, A_P0,
                    A_T0, A_P2, skew_t2, A_P);
    /* the point off the plane, outside the control triangle or on its boundary */
    EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "plane", kw_nurbs_curve_conic_arc, A_P0, A_T0,
                    A_P2, A_T2, off_plane);
    for (i = 0; i < 4; i++)
        EXPECT_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, NULL, kw_nurbs_curve_conic_arc, A_P0, A_T0,
                        A_P2, A_T2, outside[i]);
    /* valid neighbours: ellipse (the circle), parabola, hyperbola; reversed tangent directions
     * give the same lines */
    {
        const kw_vec3 parabola = {0.75, 0.75, 0}, hyperbola = {0.9, 0.9, 0};
        const kw_vec3 t0r = {0, -1, 0}, t2r = {1, 0, 0};
        EXPECT_OP_OK(kw_nurbs_curve_conic_arc, A_P0, A_T0, A_P2, A_T2, A_P);
        EXPECT_OP_OK(kw_nurbs_curve_conic_arc, A_P0, A_T0, A_P2, A_T2, parabola);
        EXPECT_OP_OK(kw_nurbs_curve_conic_arc, A_P0, A_T0, A_P2, A_T2, hyperbola);
        EXPECT_OP_OK(kw_nurbs_curve_conic_arc, A_P0, t0r, A_P2, t2r, A_P);
    }
}

static int near3(const double *a, const double *b) {
    size_t i;
    for (i = 0; i < DIM; i++)
        if (!(fabs(a[i] - b[i]) <= 1e-14)) return 0;
    return 1;
}

/* Directions are normalized: any finite, non-zero length is a valid normal or axis, even when
 * its squared length under- or overflows. The result equals the one for the unit direction. */
static void rule_conic_direction_scale(void) {
    const double scales[4] = {1e200, 1e-200, 1e300, 4.9406564584124654e-324};
    kw_nurbs_curve *ref = NULL, *e_ref = NULL;
    double p_ref[DIM], q_ref[DIM];
    size_t i;
    EXPECT_OK(kw_nurbs_curve_circle(V_CENTER, V_Z, 2.0, &ref));
    EXPECT_OK(kw_nurbs_curve_ellipse_arc(V_CENTER, V_X, V_Y, 2.0, 1.0, 0.25, 2.0, &e_ref));
    if (ref == NULL || e_ref == NULL) return;
    EXPECT_OK(kw_nurbs_curve_evaluate(ref, 0.3, p_ref, DIM));
    EXPECT_OK(kw_nurbs_curve_evaluate(e_ref, 0.3, q_ref, DIM));
    for (i = 0; i < 4; i++) {
        const kw_vec3 n = {0, 0, scales[i]}, x = {scales[i], 0, 0}, y = {0, scales[i], 0};
        kw_nurbs_curve *c = NULL;
        double p[DIM];
        printf(" direction length %g\n", scales[i]);
        checks++;
        if (KWT_STATUS(kw_nurbs_curve_circle(V_CENTER, n, 2.0, &c), KW_STATUS_OK)) {
            if (KWT_STATUS(kw_nurbs_curve_evaluate(c, 0.3, p, DIM), KW_STATUS_OK) &&
                !near3(p, p_ref))
                KWT_FAIL("circle with normal (0, 0, %g) differs from the one with (0, 0, 1)",
                         scales[i]);
            kw_nurbs_curve_free(c);
        }
        checks++;
        c = NULL;
        if (KWT_STATUS(kw_nurbs_curve_ellipse_arc(V_CENTER, x, V_Y, 2.0, 1.0, 0.25, 2.0, &c),
                       KW_STATUS_OK)) {
            if (KWT_STATUS(kw_nurbs_curve_evaluate(c, 0.3, p, DIM), KW_STATUS_OK) &&
                !near3(p, q_ref))
                KWT_FAIL("ellipse arc with x axis (%g, 0, 0) differs", scales[i]);
            kw_nurbs_curve_free(c);
        }
        checks++;
        c = NULL;
        if (KWT_STATUS(kw_nurbs_curve_ellipse_arc(V_CENTER, V_X, y, 2.0, 1.0, 0.25, 2.0, &c),
                       KW_STATUS_OK)) {
            if (KWT_STATUS(kw_nurbs_curve_evaluate(c, 0.3, p, DIM), KW_STATUS_OK) &&
                !near3(p, q_ref))
                KWT_FAIL("ellipse arc with y axis (0, %g, 0) differs", scales[i]);
            kw_nurbs_curve_free(c);
        }
    }
    kw_nurbs_curve_free(ref);
    kw_nurbs_curve_free(e_ref);
}

/* ---- fitting and arc-length reparameterization (fit helper) --------------------------- */

static const double FIT_PTS[] = {0, 0, 1, 2, 3, 2.5, 4, 0, 6, 1, 7, 3, 7.5, 5, 9, 4};
enum { FIT_N = 8 };

/* Both fit outputs must be untouched by a failing call. */
#define EXPECT_FIT_UNTOUCHED(c, e)                                                  \
    do {                                                                            \
        if ((c) != KWT_SENTINEL_HANDLE) KWT_FAIL("a failing fit wrote *out_curve"); \
        KWT_UNTOUCHED(&(e), 1);                                                     \
    } while (0)

/* Interpolation with end tangents: pointers, degree 1, bad tangents; the happy path hits
 * the points and the end derivatives. */
static void rule_interpolate_tangents(void) {
    const double d0[2] = {1, -2}, d1[2] = {0.5, 3}, bad[2] = {NAN, 0};
    kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
    EXPECT_ERROR(kw_interpolate_tangents(NULL, FIT_N, 2, 3, KW_PARAM_UNIFORM, d0, d1, &c),
                 KW_STATUS_NULL_POINTER, "points");
    EXPECT_ERROR(kw_interpolate_tangents(FIT_PTS, FIT_N, 2, 3, KW_PARAM_UNIFORM, NULL, d1, &c),
                 KW_STATUS_NULL_POINTER, "start_tangent");
    EXPECT_ERROR(kw_interpolate_tangents(FIT_PTS, FIT_N, 2, 3, KW_PARAM_UNIFORM, d0, NULL, &c),
                 KW_STATUS_NULL_POINTER, "end_tangent");
    EXPECT_ERROR(kw_interpolate_tangents(FIT_PTS, FIT_N, 2, 3, KW_PARAM_UNIFORM, d0, d1, NULL),
                 KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_interpolate_tangents(FIT_PTS, FIT_N, 2, 1, KW_PARAM_UNIFORM, d0, d1, &c),
                 KW_STATUS_INVALID_DEGREE, NULL);
    EXPECT_ERROR(kw_interpolate_tangents(FIT_PTS, FIT_N, 2, 3, 4, d0, d1, &c),
                 KW_STATUS_INVALID_ARGUMENT, "4");
    EXPECT_ERROR(kw_interpolate_tangents(FIT_PTS, FIT_N, 2, 3, KW_PARAM_UNIFORM, bad, d1, &c),
                 KW_STATUS_NON_FINITE, NULL);
    EXPECT_ERROR(kw_interpolate_tangents(FIT_PTS, 4, 5, 3, KW_PARAM_UNIFORM, d0, d1, &c),
                 KW_STATUS_INVALID_DIMENSION, NULL);
    EXPECT_ERROR(kw_interpolate_tangents(FIT_PTS, 1, 2, 3, KW_PARAM_UNIFORM, d0, d1, &c),
                 KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL);
    if (c != KWT_SENTINEL_HANDLE) KWT_FAIL("kw_interpolate_tangents wrote *out on failure");
    EXPECT_OK(kw_interpolate_tangents(FIT_PTS, FIT_N, 2, 3, KW_PARAM_UNIFORM, d0, d1, &c));
    if (c == KWT_SENTINEL_HANDLE) return;
    for (int k = 0; k < FIT_N; k++) {
        double p[2];
        EXPECT_OK(kw_nurbs_curve_evaluate(c, k / 7.0, p, 2));
        if (fabs(p[0] - FIT_PTS[2 * k]) > 1e-12 || fabs(p[1] - FIT_PTS[2 * k + 1]) > 1e-12)
            KWT_FAIL("tangent interpolant misses point %d", k);
    }
    double d[4];
    EXPECT_OK(kw_nurbs_curve_derivatives(c, 0.0, 1, d, 4));
    if (fabs(d[2] - d0[0]) > 1e-12 || fabs(d[3] - d0[1]) > 1e-12) KWT_FAIL("start tangent off");
    EXPECT_OK(kw_nurbs_curve_derivatives(c, 1.0, 1, d, 4));
    if (fabs(d[2] - d1[0]) > 1e-12 || fabs(d[3] - d1[1]) > 1e-12) KWT_FAIL("end tangent off");
    kw_nurbs_curve_free(c);
}

/* Least squares with a given count: pointers, counts, options, sizes; outputs untouched. */
static void rule_approximate(void) {
    kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
    double e;
    kwt_fill(&e, 1);
    EXPECT_ERROR(kw_approximate(NULL, FIT_N, 2, 3, 5, KW_PARAM_CENTRIPETAL, &c, &e),
                 KW_STATUS_NULL_POINTER, "points");
    EXPECT_ERROR(kw_approximate(FIT_PTS, FIT_N, 2, 3, 5, KW_PARAM_CENTRIPETAL, NULL, &e),
                 KW_STATUS_NULL_POINTER, "out_curve");
    EXPECT_ERROR(kw_approximate(FIT_PTS, FIT_N, 2, 3, 5, KW_PARAM_CENTRIPETAL, &c, NULL),
                 KW_STATUS_NULL_POINTER, "out_max_error");
    EXPECT_ERROR(kw_approximate(FIT_PTS, FIT_N, 2, 3, 3, KW_PARAM_CENTRIPETAL, &c, &e),
                 KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL);
    EXPECT_ERROR(kw_approximate(FIT_PTS, FIT_N, 2, 3, 9, KW_PARAM_CENTRIPETAL, &c, &e),
                 KW_STATUS_INVALID_ARGUMENT, "9 control points for 8 points");
    EXPECT_ERROR(kw_approximate(FIT_PTS, FIT_N, 2, 3, 5, 17, &c, &e), KW_STATUS_INVALID_ARGUMENT,
                 "17");
    EXPECT_ERROR(kw_approximate(FIT_PTS, SIZE_MAX / 2, 2, 3, 5, KW_PARAM_UNIFORM, &c, &e),
                 KW_STATUS_SIZE_OVERFLOW, NULL);
    EXPECT_ERROR(kw_approximate(FIT_PTS, FIT_N, 2, 0, 5, KW_PARAM_UNIFORM, &c, &e),
                 KW_STATUS_INVALID_DEGREE, NULL);
    EXPECT_FIT_UNTOUCHED(c, e);
    EXPECT_OK(kw_approximate(FIT_PTS, FIT_N, 2, 3, FIT_N, KW_PARAM_UNIFORM, &c, &e));
    if (c == KWT_SENTINEL_HANDLE) return;
    if (!(e >= 0.0 && e <= 1e-12)) KWT_FAIL("a fit with as many control points misses by %g", e);
    kw_nurbs_curve_free(c);
}

/* Least squares to a tolerance: bad tolerances, unreachable tolerance; the happy path meets
 * it. */
static void rule_approximate_tolerance(void) {
    kw_nurbs_curve *c = KWT_SENTINEL_HANDLE;
    double e;
    kwt_fill(&e, 1);
    EXPECT_ERROR(kw_approximate_tolerance(FIT_PTS, FIT_N, 2, 3, 0.0, 0, &c, &e),
                 KW_STATUS_INVALID_TOLERANCE, NULL);
    EXPECT_ERROR(kw_approximate_tolerance(FIT_PTS, FIT_N, 2, 3, NAN, 0, &c, &e),
                 KW_STATUS_INVALID_TOLERANCE, NULL);
    EXPECT_ERROR(kw_approximate_tolerance(FIT_PTS, FIT_N, 2, 3, 1e-300, 0, &c, &e),
                 KW_STATUS_NOT_CONVERGED, "control points miss");
    EXPECT_ERROR(kw_approximate_tolerance(NULL, FIT_N, 2, 3, 0.1, 0, &c, &e),
                 KW_STATUS_NULL_POINTER, "points");
    EXPECT_ERROR(kw_approximate_tolerance(FIT_PTS, FIT_N, 2, 3, 0.1, 0, NULL, &e),
                 KW_STATUS_NULL_POINTER, "out_curve");
    EXPECT_ERROR(kw_approximate_tolerance(FIT_PTS, FIT_N, 2, 3, 0.1, 0, &c, NULL),
                 KW_STATUS_NULL_POINTER, "out_max_error");
    EXPECT_FIT_UNTOUCHED(c, e);
    EXPECT_OK(kw_approximate_tolerance(FIT_PTS, FIT_N, 2, 3, 0.5, KW_PARAM_CHORD_LENGTH, &c, &e));
    if (c == KWT_SENTINEL_HANDLE) return;
    if (!(e >= 0.0 && e <= 0.5)) KWT_FAIL("tolerance fit error %g above 0.5", e);
    kw_nurbs_curve_free(c);
}

/* Parameters at many arc lengths: pointers, sizes, tolerance, lengths outside [0, L]; the
 * output buffer is untouched on failure. */
static void rule_arc_length_params(void) {
    kw_nurbs_curve *circ = NULL;
    EXPECT_OK(kw_nurbs_curve_circle(V_CENTER, V_Z, 2.0, &circ));
    if (circ == NULL) return;
    const double s[3] = {0.0, 1.0, 4.0 * M_PI}, far[2] = {1.0, 20.0}, neg[1] = {-1e-3};
    double t[3];
    kwt_fill(t, 3);
    EXPECT_ERROR(kw_nurbs_curve_arc_length_params(NULL, s, 3, 1e-10, t), KW_STATUS_NULL_POINTER,
                 "curve");
    EXPECT_ERROR(kw_nurbs_curve_arc_length_params(circ, NULL, 3, 1e-10, t),
                 KW_STATUS_NULL_POINTER, "s");
    EXPECT_ERROR(kw_nurbs_curve_arc_length_params(circ, s, 3, 1e-10, NULL),
                 KW_STATUS_NULL_POINTER, "out_t");
    EXPECT_ERROR(kw_nurbs_curve_arc_length_params(circ, s, 3, 0.0, t),
                 KW_STATUS_INVALID_TOLERANCE, NULL);
    EXPECT_ERROR(kw_nurbs_curve_arc_length_params(circ, far, 2, 1e-10, t),
                 KW_STATUS_INVALID_ARGUMENT, "outside");
    EXPECT_ERROR(kw_nurbs_curve_arc_length_params(circ, neg, 1, 1e-10, t),
                 KW_STATUS_INVALID_ARGUMENT, "outside");
    EXPECT_ERROR(kw_nurbs_curve_arc_length_params(circ, s, SIZE_MAX / 4, 1e-10, t),
                 KW_STATUS_SIZE_OVERFLOW, NULL);
    KWT_UNTOUCHED(t, 3);
    EXPECT_OK(kw_nurbs_curve_arc_length_params(circ, s, 3, 1e-10, t));
    if (t[0] != 0.0 || fabs(t[2] - 1.0) > 1e-9) KWT_FAIL("ends at %g and %g", t[0], t[2]);
    double len;
    EXPECT_OK(kw_nurbs_curve_arc_length(circ, 0.0, t[1], 1e-13, &len));
    if (fabs(len - 1.0) > 1e-10 + 1e-13) KWT_FAIL("length at t(1) is %.17g", len);
    kw_nurbs_curve_free(circ);
}

/* Arc-length reparameterization: pointers, tolerance, zero length; outputs untouched. */
static void rule_arc_length_reparameterize(void) {
    kw_nurbs_curve *circ = NULL, *dot = NULL, *c = KWT_SENTINEL_HANDLE;
    const double k[4] = {0, 0, 1, 1}, same[4] = {1, 1, 1, 1};
    double e;
    kwt_fill(&e, 1);
    EXPECT_OK(kw_nurbs_curve_circle(V_CENTER, V_Z, 2.0, &circ));
    EXPECT_OK(kw_nurbs_curve_new(2, 1, k, 4, same, 2, NULL, 0, &dot));
    if (circ == NULL || dot == NULL) return;
    EXPECT_ERROR(kw_nurbs_curve_arc_length_reparameterize(NULL, 1e-6, &c, &e),
                 KW_STATUS_NULL_POINTER, "curve");
    EXPECT_ERROR(kw_nurbs_curve_arc_length_reparameterize(circ, 1e-6, NULL, &e),
                 KW_STATUS_NULL_POINTER, "out_curve");
    EXPECT_ERROR(kw_nurbs_curve_arc_length_reparameterize(circ, 1e-6, &c, NULL),
                 KW_STATUS_NULL_POINTER, "out_error");
    EXPECT_ERROR(kw_nurbs_curve_arc_length_reparameterize(circ, -1.0, &c, &e),
                 KW_STATUS_INVALID_TOLERANCE, NULL);
    /* Below 1e-12 of the length (4 pi): the rounding floor. */
    EXPECT_ERROR(kw_nurbs_curve_arc_length_reparameterize(circ, 1e-12, &c, &e),
                 KW_STATUS_INVALID_TOLERANCE, NULL);
    EXPECT_ERROR(kw_nurbs_curve_arc_length_reparameterize(dot, 1e-6, &c, &e),
                 KW_STATUS_INVALID_ARGUMENT, "zero length");
    EXPECT_FIT_UNTOUCHED(c, e);
    EXPECT_OK(kw_nurbs_curve_arc_length_reparameterize(circ, 1e-6, &c, &e));
    if (c != KWT_SENTINEL_HANDLE) {
        if (!(e >= 0.0 && e <= 1e-6)) KWT_FAIL("reparameterization error %g", e);
        kw_nurbs_curve_free(c);
    }
    kw_nurbs_curve_free(circ);
    kw_nurbs_curve_free(dot);
}

/* ---------------------------------------------------------------------------------------- */
/* Bezier curves (kw_bezier_curve) and the Bezier / power / Hermite basis conversions.       */
/* Fixture: a rational cubic in 3D (4 control points, weights BZ_W).                          */

enum { BZ_N = 4 };
static const double BZ_P[BZ_N * DIM] = {0, 0, 0, /**/ 1, 2, 0, /**/ 2, -1, 1, /**/ 3, 0.5, 2};
static const double BZ_W[BZ_N] = {1, 0.5, 2, 0.75};

static kw_bezier_curve *bz_sentinel(void) {
    static char object;
    return (kw_bezier_curve *)(void *)&object;
}
#define BZ_SENTINEL (bz_sentinel())
#define EXPECT_BZ_UNTOUCHED(h) \
    do { if ((h) != BZ_SENTINEL) KWT_FAIL("%s written by a failing call", #h); } while (0)

static kw_bezier_curve *bz_make(const double *pts, size_t n, const double *w) {
    kw_bezier_curve *c = NULL;
    kw_status st = kw_bezier_curve_new(DIM, pts, n, w, w ? n : 0, &c);
    if (st != KW_STATUS_OK || c == NULL) {
        KWT_FAIL("fixture kw_bezier_curve_new failed: %s: %s", kw_status_str(st), kwt_last_error());
        exit(1);
    }
    return c;
}

/* kw_bezier_curve_new that must fail with `want`, leaving *out alone. */
#define EXPECT_BZ_NEW_FAILS(want, substr, dim, pts, np, w, nw)                         \
    do {                                                                              \
        kw_bezier_curve *out_ = BZ_SENTINEL;                                          \
        EXPECT_ERROR(kw_bezier_curve_new((dim), (pts), (np), (w), (nw), &out_), (want), \
                     (substr));                                                       \
        EXPECT_BZ_UNTOUCHED(out_);                                                    \
    } while (0)

/* `fn(args..., &out)` returning a kw_bezier_curve must fail and leave out alone. */
#define EXPECT_BZ_OP_FAILS(want, substr, fn, ...)                \
    do {                                                         \
        kw_bezier_curve *out_ = BZ_SENTINEL;                     \
        EXPECT_ERROR(fn(__VA_ARGS__, &out_), (want), (substr));  \
        EXPECT_BZ_UNTOUCHED(out_);                               \
    } while (0)
#define EXPECT_BZ_OP_OK(fn, ...)                                              \
    do {                                                                      \
        kw_bezier_curve *out_ = NULL;                                         \
        EXPECT_OK(fn(__VA_ARGS__, &out_));                                    \
        if (out_ == NULL) KWT_FAIL("%s succeeded without a handle", #fn);     \
        kw_bezier_curve_free(out_);                                           \
    } while (0)

static void rule_bezier_new_invalid(void) {
    double many[27 * DIM] = {0};
    const double nan_p[BZ_N * DIM] = {0, 0, 0, 1, NAN, 0, 2, -1, 1, 3, 0.5, 2};
    const double w0[BZ_N] = {1, 0, 2, 1}, wneg[BZ_N] = {1, 1, -2, 1}, winf[BZ_N] = {1, 1, 1, INFINITY};
    kw_bezier_curve *c;
    EXPECT_BZ_NEW_FAILS(KW_STATUS_NULL_POINTER, "points", DIM, NULL, BZ_N, NULL, 0);
    EXPECT_BZ_NEW_FAILS(KW_STATUS_NULL_POINTER, "weights", DIM, BZ_P, BZ_N, NULL, BZ_N);
    EXPECT_ERROR(kw_bezier_curve_new(DIM, BZ_P, BZ_N, NULL, 0, NULL), KW_STATUS_NULL_POINTER, "out");
    EXPECT_BZ_NEW_FAILS(KW_STATUS_INVALID_DIMENSION, "0", 0, BZ_P, BZ_N, NULL, 0);
    EXPECT_BZ_NEW_FAILS(KW_STATUS_INVALID_DIMENSION, "5", 5, BZ_P, BZ_N, NULL, 0);
    EXPECT_BZ_NEW_FAILS(KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL, DIM, BZ_P, 0, NULL, 0);
    EXPECT_BZ_NEW_FAILS(KW_STATUS_INVALID_DEGREE, "26", DIM, many, 27, NULL, 0);
    EXPECT_BZ_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, NULL, DIM, BZ_P, SIZE_MAX / 2, NULL, 0);
    EXPECT_BZ_NEW_FAILS(KW_STATUS_COUNT_MISMATCH, "weights", DIM, BZ_P, BZ_N, BZ_W, BZ_N - 1);
    EXPECT_BZ_NEW_FAILS(KW_STATUS_NON_FINITE, "index 4", DIM, nan_p, BZ_N, NULL, 0);
    EXPECT_BZ_NEW_FAILS(KW_STATUS_INVALID_WEIGHT, "index 1", DIM, BZ_P, BZ_N, w0, BZ_N);
    EXPECT_BZ_NEW_FAILS(KW_STATUS_INVALID_WEIGHT, "index 2", DIM, BZ_P, BZ_N, wneg, BZ_N);
    EXPECT_BZ_NEW_FAILS(KW_STATUS_NON_FINITE, "weight", DIM, BZ_P, BZ_N, winf, BZ_N);
    /* valid neighbours: degree 0 (one point), degree 25 (26 points), rational and not */
    c = bz_make(BZ_P, 1, NULL);
    kw_bezier_curve_free(c);
    c = bz_make(many, 26, NULL);
    kw_bezier_curve_free(c);
    c = bz_make(BZ_P, BZ_N, BZ_W);
    kw_bezier_curve_free(c);
}

static void rule_bezier_null_handles(void) {
    kw_bezier_curve *c = bz_make(BZ_P, BZ_N, BZ_W), *out = BZ_SENTINEL;
    size_t v = KWT_SENTINEL_SIZE, needed = KWT_SENTINEL_SIZE;
    bool b;
    double buf[BZ_N * DIM];
    kw_bezier_curve_free(NULL); /* no-op */
    EXPECT_ERROR(kw_bezier_curve_clone(NULL, &out), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_BZ_UNTOUCHED(out);
    EXPECT_ERROR(kw_bezier_curve_clone(c, NULL), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_bezier_curve_degree(NULL, &v), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_ERROR(kw_bezier_curve_dimension(NULL, &v), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_SIZE_UNTOUCHED(v);
    EXPECT_ERROR(kw_bezier_curve_degree(c, NULL), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_bezier_curve_dimension(c, NULL), KW_STATUS_NULL_POINTER, "out");
    fill_bool(&b);
    EXPECT_ERROR(kw_bezier_curve_is_rational(NULL, &b), KW_STATUS_NULL_POINTER, "curve");
    if (!bool_untouched(&b)) KWT_FAIL("is_rational wrote *out on failure");
    EXPECT_ERROR(kw_bezier_curve_is_rational(c, NULL), KW_STATUS_NULL_POINTER, "out");
    kwt_fill(buf, BZ_N * DIM);
    EXPECT_ERROR(kw_bezier_curve_control_points(NULL, buf, BZ_N * DIM, &needed),
                 KW_STATUS_NULL_POINTER, "curve");
    EXPECT_SIZE_UNTOUCHED(needed);
    EXPECT_ERROR(kw_bezier_curve_control_points(c, buf, BZ_N * DIM, NULL), KW_STATUS_NULL_POINTER,
                 "needed");
    EXPECT_ERROR(kw_bezier_curve_control_points(c, NULL, 3, &needed), KW_STATUS_NULL_POINTER,
                 "out");
    EXPECT_ERROR(kw_bezier_curve_control_points(c, buf, BZ_N * DIM - 1, &needed),
                 KW_STATUS_BUFFER_TOO_SMALL, "12");
    KWT_UNTOUCHED(buf, BZ_N * DIM);
    KWT_CHECK(needed == BZ_N * DIM);
    EXPECT_ERROR(kw_bezier_curve_weights(c, buf, BZ_N - 1, &needed), KW_STATUS_BUFFER_TOO_SMALL,
                 NULL);
    KWT_UNTOUCHED(buf, BZ_N);
    KWT_CHECK(needed == BZ_N);
    EXPECT_OK(kw_bezier_curve_weights(c, buf, BZ_N, &needed));
    KWT_CHECK(buf[1] == 0.5);
    needed = 0; /* size query */
    EXPECT_ERROR(kw_bezier_curve_control_points(c, NULL, 0, &needed), KW_STATUS_BUFFER_TOO_SMALL,
                 NULL);
    KWT_CHECK(needed == BZ_N * DIM);
    EXPECT_OK(kw_bezier_curve_degree(c, &v));
    KWT_CHECK(v == BZ_N - 1);
    EXPECT_OK(kw_bezier_curve_is_rational(c, &b));
    KWT_CHECK(b);
    kw_bezier_curve_free(c);
}

static void rule_bezier_evaluate_invalid(void) {
    kw_bezier_curve *c = bz_make(BZ_P, BZ_N, BZ_W);
    const double bad[4] = {-0.1, 1.5, NAN, INFINITY};
    const double params[3] = {0.25, 2.0, 0.75};
    double out[6 * DIM];
    size_t i;
    kwt_fill(out, 6 * DIM);
    for (i = 0; i < 4; i++) {
        EXPECT_ERROR(kw_bezier_curve_evaluate(c, bad[i], out, DIM),
                     KW_STATUS_PARAMETER_OUT_OF_DOMAIN, isnan(bad[i]) ? "NaN" : NULL);
        EXPECT_ERROR(kw_bezier_curve_derivatives(c, bad[i], 1, out, 2 * DIM),
                     KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL);
    }
    EXPECT_ERROR(kw_bezier_curve_evaluate(NULL, 0.5, out, DIM), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_ERROR(kw_bezier_curve_evaluate(c, 0.5, NULL, DIM), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_bezier_curve_evaluate(c, 0.5, out, DIM - 1), KW_STATUS_BUFFER_TOO_SMALL, NULL);
    EXPECT_ERROR(kw_bezier_curve_evaluate_many(c, params, 3, out, 3 * DIM),
                 KW_STATUS_PARAMETER_OUT_OF_DOMAIN, "2.0");
    EXPECT_ERROR(kw_bezier_curve_evaluate_many(c, NULL, 3, out, 3 * DIM), KW_STATUS_NULL_POINTER,
                 "params");
    EXPECT_ERROR(kw_bezier_curve_evaluate_many(c, params, 1, out, DIM - 1),
                 KW_STATUS_BUFFER_TOO_SMALL, NULL);
    EXPECT_ERROR(kw_bezier_curve_derivatives(c, 0.5, 65, out, 6 * DIM), KW_STATUS_INVALID_ARGUMENT,
                 "64");
    EXPECT_ERROR(kw_bezier_curve_derivatives(c, 0.5, 2, out, 3 * DIM - 1),
                 KW_STATUS_BUFFER_TOO_SMALL, NULL);
    KWT_UNTOUCHED(out, 6 * DIM);
    EXPECT_OK(kw_bezier_curve_evaluate(c, 1.0, out, DIM));
    EXPECT_OK(kw_bezier_curve_evaluate_many(c, params, 1, out, DIM));
    EXPECT_OK(kw_bezier_curve_derivatives(c, 0.0, 5, out, 6 * DIM));
    kw_bezier_curve_free(c);
}

static void rule_bezier_blossom_invalid(void) {
    kw_bezier_curve *c = bz_make(BZ_P, BZ_N, BZ_W), *line;
    /* a rational line with weights 1, 3: the blossom weight 1 + 2t vanishes at t = -0.5 */
    const double lw[2] = {1, 3};
    const double args[3] = {0.1, 0.5, 0.9}, nan_args[3] = {0.1, NAN, 0.9}, at[1] = {-0.5};
    double out[DIM];
    kwt_fill(out, DIM);
    EXPECT_ERROR(kw_bezier_curve_blossom(c, args, 2, out, DIM), KW_STATUS_COUNT_MISMATCH,
                 "blossom arguments");
    EXPECT_ERROR(kw_bezier_curve_blossom(c, nan_args, 3, out, DIM), KW_STATUS_NON_FINITE,
                 "index 1");
    EXPECT_ERROR(kw_bezier_curve_blossom(c, NULL, 3, out, DIM), KW_STATUS_NULL_POINTER, "args");
    EXPECT_ERROR(kw_bezier_curve_blossom(c, args, 3, NULL, DIM), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_bezier_curve_blossom(NULL, args, 3, out, DIM), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_ERROR(kw_bezier_curve_blossom(c, args, 3, out, DIM - 1), KW_STATUS_BUFFER_TOO_SMALL,
                 NULL);
    line = bz_make(BZ_P, 2, lw);
    EXPECT_ERROR(kw_bezier_curve_blossom(line, at, 1, out, DIM), KW_STATUS_RESULT_NOT_FINITE, NULL);
    KWT_UNTOUCHED(out, DIM);
    EXPECT_OK(kw_bezier_curve_blossom(c, args, 3, out, DIM));
    kw_bezier_curve_free(line);
    line = bz_make(BZ_P, 1, NULL); /* degree 0: no arguments, NULL allowed */
    EXPECT_OK(kw_bezier_curve_blossom(line, NULL, 0, out, DIM));
    kw_bezier_curve_free(line);
    kw_bezier_curve_free(c);
}

static void rule_bezier_split_segment_invalid(void) {
    kw_bezier_curve *c = bz_make(BZ_P, BZ_N, BZ_W), *l = BZ_SENTINEL, *r = BZ_SENTINEL;
    const double bad[6] = {0.0, 1.0, -0.0, 1.5, -0.5, NAN};
    size_t i;
    for (i = 0; i < 6; i++) {
        EXPECT_ERROR(kw_bezier_curve_split(c, bad[i], &l, &r), KW_STATUS_PARAMETER_OUT_OF_DOMAIN,
                     NULL);
        EXPECT_BZ_UNTOUCHED(l);
        EXPECT_BZ_UNTOUCHED(r);
    }
    EXPECT_ERROR(kw_bezier_curve_split(c, 0.5, NULL, &r), KW_STATUS_NULL_POINTER, "left");
    EXPECT_BZ_UNTOUCHED(r);
    EXPECT_ERROR(kw_bezier_curve_split(c, 0.5, &l, NULL), KW_STATUS_NULL_POINTER, "right");
    EXPECT_BZ_UNTOUCHED(l);
    EXPECT_ERROR(kw_bezier_curve_split(NULL, 0.5, &l, &r), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_BZ_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "a < b", kw_bezier_curve_segment, c, 0.5, 0.5);
    EXPECT_BZ_OP_FAILS(KW_STATUS_INVALID_ARGUMENT, "a < b", kw_bezier_curve_segment, c, 0.7, 0.3);
    EXPECT_BZ_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, NULL, kw_bezier_curve_segment, c, -0.1, 0.3);
    EXPECT_BZ_OP_FAILS(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, "NaN", kw_bezier_curve_segment, c, 0.1, NAN);
    EXPECT_ERROR(kw_bezier_curve_segment(c, 0.1, 0.3, NULL), KW_STATUS_NULL_POINTER, "out");
    l = r = NULL;
    EXPECT_OK(kw_bezier_curve_split(c, nextafter(0.0, 1.0), &l, &r));
    kw_bezier_curve_free(l);
    kw_bezier_curve_free(r);
    EXPECT_BZ_OP_OK(kw_bezier_curve_segment, c, 0.0, 1.0);
    kw_bezier_curve_free(c);
}

static void rule_bezier_elevate_reduce_invalid(void) {
    kw_bezier_curve *c = bz_make(BZ_P, BZ_N, BZ_W), *out = BZ_SENTINEL;
    double err = KWT_SENTINEL_DOUBLE;
    EXPECT_BZ_OP_FAILS(KW_STATUS_INVALID_DEGREE, "26", kw_bezier_curve_elevate, c, 23);
    EXPECT_BZ_OP_FAILS(KW_STATUS_INVALID_DEGREE, NULL, kw_bezier_curve_elevate, c, SIZE_MAX);
    EXPECT_BZ_OP_FAILS(KW_STATUS_NULL_POINTER, "curve", kw_bezier_curve_elevate, NULL, 1);
    EXPECT_BZ_OP_OK(kw_bezier_curve_elevate, c, 22);
    /* degree 3 reduced by 3 or more would be below degree 1 */
    EXPECT_ERROR(kw_bezier_curve_reduce(c, 3, &out, &err), KW_STATUS_INVALID_DEGREE, "degree 0");
    EXPECT_ERROR(kw_bezier_curve_reduce(c, SIZE_MAX, &out, &err), KW_STATUS_INVALID_DEGREE, NULL);
    EXPECT_ERROR(kw_bezier_curve_reduce(c, 1, NULL, &err), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_bezier_curve_reduce(c, 1, &out, NULL), KW_STATUS_NULL_POINTER, "max_error");
    EXPECT_ERROR(kw_bezier_curve_reduce(NULL, 1, &out, &err), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_BZ_UNTOUCHED(out);
    KWT_UNTOUCHED(&err, 1);
    {
        /* weights ~ 100 t^2: its best linear approximation is negative at t = 0 */
        const double wq[3] = {1e-3, 1e-3, 100};
        kw_bezier_curve *q = bz_make(BZ_P, 3, wq);
        EXPECT_ERROR(kw_bezier_curve_reduce(q, 1, &out, &err), KW_STATUS_INVALID_ARGUMENT,
                     "non-positive weight");
        EXPECT_BZ_UNTOUCHED(out);
        KWT_UNTOUCHED(&err, 1);
        kw_bezier_curve_free(q);
    }
    out = NULL;
    EXPECT_OK(kw_bezier_curve_reduce(c, 2, &out, &err));
    KWT_CHECK(err >= 0.0 && err < 10.0);
    kw_bezier_curve_free(out);
    kw_bezier_curve_free(c);
}

static void rule_bezier_nurbs_conversion_invalid(void) {
    kw_bezier_curve *c0 = bz_make(BZ_P, 1, NULL), *c = bz_make(BZ_P, BZ_N, BZ_W);
    kw_bezier_curve *b = BZ_SENTINEL;
    kw_nurbs_curve *multi = make_nurbs(), *n = KWT_SENTINEL_HANDLE;
    EXPECT_ERROR(kw_bezier_curve_to_nurbs(c0, &n), KW_STATUS_INVALID_DEGREE, "degree 0");
    EXPECT_ERROR(kw_bezier_curve_to_nurbs(NULL, &n), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_HANDLE_UNTOUCHED(n);
    EXPECT_ERROR(kw_bezier_curve_to_nurbs(c, NULL), KW_STATUS_NULL_POINTER, "out");
    /* the fixture NURBS has 5 control points of degree 2: three spans */
    EXPECT_ERROR(kw_nurbs_curve_to_bezier_curve(multi, &b), KW_STATUS_COUNT_MISMATCH, "single-span");
    EXPECT_ERROR(kw_nurbs_curve_to_bezier_curve(NULL, &b), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_BZ_UNTOUCHED(b);
    EXPECT_ERROR(kw_nurbs_curve_to_bezier_curve(multi, NULL), KW_STATUS_NULL_POINTER, "out");
    n = NULL;
    EXPECT_OK(kw_bezier_curve_to_nurbs(c, &n));
    b = NULL;
    EXPECT_OK(kw_nurbs_curve_to_bezier_curve(n, &b));
    kw_bezier_curve_free(b);
    kw_nurbs_curve_free(n);
    kw_nurbs_curve_free(multi);
    kw_bezier_curve_free(c);
    kw_bezier_curve_free(c0);
}

static void rule_bezier_basis_invalid(void) {
    double many[27] = {0};
    double out[27 * 27];
    const double nan_p[4] = {0, NAN, 1, 2};
    kwt_fill(out, 27 * 27);
    EXPECT_ERROR(kw_bezier_to_power(NULL, BZ_N, DIM, out, BZ_N * DIM), KW_STATUS_NULL_POINTER,
                 "points");
    EXPECT_ERROR(kw_bezier_to_power(BZ_P, BZ_N, DIM, NULL, BZ_N * DIM), KW_STATUS_NULL_POINTER,
                 "out");
    EXPECT_ERROR(kw_bezier_to_power(BZ_P, BZ_N, 0, out, BZ_N * DIM), KW_STATUS_INVALID_DIMENSION,
                 NULL);
    EXPECT_ERROR(kw_power_to_bezier(BZ_P, 0, DIM, out, BZ_N * DIM),
                 KW_STATUS_TOO_FEW_CONTROL_POINTS, NULL);
    EXPECT_ERROR(kw_power_to_bezier(many, 27, 1, out, 27), KW_STATUS_INVALID_DEGREE, "26");
    EXPECT_ERROR(kw_bezier_to_power(nan_p, 4, 1, out, 4), KW_STATUS_NON_FINITE, "index 1");
    EXPECT_ERROR(kw_bezier_to_power(BZ_P, BZ_N, DIM, out, BZ_N * DIM - 1),
                 KW_STATUS_BUFFER_TOO_SMALL, NULL);
    EXPECT_ERROR(kw_power_to_bezier(BZ_P, SIZE_MAX / 2, DIM, out, 12), KW_STATUS_SIZE_OVERFLOW,
                 NULL);
    EXPECT_ERROR(kw_hermite_to_bezier(BZ_P, 3, DIM, out, 3 * DIM), KW_STATUS_COUNT_MISMATCH,
                 "Hermite");
    EXPECT_ERROR(kw_bezier_to_hermite(BZ_P, 3, DIM, out, 3 * DIM), KW_STATUS_COUNT_MISMATCH,
                 "cubic");
    EXPECT_ERROR(kw_bezier_power_matrix(26, out, 27 * 27), KW_STATUS_INVALID_DEGREE, "26");
    EXPECT_ERROR(kw_power_bezier_matrix(3, out, 15), KW_STATUS_BUFFER_TOO_SMALL, "16");
    EXPECT_ERROR(kw_bezier_power_matrix(3, NULL, 16), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_hermite_bezier_matrix(out, 15), KW_STATUS_BUFFER_TOO_SMALL, NULL);
    EXPECT_ERROR(kw_bezier_hermite_matrix(NULL, 16), KW_STATUS_NULL_POINTER, "out");
    KWT_UNTOUCHED(out, 27 * 27);
    EXPECT_OK(kw_bezier_to_power(BZ_P, BZ_N, DIM, out, BZ_N * DIM));
    EXPECT_OK(kw_power_to_bezier(BZ_P, BZ_N, DIM, out, BZ_N * DIM));
    EXPECT_OK(kw_hermite_to_bezier(BZ_P, 4, DIM, out, 4 * DIM));
    EXPECT_OK(kw_bezier_to_hermite(BZ_P, 4, DIM, out, 4 * DIM));
    EXPECT_OK(kw_bezier_power_matrix(25, out, 26 * 26));
    EXPECT_OK(kw_power_bezier_matrix(0, out, 1));
    EXPECT_OK(kw_hermite_bezier_matrix(out, 16));
    EXPECT_OK(kw_bezier_hermite_matrix(out, 16));
}

/* ---------------------------------------------------------------------------------------- */
/* Batch curvature (kw_nurbs_curve_curvature_many)                                            */

/* NULL arguments, a parameter outside the domain (anywhere in the batch), a short output, a
 * 4D curve, an overflowing count and a derivative beyond the double range: each an error with
 * the output untouched; the happy path equals one kw_nurbs_curve_curvature call each. */
static void rule_curvature_many_invalid(void) {
    kw_nurbs_curve *c = make_nurbs(), *c4 = NULL, *steep = NULL;
    const double lk[] = {0, 0, 1, 1};
    const double p4[] = {0, 0, 0, 0, 1, 1, 1, 1};
    const double sk[] = {0, 0, 1e-100, 1e-100};
    const double sp[] = {0, 1e300};
    const double params[3] = {0.0, 0.5, 1.0};
    const double outside[3] = {0.0, 0.5, 1.5};
    const double tiny[2] = {5e-101, 2e-101};
    double out[3], one = 0;
    size_t i;
    EXPECT_OK(kw_nurbs_curve_new(4, 1, lk, 4, p4, 2, NULL, 0, &c4));
    EXPECT_OK(kw_nurbs_curve_new(1, 1, sk, 4, sp, 2, NULL, 0, &steep));
    kwt_fill(out, 3);
    EXPECT_ERROR(kw_nurbs_curve_curvature_many(NULL, params, 3, out, 3), KW_STATUS_NULL_POINTER, "curve");
    EXPECT_ERROR(kw_nurbs_curve_curvature_many(c, NULL, 3, out, 3), KW_STATUS_NULL_POINTER, "params");
    EXPECT_ERROR(kw_nurbs_curve_curvature_many(c, params, 3, NULL, 3), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_nurbs_curve_curvature_many(c, outside, 3, out, 3), KW_STATUS_PARAMETER_OUT_OF_DOMAIN,
                 "1.5");
    EXPECT_ERROR(kw_nurbs_curve_curvature_many(c, params, 3, out, 2), KW_STATUS_BUFFER_TOO_SMALL, NULL);
    EXPECT_ERROR(kw_nurbs_curve_curvature_many(c4, params, 1, out, 3), KW_STATUS_INVALID_DIMENSION, "4");
    EXPECT_ERROR(kw_nurbs_curve_curvature_many(c, params, SIZE_MAX, out, 3), KW_STATUS_SIZE_OVERFLOW, NULL);
    EXPECT_ERROR(kw_nurbs_curve_curvature_many(steep, tiny, 2, out, 3), KW_STATUS_RESULT_NOT_FINITE, NULL);
    KWT_UNTOUCHED(out, 3);
    EXPECT_OK(kw_nurbs_curve_curvature_many(c, params, 3, out, 3));
    for (i = 0; i < 3; i++) {
        EXPECT_OK(kw_nurbs_curve_curvature(c, params[i], &one));
        if (one != out[i]) KWT_FAIL("batch curvature %zu: %.17g vs %.17g", i, out[i], one);
    }
    kw_nurbs_curve_free(steep);
    kw_nurbs_curve_free(c4);
    kw_nurbs_curve_free(c);
}

/* ---------------------------------------------------------------------------------------- */
/* subdivision: surfaces (kw_subdiv_refiner). Fixture: the cube [-1, 1]^3, vertex            */
/* 4*ix + 2*iy + iz, six quads counter-clockwise from outside; refined two levels.           */

enum { SD_NV = 8, SD_NF = 6, SD_NC = 24, SD_W = 3, SD_LEVELS = 2, SD_NV2 = 98, SD_NF2 = 96 };
static const uint32_t SD_COUNTS[SD_NF] = {4, 4, 4, 4, 4, 4};
static const uint32_t SD_FACES[SD_NC] = {0, 1, 3, 2, /**/ 4, 6, 7, 5, /**/ 0, 4, 5, 1,
                                         2, 3, 7, 6, /**/ 0, 2, 6, 4, /**/ 1, 5, 7, 3};
static const double SD_P[SD_NV * SD_W] = {-1, -1, -1, -1, -1, 1, -1, 1, -1, -1, 1, 1,
                                          1,  -1, -1, 1,  -1, 1, 1,  1, -1, 1,  1, 1};
#define SD_SENTINEL_U32 0xA5A5A5A5u

static kw_subdiv_refiner *sd_sentinel(void) {
    static char object;
    return (kw_subdiv_refiner *)(void *)&object;
}
#define SD_SENTINEL (sd_sentinel())

static kw_subdiv_topology_desc sd_cube(void) {
    kw_subdiv_topology_desc d;
    memset(&d, 0xFF, sizeof d);
    if (!KWT_STATUS(kw_subdiv_topology_desc_default(&d), KW_STATUS_OK)) exit(1);
    d.vertex_count = SD_NV;
    d.face_count = SD_NF;
    d.face_counts = SD_COUNTS;
    d.face_vertices = SD_FACES;
    return d;
}

static kw_subdiv_options sd_options(void) {
    kw_subdiv_options o;
    memset(&o, 0xFF, sizeof o);
    if (!KWT_STATUS(kw_subdiv_options_default(&o), KW_STATUS_OK)) exit(1);
    return o;
}

static kw_subdiv_refiner *sd_make(void) {
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    kw_subdiv_refiner *r = NULL;
    kw_status st = kw_subdiv_refiner_new(&d, &o, SD_LEVELS, &r);
    if (st != KW_STATUS_OK || r == NULL) {
        KWT_FAIL("fixture kw_subdiv_refiner_new failed: %s: %s", kw_status_str(st), kwt_last_error());
        exit(1);
    }
    return r;
}

/* Subdivision stencil tables (kw_subdiv_refiner_stencils, _limit_stencils, kw_subdiv_stencils_apply). */

static const uint32_t STENCIL_CUBE_COUNTS[6] = {4, 4, 4, 4, 4, 4};
static const uint32_t STENCIL_CUBE_FACES[24] = {0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4,
                                                2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
static const double STENCIL_CUBE_POINTS[24] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0,
                                               0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1};

/* The unit cube refined once with Catmull-Clark: 26 level-1 vertices. */
static kw_subdiv_refiner *stencil_cube(void) {
    kw_subdiv_topology_desc d;
    kw_subdiv_options o;
    kw_subdiv_refiner *r = NULL;
    if (kw_subdiv_topology_desc_default(&d) != KW_STATUS_OK) exit(1);
    d.vertex_count = 8;
    d.face_count = 6;
    d.face_counts = STENCIL_CUBE_COUNTS;
    d.face_vertices = STENCIL_CUBE_FACES;
    if (kw_subdiv_options_default(&o) != KW_STATUS_OK ||
        kw_subdiv_refiner_new(&d, &o, 1, &r) != KW_STATUS_OK || r == NULL) {
        KWT_FAIL("fixture kw_subdiv_refiner_new failed: %s", kwt_last_error());
        exit(1);
    }
    return r;
}

static void sd_fill_u32(uint32_t *buf, size_t n) {
    size_t i;
    for (i = 0; i < n; i++) buf[i] = SD_SENTINEL_U32;
}
#define SD_U32_UNTOUCHED(buf, n)                                                              \
    do {                                                                                      \
        size_t sd_i_;                                                                         \
        for (sd_i_ = 0; sd_i_ < (size_t)(n); sd_i_++)                                          \
            if ((buf)[sd_i_] != SD_SENTINEL_U32) {                                            \
                KWT_FAIL("%s[%zu] was written (%u) by a failing call", #buf, sd_i_,            \
                         (unsigned)(buf)[sd_i_]);                                             \
                break;                                                                        \
            }                                                                                 \
    } while (0)

/* kw_subdiv_refiner_new that must fail with `want` and leave *out alone. */
#define EXPECT_SD_NEW_FAILS(want, substr, desc, opts, levels)                          \
    do {                                                                              \
        kw_subdiv_refiner *out_ = SD_SENTINEL;                                        \
        EXPECT_ERROR(kw_subdiv_refiner_new((desc), (opts), (levels), &out_), (want),  \
                     (substr));                                                       \
        if (out_ != SD_SENTINEL) KWT_FAIL("kw_subdiv_refiner_new wrote *out on failure"); \
    } while (0)
/* ... that must succeed (the valid neighbour of a rejected input). */
#define EXPECT_SD_NEW_OK(desc, opts, levels)                                          \
    do {                                                                              \
        kw_subdiv_refiner *out_ = NULL;                                               \
        EXPECT_OK(kw_subdiv_refiner_new((desc), (opts), (levels), &out_));            \
        if (out_ == NULL) KWT_FAIL("kw_subdiv_refiner_new succeeded without a handle"); \
        kw_subdiv_refiner_free(out_);                                                 \
    } while (0)

/* Structs carry their size first: a size below this library's is refused before any other
 * field is read; a larger one (a newer header) is accepted. */
static void rule_subdiv_struct_size(void) {
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    d.struct_size = 0;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_ARGUMENT, "kw_subdiv_topology_desc.struct_size", &d, &o, 1);
    d.struct_size = sizeof d - 1;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_ARGUMENT, "struct_size", &d, &o, 1);
    d = sd_cube();
    o.struct_size = sizeof o - 1;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_ARGUMENT, "kw_subdiv_options.struct_size", &d, &o, 1);
    o = sd_options();
    EXPECT_SD_NEW_OK(&d, &o, 1);
    EXPECT_ERROR(kw_subdiv_topology_desc_default(NULL), KW_STATUS_NULL_POINTER, "out");
}

/* The exact limit surface: NULLs, a scheme it does not support, bad queries and a small
 * buffer, each with its status and nothing written. */
static void rule_subdiv_surface(void) {
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    kw_subdiv_surface *s = NULL, *untouched = (kw_subdiv_surface *)SD_SENTINEL;
    uint32_t face = 0, bad_face = 6;
    double u = 0.5, v = 0.5, bad = 1.5, nan_v = NAN, out[6 * 3];
    size_t i;
    EXPECT_ERROR(kw_subdiv_surface_new(NULL, &o, KW_SUBDIV_LIMIT_EXACT, 3, SD_P, SD_NV * 3, &s), KW_STATUS_NULL_POINTER, "desc");
    EXPECT_ERROR(kw_subdiv_surface_new(&d, &o, KW_SUBDIV_LIMIT_EXACT, 3, NULL, SD_NV * 3, &s), KW_STATUS_NULL_POINTER, "points");
    EXPECT_ERROR(kw_subdiv_surface_new(&d, &o, KW_SUBDIV_LIMIT_EXACT, 3, SD_P, SD_NV * 3 - 1, &untouched), KW_STATUS_COUNT_MISMATCH, "vertex data");
    if (untouched != (kw_subdiv_surface *)SD_SENTINEL) KWT_FAIL("kw_subdiv_surface_new wrote *out on failure");
    o.scheme = KW_SUBDIV_SCHEME_LOOP;
    EXPECT_ERROR(kw_subdiv_surface_new(&d, &o, KW_SUBDIV_LIMIT_EXACT, 3, SD_P, SD_NV * 3, &s), KW_STATUS_NON_TRIANGLE_FACE, "triangle");
    o = sd_options();
    EXPECT_ERROR(kw_subdiv_surface_new(&d, &o, 7, 3, SD_P, SD_NV * 3, &s), KW_STATUS_INVALID_ARGUMENT, "mode 7");
    o = sd_options();
    if (kw_subdiv_surface_new(&d, &o, KW_SUBDIV_LIMIT_EXACT, 3, SD_P, SD_NV * 3, &s) != KW_STATUS_OK) {
        KWT_FAIL("kw_subdiv_surface_new: %s", kwt_last_error());
        return;
    }
    for (i = 0; i < 18; i++) out[i] = KWT_SENTINEL_DOUBLE;
    EXPECT_ERROR(kw_subdiv_surface_evaluate(NULL, 1, &face, &u, &v, 0, out, 3), KW_STATUS_NULL_POINTER, "surface");
    EXPECT_ERROR(kw_subdiv_surface_evaluate(s, 1, &bad_face, &u, &v, 0, out, 3), KW_STATUS_INDEX_OUT_OF_RANGE, "index 6");
    EXPECT_ERROR(kw_subdiv_surface_evaluate(s, 1, &face, &bad, &v, 0, out, 3), KW_STATUS_PARAMETER_OUT_OF_DOMAIN, "1.5");
    EXPECT_ERROR(kw_subdiv_surface_evaluate(s, 1, &face, &u, &nan_v, 0, out, 3), KW_STATUS_PARAMETER_OUT_OF_DOMAIN, "NaN");
    EXPECT_ERROR(kw_subdiv_surface_evaluate(s, 1, &face, &u, &v, 3, out, 18), KW_STATUS_INVALID_ARGUMENT, "derivatives");
    EXPECT_ERROR(kw_subdiv_surface_evaluate(s, 1, &face, &u, &v, 2, out, 17), KW_STATUS_BUFFER_TOO_SMALL, "18");
    for (i = 0; i < 18; i++)
        if (out[i] != KWT_SENTINEL_DOUBLE) KWT_FAIL("out[%zu] written by a failing call", i);
    EXPECT_OK(kw_subdiv_surface_evaluate(s, 1, &face, &u, &v, 2, out, 18));
    {
        bool has = false;
        uint32_t kind = 99, udim = 99;
        EXPECT_ERROR(kw_subdiv_surface_has_limit(NULL, 0, &has), KW_STATUS_NULL_POINTER, "surface");
        EXPECT_ERROR(kw_subdiv_surface_has_limit(s, 0, NULL), KW_STATUS_NULL_POINTER, "out");
        EXPECT_ERROR(kw_subdiv_surface_has_limit(s, 6, &has), KW_STATUS_INDEX_OUT_OF_RANGE, "index 6");
        EXPECT_ERROR(kw_subdiv_surface_parameterization(s, 0, NULL, &udim), KW_STATUS_NULL_POINTER, "kind");
        EXPECT_ERROR(kw_subdiv_surface_parameterization(s, 0, &kind, NULL), KW_STATUS_NULL_POINTER, "udim");
        EXPECT_ERROR(kw_subdiv_surface_parameterization(s, 9, &kind, &udim), KW_STATUS_INDEX_OUT_OF_RANGE, "index 9");
        if (kind != 99 || udim != 99) KWT_FAIL("parameterization wrote its outputs on failure");
        EXPECT_OK(kw_subdiv_surface_parameterization(s, 0, &kind, &udim));
        if (kind != KW_SUBDIV_PARAM_QUAD || udim != 0) KWT_FAIL("cube face: kind %u udim %u", kind, udim);
    }
    kw_subdiv_surface_free(s);
    /* The modes' deviation: a grid of (samples + 1)^2 per face is sized before it is made. */
    {
        double dev[SD_NF];
        for (i = 0; i < SD_NF; i++) dev[i] = KWT_SENTINEL_DOUBLE;
        EXPECT_ERROR(kw_subdiv_limit_mode_deviation(&d, &o, 3, SD_P, SD_NV * 3, SIZE_MAX, dev, SD_NF),
                     KW_STATUS_SIZE_OVERFLOW, "mode deviation grid");
        EXPECT_ERROR(kw_subdiv_limit_mode_deviation(&d, &o, 3, SD_P, SD_NV * 3, (size_t)1 << 40, dev, SD_NF),
                     KW_STATUS_SIZE_OVERFLOW, "mode deviation grid");
        for (i = 0; i < SD_NF; i++)
            if (dev[i] != KWT_SENTINEL_DOUBLE) KWT_FAIL("dev[%zu] written by a failing call", i);
        EXPECT_OK(kw_subdiv_limit_mode_deviation(&d, &o, 3, SD_P, SD_NV * 3, 2, dev, SD_NF));
    }
    /* The compatible mode: the same query rules, and a hole has no limit surface. */
    {
        uint32_t hole = 2;
        bool has = true;
        d.holes = &hole;
        d.hole_count = 1;
        if (kw_subdiv_surface_new(&d, &o, KW_SUBDIV_LIMIT_COMPATIBLE, 3, SD_P, SD_NV * 3, &s) != KW_STATUS_OK) {
            KWT_FAIL("kw_subdiv_surface_new (compatible): %s", kwt_last_error());
            return;
        }
        for (i = 0; i < 18; i++) out[i] = KWT_SENTINEL_DOUBLE;
        EXPECT_ERROR(kw_subdiv_surface_evaluate(s, 1, &hole, &u, &v, 0, out, 3), KW_STATUS_NO_LIMIT_SURFACE, "face 2");
        EXPECT_ERROR(kw_subdiv_surface_evaluate(s, 1, &face, &bad, &v, 0, out, 3), KW_STATUS_PARAMETER_OUT_OF_DOMAIN, "1.5");
        EXPECT_ERROR(kw_subdiv_surface_evaluate(s, 1, &face, &u, &nan_v, 0, out, 3), KW_STATUS_PARAMETER_OUT_OF_DOMAIN, "NaN");
        for (i = 0; i < 18; i++)
            if (out[i] != KWT_SENTINEL_DOUBLE) KWT_FAIL("out[%zu] written by a failing call", i);
        EXPECT_OK(kw_subdiv_surface_has_limit(s, hole, &has));
        if (has) KWT_FAIL("a hole reported with a limit surface");
        EXPECT_OK(kw_subdiv_surface_has_limit(s, face, &has));
        if (!has) KWT_FAIL("face 0 reported without a limit surface");
        kw_subdiv_surface_free(s);
    }
}

static void rule_subdiv_null_pointers(void) {
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    kw_subdiv_refiner *r = sd_make();
    kw_subdiv_level_info info;
    size_t v = KWT_SENTINEL_SIZE;
    uint32_t counts[SD_NF2], verts[4 * SD_NF2];
    uint8_t holes[SD_NF2];
    double out[SD_NV2 * SD_W], t1[SD_NV2 * SD_W];
    kw_subdiv_fvar_channel ch = {SD_NC, NULL};
    EXPECT_ERROR(kw_subdiv_options_default(NULL), KW_STATUS_NULL_POINTER, "out");
    EXPECT_SD_NEW_FAILS(KW_STATUS_NULL_POINTER, "desc", NULL, &o, 1);
    EXPECT_SD_NEW_FAILS(KW_STATUS_NULL_POINTER, "options", &d, NULL, 1);
    EXPECT_ERROR(kw_subdiv_refiner_new(&d, &o, 1, NULL), KW_STATUS_NULL_POINTER, "out");
    /* a NULL array with a non-zero count (NULL is fine with a zero count: the fixture) */
    d.face_counts = NULL;
    EXPECT_SD_NEW_FAILS(KW_STATUS_NULL_POINTER, "face_counts", &d, &o, 1);
    d = sd_cube();
    d.face_vertices = NULL;
    EXPECT_SD_NEW_FAILS(KW_STATUS_NULL_POINTER, "face_vertices", &d, &o, 1);
    d = sd_cube();
    d.crease_count = 1;
    EXPECT_SD_NEW_FAILS(KW_STATUS_NULL_POINTER, "crease_vertices", &d, &o, 1);
    d = sd_cube();
    d.corner_count = 1;
    EXPECT_SD_NEW_FAILS(KW_STATUS_NULL_POINTER, "corner_vertices", &d, &o, 1);
    d = sd_cube();
    d.hole_count = 1;
    EXPECT_SD_NEW_FAILS(KW_STATUS_NULL_POINTER, "holes", &d, &o, 1);
    d = sd_cube();
    d.fvar_channel_count = 1;
    EXPECT_SD_NEW_FAILS(KW_STATUS_NULL_POINTER, "fvar_channels", &d, &o, 1);
    d.fvar_channels = &ch;
    EXPECT_SD_NEW_FAILS(KW_STATUS_NULL_POINTER, "value_indices", &d, &o, 1);
    /* NULL handle and NULL outputs of every accessor */
    EXPECT_ERROR(kw_subdiv_refiner_levels(NULL, &v), KW_STATUS_NULL_POINTER, "refiner");
    EXPECT_SIZE_UNTOUCHED(v);
    EXPECT_ERROR(kw_subdiv_refiner_levels(r, NULL), KW_STATUS_NULL_POINTER, "levels");
    memset(&info, 0x5A, sizeof info);
    EXPECT_ERROR(kw_subdiv_refiner_level_info(NULL, 0, &info), KW_STATUS_NULL_POINTER, "refiner");
    if (info.vertex_count != (size_t)0x5A5A5A5A5A5A5A5Aull) KWT_FAIL("info written on failure");
    EXPECT_ERROR(kw_subdiv_refiner_level_info(r, 0, NULL), KW_STATUS_NULL_POINTER, "out");
    sd_fill_u32(counts, SD_NF2);
    sd_fill_u32(verts, 4 * SD_NF2);
    EXPECT_ERROR(kw_subdiv_refiner_level_faces(NULL, 2, counts, SD_NF2, verts, 4 * SD_NF2),
                 KW_STATUS_NULL_POINTER, "refiner");
    EXPECT_ERROR(kw_subdiv_refiner_level_faces(r, 2, NULL, SD_NF2, verts, 4 * SD_NF2),
                 KW_STATUS_NULL_POINTER, "face_counts");
    EXPECT_ERROR(kw_subdiv_refiner_level_faces(r, 2, counts, SD_NF2, NULL, 4 * SD_NF2),
                 KW_STATUS_NULL_POINTER, "face_vertices");
    SD_U32_UNTOUCHED(counts, SD_NF2);
    SD_U32_UNTOUCHED(verts, 4 * SD_NF2);
    memset(holes, 0x5A, sizeof holes);
    EXPECT_ERROR(kw_subdiv_refiner_level_holes(NULL, 2, holes, SD_NF2), KW_STATUS_NULL_POINTER, "refiner");
    EXPECT_ERROR(kw_subdiv_refiner_level_holes(r, 2, NULL, SD_NF2), KW_STATUS_NULL_POINTER, "is_hole");
    if (holes[0] != 0x5A) KWT_FAIL("is_hole written on failure");
    kwt_fill(out, SD_NV2 * SD_W);
    kwt_fill(t1, SD_NV2 * SD_W);
    EXPECT_ERROR(kw_subdiv_refiner_interpolate(NULL, 2, SD_W, SD_P, SD_NV * SD_W, out, SD_NV2 * SD_W),
                 KW_STATUS_NULL_POINTER, "refiner");
    EXPECT_ERROR(kw_subdiv_refiner_interpolate(r, 2, SD_W, NULL, SD_NV * SD_W, out, SD_NV2 * SD_W),
                 KW_STATUS_NULL_POINTER, "base_values");
    EXPECT_ERROR(kw_subdiv_refiner_interpolate(r, 2, SD_W, SD_P, SD_NV * SD_W, NULL, SD_NV2 * SD_W),
                 KW_STATUS_NULL_POINTER, "out");
    KWT_UNTOUCHED(out, SD_NV2 * SD_W);
    EXPECT_OK(kw_subdiv_refiner_interpolate(r, 2, SD_W, SD_P, SD_NV * SD_W, out, SD_NV2 * SD_W));
    EXPECT_ERROR(kw_subdiv_refiner_limit(NULL, SD_W, out, SD_NV2 * SD_W, t1, NULL, NULL, SD_NV2 * SD_W),
                 KW_STATUS_NULL_POINTER, "refiner");
    EXPECT_ERROR(kw_subdiv_refiner_limit(r, SD_W, NULL, SD_NV2 * SD_W, t1, NULL, NULL, SD_NV2 * SD_W),
                 KW_STATUS_NULL_POINTER, "values");
    EXPECT_ERROR(kw_subdiv_refiner_limit(r, SD_W, out, SD_NV2 * SD_W, NULL, NULL, NULL, SD_NV2 * SD_W),
                 KW_STATUS_NULL_POINTER, "positions");
    /* tangents: both or neither */
    {
        double pos[SD_NV2 * SD_W];
        kwt_fill(pos, SD_NV2 * SD_W);
        EXPECT_ERROR(kw_subdiv_refiner_limit(r, SD_W, out, SD_NV2 * SD_W, pos, t1, NULL, SD_NV2 * SD_W),
                     KW_STATUS_NULL_POINTER, "tangents2");
        EXPECT_ERROR(kw_subdiv_refiner_limit(r, SD_W, out, SD_NV2 * SD_W, pos, NULL, t1, SD_NV2 * SD_W),
                     KW_STATUS_NULL_POINTER, "tangents1");
        KWT_UNTOUCHED(pos, SD_NV2 * SD_W);
        KWT_UNTOUCHED(t1, SD_NV2 * SD_W);
        EXPECT_OK(kw_subdiv_refiner_limit(r, SD_W, out, SD_NV2 * SD_W, pos, NULL, NULL, SD_NV2 * SD_W));
    }
    kw_subdiv_refiner_free(NULL); /* no-op */
    kw_subdiv_refiner_free(r);
}

static void rule_subdiv_face_vertex_out_of_range(void) {
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    uint32_t faces[SD_NC];
    memcpy(faces, SD_FACES, sizeof faces);
    faces[9] = SD_NV; /* face 2, corner 1 */
    d.face_vertices = faces;
    EXPECT_SD_NEW_FAILS(KW_STATUS_FACE_VERTEX_OUT_OF_RANGE,
                        "face 2 corner 1: vertex 8 out of range (8 vertices)", &d, &o, 1);
    faces[9] = UINT32_MAX;
    EXPECT_SD_NEW_FAILS(KW_STATUS_FACE_VERTEX_OUT_OF_RANGE, "4294967295", &d, &o, 1);
    d.vertex_count = SD_NV + 1; /* an unused vertex is fine... */
    faces[9] = SD_NV;           /* ...and so is a face using it */
    EXPECT_SD_NEW_OK(&d, &o, 1);
}

static void rule_subdiv_face_too_small(void) {
    static const uint32_t counts[3] = {3, 2, 3}, faces[8] = {0, 1, 2, 2, 3, 1, 3, 2};
    static const uint32_t counts0[2] = {3, 0};
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    d.vertex_count = 4;
    d.face_count = 3;
    d.face_counts = counts;
    d.face_vertices = faces;
    EXPECT_SD_NEW_FAILS(KW_STATUS_FACE_TOO_SMALL, "face 1 has 2 vertices", &d, &o, 1);
    d.face_count = 2;
    d.face_counts = counts0;
    EXPECT_SD_NEW_FAILS(KW_STATUS_FACE_TOO_SMALL, "face 1 has 0 vertices", &d, &o, 1);
    d.face_count = 1; /* the triangle alone */
    EXPECT_SD_NEW_OK(&d, &o, 1);
}

static void rule_subdiv_repeated_face_vertex(void) {
    static const uint32_t counts[1] = {4}, bad[4] = {0, 1, 0, 2}, degenerate[4] = {0, 1, 1, 2};
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    d.vertex_count = 3;
    d.face_count = 1;
    d.face_counts = counts;
    d.face_vertices = bad;
    EXPECT_SD_NEW_FAILS(KW_STATUS_REPEATED_FACE_VERTEX, "face 0 uses vertex 0 more than once", &d, &o, 1);
    /* on request, folded faces are refined as OpenSubdiv refines them */
    d.allow_repeated_vertices = true;
    EXPECT_SD_NEW_OK(&d, &o, 1);
    d.allow_repeated_vertices = false;
    /* repeated next to itself: a degenerate edge, accepted as OpenSubdiv does */
    d.face_vertices = degenerate;
    EXPECT_SD_NEW_OK(&d, &o, 1);
}

static void rule_subdiv_crease_not_an_edge(void) {
    static const uint32_t diagonal[4] = {0, 1, 0, 3}, outside[2] = {0, 9}, edge[2] = {0, 1};
    static const double s[2] = {2, 2};
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    d.crease_count = 2;
    d.crease_vertices = diagonal; /* 0-3 is the diagonal of face 0 */
    d.crease_sharpness = s;
    EXPECT_SD_NEW_FAILS(KW_STATUS_CREASE_NOT_AN_EDGE, "crease 1: vertices 0 and 3 share no edge", &d, &o, 1);
    d.crease_count = 1;
    d.crease_vertices = outside;
    EXPECT_SD_NEW_FAILS(KW_STATUS_CREASE_NOT_AN_EDGE, "vertices 0 and 9", &d, &o, 1);
    d.crease_vertices = edge;
    EXPECT_SD_NEW_OK(&d, &o, 1);
}

static void rule_subdiv_invalid_sharpness(void) {
    static const uint32_t edge[2] = {0, 1}, corner[1] = {5};
    const double neg[1] = {-1}, nan_[1] = {NAN}, zero[1] = {0}, inf[1] = {INFINITY}, ten[1] = {10};
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    d.crease_count = 1;
    d.crease_vertices = edge;
    d.crease_sharpness = neg;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_SHARPNESS, "crease 0: sharpness -1.0 is negative or NaN", &d, &o, 1);
    d.crease_sharpness = nan_;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_SHARPNESS, "NaN", &d, &o, 1);
    d.crease_sharpness = zero;
    EXPECT_SD_NEW_OK(&d, &o, 1);
    d.crease_sharpness = inf;
    EXPECT_SD_NEW_OK(&d, &o, 1);
    d = sd_cube();
    d.corner_count = 1;
    d.corner_vertices = corner;
    d.corner_sharpness = neg;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_SHARPNESS, "corner 0: sharpness -1.0", &d, &o, 1);
    d.corner_sharpness = nan_;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_SHARPNESS, "corner 0: sharpness NaN", &d, &o, 1);
    d.corner_sharpness = ten;
    EXPECT_SD_NEW_OK(&d, &o, 1);
}

static void rule_subdiv_corner_out_of_range(void) {
    static const uint32_t bad[2] = {0, 8}, good[2] = {0, 7};
    static const double s[2] = {3, 3};
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    d.corner_count = 2;
    d.corner_vertices = bad;
    d.corner_sharpness = s;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INDEX_OUT_OF_RANGE, "index 8 out of range (length 8)", &d, &o, 1);
    d.corner_vertices = good;
    EXPECT_SD_NEW_OK(&d, &o, 1);
}

static void rule_subdiv_hole_out_of_range(void) {
    static const uint32_t bad[2] = {0, 6}, good[2] = {0, 5};
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    d.hole_count = 2;
    d.holes = bad;
    EXPECT_SD_NEW_FAILS(KW_STATUS_HOLE_OUT_OF_RANGE, "hole 1: face 6 out of range (6 faces)", &d, &o, 1);
    d.holes = good;
    EXPECT_SD_NEW_OK(&d, &o, 1);
}

static void rule_subdiv_non_triangle_face(void) {
    static const uint32_t counts[2] = {3, 4}, faces[7] = {0, 1, 2, 0, 2, 3, 4};
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    o.scheme = KW_SUBDIV_SCHEME_LOOP;
    EXPECT_SD_NEW_FAILS(KW_STATUS_NON_TRIANGLE_FACE, "loop needs triangles, face 0 has 4 vertices", &d, &o, 1);
    d.vertex_count = 5;
    d.face_count = 2;
    d.face_counts = counts;
    d.face_vertices = faces;
    EXPECT_SD_NEW_FAILS(KW_STATUS_NON_TRIANGLE_FACE, "face 1 has 4 vertices", &d, &o, 1);
    o.scheme = KW_SUBDIV_SCHEME_CATMARK; /* any polygon for Catmull–Clark */
    EXPECT_SD_NEW_OK(&d, &o, 1);
    d.face_count = 1; /* the triangle alone for Loop */
    o.scheme = KW_SUBDIV_SCHEME_LOOP;
    EXPECT_SD_NEW_OK(&d, &o, 1);
}

static void rule_subdiv_fvar_index_out_of_range(void) {
    uint32_t idx[SD_NC];
    kw_subdiv_fvar_channel ch[2];
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    size_t i;
    for (i = 0; i < SD_NC; i++) idx[i] = (uint32_t)i;
    ch[0].value_count = SD_NC;
    ch[0].value_indices = idx;
    ch[1] = ch[0];
    ch[1].value_count = SD_NC - 1; /* index 23 is one past the end */
    d.fvar_channel_count = 2;
    d.fvar_channels = ch;
    EXPECT_SD_NEW_FAILS(KW_STATUS_FVAR_INDEX_OUT_OF_RANGE,
                        "face-varying channel 1 corner 23: value 23 out of range (23 values)", &d, &o, 1);
    ch[1].value_count = SIZE_MAX;
    EXPECT_SD_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, "face-varying values", &d, &o, 1);
    ch[1].value_count = SD_NC;
    EXPECT_SD_NEW_OK(&d, &o, 1);
}

static void rule_subdiv_unknown_option(void) {
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    if (o.scheme != KW_SUBDIV_SCHEME_CATMARK || o.vtx_boundary != KW_VTX_BOUNDARY_EDGE_ONLY ||
        o.fvar_linear != KW_FVAR_LINEAR_ALL || o.creasing != KW_CREASING_UNIFORM ||
        o.triangle_subdivision != KW_TRI_SUB_CATMARK)
        KWT_FAIL("kw_subdiv_options_default: not OpenSubdiv's defaults");
    o.scheme = 3;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_ARGUMENT, "scheme 3 is not one of 0..=2", &d, &o, 1);
    o = sd_options();
    o.vtx_boundary = 3;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_ARGUMENT, "vtx_boundary 3 is not one of 0..=2", &d, &o, 1);
    o = sd_options();
    o.fvar_linear = 6;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_ARGUMENT, "fvar_linear 6 is not one of 0..=5", &d, &o, 1);
    o = sd_options();
    o.creasing = 2;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_ARGUMENT, "creasing 2 is not one of 0..=1", &d, &o, 1);
    o = sd_options();
    o.triangle_subdivision = UINT32_MAX;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_ARGUMENT, "triangle_subdivision 4294967295", &d, &o, 1);
    /* the descriptor's flags are bytes that must be 0 or 1 (an uninitialized one is caught) */
    o = sd_options();
    d.left_handed = 2;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_ARGUMENT, "left_handed is 2, not 0 or 1", &d, &o, 1);
    d.left_handed = 1;
    d.allow_repeated_vertices = 0xA5;
    EXPECT_SD_NEW_FAILS(KW_STATUS_INVALID_ARGUMENT, "allow_repeated_vertices is 165, not 0 or 1", &d,
                        &o, 1);
    d.allow_repeated_vertices = true;
    EXPECT_SD_NEW_OK(&d, &o, 1);
    d = sd_cube();
    /* the largest valid value of every field */
    o.scheme = KW_SUBDIV_SCHEME_BILINEAR;
    o.vtx_boundary = KW_VTX_BOUNDARY_EDGE_AND_CORNER;
    o.fvar_linear = KW_FVAR_LINEAR_ALL;
    o.creasing = KW_CREASING_CHAIKIN;
    o.triangle_subdivision = KW_TRI_SUB_SMOOTH;
    EXPECT_SD_NEW_OK(&d, &o, 1);
}

static void rule_subdiv_too_many_levels(void) {
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    EXPECT_SD_NEW_FAILS(KW_STATUS_TOO_MANY_LEVELS, "11 levels requested, at most 10 allowed", &d, &o, 11);
    EXPECT_SD_NEW_FAILS(KW_STATUS_TOO_MANY_LEVELS, "at most 10", &d, &o, SIZE_MAX);
    EXPECT_SD_NEW_OK(&d, &o, 0);
}

/* Counts that cannot be: rejected before any array is read (the pointers below are to
 * arrays far shorter than the counts, so a read would be caught by ASan/valgrind). */
static void rule_subdiv_size_overflow(void) {
    static const uint32_t tri_counts[1] = {3}, tri[3] = {0, 1, 2};
    static const double s[1] = {1};
    kw_subdiv_topology_desc d = sd_cube();
    kw_subdiv_options o = sd_options();
    enum { G = 64 }; /* a G x G grid of quads */
    uint32_t *gc, *gf;
    size_t i, j;
    d.vertex_count = SIZE_MAX;
    EXPECT_SD_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, "mesh", &d, &o, 1);
    d.vertex_count = (size_t)UINT32_MAX; /* indices are 32-bit: one more than the largest */
    EXPECT_SD_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, "mesh", &d, &o, 1);
    d = sd_cube();
    d.face_count = SIZE_MAX;
    EXPECT_SD_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, "face_counts", &d, &o, 1);
    d.face_count = SIZE_MAX / 8 + 1;
    EXPECT_SD_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, "face_counts", &d, &o, 1);
    d = sd_cube();
    d.crease_count = SIZE_MAX / 2 + 1; /* 2 * count overflows */
    d.crease_vertices = tri;
    d.crease_sharpness = s;
    EXPECT_SD_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, "creases", &d, &o, 1);
    d = sd_cube();
    d.corner_count = SIZE_MAX;
    d.corner_vertices = tri;
    d.corner_sharpness = s;
    EXPECT_SD_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, "corner_vertices", &d, &o, 1);
    d = sd_cube();
    d.hole_count = SIZE_MAX;
    d.holes = tri;
    EXPECT_SD_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, "holes", &d, &o, 1);
    /* One triangle: 3 * 4^9 quads at level 10 is fine. */
    d = sd_cube();
    d.vertex_count = 3;
    d.face_count = 1;
    d.face_counts = tri_counts;
    d.face_vertices = tri;
    EXPECT_SD_NEW_OK(&d, &o, 10);
    /* A 64 x 64 grid: 4096 * 4^10 = 2^34 quads at level 10 (indices are 32-bit), refused
     * before refining; 4096 * 4^4 at level 4 is fine. */
    gc = malloc(G * G * sizeof *gc);
    gf = malloc(4 * G * G * sizeof *gf);
    if (!gc || !gf) exit(1);
    for (j = 0; j < G; j++)
        for (i = 0; i < G; i++) {
            uint32_t v = (uint32_t)(j * (G + 1) + i), *f = gf + 4 * (j * G + i);
            gc[j * G + i] = 4;
            f[0] = v;
            f[1] = v + 1;
            f[2] = v + G + 2;
            f[3] = v + G + 1;
        }
    d.vertex_count = (G + 1) * (G + 1);
    d.face_count = G * G;
    d.face_counts = gc;
    d.face_vertices = gf;
    EXPECT_SD_NEW_FAILS(KW_STATUS_SIZE_OVERFLOW, "refined mesh", &d, &o, 10);
    EXPECT_SD_NEW_OK(&d, &o, 2);
    free(gc);
    free(gf);
}

static void rule_subdiv_level_out_of_range(void) {
    kw_subdiv_refiner *r = sd_make();
    kw_subdiv_level_info info;
    uint32_t counts[SD_NF2], verts[4 * SD_NF2];
    uint8_t holes[SD_NF2];
    double out[SD_NV2 * SD_W * 4];
    size_t n = KWT_SENTINEL_SIZE;
    EXPECT_OK(kw_subdiv_refiner_levels(r, &n));
    if (n != SD_LEVELS) KWT_FAIL("levels %zu", n);
    memset(&info, 0x5A, sizeof info);
    EXPECT_ERROR(kw_subdiv_refiner_level_info(r, SD_LEVELS + 1, &info), KW_STATUS_INDEX_OUT_OF_RANGE,
                 "index 3 out of range (length 3)");
    EXPECT_ERROR(kw_subdiv_refiner_level_info(r, SIZE_MAX, &info), KW_STATUS_INDEX_OUT_OF_RANGE, NULL);
    if (info.vertex_count != (size_t)0x5A5A5A5A5A5A5A5Aull) KWT_FAIL("info written on failure");
    sd_fill_u32(counts, SD_NF2);
    sd_fill_u32(verts, 4 * SD_NF2);
    EXPECT_ERROR(kw_subdiv_refiner_level_faces(r, SD_LEVELS + 1, counts, SD_NF2, verts, 4 * SD_NF2),
                 KW_STATUS_INDEX_OUT_OF_RANGE, "index 3");
    SD_U32_UNTOUCHED(counts, SD_NF2);
    SD_U32_UNTOUCHED(verts, 4 * SD_NF2);
    memset(holes, 0x5A, sizeof holes);
    EXPECT_ERROR(kw_subdiv_refiner_level_holes(r, SD_LEVELS + 1, holes, SD_NF2),
                 KW_STATUS_INDEX_OUT_OF_RANGE, "index 3");
    if (holes[0] != 0x5A) KWT_FAIL("is_hole written on failure");
    kwt_fill(out, SD_NV2 * SD_W * 4);
    EXPECT_ERROR(kw_subdiv_refiner_interpolate(r, SD_LEVELS + 1, SD_W, SD_P, SD_NV * SD_W, out,
                                               SD_NV2 * SD_W * 4),
                 KW_STATUS_INDEX_OUT_OF_RANGE, "index 3");
    KWT_UNTOUCHED(out, SD_NV2 * SD_W * 4);
    EXPECT_OK(kw_subdiv_refiner_level_info(r, SD_LEVELS, &info));
    if (info.vertex_count != SD_NV2 || info.face_count != SD_NF2) KWT_FAIL("level 2 counts");
    kw_subdiv_refiner_free(r);
}

static void rule_subdiv_buffer_too_small(void) {
    kw_subdiv_refiner *r = sd_make();
    uint32_t counts[SD_NF2], verts[4 * SD_NF2];
    uint8_t holes[SD_NF2];
    double vals[SD_NV2 * SD_W], out[SD_NV2 * SD_W], t1[SD_NV2 * SD_W], t2[SD_NV2 * SD_W];
    const size_t nv = SD_NV2 * SD_W;
    EXPECT_OK(kw_subdiv_refiner_interpolate(r, SD_LEVELS, SD_W, SD_P, SD_NV * SD_W, vals, nv));
    sd_fill_u32(counts, SD_NF2);
    sd_fill_u32(verts, 4 * SD_NF2);
    EXPECT_ERROR(kw_subdiv_refiner_level_faces(r, SD_LEVELS, counts, SD_NF2 - 1, verts, 4 * SD_NF2),
                 KW_STATUS_BUFFER_TOO_SMALL, "96 elements needed, 95 provided");
    EXPECT_ERROR(kw_subdiv_refiner_level_faces(r, SD_LEVELS, counts, SD_NF2, verts, 4 * SD_NF2 - 1),
                 KW_STATUS_BUFFER_TOO_SMALL, "384 elements needed, 383 provided");
    SD_U32_UNTOUCHED(counts, SD_NF2);
    SD_U32_UNTOUCHED(verts, 4 * SD_NF2);
    EXPECT_OK(kw_subdiv_refiner_level_faces(r, SD_LEVELS, counts, SD_NF2, verts, 4 * SD_NF2));
    memset(holes, 0x5A, sizeof holes);
    EXPECT_ERROR(kw_subdiv_refiner_level_holes(r, SD_LEVELS, holes, SD_NF2 - 1), KW_STATUS_BUFFER_TOO_SMALL,
                 "96 elements needed");
    if (holes[0] != 0x5A) KWT_FAIL("is_hole written on failure");
    kwt_fill(out, nv);
    EXPECT_ERROR(kw_subdiv_refiner_interpolate(r, SD_LEVELS, SD_W, SD_P, SD_NV * SD_W, out, nv - 1),
                 KW_STATUS_BUFFER_TOO_SMALL, "294 elements needed, 293 provided");
    KWT_UNTOUCHED(out, nv);
    kwt_fill(t1, nv);
    kwt_fill(t2, nv);
    EXPECT_ERROR(kw_subdiv_refiner_limit(r, SD_W, vals, nv, out, NULL, NULL, nv - 1),
                 KW_STATUS_BUFFER_TOO_SMALL, "294 elements needed, 293 provided");
    EXPECT_ERROR(kw_subdiv_refiner_limit(r, SD_W, vals, nv, out, t1, t2, nv - 1), KW_STATUS_BUFFER_TOO_SMALL,
                 "294 elements needed");
    KWT_UNTOUCHED(out, nv);
    KWT_UNTOUCHED(t1, nv);
    KWT_UNTOUCHED(t2, nv);
    EXPECT_OK(kw_subdiv_refiner_limit(r, SD_W, vals, nv, out, t1, t2, nv));
    kw_subdiv_refiner_free(r);
}

static void rule_subdiv_interpolate_invalid(void) {
    kw_subdiv_refiner *r = sd_make();
    double base[SD_NV * SD_W], vals[SD_NV2 * SD_W], out[SD_NV2 * SD_W], t1[SD_NV2 * SD_W],
        t2[SD_NV2 * SD_W];
    const size_t nv = SD_NV2 * SD_W;
    EXPECT_OK(kw_subdiv_refiner_interpolate(r, SD_LEVELS, SD_W, SD_P, SD_NV * SD_W, vals, nv));
    memcpy(base, SD_P, sizeof base);
    base[7] = NAN;
    kwt_fill(out, nv);
    EXPECT_ERROR(kw_subdiv_refiner_interpolate(r, 1, SD_W, base, SD_NV * SD_W, out, nv),
                 KW_STATUS_NON_FINITE, "index 7");
    base[7] = -INFINITY;
    EXPECT_ERROR(kw_subdiv_refiner_interpolate(r, 1, SD_W, base, SD_NV * SD_W, out, nv),
                 KW_STATUS_NON_FINITE, "inf");
    EXPECT_ERROR(kw_subdiv_refiner_interpolate(r, 1, 0, SD_P, SD_NV * SD_W, out, nv),
                 KW_STATUS_INVALID_ARGUMENT, "width must be at least 1");
    EXPECT_ERROR(kw_subdiv_refiner_interpolate(r, 1, SD_W, SD_P, SD_NV * SD_W - 1, out, nv),
                 KW_STATUS_COUNT_MISMATCH, "23 vertex data values given, 24 required");
    EXPECT_ERROR(kw_subdiv_refiner_interpolate(r, 1, SD_W, SD_P, SD_NV * SD_W, out, SIZE_MAX),
                 KW_STATUS_SIZE_OVERFLOW, "out");
    KWT_UNTOUCHED(out, nv);
    /* limit: the same rules on the last level's data */
    memcpy(out, vals, sizeof out);
    out[100] = NAN;
    kwt_fill(t1, nv);
    kwt_fill(t2, nv);
    {
        double pos[SD_NV2 * SD_W];
        kwt_fill(pos, nv);
        EXPECT_ERROR(kw_subdiv_refiner_limit(r, SD_W, out, nv, pos, t1, t2, nv), KW_STATUS_NON_FINITE,
                     "index 100");
        EXPECT_ERROR(kw_subdiv_refiner_limit(r, 0, vals, nv, pos, t1, t2, nv), KW_STATUS_INVALID_ARGUMENT,
                     "width must be at least 1");
        /* base-level data is not last-level data */
        EXPECT_ERROR(kw_subdiv_refiner_limit(r, SD_W, SD_P, SD_NV * SD_W, pos, t1, t2, nv),
                     KW_STATUS_COUNT_MISMATCH, "24 vertex data values given, 294 required");
        KWT_UNTOUCHED(pos, nv);
        KWT_UNTOUCHED(t1, nv);
        KWT_UNTOUCHED(t2, nv);
        EXPECT_OK(kw_subdiv_refiner_limit(r, SD_W, vals, nv, pos, t1, t2, nv));
    }
    kw_subdiv_refiner_free(r);
}

static int u32_untouched(const uint32_t *v, size_t n) {
    size_t i;
    for (i = 0; i < n; i++)
        if (v[i] != 0xA5A5A5A5u) return 0;
    return 1;
}

static void rule_subdiv_stencils_invalid(void) {
    kw_subdiv_refiner *r = stencil_cube();
    uint32_t off[27], idx[512];
    double w[512];
    size_t n_off = KWT_SENTINEL_SIZE, n_ent = KWT_SENTINEL_SIZE, k, sum_n = 0;
    memset(off, 0xA5, sizeof off);
    memset(idx, 0xA5, sizeof idx);
    kwt_fill(w, 512);
    EXPECT_ERROR(kw_subdiv_refiner_stencils(NULL, 1, off, 27, idx, 512, w, 512, &n_off, &n_ent),
                 KW_STATUS_NULL_POINTER, "refiner");
    EXPECT_ERROR(kw_subdiv_refiner_stencils(r, 1, off, 27, idx, 512, w, 512, NULL, &n_ent),
                 KW_STATUS_NULL_POINTER, "needed_offsets");
    EXPECT_ERROR(kw_subdiv_refiner_stencils(r, 1, off, 27, idx, 512, w, 512, &n_off, NULL),
                 KW_STATUS_NULL_POINTER, "needed_entries");
    EXPECT_ERROR(kw_subdiv_refiner_stencils(r, 1, off, 27, NULL, 512, w, 512, &n_off, &n_ent),
                 KW_STATUS_NULL_POINTER, "indices");
    EXPECT_ERROR(kw_subdiv_refiner_stencils(r, 1, off, 27, idx, 512, NULL, 1, &n_off, &n_ent),
                 KW_STATUS_NULL_POINTER, "weights");
    EXPECT_ERROR(kw_subdiv_refiner_stencils(r, 2, off, 27, idx, 512, w, 512, &n_off, &n_ent),
                 KW_STATUS_INDEX_OUT_OF_RANGE, "2");
    EXPECT_SIZE_UNTOUCHED(n_off);
    EXPECT_SIZE_UNTOUCHED(n_ent);
    EXPECT_ERROR(kw_subdiv_refiner_limit_stencils(r, 3, off, 27, idx, 512, w, 512, &n_off, &n_ent),
                 KW_STATUS_INVALID_ARGUMENT, "component");
    EXPECT_SIZE_UNTOUCHED(n_off);
    /* Too small: the sizes are reported, the arrays untouched. 26 stencils: 8 vertex points of
     * valence 3 (1 + 3 + 3 sources), 6 face points (4), 12 edge points (2 + 2 + 2 = 6). */
    EXPECT_ERROR(kw_subdiv_refiner_stencils(r, 1, off, 26, idx, 512, w, 512, &n_off, &n_ent),
                 KW_STATUS_BUFFER_TOO_SMALL, NULL);
    if (n_off != 27 || n_ent != 8 * 7 + 6 * 4 + 12 * 6)
        KWT_FAIL("reported sizes %zu %zu", n_off, n_ent);
    EXPECT_ERROR(kw_subdiv_refiner_stencils(r, 1, off, 27, idx, 512, w, n_ent - 1, &n_off, &n_ent),
                 KW_STATUS_BUFFER_TOO_SMALL, NULL);
    if (!u32_untouched(off, 27) || !u32_untouched(idx, 512)) KWT_FAIL("arrays written on failure");
    KWT_UNTOUCHED(w, 512);
    /* The size query with NULL arrays, then the table. */
    n_off = n_ent = 0;
    EXPECT_ERROR(kw_subdiv_refiner_stencils(r, 1, NULL, 0, NULL, 0, NULL, 0, &n_off, &n_ent),
                 KW_STATUS_BUFFER_TOO_SMALL, NULL);
    EXPECT_OK(kw_subdiv_refiner_stencils(r, 1, off, 27, idx, 512, w, 512, &n_off, &n_ent));
    if (off[0] != 0 || off[26] != n_ent) KWT_FAIL("offsets %u..%u", off[0], off[26]);
    for (k = 0; k < n_ent; k++) sum_n += idx[k] < 8;
    if (sum_n != n_ent) KWT_FAIL("an index is not a base vertex");
    EXPECT_OK(kw_subdiv_refiner_limit_stencils(r, KW_SUBDIV_LIMIT_TANGENT2, off, 27, idx, 512, w, 512,
                                               &n_off, &n_ent));
    kw_subdiv_refiner_free(r);
}

static void rule_subdiv_stencils_apply_invalid(void) {
    kw_subdiv_refiner *r = stencil_cube();
    uint32_t off[27], idx[512];
    double w[512], dst[26 * 3], ref[26 * 3], src[24];
    size_t n_off = 0, n_ent = 0, i;
    EXPECT_OK(kw_subdiv_refiner_stencils(r, 1, off, 27, idx, 512, w, 512, &n_off, &n_ent));
    memcpy(src, STENCIL_CUBE_POINTS, sizeof src);
    kwt_fill(dst, 78);
    EXPECT_ERROR(kw_subdiv_stencils_apply(8, 26, NULL, idx, w, n_ent, 3, src, 24, dst, 78),
                 KW_STATUS_NULL_POINTER, "offsets");
    EXPECT_ERROR(kw_subdiv_stencils_apply(8, 26, off, NULL, w, n_ent, 3, src, 24, dst, 78),
                 KW_STATUS_NULL_POINTER, "indices");
    EXPECT_ERROR(kw_subdiv_stencils_apply(8, 26, off, idx, w, n_ent, 3, NULL, 24, dst, 78),
                 KW_STATUS_NULL_POINTER, "src");
    EXPECT_ERROR(kw_subdiv_stencils_apply(8, 26, off, idx, w, n_ent, 3, src, 24, NULL, 78),
                 KW_STATUS_NULL_POINTER, "dst");
    EXPECT_ERROR(kw_subdiv_stencils_apply(8, 26, off, idx, w, n_ent, 0, src, 24, dst, 78),
                 KW_STATUS_INVALID_ARGUMENT, "width");
    EXPECT_ERROR(kw_subdiv_stencils_apply(8, 26, off, idx, w, n_ent, 3, src, 23, dst, 78),
                 KW_STATUS_COUNT_MISMATCH, "23");
    EXPECT_ERROR(kw_subdiv_stencils_apply(8, 26, off, idx, w, n_ent, 3, src, 24, dst, 77),
                 KW_STATUS_COUNT_MISMATCH, "77");
    EXPECT_ERROR(kw_subdiv_stencils_apply(8, 26, off, idx, w, n_ent - 1, 3, src, 24, dst, 78),
                 KW_STATUS_COUNT_MISMATCH, "indices");
    EXPECT_ERROR(kw_subdiv_stencils_apply(7, 26, off, idx, w, n_ent, 3, src, 21, dst, 78),
                 KW_STATUS_INDEX_OUT_OF_RANGE, "7");
    EXPECT_ERROR(kw_subdiv_stencils_apply(8, SIZE_MAX, off, idx, w, n_ent, 3, src, 24, dst, 78),
                 KW_STATUS_SIZE_OVERFLOW, "offsets");
    off[3] ^= off[4], off[4] ^= off[3], off[3] ^= off[4];
    EXPECT_ERROR(kw_subdiv_stencils_apply(8, 26, off, idx, w, n_ent, 3, src, 24, dst, 78),
                 KW_STATUS_INVALID_ARGUMENT, "decrease");
    off[3] ^= off[4], off[4] ^= off[3], off[3] ^= off[4];
    w[5] = NAN;
    EXPECT_ERROR(kw_subdiv_stencils_apply(8, 26, off, idx, w, n_ent, 3, src, 24, dst, 78),
                 KW_STATUS_NON_FINITE, "weight");
    EXPECT_OK(kw_subdiv_refiner_stencils(r, 1, off, 27, idx, 512, w, 512, &n_off, &n_ent));
    src[4] = INFINITY;
    EXPECT_ERROR(kw_subdiv_stencils_apply(8, 26, off, idx, w, n_ent, 3, src, 24, dst, 78),
                 KW_STATUS_NON_FINITE, NULL);
    KWT_UNTOUCHED(dst, 78);
    src[4] = STENCIL_CUBE_POINTS[4];
    /* The valid neighbour equals interpolation to level 1. */
    EXPECT_OK(kw_subdiv_stencils_apply(8, 26, off, idx, w, n_ent, 3, src, 24, dst, 78));
    EXPECT_OK(kw_subdiv_refiner_interpolate(r, 1, 3, src, 24, ref, 78));
    for (i = 0; i < 78; i++)
        if (fabs(dst[i] - ref[i]) > 1e-15) KWT_FAIL("point %zu: %.17g vs %.17g", i / 3, dst[i], ref[i]);
    kw_subdiv_refiner_free(r);
}

static void rule_subdiv_stencil_table_invalid(void) {
    kw_subdiv_refiner *r = stencil_cube();
    kw_subdiv_stencil_table *const sentinel = (kw_subdiv_stencil_table *)(void *)KWT_SENTINEL_HANDLE;
    kw_subdiv_stencil_table *t = sentinel, *lim = NULL;
    uint32_t off[27], idx[512];
    double w[512], dst[78], ref[78];
    size_t cv = KWT_SENTINEL_SIZE, ns = KWT_SENTINEL_SIZE, ne = KWT_SENTINEL_SIZE, i;
    EXPECT_ERROR(kw_subdiv_stencil_table_new(NULL, 1, &t), KW_STATUS_NULL_POINTER, "refiner");
    EXPECT_ERROR(kw_subdiv_stencil_table_new(r, 1, NULL), KW_STATUS_NULL_POINTER, "out");
    EXPECT_ERROR(kw_subdiv_stencil_table_new(r, 2, &t), KW_STATUS_INDEX_OUT_OF_RANGE, "2");
    EXPECT_ERROR(kw_subdiv_limit_stencil_table_new(r, 3, &t), KW_STATUS_INVALID_ARGUMENT,
                 "component");
    if (t != sentinel) KWT_FAIL("table handle written on failure");
    EXPECT_OK(kw_subdiv_stencil_table_new(r, 1, &t));
    EXPECT_OK(kw_subdiv_limit_stencil_table_new(r, KW_SUBDIV_LIMIT_TANGENT1, &lim));
    EXPECT_ERROR(kw_subdiv_stencil_table_sizes(NULL, &cv, &ns, &ne), KW_STATUS_NULL_POINTER, "table");
    EXPECT_ERROR(kw_subdiv_stencil_table_sizes(t, &cv, NULL, &ne), KW_STATUS_NULL_POINTER,
                 "stencil_count");
    EXPECT_SIZE_UNTOUCHED(cv);
    EXPECT_SIZE_UNTOUCHED(ne);
    EXPECT_OK(kw_subdiv_stencil_table_sizes(t, &cv, &ns, &ne));
    if (cv != 8 || ns != 26 || ne != 152) KWT_FAIL("sizes %zu %zu %zu", cv, ns, ne);
    memset(off, 0xA5, sizeof off);
    memset(idx, 0xA5, sizeof idx);
    kwt_fill(w, 512);
    EXPECT_ERROR(kw_subdiv_stencil_table_arrays(t, off, 26, idx, 512, w, 512),
                 KW_STATUS_BUFFER_TOO_SMALL, NULL);
    EXPECT_ERROR(kw_subdiv_stencil_table_arrays(t, off, 27, idx, 151, w, 512),
                 KW_STATUS_BUFFER_TOO_SMALL, NULL);
    EXPECT_ERROR(kw_subdiv_stencil_table_arrays(t, off, 27, NULL, 512, w, 512),
                 KW_STATUS_NULL_POINTER, "indices");
    if (!u32_untouched(off, 27) || !u32_untouched(idx, 512)) KWT_FAIL("arrays written on failure");
    KWT_UNTOUCHED(w, 512);
    EXPECT_OK(kw_subdiv_stencil_table_arrays(t, off, 27, idx, 512, w, 512));
    kwt_fill(dst, 78);
    EXPECT_ERROR(kw_subdiv_stencil_table_apply(NULL, 3, STENCIL_CUBE_POINTS, 24, dst, 78),
                 KW_STATUS_NULL_POINTER, "table");
    EXPECT_ERROR(kw_subdiv_stencil_table_apply(t, 3, NULL, 24, dst, 78), KW_STATUS_NULL_POINTER, "src");
    EXPECT_ERROR(kw_subdiv_stencil_table_apply(t, 0, STENCIL_CUBE_POINTS, 24, dst, 78),
                 KW_STATUS_INVALID_ARGUMENT, "width");
    EXPECT_ERROR(kw_subdiv_stencil_table_apply(t, 3, STENCIL_CUBE_POINTS, 21, dst, 78),
                 KW_STATUS_COUNT_MISMATCH, "21");
    EXPECT_ERROR(kw_subdiv_stencil_table_apply(t, 3, STENCIL_CUBE_POINTS, 24, dst, 75),
                 KW_STATUS_COUNT_MISMATCH, "75");
    KWT_UNTOUCHED(dst, 78);
    /* The valid neighbour: the handle, the raw rows and interpolation agree. */
    EXPECT_OK(kw_subdiv_stencil_table_apply(t, 3, STENCIL_CUBE_POINTS, 24, dst, 78));
    EXPECT_OK(kw_subdiv_stencils_apply(8, 26, off, idx, w, 152, 3, STENCIL_CUBE_POINTS, 24, ref, 78));
    for (i = 0; i < 78; i++)
        if (dst[i] != ref[i]) KWT_FAIL("value %zu: %.17g vs %.17g", i, dst[i], ref[i]);
    EXPECT_OK(kw_subdiv_refiner_interpolate(r, 1, 3, STENCIL_CUBE_POINTS, 24, ref, 78));
    for (i = 0; i < 78; i++)
        if (fabs(dst[i] - ref[i]) > 1e-15) KWT_FAIL("value %zu: %.17g vs %.17g", i, dst[i], ref[i]);
    kw_subdiv_stencil_table_free(lim);
    kw_subdiv_stencil_table_free(t);
    kw_subdiv_stencil_table_free(NULL);
    kw_subdiv_refiner_free(r);
}

/* ---------------------------------------------------------------------------------------- */
/* Subdivision schemes beyond OpenSubdiv: kw_subdiv_scheme_refine and the kw_subdiv_mesh getters. */

/* The tetrahedron, as a descriptor over static arrays. */
static const uint32_t SCH_COUNTS[4] = {3, 3, 3, 3};
static const uint32_t SCH_VERTS[12] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
static const double SCH_P[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};

static kw_subdiv_topology_desc sch_desc(void) {
    kw_subdiv_topology_desc d;
    memset(&d, 0, sizeof d);
    (void)kw_subdiv_topology_desc_default(&d);
    d.vertex_count = 4;
    d.face_count = 4;
    d.face_counts = SCH_COUNTS;
    d.face_vertices = SCH_VERTS;
    return d;
}

/* A failing kw_subdiv_scheme_refine must leave *out alone. */
#define EXPECT_SCHEME_FAILS(desc, scheme, levels, width, pts, n, want, substr)                  \
    do {                                                                                       \
        kw_subdiv_mesh *out_ = (kw_subdiv_mesh *)(void *)KWT_SENTINEL_HANDLE;                  \
        EXPECT_ERROR(kw_subdiv_scheme_refine((desc), (scheme), (levels), (width), (pts), (n), \
                                             &out_),                                           \
                     (want), (substr));                                                        \
        if (out_ != (kw_subdiv_mesh *)(void *)KWT_SENTINEL_HANDLE) {                           \
            KWT_FAIL("kw_subdiv_scheme_refine wrote *out on failure");                         \
        }                                                                                      \
    } while (0)

static void rule_subdiv_scheme_refine_invalid(void) {
    kw_subdiv_topology_desc d = sch_desc();
    const uint32_t quad_counts[1] = {4};
    const uint32_t quad_verts[4] = {0, 1, 2, 3};
    const uint32_t pent_counts[1] = {5};
    const uint32_t pent_verts[5] = {0, 1, 2, 3, 4};
    const uint32_t crease_v[2] = {0, 1};
    const double crease_s[1] = {2.5};
    const uint32_t bad_verts[12] = {0, 2, 1, 0, 1, 3, 1, 2, 9, 0, 3, 2};
    double nan_p[12];
    uint32_t s;
    memcpy(nan_p, SCH_P, sizeof nan_p);
    nan_p[5] = NAN;
    EXPECT_SCHEME_FAILS(NULL, KW_SUBDIV_SCHEME_SQRT3, 1, 3, SCH_P, 12, KW_STATUS_NULL_POINTER, "desc");
    EXPECT_ERROR(kw_subdiv_scheme_refine(&d, KW_SUBDIV_SCHEME_SQRT3, 1, 3, SCH_P, 12, NULL),
                 KW_STATUS_NULL_POINTER, "out");
    EXPECT_SCHEME_FAILS(&d, KW_SUBDIV_SCHEME_SQRT3, 1, 3, NULL, 12, KW_STATUS_NULL_POINTER, "points");
    EXPECT_SCHEME_FAILS(&d, KW_SUBDIV_SCHEME_CATMARK, 1, 3, SCH_P, 12, KW_STATUS_INVALID_ARGUMENT,
                        "scheme 0");
    EXPECT_SCHEME_FAILS(&d, 6, 1, 3, SCH_P, 12, KW_STATUS_INVALID_ARGUMENT, "scheme 6");
    {
        kw_subdiv_topology_desc old = d;
        old.struct_size = sizeof old - 1;
        EXPECT_SCHEME_FAILS(&old, KW_SUBDIV_SCHEME_SQRT3, 1, 3, SCH_P, 12, KW_STATUS_INVALID_ARGUMENT,
                            "struct_size");
    }
    for (s = KW_SUBDIV_SCHEME_SQRT3; s <= KW_SUBDIV_SCHEME_CENTROID; s++) {
        kw_subdiv_topology_desc q = d;
        EXPECT_SCHEME_FAILS(&d, s, 1, 3, SCH_P, 11, KW_STATUS_COUNT_MISMATCH, "12");
        EXPECT_SCHEME_FAILS(&d, s, 1, 3, nan_p, 12, KW_STATUS_NON_FINITE, "5");
        EXPECT_SCHEME_FAILS(&d, s, 11, 3, SCH_P, 12, KW_STATUS_TOO_MANY_LEVELS, "11");
        EXPECT_SCHEME_FAILS(&d, s, 1, 0, SCH_P, 0, KW_STATUS_INVALID_ARGUMENT, "width");
        q.face_vertices = bad_verts;
        EXPECT_SCHEME_FAILS(&q, s, 1, 3, SCH_P, 12, KW_STATUS_FACE_VERTEX_OUT_OF_RANGE, "9");
        q = d;
        q.crease_count = 1;
        q.crease_vertices = crease_v;
        q.crease_sharpness = crease_s;
        EXPECT_SCHEME_FAILS(&q, s, 1, 3, SCH_P, 12, KW_STATUS_INVALID_ARGUMENT, "crease 0 has 2.5");
    }
    /* Triangles only for sqrt3 and butterfly; triangles and quads for centroid. */
    d.face_count = 1;
    d.face_counts = quad_counts;
    d.face_vertices = quad_verts;
    EXPECT_SCHEME_FAILS(&d, KW_SUBDIV_SCHEME_SQRT3, 1, 3, SCH_P, 12, KW_STATUS_NON_TRIANGLE_FACE,
                        "sqrt3");
    EXPECT_SCHEME_FAILS(&d, KW_SUBDIV_SCHEME_BUTTERFLY, 1, 3, SCH_P, 12, KW_STATUS_NON_TRIANGLE_FACE,
                        "butterfly");
    d.vertex_count = 5;
    d.face_counts = pent_counts;
    d.face_vertices = pent_verts;
    EXPECT_SCHEME_FAILS(&d, KW_SUBDIV_SCHEME_CENTROID, 1, 1, SCH_P, 5, KW_STATUS_INVALID_ARGUMENT,
                        "face 0 has 5");
}

static void rule_subdiv_mesh_getters_invalid(void) {
    kw_subdiv_topology_desc d = sch_desc();
    kw_subdiv_mesh *m = NULL;
    kw_subdiv_mesh_counts info;
    uint32_t counts[12], verts[36];
    double pts[64];
    size_t i;
    EXPECT_OK(kw_subdiv_scheme_refine(&d, KW_SUBDIV_SCHEME_SQRT3, 1, 3, SCH_P, 12, &m));
    EXPECT_OK(kw_subdiv_mesh_info(m, &info));
    if (info.vertex_count != 8 || info.face_count != 12 || info.face_vertex_count != 36 || info.width != 3)
        KWT_FAIL("sqrt3 tetrahedron: %zu vertices, %zu faces", info.vertex_count, info.face_count);
    EXPECT_ERROR(kw_subdiv_mesh_info(NULL, &info), KW_STATUS_NULL_POINTER, "mesh");
    EXPECT_ERROR(kw_subdiv_mesh_info(m, NULL), KW_STATUS_NULL_POINTER, "out");
    /* Buffers one short: nothing written. */
    for (i = 0; i < 12; i++) counts[i] = 0xA5A5A5A5u;
    for (i = 0; i < 36; i++) verts[i] = 0xA5A5A5A5u;
    EXPECT_ERROR(kw_subdiv_mesh_faces(m, counts, 11, verts, 36), KW_STATUS_BUFFER_TOO_SMALL, "12");
    EXPECT_ERROR(kw_subdiv_mesh_faces(m, counts, 12, verts, 35), KW_STATUS_BUFFER_TOO_SMALL, "36");
    for (i = 0; i < 12; i++)
        if (counts[i] != 0xA5A5A5A5u) KWT_FAIL("face_counts[%zu] written on failure", i);
    for (i = 0; i < 36; i++)
        if (verts[i] != 0xA5A5A5A5u) KWT_FAIL("face_vertices[%zu] written on failure", i);
    EXPECT_ERROR(kw_subdiv_mesh_faces(NULL, counts, 12, verts, 36), KW_STATUS_NULL_POINTER, "mesh");
    EXPECT_ERROR(kw_subdiv_mesh_faces(m, NULL, 12, verts, 36), KW_STATUS_NULL_POINTER, "face_counts");
    EXPECT_ERROR(kw_subdiv_mesh_faces(m, counts, 12, NULL, 36), KW_STATUS_NULL_POINTER, "face_vertices");
    EXPECT_OK(kw_subdiv_mesh_faces(m, counts, 12, verts, 36));
    kwt_fill(pts, 64);
    EXPECT_ERROR(kw_subdiv_mesh_points(m, pts, 23), KW_STATUS_BUFFER_TOO_SMALL, "24");
    KWT_UNTOUCHED(pts, 64);
    EXPECT_ERROR(kw_subdiv_mesh_points(NULL, pts, 64), KW_STATUS_NULL_POINTER, "mesh");
    EXPECT_ERROR(kw_subdiv_mesh_points(m, NULL, 64), KW_STATUS_NULL_POINTER, "out");
    EXPECT_OK(kw_subdiv_mesh_points(m, pts, 64));
    /* Old vertices are smoothed: vertex 0 (valence 3) moves off the origin. */
    if (pts[0] == 0.0 && pts[1] == 0.0 && pts[2] == 0.0) KWT_FAIL("vertex 0 did not move");
    kw_subdiv_mesh_free(m);
    kw_subdiv_mesh_free(NULL);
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
    RULE(subdivision),
    /* Subdivision analysis and midpoint refinement. */
    RULE(mask_analysis),
    RULE(refine_midpoints),
    RULE(interpolate),
    RULE(geometry),
    RULE(frenet_frame_nd),
    RULE(curve_shortening_flow),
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
    RULE(null_unary_ops),
    RULE(null_refine),
    RULE(null_remove_knot),
    RULE(remove_knot_needs_positive_weight),
    RULE(null_split),
    RULE(null_to_bezier),
    RULE(null_list),
    RULE(null_list_free),
    RULE(null_conics),
    RULE(list_index_out_of_range),
    RULE(list_get_outlives_list),
    RULE(insert_knot_out_of_domain),
    RULE(insert_knot_multiplicity),
    RULE(insert_knot_times_huge),
    RULE(refine_decreasing),
    RULE(refine_out_of_domain),
    RULE(refine_multiplicity),
    RULE(size_overflow_refine),
    RULE(size_limit_refine),
    RULE(remove_knot_tolerance),
    RULE(remove_knot_not_found),
    RULE(remove_knot_multiplicity_exceeded),
    RULE(elevate_degree_limit),
    RULE(elevate_degree_times_huge),
    RULE(split_out_of_domain),
    RULE(segment_empty),
    RULE(segment_out_of_domain),
    RULE(reparameterize_invalid),
    RULE(extreme_domains),
    RULE(circle_invalid),
    RULE(ellipse_arc_invalid),
    RULE(conic_arc_invalid),
    RULE(conic_direction_scale),
    /* Bezier curves */
    RULE(bezier_new_invalid),
    RULE(bezier_null_handles),
    RULE(bezier_evaluate_invalid),
    RULE(bezier_blossom_invalid),
    RULE(bezier_split_segment_invalid),
    RULE(bezier_elevate_reduce_invalid),
    RULE(bezier_nurbs_conversion_invalid),
    RULE(bezier_basis_invalid),
    /* interpolation */
    RULE(interp_lagrange),
    RULE(interp_neville),
    RULE(interp_hermite),
    RULE(interp_catmull_rom),
    RULE(interp_cubic_spline),
    /* fitting and arc-length reparameterization */
    RULE(interpolate_tangents),
    RULE(approximate),
    RULE(approximate_tolerance),
    RULE(arc_length_params),
    RULE(arc_length_reparameterize),
    /* batch curvature */
    RULE(curvature_many_invalid),
    /* subdivision surfaces (kw_subdiv_refiner) */
    RULE(subdiv_struct_size),
    RULE(subdiv_surface),
    RULE(subdiv_null_pointers),
    RULE(subdiv_face_vertex_out_of_range),
    RULE(subdiv_face_too_small),
    RULE(subdiv_repeated_face_vertex),
    RULE(subdiv_crease_not_an_edge),
    RULE(subdiv_invalid_sharpness),
    RULE(subdiv_corner_out_of_range),
    RULE(subdiv_hole_out_of_range),
    RULE(subdiv_non_triangle_face),
    RULE(subdiv_fvar_index_out_of_range),
    RULE(subdiv_unknown_option),
    RULE(subdiv_too_many_levels),
    RULE(subdiv_size_overflow),
    RULE(subdiv_level_out_of_range),
    RULE(subdiv_buffer_too_small),
    RULE(subdiv_interpolate_invalid),
    /* subdivision schemes beyond OpenSubdiv (sqrt3, butterfly, centroid) */
    RULE(subdiv_scheme_refine_invalid),
    RULE(subdiv_mesh_getters_invalid),
    /* subdivision stencil tables */
    RULE(subdiv_stencils_invalid),
    RULE(subdiv_stencils_apply_invalid),
    RULE(subdiv_stencil_table_invalid),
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
