// Conformance of knotwork's OpenSubdiv-compatible limit evaluation (kw_subdiv_surface_* in
// KW_SUBDIV_LIMIT_COMPATIBLE mode) with OpenSubdiv 3.5.0's Bfr::Surface<double>:
//   osd_bfr shape SHAPE.obj            one shape (tests osd_bfr_<shape>, osd_bfr_own_<shape>)
//   osd_bfr val2bug [SHAPE.obj ...]    the 3.5.0 valence-2 bug (test osd_bfr_350_val2_bug)
//   osd_bfr chaikin SHAPE.obj ...      Chaikin creasing: knotwork's compatible surface against Bfr,
//                                      its exact one against uniform refinement (test
//                                      osd_bfr_chaikin_sparse)
//   osd_bfr chaikinrules SHAPE.obj ... why the two differ: guessed rules of incomplete vertices in
//                                      sparse levels (osd_bfr_chaikin_incomplete_crease)
//   osd_bfr skip MESSAGE               prints MESSAGE, exits with the ctest skip code
//
// shape: Bfr::RefinerSurfaceFactory<> with default Bfr::SurfaceFactory::Options over the shape's
// Far::TopologyRefiner (create_reference_refiner, the same refiner the other osd tests use); for
// every face FaceHasLimitSurface must agree with kw_subdiv_surface_has_limit, and on faces with a
// limit surface the parameterizations must agree and Bfr::Surface::Evaluate (P, Du, Dv, Duu, Duv,
// Dvv) is compared with kw_subdiv_surface_evaluate (derivatives = 2) on a grid: quads (i/4, j/4),
// i, j = 0..4; QUAD_SUBFACES tile k + (i/8, j/8), i, j = 0..4; triangles (i/4, j/4), i + j <= 4.
// Errors are Euclidean norms of the 3-vector differences divided by the bounding-box diagonal of
// the base positions; tolerances 1e-10 (position) and 1e-8 (first and second derivatives).
//
// Faces meeting the condition of the 3.5.0 Bfr bug (see val2_bug_faces) are left out of that
// check; val2bug shows on them that Bfr 3.5.0 misses the true limit where knotwork does not.
// Under Chaikin creasing Bfr's sparse refinement guesses some vertex rules and so leaves the limit
// of uniform refinement on some faces; knotwork's compatible surface makes the same guess and is
// compared with Bfr like any other (`osd_bfr chaikin SHAPE.obj ...`, test osd_bfr_chaikin_sparse,
// compares its exact surface with the uniform limit).

#include "osd_compare.hpp"
#include "osd_obj.hpp"
#include "osd_reference.hpp"
#ifdef KW_OSD_HAVE_KNOTWORK_SURFACE
#include "osd_knotwork.hpp"
#endif

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyLevel.h>
#include <opensubdiv/version.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace {

using namespace OpenSubdiv;

constexpr int kSkip = 77;  // SKIP_RETURN_CODE of the ctests
constexpr double kTolPos = 1e-10, kTolD1 = 1e-8, kTolD2 = 1e-8;  // / bounding-box diagonal
constexpr int kValues = 18;
// The valence-2 bug (val2_bug_faces) is in 3.5.0 only.
constexpr bool kHasVal2Bug = OPENSUBDIV_VERSION_NUMBER < 30501;  // per sample: P, Du, Dv, Duu, Duv, Dvv (3 each)

struct Sample {
  int face;
  double u, v;
};

// |a - b| for 3-vectors; infinite when either side is not finite (so NaN never hides).
double diff3(const double* a, const double* b) {
  double d = 0;
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(a[k]) || !std::isfinite(b[k])) return std::numeric_limits<double>::infinity();
    d += (a[k] - b[k]) * (a[k] - b[k]);
  }
  return std::sqrt(d);
}

// Position, first- and second-derivative errors of one sample (18 values each side) / diag.
struct Err {
  double pos = 0, d1 = 0, d2 = 0;
  double ratio() const { return std::max({pos / kTolPos, d1 / kTolD1, d2 / kTolD2}); }
  bool ok() const { return pos <= kTolPos && d1 <= kTolD1 && d2 <= kTolD2; }
  void max_with(const Err& e) {
    pos = std::max(pos, e.pos);
    d1 = std::max(d1, e.d1);
    d2 = std::max(d2, e.d2);
  }
};

Err sample_err(const double* a, const double* b, double diag) {
  Err e;
  e.pos = diff3(a, b) / diag;
  e.d1 = std::max(diff3(a + 3, b + 3), diff3(a + 6, b + 6)) / diag;
  e.d2 = std::max({diff3(a + 9, b + 9), diff3(a + 12, b + 12), diff3(a + 15, b + 15)}) / diag;
  return e;
}

const char* param_name(Bfr::Parameterization::Type t) {
  switch (t) {
    case Bfr::Parameterization::QUAD: return "quad";
    case Bfr::Parameterization::TRI: return "tri";
    case Bfr::Parameterization::QUAD_SUBFACES: return "quad-subfaces";
  }
  return "?";
}

// Bfr's parameterization of one face: the type and, for QUAD_SUBFACES, the grid's columns (Bfr
// keeps its udim private: read it from the tile origins, vertex k at (k % udim, k / udim)).
struct Param {
  Bfr::Parameterization::Type type = Bfr::Parameterization::QUAD;
  int size = 0, udim = 0;
  std::vector<double> tile;  // 2 per corner: the tile origin of sub-face k (QUAD_SUBFACES)
};

Param param_of(const Bfr::Parameterization& p) {
  Param r;
  r.type = p.GetType();
  r.size = p.GetFaceSize();
  if (r.type == Bfr::Parameterization::QUAD_SUBFACES) {
    for (int k = 0; k < r.size; ++k) {
      double uv[2];
      p.GetVertexCoord(k, uv);
      r.tile.push_back(uv[0]);
      r.tile.push_back(uv[1]);
      r.udim = std::max(r.udim, static_cast<int>(uv[0]) + 1);
    }
  }
  return r;
}

// The sample grid of the brief on one face.
void face_samples(int face, const Param& p, std::vector<Sample>& out) {
  switch (p.type) {
    case Bfr::Parameterization::QUAD:
      for (int j = 0; j <= 4; ++j)
        for (int i = 0; i <= 4; ++i) out.push_back({face, i / 4.0, j / 4.0});
      break;
    case Bfr::Parameterization::TRI:
      for (int j = 0; j <= 4; ++j)
        for (int i = 0; i + j <= 4; ++i) out.push_back({face, i / 4.0, j / 4.0});
      break;
    case Bfr::Parameterization::QUAD_SUBFACES:
      for (int k = 0; k < p.size; ++k)
        for (int j = 0; j <= 4; ++j)
          for (int i = 0; i <= 4; ++i) out.push_back({face, p.tile[2 * k] + i / 8.0, p.tile[2 * k + 1] + j / 8.0});
      break;
  }
}

// The Bfr side: a factory over the shape's refiner, surfaces initialised per face on demand.
class BfrEval {
 public:
  BfrEval(const Far::TopologyRefiner& refiner, const std::vector<double>& positions)
      : factory_(refiner, Bfr::SurfaceFactory::Options()), positions_(positions) {}

  bool has_limit(int face) const { return factory_.FaceHasLimitSurface(face); }

  // Initialises the face's surface and patch points; false when Bfr cannot.
  bool init(int face) {
    face_ = -1;
    if (!factory_.InitVertexSurface(face, &surface_) || !surface_.IsValid()) return false;
    patch_.assign(static_cast<size_t>(surface_.GetNumPatchPoints()) * 3, 0.0);
    surface_.PreparePatchPoints(positions_.data(), Bfr::Surface<double>::PointDescriptor(3), patch_.data(),
                                Bfr::Surface<double>::PointDescriptor(3));
    face_ = face;
    return true;
  }
  const Bfr::Surface<double>& surface() const { return surface_; }

  // 18 values at (u, v) of the face last passed to init().
  void evaluate(double u, double v, double* out) const {
    const double uv[2] = {u, v};
    surface_.Evaluate(uv, patch_.data(), Bfr::Surface<double>::PointDescriptor(3), out, out + 3, out + 6, out + 9,
                      out + 12, out + 15);
  }

 private:
  Bfr::RefinerSurfaceFactory<> factory_;
  const std::vector<double>& positions_;
  Bfr::Surface<double> surface_;
  std::vector<double> patch_;
  int face_ = -1;
};

// The faces where OpenSubdiv 3.5.0's Bfr builds a wrong irregular patch. Fixed in 3.5.1 and 3.6.0
// (release notes: "Fixed Bfr::Surface construction bug for rare topological case (GitHub #1301)";
// commit 51eb6a04 "Fix bug in Bfr::SurfaceFactory with valence-2 interior vertex", the only change
// to opensubdiv/bfr between v3_5_0 and v3_6_0): IrregularPatchBuilder::Build() calls
// sharpenBoundaryControlEdges() when the control faces may overlap (a corner of the face is an
// interior vertex of valence 2) and the face has boundary vertices; that function appends one
// infinitely sharp edge per boundary edge of the face, but in 3.5.0 it writes them from the start
// of the crease arrays, overwriting the sharp edges gatherControlEdgeSharpness() collected there
// (and counting the overwritten entries again, so uninitialised pairs follow). The patch is wrong
// exactly when both lists are non-empty:
//   (1) a corner of the face is a manifold interior vertex incident to exactly 2 faces,
//   (2) an edge of the face is a boundary edge (or non-manifold: the corner subset ends there),
//   (3) a non-boundary edge incident to a corner of the face has sharpness > 0 (what
//       gatherControlEdgeSharpness collects: the face's interior edges and the other interior
//       edges around its corners).
// Bilinear faces are linear surfaces (no irregular patch). Returns one flag per face.
std::vector<char> val2_bug_faces(const Far::TopologyRefiner& refiner) {
  const Far::TopologyLevel& L = refiner.GetLevel(0);
  std::vector<char> out(static_cast<size_t>(L.GetNumFaces()), 0);
  if (!kHasVal2Bug || refiner.GetSchemeType() == Sdc::SCHEME_BILINEAR) return out;
  for (int f = 0; f < L.GetNumFaces(); ++f) {
    Far::ConstIndexArray fv = L.GetFaceVertices(f), fe = L.GetFaceEdges(f);
    bool val2 = false, boundary_edge = false, sharp = false;
    for (int k = 0; k < fv.size(); ++k) {
      int v = fv[k];
      if (!L.IsVertexBoundary(v) && !L.IsVertexNonManifold(v) && L.GetVertexFaces(v).size() == 2) val2 = true;
      if (L.IsEdgeBoundary(fe[k]) || L.IsEdgeNonManifold(fe[k])) boundary_edge = true;
      Far::ConstIndexArray ve = L.GetVertexEdges(v);
      for (int i = 0; i < ve.size(); ++i)
        if (!L.IsEdgeBoundary(ve[i]) && !L.IsEdgeNonManifold(ve[i]) && L.GetEdgeSharpness(ve[i]) > 0.0f) sharp = true;
    }
    out[static_cast<size_t>(f)] = val2 && boundary_edge && sharp ? 1 : 0;
  }
  return out;
}

