//! Operations on `kw_nurbs_curve` that produce new curves: knot insertion, refinement and
//! removal, degree elevation, splitting, Bezier decomposition, clamping, reversal and
//! reparameterization. Each returns new handles; the input is never modified.

use std::sync::Arc;

use super::curve::{curve_ref, kw_nurbs_curve};
use super::handle::{
    borrow, construct, construct_pair, create, emit, free, into_raw, unary, Opaque,
};
use super::status::{guard, kw_status};
use super::util::{non_null, slice, write_out};
use crate::curve::NurbsCurve;
use crate::error::Error;

/// Inserts the knot `u` `times` times (Boehm). The result describes the same curve.
/// Errors: `u` outside the domain or NaN, a resulting multiplicity above the degree
/// (degree + 1 at the first and last knot value).
///
/// # Safety
/// `curve` must be a live handle; `out` a writable pointer.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_insert_knot(
    curve: *const kw_nurbs_curve,
    u: f64,
    times: usize,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, |c| c.insert_knot(u, times)) }
}

/// Inserts all `knot_count` values of the non-decreasing array `knots` at once (knot
/// refinement, The NURBS Book A5.4). The result describes the same curve.
///
/// # Safety
/// `curve` live; `knots` holds `knot_count` doubles; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_refine(
    curve: *const kw_nurbs_curve,
    knots: *const f64,
    knot_count: usize,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: caller contract on `knots`.
    let knots = unsafe { slice(knots, knot_count, "knots") };
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, |c| c.refine(knots?)) }
}

/// Knot refinement by the Oslo algorithm: every new control point computed independently as
/// a blossom of the old curve. Same inputs, result (to rounding) and errors as
/// `kw_nurbs_curve_refine`.
///
/// # Safety
/// `curve` live; `knots` holds `knot_count` doubles; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_refine_oslo(
    curve: *const kw_nurbs_curve,
    knots: *const f64,
    knot_count: usize,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: caller contract on `knots`.
    let knots = unsafe { slice(knots, knot_count, "knots") };
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, |c| c.refine_oslo(knots?)) }
}

/// Removes the interior knot `u` up to `times` times while the curve moves by at most `tol`.
/// `*out` receives the new curve, `*removed` how many removals succeeded (possibly 0, then
/// `*out` is a copy) and `*error` the largest deviation measured (32 samples per span).
/// Errors: `tol` not positive and finite, `u` not an interior knot, `times` above its
/// multiplicity.
///
/// # Safety
/// `curve` live; `out`, `removed`, `error` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_remove_knot(
    curve: *const kw_nurbs_curve,
    u: f64,
    times: usize,
    tol: f64,
    out: *mut *mut kw_nurbs_curve,
    removed: *mut usize,
    error: *mut f64,
) -> kw_status {
    guard(|| {
        non_null(out, "out")?;
        non_null(removed, "removed")?;
        non_null(error, "error")?;
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        let r = c.remove_knot(u, times, tol)?;
        // SAFETY: all three checked non-NULL; writable by contract.
        unsafe {
            removed.write(r.removed);
            error.write(r.error);
            emit(out, r.curve);
        }
        Ok(())
    })
}

/// Raises the degree by `times` (blossom averaging over knot-inserted control points: convex
/// combinations only, no knot removal). Unclamped curves are clamped first;
/// the curve over its domain is unchanged. Errors: a resulting degree above 25.
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_elevate_degree(
    curve: *const kw_nurbs_curve,
    times: usize,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, |c| c.elevate_degree(times)) }
}

/// Splits at `t` (strictly inside the domain) into the pieces over `[a, t]` (`*left`) and
/// `[t, b]` (`*right`). Both outputs are written, or neither.
///
/// # Safety
/// `curve` live; `left`, `right` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_split(
    curve: *const kw_nurbs_curve,
    t: f64,
    left: *mut *mut kw_nurbs_curve,
    right: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { construct_pair(left, right, || curve_ref(curve)?.split(t)) }
}

/// The piece over `[t0, t1]` (inside the domain, `t0 < t1`) with the same parameterization.
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_segment(
    curve: *const kw_nurbs_curve,
    t0: f64,
    t1: f64,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, |c| c.segment(t0, t1)) }
}

/// The same curve with a clamped knot vector over the same domain.
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_clamp(
    curve: *const kw_nurbs_curve,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, NurbsCurve::clamp) }
}

/// The same curve over the same domain with unclamped end knots (The NURBS Book A12.1): the
/// knots beyond each domain end continue the spacing at the other end.
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_unclamp(
    curve: *const kw_nurbs_curve,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, NurbsCurve::unclamp) }
}

/// The curve traversed backwards over the same domain: `C'(t) = C(a + b - t)`.
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_reverse(
    curve: *const kw_nurbs_curve,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, NurbsCurve::reverse) }
}

/// The same curve with its domain mapped affinely onto `[start, end]` (finite, `start < end`).
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_reparameterize(
    curve: *const kw_nurbs_curve,
    start: f64,
    end: f64,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, |c| c.reparameterize(start, end)) }
}

