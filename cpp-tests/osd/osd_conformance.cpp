// Per-shape conformance check of knotwork's subdivision against OpenSubdiv 3.5:
//   osd_conformance refine|limit|fvar|stencils SHAPE.obj
//   osd_conformance skip MESSAGE          (prints MESSAGE, exits with the ctest skip code)
// refine: levels 0..3, vertex/face counts, one-to-one vertex matching, positions, faces.
// limit:  Limit() positions and tangents of the level-3 vertices.
// fvar:   face-varying values and per-corner indices at every level and LimitFaceVarying; for the
//         `*fvar*` shapes also under each of the six FVarLinearInterpolation rules.
// stencils: the stencil tables of levels 1..3, entry for entry against Far::StencilTableFactory.
// lefthanded: the shape's faces handed to both engines as clockwise (left_handed /
//         isLeftHanded): refinement, face-varying data and limits as above. knotwork returns
//         faces in the input's winding, OpenSubdiv in its own (the first corner kept, the rest
//         reversed), so knotwork's faces are turned that way before they are compared.
//   osd_conformance cli SHAPE.obj KNOTWORK OUTDIR
// cli:    the command-line tool `KNOTWORK subdivide --levels 3 SHAPE.obj -o OUTDIR/...` (with the
//         shape's tags, with --limit, and with each option flag overriding its tag) read back and
//         compared with OpenSubdiv's level 3 (its limit with --limit) under the same options.
// When the installed knotwork.h lacks the C ABI a check needs (KW_OSD_HAVE_KNOTWORK_SUBDIV for
// vertex data, KW_OSD_HAVE_KNOTWORK_SUBDIV_FVAR for face-varying data; detected by CMake), the
// engine under test is OpenSubdiv itself on relabelled copies of the shape (so the matcher still
// runs over the corpus), and a passing check exits with the skip code: knotwork was not tested.

#include "osd_check.hpp"
#include "osd_obj.hpp"
#include "osd_permute.hpp"
#include "osd_reference.hpp"
#ifdef KW_OSD_HAVE_KNOTWORK_SUBDIV
#include "osd_knotwork.hpp"

#include <opensubdiv/far/stencilTableFactory.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace {

constexpr int kSkip = 77;  // SKIP_RETURN_CODE of the ctests
constexpr int kLevels = 3;

#ifdef KW_OSD_HAVE_KNOTWORK_SUBDIV
constexpr bool kHaveVertexAbi = true;
#else
constexpr bool kHaveVertexAbi = false;
#endif
#ifdef KW_OSD_HAVE_KNOTWORK_SUBDIV_FVAR
constexpr bool kHaveFVarAbi = true;
#else
constexpr bool kHaveFVarAbi = false;
#endif

const char* rule_name(int r) {
  static const char* n[] = {"NONE", "CORNERS_ONLY", "CORNERS_PLUS1", "CORNERS_PLUS2", "BOUNDARIES", "ALL"};
  return n[r];
}

// The engine under test: knotwork, or (self comparison) OpenSubdiv on a relabelled copy, with
// faces also reordered and rotated when `reorder_faces` (see osd_permute.hpp).
kwosd::Result engine(bool use_knotwork, const kwosd::Shape& s, int fvar_linear, bool reorder_faces) {
#ifdef KW_OSD_HAVE_KNOTWORK_SUBDIV
  if (use_knotwork) return kwosd::run_knotwork(s, kLevels, fvar_linear);
#else
  (void)use_knotwork;
#endif
  return kwosd::run_reference(kwosd::permuted(s, 0x5eed, reorder_faces), kLevels, fvar_linear);
}

