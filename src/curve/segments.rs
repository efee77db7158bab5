//! Per-span Bezier form of a B-spline, used as a cached evaluator.
//!
//! Each non-empty span `[u_i, u_{i+1}]` is converted once to its `p + 1` Bezier control points
//! `b_k = blossom(u_i^{p-k}, u_{i+1}^k)` (homogeneous coordinates), after which a point costs
//! a span lookup, one local parameter, the Bernstein triangle and `(p + 1)(dim + 1)`
//! multiply-adds — no divisions but the final projection. This plays the role of Open
//! CASCADE's `BSplCLib_Cache`, but for every span at once, so the cost does not depend on the
//! order of the queries. Built for degrees up to [`SEGMENT_MAX_DEGREE`] (memory is `p + 1`
//! times the control points); higher degrees evaluate with de Boor directly.

use super::blossom::bezier_points;
use crate::basis::KnotVector;
use crate::error::Result;
use crate::limits::{checked_len, try_zeroed};

/// Highest degree for which the Bezier table is built.
pub const SEGMENT_MAX_DEGREE: usize = 5;

/// Pascal's triangle up to row [`SEGMENT_MAX_DEGREE`] as a constant, so that the unrolled
/// kernels see literal coefficients.
const BINOM: [[f64; SEGMENT_MAX_DEGREE + 1]; SEGMENT_MAX_DEGREE + 1] = [
    [1., 0., 0., 0., 0., 0.],
    [1., 1., 0., 0., 0., 0.],
    [1., 2., 1., 0., 0., 0.],
    [1., 3., 3., 1., 0., 0.],
    [1., 4., 6., 4., 1., 0.],
    [1., 5., 10., 10., 5., 1.],
];

/// Bezier control points of every non-empty span.
#[derive(Debug, Clone, PartialEq)]
pub struct BezierSegments {
    /// Per segment (one per interval of [`KnotVector::breakpoints`]):
    /// `[u_i, u_{i+1}, 1 / (u_{i+1} - u_i), b_0 … b_p]`, each `b_k` of `stride` values.
    blocks: Vec<f64>,
    block: usize,
}

impl BezierSegments {
    /// Converts every non-empty span of a curve with homogeneous `points` (stride `stride`).
    pub fn build(knots: &KnotVector, points: &[f64], stride: usize) -> Result<Self> {
        let p = knots.degree();
        let u = knots.as_slice();
        let block = 3 + (p + 1) * stride;
        let segments = knots.breakpoints().len() - 1;
        let mut blocks = try_zeroed(checked_len(segments, block, "Bezier segments")?)?;
        for seg in 0..segments {
            let i = knots.interval_span(seg);
            let b = &mut blocks[seg * block..(seg + 1) * block];
            b[0] = u[i];
            b[1] = u[i + 1];
            b[2] = 1.0 / (u[i + 1] - u[i]);
            bezier_points(u, points, stride, i, p, &mut b[3..]);
            // Stored pre-multiplied by binomial(p, k), so evaluation needs only the
            // monomials s^k (1 - s)^(p - k).
            for k in 0..=p {
                let binom = BINOM[p][k];
                for x in b[3 + k * stride..3 + (k + 1) * stride].iter_mut() {
                    *x *= binom;
                }
            }
        }
        Ok(BezierSegments { blocks, block })
    }

    /// Whether every stored value is finite (the binomial scaling can overflow homogeneous
    /// values within a factor 10 of the double range; such curves evaluate by de Boor).
    pub fn is_finite(&self) -> bool {
        self.blocks.iter().all(|v| v.is_finite())
    }

    /// The homogeneous point at `t` in interval `seg` (`P1 = p + 1`, `S` = stride):
    /// `Σ_k binomial(p, k) b_k s^k (1 - s)^(p - k)` at `s = (t - u_i) / (u_{i+1} - u_i)`, with
    /// `1 - s` computed as `(u_{i+1} - t) / (u_{i+1} - u_i)`. Every term is a product of
    /// non-negative factors, so the Bernstein weights carry only a few ulps of relative error.
    #[inline(always)]
    pub fn eval<const S: usize, const P1: usize>(&self, seg: usize, t: f64) -> [f64; S] {
        self.eval_at::<S, P1>(seg, &self.powers::<P1>(seg, t))
    }

    /// The local coordinates of `t` in interval `seg` and their powers, shared by this table
    /// and a [`DerivativeSegments`] of the same curve (both store the same span ends).
    #[inline(always)]
    pub fn powers<const P1: usize>(&self, seg: usize, t: f64) -> Powers<P1> {
        self.powers_lanes::<P1, 1>(seg, &[t])
    }

    /// [`BezierSegments::eval`] from the powers of the local coordinates.
    #[inline(always)]
    pub fn eval_at<const S: usize, const P1: usize>(
        &self,
        seg: usize,
        pw: &Powers<P1>,
    ) -> [f64; S] {
        self.eval_lanes::<S, P1, 1>(seg, pw).map(|[x]| x)
    }

    /// The ends `u_i < u_{i+1}` of interval `seg`.
    #[inline(always)]
    pub fn ends(&self, seg: usize) -> (f64, f64) {
        let b = &self.blocks[seg * self.block..];
        (b[0], b[1])
    }

