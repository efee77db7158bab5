// Cross-check of kw_cubic_spline against Open CASCADE 7.6 GeomAPI_Interpolate (3D), which builds
// the C2 cubic interpolant with knots at the given parameters.
//
// Random data (fixed seed; 4..30 points): abscissae with gaps 10^[-1, 1] (ratios up to 100
// between neighbouring gaps) starting anywhere in [-10, 10], 3D values in [-s, s]^3 with
// s = 10^[-2, 2], random end tangents of the same scale. For each set:
//
//  - clamped: GeomAPI_Interpolate(points, x, non-periodic) with Load(T0, T1, Scale = false)
//    (tangents used as given, derivatives with respect to x) against
//    kw_cubic_spline(KW_SPLINE_END_CLAMPED, T0, T1): both are the unique C2 cubic with simple
//    knots at x and those end derivatives, so the curves must agree: required
//    max |C_kw(t) - C_occt(t)| / size <= 1e-10 at 400 parameters (size = bounding-box diagonal
//    of the values). The knots knotwork reports must be x_0 four times, x_1..x_{n-2} once,
//    x_{n-1} four times (exact).
//  - periodic: values with y_{n-1} := y_0; kw_cubic_spline(KW_SPLINE_END_PERIODIC) must have
//    equal first and second derivatives at x_0 and x_{n-1} (required, relative to the larger
//    derivative or size / (x_{n-1} - x_0)^k, within 1e-12). GeomAPI_Interpolate(points 0..n-2, x,
//    periodic) is compared as info only: OCCT 7.6 gives its periodic interpolant knot
//    multiplicity 2 at the junction, so it is only C1 there (its second-derivative jump at the
//    seam is reported) and is a different curve from the C2 periodic spline.
//  - no end condition: GeomAPI_Interpolate without tangents against KW_SPLINE_END_NOT_A_KNOT
//    (info only: OCCT's choice of knots there is not documented, and it is not not-a-knot).
//  - required: knotwork's curves pass through every value at its abscissa within 1e-12 * size.
//
// Prints a markdown table of maxima; exits 1 on any violation or failure.
// Usage: test_occt_cubic_spline [sets] [seed]   (defaults 200, 20261214)

#include "occt_common.hpp"

#include <GeomAPI_Interpolate.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <gp_Vec.hxx>

#include <cstdlib>

using kwo::Rng;
using kwo::Vec3;

