// Cross-check of knotwork's differential geometry of 3D NURBS curves against Open CASCADE 7.6:
// arc length, parameter at arc length, curvature and centre of curvature.
//
// Random clamped 3D curves (fixed seed; degrees 2..6, polynomial and rational alternately,
// p + 2 .. p + 15 control points in a box of half-size 10^[-2, 2], weights log-uniform in
// [0.2, 5], non-uniform knots with interior multiplicities 1..p-1 so the curvature is continuous,
// domain length 10^[-1, 1]). For every curve on its domain [a, b] (D = b - a):
//
//  - required: |kw_nurbs_curve_arc_length(a, b, 1e-10) - GCPnts_AbscissaPoint::Length(
//    GeomAdaptor_Curve, a, b, 1e-12)| <= 1e-9 + 1e-12 L (the same for [a, m], m random inside);
//  - s = L / 3, t = kw_nurbs_curve_param_at_length(s, 1e-10):
//      required: |kw arc_length(a, t, 1e-12) - s| <= 2e-10 + 1e-12 L (self-consistency);
//      required: |t - t_occt| / D <= 1e-8, t_occt = GCPnts_AbscissaPoint(1e-12, adaptor, s, a)
//      .Parameter(). A length tolerance of 1e-10 only fixes t to about 1e-10 / |C'(t)|; the speed
//      of these curves is at least ~1/70 of L / D for the default seed (row "L / (D * min
//      speed)"), so 1e-10 in length is at most ~7e-9 D: 1e-8 D is a bound both libraries can
//      meet (observed ~1e-9 D). Also reported (info): |t - t_occt| * |C'(t)|, as a length.
//  - at 20 random parameters at least 1e-6 D away from every knot:
//      required: |kw_nurbs_curve_curvature - GeomLProp_CLProps(h, t, 2, 1e-12).Curvature()|
//      <= 1e-10 * |kappa|  (relative; kappa from OCCT);
//      required (where OCCT defines the curvature and kappa * size > 1e-8, size = control
//      polygon bounding-box diagonal): |kw centre - CentreOfCurvature| <= 1e-9 * radius, and
//      |kw radius - 1 / kappa| <= 1e-10 * radius.
//
// Rows "x - 1e-12 L" start their maximum at 0, so a 0 there means every case was within the
// 1e-12 L allowance. Prints a markdown table of maxima; exits 1 on any violation or failure.
// Usage: test_occt_geometry [curves] [seed]   (defaults 240, 20240611)

#include "occt_common.hpp"

#include <GCPnts_AbscissaPoint.hxx>
#include <GeomAdaptor_Curve.hxx>
#include <GeomLProp_CLProps.hxx>
#include <gp_Vec.hxx>

#include <cstdlib>
#include <exception>

using kwo::Rng;
using kwo::Spline;
using kwo::Vec3;

namespace {

struct Row {
  std::string what;
  double tol;
  bool required;
  long cases = 0, violations = 0;
  double max = 0;
};

struct Table {
  std::vector<Row> rows;
  long violations = 0, failures = 0;
  int printed = 0;

