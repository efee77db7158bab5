//! Curve differential geometry through the C ABI.

use super::curve::{curve_ref, kw_nurbs_curve};
use super::curve_ops::kw_vec3;
use super::status::{guard, kw_status};
use super::util::{non_null, slice, slice_mut};
use crate::error::Error;
use crate::math::DVec3;

impl From<DVec3> for kw_vec3 {
    fn from(v: DVec3) -> Self {
        kw_vec3 {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

/// Computes a scalar of the curve and writes it to `*out`.
///
/// # Safety
/// `curve` NULL or live; `out` NULL or writable.
unsafe fn scalar(
    curve: *const kw_nurbs_curve,
    out: *mut f64,
    f: impl FnOnce(&crate::curve::NurbsCurve) -> crate::error::Result<f64>,
) -> kw_status {
    guard(|| {
        non_null(out, "out")?;
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        let v = f(c)?;
        // SAFETY: checked non-NULL.
        unsafe { out.write(v) };
        Ok(())
    })
}

/// Length of the curve between the parameters `t0` and `t1` (either order, inside the
/// domain) to the absolute tolerance `tol` (adaptive Gauss–Kronrod per knot interval).
/// Errors: `tol` not positive and finite, parameters outside the domain or NaN.
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_arc_length(
    curve: *const kw_nurbs_curve,
    t0: f64,
    t1: f64,
    tol: f64,
    out: *mut f64,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { scalar(curve, out, |c| c.arc_length_between(t0, t1, tol)) }
}

/// The parameter at which the length from the domain start equals `s` (0 ≤ s ≤ length), to
/// `tol` in length. Errors: `s` outside that range (`KW_STATUS_INVALID_ARGUMENT`), bad `tol`.
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_param_at_length(
    curve: *const kw_nurbs_curve,
    s: f64,
    tol: f64,
    out: *mut f64,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { scalar(curve, out, |c| c.param_at_length(s, tol)) }
}

/// Curvature at `t` (curves of dimension 1 to 3; 0 where `C' × C''` vanishes).
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_curvature(
    curve: *const kw_nurbs_curve,
    t: f64,
    out: *mut f64,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { scalar(curve, out, |c| c.curvature(t)) }
}

/// Curvature at `param_count` parameters into `out` (`out_len >= param_count` doubles), the
/// same values as `kw_nurbs_curve_curvature` at each. Every parameter is checked first, and
/// `out` is written only on success. Work is split across threads above 16384 parameters.
///
/// # Safety
/// `curve` live; `params` holds `param_count` doubles; `out` points to `out_len` writable
/// doubles not overlapping `params`.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_curvature_many(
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
        if out.len() < ts.len() {
            return Err(Error::BufferTooSmall {
                needed: ts.len(),
                provided: out.len(),
            });
        }
        // Computed into scratch so that an error (a derivative beyond the double range at some
        // parameter) leaves `out` untouched.
        let mut scratch = crate::limits::try_zeroed(ts.len())?;
        c.curvature_many_into(ts, &mut scratch)?;
        out[..ts.len()].copy_from_slice(&scratch);
        Ok(())
    })
}

/// Torsion at `t` (0 where `C' × C''` vanishes and for planar curves).
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_torsion(
    curve: *const kw_nurbs_curve,
    t: f64,
    out: *mut f64,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { scalar(curve, out, |c| c.torsion(t)) }
}

/// The Frenet frame at `t`: unit tangent, principal normal and binormal (3D; 2D curves lie in
/// z = 0). Where the normal is undefined (straight pieces, inflections) it is a fixed unit
/// vector perpendicular to the tangent; at zero speed the tangent follows the first
/// non-vanishing derivative. All three outputs are written, or none.
///
/// # Safety
/// `curve` live; `tangent`, `normal`, `binormal` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_frame(
    curve: *const kw_nurbs_curve,
    t: f64,
    tangent: *mut kw_vec3,
    normal: *mut kw_vec3,
    binormal: *mut kw_vec3,
) -> kw_status {
    guard(|| {
        non_null(tangent, "tangent")?;
        non_null(normal, "normal")?;
        non_null(binormal, "binormal")?;
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        let [tt, n, b] = c.frame(t)?;
        // SAFETY: all three checked non-NULL.
        unsafe {
            tangent.write(tt.into());
            normal.write(n.into());
            binormal.write(b.into());
        }
        Ok(())
    })
}

/// The osculating circle at `t`: centre and radius. Errors where the curvature is 0
/// (`KW_STATUS_INVALID_ARGUMENT`). Both outputs are written, or neither.
///
/// # Safety
/// `curve` live; `center`, `radius` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_osculating_circle(
    curve: *const kw_nurbs_curve,
    t: f64,
    center: *mut kw_vec3,
    radius: *mut f64,
) -> kw_status {
    guard(|| {
        non_null(center, "center")?;
        non_null(radius, "radius")?;
        // SAFETY: caller contract.
        let c = unsafe { curve_ref(curve)? };
        let (cc, r) = c.osculating_circle(t)?;
        // SAFETY: both checked non-NULL.
        unsafe {
            center.write(cc.into());
            radius.write(r);
        }
        Ok(())
    })
}