namespace {

struct Data {
  std::vector<double> x, y;  // n abscissae, n * 3 values
  Vec3 t0{}, t1{};
  int n() const { return static_cast<int>(x.size()); }
  Vec3 at(int i) const {
    const size_t o = static_cast<size_t>(3 * i);
    return {y[o], y[o + 1], y[o + 2]};
  }
  double size() const {
    double s2 = 0;
    for (int d = 0; d < 3; ++d) {
      double lo = INFINITY, hi = -INFINITY;
      for (int i = 0; i < n(); ++i) {
        lo = std::min(lo, y[static_cast<size_t>(3 * i + d)]);
        hi = std::max(hi, y[static_cast<size_t>(3 * i + d)]);
      }
      s2 += (hi - lo) * (hi - lo);
    }
    return std::sqrt(s2);
  }
};

Data random_spline_data(Rng& rng, int n) {
  Data d;
  const double s = rng.pow10(-2.0, 2.0);
  double x = rng.real(-10.0, 10.0);
  for (int i = 0; i < n; ++i) {
    if (i > 0) x += rng.pow10(-1.0, 1.0);
    d.x.push_back(x);
    for (int c = 0; c < 3; ++c) d.y.push_back(s * rng.real(-1.0, 1.0));
  }
  for (int c = 0; c < 3; ++c) {
    d.t0[static_cast<size_t>(c)] = s * rng.real(-1.0, 1.0);
    d.t1[static_cast<size_t>(c)] = s * rng.real(-1.0, 1.0);
  }
  return d;
}

// GeomAPI_Interpolate over the first `count` values; `periodic` passes all n abscissae (one more
// than the points, as OCCT requires). Throws Standard_Failure or std::runtime_error.
Handle(Geom_BSplineCurve) occt_spline(const Data& d, int count, bool periodic, const Vec3* t0, const Vec3* t1) {
  Handle(TColgp_HArray1OfPnt) P = new TColgp_HArray1OfPnt(1, count);
  for (int i = 0; i < count; ++i) {
    const Vec3 q = d.at(i);
    P->SetValue(i + 1, gp_Pnt(q[0], q[1], q[2]));
  }
  const int np = periodic ? count + 1 : count;
  Handle(TColStd_HArray1OfReal) T = new TColStd_HArray1OfReal(1, np);
  for (int i = 0; i < np; ++i) T->SetValue(i + 1, d.x[static_cast<size_t>(i)]);
  GeomAPI_Interpolate gi(P, T, periodic ? Standard_True : Standard_False, 1e-12);
  if (t0 != nullptr) gi.Load(gp_Vec((*t0)[0], (*t0)[1], (*t0)[2]), gp_Vec((*t1)[0], (*t1)[1], (*t1)[2]), Standard_False);
  gi.Perform();
  if (!gi.IsDone()) throw std::runtime_error("GeomAPI_Interpolate not done");
  return gi.Curve();
}

kwo::KwCurve kw_spline(const Data& d, uint32_t end) {
  kw_nurbs_curve* c = nullptr;
  const bool clamped = end == KW_SPLINE_END_CLAMPED;
  kwo::kw_check(kw_cubic_spline(d.x.data(), d.y.data(), d.x.size(), 3, end, clamped ? d.t0.data() : nullptr,
                                clamped ? d.t1.data() : nullptr, &c),
                "kw_cubic_spline");
  return kwo::KwCurve(c);
}

double curve_distance(const kw_nurbs_curve* kc, const Handle(Geom_BSplineCurve)& oc, const std::vector<double>& ts) {
  const std::vector<Vec3> a = kwo::kw_points(kc, ts);
  double m = 0;
  for (size_t i = 0; i < ts.size(); ++i) {
    const gp_Pnt p = oc->Value(ts[i]);
    m = std::max(m, kwo::distance(a[i], Vec3{p.X(), p.Y(), p.Z()}));
  }
  return m;
}

double through_error(const kw_nurbs_curve* kc, const Data& d) {
  const std::vector<Vec3> a = kwo::kw_points(kc, d.x);
  double m = 0;
  for (int i = 0; i < d.n(); ++i) m = std::max(m, kwo::distance(a[static_cast<size_t>(i)], d.at(i)));
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  long sets = 200;
  uint64_t seed = 20261214;
  if (!kwo::parse_sets_seed(argc, argv, sets, seed)) return 2;
  Rng rng(seed);
  kwo::Report report;
  for (long c = 0; c < sets; ++c) {
    const int n = rng.integer(4, 30);
    Data d = random_spline_data(rng, n);
    std::vector<double> ts(400);
    for (size_t i = 0; i < ts.size(); ++i)
      ts[i] = d.x.front() + (d.x.back() - d.x.front()) * static_cast<double>(i) / static_cast<double>(ts.size() - 1);
    ts.back() = d.x.back();
    char ctx[160];
    std::snprintf(ctx, sizeof ctx, "set %ld (seed %llu): n=%d", c, static_cast<unsigned long long>(seed), n);
    try {
      // Clamped.
      double size = d.size();
      kwo::KwCurve kc = kw_spline(d, KW_SPLINE_END_CLAMPED);
      report.add("clamped", "kw C(x_i) = y_i", 1e-12, true, through_error(kc.get(), d) / size, false, ctx);
      const kwo::Spline ks = kwo::kw_read(kc.get());
      std::vector<double> want(4, d.x.front());
      want.insert(want.end(), d.x.begin() + 1, d.x.end() - 1);
      want.insert(want.end(), 4, d.x.back());
      report.exact("clamped", "kw knots = x (simple interior)", ks.knots == want, false, ctx);
      report.add("clamped", "kw vs OCCT (Load, no scaling)", 1e-10, true,
                 curve_distance(kc.get(), occt_spline(d, n, false, &d.t0, &d.t1), ts) / size, false, ctx);
      // No end condition in OCCT vs not-a-knot (info).
      kwo::KwCurve kn = kw_spline(d, KW_SPLINE_END_NOT_A_KNOT);
      report.add("not-a-knot", "kw C(x_i) = y_i", 1e-12, true, through_error(kn.get(), d) / size, false, ctx);
      report.add("not-a-knot", "kw vs OCCT without tangents", 1e-10, false,
                 curve_distance(kn.get(), occt_spline(d, n, false, nullptr, nullptr), ts) / size, false, ctx);
      // Periodic.
      for (int k = 0; k < 3; ++k) d.y[static_cast<size_t>(3 * (n - 1) + k)] = d.y[static_cast<size_t>(k)];
      size = d.size();
      kwo::KwCurve kp = kw_spline(d, KW_SPLINE_END_PERIODIC);
      report.add("periodic", "kw C(x_i) = y_i", 1e-12, true, through_error(kp.get(), d) / size, false, ctx);
      const double span = d.x.back() - d.x.front();
      for (size_t k = 1; k <= 2; ++k) {
        double a[9], b[9];
        kwo::kw_check(kw_nurbs_curve_derivatives(kp.get(), d.x.front(), 2, a, 9), "kw_nurbs_curve_derivatives");
        kwo::kw_check(kw_nurbs_curve_derivatives(kp.get(), d.x.back(), 2, b, 9), "kw_nurbs_curve_derivatives");
        const Vec3 da{a[3 * k], a[3 * k + 1], a[3 * k + 2]}, db{b[3 * k], b[3 * k + 1], b[3 * k + 2]};
        const double scale = std::max({kwo::distance(da, Vec3{}), kwo::distance(db, Vec3{}), size / std::pow(span, static_cast<double>(k))});
        report.add("periodic", k == 1 ? "kw C'(x_0) = C'(x_{n-1})" : "kw C''(x_0) = C''(x_{n-1})", 1e-12, true,
                   kwo::distance(da, db) / scale, false, ctx);
      }
      const Handle(Geom_BSplineCurve) op = occt_spline(d, n - 1, true, nullptr, nullptr);
      report.add("periodic", "kw vs OCCT (periodic, C1 seam)", 1e-10, false, curve_distance(kp.get(), op, ts) / size, false, ctx);
      {
        gp_Pnt p;
        gp_Vec v1, v2, w1, w2;
        op->D2(op->FirstParameter(), p, v1, v2);
        op->D2(op->LastParameter() - 1e-9 * span, p, w1, w2);
        const double scale = std::max({v2.Magnitude(), w2.Magnitude(), size / (span * span)});
        report.add("periodic", "OCCT C'' jump at the seam", 1e-9, false, (v2 - w2).Magnitude() / scale, false, ctx);
      }
    } catch (const Standard_Failure& e) {
      report.fail("OCCT threw", std::string(ctx) + ": " + kwo::occt_what(e));
    } catch (const std::exception& e) {
      report.fail("error", std::string(ctx) + ": " + e.what());
    }
  }
  report.print();
  return report.violations() == 0 && report.failures() == 0 ? 0 : 1;
}
