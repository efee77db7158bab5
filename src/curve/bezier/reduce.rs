//! Degree reduction, least-squares optimal on `[0, 1]`.
//!
//! **Method.** The best approximation of degree `n - 1` to a polynomial `C` of degree `n` in
//! the `L2([0, 1])` norm drops the last term of its shifted-Legendre expansion:
//! `R = C - a L_n`, where `L_n(t) = P_n(2t - 1)` has Bernstein coefficients
//! `(-1)^(n+i) binom(n, i)` and leading power coefficient `binom(2n, n)`, so
//! `a = Δ^n P_0 / binom(2n, n)` (the ratio of the leading coefficients: `R` has degree
//! `n - 1` and `C - R` is orthogonal to every polynomial of lower degree). `R`, still written
//! in degree `n`, is then de-elevated exactly, forward from `P_0` for the first half of the
//! points and backward from `P_n` for the rest, so that each step damps rounding (factors
//! `i/(n-i) < 1`).
//! Because the Legendre polynomials are orthogonal, `r` successive steps give the `L2`-optimal
//! reduction by `r`.
//!
//! **Error.** For a polynomial curve `C - R = a L_n` and `|L_n| <= 1` with equality at both
//! ends, so one step moves the curve by exactly `|a|` at most, attained at `t = 0` and `t = 1`;
//! `r` steps by at most `Σ |a_k|` (the a-priori bound reported). The end points therefore move
//! (this method does not interpolate them). The returned `max_error` is measured: the largest
//! Euclidean distance `|C(t) - R(t)|` over the 1025 parameters `t = k / 1024`. Rational curves
//! are reduced in homogeneous coordinates; their error is only measured (no bound), and a
//! reduction that would make a weight non-positive is refused.

use super::BezierCurve;
use crate::error::{Error, Result};
use crate::math::binomial;

/// Number of uniform intervals on which the reduction error is measured.
pub const ERROR_SAMPLE_INTERVALS: usize = 1024;

/// The result of [`BezierCurve::reduce`].
#[derive(Debug, Clone, PartialEq)]
pub struct Reduction {
    /// The reduced curve.
    pub curve: BezierCurve,
    /// Largest distance between the original and the reduced curve over the parameters
    /// `k / 1024`, `k = 0..=1024`.
    pub max_error: f64,
    /// For polynomial curves, the a-priori bound `Σ |a_k|` on the distance over all of
    /// `[0, 1]` (exact for a reduction by one); `None` for rational curves.
    pub bound: Option<f64>,
}

/// One least-squares reduction step on homogeneous points of stride `s`; returns the new
/// points and `|a|` (Euclidean norm of the first `norm_dims` coordinates of the Legendre
/// coefficient).
fn reduce_once(h: &[f64], s: usize, norm_dims: usize) -> (Vec<f64>, f64) {
    let n = h.len() / s - 1;
    // Δ^n P_0 = Σ (-1)^(n-i) binom(n, i) P_i.
    let mut a = vec![0.0; s];
    for i in 0..=n {
        let c = if (n - i) % 2 == 0 { 1.0 } else { -1.0 } * binomial(n, i);
        for k in 0..s {
            a[k] += c * h[i * s + k];
        }
    }
    let lead = binomial(2 * n, n);
    for x in &mut a {
        *x /= lead;
    }
    let mut r = h.to_vec();
    for i in 0..=n {
        let c = if (n + i) % 2 == 0 { 1.0 } else { -1.0 } * binomial(n, i);
        for k in 0..s {
            r[i * s + k] -= a[k] * c;
        }
    }
    // De-elevation: r_i = (i/n) q_{i-1} + (1 - i/n) q_i.
    let mut q = vec![0.0; n * s];
    let half = n / 2;
    q[..s].copy_from_slice(&r[..s]);
    for i in 1..half.max(1) {
        for k in 0..s {
            q[i * s + k] =
                (n as f64 * r[i * s + k] - i as f64 * q[(i - 1) * s + k]) / (n - i) as f64;
        }
    }
    q[(n - 1) * s..].copy_from_slice(&r[n * s..]);
    for i in (half.max(1) + 1..n).rev() {
        // q_{i-1} from r_i and q_i.
        for k in 0..s {
            q[(i - 1) * s + k] =
                (n as f64 * r[i * s + k] - (n - i) as f64 * q[i * s + k]) / i as f64;
        }
    }
    let norm = a[..norm_dims].iter().map(|x| x * x).sum::<f64>().sqrt();
    (q, norm)
}

impl BezierCurve {
    /// Reduces the degree by `times` (least-squares optimal, see the module documentation)
    /// and reports the measured maximum error and, for polynomial curves, an a-priori bound.
    /// A resulting degree below 1 is [`Error::InvalidDegree`]; a rational reduction that
    /// would produce a non-positive weight is [`Error::InvalidArgument`].
    pub fn reduce(&self, times: usize) -> Result<Reduction> {
        let n = self.degree();
        if times >= n {
            return Err(Error::InvalidDegree {
                degree: n.saturating_sub(times),
            });
        }
        let d = self.dim;
        let s = d + 1;
        let mut h = self.hpoints.clone();
        let mut bound = 0.0;
        for _ in 0..times {
            // The weight coordinate of a polynomial curve stays exactly 1 in exact arithmetic;
            // resetting it avoids drift.
            let (q, a) = reduce_once(&h, s, d);
            h = q;
            if !self.rational {
                for hp in h.chunks_exact_mut(s) {
                    hp[d] = 1.0;
                }
            }
            bound += a;
        }
        if let Some(i) = h
            .chunks_exact(s)
            .position(|hp| hp[d].is_nan() || hp[d] <= 0.0)
        {
            return Err(Error::InvalidArgument(format!(
                "reduced rational curve has a non-positive weight at index {i}"
            )));
        }
        let curve = BezierCurve::from_homogeneous(d, h, self.rational)?;
        let mut max_error = 0.0f64;
        let mut p = [0.0; 4];
        let mut q = [0.0; 4];
        for k in 0..=ERROR_SAMPLE_INTERVALS {
            let t = k as f64 / ERROR_SAMPLE_INTERVALS as f64;
            self.evaluate_into(t, &mut p)?;
            curve.evaluate_into(t, &mut q)?;
            let dist = p[..d]
                .iter()
                .zip(&q[..d])
                .map(|(x, y)| (x - y) * (x - y))
                .sum::<f64>()
                .sqrt();
            max_error = max_error.max(dist);
        }
        Ok(Reduction {
            curve,
            max_error,
            bound: (!self.rational).then_some(bound),
        })
    }
}
