// See osd_reference.hpp. Sharpness goes to OpenSubdiv as float (the README's numeric convention);
// all vertex and face-varying data are double.

#include "osd_reference.hpp"

#include <opensubdiv/far/error.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/sdc/options.h>
#include <opensubdiv/sdc/types.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

namespace kwosd {

namespace {

using namespace OpenSubdiv;

// Far reports through global callbacks; collect the messages of one factory/refine call.
std::string g_far_errors;
std::string g_far_warnings;
void on_far_error(Far::ErrorType, const char* message) { g_far_errors += std::string(message) + "\n"; }
void on_far_warning(const char* message) { g_far_warnings += std::string(message) + "\n"; }

// Primvar element for PrimvarRefinerReal<double>: N doubles with Clear and AddWithWeight.
template <int N>
struct Elem {
  double v[N];
  void Clear() {
    for (int i = 0; i < N; ++i) v[i] = 0.0;
  }
  void AddWithWeight(const Elem& src, double w) {
    for (int i = 0; i < N; ++i) v[i] += w * src.v[i];
  }
};

template <int N>
std::vector<Elem<N>> to_elems(const std::vector<double>& flat) {
  std::vector<Elem<N>> out(flat.size() / N);
  for (size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < N; ++k) out[i].v[k] = flat[N * i + k];
  return out;
}

template <int N>
std::vector<double> to_flat(const std::vector<Elem<N>>& e) {
  std::vector<double> out(e.size() * N);
  for (size_t i = 0; i < e.size(); ++i)
    for (int k = 0; k < N; ++k) out[N * i + k] = e[i].v[k];
  return out;
}

}  // namespace

std::unique_ptr<Far::TopologyRefiner> create_reference_refiner(const Shape& shape, int fvar_linear) {
  std::string bad = validate(shape);
  if (!bad.empty()) throw std::runtime_error(shape.name + ": invalid shape: " + bad);

  const bool fvar = shape.has_fvar();
  std::vector<float> crease_w(shape.crease_sharpness.begin(), shape.crease_sharpness.end());
  std::vector<float> corner_w(shape.corner_sharpness.begin(), shape.corner_sharpness.end());

  Far::TopologyDescriptor desc;
  desc.numVertices = shape.vertex_count();
  desc.numFaces = shape.face_count();
  desc.numVertsPerFace = shape.face_counts.data();
  desc.vertIndicesPerFace = shape.face_vertices.data();
  desc.numCreases = static_cast<int>(crease_w.size());
  desc.creaseVertexIndexPairs = shape.crease_pairs.data();
  desc.creaseWeights = crease_w.data();
  desc.numCorners = static_cast<int>(corner_w.size());
  desc.cornerVertexIndices = shape.corner_vertices.data();
  desc.cornerWeights = corner_w.data();
  desc.numHoles = static_cast<int>(shape.holes.size());
  desc.holeIndices = shape.holes.data();
  desc.isLeftHanded = shape.left_handed;
  Far::TopologyDescriptor::FVarChannel channel;
  if (fvar) {
    channel.numValues = shape.uv_count();
    channel.valueIndices = shape.face_uvs.data();
    desc.numFVarChannels = 1;
    desc.fvarChannels = &channel;
  }

  Sdc::Options opts;
  opts.SetVtxBoundaryInterpolation(static_cast<Sdc::Options::VtxBoundaryInterpolation>(shape.vtx_boundary));
  opts.SetFVarLinearInterpolation(
      static_cast<Sdc::Options::FVarLinearInterpolation>(fvar_linear >= 0 ? fvar_linear : shape.fvar_linear));
  opts.SetCreasingMethod(static_cast<Sdc::Options::CreasingMethod>(shape.creasing));
  opts.SetTriangleSubdivision(static_cast<Sdc::Options::TriangleSubdivision>(shape.tri_sub));

  Sdc::SchemeType scheme = shape.scheme == Scheme::Catmark ? Sdc::SCHEME_CATMARK
                           : shape.scheme == Scheme::Loop  ? Sdc::SCHEME_LOOP
                                                            : Sdc::SCHEME_BILINEAR;
  Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Options fopts(scheme, opts);
  fopts.validateFullTopology = true;

  g_far_errors.clear();
  g_far_warnings.clear();
  Far::SetErrorCallback(on_far_error);
  Far::SetWarningCallback(on_far_warning);
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(desc, fopts));
  if (!refiner || !g_far_errors.empty())
    throw std::runtime_error(shape.name + ": OpenSubdiv refused the topology: " + g_far_errors);
  return refiner;
}

