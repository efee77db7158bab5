//! C2 cubic spline interpolation through `(x_i, y_i)` (de Boor, "A Practical Guide to
//! Splines", ch. IV).
//!
//! Unknowns are the slopes `m_i` at the nodes. With `h_i = x_{i+1} - x_i` and
//! `δ_i = (y_{i+1} - y_i) / h_i`, continuity of the second derivative at interior nodes gives
//! `h_i m_{i-1} + 2 (h_{i-1} + h_i) m_i + h_{i-1} m_{i+1} = 3 (h_i δ_{i-1} + h_{i-1} δ_i)`;
//! two end conditions close the tridiagonal system, solved by the Thomas algorithm (periodic:
//! a cyclic system, by Sherman–Morrison on top of it). The piecewise cubic Hermite form is then
//! rewritten as a cubic B-spline with simple interior knots at the `x_i`: control point
//! `d_{i+1}` is the blossom `f(x_{i-1}, x_i, x_{i+1})`, computed from whichever neighbouring
//! segment needs the shorter extrapolation.

use super::{check_increasing, check_points};
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};

/// End conditions of [`cubic_spline`].
#[derive(Debug, Clone, PartialEq)]
pub enum EndCondition {
    /// Second derivative zero at both ends.
    Natural,
    /// First derivatives given at the first and last node (`dim` coordinates each).
    Clamped {
        /// Derivative at `x_0`.
        start: Vec<f64>,
        /// Derivative at `x_{n-1}`.
        end: Vec<f64>,
    },
    /// Third derivative continuous at `x_1` and `x_{n-2}` (the first and last interior knots
    /// are "not knots"). Needs at least 4 points.
    NotAKnot,
    /// First and second derivatives equal at both ends; needs `y_0 == y_{n-1}` exactly and at
    /// least 4 points.
    Periodic,
}