  Row& row(const std::string& what, double tol, bool required) {
    for (Row& r : rows)
      if (r.what == what) return r;
    rows.push_back(Row{what, tol, required});
    return rows.back();
  }
  void add(const std::string& what, double tol, bool required, double err, const std::string& ctx) {
    Row& r = row(what, tol, required);
    ++r.cases;
    if (std::isnan(err) || std::isnan(r.max) || err > r.max) r.max = err;
    if (!(err <= tol)) {
      ++r.violations;
      if (required) {
        ++violations;
        if (printed++ < 25) std::printf("VIOLATION %s: %.3e > %.1e\n    %s\n", what.c_str(), err, tol, ctx.c_str());
      }
    }
  }
  void fail(const std::string& what, const std::string& ctx) {
    ++failures;
    if (printed++ < 25) std::printf("FAIL %s\n    %s\n", what.c_str(), ctx.c_str());
  }
  void print() const {
    std::printf("| comparison | cases | max | tol | violations |\n|---|---:|---:|---:|---:|\n");
    for (const Row& r : rows) {
      char tol[32];
      if (r.required)
        std::snprintf(tol, sizeof tol, "%.0e", r.tol);
      else
        std::snprintf(tol, sizeof tol, "(info)");
      std::printf("| %s | %ld | %.2e | %s | %ld |\n", r.what.c_str(), r.cases, r.max, tol, r.required ? r.violations : 0L);
    }
  }
};

// Clamped 3D spline with interior multiplicities 1..p-1 (C^1 at least, curvature continuous) and
// weights in [0.2, 5] (log-uniform) when rational.
Spline random_curve(Rng& rng, int p, bool rational) {
  for (;;) {
    Spline s;
    s.dim = 3;
    s.degree = p;
    s.rational = rational;
    const int n = p + 1 + rng.integer(1, 14);
    const int total = n + p + 1;
    std::vector<int> mults{p + 1};
    for (int left = total - 2 * (p + 1); left > 0;) {
      const int m = std::min(left, (rng.coin() || p == 2) ? 1 : rng.integer(1, p - 1));
      mults.push_back(m);
      left -= m;
    }
    mults.push_back(p + 1);
    const double length = rng.pow10(-1.0, 1.0);
    std::vector<double> gaps(mults.size() - 1);
    double sum = 0;
    for (double& g : gaps) sum += (g = rng.pow10(-1.5, 0.0));
    double value = length * rng.real(-1.0, 1.0);
    for (size_t i = 0; i < mults.size(); ++i) {
      s.knots.insert(s.knots.end(), static_cast<size_t>(mults[i]), value);
      if (i < gaps.size()) value += gaps[i] * length / sum;
    }
    if (static_cast<int>(s.knots.size()) != total || !(s.knots[static_cast<size_t>(p)] < s.knots[static_cast<size_t>(n)])) continue;
    const double half = rng.pow10(-2.0, 2.0);
    double centre[3];
    for (double& c : centre) c = half * rng.real(-1.0, 1.0);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) s.points.push_back(centre[d] + half * rng.real(-1.0, 1.0));
    for (int i = 0; i < n; ++i) s.weights.push_back(rational ? std::exp(rng.real(std::log(0.2), std::log(5.0))) : 1.0);
    return s;
  }
}

// A parameter in (a, b) at least `gap` from every knot.
double away_from_knots(Rng& rng, const Spline& s, double gap) {
  const std::vector<double> ks = s.domain_knots();
  for (;;) {
    const double t = rng.real(s.start(), s.end());
    bool ok = true;
    for (double k : ks)
      if (std::fabs(t - k) < gap) ok = false;
    if (ok) return t;
  }
}

