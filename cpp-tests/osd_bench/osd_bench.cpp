// Subdivision benchmark, knotwork (C ABI) against OpenSubdiv (Far, CPU, double), on generated
// closed meshes: torus grids of quads (catmark) and the same grids triangulated (loop).
//
//   osd_bench JOB LIB SCHEME FACES LEVEL [REPS]   one case, one library, printed as a RESULT line
//   osd_bench touch MIB [REPS]                    fresh and reused memory write rates (GB/s)
//   osd_bench --quick                             every job on tiny meshes, both libraries, results
//                                                 compared (the ctest; no timing is asserted)
//
// JOB is one of
//   refine    topology refinement to LEVEL + interpolation of the positions to LEVEL
//             (kw_subdiv_refiner_new + kw_subdiv_refiner_interpolate; TopologyRefinerFactory::
//             Create + RefineUniform + PrimvarRefinerReal<double>::Interpolate level by level);
//             extra_s is the topology part alone (the refiner, base level included), best of
//             the repetitions
//   stencils  the stencil table of LEVEL over the base vertices, refiner built beforehand
//             (kw_subdiv_stencil_table_new; the raw-array two-call read kw_subdiv_refiner_stencils,
//             which builds the table twice and copies it, is reported separately as extra_s;
//             StencilTableFactoryReal<double>::Create, last level only, factorized)
//   apply     the table applied to the base positions (kw_subdiv_stencil_table_apply;
//             StencilTableReal<double>::UpdateValues), plus the time to stream that library's
//             table from memory once (extra_s: the bound of a sparse product)
// LIB is kw or osd, SCHEME catmark or loop. The first repetition runs on fresh buffers (their
// pages fault in), the others reuse them; both times are printed. knotwork's thread count is
// rayon's (RAYON_NUM_THREADS); OpenSubdiv's Far is single-threaded. Peak memory is the process's
// ru_maxrss, so scripts/bench-subdiv.sh runs every case in a fresh process.
//
// RESULT job lib scheme faces level out_vertices first_s best_s maxrss_kib extra_s table_bytes
#include "osd_common.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

using namespace osdb;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

long maxrss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

struct Timing {
  double first = 0, best = INFINITY, extra = 0;
  size_t out_vertices = 0, table_bytes = 0;
  long rss_kib = 0;  // peak memory of the timed job, when measured before extra work
  std::vector<double> result;  // output points (kept for --quick comparisons)
  void add(double t, int rep) {
    if (rep == 0) first = t;
    best = std::min(best, t);
  }
};

// Total vertices of levels 0..level of an OpenSubdiv refiner.
size_t osd_total_vertices(const Far::TopologyRefiner& r) {
  size_t n = 0;
  for (int l = 0; l <= r.GetMaxLevel(); ++l) n += static_cast<size_t>(r.GetLevel(l).GetNumVertices());
  return n;
}

Timing refine_osd(const Mesh& m, int level, int reps, bool keep) {
  Timing t;
  std::vector<Vec3> buf;
  for (int rep = 0; rep < reps; ++rep) {
    const double t0 = now();
    auto r = osd_refiner(m, level);
    t.extra = std::min(rep == 0 ? INFINITY : t.extra, now() - t0);
    buf.resize(osd_total_vertices(*r));  // allocated on the first repetition only
    std::memcpy(buf.data(), m.points.data(), m.points.size() * sizeof(double));
    Far::PrimvarRefinerReal<double> primvar(*r);
    Vec3* src = buf.data();
    for (int l = 1; l <= level; ++l) {
      Vec3* dst = src + r->GetLevel(l - 1).GetNumVertices();
      primvar.Interpolate(l, src, dst);
      src = dst;
    }
    t.add(now() - t0, rep);
    t.out_vertices = static_cast<size_t>(r->GetLevel(level).GetNumVertices());
    if (keep && rep == reps - 1) {
      const double* p = src->p;
      t.result.assign(p, p + 3 * t.out_vertices);
    }
  }
  return t;
}

