// The knotwork side of the conformance harness: a parsed shape through the subdivision C ABI
// (subdiv-abi-spec.md: kw_subdiv_refiner_new, _level_info, _level_faces, _level_holes,
// _interpolate, _limit and the face-varying functions), filling the same Result as the OpenSubdiv
// reference. Every status is checked; a failure throws with kw_status_str and
// kw_last_error_message. Only compiled when the installed knotwork.h has the subdivision ABI
// (KW_OSD_HAVE_KNOTWORK_SUBDIV, detected by CMake); the face-varying part only with
// KW_OSD_HAVE_KNOTWORK_SUBDIV_FVAR (the face-varying functions landed after the vertex ones).

#ifndef KW_OSD_KNOTWORK_HPP
#define KW_OSD_KNOTWORK_HPP

#include "osd_obj.hpp"
#include "osd_result.hpp"

#include <knotwork.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace kwosd {

inline void kw_check(kw_status st, const char* call) {
  if (st == KW_STATUS_OK) return;
  char msg[1024] = {0};
  size_t needed = 0;
  kw_last_error_message(msg, sizeof msg, &needed);
  throw std::runtime_error(std::string(call) + " failed: " + kw_status_str(static_cast<int32_t>(st)) + ": " + msg);
}

#define KW_OSD_CHECK(call) ::kwosd::kw_check((call), #call)

class KwRefiner {
 public:
  KwRefiner() = default;
  KwRefiner(const KwRefiner&) = delete;
  KwRefiner& operator=(const KwRefiner&) = delete;
  ~KwRefiner() { kw_subdiv_refiner_free(r_); }
  kw_subdiv_refiner** out() { return &r_; }
  const kw_subdiv_refiner* get() const { return r_; }

 private:
  kw_subdiv_refiner* r_ = nullptr;
};

inline std::vector<uint32_t> to_u32(const std::vector<int>& v) { return std::vector<uint32_t>(v.begin(), v.end()); }

// knotwork's topology descriptor and options for `shape` (the descriptor points into the
// members, hence neither copyable nor movable). `fvar_linear` overrides the shape's rule when >= 0.
struct KwTopology {
  std::vector<uint32_t> counts, verts, creases, corners, holes, uvi;
  kw_subdiv_fvar_channel channel{};
  kw_subdiv_topology_desc desc{};
  kw_subdiv_options opt{};

  explicit KwTopology(const Shape& shape, int fvar_linear = -1) {
    const bool has_channel = shape.has_fvar();
    counts = to_u32(shape.face_counts);
    verts = to_u32(shape.face_vertices);
    creases = to_u32(shape.crease_pairs);
    corners = to_u32(shape.corner_vertices);
    holes = to_u32(shape.holes);
    uvi = to_u32(shape.face_uvs);
    KW_OSD_CHECK(kw_subdiv_topology_desc_default(&desc));
    desc.vertex_count = static_cast<size_t>(shape.vertex_count());
    desc.face_count = counts.size();
    desc.face_counts = counts.data();
    desc.face_vertices = verts.data();
    desc.crease_count = shape.crease_sharpness.size();
    desc.crease_vertices = creases.empty() ? nullptr : creases.data();
    desc.crease_sharpness = shape.crease_sharpness.empty() ? nullptr : shape.crease_sharpness.data();
    desc.corner_count = corners.size();
    desc.corner_vertices = corners.empty() ? nullptr : corners.data();
    desc.corner_sharpness = shape.corner_sharpness.empty() ? nullptr : shape.corner_sharpness.data();
    desc.hole_count = holes.size();
    desc.holes = holes.empty() ? nullptr : holes.data();
    if (has_channel) {
      channel.value_count = static_cast<size_t>(shape.uv_count());
      channel.value_indices = uvi.data();
      desc.fvar_channel_count = 1;
      desc.fvar_channels = &channel;
    }
    desc.left_handed = shape.left_handed;
    // OpenSubdiv refines faces that visit a vertex twice (catmark_nonman_edges).
    desc.allow_repeated_vertices = true;

    KW_OSD_CHECK(kw_subdiv_options_default(&opt));
#ifdef KW_SUBDIV_SCHEME_CATMARK
    opt.scheme = shape.scheme == Scheme::Catmark ? KW_SUBDIV_SCHEME_CATMARK
                 : shape.scheme == Scheme::Loop  ? KW_SUBDIV_SCHEME_LOOP
                                                  : KW_SUBDIV_SCHEME_BILINEAR;
#else
    opt.scheme = static_cast<uint32_t>(shape.scheme);  // the spec's numbers: catmark 0, loop 1, bilinear 2
#endif
    opt.vtx_boundary = static_cast<uint32_t>(shape.vtx_boundary);
    opt.fvar_linear = static_cast<uint32_t>(fvar_linear >= 0 ? fvar_linear : shape.fvar_linear);
    opt.creasing = static_cast<uint32_t>(shape.creasing);
    opt.triangle_subdivision = static_cast<uint32_t>(shape.tri_sub);
  }
  KwTopology(const KwTopology&) = delete;
  KwTopology& operator=(const KwTopology&) = delete;
};

