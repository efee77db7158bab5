//! Polynomial and piecewise polynomial interpolation: Lagrange interpolation in barycentric
//! form, the Neville and Aitken tableaux at a fixed parameter, cubic Hermite segments and
//! splines, Catmull–Rom splines (uniform, centripetal, chordal) and C2 cubic splines with
//! natural, clamped, not-a-knot and periodic end conditions.
//!
//! Points are flat `f64` arrays, point after point, of dimension 1..=4. Curve results are
//! polynomial [`NurbsCurve`](crate::curve::NurbsCurve)s that pass through the given points at
//! the given parameters.

pub mod catmull_rom;
pub mod cubic_spline;
pub mod hermite;
pub mod lagrange;
pub mod neville;

pub use catmull_rom::catmull_rom;
pub use cubic_spline::{cubic_spline, EndCondition};
pub use hermite::{hermite_basis, hermite_segment, hermite_spline};
pub use lagrange::{Lagrange, LagrangeBasis};
pub use neville::{aitken, neville, Neville};

use crate::error::{Error, InputKind, Result};
use crate::limits::{point_count, MAX_CONTROL_POINTS};

/// [`check_points`], and one parameter per point ([`Error::CountMismatch`] otherwise).
pub(crate) fn check_params_points(params: &[f64], points: &[f64], dim: usize) -> Result<usize> {
    let n = check_points(points, dim)?;
    if n != params.len() {
        return Err(Error::CountMismatch {
            what: "parameters",
            expected: n,
            found: params.len(),
        });
    }
    Ok(n)
}

/// Checks the dimension and that `coords` holds whole points, all finite; returns the count.
pub(crate) fn check_points(coords: &[f64], dim: usize) -> Result<usize> {
    let n = point_count(coords, dim, "point coordinates")?;
    if n > MAX_CONTROL_POINTS {
        return Err(Error::SizeOverflow { what: "points" });
    }
    check_finite(coords, InputKind::Point)?;
    Ok(n)
}

/// [`Error::NonFinite`] for the first NaN or infinity in `values`.
pub(crate) fn check_finite(values: &[f64], kind: InputKind) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::NonFinite {
            kind,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// Finite, strictly increasing parameters: an equal neighbour is
/// [`Error::RepeatedParameter`], a smaller one [`Error::KnotsDecreasing`].
pub(crate) fn check_increasing(params: &[f64]) -> Result<()> {
    check_finite(params, InputKind::Parameter)?;
    for (i, w) in params.windows(2).enumerate() {
        if w[1] == w[0] {
            return Err(Error::RepeatedParameter {
                index: i + 1,
                value: w[1],
            });
        }
        if w[1] < w[0] {
            return Err(Error::KnotsDecreasing {
                index: i + 1,
                previous: w[0],
                value: w[1],
            });
        }
    }
    Ok(())
}

/// Finite, pairwise distinct parameters in any order (O(n log n) by sorting indices). The
/// error names the larger index of the first equal pair found.
pub(crate) fn check_distinct(params: &[f64]) -> Result<()> {
    check_finite(params, InputKind::Parameter)?;
    let mut order: Vec<usize> = (0..params.len()).collect();
    order.sort_by(|&a, &b| params[a].total_cmp(&params[b]).then(a.cmp(&b)));
    for w in order.windows(2) {
        // -0.0 and 0.0 sort apart under total_cmp but are the same parameter.
        if params[w[0]] == params[w[1]] {
            return Err(Error::RepeatedParameter {
                index: w[0].max(w[1]),
                value: params[w[1]],
            });
        }
    }
    // total_cmp places -0.0 just before 0.0, so an equal pair is always adjacent.
    Ok(())
}

/// Left- and right-hand derivatives up to `order` at an interior parameter `t`, from the two
/// halves of a split (the left half's domain ends at `t`, so its derivatives there are one-sided).
#[cfg(test)]
pub(crate) fn one_sided(
    c: &crate::curve::NurbsCurve,
    t: f64,
    order: usize,
) -> (Vec<f64>, Vec<f64>) {
    let (l, r) = c.split(t).unwrap();
    (
        l.derivatives(t, order).unwrap(),
        r.derivatives(t, order).unwrap(),
    )
}

/// The largest absolute coordinate difference, for test and validation helpers.
#[cfg(test)]
pub(crate) fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
