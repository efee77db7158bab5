/* Included twice in one translation unit (the include guard must make the second a no-op), and
 * also included by header_twice_b.cpp, linked into the same program: a definition in the
 * header (variable, non-inline function) would fail to link twice. */
#include "knotwork.h"
#include "knotwork.h"

#include <stdio.h>

int header_twice_b(void);

int main(void) {
    int from_b = header_twice_b();
    if (from_b != (int)KW_ABI_VERSION || kw_abi_version() != KW_ABI_VERSION) {
        fprintf(stderr, "FAIL: ABI version %d (C++ TU) / %u (library), header %d\n", from_b,
                (unsigned)kw_abi_version(), (int)KW_ABI_VERSION);
        return 1;
    }
    printf("header included twice in a C and a C++ TU: ok (ABI %u)\n", (unsigned)kw_abi_version());
    return 0;
}