    /// [`BezierSegments::powers`] for `L` parameters of interval `seg` at once.
    #[inline(always)]
    pub fn powers_lanes<const P1: usize, const L: usize>(
        &self,
        seg: usize,
        ts: &[f64; L],
    ) -> Powers<P1, L> {
        let b = &self.blocks[seg * self.block..seg * self.block + 3];
        Powers::lanes(ts, b[0], b[1], b[2])
    }

    /// [`BezierSegments::eval_at`] for `L` parameters of one interval: coordinate `c` of
    /// parameter `l` is `[c][l]`. Each lane runs the operations of the single evaluation in
    /// the same order, so it gives the same bits; the lanes are independent, for the
    /// compiler to vectorise.
    #[inline(always)]
    pub fn eval_lanes<const S: usize, const P1: usize, const L: usize>(
        &self,
        seg: usize,
        pw: &Powers<P1, L>,
    ) -> [[f64; L]; S] {
        let b = &self.blocks[seg * self.block + 3..][..P1 * S];
        let mut acc = [[0.0f64; L]; S];
        // B_k(s) / binomial(p, k) = s^k (1 - s)^(p - k). Zipped rather than indexed, so the
        // kernel carries no bounds checks.
        for ((h, sk), s1k) in b.chunks_exact(S).zip(&pw.s).zip(pw.s1.iter().rev()) {
            let mut bk = [0.0f64; L];
            for ((w, a), b) in bk.iter_mut().zip(sk).zip(s1k) {
                *w = a * b;
            }
            for (a, x) in acc.iter_mut().zip(h) {
                for (al, w) in a.iter_mut().zip(&bk) {
                    *al += w * x;
                }
            }
        }
        acc
    }
}

/// Powers `s^k` and `(1 - s)^k`, `k < P1`, of the local coordinates of `L` parameters of one
/// span (`[k][l]` for parameter `l`).
pub struct Powers<const P1: usize, const L: usize = 1> {
    s: [[f64; L]; P1],
    s1: [[f64; L]; P1],
}

impl<const P1: usize> Powers<P1> {
    /// From the local coordinates `x = s` and `x1 = 1 - s`, each computed by the caller with
    /// its own relative precision.
    #[inline(always)]
    pub fn local(x: f64, x1: f64) -> Self {
        Self::local_lanes([x], [x1])
    }
}

impl<const P1: usize, const L: usize> Powers<P1, L> {
    /// From `L` parameters, the span ends `u0 < u1` and `inv = 1 / (u1 - u0)`. Both local
    /// coordinates come from their own knot difference: `1 - s` would lose the relative
    /// precision of the small one near a span end, which large weight ratios then amplify (up
    /// to 1e-10 of the curve size with weights 1e-3..1e3).
    #[inline(always)]
    fn lanes(ts: &[f64; L], u0: f64, u1: f64, inv: f64) -> Self {
        Self::local_lanes(ts.map(|t| (t - u0) * inv), ts.map(|t| (u1 - t) * inv))
    }

    /// [`Powers::local`] for `L` parameters.
    #[inline(always)]
    fn local_lanes(x: [f64; L], x1: [f64; L]) -> Self {
        let mut s = [[1.0f64; L]; P1];
        let mut s1 = [[1.0f64; L]; P1];
        for k in 1..P1 {
            for l in 0..L {
                s[k][l] = s[k - 1][l] * x[l];
                s1[k][l] = s1[k - 1][l] * x1[l];
            }
        }
        Powers { s, s1 }
    }
}

/// Bezier form of the first two derivatives (hodographs) of every non-empty span, for
/// derivative queries (curvature, speed). Built from differences of the original control
/// points, `Q_j = p (P_j - P_{j-1}) / (u_{j+p} - u_j)` and likewise `R_j` from the `Q_j`
/// (The NURBS Book eq. 3.8), then converted per span like [`BezierSegments`]. Differencing the
/// control points first keeps the rounding of the derivatives proportional to the spread of
/// the points, which matters where `C' × C''` nearly vanishes (inflections); differencing
/// blossomed Bezier points instead costs a factor of a few there.
#[derive(Debug, Clone, PartialEq)]
pub struct DerivativeSegments {
    /// Per segment: `[u_i, u_{i+1}, 1 / (u_{i+1} - u_i), q_0 … q_{p-1}, r_0 … r_{p-2}]`
    /// (plain Bezier points of `C'` and `C''`, each of `stride` values).
    blocks: Vec<f64>,
    block: usize,
}

