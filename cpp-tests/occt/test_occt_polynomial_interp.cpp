// Cross-check of knotwork's polynomial interpolation against Open CASCADE 7.6 PLib
// (PLib::EvalLagrange and PLib::EvalCubicHermite, TKMath).
//
// Random data (fixed seed): degree 1..15 (2..16 nodes), nodes at Chebyshev-like positions
// cos(pi (k + 1/2 + j_k) / n) with jitters j_k in [-0.2, 0.2], scaled to [a, a + L] with
// a in [-10, 10], L = 10^[-1, 1], and put in random order; 3D values in [-s, s]^3, s = 10^[-2, 2].
// At 50 parameters spread over [a, a + L]:
//
//  - reference: the product form sum_j y_j prod_{k != j} (t - t_k) / (t_j - t_k) in long double.
//    Errors are relative to the largest |value| of the data.
//  - required: kw_lagrange_evaluate (barycentric) within 1e-14 of the reference;
//    kw_neville_evaluate and kw_aitken_evaluate within 1e-10 of it (tableau schemes accumulate
//    rounding through differences of their entries, which grow at high degree with nodes in
//    random order: about 1e-11 at degree 15 here, like PLib::EvalLagrange, a tableau too,
//    whose error is reported as info);
//  - required: all three within 1e-10 of PLib::EvalLagrange; a kw_neville handle after the last
//    push gives the value of kw_neville_evaluate exactly.
//  - required: a two-point kw_hermite_spline on [a, a + L] with random end tangents agrees with
//    PLib::EvalCubicHermite (value and first derivative) within 1e-12 (relative to the larger of
//    the data and derivative scales).
//
// Prints a markdown table of maxima; exits 1 on any violation or failure.
// Usage: test_occt_polynomial_interp [sets] [seed]   (defaults 300, 20261214)

#include "occt_common.hpp"

#include <PLib.hxx>

#include <cstdlib>

using kwo::Rng;

