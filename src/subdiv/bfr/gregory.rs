//! TEMPORARY STUB (replaced by the gregory branch).
use crate::subdiv::bfr::tags::FarTag;
use crate::subdiv::topo::{Index, Level};
pub(crate) fn gregory_basis(_s: f64, _t: f64) -> [[f64; 20]; 6] {
    [[f64::NAN; 20]; 6]
}
pub(crate) fn gregory_patch(_l: &Level, _f: usize, _t: &[FarTag]) -> Vec<Vec<(Index, f64)>> {
    vec![vec![]; 20]
}