Timing refine_kw(const Mesh& m, int level, int reps, bool keep) {
  Timing t;
  auto km = kw_mesh(m);
  std::unique_ptr<double[]> out;
  size_t out_len = 0;
  for (int rep = 0; rep < reps; ++rep) {
    const double t0 = now();
    kw_subdiv_refiner* r = kw_refiner(*km, level);
    t.extra = std::min(rep == 0 ? INFINITY : t.extra, now() - t0);
    kw_subdiv_level_info info{};
    kw_check(kw_subdiv_refiner_level_info(r, static_cast<size_t>(level), &info), "level_info");
    if (!out) {
      out_len = 3 * info.vertex_count;
      out.reset(new double[out_len]);  // uninitialized: pages fault in during the first run
    }
    kw_check(kw_subdiv_refiner_interpolate(r, static_cast<size_t>(level), 3, m.points.data(),
                                           m.points.size(), out.get(), out_len),
             "kw_subdiv_refiner_interpolate");
    t.add(now() - t0, rep);
    t.out_vertices = info.vertex_count;
    kw_subdiv_refiner_free(r);
  }
  if (keep) t.result.assign(out.get(), out.get() + out_len);
  return t;
}

Timing stencils_osd(const Mesh& m, int level, int reps) {
  Timing t;
  auto r = osd_refiner(m, level);
  for (int rep = 0; rep < reps; ++rep) {
    const double t0 = now();
    auto table = osd_stencils(*r, level);
    t.add(now() - t0, rep);
    t.out_vertices = static_cast<size_t>(table->GetNumStencils());
    t.table_bytes = table->GetSizes().size() * 4 + table->GetOffsets().size() * 4 +
                    table->GetControlIndices().size() * 4 + table->GetWeights().size() * 8;
  }
  return t;
}

Timing stencils_kw(const Mesh& m, int level, int reps) {
  Timing t;
  auto km = kw_mesh(m);
  kw_subdiv_refiner* r = kw_refiner(*km, level);
  for (int rep = 0; rep < reps; ++rep) {
    kw_subdiv_stencil_table* table = nullptr;
    const double t0 = now();
    kw_check(kw_subdiv_stencil_table_new(r, static_cast<size_t>(level), &table),
             "kw_subdiv_stencil_table_new");
    t.add(now() - t0, rep);
    size_t cv = 0, ns = 0, ne = 0;
    kw_check(kw_subdiv_stencil_table_sizes(table, &cv, &ns, &ne), "kw_subdiv_stencil_table_sizes");
    t.out_vertices = ns;
    t.table_bytes = (ns + 1) * 4 + ne * 12;
    kw_subdiv_stencil_table_free(table);
  }
  // The raw-array two-call read (kw_subdiv_refiner_stencils: builds the table twice, copies it),
  // after the peak memory of the handle path has been taken.
  t.rss_kib = maxrss_kib();
  const double t0 = now();
  KwStencils s = kw_stencils(r, level);
  t.extra = now() - t0;
  kw_subdiv_refiner_free(r);
  return t;
}

// Seconds to read a table's arrays once (best of 5): the memory-streaming bound of applying it.
template <class... Arrays>
double stream_time(const Arrays&... arrays) {
  double best = INFINITY;
  volatile double sink = 0;
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = now();
    double acc = 0;
    auto read = [&acc](const auto& v) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      T s{};
      for (const T& x : v) s += x;
      acc += static_cast<double>(s);
    };
    (read(arrays), ...);
    best = std::min(best, now() - t0);
    sink = sink + acc;
  }
  return best;
}

