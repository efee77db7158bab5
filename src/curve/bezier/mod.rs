//! Bezier curves of degree `0..=25` in dimensions `1..=4` over the parameter domain `[0, 1]`.
//!
//! Rational curves are stored homogeneously as [`NurbsCurve`] does: control point `P_i` with
//! weight `w_i` is kept as `(w_i P_i, w_i)`, so every algorithm below (de Casteljau, the
//! blossom, subdivision, degree elevation) runs once on `dim + 1` coordinates and, where a
//! Euclidean point is wanted, ends with one division (The NURBS Book §1.4, §4.2).
//!
//! Related modules: [`reduce`] (degree reduction with its measured error) and
//! [`basis_change`] (Bezier ↔ power ↔ cubic Hermite bases).

pub mod basis_change;
pub mod reduce;

use crate::basis::KnotVector;
use crate::curve::blossom::{bezier_points, MAX_STRIDE};
use crate::curve::NurbsCurve;
use crate::error::{Error, InputKind, Result};
use crate::limits::{
    check_dimension, checked_len, ensure_room, point_count, MAX_DEGREE, MAX_DERIVATIVE_ORDER,
    MAX_DIMENSION,
};
use crate::math::binomial;

pub use reduce::Reduction;

/// Room for the homogeneous control points of any Bezier curve (26 points of stride 5).
const MAX_HOMOGENEOUS: usize = (MAX_DEGREE + 1) * MAX_STRIDE;

/// A polynomial or rational Bezier curve on `[0, 1]`. Immutable once built.
#[derive(Debug, Clone, PartialEq)]
pub struct BezierCurve {
    dim: usize,
    /// Homogeneous control points, stride `dim + 1`: `(w x_1, …, w x_dim, w)`.
    hpoints: Vec<f64>,
    rational: bool,
}

/// Fails with [`Error::ParameterOutOfDomain`] unless `0 <= t <= 1` (NaN included).
fn check_parameter(t: f64) -> Result<()> {
    if (0.0..=1.0).contains(&t) {
        Ok(())
    } else {
        Err(Error::ParameterOutOfDomain {
            t,
            start: 0.0,
            end: 1.0,
        })
    }
}

/// De Casteljau's algorithm on `h` (`m + 1` homogeneous points of stride `s`), with the
/// argument `args[r]` at level `r + 1` (all equal for a point, distinct for the blossom;
/// Ramshaw 1989). `args.len()` must equal `m`. Result in `out[..s]`.
fn casteljau(h: &[f64], s: usize, args: &[f64], out: &mut [f64]) {
    let m = args.len();
    debug_assert_eq!(h.len(), (m + 1) * s);
    let mut d = [0.0f64; MAX_HOMOGENEOUS];
    d[..h.len()].copy_from_slice(h);
    for (r, &t) in args.iter().enumerate() {
        let t1 = 1.0 - t;
        for j in 0..m - r {
            for c in 0..s {
                d[j * s + c] = t1 * d[j * s + c] + t * d[(j + 1) * s + c];
            }
        }
    }
    out[..s].copy_from_slice(&d[..s]);
}

impl BezierCurve {
    /// Builds a curve of `dimension` from `points` (`(degree + 1) * dimension` coordinates,
    /// point-major; the degree is implied by the count) and optional `weights` (`degree + 1`
    /// values, all `> 0`).
    ///
    /// Validation order: dimension, point count (at least 1, at most 26, a multiple of the
    /// dimension), weight count, point coordinates finite, weights finite and positive.
    pub fn try_new(dimension: usize, points: &[f64], weights: Option<&[f64]>) -> Result<Self> {
        let n = point_count(points, dimension, "point coordinates")?;
        if n == 0 {
            return Err(Error::TooFewControlPoints {
                needed: 1,
                found: 0,
            });
        }
        if n > MAX_DEGREE + 1 {
            return Err(Error::InvalidDegree { degree: n - 1 });
        }
        if let Some(w) = weights {
            if w.len() != n {
                return Err(Error::CountMismatch {
                    what: "weights",
                    expected: n,
                    found: w.len(),
                });
            }
        }
        let hpoints = crate::curve::nurbs::homogenize(points, weights, dimension)?;
        Ok(BezierCurve {
            dim: dimension,
            hpoints,
            rational: weights.is_some(),
        })
    }

