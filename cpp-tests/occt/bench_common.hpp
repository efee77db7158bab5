// Shared pieces of the Open CASCADE benchmarks (bench_occt_ops, bench_occt_geometry): the
// benchmark curve, the timed method table with its best-of-R round-robin runner, and main().
#pragma once

#include "occt_common.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace kwb {

inline double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Method {
  std::string name;
  // Runs the operation `count` times and returns the seconds spent inside the timed region.
  std::function<double(int count)> run;
  int batch = 1;
  double best = INFINITY;  // seconds per operation
};

// Warm-up, then batch sizes so that each timed sample lasts >= ~20 ms (for the first
// `batched` methods; the others run once per sample), then `reps` samples taken round-robin
// over the methods so that a burst of load from other processes does not hit all repetitions
// of one method. Each method keeps its best time per operation.
inline void run_round_robin(std::vector<Method>& methods, int reps, size_t batched) {
  for (size_t i = 0; i < methods.size(); ++i) {
    Method& m = methods[i];
    const double once = m.run(1);
    m.batch = i < batched ? std::clamp(static_cast<int>(0.02 / std::max(once, 1e-7)), 1, 2000) : 1;
  }
  for (int r = 0; r < reps; ++r)
    for (Method& m : methods) m.best = std::min(m.best, m.run(m.batch) / m.batch);
}

// The benchmark curve: clamped rational 3D of `degree` with `points` control points, knot gaps
// 0.2..1.2 (ratio up to 6), coordinates in [-50, 50], weights 0.5..2, drawn from `rng`.
inline kwo::Spline bench_curve(kwo::Rng& rng, int degree, int points) {
  kwo::Spline s;
  s.dim = 3;
  s.degree = degree;
  s.rational = true;
  std::vector<double> gaps(static_cast<size_t>(points - degree));
  double sum = 0;
  for (double& g : gaps) sum += (g = rng.real(0.2, 1.2));
  s.knots.assign(static_cast<size_t>(degree + 1), 0.0);
  double acc = 0;
  for (size_t i = 0; i + 1 < gaps.size(); ++i) s.knots.push_back((acc += gaps[i]) / sum);
  s.knots.insert(s.knots.end(), static_cast<size_t>(degree + 1), 1.0);
  for (int i = 0; i < 3 * points; ++i) s.points.push_back(rng.real(-50, 50));
  for (int i = 0; i < points; ++i) s.weights.push_back(rng.real(0.5, 2.0));
  return s;
}

// main() of a benchmark: `bench(repetitions)` with the repetitions from argv[1] (default 7),
// reporting exceptions from either library.
inline int bench_main(int argc, char** argv, int (*bench)(int)) {
  try {
    return bench(argc > 1 ? std::max(1, std::atoi(argv[1])) : 7);
  } catch (const Standard_Failure& e) {
    std::fprintf(stderr, "%s\n", kwo::occt_what(e).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
  }
  return 2;
}

}  // namespace kwb
