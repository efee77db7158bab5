// Cross-check of kw_approximate (least-squares B-spline fitting) against Open CASCADE 7.6
// (GeomAPI_PointsToBSpline in 3D, Geom2dAPI_PointsToBSpline in 2D, given the same parameters)
// and against an independent least-squares solve.
//
// Point sets (fixed seed; 20..90 points; 2D and 3D alternately): a random smooth curve (a sum
// of three sinusoids per coordinate with random amplitudes, frequencies 0.5..4 and phases, at
// random scale and offset) sampled at sorted random times, plus Gaussian noise of relative
// size 10^[-4, -2]. Parameters: centripetal or chord length as include/knotwork.h documents
// them (cumulative (square roots of) distances / total), computed here and given to OCCT.
//
//  - OCCT: the constructor taking the parameter array, DegMin = DegMax = 3, GeomAbs_C2,
//    Tol3D = 10^[-3, -1.5] * size (size = bounding-box diagonal of the points).
//  - knotwork: kw_approximate(degree 3, the same parameterization, control_count = OCCT's
//    number of poles, clamped to 4..n).
//  - required: knotwork's reported max error equals the largest distance |C(t_k) - Q_k|
//    recomputed here (1e-14 * size); the curve interpolates the end points (1e-14 * size).
//  - required: knotwork's control points equal those of an independent least-squares fit on
//    the knots knotwork reports: end points fixed, interior control points from the normal
//    equations built from a literal Cox-de Boor recursion in long double and solved by dense
//    Gaussian elimination with partial pivoting in long double (1e-9 * size). So knotwork's
//    curve is the least-squares optimum for its knots.
//  - OCCT's knots differ from knotwork's (it places them itself while meeting Tol3D), so
//    "ours <= OCCT" cannot be asserted for a single fit: a different spline space can fit
//    better. Asserted instead, where OCCT's curve is a clamped cubic on [0, 1] through both
//    end points: the independent least-squares fit on OCCT's own knots has an RMS residual no
//    larger than OCCT's (1e-9 relative) — the optimum of that space bounds OCCT from below.
//    Reported (info): the distribution of RMS(knotwork) / RMS(OCCT) and of max / max at equal
//    control-point counts below the point count, and how often knotwork's residual is within 1%
//    of OCCT's or below.
//  - Universal parameters: OCCT has no counterpart (not compared).
//
// Prints a markdown table; exits 1 on any violation or failure.
// Usage: test_occt_approximate [sets] [seed]   (defaults 240, 20241214)

#include "occt_common.hpp"

#include <Geom2dAPI_PointsToBSpline.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <Geom_BSplineCurve.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array1OfPnt2d.hxx>

#include <algorithm>
#include <cstdlib>
#include <exception>

using kwo::Rng;
using kwo::Vec3;

