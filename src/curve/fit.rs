//! Global B-spline interpolation of points (The NURBS Book §9.2.1, A9.1).
//!
//! Parameters `t_k` in `[0, 1]` are assigned to the points (uniformly, by chord length, or
//! centripetally: steps proportional to `|Q_k - Q_{k-1}|^e` with `e = 1` or `1/2`, Lee 1989),
//! knots are placed by averaging the parameters (de Boor, eq. 9.8, which satisfies the
//! Schoenberg–Whitney conditions) or uniformly, and the banded, totally positive collocation
//! system `Σ_i N_{i,p}(t_k) P_i = Q_k` is solved without pivoting.

use crate::basis::bspline::{basis_funs, ORDER_MAX};
use crate::basis::KnotVector;
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};
use crate::limits::{MAX_CONTROL_POINTS, MAX_DEGREE, MAX_DIMENSION};
use crate::math::banded::BandedLu;

/// How parameters are assigned to the points to interpolate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameterization {
    /// `t_k = k / (n - 1)` for `n` points.
    Uniform,
    /// Steps proportional to the distances between consecutive points.
    ChordLength,
    /// Steps proportional to the square roots of those distances (Lee 1989).
    Centripetal,
}

/// How the interior knots are placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KnotPlacement {
    /// `u_{j+p} = (t_j + … + t_{j+p-1}) / p` (de Boor's averaging, eq. 9.8).
    Average,
    /// Uniformly spaced interior knots. With uneven parameters the system can be singular or
    /// ill-conditioned (reported as an error), and even an accepted curve may swing far
    /// between the points; averaged knots are the robust choice.
    Uniform,
}

/// Parameters in `[0, 1]` for `points` (`n * dim` coordinates).
///
/// Errors: fewer than 2 points; for chord-length and centripetal parameters, two consecutive
/// points that coincide ([`Error::CoincidentPoints`]).
pub fn parameters(points: &[f64], dim: usize, method: Parameterization) -> Result<Vec<f64>> {
    let n = points.len() / dim;
    if n < 2 {
        return Err(Error::TooFewControlPoints {
            needed: 2,
            found: n,
        });
    }
    let exponent = match method {
        Parameterization::Uniform => {
            return Ok((0..n).map(|k| k as f64 / (n - 1) as f64).collect());
        }
        Parameterization::ChordLength => 1.0,
        Parameterization::Centripetal => 0.5,
    };
    let mut steps = Vec::with_capacity(n - 1);
    for k in 1..n {
        let d = points[(k - 1) * dim..k * dim]
            .iter()
            .zip(&points[k * dim..(k + 1) * dim])
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        if d.is_nan() || d <= 0.0 {
            return Err(Error::CoincidentPoints {
                first: k - 1,
                second: k,
            });
        }
        steps.push(d.powf(exponent));
    }
    let total: f64 = steps.iter().sum();
    let mut t = Vec::with_capacity(n);
    let mut acc = 0.0;
    t.push(0.0);
    for s in &steps[..n - 2] {
        acc += s;
        t.push(acc / total);
    }
    t.push(1.0);
    Ok(t)
}

