// Cross-checks of knotwork's subdivision schemes against OpenMesh (libopenmesh-dev):
//   sqrt3      Sqrt3T               vs kw_subdiv_scheme_refine(KW_SUBDIV_SCHEME_SQRT3)
//   butterfly  ModifiedButterflyT   vs kw_subdiv_scheme_refine(KW_SUBDIV_SCHEME_BUTTERFLY)
//   loop       LoopT                vs kw_subdiv_refiner_* (Loop)
//   catmark    CatmullClarkT        vs kw_subdiv_refiner_* (Catmull-Clark)
//   differences  where the rules differ: OpenMesh ignores creases, and its Catmull-Clark
//              boundary vertex rule is 2/3 v + 1/6 (a + b), not OpenSubdiv's 3/4 v + 1/8 (a + b).
//
// Meshes are manifold (closed: icosahedron, a noisy icosphere, a triangulated torus with
// valence-5 and -7 vertices, a tetrahedron, an octahedron and a bipyramid with valence-12
// poles, cube, quad torus, a prism of triangles and quads; and an open
// triangle-lattice patch, where √3, butterfly and Loop with edge-only boundaries agree with
// OpenMesh's boundary rules too), built here, with
// valences far below 30 (OpenMesh's Loop reads past its weight table at valence >= 50). The
// two results are compared order-independently: every knotwork vertex is matched to one
// OpenMesh vertex by position through a spatial hash (a bijection, within 1e-12 of the
// bounding-box diagonal), then the faces, mapped through that matching and rotated to start
// at their smallest index, must be the same set of cyclic sequences (orientation included).
//   shape FILE.obj  the same comparisons on a mesh read from a file (tags ignored): √3,
//              butterfly and Loop on triangle meshes, Catmull-Clark on closed ones; skipped (77)
//              when OpenMesh cannot take the mesh as it is (non-manifold, isolated vertices,
//              valence 30 or more).
// Usage: test_openmesh_subdiv <sqrt3|butterfly|loop|catmark|differences> | shape FILE.obj

#include <knotwork.h>

#include "../osd/osd_obj.hpp"

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/CatmullClarkT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/ModifiedButterFlyT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/Sqrt3T.hh>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <map>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace {

struct Traits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<Traits>;

// A plain mesh: xyz per vertex, faces as index lists, infinitely sharp creases as pairs.
struct Mesh {
  std::vector<double> p;
  std::vector<std::vector<uint32_t>> faces;
  std::vector<std::array<uint32_t, 2>> creases;
  size_t vertex_count() const { return p.size() / 3; }
};

int failures = 0;

void check(bool ok, const std::string &what) {
  if (!ok) {
    std::printf("FAIL: %s\n", what.c_str());
    ++failures;
  }
}

// Deterministic noise in [-0.5, 0.5).
double noise(size_t i, size_t k) { return double((7 * i + 3 * k + (i * i) % 13) % 11) / 11.0 - 0.5; }

Mesh icosahedron() {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  m.p = {-1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t,
         0, -1, -t, 0, 1, -t, t, 0, -1, t, 0, 1, -t, 0, -1, -t, 0, 1};
  m.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  return m;
}

// The icosahedron split 1-to-4 `levels` times, projected to the unit sphere, with noise.
Mesh icosphere(int levels, double amount) {
  Mesh m = icosahedron();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      uint32_t v = uint32_t(m.vertex_count());
      for (int k = 0; k < 3; ++k) m.p.push_back(0.5 * (m.p[3 * a + k] + m.p[3 * b + k]));
      mid[key] = v;
      return v;
    };
    std::vector<std::vector<uint32_t>> faces;
    for (auto &f : m.faces) {
      uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      faces.push_back({f[0], a, c});
      faces.push_back({a, f[1], b});
      faces.push_back({c, b, f[2]});
      faces.push_back({a, b, c});
    }
    m.faces = faces;
  }
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    double r = std::sqrt(m.p[3 * i] * m.p[3 * i] + m.p[3 * i + 1] * m.p[3 * i + 1] +
                         m.p[3 * i + 2] * m.p[3 * i + 2]);
    for (int k = 0; k < 3; ++k) m.p[3 * i + k] = m.p[3 * i + k] / r + amount * noise(i, k);
  }
  return m;
}

