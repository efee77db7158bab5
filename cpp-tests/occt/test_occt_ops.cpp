// Cross-check of knotwork's curve operations against Open CASCADE 7.6 (Geom_BSplineCurve in 3D,
// Geom2d_BSplineCurve in 2D; GC_Make* + GeomConvert for conics).
//
// Random curves (fixed seed): degree 1..9, 2D and 3D, polynomial and rational (weights
// log-uniform in 1e-2..1e2), clamped and unclamped (OCCT's non-periodic B-splines accept any end
// multiplicity 1..p+1); the 72 kinds cycle, 4 curves each by default (occt_common.hpp has the
// generator). On each curve:
//
//  insert_knot   kw_nurbs_curve_insert_knot(u, r) vs InsertKnot: u random inside the domain, an
//                existing interior knot, and (unclamped curves) a domain end; r up to p minus the
//                multiplicity already there. 3D alternates InsertKnot(u, r, 0, Add = true) and
//                InsertKnot(u, m + r, 0, Add = false); 2D has no Add flag
//                (Geom2d_BSplineCurve::InsertKnot sets the multiplicity), so it alternates
//                InsertKnot(u, m + r) and InsertKnots({u}, {r}, 0, Add = true).
//  refine        kw_nurbs_curve_refine(X) and kw_nurbs_curve_refine_oslo(X) vs InsertKnots(distinct X,
//                multiplicities, 0, Add = true), X = 1..40 knots: new values (some repeated),
//                existing knots, domain ends.
//  refine_midpoints  kw_nurbs_curve_refine_midpoints(1) vs InsertKnots of the midpoint of every
//                non-empty domain interval, once each.
//  remove        (a) round trip: insert u r times, remove it r times with tolerance 1e-6 in both
//                (kw_nurbs_curve_remove_knot(u, r, 1e-6) vs RemoveKnot(index, 0, 1e-6)). The exact
//                answer is the input. Required of knotwork: the deviation stays within tol, the
//                knot vector is the input's (plus the copies not removed), and after a complete
//                round trip the geometry is within max(1e-12, a first-order rounding-error bound
//                of its removal recursions, see removal_error_bound) of the input: removing a
//                knot close to another knot is ill-conditioned (divisions by the insertion
//                ratios), in OCCT as well. Whether each library removes all r is reported.
//                (b) needed knots: remove once (i) an existing interior knot of the random curve,
//                (ii) a knot inserted once and then made necessary by moving one of the new control
//                points by eps * size, eps in 1e-10..1e-3. The deviation D of each library's
//                removed curve is measured densely, each library's acceptance threshold (smallest
//                accepting tolerance) is found by bisection, and both are asked at 1e-3 D and 1e3 D.
//                knotwork documents that an accepted removal moves the curve by at most tol: that
//                is required. OCCT's tolerance bounds per-coordinate differences of homogeneous
//                poles, not the curve: its behaviour is reported.
//  elevate       kw_nurbs_curve_elevate_degree(t), t = 1..3, vs IncreaseDegree(p + t): the result
//                is unique (clamped), so knots exactly, poles, weights and geometry. OCCT's
//                IncreaseDegree does not support unclamped non-periodic input (it throws or
//                changes the domain; counted and printed): there the reference is OCCT's
//                Segment(a, b) (a clamping) followed by IncreaseDegree.
//  segment       kw_nurbs_curve_segment(t0, t1) vs Segment(t0, t1, 0) on a copy: random, at knots,
//                at the domain ends. Both documented clamped: same representation. theTolerance = 0
//                instead of the default Precision::PConfusion(): with 1e-9 OCCT snaps a t0 or t1
//                within 1e-9 of a knot onto the knot, and its domain then differs from the
//                requested one; with 0 it snaps only within Epsilon(|u|).
//  split         kw_nurbs_curve_split(t) vs Segment(a, t, 0) and Segment(t, b, 0) on two copies.
//                Same representation on clamped input; knotwork keeps an unclamped outer end of
//                the input (OCCT's Segment clamps it), so geometry only there.
//
// Metrics: geometry |kw - x| / size at >= 66 parameters (64 random, the ends, every knot of the
// input and of both results in the range), size = bounding-box diagonal of the input's control
// points, tolerance 1e-12, against OCCT's result and against the input (every operation leaves
// the curve unchanged, so the input is the ground truth: a kw-vs-OCCT excess with knotwork within
// tolerance of the input and OCCT outside it is attributed to OCCT and reported apart).
// Control points: the same metric; weights |w_kw - w_occt| / w_occt, tolerance 1e-12 (the weights
// after insertion, refinement, segmenting and degree elevation are positive combinations of the
// input weights, so a stable algorithm computes each to a few ulps relative; OCCT's, including
// its averaging degree elevation, do). Knot vectors: exact.
//
// Conics: kw_nurbs_curve_circle vs GC_MakeCircle, kw_nurbs_curve_ellipse_arc with rx = ry vs
// GC_MakeArcOfCircle, kw_nurbs_curve_ellipse_arc vs GC_MakeArcOfEllipse (a tenth of them over a
// full period), OCCT's curve converted with GeomConvert::CurveToBSplineCurve. The
// parameterizations differ, so the comparison is geometric: each of 1002 knotwork points is
// projected onto OCCT's B-spline and each of 1002 OCCT points onto knotwork's curve (closest
// point by safeguarded Newton next to the two nearest of 65 samples; the metric is checked on a
// circle enlarged by 1e-13); start and end points are compared directly. Metric: distance /
// (|center| + max radius), the magnitude of the coordinates, to which their rounding error is
// relative. Tolerance 1e-14.
//
// Usage: test_occt_ops [--curves N (288)] [--conics N (200 of each kind)] [--seed S] [--print N (25)]
//                      [--dump CURVE]   (--dump prints the input spline of one curve as C arrays)
// Exit status 0 when every required comparison passes, 1 otherwise.

#include "occt_common.hpp"

#include <GC_MakeArcOfCircle.hxx>
#include <GC_MakeArcOfEllipse.hxx>
#include <GC_MakeCircle.hxx>
#include <GeomConvert.hxx>
#include <Geom_Circle.hxx>
#include <Geom_Ellipse.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <Standard_Version.hxx>
#include <gp_Ax2.hxx>
#include <gp_Circ.hxx>
#include <gp_Elips.hxx>
#include <gp_Vec.hxx>

#include <cstdlib>
#include <functional>
#include <limits>

