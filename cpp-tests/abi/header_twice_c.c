/* Second C translation unit for the all-C variant of the double-inclusion test. */
#include "knotwork.h"
#include "knotwork.h"

int header_twice_b(void);

int header_twice_b(void) {
    kw_nurbs_curve_free(NULL);
    return (int)kw_abi_version();
}