// A bipyramid: a ring of n vertices (jittered) and two poles, 2n triangles; the poles have
// valence n, the ring vertices 4. n = 3 with the ring shrunk is a tetrahedron-like low-valence
// case; n = 12 puts valence 12 at the poles.
Mesh bipyramid(int n) {
  Mesh m;
  for (int i = 0; i < n; ++i) {
    double a = 2 * M_PI * i / n, r = 1.0 + 0.1 * noise(size_t(i), 0);
    m.p.insert(m.p.end(), {r * std::cos(a), r * std::sin(a), 0.1 * noise(size_t(i), 1)});
  }
  m.p.insert(m.p.end(), {0.05, -0.03, 1.2, -0.04, 0.02, -0.9});
  const uint32_t top = uint32_t(n), bottom = uint32_t(n + 1);
  for (int i = 0; i < n; ++i) {
    uint32_t a = uint32_t(i), b = uint32_t((i + 1) % n);
    m.faces.push_back({a, b, top});
    m.faces.push_back({b, a, bottom});
  }
  return m;
}

// A tetrahedron (every vertex of valence 3), slightly irregular.
Mesh tetrahedron() {
  Mesh m;
  m.p = {1.0, 1.1, 1.0, -1.0, -1.0, 1.05, -1.1, 1.0, -1.0, 1.0, -1.0, -0.95};
  m.faces = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return m;
}

// An n x m torus grid; triangulated with the diagonal flipped in a few cells (their corners
// get valence 5 and 7) or left as quads.
Mesh torus(int n, int m, bool triangles) {
  Mesh t;
  auto id = [&](int i, int j) { return uint32_t((j % m) * n + (i % n)); };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m, r = 1.0 + 0.05 * ((3 * i + 7 * j) % 5);
      t.p.insert(t.p.end(), {(2.5 + r * std::cos(v)) * std::cos(u), (2.5 + r * std::cos(v)) * std::sin(u),
                             r * std::sin(v)});
      uint32_t q[4] = {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
      if (!triangles) {
        t.faces.push_back({q[0], q[1], q[2], q[3]});
      } else if ((i % 4 == 1 && j % 3 == 1)) {
        t.faces.push_back({q[0], q[1], q[3]});
        t.faces.push_back({q[1], q[2], q[3]});
      } else {
        t.faces.push_back({q[0], q[1], q[2]});
        t.faces.push_back({q[0], q[2], q[3]});
      }
    }
  return t;
}

Mesh cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.p.insert(m.p.end(), {i & 1 ? 1.0 : -1.0, i & 2 ? 1.1 : -1.0, i & 4 ? 0.9 : -1.0});
  m.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return m;
}

Mesh prism() {
  Mesh m;
  m.p = {0, 0, 0, 1, 0, 0.1, 0.2, 1, 0, 0, 0.1, 1, 1.1, 0, 1.2, 0.3, 0.9, 1};
  m.faces = {{0, 2, 1}, {3, 4, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
  return m;
}

// An open n x m grid of quads on the graph of z = (i^2 + 2 j^3) / 20 (a boundary, corners of
// valence 2; no boundary vertex is the midpoint of its boundary neighbours).
Mesh quad_grid(int n, int m) {
  Mesh g;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i) g.p.insert(g.p.end(), {double(i), double(j), 0.05 * (i * i + 2 * j * j * j)});
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      uint32_t a = uint32_t(j * (n + 1) + i);
      g.faces.push_back({a, a + 1, a + uint32_t(n) + 2, a + uint32_t(n) + 1});
    }
  return g;
}

// An open patch of the triangle lattice, n x m parallelograms, with a wobble (a boundary).
Mesh lattice(int n, int m) {
  Mesh g;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i)
      g.p.insert(g.p.end(), {i + 0.5 * j + 0.1 * noise(i, j), j * 0.866 + 0.1 * noise(j, i), 0.2 * noise(i + j, i)});
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      uint32_t a = uint32_t(j * (n + 1) + i), up = a + uint32_t(n) + 1;
      g.faces.push_back({a, a + 1, up});
      g.faces.push_back({a + 1, up + 1, up});
    }
  return g;
}