/// The C2 cubic spline through `values` (`n * dim` coordinates, dimension 1..=4) at the
/// strictly increasing abscissae `x` (`n` values), as a cubic B-spline on `[x_0, x_{n-1}]`
/// with knots `x_0` and `x_{n-1}` four times and each interior `x_i` once.
///
/// Errors: bad dimension, counts that differ ([`Error::CountMismatch`]), non-finite values,
/// equal consecutive abscissae ([`Error::RepeatedParameter`]) or decreasing ones
/// ([`Error::KnotsDecreasing`]), fewer than 2 points (4 for not-a-knot and periodic,
/// [`Error::TooFewControlPoints`]), clamped end derivatives of the wrong length or non-finite,
/// periodic data whose first and last values differ ([`Error::InvalidArgument`]).
pub fn cubic_spline(
    x: &[f64],
    values: &[f64],
    dim: usize,
    end: &EndCondition,
) -> Result<NurbsCurve> {
    let n = check_points(values, dim)?;
    if x.len() != n {
        return Err(Error::CountMismatch {
            what: "abscissae",
            expected: n,
            found: x.len(),
        });
    }
    check_increasing(x)?;
    let needed = match end {
        EndCondition::NotAKnot | EndCondition::Periodic => 4,
        _ => 2,
    };
    if n < needed {
        return Err(Error::TooFewControlPoints { needed, found: n });
    }
    let d = dim;
    if let EndCondition::Clamped { start, end } = end {
        for (what, v) in [("start", start), ("end", end)] {
            if v.len() != d {
                return Err(Error::CountMismatch {
                    what: if what == "start" {
                        "start tangent coordinates"
                    } else {
                        "end tangent coordinates"
                    },
                    expected: d,
                    found: v.len(),
                });
            }
            check_points(v, d)?;
        }
    }
    if *end == EndCondition::Periodic && values[..d] != values[(n - 1) * d..] {
        return Err(Error::InvalidArgument(
            "periodic spline needs the first and last values equal".into(),
        ));
    }
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let y = |i: usize, c: usize| values[i * d + c];
    let delta = |i: usize, c: usize| (y(i + 1, c) - y(i, c)) / h[i];
    let mut slopes = vec![0.0; n * d];
    for c in 0..d {
        let mut sub = vec![0.0; n];
        let mut diag = vec![0.0; n];
        let mut sup = vec![0.0; n];
        let mut rhs = vec![0.0; n];
        for i in 1..n - 1 {
            sub[i] = h[i];
            diag[i] = 2.0 * (h[i - 1] + h[i]);
            sup[i] = h[i - 1];
            rhs[i] = 3.0 * (h[i] * delta(i - 1, c) + h[i - 1] * delta(i, c));
        }
        let m = match end {
            EndCondition::Natural => {
                // 2 m_0 + m_1 = 3 δ_0 (zero second derivative of the first segment at x_0).
                diag[0] = 2.0;
                sup[0] = 1.0;
                rhs[0] = 3.0 * delta(0, c);
                sub[n - 1] = 1.0;
                diag[n - 1] = 2.0;
                rhs[n - 1] = 3.0 * delta(n - 2, c);
                thomas(&sub, &diag, &sup, rhs)
            }
            EndCondition::Clamped { start, end } => {
                diag[0] = 1.0;
                rhs[0] = start[c];
                diag[n - 1] = 1.0;
                rhs[n - 1] = end[c];
                thomas(&sub, &diag, &sup, rhs)
            }
            EndCondition::NotAKnot => {
                // Equal third derivatives at x_1, with m_2 eliminated by the row of x_1 so
                // the system stays tridiagonal (the same row as de Boor's / MATLAB's).
                let (h0, h1) = (h[0], h[1]);
                diag[0] = h1;
                sup[0] = h0 + h1;
                rhs[0] =
                    (h1 * (2.0 * h1 + 3.0 * h0) * delta(0, c) + h0 * h0 * delta(1, c)) / (h0 + h1);
                let (a, b) = (h[n - 3], h[n - 2]);
                sub[n - 1] = a + b;
                diag[n - 1] = a;
                rhs[n - 1] =
                    (a * (2.0 * a + 3.0 * b) * delta(n - 2, c) + b * b * delta(n - 3, c)) / (a + b);
                thomas(&sub, &diag, &sup, rhs)
            }
            EndCondition::Periodic => {
                // Unknowns m_0..m_{n-2} (m_{n-1} = m_0); row 0 wraps to the last interval.
                let k = n - 1;
                let (hl, h0) = (h[n - 2], h[0]);
                sub[0] = h0;
                diag[0] = 2.0 * (hl + h0);
                sup[0] = hl;
                rhs[0] = 3.0 * (h0 * delta(n - 2, c) + hl * delta(0, c));
                let mut m = cyclic(&sub[..k], &diag[..k], &sup[..k], rhs[..k].to_vec());
                m.push(m[0]);
                m
            }
        };
        if let Some(i) = m.iter().position(|v| !v.is_finite()) {
            return Err(Error::IllConditioned {
                what: format!("spline slope {i} is not finite"),
            });
        }
        for (i, v) in m.into_iter().enumerate() {
            slopes[i * d + c] = v;
        }
    }
    // B-spline control points: d_0 = y_0, d_1 = f(x_0, x_0, x_1), d_{i+1} = f(x_{i-1}, x_i,
    // x_{i+1}), d_n = f(x_{n-2}, x_{n-1}, x_{n-1}), d_{n+1} = y_{n-1}.
    let b1 = |i: usize, c: usize| y(i, c) + h[i] * slopes[i * d + c] / 3.0;
    let b2 = |i: usize, c: usize| y(i + 1, c) - h[i] * slopes[(i + 1) * d + c] / 3.0;
    let mut ctrl = Vec::with_capacity((n + 2) * d);
    ctrl.extend_from_slice(&values[..d]);
    ctrl.extend((0..d).map(|c| b1(0, c)));
    for i in 1..n - 1 {
        for c in 0..d {
            // f(x_{i-1}, x_i, ·) is affine: from segment i-1 extrapolate b2 → x_{i+1};
            // from segment i, f(·, x_i, x_{i+1}) extrapolates b1 → x_{i-1}.
            ctrl.push(if h[i - 1] <= h[i] {
                b1(i, c) - h[i - 1] / h[i] * (b2(i, c) - b1(i, c))
            } else {
                b2(i - 1, c) + h[i] / h[i - 1] * (b2(i - 1, c) - b1(i - 1, c))
            });
        }
    }
    ctrl.extend((0..d).map(|c| b2(n - 2, c)));
    ctrl.extend_from_slice(&values[(n - 1) * d..]);
    let mut knots = vec![x[0]; 4];
    knots.extend_from_slice(&x[1..n - 1]);
    knots.extend([x[n - 1]; 4]);
    NurbsCurve::try_bspline(d, 3, &knots, &ctrl)
}

