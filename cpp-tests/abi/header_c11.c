/* The header compiles alone as C11 with -Wall -Wextra -Wpedantic -Werror: nothing but
 * knotwork.h is included, so a missing include or a non-C11 construct in it fails the build. */
#include "knotwork.h"

_Static_assert(KW_ABI_VERSION >= 1, "ABI version");
_Static_assert(KW_STATUS_OK == 0, "KW_STATUS_OK is 0");
_Static_assert(sizeof(enum kw_status) == sizeof(int), "kw_status has the size of int");

int main(void) {
    enum kw_status st = KW_STATUS_OK;
    kw_nurbs_curve *curve = NULL;
    kw_nurbs_curve_free(curve); /* links against the library */
    return (st == KW_STATUS_OK && kw_abi_version() == KW_ABI_VERSION) ? 0 : 1;
}