double diagonal(const Mesh &m) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t i = 0; i < m.vertex_count(); ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], m.p[3 * i + k]);
      hi[k] = std::max(hi[k], m.p[3 * i + k]);
    }
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                   (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

// ---- OpenMesh ----

template <class M> M to_openmesh(const Mesh &m) {
  M om;
  std::vector<typename M::VertexHandle> vh;
  for (size_t i = 0; i < m.vertex_count(); ++i)
    vh.push_back(om.add_vertex(typename M::Point(m.p[3 * i], m.p[3 * i + 1], m.p[3 * i + 2])));
  for (auto &f : m.faces) {
    std::vector<typename M::VertexHandle> h;
    for (uint32_t v : f) h.push_back(vh[v]);
    om.add_face(h);
  }
  return om;
}

template <class M> Mesh from_openmesh(const M &om) {
  Mesh m;
  for (auto v : om.vertices()) {
    auto q = om.point(v);
    m.p.insert(m.p.end(), {q[0], q[1], q[2]});
  }
  for (auto f : om.faces()) {
    std::vector<uint32_t> face;
    for (auto v : om.fv_range(f)) face.push_back(uint32_t(v.idx()));
    m.faces.push_back(face);
  }
  return m;
}

template <class M, class S> Mesh openmesh(const Mesh &m, size_t levels) {
  M om = to_openmesh<M>(m);
  S subdivider;
  subdivider(om, levels);
  return from_openmesh(om);
}

// ---- knotwork ----

struct Desc {
  std::vector<uint32_t> counts, verts, crease_verts;
  std::vector<double> crease_sharpness;
  kw_subdiv_topology_desc d;
  explicit Desc(const Mesh &m) {
    std::memset(&d, 0, sizeof d);
    kw_subdiv_topology_desc_default(&d);
    for (auto &f : m.faces) {
      counts.push_back(uint32_t(f.size()));
      verts.insert(verts.end(), f.begin(), f.end());
    }
    for (auto &c : m.creases) {
      crease_verts.insert(crease_verts.end(), {c[0], c[1]});
      crease_sharpness.push_back(10.0);
    }
    d.vertex_count = m.vertex_count();
    d.face_count = counts.size();
    d.face_counts = counts.data();
    d.face_vertices = verts.data();
    d.crease_count = crease_sharpness.size();
    d.crease_vertices = crease_verts.data();
    d.crease_sharpness = crease_sharpness.data();
  }
};

std::string last_error() {
  char buf[512] = {0};
  size_t needed = 0;
  kw_last_error_message(buf, sizeof buf, &needed);
  return buf;
}

Mesh faces_from(const std::vector<uint32_t> &counts, const std::vector<uint32_t> &verts,
                std::vector<double> points) {
  Mesh out;
  out.p = std::move(points);
  size_t s = 0;
  for (uint32_t n : counts) {
    out.faces.emplace_back(verts.begin() + long(s), verts.begin() + long(s + n));
    s += n;
  }
  return out;
}

Mesh knotwork_scheme(const Mesh &m, uint32_t scheme, size_t levels) {
  Desc d(m);
  kw_subdiv_mesh *mesh = nullptr;
  if (kw_subdiv_scheme_refine(&d.d, scheme, levels, 3, m.p.data(), m.p.size(), &mesh) != KW_STATUS_OK) {
    std::printf("kw_subdiv_scheme_refine: %s\n", last_error().c_str());
    std::exit(2);
  }
  kw_subdiv_mesh_counts info;
  kw_subdiv_mesh_info(mesh, &info);
  std::vector<uint32_t> counts(info.face_count), verts(info.face_vertex_count);
  std::vector<double> points(info.vertex_count * 3);
  if (kw_subdiv_mesh_faces(mesh, counts.data(), counts.size(), verts.data(), verts.size()) != KW_STATUS_OK ||
      kw_subdiv_mesh_points(mesh, points.data(), points.size()) != KW_STATUS_OK) {
    std::printf("kw_subdiv_mesh getters: %s\n", last_error().c_str());
    std::exit(2);
  }
  kw_subdiv_mesh_free(mesh);
  return faces_from(counts, verts, points);
}

Mesh knotwork_refiner(const Mesh &m, uint32_t scheme, size_t levels) {
  Desc d(m);
  kw_subdiv_options o;
  kw_subdiv_options_default(&o);
  o.scheme = scheme;
  o.vtx_boundary = KW_VTX_BOUNDARY_EDGE_ONLY;
  kw_subdiv_refiner *r = nullptr;
  if (kw_subdiv_refiner_new(&d.d, &o, levels, &r) != KW_STATUS_OK) {
    std::printf("kw_subdiv_refiner_new: %s\n", last_error().c_str());
    std::exit(2);
  }
  kw_subdiv_level_info info;
  kw_subdiv_refiner_level_info(r, levels, &info);
  std::vector<uint32_t> counts(info.face_count), verts(info.face_vertex_count);
  std::vector<double> points(info.vertex_count * 3);
  if (kw_subdiv_refiner_level_faces(r, levels, counts.data(), counts.size(), verts.data(), verts.size()) !=
          KW_STATUS_OK ||
      kw_subdiv_refiner_interpolate(r, levels, 3, m.p.data(), m.p.size(), points.data(), points.size()) !=
          KW_STATUS_OK) {
    std::printf("kw_subdiv_refiner getters: %s\n", last_error().c_str());
    std::exit(2);
  }
  kw_subdiv_refiner_free(r);
  return faces_from(counts, verts, points);
}

// ---- comparison ----

double distance(const Mesh &a, size_t i, const Mesh &b, size_t j) {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += (a.p[3 * i + k] - b.p[3 * j + k]) * (a.p[3 * i + k] - b.p[3 * j + k]);
  return std::sqrt(s);
}

struct Match {
  bool ok = true;
  double max_distance = 0;  // largest distance of a matched pair, relative to the diagonal
  std::string why;
};

// Matches the vertices of `ours` to those of `ref` by position (bijectively, within tol of the
// diagonal) and compares the faces as cyclic sequences.
Match compare(const Mesh &ours, const Mesh &ref, double tol) {
  Match r;
  if (ours.vertex_count() != ref.vertex_count() || ours.faces.size() != ref.faces.size()) {
    r.ok = false;
    r.why = "counts differ: " + std::to_string(ours.vertex_count()) + "/" + std::to_string(ours.faces.size()) +
            " vs " + std::to_string(ref.vertex_count()) + "/" + std::to_string(ref.faces.size());
    return r;
  }
  const double diag = diagonal(ref), cell = 1e-6 * diag;
  using Key = std::tuple<long, long, long>;
  struct Hash {
    size_t operator()(const Key &k) const {
      return size_t(std::get<0>(k)) * 73856093u ^ size_t(std::get<1>(k)) * 19349663u ^
             size_t(std::get<2>(k)) * 83492791u;
    }
  };
  auto key = [&](const Mesh &m, size_t i, int dx, int dy, int dz) {
    return Key{long(std::floor(m.p[3 * i] / cell)) + dx, long(std::floor(m.p[3 * i + 1] / cell)) + dy,
               long(std::floor(m.p[3 * i + 2] / cell)) + dz};
  };
  std::unordered_map<Key, std::vector<size_t>, Hash> grid;
  for (size_t j = 0; j < ref.vertex_count(); ++j) grid[key(ref, j, 0, 0, 0)].push_back(j);
  std::vector<uint32_t> map(ours.vertex_count());
  std::vector<bool> used(ref.vertex_count(), false);
  for (size_t i = 0; i < ours.vertex_count(); ++i) {
    double best = 1e300;
    size_t arg = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(key(ours, i, dx, dy, dz));
          if (it == grid.end()) continue;
          for (size_t j : it->second) {
            double d = distance(ours, i, ref, j);
            if (d < best) best = d, arg = j;
          }
        }
    if (best > tol * diag || used[arg]) {
      r.ok = false;
      r.why = "vertex " + std::to_string(i) + " has no partner (nearest " + std::to_string(best / diag) + ")";
      return r;
    }
    used[arg] = true;
    map[i] = uint32_t(arg);
    r.max_distance = std::max(r.max_distance, best / diag);
  }
  auto canonical = [](std::vector<uint32_t> f) {
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
    return f;
  };
  std::vector<std::vector<uint32_t>> a, b;
  for (auto f : ours.faces) {
    for (auto &v : f) v = map[v];
    a.push_back(canonical(f));
  }
  for (auto &f : ref.faces) b.push_back(canonical(f));
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  if (a != b) {
    r.ok = false;
    r.why = "faces differ";
  }
  return r;
}