/// Solves the tridiagonal system (`sub[0]` and `sup[n-1]` unused) by the Thomas algorithm,
/// without pivoting; every system built here is diagonally dominant after its first row.
fn thomas(sub: &[f64], diag: &[f64], sup: &[f64], mut rhs: Vec<f64>) -> Vec<f64> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut b = diag[0];
    c[0] = sup[0] / b;
    rhs[0] /= b;
    for i in 1..n {
        b = diag[i] - sub[i] * c[i - 1];
        if i + 1 < n {
            c[i] = sup[i] / b;
        }
        rhs[i] = (rhs[i] - sub[i] * rhs[i - 1]) / b;
    }
    for i in (0..n - 1).rev() {
        rhs[i] -= c[i] * rhs[i + 1];
    }
    rhs
}

/// Solves the cyclic tridiagonal system with corners `sub[0]` (row 0, last column) and
/// `sup[n-1]` (last row, column 0), `n >= 3`, by Sherman–Morrison: `A = T + u vᵀ` with `T`
/// tridiagonal, `u = (γ, 0, …, 0, sup[n-1])`, `v = (1, 0, …, 0, sub[0] / γ)`, γ = -diag[0]
/// (Numerical Recipes §2.7).
fn cyclic(sub: &[f64], diag: &[f64], sup: &[f64], rhs: Vec<f64>) -> Vec<f64> {
    let n = diag.len();
    let (alpha, beta) = (sup[n - 1], sub[0]);
    let gamma = -diag[0];
    let mut bb = diag.to_vec();
    bb[0] = diag[0] - gamma;
    bb[n - 1] = diag[n - 1] - alpha * beta / gamma;
    let x = thomas(sub, &bb, sup, rhs);
    let mut u = vec![0.0; n];
    u[0] = gamma;
    u[n - 1] = alpha;
    let z = thomas(sub, &bb, sup, u);
    let fact = (x[0] + beta * x[n - 1] / gamma) / (1.0 + z[0] + beta * z[n - 1] / gamma);
    x.iter().zip(&z).map(|(xi, zi)| xi - fact * zi).collect()
}

#[cfg(test)]
mod tests {
    use super::super::{max_diff, one_sided};
    use super::*;

    const X: [f64; 7] = [-1.0, -0.4, 0.1, 0.3, 1.2, 2.0, 2.2];

    fn ys() -> Vec<f64> {
        X.iter()
            .flat_map(|&x| [(2.0 * x).sin(), x * x - 1.0])
            .collect()
    }

    fn cubic(x: f64) -> [f64; 2] {
        [1.0 - x + 2.0 * x * x - 0.5 * x * x * x, 3.0 * x * x * x]
    }

    fn dcubic(x: f64) -> [f64; 2] {
        [-1.0 + 4.0 * x - 1.5 * x * x, 9.0 * x * x]
    }

    /// Largest jump of the second derivative across the interior knots, relative.
    fn c2_jump(c: &NurbsCurve, x: &[f64]) -> f64 {
        let mut worst: f64 = 0.0;
        for &xi in &x[1..x.len() - 1] {
            let (l, r) = one_sided(c, xi, 2);
            let scale = l[4].abs().max(l[5].abs()).max(1.0);
            worst = worst.max(max_diff(&l[4..], &r[4..]) / scale);
        }
        worst
    }

