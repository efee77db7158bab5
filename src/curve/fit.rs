//! Global B-spline interpolation of points (The NURBS Book §9.2.1, A9.1).
//!
//! Parameters `t_k` in `[0, 1]` are assigned to the points (uniformly, by chord length, or
//! centripetally: steps proportional to `|Q_k - Q_{k-1}|^e` with `e = 1` or `1/2`, Lee 1989),
//! knots are placed by averaging the parameters (de Boor, eq. 9.8, which satisfies the
//! Schoenberg–Whitney conditions) or uniformly, and the banded, totally positive collocation
//! system `Σ_i N_{i,p}(t_k) P_i = Q_k` is solved without pivoting.

use crate::basis::bspline::{basis_funs, ders_basis_funs, ORDER_MAX};
use crate::basis::KnotVector;
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};
use crate::limits::{check_dimension, point_count, MAX_CONTROL_POINTS, MAX_DEGREE};
use crate::math::banded::BandedLu;

mod collocation;
use collocation::{Failure, Solution};

/// How parameters are assigned to the points to interpolate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameterization {
    /// `t_k = k / (n - 1)` for `n` points.
    Uniform,
    /// Steps proportional to the distances between consecutive points.
    ChordLength,
    /// Steps proportional to the square roots of those distances (Lee 1989).
    Centripetal,
    /// Universal parameters (Lim 1999): on uniform knots for `n` control points of the
    /// degree, `t_k` is where the basis function `N_{k,p}` peaks (computed numerically to
    /// rounding). The parameters depend only on `n` and the degree, not on the points, and
    /// [`interpolate`] then always uses those uniform knots (its `knots` argument is ignored).
    Universal,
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
/// points that coincide ([`Error::CoincidentPoints`]); [`Parameterization::Universal`], which
/// needs the degree ([`Error::InvalidArgument`]; use [`parameters_for_degree`]).
pub fn parameters(points: &[f64], dim: usize, method: Parameterization) -> Result<Vec<f64>> {
    if method == Parameterization::Universal {
        return Err(Error::InvalidArgument(
            "universal parameters depend on the degree; use parameters_for_degree".into(),
        ));
    }
    parameters_for_degree(points, dim, 1, method)
}

/// Parameters in `[0, 1]` for `points` as [`parameters`], for a fit of `degree` (only the
/// universal parameters depend on it; `degree` must then be at least 1 and below the point
/// count).
pub fn parameters_for_degree(
    points: &[f64],
    dim: usize,
    degree: usize,
    method: Parameterization,
) -> Result<Vec<f64>> {
    let n = points.len() / dim;
    if n < 2 {
        return Err(Error::TooFewControlPoints {
            needed: 2,
            found: n,
        });
    }
    let centripetal = match method {
        Parameterization::Uniform => {
            return Ok((0..n).map(|k| k as f64 / (n - 1) as f64).collect());
        }
        Parameterization::Universal => return universal_parameters(n, degree),
        Parameterization::ChordLength => false,
        Parameterization::Centripetal => true,
    };
    let steps = match dim {
        1 => steps::<1>(points, centripetal),
        2 => steps::<2>(points, centripetal),
        3 => steps::<3>(points, centripetal),
        4 => steps::<4>(points, centripetal),
        _ => steps_any(points, dim, centripetal),
    };
    // A step that is NaN or not positive (coinciding points) fails; found after the loop so
    // that the loop has no exit.
    let bad = |d: f64| d.is_nan() | (d <= 0.0);
    if steps.iter().fold(false, |any, &d| any | bad(d)) {
        let k = 1 + steps.iter().position(|&d| bad(d)).unwrap_or(0);
        return Err(Error::CoincidentPoints {
            first: k - 1,
            second: k,
        });
    }
    // Running sums in place, then one division each (a loop of its own, which vectorises);
    // the total is the last running sum, the same additions in the same order.
    let mut steps = steps;
    let mut acc = 0.0;
    for s in &mut steps {
        acc += *s;
        *s = acc;
    }
    let total = acc;
    let mut t = Vec::with_capacity(n);
    t.push(0.0);
    t.extend(steps[..n - 2].iter().map(|s| s / total));
    t.push(1.0);
    Ok(t)
}

