// Cross-check of knotwork's NURBS curve evaluation and derivatives against Open CASCADE
// (Geom_BSplineCurve in 3D, Geom2d_BSplineCurve in 2D).
//
// Random curves (fixed seed, std::mt19937_64) of degree 1..9, 2D and 3D, polynomial and rational
// (weights log-uniform in 1e-3..1e3), clamped and unclamped (end multiplicities 1..p+1), with
// random non-uniform knots whose interior multiplicities go up to the degree. Each curve is
// evaluated at >= 50 random parameters, at every distinct knot inside the domain (both domain
// ends included) and one ulp either side of every such knot.
//
// What is compared, and against which OCCT call:
//  * points: kw_nurbs_curve_evaluate and kw_nurbs_curve_evaluate_many against D0, derivative 0
//    of kw_nurbs_curve_derivatives against the points returned by D1, D2 and D3;
//  * derivatives 1..3 against the vectors of D1, D2 and D3, and derivatives 1..p+2 against DN.
// knotwork returns the right-hand derivative at an interior knot and the left-hand one at the
// domain end. At a parameter that is a knot, or within a few ulps of one (OCCT's
// BSplCLib::LocateParameter snaps parameters within Epsilon(U) of a knot onto the knot), the
// reference is OCCT's LocalD0/LocalD1/LocalD2/LocalD3/LocalDN(U, j, j + 1) with the single
// distinct-knot span j that knotwork uses (the span to the right of the knot, the one to the
// left at the domain end; for a parameter an ulp below a knot, the span it lies in). With a
// single-span range [j, j + 1] OCCT evaluates exactly that polynomial piece. So every knot is
// checked for every derivative order. The global D1..DN at those parameters are compared too:
// required where derivative k is continuous at the knot (k <= p - multiplicity), and otherwise
// only counted (OCCT is free to pick a side) and reported.
//
// A third, independent reference is computed in long double (64-bit mantissa on x86-64): The
// NURBS Book A2.3 basis derivatives + the rational quotient rule (A4.2), with its own span
// lookup. It supplies the error yardstick E_k below, and it arbitrates when knotwork and OCCT
// disagree. (Observed with OCCT 7.6.3: the points and derivatives from D1..D3, DN and Local*
// (Boehm's scheme) lose up to ~7 digits in the E_k metric on high-degree rational curves with
// weights spanning 1e-3..1e3, where D0 does not; and Geom_BSplineCurve::DN at LastParameter of an
// unclamped curve whose last knot is repeated evaluates the polynomial piece beyond the domain.)
//
// Error metrics (see the comment at `reference`):
//  * points: |a - b| / size, size = diagonal of the control points' bounding box; tolerance 1e-12;
//  * derivative k: |a - b| / E_k(t), E_k = the k-th derivative evaluated with absolute values
//    everywhere (the scale of a first-order forward-error bound, >= |C^(k)(t)|); tolerance 1e-9
//    for every order (see `tolerance_for_order`).
// Pass/fail (see `g_strict_occt`): knotwork must be within the tolerance of the reference, and
// within the tolerance of OCCT unless the reference shows that OCCT is the one that is off
// (knotwork within tolerance of the reference, OCCT outside it and >= 100x further away); such
// cases are counted and the worst is printed. --strict-occt makes every kw-vs-OCCT excess fail.
// The reference is itself validated against OCCT on polynomial curves (printed).
//
// Usage: test_occt_nurbs [--curves N (1440)] [--seed S (20240531)] [--strict-occt] [--dump CURVE]
// (--dump prints the knots, points and weights of one generated curve as C arrays.)
// Exit status 0 when every comparison passes, 1 otherwise.

#include <knotwork.h>

#include <Geom2d_BSplineCurve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Standard_Failure.hxx>
#include <Standard_Version.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array1OfPnt2d.hxx>
#include <gp_Pnt.hxx>
#include <gp_Pnt2d.hxx>
#include <gp_Vec.hxx>
#include <gp_Vec2d.hxx>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

using Vec3 = std::array<double, 3>;

constexpr int kMaxDegree = 9;
constexpr int kMaxOrder = kMaxDegree + 2;  // DN is compared up to degree + 2
constexpr int kRandomParams = 50;

// ---------------------------------------------------------------------------------------------
// Random curves

struct Curve {
  int index = 0;
  int dim = 3;
  int p = 1;
  bool rational = false;
  bool clamped = true;
  std::vector<double> knots;    // flat knot vector, n + p + 1 values
  std::vector<double> points;   // n * dim
  std::vector<double> weights;  // n values (all 1 and unused when polynomial)
  std::vector<double> distinct;  // distinct knot values
  std::vector<int> mults;        // their multiplicities
  double size = 0;               // bounding-box diagonal of the control points

  int n() const { return static_cast<int>(points.size()) / dim; }
  double start() const { return knots[static_cast<size_t>(p)]; }
  double end() const { return knots[static_cast<size_t>(n())]; }
};

double log_uniform(std::mt19937_64& rng, double lo_exp10, double hi_exp10) {
  std::uniform_real_distribution<double> e(lo_exp10, hi_exp10);
  return std::pow(10.0, e(rng));
}

