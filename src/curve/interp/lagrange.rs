//! Lagrange interpolation in barycentric form (Berrut & Trefethen, "Barycentric Lagrange
//! Interpolation", SIAM Review 46, 2004).
//!
//! With weights `w_j = 1 / Π_{k≠j} (t_j - t_k)`, the basis functions are
//! `L_j(t) = (w_j / (t - t_j)) / Σ_k w_k / (t - t_k)` (the "second" or true barycentric
//! form): O(n) per evaluation after O(n²) set-up, a partition of unity by construction, and
//! stable for well-spread parameters. At a node `t = t_j` the basis is exactly `e_j`.

use super::{check_distinct, check_finite, check_params_points};
use crate::curve::NurbsCurve;
use crate::error::{Error, InputKind, Result};
use crate::limits::{ensure_room, MAX_DEGREE};

/// The Lagrange basis of a set of distinct parameters, with its barycentric weights.
#[derive(Debug, Clone, PartialEq)]
pub struct LagrangeBasis {
    params: Vec<f64>,
    weights: Vec<f64>,
}

impl LagrangeBasis {
    /// The basis for `params` (at least one, finite, pairwise distinct, any order).
    ///
    /// Errors: no parameters ([`Error::TooFewControlPoints`]), a non-finite parameter, two equal
    /// parameters ([`Error::RepeatedParameter`] naming the later index), or weights that over-
    /// or underflow double precision ([`Error::IllConditioned`]; thousands of clustered nodes).
    pub fn new(params: &[f64]) -> Result<Self> {
        if params.is_empty() {
            return Err(Error::TooFewControlPoints {
                needed: 1,
                found: 0,
            });
        }
        check_distinct(params)?;
        let (lo, hi) = min_max(params);
        // Every difference is scaled by 4 / (hi - lo) (the capacity of the interval,
        // Berrut & Trefethen §7) so the products stay in range for large n; a common factor of
        // all weights cancels in the barycentric quotient.
        let scale = if hi > lo { 4.0 / (hi - lo) } else { 1.0 };
        let mut weights = Vec::with_capacity(params.len());
        for (j, &tj) in params.iter().enumerate() {
            let mut prod = 1.0;
            for (k, &tk) in params.iter().enumerate() {
                if k != j {
                    prod *= (tj - tk) * scale;
                }
            }
            let w = 1.0 / prod;
            if !w.is_finite() || w == 0.0 {
                return Err(Error::IllConditioned {
                    what: format!("barycentric weight {j} is {w:e}; too many nodes"),
                });
            }
            weights.push(w);
        }
        Ok(LagrangeBasis {
            params: params.to_vec(),
            weights,
        })
    }

    /// The interpolation parameters.
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// The barycentric weights (scaled by a common factor, which does not change the basis).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Number of basis functions (parameters).
    pub fn len(&self) -> usize {
        self.params.len()
    }

    /// Always `false`: a basis has at least one function.
    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }

    /// `L_0(t) … L_{n-1}(t)` into `out` (`n` values). Any finite `t` is accepted (outside
    /// `[min t_j, max t_j]` this extrapolates). Errors: `t` not finite, `out` too short.
    pub fn basis_into(&self, t: f64, out: &mut [f64]) -> Result<()> {
        let n = self.params.len();
        ensure_room(out.len(), n)?;
        check_finite(&[t], InputKind::Parameter)?;
        let out = &mut out[..n];
        if let Some(j) = self.params.iter().position(|&tj| tj == t) {
            out.fill(0.0);
            out[j] = 1.0;
            return Ok(());
        }
        let mut sum = 0.0;
        for ((o, &tj), &wj) in out.iter_mut().zip(&self.params).zip(&self.weights) {
            *o = wj / (t - tj);
            sum += *o;
        }
        for o in out.iter_mut() {
            *o /= sum;
        }
        Ok(())
    }

    /// The basis at every `ts[k]` into `out` (`ts.len() * n` values, `out[k * n + j] =
    /// L_j(ts[k])`). Nothing is written unless every parameter is finite.
    pub fn basis_many_into(&self, ts: &[f64], out: &mut [f64]) -> Result<()> {
        let n = self.params.len();
        let needed = ts.len().saturating_mul(n);
        ensure_room(out.len(), needed)?;
        check_finite(ts, InputKind::Parameter)?;
        for (&t, o) in ts.iter().zip(out.chunks_exact_mut(n)) {
            self.basis_into(t, o)?;
        }
        Ok(())
    }

    /// `L_0(t) … L_{n-1}(t)` as a new vector.
    pub fn basis(&self, t: f64) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.params.len()];
        self.basis_into(t, &mut out)?;
        Ok(out)
    }
}