    /// A polynomial Bezier curve (all weights 1).
    pub fn try_polynomial(dimension: usize, points: &[f64]) -> Result<Self> {
        Self::try_new(dimension, points, None)
    }

    /// Assembles a curve from homogeneous points derived from a valid curve (stride
    /// `dim + 1`), rejecting results that left the double range or lost positive weights.
    pub(crate) fn from_homogeneous(dim: usize, hpoints: Vec<f64>, rational: bool) -> Result<Self> {
        let s = dim + 1;
        debug_assert!(hpoints.len() % s == 0 && hpoints.len() / s <= MAX_DEGREE + 1);
        if let Some(index) = hpoints.iter().position(|x| !x.is_finite()) {
            return Err(Error::ResultNotFinite {
                what: "homogeneous control point",
                index,
            });
        }
        if let Some((index, h)) = hpoints
            .chunks_exact(s)
            .enumerate()
            .find(|(_, h)| h[dim] <= 0.0)
        {
            return Err(Error::InvalidWeight {
                index,
                value: h[dim],
            });
        }
        Ok(BezierCurve {
            dim,
            hpoints,
            rational,
        })
    }

    /// Euclidean dimension of the control points.
    #[inline]
    pub fn dimension(&self) -> usize {
        self.dim
    }

    /// Polynomial degree (number of control points minus one).
    #[inline]
    pub fn degree(&self) -> usize {
        self.hpoints.len() / (self.dim + 1) - 1
    }

    /// Whether weights were given.
    #[inline]
    pub fn is_rational(&self) -> bool {
        self.rational
    }

    /// Homogeneous control points, stride `dimension + 1`.
    #[inline]
    pub fn homogeneous_points(&self) -> &[f64] {
        &self.hpoints
    }

    /// Euclidean control points, `(degree + 1) * dimension` values.
    pub fn control_points(&self) -> Vec<f64> {
        let d = self.dim;
        self.hpoints
            .chunks_exact(d + 1)
            .flat_map(|h| h[..d].iter().map(move |x| x / h[d]))
            .collect()
    }

    /// The weights if the curve is rational.
    pub fn weights(&self) -> Option<Vec<f64>> {
        self.rational.then(|| {
            self.hpoints
                .chunks_exact(self.dim + 1)
                .map(|h| h[self.dim])
                .collect()
        })
    }

    /// Homogeneous to Euclidean (polynomial curves skip the division: their weight sum is 1
    /// only up to rounding). Fails if the result is not finite.
    fn project(&self, h: &[f64], out: &mut [f64]) -> Result<()> {
        let d = self.dim;
        if self.rational {
            let inv = 1.0 / h[d];
            for c in 0..d {
                out[c] = h[c] * inv;
            }
        } else {
            out[..d].copy_from_slice(&h[..d]);
        }
        match out[..d].iter().position(|v| !v.is_finite()) {
            Some(index) => Err(Error::ResultNotFinite {
                what: "point coordinate",
                index,
            }),
            None => Ok(()),
        }
    }

    /// The point at `t` (in `[0, 1]`) into `out[..dimension]`, by de Casteljau's algorithm
    /// (a sequence of convex combinations, hence stable).
    pub fn evaluate_into(&self, t: f64, out: &mut [f64]) -> Result<()> {
        check_parameter(t)?;
        ensure_room(out.len(), self.dim)?;
        let mut h = [0.0; MAX_STRIDE];
        let args = [t; MAX_DEGREE];
        casteljau(&self.hpoints, self.dim + 1, &args[..self.degree()], &mut h);
        let mut p = [0.0; MAX_DIMENSION];
        self.project(&h, &mut p)?;
        out[..self.dim].copy_from_slice(&p[..self.dim]);
        Ok(())
    }