/// `|Q_k - Q_{k-1}|` (or its square root, for centripetal parameters) for `k = 1 .. n`, for
/// points of `D` coordinates; the coordinates summed in order.
fn steps<const D: usize>(points: &[f64], centripetal: bool) -> Vec<f64> {
    let mut steps: Vec<f64> = points
        .chunks_exact(D)
        .zip(points[D..].chunks_exact(D))
        .map(|(a, b)| {
            let mut s = -0.0;
            for c in 0..D {
                s += (a[c] - b[c]) * (a[c] - b[c]);
            }
            s
        })
        .collect();
    // The square roots in loops of their own, which vectorise. `powf` would be the slowest
    // step of the whole fit; both exponents have exact shortcuts.
    for d in &mut steps {
        *d = d.sqrt();
    }
    if centripetal {
        for d in &mut steps {
            *d = d.sqrt();
        }
    }
    steps
}

/// [`steps`] for any dimension.
fn steps_any(points: &[f64], dim: usize, centripetal: bool) -> Vec<f64> {
    points
        .chunks_exact(dim)
        .zip(points[dim..].chunks_exact(dim))
        .map(|(a, b)| {
            let d = a
                .iter()
                .zip(b)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            if centripetal {
                d.sqrt()
            } else {
                d
            }
        })
        .collect()
}

/// Clamped uniform knots in `[0, 1]` for `n` control points of `degree`.
pub(crate) fn uniform_knots(n: usize, degree: usize) -> Vec<f64> {
    let mut u = vec![0.0; degree + 1];
    u.extend((1..n - degree).map(|j| j as f64 / (n - degree) as f64));
    u.extend(std::iter::repeat_n(1.0, degree + 1));
    u
}

/// Universal parameters (Lim 1999): the points where the `n` basis functions of `degree` on
/// clamped uniform knots peak, `t_0 = 0`, `t_{n-1} = 1`.
///
/// A B-spline basis function is unimodal on its support, so its derivative changes sign once
/// there; the peak is found by bisection on that sign down to adjacent doubles (for degree 1
/// the peak is the kink at a knot, where bisection converges just as well).
/// Errors: `degree` outside 1..=25, `n < degree + 1`.
pub fn universal_parameters(n: usize, degree: usize) -> Result<Vec<f64>> {
    if degree == 0 || degree > MAX_DEGREE {
        return Err(Error::InvalidDegree { degree });
    }
    if n < degree + 1 {
        return Err(Error::TooFewControlPoints {
            needed: degree + 1,
            found: n,
        });
    }
    let p = degree;
    let kv = KnotVector::try_new(p, uniform_knots(n, p))?;
    let u = kv.as_slice();
    let mut ders = [0.0; 2 * ORDER_MAX];
    let slope = |i: usize, t: f64, ders: &mut [f64]| {
        let span = kv.find_span(t);
        if i + p < span || i > span {
            return 0.0;
        }
        ders_basis_funs(u, span, t, p, 1, ders);
        ders[p + 1 + i + p - span]
    };
    let mut t = Vec::with_capacity(n);
    t.push(0.0);
    for i in 1..n - 1 {
        let (mut lo, mut hi) = (u[i], u[i + p + 1]);
        loop {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if slope(i, mid, &mut ders) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        t.push(0.5 * (lo + hi));
    }
    t.push(1.0);
    Ok(t)
}

/// Checks the common inputs of the fits: dimension, degree, whole points, the point count
/// (at least `min_points`, at most the control-point limit), finite coordinates. Returns the
/// point count.
pub(crate) fn check_points(
    points: &[f64],
    dim: usize,
    degree: usize,
    min_points: usize,
) -> Result<usize> {
    check_dimension(dim)?;
    if degree == 0 || degree > MAX_DEGREE {
        return Err(Error::InvalidDegree { degree });
    }
    let n = point_count(points, dim, "point coordinates")?;
    if n > MAX_CONTROL_POINTS {
        return Err(Error::SizeOverflow {
            what: "interpolation points",
        });
    }
    if n < min_points {
        return Err(Error::TooFewControlPoints {
            needed: min_points,
            found: n,
        });
    }
    // One vectorisable scan (NaN and infinities fail `|v| <= MAX`); the search for the first
    // offender only when it fails.
    if !points.iter().fold(true, |ok, v| ok & (v.abs() <= f64::MAX)) {
        if let Some((index, &value)) = points.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::NonFinite {
                kind: crate::error::InputKind::Point,
                index,
                value,
            });
        }
    }
    Ok(n)
}

