//! `kw_bezier_curve`: polynomial and rational Bezier curves on `[0, 1]` through the C ABI, and
//! the Bezier / power / cubic Hermite basis conversions.

use std::sync::Arc;

use super::curve::kw_nurbs_curve;
use super::handle::{
    clone_into, construct, construct_measured, construct_pair, free, shared, unary, Opaque,
};
use super::status::{guard, kw_status};
use super::util::{
    control_coords, copy_out, non_null, optional_weights, polygon, slice, slice_mut, write_fixed,
    write_out,
};
use crate::curve::bezier::basis_change;
use crate::curve::BezierCurve;
use crate::error::Result;

/// Opaque handle to an immutable Bezier curve. Safe to read from many threads at once. Create
/// with `kw_bezier_curve_new`, release with `kw_bezier_curve_free`.
pub struct kw_bezier_curve {
    _private: [u8; 0],
}

// SAFETY: never constructed in Rust; its handles come from `handle::into_raw`.
unsafe impl Opaque for kw_bezier_curve {
    /// A box around a shared curve, as for `kw_nurbs_curve`.
    type Inner = Arc<BezierCurve>;
    const ARGUMENT: &'static str = "curve";
}

/// # Safety
/// `ptr` must be NULL or a live handle from this module.
unsafe fn bezier_ref<'a>(ptr: *const kw_bezier_curve) -> Result<&'a BezierCurve> {
    // SAFETY: caller contract.
    unsafe { shared(ptr) }
}

/// Creates a Bezier curve of `dimension` (1..=4) from `point_count` (1..=26) control points;
/// the degree is `point_count - 1`. `points` holds `point_count * dimension` coordinates, point
/// after point. `weights` is NULL (with `weight_count == 0`) for a polynomial curve, or
/// `point_count` positive weights. On success `*out` receives a new handle.
///
/// # Safety
/// Each non-NULL pointer must point to the number of readable values its count states, and
/// `out` to a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_new(
    dimension: usize,
    points: *const f64,
    point_count: usize,
    weights: *const f64,
    weight_count: usize,
    out: *mut *mut kw_bezier_curve,
) -> kw_status {
    // SAFETY: caller contract on every pointer.
    unsafe {
        construct(out, || {
            let coords = control_coords(dimension, point_count)?;
            let points = slice(points, coords, "points")?;
            let weights = optional_weights(weights, weight_count)?;
            BezierCurve::try_new(dimension, points, weights)
        })
    }
}

/// Releases a handle. `NULL` is a no-op.
///
/// # Safety
/// `curve` must be NULL or a live handle, not used again afterwards.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_free(curve: *mut kw_bezier_curve) {
    // SAFETY: forwarded caller contract.
    unsafe { free(curve) }
}

/// A new handle to the same (immutable) curve; both must be freed.
///
/// # Safety
/// `curve` must be a live handle; `out` a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_clone(
    curve: *const kw_bezier_curve,
    out: *mut *mut kw_bezier_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { clone_into(curve, out) }
}

/// The degree into `*out`.
///
/// # Safety
/// `curve` must be a live handle; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_degree(
    curve: *const kw_bezier_curve,
    out: *mut usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe { write_out(out, bezier_ref(curve)?.degree(), "out") })
}

/// The dimension of the control points into `*out`.
///
/// # Safety
/// `curve` must be a live handle; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_dimension(
    curve: *const kw_bezier_curve,
    out: *mut usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe { write_out(out, bezier_ref(curve)?.dimension(), "out") })
}

/// Whether the curve was created with weights, into `*out`.
///
/// # Safety
/// `curve` must be a live handle; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_is_rational(
    curve: *const kw_bezier_curve,
    out: *mut bool,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe { write_out(out, bezier_ref(curve)?.is_rational(), "out") })
}

/// The Euclidean control points into `out` (`(degree + 1) * dimension` doubles). `*needed`
/// receives the count, also on `KW_STATUS_BUFFER_TOO_SMALL`, so `out = NULL, out_len = 0`
/// queries the size.
///
/// # Safety
/// `curve` live; `out` points to `out_len` writable doubles or is NULL with `out_len == 0`;
/// `needed` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_control_points(
    curve: *const kw_bezier_curve,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { bezier_ref(curve)? };
        // SAFETY: caller contract.
        unsafe { copy_out(&c.control_points(), out, out_len, needed) }
    })
}

/// The weights into `out` (`degree + 1` doubles; all 1 for a polynomial curve), with the
/// two-call convention of `kw_bezier_curve_control_points`.
///
/// # Safety
/// As for `kw_bezier_curve_control_points`.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_weights(
    curve: *const kw_bezier_curve,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { bezier_ref(curve)? };
        let w = c.weights().unwrap_or_else(|| vec![1.0; c.degree() + 1]);
        // SAFETY: caller contract.
        unsafe { copy_out(&w, out, out_len, needed) }
    })
}

