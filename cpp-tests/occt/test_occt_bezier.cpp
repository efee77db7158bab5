// Cross-check of knotwork's Bezier curves (kw_bezier_curve) against Open CASCADE's
// Geom_BezierCurve -- evaluation and derivatives (D0, DN), degree elevation (Increase) and
// segments (Segment) -- and against an independent long-double reference.
//
// Random 3D Bezier curves (fixed seed; every degree 1..25 in turn, polynomial and rational
// alternately, control points uniform in [-1, 1]^3, weights log-uniform in [0.2, 5]). Scale
// s = largest control point coordinate (at least 1). The reference evaluates in long double:
// the k-th homogeneous derivative as the explicit Bernstein sum (powers of t and 1 - t, not de
// Casteljau) over the k-th forward differences times n!/(n-k)!, then the quotient rule.
//
// Geom_BezierCurve evaluates (and segments) through a power-basis cache whose conditioning
// grows exponentially with the degree: the table by degree shows OCCT's distance to the
// reference growing from ~1e-16 at degree 1 to ~1e-5 at degree 25, while knotwork stays at
// rounding. So OCCT is a required reference up to degree OCCT_EXACT_DEGREE (6) only; above it
// the OCCT distances are reported, not required.
//
//  - at 16 parameters (the ends and random ones), derivative orders k = 0..min(n, 4),
//    tol_k = 1e-13 max(1, n^k) (a k-th derivative scales control point differences by
//    n!/(n-k)! <= n^k, which amplifies rounding alike):
//      required |kw - ref| <= tol_k max(|ref|, s) for every degree;
//      required |kw - OCCT| <= tol_k max(|OCCT|, s) for n <= 6;
//  - Increase(n + r), r random in 1..min(25 - n, 5), against kw_bezier_curve_elevate(r), every
//    degree: required max |P_kw - P_occt| <= 1e-13 s (Euclidean poles) and
//    max |w_kw/w_kw0 - w_occt/w_occt0| <= 1e-13 max(w ratio) (weights up to a common factor);
//  - kw_bezier_curve_segment(u1, u2) on a random [u1, u2] in [0, 1] at 33 parameters t:
//      required |S_kw(t) - ref(u1 + (u2 - u1) t)| <= 1e-12 s for every degree;
//      required |S_kw(t) - S_occt(t)| <= 1e-12 s (Geom_BezierCurve::Segment) for n <= 6.
//
// Prints markdown tables of maxima; exits 1 on any violation or failure.
// Usage: test_occt_bezier [curves] [seed]   (defaults 250, 20261214)

#include <knotwork.h>

#include <Geom_BezierCurve.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace {

struct Maximum {
  const char* name;
  double value = 0.0;
  long count = 0;
  void add(double v) {
    value = std::max(value, v);
    ++count;
  }
};

int failures = 0;

void require(bool ok, const char* what, int curve, double value, double bound) {
  if (!ok) {
    ++failures;
    if (failures <= 20) std::fprintf(stderr, "FAIL curve %d: %s = %.3e > %.3e\n", curve, what, value, bound);
  }
}

double norm3(const double* a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

constexpr int OCCT_EXACT_DEGREE = 6;

// Long-double reference: derivatives 0..kmax at t of the curve with homogeneous points h
// (stride 4: w x, w y, w z, w), into out (kmax + 1 rows of 3).
void reference(const std::vector<long double>& h, int n, long double t, int kmax, long double* out) {
  std::vector<long double> diff(h), hd(4 * (kmax + 1), 0.0L);
  long double factor = 1.0L;
  for (int k = 0; k <= kmax && k <= n; ++k) {
    if (k > 0) {
      for (int j = 0; j <= n - k; ++j)
        for (int c = 0; c < 4; ++c) diff[4 * j + c] = diff[4 * (j + 1) + c] - diff[4 * j + c];
      factor *= (long double)(n - k + 1);
    }
    const int m = n - k;
    for (int i = 0; i <= m; ++i) {
      long double binom = 1.0L;
      for (int q = 0; q < i; ++q) binom = binom * (long double)(m - q) / (long double)(q + 1);
      const long double b = binom * std::pow(t, (long double)i) * std::pow(1.0L - t, (long double)(m - i));
      for (int c = 0; c < 4; ++c) hd[4 * k + c] += factor * b * diff[4 * i + c];
    }
  }
  for (int k = 0; k <= kmax; ++k)
    for (int c = 0; c < 3; ++c) {
      long double v = hd[4 * k + c], binom = 1.0L;
      for (int i = 1; i <= k; ++i) {
        binom = binom * (long double)(k - i + 1) / (long double)i;
        v -= binom * hd[4 * i + 3] * out[3 * (k - i) + c];
      }
      out[3 * k + c] = v / hd[3];
    }
}

}  // namespace