/// The sums of `P` consecutive values, in order (as `Iterator::sum`), for a fixed `P`.
fn window_sums<const P: usize>(t: &[f64]) -> impl Iterator<Item = f64> + '_ {
    t.windows(P).map(|w| {
        let mut s = -0.0;
        for x in &w[..P] {
            s += x;
        }
        s
    })
}

/// [`collocation::solve`] with degrees 1 to 3 compiled for their degree, and scratch rows
/// sized for the degree.
fn solve_collocation<const D: usize>(
    knots: &[f64],
    p: usize,
    t: &[f64],
    points: &[f64],
) -> std::result::Result<Solution, Failure> {
    match p {
        1 => collocation::solve::<2, 4, D>(knots, p, t, points),
        2 => collocation::solve::<3, 8, D>(knots, p, t, points),
        3 => collocation::solve::<4, 8, D>(knots, p, t, points),
        4..=7 => collocation::solve::<0, 16, D>(knots, p, t, points),
        _ => collocation::solve::<0, { 2 * ORDER_MAX }, D>(knots, p, t, points),
    }
}

/// Fails with [`Error::IllConditioned`] unless `curve` passes within
/// [`INTERPOLATION_TOLERANCE`] of the point set's size through every point at its parameter.
/// A nearly singular system (Schoenberg–Whitney barely met) solves without complaint but
/// misses the points: checked, not assumed.
fn check_hits(curve: &NurbsCurve, points: &[f64], dim: usize, t: &[f64], hint: &str) -> Result<()> {
    let mut at = vec![0.0; points.len()];
    curve.evaluate_many_into(t, &mut at)?;
    let miss = at
        .iter()
        .zip(points)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    check_miss(miss, points, dim, hint)
}

/// Fails with [`Error::IllConditioned`] if `miss` (the largest coordinate distance between a
/// point and the curve at its parameter) exceeds [`INTERPOLATION_TOLERANCE`] of the point
/// set's size.
fn check_miss(miss: f64, points: &[f64], dim: usize, hint: &str) -> Result<()> {
    let size = diameter(points, dim);
    if miss.is_nan() || miss > INTERPOLATION_TOLERANCE * size.max(f64::MIN_POSITIVE) {
        return Err(Error::IllConditioned {
            what: format!("the interpolant misses a point by {miss:e}; {hint}"),
        });
    }
    Ok(())
}