/// The point at `t` (in `[0, 1]`; NaN and values outside are
/// `KW_STATUS_PARAMETER_OUT_OF_DOMAIN`) into `out[0..dimension]`, by de Casteljau's algorithm.
///
/// # Safety
/// `curve` must be a live handle; `out` must point to `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_evaluate(
    curve: *const kw_bezier_curve,
    t: f64,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { bezier_ref(curve)? };
        // SAFETY: caller contract.
        let out = unsafe { slice_mut(out, out_len, "out")? };
        c.evaluate_into(t, out)
    })
}

/// Points at `param_count` parameters into `out` (`param_count * dimension` doubles, point
/// after point). Every parameter is checked before anything is written.
///
/// # Safety
/// `curve` live; `params` holds `param_count` doubles; `out` points to `out_len` writable
/// doubles not overlapping `params`.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_evaluate_many(
    curve: *const kw_bezier_curve,
    params: *const f64,
    param_count: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { bezier_ref(curve)? };
        // SAFETY: caller contract.
        let ts = unsafe { slice(params, param_count, "params")? };
        // SAFETY: caller contract.
        let out = unsafe { slice_mut(out, out_len, "out")? };
        c.evaluate_many_into(ts, out)
    })
}

/// The point and its derivatives up to `order` (at most 64) at `t` into `out`:
/// `(order + 1) * dimension` doubles, derivative after derivative.
///
/// # Safety
/// `curve` must be a live handle; `out` must point to `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_derivatives(
    curve: *const kw_bezier_curve,
    t: f64,
    order: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { bezier_ref(curve)? };
        // SAFETY: caller contract.
        let out = unsafe { slice_mut(out, out_len, "out")? };
        c.derivatives_into(t, order, out)
    })
}

/// The blossom (polar form) `b(t_1, …, t_n)` at the `arg_count` (= degree) finite arguments
/// `args` into `out[0..dimension]`. For a rational curve, the homogeneous blossom divided by
/// its weight (`KW_STATUS_RESULT_NOT_FINITE` where that weight vanishes).
///
/// # Safety
/// `curve` live; `args` holds `arg_count` doubles (may be NULL when `arg_count == 0`); `out`
/// points to `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_blossom(
    curve: *const kw_bezier_curve,
    args: *const f64,
    arg_count: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let c = unsafe { bezier_ref(curve)? };
        let args = if args.is_null() && arg_count == 0 {
            &[][..]
        } else {
            // SAFETY: caller contract.
            unsafe { slice(args, arg_count, "args")? }
        };
        non_null(out, "out")?;
        let b = c.blossom(args)?;
        // SAFETY: caller contract.
        unsafe { write_fixed(&b, out, out_len) }
    })
}

/// Splits at `t` (strictly inside `(0, 1)`) by de Casteljau subdivision into the pieces over
/// `[0, t]` (`*left`) and `[t, 1]` (`*right`), each reparameterized to `[0, 1]`. Both outputs
/// are written, or neither.
///
/// # Safety
/// `curve` live; `left`, `right` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_split(
    curve: *const kw_bezier_curve,
    t: f64,
    left: *mut *mut kw_bezier_curve,
    right: *mut *mut kw_bezier_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { construct_pair(left, right, || bezier_ref(curve)?.split(t)) }
}

/// The piece over `[a, b]` (`0 <= a < b <= 1`) reparameterized to `[0, 1]`.
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_segment(
    curve: *const kw_bezier_curve,
    a: f64,
    b: f64,
    out: *mut *mut kw_bezier_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, |c| c.segment(a, b)) }
}

/// The same curve with its degree raised by `times` (resulting degree at most 25).
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_elevate(
    curve: *const kw_bezier_curve,
    times: usize,
    out: *mut *mut kw_bezier_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, |c| c.elevate(times)) }
}

/// Reduces the degree by `times` (resulting degree at least 1) with the least-squares
/// optimal approximation on `[0, 1]`; `*out` receives the curve and `*max_error` the largest
/// distance between the two curves over the parameters `k / 1024`, `k = 0..=1024`. Both
/// outputs are written, or neither.
///
/// # Safety
/// `curve` live; `out`, `max_error` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_reduce(
    curve: *const kw_bezier_curve,
    times: usize,
    out: *mut *mut kw_bezier_curve,
    max_error: *mut f64,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        construct_measured(out, max_error, ("out", "max_error"), || {
            let r = bezier_ref(curve)?.reduce(times)?;
            Ok((r.curve, r.max_error))
        })
    }
}

/// The curve as a clamped `kw_nurbs_curve` with knots `[0, …, 0, 1, …, 1]` (degree 0 has no
/// B-spline form: `KW_STATUS_INVALID_DEGREE`).
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_curve_to_nurbs(
    curve: *const kw_bezier_curve,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, BezierCurve::to_nurbs) }
}