/// The clamped B-spline of `degree` through every point of `points` (`n * dim` coordinates,
/// in order) at the parameters `method` assigns, with knots placed by `knots`.
///
/// Errors: dimension outside 1..=4, degree outside 1..=25, fewer than `degree + 1` points,
/// non-finite coordinates, coinciding consecutive points (chord-length and centripetal), or a
/// singular or ill-conditioned system (uniform knots with uneven parameters; the result is
/// checked against the points, within [`INTERPOLATION_TOLERANCE`] of the point set's size).
pub fn interpolate(
    points: &[f64],
    dim: usize,
    degree: usize,
    method: Parameterization,
    knots: KnotPlacement,
) -> Result<NurbsCurve> {
    if dim == 0 || dim > MAX_DIMENSION {
        return Err(Error::InvalidDimension { dimension: dim });
    }
    if degree == 0 || degree > MAX_DEGREE {
        return Err(Error::InvalidDegree { degree });
    }
    if points.len() % dim != 0 {
        return Err(Error::CountMismatch {
            what: "point coordinates",
            expected: points.len().next_multiple_of(dim),
            found: points.len(),
        });
    }
    let n = points.len() / dim;
    if n > MAX_CONTROL_POINTS {
        return Err(Error::SizeOverflow {
            what: "interpolation points",
        });
    }
    if n < degree + 1 {
        return Err(Error::TooFewControlPoints {
            needed: degree + 1,
            found: n,
        });
    }
    if let Some((index, &value)) = points.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::NonFinite {
            kind: crate::error::InputKind::Point,
            index,
            value,
        });
    }
    let p = degree;
    let t = parameters(points, dim, method)?;
    let mut u = vec![0.0; p + 1];
    for j in 1..n - p {
        u.push(match knots {
            KnotPlacement::Average => t[j..j + p].iter().sum::<f64>() / p as f64,
            KnotPlacement::Uniform => j as f64 / (n - p) as f64,
        });
    }
    u.extend(std::iter::repeat_n(1.0, p + 1));
    let kv = KnotVector::try_new(p, u)?;
    let mut a = BandedLu::zeros(n, p);
    let mut nb = [0.0; ORDER_MAX];
    for (k, &tk) in t.iter().enumerate() {
        let span = kv.find_span(tk);
        basis_funs(kv.as_slice(), span, tk, p, &mut nb);
        if !a.set_row(k, span - p, &nb[..=p]) {
            return Err(Error::IllConditioned {
                what: "the knots violate the Schoenberg–Whitney conditions (use averaged knots)"
                    .into(),
            });
        }
    }
    let lu = a.factor().ok_or_else(|| Error::IllConditioned {
        what: "the interpolation system is singular for these knots and parameters".into(),
    })?;
    let ctrl = lu.solve(points.to_vec(), dim);
    let curve = NurbsCurve::try_bspline(dim, p, kv.as_slice(), &ctrl)?;
    // Uniform knots with uneven parameters can leave the system nearly singular (Schoenberg–
    // Whitney barely met): the solve then succeeds but misses the points. Checked, not assumed.
    let mut at = vec![0.0; points.len()];
    curve.evaluate_many_into(&t, &mut at)?;
    let (lo, hi) = bounding_box(points, dim);
    let size = lo
        .iter()
        .zip(&hi)
        .map(|(a, b)| (b - a) * (b - a))
        .sum::<f64>()
        .sqrt();
    let miss = at
        .iter()
        .zip(points)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    if miss.is_nan() || miss > INTERPOLATION_TOLERANCE * size.max(f64::MIN_POSITIVE) {
        return Err(Error::IllConditioned {
            what: format!("the interpolant misses a point by {miss:e}; use averaged knots"),
        });
    }
    Ok(curve)
}

/// Largest miss, relative to the size of the point set, that [`interpolate`] accepts before
/// reporting an ill-conditioned system.
pub const INTERPOLATION_TOLERANCE: f64 = 1e-9;