// The faces where Bfr (3.5.0, and 3.6.0: same code) can read outside its patch points: a corner
// of the face is a manifold interior vertex of valence 2 with an infinitely sharp edge (a
// valence-2 dart once nearby semi-sharp creases have decayed). Far::SourcePatch::Finalize and
// GetCornerRingPoints (far/patchBuilder.cpp) assume the ring of the dart's neighbour across the
// sharp edge wraps into the dart's second face and count a repeated point for it; but that
// neighbour is a crease vertex whose ring stops at the sharp edge, so the next corner's ring names
// a source point one past the last (knotwork panicked on the same index before it stopped
// counting that point) and the corner patch takes an undefined value. Bfr's surface is then
// discontinuous at the edge of that patch (tests/shapes/catmark_ngons_creased, face 6: a jump of
// 0.15 between u = 0.12499 and 0.12501). On these faces a sample that disagrees is left out when
// Bfr's position jumps across a patch boundary between the sample and the face's centre (a limit
// surface is continuous; see bfr_jump_to_centre); osd_bfr_val2_dart_ring requires that this
// happens on catmark_ngons_creased.
// The same miscount happens whenever a corner's ring stops at the edge it shares with an interior
// valence-2 corner: a neighbour on a boundary, or one whose faces Bfr cuts to a manifold subset
// at a non-manifold edge (the random shape catmark_random276: a folded quad pillow on an edge of
// four faces, where Bfr jumps by 0.02 of the diagonal at u = 1, v = 0.75 in 3.5.0 and 3.6.0
// alike). So every face with an interior valence-2 corner gets the check; a sample is still left
// out only where Bfr's own surface is seen to jump.
std::vector<char> dart_val2_faces(const Far::TopologyRefiner& refiner) {
  const Far::TopologyLevel& L = refiner.GetLevel(0);
  std::vector<char> out(static_cast<size_t>(L.GetNumFaces()), 0);
  if (refiner.GetSchemeType() == Sdc::SCHEME_BILINEAR) return out;
  for (int f = 0; f < L.GetNumFaces(); ++f) {
    Far::ConstIndexArray fv = L.GetFaceVertices(f);
    for (int k = 0; k < fv.size(); ++k) {
      const int v = fv[k];
      if (L.IsVertexBoundary(v) || L.IsVertexNonManifold(v) || L.GetVertexFaces(v).size() != 2) continue;
      out[static_cast<size_t>(f)] = 1;
    }
  }
  return out;
}

// The centre of the face holding `s` (of its sub-face for QUAD_SUBFACES).
void centre_of(const Sample& s, const Param& p, double& cu, double& cv) {
  cu = cv = 0.5;
  if (p.type == Bfr::Parameterization::TRI) {
    cu = cv = 1.0 / 3.0;
  } else if (p.type == Bfr::Parameterization::QUAD_SUBFACES) {
    cu = std::floor(s.u + 0.25) + 0.25;
    cv = std::floor(s.v + 0.25) + 0.25;
  }
}

// The largest jump of Bfr's position (/ diag) across the patch boundaries between `s` and the
// centre of its (sub-)face: the patches of the quadtree meet at the dyadic fractions 2^-k of
// the way to the centre, so the position just before and just after each is compared (a limit
// surface is continuous; adjacent patches agree to rounding there).
double bfr_jump_to_centre(const BfrEval& bfr, const Sample& s, const Param& p, double diag) {
  double cu, cv;
  centre_of(s, p, cu, cv);
  double worst = 0, a[kValues], b[kValues];
  // A sample on the edge of a patch: the sample against a point just off it, towards the centre.
  bfr.evaluate(s.u, s.v, a);
  bfr.evaluate(s.u + 1e-7 * (cu - s.u), s.v + 1e-7 * (cv - s.v), b);
  worst = diff3(a, b) / diag;
  for (int k = 1; k <= 12; ++k) {
    const double l = std::ldexp(1.0, -k), e = 1e-7;
    bfr.evaluate(s.u + (l - e) * (cu - s.u), s.v + (l - e) * (cv - s.v), a);
    bfr.evaluate(s.u + (l + e) * (cu - s.u), s.v + (l + e) * (cv - s.v), b);
    worst = std::max(worst, diff3(a, b) / diag);
  }
  return worst;
}

bool g_require_dart_ring = false;  // osd_bfr_val2_dart_ring: the exclusion must be exercised

struct P3 {
  double v[3];
  void Clear() { v[0] = v[1] = v[2] = 0; }
  void AddWithWeight(const P3& s, double w) {
    for (int k = 0; k < 3; ++k) v[k] += w * s.v[k];
  }
};

// The shape's positions interpolated through every level of `r` (Far::PrimvarRefiner; sparse
// levels too).
std::vector<std::vector<P3>> level_positions(const kwosd::Shape& shape, const Far::TopologyRefiner& r) {
  std::vector<std::vector<P3>> lv(1, std::vector<P3>(static_cast<size_t>(shape.vertex_count())));
  for (size_t i = 0; i < lv[0].size(); ++i)
    for (int k = 0; k < 3; ++k) lv[0][i].v[k] = shape.positions[3 * i + static_cast<size_t>(k)];
  Far::PrimvarRefinerReal<double> pr(r);
  for (int l = 1; l <= r.GetMaxLevel(); ++l) {
    lv.emplace_back(static_cast<size_t>(r.GetLevel(l).GetNumVertices()));
    pr.Interpolate(l, lv[static_cast<size_t>(l - 1)], lv[static_cast<size_t>(l)]);
  }
  return lv;
}

int semi_sharp_edges(const Far::TopologyLevel& L, int v) {
  int n = 0;
  Far::ConstIndexArray ve = L.GetVertexEdges(v);
  for (int e = 0; e < ve.size(); ++e) n += L.IsEdgeSemiSharp(ve[e]) ? 1 : 0;
  return n;
}

// OpenSubdiv 3.5.0's Bfr (and 3.6.0: same code) leaves the limit of uniform refinement under
// Chaikin creasing on some faces. Bfr refines a face with Far::TopologyRefiner::RefineAdaptive
// restricted to that face (PatchTreeBuilder: isolation 6, secondary level 2, inf-sharp patches),
// i.e. in sparse levels, and Vtr::Refinement::reclassifySemisharpVertices guesses the rule of a
// child vertex of a semi-sharp edge that is incomplete there: RULE_CREASE if a child edge it has is
// semi-sharp, else RULE_SMOOTH ("one child edge likely missing"). A complete one counts both halves
// and is a RULE_DART with one. Under uniform creasing the halves keep the same sharpness and the
// guess is right; under Chaikin creasing (Sdc::Crease::SubdivideEdgeSharpnessAtVertex: 3/4 of the
// parent's sharpness plus 1/4 of the mean of the other semi-sharp edges at the end, minus 1) the
// halves decay by the averages at their own ends, one can reach 0 while the other stays
// semi-sharp, and the sparse level takes a dart for a crease or a smooth vertex. The rule blends
// the child point's masks, so the points move. knotwork's compatible surface makes the same guess
// (src/subdiv/bfr/sparse.rs), its exact surface does not: `osd_bfr chaikin` (test
// osd_bfr_chaikin_sparse) checks both, `osd_bfr chaikinrules` (test
// osd_bfr_chaikin_incomplete_crease) shows such vertices and no other rule difference.
//
// sparse_rule_diffs refines face f of `shape` as Bfr does, on the whole mesh (which gives Bfr's
// numbers to all digits, e.g. catmark_creases_chaikin face 26 at (1, 1)), matches every vertex
// of its sparse levels by exact position to a vertex of the uniform refinement `uni` (positions
// `pu`), and counts the rule differences of that kind (`guessed`) and any others.
struct RuleDiffs {
  size_t guessed = 0, other = 0, matched = 0;
};

RuleDiffs sparse_rule_diffs(const kwosd::Shape& shape, const Far::TopologyRefiner& uni,
                            const std::vector<std::vector<P3>>& pu, int f, bool print) {
  RuleDiffs out;
  std::unique_ptr<Far::TopologyRefiner> sp = kwosd::create_reference_refiner(shape);
  Far::TopologyRefiner::AdaptiveOptions ao(6);
  ao.SetSecondaryLevel(2);
  ao.useInfSharpPatch = true;
  ao.useSingleCreasePatch = false;
  ao.considerFVarChannels = false;
  const Far::Index sel[1] = {f};
  sp->RefineAdaptive(ao, Far::ConstIndexArray(sel, 1));
  const std::vector<std::vector<P3>> ps = level_positions(shape, *sp);
  auto before = [](const P3& a, const P3& b) { return std::lexicographical_compare(a.v, a.v + 3, b.v, b.v + 3); };
  for (int l = 1; l <= std::min(sp->GetMaxLevel(), uni.GetMaxLevel()); ++l) {
    const Far::TopologyLevel& Ls = sp->GetLevel(l);
    const Far::TopologyLevel& Lu = uni.GetLevel(l);
    const std::vector<P3>& xs = ps[static_cast<size_t>(l)];
    const std::vector<P3>& xu = pu[static_cast<size_t>(l)];
    // Uniform vertices by exact position (the same stencils in the same order give the same
    // doubles; a vertex whose position differs is not compared).
    std::vector<int> order(xu.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return before(xu[static_cast<size_t>(a)], xu[static_cast<size_t>(b)]); });
    for (int v = 0; v < Ls.GetNumVertices(); ++v) {
      const P3& x = xs[static_cast<size_t>(v)];
      auto it = std::lower_bound(order.begin(), order.end(), x,
                                 [&](int a, const P3& b) { return before(xu[static_cast<size_t>(a)], b); });
      if (it == order.end() || before(x, xu[static_cast<size_t>(*it)])) continue;
      const int u = *it;
      ++out.matched;
      const Sdc::Crease::Rule rs = Ls.GetVertexRule(v), ru = Lu.GetVertexRule(u);
      if (rs == ru) continue;
      const bool guessed = (rs == Sdc::Crease::RULE_CREASE || rs == Sdc::Crease::RULE_SMOOTH) &&
                           ru == Sdc::Crease::RULE_DART && semi_sharp_edges(Lu, u) == 1;
      (guessed ? out.guessed : out.other) += 1;
      if (print && (!guessed || out.guessed <= 2))
        std::printf("  %s face %d level %d vertex (%.6f, %.6f, %.6f): sparse rule %d, uniform rule %d, semi-sharp edges "
                    "sparse %d / uniform %d%s\n",
                    shape.name.c_str(), f, l, x.v[0], x.v[1], x.v[2], static_cast<int>(rs), static_cast<int>(ru),
                    semi_sharp_edges(Ls, v), semi_sharp_edges(Lu, u), guessed ? " (incomplete vertex guessed)" : "  UNEXPECTED");
    }
  }
  return out;
}

