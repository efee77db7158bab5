//! Curve subdivision schemes through the C ABI. Results use the two-call convention: `*needed`
//! receives the number of doubles of the refined polygon, and `out` is written only when
//! `out_len` is large enough (`out = NULL, out_len = 0` queries the size).

use super::curve::kw_nurbs_curve;
use super::handle::construct;
use super::status::{guard, kw_status};
use super::util::{polygon, slice, two_call};
use crate::curve::subdivision::{self, Mask};
use crate::error::Result;

/// Runs `f` on the polygon and copies the result out with the two-call convention.
///
/// # Safety
/// As for the exported functions below.
unsafe fn run(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
    f: impl FnOnce(&[f64]) -> Result<Vec<f64>>,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        two_call(out, out_len, needed, || {
            f(polygon(points, point_count, dimension)?)
        })
    })
}

/// `levels` steps of Chaikin corner cutting on a polygon of `point_count` points of
/// `dimension` (1..=4) coordinates; open polygons give `2n - 2` points per step, closed `2n`.
/// The limit is the uniform quadratic B-spline. At most 30 levels and 2^26 output points.
///
/// # Safety
/// `points` holds `point_count * dimension` doubles; `out` `out_len` writable doubles (or
/// NULL with `out_len == 0`); `needed` writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_subdivide_chaikin(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    levels: usize,
    closed: bool,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        run(points, point_count, dimension, out, out_len, needed, |p| {
            subdivision::chaikin(p, dimension, levels, closed)
        })
    }
}

/// `levels` steps of Lane–Riesenfeld refinement of `degree` (double, then average `degree`
/// times); open polygons give `2n - degree` points per step, closed `2n`.
///
/// # Safety
/// As for `kw_subdivide_chaikin`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_subdivide_lane_riesenfeld(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    degree: usize,
    levels: usize,
    closed: bool,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        run(points, point_count, dimension, out, out_len, needed, |p| {
            subdivision::lane_riesenfeld(p, dimension, degree, levels, closed)
        })
    }
}

/// `levels` steps of the interpolating 4-point scheme with tension `w` (1/16 classically);
/// open polygons (`2n - 1` points per step) use linearly extrapolated neighbours at the ends.
///
/// # Safety
/// As for `kw_subdivide_chaikin`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_subdivide_four_point(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    levels: usize,
    w: f64,
    closed: bool,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        run(points, point_count, dimension, out, out_len, needed, |p| {
            subdivision::four_point(p, dimension, levels, w, closed)
        })
    }
}

/// `levels` steps of the binary scheme with the given mask (`mask_len` coefficients; even and
/// odd ones must each sum to 1): `Q_i = Σ_k mask[k] P_{(i-k)/2}` over `i - k` even. Open
/// polygons keep the outputs whose non-zero taps all fall on points; closed ones wrap.
///
/// # Safety
/// As for `kw_subdivide_chaikin`; `mask` holds `mask_len` doubles.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_subdivide_mask(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    mask: *const f64,
    mask_len: usize,
    levels: usize,
    closed: bool,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    // SAFETY: caller contract on `mask`.
    let mask = unsafe { slice(mask, mask_len, "mask") };
    // SAFETY: forwarded caller contract.
    unsafe {
        run(points, point_count, dimension, out, out_len, needed, |p| {
            let m = Mask::new(mask?.to_vec())?;
            subdivision::subdivide(p, dimension, &m, levels, closed)
        })
    }
}

/// The limit curve of Lane–Riesenfeld subdivision of `degree` as a B-spline: uniform knots
/// `0 … n + degree` (domain `[degree, n]`) for an open polygon; for a closed one the first
/// `degree` points repeated at the end (domain `[degree, n + degree]`).
///
/// # Safety
/// `points` holds `point_count * dimension` doubles; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_lane_riesenfeld_limit(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    degree: usize,
    closed: bool,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: caller contract.
    unsafe {
        construct(out, || {
            let p = polygon(points, point_count, dimension)?;
            subdivision::lane_riesenfeld_limit(p, dimension, degree, closed)
        })
    }
}
