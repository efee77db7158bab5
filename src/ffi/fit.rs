//! Curve fitting through the C ABI.

use super::curve::kw_nurbs_curve;
use super::handle::{construct, construct_measured};
use super::status::kw_status;
use super::util::{check_dimension, polygon, slice};
use crate::curve::approx;
use crate::curve::fit::{self, KnotPlacement, Parameterization};
use crate::error::Error;

/// Parameters `t_k = k / (n - 1)` for `n` points.
pub const KW_PARAM_UNIFORM: u32 = 0;
/// Parameter steps proportional to the distances between consecutive points.
pub const KW_PARAM_CHORD_LENGTH: u32 = 1;
/// Parameter steps proportional to the square roots of those distances.
pub const KW_PARAM_CENTRIPETAL: u32 = 2;
/// Universal parameters (Lim 1999): where the basis functions on uniform knots peak; the
/// interpolation knots are then those uniform knots.
pub const KW_PARAM_UNIVERSAL: u32 = 3;
/// Interior knots by averaging the parameters (de Boor).
pub const KW_KNOTS_AVERAGE: u32 = 0;
/// Uniformly spaced interior knots.
pub const KW_KNOTS_UNIFORM: u32 = 1;

fn parameterization(code: u32) -> Result<Parameterization, Error> {
    match code {
        KW_PARAM_UNIFORM => Ok(Parameterization::Uniform),
        KW_PARAM_CHORD_LENGTH => Ok(Parameterization::ChordLength),
        KW_PARAM_CENTRIPETAL => Ok(Parameterization::Centripetal),
        KW_PARAM_UNIVERSAL => Ok(Parameterization::Universal),
        other => Err(Error::InvalidArgument(format!(
            "parameterization {other} is not a KW_PARAM_* value (0 to 3)"
        ))),
    }
}

fn knot_placement(code: u32) -> Result<KnotPlacement, Error> {
    match code {
        KW_KNOTS_AVERAGE => Ok(KnotPlacement::Average),
        KW_KNOTS_UNIFORM => Ok(KnotPlacement::Uniform),
        other => Err(Error::InvalidArgument(format!(
            "knot placement {other} is not KW_KNOTS_AVERAGE (0) or KW_KNOTS_UNIFORM (1)"
        ))),
    }
}

/// The clamped B-spline of `degree` through the `point_count` points (`dimension` coordinates
/// each, in order), with parameters chosen by `param` (`KW_PARAM_*`) and knots by `knots`
/// (`KW_KNOTS_*`; ignored for `KW_PARAM_UNIVERSAL`, which uses uniform knots); the domain is
/// [0, 1] and the curve passes through point k at its parameter.
/// Errors: an unknown `param` or `knots` value (`KW_STATUS_INVALID_ARGUMENT`), coinciding
/// consecutive points for chord-length and centripetal parameters
/// (`KW_STATUS_COINCIDENT_POINTS`), a singular or ill-conditioned system (uniform knots with
/// uneven parameters; the result is checked to pass within 1e-9 of the point set's size through
/// every point; `KW_STATUS_ILL_CONDITIONED`), too few points for the degree, bad dimension or
/// degree, non-finite coordinates.
///
/// # Safety
/// `points` holds `point_count * dimension` doubles; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_interpolate(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    degree: usize,
    param: u32,
    knots: u32,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: caller contract.
    unsafe {
        construct(out, || {
            let method = parameterization(param)?;
            let placement = knot_placement(knots)?;
            let p = polygon(points, point_count, dimension)?;
            fit::interpolate(p, dimension, degree, method, placement)
        })
    }
}