// Largest distance from a vertex of `a` to the nearest vertex of `b`, relative to b's diagonal.
double one_sided(const Mesh &a, const Mesh &b) {
  double worst = 0;
  for (size_t i = 0; i < a.vertex_count(); ++i) {
    double best = 1e300;
    for (size_t j = 0; j < b.vertex_count(); ++j) best = std::min(best, distance(a, i, b, j));
    worst = std::max(worst, best);
  }
  return worst / diagonal(b);
}

const double TOL = 1e-12;

void agree(const char *what, const char *mesh, size_t levels, const Mesh &ours, const Mesh &ref) {
  Match m = compare(ours, ref, TOL);
  std::printf("%-10s %-22s L%zu  V=%-6zu F=%-6zu max |ours - OpenMesh| / diag = %.3g %s\n", what, mesh, levels,
              ours.vertex_count(), ours.faces.size(), m.max_distance, m.ok ? "" : m.why.c_str());
  check(m.ok, std::string(what) + " " + mesh + " L" + std::to_string(levels) + ": " + m.why);
}

using Runner = std::function<Mesh(const Mesh &, size_t)>;

void run_all(const char *what, const std::vector<std::pair<const char *, Mesh>> &meshes, const Runner &ours,
             const Runner &ref) {
  for (auto &[name, mesh] : meshes)
    for (size_t levels = 1; levels <= 3; ++levels) agree(what, name, levels, ours(mesh, levels), ref(mesh, levels));
}