int main(int argc, char** argv) {
  const int curves = argc > 1 ? std::atoi(argv[1]) : 250;
  const unsigned long long seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 20261214ULL;
  std::mt19937_64 gen(seed);
  auto real = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); };
  auto integer = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen); };

  Maximum d_rel[5] = {{"kw vs ref D0 / tol_0"}, {"kw vs ref D1 / tol_1"}, {"kw vs ref D2 / tol_2"},
                      {"kw vs ref D3 / tol_3"}, {"kw vs ref D4 / tol_4"}};
  Maximum d_occt{"kw vs OCCT D0..D4 / tol_k (n <= 6)"}, seg_ref{"kw Segment vs ref / s"};
  Maximum inc_p{"Increase poles / s"}, inc_w{"Increase weights (ratios)"}, seg{"kw vs OCCT Segment / s (n <= 6)"};
  int rational_count = 0;
  double by_degree_d[26] = {0}, by_degree_seg[26] = {0}, by_degree_occt[26] = {0}, by_degree_kw[26] = {0};

  for (int ci = 0; ci < curves; ++ci) {
    const int n = 1 + ci % 25;  // every degree, many times
    const bool rational = ci % 2 == 1;
    rational_count += rational;
    const int np = n + 1;
    std::vector<double> pts(3 * np), w(np, 1.0);
    double s = 1.0;
    for (double& x : pts) {
      x = real(-1.0, 1.0);
      s = std::max(s, std::fabs(x));
    }
    if (rational)
      for (double& x : w) x = std::pow(10.0, real(std::log10(0.2), std::log10(5.0)));

    kw_bezier_curve* c = nullptr;
    if (kw_bezier_curve_new(3, pts.data(), np, rational ? w.data() : nullptr, rational ? np : 0, &c) !=
        KW_STATUS_OK) {
      std::fprintf(stderr, "kw_bezier_curve_new failed for curve %d\n", ci);
      return 1;
    }
    std::vector<long double> hl(4 * np);
    for (int i = 0; i < np; ++i) {
      for (int c = 0; c < 3; ++c) hl[4 * i + c] = (long double)pts[3 * i + c] * (long double)w[i];
      hl[4 * i + 3] = w[i];
    }
    TColgp_Array1OfPnt poles(1, np);
    TColStd_Array1OfReal weights(1, np);
    for (int i = 0; i < np; ++i) {
      poles.SetValue(i + 1, gp_Pnt(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]));
      weights.SetValue(i + 1, w[i]);
    }
    try {
      Handle(Geom_BezierCurve) occ =
          rational ? new Geom_BezierCurve(poles, weights) : new Geom_BezierCurve(poles);

      // --- D0 .. DN
      const int kmax = std::min(n, 4);
      std::vector<double> ts = {0.0, 1.0};
      while (ts.size() < 16) ts.push_back(real(0.0, 1.0));
      for (double t : ts) {
        double d[5 * 3];
        if (kw_bezier_curve_derivatives(c, t, kmax, d, 15) != KW_STATUS_OK) {
          std::fprintf(stderr, "kw_bezier_curve_derivatives failed\n");
          return 1;
        }
        long double ref[5 * 3];
        reference(hl, n, t, kmax, ref);
        for (int k = 0; k <= kmax; ++k) {
          double o[3];
          if (k == 0) {
            gp_Pnt p;
            occ->D0(t, p);
            o[0] = p.X(), o[1] = p.Y(), o[2] = p.Z();
          } else {
            gp_Vec v = occ->DN(t, k);
            o[0] = v.X(), o[1] = v.Y(), o[2] = v.Z();
          }
          const double r[3] = {double(ref[3 * k]), double(ref[3 * k + 1]), double(ref[3 * k + 2])};
          const double tol = 1e-13 * std::max(1.0, std::pow(double(n), k));
          const double dk[3] = {d[3 * k] - r[0], d[3 * k + 1] - r[1], d[3 * k + 2] - r[2]};
          const double rel_kw = norm3(dk) / std::max(norm3(r), s);
          d_rel[k].add(rel_kw / tol);
          by_degree_kw[n] = std::max(by_degree_kw[n], rel_kw);
          require(rel_kw <= tol, "kw derivative vs reference (relative)", ci, rel_kw, tol);
          const double dr[3] = {o[0] - r[0], o[1] - r[1], o[2] - r[2]};
          by_degree_occt[n] = std::max(by_degree_occt[n], norm3(dr) / std::max(norm3(r), s));
          double diff[3] = {d[3 * k] - o[0], d[3 * k + 1] - o[1], d[3 * k + 2] - o[2]};
          const double rel = norm3(diff) / std::max(norm3(o), s);
          by_degree_d[n] = std::max(by_degree_d[n], rel);
          if (n <= OCCT_EXACT_DEGREE) {
            d_occt.add(rel / tol);
            require(rel <= tol, "kw derivative vs OCCT (relative)", ci, rel, tol);
          }
        }
      }

      // --- Increase
      if (n < 25) {
        const int r = integer(1, std::min(25 - n, 5));
        kw_bezier_curve* e = nullptr;
        if (kw_bezier_curve_elevate(c, r, &e) != KW_STATUS_OK) return 1;
        Handle(Geom_BezierCurve) oe = Handle(Geom_BezierCurve)::DownCast(occ->Copy());
        oe->Increase(n + r);
        const int ne = n + r + 1;
        std::vector<double> ep(3 * ne), ew(ne);
        size_t needed = 0;
        if (oe->NbPoles() != ne || kw_bezier_curve_control_points(e, ep.data(), ep.size(), &needed) != KW_STATUS_OK ||
            kw_bezier_curve_weights(e, ew.data(), ew.size(), &needed) != KW_STATUS_OK)
          return 1;
        double pmax = 0, wmax = 0, wscale = 0;
        for (int i = 0; i < ne; ++i) {
          const gp_Pnt& q = oe->Pole(i + 1);
          double dd[3] = {ep[3 * i] - q.X(), ep[3 * i + 1] - q.Y(), ep[3 * i + 2] - q.Z()};
          pmax = std::max(pmax, norm3(dd));
          const double a = ew[i] / ew[0], b = oe->Weight(i + 1) / oe->Weight(1);
          wmax = std::max(wmax, std::fabs(a - b));
          wscale = std::max(wscale, std::fabs(b));
        }
        inc_p.add(pmax / s);
        inc_w.add(wmax / wscale);
        require(pmax <= 1e-13 * s, "Increase pole difference", ci, pmax, 1e-13 * s);
        require(wmax <= 1e-13 * wscale, "Increase weight ratio difference", ci, wmax, 1e-13 * wscale);
        kw_bezier_curve_free(e);
      }

      // --- Segment
      {
        double u1 = real(0.0, 1.0), u2 = real(0.0, 1.0);
        if (u1 > u2) std::swap(u1, u2);
        if (u2 - u1 < 1e-3) u2 = std::min(1.0, u1 + 0.1);
        kw_bezier_curve* sg = nullptr;
        if (kw_bezier_curve_segment(c, u1, u2, &sg) != KW_STATUS_OK) return 1;
        Handle(Geom_BezierCurve) os = Handle(Geom_BezierCurve)::DownCast(occ->Copy());
        os->Segment(u1, u2);
        double m = 0, mr = 0;
        for (int k = 0; k <= 32; ++k) {
          const double t = k / 32.0;
          double p[3];
          gp_Pnt q;
          if (kw_bezier_curve_evaluate(sg, t, p, 3) != KW_STATUS_OK) return 1;
          os->D0(t, q);
          double dd[3] = {p[0] - q.X(), p[1] - q.Y(), p[2] - q.Z()};
          m = std::max(m, norm3(dd));
          long double ref[3];
          reference(hl, n, (long double)u1 + ((long double)u2 - (long double)u1) * t, 0, ref);
          double dr[3] = {p[0] - double(ref[0]), p[1] - double(ref[1]), p[2] - double(ref[2])};
          mr = std::max(mr, norm3(dr));
        }
        seg_ref.add(mr / s);
        require(mr <= 1e-12 * s, "kw Segment vs reference", ci, mr, 1e-12 * s);
        by_degree_seg[n] = std::max(by_degree_seg[n], m / s);
        if (n <= OCCT_EXACT_DEGREE) {
          seg.add(m / s);
          require(m <= 1e-12 * s, "kw Segment vs OCCT", ci, m, 1e-12 * s);
        }
        kw_bezier_curve_free(sg);
      }
    } catch (const Standard_Failure& ex) {
      std::fprintf(stderr, "OCCT exception on curve %d: %s\n", ci, ex.GetMessageString());
      kw_bezier_curve_free(c);
      return 1;
    }
    kw_bezier_curve_free(c);
  }

  std::printf("Bezier cross-check: %d curves (%d rational), degrees 1..25, seed %llu\n\n", curves,
              rational_count, seed);
  std::printf("| quantity | max | samples |\n|---|---|---|\n");
  for (const Maximum& m : d_rel) std::printf("| %s | %.3e | %ld |\n", m.name, m.value, m.count);
  for (const Maximum* m : {&d_occt, &inc_p, &inc_w, &seg_ref, &seg}) std::printf("| %s | %.3e | %ld |\n", m->name, m->value, m->count);
  std::printf("\nBy degree (relative derivative distances over k = 0..4; Segment distances / s):\n\n");
  std::printf("| degree | kw vs ref | OCCT vs ref | kw vs OCCT | kw vs OCCT Segment |\n|---|---|---|---|---|\n");
  for (int n = 1; n <= 25; ++n)
    std::printf("| %d | %.2e | %.2e | %.2e | %.2e |\n", n, by_degree_kw[n], by_degree_occt[n], by_degree_d[n],
                by_degree_seg[n]);
  if (failures) {
    std::fprintf(stderr, "%d violations\n", failures);
    return 1;
  }
  std::printf("\nall checks passed\n");
  return 0;
}
