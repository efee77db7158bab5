// Second translation unit (C++), also including the header twice.
#include "knotwork.h"
#include "knotwork.h"

extern "C" int header_twice_b(void);

extern "C" int header_twice_b(void) {
    kw_nurbs_curve *c = nullptr;
    kw_nurbs_curve_free(c);
    return static_cast<int>(kw_abi_version());
}