std::vector<std::pair<const char *, Mesh>> triangle_meshes() {
  return {{"icosahedron", icosahedron()},           {"noisy icosphere", icosphere(2, 0.05)},
          {"torus (valence 5/6/7)", torus(12, 9, true)}, {"open lattice", lattice(6, 5)},
          {"tetrahedron (valence 3)", tetrahedron()},  {"octahedron (valence 4)", bipyramid(4)},
          {"bipyramid (valence 12)", bipyramid(12)}};
}

namespace sub = OpenMesh::Subdivider::Uniform;

int test_sqrt3() {
  run_all(
      "sqrt3", triangle_meshes(), [](const Mesh &m, size_t l) { return knotwork_scheme(m, KW_SUBDIV_SCHEME_SQRT3, l); },
      openmesh<TriMesh, sub::Sqrt3T<TriMesh>>);
  return failures;
}

int test_butterfly() {
  run_all(
      "butterfly", triangle_meshes(),
      [](const Mesh &m, size_t l) { return knotwork_scheme(m, KW_SUBDIV_SCHEME_BUTTERFLY, l); },
      openmesh<TriMesh, sub::ModifiedButterflyT<TriMesh>>);
  return failures;
}

int test_loop() {
  run_all(
      "loop", triangle_meshes(), [](const Mesh &m, size_t l) { return knotwork_refiner(m, KW_SUBDIV_SCHEME_LOOP, l); },
      openmesh<TriMesh, sub::LoopT<TriMesh>>);
  return failures;
}

int test_catmark() {
  std::vector<std::pair<const char *, Mesh>> meshes = {
      {"cube", cube()}, {"quad torus", torus(8, 6, false)}, {"prism (tris + quads)", prism()}};
  run_all(
      "catmark", meshes, [](const Mesh &m, size_t l) { return knotwork_refiner(m, KW_SUBDIV_SCHEME_CATMARK, l); },
      openmesh<PolyMesh, sub::CatmullClarkT<PolyMesh>>);
  return failures;
}