/// The polynomial curve of degree `n - 1` through `n` points at `n` distinct parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Lagrange {
    basis: LagrangeBasis,
    points: Vec<f64>,
    dim: usize,
}

impl Lagrange {
    /// The interpolant through `points` (`n * dim` coordinates, dimension 1..=4) at `params`
    /// (`n` distinct finite values, any order).
    ///
    /// Errors: bad dimension, coordinates not a whole number of points or not finite, a
    /// parameter count different from the point count ([`Error::CountMismatch`]), and those of
    /// [`LagrangeBasis::new`].
    pub fn new(params: &[f64], points: &[f64], dim: usize) -> Result<Self> {
        check_params_points(params, points, dim)?;
        Ok(Lagrange {
            basis: LagrangeBasis::new(params)?,
            points: points.to_vec(),
            dim,
        })
    }

    /// The basis behind the interpolant.
    pub fn basis(&self) -> &LagrangeBasis {
        &self.basis
    }

    /// Dimension of the points.
    pub fn dimension(&self) -> usize {
        self.dim
    }

    /// The point at `t` into `out` (`dim` values): `Σ_j L_j(t) P_j` in barycentric form.
    /// Errors: `t` not finite, `out` too short.
    pub fn evaluate_into(&self, t: f64, out: &mut [f64]) -> Result<()> {
        let d = self.dim;
        ensure_room(out.len(), d)?;
        check_finite(&[t], InputKind::Parameter)?;
        let out = &mut out[..d];
        let b = &self.basis;
        if let Some(j) = b.params.iter().position(|&tj| tj == t) {
            out.copy_from_slice(&self.points[j * d..(j + 1) * d]);
            return Ok(());
        }
        out.fill(0.0);
        let mut sum = 0.0;
        for ((p, &tj), &wj) in self.points.chunks_exact(d).zip(&b.params).zip(&b.weights) {
            let c = wj / (t - tj);
            sum += c;
            for (o, x) in out.iter_mut().zip(p) {
                *o += c * x;
            }
        }
        for o in out.iter_mut() {
            *o /= sum;
        }
        Ok(())
    }

    /// The point at `t`.
    pub fn evaluate(&self, t: f64) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.dim];
        self.evaluate_into(t, &mut out)?;
        Ok(out)
    }

    /// The points at every `ts[k]` into `out` (`ts.len() * dim` values, point after point).
    /// Nothing is written unless every parameter is finite.
    pub fn evaluate_many_into(&self, ts: &[f64], out: &mut [f64]) -> Result<()> {
        let d = self.dim;
        let needed = ts.len().saturating_mul(d);
        ensure_room(out.len(), needed)?;
        check_finite(ts, InputKind::Parameter)?;
        for (&t, o) in ts.iter().zip(out.chunks_exact_mut(d)) {
            self.evaluate_into(t, o)?;
        }
        Ok(())
    }

    /// The same polynomial as a Bezier curve (a `NurbsCurve` of degree `max(n - 1, 1)`) over
    /// `[min t_j, max t_j]`.
    ///
    /// Method: Newton divided differences in increasing parameter order, then the Newton form
    /// evaluated by a Horner scheme in the Bernstein basis of the interval (each step
    /// multiplies by `(t - t_k)`, a degree-1 Bernstein polynomial, and adds a constant). Exact
    /// in exact arithmetic; in floating point the divided differences lose accuracy as the
    /// degree grows (like any monomial-type conversion), so this is meant for low degrees:
    /// the tests bound the error for degree ≤ 10 on spread parameters. Errors: more than
    /// 26 points ([`Error::InvalidDegree`]), a single point (no interval,
    /// [`Error::TooFewControlPoints`]).
    pub fn to_bezier(&self) -> Result<NurbsCurve> {
        let n = self.basis.len();
        let d = self.dim;
        if n < 2 {
            return Err(Error::TooFewControlPoints {
                needed: 2,
                found: n,
            });
        }
        if n - 1 > MAX_DEGREE {
            return Err(Error::InvalidDegree { degree: n - 1 });
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| self.basis.params[a].total_cmp(&self.basis.params[b]));
        let t: Vec<f64> = order.iter().map(|&i| self.basis.params[i]).collect();
        // Divided differences in place: coef[k] = f[t_0, …, t_k] (coordinate-wise).
        let mut coef: Vec<f64> = order
            .iter()
            .flat_map(|&i| self.points[i * d..(i + 1) * d].iter().copied())
            .collect();
        for level in 1..n {
            for k in (level..n).rev() {
                let den = t[k] - t[k - level];
                for c in 0..d {
                    coef[k * d + c] = (coef[k * d + c] - coef[(k - 1) * d + c]) / den;
                }
            }
        }
        let (a, b) = (t[0], t[n - 1]);
        // q starts as the constant f[t_0..t_{n-1}] and becomes p after n - 1 Horner steps
        // q ← coef[k] + (t - t_k) q; in Bernstein form on [a, b], (t - c) has coefficients
        // (a - c, b - c), and the product of degree m by degree 1 has coefficients
        // ((m+1-i)(a-c) q_i + i (b-c) q_{i-1}) / (m+1).
        let mut q: Vec<f64> = coef[(n - 1) * d..].to_vec();
        for k in (0..n - 1).rev() {
            let m = q.len() / d - 1;
            let (l, r) = (a - t[k], b - t[k]);
            let mut next = vec![0.0; (m + 2) * d];
            for i in 0..=m + 1 {
                for c in 0..d {
                    let mut v = 0.0;
                    if i <= m {
                        v += (m + 1 - i) as f64 * l * q[i * d + c];
                    }
                    if i >= 1 {
                        v += i as f64 * r * q[(i - 1) * d + c];
                    }
                    next[i * d + c] = v / (m + 1) as f64 + coef[k * d + c];
                }
            }
            q = next;
        }
        let p = n - 1;
        let mut knots = vec![a; p + 1];
        knots.extend(std::iter::repeat_n(b, p + 1));
        NurbsCurve::try_bspline(d, p, &knots, &q)
    }
}

fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}

#[cfg(test)]
mod tests {
    use super::super::max_diff;
    use super::*;

    fn cubic(t: f64) -> [f64; 2] {
        [1.0 - 2.0 * t + 0.5 * t * t * t, 3.0 * t * t - t * t * t]
    }

    /// Basis values are a partition of unity and the Kronecker delta at the nodes.
    #[test]
    fn basis_is_partition_of_unity_and_cardinal() {
        let params = [0.3, -1.0, 2.0, 0.9, 1.4];
        let b = LagrangeBasis::new(&params).unwrap();
        for i in 0..=50 {
            let t = -1.5 + 4.0 * i as f64 / 50.0;
            let l = b.basis(t).unwrap();
            assert!((l.iter().sum::<f64>() - 1.0).abs() <= 1e-13, "t={t}");
        }
        for (j, &tj) in params.iter().enumerate() {
            let l = b.basis(tj).unwrap();
            for (k, v) in l.iter().enumerate() {
                assert_eq!(*v, if k == j { 1.0 } else { 0.0 });
            }
        }
    }

    /// Against the textbook product formula L_j(t) = Π (t - t_k) / (t_j - t_k).
    #[test]
    fn basis_matches_product_formula() {
        let params = [0.0, 0.25, 0.6, 1.0];
        let b = LagrangeBasis::new(&params).unwrap();
        for i in 0..=20 {
            let t = 0.013 + i as f64 * 0.05;
            let l = b.basis(t).unwrap();
            for j in 0..4 {
                let mut e = 1.0;
                for k in 0..4 {
                    if k != j {
                        e *= (t - params[k]) / (params[j] - params[k]);
                    }
                }
                assert!((l[j] - e).abs() <= 1e-14, "{} vs {e}", l[j]);
            }
        }
    }

    /// Interpolating samples of a cubic at >= 4 nodes reproduces the cubic (uniqueness).
    #[test]
    fn reproduces_polynomials() {
        for n in 4..=8 {
            let params: Vec<f64> = (0..n)
                .map(|k| -2.0 + 4.0 * (k as f64 + 0.3 * (k as f64).sin()) / (n - 1) as f64)
                .rev()
                .collect();
            let pts: Vec<f64> = params.iter().flat_map(|&t| cubic(t)).collect();
            let c = Lagrange::new(&params, &pts, 2).unwrap();
            for i in 0..=40 {
                let t = -2.0 + i as f64 * 0.1;
                let v = c.evaluate(t).unwrap();
                assert!(max_diff(&v, &cubic(t)) <= 1e-12, "n={n} t={t}");
            }
        }
    }

