// OBJ reader with OpenSubdiv tags for the OpenSubdiv conformance harness, written from the record
// table of shared/conformance/README.md and independent of knotwork's own reader (src/mesh), so
// that a bug in one does not hide in the other.
//
// Records: `v x y z`, `vt u v`, `f c1 c2 ...` with corners `v`, `v/t`, `v/t/n`, `v//n` (1-based,
// negative = relative to the records read so far), and tags `t name I/F/S ints floats strings`
// whose integers are 0-based. Every other record (comments, vn, s, g, o, usemtl, mtllib, and
// unknown tags such as the Hbr edits) is ignored. Numbers are read with strtod (double).
//
// The option numbers stored in `Shape` are Sdc's enum values, which are also the values of the
// knotwork C ABI (subdiv-abi-spec.md). The `interpolateboundary` tag is the one place where the
// file's number is not the enum's: tag 0 = NONE, 1 = EDGE_AND_CORNER, 2 = EDGE_ONLY.

#ifndef KW_OSD_OBJ_HPP
#define KW_OSD_OBJ_HPP

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace kwosd {

// The numbering of the knotwork ABI (KW_SUBDIV_SCHEME_*), which is NOT Sdc::SchemeType's
// (SCHEME_BILINEAR = 0, SCHEME_CATMARK = 1, SCHEME_LOOP = 2); osd_reference maps by name.
enum class Scheme { Catmark = 0, Loop = 1, Bilinear = 2 };

// Sdc::Options enum values.
enum : int { kVtxBoundaryNone = 0, kVtxBoundaryEdgeOnly = 1, kVtxBoundaryEdgeAndCorner = 2 };
enum : int { kFVarNone = 0, kFVarCornersOnly, kFVarCornersPlus1, kFVarCornersPlus2, kFVarBoundaries, kFVarAll };
enum : int { kCreaseUniform = 0, kCreaseChaikin = 1 };
enum : int { kTriSubCatmark = 0, kTriSubSmooth = 1 };

struct Shape {
  std::string name;  // file stem, e.g. "catmark_cube"
  Scheme scheme = Scheme::Catmark;
  std::vector<double> positions;  // 3 per vertex
  std::vector<double> uvs;        // 2 per `vt`
  std::vector<int> face_counts;
  std::vector<int> face_vertices;  // 0-based, sum(face_counts)
  std::vector<int> face_uvs;       // per corner, 0-based, -1 where the corner has no `t`
  std::vector<int> crease_pairs;   // 2 per crease
  std::vector<double> crease_sharpness;
  std::vector<int> corner_vertices;
  std::vector<double> corner_sharpness;
  std::vector<int> holes;
  int vtx_boundary = kVtxBoundaryEdgeOnly;
  int fvar_linear = kFVarAll;
  int creasing = kCreaseUniform;
  int tri_sub = kTriSubCatmark;
  // Not part of the file format: set by the harness (osd_conformance lefthanded), which hands
  // the faces to both engines as clockwise (Far::TopologyDescriptor::isLeftHanded).
  bool left_handed = false;

  int vertex_count() const { return static_cast<int>(positions.size() / 3); }
  int face_count() const { return static_cast<int>(face_counts.size()); }
  int uv_count() const { return static_cast<int>(uvs.size() / 2); }
  // README: a face-varying channel exists when there are `vt` records and every corner has a `t`.
  bool has_fvar() const {
    if (uvs.empty() || face_uvs.empty()) return false;
    for (int t : face_uvs)
      if (t < 0) return false;
    return true;
  }
};

namespace detail {

inline std::vector<std::string> split_ws(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

class ParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Reader {
  std::string where;  // "file:line"

  [[noreturn]] void fail(const std::string& msg) const { throw ParseError(where + ": " + msg); }

  double real(const std::string& s) const {
    const char* b = s.c_str();
    char* e = nullptr;
    errno = 0;
    double v = std::strtod(b, &e);
    if (e == b || *e != '\0' || errno == ERANGE || !std::isfinite(v)) fail("not a finite number: '" + s + "'");
    return v;
  }

  long integer(const std::string& s) const {
    const char* b = s.c_str();
    char* e = nullptr;
    errno = 0;
    long v = std::strtol(b, &e, 10);
    if (e == b || *e != '\0' || errno == ERANGE) fail("not an integer: '" + s + "'");
    return v;
  }

  // OBJ reference: 1-based, or negative relative to the `count` records read so far.
  int obj_index(const std::string& s, int count, const char* what) const {
    long v = integer(s);
    long i = v > 0 ? v - 1 : count + v;
    if (v == 0 || i < 0 || i >= count)
      fail(std::string(what) + " index " + s + " out of range (" + std::to_string(count) + " defined so far)");
    return static_cast<int>(i);
  }
};

// One value for all items or one per item.
inline double pick(const std::vector<double>& values, size_t i) { return values.size() == 1 ? values[0] : values[i]; }

}  // namespace detail

inline Scheme scheme_from_name(const std::string& name) {
  if (name.rfind("bilinear_", 0) == 0) return Scheme::Bilinear;
  if (name.rfind("catmark_", 0) == 0) return Scheme::Catmark;
  if (name.rfind("loop_", 0) == 0) return Scheme::Loop;
  throw std::runtime_error("shape name '" + name + "' has none of the prefixes bilinear_, catmark_, loop_");
}

inline const char* scheme_name(Scheme s) {
  switch (s) {
    case Scheme::Catmark: return "catmark";
    case Scheme::Loop: return "loop";
    case Scheme::Bilinear: return "bilinear";
  }
  return "?";
}

// Parses OBJ text; `name` gives the scheme (by prefix) and `file` is only used in messages.
inline Shape parse_obj(const std::string& text, const std::string& name, const std::string& file) {
  Shape s;
  s.name = name;
  s.scheme = scheme_from_name(name);
  detail::Reader r;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    r.where = file + ":" + std::to_string(lineno);
    std::vector<std::string> w = detail::split_ws(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& kind = w[0];
    if (kind == "v") {
      if (w.size() < 4) r.fail("'v' needs 3 coordinates");
      for (int k = 1; k <= 3; ++k) s.positions.push_back(r.real(w[k]));
    } else if (kind == "vt") {
      if (w.size() < 3) r.fail("'vt' needs 2 coordinates");
      for (int k = 1; k <= 2; ++k) s.uvs.push_back(r.real(w[k]));
    } else if (kind == "f") {
      if (w.size() < 4) r.fail("a face needs at least 3 corners");
      for (size_t k = 1; k < w.size(); ++k) {
        const std::string& c = w[k];
        size_t a = c.find('/');
        std::string vs = c.substr(0, a);
        std::string ts;
        if (a != std::string::npos) {
          size_t b = c.find('/', a + 1);
          ts = c.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
          if (b != std::string::npos && c.find('/', b + 1) != std::string::npos) r.fail("bad corner '" + c + "'");
        }
        s.face_vertices.push_back(r.obj_index(vs, s.vertex_count(), "vertex"));
        s.face_uvs.push_back(ts.empty() ? -1 : r.obj_index(ts, s.uv_count(), "vt"));
      }
      s.face_counts.push_back(static_cast<int>(w.size() - 1));
    } else if (kind == "t") {
      if (w.size() < 3) r.fail("a tag needs a name and I/F/S counts");
      const std::string& tag = w[1];
      int ni = 0, nf = 0, ns = 0;
      {
        std::vector<std::string> parts;
        std::string p;
        std::istringstream cs(w[2]);
        while (std::getline(cs, p, '/')) parts.push_back(p);
        if (parts.size() != 3) r.fail("tag counts must be I/F/S, got '" + w[2] + "'");
        ni = static_cast<int>(r.integer(parts[0]));
        nf = static_cast<int>(r.integer(parts[1]));
        ns = static_cast<int>(r.integer(parts[2]));
        if (ni < 0 || nf < 0 || ns < 0) r.fail("negative tag count");
      }
      if (w.size() != static_cast<size_t>(3 + ni + nf + ns))
        r.fail("tag '" + tag + "' announces " + std::to_string(ni + nf + ns) + " arguments, has " +
               std::to_string(w.size() - 3));
      std::vector<long> ints;
      std::vector<double> reals;
      std::vector<std::string> strs;
      for (int k = 0; k < ni; ++k) ints.push_back(r.integer(w[3 + k]));
      for (int k = 0; k < nf; ++k) reals.push_back(r.real(w[3 + ni + k]));
      for (int k = 0; k < ns; ++k) strs.push_back(w[3 + ni + nf + k]);
      auto int_at = [&](size_t k) { return static_cast<int>(ints[k]); };
      if (tag == "crease") {
        if (ni < 2 || ni % 2 != 0) r.fail("crease needs 2k vertex indices");
        size_t k = static_cast<size_t>(ni / 2);
        if (!(nf == 1 || static_cast<size_t>(nf) == k)) r.fail("crease needs 1 or k sharpness values");
        for (size_t e = 0; e < k; ++e) {
          s.crease_pairs.push_back(int_at(2 * e));
          s.crease_pairs.push_back(int_at(2 * e + 1));
          s.crease_sharpness.push_back(detail::pick(reals, e));
        }
      } else if (tag == "corner") {
        if (ni < 1 || !(nf == 1 || nf == ni)) r.fail("corner needs k vertices and 1 or k sharpness values");
        for (int e = 0; e < ni; ++e) {
          s.corner_vertices.push_back(int_at(e));
          s.corner_sharpness.push_back(detail::pick(reals, static_cast<size_t>(e)));
        }
      } else if (tag == "hole") {
        for (int e = 0; e < ni; ++e) s.holes.push_back(int_at(e));
      } else if (tag == "interpolateboundary") {
        if (ni != 1) r.fail("interpolateboundary needs 1 integer");
        switch (ints[0]) {
          case 0: s.vtx_boundary = kVtxBoundaryNone; break;
          case 1: s.vtx_boundary = kVtxBoundaryEdgeAndCorner; break;
          case 2: s.vtx_boundary = kVtxBoundaryEdgeOnly; break;
          default: r.fail("interpolateboundary value must be 0, 1 or 2");
        }
      } else if (tag == "facevaryinginterpolateboundary") {
        if (ni != 1 || ints[0] < 0 || ints[0] > 5) r.fail("facevaryinginterpolateboundary needs 1 integer in 0..5");
        s.fvar_linear = int_at(0);
      } else if (tag == "creasemethod") {
        if (ns != 1) r.fail("creasemethod needs 1 word");
        if (strs[0] == "normal") s.creasing = kCreaseUniform;
        else if (strs[0] == "chaikin") s.creasing = kCreaseChaikin;
        else r.fail("creasemethod must be 'normal' or 'chaikin'");
      } else if (tag == "smoothtriangles") {
        if (ns != 1) r.fail("smoothtriangles needs 1 word");
        if (strs[0] == "catmark") s.tri_sub = kTriSubCatmark;
        else if (strs[0] == "smooth") s.tri_sub = kTriSubSmooth;
        else r.fail("smoothtriangles must be 'catmark' or 'smooth'");
      }
      // Other tags (facevaryingpropagatecorners, vertexedit, edgeedit, faceedit, ...) carry
      // nothing for Far and are ignored (README).
    }
    // vn, s, g, o, usemtl, mtllib and anything else: ignored.
  }
  if (s.scheme != Scheme::Catmark) s.tri_sub = kTriSubCatmark;  // only meaningful for catmark
  return s;
}

inline std::string file_stem(const std::string& path) {
  size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  size_t dot = base.rfind('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

inline Shape read_obj(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open " + path);
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_obj(ss.str(), file_stem(path), path);
}

// The checks OpenSubdiv does not do (it does not range-check): returns "" when the shape is valid,
// else a message naming the first problem. A vertex repeated within a face is NOT rejected:
// OpenSubdiv accepts such faces as non-manifold topology and the corpus has them
// (catmark_nonman_quadpole8/360: quads like 4 3 5 5; loop_nonman_edges: 67 67 67); see
// repeated_vertex_faces().
inline std::string validate(const Shape& s) {
  const int nv = s.vertex_count(), nf = s.face_count();
  size_t at = 0;
  for (int f = 0; f < nf; ++f) {
    int n = s.face_counts[f];
    if (n < 3) return "face " + std::to_string(f) + " has " + std::to_string(n) + " corners";
    if (s.scheme == Scheme::Loop && n != 3) return "loop face " + std::to_string(f) + " is not a triangle";
    for (int i = 0; i < n; ++i) {
      int v = s.face_vertices[at + i];
      if (v < 0 || v >= nv) return "face " + std::to_string(f) + " vertex out of range";
      int t = s.face_uvs[at + i];
      if (t >= s.uv_count()) return "face " + std::to_string(f) + " vt out of range";
    }
    at += static_cast<size_t>(n);
  }
  for (size_t i = 0; i < s.crease_pairs.size(); i += 2) {
    int a = s.crease_pairs[i], b = s.crease_pairs[i + 1];
    if (a < 0 || a >= nv || b < 0 || b >= nv || a == b) return "crease " + std::to_string(i / 2) + " vertices invalid";
    // The edge must exist (OpenSubdiv would warn and skip it; knotwork rejects it).
    bool found = false;
    size_t fa = 0;
    for (int f = 0; f < nf && !found; ++f) {
      int n = s.face_counts[f];
      for (int k = 0; k < n && !found; ++k) {
        int u = s.face_vertices[fa + k], w = s.face_vertices[fa + (k + 1) % n];
        found = (u == a && w == b) || (u == b && w == a);
      }
      fa += static_cast<size_t>(n);
    }
    if (!found) return "crease " + std::to_string(a) + "-" + std::to_string(b) + " is not an edge";
  }
  for (int v : s.corner_vertices)
    if (v < 0 || v >= nv) return "corner vertex " + std::to_string(v) + " out of range";
  for (int h : s.holes)
    if (h < 0 || h >= nf) return "hole face " + std::to_string(h) + " out of range";
  for (double x : s.crease_sharpness)
    if (!std::isfinite(x)) return "crease sharpness not finite";
  for (double x : s.corner_sharpness)
    if (!std::isfinite(x)) return "corner sharpness not finite";
  return "";
}

// Number of faces that name a vertex more than once (legal for OpenSubdiv, reported in the log).
inline int repeated_vertex_faces(const Shape& s) {
  int count = 0;
  size_t at = 0;
  for (int n : s.face_counts) {
    bool rep = false;
    for (int i = 0; i < n && !rep; ++i)
      for (int j = 0; j < i && !rep; ++j) rep = s.face_vertices[at + i] == s.face_vertices[at + j];
    count += rep ? 1 : 0;
    at += static_cast<size_t>(n);
  }
  return count;
}

}  // namespace kwosd

#endif
