// Cross-check of kw_interpolate against Open CASCADE 7.6 (GeomAPI_Interpolate in 3D,
// Geom2dAPI_Interpolate in 2D) and against an independent collocation solve.
//
// Random point sets (fixed seed; 4..40 points; 2D and 3D alternately): a random walk with steps
// of length 10^[-2, 2] * [0.3, 1] in random directions, centred anywhere within that scale of the
// origin, rejected when two non-consecutive points come closer than 0.2 * scale (so the points
// are well separated and the interpolants well conditioned). For every set and every parameter
// choice (KW_PARAM_UNIFORM, KW_PARAM_CHORD_LENGTH, KW_PARAM_CENTRIPETAL) the test computes the
// parameters exactly as include/knotwork.h documents them (uniform k / (n - 1); chord length:
// cumulative distances / total; centripetal: cumulative square roots of the distances / total)
// and
//
//  - builds kw_interpolate(degree 3, param, KW_KNOTS_AVERAGE and KW_KNOTS_UNIFORM);
//  - builds GeomAPI_Interpolate / Geom2dAPI_Interpolate with the same parameters (OCCT always
//    produces a cubic whose knots are the parameters, so the two curves differ: compared as
//    geometry only);
//  - required: both knotwork curves and OCCT's curve pass through every point at its parameter,
//    |C(t_k) - Q_k| / size <= 1e-12 (size = bounding-box diagonal of the points); knotwork's
//    domain is [0, 1];
//  - required: the knots knotwork reports for KW_KNOTS_AVERAGE are the averages of the test's
//    parameters (u_{j+p} = (t_j + ... + t_{j+p-1}) / p, j = 1..n-p-1), within 1e-14;
//  - required: knotwork's control points of the degree-3 KW_KNOTS_AVERAGE interpolant equal
//    those of an independent reference, within 1e-12 * size: the n x n collocation system
//    N_j(t_k) P_j = Q_k, the basis from a literal Cox-de Boor recursion in long double on the
//    knots knotwork reports (kw_nurbs_curve_knots), solved by dense Gaussian elimination with
//    partial pivoting in long double. The same for KW_KNOTS_UNIFORM is reported (info); its knots
//    are required to be j / (n - p).
//  - KW_KNOTS_UNIFORM with chord-length or centripetal parameters is ill-posed (the uniform knots
//    can violate the Schoenberg-Whitney conditions or nearly so): knotwork's refusals are counted
//    and its point residuals reported, not required.
//  - info: the largest distance / size between knotwork's and OCCT's curve at 200 parameters.
//
// Prints a markdown table of maxima; exits 1 on any violation or failure.
// Usage: test_occt_interpolate [sets] [seed]   (defaults 240, 20240607)

#include "occt_common.hpp"

#include <Geom2dAPI_Interpolate.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TColgp_HArray1OfPnt2d.hxx>

#include <cstdlib>
#include <exception>

using kwo::Rng;
using kwo::PointSet;
using kwo::Vec3;
using kwo::parameters;

namespace {

// ---------------------------------------------------------------------------------------------
// Table of maxima

struct Row {
  std::string op, what;
  double tol;
  bool required;
  long cases = 0, violations = 0;
  double max = 0;
};

struct Table {
  std::vector<Row> rows;
  long violations = 0, failures = 0;
  int printed = 0;

