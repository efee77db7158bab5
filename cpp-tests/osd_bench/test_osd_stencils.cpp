// knotwork's stencil tables (kw_subdiv_refiner_stencils) against OpenSubdiv's
// Far::StencilTableFactoryReal<double>::Create (last level only, factorized over the control
// vertices) on generated meshes: quad tori (catmark), triangulated tori (loop), a creased,
// cornered and holed cube (catmark and bilinear), levels 1 to 3. Both builders merge a source
// vertex into the stencil in order of first appearance, so the rows are compared entry by entry:
// same count of stencils, same sizes, same indices in the same order, and the same weights bit
// for bit (the largest difference is printed). Applying both tables to the base points
// (kw_subdiv_stencils_apply, StencilTable::UpdateValues) gives the same doubles too.
#include "osd_common.hpp"

#include <algorithm>
#include <cstring>
#include <string>

using namespace osdb;

static int failures = 0;

static void check_case(const char* name, const Mesh& m, int level) {
  auto osd_r = osd_refiner(m, level);
  auto osd = osd_stencils(*osd_r, level);
  auto km = kw_mesh(m);
  kw_subdiv_refiner* r = kw_refiner(*km, level);
  KwStencils kw = kw_stencils(r, level);
  const size_t n = static_cast<size_t>(osd->GetNumStencils());
  if (kw.count() != n) {
    std::printf("FAIL %s L%d: %zu stencils, OpenSubdiv %zu\n", name, level, kw.count(), n);
    ++failures;
    kw_subdiv_refiner_free(r);
    return;
  }
  double worst = 0;
  size_t order_mismatch = 0;
  for (size_t i = 0; i < n; ++i) {
    auto s = osd->GetStencil(static_cast<Far::Index>(i));
    const size_t a = kw.offsets[i], b = kw.offsets[i + 1];
    if (static_cast<size_t>(s.GetSize()) != b - a) {
      if (order_mismatch++ < 5)
        std::printf("FAIL %s L%d: stencil %zu has %zu entries, OpenSubdiv %d\n", name, level, i,
                    b - a, s.GetSize());
      continue;
    }
    for (size_t k = a; k < b; ++k) {
      const int j = s.GetVertexIndices()[k - a];
      if (static_cast<uint32_t>(j) != kw.indices[k]) {
        if (order_mismatch++ < 5)
          std::printf("FAIL %s L%d: stencil %zu entry %zu is vertex %u, OpenSubdiv %d\n", name,
                      level, i, k - a, kw.indices[k], j);
        break;
      }
      worst = std::max(worst, std::fabs(kw.weights[k] - s.GetWeights()[k - a]));
    }
  }
  // Application to the base points.
  std::vector<double> dst(3 * n), ref(3 * n);
  kw_check(kw_subdiv_stencils_apply(static_cast<size_t>(m.vertices), n, kw.offsets.data(),
                                    kw.indices.data(), kw.weights.data(), kw.indices.size(), 3,
                                    m.points.data(), m.points.size(), dst.data(), dst.size()),
           "kw_subdiv_stencils_apply");
  osd->UpdateValues(reinterpret_cast<const Vec3*>(m.points.data()), reinterpret_cast<Vec3*>(ref.data()));
  double worst_p = 0;
  for (size_t i = 0; i < 3 * n; ++i) worst_p = std::max(worst_p, std::fabs(dst[i] - ref[i]));
  const bool ok = order_mismatch == 0 && worst == 0.0 && worst_p == 0.0;
  std::printf("%s %-14s L%d: %8zu stencils %9zu entries, max |dw| %.3g, max |dp| %.3g\n",
              ok ? "ok  " : "FAIL", name, level, n, kw.indices.size(), worst, worst_p);
  failures += !ok;
  kw_subdiv_refiner_free(r);
}

int main() {
  const Mesh quads = torus(12, 20, false);
  const Mesh tris = torus(10, 14, true);
  // knotwork copies the catmark tori's tables, and the larger Loop torus's from level 2, from
  // per-neighbourhood templates; the small Loop torus (too few faces share each
  // neighbourhood), Loop at level 1 and the cube are built level by level.
  const Mesh big_quads = torus(50, 40, false);
  const Mesh big_tris = torus(40, 30, true);
  const Mesh cube = tagged_cube();
  Mesh cube_bilinear = cube;
  cube_bilinear.scheme = KW_SUBDIV_SCHEME_BILINEAR;
  for (int level = 1; level <= 3; ++level) {
    check_case("torus catmark", quads, level);
    check_case("torus loop", tris, level);
    check_case("big catmark", big_quads, level);
    check_case("big loop", big_tris, level);
    check_case("cube catmark", cube, level);
    check_case("cube bilinear", cube_bilinear, level);
  }
  std::printf("%d failures\n", failures);
  return failures == 0 ? 0 : 1;
}