impl DerivativeSegments {
    /// Converts every non-empty span of a curve of degree `1..=SEGMENT_MAX_DEGREE` with
    /// homogeneous `points` (stride `stride`).
    pub fn build(knots: &KnotVector, points: &[f64], stride: usize) -> Result<Self> {
        let p = knots.degree();
        debug_assert!((1..=SEGMENT_MAX_DEGREE).contains(&p));
        let u = knots.as_slice();
        let s = stride;
        let block = 3 + (2 * p - 1) * s;
        let segments = knots.breakpoints().len() - 1;
        let mut blocks = try_zeroed(checked_len(segments, block, "derivative segments")?)?;
        // Local hodograph control points of one span: Q_j (p of them), R_j (p - 1).
        let mut q = [0.0f64; SEGMENT_MAX_DEGREE * 5];
        let mut r = [0.0f64; SEGMENT_MAX_DEGREE * 5];
        for seg in 0..segments {
            let i = knots.interval_span(seg);
            let b = &mut blocks[seg * block..(seg + 1) * block];
            b[0] = u[i];
            b[1] = u[i + 1];
            b[2] = 1.0 / (u[i + 1] - u[i]);
            // Q_j for j = i-p+1..=i at local index j - (i-p+1). A vanishing knot difference
            // belongs to a basis function that is 0 on the span, so its Q_j is never used.
            let j0 = i + 1 - p;
            for l in 0..p {
                let j = j0 + l;
                let den = u[j + p] - u[j];
                let f = if den > 0.0 { p as f64 / den } else { 0.0 };
                for c in 0..s {
                    q[l * s + c] = f * (points[j * s + c] - points[(j - 1) * s + c]);
                }
            }
            // Degree p - 1 on the knots shifted so that local index 0 is Q_{j0}.
            let (qb, rb) = b[3..].split_at_mut(p * s);
            bezier_points(&u[j0..], &q[..p * s], s, p - 1, p - 1, qb);
            if p >= 2 {
                let k0 = j0 + 1;
                for l in 0..p - 1 {
                    let j = k0 + l;
                    let den = u[j + p - 1] - u[j];
                    let f = if den > 0.0 { (p - 1) as f64 / den } else { 0.0 };
                    for c in 0..s {
                        r[l * s + c] = f * (q[(l + 1) * s + c] - q[l * s + c]);
                    }
                }
                bezier_points(&u[k0..], &r[..(p - 1) * s], s, p - 2, p - 2, rb);
            }
        }
        Ok(DerivativeSegments { blocks, block })
    }

    /// Whether every stored value is finite.
    pub fn is_finite(&self) -> bool {
        self.blocks.iter().all(|v| v.is_finite())
    }

    /// The homogeneous first and (for `D` = 3) second derivative in interval `seg` (`P1 =
    /// p + 1`, `S` = stride) from the powers of the local coordinates (those
    /// [`BezierSegments::powers`] gives for the curve's point table), as rows `1..D` of the
    /// result (row 0 is left zero for the caller to fill from the point table).
    #[inline(always)]
    pub fn eval_at<const S: usize, const P1: usize, const D: usize>(
        &self,
        seg: usize,
        pw: &Powers<P1>,
    ) -> [[f64; S]; D] {
        self.eval_lanes::<S, P1, D, 1>(seg, pw)
            .map(|r| r.map(|[x]| x))
    }

    /// [`DerivativeSegments::eval_at`] for `L` parameters of one interval (`[d][c][l]`),
    /// lane by lane the same operations as the single evaluation.
    #[inline(always)]
    pub fn eval_lanes<const S: usize, const P1: usize, const D: usize, const L: usize>(
        &self,
        seg: usize,
        pw: &Powers<P1, L>,
    ) -> [[[f64; L]; S]; D] {
        let p = P1 - 1;
        let b = &self.blocks[seg * self.block + 3..][..(2 * p - 1) * S];
        let (q, r) = b.split_at(p * S);
        let mut out = [[[0.0f64; L]; S]; D];
        // The weight of q_k is binomial(p - 1, k) s^k (1 - s)^(p - 1 - k), that of r_k
        // likewise for p - 2.
        let hodograph = |row: &mut [[f64; L]; S], pts: &[f64], q: usize| {
            for (((h, sk), s1k), c) in pts
                .chunks_exact(S)
                .zip(&pw.s)
                .zip(pw.s1[..=q].iter().rev())
                .zip(&BINOM[q])
            {
                let mut w = [0.0f64; L];
                for ((w, a), b) in w.iter_mut().zip(sk).zip(s1k) {
                    *w = c * a * b;
                }
                for (o, x) in row.iter_mut().zip(h) {
                    for (ol, w) in o.iter_mut().zip(&w) {
                        *ol += w * x;
                    }
                }
            }
        };
        if D >= 2 {
            hodograph(&mut out[1], q, p - 1);
        }
        if D >= 3 && p >= 2 {
            hodograph(&mut out[2], r, p - 2);
        }
        out
    }
}

/// The homogeneous point and first `D - 1` derivatives (`[d][c][l]`) at `L` parameters of
/// interval `seg`, from the point and derivative tables of one curve and the parameters'
/// shared powers.
#[inline(always)]
pub fn homogeneous_rows<const S: usize, const P1: usize, const D: usize, const L: usize>(
    seg: &BezierSegments,
    dseg: &DerivativeSegments,
    j: usize,
    pw: &Powers<P1, L>,
) -> [[[f64; L]; S]; D] {
    let mut rows = dseg.eval_lanes::<S, P1, D, L>(j, pw);
    rows[0] = seg.eval_lanes::<S, P1, L>(j, pw);
    rows
}