void check_curve(Table& tab, Rng& rng, const Spline& s, int index) {
  char ctxbuf[256];
  std::snprintf(ctxbuf, sizeof ctxbuf, "curve %d: %s", index, s.describe().c_str());
  const std::string ctx = ctxbuf;
  const kwo::KwCurve kc = kwo::kw_build(s);
  const Handle(Geom_BSplineCurve) h = kwo::Occt::build(s).curve3d();
  GeomAdaptor_Curve ad(h);
  const double a = s.start(), b = s.end(), D = b - a, size = s.polygon_size();

  // Arc length over the domain and over [a, m].
  double L = 0;
  kwo::kw_check(kw_nurbs_curve_arc_length(kc.get(), a, b, 1e-10, &L), "kw_nurbs_curve_arc_length");
  const double Lo = GCPnts_AbscissaPoint::Length(ad, a, b, 1e-12);
  tab.add("arc length [a, b]: abs(kw - occt) - 1e-12 L", 1e-9, true, std::fabs(L - Lo) - 1e-12 * L, ctx);
  tab.add("arc length [a, b]: abs(kw - occt) / L", 0, false, std::fabs(L - Lo) / L, ctx);
  {
    const double m = rng.real(a, b);
    double Lm = 0;
    kwo::kw_check(kw_nurbs_curve_arc_length(kc.get(), a, m, 1e-10, &Lm), "kw_nurbs_curve_arc_length");
    const double Lmo = GCPnts_AbscissaPoint::Length(ad, a, m, 1e-12);
    tab.add("arc length [a, m]: abs(kw - occt) - 1e-12 L", 1e-9, true, std::fabs(Lm - Lmo) - 1e-12 * L, ctx);
  }

  // Parameter at length L / 3.
  {
    const double sl = L / 3;
    double t = 0;
    kwo::kw_check(kw_nurbs_curve_param_at_length(kc.get(), sl, 1e-10, &t), "kw_nurbs_curve_param_at_length");
    double back = 0;
    kwo::kw_check(kw_nurbs_curve_arc_length(kc.get(), a, t, 1e-12, &back), "kw_nurbs_curve_arc_length");
    tab.add("param at L/3: abs(kw length(a, t) - s) - 1e-12 L", 2e-10, true, std::fabs(back - sl) - 1e-12 * L, ctx);
    GCPnts_AbscissaPoint ap(1e-12, ad, sl, a);
    if (!ap.IsDone()) {
      tab.fail("GCPnts_AbscissaPoint not done", ctx);
    } else {
      const double to = ap.Parameter();
      gp_Pnt P;
      gp_Vec V;
      h->D1(t, P, V);
      tab.add("param at L/3: abs(t - t_occt) / D", 1e-8, true, std::fabs(t - to) / D, ctx);
      tab.add("param at L/3: abs(t - t_occt) * speed(t)", 0, false, std::fabs(t - to) * V.Magnitude(), ctx);
      // Minimum speed on a grid, relative to L / D.
      double vmin = INFINITY;
      for (int i = 0; i <= 200; ++i) {
        h->D1(a + D * i / 200.0, P, V);
        vmin = std::min(vmin, V.Magnitude());
      }
      tab.add("L / (D * min speed) (201-point grid)", 0, false, L / (D * vmin), ctx);
    }
  }

  // Curvature and centre of curvature.
  for (int k = 0; k < 20; ++k) {
    const double t = away_from_knots(rng, s, 1e-6 * D);
    GeomLProp_CLProps props(h, t, 2, 1e-12);
    double kappa = 0;
    kwo::kw_check(kw_nurbs_curve_curvature(kc.get(), t, &kappa), "kw_nurbs_curve_curvature");
    if (!props.IsTangentDefined()) {
      tab.fail("OCCT tangent not defined", ctx);
      continue;
    }
    const double ko = props.Curvature();
    tab.add("curvature: abs(kw - occt) / abs(kappa)", 1e-10, true, std::fabs(kappa - ko) / std::max(std::fabs(ko), 1e-300), ctx);
    if (ko * size <= 1e-8) {
      tab.row("centre: skipped (kappa * size <= 1e-8)", 0, false).cases++;
      continue;
    }
    gp_Pnt co;
    try {
      props.CentreOfCurvature(co);
    } catch (const Standard_Failure&) {
      tab.row("centre: skipped (OCCT curvature undefined)", 0, false).cases++;
      continue;
    }
    kw_vec3 c{};
    double r = 0;
    const kw_status st = kw_nurbs_curve_osculating_circle(kc.get(), t, &c, &r);
    if (st != KW_STATUS_OK) {
      tab.fail("kw_nurbs_curve_osculating_circle", ctx + ": " + kwo::kw_error(st));
      continue;
    }
    const double ro = 1.0 / ko;
    const double dc = kwo::distance(Vec3{c.x, c.y, c.z}, Vec3{co.X(), co.Y(), co.Z()});
    tab.add("centre: dist(kw, occt) / radius", 1e-9, true, dc / ro, ctx);
    tab.add("radius: abs(kw - 1/kappa_occt) / radius", 1e-10, true, std::fabs(r - ro) / ro, ctx);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int curves = argc > 1 ? std::atoi(argv[1]) : 240;
  const uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 20240611ULL;
  Rng rng(seed);
  Table tab;
  for (int i = 0; i < curves; ++i) {
    const int p = 2 + i % 5;
    const bool rational = (i / 5) % 2 == 1;
    const Spline s = random_curve(rng, p, rational);
    try {
      check_curve(tab, rng, s, i);
    } catch (const Standard_Failure& e) {
      tab.fail("OCCT exception", "curve " + std::to_string(i) + ": " + kwo::occt_what(e));
    } catch (const std::exception& e) {
      tab.fail("exception", "curve " + std::to_string(i) + ": " + e.what());
    }
  }
  std::printf("\n%d curves (3D, clamped, degrees 2..6, polynomial and rational), seed %llu\n\n", curves,
              static_cast<unsigned long long>(seed));
  tab.print();
  std::printf("\n%ld violations, %ld failures\n", tab.violations, tab.failures);
  return tab.violations == 0 && tab.failures == 0 ? 0 : 1;
}
