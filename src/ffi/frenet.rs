//! The generalized Frenet frame through the C ABI.

use super::curve::{curve_ref, kw_nurbs_curve};
use super::status::{guard, kw_status};
use super::util::{ensure_room, non_null, slice_mut};

/// The generalized Frenet frame of a curve of dimension `n = 2 … 4` at `t`: `out_frame`
/// receives the `n × n` frame row by row (rows `e_1 … e_n`: Gram–Schmidt on the derivatives
/// `C' … C^(n)`, the last row chosen so that the determinant is +1), `out_curvatures` the
/// `n - 1` generalized curvatures `χ_i = <e_i', e_{i+1}> / |C'|` (in 2D the signed curvature;
/// in 3D curvature and torsion, matching `kw_nurbs_curve_frame`, `_curvature`, `_torsion`).
/// Where the derivatives are linearly dependent the frame is completed by fixed coordinate
/// axes and the curvatures past the rank are 0; at zero speed the tangent follows the first
/// non-vanishing derivative and all curvatures are 0. Both outputs are written, or neither.
///
/// Errors: `KW_STATUS_NULL_POINTER`; `KW_STATUS_PARAMETER_OUT_OF_DOMAIN` (`t` outside the
/// domain or NaN); `KW_STATUS_INVALID_ARGUMENT` (a 1-D curve, or no tangent: the curve is
/// constant near `t`); `KW_STATUS_BUFFER_TOO_SMALL` (`frame_len < n * n` or
/// `curvatures_len < n - 1`); `KW_STATUS_RESULT_NOT_FINITE` (derivatives overflow).
///
/// # Safety
/// `curve` NULL or live; `out_frame` NULL or `frame_len` writable doubles; `out_curvatures`
/// NULL or `curvatures_len` writable doubles, not overlapping `out_frame`.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_frenet_frame_nd(
    curve: *const kw_nurbs_curve,
    t: f64,
    out_frame: *mut f64,
    frame_len: usize,
    out_curvatures: *mut f64,
    curvatures_len: usize,
) -> kw_status {
    guard(|| {
        non_null(out_frame, "out_frame")?;
        non_null(out_curvatures, "out_curvatures")?;
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        let f = c.frenet_frame_nd(t)?;
        let (v, k) = (f.vectors(), f.curvatures());
        ensure_room(frame_len, v.len())?;
        ensure_room(curvatures_len, k.len())?;
        // SAFETY: caller contract; both lengths checked above, both pointers non-NULL.
        let frame = unsafe { slice_mut(out_frame, frame_len, "out_frame")? };
        // SAFETY: as above.
        let curv = unsafe { slice_mut(out_curvatures, curvatures_len, "out_curvatures")? };
        frame[..v.len()].copy_from_slice(v);
        curv[..k.len()].copy_from_slice(k);
        Ok(())
    })
}