    /// Chebyshev points of the second kind, n = 101: the barycentric form stays accurate on
    /// Runge's function where the interpolant converges (Berrut & Trefethen §6).
    #[test]
    fn chebyshev_nodes_are_stable() {
        let n = 101;
        let params: Vec<f64> = (0..n)
            .map(|j| (std::f64::consts::PI * j as f64 / (n - 1) as f64).cos())
            .collect();
        let f = |x: f64| 1.0 / (1.0 + 25.0 * x * x);
        let vals: Vec<f64> = params.iter().map(|&x| f(x)).collect();
        let c = Lagrange::new(&params, &vals, 1).unwrap();
        let mut err: f64 = 0.0;
        for i in 0..=1000 {
            let x = -1.0 + 2.0 * i as f64 / 1000.0;
            err = err.max((c.evaluate(x).unwrap()[0] - f(x)).abs());
        }
        // Chebyshev interpolation error of Runge's function decays like rho^-n with
        // rho = (1 + sqrt(26)) / 5 ≈ 1.22: about 1e-9 at n = 101.
        assert!(err < 1e-7, "{err}");
    }

    #[test]
    fn many_matches_single() {
        let params = [0.0, 1.0, 3.0];
        let pts = [0.0, 1.0, 2.0, 0.0, 5.0, 5.0];
        let c = Lagrange::new(&params, &pts, 2).unwrap();
        let ts = [0.5, 1.0, -2.0];
        let mut out = [0.0; 6];
        c.evaluate_many_into(&ts, &mut out).unwrap();
        let mut bl = [0.0; 9];
        c.basis().basis_many_into(&ts, &mut bl).unwrap();
        for (k, &t) in ts.iter().enumerate() {
            assert_eq!(&out[2 * k..2 * k + 2], c.evaluate(t).unwrap().as_slice());
            assert_eq!(
                &bl[3 * k..3 * k + 3],
                c.basis().basis(t).unwrap().as_slice()
            );
        }
        let mut sentinel = [7.0; 9];
        assert!(c
            .basis()
            .basis_many_into(&[0.5, f64::NAN, 1.0], &mut sentinel)
            .is_err());
        assert!(c
            .evaluate_many_into(&[0.5, f64::NAN, 1.0], &mut sentinel)
            .is_err());
        assert_eq!(sentinel, [7.0; 9]);
    }

    /// The Bezier form agrees with the barycentric evaluation over the interval.
    #[test]
    fn bezier_conversion_is_the_same_polynomial() {
        for n in 2..=11 {
            let params: Vec<f64> = (0..n)
                .map(|k| 1.0 + (k as f64 + 0.3 * (k as f64).sin()) / (n - 1) as f64)
                .rev()
                .collect();
            let pts: Vec<f64> = params
                .iter()
                .flat_map(|&t| [(3.0 * t).sin(), (2.0 * t).cos(), t * t])
                .collect();
            let c = Lagrange::new(&params, &pts, 3).unwrap();
            let bz = c.to_bezier().unwrap();
            let (a, b) = bz.domain();
            assert_eq!(bz.degree(), n - 1);
            let mut err: f64 = 0.0;
            for i in 0..=200 {
                let t = a + (b - a) * i as f64 / 200.0;
                err = err.max(max_diff(&bz.evaluate(t).unwrap(), &c.evaluate(t).unwrap()));
            }
            assert!(err <= 1e-9, "n={n} err={err:e}");
        }
    }

    #[test]
    fn bad_input() {
        assert!(matches!(
            LagrangeBasis::new(&[0.0, 1.0, 2.0, 1.0]),
            Err(Error::RepeatedParameter {
                index: 3,
                value: 1.0
            })
        ));
        assert!(matches!(
            LagrangeBasis::new(&[0.0, -0.0]),
            Err(Error::RepeatedParameter { index: 1, .. })
        ));
        assert!(matches!(
            LagrangeBasis::new(&[0.0, f64::NAN]),
            Err(Error::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            LagrangeBasis::new(&[]),
            Err(Error::TooFewControlPoints { .. })
        ));
        assert!(matches!(
            Lagrange::new(&[0.0, 1.0], &[0.0, 1.0, 2.0], 1),
            Err(Error::CountMismatch { .. })
        ));
        assert!(matches!(
            Lagrange::new(&[0.0], &[0.0; 5], 5),
            Err(Error::InvalidDimension { .. })
        ));
        let c = Lagrange::new(&[0.0, 1.0], &[0.0, 1.0], 1).unwrap();
        assert!(matches!(
            c.evaluate(f64::INFINITY),
            Err(Error::NonFinite { .. })
        ));
        let many: Vec<f64> = (0..27).map(|k| k as f64).collect();
        let c = Lagrange::new(&many, &many, 1).unwrap();
        assert!(matches!(c.to_bezier(), Err(Error::InvalidDegree { .. })));
    }
}