// OpenSubdiv (3.5.0, and 3.6.0 unchanged) returns the second derivatives of a triangular patch
// with the wrong sign in the rotated (centre) sub-triangles of Bfr's triangle quadtree:
// Far::internal::EvaluatePatchBasis (far/patchBasis.cpp) scales the first-derivative weights by
// derivSign * 2^depth (derivSign = -1 for a rotated triangle, right: the sub-triangle's axes run
// against the face's) and the second-derivative weights by derivSign * (derivSign * 2^depth)^2,
// one factor derivSign too many (the chain rule gives (-1)^2 = +1). Bfr's own first derivatives
// are right, so their central (at the domain's edges one-sided, second order) differences tell
// the true second derivatives: true when those match Bfr's second derivatives negated and not
// Bfr's own (the sample is then in a rotated sub-triangle). `val` holds Bfr's 18 values at `s`.
// Where the second derivatives are too small for the differences to tell the two signs apart
// (2 |d2| within their error), the sign is undecided and either is accepted.
enum class D2Sign { Same, Flipped, Undecided };
D2Sign rotated_d2_sign(const BfrEval& bfr, const Sample& s, const double* val, double diag) {
  // Small: across a junction of patches that are only C2 the differences are off by O(h) d3.
  const double h = 1e-6;
  // d/du and d/dv of (Du, Dv) by differences that stay in the unit triangle.
  auto d1_at = [&](double u, double v, double* du, double* dv) {
    double out[kValues];
    bfr.evaluate(u, v, out);
    std::copy(out + 3, out + 6, du);
    std::copy(out + 6, out + 9, dv);
  };
  // Derivative along (eu, ev) of (Du, Dv): central if both neighbours are inside, else one-sided.
  auto diff = [&](double eu, double ev, double* ddu, double* ddv) {
    auto inside = [&](double u, double v) { return u >= 0 && v >= 0 && u + v <= 1; };
    double a_du[3], a_dv[3], b_du[3], b_dv[3], c_du[3], c_dv[3];
    if (inside(s.u - h * eu, s.v - h * ev) && inside(s.u + h * eu, s.v + h * ev)) {
      d1_at(s.u - h * eu, s.v - h * ev, a_du, a_dv);
      d1_at(s.u + h * eu, s.v + h * ev, b_du, b_dv);
      for (int k = 0; k < 3; ++k) {
        ddu[k] = (b_du[k] - a_du[k]) / (2 * h);
        ddv[k] = (b_dv[k] - a_dv[k]) / (2 * h);
      }
    } else {
      const double sg = inside(s.u + 2 * h * eu, s.v + 2 * h * ev) ? 1.0 : -1.0;
      std::copy(val + 3, val + 6, a_du);
      std::copy(val + 6, val + 9, a_dv);
      d1_at(s.u + sg * h * eu, s.v + sg * h * ev, b_du, b_dv);
      d1_at(s.u + sg * 2 * h * eu, s.v + sg * 2 * h * ev, c_du, c_dv);
      for (int k = 0; k < 3; ++k) {
        ddu[k] = sg * (-3 * a_du[k] + 4 * b_du[k] - c_du[k]) / (2 * h);
        ddv[k] = sg * (-3 * a_dv[k] + 4 * b_dv[k] - c_dv[k]) / (2 * h);
      }
    }
  };
  double duu[3], dvu[3], duv[3], dvv[3];
  diff(1, 0, duu, dvu);  // d(Du)/du = Duu, d(Dv)/du = Duv
  diff(0, 1, duv, dvv);  // d(Du)/dv = Duv, d(Dv)/dv = Dvv
  double fd[9];
  for (int k = 0; k < 3; ++k) {
    fd[k] = duu[k];
    fd[3 + k] = 0.5 * (dvu[k] + duv[k]);
    fd[6 + k] = dvv[k];
  }
  double err_same = 0, err_flip = 0, mag = 0;
  for (int k = 0; k < 9; ++k) {
    err_same = std::max(err_same, std::fabs(fd[k] - val[9 + k]));
    err_flip = std::max(err_flip, std::fabs(fd[k] + val[9 + k]));
    mag = std::max(mag, std::fabs(val[9 + k]));
  }
  // The differences are good to ~1e-6 relative (O(h) d3 at C2 junctions, rounding of 1e-16 / h);
  // the two candidates differ by 2 |d2|.
  const double tol = 1e-3 * mag + 1e-6 * diag;
  if (err_flip <= tol && err_same > 10 * tol) return D2Sign::Flipped;
  if (err_flip <= tol && err_same <= tol) return D2Sign::Undecided;
  return D2Sign::Same;
}

// The shape's positions interpolated through the uniform levels of `r` up to `levels` (OpenSubdiv's
// Far::PrimvarRefiner), and their limits (Far::PrimvarRefiner::Limit) on that level.
std::vector<P3> refined_limits(const kwosd::Shape& shape, const Far::TopologyRefiner& r, int levels) {
  std::vector<P3> pts(static_cast<size_t>(shape.vertex_count()));
  for (size_t i = 0; i < pts.size(); ++i)
    for (int k = 0; k < 3; ++k) pts[i].v[k] = shape.positions[3 * i + static_cast<size_t>(k)];
  Far::PrimvarRefinerReal<double> pr(r);
  for (int l = 1; l <= levels; ++l) {
    std::vector<P3> next(static_cast<size_t>(r.GetLevel(l).GetNumVertices()));
    pr.Interpolate(l, pts, next);
    pts.swap(next);
  }
  std::vector<P3> lim(pts.size());
  pr.Limit(pts, lim);
  return lim;
}

// Limit positions from OpenSubdiv's uniform refinement (Far::TopologyRefiner::RefineUniform on the
// whole mesh, Far::PrimvarRefiner::Interpolate per level, Far::PrimvarRefiner::Limit on the last)
// at the dyadic samples of face_samples: quads (i/4, j/4) and triangles (i/4, j/4) are vertices
// of level 2, QUAD_SUBFACES tile + (i/8, j/8) of level 3. Each sample's vertex is found at level 3
// by walking the face's child faces with the (u, v) of their corners (a vertex child keeps its
// parent's (u, v), an edge child is the midpoint of its edge's ends, a face child the centroid;
// for an n-gon's level-1 sub-face k Bfr's tile layout as in known_points), then followed through
// its vertex children to the last level. The last level is the first (from 3 up) at which every
// sample vertex has no semi-sharp edge and no semi-sharp vertex sharpness left: from there on its
// rule stays fixed and its limit depends only on its one-ring with those rules, which is what
// Limit() assumes (a vertex with semi-sharpness left would be taken as a crease or corner).
// Interior valence-2 vertices are left out (Limit() returns the vertex itself there, see
// known_points). `pos` gets 3 values per sample, `valid` 1 where a reference was found.
struct UniformLimit {
  std::vector<double> pos;
  std::vector<char> valid;
  // At a dart vertex of the last level: Limit() applies the smooth limit mask there, which the
  // dart's sharp edge makes an approximation (the exact limit differs by O(2^-level)).
  std::vector<char> dart;
  int level = 0;
  size_t val2 = 0;  // samples at interior valence-2 vertices (no reference)
};

