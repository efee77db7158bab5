//! Curve-shortening flow through the C ABI.

use super::status::{guard, kw_status};
use super::util::{ensure_room, non_null, polygon, slice_mut};
use crate::curve::flow::{curve_shortening_flow, FlowOptions};

/// Evolves the closed polyline `points` (`point_count` points of `dimension` = 2 … 4
/// coordinates; the closing edge is implied, do not repeat the first point) by the
/// curve-shortening flow `x_t = κN` for `time`, with the discrete curvature vector
/// `2 (u_i - u_{i-1}) / (h_{i-1} + h_i)` and explicit Euler steps clamped to
/// `Δt ≤ ¼ min_i h_{i-1} h_i` (half the stability bound). `steps` splits the time into that
/// many equal intervals (each still clamped); 0 lets the bound choose. With `resample`, the
/// vertices are redistributed at equal arc length whenever the longest edge exceeds twice the
/// shortest; without it, output point `i` is input point `i` evolved. `out` receives the
/// `point_count * dimension` coordinates of the result (the same point count) and may be the
/// `points` buffer itself; it is written only on success.
///
/// Errors: `KW_STATUS_NULL_POINTER`; `KW_STATUS_INVALID_DIMENSION` (outside 1..=4);
/// `KW_STATUS_INVALID_ARGUMENT` (dimension 1, `time` negative or not finite);
/// `KW_STATUS_TOO_FEW_CONTROL_POINTS` (fewer than 3 points); `KW_STATUS_NON_FINITE`;
/// `KW_STATUS_COINCIDENT_POINTS` (consecutive points, or the last and the first, equal to
/// rounding; also when the flow merges vertices at the curve's collapse, `A / 2π` in the
/// plane); `KW_STATUS_TOO_MANY_LEVELS` (`steps`, or the steps the bound needs, above 2^20);
/// `KW_STATUS_BUFFER_TOO_SMALL` (`out_len < point_count * dimension`);
/// `KW_STATUS_SIZE_OVERFLOW`; `KW_STATUS_RESULT_NOT_FINITE`.
///
/// # Safety
/// `points` NULL or `point_count * dimension` readable doubles; `out` NULL or `out_len`
/// writable doubles (it may alias `points`).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_curve_shortening_flow(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    time: f64,
    steps: usize,
    resample: bool,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    guard(|| {
        non_null(out, "out")?;
        let result = {
            // SAFETY: caller contract; the shared slice is dead before `out` is borrowed, so
            // `out` may alias it.
            let p = unsafe { polygon(points, point_count, dimension)? };
            curve_shortening_flow(p, dimension, time, FlowOptions { steps, resample })?
        };
        let q = &result.points;
        ensure_room(out_len, q.len())?;
        // SAFETY: caller contract; non-NULL, length checked.
        let o = unsafe { slice_mut(out, out_len, "out")? };
        o[..q.len()].copy_from_slice(q);
        Ok(())
    })
}