    fn all_ends(y: &[f64]) -> Vec<EndCondition> {
        let _ = y;
        vec![
            EndCondition::Natural,
            EndCondition::Clamped {
                start: vec![1.0, -2.0],
                end: vec![0.5, 3.0],
            },
            EndCondition::NotAKnot,
        ]
    }

    /// Hits every point; C2 at every interior knot; simple interior knots.
    #[test]
    fn hits_points_and_is_c2() {
        let y = ys();
        for end in all_ends(&y) {
            let c = cubic_spline(&X, &y, 2, &end).unwrap();
            assert_eq!(c.control_point_count(), X.len() + 2);
            for (i, &xi) in X.iter().enumerate() {
                assert!(max_diff(&c.evaluate(xi).unwrap(), &y[2 * i..2 * i + 2]) <= 1e-14);
            }
            assert!(c2_jump(&c, &X) <= 1e-12, "{end:?}: {}", c2_jump(&c, &X));
        }
    }

    #[test]
    fn natural_has_zero_end_curvature() {
        let c = cubic_spline(&X, &ys(), 2, &EndCondition::Natural).unwrap();
        for x in [X[0], X[6]] {
            let d = c.derivatives(x, 2).unwrap();
            assert!(d[4].abs() <= 1e-12 && d[5].abs() <= 1e-12, "{d:?}");
        }
    }

    /// Clamped: end tangents as given; any cubic with its true end slopes is reproduced.
    #[test]
    fn clamped_matches_tangents_and_reproduces_cubics() {
        let end = EndCondition::Clamped {
            start: vec![1.0, -2.0],
            end: vec![0.5, 3.0],
        };
        let c = cubic_spline(&X, &ys(), 2, &end).unwrap();
        assert!(max_diff(&c.derivatives(X[0], 1).unwrap()[2..], &[1.0, -2.0]) <= 1e-12);
        assert!(max_diff(&c.derivatives(X[6], 1).unwrap()[2..], &[0.5, 3.0]) <= 1e-12);
        let y: Vec<f64> = X.iter().flat_map(|&x| cubic(x)).collect();
        let end = EndCondition::Clamped {
            start: dcubic(X[0]).to_vec(),
            end: dcubic(X[6]).to_vec(),
        };
        let c = cubic_spline(&X, &y, 2, &end).unwrap();
        for i in 0..=64 {
            let x = X[0] + (X[6] - X[0]) * i as f64 / 64.0;
            assert!(max_diff(&c.evaluate(x).unwrap(), &cubic(x)) <= 1e-12);
        }
    }

    /// Not-a-knot: any cubic reproduced from values alone; third derivative continuous at
    /// x_1 and x_{n-2}, not in general at the other knots.
    #[test]
    fn not_a_knot() {
        let y: Vec<f64> = X.iter().flat_map(|&x| cubic(x)).collect();
        let c = cubic_spline(&X, &y, 2, &EndCondition::NotAKnot).unwrap();
        for i in 0..=64 {
            let x = X[0] + (X[6] - X[0]) * i as f64 / 64.0;
            assert!(max_diff(&c.evaluate(x).unwrap(), &cubic(x)) <= 1e-12);
        }
        let c = cubic_spline(&X, &ys(), 2, &EndCondition::NotAKnot).unwrap();
        let jump3 = |x: f64| {
            let (l, r) = one_sided(&c, x, 3);
            max_diff(&l[6..], &r[6..])
        };
        assert!(jump3(X[1]) <= 1e-10 && jump3(X[5]) <= 1e-10);
        assert!(jump3(X[3]) > 1e-3, "the data is not a single cubic");
        // Four points: a single cubic through them.
        let c = cubic_spline(&X[..4], &y[..8], 2, &EndCondition::NotAKnot).unwrap();
        assert!(max_diff(&c.evaluate(0.0).unwrap(), &cubic(0.0)) <= 1e-12);
    }

