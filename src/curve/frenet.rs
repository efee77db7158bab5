//! The generalized Frenet frame and curvatures of a curve in `n` dimensions.
//!
//! **Definition.** At a point where `C', C'', …, C^(n)` are linearly independent, the frame
//! `e_1 … e_n` is the Gram–Schmidt orthonormalization of the derivatives, with the last vector
//! instead chosen so that the frame is *positively oriented*, `det[e_1 … e_n] = +1` (for
//! `n = 3` that is `B = T × N`; for `n = 2` the normal is `T` turned by +90°). The generalized
//! curvatures are `χ_i = <e_i', e_{i+1}> / |C'|` (i = 1 … n-1), so that the Frenet–Serret
//! equations `e_i' = |C'| (-χ_{i-1} e_{i-1} + χ_i e_{i+1})` hold (Kühnel, *Differential
//! Geometry*, §2.B; Gluck 1966).
//!
//! **Computation.** Write the derivatives as `D = [C' … C^(n)] = E R` (QR factorization,
//! `R` upper triangular with `r_kk > 0` for `k < n`, `r_nn = <C^(n), e_n>` signed). Since
//! `C^(k) = |C'|^k χ_1 ⋯ χ_{k-1} e_k + (terms in e_1 … e_{k-1})`, the diagonal gives
//! `χ_k = r_{k+1,k+1} / (r_kk r_11)` without differentiating the frame: `χ_1` is the
//! curvature (signed in 2D), and in 3D `χ_2 = det[C', C'', C'''] / |C' × C''|²` is the torsion.
//! The factorization is modified Gram–Schmidt with one re-orthogonalization pass ("twice is
//! enough", Giraud, Langou & Rozložník 2005), which keeps the frame orthonormal to rounding;
//! the last vector is the most well-conditioned completion (below), its sign fixed by the
//! determinant (Gaussian elimination with partial pivoting).
//!
//! **Degenerate points.** The part of `C^(k)` orthogonal to `e_1 … e_{k-1}` counts as zero
//! when it is at most [`RANK_TOLERANCE`] `· |C^(k)|` (the test `geometry.rs` applies to
//! `C' × C''`). If `C^(k+1)` is the first derivative that is dependent in that sense, the
//! frame's *rank* is `k`, `e_{k+1} … e_{n-1}` are completed deterministically and
//! `χ_k … χ_{n-1}` are 0 ("curvatures 0 beyond the rank"). A completing vector is the
//! coordinate axis least aligned with the vectors already chosen (smallest sum of squared
//! components along them; ties to the lower index) with those components removed and
//! normalized — exactly `geometry.rs`'s choice `T × a × T` in 3D. At a point of zero speed
//! (`C' = 0` exactly) the rank is 0, every curvature is 0 and `e_1` points along the first
//! non-vanishing derivative (the one-sided limit of `C'/|C'|` from the right); the rest is
//! completed as above, again as `geometry.rs` does.

use crate::curve::NurbsCurve;
use crate::error::{Error, Result};
use crate::limits::MAX_DERIVATIVE_ORDER;

/// Relative size below which the part of a derivative orthogonal to the previous ones is
/// taken as zero (the same threshold `geometry.rs` applies to `C' × C''`).
pub const RANK_TOLERANCE: f64 = 1e-14;

/// The generalized Frenet frame at a point (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct FrenetFrame {
    dim: usize,
    vectors: Vec<f64>,
    curvatures: Vec<f64>,
    rank: usize,
}

impl FrenetFrame {
    /// The dimension `n`.
    pub fn dimension(&self) -> usize {
        self.dim
    }

    /// The frame as an `n × n` row-major array whose rows are `e_1 … e_n` (an orthogonal
    /// matrix with determinant +1).
    pub fn vectors(&self) -> &[f64] {
        &self.vectors
    }

    /// `e_{i+1}` (0-based `i < n`).
    pub fn vector(&self, i: usize) -> &[f64] {
        &self.vectors[i * self.dim..(i + 1) * self.dim]
    }

    /// The generalized curvatures `χ_1 … χ_{n-1}`: all positive but the last, whose sign is
    /// that of `det[C', …, C^(n)]` (the torsion's sign in 3D).
    pub fn curvatures(&self) -> &[f64] {
        &self.curvatures
    }

