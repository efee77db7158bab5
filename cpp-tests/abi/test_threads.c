/*
 * Threads: one immutable curve read by several threads at once (evaluate, derivatives,
 * accessors, clone/free), each thread also provoking its own errors, whose message must be the
 * thread's own (kw_last_error_message is thread-local). Also the multi-threaded batch path of
 * kw_nurbs_curve_evaluate_many (above 16384 parameters) against per-point evaluation.
 */
#define _POSIX_C_SOURCE 200809L
#include "kw_test.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>

enum { NTHREADS = 4, ITER = 300, NBATCH = 40000 };

static const double KNOTS[12] = {0, 0, 0, .25, .25, .5, .5, .75, .75, 1, 1, 1};
static const double POINTS[18] = {1, 0, 1, 1, 0, 1, -1, 1, -1, 0, -1, -1, 0, -1, 1, -1, 1, 0};
static const double S = 0.70710678118654752440;

typedef struct {
    const kw_nurbs_curve *curve;
    size_t id;
    int failures;
    double reference[2];
} job;

static void *worker(void *arg) {
    job *j = arg;
    size_t i;
    char expected[64], msg[512];
    for (i = 0; i < ITER; i++) {
        double p[2], d[4], t = (double)(i % 101) / 100.0;
        size_t needed = 0, deg = 0;
        kw_nurbs_curve *clone = NULL;
        /* a thread-specific error: dimension 10 + id */
        kw_status st = kw_nurbs_curve_new(10 + j->id, 2, KNOTS, 12, POINTS, 9, NULL, 0, &clone);
        if (st != KW_STATUS_INVALID_DIMENSION || clone != NULL) j->failures++;
        if (kw_nurbs_curve_evaluate(j->curve, t, p, 2) != KW_STATUS_OK) j->failures++;
        if (kw_nurbs_curve_derivatives(j->curve, t, 1, d, 4) != KW_STATUS_OK) j->failures++;
        /* derivatives[0] is the point, up to rounding: for a rational curve evaluate multiplies
         * by 1/w, derivatives divides by w, so the two may differ in the last bit */
        if (fabs(p[0] - d[0]) > 4e-16 || fabs(p[1] - d[1]) > 4e-16) j->failures++;
        if (kw_nurbs_curve_degree(j->curve, &deg) != KW_STATUS_OK || deg != 2) j->failures++;
        if (kw_nurbs_curve_clone(j->curve, &clone) != KW_STATUS_OK) j->failures++;
        if (kw_nurbs_curve_evaluate(clone, 0.125, p, 2) != KW_STATUS_OK ||
            p[0] != j->reference[0] || p[1] != j->reference[1])
            j->failures++;
        kw_nurbs_curve_free(clone);
        /* the message is still this thread's own, whatever the others did meanwhile */
        snprintf(expected, sizeof expected, "dimension %zu ", 10 + j->id);
        if (kw_last_error_message(msg, sizeof msg, &needed) != KW_STATUS_OK ||
            strstr(msg, expected) == NULL) {
            if (j->failures < 5) fprintf(stderr, "thread %zu: message \"%s\"\n", j->id, msg);
            j->failures++;
        }
    }
    return NULL;
}

int main(void) {
    const double w[9] = {1, S, 1, S, 1, S, 1, S, 1};
    kw_nurbs_curve *c = NULL;
    pthread_t th[NTHREADS];
    job jobs[NTHREADS];
    double ref[2];
    size_t i;
    if (!KWT_STATUS(kw_nurbs_curve_new(2, 2, KNOTS, 12, POINTS, 9, w, 9, &c), KW_STATUS_OK))
        return 1;
    if (!KWT_STATUS(kw_nurbs_curve_evaluate(c, 0.125, ref, 2), KW_STATUS_OK)) return 1;

    for (i = 0; i < NTHREADS; i++) {
        jobs[i].curve = c;
        jobs[i].id = i;
        jobs[i].failures = 0;
        jobs[i].reference[0] = ref[0];
        jobs[i].reference[1] = ref[1];
        if (pthread_create(&th[i], NULL, worker, &jobs[i]) != 0) {
            KWT_FAIL("pthread_create failed");
            return 1;
        }
    }
    for (i = 0; i < NTHREADS; i++) {
        pthread_join(th[i], NULL);
        if (jobs[i].failures) KWT_FAIL("thread %zu: %d failures", i, jobs[i].failures);
    }

    /* the parallel batch path equals per-point evaluation, bit for bit */
    {
        double *params = malloc(NBATCH * sizeof *params);
        double *out = malloc(2 * NBATCH * sizeof *out);
        size_t bad = 0;
        if (!params || !out) return 1;
        for (i = 0; i < NBATCH; i++) params[i] = (double)((i * 7919) % NBATCH) / (NBATCH - 1);
        if (KWT_STATUS(kw_nurbs_curve_evaluate_many(c, params, NBATCH, out, 2 * NBATCH),
                       KW_STATUS_OK)) {
            for (i = 0; i < NBATCH; i++) {
                double p[2];
                if (kw_nurbs_curve_evaluate(c, params[i], p, 2) != KW_STATUS_OK ||
                    p[0] != out[2 * i] || p[1] != out[2 * i + 1])
                    bad++;
            }
            if (bad) KWT_FAIL("evaluate_many (%d params) differs from evaluate at %zu params",
                              (int)NBATCH, bad);
        }
        /* one bad parameter at the end of a large batch: nothing written */
        params[NBATCH - 1] = 1.5;
        kwt_fill(out, 2 * NBATCH);
        (void)KWT_STATUS(kw_nurbs_curve_evaluate_many(c, params, NBATCH, out, 2 * NBATCH),
                         KW_STATUS_PARAMETER_OUT_OF_DOMAIN);
        KWT_UNTOUCHED(out, 2 * NBATCH);
        free(params);
        free(out);
    }
    kw_nurbs_curve_free(c);
    if (kwt_failures) {
        fprintf(stderr, "%d failures\n", kwt_failures);
        return 1;
    }
    printf("threads: %d threads x %d iterations, batch of %d: all checks passed\n", NTHREADS, ITER,
           NBATCH);
    return 0;
}
