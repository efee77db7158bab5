// The OpenSubdiv 3.5 reference of the conformance harness: a parsed shape through
// Far::TopologyRefinerFactory<Far::TopologyDescriptor>, uniform refinement with full topology,
// Far::PrimvarRefinerReal<double> for positions, face-varying values and limits.

#ifndef KW_OSD_REFERENCE_HPP
#define KW_OSD_REFERENCE_HPP

#include "osd_obj.hpp"
#include "osd_result.hpp"

#include <opensubdiv/far/topologyRefiner.h>

#include <memory>

namespace kwosd {

// Refines `shape` uniformly `levels` times. `fvar_linear` overrides the shape's
// FVarLinearInterpolation when >= 0. Throws std::runtime_error when the shape is invalid (see
// validate()) or OpenSubdiv reports an error.
Result run_reference(const Shape& shape, int levels, int fvar_linear = -1);

// The unrefined Far::TopologyRefiner of `shape` (scheme, options and tags as run_reference uses
// them), for callers that refine or evaluate it themselves (osd_bfr: Bfr::RefinerSurfaceFactory).
// Throws as run_reference.
std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> create_reference_refiner(const Shape& shape, int fvar_linear = -1);

}  // namespace kwosd

#endif