#ifdef KW_OSD_HAVE_KNOTWORK_SUBDIV
// knotwork's stencil tables (kw_subdiv_refiner_stencils) against OpenSubdiv's
// Far::StencilTableFactoryReal<double> (last level only, factorized over the control vertices)
// at levels 1 to 3. knotwork numbers the refined vertices as OpenSubdiv does and merges a source
// into a row in order of first appearance as Far::StencilBuilder does, so the rows must be the
// same entry for entry: sizes, indices in order, weights bit for bit.
bool check_stencils(const kwosd::Shape& shape) {
  bool ok = true;
  for (int level = 1; level <= kLevels; ++level) {
    std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> ref = kwosd::create_reference_refiner(shape);
    ref->RefineUniform(OpenSubdiv::Far::TopologyRefiner::UniformOptions(level));
    OpenSubdiv::Far::StencilTableFactoryReal<double>::Options o;
    o.generateIntermediateLevels = false;
    o.generateControlVerts = false;
    o.generateOffsets = true;
    o.maxLevel = static_cast<unsigned>(level);
    std::unique_ptr<const OpenSubdiv::Far::StencilTableReal<double>> table(
        OpenSubdiv::Far::StencilTableFactoryReal<double>::Create(*ref, o));

    kwosd::KwTopology topo(shape);
    kwosd::KwRefiner r;
    KW_OSD_CHECK(kw_subdiv_refiner_new(&topo.desc, &topo.opt, static_cast<size_t>(level), r.out()));
    size_t n_off = 0, n_ent = 0;
    kw_status st = kw_subdiv_refiner_stencils(r.get(), static_cast<size_t>(level), nullptr, 0, nullptr, 0, nullptr, 0,
                                              &n_off, &n_ent);
    if (st != KW_STATUS_BUFFER_TOO_SMALL && st != KW_STATUS_OK) KW_OSD_CHECK(st);
    std::vector<uint32_t> offsets(n_off), indices(n_ent);
    std::vector<double> weights(n_ent);
    KW_OSD_CHECK(kw_subdiv_refiner_stencils(r.get(), static_cast<size_t>(level), offsets.data(), n_off,
                                            indices.data(), n_ent, weights.data(), n_ent, &n_off, &n_ent));
    const size_t n = static_cast<size_t>(table->GetNumStencils());
    if (n_off != n + 1) {
      std::printf("stencils %s L%d: %zu stencils, OpenSubdiv %zu  FAIL\n", shape.name.c_str(), level,
                  n_off - 1, n);
      ok = false;
      continue;
    }
    const std::vector<int>& sizes = table->GetSizes();
    const std::vector<OpenSubdiv::Far::Index>& osd_offsets = table->GetOffsets();
    const std::vector<OpenSubdiv::Far::Index>& osd_indices = table->GetControlIndices();
    const std::vector<double>& osd_weights = table->GetWeights();
    size_t bad_rows = 0, first_bad = n;
    double worst = 0;
    for (size_t i = 0; i < n; ++i) {
      const size_t a = offsets[i], m = offsets[i + 1] - offsets[i];
      const size_t b = static_cast<size_t>(osd_offsets[i]);
      bool same = m == static_cast<size_t>(sizes[i]);
      for (size_t k = 0; same && k < m; ++k) {
        same = indices[a + k] == static_cast<uint32_t>(osd_indices[b + k]);
        if (same) worst = std::max(worst, std::fabs(weights[a + k] - osd_weights[b + k]));
        same = same && weights[a + k] == osd_weights[b + k];
      }
      if (!same) {
        ++bad_rows;
        first_bad = std::min(first_bad, i);
      }
    }
    std::printf("stencils %s L%d: %zu stencils, %zu entries, %zu rows differ (first %zd), largest weight "
                "difference %.3g  %s\n",
                shape.name.c_str(), level, n, n_ent, bad_rows, bad_rows ? static_cast<ptrdiff_t>(first_bad) : -1,
                worst, bad_rows ? "FAIL" : "PASS");
    ok = ok && bad_rows == 0;
  }
  return ok;
}
#endif

// One set of options for the command-line tool: its flags, the options OpenSubdiv gets for the
// same job (the shape with the flag's option in place of its tag), and whether the tool also
// runs with --limit under them (compared with the limits of the same reference).
struct CliRun {
  std::string flags;
  kwosd::Shape options;
  bool with_limit;
};