/// Opaque list of curves (e.g. Bezier segments). Read with `kw_nurbs_curve_list_len` and
/// `kw_nurbs_curve_list_get`, release with `kw_nurbs_curve_list_free`.
pub struct kw_nurbs_curve_list {
    _private: [u8; 0],
}

// SAFETY: never constructed in Rust; its handles come from `handle::into_raw`.
unsafe impl Opaque for kw_nurbs_curve_list {
    type Inner = Vec<Arc<NurbsCurve>>;
    const ARGUMENT: &'static str = "list";
}

/// The Bezier segments of the curve, one per non-empty knot interval of the domain, in order.
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_to_bezier(
    curve: *const kw_nurbs_curve,
    out: *mut *mut kw_nurbs_curve_list,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        create(out, || {
            let segments = curve_ref(curve)?.to_bezier()?;
            Ok(segments.into_iter().map(Arc::new).collect())
        })
    }
}

/// The number of curves in the list.
///
/// # Safety
/// `list` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_list_len(
    list: *const kw_nurbs_curve_list,
    out: *mut usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        non_null(out, "out")?;
        write_out(out, borrow(list)?.len(), "out")
    })
}

/// A new handle to curve `index` of the list (free it with `kw_nurbs_curve_free`; it stays
/// valid after the list is freed). Errors: `index` out of range.
///
/// # Safety
/// `list` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_list_get(
    list: *const kw_nurbs_curve_list,
    index: usize,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    guard(|| {
        non_null(out, "out")?;
        // SAFETY: caller contract.
        let l = unsafe { borrow(list)? };
        let c = l.get(index).ok_or(Error::IndexOutOfRange {
            index,
            len: l.len(),
        })?;
        // SAFETY: checked non-NULL.
        unsafe { out.write(into_raw(c.clone())) };
        Ok(())
    })
}

/// Releases a list. `NULL` is a no-op.
///
/// # Safety
/// `list` must be NULL or a live list handle, not used again afterwards.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_list_free(list: *mut kw_nurbs_curve_list) {
    // SAFETY: forwarded caller contract.
    unsafe { free(list) }
}

/// A 3D vector passed by value.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct kw_vec3 {
    /// x coordinate.
    pub x: f64,
    /// y coordinate.
    pub y: f64,
    /// z coordinate.
    pub z: f64,
}

impl From<kw_vec3> for crate::math::DVec3 {
    fn from(v: kw_vec3) -> Self {
        crate::math::DVec3::new(v.x, v.y, v.z)
    }
}

/// The full circle of `radius` around `center` in the plane with normal `normal` (3D,
/// 9 control points, domain [0, 1], exact). It starts at `center + radius x̂`, `x̂` the unit
/// vector along `normal × e` for the coordinate axis `e` least aligned with the normal, and
/// runs counter-clockwise seen from the normal's tip. Errors (`KW_STATUS_INVALID_ARGUMENT`):
/// radius not positive and finite, zero or non-finite normal, non-finite centre.
///
/// # Safety
/// `out` must be writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_circle(
    center: kw_vec3,
    normal: kw_vec3,
    radius: f64,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        construct(out, || {
            NurbsCurve::circle(center.into(), normal.into(), radius)
        })
    }
}

/// The elliptical arc `center + rx cos θ x̂ + ry sin θ ŷ`, θ from `start` to `end` radians
/// (`0 < end - start <= 2π`), as an exact 3D rational quadratic on [0, 1]. `x_axis` and
/// `y_axis` are normalized but not orthogonalized: they must be perpendicular (|cos| ≤ 1e-12).
/// A circular arc is `rx == ry`. Errors (`KW_STATUS_INVALID_ARGUMENT`): radii not positive and
/// finite, bad sweep, zero or non-perpendicular axes, non-finite input.
///
/// # Safety
/// `out` must be writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_nurbs_curve_ellipse_arc(
    center: kw_vec3,
    x_axis: kw_vec3,
    y_axis: kw_vec3,
    rx: f64,
    ry: f64,
    start: f64,
    end: f64,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        construct(out, || {
            NurbsCurve::ellipse_arc(
                center.into(),
                x_axis.into(),
                y_axis.into(),
                rx,
                ry,
                start,
                end,
            )
        })
    }
}

/// The conic arc from `p0` to `p2` with end tangent directions `t0`, `t2` passing through `p`:
/// a 3D rational quadratic Bezier on [0, 1] whose middle control point is the intersection of
/// the tangent lines (ellipse, parabola or hyperbola as the middle weight is below, at or above
/// 1). Errors (`KW_STATUS_INVALID_ARGUMENT`): non-finite input, parallel or skew tangent lines,
/// `p` off the plane or outside the control triangle.
///
/// # Safety
/// `out` must be writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_conic_arc(
    p0: kw_vec3,
    t0: kw_vec3,
    p2: kw_vec3,
    t2: kw_vec3,
    p: kw_vec3,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        construct(out, || {
            NurbsCurve::conic_arc(p0.into(), t0.into(), p2.into(), t2.into(), p.into())
        })
    }
}