// Refines `shape` `levels` times with knotwork. `fvar_linear` overrides the shape's rule when >= 0.
inline Result run_knotwork(const Shape& shape, int levels, int fvar_linear = -1) {
  // The channel is always described (its indices are validated and it is refined); its data are
  // read back only with the face-varying ABI.
#ifdef KW_OSD_HAVE_KNOTWORK_SUBDIV_FVAR
  const bool fvar = shape.has_fvar();
#else
  const bool fvar = false;
#endif
  KwTopology topo(shape, fvar_linear);
  const kw_subdiv_topology_desc& desc = topo.desc;
  const kw_subdiv_options& opt = topo.opt;

  KwRefiner r;
  KW_OSD_CHECK(kw_subdiv_refiner_new(&desc, &opt, static_cast<size_t>(levels), r.out()));
  size_t nlevels = 0;
  KW_OSD_CHECK(kw_subdiv_refiner_levels(r.get(), &nlevels));
  if (nlevels != static_cast<size_t>(levels))
    throw std::runtime_error("kw_subdiv_refiner_levels gave " + std::to_string(nlevels) + ", asked " +
                             std::to_string(levels));

  Result res;
  res.has_fvar = fvar;
  std::vector<double> pos, uv;
  for (int l = 0; l <= levels; ++l) {
    const size_t L = static_cast<size_t>(l);
    kw_subdiv_level_info info{};
    KW_OSD_CHECK(kw_subdiv_refiner_level_info(r.get(), L, &info));
    std::vector<uint32_t> fc(info.face_count), fv(info.face_vertex_count);
    KW_OSD_CHECK(kw_subdiv_refiner_level_faces(r.get(), L, fc.data(), fc.size(), fv.data(), fv.size()));
    std::vector<uint8_t> is_hole(info.face_count);
    KW_OSD_CHECK(kw_subdiv_refiner_level_holes(r.get(), L, is_hole.data(), is_hole.size()));
    // Level 0 is the input itself (the spec does not say whether interpolate accepts level 0).
    pos.assign(3 * info.vertex_count, 0.0);
    if (l == 0 && pos.size() == shape.positions.size())
      pos = shape.positions;
    else
      KW_OSD_CHECK(kw_subdiv_refiner_interpolate(r.get(), L, 3, shape.positions.data(), shape.positions.size(),
                                                 pos.data(), pos.size()));
    std::vector<uint32_t> fi;
    size_t nvalues = 0;
#ifdef KW_OSD_HAVE_KNOTWORK_SUBDIV_FVAR
    if (fvar) {
      KW_OSD_CHECK(kw_subdiv_refiner_fvar_value_count(r.get(), 0, L, &nvalues));
      fi.assign(info.face_vertex_count, 0);
      KW_OSD_CHECK(kw_subdiv_refiner_fvar_indices(r.get(), 0, L, fi.data(), fi.size()));
      uv.assign(2 * nvalues, 0.0);
      if (l == 0 && uv.size() == shape.uvs.size())
        uv = shape.uvs;
      else
        KW_OSD_CHECK(kw_subdiv_refiner_interpolate_fvar(r.get(), 0, L, 2, shape.uvs.data(), shape.uvs.size(),
                                                        uv.data(), uv.size()));
    }
#endif
    LevelData ld;
    ld.vertex_count = static_cast<int>(info.vertex_count);
    ld.positions = pos;
    size_t at = 0, holes_seen = 0;
    for (size_t f = 0; f < fc.size(); ++f) {
      if (is_hole[f]) {
        ++holes_seen;
      } else {
        ld.face_counts.push_back(static_cast<int>(fc[f]));
        for (uint32_t i = 0; i < fc[f]; ++i) {
          ld.face_vertices.push_back(static_cast<int>(fv[at + i]));
          if (fvar) ld.fvar_indices.push_back(static_cast<int>(fi[at + i]));
        }
      }
      at += fc[f];
    }
    if (holes_seen != info.hole_count)
      throw std::runtime_error("level " + std::to_string(l) + ": level_info.hole_count " +
                               std::to_string(info.hole_count) + " but level_holes flags " +
                               std::to_string(holes_seen));
    if (fvar) {
      ld.fvar_value_count = static_cast<int>(nvalues);
      ld.fvar_values = uv;
    }
    res.levels.push_back(std::move(ld));
  }
  res.limit_positions.assign(pos.size(), 0.0);
  res.limit_tangents1.assign(pos.size(), 0.0);
  res.limit_tangents2.assign(pos.size(), 0.0);
  KW_OSD_CHECK(kw_subdiv_refiner_limit(r.get(), 3, pos.data(), pos.size(), res.limit_positions.data(),
                                       res.limit_tangents1.data(), res.limit_tangents2.data(), pos.size()));
#ifdef KW_OSD_HAVE_KNOTWORK_SUBDIV_FVAR
  if (fvar) {
    res.limit_fvar.assign(uv.size(), 0.0);
    KW_OSD_CHECK(kw_subdiv_refiner_limit_fvar(r.get(), 0, 2, uv.data(), uv.size(), res.limit_fvar.data(),
                                              res.limit_fvar.size()));
  }
#endif
  return res;
}

}  // namespace kwosd

#endif