UniformLimit uniform_limit(const kwosd::Shape& shape, const std::vector<Param>& params,
                           const std::vector<Sample>& samples) {
  constexpr int kLocate = 3;
  UniformLimit out;
  out.pos.assign(samples.size() * 3, 0.0);
  out.valid.assign(samples.size(), 0);
  out.dart.assign(samples.size(), 0);
  for (int levels = kLocate; levels <= kLocate + 10; ++levels) {
    std::unique_ptr<Far::TopologyRefiner> r = kwosd::create_reference_refiner(shape);
    Far::TopologyRefiner::UniformOptions uo(levels);
    uo.fullTopologyInLastLevel = true;  // Limit() needs the last level's vertex-face relations
    r->RefineUniform(uo);
    // Level-3 vertex of every sample, by face: the descendants of the face with their corners' (u, v).
    std::vector<int> at3(samples.size(), -1);
    struct Node {
      int face;
      std::vector<double> uv;  // 2 per corner
    };
    for (size_t i0 = 0; i0 < samples.size();) {
      const int f = samples[i0].face;
      size_t i1 = i0;
      while (i1 < samples.size() && samples[i1].face == f) ++i1;
      const Param& p = params[static_cast<size_t>(f)];
      const Far::TopologyLevel& L0 = r->GetLevel(0);
      Far::ConstIndexArray fv = L0.GetFaceVertices(f), fe = L0.GetFaceEdges(f);
      std::vector<Node> nodes;
      int level = 0;
      if (p.type == Bfr::Parameterization::QUAD_SUBFACES) {
        const int n = fv.size();
        Far::ConstIndexArray cf = r->GetLevel(0).GetFaceChildFaces(f);
        for (int c = 0; c < cf.size(); ++c) {
          Far::ConstIndexArray cv = r->GetLevel(1).GetFaceVertices(cf[c]);
          int k = -1;
          for (int i = 0; i < n; ++i)
            for (int j = 0; j < cv.size(); ++j)
              if (cv[j] == L0.GetVertexChildVertex(fv[i])) k = i;
          if (k < 0) throw std::runtime_error("uniform_limit: sub-face without a corner");
          const double tu = p.tile[2 * k], tv = p.tile[2 * k + 1];
          Node nd{cf[c], {}};
          for (int j = 0; j < cv.size(); ++j) {
            double u = tu, v = tv;
            if (cv[j] == L0.GetEdgeChildVertex(fe[k])) u += 0.5;
            else if (cv[j] == L0.GetFaceChildVertex(f)) u += 0.5, v += 0.5;
            else if (cv[j] == L0.GetEdgeChildVertex(fe[(k + n - 1) % n])) v += 0.5;
            nd.uv.push_back(u);
            nd.uv.push_back(v);
          }
          nodes.push_back(nd);
        }
        level = 1;
      } else {
        static const double quad[8] = {0, 0, 1, 0, 1, 1, 0, 1}, tri[6] = {0, 0, 1, 0, 0, 1};
        const double* c = p.type == Bfr::Parameterization::QUAD ? quad : tri;
        nodes.push_back({f, std::vector<double>(c, c + 2 * fv.size())});
      }
      for (; level < kLocate; ++level) {
        const Far::TopologyLevel& P = r->GetLevel(level);
        const Far::TopologyLevel& C = r->GetLevel(level + 1);
        std::vector<Node> next;
        for (const Node& nd : nodes) {
          Far::ConstIndexArray pv = P.GetFaceVertices(nd.face), pe = P.GetFaceEdges(nd.face);
          const int n = pv.size();
          std::vector<std::pair<int, std::pair<double, double>>> map;
          double cu = 0, cv = 0;
          for (int i = 0; i < n; ++i) {
            const int j = (i + 1) % n;
            map.push_back({P.GetVertexChildVertex(pv[i]), {nd.uv[2 * i], nd.uv[2 * i + 1]}});
            map.push_back({P.GetEdgeChildVertex(pe[i]),
                           {0.5 * (nd.uv[2 * i] + nd.uv[2 * j]), 0.5 * (nd.uv[2 * i + 1] + nd.uv[2 * j + 1])}});
            cu += nd.uv[2 * i] / n;
            cv += nd.uv[2 * i + 1] / n;
          }
          // Loop's split has no face child vertex (and no face-to-child-vertex map to ask).
          if (r->GetSchemeType() != Sdc::SCHEME_LOOP) map.push_back({P.GetFaceChildVertex(nd.face), {cu, cv}});
          Far::ConstIndexArray cf = P.GetFaceChildFaces(nd.face);
          for (int c = 0; c < cf.size(); ++c) {
            Far::ConstIndexArray cvx = C.GetFaceVertices(cf[c]);
            Node ch{cf[c], {}};
            for (int j = 0; j < cvx.size(); ++j) {
              auto it = std::find_if(map.begin(), map.end(), [&](const auto& m) { return m.first == cvx[j]; });
              if (it == map.end()) throw std::runtime_error("uniform_limit: child vertex of no parent component");
              ch.uv.push_back(it->second.first);
              ch.uv.push_back(it->second.second);
            }
            next.push_back(ch);
          }
        }
        nodes.swap(next);
      }
      const Far::TopologyLevel& L3 = r->GetLevel(kLocate);
      for (size_t i = i0; i < i1; ++i)
        for (const Node& nd : nodes) {
          Far::ConstIndexArray v = L3.GetFaceVertices(nd.face);
          for (int j = 0; j < v.size(); ++j)
            if (nd.uv[2 * j] == samples[i].u && nd.uv[2 * j + 1] == samples[i].v) at3[i] = v[j];
        }
      i0 = i1;
    }
    // Down to the last level; stop refining deeper once no sample vertex has semi-sharpness left.
    const Far::TopologyLevel& last = r->GetLevel(levels);
    auto semi = [](float s) { return s > 0.0f && s < Sdc::Crease::SHARPNESS_INFINITE; };
    bool settled = true;
    std::vector<int> at_last(samples.size(), -1);
    for (size_t i = 0; i < samples.size(); ++i) {
      if (at3[i] < 0) throw std::runtime_error("uniform_limit: a sample is not a level-3 vertex");
      int v = at3[i];
      for (int l = kLocate; l < levels; ++l) v = r->GetLevel(l).GetVertexChildVertex(v);
      at_last[i] = v;
      if (semi(last.GetVertexSharpness(v))) settled = false;
      Far::ConstIndexArray ve = last.GetVertexEdges(v);
      for (int e = 0; e < ve.size(); ++e)
        if (semi(last.GetEdgeSharpness(ve[e]))) settled = false;
    }
    if (!settled) continue;
    std::vector<P3> lim = refined_limits(shape, *r, levels);
    for (size_t i = 0; i < samples.size(); ++i) {
      const int v = at_last[i];
      if (!last.IsVertexBoundary(v) && !last.IsVertexNonManifold(v) && last.GetVertexFaces(v).size() == 2) {
        ++out.val2;
        continue;
      }
      for (int k = 0; k < 3; ++k) out.pos[3 * i + static_cast<size_t>(k)] = lim[static_cast<size_t>(v)].v[k];
      out.valid[i] = 1;
      out.dart[i] = last.GetVertexRule(v) == Sdc::Crease::RULE_DART ? 1 : 0;
    }
    out.level = levels;
    return out;
  }
  throw std::runtime_error("uniform_limit: semi-sharp features left after 13 levels");
}

#ifdef KW_OSD_HAVE_KNOTWORK_SURFACE
class KwSurface {
 public:
  KwSurface() = default;
  KwSurface(const KwSurface&) = delete;
  KwSurface& operator=(const KwSurface&) = delete;
  ~KwSurface() { kw_subdiv_surface_free(s_); }
  kw_subdiv_surface** out() { return &s_; }
  const kw_subdiv_surface* get() const { return s_; }

 private:
  kw_subdiv_surface* s_ = nullptr;
};

std::string kw_error(kw_status st) {
  char msg[1024] = {0};
  size_t needed = 0;
  kw_last_error_message(msg, sizeof msg, &needed);
  return std::string(kw_status_str(static_cast<int32_t>(st))) + ": " + msg;
}

// kw_subdiv_surface_new in `mode` (the compatible one unless given); the status is returned
// (message in `why`).
kw_status kw_surface(const kwosd::Shape& s, KwSurface& surf, std::string& why,
                     uint32_t mode = KW_SUBDIV_LIMIT_COMPATIBLE) {
  kwosd::KwTopology topo(s);
  kw_status st = kw_subdiv_surface_new(&topo.desc, &topo.opt, mode, 3, s.positions.data(),
                                       s.positions.size(), surf.out());
  if (st != KW_STATUS_OK) why = kw_error(st);
  return st;
}

// knotwork's 18 values for the samples of one face; the status of the call (message in `why`).
kw_status kw_evaluate(const KwSurface& surf, const std::vector<Sample>& s, size_t begin, size_t end,
                      std::vector<double>& out, std::string& why) {
  std::vector<uint32_t> faces;
  std::vector<double> us, vs;
  for (size_t i = begin; i < end; ++i) {
    faces.push_back(static_cast<uint32_t>(s[i].face));
    us.push_back(s[i].u);
    vs.push_back(s[i].v);
  }
  out.assign((end - begin) * kValues, std::numeric_limits<double>::quiet_NaN());
  kw_status st = kw_subdiv_surface_evaluate(surf.get(), faces.size(), faces.data(), us.data(), vs.data(), 2,
                                            out.data(), out.size());
  if (st != KW_STATUS_OK) why = kw_error(st);
  return st;
}

const char* kw_param_name(uint32_t kind) {
  switch (kind) {
    case KW_SUBDIV_PARAM_QUAD: return "quad";
    case KW_SUBDIV_PARAM_TRIANGLE: return "tri";
    case KW_SUBDIV_PARAM_QUAD_SUBFACES: return "quad-subfaces";
  }
  return "?";
}

uint32_t kw_param_of(Bfr::Parameterization::Type t) {
  switch (t) {
    case Bfr::Parameterization::QUAD: return KW_SUBDIV_PARAM_QUAD;
    case Bfr::Parameterization::TRI: return KW_SUBDIV_PARAM_TRIANGLE;
    case Bfr::Parameterization::QUAD_SUBFACES: return KW_SUBDIV_PARAM_QUAD_SUBFACES;
  }
  return 99;
}
#endif

// "%.3e", or "inf".
std::string fmt_e(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", x);
  return b;
}

// "%.6g".
std::string fmt_g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

void print_shape_header(const kwosd::Shape& s, double diag) {
  std::printf("%s: %s, %d vertices, %d faces, %zu creases, %zu corners, %zu holes, boundary %d, creasing %d, "
              "triangles %d; bounding-box diagonal %.6g\n",
              s.name.c_str(), kwosd::scheme_name(s.scheme), s.vertex_count(), s.face_count(), s.crease_sharpness.size(),
              s.corner_sharpness.size(), s.holes.size(), s.vtx_boundary, s.creasing, s.tri_sub, diag);
}

// ---------------------------------------------------------------------------------------------
// osd_bfr shape

struct FaceReport {
  int face;
  int size;
  bool regular;
  Err err;
  Sample worst;
};