// The runs of `check_cli`: the tags alone (also with --limit), and every option flag set to a
// value other than the tag's (all six face-varying rules on shapes with face-varying data).
std::vector<CliRun> cli_runs(const kwosd::Shape& shape) {
  static const char* const boundary[] = {"none", "edge", "edge-and-corner"};
  static const char* const creasing[] = {"uniform", "chaikin"};
  static const char* const tri_sub[] = {"catmark", "smooth"};
  static const char* const fvar[] = {"none", "corners-only", "corners-plus1", "corners-plus2", "boundaries", "all"};
  std::vector<CliRun> runs = {{"", shape, true}};
  kwosd::Shape s = shape;
  s.vtx_boundary = (shape.vtx_boundary + 1) % 3;
  runs.push_back({std::string("--boundary ") + boundary[s.vtx_boundary], s, false});
  s = shape;
  s.creasing = 1 - shape.creasing;
  runs.push_back({std::string("--crease-method ") + creasing[s.creasing], s, false});
  if (shape.scheme == kwosd::Scheme::Catmark) {
    s = shape;
    s.tri_sub = 1 - shape.tri_sub;
    runs.push_back({std::string("--tri-sub ") + tri_sub[s.tri_sub], s, false});
  }
  if (shape.has_fvar()) {
    for (int rule = 0; rule < 6; ++rule) {
      s = shape;
      s.fvar_linear = rule;
      runs.push_back({std::string("--fvar ") + fvar[rule], s, false});
    }
  }
  return runs;
}

// The tool's output file as a level: every vertex, the faces written (holes are left out, as in
// the results) and the `vt` values with their per-corner indices (values without corners when
// every face is a hole, e.g. under --boundary none on an open mesh).
kwosd::LevelData cli_level(const std::string& out) {
  kwosd::Shape o = kwosd::read_obj(out);
  kwosd::LevelData d;
  d.vertex_count = o.vertex_count();
  d.positions = o.positions;
  d.face_counts = o.face_counts;
  d.face_vertices = o.face_vertices;
  if (!o.uvs.empty()) {
    d.fvar_value_count = o.uv_count();
    d.fvar_values = o.uvs;
    d.fvar_indices = o.face_uvs;
  }
  return d;
}

// `knotwork subdivide` on the shape for every run of `cli_runs`: the output read back must match
// OpenSubdiv's last level vertex for vertex (order-independently, as `refine`) within the
// refinement tolerances, and with --limit its positions and face-varying values must match
// OpenSubdiv's Limit() and LimitFaceVarying() within the limit tolerance.
bool check_cli(const kwosd::Shape& shape, const std::string& path, const std::string& exe, const std::string& dir,
               const kwosd::Tolerances& tol) {
  bool ok = true;
  int k = 0;
  for (const CliRun& run : cli_runs(shape)) {
    const kwosd::Result ref = kwosd::run_reference(run.options, kLevels);
    for (bool limit : {false, true}) {
      if (limit && !run.with_limit) continue;
      const std::string flags = run.flags + (limit ? " --limit" : "");
      const std::string out = dir + "/" + shape.name + "." + std::to_string(k++) + ".obj";
      const std::string cmd = "'" + exe + "' subdivide --levels " + std::to_string(kLevels) + " " + flags + " '" +
                              path + "' -o '" + out + "' > /dev/null";
      const int status = std::system(cmd.c_str());
      const std::string label = shape.name + (flags.empty() ? " (tags)" : " " + flags);
      if (status != 0) {
        std::printf("cli %s: `%s` exited with status %d  FAIL\n", label.c_str(), cmd.c_str(), status);
        ok = false;
        continue;
      }
      kwosd::LevelData want = ref.levels[kLevels];
      kwosd::Tolerances t = tol;
      if (limit) {
        want.positions = ref.limit_positions;
        if (ref.has_fvar) want.fvar_values = ref.limit_fvar;
        t.position = tol.limit;
        t.fvar = tol.limit;
      }
      const kwosd::LevelReport r = kwosd::compare_level(kLevels, want, cli_level(out), kwosd::position_diagonal(ref),
                                                        kwosd::fvar_diagonal(ref), t, nullptr);
      const bool pass = ref.has_fvar ? r.refine_ok(t) && r.fvar_ok(t) : r.refine_ok(t);
      kwosd::print_level(("cli " + label).c_str(), r, pass ? "PASS" : "FAIL");
      ok = ok && pass;
      if (pass) std::remove(out.c_str());
    }
  }
  return ok;
}

