// Benchmark: curve geometry and interpolation of knotwork against Open CASCADE, same process, on
// the curve of bench_occt_ops (cubic rational 3D, 1000 control points, random weights in 0.5..2,
// random non-uniform clamped knots, same seed):
//
//   arc length      kw_nurbs_curve_arc_length(a, b, 1e-10) vs GCPnts_AbscissaPoint::Length(adaptor,
//                   a, b, 1e-10). The tolerances mean different things: knotwork's is an absolute
//                   bound shared among the knot intervals (adaptive Gauss-Legendre per interval);
//                   OCCT's is the absolute change between two successive uniform doublings of a
//                   composite Gauss rule (math_GaussSingleIntegration), an a-posteriori estimate.
//                   Accuracy: both against a long-double reference (adaptive 8-point
//                   Gauss-Legendre per knot interval on a long-double derivative, bisected until
//                   halves and whole agree to 1e-16 relative; the change from 1e-14 is printed).
//   interpolation   kw_interpolate of 10^4 points (samples of the curve; degree 3, chord length,
//                   KW_KNOTS_AVERAGE) vs GeomAPI_Interpolate with the same chord-length parameters
//                   (computed outside the clock; knotwork computes its own inside). Accuracy: the
//                   largest |C(t_k) - Q_k| / size of each (size = bounding-box diagonal).
//   curvature       10^6 parameters, uniformly random in the domain, sorted and shuffled:
//                   kw_nurbs_curve_curvature once per parameter, kw_nurbs_curve_curvature_many in
//                   chunks of 8192 (one thread) and in one call (parallel above its threshold),
//                   vs GeomLProp_CLProps (SetParameter + Curvature per parameter, on the
//                   Geom_BSplineCurve) and vs GeomAdaptor_Curve::D2 (OCCT's cached evaluator) with
//                   |C' x C''| / |C'|^3 computed here. Accuracy: relative error against a
//                   long-double reference (de Boor on the homogeneous derivative coefficients,
//                   quotient rule, all in long double).
//
// Timing: each sample times a batch of runs long enough for the clock (>= ~20 ms; the curvature
// runs are one pass over 10^6 parameters); the reported time is the best sample of R repetitions
// (default 7), taken round-robin over the methods so that a burst of load from other processes
// does not hit all repetitions of one method.
//
// Usage: bench_occt_geometry [repetitions (7)]
// Not registered with ctest; build with the cpp-tests project and run by hand.

#include "bench_common.hpp"

#include <GCPnts_AbscissaPoint.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <GeomAdaptor_Curve.hxx>
#include <GeomLProp_CLProps.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TColgp_HArray1OfPnt.hxx>

#include <array>
#include <chrono>
#include <functional>
#include <random>
#include <thread>

namespace {

using kwo::KwCurve;
using kwo::Occt;
using kwo::Spline;
using kwo::Vec3;

constexpr int kDegree = 3;
constexpr int kPoints = 1000;
constexpr int kInterpolated = 10000;
constexpr int kCurvatures = 1000000;

using kwb::Method;
using kwb::now;

// ---------------------------------------------------------------------------------------------
// Long-double reference: value and first two derivatives of the rational curve.

using LD = long double;

struct Ref {
  const Spline& s;
  std::vector<LD> u;                   // knots
  std::vector<std::array<LD, 4>> pw;   // homogeneous points

  explicit Ref(const Spline& sp) : s(sp) {
    for (double k : s.knots) u.push_back(k);
    for (int i = 0; i < s.count(); ++i) {
      const LD w = s.weights[static_cast<size_t>(i)];
      std::array<LD, 4> h{};
      for (int d = 0; d < 3; ++d) h[static_cast<size_t>(d)] = w * static_cast<LD>(s.points[static_cast<size_t>(3 * i + d)]);
      h[3] = w;
      pw.push_back(h);
    }
  }

  int span(double t) const {
    const int p = s.degree, n = s.count();
    if (t >= s.knots[static_cast<size_t>(n)]) return n - 1;
    const auto it = std::upper_bound(s.knots.begin() + p, s.knots.begin() + n + 1, t);
    return static_cast<int>(it - s.knots.begin()) - 1;
  }