  Row& row(const std::string& op, const std::string& what, double tol, bool required) {
    for (Row& r : rows)
      if (r.op == op && r.what == what) return r;
    rows.push_back(Row{op, what, tol, required});
    return rows.back();
  }
  void add(const std::string& op, const std::string& what, double tol, bool required, double err, const std::string& ctx) {
    Row& r = row(op, what, tol, required);
    ++r.cases;
    if (std::isnan(err) || std::isnan(r.max) || err > r.max) r.max = err;
    if (!(err <= tol)) {
      ++r.violations;
      if (required) {
        ++violations;
        if (printed++ < 25) std::printf("VIOLATION %s / %s: %.3e > %.1e\n    %s\n", op.c_str(), what.c_str(), err, tol, ctx.c_str());
      }
    }
  }
  void fail(const std::string& what, const std::string& ctx) {
    ++failures;
    if (printed++ < 25) std::printf("FAIL %s\n    %s\n", what.c_str(), ctx.c_str());
  }
  void print() const {
    std::printf("| case | comparison | cases | max | tol | violations |\n|---|---|---:|---:|---:|---:|\n");
    for (const Row& r : rows) {
      char tol[32];
      std::snprintf(tol, sizeof tol, "%.0e%s", r.tol, r.required ? "" : " (info)");
      std::printf("| %s | %s | %ld | %.2e | %s | %ld%s |\n", r.op.c_str(), r.what.c_str(), r.cases, r.max, tol, r.violations,
                  r.required || r.violations == 0 ? "" : " (not required)");
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Point sets and parameters

PointSet random_points(Rng& rng, int n, int dim) {
  std::normal_distribution<double> g(0.0, 1.0);
  for (;;) {
    const double scale = rng.pow10(-2.0, 2.0);
    PointSet s;
    s.dim = dim;
    Vec3 q{}, centre{};
    for (int d = 0; d < dim; ++d) q[static_cast<size_t>(d)] = centre[static_cast<size_t>(d)] = scale * rng.real(-1.0, 1.0);
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) {
      if (i > 0) {
        Vec3 v{};
        double len = 0;
        do {
          len = 0;
          for (int d = 0; d < dim; ++d) {
            v[static_cast<size_t>(d)] = g(rng.engine());
            len += v[static_cast<size_t>(d)] * v[static_cast<size_t>(d)];
          }
          len = std::sqrt(len);
        } while (len < 1e-3);
        const double step = scale * rng.real(0.3, 1.0);
        for (int d = 0; d < dim; ++d) q[static_cast<size_t>(d)] += step * v[static_cast<size_t>(d)] / len;
      }
      for (int j = 0; j + 1 < i; ++j)
        if (kwo::distance(s.point(j), q) < 0.2 * scale) ok = false;
      for (int d = 0; d < dim; ++d) s.flat.push_back(q[static_cast<size_t>(d)]);
    }
    if (ok) return s;
  }
}

const char* param_name(uint32_t p) {
  return p == KW_PARAM_UNIFORM ? "uniform" : p == KW_PARAM_CHORD_LENGTH ? "chord" : "centripetal";
}

// ---------------------------------------------------------------------------------------------
// Independent reference: Cox-de Boor basis and dense Gaussian elimination, both in long double.

using LD = long double;

// All n = knots.size() - p - 1 basis functions N_{j,p}(t) by the literal recursion. The degree-0
// functions are the indicators of [u_j, u_{j+1}); at the domain end t = u_n the last non-empty
// span is used instead (the usual closed right end).
std::vector<LD> basis(const std::vector<LD>& u, int p, LD t) {
  const int m = static_cast<int>(u.size()) - 1;  // last knot index
  const int n = m - p;                            // number of basis functions
  std::vector<LD> N(static_cast<size_t>(m), 0.0L);
  int span = -1;
  if (t >= u[static_cast<size_t>(n)]) {
    for (int j = n - 1; j >= 0; --j)
      if (u[static_cast<size_t>(j)] < u[static_cast<size_t>(j + 1)]) {
        span = j;
        break;
      }
  } else {
    for (int j = 0; j < m; ++j)
      if (u[static_cast<size_t>(j)] <= t && t < u[static_cast<size_t>(j + 1)]) span = j;
  }
  if (span >= 0) N[static_cast<size_t>(span)] = 1.0L;
  for (int k = 1; k <= p; ++k) {
    for (int j = 0; j + k < m; ++j) {
      const size_t J = static_cast<size_t>(j), K = static_cast<size_t>(k);
      LD a = 0, b = 0;
      const LD d1 = u[J + K] - u[J], d2 = u[J + K + 1] - u[J + 1];
      if (d1 != 0) a = (t - u[J]) / d1 * N[J];
      if (d2 != 0) b = (u[J + K + 1] - t) / d2 * N[J + 1];
      N[J] = a + b;
    }
  }
  N.resize(static_cast<size_t>(n));
  return N;
}

// Solves A X = B (A n x n, B n x dim) by Gaussian elimination with partial pivoting. Returns
// false on a zero pivot.
bool solve(std::vector<std::vector<LD>> A, std::vector<std::vector<LD>> B, std::vector<std::vector<LD>>& X) {
  const size_t n = A.size();
  for (size_t c = 0; c < n; ++c) {
    size_t piv = c;
    for (size_t r = c + 1; r < n; ++r)
      if (std::fabs(A[r][c]) > std::fabs(A[piv][c])) piv = r;
    if (A[piv][c] == 0) return false;
    std::swap(A[c], A[piv]);
    std::swap(B[c], B[piv]);
    for (size_t r = c + 1; r < n; ++r) {
      const LD f = A[r][c] / A[c][c];
      if (f == 0) continue;
      for (size_t k = c; k < n; ++k) A[r][k] -= f * A[c][k];
      for (size_t k = 0; k < B[r].size(); ++k) B[r][k] -= f * B[c][k];
    }
  }
  X.assign(n, std::vector<LD>(B[0].size(), 0.0L));
  for (size_t i = n; i-- > 0;) {
    for (size_t k = 0; k < B[i].size(); ++k) {
      LD s = B[i][k];
      for (size_t j = i + 1; j < n; ++j) s -= A[i][j] * X[j][k];
      X[i][k] = s / A[i][i];
    }
  }
  return true;
}

// Largest |P_kw_j - P_ref_j| / size; NaN when the reference system is singular.
double reference_pole_error(const PointSet& s, const std::vector<double>& t, const kwo::Spline& kw, double size) {
  const int n = s.count(), dim = s.dim;
  if (kw.count() != n) return INFINITY;
  std::vector<LD> u(kw.knots.begin(), kw.knots.end());
  std::vector<std::vector<LD>> A(static_cast<size_t>(n)), B(static_cast<size_t>(n)), X;
  for (int k = 0; k < n; ++k) {
    A[static_cast<size_t>(k)] = basis(u, kw.degree, static_cast<LD>(t[static_cast<size_t>(k)]));
    for (int d = 0; d < dim; ++d) B[static_cast<size_t>(k)].push_back(static_cast<LD>(s.flat[static_cast<size_t>(k * dim + d)]));
  }
  if (!solve(A, B, X)) return NAN;
  double e = 0;
  for (int j = 0; j < n; ++j) {
    LD d2 = 0;
    for (int d = 0; d < dim; ++d) {
      const LD diff = static_cast<LD>(kw.points[static_cast<size_t>(j * dim + d)]) - X[static_cast<size_t>(j)][static_cast<size_t>(d)];
      d2 += diff * diff;
    }
    e = std::max(e, static_cast<double>(std::sqrt(d2)));
  }
  return e / size;
}

// ---------------------------------------------------------------------------------------------
// OCCT

// May throw Standard_Failure; returns an empty Occt when IsDone() is false.
kwo::Occt occt_interpolate(const PointSet& s, const std::vector<double>& t) {
  const int n = s.count();
  Handle(TColStd_HArray1OfReal) T = new TColStd_HArray1OfReal(1, n);
  for (int k = 1; k <= n; ++k) T->SetValue(k, t[static_cast<size_t>(k - 1)]);
  const double tol = 1e-9 * s.size();  // coincidence test only; points are well separated
  if (s.dim == 2) {
    Handle(TColgp_HArray1OfPnt2d) P = new TColgp_HArray1OfPnt2d(1, n);
    for (int k = 1; k <= n; ++k) P->SetValue(k, gp_Pnt2d(s.point(k - 1)[0], s.point(k - 1)[1]));
    Geom2dAPI_Interpolate I(P, T, Standard_False, tol);
    I.Perform();
    if (!I.IsDone()) return kwo::Occt();
    return kwo::Occt(I.Curve());
  }
  Handle(TColgp_HArray1OfPnt) P = new TColgp_HArray1OfPnt(1, n);
  for (int k = 1; k <= n; ++k) {
    const Vec3 q = s.point(k - 1);
    P->SetValue(k, gp_Pnt(q[0], q[1], q[2]));
  }
  GeomAPI_Interpolate I(P, T, Standard_False, tol);
  I.Perform();
  if (!I.IsDone()) return kwo::Occt();
  return kwo::Occt(I.Curve());
}

bool occt_empty(const kwo::Occt& o) { return o.curve3d().IsNull() && o.curve2d().IsNull(); }

// Largest |C(t_k) - Q_k| / size.
double through_error(const std::vector<Vec3>& at, const PointSet& s, double size) {
  double e = 0;
  for (int k = 0; k < s.count(); ++k) e = std::max(e, kwo::distance(at[static_cast<size_t>(k)], s.point(k)));
  return e / size;
}

}  // namespace

int main(int argc, char** argv) {
  long sets = 240;
  uint64_t seed = 20240607;
  if (!kwo::parse_sets_seed(argc, argv, sets, seed)) return 2;
  Rng rng(seed);
  Table table;
  const double tol = 1e-12;
  const int p = 3;
  std::vector<double> dense(200);
  for (int i = 0; i < 200; ++i) dense[static_cast<size_t>(i)] = static_cast<double>(i) / 199.0;
  long occt_degrees_not_3 = 0, uniform_knots_rejected = 0;

  for (long c = 0; c < sets; ++c) {
    const int dim = (c % 2 == 0) ? 3 : 2;
    const int n = rng.integer(4, 40);
    const PointSet s = random_points(rng, n, dim);
    const double size = s.size();
    for (uint32_t param : {KW_PARAM_UNIFORM, KW_PARAM_CHORD_LENGTH, KW_PARAM_CENTRIPETAL}) {
      const std::vector<double> t = parameters(s, param);
      char ctx[200];
      std::snprintf(ctx, sizeof ctx, "set %ld (seed %llu): %dD n=%d size %.3e params %s", c, static_cast<unsigned long long>(seed), dim, n,
                    size, param_name(param));
      const std::string op = std::string(param_name(param)) + " " + std::to_string(dim) + "D";

      // OCCT
      kwo::Occt occ;
      bool threw = false;
      try {
        occ = occt_interpolate(s, t);
      } catch (const Standard_Failure& e) {
        threw = true;
        table.fail("OCCT interpolate threw", std::string(ctx) + ": " + kwo::occt_what(e));
      }
      if (occt_empty(occ) && !threw) table.fail("OCCT interpolate not done", ctx);
      if (!occt_empty(occ)) {
        table.add(op, "OCCT C(t_k) = Q_k", tol, true, through_error(occ.values(t), s, size), ctx);
        if (occ.read().degree != 3) ++occt_degrees_not_3;
      }

      for (uint32_t knots : {KW_KNOTS_AVERAGE, KW_KNOTS_UNIFORM}) {
        const std::string kn = knots == KW_KNOTS_AVERAGE ? "avg" : "uniform";
        const std::string cctx = std::string(ctx) + " knots " + kn;
        kw_nurbs_curve* raw = nullptr;
        const kw_status st = kw_interpolate(s.flat.data(), static_cast<size_t>(n), static_cast<size_t>(dim), p, param, knots, &raw);
        // Uniform knots with non-uniform parameters may violate the Schoenberg-Whitney conditions
        // (knotwork then refuses with KW_STATUS_ILL_CONDITIONED) or nearly so (the collocation
        // system is then arbitrarily ill-conditioned): reported, not required.
        const bool ill_posed = knots == KW_KNOTS_UNIFORM && param != KW_PARAM_UNIFORM;
        if (st != KW_STATUS_OK) {
          if (ill_posed && st == KW_STATUS_ILL_CONDITIONED)
            ++uniform_knots_rejected;
          else
            table.fail("kw_interpolate", cctx + ": " + kwo::kw_error(st));
          continue;
        }
        const kwo::KwCurve kw(raw);
        try {
          const kwo::Spline ks = kwo::kw_read(kw.get());
          double a = NAN, b = NAN;
          kwo::kw_check(kw_nurbs_curve_domain(kw.get(), &a, &b), "kw_nurbs_curve_domain");
          table.add(op, "kw(" + kn + ") domain = [0, 1]", 0.0, true, (a == 0.0 && b == 1.0 && ks.degree == p && ks.count() == n) ? 0.0 : 1.0,
                    cctx);
          table.add(op, "kw(" + kn + ") C(t_k) = Q_k", tol, !ill_posed, through_error(kwo::kw_points(kw.get(), t), s, size), cctx);
          if (knots == KW_KNOTS_UNIFORM && ks.count() == n) {
            double ke = 0;
            for (int j = 1; j <= n - p - 1; ++j)
              ke = std::max(ke, std::fabs(ks.knots[static_cast<size_t>(j + p)] - static_cast<double>(j) / static_cast<double>(n - p)));
            table.add(op, "kw(uniform) knots = j/(n-p)", 1e-15, true, ke, cctx);
          }
          if (knots == KW_KNOTS_AVERAGE && ks.count() == n) {
            double ke = 0;
            for (int j = 1; j <= n - p - 1; ++j) {
              double avg = 0;
              for (int i = j; i < j + p; ++i) avg += t[static_cast<size_t>(i)];
              avg /= p;
              ke = std::max(ke, std::fabs(ks.knots[static_cast<size_t>(j + p)] - avg));
            }
            table.add(op, "kw(avg) knots = averages", 1e-14, true, ke, cctx);
          }
          table.add(op, "kw(" + kn + ") poles vs LD collocation", tol, knots == KW_KNOTS_AVERAGE, reference_pole_error(s, t, ks, size), cctx);
          if (!occt_empty(occ))
            table.add(op, "kw(" + kn + ") vs OCCT curve distance", INFINITY, false,
                      kwo::max_distance(kwo::kw_points(kw.get(), dense), occ.values(dense)) / size, cctx);
        } catch (const std::exception& e) {
          table.fail("knotwork query", cctx + ": " + e.what());
        }
      }
    }
  }

  std::printf("\n%ld point sets (seed %llu), degree 3, errors relative to the bounding-box diagonal of the points\n\n", sets,
              static_cast<unsigned long long>(seed));
  table.print();
  std::printf("\nOCCT curves of degree other than 3: %ld\n", occt_degrees_not_3);
  std::printf("kw_interpolate(KW_KNOTS_UNIFORM, chord/centripetal) refused (Schoenberg-Whitney): %ld of %ld\n", uniform_knots_rejected,
              2 * sets);
  std::printf("violations: %ld, failures: %ld\n", table.violations, table.failures);
  return (table.violations || table.failures) ? 1 : 0;
}