#ifdef KW_OSD_HAVE_KNOTWORK_SUBDIV
// Every face of every level (and its face-varying indices) with its first corner kept and the
// others reversed: from the input's left-handed winding to OpenSubdiv's internal one.
void flip_winding(kwosd::Result& r) {
  for (kwosd::LevelData& l : r.levels) {
    size_t at = 0;
    for (int n : l.face_counts) {
      std::reverse(l.face_vertices.begin() + static_cast<ptrdiff_t>(at) + 1,
                   l.face_vertices.begin() + static_cast<ptrdiff_t>(at) + n);
      if (!l.fvar_indices.empty())
        std::reverse(l.fvar_indices.begin() + static_cast<ptrdiff_t>(at) + 1,
                     l.fvar_indices.begin() + static_cast<ptrdiff_t>(at) + n);
      at += static_cast<size_t>(n);
    }
  }
}

// Left-handed input against OpenSubdiv's isLeftHanded: refinement, limits (positions and both
// tangents) and, with face-varying data, its values under the shape's rule.
bool check_left_handed(kwosd::Shape shape, const kwosd::Tolerances& tol) {
  shape.left_handed = true;
  const std::string name = shape.name + " left-handed";
  kwosd::Result ref = kwosd::run_reference(shape, kLevels);
  kwosd::Result got = kwosd::run_knotwork(shape, kLevels, -1);
  flip_winding(got);
  bool ok = kwosd::check_refine(name, ref, got, tol);
  ok = kwosd::check_limit(name, ref, got, tol) && ok;
  if (shape.has_fvar()) ok = kwosd::check_fvar(name, ref, got, tol) && ok;
  return ok;
}
#endif