  // De Boor of degree q on span sp for coefficients c[j] = coefficient i = sp - q + j.
  std::array<LD, 4> de_boor(int q, int sp, LD t, std::vector<std::array<LD, 4>> c) const {
    for (int r = 1; r <= q; ++r)
      for (int j = q; j >= r; --j) {
        const int i = sp - q + j;
        const LD a = (t - u[static_cast<size_t>(i)]) / (u[static_cast<size_t>(i + q + 1 - r)] - u[static_cast<size_t>(i)]);
        for (size_t d = 0; d < 4; ++d) c[static_cast<size_t>(j)][d] = (1 - a) * c[static_cast<size_t>(j - 1)][d] + a * c[static_cast<size_t>(j)][d];
      }
    return c[static_cast<size_t>(q)];
  }

  // C, C', C'' at t (Euclidean, long double).
  std::array<std::array<LD, 3>, 3> ders(double td) const {
    const int p = s.degree, sp = span(td);
    const LD t = td;
    // Derivative coefficients of the homogeneous curve: Q_i = q (P_i - P_{i-1}) / (u_{i+q} - u_i).
    std::vector<std::array<LD, 4>> c0, c1, c2;
    for (int i = sp - p; i <= sp; ++i) c0.push_back(pw[static_cast<size_t>(i)]);
    for (int j = 1; j <= p; ++j) {
      const int i = sp - p + j;
      std::array<LD, 4> q{};
      const LD f = p / (u[static_cast<size_t>(i + p)] - u[static_cast<size_t>(i)]);
      for (size_t d = 0; d < 4; ++d) q[d] = f * (c0[static_cast<size_t>(j)][d] - c0[static_cast<size_t>(j - 1)][d]);
      c1.push_back(q);
    }
    for (int j = 1; j < p; ++j) {
      const int i = sp - p + 1 + j;
      std::array<LD, 4> q{};
      const LD f = (p - 1) / (u[static_cast<size_t>(i + p - 1)] - u[static_cast<size_t>(i)]);
      for (size_t d = 0; d < 4; ++d) q[d] = f * (c1[static_cast<size_t>(j)][d] - c1[static_cast<size_t>(j - 1)][d]);
      c2.push_back(q);
    }
    const auto A0 = de_boor(p, sp, t, c0), A1 = de_boor(p - 1, sp, t, c1), A2 = de_boor(p - 2, sp, t, c2);
    std::array<std::array<LD, 3>, 3> r{};
    for (size_t d = 0; d < 3; ++d) {
      r[0][d] = A0[d] / A0[3];
      r[1][d] = (A1[d] - A1[3] * r[0][d]) / A0[3];
      r[2][d] = (A2[d] - 2 * A1[3] * r[1][d] - A2[3] * r[0][d]) / A0[3];
    }
    return r;
  }

  LD speed(double t) const {
    const auto d = ders(t)[1];
    return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  }

  LD curvature(double t) const {
    const auto d = ders(t);
    const auto& a = d[1];
    const auto& b = d[2];
    const LD cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2], cz = a[0] * b[1] - a[1] * b[0];
    const LD sp = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    return std::sqrt(cx * cx + cy * cy + cz * cz) / (sp * sp * sp);
  }

  // 8-point Gauss-Legendre on [lo, hi].
  LD gl8(double lo, double hi) const {
    static const double X[4] = {0.1834346424956498049394761, 0.5255324099163289858177390, 0.7966664774136267395915539,
                                0.9602898564975362316835609};
    static const double W[4] = {0.3626837833783619829651504, 0.3137066458778872873379622, 0.2223810344533744705443560,
                                0.1012285362903762591525314};
    const double m = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
    LD part = 0;
    for (int j = 0; j < 4; ++j) part += W[j] * (speed(m - h * X[j]) + speed(m + h * X[j]));
    return part * h;
  }

  // Bisect until the halves agree with the whole to `rel` of their sum (depth <= 20).
  LD adaptive(double lo, double hi, LD whole, LD rel, int depth) const {
    const double m = 0.5 * (lo + hi);
    const LD l = gl8(lo, m), r = gl8(m, hi);
    if (std::fabs(l + r - whole) <= rel * (l + r) || depth >= 20) return l + r;
    return adaptive(lo, m, l, rel, depth + 1) + adaptive(m, hi, r, rel, depth + 1);
  }

  // Adaptive Gauss-Legendre on every knot interval in long double, to `rel` per piece.
  LD length(LD rel) const {
    LD total = 0;
    for (int i = s.degree; i < s.count(); ++i) {
      const double a = s.knots[static_cast<size_t>(i)], b = s.knots[static_cast<size_t>(i + 1)];
      if (a < b) total += adaptive(a, b, gl8(a, b), rel, 0);
    }
    return total;
  }
};