namespace {

using Data = kwo::PointSet;

Data noisy_samples(Rng& rng, int n, int dim) {
  std::normal_distribution<double> g(0.0, 1.0);
  const double scale = rng.pow10(-2.0, 2.0), noise = rng.pow10(-4.0, -2.0);
  double amp[3][3], freq[3][3], phase[3][3], off[3];
  for (int d = 0; d < 3; ++d) {
    off[d] = scale * rng.real(-1, 1);
    for (int j = 0; j < 3; ++j) {
      amp[d][j] = scale * rng.real(0.2, 1.0) / (1 + j);
      freq[d][j] = rng.real(0.5, 4.0);
      phase[d][j] = rng.real(0, 6.3);
    }
  }
  std::vector<double> ts(static_cast<size_t>(n));
  for (double& x : ts) x = rng.real(0, 1);
  std::sort(ts.begin(), ts.end());
  Data s;
  s.dim = dim;
  for (double x : ts)
    for (int d = 0; d < dim; ++d) {
      double v = off[d];
      for (int j = 0; j < 3; ++j) v += amp[d][j] * std::sin(freq[d][j] * 6.2831853 * x + phase[d][j]);
      s.flat.push_back(v + noise * scale * g(rng.engine()));
    }
  return s;
}

// All basis functions N_{j,p}(t), j = 0..n-1, by the literal recursion (0/0 = 0), closed at
// the domain end.
std::vector<long double> basis(const std::vector<double>& u, int p, long double t) {
  const int m = static_cast<int>(u.size()) - 1;
  std::vector<long double> N(static_cast<size_t>(m), 0.0L);
  const long double end = u[static_cast<size_t>(m)];
  for (int j = 0; j < m; ++j) {
    const long double a = u[static_cast<size_t>(j)], b = u[static_cast<size_t>(j + 1)];
    if ((a <= t && t < b) || (t == end && b == end && a < b)) N[static_cast<size_t>(j)] = 1.0L;
  }
  for (int q = 1; q <= p; ++q)
    for (int j = 0; j + q < m; ++j) {
      const long double uj = u[static_cast<size_t>(j)], ujq = u[static_cast<size_t>(j + q)];
      const long double uj1 = u[static_cast<size_t>(j + 1)], ujq1 = u[static_cast<size_t>(j + q + 1)];
      long double v = 0;
      if (ujq > uj) v += (t - uj) / (ujq - uj) * N[static_cast<size_t>(j)];
      if (ujq1 > uj1) v += (ujq1 - t) / (ujq1 - uj1) * N[static_cast<size_t>(j + 1)];
      N[static_cast<size_t>(j)] = v;
    }
  N.resize(static_cast<size_t>(m - p));
  return N;
}

// Least squares with fixed end control points on the clamped knots u (degree p), dense normal
// equations in long double, Gaussian elimination with partial pivoting. Returns the control
// points (n * dim), empty if singular.
std::vector<double> reference_fit(const Data& s, const std::vector<double>& t, const std::vector<double>& u, int p) {
  const int n = static_cast<int>(u.size()) - p - 1, m = s.count(), dim = s.dim, k = n - 2;
  std::vector<double> P(static_cast<size_t>(n * dim), 0.0);
  for (int d = 0; d < dim; ++d) {
    P[static_cast<size_t>(d)] = s.flat[static_cast<size_t>(d)];
    P[static_cast<size_t>((n - 1) * dim + d)] = s.flat[static_cast<size_t>((m - 1) * dim + d)];
  }
  if (k <= 0) return P;
  std::vector<long double> A(static_cast<size_t>(k * k), 0.0L), B(static_cast<size_t>(k * dim), 0.0L);
  for (int r = 1; r < m - 1; ++r) {
    const auto N = basis(u, p, t[static_cast<size_t>(r)]);
    long double R[3];
    for (int d = 0; d < dim; ++d)
      R[d] = s.flat[static_cast<size_t>(r * dim + d)] - N[0] * P[static_cast<size_t>(d)] -
             N[static_cast<size_t>(n - 1)] * P[static_cast<size_t>((n - 1) * dim + d)];
    for (int i = 1; i < n - 1; ++i) {
      const long double ni = N[static_cast<size_t>(i)];
      if (ni == 0) continue;
      for (int j = 1; j < n - 1; ++j) A[static_cast<size_t>((i - 1) * k + j - 1)] += ni * N[static_cast<size_t>(j)];
      for (int d = 0; d < dim; ++d) B[static_cast<size_t>((i - 1) * dim + d)] += ni * R[d];
    }
  }
  for (int c = 0; c < k; ++c) {
    int piv = c;
    for (int r = c + 1; r < k; ++r)
      if (std::fabs(A[static_cast<size_t>(r * k + c)]) > std::fabs(A[static_cast<size_t>(piv * k + c)])) piv = r;
    if (A[static_cast<size_t>(piv * k + c)] == 0) return {};
    for (int j = 0; j < k; ++j) std::swap(A[static_cast<size_t>(c * k + j)], A[static_cast<size_t>(piv * k + j)]);
    for (int d = 0; d < dim; ++d) std::swap(B[static_cast<size_t>(c * dim + d)], B[static_cast<size_t>(piv * dim + d)]);
    for (int r = c + 1; r < k; ++r) {
      const long double f = A[static_cast<size_t>(r * k + c)] / A[static_cast<size_t>(c * k + c)];
      if (f == 0) continue;
      for (int j = c; j < k; ++j) A[static_cast<size_t>(r * k + j)] -= f * A[static_cast<size_t>(c * k + j)];
      for (int d = 0; d < dim; ++d) B[static_cast<size_t>(r * dim + d)] -= f * B[static_cast<size_t>(c * dim + d)];
    }
  }
  for (int r = k - 1; r >= 0; --r)
    for (int d = 0; d < dim; ++d) {
      long double v = B[static_cast<size_t>(r * dim + d)];
      for (int j = r + 1; j < k; ++j) v -= A[static_cast<size_t>(r * k + j)] * B[static_cast<size_t>(j * dim + d)];
      B[static_cast<size_t>(r * dim + d)] = v / A[static_cast<size_t>(r * k + r)];
    }
  for (int i = 0; i < k; ++i)
    for (int d = 0; d < dim; ++d) P[static_cast<size_t>((i + 1) * dim + d)] = static_cast<double>(B[static_cast<size_t>(i * dim + d)]);
  return P;
}

// Max and RMS of |C(t_k) - Q_k| for curve points `at`.
std::pair<double, double> residuals(const Data& s, const std::vector<Vec3>& at) {
  double mx = 0, sum = 0;
  for (int k = 0; k < s.count(); ++k) {
    const double d = kwo::distance(at[static_cast<size_t>(k)], s.point(k));
    mx = std::max(mx, d);
    sum += d * d;
  }
  return {mx, std::sqrt(sum / s.count())};
}

// Residuals of the B-spline (u, P) of degree p at t, by the reference basis.
std::pair<double, double> spline_residuals(const Data& s, const std::vector<double>& t, const std::vector<double>& u, int p,
                                           const std::vector<double>& P) {
  std::vector<Vec3> at;
  const int n = static_cast<int>(u.size()) - p - 1;
  for (double x : t) {
    const auto N = basis(u, p, x);
    Vec3 v{};
    for (int j = 0; j < n; ++j)
      for (int d = 0; d < s.dim; ++d)
        v[static_cast<size_t>(d)] += static_cast<double>(N[static_cast<size_t>(j)] * P[static_cast<size_t>(j * s.dim + d)]);
    at.push_back(v);
  }
  return residuals(s, at);
}

struct OcctFit {
  int degree = 0, poles = 0;
  std::vector<double> knots;  // flat
  double first = 0, last = 0;
  std::vector<Vec3> at;       // at the parameters
  Vec3 start{}, end{};
};

template <class Curve>
void read_occt(const Curve& c, const std::vector<double>& t, OcctFit& f, int dim) {
  f.degree = c->Degree();
  f.poles = c->NbPoles();
  const int nk = c->NbKnots();
  for (int i = 1; i <= nk; ++i)
    for (int m = 0; m < c->Multiplicity(i); ++m) f.knots.push_back(c->Knot(i));
  f.first = c->FirstParameter();
  f.last = c->LastParameter();
  auto val = [&](double x) {
    const auto p = c->Value(x);
    return dim == 3 ? Vec3{p.Coord(1), p.Coord(2), p.Coord(dim)} : Vec3{p.Coord(1), p.Coord(2), 0.0};
  };
  for (double x : t) f.at.push_back(val(x));
  f.start = val(f.first);
  f.end = val(f.last);
}

bool fit_occt(const Data& s, const std::vector<double>& t, double tol, OcctFit& f) {
  const int n = s.count();
  TColStd_Array1OfReal par(1, n);
  for (int k = 0; k < n; ++k) par.SetValue(k + 1, t[static_cast<size_t>(k)]);
  if (s.dim == 3) {
    TColgp_Array1OfPnt pts(1, n);
    for (int k = 0; k < n; ++k) {
      const Vec3 q = s.point(k);
      pts.SetValue(k + 1, gp_Pnt(q[0], q[1], q[2]));
    }
    GeomAPI_PointsToBSpline api(pts, par, 3, 3, GeomAbs_C2, tol);
    if (!api.IsDone()) return false;
    read_occt(api.Curve(), t, f, 3);
  } else {
    TColgp_Array1OfPnt2d pts(1, n);
    for (int k = 0; k < n; ++k) {
      const Vec3 q = s.point(k);
      pts.SetValue(k + 1, gp_Pnt2d(q[0], q[1]));
    }
    Geom2dAPI_PointsToBSpline api(pts, par, 3, 3, GeomAbs_C2, tol);
    if (!api.IsDone()) return false;
    read_occt(api.Curve(), t, f, 2);
  }
  return true;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

}  // namespace

int main(int argc, char** argv) {
  long sets = 240;
  uint64_t seed = 20241214ULL;
  if (!kwo::parse_sets_seed(argc, argv, sets, seed)) return 2;
  Rng rng(seed);
  kwo::Report report;
  std::vector<double> rms_ratio, max_ratio;
  long occt_failed = 0, occt_not_comparable = 0, within = 0, compared = 0, interpolating = 0;
  for (long set = 0; set < sets; ++set) {
    const int dim = set % 2 == 0 ? 3 : 2;
    const int n = rng.integer(20, 90);
    const Data s = noisy_samples(rng, n, dim);
    const uint32_t param = set % 4 < 2 ? KW_PARAM_CENTRIPETAL : KW_PARAM_CHORD_LENGTH;
    const std::vector<double> t = kwo::parameters(s, param);
    const double size = s.size(), tol = size * rng.pow10(-3.0, -1.5);
    char ctx[160];
    std::snprintf(ctx, sizeof ctx, "set %ld: %dD, %d points, %s, Tol3D %.3e, size %.3e", set, dim, n,
                  param == KW_PARAM_CENTRIPETAL ? "centripetal" : "chord", tol, size);
    const std::string op = dim == 3 ? "3D" : "2D";
    OcctFit occ;
    try {
      if (!fit_occt(s, t, tol, occ)) {
        ++occt_failed;
        continue;
      }
    } catch (const Standard_Failure& e) {
      ++occt_failed;
      continue;
    }
    const int count = std::clamp(occ.poles, 4, n);
    kw_nurbs_curve* raw = nullptr;
    double reported = NAN;
    const kw_status st = kw_approximate(s.flat.data(), static_cast<size_t>(n), static_cast<size_t>(dim), 3, static_cast<size_t>(count), param,
                                        &raw, &reported);
    if (st != KW_STATUS_OK) {
      report.fail("kw_approximate", std::string(ctx) + ": " + kwo::kw_error(st));
      continue;
    }
    kwo::KwCurve kw(raw);
    try {
      const auto ours = residuals(s, kwo::kw_points(kw.get(), t));
      report.add(op, "kw reported max error vs recomputed", 1e-14, true, std::fabs(reported - ours.first) / size, false, ctx);
      const auto ends = kwo::kw_points(kw.get(), {0.0, 1.0});
      report.add(op, "kw end points interpolated", 1e-14, true,
                 std::max(kwo::distance(ends[0], s.point(0)), kwo::distance(ends[1], s.point(n - 1))) / size, false, ctx);
      const kwo::Spline ks = kwo::kw_read(kw.get());
      const std::vector<double> ref = reference_fit(s, t, ks.knots, 3);
      if (ref.empty()) {
        report.fail("reference fit on knotwork's knots singular", ctx);
      } else {
        double pe = 0;
        for (size_t i = 0; i < ref.size(); ++i) pe = std::max(pe, std::fabs(ref[i] - ks.points[i]));
        report.add(op, "kw poles vs LD least squares (kw knots)", 1e-9, true, pe / size, false, ctx);
      }
      const auto theirs = residuals(s, occ.at);
      const bool comparable = occ.degree == 3 && occ.first == 0.0 && occ.last == 1.0 &&
                              kwo::distance(occ.start, s.point(0)) <= 1e-12 * size &&
                              kwo::distance(occ.end, s.point(n - 1)) <= 1e-12 * size &&
                              static_cast<int>(occ.knots.size()) == occ.poles + 4;
      if (comparable) {
        const std::vector<double> oref = reference_fit(s, t, occ.knots, 3);
        if (oref.empty()) {
          report.fail("reference fit on OCCT's knots singular", ctx);
        } else {
          const double opt = spline_residuals(s, t, occ.knots, 3, oref).second;
          report.add(op, "LD optimum on OCCT knots: RMS / OCCT RMS - 1", 1e-9, true, opt / theirs.second - 1.0, false, ctx);
        }
      } else {
        ++occt_not_comparable;
      }
      report.add(op, "OCCT max residual / size", INFINITY, false, theirs.first / size, false, ctx);
      report.add(op, "kw max residual / size", INFINITY, false, ours.first / size, false, ctx);
      if (count == n && count == occ.poles) ++interpolating;
      if (count == occ.poles && count < n && theirs.second > 0) {
        ++compared;
        rms_ratio.push_back(ours.second / theirs.second);
        max_ratio.push_back(ours.first / theirs.first);
        if (ours.second <= 1.01 * theirs.second) ++within;
      }
    } catch (const std::exception& e) {
      report.fail("knotwork query", std::string(ctx) + ": " + e.what());
    }
  }
  std::printf("\n%ld point sets (seed %llu), cubic fits, errors relative to the bounding-box diagonal of the points\n\n", sets, static_cast<unsigned long long>(seed));
  report.print();
  std::printf("\nOCCT failed: %ld; OCCT curves not a clamped cubic on [0, 1] through the end points: %ld\n", occt_failed,
              occt_not_comparable);
  std::printf("OCCT with as many poles as points (knotwork then interpolates): %ld\n", interpolating);
  std::printf("equal counts below the point count: %ld; RMS(kw)/RMS(OCCT) min %.3f, 10%% %.3f, median %.3f, 90%% %.3f, max %.3f\n", compared,
              quantile(rms_ratio, 0), quantile(rms_ratio, 0.1), quantile(rms_ratio, 0.5), quantile(rms_ratio, 0.9), quantile(rms_ratio, 1));
  std::printf("               max(kw)/max(OCCT) min %.3f, 10%% %.3f, median %.3f, 90%% %.3f, max %.3f\n", quantile(max_ratio, 0),
              quantile(max_ratio, 0.1), quantile(max_ratio, 0.5), quantile(max_ratio, 0.9), quantile(max_ratio, 1));
  std::printf("RMS(kw) <= 1.01 RMS(OCCT): %ld of %ld\n", within, compared);
  std::printf("violations: %ld, failures: %ld\n", report.violations(), report.failures());
  return (report.violations() || report.failures() || compared < sets / 4) ? 1 : 0;
}
