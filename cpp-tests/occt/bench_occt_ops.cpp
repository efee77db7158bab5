// Benchmark: curve operations of knotwork against Open CASCADE, same process, on a cubic 3D NURBS
// curve with 1000 control points (random weights in 0.5..2, random non-uniform clamped knots):
//
//   refine 1000 knots    kw_nurbs_curve_refine (A5.4) and kw_nurbs_curve_refine_oslo with 1000
//                        random knots inside the domain (sorted), vs Geom_BSplineCurve::InsertKnots
//                        (the same knots, multiplicity 1, Add = true)
//   1000 single inserts  kw_nurbs_curve_insert_knot once per knot (each on the previous result, the
//                        knots in random order) vs Geom_BSplineCurve::InsertKnot in a loop
//   elevate by 2         kw_nurbs_curve_elevate_degree(2) vs Geom_BSplineCurve::IncreaseDegree(5)
//
// OCCT modifies its curve in place, so every OCCT run works on a fresh copy made before the clock
// starts; knotwork creates its result (and frees it after the clock stops). Each sample times a
// batch of runs long enough for the clock (>= ~20 ms); the reported time per operation is the best
// sample of R repetitions (default 7), taken round-robin over the methods so that a burst of load
// from other processes does not hit all repetitions of one method. Also printed: the largest
// distance between the knotwork and OCCT results, and between each result and the input, at 20000
// parameters, relative to the control-polygon size.
//
// Usage: bench_occt_ops [repetitions (7)]
// Not registered with ctest; build with the cpp-tests project and run by hand.

#include "bench_common.hpp"

#include <chrono>
#include <functional>
#include <thread>