int run_shape(const std::string& path) {
  kwosd::Shape shape = kwosd::read_obj(path);
  std::string bad = kwosd::validate(shape);
  if (!bad.empty()) {
    std::printf("%s: invalid shape: %s  FAIL\n", path.c_str(), bad.c_str());
    return 1;
  }
  const double diag = kwosd::bbox_diagonal(shape.positions, 3);
  print_shape_header(shape, diag);
#ifndef KW_OSD_HAVE_KNOTWORK_SURFACE
  std::printf("the installed knotwork.h has no kw_subdiv_surface_new: knotwork not tested (skipped)\n");
  return kSkip;
#else
  KwSurface kw;
  std::string why;
  kw_status st = kw_surface(shape, kw, why);
  if (st == KW_STATUS_UNSUPPORTED) {
    std::printf("osd_bfr %s: knotwork kw_subdiv_surface_new(KW_SUBDIV_LIMIT_COMPATIBLE) returned %s: not "
                "evaluated by knotwork yet (skipped)\n",
                shape.name.c_str(), why.c_str());
    return kSkip;
  }
  if (st != KW_STATUS_OK) {
    std::printf("osd_bfr %s: kw_subdiv_surface_new failed: %s  FAIL\n", shape.name.c_str(), why.c_str());
    return 1;
  }

  std::unique_ptr<Far::TopologyRefiner> refiner = kwosd::create_reference_refiner(shape);
  BfrEval bfr(*refiner, shape.positions);
  const std::vector<char> bug = val2_bug_faces(*refiner);
  const std::vector<char> dart = dart_val2_faces(*refiner);
  size_t dart_excluded = 0;

  int limit_faces = 0, has_limit_mismatch = 0, param_mismatch = 0, bfr_failed = 0, kw_failed = 0;
  int excluded_faces = 0, regular_faces = 0, rotated_samples = 0, rotated_undecided = 0;
  size_t samples = 0, excluded_samples = 0, over = 0;
  Err max_err;
  double worst_ratio = -1;
  Sample worst{-1, 0, 0};
  std::vector<double> worst_bfr(kValues), worst_kw(kValues);
  std::vector<FaceReport> bad_faces;
  int bad_regular = 0, bad_irregular = 0;
  std::vector<std::string> notes;
  auto note = [&](const std::string& s) {
    if (notes.size() < 12) notes.push_back(s);
  };

  std::vector<Sample> fs;
  std::vector<double> ref, got;
  for (int f = 0; f < shape.face_count(); ++f) {
    const bool bfr_limit = bfr.has_limit(f);
    bool kw_limit = false;
    if ((st = kw_subdiv_surface_has_limit(kw.get(), static_cast<uint32_t>(f), &kw_limit)) != KW_STATUS_OK) {
      ++has_limit_mismatch;
      note("face " + std::to_string(f) + ": kw_subdiv_surface_has_limit failed: " + kw_error(st));
      continue;
    }
    if (kw_limit != bfr_limit) {
      ++has_limit_mismatch;
      note("face " + std::to_string(f) + ": has limit surface: Bfr " + (bfr_limit ? "yes" : "no") + ", knotwork " +
           (kw_limit ? "yes" : "no"));
    }
    if (!bfr_limit) continue;
    ++limit_faces;
    // On the faces of the 3.5.0 bug Bfr builds a wrong patch and may crash doing so: no surface
    // there (osd_bfr_350_val2_bug shows the bug); the parameterization is still compared.
    const bool excluded = bug[static_cast<size_t>(f)] != 0;
    if (!excluded && !bfr.init(f)) {
      ++bfr_failed;
      note("face " + std::to_string(f) + ": Bfr InitVertexSurface failed");
      continue;
    }
    const bool regular = !excluded && bfr.surface().IsRegular();
    regular_faces += regular ? 1 : 0;
    Param p = param_of(excluded ? Bfr::Parameterization(refiner->GetSchemeType(), shape.face_counts[f])
                                : bfr.surface().GetParameterization());
    uint32_t kind = 0, udim = 0;
    if ((st = kw_subdiv_surface_parameterization(kw.get(), static_cast<uint32_t>(f), &kind, &udim)) != KW_STATUS_OK) {
      ++param_mismatch;
      note("face " + std::to_string(f) + ": kw_subdiv_surface_parameterization failed: " + kw_error(st));
    } else if (kind != kw_param_of(p.type) || static_cast<int>(udim) != p.udim) {
      ++param_mismatch;
      note("face " + std::to_string(f) + ": parameterization: Bfr " + param_name(p.type) + " udim " +
           std::to_string(p.udim) + ", knotwork " + kw_param_name(kind) + " udim " + std::to_string(udim));
    }
    if (excluded) {
      ++excluded_faces;
      fs.clear();
      face_samples(f, p, fs);
      excluded_samples += fs.size();
      continue;
    }
    fs.clear();
    face_samples(f, p, fs);
    ref.assign(fs.size() * kValues, 0.0);
    std::vector<size_t> undecided;
    for (size_t i = 0; i < fs.size(); ++i) {
      bfr.evaluate(fs[i].u, fs[i].v, &ref[i * kValues]);
      if (p.type != Bfr::Parameterization::TRI || regular) continue;
      D2Sign sign = rotated_d2_sign(bfr, fs[i], &ref[i * kValues], diag);
      if (sign == D2Sign::Flipped) {
        for (int k = 9; k < 18; ++k) ref[i * kValues + static_cast<size_t>(k)] = -ref[i * kValues + static_cast<size_t>(k)];
        ++rotated_samples;
      } else if (sign == D2Sign::Undecided) {
        undecided.push_back(i);
      }
    }
    if ((st = kw_evaluate(kw, fs, 0, fs.size(), got, why)) != KW_STATUS_OK) {
      ++kw_failed;
      note("face " + std::to_string(f) + " (" + std::to_string(p.size) + " sides, " +
           (regular ? "regular" : "irregular") + "): kw_subdiv_surface_evaluate failed: " + why);
      // Counted as failed samples.
      over += fs.size();
      samples += fs.size();
      (regular ? bad_regular : bad_irregular)++;
      continue;
    }
    // Undecided signs: the second derivatives are at the differences' noise, so the sign
    // nearer knotwork's is taken (either is consistent with Bfr's own first derivatives).
    for (size_t i : undecided) {
      double same = 0, flip = 0;
      for (int k = 9; k < 18; ++k) {
        const size_t j = i * kValues + static_cast<size_t>(k);
        same = std::max(same, std::fabs(got[j] - ref[j]));
        flip = std::max(flip, std::fabs(got[j] + ref[j]));
      }
      if (flip < same) {
        for (int k = 9; k < 18; ++k) ref[i * kValues + static_cast<size_t>(k)] = -ref[i * kValues + static_cast<size_t>(k)];
        ++rotated_undecided;
      }
    }
    // Valence-2 darts (dart_val2_faces): samples that disagree where Bfr's surface is
    // discontinuous on the way to the face's centre (knotwork's is continuous: its own tests).
    std::vector<char> skip(fs.size(), 0);
    if (dart[static_cast<size_t>(f)]) {
      for (size_t i = 0; i < fs.size(); ++i) {
        if (sample_err(&got[i * kValues], &ref[i * kValues], diag).ok()) continue;
        const double jump = bfr_jump_to_centre(bfr, fs[i], p, diag);
        if (jump > 1e-4) {
          skip[i] = 1;
          ++dart_excluded;
          note("face " + std::to_string(f) + " (" + fmt_g(fs[i].u) + ", " + fmt_g(fs[i].v) +
               "): Bfr's surface jumps by " + fmt_e(jump) +
               " of the diagonal between there and the face's centre (ring next to a valence-2 corner, see dart_val2_faces): "
               "not compared");
        }
      }
    }
    FaceReport fr{f, p.size, regular, Err(), fs[0]};
    double face_worst = -1;
    size_t face_over = 0;
    for (size_t i = 0; i < fs.size(); ++i) {
      if (skip[i]) continue;
      Err e = sample_err(&got[i * kValues], &ref[i * kValues], diag);
      fr.err.max_with(e);
      if (!e.ok()) ++face_over;
      if (e.ratio() > face_worst) {
        face_worst = e.ratio();
        fr.worst = fs[i];
      }
      if (e.ratio() > worst_ratio) {
        worst_ratio = e.ratio();
        worst = fs[i];
        std::copy(&ref[i * kValues], &ref[i * kValues] + kValues, worst_bfr.begin());
        std::copy(&got[i * kValues], &got[i * kValues] + kValues, worst_kw.begin());
      }
    }
    samples += fs.size();
    over += face_over;
    max_err.max_with(fr.err);
    if (!fr.err.ok()) {
      (regular ? bad_regular : bad_irregular)++;
      bad_faces.push_back(fr);
    }
  }

  // A mesh where no face has a limit surface (e.g. an open grid without boundary
  // interpolation) still compares has_limit on every face.
  const bool pass = has_limit_mismatch == 0 && param_mismatch == 0 && bfr_failed == 0 && kw_failed == 0 && over == 0;
  std::printf("errors: |knotwork - Bfr 3.5.0| (Euclidean norm of the 3-vector) / bounding-box diagonal of the base "
              "positions; tolerance pos %.0e, d1 (Du, Dv) %.0e, d2 (Duu, Duv, Dvv) %.0e\n",
              kTolPos, kTolD1, kTolD2);
  for (const std::string& n : notes) std::printf("    %s\n", n.c_str());
  std::sort(bad_faces.begin(), bad_faces.end(),
            [](const FaceReport& a, const FaceReport& b) { return a.err.ratio() > b.err.ratio(); });
  for (size_t i = 0; i < bad_faces.size() && i < 10; ++i) {
    const FaceReport& r = bad_faces[i];
    std::printf("    face %d (%d sides, %s): pos %.2e d1 %.2e d2 %.2e, worst at (%.4g, %.4g)\n", r.face, r.size,
                r.regular ? "regular" : "irregular", r.err.pos, r.err.d1, r.err.d2, r.worst.u, r.worst.v);
  }
  if (bad_faces.size() > 10) std::printf("    ... %zu more faces over tolerance\n", bad_faces.size() - 10);
  if (excluded_faces > 0)
    std::printf("    %d faces (%zu samples) meet the condition of the OpenSubdiv 3.5.0 Bfr valence-2 bug (GitHub #1301, "
                "fixed in 3.5.1/3.6.0): not compared (Bfr builds a wrong patch there and may crash); see "
                "osd_bfr_350_val2_bug\n",
                excluded_faces, excluded_samples);
  if (dart_excluded > 0)
    std::printf("    %zu samples where Bfr's surface is discontinuous at a valence-2 dart corner (Far::SourcePatch "
                "ring overflow, see dart_val2_faces): not compared\n",
                dart_excluded);
  if (g_require_dart_ring && dart_excluded == 0) {
    std::printf("osd_bfr_val2_dart_ring: no sample showed the Bfr discontinuity  FAIL\n");
    return 1;
  }
  if (rotated_undecided > 0)
    std::printf("    %d samples with second derivatives too small for finite differences to tell their sign: "
                "Bfr's negated values accepted (see rotated_d2_sign)\n",
                rotated_undecided);
  if (rotated_samples > 0)
    std::printf("    %d samples in rotated sub-triangles of Bfr's triangle quadtree: expected second derivatives are "
                "Bfr's negated (OpenSubdiv bug, see rotated_d2_sign; confirmed per sample by finite differences of "
                "Bfr's first derivatives)\n",
                rotated_samples);
  if (worst.face >= 0 && worst_ratio > 0) {
    std::printf("    worst sample: face %d (u, v) = (%.6g, %.6g)\n", worst.face, worst.u, worst.v);
    const char* lbl[6] = {"P", "Du", "Dv", "Duu", "Duv", "Dvv"};
    for (int k = 0; k < 6; ++k)
      std::printf("      %-3s Bfr (%.12g, %.12g, %.12g)  knotwork (%.12g, %.12g, %.12g)\n", lbl[k], worst_bfr[3 * k],
                  worst_bfr[3 * k + 1], worst_bfr[3 * k + 2], worst_kw[3 * k], worst_kw[3 * k + 1], worst_kw[3 * k + 2]);
  }
  std::printf("osd_bfr %-32s faces %5d limit %5d (regular %5d, irregular %5d, val2-bug excluded %d)  samples %7zu  "
              "pos %.2e  d1 %.2e  d2 %.2e  worst face %d (%.4g, %.4g)  over tol: %zu samples, faces regular %d "
              "irregular %d  %s\n",
              shape.name.c_str(), shape.face_count(), limit_faces, regular_faces,
              limit_faces - regular_faces - excluded_faces, excluded_faces, samples,
              max_err.pos, max_err.d1, max_err.d2, worst.face, worst.u, worst.v, over, bad_regular, bad_irregular,
              pass ? "PASS" : "FAIL");
  if (limit_faces == 0)
    std::printf("no face has a limit surface in either library: only has_limit compared (%d faces)\n",
                shape.face_count());
  return pass ? 0 : 1;
#endif
}

// ---------------------------------------------------------------------------------------------
// osd_bfr val2bug

// Zeroes the stack below the caller's frame. On the bug faces 3.5.0 reads crease pairs from a
// stack buffer it did not write (see val2_bug_faces); clearing it first makes them (0, 0), which
// Far's factory rejects as a non-existent edge, instead of leftovers that change from run to run
// (addresses) and may index out of range (a crash in Vtr::Level::findEdge).
__attribute__((noinline)) void clear_stack() {
  volatile unsigned char buf[1 << 18];
  for (size_t i = 0; i < sizeof buf; ++i) buf[i] = 0;
}