Timing apply_osd(const Mesh& m, int level, int reps, bool keep) {
  Timing t;
  auto r = osd_refiner(m, level);
  auto table = osd_stencils(*r, level);
  const size_t n = static_cast<size_t>(table->GetNumStencils());
  std::unique_ptr<double[]> dst(new double[3 * n]);
  const Vec3* src = reinterpret_cast<const Vec3*>(m.points.data());
  for (int rep = 0; rep < reps; ++rep) {
    const double t0 = now();
    table->UpdateValues(src, reinterpret_cast<Vec3*>(dst.get()));
    t.add(now() - t0, rep);
  }
  t.out_vertices = n;
  t.extra = stream_time(table->GetSizes(), table->GetControlIndices(), table->GetWeights());
  t.table_bytes = table->GetSizes().size() * 4 + table->GetOffsets().size() * 4 +
                  table->GetControlIndices().size() * 4 + table->GetWeights().size() * 8;
  if (keep) t.result.assign(dst.get(), dst.get() + 3 * n);
  return t;
}

Timing apply_kw(const Mesh& m, int level, int reps, bool keep) {
  Timing t;
  auto km = kw_mesh(m);
  kw_subdiv_refiner* r = kw_refiner(*km, level);
  kw_subdiv_stencil_table* table = nullptr;
  kw_check(kw_subdiv_stencil_table_new(r, static_cast<size_t>(level), &table), "table_new");
  kw_subdiv_refiner_free(r);
  size_t cv = 0, n = 0, ne = 0;
  kw_check(kw_subdiv_stencil_table_sizes(table, &cv, &n, &ne), "table_sizes");
  KwStencils s;  // a copy of the rows, only to time streaming them
  s.offsets.resize(n + 1);
  s.indices.resize(ne);
  s.weights.resize(ne);
  kw_check(kw_subdiv_stencil_table_arrays(table, s.offsets.data(), n + 1, s.indices.data(), ne,
                                          s.weights.data(), ne),
           "table_arrays");
  std::unique_ptr<double[]> dst(new double[3 * n]);
  for (int rep = 0; rep < reps; ++rep) {
    const double t0 = now();
    kw_check(kw_subdiv_stencil_table_apply(table, 3, m.points.data(), m.points.size(), dst.get(),
                                           3 * n),
             "kw_subdiv_stencil_table_apply");
    t.add(now() - t0, rep);
  }
  t.out_vertices = n;
  t.extra = stream_time(s.offsets, s.indices, s.weights);
  t.table_bytes = s.offsets.size() * 4 + s.indices.size() * 12;
  if (keep) {
    t.result.assign(dst.get(), dst.get() + 3 * n);
    // The raw-row entry point gives the same values.
    std::vector<double> raw(3 * n);
    kw_check(kw_subdiv_stencils_apply(cv, n, s.offsets.data(), s.indices.data(), s.weights.data(),
                                      ne, 3, m.points.data(), m.points.size(), raw.data(), raw.size()),
             "kw_subdiv_stencils_apply");
    if (raw != t.result) {
      std::printf("FAIL kw_subdiv_stencils_apply differs from kw_subdiv_stencil_table_apply\n");
      std::exit(1);
    }
  }
  kw_subdiv_stencil_table_free(table);
  return t;
}

Timing run(const std::string& job, const std::string& lib, const Mesh& m, int level, int reps,
           bool keep) {
  const bool kw = lib == "kw";
  if (job == "refine") return kw ? refine_kw(m, level, reps, keep) : refine_osd(m, level, reps, keep);
  if (job == "stencils") return kw ? stencils_kw(m, level, reps) : stencils_osd(m, level, reps);
  if (job == "apply") return kw ? apply_kw(m, level, reps, keep) : apply_osd(m, level, reps, keep);
  std::fprintf(stderr, "unknown job %s\n", job.c_str());
  std::exit(2);
}

void print(const std::string& job, const std::string& lib, const char* scheme, long faces,
           int level, const Timing& t) {
  std::printf("RESULT %s %s %s %ld %d %zu %.6f %.6f %ld %.6f %zu\n", job.c_str(), lib.c_str(),
              scheme, faces, level, t.out_vertices, t.first, t.best,
              t.rss_kib ? t.rss_kib : maxrss_kib(), t.extra,
              t.table_bytes);
}

