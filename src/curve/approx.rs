//! Least-squares B-spline approximation of points (The NURBS Book §9.4.1, A9.7 style).
//!
//! The end points are interpolated (`P_0 = Q_0`, `P_n = Q_m`) and the interior control points
//! minimize `Σ_k |Q_k - C(t_k)|²`: the solution of the normal equations `(NᵀN) P = Nᵀ R`
//! (eq. 9.66), positive definite when the free basis functions `N_1 … N_{n-1}` can be matched
//! to increasing interior parameters inside their supports (Schoenberg–Whitney; the knots of
//! [`approximation_knots`] see to that). Rather than forming `NᵀN`, which squares the condition number,
//! the banded rows of `N` are reduced by Givens rotations
//! ([`crate::math::banded::BandedLeastSquares`], `O(m p²)` for `m` points), so a fit with as
//! many control points as points interpolates as accurately as the collocation solve.

use crate::basis::bspline::{basis_funs, ORDER_MAX};
use crate::basis::KnotVector;
use crate::curve::fit::{check_points, parameters_for_degree, Parameterization};
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};
use crate::math::banded::BandedLeastSquares;

/// A least-squares fit and how far it is from the data.
#[derive(Debug, Clone)]
pub struct Approximation {
    /// The fitted curve.
    pub curve: NurbsCurve,
    /// Largest distance `|Q_k - C(t_k)|` over the data points at their parameters.
    pub max_error: f64,
    /// Root mean square of those distances (the quantity least squares minimizes).
    pub rms_error: f64,
    /// The parameters `t_k` the points were fitted at.
    pub parameters: Vec<f64>,
}

/// Interior knots for `n_ctrl` control points of degree `p` and parameters `t`
/// (`t.len() >= n_ctrl`): eqs. 9.68–9.69 (linear interpolation at the fractional index
/// `j d` of a sequence, `d >= 1` the ratio of their counts) applied not to the parameters
/// themselves but to their running averages `a_i = (t_i + … + t_{i+p-1}) / p`, with
/// `d = (m - p + 1) / (n_ctrl - p)` for `m + 1` points.
///
/// Why the averages: on the parameters, eq. 9.69 puts knots within a small fraction of a
/// parameter step of a parameter when the control-point count approaches the point count,
/// which nearly violates the Schoenberg–Whitney conditions (measured: 80 points, cubic, 78
/// control points give a fit 5e2 off noisy data of size 2, 80 control points 1e20). On the
/// averages, `n_ctrl = m + 1` gives exactly de Boor's averaged knots (eq. 9.8), for which the
/// fit is the interpolant, while for `m ≫ n_ctrl` the knots spread over the parameters as
/// eq. 9.69 spreads them.
pub fn approximation_knots(t: &[f64], p: usize, n_ctrl: usize) -> Vec<f64> {
    let (a, b) = (t[0], t[t.len() - 1]);
    let m = t.len() - 1;
    let mut u = vec![a; p + 1];
    let avg = |i: usize| t[i..i + p].iter().sum::<f64>() / p as f64;
    let d = (m - p + 1) as f64 / (n_ctrl - p) as f64;
    for j in 1..n_ctrl - p {
        let x = j as f64 * d;
        let i = (x.floor() as usize).min(m - p);
        let alpha = x - i as f64;
        u.push((1.0 - alpha) * avg(i) + alpha * avg(i + 1));
    }
    u.extend(std::iter::repeat_n(b, p + 1));
    u
}

/// The least-squares fit to `points` (`dim` coordinates each) at the parameters `t` (one per
/// point, increasing, `t_0` and `t_m` the ends of the domain of `knots`) with the clamped
/// knot vector `knots`; the first and last points are interpolated.
///
/// Errors: a parameter count other than the point count ([`Error::CountMismatch`]), parameters
/// not inside the knots' domain or end parameters not at its ends ([`Error::InvalidArgument`]),
/// fewer points than control points, or a singular normal matrix (a basis function whose
/// support holds no parameter; [`Error::IllConditioned`]).
pub fn approximate_with_knots(
    points: &[f64],
    dim: usize,
    t: &[f64],
    knots: &KnotVector,
) -> Result<Approximation> {
    let p = knots.degree();
    let n_ctrl = knots.control_point_count();
    let count = check_points(points, dim, p, n_ctrl.max(2))?;
    if t.len() != count {
        return Err(Error::CountMismatch {
            what: "parameters",
            expected: count,
            found: t.len(),
        });
    }
    if !knots.is_clamped() {
        return Err(Error::InvalidArgument("the knots must be clamped".into()));
    }
    let (a, b) = knots.domain();
    if t[0] != a || t[count - 1] != b || t.iter().any(|&x| !knots.contains(x)) {
        return Err(Error::InvalidArgument(
            "parameters must lie in the knots' domain and start and end at its ends".into(),
        ));
    }
    let u = knots.as_slice();
    let last = &points[(count - 1) * dim..];
    let mut ctrl = vec![0.0; n_ctrl * dim];
    ctrl[..dim].copy_from_slice(&points[..dim]);
    ctrl[(n_ctrl - 1) * dim..].copy_from_slice(last);
    // Unknowns P_1 … P_{n-1}; normal matrix entries (i, j) with |i - j| <= p, accumulated in a
    // band of its own (row r holds columns r - p ..= r + p) and then handed to the banded LU.
    let unknowns = n_ctrl.saturating_sub(2);
    if unknowns > 0 {
        let mut ls = BandedLeastSquares::new(unknowns, p, dim);
        let mut nb = [0.0; ORDER_MAX];
        let mut r = vec![0.0; dim];
        for (k, &tk) in t.iter().enumerate().take(count - 1).skip(1) {
            let span = knots.find_span(tk);
            basis_funs(u, span, tk, p, &mut nb);
            // R_k = Q_k - N_0(t_k) Q_0 - N_n(t_k) Q_m (eq. 9.63); the free columns of the
            // row are the basis functions 1 ..= n - 1, consecutive.
            r.copy_from_slice(&points[k * dim..(k + 1) * dim]);
            let (mut lo, mut hi) = (p + 1, 0);
            for (l, &v) in nb[..=p].iter().enumerate() {
                let j = span - p + l;
                if j == 0 || j == n_ctrl - 1 {
                    for c in 0..dim {
                        r[c] -= v * ctrl[j * dim + c];
                    }
                } else {
                    lo = lo.min(l);
                    hi = hi.max(l + 1);
                }
            }
            if lo < hi {
                ls.add_row(span - p + lo - 1, &nb[lo..hi], &r);
            }
        }
        let inner = ls.solve().ok_or_else(|| Error::IllConditioned {
            what: "the fit is singular: a basis function's support holds no parameter".into(),
        })?;
        ctrl[dim..(n_ctrl - 1) * dim].copy_from_slice(&inner);
    }
    let curve = NurbsCurve::try_bspline(dim, p, u, &ctrl)?;
    let mut at = vec![0.0; points.len()];
    curve.evaluate_many_into(t, &mut at)?;
    let (mut max, mut sum) = (0.0f64, 0.0);
    for (q, c) in points.chunks_exact(dim).zip(at.chunks_exact(dim)) {
        let d2: f64 = q.iter().zip(c).map(|(x, y)| (x - y) * (x - y)).sum();
        max = max.max(d2.sqrt());
        sum += d2;
    }
    Ok(Approximation {
        curve,
        max_error: max,
        rms_error: (sum / count as f64).sqrt(),
        parameters: t.to_vec(),
    })
}