namespace {

using kwo::KwCurve;
using kwo::Occt;
using kwo::Spline;
using kwo::Vec3;

constexpr int kDegree = 3;
constexpr int kPoints = 1000;
constexpr int kNewKnots = 1000;

using kwb::Method;
using kwb::now;

// The whole benchmark; OCCT and knotwork failures propagate as exceptions to main().
int bench(int reps) {
  kwo::Rng rng(4242);

  // The benchmark curve (bench_common.hpp), shared with bench_occt_geometry.
  const Spline s = kwb::bench_curve(rng, kDegree, kPoints);
  const double size = s.polygon_size();

  // The knots to insert: distinct, inside (0, 1), none equal to an existing knot.
  std::vector<double> shuffled;
  while (static_cast<int>(shuffled.size()) < kNewKnots) {
    const double u = rng.real(0.0, 1.0);
    if (u > 0 && u < 1 && s.multiplicity(u) == 0 && std::find(shuffled.begin(), shuffled.end(), u) == shuffled.end()) shuffled.push_back(u);
  }
  std::vector<double> sorted = shuffled;
  std::sort(sorted.begin(), sorted.end());

  const KwCurve kc = kwo::kw_build(s);
  const Occt oc = Occt::build(s);
  const Handle(Geom_BSplineCurve)& base = oc.curve3d();
  TColStd_Array1OfReal K(1, kNewKnots);
  TColStd_Array1OfInteger M(1, kNewKnots);
  for (int i = 1; i <= kNewKnots; ++i) {
    K(i) = sorted[static_cast<size_t>(i - 1)];
    M(i) = 1;
  }

  // Results of the last run of each method, for the agreement check.
  KwCurve kw_refined, kw_oslo, kw_inserted, kw_elevated;
  Handle(Geom_BSplineCurve) oc_refined, oc_inserted, oc_elevated;

  auto kw_timed = [](int count, KwCurve& keep, const std::function<kw_nurbs_curve*()>& op) {
    std::vector<kw_nurbs_curve*> out(static_cast<size_t>(count));
    const double t0 = now();
    for (auto& o : out) o = op();
    const double t = now() - t0;
    for (size_t i = 0; i + 1 < out.size(); ++i) kw_nurbs_curve_free(out[i]);
    keep.reset(out.back());
    return t;
  };
  auto occt_timed = [&](int count, Handle(Geom_BSplineCurve)& keep, const std::function<void(const Handle(Geom_BSplineCurve)&)>& op) {
    std::vector<Handle(Geom_BSplineCurve)> copies;
    for (int i = 0; i < count; ++i) copies.push_back(Handle(Geom_BSplineCurve)::DownCast(base->Copy()));
    const double t0 = now();
    for (const auto& c : copies) op(c);
    const double t = now() - t0;
    keep = copies.back();
    return t;
  };

  std::vector<Method> methods = {
      {"knotwork kw_nurbs_curve_refine", [&](int n) {
         return kw_timed(n, kw_refined, [&] {
           kw_nurbs_curve* r = nullptr;
           kwo::kw_check(kw_nurbs_curve_refine(kc.get(), sorted.data(), sorted.size(), &r), "refine");
           return r;
         });
       }},
      {"knotwork kw_nurbs_curve_refine_oslo", [&](int n) {
         return kw_timed(n, kw_oslo, [&] {
           kw_nurbs_curve* r = nullptr;
           kwo::kw_check(kw_nurbs_curve_refine_oslo(kc.get(), sorted.data(), sorted.size(), &r), "refine_oslo");
           return r;
         });
       }},
      {"OCCT InsertKnots", [&](int n) { return occt_timed(n, oc_refined, [&](const Handle(Geom_BSplineCurve)& c) { c->InsertKnots(K, M, 0.0, Standard_True); }); }},
      {"knotwork insert_knot x 1000", [&](int n) {
         return kw_timed(n, kw_inserted, [&] {
           kw_nurbs_curve* cur = nullptr;
           kwo::kw_check(kw_nurbs_curve_clone(kc.get(), &cur), "clone");
           for (double u : shuffled) {
             kw_nurbs_curve* next = nullptr;
             kwo::kw_check(kw_nurbs_curve_insert_knot(cur, u, 1, &next), "insert_knot");
             kw_nurbs_curve_free(cur);
             cur = next;
           }
           return cur;
         });
       }},
      {"OCCT InsertKnot x 1000", [&](int n) {
         return occt_timed(n, oc_inserted, [&](const Handle(Geom_BSplineCurve)& c) {
           for (double u : shuffled) c->InsertKnot(u, 1, 0.0, Standard_True);
         });
       }},
      {"knotwork elevate_degree(2)", [&](int n) {
         return kw_timed(n, kw_elevated, [&] {
           kw_nurbs_curve* r = nullptr;
           kwo::kw_check(kw_nurbs_curve_elevate_degree(kc.get(), 2, &r), "elevate_degree");
           return r;
         });
       }},
      {"OCCT IncreaseDegree(5)", [&](int n) { return occt_timed(n, oc_elevated, [&](const Handle(Geom_BSplineCurve)& c) { c->IncreaseDegree(kDegree + 2); }); }},
  };

  std::printf("cubic rational 3D curve, %d control points, %d knots inserted; best of %d round-robin repetitions; %u hardware threads\n\n",
              kPoints, kNewKnots, reps, std::thread::hardware_concurrency());
  kwb::run_round_robin(methods, reps, methods.size());

  // Agreement: 20000 parameters (the ends included).
  std::vector<double> ts;
  for (int i = 0; i <= 20000; ++i) ts.push_back(i == 20000 ? 1.0 : i / 20000.0);
  const std::vector<Vec3> input = kwo::kw_points(kc.get(), ts);
  auto diff = [&](const kw_nurbs_curve* k, const Handle(Geom_BSplineCurve)& o, double& kw_in, double& oc_in) {
    const std::vector<Vec3> a = kwo::kw_points(k, ts), b = Occt(o).values(ts);
    kw_in = kwo::max_distance(a, input) / size;
    oc_in = kwo::max_distance(b, input) / size;
    return kwo::max_distance(a, b) / size;
  };
  struct Row {
    const char* op;
    size_t kw, occt;
    const kw_nurbs_curve* k;
    const Handle(Geom_BSplineCurve)* o;
  };
  const Row rows[] = {
      {"refine, 1000 knots at once (A5.4)", 0, 2, kw_refined.get(), &oc_refined},
      {"refine, 1000 knots at once (Oslo)", 1, 2, kw_oslo.get(), &oc_refined},
      {"insert 1000 knots one at a time", 3, 4, kw_inserted.get(), &oc_inserted},
      {"elevate degree 3 -> 5", 5, 6, kw_elevated.get(), &oc_elevated},
  };
  std::printf("| operation | knotwork | OCCT | knotwork / OCCT (time) | max kw-OCCT / size | kw-input / size | OCCT-input / size |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    double kw_in = 0, oc_in = 0;
    const double d = diff(r.k, *r.o, kw_in, oc_in);
    std::printf("| %s | %.1f us | %.1f us | %.2f | %.2e | %.2e | %.2e |\n", r.op, methods[r.kw].best * 1e6, methods[r.occt].best * 1e6,
                methods[r.kw].best / methods[r.occt].best, d, kw_in, oc_in);
  }
  std::printf("\n(control-polygon size %.1f; batch sizes:", size);
  for (const Method& m : methods) std::printf(" %s %d,", m.name.c_str(), m.batch);
  std::printf(")\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return kwb::bench_main(argc, argv, bench); }