    /// Periodic: first and second derivatives equal at the two ends.
    #[test]
    fn periodic() {
        let x: Vec<f64> = vec![0.0, 0.7, 1.1, 2.5, 3.0, 4.2, 5.0];
        let y: Vec<f64> = x
            .iter()
            .enumerate()
            .flat_map(|(i, &t)| {
                let t = if i == 6 { 0.0 } else { t };
                [(t * 1.3).cos() + 0.2 * t, (t * t) * 0.1]
            })
            .collect();
        let c = cubic_spline(&x, &y, 2, &EndCondition::Periodic).unwrap();
        let (a, b) = (
            c.derivatives(0.0, 2).unwrap(),
            c.derivatives(5.0, 2).unwrap(),
        );
        assert!(max_diff(&a, &b) <= 1e-12, "{a:?} {b:?}");
        assert!(c2_jump(&c, &x) <= 1e-12, "{}", c2_jump(&c, &x));
        for (i, &xi) in x.iter().enumerate() {
            assert!(max_diff(&c.evaluate(xi).unwrap(), &y[2 * i..2 * i + 2]) <= 1e-14);
        }
        // A periodic function sampled on a full period (cos): the interior second-derivative
        // continuity holds too, and the spline approximates cos closely.
        let n = 41;
        let xs: Vec<f64> = (0..n)
            .map(|i| std::f64::consts::TAU * i as f64 / (n - 1) as f64)
            .collect();
        let mut ys: Vec<f64> = xs.iter().map(|&t| t.cos()).collect();
        ys[n - 1] = ys[0];
        let c = cubic_spline(&xs, &ys, 1, &EndCondition::Periodic).unwrap();
        let err = (0..=400)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / 400.0;
                (c.evaluate(t).unwrap()[0] - t.cos()).abs()
            })
            .fold(0.0, f64::max);
        // O(h^4) with h = 2π/40: 5/384 h^4 ≈ 7.7e-6 bounds the error.
        assert!(err <= 8e-6, "{err:e}");
    }

    #[test]
    fn bad_input() {
        let y = ys();
        let mut x = X;
        x[3] = x[2];
        assert!(matches!(
            cubic_spline(&x, &y, 2, &EndCondition::Natural),
            Err(Error::RepeatedParameter { index: 3, .. })
        ));
        x[3] = x[2] - 1.0;
        assert!(matches!(
            cubic_spline(&x, &y, 2, &EndCondition::Natural),
            Err(Error::KnotsDecreasing { index: 3, .. })
        ));
        assert!(matches!(
            cubic_spline(&X, &y, 2, &EndCondition::Periodic),
            Err(Error::InvalidArgument(m)) if m.contains("periodic")
        ));
        assert!(matches!(
            cubic_spline(&X[..3], &y[..6], 2, &EndCondition::NotAKnot),
            Err(Error::TooFewControlPoints { needed: 4, .. })
        ));
        assert!(matches!(
            cubic_spline(&X[..1], &y[..2], 2, &EndCondition::Natural),
            Err(Error::TooFewControlPoints { needed: 2, .. })
        ));
        assert!(matches!(
            cubic_spline(&X[..6], &y, 2, &EndCondition::Natural),
            Err(Error::CountMismatch { .. })
        ));
        let bad = EndCondition::Clamped {
            start: vec![1.0],
            end: vec![0.0, 0.0],
        };
        assert!(matches!(
            cubic_spline(&X, &y, 2, &bad),
            Err(Error::CountMismatch { .. })
        ));
        let bad = EndCondition::Clamped {
            start: vec![1.0, f64::NAN],
            end: vec![0.0, 0.0],
        };
        assert!(matches!(
            cubic_spline(&X, &y, 2, &bad),
            Err(Error::NonFinite { .. })
        ));
        // Two points: a line for natural.
        let c = cubic_spline(&[0.0, 2.0], &[1.0, 5.0], 1, &EndCondition::Natural).unwrap();
        assert!((c.evaluate(0.5).unwrap()[0] - 2.0).abs() <= 1e-15);
    }
}
