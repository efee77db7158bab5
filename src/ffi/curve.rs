//! `kw_nurbs_curve`: B-spline and NURBS curves through the C ABI.

use std::sync::Arc;

use super::handle::{clone_into, construct, free, shared, Opaque};
use super::status::{guard, kw_status};
use super::util::{
    control_coords, copy_out, non_null, optional_weights, slice, slice_mut, write_out,
};
use crate::curve::NurbsCurve;
use crate::error::Result;

/// Opaque handle to an immutable B-spline or NURBS curve. Safe to read from many threads at
/// once. Create with `kw_nurbs_curve_new`, release with `kw_nurbs_curve_free`.
pub struct kw_nurbs_curve {
    _private: [u8; 0],
}

// SAFETY: never constructed in Rust; its handles come from `handle::into_raw`.
unsafe impl Opaque for kw_nurbs_curve {
    /// A box around a shared, immutable curve, so `clone` gives a distinct pointer that is
    /// freed independently.
    type Inner = Arc<NurbsCurve>;
    const ARGUMENT: &'static str = "curve";
}

/// # Safety
/// `ptr` must be NULL or a live handle from this module.
pub(crate) unsafe fn curve_ref<'a>(ptr: *const kw_nurbs_curve) -> Result<&'a NurbsCurve> {
    // SAFETY: caller contract.
    unsafe { shared(ptr) }
}

/// Creates a curve of `dimension` (1..=4) and `degree` (1..=25).
///
/// `knots` holds `knot_count` values, which must equal `point_count + degree + 1`; `points`
/// holds `point_count * dimension` coordinates, point after point. `weights` is NULL (with
/// `weight_count == 0`) for a polynomial B-spline, or `point_count` positive weights for a NURBS.
/// The input is validated, never repaired; on success `*out` receives a new handle.
///
/// # Safety
/// Each non-NULL pointer must point to the number of readable values its count states, and
/// `out` to a writable pointer.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_nurbs_curve_new(
    dimension: usize,
    degree: usize,
    knots: *const f64,
    knot_count: usize,
    points: *const f64,
    point_count: usize,
    weights: *const f64,
    weight_count: usize,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: caller contract on every pointer.
    unsafe {
        construct(out, || {
            let coords = control_coords(dimension, point_count)?;
            let knots = slice(knots, knot_count, "knots")?;
            let points = slice(points, coords, "points")?;
            let weights = optional_weights(weights, weight_count)?;
            NurbsCurve::try_new(dimension, degree, knots, points, weights)
        })
    }
}

/// Releases a handle. `NULL` is a no-op.
///
/// # Safety
/// `curve` must be NULL or a live handle, not used again afterwards.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_free(curve: *mut kw_nurbs_curve) {
    // SAFETY: forwarded caller contract.
    unsafe { free(curve) }
}

/// A new handle to the same (immutable) curve; both must be freed.
///
/// # Safety
/// `curve` must be a live handle; `out` a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_clone(
    curve: *const kw_nurbs_curve,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { clone_into(curve, out) }
}

/// The point at `t` into `out[0..dimension]`. `t` must lie in the domain (NaN and values
/// outside give `KW_STATUS_PARAMETER_OUT_OF_DOMAIN`; nothing is clamped). `out_len` is the
/// number of doubles `out` holds.
///
/// # Safety
/// `curve` must be a live handle; `out` must point to `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_evaluate(
    curve: *const kw_nurbs_curve,
    t: f64,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        // SAFETY: caller contract.
        let out = unsafe { slice_mut(out, out_len, "out")? };
        c.evaluate_into(t, out)
    })
}

/// Points at `param_count` parameters into `out` (`param_count * dimension` doubles, point
/// after point). Every parameter is checked before anything is written. Work is split across
/// threads above 16384 parameters.
///
/// # Safety
/// `curve` must be a live handle; `params` must hold `param_count` doubles; `out` must point
/// to `out_len` writable doubles not overlapping `params`.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_evaluate_many(
    curve: *const kw_nurbs_curve,
    params: *const f64,
    param_count: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        // SAFETY: caller contract.
        let ts = unsafe { slice(params, param_count, "params")? };
        // SAFETY: caller contract.
        let out = unsafe { slice_mut(out, out_len, "out")? };
        c.evaluate_many_into(ts, out)
    })
}