namespace {

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  long sets = 300;
  uint64_t seed = 20261214;
  if (!kwo::parse_sets_seed(argc, argv, sets, seed)) return 2;
  Rng rng(seed);
  kwo::Report report;
  const double pi = std::acos(-1.0);
  for (long c = 0; c < sets; ++c) {
    const int degree = rng.integer(1, 15), n = degree + 1;
    const double a = rng.real(-10.0, 10.0), len = rng.pow10(-1.0, 1.0), s = rng.pow10(-2.0, 2.0);
    std::vector<double> t(static_cast<size_t>(n)), y(static_cast<size_t>(3 * n));
    for (int k = 0; k < n; ++k) {
      const double u = std::cos(pi * (k + 0.5 + rng.real(-0.2, 0.2)) / n);
      t[static_cast<size_t>(k)] = a + len * 0.5 * (1.0 + u);
    }
    std::shuffle(t.begin(), t.end(), rng.engine());
    for (double& v : y) v = s * rng.real(-1.0, 1.0);
    const double scale = max_abs(y);
    char ctx[160];
    std::snprintf(ctx, sizeof ctx, "set %ld (seed %llu): degree %d", c, static_cast<unsigned long long>(seed), degree);
    const std::string op = "degree " + std::string(degree <= 5 ? "1-5" : degree <= 10 ? "6-10" : "11-15");
    std::vector<double> ts(50);
    for (size_t i = 0; i < ts.size(); ++i) ts[i] = a + len * (static_cast<double>(i) + 0.37) / static_cast<double>(ts.size());
    std::vector<double> kl(ts.size() * 3);
    kw_status st = kw_lagrange_evaluate(t.data(), y.data(), static_cast<size_t>(n), 3, ts.data(), ts.size(), kl.data(), kl.size());
    if (st != KW_STATUS_OK) {
      report.fail("kw_lagrange_evaluate", std::string(ctx) + ": " + kwo::kw_error(st));
      continue;
    }
    double e_lag = 0, e_nev = 0, e_ait = 0, r_lag = 0, r_nev = 0, r_ait = 0, r_occ = 0;
    for (size_t i = 0; i < ts.size(); ++i) {
      // PLib takes non-const references to the first elements of its arrays.
      std::vector<double> yv = y, tv = t, res(3);
      PLib::EvalLagrange(ts[i], 0, degree, 3, yv[0], tv[0], res[0]);
      double nv[3], ai[3];
      kwo::kw_check(kw_neville_evaluate(t.data(), y.data(), static_cast<size_t>(n), 3, ts[i], nv, 3), "kw_neville_evaluate");
      kwo::kw_check(kw_aitken_evaluate(t.data(), y.data(), static_cast<size_t>(n), 3, ts[i], ai, 3), "kw_aitken_evaluate");
      long double ref[3] = {0, 0, 0};
      for (int j = 0; j < n; ++j) {
        long double l = 1;
        for (int k = 0; k < n; ++k)
          if (k != j)
            l *= (static_cast<long double>(ts[i]) - t[static_cast<size_t>(k)]) /
                 (static_cast<long double>(t[static_cast<size_t>(j)]) - t[static_cast<size_t>(k)]);
        for (size_t d = 0; d < 3; ++d) ref[d] += l * y[static_cast<size_t>(3 * j) + d];
      }
      for (size_t d = 0; d < 3; ++d) {
        const double rd = static_cast<double>(ref[d]);
        r_lag = std::max(r_lag, std::fabs(kl[3 * i + d] - rd) / scale);
        r_nev = std::max(r_nev, std::fabs(nv[d] - rd) / scale);
        r_ait = std::max(r_ait, std::fabs(ai[d] - rd) / scale);
        r_occ = std::max(r_occ, std::fabs(res[d] - rd) / scale);
        e_lag = std::max(e_lag, std::fabs(kl[3 * i + d] - res[d]) / scale);
        e_nev = std::max(e_nev, std::fabs(nv[d] - res[d]) / scale);
        e_ait = std::max(e_ait, std::fabs(ai[d] - res[d]) / scale);
      }
      if (i == 0) {
        kw_neville* h = nullptr;
        kwo::kw_check(kw_neville_new(ts[i], 3, &h), "kw_neville_new");
        double out[3] = {0, 0, 0};
        for (int k = 0; k < n; ++k) kwo::kw_check(kw_neville_push(h, t[static_cast<size_t>(k)], &y[static_cast<size_t>(3 * k)], out, 3), "kw_neville_push");
        kw_neville_free(h);
        report.exact("neville handle", "last push = kw_neville_evaluate", out[0] == nv[0] && out[1] == nv[1] && out[2] == nv[2], false, ctx);
      }
    }
    report.add(op, "kw_lagrange_evaluate vs PLib::EvalLagrange", 1e-10, true, e_lag, false, ctx);
    report.add(op, "kw_neville_evaluate vs PLib::EvalLagrange", 1e-10, true, e_nev, false, ctx);
    report.add(op, "kw_aitken_evaluate vs PLib::EvalLagrange", 1e-10, true, e_ait, false, ctx);
    report.add(op, "kw_lagrange_evaluate vs long-double reference", 1e-14, true, r_lag, false, ctx);
    report.add(op, "kw_neville_evaluate vs long-double reference", 1e-10, true, r_nev, false, ctx);
    report.add(op, "kw_aitken_evaluate vs long-double reference", 1e-10, true, r_ait, false, ctx);
    report.add(op, "PLib::EvalLagrange vs long-double reference", 1e-10, false, r_occ, false, ctx);

    // Cubic Hermite on [a, a + len].
    std::vector<double> hp(6), hm(6);
    for (double& v : hp) v = s * rng.real(-1.0, 1.0);
    for (double& v : hm) v = s * rng.real(-1.0, 1.0) / len;
    const double params[2] = {a, a + len};
    kw_nurbs_curve* hc = nullptr;
    st = kw_hermite_spline(hp.data(), hm.data(), 2, 3, params, 2, &hc);
    if (st != KW_STATUS_OK) {
      report.fail("kw_hermite_spline", std::string(ctx) + ": " + kwo::kw_error(st));
      continue;
    }
    kwo::KwCurve hcu(hc);
    const double hscale = std::max(max_abs(hp), max_abs(hm) * len);
    double e_val = 0, e_der = 0;
    for (double u : ts) {
      std::vector<double> pv = hp, dv = hm, pa = {a, a + len}, res(6);
      PLib::EvalCubicHermite(u, 1, 3, pv[0], dv[0], pa[0], res[0]);
      double kd[6];
      kwo::kw_check(kw_nurbs_curve_derivatives(hc, u, 1, kd, 6), "kw_nurbs_curve_derivatives");
      for (size_t d = 0; d < 3; ++d) {
        e_val = std::max(e_val, std::fabs(kd[d] - res[d]) / hscale);
        e_der = std::max(e_der, std::fabs(kd[3 + d] - res[3 + d]) * len / hscale);
      }
    }
    report.add("hermite", "value vs PLib::EvalCubicHermite", 1e-12, true, e_val, false, ctx);
    report.add("hermite", "derivative vs PLib::EvalCubicHermite", 1e-12, true, e_der, false, ctx);
  }
  report.print();
  return report.violations() == 0 && report.failures() == 0 ? 0 : 1;
}