// Runs `work` in a forked child and returns its doubles through a pipe, so that a crash of
// OpenSubdiv there does not end the test. Returns "" or why nothing came back.
std::string in_child(const std::function<std::vector<double>()>& work, std::vector<double>& out) {
  out.clear();
  int fd[2];
  if (pipe(fd) != 0) return "pipe failed";
  std::fflush(stdout);
  pid_t pid = fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    close(fd[0]);
    int rc = 0;
    try {
      std::vector<double> v = work();
      const char* p = reinterpret_cast<const char*>(v.data());
      size_t left = v.size() * sizeof(double);
      while (left > 0) {
        ssize_t n = write(fd[1], p, left);
        if (n <= 0) {
          rc = 4;
          break;
        }
        p += n;
        left -= static_cast<size_t>(n);
      }
    } catch (...) {
      rc = 3;
    }
    close(fd[1]);
    _exit(rc);
  }
  close(fd[1]);
  std::vector<char> bytes;
  char buf[4096];
  ssize_t n;
  while ((n = read(fd[0], buf, sizeof buf)) > 0) bytes.insert(bytes.end(), buf, buf + n);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return std::string("crashed (") + strsignal(WTERMSIG(status)) + ")";
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "child failed (exit " + std::to_string(WEXITSTATUS(status)) + ")";
  out.resize(bytes.size() / sizeof(double));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(double));
  return "";
}

// A mesh of my own that triggers the bug: a 3 x 2 grid of quads whose bottom-middle quad
// (A, B, C, D) is split into (A, B, C, X) and (A, X, C, D) by an interior vertex X of valence 2,
// with semi-sharp creases on B-C and C-(2,2). (A, B, C, X) has the valence-2 corner X, the
// boundary edge A-B and the crease B-C: the bug condition. (A, X, C, D) has X and the crease but
// no boundary edge: the same irregular patch type without the bug (a control).
kwosd::Shape val2_bug_mesh() {
  kwosd::Shape s;
  s.name = "catmark_val2_bug_grid";
  s.scheme = kwosd::Scheme::Catmark;
  auto vid = [](int i, int j) { return j * 4 + i; };
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 3; ++i) {
      s.positions.push_back(i);
      s.positions.push_back(j);
      s.positions.push_back(0.3 * std::sin(1.3 * i + 0.4) + 0.2 * j * j - 0.1 * i * j);
    }
  const int X = 12;
  s.positions.insert(s.positions.end(), {1.6, 0.45, 0.7});
  auto quad = [&](int a, int b, int c, int d) {
    s.face_counts.push_back(4);
    s.face_vertices.insert(s.face_vertices.end(), {a, b, c, d});
  };
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) {
      if (i == 1 && j == 0) continue;
      quad(vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1));
    }
  const int A = vid(1, 0), B = vid(2, 0), C = vid(2, 1), D = vid(1, 1);
  quad(A, B, C, X);
  quad(A, X, C, D);
  s.crease_pairs = {B, C, C, vid(2, 2)};
  s.crease_sharpness = {3.0, 2.0};
  s.face_uvs.assign(s.face_vertices.size(), -1);
  return s;
}

// Exactly known limit points of a face: the limits of the level-1 vertices on it (corners, edge
// midpoints, the centre) at their Bfr (u, v). Bfr's patches interpolate these: regular patches
// are exact, and the Gregory end caps take the limit positions as their corner points at every
// isolation depth (>= 1). The limit comes from Far::PrimvarRefiner::Limit on the descendants of
// those vertices at a level where every semi-sharp crease and corner has decayed to 0 (Limit()
// treats a vertex with sharpness left as a crease or corner, which is not its limit). Interior
// valence-2 vertices are left out: there Limit() returns the vertex's own position at every level,
// while uniform refinement converges elsewhere (catmark_val2_interior vertex 16 (0-based): Limit
// -0.0625 at level 1, refinement -0.16406, -0.13770, -0.14417, -0.14253, -0.14294, -0.14284 at
// levels 2..7, i.e. towards -1/7, which is Bfr's value).
struct KnownPoint {
  double u, v;
  double p[3];
};

std::vector<std::vector<KnownPoint>> known_points(const kwosd::Shape& shape, const std::vector<Param>& params) {
  double max_sharp = 0;
  for (double x : shape.crease_sharpness)
    if (x < 10) max_sharp = std::max(max_sharp, x);
  for (double x : shape.corner_sharpness)
    if (x < 10) max_sharp = std::max(max_sharp, x);
  const int levels = std::max(1, static_cast<int>(std::ceil(max_sharp)));
  if (levels > 7) throw std::runtime_error("semi-sharp features too sharp for the known-point reference");
  std::unique_ptr<Far::TopologyRefiner> r = kwosd::create_reference_refiner(shape);
  Far::TopologyRefiner::UniformOptions uo(levels);
  uo.fullTopologyInLastLevel = true;  // Limit() needs the last level's vertex-face relations
  r->RefineUniform(uo);
  std::vector<P3> lim = refined_limits(shape, *r, levels);
  const Far::TopologyLevel& L = r->GetLevel(0);
  const Far::TopologyLevel& last = r->GetLevel(levels);
  std::vector<std::vector<KnownPoint>> out(static_cast<size_t>(shape.face_count()));
  for (int f = 0; f < shape.face_count(); ++f) {
    const Param& p = params[static_cast<size_t>(f)];
    if (p.size == 0) continue;  // no limit surface
    Far::ConstIndexArray fv = L.GetFaceVertices(f), fe = L.GetFaceEdges(f);
    auto add = [&](double u, double v, int child) {
      for (int l = 1; l < levels; ++l) child = r->GetLevel(l).GetVertexChildVertex(child);
      if (!last.IsVertexBoundary(child) && !last.IsVertexNonManifold(child) && last.GetVertexFaces(child).size() == 2)
        return;
      KnownPoint k{u, v, {0, 0, 0}};
      for (int c = 0; c < 3; ++c) k.p[c] = lim[static_cast<size_t>(child)].v[c];
      out[static_cast<size_t>(f)].push_back(k);
    };
    const int n = fv.size();
    if (p.type == Bfr::Parameterization::QUAD) {
      static const double cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
      for (int k = 0; k < 4; ++k) {
        add(cu[k], cv[k], L.GetVertexChildVertex(fv[k]));
        add(0.5 * (cu[k] + cu[(k + 1) % 4]), 0.5 * (cv[k] + cv[(k + 1) % 4]), L.GetEdgeChildVertex(fe[k]));
      }
      add(0.5, 0.5, L.GetFaceChildVertex(f));
    } else if (p.type == Bfr::Parameterization::QUAD_SUBFACES) {
      // Sub-face k (Bfr::Parameterization::GetEdgeCoord): vertex k at the tile origin, the
      // midpoint of edge k at +(1/2, 0), the centre at +(1/2, 1/2), that of edge k-1 at +(0, 1/2).
      for (int k = 0; k < n; ++k) {
        double tu = p.tile[2 * k], tv = p.tile[2 * k + 1];
        add(tu, tv, L.GetVertexChildVertex(fv[k]));
        add(tu + 0.5, tv, L.GetEdgeChildVertex(fe[k]));
        add(tu + 0.5, tv + 0.5, L.GetFaceChildVertex(f));
        add(tu, tv + 0.5, L.GetEdgeChildVertex(fe[(k + n - 1) % n]));
      }
    }
    // Triangles (Loop): not used here (the bug is shown on Catmull-Clark meshes).
  }
  return out;
}