/// The diagonal of the bounding box of the points.
pub(crate) fn diameter(points: &[f64], dim: usize) -> f64 {
    let (lo, hi) = bounding_box(points, dim);
    lo.iter()
        .zip(&hi)
        .map(|(a, b)| (b - a) * (b - a))
        .sum::<f64>()
        .sqrt()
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
    let n = check_points(points, dim, degree, degree + 1)?;
    let p = degree;
    let t = parameters_for_degree(points, dim, p, method)?;
    let knots = if method == Parameterization::Universal {
        KnotPlacement::Uniform
    } else {
        knots
    };
    let mut u = Vec::with_capacity(n + p + 1);
    u.resize(p + 1, 0.0);
    match knots {
        KnotPlacement::Average => {
            // The sums, then the divisions in a loop of their own (it vectorises).
            let t = &t[1..n - 1];
            match p {
                2 => u.extend(window_sums::<2>(t)),
                3 => u.extend(window_sums::<3>(t)),
                _ => u.extend(t.windows(p).map(|w| w.iter().sum::<f64>())),
            }
            for x in &mut u[p + 1..] {
                *x /= p as f64;
            }
        }
        KnotPlacement::Uniform => u.extend((1..n - p).map(|j| j as f64 / (n - p) as f64)),
    }
    u.extend(std::iter::repeat_n(1.0, p + 1));
    let kv = KnotVector::try_new(p, u)?;
    let solved = match dim {
        1 => solve_collocation::<1>(kv.as_slice(), p, &t, points),
        2 => solve_collocation::<2>(kv.as_slice(), p, &t, points),
        3 => solve_collocation::<3>(kv.as_slice(), p, &t, points),
        _ => solve_collocation::<4>(kv.as_slice(), p, &t, points),
    };
    let Solution { hpoints, miss } = solved.map_err(|failure| match failure {
        Failure::OutsideBand => Error::IllConditioned {
            what: "the knots violate the Schoenberg–Whitney conditions (use averaged knots)".into(),
        },
        Failure::Singular => Error::IllConditioned {
            what: "the interpolation system is singular for these knots and parameters".into(),
        },
    })?;
    // The residual of the solved system is the miss of the curve at the parameters.
    check_miss(miss, points, dim, "use averaged knots")?;
    NurbsCurve::from_parts(dim, kv, hpoints, false)
}