int uniform_int(std::mt19937_64& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// The index-th curve of the sweep: degree, dimension, rationality and clamping cycle through all
// 9 x 2 x 2 x 2 combinations so that each combination gets index / 72 curves; the rest is random.
Curve make_curve(std::mt19937_64& rng, int index) {
  Curve c;
  c.index = index;
  c.p = 1 + index % kMaxDegree;
  c.dim = ((index / 9) % 2) ? 3 : 2;
  c.rational = ((index / 18) % 2) != 0;
  c.clamped = ((index / 36) % 2) == 0;
  const int p = c.p;
  for (;;) {
    const int n = p + 1 + uniform_int(rng, 0, 20);
    const int total = n + p + 1;
    int m0 = p + 1, m1 = p + 1;
    if (!c.clamped) {
      m0 = uniform_int(rng, 1, p + 1);
      m1 = uniform_int(rng, 1, p + 1);
      if (m0 == p + 1 && m1 == p + 1) {
        (uniform_int(rng, 0, 1) ? m0 : m1) = uniform_int(rng, 1, p);
      }
    }
    std::vector<int> mults{m0};
    int slots = total - m0 - m1;
    while (slots > 0) {
      // Half of the interior knots simple, the others of random multiplicity up to p.
      int m = uniform_int(rng, 0, 1) ? 1 : uniform_int(rng, 1, p);
      m = std::min(m, slots);
      mults.push_back(m);
      slots -= m;
    }
    mults.push_back(m1);
    // Distinct values: random gaps spanning a factor ~30, total length log-uniform in 0.1..10,
    // start within one length of 0 (so |u| / gap stays moderate: see the error-metric notes).
    const double length = log_uniform(rng, -1.0, 1.0);
    std::vector<double> gaps(mults.size() - 1);
    double sum = 0;
    for (double& g : gaps) {
      g = log_uniform(rng, -1.5, 0.0);
      sum += g;
    }
    std::vector<double> distinct{length * uniform(rng, -1.0, 1.0)};
    for (double g : gaps) distinct.push_back(distinct.back() + g * length / sum);
    std::vector<double> flat;
    for (size_t i = 0; i < mults.size(); ++i) flat.insert(flat.end(), static_cast<size_t>(mults[i]), distinct[i]);
    if (static_cast<int>(flat.size()) != total) std::abort();
    if (!(flat[static_cast<size_t>(p)] < flat[static_cast<size_t>(n)])) continue;  // empty domain: redraw
    c.knots = flat;
    c.distinct = distinct;
    c.mults = mults;
    // Control points in a box of half-size s (log-uniform 1e-3..1e3) centred within s of 0.
    const double s = log_uniform(rng, -3.0, 3.0);
    std::array<double, 3> centre{};
    for (int d = 0; d < c.dim; ++d) centre[static_cast<size_t>(d)] = s * uniform(rng, -1.0, 1.0);
    c.points.resize(static_cast<size_t>(n * c.dim));
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < c.dim; ++d)
        c.points[static_cast<size_t>(i * c.dim + d)] = centre[static_cast<size_t>(d)] + s * uniform(rng, -1.0, 1.0);
    c.weights.assign(static_cast<size_t>(n), 1.0);
    if (c.rational)
      for (double& w : c.weights) w = log_uniform(rng, -3.0, 3.0);
    double diag2 = 0;
    for (int d = 0; d < c.dim; ++d) {
      double lo = INFINITY, hi = -INFINITY;
      for (int i = 0; i < n; ++i) {
        lo = std::min(lo, c.points[static_cast<size_t>(i * c.dim + d)]);
        hi = std::max(hi, c.points[static_cast<size_t>(i * c.dim + d)]);
      }
      diag2 += (hi - lo) * (hi - lo);
    }
    c.size = std::sqrt(diag2);
    return c;
  }
}

// ---------------------------------------------------------------------------------------------
// Span conventions

// knotwork's span: the flat index s in [p, n) with u_s <= t < u_{s+1}; at t = u_n the last
// non-empty span.
int flat_span(const Curve& c, double t) {
  const int n = c.n();
  if (t >= c.end()) {
    int s = n - 1;
    while (c.knots[static_cast<size_t>(s)] == c.knots[static_cast<size_t>(s + 1)]) --s;
    return s;
  }
  const auto it = std::upper_bound(c.knots.begin(), c.knots.begin() + n, t);
  const int s = static_cast<int>(it - c.knots.begin()) - 1;
  return std::clamp(s, c.p, n - 1);
}

// 1-based index, into OCCT's distinct knots, of the left end of the flat span s.
int distinct_index_of_span(const Curve& c, int s) {
  const double v = c.knots[static_cast<size_t>(s)];
  const auto it = std::lower_bound(c.distinct.begin(), c.distinct.end(), v);
  return static_cast<int>(it - c.distinct.begin()) + 1;
}

// ---------------------------------------------------------------------------------------------
// Long-double reference (The NURBS Book A2.3 + A4.2) and the error yardstick

using LD = long double;

struct Reference {
  std::vector<std::array<LD, 3>> d;  // C^(k), k = 0..order
  std::vector<LD> yardstick;         // E_k
};

// Basis functions and their derivatives up to nd (<= p) on span s (A2.3), in long double.
void ders_basis_funs(const std::vector<LD>& U, int s, LD u, int p, int nd, std::vector<std::vector<LD>>& ders) {
  std::vector<std::vector<LD>> ndu(static_cast<size_t>(p + 1), std::vector<LD>(static_cast<size_t>(p + 1)));
  std::vector<LD> left(static_cast<size_t>(p + 1)), right(static_cast<size_t>(p + 1));
  auto at = [](auto& v, int i) -> auto& { return v[static_cast<size_t>(i)]; };
  at(at(ndu, 0), 0) = 1;
  for (int j = 1; j <= p; ++j) {
    at(left, j) = u - at(U, s + 1 - j);
    at(right, j) = at(U, s + j) - u;
    LD saved = 0;
    for (int r = 0; r < j; ++r) {
      at(at(ndu, j), r) = at(right, r + 1) + at(left, j - r);
      const LD temp = at(at(ndu, r), j - 1) / at(at(ndu, j), r);
      at(at(ndu, r), j) = saved + at(right, r + 1) * temp;
      saved = at(left, j - r) * temp;
    }
    at(at(ndu, j), j) = saved;
  }
  ders.assign(static_cast<size_t>(nd + 1), std::vector<LD>(static_cast<size_t>(p + 1), 0));
  for (int j = 0; j <= p; ++j) at(at(ders, 0), j) = at(at(ndu, j), p);
  std::vector<std::vector<LD>> a(2, std::vector<LD>(static_cast<size_t>(p + 1)));
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    at(at(a, 0), 0) = 1;
    for (int k = 1; k <= nd; ++k) {
      LD d = 0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        at(at(a, s2), 0) = at(at(a, s1), 0) / at(at(ndu, pk + 1), rk);
        d = at(at(a, s2), 0) * at(at(ndu, rk), pk);
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        at(at(a, s2), j) = (at(at(a, s1), j) - at(at(a, s1), j - 1)) / at(at(ndu, pk + 1), rk + j);
        d += at(at(a, s2), j) * at(at(ndu, rk + j), pk);
      }
      if (r <= pk) {
        at(at(a, s2), k) = -at(at(a, s1), k - 1) / at(at(ndu, pk + 1), r);
        d += at(at(a, s2), k) * at(at(ndu, r), pk);
      }
      at(at(ders, k), r) = d;
      std::swap(s1, s2);
    }
  }
  LD f = p;
  for (int k = 1; k <= nd; ++k) {
    for (int j = 0; j <= p; ++j) at(at(ders, k), j) *= f;
    f *= (p - k);
  }
}