int test_differences() {
  // Creases: OpenMesh has none, so its result is our smooth one and not our creased one.
  Mesh creased_cube = cube();
  creased_cube.creases = {{0, 1}, {1, 3}, {3, 2}, {2, 0}};  // the rim of face 0
  Mesh om = openmesh<PolyMesh, sub::CatmullClarkT<PolyMesh>>(creased_cube, 2);
  Mesh smooth = knotwork_refiner(cube(), KW_SUBDIV_SCHEME_CATMARK, 2);
  Mesh creased = knotwork_refiner(creased_cube, KW_SUBDIV_SCHEME_CATMARK, 2);
  Match same = compare(smooth, om, TOL);
  double d_om = one_sided(creased, om), d_smooth = one_sided(creased, smooth);
  std::printf("creased cube catmark L2: smooth ours vs OpenMesh %.3g (match %d); creased ours vs OpenMesh %.3g, "
              "vs smooth ours %.3g\n",
              same.max_distance, int(same.ok), d_om, d_smooth);
  check(same.ok, "smooth cube equals OpenMesh");
  check(d_om > 1e-2 && d_smooth > 1e-2, "creased cube differs from OpenMesh and from the smooth cube");
  for (uint32_t scheme : {KW_SUBDIV_SCHEME_SQRT3, KW_SUBDIV_SCHEME_BUTTERFLY}) {
    Mesh sphere = icosphere(1, 0.05);
    Mesh c = sphere;
    // The first face's three edges: a closed sharp triangle.
    auto &f = sphere.faces[0];
    c.creases = {{f[0], f[1]}, {f[1], f[2]}, {f[2], f[0]}};
    Mesh ref = scheme == KW_SUBDIV_SCHEME_SQRT3 ? openmesh<TriMesh, sub::Sqrt3T<TriMesh>>(sphere, 2)
                                                : openmesh<TriMesh, sub::ModifiedButterflyT<TriMesh>>(sphere, 2);
    Mesh s = knotwork_scheme(sphere, scheme, 2), k = knotwork_scheme(c, scheme, 2);
    Match m = compare(s, ref, TOL);
    double d = one_sided(k, ref);
    std::printf("creased icosphere %s L2: smooth ours vs OpenMesh %.3g (match %d); creased ours vs OpenMesh %.3g\n",
                scheme == KW_SUBDIV_SCHEME_SQRT3 ? "sqrt3" : "butterfly", m.max_distance, int(m.ok), d);
    check(m.ok && d > 1e-3, "creased icosphere differs from OpenMesh, smooth one agrees");
  }
  // Boundaries: OpenMesh's Catmull-Clark moves a boundary vertex to 2/3 v + 1/6 (a + b), ours
  // (OpenSubdiv's crease rule) to 3/4 v + 1/8 (a + b). After one level exactly the boundary
  // vertices' points differ, by 1/12 |a + b - 2 v| each.
  Mesh grid = quad_grid(4, 3);
  Mesh g_om = openmesh<PolyMesh, sub::CatmullClarkT<PolyMesh>>(grid, 1);
  Mesh g_kw = knotwork_refiner(grid, KW_SUBDIV_SCHEME_CATMARK, 1);
  const double diag = diagonal(g_om);
  size_t differing = 0, boundary = 2 * (4 + 3);
  double worst_other = 0, worst_rule = 0;
  for (size_t i = 0; i < g_kw.vertex_count(); ++i) {
    double best = 1e300;
    for (size_t j = 0; j < g_om.vertex_count(); ++j) best = std::min(best, distance(g_kw, i, g_om, j));
    if (best > TOL * diag) ++differing;
    else worst_other = std::max(worst_other, best / diag);
  }
  // The predicted OpenMesh position of each boundary vertex from ours: v_om = v_kw - 1/12 (a + b - 2 v).
  for (int j = 0; j <= 3; ++j)
    for (int i = 0; i <= 4; ++i) {
      if (i != 0 && i != 4 && j != 0 && j != 3) continue;
      // Neighbours along the boundary (corners have one in each direction).
      auto id = [](int x, int y) { return size_t(y * 5 + x); };
      size_t v = id(i, j), a, b;
      if (j == 0 || j == 3) {
        a = i > 0 ? id(i - 1, j) : id(i, j == 0 ? 1 : 2);
        b = i < 4 ? id(i + 1, j) : id(i, j == 0 ? 1 : 2);
      } else {
        a = id(i, j - 1);
        b = id(i, j + 1);
      }
      double pk[3], po[3];
      for (int k = 0; k < 3; ++k) {
        double lap = grid.p[3 * a + k] + grid.p[3 * b + k] - 2 * grid.p[3 * v + k];
        pk[k] = grid.p[3 * v + k] + lap / 8.0;
        po[k] = grid.p[3 * v + k] + lap / 6.0;
      }
      double best_k = 1e300, best_o = 1e300;
      for (size_t q = 0; q < g_kw.vertex_count(); ++q) {
        double dk = 0, dq = 0;
        for (int k = 0; k < 3; ++k) {
          dk += (g_kw.p[3 * q + k] - pk[k]) * (g_kw.p[3 * q + k] - pk[k]);
          dq += (g_om.p[3 * q + k] - po[k]) * (g_om.p[3 * q + k] - po[k]);
        }
        best_k = std::min(best_k, std::sqrt(dk));
        best_o = std::min(best_o, std::sqrt(dq));
      }
      worst_rule = std::max({worst_rule, best_k / diag, best_o / diag});
    }
  std::printf("open grid catmark L1: %zu points differ (boundary vertices: %zu), others agree to %.3g; boundary "
              "rules 3/4-1/8 (ours) and 2/3-1/6 (OpenMesh) hold to %.3g\n",
              differing, boundary, worst_other, worst_rule);
  check(differing == boundary, "exactly the boundary vertex points differ");
  check(worst_rule < TOL, "boundary vertex rules");
  return failures;
}

}  // namespace

