//! TEMPORARY STUB (replaced by the looppatch branch).
#![allow(dead_code)]
use crate::subdiv::bfr::tags::FarTag;
use crate::subdiv::topo::{Index, Level};
pub(crate) fn box_spline_basis(_s: f64, _t: f64) -> [[f64; 12]; 6] {
    [[f64::NAN; 12]; 6]
}
pub(crate) fn bound_box_spline(_mask: u32, _w: &mut [[f64; 12]; 6]) {}
pub(crate) fn tri_boundary_mask(_l: &Level, _f: usize, _t: &[FarTag]) -> u32 {
    0
}
pub(crate) fn tri_regular_patch_points(_l: &Level, _f: usize, _m: u32) -> [Index; 12] {
    [0; 12]
}
pub(crate) fn gregory_tri_basis(_s: f64, _t: f64) -> [[f64; 18]; 6] {
    [[f64::NAN; 18]; 6]
}
pub(crate) fn gregory_tri_patch(_l: &Level, _f: usize, _t: &[FarTag]) -> Vec<Vec<(Index, f64)>> {
    vec![vec![]; 18]
}