namespace {

using kwo::KwCurve;
using kwo::Occt;
using kwo::Report;
using kwo::Rng;
using kwo::Spline;
using kwo::Vec3;

constexpr double kGeomTol = 1e-12;    // geometry and control points, relative to the polygon size
constexpr double kWeightTol = 1e-12;  // weights, relative to each weight
constexpr double kConicTol = 1e-14;   // conics, relative to |center| + max radius
constexpr double kRoundTripTol = 1e-6;

// One random curve under test, with its knotwork handle and the per-curve random stream.
struct Case {
  Report& rep;
  Rng rng;
  const Spline& in;
  const kw_nurbs_curve* kin;
  double size;
  std::string id;
};

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

std::string knots_text(const std::vector<double>& k) {
  std::string s = "[";
  for (size_t i = 0; i < k.size(); ++i) s += (i ? ", " : "") + fmt("%.17g", k[i]);
  return s + "]";
}

bool positive_weights(const Spline& s) {
  return std::all_of(s.weights.begin(), s.weights.end(), [](double w) { return w > 0; });
}

using PointsFn = std::function<std::vector<Vec3>(const std::vector<double>&)>;
PointsFn kw_fn(const kw_nurbs_curve* h) {
  return [h](const std::vector<double>& ts) { return kwo::kw_points(h, ts); };
}
PointsFn occt_fn(const Occt& o) {
  return [&o](const std::vector<double>& ts) { return o.values(ts); };
}

// Dense deviation between curves a and b over [lo, hi] (600 random parameters, the ends, the
// knots of `s`).
double deviation(Rng& rng, const Spline& s, double lo, double hi, const PointsFn& a, const PointsFn& b) {
  const std::vector<double> ts = kwo::sample_parameters(rng, lo, hi, 600, {&s});
  return kwo::max_distance(a(ts), b(ts));
}

// How OCCT's result is compared with knotwork's.
enum class Rep {
  kSame,      // the same (unique) representation: flat knots exactly, poles, weights, geometry
  kGeometry,  // different representations by design: geometry only
  kRoundTrip  // both should return the input: knots exactly, poles reported, geometry
};

// Compares knotwork's result `kr` with OCCT's `orr` over [a, b], which must be the domain of
// both. Every operation tested leaves the curve unchanged over [a, b], so the input (evaluated by
// knotwork, accurate to ~1e-16 of the size) is the ground truth for the geometry, and
// kw-vs-input is the requirement; kw-vs-OCCT is required too except where OCCT is the one off
// (knotwork within the tolerance of the input, OCCT not): such cases are reported apart.
void compare(Case& c, const std::string& op, const kw_nurbs_curve* kr, const Occt& orr, double a, double b, Rep mode,
             const std::string& ctx, double kw_tol = kGeomTol) {
  const Spline ks = kwo::kw_read(kr), os = orr.read();
  const bool rat = c.in.rational;
  double ka = NAN, kb = NAN;
  kwo::kw_check(kw_nurbs_curve_domain(kr, &ka, &kb), "kw_nurbs_curve_domain");
  const bool domains = ka == a && kb == b && orr.first() == a && orr.last() == b;
  c.rep.exact(op, "domains = requested range", domains, rat,
              ctx + fmt(": kw [%.17g, %.17g]", ka, kb) + fmt(" OCCT [%.17g, %.17g]", orr.first(), orr.last()) + fmt(" wanted [%.17g, %.17g]", a, b));
  c.rep.exact(op, "kw weights > 0", positive_weights(ks), rat, ctx);
  if (!domains || !positive_weights(ks)) return;
  if (mode == Rep::kSame) {
    const bool knots = ks.degree == os.degree && ks.knots == os.knots;
    c.rep.exact(op, "degree and flat knots", knots, rat,
                ctx + "\n    kw   p=" + std::to_string(ks.degree) + " " + knots_text(ks.knots) + "\n    OCCT p=" + std::to_string(os.degree) +
                    " " + knots_text(os.knots));
    if (knots) {
      // Control points that influence the curve over its domain: unique. The others (beyond an
      // unclamped end knot raised to multiplicity p) are reported only.
      // Polynomial curves: every control point within 1e-12 of the size. Rational curves: the
      // homogeneous control points (w P, w) within 1e-12 of their largest coordinate (see
      // max_homogeneous_difference); per-point and per-weight differences are reported.
      const auto [dp, dw] = kwo::max_pole_differences(ks, os, 1);
      if (!rat) {
        c.rep.add(op, "control points kw vs OCCT", kGeomTol, true, dp / c.size, rat, ctx);
      } else {
        c.rep.add(op, "homogeneous control points kw vs OCCT", kGeomTol, true, kwo::max_homogeneous_difference(ks, os), rat, ctx);
        c.rep.add(op, "control points kw vs OCCT, rational (info)", kGeomTol, false, dp / c.size, rat, ctx);
        c.rep.add(op, "weights kw vs OCCT, relative each (info)", kWeightTol, false, dw, rat, ctx);
      }
      const auto [xp, xw] = kwo::max_pole_differences(ks, os, 2);
      if (xp > 0 || xw > 0)
        c.rep.add(op, "control points without influence on the domain, kw vs OCCT", kGeomTol, false, std::max(xp / c.size, xw), rat, ctx);
    }
  } else if (mode == Rep::kRoundTrip) {
    // Knot removal computes the poles by dividing by the insertion ratios (A5.8), so their error
    // grows with the conditioning of the removal equations, and for a rational curve a
    // Euclidean pole's error also grows with w_max / w_i: reported only; the geometry below is
    // required.
    c.rep.exact(op, "kw flat knots = input's", ks.knots == c.in.knots, rat, ctx + " kw " + knots_text(ks.knots));
    c.rep.exact(op, "OCCT flat knots = input's", os.knots == c.in.knots, rat, ctx + " OCCT " + knots_text(os.knots), false);
    if (ks.knots == c.in.knots) {
      const auto [dp, dw] = kwo::max_pole_differences(ks, c.in);
      c.rep.add(op, "kw control points vs input", kGeomTol, false, dp / c.size, rat, ctx);
      c.rep.add(op, "kw weights vs input (relative)", kWeightTol, false, dw, rat, ctx);
    }
    if (os.knots == c.in.knots) {
      const auto [dp, dw] = kwo::max_pole_differences(os, c.in);
      c.rep.add(op, "OCCT control points vs input", kGeomTol, false, dp / c.size, rat, ctx);
      c.rep.add(op, "OCCT weights vs input (relative)", kWeightTol, false, dw, rat, ctx);
    }
  }
  const std::vector<double> ts = kwo::sample_parameters(c.rng, a, b, 64, {&c.in, &ks, &os});
  const std::vector<Vec3> pk = kwo::kw_points(kr, ts), po = orr.values(ts), pi = kwo::kw_points(c.kin, ts);
  const double e_ko = kwo::max_distance(pk, po) / c.size, e_ki = kwo::max_distance(pk, pi) / c.size,
               e_oi = kwo::max_distance(po, pi) / c.size;
  if (mode == Rep::kRoundTrip) {
    // The exact answer is the input, and the achievable accuracy depends on the conditioning of
    // the removal: knotwork is held to its rounding-error bound kw_tol (>= 1e-12), the
    // kw-vs-OCCT difference is reported.
    c.rep.add(op, "geometry kw vs input / max(1e-12, removal error bound)", 1.0, true, e_ki / kw_tol, rat, ctx + fmt(" bound %.3e", kw_tol));
    c.rep.add(op, "geometry kw vs input", kGeomTol, false, e_ki, rat, ctx);
    c.rep.add(op, "geometry OCCT vs input", kGeomTol, false, e_oi, rat, ctx);
    c.rep.add(op, "geometry kw vs OCCT", kGeomTol, false, e_ko, rat, ctx);
    return;
  }
  c.rep.add(op, "geometry kw vs input", kGeomTol, true, e_ki, rat, ctx);
  c.rep.add(op, "geometry OCCT vs input", kGeomTol, false, e_oi, rat, ctx);
  if (e_ko > kGeomTol && e_ki <= kGeomTol && e_oi > kGeomTol)
    c.rep.add(op, "geometry kw vs OCCT where OCCT is off", kGeomTol, false, e_ko, rat, ctx);
  else
    c.rep.add(op, "geometry kw vs OCCT", kGeomTol, true, e_ko, rat, ctx);
}

// OCCT knot insertion of u, r more times where it has multiplicity m, through the API variant
// selected by `variant` (see the header comment).
void occt_insert(Occt& o, double u, int m, int r, int variant) {
  if (o.is3d()) {
    if (variant % 2 == 0)
      o.curve3d()->InsertKnot(u, r, 0.0, Standard_True);
    else
      o.curve3d()->InsertKnot(u, m + r, 0.0, Standard_False);
    return;
  }
  if (variant % 2 == 0) {
    o.curve2d()->InsertKnot(u, m + r);
  } else {
    TColStd_Array1OfReal K(1, 1);
    TColStd_Array1OfInteger M(1, 1);
    K(1) = u;
    M(1) = r;
    o.curve2d()->InsertKnots(K, M, 0.0, Standard_True);
  }
}

// Room for more copies of u: knotwork and OCCT both cap at the degree (knotwork would allow
// p + 1 at the first and last value of the flat vector, but those never lie inside the domain
// with room left).
int room(const Spline& s, double u) { return s.degree - s.multiplicity(u); }

// Distinct interior knots of the domain (a < k < b).
std::vector<double> interior_knots(const Spline& s) {
  std::vector<double> v = s.domain_knots();
  return std::vector<double>(v.begin() + 1, v.end() - 1);
}

double random_non_knot(Rng& rng, const Spline& s) {
  for (;;) {
    const double u = rng.real(s.start(), s.end());
    if (u > s.start() && u < s.end() && s.multiplicity(u) == 0) return u;
  }
}

template <class T>
const T& pick(Rng& rng, const std::vector<T>& v) {
  return v[static_cast<size_t>(rng.integer(0, static_cast<int>(v.size()) - 1))];
}

template <class F>
void occt_do(const Occt& o, F&& f) {
  o.visit([&](const auto& h) {
    f(h);
    return 0;
  });
}

// ---------------------------------------------------------------------------------------------

long g_insert_kinds[3] = {0, 0, 0};

void test_insert(Case& c, const Occt& base, int variant) {
  const Spline& s = c.in;
  std::vector<std::pair<double, int>> us;  // (u, kind)
  us.push_back({random_non_knot(c.rng, s), 0});
  std::vector<double> room_knots;
  for (double k : interior_knots(s))
    if (room(s, k) > 0) room_knots.push_back(k);
  if (!room_knots.empty()) us.push_back({pick(c.rng, room_knots), 1});
  if (!s.clamped())
    for (double e : {s.start(), s.end()})
      if (room(s, e) > 0) us.push_back({e, 2});
  for (const auto& [u, kind] : us) {
    const int m = s.multiplicity(u), r = c.rng.integer(1, room(s, u));
    const std::string ctx = c.id + fmt(" u=%.17g m=%g r=%g", u, m, r);
    kw_nurbs_curve* out = nullptr;
    kwo::kw_check(kw_nurbs_curve_insert_knot(c.kin, u, static_cast<size_t>(r), &out), "kw_nurbs_curve_insert_knot");
    const KwCurve kr(out);
    Occt o = base.copy();
    occt_insert(o, u, m, r, variant++);
    compare(c, "insert_knot", kr.get(), o, s.start(), s.end(), Rep::kSame, ctx);
    ++g_insert_kinds[kind];
  }
}

void test_refine(Case& c, const Occt& base) {
  const Spline& s = c.in;
  std::map<double, int> add;  // value -> copies to insert
  const int count = c.rng.integer(1, 40);
  const std::vector<double> inner = interior_knots(s);
  for (int i = 0; i < count; ++i) {
    const int kind = c.rng.integer(0, 9);
    double u;
    if (kind < 6 || inner.empty())
      u = random_non_knot(c.rng, s);
    else if (kind < 9)
      u = pick(c.rng, inner);
    else
      u = c.rng.coin() ? s.start() : s.end();
    const int left = room(s, u) - (add.count(u) ? add[u] : 0);
    if (left > 0) add[u] += c.rng.integer(1, std::min(left, kind < 6 ? 2 : left));
  }
  if (add.empty()) add[random_non_knot(c.rng, s)] = 1;
  std::vector<double> flat;
  TColStd_Array1OfReal K(1, static_cast<int>(add.size()));
  TColStd_Array1OfInteger M(1, static_cast<int>(add.size()));
  int i = 1;
  for (const auto& [u, r] : add) {
    flat.insert(flat.end(), static_cast<size_t>(r), u);
    K(i) = u;
    M(i++) = r;
  }
  Occt o = base.copy();
  occt_do(o, [&](const auto& h) { h->InsertKnots(K, M, 0.0, Standard_True); });
  kw_nurbs_curve *out = nullptr, *oslo = nullptr;
  kwo::kw_check(kw_nurbs_curve_refine(c.kin, flat.data(), flat.size(), &out), "kw_nurbs_curve_refine");
  const KwCurve kr(out);
  compare(c, "refine", kr.get(), o, s.start(), s.end(), Rep::kSame, c.id + " X=" + knots_text(flat));
  kwo::kw_check(kw_nurbs_curve_refine_oslo(c.kin, flat.data(), flat.size(), &oslo), "kw_nurbs_curve_refine_oslo");
  const KwCurve ko(oslo);
  compare(c, "refine_oslo", ko.get(), o, s.start(), s.end(), Rep::kSame, c.id + " X=" + knots_text(flat));
}

// kw_nurbs_curve_refine_midpoints (doubling and knot-weighted averaging) with one level vs
// InsertKnots of the midpoint of every non-empty domain interval, once each.
void test_refine_midpoints(Case& c, const Occt& base) {
  const std::vector<double> v = c.in.domain_knots();
  TColStd_Array1OfReal K(1, static_cast<int>(v.size()) - 1);
  TColStd_Array1OfInteger M(1, static_cast<int>(v.size()) - 1);
  for (size_t i = 0; i + 1 < v.size(); ++i) {
    K(static_cast<int>(i) + 1) = 0.5 * (v[i] + v[i + 1]);
    M(static_cast<int>(i) + 1) = 1;
  }
  Occt o = base.copy();
  occt_do(o, [&](const auto& h) { h->InsertKnots(K, M, 0.0, Standard_True); });
  kw_nurbs_curve* out = nullptr;
  kwo::kw_check(kw_nurbs_curve_refine_midpoints(c.kin, 1, &out), "kw_nurbs_curve_refine_midpoints");
  const KwCurve kr(out);
  compare(c, "refine_midpoints", kr.get(), o, c.in.start(), c.in.end(), Rep::kSame, c.id);
}

// A first-order bound, relative to the size, of the rounding error of removing u `times` times
// from `s` (knot vector U with u of multiplicity >= times) by knotwork's algorithm (The NURBS Book
// A5.8 as in src/curve/ops/remove.rs): the error bounds E_i (in units of eps times the largest
// homogeneous coordinate S) are propagated through the same recursions, from the left
// P_i = (Q_i - (1 - a_i) P_(i-1)) / a_i and from the right P_j = (Q_j - a_j P_(j+1)) / (1 - a_j),
// with E = 1 for the input points and 2 for the rounding of each step; the maximum is taken over
// the points kept (the middle ones computed from the worse-conditioned side are dropped). The
// geometric error is
// at most max E eps S for a polynomial curve (convex hull), and max E eps S (1 + |P|max) / w_min
// for a rational one (homogeneous error, then the division by the weight).
double removal_error_bound(const Spline& s, double u, int times) {
  const std::vector<double>& U = s.knots;
  const int p = s.degree, ord = p + 1, n = s.count();
  const int r = static_cast<int>(std::upper_bound(U.begin(), U.end(), u) - U.begin()) - 1;
  const int sm = s.multiplicity(u);
  std::vector<double> E(static_cast<size_t>(n), 1.0), T(static_cast<size_t>(2 * p + 2), 0.0);
  auto e = [&](int i) -> double& { return E[static_cast<size_t>(i)]; };
  auto at = [&](int i) -> double& { return T[static_cast<size_t>(i)]; };
  auto k = [&](int i) { return U[static_cast<size_t>(i)]; };
  int first = r - p, last = r - sm;
  for (int t = 0; t < times; ++t) {
    const int off = first - 1;
    at(0) = e(off);
    at(last + 1 - off) = e(last + 1);
    int i = first, j = last, ii = 1, jj = last - off;
    while (j - i > t) {
      const double ai = (u - k(i)) / (k(i + ord + t) - k(i)), aj = (u - k(j - t)) / (k(j + ord) - k(j - t));
      at(ii) = (e(i) + std::fabs(1 - ai) * at(ii - 1)) / ai + 2;
      at(jj) = (e(j) + aj * at(jj + 1)) / (1 - aj) + 2;
      ++i, ++ii, --j, --jj;
    }
    for (i = first, j = last; j - i > t; ++i, --j) {
      e(i) = at(i - off);
      e(j) = at(j - off);
    }
    --first;
    ++last;
  }
  // The points knotwork keeps: it drops indices j..=i, i and j stepping alternately out of
  // fout = (2 r - sm - p) / 2.
  int di = (2 * r - sm - p) / 2, dj = di;
  for (int q = 1; q < times; ++q) (q % 2 == 1 ? di : dj) += q % 2 == 1 ? 1 : -1;
  double emax = 0;
  for (int q = 0; q < n; ++q)
    if (q < dj || q > di) emax = std::max(emax, e(q));
  double smax = 0, pmax = 0, wmin = INFINITY;
  for (int i = 0; i < n; ++i) {
    const Vec3 q = s.point(i);
    const double w = s.weights[static_cast<size_t>(i)], len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    smax = std::max(smax, w * std::max({std::fabs(q[0]), std::fabs(q[1]), std::fabs(q[2]), 1.0}));
    pmax = std::max(pmax, len);
    wmin = std::min(wmin, w);
  }
  const double scale = s.rational ? smax * (1 + pmax) / wmin : smax;
  return emax * std::numeric_limits<double>::epsilon() * scale / s.polygon_size();
}

// (a) Insert u r times, remove it r times with tolerance 1e-6.
std::vector<std::string> g_round_trip_refusals;

void test_remove_round_trip(Case& c, const Occt& base, int variant) {
  const Spline& s = c.in;
  const std::string op = "remove: round trip";
  const double u = random_non_knot(c.rng, s);
  const int r = c.rng.integer(1, s.degree);
  const std::string ctx = c.id + fmt(" u=%.17g r=%g", u, r);
  kw_nurbs_curve* ins = nullptr;
  kwo::kw_check(kw_nurbs_curve_insert_knot(c.kin, u, static_cast<size_t>(r), &ins), "kw_nurbs_curve_insert_knot");
  const KwCurve kins(ins);
  auto kw_remove = [&](double tol, size_t& removed, double& err) {
    kw_nurbs_curve* out = nullptr;
    kwo::kw_check(kw_nurbs_curve_remove_knot(kins.get(), u, static_cast<size_t>(r), tol, &out, &removed, &err), "kw_nurbs_curve_remove_knot");
    return KwCurve(out);
  };
  size_t removed = 0;
  double err = NAN;
  const KwCurve kr = kw_remove(kRoundTripTol, removed, err);
  Occt o = base.copy();
  occt_insert(o, u, 0, r, variant);
  const int index = o.knot_index(u);
  const bool occt_ok = o.visit([&](const auto& h) { return h->RemoveKnot(index, 0, kRoundTripTol); });
  const bool all = removed == static_cast<size_t>(r);
  c.rep.exact(op, "kw removes all r", all, s.rational, ctx, false);
  c.rep.exact(op, "OCCT removes all r", occt_ok, s.rational, ctx, false);
  // knotwork's contract: the result is valid, has r - removed copies of u left, and deviates by
  // at most tol (measured densely, and as reported).
  const Spline ks = kwo::kw_read(kr.get());
  if (!all || !occt_ok) c.rep.exact(op, "kw weights > 0", positive_weights(ks), s.rational, ctx);  // else in compare()
  std::vector<double> expect = s.knots;
  expect.insert(expect.end(), static_cast<size_t>(r) - removed, u);
  std::sort(expect.begin(), expect.end());
  c.rep.exact(op, "kw flat knots = input's + (r - removed) copies of u", ks.knots == expect, s.rational, ctx);
  const double dev = deviation(c.rng, s, s.start(), s.end(), kw_fn(kr.get()), kw_fn(c.kin));
  c.rep.add(op, "kw: max(measured, reported) deviation / tol", 1.0, true, std::max(dev, err) / kRoundTripTol, s.rational, ctx);
  if (!all) {
    size_t forced = 0;
    double ferr = 0;
    const KwCurve kf = kw_remove(1e100, forced, ferr);
    const double fdev = deviation(c.rng, s, s.start(), s.end(), kw_fn(kf.get()), kw_fn(c.kin));
    if (g_round_trip_refusals.size() < 8)
      g_round_trip_refusals.push_back(ctx + fmt(": kw removed %g (deviation %.3e); forced removal of all deviates by %.3e", static_cast<double>(removed), dev, fdev) +
                                      "; OCCT " + (occt_ok ? "removes all" : "refuses too"));
    return;
  }
  const double bound = std::max(kGeomTol, removal_error_bound(kwo::kw_read(kins.get()), u, r));
  c.rep.add(op, "removal error bound / size", kGeomTol, false, bound, s.rational, ctx);
  if (occt_ok) {
    compare(c, op, kr.get(), o, s.start(), s.end(), Rep::kRoundTrip, ctx, bound);
  } else {
    // Same requirement as in compare(), without OCCT's result.
    c.rep.exact(op, "kw flat knots = input's", ks.knots == s.knots, s.rational, ctx + " kw " + knots_text(ks.knots));
    c.rep.add(op, "geometry kw vs input / max(1e-12, removal error bound)", 1.0, true, dev / c.size / bound, s.rational, ctx);
  }
}

// (b) Statistics of the needed-knot removals, per library [kw, OCCT] and kind [poly, rational].
struct RemovalStats {
  long cases[2] = {0, 0};
  long accept_low[2][2] = {}, accept_high[2][2] = {};  // [lib][rational]
  long both_high = 0, agree_low = 0, agree_high = 0;
  long nonpositive[2] = {0, 0};      // [lib]: removed curve with a weight <= 0 (at tol 1e100)
  long kw_refused_nonpositive = 0;   // knotwork refused because a weight would be <= 0
  std::vector<double> ratio[2][2];  // [lib][rational]: acceptance threshold / D
  double max_dev_ratio = 0;         // D_OCCT / D_kw
  double min_dev_ratio = INFINITY;
  double max_result_diff = 0;  // |R_kw - R_occt| / max(D_kw, D_occt) when both accept at 1e3 D
  std::vector<std::string> samples;
};
RemovalStats g_rm[2];  // [0] existing knot, [1] perturbed inserted knot

// Smallest tolerance in [lo, hi] at which `accepts` holds, by bisection in log scale (acceptance
// is monotone in the tolerance in both libraries: each compares a fixed discrepancy with it).
// Infinity if hi is refused, lo if lo is accepted.
double threshold(const std::function<bool(double)>& accepts, double lo, double hi) {
  if (!accepts(hi)) return INFINITY;
  if (accepts(lo)) return lo;
  double a = std::log(lo), b = std::log(hi);
  for (int i = 0; i < 36; ++i) {  // resolves the threshold to a factor exp(92 / 2^36) = 1 + 1.3e-9
    const double m = 0.5 * (a + b);
    (accepts(std::exp(m)) ? b : a) = m;
  }
  return std::exp(b);
}

// Remove u (a knot of `s`) once, in both libraries.
void removal_analysis(Case& c, const Spline& s, double u, int which, const std::string& ctx0) {
  RemovalStats& st = g_rm[which];
  const int rat = s.rational ? 1 : 0;
  const KwCurve k = kwo::kw_build(s);
  const Occt o = Occt::build(s);
  const int index = o.knot_index(u), m = s.multiplicity(u);
  const double size = s.polygon_size();
  const std::string op = which == 0 ? "remove: existing knot" : "remove: perturbed knot";
  auto kw_remove = [&](double tol, size_t& removed, double& reported) {
    kw_nurbs_curve* out = nullptr;
    kwo::kw_check(kw_nurbs_curve_remove_knot(k.get(), u, 1, tol, &out, &removed, &reported), "kw_nurbs_curve_remove_knot");
    return KwCurve(out);
  };
  auto occt_remove = [&](double tol, bool& ok) {
    Occt r = o.copy();
    ok = r.visit([&](const auto& h) { return h->RemoveKnot(index, m - 1, tol); });
    return r;
  };
  // Unconstrained removals (tolerance 1e100, above any deviation) give each library's removed
  // curve; its deviation D from the input is measured densely.
  size_t removed = 0;
  double reported = 0;
  const KwCurve rk = kw_remove(1e100, removed, reported);
  bool ok = false;
  const Occt ro = occt_remove(1e100, ok);
  if (removed == 0 && s.rational && ok) {
    // knotwork refuses a removal whose solution needs a weight <= 0 at any tolerance (the
    // result would have poles); OCCT accepts it. Counted, and it must be the reason: OCCT's
    // removed curve then has a non-positive weight too, or knotwork's refusal is a failure.
    ++st.kw_refused_nonpositive;
    // Reported, not required: knotwork tests the weights of its own solution of the removal
    // equations, which can differ from OCCT's (each library solves from different sides).
    c.rep.exact(op, "kw refusal where OCCT's removed curve has a weight <= 0 (info)", !positive_weights(ro.read()), true,
                ctx0 + " (removal at tol 1e100)", false);
    return;
  }
  if (removed != 1 || !ok) {
    c.rep.fail(op + ": removal refused at tolerance 1e100", ctx0 + fmt(" kw removed %g, OCCT %g", static_cast<double>(removed), ok));
    return;
  }
  const bool kw_valid = positive_weights(kwo::kw_read(rk.get())), occt_valid = positive_weights(ro.read());
  st.nonpositive[0] += !kw_valid;
  st.nonpositive[1] += !occt_valid;
  c.rep.exact(op, "kw removed curve: weights > 0", kw_valid, s.rational, ctx0 + " (removal at tol 1e100)");
  const double dk = deviation(c.rng, s, s.start(), s.end(), kw_fn(k.get()), kw_fn(rk.get()));
  const double doc = deviation(c.rng, s, s.start(), s.end(), kw_fn(k.get()), occt_fn(ro));
  if (!(dk > 0) || !(doc > 0) || !std::isfinite(dk) || !std::isfinite(doc)) {
    c.rep.fail(op + ": deviation zero or not finite", ctx0 + fmt(" D_kw=%.3e D_occt=%.3e", dk, doc));
    return;
  }
  ++st.cases[rat];
  st.max_dev_ratio = std::max(st.max_dev_ratio, doc / dk);
  st.min_dev_ratio = std::min(st.min_dev_ratio, doc / dk);
  const double t_kw = threshold(
      [&](double tol) {
        size_t rm = 0;
        double e = 0;
        kw_remove(tol, rm, e);
        return rm == 1;
      },
      1e-20 * dk, 1e20 * dk);
  const double t_oc = threshold(
      [&](double tol) {
        bool a = false;
        occt_remove(tol, a);
        return a;
      },
      1e-20 * doc, 1e20 * doc);
  st.ratio[0][rat].push_back(t_kw / dk);
  st.ratio[1][rat].push_back(t_oc / doc);
  const std::string ctx = ctx0 + fmt(" D_kw=%.3e D_occt=%.3e", dk, doc) + fmt(" threshold kw %.3e OCCT %.3e", t_kw, t_oc) +
                          fmt(" kw reported error %.3e", reported);
  // knotwork's contract: an accepted removal moves the curve by at most tol.
  c.rep.add(op, "kw: D / acceptance threshold (tol bounds the deviation)", 1.0 + 1e-9, true, dk / t_kw, s.rational, ctx);
  c.rep.add(op, "kw: |reported error - D| / D", 1e-2, false, std::fabs(reported - dk) / dk, s.rational, ctx);
  const double low = 1e-3 * std::min(dk, doc), high = 1e3 * std::max(dk, doc);
  size_t rm_lo = 0, rm_hi = 0;
  double e = 0;
  bool oc_lo = false, oc_hi = false;
  kw_remove(low, rm_lo, e);
  const KwCurve kh = kw_remove(high, rm_hi, e);
  occt_remove(low, oc_lo);
  const Occt oh = occt_remove(high, oc_hi);
  c.rep.exact(op, "kw refuses at tol = 1e-3 D", rm_lo == 0, s.rational, ctx);
  st.accept_low[0][rat] += rm_lo == 1;
  st.accept_low[1][rat] += oc_lo;
  st.accept_high[0][rat] += rm_hi == 1;
  st.accept_high[1][rat] += oc_hi;
  st.agree_low += (rm_lo == 1) == oc_lo;
  st.agree_high += (rm_hi == 1) == oc_hi;
  if (rm_hi == 1 && oc_hi) {
    ++st.both_high;
    const double diff = deviation(c.rng, s, s.start(), s.end(), kw_fn(kh.get()), occt_fn(oh));
    st.max_result_diff = std::max(st.max_result_diff, diff / std::max(dk, doc));
    c.rep.add(op, "removed curves kw vs OCCT / size (both accept at 1e3 D)", kGeomTol, false, diff / size, s.rational, ctx);
  }
  if (st.samples.size() < 3 && (rm_hi == 1) != oc_hi)
    st.samples.push_back(ctx + " [at 1e3 D: kw " + (rm_hi == 1 ? "accepts" : "refuses") + ", OCCT " + (oc_hi ? "accepts" : "refuses") + "]");
}

void test_remove_needed(Case& c) {
  const Spline& s = c.in;
  const std::vector<double> inner = interior_knots(s);
  if (!inner.empty()) {
    const double u = pick(c.rng, inner);
    removal_analysis(c, s, u, 0, c.id + fmt(" remove existing u=%.17g (m=%g)", u, s.multiplicity(u)));
  }
  // Insert u once, then move one of the p new control points by eps * size.
  const double u = random_non_knot(c.rng, s);
  kw_nurbs_curve* ins = nullptr;
  kwo::kw_check(kw_nurbs_curve_insert_knot(c.kin, u, 1, &ins), "kw_nurbs_curve_insert_knot");
  Spline t = kwo::kw_read(ins);
  kw_nurbs_curve_free(ins);
  const int last = static_cast<int>(std::upper_bound(t.knots.begin(), t.knots.end(), u) - t.knots.begin()) - 1;  // index of u
  const int j = c.rng.integer(last - s.degree, last - 1);  // one of the p new points
  const double eps = c.rng.pow10(-10.0, -3.0);
  double dir[3] = {0, 0, 0}, len = 0;
  for (int d = 0; d < t.dim; ++d) {
    dir[d] = c.rng.real(-1, 1);
    len += dir[d] * dir[d];
  }
  for (int d = 0; d < t.dim; ++d) t.points[static_cast<size_t>(j * t.dim + d)] += eps * c.size * dir[d] / std::sqrt(len);
  removal_analysis(c, t, u, 1, c.id + fmt(" remove perturbed u=%.17g eps=%.3e point %g", u, eps, j));
}

// Degree elevation. OCCT's IncreaseDegree does not support unclamped non-periodic curves (it
// throws Standard_OutOfRange or changes the domain, see g_raw_*), so for those the reference is
// OCCT's Segment(a, b) (which clamps) followed by IncreaseDegree; knotwork documents that it
// clamps first, so the results are again the same unique representation.
long g_raw_unclamped = 0, g_raw_throws = 0, g_raw_domain = 0;

void test_elevate(Case& c, const Occt& base) {
  const Spline& s = c.in;
  const double a = s.start(), b = s.end();
  const std::string op = s.clamped() ? "elevate_degree" : "elevate_degree, unclamped (OCCT: Segment, IncreaseDegree)";
  for (int t = 1; t <= 3; ++t) {
    const std::string ctx = c.id + " t=" + std::to_string(t);
    kw_nurbs_curve* out = nullptr;
    kwo::kw_check(kw_nurbs_curve_elevate_degree(c.kin, static_cast<size_t>(t), &out), "kw_nurbs_curve_elevate_degree");
    const KwCurve kr(out);
    c.rep.exact(op, "kw result clamped (documented)", kwo::kw_read(kr.get()).clamped(), s.rational, ctx);
    Occt o = base.copy();
    occt_do(o, [&](const auto& h) {
      if (!s.clamped()) h->Segment(a, b, 0.0);
      h->IncreaseDegree(s.degree + t);
    });
    compare(c, op, kr.get(), o, a, b, Rep::kSame, ctx);
    if (s.clamped()) continue;
    ++g_raw_unclamped;
    Occt raw = base.copy();
    try {
      occt_do(raw, [&](const auto& h) { h->IncreaseDegree(s.degree + t); });
    } catch (const Standard_Failure&) {
      ++g_raw_throws;
      continue;
    }
    if (raw.first() != a || raw.last() != b) {
      ++g_raw_domain;
      continue;
    }
    const double d = deviation(c.rng, s, a, b, kw_fn(c.kin), occt_fn(raw));
    c.rep.add("OCCT IncreaseDegree on the unclamped curve itself", "geometry OCCT vs input (domain kept)", kGeomTol, false, d / c.size, s.rational, ctx);
  }
}

// t0 < t1 in the domain: kind 0 random, 1 from the knots in the domain (ends included) to a
// random value, 2 both from those knots.
std::pair<double, double> random_range(Rng& rng, const Spline& s, int kind) {
  const std::vector<double> dk = s.domain_knots();
  for (;;) {
    double t0 = kind == 0 ? rng.real(s.start(), s.end()) : pick(rng, dk);
    double t1 = kind == 2 ? pick(rng, dk) : rng.real(s.start(), s.end());
    if (t0 > t1) std::swap(t0, t1);
    if (t0 < t1) return {t0, t1};
  }
}

void test_segment(Case& c, const Occt& base) {
  const Spline& s = c.in;
  for (int kind = 0; kind < 3; ++kind) {
    const auto [t0, t1] = random_range(c.rng, s, kind);
    const std::string ctx = c.id + fmt(" segment [%.17g, %.17g]", t0, t1);
    kw_nurbs_curve* out = nullptr;
    kwo::kw_check(kw_nurbs_curve_segment(c.kin, t0, t1, &out), "kw_nurbs_curve_segment");
    const KwCurve kr(out);
    // NurbsCurve::segment is documented as clamped (like OCCT's Segment): then the two results
    // are the same representation.
    const bool clamped = kwo::kw_read(kr.get()).clamped();
    c.rep.exact("segment", "kw result clamped (rustdoc of NurbsCurve::segment)", clamped, s.rational, ctx);
    Occt o = base.copy();
    occt_do(o, [&, t0 = t0, t1 = t1](const auto& h) { h->Segment(t0, t1, 0.0); });
    compare(c, "segment", kr.get(), o, t0, t1, clamped ? Rep::kSame : Rep::kGeometry, ctx);
  }
}

void test_split(Case& c, const Occt& base) {
  const Spline& s = c.in;
  const std::vector<double> inner = interior_knots(s);
  const double t = inner.empty() || c.rng.coin() ? random_non_knot(c.rng, s) : pick(c.rng, inner);
  const std::string ctx = c.id + fmt(" split at %.17g", t);
  kw_nurbs_curve *l = nullptr, *r = nullptr;
  kwo::kw_check(kw_nurbs_curve_split(c.kin, t, &l, &r), "kw_nurbs_curve_split");
  const KwCurve kl(l), kr(r);
  const Spline ls = kwo::kw_read(l), rs = kwo::kw_read(r);
  const size_t p = static_cast<size_t>(s.degree);
  const bool at_t = ls.knots.size() > p && rs.knots.size() > p && std::count(ls.knots.end() - static_cast<long>(p) - 1, ls.knots.end(), t) == static_cast<long>(p) + 1 &&
                    std::count(rs.knots.begin(), rs.knots.begin() + static_cast<long>(p) + 1, t) == static_cast<long>(p) + 1;
  c.rep.exact("split", "kw pieces clamped at t (documented)", at_t, s.rational, ctx);
  Occt ol = base.copy(), orr = base.copy();
  occt_do(ol, [&](const auto& h) { h->Segment(s.start(), t, 0.0); });
  occt_do(orr, [&](const auto& h) { h->Segment(t, s.end(), 0.0); });
  // knotwork keeps an unclamped outer end of the input, OCCT's Segment clamps it.
  const Rep mode = s.clamped() ? Rep::kSame : Rep::kGeometry;
  compare(c, "split (left)", kl.get(), ol, s.start(), t, mode, ctx);
  compare(c, "split (right)", kr.get(), orr, t, s.end(), mode, ctx);
}

// ---------------------------------------------------------------------------------------------
// Conics

// A curve with value and first two derivatives over [lo, hi].
struct Curve2 {
  double lo = 0, hi = 1;
  std::function<Vec3(double)> at;
  std::function<void(double, Vec3 (&)[3])> d2;
};

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

// Point-to-curve distance: a curve sampled at 65 parameters (value and derivatives kept); for
// a query point q, the brackets next to its two nearest samples (both, so that the seam of a
// closed curve, where the first and last samples coincide, is searched on both sides) are
// searched for a root of f(t) = C'(t) . (C(t) - q) (half the derivative of the squared
// distance) by Newton's method safeguarded by bisection; at convergence the distance is the
// component of C(t) - q normal to C'(t).
class Projector {
 public:
  explicit Projector(const Curve2& c) : c_(c) {
    const int n = 64;
    for (int i = 0; i <= n; ++i) {
      const double t = i == n ? c.hi : c.lo + (c.hi - c.lo) * i / n;
      t_.push_back(t);
      std::array<Vec3, 3> d;
      Vec3 raw[3];
      c.d2(t, raw);
      std::copy(raw, raw + 3, d.begin());
      d_.push_back(d);
    }
  }