// Reference derivatives 0..order on span s, and the yardstick E_k.
//
// Why E_k. The k-th derivative is a sum of products (basis-function derivatives times weighted
// control points, then, for a NURBS, the quotient rule C^(k) = (A^(k) - sum_i binom(k,i)
// w^(i) C^(k-i)) / w). The standard forward-error bound for a floating-point sum is
// |fl(sum a_i) - sum a_i| <= gamma_n sum |a_i| (Higham, Accuracy and Stability of Numerical
// Algorithms, 2nd ed., sec. 3.1), so the natural scale of the rounding error of C^(k) is the
// same formula evaluated with absolute values:
//   polynomial: E_k = sum_j |N_j^(k)| |P_j|
//   rational:   E_0 = sum_j N_j w_j |P_j| / w,
//               E_k = (sum_j |N_j^(k)| w_j |P_j| + sum_{i=1..k} binom(k,i) W_i E_{k-i}) / w,
//               W_i = sum_j |N_j^(i)| w_j  (errors in C^(k-i) propagate through the recursion).
// E_k >= |C^(k)| (triangle inequality), so |a - b| / E_k is never larger than the plain
// relative error, it does not blow up where C^(k) happens to vanish (inflections, cusps of
// rational curves), and it grows exactly where both libraries are bound to lose digits: huge
// weight ratios (a weight 1e3 next to 1e-3), control points far from the origin compared with
// their spread, short knot spans. Two correct double implementations then differ by
// c * 2^-53 * E_k with c a modest multiple of (p + 1) * (k + 1); the required 1e-9 leaves a margin
// of ~10^5 over that, and any real defect (wrong span, wrong sign, wrong binomial, a missing
// term) shows up as O(1).
// It does not model the conditioning of the knot differences (t - u_j) when |u| >> the gaps; the
// generator keeps |u| within about 2 domain lengths for that reason.
Reference reference(const Curve& c, double t, int s, int order) {
  const int p = c.p, dim = c.dim;
  std::vector<LD> U(c.knots.begin(), c.knots.end());
  const int nd = std::min(order, p);
  std::vector<std::vector<LD>> N;
  ders_basis_funs(U, s, static_cast<LD>(t), p, nd, N);
  const int K = order;
  std::vector<std::array<LD, 4>> A(static_cast<size_t>(K + 1), std::array<LD, 4>{});  // (w P, w)
  std::vector<LD> absA(static_cast<size_t>(K + 1), 0), absW(static_cast<size_t>(K + 1), 0);
  for (int k = 0; k <= nd; ++k) {
    for (int j = 0; j <= p; ++j) {
      const int i = s - p + j;
      const LD nk = N[static_cast<size_t>(k)][static_cast<size_t>(j)];
      const LD w = c.rational ? static_cast<LD>(c.weights[static_cast<size_t>(i)]) : 1.0L;
      LD norm2 = 0;
      for (int d = 0; d < dim; ++d) {
        const LD x = c.points[static_cast<size_t>(i * dim + d)];
        A[static_cast<size_t>(k)][static_cast<size_t>(d)] += nk * w * x;
        norm2 += x * x;
      }
      A[static_cast<size_t>(k)][3] += nk * w;
      absA[static_cast<size_t>(k)] += std::fabs(nk) * w * std::sqrt(norm2);
      absW[static_cast<size_t>(k)] += std::fabs(nk) * w;
    }
  }
  Reference r;
  r.d.assign(static_cast<size_t>(K + 1), std::array<LD, 3>{});
  r.yardstick.assign(static_cast<size_t>(K + 1), 0);
  if (!c.rational) {
    for (int k = 0; k <= K; ++k) {
      for (int d = 0; d < dim; ++d) r.d[static_cast<size_t>(k)][static_cast<size_t>(d)] = A[static_cast<size_t>(k)][static_cast<size_t>(d)];
      r.yardstick[static_cast<size_t>(k)] = absA[static_cast<size_t>(k)];
    }
    return r;
  }
  const LD w0 = A[0][3];
  std::vector<LD> binom(static_cast<size_t>(K + 1), 0);
  for (int k = 0; k <= K; ++k) {
    binom[static_cast<size_t>(k)] = 1;
    for (int i = k - 1; i >= 1; --i) binom[static_cast<size_t>(i)] += binom[static_cast<size_t>(i - 1)];
    LD e = absA[static_cast<size_t>(k)];
    for (int i = 1; i <= k; ++i) e += binom[static_cast<size_t>(i)] * absW[static_cast<size_t>(i)] * r.yardstick[static_cast<size_t>(k - i)];
    r.yardstick[static_cast<size_t>(k)] = e / w0;
    for (int d = 0; d < dim; ++d) {
      LD v = A[static_cast<size_t>(k)][static_cast<size_t>(d)];
      for (int i = 1; i <= k; ++i)
        v -= binom[static_cast<size_t>(i)] * A[static_cast<size_t>(i)][3] * r.d[static_cast<size_t>(k - i)][static_cast<size_t>(d)];
      r.d[static_cast<size_t>(k)][static_cast<size_t>(d)] = v / w0;
    }
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// OCCT wrapper (2D or 3D; 2D results get z = 0)

struct Occt {
  Handle(Geom_BSplineCurve) c3;
  Handle(Geom2d_BSplineCurve) c2;

  static Vec3 v(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
  static Vec3 v(const gp_Vec& p) { return {p.X(), p.Y(), p.Z()}; }
  static Vec3 v(const gp_Pnt2d& p) { return {p.X(), p.Y(), 0.0}; }
  static Vec3 v(const gp_Vec2d& p) { return {p.X(), p.Y(), 0.0}; }

  explicit Occt(const Curve& c) {
    const int n = c.n();
    const int nk = static_cast<int>(c.distinct.size());
    TColStd_Array1OfReal K(1, nk);
    TColStd_Array1OfInteger M(1, nk);
    for (int i = 0; i < nk; ++i) {
      K(i + 1) = c.distinct[static_cast<size_t>(i)];
      M(i + 1) = c.mults[static_cast<size_t>(i)];
    }
    TColStd_Array1OfReal W(1, n);
    for (int i = 0; i < n; ++i) W(i + 1) = c.weights[static_cast<size_t>(i)];
    if (c.dim == 3) {
      TColgp_Array1OfPnt P(1, n);
      for (int i = 0; i < n; ++i)
        P(i + 1) = gp_Pnt(c.points[static_cast<size_t>(3 * i)], c.points[static_cast<size_t>(3 * i + 1)], c.points[static_cast<size_t>(3 * i + 2)]);
      c3 = c.rational ? new Geom_BSplineCurve(P, W, K, M, c.p) : new Geom_BSplineCurve(P, K, M, c.p);
    } else {
      TColgp_Array1OfPnt2d P(1, n);
      for (int i = 0; i < n; ++i) P(i + 1) = gp_Pnt2d(c.points[static_cast<size_t>(2 * i)], c.points[static_cast<size_t>(2 * i + 1)]);
      c2 = c.rational ? new Geom2d_BSplineCurve(P, W, K, M, c.p) : new Geom2d_BSplineCurve(P, K, M, c.p);
    }
  }

  double first() const { return c3.IsNull() ? c2->FirstParameter() : c3->FirstParameter(); }
  double last() const { return c3.IsNull() ? c2->LastParameter() : c3->LastParameter(); }
  bool rational() const { return c3.IsNull() ? c2->IsRational() : c3->IsRational(); }

  // D0..D3 (global, or Local* on distinct span j when j > 0). out[k] = derivative k.
  void d(int order, double t, int j, std::array<Vec3, 4>& out) const {
    if (!c3.IsNull()) {
      gp_Pnt P;
      gp_Vec V1, V2, V3;
      switch (order) {
        case 0: j ? c3->LocalD0(t, j, j + 1, P) : c3->D0(t, P); break;
        case 1: j ? c3->LocalD1(t, j, j + 1, P, V1) : c3->D1(t, P, V1); break;
        case 2: j ? c3->LocalD2(t, j, j + 1, P, V1, V2) : c3->D2(t, P, V1, V2); break;
        default: j ? c3->LocalD3(t, j, j + 1, P, V1, V2, V3) : c3->D3(t, P, V1, V2, V3); break;
      }
      out = {v(P), v(V1), v(V2), v(V3)};
    } else {
      gp_Pnt2d P;
      gp_Vec2d V1, V2, V3;
      switch (order) {
        case 0: j ? c2->LocalD0(t, j, j + 1, P) : c2->D0(t, P); break;
        case 1: j ? c2->LocalD1(t, j, j + 1, P, V1) : c2->D1(t, P, V1); break;
        case 2: j ? c2->LocalD2(t, j, j + 1, P, V1, V2) : c2->D2(t, P, V1, V2); break;
        default: j ? c2->LocalD3(t, j, j + 1, P, V1, V2, V3) : c2->D3(t, P, V1, V2, V3); break;
      }
      out = {v(P), v(V1), v(V2), v(V3)};
    }
  }

  Vec3 dn(double t, int k, int j) const {
    if (!c3.IsNull()) return v(j ? c3->LocalDN(t, j, j + 1, k) : c3->DN(t, k));
    return v(j ? c2->LocalDN(t, j, j + 1, k) : c2->DN(t, k));
  }
};

// ---------------------------------------------------------------------------------------------
// Tolerances, decisions and statistics

// The specification's tolerances: points 1e-12 of the control-polygon size; derivatives 1e-9 in
// the E_k metric. The same 1e-9 is used for every order, D1..D3 and DN up to p + 2 alike: no
// looser value is needed above order 3 because E_k grows with the order exactly as the rounding
// error does (it is the same recursion evaluated in absolute values), and knotwork's measured
// error against the long-double reference stays at the 1e-15 level for all orders (printed).
double tolerance_for_order(int k) { return k == 0 ? 1e-12 : 1e-9; }

// When knotwork and OCCT differ by more than the tolerance, the long-double reference decides.
// The disagreement is attributed to OCCT (counted and reported, not a failure) only if knotwork is
// within the tolerance of the reference, OCCT is not, and OCCT is at least 100 times further from
// it than knotwork. With --strict-occt every disagreement fails. A knotwork error against the
// reference above the tolerance always fails.
bool g_strict_occt = false;

enum Where { kRandom = 0, kAtKnot = 1, kNearKnot = 2, kAtKnotGlobal = 3 };
const char* const kWhereName[] = {"random t, global D*", "at knots, Local*", "1 ulp from knots, Local*",
                                  "at knots, global D*, continuous orders + domain ends"};

struct Sample {
  int curve = -1, degree = 0, dim = 0, span = 0, order = 0;
  bool rational = false, clamped = false;
  double t = 0, err = 0, yard = 0;
  Vec3 kw{}, occt{};
  std::array<LD, 3> ref{};
  std::string row;
};

struct Stat {
  long count = 0;
  double kw_occt[2] = {0, 0};  // [polynomial, rational]
  double kw_ref = 0;
  double occt_ref[2] = {0, 0};
  double max_abs = 0;
  long occt_attributed = 0;
  long violations = 0;
  double tol = 0;
  int where = 0;
  Sample worst_violation;  // err = the failing metric
};

void print_sample(const char* title, const Sample& s) {
  if (s.curve < 0) return;
  std::printf("  %s: %s\n    curve %d (p=%d %dD %s %s) t=%.17g flat span %d order %d: err %.3e (scale %.3e)\n"
              "    knotwork (%.17g, %.17g, %.17g)\n    OCCT     (%.17g, %.17g, %.17g)\n"
              "    ref      (%.17Lg, %.17Lg, %.17Lg)\n",
              title, s.row.c_str(), s.curve, s.degree, s.dim, s.rational ? "rational" : "polynomial", s.clamped ? "clamped" : "unclamped",
              s.t, s.span, s.order, s.err, s.yard, s.kw[0], s.kw[1], s.kw[2], s.occt[0], s.occt[1], s.occt[2], s.ref[0], s.ref[1], s.ref[2]);
}

struct Report {
  std::vector<std::string> order;
  std::map<std::string, Stat> stats;
  long violations = 0, failures = 0, occt_attributed = 0;
  int printed = 0;
  // Worst kw-vs-OCCT per (where, family: 0 points, 1 orders 1..3, 2 orders >= 4).
  Sample worst[4][3];
  Sample worst_kw_ref;         // knotwork's largest error against the reference
  Sample worst_attributed;     // largest OCCT error among disagreements attributed to OCCT
  double occt_ref_poly_random[2] = {0, 0};  // reference validation: OCCT vs ref, polynomial, [points, derivatives]
  // For the disagreements attributed to OCCT: OCCT's error expressed as the parameter shift that
  // would explain it to first order, |occt - ref| / (|C^(k+1)(t)| ulp(max(|t|, |u_s|, |u_s+1|))).
  double max_shift_ulps = 0;
  long shift_le4 = 0;
  // Attributed disagreements where OCCT is off by more than 1e-3 (not rounding: a wrong piece).
  long gross = 0;
  std::vector<Sample> gross_samples;
  std::map<std::string, long> gross_by_row;
  long gross_at_end_unclamped = 0;
  // Context of the comparisons being added: the reference on knotwork's span (computed to one
  // order more than compared) and the parameter scale.
  const Reference* cur = nullptr;
  double cur_tscale = 0;

  Stat& get(const std::string& name, double tol) {
    auto it = stats.find(name);
    if (it == stats.end()) {
      order.push_back(name);
      it = stats.emplace(name, Stat{}).first;
      it->second.tol = tol;
    }
    return it->second;
  }

  void fail(const Curve& c, const std::string& what, double t) {
    ++failures;
    if (printed++ < 20)
      std::printf("FAIL curve %d (p=%d %dD %s %s) t=%.17g: %s\n", c.index, c.p, c.dim, c.rational ? "rational" : "polynomial",
                  c.clamped ? "clamped" : "unclamped", t, what.c_str());
  }

  // One comparison of derivative k (k = 0: the point).
  void add(Where where, const std::string& what, int k, const Curve& c, double t, int span, const Vec3& kw, const Vec3& oc,
           const std::array<LD, 3>& ref, LD yard) {
    const std::string name = what + " [" + kWhereName[where] + "]";
    Stat& s = get(name, tolerance_for_order(k));
    s.where = where;
    const double scale = k == 0 ? c.size : static_cast<double>(yard);
    double d_ko = 0;
    LD d_kr = 0, d_or = 0;
    for (size_t d = 0; d < 3; ++d) {
      d_ko += (kw[d] - oc[d]) * (kw[d] - oc[d]);
      d_kr += (static_cast<LD>(kw[d]) - ref[d]) * (static_cast<LD>(kw[d]) - ref[d]);
      d_or += (static_cast<LD>(oc[d]) - ref[d]) * (static_cast<LD>(oc[d]) - ref[d]);
    }
    // scale == 0 only for the vanishing derivatives of a polynomial above its degree, where any
    // nonzero value is an error.
    auto rel = [&](double x) { return x == 0 ? 0.0 : (scale > 0 && std::isfinite(x) ? x / scale : INFINITY); };
    const double abs_ko = std::sqrt(d_ko);
    const double e_ko = rel(abs_ko), e_kr = rel(static_cast<double>(std::sqrt(d_kr))), e_or = rel(static_cast<double>(std::sqrt(d_or)));
    const int ri = c.rational ? 1 : 0;
    ++s.count;
    s.max_abs = std::max(s.max_abs, abs_ko);
    s.kw_ref = std::max(s.kw_ref, e_kr);
    s.occt_ref[ri] = std::max(s.occt_ref[ri], e_or);
    if (where == kRandom && !c.rational) {
      double& v = occt_ref_poly_random[k == 0 ? 0 : 1];
      v = std::max(v, e_or);
    }
    Sample smp{c.index, c.p, c.dim, span, k, c.rational, c.clamped, t, e_ko, scale, kw, oc, ref, name};
    const int family = k == 0 ? 0 : k <= 3 ? 1 : 2;
    if (e_ko > s.kw_occt[ri]) s.kw_occt[ri] = e_ko;
    if (e_ko > worst[where][family].err) worst[where][family] = smp;
    if (e_kr > worst_kw_ref.err || worst_kw_ref.curve < 0) {
      worst_kw_ref = smp;
      worst_kw_ref.err = e_kr;
    }
    const double tol = s.tol;
    const char* verdict = nullptr;
    if (!(e_kr <= tol)) {
      verdict = "knotwork differs from the long-double reference";
    } else if (!(e_ko <= tol)) {
      if (!g_strict_occt && e_or > tol && e_kr < 0.01 * e_or) {
        ++s.occt_attributed;
        ++occt_attributed;
        if (e_or > 1e-3) {
          ++gross;
          ++gross_by_row[name];
          if (!c.clamped && (t == c.start() || t == c.end())) ++gross_at_end_unclamped;
          if (gross_samples.size() < 6) {
            gross_samples.push_back(smp);
            gross_samples.back().err = e_or;
          }
        }
        else if (cur && static_cast<size_t>(k + 1) < cur->d.size()) {
          LD n2 = 0;
          for (size_t d = 0; d < 3; ++d) n2 += cur->d[static_cast<size_t>(k + 1)][d] * cur->d[static_cast<size_t>(k + 1)][d];
          const double ulp = std::nextafter(cur_tscale, INFINITY) - cur_tscale;
          const double shift = static_cast<double>(std::sqrt(d_or) / (std::sqrt(n2) * ulp));
          max_shift_ulps = std::max(max_shift_ulps, shift);
          if (shift <= 4) ++shift_le4;
        }
        if (e_or > worst_attributed.err) {
          worst_attributed = smp;
          worst_attributed.err = e_or;
        }
      } else {
        verdict = "knotwork differs from OCCT";
      }
    }
    if (!verdict) return;
    ++s.violations;
    ++violations;
    {
      const double e = e_kr > tol ? e_kr : e_ko;
      if (e > s.worst_violation.err) {
        s.worst_violation = smp;
        s.worst_violation.err = e;
        s.worst_violation.row = name + " -- " + verdict;
      }
    }
    if (printed++ < 20) {
      std::printf("VIOLATION (%s; kw-occt %.3e, kw-ref %.3e, occt-ref %.3e, tol %.1e)\n", verdict, e_ko, e_kr, e_or, tol);
      print_sample("case", smp);
    }
  }
};

Vec3 to3(const double* x, int dim) { return {x[0], x[1], dim == 3 ? x[2] : 0.0}; }

std::string kw_message() {
  char buf[512] = {0};
  size_t needed = 0;
  if (kw_last_error_message(buf, sizeof buf, &needed) != KW_STATUS_OK) return "(message unavailable)";
  return buf;
}

double norm3(const Vec3& a, const Vec3& b) {
  double s = 0;
  for (size_t d = 0; d < 3; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
  return std::sqrt(s);
}

// ---------------------------------------------------------------------------------------------

struct Info {
  long params[3] = {0, 0, 0};  // random, at knots, one ulp from knots
  // Which side OCCT's global D1..D3/DN take at an interior knot for the orders that jump there:
  // [exactly at the knot, 1 ulp below, 1 ulp above][right piece, left piece, neither].
  long side[3][3] = {};
  long many_bit_diff = 0, many_total = 0;
};

void check_curve(const Curve& c, Report& rep, Info& info) {
  kw_nurbs_curve* kc = nullptr;
  const kw_status st = kw_nurbs_curve_new(static_cast<size_t>(c.dim), static_cast<size_t>(c.p), c.knots.data(), c.knots.size(),
                                          c.points.data(), static_cast<size_t>(c.n()), c.rational ? c.weights.data() : nullptr,
                                          c.rational ? c.weights.size() : 0, &kc);
  if (st != KW_STATUS_OK) {
    rep.fail(c, "kw_nurbs_curve_new: " + std::string(kw_status_str(st)) + " " + kw_message(), 0);
    return;
  }
  const double a = c.start(), b = c.end();
  double ka = NAN, kb = NAN;
  if (kw_nurbs_curve_domain(kc, &ka, &kb) != KW_STATUS_OK || ka != a || kb != b) rep.fail(c, "kw domain is not [u_p, u_n]", ka);
  {
    // Parameters are never clamped: one ulp outside the domain is an error.
    double out[3];
    if (kw_nurbs_curve_evaluate(kc, std::nextafter(a, -INFINITY), out, 3) != KW_STATUS_PARAMETER_OUT_OF_DOMAIN ||
        kw_nurbs_curve_evaluate(kc, std::nextafter(b, INFINITY), out, 3) != KW_STATUS_PARAMETER_OUT_OF_DOMAIN)
      rep.fail(c, "a parameter one ulp outside the domain was accepted", b);
  }

  try {
    const Occt oc(c);
    if (oc.first() != a || oc.last() != b) {
      char msg[200];
      std::snprintf(msg, sizeof msg, "OCCT domain [%.17g, %.17g] != [u_p, u_n] = [%.17g, %.17g]", oc.first(), oc.last(), a, b);
      rep.fail(c, msg, a);
    }
    if (oc.rational() != c.rational) rep.fail(c, "OCCT rationality differs", a);

    struct Param {
      double t;
      Where kind;
      int mult;     // multiplicity of the knot it is at or next to (0 for random parameters)
      double knot;  // that knot
    };
    std::vector<Param> params;
    std::mt19937_64 prng(0x9e3779b97f4a7c15ULL ^ static_cast<uint64_t>(c.index));
    for (int i = 0; i < kRandomParams; ++i) params.push_back({uniform(prng, a, b), kRandom, 0, 0.0});
    for (size_t i = 0; i < c.distinct.size(); ++i) {
      const double k = c.distinct[i];
      if (k < a || k > b) continue;
      params.push_back({k, kAtKnot, c.mults[i], k});
      if (k > a) params.push_back({std::nextafter(k, -INFINITY), kNearKnot, c.mults[i], k});
      if (k < b) params.push_back({std::nextafter(k, INFINITY), kNearKnot, c.mults[i], k});
    }
    // A random parameter within OCCT's snapping distance of a knot counts as near the knot.
    for (Param& q : params)
      if (q.kind == kRandom)
        for (double k : c.distinct)
          if (std::fabs(q.t - k) <= 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(k))) {
            q.kind = kNearKnot;
            q.knot = k;
            q.mult = static_cast<int>(std::count(c.knots.begin(), c.knots.end(), k));
          }

    std::vector<double> ts;
    for (const Param& q : params) ts.push_back(q.t);
    std::vector<double> many(ts.size() * static_cast<size_t>(c.dim));
    const kw_status sm = kw_nurbs_curve_evaluate_many(kc, ts.data(), ts.size(), many.data(), many.size());
    if (sm != KW_STATUS_OK) rep.fail(c, "kw_nurbs_curve_evaluate_many: " + kw_message(), a);

    const int order = c.p + 2;
    std::vector<double> der(static_cast<size_t>((order + 1) * c.dim));
    for (size_t pi = 0; pi < params.size(); ++pi) {
      const Param& q = params[pi];
      const double t = q.t;
      ++info.params[q.kind];
      const int s = flat_span(c, t);
      const int j = distinct_index_of_span(c, s);
      const Reference ref = reference(c, t, s, order + 1);
      rep.cur = &ref;
      rep.cur_tscale = std::max({std::fabs(t), std::fabs(c.knots[static_cast<size_t>(s)]), std::fabs(c.knots[static_cast<size_t>(s + 1)])});
      double pt[3] = {0, 0, 0};
      const kw_status se = kw_nurbs_curve_evaluate(kc, t, pt, static_cast<size_t>(c.dim));
      const kw_status sd = kw_nurbs_curve_derivatives(kc, t, static_cast<size_t>(order), der.data(), der.size());
      if (se != KW_STATUS_OK || sd != KW_STATUS_OK) {
        rep.fail(c, "kw evaluate/derivatives: " + kw_message(), t);
        continue;
      }
      const Vec3 kpt = to3(pt, c.dim);
      auto kder = [&](int k) { return to3(&der[static_cast<size_t>(k * c.dim)], c.dim); };
      const auto& R = ref.d;
      const auto& E = ref.yardstick;
      auto Rk = [&](int k) { return R[static_cast<size_t>(k)]; };
      auto Ek = [&](int k) { return E[static_cast<size_t>(k)]; };

      // OCCT: global calls for random parameters; Local* on knotwork's span j at and near knots.
      const Where where = q.kind;
      const int local = where == kRandom ? 0 : j;
      std::array<Vec3, 4> o0, o1, o2, o3;
      oc.d(0, t, local, o0);
      oc.d(1, t, local, o1);
      oc.d(2, t, local, o2);
      oc.d(3, t, local, o3);
      rep.add(where, "point: evaluate vs D0", 0, c, t, s, kpt, o0[0], Rk(0), Ek(0));
      if (sm == KW_STATUS_OK) {
        const Vec3 m = to3(&many[pi * static_cast<size_t>(c.dim)], c.dim);
        ++info.many_total;
        if (m != kpt) ++info.many_bit_diff;
        rep.add(where, "point: evaluate_many vs D0", 0, c, t, s, m, o0[0], Rk(0), Ek(0));
      }
      rep.add(where, "point: derivatives[0] vs D1,D2,D3", 0, c, t, s, kder(0), o1[0], Rk(0), Ek(0));
      rep.add(where, "point: derivatives[0] vs D1,D2,D3", 0, c, t, s, kder(0), o2[0], Rk(0), Ek(0));
      rep.add(where, "point: derivatives[0] vs D1,D2,D3", 0, c, t, s, kder(0), o3[0], Rk(0), Ek(0));
      rep.add(where, "order 1 vs D1,D2,D3", 1, c, t, s, kder(1), o1[1], Rk(1), Ek(1));
      rep.add(where, "order 1 vs D1,D2,D3", 1, c, t, s, kder(1), o2[1], Rk(1), Ek(1));
      rep.add(where, "order 1 vs D1,D2,D3", 1, c, t, s, kder(1), o3[1], Rk(1), Ek(1));
      rep.add(where, "order 2 vs D2,D3", 2, c, t, s, kder(2), o2[2], Rk(2), Ek(2));
      rep.add(where, "order 2 vs D2,D3", 2, c, t, s, kder(2), o3[2], Rk(2), Ek(2));
      rep.add(where, "order 3 vs D3", 3, c, t, s, kder(3), o3[3], Rk(3), Ek(3));
      for (int k = 1; k <= order; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "order %2d vs DN", k);
        rep.add(where, name, k, c, t, s, kder(k), oc.dn(t, k, local), Rk(k), Ek(k));
      }

      if (where != kRandom) {
        // The global OCCT calls at the same parameter. Required exactly at a domain end (only one
        // piece is in the domain) and, exactly at an interior knot of multiplicity m, for the
        // orders k <= p - m that are continuous there. For the orders that jump, OCCT may take
        // either side, and it snaps parameters within Epsilon(U) of a knot onto the knot: those
        // are classified (right piece / left piece / neither) and reported, not required.
        const double v = q.knot;
        const bool interior = v > a && v < b;
        const int cont = !interior ? order : where == kAtKnot ? c.p - q.mult : 0;
        std::array<Vec3, 4> g0, g3;
        oc.d(0, t, 0, g0);
        oc.d(3, t, 0, g3);
        if (where == kAtKnot) rep.add(kAtKnotGlobal, "point: evaluate vs D0", 0, c, t, s, kpt, g0[0], Rk(0), Ek(0));
        // The pieces either side of the knot: flat spans ending and starting at v.
        const int first = static_cast<int>(std::lower_bound(c.knots.begin(), c.knots.end(), v) - c.knots.begin());
        const int last = static_cast<int>(std::upper_bound(c.knots.begin(), c.knots.end(), v) - c.knots.begin()) - 1;
        const Reference right = interior ? reference(c, t, last, order) : Reference{};
        const Reference left = interior ? reference(c, t, first - 1, order) : Reference{};
        const int kind = where == kAtKnot ? 0 : t < v ? 1 : 2;
        for (int k = 1; k <= order; ++k) {
          const Vec3 gn = oc.dn(t, k, 0);
          const Vec3 g = k <= 3 ? g3[static_cast<size_t>(k)] : gn;
          if (where == kAtKnot && k <= cont) {
            if (k <= 3) rep.add(kAtKnotGlobal, "order k <= 3 vs D3", k, c, t, s, kder(k), g, Rk(k), Ek(k));
            rep.add(kAtKnotGlobal, "order k vs DN", k, c, t, s, kder(k), gn, Rk(k), Ek(k));
          }
          if (interior && k > c.p - q.mult) {
            // 1e-6: far above either library's error, far below the jump of a discontinuous
            // derivative.
            auto near = [&](const Reference& r) {
              Vec3 x{};
              for (size_t d = 0; d < 3; ++d) x[d] = static_cast<double>(r.d[static_cast<size_t>(k)][d]);
              return norm3(g, x) <= 1e-6 * static_cast<double>(r.yardstick[static_cast<size_t>(k)]);
            };
            ++info.side[kind][near(right) ? 0 : near(left) ? 1 : 2];
          }
        }
      }
      rep.cur = nullptr;
    }
  } catch (const Standard_Failure& e) {
    rep.cur = nullptr;
    rep.fail(c, std::string("OCCT exception ") + e.DynamicType()->Name() + ": " + (e.GetMessageString() ? e.GetMessageString() : ""), a);
  }
  kw_nurbs_curve_free(kc);
}

void dump_curve(const Curve& c) {
  std::printf("// curve %d: degree %d, %dD, %s, %s, %d control points, domain [%.17g, %.17g]\n", c.index, c.p, c.dim,
              c.rational ? "rational" : "polynomial", c.clamped ? "clamped" : "unclamped", c.n(), c.start(), c.end());
  auto arr = [](const char* name, const std::vector<double>& v) {
    std::printf("static const double %s[%zu] = {", name, v.size());
    for (size_t i = 0; i < v.size(); ++i) std::printf("%s%.17g", i ? ", " : "", v[i]);
    std::printf("};\n");
  };
  arr("knots", c.knots);
  arr("points", c.points);
  if (c.rational) arr("weights", c.weights);
  std::printf("// OCCT distinct knots / multiplicities:\n");
  arr("distinct", c.distinct);
  std::printf("static const int mults[%zu] = {", c.mults.size());
  for (size_t i = 0; i < c.mults.size(); ++i) std::printf("%s%d", i ? ", " : "", c.mults[i]);
  std::printf("};\n");
}

}  // namespace

int main(int argc, char** argv) {
  int curves = 1440;
  uint64_t seed = 20240531ULL;
  int dump = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--strict-occt") {
      g_strict_occt = true;
    } else if (arg == "--dump" && i + 1 < argc) {
      dump = std::atoi(argv[++i]);
    } else if (arg == "--curves" && i + 1 < argc) {
      curves = std::atoi(argv[++i]);
    } else if (arg == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      std::printf("usage: %s [--curves N] [--seed S] [--strict-occt] [--dump CURVE]\n", argv[0]);
      return 2;
    }
  }
  if (kw_abi_version() != KW_ABI_VERSION) {
    std::printf("ABI mismatch: header %d, library %u\n", KW_ABI_VERSION, kw_abi_version());
    return 1;
  }
  std::mt19937_64 rng(seed);
  if (dump >= 0) {
    for (int i = 0; i <= dump; ++i) {
      const Curve c = make_curve(rng, i);
      if (i == dump) dump_curve(c);
    }
    return 0;
  }
  std::printf("knotwork %s vs Open CASCADE %s: %d random curves, seed %llu%s\n", kw_version_string(), OCC_VERSION_COMPLETE, curves,
              static_cast<unsigned long long>(seed), g_strict_occt ? ", --strict-occt" : "");
  Report rep;
  Info info;
  long counts[2][2][2] = {};  // [3D][rational][clamped]
  for (int i = 0; i < curves; ++i) {
    const Curve c = make_curve(rng, i);
    ++counts[c.dim == 3][c.rational][c.clamped];
    check_curve(c, rep, info);
  }
  std::printf("curves: 2D polynomial %ld clamped + %ld unclamped, 2D rational %ld + %ld, 3D polynomial %ld + %ld, 3D rational %ld + %ld;"
              " degrees 1..%d\n",
              counts[0][0][1], counts[0][0][0], counts[0][1][1], counts[0][1][0], counts[1][0][1], counts[1][0][0], counts[1][1][1],
              counts[1][1][0], kMaxDegree);
  std::printf("parameters: %ld random, %ld exactly at distinct knots in the domain (ends included), %ld one ulp from such a knot\n",
              info.params[0], info.params[1], info.params[2]);
  std::printf("\nMetrics: points |a-b| / control-polygon size; derivative k |a-b| / E_k (the derivative evaluated with\n"
              "absolute values: the rounding-error scale, >= |C^(k)|). kw = knotwork, occt = Open CASCADE, ref = long-double\n"
              "reference. 'OCCT-attributed': kw-occt above tolerance with knotwork within tolerance of ref and OCCT >= 100x\n"
              "further from it. 'max |kw-occt|' is absolute.\n\n");
  std::printf("| comparison | n | kw-occt poly | kw-occt rat | kw-ref | occt-ref poly | occt-ref rat | max abs kw-occt | OCCT-attributed | tol |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int w = 0; w < 4; ++w)
  for (const std::string& name : rep.order) {
    const Stat& s = rep.stats[name];
    if (s.where != w) continue;
    std::printf("| %s | %ld | %.2e | %.2e | %.2e | %.2e | %.2e | %.2e | %ld | %.0e |\n", name.c_str(), s.count, s.kw_occt[0], s.kw_occt[1],
                s.kw_ref, s.occt_ref[0], s.occt_ref[1], s.max_abs, s.occt_attributed, s.tol);
  }
  std::printf("\nWorst knotwork-vs-OCCT cases:\n");
  const char* fam[] = {"points", "orders 1..3", "orders >= 4"};
  for (int w = 0; w < 4; ++w)
    for (int f = 0; f < 3; ++f) {
      const std::string title = std::string(kWhereName[w]) + ", " + fam[f];
      print_sample(title.c_str(), rep.worst[w][f]);
    }
  std::printf("\nknotwork's largest error against the long-double reference (err = kw-ref):\n");
  print_sample("worst", rep.worst_kw_ref);
  std::printf("\nReference check: OCCT vs the long-double reference on polynomial curves at random parameters: points %.2e, "
              "derivatives %.2e\n",
              rep.occt_ref_poly_random[0], rep.occt_ref_poly_random[1]);
  std::printf("Side taken by OCCT's global D1..D3/DN at interior knots, for the orders that jump there (not required;\n"
              "knotwork: the piece the parameter lies in, the right-hand one exactly at the knot):\n");
  const char* kinds[] = {"exactly at the knot", "1 ulp below the knot", "1 ulp above the knot"};
  for (int k = 0; k < 3; ++k)
    std::printf("  %-22s right piece %6ld, left piece %6ld, neither %6ld\n", kinds[k], info.side[k][0], info.side[k][1], info.side[k][2]);
  std::printf("evaluate_many vs evaluate: %ld of %ld points not bit-identical\n", info.many_bit_diff, info.many_total);
  if (rep.occt_attributed) {
    std::printf("\n%ld comparisons exceeded the tolerance because OCCT is less accurate than knotwork (see above); the largest\n"
                "OCCT error (err = occt-ref); reproduce with --dump %d:\n",
                rep.occt_attributed, rep.worst_attributed.curve);
    print_sample("worst OCCT", rep.worst_attributed);
    if (rep.gross) {
      std::printf("  %ld of them are gross OCCT errors (occt-ref > 1e-3: a wrong polynomial piece, not rounding),\n"
                  "  %ld of those exactly at a domain end of an unclamped curve; by comparison:\n",
                  rep.gross, rep.gross_at_end_unclamped);
      for (const auto& [row, n] : rep.gross_by_row) std::printf("    %6ld  %s\n", n, row.c_str());
      std::printf("  first ones:\n");
      for (const Sample& g : rep.gross_samples) print_sample("gross", g);
    }
    std::printf("  The other %ld are rounding: OCCT's error read as a parameter error is <= 4 ulps of t in %ld of them\n"
                "  (first order; largest equivalent shift %.3g ulps), so it is mostly not a parameter effect.\n",
                rep.occt_attributed - rep.gross, rep.shift_le4, rep.max_shift_ulps);
  }
  if (rep.violations) {
    std::printf("\nWorst violation of each failing comparison:\n");
    for (const std::string& name : rep.order)
      if (rep.stats[name].violations) {
        char title[64];
        std::snprintf(title, sizeof title, "%ld violations", rep.stats[name].violations);
        print_sample(title, rep.stats[name].worst_violation);
      }
  }
  if (rep.violations || rep.failures) {
    std::printf("\nFAILED: %ld tolerance violations, %ld other failures\n", rep.violations, rep.failures);
    return 1;
  }
  std::printf("\nPASSED\n");
  return 0;
}