// One mesh of the val2bug test: Bfr and knotwork against the known limit points on the faces of
// the bug condition and (control) on the other irregular faces. Returns "" on the expected
// outcome, else why not. `*triggered` tells whether the mesh has faces of the condition.
std::string val2_bug_mesh_check(const kwosd::Shape& shape, bool* triggered) {
  const double diag = kwosd::bbox_diagonal(shape.positions, 3);
  print_shape_header(shape, diag);
  std::unique_ptr<Far::TopologyRefiner> refiner = kwosd::create_reference_refiner(shape);
  const std::vector<char> bug = val2_bug_faces(*refiner);
  BfrEval bfr(*refiner, shape.positions);
  // Parameterizations from the face sizes (no surface built: building one on a bug face may
  // crash); regular or not from the surface on the other faces.
  std::vector<Param> params(static_cast<size_t>(shape.face_count()));
  std::vector<char> irregular(params.size(), 1);
  for (int f = 0; f < shape.face_count(); ++f) {
    if (!bfr.has_limit(f)) continue;
    params[static_cast<size_t>(f)] = param_of(Bfr::Parameterization(refiner->GetSchemeType(), shape.face_counts[f]));
    if (!bug[static_cast<size_t>(f)] && bfr.init(f)) irregular[static_cast<size_t>(f)] = bfr.surface().IsRegular() ? 0 : 1;
  }
  std::vector<std::vector<KnownPoint>> known = known_points(shape, params);
  int nbug = 0;
  for (char b : bug) nbug += b;
  *triggered = nbug > 0;
  std::printf("  faces meeting the bug condition:");
  for (size_t f = 0; f < bug.size(); ++f)
    if (bug[f]) std::printf(" %zu", f);
  std::printf("%s\n", nbug ? "" : " none");
  if (nbug == 0) return "";

#ifdef KW_OSD_HAVE_KNOTWORK_SURFACE
  KwSurface kw;
  std::string why;
  kw_status st = kw_surface(shape, kw, why);
  if (st != KW_STATUS_OK) return "kw_subdiv_surface_new failed: " + why;
#endif
  // Max |engine - known limit| / diag, over bug faces and over the control faces (the other
  // irregular faces: the same kind of patch, where Bfr is right).
  double bfr_bug = 0, bfr_ctl = 0, kw_bug = 0, kw_ctl = 0;
  int ctl_faces = 0, worst_face = -1, crashes = 0;
  size_t npts_bug = 0, npts_ctl = 0;
  std::string kw_err, ctl_err;
  const bool debug = std::getenv("KW_OSD_BFR_DEBUG") != nullptr;
  for (int f = 0; f < shape.face_count(); ++f) {
    const std::vector<KnownPoint>& kp = known[static_cast<size_t>(f)];
    const bool is_bug = bug[static_cast<size_t>(f)] != 0;
    if (kp.empty() || (!is_bug && !irregular[static_cast<size_t>(f)])) continue;
    if (!is_bug) ++ctl_faces;
    // Bfr's positions at the known points; on bug faces in a child process (3.5.0 may read
    // uninitialised crease pairs there and crash in Vtr::Level::findEdge).
    auto bfr_points = [&]() {
      std::vector<double> out;
      if (is_bug) clear_stack();
      if (!bfr.init(f)) return out;
      std::vector<double> ev(kValues);
      for (const KnownPoint& k : kp) {
        bfr.evaluate(k.u, k.v, ev.data());
        out.insert(out.end(), ev.begin(), ev.begin() + 3);
      }
      return out;
    };
    std::vector<double> bp;
    std::string crash;
    if (is_bug)
      crash = in_child(bfr_points, bp);
    else
      bp = bfr_points();
    if (crash.empty() && bp.size() != 3 * kp.size()) crash = "Bfr InitVertexSurface failed";
    double fb = crash.empty() ? 0 : std::numeric_limits<double>::infinity(), fk = 0;
#ifdef KW_OSD_HAVE_KNOTWORK_SURFACE
    std::vector<Sample> s;
    for (const KnownPoint& k : kp) s.push_back({f, k.u, k.v});
    std::vector<double> got;
    if ((st = kw_evaluate(kw, s, 0, s.size(), got, why)) != KW_STATUS_OK) {
      kw_err = "kw_subdiv_surface_evaluate failed on face " + std::to_string(f) + ": " + why;
      fk = std::numeric_limits<double>::infinity();
    }
#endif
    for (size_t i = 0; i < kp.size(); ++i) {
      if (crash.empty()) {
        double e = diff3(&bp[3 * i], kp[i].p) / diag;
        fb = std::max(fb, e);
        if (debug && e > kTolPos)
          std::printf("    face %d (%g, %g): Bfr (%.9g %.9g %.9g) limit (%.9g %.9g %.9g)\n", f, kp[i].u, kp[i].v,
                      bp[3 * i], bp[3 * i + 1], bp[3 * i + 2], kp[i].p[0], kp[i].p[1], kp[i].p[2]);
      }
#ifdef KW_OSD_HAVE_KNOTWORK_SURFACE
      if (got.size() == kp.size() * kValues) fk = std::max(fk, diff3(&got[i * kValues], kp[i].p) / diag);
#endif
    }
    std::printf("  face %d (%d sides, %s): %zu known limit points; max |Bfr 3.5.0 - limit| %s, max |knotwork - limit| "
                "%.3e (/ diagonal)\n",
                f, params[static_cast<size_t>(f)].size,
                is_bug ? "bug condition" : "irregular, control", kp.size(),
                crash.empty() ? fmt_e(fb).c_str() : ("none: Bfr " + crash).c_str(), fk);
    if (is_bug) {
      crashes += crash.empty() ? 0 : 1;
      if (fb > bfr_bug || worst_face < 0) worst_face = f;
      bfr_bug = std::max(bfr_bug, fb);
      kw_bug = std::max(kw_bug, fk);
      npts_bug += kp.size();
    } else {
      if (!crash.empty()) ctl_err = "Bfr failed on control face " + std::to_string(f) + ": " + crash + "; ";
      bfr_ctl = std::max(bfr_ctl, fb);
      kw_ctl = std::max(kw_ctl, fk);
      npts_ctl += kp.size();
    }
  }
  std::printf("  bug-condition faces %d (%zu points, Bfr crashed on %d): Bfr 3.5.0 %s (worst face %d), knotwork %.3e; "
              "other irregular faces %d (%zu points): Bfr %.3e, knotwork %.3e\n",
              nbug, npts_bug, crashes, fmt_e(bfr_bug).c_str(), worst_face, kw_bug, ctl_faces, npts_ctl, bfr_ctl, kw_ctl);
  std::string fail = ctl_err;
  // The bug must show (a deviation far above the 1e-10 tolerance, or a crash), while Bfr is
  // exact where the condition does not hold (so the known points and their (u, v) are right).
  if (!(bfr_bug > 1e-6)) fail += "Bfr 3.5.0 matches the limit on the bug-condition faces (no bug to exclude?); ";
  if (!(bfr_ctl <= kTolPos)) fail += "Bfr misses the known limit points on the control faces (test broken?); ";
#ifdef KW_OSD_HAVE_KNOTWORK_SURFACE
  if (!kw_err.empty()) fail += kw_err + "; ";
  if (!(kw_bug <= kTolPos)) fail += "knotwork misses the limit on the bug-condition faces; ";
  if (!(kw_ctl <= kTolPos)) fail += "knotwork misses the limit on the control faces; ";
#endif
  return fail;
}

int run_val2bug(const std::vector<std::string>& paths) {
  std::printf("OpenSubdiv %d.%d.%d: Bfr::Surface bug at faces with an interior valence-2 corner, a boundary edge and "
              "sharp edges around (GitHub #1301, commit 51eb6a04, fixed in 3.5.1 and 3.6.0); compared at exactly "
              "known limit points (limits of level-1 vertices)\n",
              OPENSUBDIV_VERSION_MAJOR, OPENSUBDIV_VERSION_MINOR, OPENSUBDIV_VERSION_PATCH);
  if (!kHasVal2Bug) {
    std::printf("this OpenSubdiv has the fix: nothing to show (skipped)\n");
    return kSkip;
  }
  bool ok = true, any = false;
  std::vector<kwosd::Shape> shapes;
  shapes.push_back(val2_bug_mesh());
  for (const std::string& p : paths) shapes.push_back(kwosd::read_obj(p));
  for (size_t i = 0; i < shapes.size(); ++i) {
    bool triggered = false;
    std::string fail = val2_bug_mesh_check(shapes[i], &triggered);
    // The built-in mesh must trigger; corpus shapes are reported either way.
    if (i == 0 && !triggered) fail += "the built-in mesh does not meet the condition; ";
    any = any || triggered;
    std::printf("  %s: %s\n", shapes[i].name.c_str(), fail.empty() ? "as expected" : ("FAIL: " + fail).c_str());
    ok = ok && fail.empty();
  }
#ifndef KW_OSD_HAVE_KNOTWORK_SURFACE
  std::printf("the installed knotwork.h has no kw_subdiv_surface_new: only Bfr was checked (skipped)\n");
  return ok ? kSkip : 1;
#endif
  std::printf("osd_bfr_350_val2_bug: %s\n", ok && any ? "PASS" : "FAIL");
  return ok && any ? 0 : 1;
}

// ---------------------------------------------------------------------------------------------
// osd_bfr chaikin

// One mesh of the chaikin test. Under Chaikin creasing OpenSubdiv has two answers: Bfr's surface,
// built on sparse levels whose incomplete vertices get guessed rules (see sparse_rule_diffs and
// osd_bfr_chaikin_incomplete_crease), and the limit of uniform refinement (uniform_limit). knotwork
// gives each in its mode: at every grid sample of every face with a limit surface (except those of
// the val2 bug) the compatible surface must be Bfr's, and the exact surface the uniform limit
// wherever that is exact (positions, / bounding-box diagonal; not at interior valence-2 vertices,
// which have no reference, nor at darts, where Limit() is an approximation). Faces with an
// interior valence-2 corner, where Bfr's own surface may jump (dart_val2_faces), are left to
// `osd_bfr shape`, which compares them sample by sample. Returns "" when both hold;
// `*bfr_worst` gets the largest |Bfr - uniform limit|.
std::string chaikin_mesh_check(const kwosd::Shape& shape, double* bfr_worst) {
  const double diag = kwosd::bbox_diagonal(shape.positions, 3);
  print_shape_header(shape, diag);
  std::unique_ptr<Far::TopologyRefiner> refiner = kwosd::create_reference_refiner(shape);
  const std::vector<char> bug = val2_bug_faces(*refiner), dart = dart_val2_faces(*refiner);
  BfrEval bfr(*refiner, shape.positions);
  std::vector<Param> params(static_cast<size_t>(shape.face_count()));
  std::vector<Sample> samples;
  for (int f = 0; f < shape.face_count(); ++f) {
    if (!bfr.has_limit(f) || bug[static_cast<size_t>(f)]) continue;
    params[static_cast<size_t>(f)] = param_of(Bfr::Parameterization(refiner->GetSchemeType(), shape.face_counts[f]));
    face_samples(f, params[static_cast<size_t>(f)], samples);
  }
  if (samples.empty()) {
    std::printf("  no face with a limit surface: nothing to compare\n");
    *bfr_worst = 0;
    return "";
  }
  const UniformLimit uni = uniform_limit(shape, params, samples);
  std::vector<double> bp(samples.size() * 3, std::numeric_limits<double>::quiet_NaN()), ev(kValues);
  for (size_t i = 0; i < samples.size(); ++i) {
    if (i == 0 || samples[i].face != samples[i - 1].face)
      if (!bfr.init(samples[i].face)) return "Bfr InitVertexSurface failed on face " + std::to_string(samples[i].face);
    bfr.evaluate(samples[i].u, samples[i].v, ev.data());
    std::copy(ev.begin(), ev.begin() + 3, bp.begin() + static_cast<std::ptrdiff_t>(3 * i));
  }
  // Per face: max |Bfr - uniform|, |compatible - Bfr|, |exact - uniform|.
  struct F {
    double bfr_uni = 0, compat_bfr = 0, exact_uni = 0;
  };
  std::vector<F> per(params.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!uni.valid[i]) continue;
    F& x = per[static_cast<size_t>(samples[i].face)];
    x.bfr_uni = std::max(x.bfr_uni, diff3(&bp[3 * i], &uni.pos[3 * i]) / diag);
  }
  std::string fail;
  double compat_worst = 0, exact_worst = 0;
#ifdef KW_OSD_HAVE_KNOTWORK_SURFACE
  for (const uint32_t mode : {KW_SUBDIV_LIMIT_COMPATIBLE, KW_SUBDIV_LIMIT_EXACT}) {
    KwSurface kw;
    std::string why;
    if (kw_surface(shape, kw, why, mode) != KW_STATUS_OK) return "kw_subdiv_surface_new failed: " + why;
    std::vector<double> got;
    if (kw_evaluate(kw, samples, 0, samples.size(), got, why) != KW_STATUS_OK)
      return "kw_subdiv_surface_evaluate failed: " + why;
    for (size_t i = 0; i < samples.size(); ++i) {
      F& x = per[static_cast<size_t>(samples[i].face)];
      if (mode == KW_SUBDIV_LIMIT_COMPATIBLE) {
        if (dart[static_cast<size_t>(samples[i].face)]) continue;
        x.compat_bfr = std::max(x.compat_bfr, diff3(&got[i * kValues], &bp[3 * i]) / diag);
      } else if (uni.valid[i] && !uni.dart[i]) {
        const double e = diff3(&got[i * kValues], &uni.pos[3 * i]) / diag;
        if (e > kTolPos && std::getenv("KW_DEBUG"))
          std::printf("    exact: face %d (%g, %g) %.3e\n", samples[i].face, samples[i].u, samples[i].v, e);
        x.exact_uni = std::max(x.exact_uni, e);
      }
    }
  }