    /// The point at `t`.
    pub fn evaluate(&self, t: f64) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.dim];
        self.evaluate_into(t, &mut out)?;
        Ok(out)
    }

    /// Points at every parameter of `ts` into `out` (`ts.len() * dimension` values,
    /// point-major). On error `out` is untouched.
    pub fn evaluate_many_into(&self, ts: &[f64], out: &mut [f64]) -> Result<()> {
        let needed = checked_len(ts.len(), self.dim, "evaluation output")?;
        ensure_room(out.len(), needed)?;
        if let Some(&t) = ts.iter().find(|t| !(0.0..=1.0).contains(*t)) {
            check_parameter(t)?;
        }
        let mut res = crate::limits::try_zeroed(needed)?;
        for (i, (&t, o)) in ts.iter().zip(res.chunks_exact_mut(self.dim)).enumerate() {
            self.evaluate_into(t, o).map_err(|e| match e {
                Error::ResultNotFinite { what, index } => Error::ResultNotFinite {
                    what,
                    index: i * self.dim + index,
                },
                e => e,
            })?;
        }
        out[..needed].copy_from_slice(&res);
        Ok(())
    }

    /// Points at every parameter of `ts`, point-major.
    pub fn evaluate_many(&self, ts: &[f64]) -> Result<Vec<f64>> {
        let mut out = crate::limits::try_zeroed(checked_len(ts.len(), self.dim, "points")?)?;
        self.evaluate_many_into(ts, &mut out)?;
        Ok(out)
    }

    /// Derivatives `C, C', …, C^(order)` at `t` into `out` (`(order + 1) * dimension` values,
    /// derivative-major). The homogeneous `k`-th derivative is the Bezier curve of degree
    /// `n - k` with control points `n!/(n-k)! Δ^k P_i` (the hodograph),
    /// evaluated by de Casteljau; rational curves then use the quotient rule
    /// `C^(k) = (A^(k) - Σ_{i=1..k} binom(k, i) w^(i) C^(k-i)) / w` (The NURBS Book A4.2).
    pub fn derivatives_into(&self, t: f64, order: usize, out: &mut [f64]) -> Result<()> {
        if order > MAX_DERIVATIVE_ORDER {
            return Err(Error::InvalidArgument(format!(
                "derivative order {order} above the supported maximum {MAX_DERIVATIVE_ORDER}"
            )));
        }
        check_parameter(t)?;
        let d = self.dim;
        let s = d + 1;
        let needed = (order + 1) * d;
        ensure_room(out.len(), needed)?;
        let n = self.degree();
        // Scaling all homogeneous points alike leaves a rational curve unchanged and keeps
        // A^(k), w^(k) from overflowing when weights are huge.
        let scale = if self.rational {
            1.0 / self
                .hpoints
                .chunks_exact(s)
                .map(|h| h[d])
                .fold(0.0, f64::max)
        } else {
            1.0
        };
        let mut diff = [0.0f64; MAX_HOMOGENEOUS];
        for (x, h) in diff.iter_mut().zip(&self.hpoints) {
            *x = h * scale;
        }
        let mut hd = vec![0.0; (order + 1) * s];
        let args = [t; MAX_DEGREE];
        let mut factor = 1.0;
        for k in 0..=order.min(n) {
            if k > 0 {
                // Δ^k from Δ^(k-1), in place; `factor` = n!/(n-k)!.
                for j in 0..=n - k {
                    for c in 0..s {
                        diff[j * s + c] = diff[(j + 1) * s + c] - diff[j * s + c];
                    }
                }
                factor *= (n - k + 1) as f64;
            }
            let m = n - k;
            casteljau(&diff[..(m + 1) * s], s, &args[..m], &mut hd[k * s..]);
            for v in &mut hd[k * s..(k + 1) * s] {
                *v *= factor;
            }
        }
        crate::curve::nurbs::project_derivatives(&hd, d, self.rational, order, &mut out[..needed])
    }

    /// Derivatives `C, C', …, C^(order)` at `t`, derivative-major.
    pub fn derivatives(&self, t: f64, order: usize) -> Result<Vec<f64>> {
        let mut out = vec![0.0; (order.min(MAX_DERIVATIVE_ORDER) + 1) * self.dim];
        self.derivatives_into(t, order, &mut out)?;
        Ok(out)
    }

    /// The homogeneous blossom (polar form) `b(t_1, …, t_n)`, `n` = degree, into
    /// `out[..dimension + 1]`: symmetric, affine in each argument, `b(t, …, t)` is the
    /// homogeneous curve point and `b(0^(n-i), 1^i)` the `i`-th homogeneous control point.
    /// Arguments may be any finite numbers (outside `[0, 1]` the blossom extrapolates).
    pub fn blossom_homogeneous_into(&self, args: &[f64], out: &mut [f64]) -> Result<()> {
        let n = self.degree();
        if args.len() != n {
            return Err(Error::CountMismatch {
                what: "blossom arguments",
                expected: n,
                found: args.len(),
            });
        }
        if let Some((index, &value)) = args.iter().enumerate().find(|(_, t)| !t.is_finite()) {
            return Err(Error::NonFinite {
                kind: InputKind::Parameter,
                index,
                value,
            });
        }
        let s = self.dim + 1;
        ensure_room(out.len(), s)?;
        let mut h = [0.0; MAX_STRIDE];
        casteljau(&self.hpoints, s, args, &mut h);
        if let Some(index) = h[..s].iter().position(|v| !v.is_finite()) {
            return Err(Error::ResultNotFinite {
                what: "blossom",
                index,
            });
        }
        out[..s].copy_from_slice(&h[..s]);
        Ok(())
    }

    /// The blossom projected to Euclidean space (for polynomial curves the blossom itself;
    /// for rational curves the homogeneous blossom divided by its weight, which fails with
    /// [`Error::ResultNotFinite`] where that weight vanishes).
    pub fn blossom(&self, args: &[f64]) -> Result<Vec<f64>> {
        let mut h = [0.0; MAX_STRIDE];
        self.blossom_homogeneous_into(args, &mut h)?;
        let mut out = vec![0.0; self.dim];
        self.project(&h, &mut out)?;
        Ok(out)
    }

    /// Splits at `t` (strictly inside `(0, 1)`) by de Casteljau subdivision into the pieces
    /// over `[0, t]` and `[t, 1]`, each reparameterized to `[0, 1]`: the left control points are
    /// the first points of the de Casteljau levels, the right ones the last.
    pub fn split(&self, t: f64) -> Result<(BezierCurve, BezierCurve)> {
        if t.is_nan() || t <= 0.0 || t >= 1.0 {
            return Err(Error::ParameterOutOfDomain {
                t,
                start: 0.0,
                end: 1.0,
            });
        }
        let s = self.dim + 1;
        let n = self.degree();
        let mut d = self.hpoints.clone();
        let mut left = vec![0.0; d.len()];
        let mut right = vec![0.0; d.len()];
        let t1 = 1.0 - t;
        for r in 0..=n {
            left[r * s..(r + 1) * s].copy_from_slice(&d[..s]);
            let m = n - r;
            right[m * s..(m + 1) * s].copy_from_slice(&d[m * s..(m + 1) * s]);
            for j in 0..m {
                for c in 0..s {
                    d[j * s + c] = t1 * d[j * s + c] + t * d[(j + 1) * s + c];
                }
            }
        }
        Ok((
            Self::from_homogeneous(self.dim, left, self.rational)?,
            Self::from_homogeneous(self.dim, right, self.rational)?,
        ))
    }

    /// The piece over `[a, b]` (`0 <= a < b <= 1`) reparameterized to `[0, 1]`: control point
    /// `i` is the blossom `b(a^(n-i), b^i)` (Ramshaw 1989), a convex de Casteljau scheme
    /// since `a` and `b` lie in `[0, 1]`.
    pub fn segment(&self, a: f64, b: f64) -> Result<BezierCurve> {
        check_parameter(a)?;
        check_parameter(b)?;
        if a >= b {
            return Err(Error::InvalidArgument(format!(
                "segment needs a < b, got [{a:?}, {b:?}]"
            )));
        }
        let s = self.dim + 1;
        let n = self.degree();
        let mut out = vec![0.0; self.hpoints.len()];
        let mut args = [0.0; MAX_DEGREE];
        for i in 0..=n {
            for (m, x) in args[..n].iter_mut().enumerate() {
                *x = if m < n - i { a } else { b };
            }
            casteljau(&self.hpoints, s, &args[..n], &mut out[i * s..]);
        }
        Self::from_homogeneous(self.dim, out, self.rational)
    }

    /// The same curve with degree raised by `times`, by the closed formula
    /// `Q_i = Σ_j binom(n, j) binom(r, i - j) / binom(n + r, i) P_j` (The NURBS Book eq. 5.36),
    /// applied to the homogeneous points. Errors: a resulting degree above 25.
    pub fn elevate(&self, times: usize) -> Result<BezierCurve> {
        let n = self.degree();
        let r = times;
        if r > MAX_DEGREE - n {
            return Err(Error::InvalidDegree {
                degree: n.saturating_add(r),
            });
        }
        let s = self.dim + 1;
        let mut q = vec![0.0; (n + r + 1) * s];
        for i in 0..=n + r {
            let denom = binomial(n + r, i);
            for j in i.saturating_sub(r)..=i.min(n) {
                let a = binomial(n, j) * binomial(r, i - j) / denom;
                for c in 0..s {
                    q[i * s + c] += a * self.hpoints[j * s + c];
                }
            }
        }
        Self::from_homogeneous(self.dim, q, self.rational)
    }

    /// Power coefficients `a_0, …, a_n` of a polynomial curve, `C(t) = Σ a_j t^j` on `[0, 1]`
    /// (point-major). A rational curve has no power form: [`Error::InvalidArgument`]
    /// (convert its homogeneous points with [`basis_change::bezier_to_power`] instead).
    pub fn to_power(&self) -> Result<Vec<f64>> {
        if self.rational {
            return Err(Error::InvalidArgument(
                "a rational curve has no power form".into(),
            ));
        }
        basis_change::bezier_to_power(&self.control_points(), self.dim)
    }

    /// The polynomial curve `Σ a_j t^j` on `[0, 1]` from its power coefficients (point-major,
    /// `(degree + 1) * dimension` values).
    pub fn from_power(dimension: usize, coeffs: &[f64]) -> Result<BezierCurve> {
        check_dimension(dimension)?;
        let points = basis_change::power_to_bezier(coeffs, dimension)?;
        Self::try_new(dimension, &points, None)
    }

    /// The curve as a clamped [`NurbsCurve`] with knots `[0^(n+1), 1^(n+1)]` (same control
    /// points and weights). Degree 0 has no B-spline form: [`Error::InvalidDegree`].
    pub fn to_nurbs(&self) -> Result<NurbsCurve> {
        let n = self.degree();
        if n == 0 {
            return Err(Error::InvalidDegree { degree: 0 });
        }
        let mut knots = vec![0.0; n + 1];
        knots.resize(2 * (n + 1), 1.0);
        let kv = KnotVector::try_new(n, knots)?;
        NurbsCurve::from_parts(self.dim, kv, self.hpoints.clone(), self.rational)
    }

    /// The Bezier form of a single-span curve (`degree + 1` control points, clamped or not),
    /// with its domain `[u_p, u_{p+1}]` mapped affinely onto `[0, 1]`: control point `k` is the
    /// de Boor blossom `b(u_p^(p-k), u_{p+1}^k)`. More spans: [`Error::CountMismatch`].
    pub fn from_nurbs(curve: &NurbsCurve) -> Result<BezierCurve> {
        let p = curve.degree();
        let n = curve.control_point_count();
        if n != p + 1 {
            return Err(Error::CountMismatch {
                what: "control points of a single-span curve",
                expected: p + 1,
                found: n,
            });
        }
        let s = curve.dimension() + 1;
        let mut out = vec![0.0; n * s];
        bezier_points(
            curve.knots().as_slice(),
            curve.homogeneous_points(),
            s,
            p,
            p,
            &mut out,
        );
        Self::from_homogeneous(curve.dimension(), out, curve.is_rational())
    }
}

#[cfg(test)]
mod tests;
