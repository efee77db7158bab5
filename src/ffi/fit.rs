//! Curve fitting through the C ABI.

use std::sync::Arc;

use super::curve::{into_handle, kw_nurbs_curve};
use super::status::{guard, kw_status};
use super::util::{non_null, polygon};
use crate::curve::fit::{self, KnotPlacement, Parameterization};
use crate::error::Error;

/// Parameters `t_k = k / (n - 1)` for `n` points.
pub const KW_PARAM_UNIFORM: u32 = 0;
/// Parameter steps proportional to the distances between consecutive points.
pub const KW_PARAM_CHORD_LENGTH: u32 = 1;
/// Parameter steps proportional to the square roots of those distances.
pub const KW_PARAM_CENTRIPETAL: u32 = 2;
/// Interior knots by averaging the parameters (de Boor).
pub const KW_KNOTS_AVERAGE: u32 = 0;
/// Uniformly spaced interior knots.
pub const KW_KNOTS_UNIFORM: u32 = 1;

fn parameterization(code: u32) -> Result<Parameterization, Error> {
    match code {
        KW_PARAM_UNIFORM => Ok(Parameterization::Uniform),
        KW_PARAM_CHORD_LENGTH => Ok(Parameterization::ChordLength),
        KW_PARAM_CENTRIPETAL => Ok(Parameterization::Centripetal),
        other => Err(Error::InvalidArgument(format!(
            "parameterization {other} is not KW_PARAM_UNIFORM (0), _CHORD_LENGTH (1) or _CENTRIPETAL (2)"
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
/// (`KW_KNOTS_*`); the domain is [0, 1] and the curve passes through point k at its parameter.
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
    guard(|| {
        non_null(out, "out")?;
        let method = parameterization(param)?;
        let placement = knot_placement(knots)?;
        // SAFETY: caller contract.
        let p = unsafe { polygon(points, point_count, dimension)? };
        let c = fit::interpolate(p, dimension, degree, method, placement)?;
        // SAFETY: checked non-NULL.
        unsafe { out.write(into_handle(Arc::new(c))) };
        Ok(())
    })
}
