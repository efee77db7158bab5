/*
 * Small helpers shared by the C ABI tests: failure reporting, last-error access and sentinel
 * checks. Header-only (static functions) so every test stays one translation unit.
 */
#ifndef KW_TEST_H
#define KW_TEST_H

#include "knotwork.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int kwt_failures = 0;

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static inline void kwt_fail(const char *file, int line, const char *fmt, ...) {
    va_list ap;
    if (++kwt_failures > 50) {
        if (kwt_failures == 51) fprintf(stderr, "(further failures are counted, not printed)\n");
        return;
    }
    fprintf(stderr, "%s:%d: FAIL: ", file, line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

#define KWT_FAIL(...) kwt_fail(__FILE__, __LINE__, __VA_ARGS__)
#define KWT_CHECK(cond)                                  \
    do {                                                 \
        if (!(cond)) KWT_FAIL("check failed: %s", #cond); \
    } while (0)

/* The thread's last error message, copied into a static buffer ("" if it cannot be read). */
static inline const char *kwt_last_error(void) {
    static char buf[4096];
    size_t needed = 0;
    kw_status st = kw_last_error_message(buf, sizeof buf, &needed);
    if (st != KW_STATUS_OK) {
        KWT_FAIL("kw_last_error_message: %s (needed %zu)", kw_status_str(st), needed);
        buf[0] = '\0';
    } else if (needed != strlen(buf) + 1) {
        KWT_FAIL("kw_last_error_message: needed %zu but message length is %zu", needed,
                 strlen(buf));
    }
    return buf;
}

/* Requires the call's status to be `want` (printing both names and the message otherwise). */
#define KWT_STATUS(call, want) kwt_status(__FILE__, __LINE__, #call, (call), (want))
static inline int kwt_status(const char *file, int line, const char *what, kw_status got,
                      kw_status want) {
    if (got == want) return 1;
    kwt_fail(file, line, "%s returned %s (%d), expected %s (%d); last error: \"%s\"", what,
             kw_status_str((int32_t)got), (int)got, kw_status_str((int32_t)want), (int)want,
             got != KW_STATUS_OK ? kwt_last_error() : "");
    return 0;
}

/* Whether `number` occurs in `s` as a whole decimal token (not part of a longer number). */
static inline int kwt_has_number(const char *s, size_t number) {
    char digits[32];
    size_t n;
    const char *p = s;
    snprintf(digits, sizeof digits, "%zu", number);
    n = strlen(digits);
    while ((p = strstr(p, digits)) != NULL) {
        int before = p > s && p[-1] >= '0' && p[-1] <= '9';
        int after = p[n] >= '0' && p[n] <= '9';
        if (!before && !after) return 1;
        p++;
    }
    return 0;
}

/* Sentinels: values no successful or failing call may leave behind unless it wrote them. */
#define KWT_SENTINEL_DOUBLE (-7.0e77)
#define KWT_SENTINEL_SIZE ((size_t)0xA5A5A5A5u)
static inline kw_nurbs_curve *kwt_sentinel_handle(void) {
    static char object;
    return (kw_nurbs_curve *)(void *)&object;
}
#define KWT_SENTINEL_HANDLE (kwt_sentinel_handle())
static inline kw_nurbs_curve_list *kwt_sentinel_list(void) {
    static char object;
    return (kw_nurbs_curve_list *)(void *)&object;
}
#define KWT_SENTINEL_LIST (kwt_sentinel_list())

static inline void kwt_fill(double *buf, size_t n) {
    size_t i;
    for (i = 0; i < n; i++) buf[i] = KWT_SENTINEL_DOUBLE;
}

/* Index of the first element of `buf[0..n]` that is not the sentinel, or n. */
static inline size_t kwt_first_written(const double *buf, size_t n) {
    const double s = KWT_SENTINEL_DOUBLE;
    size_t i;
    for (i = 0; i < n; i++)
        if (memcmp(&buf[i], &s, sizeof s) != 0) return i;
    return n;
}

#define KWT_UNTOUCHED(buf, n)                                                            \
    do {                                                                                 \
        size_t kwt_i_ = kwt_first_written((buf), (n));                                   \
        if (kwt_i_ != (size_t)(n))                                                       \
            KWT_FAIL("%s[%zu] was written (%g) by a failing call", #buf, kwt_i_, (buf)[kwt_i_]); \
    } while (0)

#endif /* KW_TEST_H */
