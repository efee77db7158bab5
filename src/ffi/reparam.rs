//! Arc-length reparameterization through the C ABI.

use super::curve::{curve_ref, kw_nurbs_curve};
use super::handle::construct_measured;
use super::status::{guard, kw_status};
use super::util::{non_null, slice, slice_mut};
use crate::curve::reparam::{reparameterize_by_arc_length, ArcLengthSampler};

/// The parameters at the `count` arc lengths `s` (each in [0, length], measured from the
/// domain start) into `out_t`, each to `tol` in length. The length table is built once per
/// call, so one call with many lengths is much cheaper than as many
/// `kw_nurbs_curve_param_at_length` calls. `out_t` is written only if every length is valid.
/// Errors: `tol` not positive and finite (`KW_STATUS_INVALID_TOLERANCE`), a length NaN or
/// outside [0, length] (`KW_STATUS_INVALID_ARGUMENT`).
///
/// # Safety
/// `curve` live; `s` holds `count` doubles; `out_t` has room for `count` doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_arc_length_params(
    curve: *const kw_nurbs_curve,
    s: *const f64,
    count: usize,
    tol: f64,
    out_t: *mut f64,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        // SAFETY: caller contract.
        let s = unsafe { slice(s, count, "s")? };
        non_null(out_t, "out_t")?;
        let sampler = ArcLengthSampler::new(c, tol)?;
        let t = sampler.params(s)?;
        // SAFETY: caller contract; checked non-NULL.
        let out = unsafe { slice_mut(out_t, count, "out_t")? };
        out.copy_from_slice(&t);
        Ok(())
    })
}

/// A cubic B-spline on [0, L] (L the curve's length) approximating the curve parameterized
/// by arc length, so its speed is close to 1, with largest distance `*out_error` (at most
/// `tol`) from the arc-length-parameterized curve over a dense check (10 points per knot
/// interval; the arc-length parameters there are accurate to `tol / 64`). Knots include the
/// lengths at the curve's breakpoints, so corners stay corners.
/// Errors: `tol` not positive and finite or below 1e-12 times the length
/// (`KW_STATUS_INVALID_TOLERANCE`), a curve of zero length (`KW_STATUS_INVALID_ARGUMENT`),
/// `tol` not reached with 65536 knot intervals or
/// refinement no longer reducing the error (the rounding floor; `KW_STATUS_NOT_CONVERGED`).
///
/// # Safety
/// `curve` live; `out_curve`, `out_error` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_arc_length_reparameterize(
    curve: *const kw_nurbs_curve,
    tol: f64,
    out_curve: *mut *mut kw_nurbs_curve,
    out_error: *mut f64,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        construct_measured(out_curve, out_error, ("out_curve", "out_error"), || {
            reparameterize_by_arc_length(curve_ref(curve)?, tol)
        })
    }
}
