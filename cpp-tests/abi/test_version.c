/* Version and status-name queries: KW_ABI_VERSION == kw_abi_version(); kw_version_string() is
 * "MAJOR.MINOR.PATCH" from the header macros; every status has its documented value and
 * kw_status_str names it exactly; any other code gives "KW_STATUS_UNKNOWN". */
#include "kw_test.h"

#include <limits.h>
#include <stdint.h>

/* Name and numeric value of every status: the values are ABI (codes are never reused), so they
 * are pinned here, not only taken from the header. */
#define NAMED(s, v) {s, #s, v}
static const struct {
    kw_status code;
    const char *name;
    int value;
} STATUSES[] = {
    NAMED(KW_STATUS_OK, 0),
    NAMED(KW_STATUS_NULL_POINTER, 100),
    NAMED(KW_STATUS_BUFFER_TOO_SMALL, 101),
    NAMED(KW_STATUS_SIZE_OVERFLOW, 102),
    NAMED(KW_STATUS_ALLOCATION_FAILED, 103),
    NAMED(KW_STATUS_INVALID_ARGUMENT, 104),
    NAMED(KW_STATUS_COUNT_MISMATCH, 105),
    NAMED(KW_STATUS_NON_FINITE, 106),
    NAMED(KW_STATUS_PARAMETER_OUT_OF_DOMAIN, 107),
    NAMED(KW_STATUS_RESULT_NOT_FINITE, 108),
    NAMED(KW_STATUS_INDEX_OUT_OF_RANGE, 109),
    NAMED(KW_STATUS_UNSUPPORTED, 110),
    NAMED(KW_STATUS_INVALID_DIMENSION, 200),
    NAMED(KW_STATUS_INVALID_DEGREE, 201),
    NAMED(KW_STATUS_KNOT_COUNT_MISMATCH, 202),
    NAMED(KW_STATUS_TOO_FEW_CONTROL_POINTS, 203),
    NAMED(KW_STATUS_KNOTS_DECREASING, 204),
    NAMED(KW_STATUS_KNOT_MULTIPLICITY, 205),
    NAMED(KW_STATUS_INVALID_WEIGHT, 206),
    NAMED(KW_STATUS_EMPTY_DOMAIN, 207),
    NAMED(KW_STATUS_INVALID_TOLERANCE, 300),
    NAMED(KW_STATUS_KNOT_NOT_FOUND, 301),
    NAMED(KW_STATUS_MULTIPLICITY_EXCEEDED, 302),
    NAMED(KW_STATUS_REPEATED_PARAMETER, 303),
    NAMED(KW_STATUS_COINCIDENT_POINTS, 304),
    NAMED(KW_STATUS_TOO_MANY_LEVELS, 305),
    NAMED(KW_STATUS_NOT_CONVERGED, 306),
    NAMED(KW_STATUS_ILL_CONDITIONED, 307),
    NAMED(KW_STATUS_FACE_VERTEX_OUT_OF_RANGE, 400),
    NAMED(KW_STATUS_FACE_TOO_SMALL, 401),
    NAMED(KW_STATUS_REPEATED_FACE_VERTEX, 402),
    NAMED(KW_STATUS_CREASE_NOT_AN_EDGE, 403),
    NAMED(KW_STATUS_INVALID_SHARPNESS, 404),
    NAMED(KW_STATUS_HOLE_OUT_OF_RANGE, 405),
    NAMED(KW_STATUS_NON_TRIANGLE_FACE, 406),
    NAMED(KW_STATUS_FVAR_INDEX_OUT_OF_RANGE, 407),
    NAMED(KW_STATUS_PARSE_ERROR, 408),
    NAMED(KW_STATUS_IO_ERROR, 409),
    NAMED(KW_STATUS_NO_LIMIT_SURFACE, 410),
    NAMED(KW_STATUS_PANIC, 900),
};
enum { N_STATUSES = sizeof STATUSES / sizeof STATUSES[0] };

static int is_status(int32_t code) {
    size_t i;
    for (i = 0; i < N_STATUSES; i++)
        if ((int32_t)STATUSES[i].code == code) return 1;
    return 0;
}

int main(void) {
    char expected[64];
    const char *v = kw_version_string();
    size_t i;
    int32_t code;

    /* ABI revision */
    if (kw_abi_version() != KW_ABI_VERSION)
        KWT_FAIL("kw_abi_version() = %u, header KW_ABI_VERSION = %u", (unsigned)kw_abi_version(),
                 (unsigned)KW_ABI_VERSION);

    /* version string */
    snprintf(expected, sizeof expected, "%d.%d.%d", KW_VERSION_MAJOR, KW_VERSION_MINOR,
             KW_VERSION_PATCH);
    if (v == NULL)
        KWT_FAIL("kw_version_string() returned NULL");
    else if (strcmp(v, expected) != 0)
        KWT_FAIL("kw_version_string() = \"%s\", macros give \"%s\"", v, expected);
    else if (kw_version_string() != v)
        KWT_FAIL("kw_version_string() is not a static string");
    printf("version %s, ABI %u\n", v ? v : "(null)", (unsigned)kw_abi_version());

    /* every status has its documented value, its exact name, and a static one */
    for (i = 0; i < N_STATUSES; i++) {
        if ((int)STATUSES[i].code != STATUSES[i].value)
            KWT_FAIL("%s = %d in the header, expected %d", STATUSES[i].name,
                     (int)STATUSES[i].code, STATUSES[i].value);
        const char *s = kw_status_str((int32_t)STATUSES[i].code);
        if (s == NULL || strcmp(s, STATUSES[i].name) != 0)
            KWT_FAIL("kw_status_str(%d) = \"%s\", expected \"%s\"", (int)STATUSES[i].code,
                     s ? s : "(null)", STATUSES[i].name);
        else if (kw_status_str((int32_t)STATUSES[i].code) != s)
            KWT_FAIL("kw_status_str(%d) is not a static string", (int)STATUSES[i].code);
    }

    /* every other code in and around the used blocks is unknown, as are the extremes */
    for (code = -2; code <= 1000; code++) {
        const char *s;
        if (is_status(code)) continue;
        s = kw_status_str(code);
        if (s == NULL || strcmp(s, "KW_STATUS_UNKNOWN") != 0)
            KWT_FAIL("kw_status_str(%d) = \"%s\", expected \"KW_STATUS_UNKNOWN\"", (int)code,
                     s ? s : "(null)");
    }
    {
        const int32_t extremes[4] = {INT32_MIN, INT32_MIN + 1, INT32_MAX, -100};
        for (i = 0; i < 4; i++) {
            const char *s = kw_status_str(extremes[i]);
            if (s == NULL || strcmp(s, "KW_STATUS_UNKNOWN") != 0)
                KWT_FAIL("kw_status_str(%d) = \"%s\"", (int)extremes[i], s ? s : "(null)");
        }
    }
    /* the name queries record no error */
    {
        size_t needed = KWT_SENTINEL_SIZE;
        kw_status st = kw_last_error_message(NULL, 0, &needed);
        if (st != KW_STATUS_BUFFER_TOO_SMALL || needed != 1)
            KWT_FAIL("fresh thread: last error should be empty (needed 1), got %s, needed %zu",
                     kw_status_str(st), needed);
    }

    if (kwt_failures) {
        fprintf(stderr, "%d failures\n", kwt_failures);
        return 1;
    }
    printf("%d statuses named, unknown codes -2..1000 and extremes checked\n", (int)N_STATUSES);
    return 0;
}