    /// How many leading derivatives `C', …, C^(k)` are independent (0 at zero speed, `n` at a
    /// generic point); `e_1 … e_min(k, n-1)` come from them and `χ_k …` are 0.
    pub fn rank(&self) -> usize {
        self.rank
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Euclidean norm, scaled by the largest component so that it neither overflows nor
/// underflows for representable vectors.
fn norm(v: &[f64]) -> f64 {
    let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m == 0.0 {
        return 0.0;
    }
    m * v.iter().map(|x| (x / m) * (x / m)).sum::<f64>().sqrt()
}

/// Removes from `v` its components along the orthonormal rows of `basis`, twice (modified
/// Gram–Schmidt plus one re-orthogonalization pass).
fn orthogonalize(v: &mut [f64], basis: &[f64], dim: usize) {
    for _ in 0..2 {
        for e in basis.chunks_exact(dim) {
            let c = dot(v, e);
            v.iter_mut().zip(e).for_each(|(x, y)| *x -= c * y);
        }
    }
}

/// The unit vector completing the orthonormal rows of `basis`: the least aligned coordinate
/// axis with its components along `basis` removed. Its residual is at least `1/sqrt(n)`
/// (the squared residuals of the `n` axes sum to `n - k >= 1`), so it is well-conditioned.
fn complete(basis: &[f64], dim: usize) -> Vec<f64> {
    let alignment = |j: usize| basis.chunks_exact(dim).map(|e| e[j] * e[j]).sum::<f64>();
    let mut axis = 0;
    for j in 1..dim {
        if alignment(j) < alignment(axis) {
            axis = j;
        }
    }
    let mut v = vec![0.0; dim];
    v[axis] = 1.0;
    orthogonalize(&mut v, basis, dim);
    let r = norm(&v);
    v.iter_mut().for_each(|x| *x /= r);
    v
}

/// The sign of the determinant of the `n × n` row-major matrix `m` (Gaussian elimination with
/// partial pivoting; for an orthogonal matrix the pivots are far from zero).
fn det_sign(m: &[f64], n: usize) -> f64 {
    let mut a = m.to_vec();
    let mut sign = 1.0;
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i * n + c].abs().total_cmp(&a[j * n + c].abs()))
            .unwrap_or(c);
        if a[p * n + c] == 0.0 {
            return 0.0;
        }
        if p != c {
            for k in 0..n {
                a.swap(p * n + k, c * n + k);
            }
            sign = -sign;
        }
        let pivot = a[c * n + c];
        if pivot < 0.0 {
            sign = -sign;
        }
        for i in c + 1..n {
            let f = a[i * n + c] / pivot;
            for k in c..n {
                a[i * n + k] -= f * a[c * n + k];
            }
        }
    }
    sign
}

/// The generalized Frenet frame from the derivatives `C', C'', …` at a point, given as a flat
/// array of `m >= n` vectors of `n = dim >= 2` coordinates (any `n`: this is the algorithm of
/// the module documentation; vectors past `C^(n)` are only used to find the tangent at zero
/// speed).
///
/// Errors: `dim < 2`, a length that is not a multiple of `dim` or holds fewer than `dim`
/// vectors, non-finite values (all [`Error::InvalidArgument`]); every given derivative zero
/// (no tangent direction, [`Error::InvalidArgument`]).
pub fn frenet_frame_from_derivatives(derivs: &[f64], dim: usize) -> Result<FrenetFrame> {
    if dim < 2 {
        return Err(Error::InvalidArgument(format!(
            "a Frenet frame needs dimension >= 2, got {dim}"
        )));
    }
    if derivs.len() % dim != 0 || derivs.len() < dim * dim {
        return Err(Error::InvalidArgument(format!(
            "{} derivative coordinates given, a multiple of {dim} and at least {} needed",
            derivs.len(),
            dim * dim
        )));
    }
    if let Some(i) = derivs.iter().position(|x| !x.is_finite()) {
        return Err(Error::InvalidArgument(format!(
            "derivative coordinate {i} is not finite"
        )));
    }
    let n = dim;
    let d = |k: usize| &derivs[k * n..(k + 1) * n];
    let mut e: Vec<f64> = Vec::with_capacity(n * n);
    let mut r = vec![0.0; n];
    let speed = norm(d(0));
    let mut rank = 0;
    if speed == 0.0 {
        let first = (1..derivs.len() / n)
            .map(d)
            .find(|v| norm(v) > 0.0)
            .ok_or_else(|| {
                Error::InvalidArgument("all derivatives vanish: no tangent direction".into())
            })?;
        let s = norm(first);
        e.extend(first.iter().map(|x| x / s));
    } else {
        e.extend(d(0).iter().map(|x| x / speed));
        r[0] = speed;
        rank = 1;
        // e_2 … e_{n-1} by Gram–Schmidt while the derivatives stay independent.
        for (k, slot) in r.iter_mut().enumerate().take(n - 1).skip(1) {
            let mut v = d(k).to_vec();
            orthogonalize(&mut v, &e, n);
            let rk = norm(&v);
            if rk == 0.0 || rk <= RANK_TOLERANCE * norm(d(k)) {
                break;
            }
            e.extend(v.iter().map(|x| x / rk));
            *slot = rk;
            rank = k + 1;
        }
    }
    while e.len() < (n - 1) * n {
        let v = complete(&e, n);
        e.extend(v);
    }
    // The last vector: orientation decides its sign, not the last derivative.
    let mut last = complete(&e, n);
    e.extend_from_slice(&last);
    if det_sign(&e, n) < 0.0 {
        last.iter_mut().for_each(|x| *x = -*x);
        e[(n - 1) * n..].copy_from_slice(&last);
    }
    if rank == n - 1 {
        let rn = dot(d(n - 1), &last);
        if rn != 0.0 && rn.abs() > RANK_TOLERANCE * norm(d(n - 1)) {
            r[n - 1] = rn;
            rank = n;
        }
    }
    let curvatures = (1..n)
        .map(|i| {
            if i < rank {
                r[i] / r[i - 1] / speed
            } else {
                0.0
            }
        })
        .collect();
    Ok(FrenetFrame {
        dim: n,
        vectors: e,
        curvatures,
        rank,
    })
}

