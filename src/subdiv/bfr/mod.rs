//! OpenSubdiv-compatible limit evaluation: the surface `Bfr::Surface` builds with its default
//! options. Regular faces are single B-spline (Catmull–Clark) or box-spline (Loop) patches;
//! the others are isolated by feature-adaptive refinement as `Far::TopologyRefiner::
//! RefineAdaptive` does (smooth features to level 2, sharp ones to level 6), leaving regular
//! patches and, at the deepest level, Gregory end-cap patches built as `Far::PatchBuilder`
//! builds them.

pub mod gregory;
pub mod hull;
pub mod loop_patch;
pub(crate) mod patch;
pub(crate) mod patch_tree;
pub mod source_patch;
pub mod span;
pub(crate) mod sparse;
pub mod surface;
pub mod tags;