int run(const std::string& kind, const std::string& path, const std::string& exe = "", const std::string& dir = "") {
  kwosd::Tolerances tol;
  kwosd::Shape shape = kwosd::read_obj(path);
  std::string bad = kwosd::validate(shape);
  if (!bad.empty()) {
    std::printf("%s: invalid shape: %s  FAIL\n", path.c_str(), bad.c_str());
    return 1;
  }
  std::printf("%s: %s, %d vertices, %d faces, %zu creases, %zu corners, %zu holes, boundary %d, fvar %s (rule %d), "
              "creasing %d, triangles %d, faces repeating a vertex %d\n",
              shape.name.c_str(), kwosd::scheme_name(shape.scheme), shape.vertex_count(), shape.face_count(),
              shape.crease_sharpness.size(), shape.corner_sharpness.size(), shape.holes.size(), shape.vtx_boundary,
              shape.has_fvar() ? "yes" : "no", shape.fvar_linear, shape.creasing, shape.tri_sub,
              kwosd::repeated_vertex_faces(shape));
  const bool use_kw = kind == "fvar" ? kHaveFVarAbi : kHaveVertexAbi;
  if (kind == "fvar" && !shape.has_fvar()) {
    std::printf("%s: no face-varying channel (vt without a t index on every corner): skipped\n", shape.name.c_str());
    return kSkip;
  }

  // One check of the engine against the reference. In the self comparison it runs twice: on a
  // copy with relabelled vertices and values (must pass) and on one with faces also reordered
  // and rotated (information: OpenSubdiv's own face-varying results at non-manifold vertices and
  // at values shared by several vertices depend on the face order).
  auto twice = [&](const std::string& label, const std::function<bool(const std::string&, bool)>& check) {
    if (use_kw) return check(label, true);
    bool relabelled = check(label + " [relabelled]", false);
    bool reordered = check(label + " [reordered]", true);
    if (relabelled && !reordered)
      std::printf("%s %s: OpenSubdiv on reordered faces differs from OpenSubdiv on the original order (OpenSubdiv "
                  "depends on the face order here, or coincident vertices were not told apart; the relabelled copy "
                  "agrees)\n",
                  kind.c_str(), label.c_str());
    return relabelled;
  };
  bool ok = true;
  if (kind == "refine") {
    kwosd::Result ref = kwosd::run_reference(shape, kLevels);
    ok = twice(shape.name, [&](const std::string& nm, bool re) {
      return kwosd::check_refine(nm, ref, engine(use_kw, shape, -1, re), tol);
    });
  } else if (kind == "limit") {
    kwosd::Result ref = kwosd::run_reference(shape, kLevels);
    // Reordered faces start the vertex rings elsewhere: positions only there (check_limit).
    ok = twice(shape.name, [&](const std::string& nm, bool re) {
      return kwosd::check_limit(nm, ref, engine(use_kw, shape, -1, re), tol, use_kw || !re);
    });
  } else if (kind == "fvar") {
    std::vector<int> rules = {-1};
    if (shape.name.find("fvar") != std::string::npos) rules.insert(rules.end(), {0, 1, 2, 3, 4, 5});
    for (int rule : rules) {
      std::string label = rule < 0 ? shape.name : shape.name + " " + rule_name(rule);
      kwosd::Result ref = kwosd::run_reference(shape, kLevels, rule);
      ok = twice(label, [&](const std::string& nm, bool re) {
        return kwosd::check_fvar(nm, ref, engine(use_kw, shape, rule, re), tol);
      }) && ok;
    }
  } else if (kind == "cli") {
    if (exe.empty()) {
      std::printf("cli needs the knotwork tool and an output folder\n");
      return 2;
    }
    ok = check_cli(shape, path, exe, dir, tol);
    std::printf("%s %s: %s\n", kind.c_str(), shape.name.c_str(), ok ? "PASS" : "FAIL");
    return ok ? 0 : 1;
  } else if (kind == "lefthanded") {
#ifdef KW_OSD_HAVE_KNOTWORK_SUBDIV
    if (shape.has_fvar() && !kHaveFVarAbi) {
      std::printf("the installed knotwork.h lacks the face-varying C ABI: left-handed not compared (skipped)\n");
      return kSkip;
    }
    ok = check_left_handed(shape, tol);
#else
    std::printf("the installed knotwork.h lacks the subdivision C ABI: left-handed not compared (skipped)\n");
    return kSkip;
#endif
  } else if (kind == "stencils") {
#ifdef KW_OSD_HAVE_KNOTWORK_SUBDIV
    ok = check_stencils(shape);
#else
    std::printf("the installed knotwork.h lacks the subdivision C ABI: stencils not compared (skipped)\n");
    return kSkip;
#endif
  } else {
    std::printf("unknown check '%s' (refine, limit, fvar, stencils, lefthanded, cli)\n", kind.c_str());
    return 2;
  }
  std::printf("%s %s: %s\n", kind.c_str(), shape.name.c_str(), ok ? "PASS" : "FAIL");
  if (!ok) return 1;
  if (!use_kw) {
    std::printf("the installed knotwork.h lacks the %s C ABI (%s): only OpenSubdiv against relabelled copies of "
                "itself was compared; knotwork not tested (skipped)\n",
                kind == "fvar" ? "face-varying subdivision" : "subdivision",
                kind == "fvar" ? "kw_subdiv_refiner_interpolate_fvar" : "kw_subdiv_refiner_new");
    return kSkip;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "skip") == 0) {
    std::printf("%s\n", argv[2]);
    return kSkip;
  }
  const bool cli = argc == 5 && std::strcmp(argv[1], "cli") == 0;
  if (argc != 3 && !cli) {
    std::fprintf(stderr, "usage: %s refine|limit|fvar|stencils SHAPE.obj | cli SHAPE.obj KNOTWORK OUTDIR | skip MESSAGE\n",
                 argv[0]);
    return 2;
  }
  auto t0 = std::chrono::steady_clock::now();
  int rc;
  try {
    rc = cli ? run(argv[1], argv[2], argv[3], argv[4]) : run(argv[1], argv[2]);
  } catch (const std::exception& e) {
    std::printf("%s: error: %s  FAIL\n", argv[2], e.what());
    rc = 1;
  }
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("time %.3f s\n", secs);
  return rc;
}