impl NurbsCurve {
    /// The generalized Frenet frame and curvatures at `t` of a curve of dimension `n = 2 … 4`
    /// (see the module documentation: Gram–Schmidt on `C' … C^(n)`, positively oriented,
    /// `χ_i = <e_i', e_{i+1}> / |C'|`). In 3D it agrees with [`NurbsCurve::frame`],
    /// [`NurbsCurve::curvature`] and [`NurbsCurve::torsion`]; in 2D `χ_1` is the signed
    /// curvature. At zero speed the tangent follows the first non-vanishing derivative up to
    /// the degree (beyond it the curve is constant on the span if none is found).
    ///
    /// Errors: dimension 1 ([`Error::InvalidArgument`]), `t` outside the domain or NaN,
    /// derivatives that overflow, a curve constant near `t` (no tangent,
    /// [`Error::InvalidArgument`]).
    pub fn frenet_frame_nd(&self, t: f64) -> Result<FrenetFrame> {
        let n = self.dimension();
        if n < 2 {
            return Err(Error::InvalidArgument(format!(
                "a Frenet frame needs dimension >= 2, the curve has {n}"
            )));
        }
        let d = self.derivatives(t, n)?;
        if d[n..2 * n].iter().any(|&x| x != 0.0) {
            return frenet_frame_from_derivatives(&d[n..], n);
        }
        // Zero speed: if C', …, C^(p) all vanish the (rational) curve is constant on the span
        // to the right of t, since A - C(t) w, a polynomial of degree p, vanishes there with
        // its first p derivatives; so looking up to the degree suffices.
        let m = n.max(self.degree()).min(MAX_DERIVATIVE_ORDER);
        let d = self.derivatives(t, m)?;
        frenet_frame_from_derivatives(&d[n..], n).map_err(|err| match err {
            Error::InvalidArgument(_) => Error::InvalidArgument(format!(
                "derivatives 1 to {m} vanish at {t:?}: no tangent direction"
            )),
            other => other,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The moment curve (t, t², …, t^n) at 0: C^(k) = k! e_k, so the frame is the identity and
    /// χ_k = (k+1)! / (k! · 1) = k + 1, in any dimension.
    #[test]
    fn moment_curve_in_any_dimension() {
        for n in 2..=8 {
            let mut d = vec![0.0; n * n];
            let mut f = 1.0;
            for k in 0..n {
                f *= (k + 1) as f64;
                d[k * n + k] = f;
            }
            let fr = frenet_frame_from_derivatives(&d, n).unwrap();
            assert_eq!(fr.rank(), n);
            for i in 0..n {
                for j in 0..n {
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((fr.vector(i)[j] - want).abs() <= 1e-15);
                }
            }
            for (k, c) in fr.curvatures().iter().enumerate() {
                assert!(
                    (c - (k + 2) as f64).abs() <= 1e-13 * (k + 2) as f64,
                    "{n} {k} {c}"
                );
            }
        }
    }

    /// Reversing the last derivative flips the last curvature, not the frame's orientation.
    #[test]
    fn last_curvature_is_signed() {
        let d = [1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, -6.0];
        let fr = frenet_frame_from_derivatives(&d, 3).unwrap();
        assert_eq!(fr.vector(2), &[0.0, 0.0, 1.0]);
        assert!((fr.curvatures()[1] + 3.0).abs() <= 1e-15);
    }

    #[test]
    fn bad_derivative_arrays() {
        let e = |d: &[f64], n| frenet_frame_from_derivatives(d, n).unwrap_err();
        assert!(matches!(e(&[1.0], 1), Error::InvalidArgument(m) if m.contains(">= 2")));
        assert!(matches!(e(&[1.0, 0.0, 0.0], 2), Error::InvalidArgument(_)));
        assert!(matches!(e(&[1.0, 0.0], 2), Error::InvalidArgument(_)));
        assert!(
            matches!(e(&[1.0, f64::NAN, 0.0, 1.0], 2), Error::InvalidArgument(m) if m.contains("1"))
        );
        assert!(matches!(e(&[0.0; 6], 2), Error::InvalidArgument(m) if m.contains("tangent")));
    }
}
