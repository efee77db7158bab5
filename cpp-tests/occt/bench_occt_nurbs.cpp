// Benchmark: point evaluation of a cubic 3D NURBS curve (1000 control points, random weights in
// 0.5..2, random non-uniform clamped knots) at 10^6 parameters, in increasing order and shuffled.
//
//   knotwork  kw_nurbs_curve_evaluate_many, chunks of 8192 parameters (below the library's
//             parallel threshold of 16384, so this is the single-threaded batch path)
//   knotwork  kw_nurbs_curve_evaluate_many, one call with all 10^6 (parallel path, rayon; set
//             RAYON_NUM_THREADS to choose the thread count, default = number of CPUs)
//   knotwork  kw_nurbs_curve_evaluate, one call per point
//   OCCT      Geom_BSplineCurve::D0
//   OCCT      GeomAdaptor_Curve::D0 (evaluates through a per-span BSplCLib_Cache)
//
// Each measurement is the best of R repetitions (default 7), taken round-robin over the methods. Output: a markdown table of Mpts/s
// and the ratio to Geom_BSplineCurve::D0 on the same parameter order, then the largest
// difference between the knotwork and OCCT points.
//
// Usage: bench_occt_nurbs [repetitions (default 7)] [parameter count (default 1000000)]
// Not registered with ctest; build with the cpp-tests project and run by hand.

#include <knotwork.h>

#include <GeomAdaptor_Curve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <gp_Pnt.hxx>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

constexpr int kDegree = 3;
constexpr int kPoints = 1000;
constexpr size_t kChunk = 8192;

double seconds_once(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(t1 - t0).count();
}

