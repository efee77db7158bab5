// The header compiles alone as C++17 with -Wall -Wextra -Wpedantic -Werror, and its
// declarations have C linkage and the expected types.
#include "knotwork.h"

#include <type_traits>

static_assert(KW_ABI_VERSION >= 1, "ABI version");
static_assert(KW_STATUS_OK == 0, "KW_STATUS_OK is 0");
static_assert(std::is_enum<kw_status>::value, "kw_status is an enum");
static_assert(sizeof(kw_status) == sizeof(int), "kw_status has the size of int (repr(C))");
static_assert(std::is_same<decltype(&kw_nurbs_curve_new),
                           kw_status (*)(size_t, size_t, const double *, size_t, const double *,
                                         size_t, const double *, size_t, kw_nurbs_curve **)>::value,
              "kw_nurbs_curve_new signature");
static_assert(std::is_same<decltype(&kw_status_str), const char *(*)(int32_t)>::value,
              "kw_status_str signature");
static_assert(std::is_same<decltype(kw_abi_version()), uint32_t>::value, "kw_abi_version type");

int main() {
    kw_nurbs_curve *curve = nullptr;
    kw_nurbs_curve_free(curve);  // links: the symbol has C linkage
    return kw_abi_version() == KW_ABI_VERSION ? 0 : 1;
}