int quick() {
  int failures = 0;
  for (const char* scheme : {"catmark", "loop"}) {
    const bool tri = std::strcmp(scheme, "loop") == 0;
    const Mesh m = torus_with_faces(2000, tri);
    for (int level = 1; level <= 2; ++level)
      for (const char* job : {"refine", "stencils", "apply"}) {
        const Timing a = run(job, "kw", m, level, 2, true), b = run(job, "osd", m, level, 2, true);
        print(job, "kw", scheme, static_cast<long>(m.counts.size()), level, a);
        print(job, "osd", scheme, static_cast<long>(m.counts.size()), level, b);
        bool same = a.out_vertices == b.out_vertices && a.result.size() == b.result.size();
        double worst = 0;
        for (size_t i = 0; same && i < a.result.size(); ++i)
          worst = std::max(worst, std::fabs(a.result[i] - b.result[i]));
        // Refined points are OpenSubdiv's bit for bit; so are the stencils and their application.
        if (!same || worst != 0.0) {
          std::printf("FAIL %s %s L%d: outputs differ (max %.3g)\n", job, scheme, level, worst);
          ++failures;
        }
      }
  }
  std::printf("%d failures\n", failures);
  return failures == 0 ? 0 : 1;
}

}  // namespace

// osd_bench touch MIB [REPS]: the rate at which this machine writes fresh memory (a new
// allocation of MIB MiB written once: its pages fault in) and reused memory (the same buffer
// written again, best of REPS), in GB/s. Any job that writes N fresh bytes takes at least
// N / fresh rate; BENCHMARKS.md compares the tables with that floor.
int touch(long mib, int reps) {
  const size_t n = static_cast<size_t>(mib) << 20;
  auto write_all = [](volatile unsigned char* p, size_t len) {
    for (size_t i = 0; i < len; i += 8) *reinterpret_cast<volatile uint64_t*>(p + i) = i;
  };
  double fresh = 0, warm = 1e30;
  {
    auto t0 = std::chrono::steady_clock::now();
    std::unique_ptr<unsigned char[]> buf(new unsigned char[n]);
    write_all(buf.get(), n);
    fresh = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (int r = 0; r < reps; ++r) {
      auto t1 = std::chrono::steady_clock::now();
      write_all(buf.get(), n);
      warm = std::min(warm, std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
    }
  }
  std::printf("TOUCH %ld MiB: fresh %.1f ms (%.2f GB/s), reused %.1f ms (%.2f GB/s)\n", mib, fresh * 1e3,
              static_cast<double>(n) / fresh / 1e9, warm * 1e3, static_cast<double>(n) / warm / 1e9);
  return 0;
}

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--quick") == 0) return quick();
  if (argc >= 3 && std::strcmp(argv[1], "touch") == 0) return touch(std::atol(argv[2]), argc > 3 ? std::atoi(argv[3]) : 3);
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s refine|stencils|apply kw|osd catmark|loop FACES LEVEL [REPS]\n"
                         "       %s --quick\n", argv[0], argv[0]);
    return 2;
  }
  const std::string job = argv[1], lib = argv[2], scheme = argv[3];
  const long faces = std::atol(argv[4]);
  const int level = std::atoi(argv[5]);
  const int reps = argc > 6 ? std::atoi(argv[6]) : 3;
  if ((lib != "kw" && lib != "osd") || (scheme != "catmark" && scheme != "loop") || faces < 8 ||
      level < 1 || level > 6 || reps < 1) {
    std::fprintf(stderr, "bad arguments\n");
    return 2;
  }
  const Mesh m = torus_with_faces(faces, scheme == "loop");
  const Timing t = run(job, lib, m, level, reps, false);
  print(job, lib, scheme.c_str(), static_cast<long>(m.counts.size()), level, t);
  return 0;
}