/// The least-squares fit of `degree` with `n_ctrl` control points (`degree + 1 <= n_ctrl <=`
/// the point count) to `points`, at the parameters `method` assigns, on the knots of
/// eqs. 9.68–9.69; the first and last points are interpolated. With `n_ctrl` equal to the
/// point count the fit interpolates.
///
/// Errors: as [`crate::curve::fit::interpolate`]; `n_ctrl` outside that range
/// ([`Error::TooFewControlPoints`] below, [`Error::InvalidArgument`] above).
pub fn approximate(
    points: &[f64],
    dim: usize,
    degree: usize,
    n_ctrl: usize,
    method: Parameterization,
) -> Result<Approximation> {
    let count = check_points(points, dim, degree, degree + 1)?;
    if n_ctrl < degree + 1 {
        return Err(Error::TooFewControlPoints {
            needed: degree + 1,
            found: n_ctrl,
        });
    }
    if n_ctrl > count {
        return Err(Error::InvalidArgument(format!(
            "{n_ctrl} control points for {count} points"
        )));
    }
    let t = parameters_for_degree(points, dim, degree, method)?;
    fit_with_count(points, dim, degree, n_ctrl, &t)
}

fn fit_with_count(
    points: &[f64],
    dim: usize,
    degree: usize,
    n_ctrl: usize,
    t: &[f64],
) -> Result<Approximation> {
    let kv = KnotVector::try_new(degree, approximation_knots(t, degree, n_ctrl))?;
    approximate_with_knots(points, dim, t, &kv)
}

/// The least-squares fit of `degree` (as [`approximate`]) with a control-point count `c` whose
/// largest error at the data parameters is at most `tol`, while `c - 1` control points miss it
/// (or `c = degree + 1`). The count is found by doubling from `degree + 1` and then bisecting
/// between a failing and a passing count, so `O(log n)` fits of `O(n p²)` each. The error is
/// not monotone in the count (the knots of different counts are not nested), so `c` is the
/// smallest passing count on that search path, not necessarily the smallest overall.
///
/// Errors: `tol` not positive and finite ([`Error::InvalidTolerance`]); not even interpolation
/// (as many control points as points) meets `tol` ([`Error::NotConverged`]); as [`approximate`].
pub fn approximate_tolerance(
    points: &[f64],
    dim: usize,
    degree: usize,
    tol: f64,
    method: Parameterization,
) -> Result<Approximation> {
    if tol.is_nan() || tol <= 0.0 || tol.is_infinite() {
        return Err(Error::InvalidTolerance { value: tol });
    }
    let count = check_points(points, dim, degree, degree + 1)?;
    let t = parameters_for_degree(points, dim, degree, method)?;
    let fit = |c: usize| fit_with_count(points, dim, degree, c, &t);
    let mut lo = degree + 1;
    let first = fit(lo)?;
    if first.max_error <= tol {
        return Ok(first);
    }
    // Invariant: `lo` fails, `best` (with `hi` control points) passes.
    let (mut hi, mut best) = (lo, None);
    while best.is_none() {
        hi = if hi >= count {
            break;
        } else {
            (2 * hi).min(count)
        };
        let f = fit(hi)?;
        if f.max_error <= tol {
            best = Some(f);
        } else {
            lo = hi;
        }
    }
    let Some(mut best) = best else {
        return Err(Error::NotConverged {
            what: format!("even {count} control points miss the points by more than {tol:e}"),
        });
    };
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        let f = fit(mid)?;
        if f.max_error <= tol {
            hi = mid;
            best = f;
        } else {
            lo = mid;
        }
    }
    Ok(best)
}