/// The point and its derivatives up to `order` at `t` into `out`: `(order + 1) * dimension`
/// doubles, derivative after derivative (`out[k * dimension + i]` is coordinate `i` of the
/// `k`-th derivative). At an interior knot the right-hand derivative is returned, at the domain
/// end the left-hand one. `order` is at most 64.
///
/// # Safety
/// `curve` must be a live handle; `out` must point to `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_derivatives(
    curve: *const kw_nurbs_curve,
    t: f64,
    order: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        // SAFETY: caller contract.
        let out = unsafe { slice_mut(out, out_len, "out")? };
        c.derivatives_into(t, order, out)
    })
}

/// The degree into `*out`.
///
/// # Safety
/// `curve` must be a live handle; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_degree(
    curve: *const kw_nurbs_curve,
    out: *mut usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe { write_out(out, curve_ref(curve)?.degree(), "out") })
}

/// The dimension of the control points into `*out`.
///
/// # Safety
/// `curve` must be a live handle; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_dimension(
    curve: *const kw_nurbs_curve,
    out: *mut usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe { write_out(out, curve_ref(curve)?.dimension(), "out") })
}

/// The number of control points into `*out`.
///
/// # Safety
/// `curve` must be a live handle; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_control_point_count(
    curve: *const kw_nurbs_curve,
    out: *mut usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe { write_out(out, curve_ref(curve)?.control_point_count(), "out") })
}

/// Whether the curve was created with weights, into `*out`.
///
/// # Safety
/// `curve` must be a live handle; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_is_rational(
    curve: *const kw_nurbs_curve,
    out: *mut bool,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe { write_out(out, curve_ref(curve)?.is_rational(), "out") })
}

/// The parametric domain `[*start, *end]`. Both outputs are written, or neither.
///
/// # Safety
/// `curve` must be a live handle; `start` and `end` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_domain(
    curve: *const kw_nurbs_curve,
    start: *mut f64,
    end: *mut f64,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        non_null(start, "start")?;
        non_null(end, "end")?;
        let (a, b) = c.domain();
        // SAFETY: both checked non-NULL; writable by contract.
        unsafe {
            start.write(a);
            end.write(b);
        }
        Ok(())
    })
}

/// The knots into `out` (`knot_count` doubles). `*needed` receives the count, also on
/// `KW_STATUS_BUFFER_TOO_SMALL`, so `out = NULL, out_len = 0` queries the size.
///
/// # Safety
/// `curve` live; `out` points to `out_len` writable doubles or is NULL with `out_len == 0`;
/// `needed` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_knots(
    curve: *const kw_nurbs_curve,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        // SAFETY: caller contract.
        unsafe { copy_out(c.knots().as_slice(), out, out_len, needed) }
    })
}

/// The Euclidean control points into `out` (`point_count * dimension` doubles), with the
/// two-call convention of `kw_nurbs_curve_knots`.
///
/// # Safety
/// As for `kw_nurbs_curve_knots`.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_control_points(
    curve: *const kw_nurbs_curve,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        // SAFETY: caller contract.
        unsafe { copy_out(&c.control_points(), out, out_len, needed) }
    })
}

/// The weights into `out` (`point_count` doubles; all 1 for a polynomial curve), with the
/// two-call convention of `kw_nurbs_curve_knots`.
///
/// # Safety
/// As for `kw_nurbs_curve_knots`.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_weights(
    curve: *const kw_nurbs_curve,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        let w = c
            .weights()
            .unwrap_or_else(|| vec![1.0; c.control_point_count()]);
        // SAFETY: caller contract.
        unsafe { copy_out(&w, out, out_len, needed) }
    })
}