#endif
  double bfr_uni = 0;
  int diverging = 0;
  const size_t darts = static_cast<size_t>(std::count(uni.dart.begin(), uni.dart.end(), 1));
  for (size_t f = 0; f < per.size(); ++f) {
    const F& x = per[f];
    bfr_uni = std::max(bfr_uni, x.bfr_uni);
    compat_worst = std::max(compat_worst, x.compat_bfr);
    exact_worst = std::max(exact_worst, x.exact_uni);
    diverging += x.bfr_uni > kTolPos ? 1 : 0;
    if (x.bfr_uni > kTolPos || x.compat_bfr > kTolPos || x.exact_uni > kTolPos)
      std::printf("  face %zu: max |Bfr - uniform| %.3e, |knotwork compatible - Bfr| %.3e, |knotwork exact - uniform| "
                  "%.3e\n",
                  f, x.bfr_uni, x.compat_bfr, x.exact_uni);
  }
  std::printf("  %zu samples, uniform level %d, %zu at interior valence-2 vertices (no uniform reference), %zu at darts "
              "(the uniform reference approximate there, exact surface not compared): Bfr leaves the uniform limit on %d "
              "faces (max %.3e); knotwork compatible - Bfr %.3e, exact - uniform %.3e\n",
              samples.size(), uni.level, uni.val2, darts, diverging, bfr_uni, compat_worst, exact_worst);
  *bfr_worst = bfr_uni;
#ifdef KW_OSD_HAVE_KNOTWORK_SURFACE
  if (!(compat_worst <= kTolPos)) fail += "knotwork's compatible surface misses Bfr's; ";
  if (!(exact_worst <= kTolPos)) fail += "knotwork's exact surface misses the uniform limit; ";
#endif
  return fail;
}

int run_chaikin(const std::vector<std::string>& paths) {
  std::printf("OpenSubdiv %d.%d.%d with Chaikin creasing: Bfr::Surface and uniform refinement + "
              "Far::PrimvarRefiner::Limit, against knotwork's compatible and exact surfaces (positions at the osd_bfr "
              "grid samples, / bounding-box diagonal)\n",
              OPENSUBDIV_VERSION_MAJOR, OPENSUBDIV_VERSION_MINOR, OPENSUBDIV_VERSION_PATCH);
  bool ok = true;
  double worst = 0;
  for (const std::string& p : paths) {
    kwosd::Shape shape = kwosd::read_obj(p);
    double w = 0;
    std::string fail = chaikin_mesh_check(shape, &w);
    worst = std::max(worst, w);
    std::printf("  %s: %s\n", shape.name.c_str(), fail.empty() ? "as expected" : ("FAIL: " + fail).c_str());
    ok = ok && fail.empty();
  }
  if (!(worst > 1e-6)) {
    std::printf("  FAIL: Bfr matches the uniform limit everywhere (max %.3e): the two answers are not told apart\n", worst);
    ok = false;
  }
#ifndef KW_OSD_HAVE_KNOTWORK_SURFACE
  std::printf("the installed knotwork.h has no kw_subdiv_surface_new: only Bfr was checked (skipped)\n");
  return ok ? kSkip : 1;
#endif
  std::printf("osd_bfr_chaikin_sparse: %s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}

// osd_bfr chaikinrules SHAPE.obj ...: why Bfr leaves the uniform limit under Chaikin creasing. Every
// face of each shape is refined as Bfr refines it (sparse_rule_diffs); the test passes when some
// sparse-level vertices carry the guessed rule (a crease or smooth vertex where uniform refinement
// has a dart with one semi-sharp edge) and no vertex differs in any other way.
int run_chaikin_rules(const std::vector<std::string>& paths) {
  std::printf("OpenSubdiv %d.%d.%d: vertex rules of Bfr's sparse refinement (RefineAdaptive on one face, every face) "
              "against uniform refinement, vertices matched by position\n",
              OPENSUBDIV_VERSION_MAJOR, OPENSUBDIV_VERSION_MINOR, OPENSUBDIV_VERSION_PATCH);
  RuleDiffs all;
  for (const std::string& p : paths) {
    kwosd::Shape shape = kwosd::read_obj(p);
    std::unique_ptr<Far::TopologyRefiner> uni = kwosd::create_reference_refiner(shape);
    uni->RefineUniform(Far::TopologyRefiner::UniformOptions(6));
    const std::vector<std::vector<P3>> pu = level_positions(shape, *uni);
    RuleDiffs sum;
    int faces = 0;
    for (int f = 0; f < shape.face_count(); ++f) {
      const RuleDiffs d = sparse_rule_diffs(shape, *uni, pu, f, true);
      sum.guessed += d.guessed;
      sum.other += d.other;
      sum.matched += d.matched;
      faces += d.guessed > 0 ? 1 : 0;
    }
    std::printf("  %s: %zu sparse-level vertices (on %d faces) tagged crease or smooth where uniform refinement has a "
                "dart, %zu other rule differences, %zu vertices matched\n",
                shape.name.c_str(), sum.guessed, faces, sum.other, sum.matched);
    all.guessed += sum.guessed;
    all.other += sum.other;
  }
  const bool ok = all.guessed > 0 && all.other == 0;
  std::printf("osd_bfr_chaikin_incomplete_crease: %s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}

}  // namespace

// osd_bfr bench: the time to evaluate every sample of a shape's grid (position and both
// derivative orders), Bfr (factory + a Surface per face + Evaluate per sample, as a Bfr user
// would) beside knotwork (kw_subdiv_surface_new + one kw_subdiv_surface_evaluate call over all
// samples, threads as RAYON_NUM_THREADS allows), best of `reps`; "again" is a second call on
// the same knotwork surface, whose patch trees are then cached. Not a test: BENCHMARKS.md.
int run_bench(const std::string& path, int reps) {
#ifndef KW_OSD_HAVE_KNOTWORK_SURFACE
  std::printf("the installed knotwork.h has no kw_subdiv_surface_new (skipped)\n");
  return kSkip;
#else
  kwosd::Shape shape = kwosd::read_obj(path);
  std::unique_ptr<Far::TopologyRefiner> refiner = kwosd::create_reference_refiner(shape);
  std::vector<Sample> fs;
  {
    BfrEval probe(*refiner, shape.positions);
    for (int f = 0; f < shape.face_count(); ++f)
      if (probe.has_limit(f))
        face_samples(f, param_of(Bfr::Parameterization(refiner->GetSchemeType(), shape.face_counts[f])), fs);
  }
  using clock = std::chrono::steady_clock;
  double best_bfr = 1e300, best_kw = 1e300, best_again = 1e300, sink = 0;
  std::vector<double> out(kValues), got;
  for (int r = 0; r < reps; ++r) {
    auto t0 = clock::now();
    BfrEval bfr(*refiner, shape.positions);
    int current = -1;
    for (const Sample& x : fs) {
      if (x.face != current) {
        if (!bfr.init(x.face)) continue;
        current = x.face;
      }
      bfr.evaluate(x.u, x.v, out.data());
      sink += out[0];
    }
    best_bfr = std::min(best_bfr, std::chrono::duration<double>(clock::now() - t0).count());
    t0 = clock::now();
    KwSurface kw;
    std::string why;
    if (kw_surface(shape, kw, why) != KW_STATUS_OK || kw_evaluate(kw, fs, 0, fs.size(), got, why) != KW_STATUS_OK) {
      std::printf("%s: knotwork failed: %s\n", shape.name.c_str(), why.c_str());
      return 1;
    }
    sink += got[0];
    best_kw = std::min(best_kw, std::chrono::duration<double>(clock::now() - t0).count());
    // The same queries again on the same surface: its patch trees are built.
    t0 = clock::now();
    if (kw_evaluate(kw, fs, 0, fs.size(), got, why) != KW_STATUS_OK) {
      std::printf("%s: knotwork failed: %s\n", shape.name.c_str(), why.c_str());
      return 1;
    }
    sink += got[0];
    best_again = std::min(best_again, std::chrono::duration<double>(clock::now() - t0).count());
  }
  std::printf("bench %-28s samples %7zu  Bfr %8.2f ms (%6.2f us/sample)  knotwork %8.2f ms (%6.2f us/sample)  "
              "knotwork/Bfr time %.2f  again %8.2f ms (%6.2f us/sample, %.2f)  [%g]\n",
              shape.name.c_str(), fs.size(), 1e3 * best_bfr, 1e6 * best_bfr / fs.size(), 1e3 * best_kw,
              1e6 * best_kw / fs.size(), best_kw / best_bfr, 1e3 * best_again, 1e6 * best_again / fs.size(),
              best_again / best_bfr, sink == 0 ? 0.0 : 1.0);
  return 0;
#endif
}

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "skip") == 0) {
    std::printf("%s\n", argv[2]);
    return kSkip;
  }
  const bool shape_mode = argc == 3 && std::strcmp(argv[1], "shape") == 0;
  const bool bug_mode = argc >= 2 && std::strcmp(argv[1], "val2bug") == 0;
  const bool chaikin_mode = argc >= 3 && std::strcmp(argv[1], "chaikin") == 0;
  const bool dart_mode = argc == 3 && std::strcmp(argv[1], "dartring") == 0;
  if (argc >= 3 && std::strcmp(argv[1], "chaikinrules") == 0) {
    try {
      return run_chaikin_rules(std::vector<std::string>(argv + 2, argv + argc));
    } catch (const std::exception& e) {
      std::printf("%s: error: %s  FAIL\n", argv[2], e.what());
      return 1;
    }
  }
  if (argc >= 3 && std::strcmp(argv[1], "bench") == 0) return run_bench(argv[2], argc > 3 ? std::atoi(argv[3]) : 3);
  if (dart_mode) g_require_dart_ring = true;
  if (!shape_mode && !bug_mode && !chaikin_mode && !dart_mode) {
    std::fprintf(stderr, "usage: %s shape SHAPE.obj | dartring SHAPE.obj | bench SHAPE.obj [REPS] | val2bug [SHAPE.obj ...] | chaikin SHAPE.obj ... | chaikinrules SHAPE.obj ... | skip MESSAGE\n", argv[0]);
    return 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // keep the log up to a crash
  auto t0 = std::chrono::steady_clock::now();
  int rc;
  try {
    const std::vector<std::string> rest(argv + 2, argv + argc);
    rc = (shape_mode || dart_mode) ? run_shape(argv[2]) : chaikin_mode ? run_chaikin(rest) : run_val2bug(rest);
  } catch (const std::exception& e) {
    std::printf("%s: error: %s  FAIL\n", argc > 2 ? argv[2] : argv[1], e.what());
    rc = 1;
  }
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("time %.3f s\n", secs);
  return rc;
}