/// The Bezier form of a single-span NURBS curve (`degree + 1` control points, clamped or
/// not), its domain mapped onto `[0, 1]`. More control points: `KW_STATUS_COUNT_MISMATCH`.
///
/// # Safety
/// `curve` a live `kw_nurbs_curve`; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_to_bezier_curve(
    curve: *const kw_nurbs_curve,
    out: *mut *mut kw_bezier_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, BezierCurve::from_nurbs) }
}

/// Converts `point_count` coefficient points of `dimension` with `f` and writes the
/// `point_count * dimension` results to `out`.
///
/// # Safety
/// As for the exported conversions.
unsafe fn convert(
    input: *const f64,
    point_count: usize,
    dimension: usize,
    out: *mut f64,
    out_len: usize,
    f: impl FnOnce(&[f64], usize) -> Result<Vec<f64>>,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let p = unsafe { polygon(input, point_count, dimension)? };
        non_null(out, "out")?;
        let q = f(p, dimension)?;
        // SAFETY: caller contract.
        unsafe { write_fixed(&q, out, out_len) }
    })
}

/// Power coefficients `a_0, …, a_n` (`C(t) = Σ a_j t^j` on `[0, 1]`) of the polynomial Bezier
/// curve with the `point_count` (1..=26) control points `points`, into `out`
/// (`point_count * dimension` doubles).
///
/// # Safety
/// `points` holds `point_count * dimension` doubles; `out` `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_to_power(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        convert(points, point_count, dimension, out, out_len, |p, d| {
            basis_change::bezier_to_power(p, d)
        })
    }
}

/// Bezier control points of the polynomial with the `coeff_count` power coefficients
/// `coeffs` (point after point, `a_0` first), into `out` (`coeff_count * dimension` doubles).
///
/// # Safety
/// `coeffs` holds `coeff_count * dimension` doubles; `out` `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_power_to_bezier(
    coeffs: *const f64,
    coeff_count: usize,
    dimension: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        convert(coeffs, coeff_count, dimension, out, out_len, |p, d| {
            basis_change::power_to_bezier(p, d)
        })
    }
}

/// Cubic Bezier points from the Hermite data `C(0), C(1), C'(0), C'(1)` (`point_count` must
/// be 4), into `out` (`4 * dimension` doubles).
///
/// # Safety
/// `data` holds `point_count * dimension` doubles; `out` `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_hermite_to_bezier(
    data: *const f64,
    point_count: usize,
    dimension: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        convert(data, point_count, dimension, out, out_len, |p, d| {
            basis_change::hermite_to_bezier(p, d)
        })
    }
}

/// The Hermite data `C(0), C(1), C'(0), C'(1)` of the cubic Bezier curve with the
/// `point_count` (= 4) control points `points`, into `out` (`4 * dimension` doubles).
///
/// # Safety
/// `points` holds `point_count * dimension` doubles; `out` `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_to_hermite(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        convert(points, point_count, dimension, out, out_len, |p, d| {
            basis_change::bezier_to_hermite(p, d)
        })
    }
}

/// Writes a basis matrix built by `make` to `out`.
///
/// # Safety
/// `out` must be NULL or point to `out_len` writable doubles.
unsafe fn matrix(
    out: *mut f64,
    out_len: usize,
    make: impl FnOnce() -> Result<Vec<f64>>,
) -> kw_status {
    guard(|| {
        non_null(out, "out")?;
        let m = make()?;
        // SAFETY: caller contract.
        unsafe { write_fixed(&m, out, out_len) }
    })
}

/// The `(degree+1)²` Bernstein → power matrix, row-major: `M_ij = C(n,j) C(j,i) (-1)^(j-i)`,
/// so `B_i^n(t) = Σ_j M_ij t^j` and power coefficients are `a_j = Σ_i M_ij P_i`.
///
/// # Safety
/// `out` points to `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_power_matrix(
    degree: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        matrix(out, out_len, || {
            basis_change::bezier_to_power_matrix(degree)
        })
    }
}

/// The inverse of `kw_bezier_power_matrix`: `N_ij = C(j,i) / C(n,i)` (`t^i = Σ_j N_ij B_j^n`).
///
/// # Safety
/// `out` points to `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_power_bezier_matrix(
    degree: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        matrix(out, out_len, || {
            basis_change::power_to_bezier_matrix(degree)
        })
    }
}

/// The 4×4 cubic Hermite → Bezier matrix, row-major; row `k` is the Hermite function of
/// datum `k` (`C(0), C(1), C'(0), C'(1)`) in the cubic Bernstein basis.
///
/// # Safety
/// `out` points to `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_hermite_bezier_matrix(out: *mut f64, out_len: usize) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        matrix(out, out_len, || {
            Ok(basis_change::hermite_to_bezier_matrix().to_vec())
        })
    }
}

/// The inverse of `kw_hermite_bezier_matrix`: row `j` is `B_j^3` in the Hermite basis.
///
/// # Safety
/// `out` points to `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_bezier_hermite_matrix(out: *mut f64, out_len: usize) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        matrix(out, out_len, || {
            Ok(basis_change::bezier_to_hermite_matrix().to_vec())
        })
    }
}
