//! TEMPORARY STUB (replaced by the gregory branch).
use crate::subdiv::topo::Level;
pub(crate) fn count_manifold_corner_span(_l: &Level, _f: usize, _c: usize) -> usize {
    usize::MAX
}
pub(crate) fn count_non_manifold_corner_span(_l: &Level, _f: usize, _c: usize) -> usize {
    usize::MAX
}