/// The clamped B-spline of `degree` (at least 2) through the `point_count` points (at least 2
/// and at least `degree - 1`) whose first derivatives at the start and end are
/// `start_tangent` and `end_tangent` (`dimension` doubles each), with parameters chosen by
/// `param` (`KW_PARAM_*`) and knots averaged as in The NURBS Book eq. 9.22; `point_count + 2`
/// control points, domain [0, 1]. The tangents are derivatives with respect to that [0, 1]
/// parameter: for a unit direction, scale it by about the curve's length.
/// Errors: degree 1 (`KW_STATUS_INVALID_DEGREE`), non-finite tangents, and as
/// [`kw_interpolate`].
///
/// # Safety
/// `points` holds `point_count * dimension` doubles, `start_tangent` and `end_tangent`
/// `dimension` each; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_interpolate_tangents(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    degree: usize,
    param: u32,
    start_tangent: *const f64,
    end_tangent: *const f64,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: caller contract; the dimension sizing the tangents is small and checked.
    unsafe {
        construct(out, || {
            let method = parameterization(param)?;
            let p = polygon(points, point_count, dimension)?;
            check_dimension(dimension)?;
            let d0 = slice(start_tangent, dimension, "start_tangent")?;
            let d1 = slice(end_tangent, dimension, "end_tangent")?;
            fit::interpolate_tangents(p, dimension, degree, method, d0, d1)
        })
    }
}

/// Writes a fit's curve and largest error (both or neither), the outputs checked first.
///
/// # Safety
/// `out_curve` and `out_max_error` NULL or writable.
unsafe fn fitted(
    out_curve: *mut *mut kw_nurbs_curve,
    out_max_error: *mut f64,
    fit: impl FnOnce() -> Result<approx::Approximation, Error>,
) -> kw_status {
    let names = ("out_curve", "out_max_error");
    // SAFETY: forwarded caller contract.
    unsafe {
        construct_measured(out_curve, out_max_error, names, || {
            fit().map(|a| (a.curve, a.max_error))
        })
    }
}

/// The least-squares B-spline of `degree` with `control_count` control points
/// (`degree + 1 <= control_count <= point_count`) to the `point_count` points, at the
/// parameters `param` (`KW_PARAM_*`) assigns, domain [0, 1]: the first and last points are
/// interpolated and the interior control points minimize the sum of squared distances at the
/// parameters (The NURBS Book §9.4.1; knots spread so that the problem is well posed; with
/// `control_count == point_count` the curve interpolates). `*out_max_error` receives the
/// largest distance from a point to the curve at its parameter.
/// Errors: `control_count` below `degree + 1` (`KW_STATUS_TOO_FEW_CONTROL_POINTS`) or above
/// `point_count` (`KW_STATUS_INVALID_ARGUMENT`), an unknown `param`, coinciding consecutive
/// points (chord-length and centripetal), a rank-deficient fit (`KW_STATUS_ILL_CONDITIONED`),
/// bad dimension or degree, non-finite coordinates.
///
/// # Safety
/// `points` holds `point_count * dimension` doubles; `out_curve`, `out_max_error` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_approximate(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    degree: usize,
    control_count: usize,
    param: u32,
    out_curve: *mut *mut kw_nurbs_curve,
    out_max_error: *mut f64,
) -> kw_status {
    // SAFETY: caller contract.
    unsafe {
        fitted(out_curve, out_max_error, || {
            let method = parameterization(param)?;
            let p = polygon(points, point_count, dimension)?;
            approx::approximate(p, dimension, degree, control_count, method)
        })
    }
}

/// The least-squares B-spline of `degree` (as [`kw_approximate`]) whose largest distance to
/// the points at their parameters is at most `tol`, with a control-point count `c` such that
/// `c - 1` control points miss `tol` (or `c = degree + 1`): found by doubling and bisection,
/// `O(log n)` fits. `*out_max_error` receives the achieved largest distance.
/// Errors: `tol` not positive and finite (`KW_STATUS_INVALID_TOLERANCE`), not even
/// interpolation meets `tol` (`KW_STATUS_NOT_CONVERGED`), and as [`kw_approximate`].
///
/// # Safety
/// `points` holds `point_count * dimension` doubles; `out_curve`, `out_max_error` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_approximate_tolerance(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    degree: usize,
    tol: f64,
    param: u32,
    out_curve: *mut *mut kw_nurbs_curve,
    out_max_error: *mut f64,
) -> kw_status {
    // SAFETY: caller contract.
    unsafe {
        fitted(out_curve, out_max_error, || {
            let method = parameterization(param)?;
            let p = polygon(points, point_count, dimension)?;
            approx::approximate_tolerance(p, dimension, degree, tol, method)
        })
    }
}