/// The clamped B-spline of `degree` (at least 2) through every point of `points` (`n * dim`
/// coordinates, `n >= max(2, degree - 1)`) whose first derivatives at the ends are
/// `start_tangent` and `end_tangent` (`dim` coordinates each; The NURBS Book §9.2.2,
/// eqs. 9.11–9.12 and knots 9.22: two extra control points).
///
/// **Scaling.** The tangents are derivatives `dC/dt` with respect to the curve parameter
/// `t ∈ [0, 1]`, not unit directions: for a curve that should leave the first point along a
/// unit direction `d` at roughly its natural speed, pass `d` times the curve's length (the
/// total chord length of the points is a good estimate).
///
/// Parameters as in [`parameters_for_degree`] (universal ones for `min(degree, n - 1)`, so
/// that fewer points than `degree + 1` still have them); interior knots `u_{j+p+1}` are the averages of
/// `t_j … t_{j+p-1}` (eq. 9.22), which puts every parameter strictly inside the support of
/// its diagonal basis function. The end control points follow from the end conditions
/// (`P_0 = Q_0`, `P_1 = Q_0 + u_{p+1}/p · D_0`, and symmetrically at the end), and the
/// interior ones from the remaining collocation system, a totally positive banded matrix
/// solved without pivoting.
///
/// Errors: as [`interpolate`]; degree 1 ([`Error::InvalidDegree`]); tangents of the wrong
/// length ([`Error::CountMismatch`]) or not finite ([`Error::NonFinite`]).
pub fn interpolate_tangents(
    points: &[f64],
    dim: usize,
    degree: usize,
    method: Parameterization,
    start_tangent: &[f64],
    end_tangent: &[f64],
) -> Result<NurbsCurve> {
    if degree == 1 {
        return Err(Error::InvalidDegree { degree });
    }
    let count = check_points(points, dim, degree, 2.max(degree.saturating_sub(1)))?;
    for (what, d) in [
        ("start tangent", start_tangent),
        ("end tangent", end_tangent),
    ] {
        if d.len() != dim {
            return Err(Error::CountMismatch {
                what,
                expected: dim,
                found: d.len(),
            });
        }
        if let Some((index, &value)) = d.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::NonFinite {
                kind: crate::error::InputKind::Point,
                index,
                value,
            });
        }
    }
    let p = degree;
    // Book notation: points Q_0 … Q_n, control points P_0 … P_{n+2}.
    let n = count - 1;
    let t = if method == Parameterization::Universal {
        // Universal parameters need degree + 1 functions; below that use the uniform ones.
        parameters_for_degree(points, dim, p.min(n), method)?
    } else {
        parameters_for_degree(points, dim, p, method)?
    };
    let mut u = vec![0.0; p + 1];
    for j in 0..(n + 2).saturating_sub(p) {
        u.push(t[j..j + p].iter().sum::<f64>() / p as f64);
    }
    u.extend(std::iter::repeat_n(1.0, p + 1));
    let kv = KnotVector::try_new(p, u)?;
    let u = kv.as_slice();
    let ncp = n + 3;
    let mut ctrl = vec![0.0; ncp * dim];
    let (a, b) = (u[p + 1] / p as f64, (1.0 - u[ncp - 1]) / p as f64);
    for c in 0..dim {
        ctrl[c] = points[c];
        ctrl[dim + c] = points[c] + a * start_tangent[c];
        ctrl[(ncp - 1) * dim + c] = points[n * dim + c];
        ctrl[(ncp - 2) * dim + c] = points[n * dim + c] - b * end_tangent[c];
    }
    // Interior unknowns P_2 … P_n from the rows Q_1 … Q_{n-1}, known columns moved right.
    let m = n.saturating_sub(1);
    if m > 0 {
        let mut sys = BandedLu::zeros(m, p);
        let mut rhs = points[dim..n * dim].to_vec();
        let mut nb = [0.0; ORDER_MAX];
        for k in 1..n {
            let span = kv.find_span(t[k]);
            basis_funs(u, span, t[k], p, &mut nb);
            let mut row = Vec::with_capacity(p + 1);
            let mut col0 = None;
            for (l, &v) in nb[..=p].iter().enumerate() {
                let j = span - p + l;
                if (2..=n).contains(&j) {
                    col0.get_or_insert(j - 2);
                    row.push(v);
                } else {
                    for c in 0..dim {
                        rhs[(k - 1) * dim + c] -= v * ctrl[j * dim + c];
                    }
                }
            }
            if let Some(col0) = col0 {
                if !sys.set_row(k - 1, col0, &row) {
                    return Err(Error::IllConditioned {
                        what: "a parameter falls outside the band of its basis functions".into(),
                    });
                }
            }
        }
        let lu = sys.factor().ok_or_else(|| Error::IllConditioned {
            what: "the interpolation system is singular for these parameters".into(),
        })?;
        let inner = lu.solve(rhs, dim);
        ctrl[2 * dim..(n + 1) * dim].copy_from_slice(&inner);
    }
    let curve = NurbsCurve::try_bspline(dim, p, u, &ctrl)?;
    check_hits(&curve, points, dim, &t, "the parameters are too uneven")?;
    Ok(curve)
}

/// Largest miss, relative to the size of the point set, that [`interpolate`] accepts before
/// reporting an ill-conditioned system.
pub const INTERPOLATION_TOLERANCE: f64 = 1e-9;

fn bounding_box(points: &[f64], dim: usize) -> (Vec<f64>, Vec<f64>) {
    match dim {
        1 => bounding_box_of::<1>(points),
        2 => bounding_box_of::<2>(points),
        3 => bounding_box_of::<3>(points),
        4 => bounding_box_of::<4>(points),
        _ => {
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
    }
}

/// [`bounding_box`] of points of `D` coordinates, by plain comparisons: they agree with
/// `f64::min` and `f64::max` here (a NaN never replaces a bound) and compile to vector
/// instructions.
fn bounding_box_of<const D: usize>(points: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut lo = [f64::INFINITY; D];
    let mut hi = [f64::NEG_INFINITY; D];
    for q in points.chunks_exact(D) {
        for c in 0..D {
            lo[c] = if q[c] < lo[c] { q[c] } else { lo[c] };
            hi[c] = if q[c] > hi[c] { q[c] } else { hi[c] };
        }
    }
    (lo.to_vec(), hi.to_vec())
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