fn bounding_box(points: &[f64], dim: usize) -> (Vec<f64>, Vec<f64>) {
    let mut lo = vec![f64::INFINITY; dim];
    let mut hi = vec![f64::NEG_INFINITY; dim];
    for q in points.chunks_exact(dim) {
        for c in 0..dim {
            lo[c] = lo[c].min(q[c]);
            hi[c] = hi[c].max(q[c]);
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts() -> Vec<f64> {
        vec![0., 0., 1., 2., 3., 2.5, 4., 0., 6., 1., 7., 3., 7.5, 5.]
    }

    /// The interpolant passes through every point at its parameter, for every combination.
    #[test]
    fn interpolants_hit_every_point() {
        let q = pts();
        for method in [
            Parameterization::Uniform,
            Parameterization::ChordLength,
            Parameterization::Centripetal,
        ] {
            for p in 1..=5 {
                let c = interpolate(&q, 2, p, method, KnotPlacement::Average).unwrap();
                let t = parameters(&q, 2, method).unwrap();
                for (k, &tk) in t.iter().enumerate() {
                    let v = c.evaluate(tk).unwrap();
                    assert!(
                        (v[0] - q[2 * k]).abs() <= 1e-12 && (v[1] - q[2 * k + 1]).abs() <= 1e-12
                    );
                }
            }
        }
    }

    /// Points sampled from a cubic polynomial curve at uniform parameters are interpolated
    /// by that very polynomial (the spline space contains it and the interpolant is unique).
    #[test]
    fn reproduces_cubic_polynomials() {
        let f = |t: f64| [1.0 + 2.0 * t - t * t * t, 0.5 * t * t + 3.0 * t * t * t];
        let n = 9;
        let q: Vec<f64> = (0..n).flat_map(|k| f(k as f64 / (n - 1) as f64)).collect();
        for knots in [KnotPlacement::Average, KnotPlacement::Uniform] {
            let c = interpolate(&q, 2, 3, Parameterization::Uniform, knots).unwrap();
            for i in 0..=100 {
                let t = i as f64 / 100.0;
                let (v, e) = (c.evaluate(t).unwrap(), f(t));
                assert!((v[0] - e[0]).abs() <= 1e-13 && (v[1] - e[1]).abs() <= 1e-13);
            }
        }
    }

    /// Uniform knots with very uneven chord-length parameters: either refused, or a curve
    /// that really passes through the points (never a silent miss).
    #[test]
    fn ill_conditioned_uniform_knots_are_refused() {
        let mut q = Vec::new();
        for k in 0..20 {
            let x = if k < 17 {
                k as f64 * 1e-3
            } else {
                10.0 * k as f64
            };
            q.extend([x, (k % 3) as f64 * 1e-3]);
        }
        match interpolate(
            &q,
            2,
            3,
            Parameterization::ChordLength,
            KnotPlacement::Uniform,
        ) {
            Err(Error::IllConditioned { what }) => {
                assert!(what.contains("averaged knots"), "{what}")
            }
            Err(e) => panic!("unexpected error {e}"),
            Ok(c) => {
                let t = parameters(&q, 2, Parameterization::ChordLength).unwrap();
                for (k, &tk) in t.iter().enumerate() {
                    let v = c.evaluate(tk).unwrap();
                    assert!((v[0] - q[2 * k]).abs() <= 1e-9 * 200.0);
                }
            }
        }
        assert!(interpolate(
            &q,
            2,
            3,
            Parameterization::ChordLength,
            KnotPlacement::Average
        )
        .is_ok());
    }

    #[test]
    fn bad_input() {
        let q = pts();
        assert!(matches!(
            interpolate(&q, 2, 7, Parameterization::Uniform, KnotPlacement::Average),
            Err(Error::TooFewControlPoints { .. })
        ));
        let dup = [0., 0., 1., 1., 1., 1., 2., 0.];
        assert!(matches!(
            interpolate(
                &dup,
                2,
                2,
                Parameterization::ChordLength,
                KnotPlacement::Average
            ),
            Err(Error::CoincidentPoints {
                first: 1,
                second: 2
            })
        ));
        assert!(interpolate(
            &dup,
            2,
            2,
            Parameterization::Uniform,
            KnotPlacement::Average
        )
        .is_ok());
        assert!(matches!(
            interpolate(
                &[0., f64::NAN, 1., 1.],
                2,
                1,
                Parameterization::Uniform,
                KnotPlacement::Average
            ),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            interpolate(&q, 5, 3, Parameterization::Uniform, KnotPlacement::Average),
            Err(Error::InvalidDimension { .. })
        ));
    }
}