  double distance(const Vec3& q) const {
    size_t i1 = 0, i2 = 1;
    double e1 = INFINITY, e2 = INFINITY;
    for (size_t i = 0; i < t_.size(); ++i) {
      const Vec3 r = sub(d_[i][0], q);
      const double e = dot(r, r);
      if (e < e1) {
        i2 = i1, e2 = e1;
        i1 = i, e1 = e;
      } else if (e < e2) {
        i2 = i, e2 = e;
      }
    }
    double best = std::sqrt(e1);
    size_t ks[4] = {i1 - 1, i1, i2 - 1, i2};  // i - 1 wraps to SIZE_MAX for i = 0
    std::sort(ks, ks + 4);
    for (size_t j = 0; j < 4; ++j)
      if (ks[j] + 1 < t_.size() && (j == 0 || ks[j] != ks[j - 1])) best = std::min(best, bracket(ks[j], q));
    return best;
  }

 private:
  double f(const std::array<Vec3, 3>& d, const Vec3& q, double& df) const {
    const Vec3 r = sub(d[0], q);
    df = dot(d[2], r) + dot(d[1], d[1]);
    return dot(d[1], r);
  }

  double bracket(size_t k, const Vec3& q) const {
    double a = t_[k], b = t_[k + 1], dfa, dfb;
    const double fa = f(d_[k], q, dfa), fb = f(d_[k + 1], q, dfb);
    if (!(fa < 0 && fb > 0)) return INFINITY;  // no interior minimum: the ends are samples
    double t = std::fabs(fa) < std::fabs(fb) ? a - fa / dfa : b - fb / dfb;
    double best = INFINITY;
    const double ulp = std::nextafter(std::max(std::fabs(a), std::fabs(b)), INFINITY) - std::max(std::fabs(a), std::fabs(b));
    for (int it = 0; it < 40; ++it) {
      if (!(t > a && t < b)) t = 0.5 * (a + b);
      Vec3 raw[3];
      c_.d2(t, raw);
      const std::array<Vec3, 3> d{raw[0], raw[1], raw[2]};
      const Vec3 r = sub(d[0], q);
      best = std::min(best, std::sqrt(dot(r, r)));
      double df;
      const double ft = f(d, q, df);
      const double next = df > 0 ? t - ft / df : 0.5 * (a + b);
      // Newton converges quadratically: once the step is below 1e-7 of the sample spacing, t is
      // within ~1e-14 of it of the foot point, and the component of r normal to the tangent is
      // the distance up to |C''| dt^2 / 2, far below rounding. (Saves the last evaluation of
      // kw_nurbs_curve_derivatives, which dominates the run time.)
      if (ft == 0 || b - a <= 4 * ulp || std::fabs(next - t) <= std::max(ulp, 1e-7 * (t_[k + 1] - t_[k]))) {
        const double s = dot(r, d[1]) / dot(d[1], d[1]);
        const Vec3 n{r[0] - s * d[1][0], r[1] - s * d[1][1], r[2] - s * d[1][2]};
        return std::min(best, std::sqrt(dot(n, n)));
      }
      (ft < 0 ? a : b) = t;
      t = next;
    }
    return best;
  }