int bench(int reps) {
  kwo::Rng rng(4242);

  // The curve of bench_occt_ops (bench_common.hpp, same seed).
  const Spline s = kwb::bench_curve(rng, kDegree, kPoints);

  const KwCurve kc = kwo::kw_build(s);
  const Occt oc = Occt::build(s);
  const Handle(Geom_BSplineCurve)& h = oc.curve3d();
  const Ref ref(s);

  // --- Arc length ---
  double kw_len = 0, oc_len = 0;
  // --- Interpolation: samples of the curve at uniform parameters ---
  std::vector<double> us;
  for (int k = 0; k < kInterpolated; ++k) us.push_back(k == kInterpolated - 1 ? 1.0 : static_cast<double>(k) / (kInterpolated - 1));
  const std::vector<Vec3> q = kwo::kw_points(kc.get(), us);
  std::vector<double> qflat;
  for (const Vec3& v : q) qflat.insert(qflat.end(), v.begin(), v.end());
  std::vector<double> chord(static_cast<size_t>(kInterpolated), 0.0);
  for (size_t k = 1; k < chord.size(); ++k) chord[k] = chord[k - 1] + kwo::distance(q[k], q[k - 1]);
  for (double& c : chord) c /= chord.back();
  chord.back() = 1.0;
  Handle(TColgp_HArray1OfPnt) P = new TColgp_HArray1OfPnt(1, kInterpolated);
  Handle(TColStd_HArray1OfReal) T = new TColStd_HArray1OfReal(1, kInterpolated);
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int k = 1; k <= kInterpolated; ++k) {
    const Vec3& v = q[static_cast<size_t>(k - 1)];
    P->SetValue(k, gp_Pnt(v[0], v[1], v[2]));
    T->SetValue(k, chord[static_cast<size_t>(k - 1)]);
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], v[static_cast<size_t>(d)]), hi[d] = std::max(hi[d], v[static_cast<size_t>(d)]);
  }
  const double qsize = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  KwCurve kw_interp;
  Handle(Geom_BSplineCurve) oc_interp;

  // --- Curvature parameters ---
  std::vector<double> shuffled(static_cast<size_t>(kCurvatures));
  for (double& t : shuffled) t = rng.real(0.0, 1.0);
  std::vector<double> sorted = shuffled;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> kw_k(static_cast<size_t>(kCurvatures)), oc_k(static_cast<size_t>(kCurvatures)), ad_k(static_cast<size_t>(kCurvatures)),
      many_k(static_cast<size_t>(kCurvatures));
  volatile double sink = 0;

  auto kw_each = [&](const std::vector<double>& ts) {
    const double t0 = now();
    for (size_t i = 0; i < ts.size(); ++i) kwo::kw_check(kw_nurbs_curve_curvature(kc.get(), ts[i], &kw_k[i]), "curvature");
    return now() - t0;
  };
  auto kw_many = [&](const std::vector<double>& ts, size_t chunk) {
    const double t0 = now();
    for (size_t i = 0; i < ts.size(); i += chunk) {
      const size_t n = std::min(chunk, ts.size() - i);
      kwo::kw_check(kw_nurbs_curve_curvature_many(kc.get(), ts.data() + i, n, many_k.data() + i, n), "curvature_many");
    }
    return now() - t0;
  };
  auto oc_props = [&](const std::vector<double>& ts) {
    GeomLProp_CLProps props(h, 2, 1e-12);
    const double t0 = now();
    for (size_t i = 0; i < ts.size(); ++i) {
      props.SetParameter(ts[i]);
      oc_k[i] = props.Curvature();
    }
    return now() - t0;
  };
  auto oc_adaptor = [&](const std::vector<double>& ts) {
    GeomAdaptor_Curve ad(h);
    const double t0 = now();
    gp_Pnt p;
    gp_Vec v1, v2;
    for (size_t i = 0; i < ts.size(); ++i) {
      ad.D2(ts[i], p, v1, v2);
      const double sp = v1.Magnitude();
      ad_k[i] = v1.Crossed(v2).Magnitude() / (sp * sp * sp);
    }
    return now() - t0;
  };

  std::vector<Method> methods = {
      {"knotwork kw_nurbs_curve_arc_length(1e-10)", [&](int n) {
         const double t0 = now();
         for (int i = 0; i < n; ++i) kwo::kw_check(kw_nurbs_curve_arc_length(kc.get(), 0.0, 1.0, 1e-10, &kw_len), "arc_length");
         return now() - t0;
       }},
      {"OCCT GCPnts_AbscissaPoint::Length(1e-10)", [&](int n) {
         GeomAdaptor_Curve ad(h);
         const double t0 = now();
         for (int i = 0; i < n; ++i) oc_len = GCPnts_AbscissaPoint::Length(ad, 0.0, 1.0, 1e-10);
         return now() - t0;
       }},
      {"knotwork kw_interpolate(1e4)", [&](int n) {
         double t = 0;
         for (int i = 0; i < n; ++i) {
           kw_nurbs_curve* r = nullptr;
           const double t0 = now();
           kwo::kw_check(kw_interpolate(qflat.data(), static_cast<size_t>(kInterpolated), 3, 3, KW_PARAM_CHORD_LENGTH, KW_KNOTS_AVERAGE, &r), "interpolate");
           t += now() - t0;
           kw_interp.reset(r);
         }
         return t;
       }},
      {"OCCT GeomAPI_Interpolate(1e4)", [&](int n) {
         double t = 0;
         for (int i = 0; i < n; ++i) {
           const double t0 = now();
           GeomAPI_Interpolate I(P, T, Standard_False, 1e-9 * qsize);
           I.Perform();
           t += now() - t0;
           if (!I.IsDone()) throw std::runtime_error("GeomAPI_Interpolate not done");
           oc_interp = I.Curve();
         }
         return t;
       }},
      {"knotwork curvature, per call, sorted", [&](int) { return kw_each(sorted); }},
      {"knotwork curvature_many, 1 thread (chunks 8192), sorted", [&](int) { return kw_many(sorted, 8192); }},
      {"knotwork curvature_many, one call (parallel), sorted", [&](int) { return kw_many(sorted, sorted.size()); }},
      {"OCCT GeomLProp_CLProps, sorted", [&](int) { return oc_props(sorted); }},
      {"OCCT GeomAdaptor_Curve::D2, sorted", [&](int) { return oc_adaptor(sorted); }},
      {"knotwork curvature, per call, shuffled", [&](int) { return kw_each(shuffled); }},
      {"knotwork curvature_many, 1 thread (chunks 8192), shuffled", [&](int) { return kw_many(shuffled, 8192); }},
      {"knotwork curvature_many, one call (parallel), shuffled", [&](int) { return kw_many(shuffled, shuffled.size()); }},
      {"OCCT GeomLProp_CLProps, shuffled", [&](int) { return oc_props(shuffled); }},
      {"OCCT GeomAdaptor_Curve::D2, shuffled", [&](int) { return oc_adaptor(shuffled); }},
  };

  std::printf("cubic rational 3D curve, %d control points; best of %d round-robin repetitions; %u hardware threads\n\n", kPoints, reps,
              std::thread::hardware_concurrency());
  // The first four (arc length and interpolation) are batched; the curvature runs are one
  // pass over 10^6 parameters each.
  kwb::run_round_robin(methods, reps, 4);

  // --- Accuracy ---
  const LD ref16 = ref.length(1e-14L), ref32 = ref.length(1e-16L);
  std::printf("arc length: reference %.20Lg (long double, relative agreement 1e-16 per piece; with 1e-14: differs by %.2Le)\n", ref32,
              std::fabs(ref32 - ref16));
  std::printf("| method | time | knotwork / OCCT (time) | abs error vs reference |\n|---|---:|---:|---:|\n");
  std::printf("| %s | %.1f us | %.3f | %.2Le |\n", methods[0].name.c_str(), methods[0].best * 1e6, methods[0].best / methods[1].best,
              std::fabs(static_cast<LD>(kw_len) - ref32));
  std::printf("| %s | %.1f us | | %.2Le |\n\n", methods[1].name.c_str(), methods[1].best * 1e6, std::fabs(static_cast<LD>(oc_len) - ref32));

  // Interpolation residuals at the points.
  std::vector<double> kw_t;
  {
    // knotwork's parameters are the chord-length ones too (documented in the header).
    const std::vector<Vec3> at = kwo::kw_points(kw_interp.get(), chord);
    const std::vector<Vec3> ao = Occt(oc_interp).values(chord);
    const double ek = kwo::max_distance(at, q) / qsize, eo = kwo::max_distance(ao, q) / qsize;
    std::printf("interpolation of %d points (size %.1f):\n| method | time | knotwork / OCCT (time) | max |C(t_k) - Q_k| / size |\n|---|---:|---:|---:|\n",
                kInterpolated, qsize);
    std::printf("| %s | %.2f ms | %.3f | %.2e |\n", methods[2].name.c_str(), methods[2].best * 1e3, methods[2].best / methods[3].best, ek);
    std::printf("| %s | %.2f ms | | %.2e |\n\n", methods[3].name.c_str(), methods[3].best * 1e3, eo);
    // The same residual with both control polygons evaluated in long double (de Boor): the
    // accuracy of the solve alone, without either library's evaluator.
    const Spline sk = kwo::kw_read(kw_interp.get()), so = Occt(oc_interp).read();
    const Ref rk(sk), ro(so);
    LD lk = 0, lo_ = 0;
    for (size_t k = 0; k < chord.size(); ++k) {
      const auto pk = rk.ders(chord[k])[0], po = ro.ders(chord[k])[0];
      LD dk = 0, d_o = 0;
      for (size_t d = 0; d < 3; ++d) {
        dk += (pk[d] - q[k][d]) * (pk[d] - q[k][d]);
        d_o += (po[d] - q[k][d]) * (po[d] - q[k][d]);
      }
      lk = std::max(lk, std::sqrt(dk));
      lo_ = std::max(lo_, std::sqrt(d_o));
    }
    std::printf("(control points evaluated in long double: max |C(t_k) - Q_k| / size knotwork %.2Le, OCCT %.2Le)\n\n", lk / qsize,
                lo_ / qsize);
  }

  // Curvature accuracy (shuffled arrays hold the last run, shuffled order).
  {
    double e_kw = 0, e_many = 0, e_oc = 0, e_ad = 0, kmax = 0, worst_t = 0, worst_k = 0;
    for (size_t i = 0; i < shuffled.size(); i += 10) {
      const LD kr = ref.curvature(shuffled[i]);
      kmax = std::max(kmax, static_cast<double>(kr));
      const double ek = static_cast<double>(std::fabs(kw_k[i] - kr) / kr);
      if (ek > e_kw) worst_t = shuffled[i], worst_k = static_cast<double>(kr);
      e_kw = std::max(e_kw, ek);
      e_many = std::max(e_many, static_cast<double>(std::fabs(many_k[i] - kr) / kr));
      e_oc = std::max(e_oc, static_cast<double>(std::fabs(oc_k[i] - kr) / kr));
      e_ad = std::max(e_ad, static_cast<double>(std::fabs(ad_k[i] - kr) / kr));
    }
    sink = sink + kmax;
    std::printf("curvature at %d parameters (accuracy: max relative error vs long double at every 10th parameter):\n", kCurvatures);
    std::printf("(knotwork's largest error at t = %.17g, curvature %.3e; largest curvature %.3e)\n", worst_t, worst_k, kmax);
    std::printf("| method | sorted | shuffled | max rel. error |\n|---|---:|---:|---:|\n");
    const double errs[5] = {e_kw, e_many, e_many, e_oc, e_ad};
    for (size_t i = 0; i < 5; ++i)
      std::printf("| %s | %.1f ms | %.1f ms | %.2e |\n", methods[4 + i].name.c_str(), methods[4 + i].best * 1e3, methods[9 + i].best * 1e3, errs[i]);
    const double best_oc_sorted = std::min(methods[7].best, methods[8].best), best_oc_shuf = std::min(methods[12].best, methods[13].best);
    std::printf("\nknotwork / best OCCT (time): per call %.3f / %.3f, curvature_many 1 thread %.3f / %.3f, parallel %.3f / %.3f (sorted / shuffled)\n",
                methods[4].best / best_oc_sorted, methods[9].best / best_oc_shuf, methods[5].best / best_oc_sorted, methods[10].best / best_oc_shuf,
                methods[6].best / best_oc_sorted, methods[11].best / best_oc_shuf);
  }
  std::printf("\n(batch sizes:");
  for (const Method& m : methods) std::printf(" %d", m.batch);
  std::printf(")\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return kwb::bench_main(argc, argv, bench); }