void check(kw_status s, const char* what) {
  if (s != KW_STATUS_OK) {
    char buf[256] = {0};
    size_t needed = 0;
    kw_last_error_message(buf, sizeof buf, &needed);
    std::fprintf(stderr, "%s: %s %s\n", what, kw_status_str(s), buf);
    std::exit(2);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  const size_t count = argc > 2 ? static_cast<size_t>(std::max(1L, std::atol(argv[2]))) : 1000000;

  // The curve.
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = kPoints, p = kDegree;
  std::vector<double> gaps(static_cast<size_t>(n - p));
  double sum = 0;
  for (double& g : gaps) sum += (g = 0.2 + unit(rng));  // non-uniform, ratio up to 6
  std::vector<double> knots(static_cast<size_t>(p + 1), 0.0);
  double acc = 0;
  for (size_t i = 0; i + 1 < gaps.size(); ++i) knots.push_back((acc += gaps[i]) / sum);
  knots.insert(knots.end(), static_cast<size_t>(p + 1), 1.0);
  std::vector<double> pts(static_cast<size_t>(3 * n)), w(static_cast<size_t>(n));
  for (double& x : pts) x = 100.0 * unit(rng) - 50.0;
  for (double& x : w) x = 0.5 + 1.5 * unit(rng);

  kw_nurbs_curve* kc = nullptr;
  check(kw_nurbs_curve_new(3, p, knots.data(), knots.size(), pts.data(), static_cast<size_t>(n), w.data(), w.size(), &kc),
        "kw_nurbs_curve_new");

  Handle(Geom_BSplineCurve) oc;
  try {
    const int nk = n - p + 1;
    TColStd_Array1OfReal K(1, nk);
    TColStd_Array1OfInteger M(1, nk);
    for (int i = 0; i < nk; ++i) {
      K(i + 1) = knots[static_cast<size_t>(p + i)];
      M(i + 1) = (i == 0 || i == nk - 1) ? p + 1 : 1;
    }
    TColgp_Array1OfPnt P(1, n);
    TColStd_Array1OfReal W(1, n);
    for (int i = 0; i < n; ++i) {
      P(i + 1) = gp_Pnt(pts[static_cast<size_t>(3 * i)], pts[static_cast<size_t>(3 * i + 1)], pts[static_cast<size_t>(3 * i + 2)]);
      W(i + 1) = w[static_cast<size_t>(i)];
    }
    oc = new Geom_BSplineCurve(P, W, K, M, p);
  } catch (const Standard_Failure& e) {
    std::fprintf(stderr, "OCCT: %s\n", e.GetMessageString());
    return 2;
  }
  GeomAdaptor_Curve adaptor(oc);

  // Parameters: uniform random in [0, 1], sorted ("in order") and in random order.
  std::vector<double> sorted(count);
  for (double& t : sorted) t = unit(rng);
  sorted.front() = 0.0;
  sorted.back() = 1.0;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> shuffled = sorted;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);

  std::vector<double> out(3 * count), ref(3 * count);
  const char* rayon = std::getenv("RAYON_NUM_THREADS");
  std::printf("cubic rational 3D curve, %d control points, %zu parameters, best of %d; %u hardware threads, RAYON_NUM_THREADS=%s\n\n",
              n, count, reps, std::thread::hardware_concurrency(), rayon ? rayon : "(unset)");

  struct Method {
    const char* name;
    std::function<void(const std::vector<double>&)> run;
  };
  const std::vector<Method> methods = {
      {"knotwork evaluate_many, 8192-chunks (1 thread)",
       [&](const std::vector<double>& ts) {
         for (size_t i = 0; i < ts.size(); i += kChunk) {
           const size_t m = std::min(kChunk, ts.size() - i);
           check(kw_nurbs_curve_evaluate_many(kc, ts.data() + i, m, out.data() + 3 * i, 3 * m), "evaluate_many");
         }
       }},
      {"knotwork evaluate_many, one call (parallel)",
       [&](const std::vector<double>& ts) { check(kw_nurbs_curve_evaluate_many(kc, ts.data(), ts.size(), out.data(), out.size()), "evaluate_many"); }},
      {"knotwork evaluate, per point",
       [&](const std::vector<double>& ts) {
         for (size_t i = 0; i < ts.size(); ++i) check(kw_nurbs_curve_evaluate(kc, ts[i], out.data() + 3 * i, 3), "evaluate");
       }},
      {"OCCT Geom_BSplineCurve::D0",
       [&](const std::vector<double>& ts) {
         gp_Pnt q;
         for (size_t i = 0; i < ts.size(); ++i) {
           oc->D0(ts[i], q);
           out[3 * i] = q.X(), out[3 * i + 1] = q.Y(), out[3 * i + 2] = q.Z();
         }
       }},
      {"OCCT GeomAdaptor_Curve::D0 (cached)",
       [&](const std::vector<double>& ts) {
         gp_Pnt q;
         for (size_t i = 0; i < ts.size(); ++i) {
           adaptor.D0(ts[i], q);
           out[3 * i] = q.X(), out[3 * i + 1] = q.Y(), out[3 * i + 2] = q.Z();
         }
       }},
  };
  const size_t kOcctD0 = 3;

  struct Row {
    std::string method, order;
    double mpts, ratio;
  };
  std::vector<Row> rows;
  double max_diff[5] = {0, 0, 0, 0, 0};
  try {
    for (int o = 0; o < 2; ++o) {
      const std::vector<double>& ts = o == 0 ? sorted : shuffled;
      // Reference points (OCCT D0) for the agreement check.
      methods[kOcctD0].run(ts);
      ref = out;
      for (size_t m = 0; m < methods.size(); ++m) {
        methods[m].run(ts);  // warm-up, and the agreement check
        for (size_t i = 0; i < out.size(); ++i) max_diff[m] = std::max(max_diff[m], std::fabs(out[i] - ref[i]));
      }
      // Repetitions round-robin over the methods, so that a burst of load from other processes
      // does not hit all repetitions of one method; the best time of each is kept.
      std::vector<double> best(methods.size(), INFINITY);
      for (int r = 0; r < reps; ++r)
        for (size_t m = 0; m < methods.size(); ++m) best[m] = std::min(best[m], seconds_once([&] { methods[m].run(ts); }));
      std::vector<double> rate(methods.size());
      for (size_t m = 0; m < methods.size(); ++m) rate[m] = static_cast<double>(ts.size()) / best[m] / 1e6;
      for (size_t m = 0; m < methods.size(); ++m)
        rows.push_back({methods[m].name, o == 0 ? "in order" : "shuffled", rate[m], rate[m] / rate[kOcctD0]});
    }
  } catch (const Standard_Failure& e) {
    std::fprintf(stderr, "OCCT: %s\n", e.GetMessageString());
    return 2;
  }

  std::printf("| method | parameters | Mpts/s | vs OCCT D0 |\n|---|---|---:|---:|\n");
  for (const Row& r : rows) std::printf("| %s | %s | %.2f | %.2fx |\n", r.method.c_str(), r.order.c_str(), r.mpts, r.ratio);
  double size2 = 0;
  for (int d = 0; d < 3; ++d) {
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; ++i) lo = std::min(lo, pts[static_cast<size_t>(3 * i + d)]), hi = std::max(hi, pts[static_cast<size_t>(3 * i + d)]);
    size2 += (hi - lo) * (hi - lo);
  }
  std::printf("\nmax |coordinate difference| against OCCT Geom_BSplineCurve::D0 (control-polygon size %.1f):\n", std::sqrt(size2));
  for (size_t m = 0; m < methods.size(); ++m) std::printf("  %-48s %.3e\n", methods[m].name, max_diff[m]);
  kw_nurbs_curve_free(kc);
  return 0;
}