// The vertices and faces of a shape file, read by the conformance harness's reader
// (osd_obj.hpp; tags are left out here).
bool read_obj(const std::string &path, Mesh &m) {
  kwosd::Shape s;
  try {
    s = kwosd::read_obj(path);
  } catch (const std::exception &e) {
    std::printf("%s\n", e.what());
    return false;
  }
  m.p = s.positions;
  size_t at = 0;
  for (int n : s.face_counts) {
    m.faces.emplace_back(s.face_vertices.begin() + long(at), s.face_vertices.begin() + long(at + size_t(n)));
    at += size_t(n);
  }
  return true;
}

// Whether OpenMesh takes every face of `m` as it is (manifold, consistently oriented), every
// vertex is on a face and no vertex has 30 or more edges.
bool openmesh_takes(const Mesh &m, bool &closed) {
  PolyMesh om;
  std::vector<PolyMesh::VertexHandle> vh;
  for (size_t i = 0; i < m.vertex_count(); ++i) vh.push_back(om.add_vertex(PolyMesh::Point(0, 0, 0)));
  for (auto &f : m.faces) {
    std::vector<PolyMesh::VertexHandle> h;
    for (uint32_t v : f) {
      // OpenMesh asserts on a face that names a vertex twice.
      if (v >= m.vertex_count() || std::count(f.begin(), f.end(), v) > 1) return false;
      h.push_back(vh[v]);
    }
    if (!om.add_face(h).is_valid()) return false;
  }
  closed = true;
  for (auto v : om.vertices()) {
    if (om.is_isolated(v) || om.valence(v) >= 30) return false;
    closed = closed && !om.is_boundary(v);
  }
  return true;
}