Result run_reference(const Shape& shape, int levels, int fvar_linear) {
  const bool fvar = shape.has_fvar();
  std::unique_ptr<Far::TopologyRefiner> refiner = create_reference_refiner(shape, fvar_linear);
  const Sdc::SchemeType scheme = refiner->GetSchemeType();
  Far::TopologyRefiner::UniformOptions uopts(levels);
  uopts.fullTopologyInLastLevel = true;
  refiner->RefineUniform(uopts);
  if (!g_far_errors.empty()) throw std::runtime_error(shape.name + ": OpenSubdiv refinement failed: " + g_far_errors);
  if (!g_far_warnings.empty()) std::printf("%s: OpenSubdiv warnings:\n%s", shape.name.c_str(), g_far_warnings.c_str());

  Far::PrimvarRefinerReal<double> primvar(*refiner);
  Result res;
  res.has_fvar = fvar;
  std::vector<Elem<3>> pos = to_elems<3>(shape.positions);
  std::vector<Elem<2>> uv = fvar ? to_elems<2>(shape.uvs) : std::vector<Elem<2>>();
  for (int l = 0; l <= levels; ++l) {
    if (l > 0) {
      std::vector<Elem<3>> next(static_cast<size_t>(refiner->GetLevel(l).GetNumVertices()));
      primvar.Interpolate(l, pos, next);
      pos.swap(next);
      if (fvar) {
        std::vector<Elem<2>> nuv(static_cast<size_t>(refiner->GetLevel(l).GetNumFVarValues(0)));
        primvar.InterpolateFaceVarying(l, uv, nuv, 0);
        uv.swap(nuv);
      }
    }
    const Far::TopologyLevel& tl = refiner->GetLevel(l);
    LevelData ld;
    ld.vertex_count = tl.GetNumVertices();
    ld.positions = to_flat<3>(pos);
    for (int f = 0; f < tl.GetNumFaces(); ++f) {
      if (tl.IsFaceHole(f)) continue;
      Far::ConstIndexArray fv = tl.GetFaceVertices(f);
      ld.face_counts.push_back(fv.size());
      for (int i = 0; i < fv.size(); ++i) ld.face_vertices.push_back(fv[i]);
      if (fvar) {
        Far::ConstIndexArray ft = tl.GetFaceFVarValues(f, 0);
        for (int i = 0; i < ft.size(); ++i) ld.fvar_indices.push_back(ft[i]);
      }
    }
    if (fvar) {
      ld.fvar_value_count = tl.GetNumFVarValues(0);
      ld.fvar_values = to_flat<2>(uv);
    }
    res.levels.push_back(std::move(ld));
  }
  // Far::PrimvarRefinerReal::limit() sizes its three masks by Level::getMaxValence(), which for
  // Catmark children is max(parent, 4, 2 + max edge faces): an edge child of a non-manifold edge
  // of k > 2 faces has 2k faces but only 2 + k edges. Its face weights then run into the next
  // mask (dPdu reads dPdv's weights) and past the buffer's end (osd_alloc_pad.cpp). Such vertices
  // have more faces than any vertex of the level has edges; their OpenSubdiv tangents are flagged.
  // (Loop's crease tangent masks have no face weights, so Loop is not affected.)
  if (scheme == Sdc::SCHEME_CATMARK) {
    const Far::TopologyLevel& tl = refiner->GetLevel(levels);
    int max_edges = 0;
    for (int v = 0; v < tl.GetNumVertices(); ++v) max_edges = std::max(max_edges, tl.GetVertexEdges(v).size());
    res.limit_tangents_unreliable.assign(static_cast<size_t>(tl.GetNumVertices()), 0);
    for (int v = 0; v < tl.GetNumVertices(); ++v)
      res.limit_tangents_unreliable[static_cast<size_t>(v)] = tl.GetVertexFaces(v).size() > max_edges ? 1 : 0;
  }
  size_t nlast = pos.size();
  std::vector<Elem<3>> lp(nlast), t1(nlast), t2(nlast);
  primvar.Limit(pos, lp, t1, t2);
  res.limit_positions = to_flat<3>(lp);
  res.limit_tangents1 = to_flat<3>(t1);
  res.limit_tangents2 = to_flat<3>(t2);
  if (fvar) {
    std::vector<Elem<2>> luv(uv.size());
    primvar.LimitFaceVarying(uv, luv, 0);
    res.limit_fvar = to_flat<2>(luv);
  }
  if (!g_far_errors.empty()) throw std::runtime_error(shape.name + ": OpenSubdiv primvar failed: " + g_far_errors);
  return res;
}

}  // namespace kwosd