  const Curve2& c_;
  std::vector<double> t_;
  std::vector<std::array<Vec3, 3>> d_;
};

Curve2 kw_curve2(const kw_nurbs_curve* k) {
  Curve2 c;
  kwo::kw_check(kw_nurbs_curve_domain(k, &c.lo, &c.hi), "kw_nurbs_curve_domain");
  c.at = [k](double t) {
    double out[3];
    kwo::kw_check(kw_nurbs_curve_evaluate(k, t, out, 3), "kw_nurbs_curve_evaluate");
    return Vec3{out[0], out[1], out[2]};
  };
  c.d2 = [k](double t, Vec3 (&d)[3]) {
    double out[9];
    kwo::kw_check(kw_nurbs_curve_derivatives(k, t, 2, out, 9), "kw_nurbs_curve_derivatives");
    for (int i = 0; i < 3; ++i) d[i] = {out[3 * i], out[3 * i + 1], out[3 * i + 2]};
  };
  return c;
}

Curve2 occt_curve2(const Handle(Geom_BSplineCurve)& h) {
  Curve2 c;
  c.lo = h->FirstParameter();
  c.hi = h->LastParameter();
  c.at = [h](double t) {
    const gp_Pnt p = h->Value(t);
    return Vec3{p.X(), p.Y(), p.Z()};
  };
  c.d2 = [h](double t, Vec3 (&d)[3]) {
    gp_Pnt p;
    gp_Vec v1, v2;
    h->D2(t, p, v1, v2);
    d[0] = {p.X(), p.Y(), p.Z()};
    d[1] = {v1.X(), v1.Y(), v1.Z()};
    d[2] = {v2.X(), v2.Y(), v2.Z()};
  };
  return c;
}

// Largest distance / scale of 1002 points of `from` (the ends and 1000 random) to the curve `to`.
double one_way(Rng& rng, const Curve2& from, const Curve2& to, double scale) {
  const Projector proj(to);
  double m = 0;
  for (int i = 0; i < 1002; ++i) {
    const double t = i == 0 ? from.lo : i == 1 ? from.hi : rng.real(from.lo, from.hi);
    m = std::max(m, proj.distance(from.at(t)));
  }
  return m / scale;
}

Vec3 normalized(const Vec3& v) {
  const double l = std::sqrt(dot(v, v));
  return {v[0] / l, v[1] / l, v[2] / l};
}
Vec3 cross(const Vec3& a, const Vec3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
gp_Pnt pnt(const Vec3& v) { return gp_Pnt(v[0], v[1], v[2]); }
gp_Dir dir(const Vec3& v) { return gp_Dir(v[0], v[1], v[2]); }
kw_vec3 kv(const Vec3& v) { return kw_vec3{v[0], v[1], v[2]}; }

Vec3 random_direction(Rng& rng) {
  // Mostly uniform on the sphere; sometimes an axis or nearly one (exercises knotwork's choice of
  // the least-aligned axis).
  const int kind = rng.integer(0, 9);
  if (kind == 0) {
    Vec3 v{0, 0, 0};
    v[static_cast<size_t>(rng.integer(0, 2))] = rng.coin() ? 1.0 : -1.0;
    return v;
  }
  if (kind == 1) {
    Vec3 v{rng.real(-1e-3, 1e-3), rng.real(-1e-3, 1e-3), rng.real(-1e-3, 1e-3)};
    v[static_cast<size_t>(rng.integer(0, 2))] = 1.0;
    return normalized(v);
  }
  std::normal_distribution<double> g;
  return normalized({g(rng.engine()), g(rng.engine()), g(rng.engine())});
}

void compare_conic(Report& rep, Rng& rng, const std::string& op, const kw_nurbs_curve* k, const Handle(Geom_Curve)& ref, double scale,
                   const std::string& ctx) {
  const Handle(Geom_BSplineCurve) ob = GeomConvert::CurveToBSplineCurve(ref);
  const Curve2 ck = kw_curve2(k), co = occt_curve2(ob);
  rep.add(op, "kw points to OCCT curve", kConicTol, true, one_way(rng, ck, co, scale), true, ctx);
  rep.add(op, "OCCT points to kw curve", kConicTol, true, one_way(rng, co, ck, scale), true, ctx);
  rep.add(op, "start points", kConicTol, true, kwo::distance(ck.at(ck.lo), co.at(co.lo)) / scale, true, ctx);
  rep.add(op, "end points", kConicTol, true, kwo::distance(ck.at(ck.hi), co.at(co.hi)) / scale, true, ctx);
}

void test_conics(Report& rep, uint64_t seed, int count) {
  Rng rng(seed ^ 0xc0417c5ULL);
  const double tau = 2 * M_PI;
  {
    // Self-check of the metric: against an OCCT circle 1e-13 (relative) larger, both directions
    // must measure 1e-13 * r / scale.
    kw_nurbs_curve* out = nullptr;
    const Vec3 center{0.3, -0.2, 0.1}, n = normalized({1, 2, 3});
    kwo::kw_check(kw_nurbs_curve_circle(kv(center), kv(n), 1.5, &out), "kw_nurbs_curve_circle");
    const KwCurve k(out);
    const Handle(Geom_Circle) big = GC_MakeCircle(gp_Ax2(pnt(center), dir(n)), 1.5 * (1 + 1e-13)).Value();
    const Handle(Geom_BSplineCurve) ob = GeomConvert::CurveToBSplineCurve(big);
    const double scale = std::sqrt(dot(center, center)) + 1.5, expect = 1.5e-13 / scale;
    const Curve2 ck = kw_curve2(k.get()), co = occt_curve2(ob);
    for (const double got : {one_way(rng, ck, co, scale), one_way(rng, co, ck, scale)})
      rep.add("conic metric self-check", "|measured / injected - 1| (radius + 1e-13)", 0.05, true, std::fabs(got / expect - 1), true,
              fmt("measured %.4e, injected %.4e", got, expect));
  }
  for (int i = 0; i < count; ++i) {
    for (int kind = 0; kind < 3; ++kind) {
      const double r0 = rng.pow10(-2.0, 2.0);
      const Vec3 center{r0 * rng.real(-3, 3), r0 * rng.real(-3, 3), r0 * rng.real(-3, 3)};
      const double cn = std::sqrt(dot(center, center));
      const std::string ctx = "conic " + std::to_string(i) + fmt(" center (%.17g, %.17g, %.17g)", center[0], center[1], center[2]);
      try {
        kw_nurbs_curve* out = nullptr;
        if (kind == 0) {
          // Full circle: the start direction follows knotwork's documented rule.
          const Vec3 n = random_direction(rng);
          const Vec3 a{std::fabs(n[0]), std::fabs(n[1]), std::fabs(n[2])};
          const Vec3 e = a[0] <= a[1] && a[0] <= a[2] ? Vec3{1, 0, 0} : a[1] <= a[2] ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
          const Vec3 x = normalized(cross(n, e));
          const double nscale = rng.pow10(-1, 1);  // the normal need not be a unit vector
          kwo::kw_check(kw_nurbs_curve_circle(kv(center), kv({n[0] * nscale, n[1] * nscale, n[2] * nscale}), r0, &out), "kw_nurbs_curve_circle");
          const KwCurve k(out);
          const Handle(Geom_Circle) ref = GC_MakeCircle(gp_Ax2(pnt(center), dir(n), dir(x)), r0).Value();
          compare_conic(rep, rng, "circle vs GC_MakeCircle", k.get(), ref, cn + r0, ctx + fmt(" r=%.17g n=(%.17g, %.17g, ...)", r0, n[0], n[1]));
          continue;
        }
        // Arcs: a random orthonormal frame, the axes passed with random lengths.
        const Vec3 x = random_direction(rng);
        Vec3 w = cross(random_direction(rng), x);
        while (dot(w, w) < 1e-2) w = cross(random_direction(rng), x);  // not (nearly) parallel
        const Vec3 y = normalized(w);
        const Vec3 n = cross(x, y);
        const double rx = r0, ry = kind == 1 ? r0 : r0 * rng.pow10(-1, 1);
        const double start = rng.real(-tau, tau);
        const int sk = rng.integer(0, 9);
        const double sweep = sk == 0 ? tau : sk == 1 ? M_PI / 2 * rng.integer(1, 3) : sk == 2 ? rng.pow10(-3, -1) : rng.real(0.01, tau);
        const double end = start + sweep;
        const double lx = rng.pow10(-1, 1), ly = rng.pow10(-1, 1);
        kwo::kw_check(kw_nurbs_curve_ellipse_arc(kv(center), kv({x[0] * lx, x[1] * lx, x[2] * lx}), kv({y[0] * ly, y[1] * ly, y[2] * ly}), rx, ry,
                                                 start, end, &out),
                      "kw_nurbs_curve_ellipse_arc");
        const KwCurve k(out);
        const double scale = cn + std::max(rx, ry);
        const std::string c2 = ctx + fmt(" rx=%.17g ry=%.17g", rx, ry) + fmt(" theta [%.17g, %.17g]", start, end);
        if (kind == 1) {
          const gp_Circ circ(gp_Ax2(pnt(center), dir(n), dir(x)), rx);
          const Handle(Geom_TrimmedCurve) ref = GC_MakeArcOfCircle(circ, start, end, Standard_True).Value();
          compare_conic(rep, rng, "circular arc vs GC_MakeArcOfCircle", k.get(), ref, scale, c2);
        } else {
          // gp_Elips needs major >= minor with the major axis along XDirection: for ry > rx the
          // frame (y, -x) with angle theta - pi/2 describes the same points.
          const bool swap = ry > rx;
          const gp_Ax2 ax(pnt(center), dir(n), dir(swap ? y : x));
          const gp_Elips el(ax, std::max(rx, ry), std::min(rx, ry));
          const double shift = swap ? -M_PI / 2 : 0.0;
          const Handle(Geom_TrimmedCurve) ref = GC_MakeArcOfEllipse(el, start + shift, end + shift, Standard_True).Value();
          compare_conic(rep, rng, sweep == tau ? "full ellipse vs GC_MakeArcOfEllipse (full period)" : "elliptical arc vs GC_MakeArcOfEllipse",
                        k.get(), ref, scale, c2);
        }
      } catch (const Standard_Failure& e) {
        rep.fail("conic: " + kwo::occt_what(e), ctx);
      } catch (const std::exception& e) {
        rep.fail(std::string("conic: ") + e.what(), ctx);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------

void print_ratio_summary(const char* title, std::vector<double> v) {
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  std::printf("| %s | %zu | %.3g | %.3g | %.3g |\n", title, v.size(), v.front(), v[v.size() / 2], v.back());
}

void print_removal(int which) {
  const RemovalStats& s = g_rm[which];
  const long n = s.cases[0] + s.cases[1];
  std::printf("\n%s: %ld cases (%ld polynomial, %ld rational); D = each library's measured deviation.\n",
              which == 0 ? "Removal of an existing knot of the random curve"
                         : "Removal of an inserted knot made necessary by moving a control point by 1e-10..1e-3 of the size",
              n, s.cases[0], s.cases[1]);
  std::printf("\n| acceptance threshold / D | cases | min | median | max |\n|---|---:|---:|---:|---:|\n");
  print_ratio_summary("knotwork, polynomial", s.ratio[0][0]);
  print_ratio_summary("knotwork, rational", s.ratio[0][1]);
  print_ratio_summary("OCCT, polynomial", s.ratio[1][0]);
  print_ratio_summary("OCCT, rational", s.ratio[1][1]);
  std::printf("\n| accepted | kw poly | kw rational | OCCT poly | OCCT rational | kw = OCCT |\n|---|---:|---:|---:|---:|---:|\n");
  std::printf("| at tol = 1e-3 D | %ld/%ld | %ld/%ld | %ld/%ld | %ld/%ld | %ld/%ld |\n", s.accept_low[0][0], s.cases[0], s.accept_low[0][1], s.cases[1],
              s.accept_low[1][0], s.cases[0], s.accept_low[1][1], s.cases[1], s.agree_low, n);
  std::printf("| at tol = 1e3 D | %ld/%ld | %ld/%ld | %ld/%ld | %ld/%ld | %ld/%ld |\n\n", s.accept_high[0][0], s.cases[0], s.accept_high[0][1],
              s.cases[1], s.accept_high[1][0], s.cases[0], s.accept_high[1][1], s.cases[1], s.agree_high, n);
  std::printf("D_OCCT / D_kw: %.3g .. %.3g; both accept at 1e3 D in %ld cases, their removed curves differ by up to %.3g D.\n"
              "Removed curves with a weight <= 0 (unconstrained removal): knotwork %ld, OCCT %ld; knotwork refused %ld\n"
              "removals whose solution needs a weight <= 0.\n",
              s.min_dev_ratio, s.max_dev_ratio, s.both_high, s.max_result_diff, s.nonpositive[0], s.nonpositive[1],
              s.kw_refused_nonpositive);
  for (const std::string& x : s.samples) std::printf("  disagreement: %s\n", x.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  int curves = 288, conics = 200, dump = -1, print = 25;
  uint64_t seed = 20240607ULL;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--curves" && i + 1 < argc) {
      curves = std::atoi(argv[++i]);
    } else if (a == "--conics" && i + 1 < argc) {
      conics = std::atoi(argv[++i]);
    } else if (a == "--dump" && i + 1 < argc) {
      dump = std::atoi(argv[++i]);
    } else if (a == "--print" && i + 1 < argc) {
      print = std::atoi(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      std::printf("usage: %s [--curves N] [--conics N] [--seed S] [--print N] [--dump CURVE]\n", argv[0]);
      return 2;
    }
  }
  if (kw_abi_version() != KW_ABI_VERSION) {
    std::printf("ABI mismatch: header %d, library %u\n", KW_ABI_VERSION, kw_abi_version());
    return 1;
  }
  Report rep;
  rep.max_printed = print;
  Rng gen(seed);
  if (dump < 0)
    std::printf("knotwork %s vs Open CASCADE %s: curve operations on %d random curves, %d conics of each kind, seed %llu\n\n",
                kw_version_string(), OCC_VERSION_COMPLETE, curves, conics, static_cast<unsigned long long>(seed));
  long kinds[2][2][2] = {};
  for (int i = 0; i < curves; ++i) {
    const int p = 1 + i % 9, dim = (i / 9) % 2 ? 3 : 2;
    const bool rational = (i / 18) % 2, clamped = (i / 36) % 2 == 0;
    const Spline s = kwo::random_spline(gen, p, dim, rational, clamped);
    if (dump >= 0) {
      if (i < dump) continue;
      s.dump("curve");
      return 0;
    }
    ++kinds[dim == 3][rational][clamped];
    const std::string id = "curve " + std::to_string(i) + " (" + s.describe() + ")";
    try {
      const KwCurve k = kwo::kw_build(s);
      const Occt base = Occt::build(s);
      Case c{rep, Rng(seed * 0x9e3779b97f4a7c15ULL + static_cast<uint64_t>(i)), s, k.get(), s.polygon_size(), id};
      const std::pair<const char*, std::function<void()>> tests[] = {
          {"insert_knot", [&] { test_insert(c, base, i); }},
          {"refine", [&] { test_refine(c, base); }},
          {"refine_midpoints", [&] { test_refine_midpoints(c, base); }},
          {"remove round trip", [&] { test_remove_round_trip(c, base, i); }},
          {"remove needed", [&] { test_remove_needed(c); }},
          {"elevate_degree", [&] { test_elevate(c, base); }},
          {"segment", [&] { test_segment(c, base); }},
          {"split", [&] { test_split(c, base); }},
      };
      for (const auto& [name, test] : tests) {
        try {
          test();
        } catch (const Standard_Failure& e) {
          rep.fail(std::string(name) + ": " + kwo::occt_what(e), id);
        } catch (const std::exception& e) {
          rep.fail(std::string(name) + ": " + e.what(), id);
        }
      }
    } catch (const Standard_Failure& e) {
      rep.fail("building the curve: " + kwo::occt_what(e), id);
    } catch (const std::exception& e) {
      rep.fail(std::string("building the curve: ") + e.what(), id);
    }
  }
  test_conics(rep, seed, conics);

  std::printf("curves: 2D polynomial %ld clamped + %ld unclamped, 2D rational %ld + %ld, 3D polynomial %ld + %ld, 3D rational %ld + %ld; degrees 1..9\n",
              kinds[0][0][1], kinds[0][0][0], kinds[0][1][1], kinds[0][1][0], kinds[1][0][1], kinds[1][0][0], kinds[1][1][1], kinds[1][1][0]);
  std::printf("insert_knot cases: %ld at a random u, %ld at an existing interior knot, %ld at a domain end of an unclamped curve\n\n",
              g_insert_kinds[0], g_insert_kinds[1], g_insert_kinds[2]);
  std::printf("Errors: geometry and control points |kw - x| / control-polygon size; weights |w_kw - w_occt| / w_occt; conics distance /\n"
              "(|center| + max radius); exact rows: equal or DIFFER, violations = cases that differ. 'input' = the curve before the\n"
              "operation. (info) rows are reported, not required.\n\n");
  rep.print();
  std::printf("\nRound trips in which knotwork did not remove all r copies at tol 1e-6 (first ones):\n");
  for (const std::string& x : g_round_trip_refusals) std::printf("  %s\n", x.c_str());
  print_removal(0);
  print_removal(1);
  std::printf("\nOCCT IncreaseDegree applied directly to the %ld unclamped cases: Standard_Failure in %ld, domain changed in %ld\n"
              "(the rest in the table above).\n",
              g_raw_unclamped, g_raw_throws, g_raw_domain);
  if (!rep.failure_kinds().empty()) std::printf("\nOther failures:\n");
  for (const auto& [what, n] : rep.failure_kinds()) std::printf("  %5ld  %s\n", n, what.c_str());
  if (rep.violations() || rep.failures()) {
    std::printf("\nFAILED: %ld tolerance violations, %ld other failures\n", rep.violations(), rep.failures());
    return 1;
  }
  std::printf("\nPASSED\n");
  return 0;
}