// Whether two vertices of `m` lie within `tol` of the diagonal of each other: matching the
// results by position is then ambiguous.
bool has_coincident(const Mesh &m, double tol) {
  const double eps = tol * diagonal(m);
  std::vector<size_t> order(m.vertex_count());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return m.p[3 * a] < m.p[3 * b]; });
  for (size_t i = 0; i < order.size(); ++i)
    for (size_t j = i + 1; j < order.size() && m.p[3 * order[j]] - m.p[3 * order[i]] <= eps; ++j)
      if (distance(m, order[i], m, order[j]) <= eps) return true;
  return false;
}

// Levels compared by `run_file`.
int compared = 0;

// `run_all` on one mesh, levels 1 to 3, leaving out the levels where OpenMesh's result has
// coincident vertices (said so, not counted as a failure).
void run_file(const char *what, const Mesh &m, const Runner &ours, const Runner &ref) {
  for (size_t levels = 1; levels <= 3; ++levels) {
    Mesh r = ref(m, levels);
    if (has_coincident(r, TOL)) {
      std::printf("%-10s file L%zu: coincident vertices, matching by position is ambiguous: not compared\n", what,
                  levels);
      continue;
    }
    agree(what, "file", levels, ours(m, levels), r);
    ++compared;
  }
}

int test_shape(const std::string &path) {
  Mesh m;
  if (!read_obj(path, m)) {
    std::printf("cannot read %s\n", path.c_str());
    return 2;
  }
  bool closed = false;
  if (!openmesh_takes(m, closed)) {
    std::printf("%s: not a mesh OpenMesh takes as it is (non-manifold, isolated vertices or valence >= 30): "
                "skipped\n",
                path.c_str());
    return 77;
  }
  const bool triangles = std::all_of(m.faces.begin(), m.faces.end(), [](auto &f) { return f.size() == 3; });
  if (triangles) {
    run_file(
        "sqrt3", m, [](const Mesh &x, size_t l) { return knotwork_scheme(x, KW_SUBDIV_SCHEME_SQRT3, l); },
        openmesh<TriMesh, sub::Sqrt3T<TriMesh>>);
    run_file(
        "butterfly", m,
        [](const Mesh &x, size_t l) { return knotwork_scheme(x, KW_SUBDIV_SCHEME_BUTTERFLY, l); },
        openmesh<TriMesh, sub::ModifiedButterflyT<TriMesh>>);
    run_file(
        "loop", m, [](const Mesh &x, size_t l) { return knotwork_refiner(x, KW_SUBDIV_SCHEME_LOOP, l); },
        openmesh<TriMesh, sub::LoopT<TriMesh>>);
  }
  if (closed) {
    run_file(
        "catmark", m, [](const Mesh &x, size_t l) { return knotwork_refiner(x, KW_SUBDIV_SCHEME_CATMARK, l); },
        openmesh<PolyMesh, sub::CatmullClarkT<PolyMesh>>);
  }
  if (!triangles && !closed) {
    std::printf("%s: open and not all triangles: OpenMesh's Catmull-Clark boundary rule is not OpenSubdiv's "
                "(shown by `differences`): skipped\n",
                path.c_str());
    return 77;
  }
  if (failures == 0 && compared == 0) {
    std::printf("%s: nothing compared: skipped\n", path.c_str());
    return 77;
  }
  return failures;
}

int main(int argc, char **argv) {
  if (argc == 3 && std::strcmp(argv[1], "shape") == 0) {
    int f = test_shape(argv[2]);
    if (f == 0 || f == 77 || f == 2) {
      if (f == 0) std::printf("OK\n");
      return f;
    }
    std::printf("FAILED\n");
    return 1;
  }
  if (argc != 2) {
    std::printf("usage: %s sqrt3|butterfly|loop|catmark|differences\n", argv[0]);
    return 2;
  }
  std::string t = argv[1];
  int f = t == "sqrt3"       ? test_sqrt3()
          : t == "butterfly" ? test_butterfly()
          : t == "loop"      ? test_loop()
          : t == "catmark"   ? test_catmark()
          : t == "differences" ? test_differences()
                               : -1;
  if (f < 0) {
    std::printf("unknown test %s\n", argv[1]);
    return 2;
  }
  std::printf("%s\n", f == 0 ? "OK" : "FAILED");
  return f == 0 ? 0 : 1;
}
