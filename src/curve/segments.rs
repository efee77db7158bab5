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
    /// Whether the sums are taken as differences from an end point (polynomial curves; see
    /// [`BezierSegments::eval_lanes`]); otherwise the points are stored multiplied by
    /// `binomial(p, k)`.
    differences: bool,
}

impl BezierSegments {
    /// Converts every non-empty span of a curve with homogeneous `points` (stride `stride`;
    /// `rational`: the last coordinate is a weight that varies).
    pub fn build(
        knots: &KnotVector,
        points: &[f64],
        stride: usize,
        rational: bool,
    ) -> Result<Self> {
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
            if rational {
                // Pre-multiplied by binomial(p, k) for the plain sum of eval_lanes_rational.
                for k in 0..=p {
                    let binom = BINOM[p][k];
                    for x in b[3 + k * stride..3 + (k + 1) * stride].iter_mut() {
                        *x *= binom;
                    }
                }
            }
        }
        Ok(BezierSegments {
            blocks,
            block,
            differences: !rational,
        })
    }

    /// Whether every stored value is finite (blossoms of homogeneous values near the double
    /// range can overflow; such curves evaluate by de Boor).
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
        if self.differences {
            self.eval_lanes_polynomial(seg, pw)
        } else {
            self.eval_lanes_rational(seg, pw)
        }
    }

    /// [`BezierSegments::eval_lanes`] of a rational curve's table: the plain sum of the
    /// points stored pre-multiplied by `binomial(p, k)`. With positive weights its weight
    /// coordinate is a sum of positive terms, accurate relative to itself however the weights
    /// vary, which differences from a heavier end point would not be. For callers that know
    /// the curve is rational, so that their kernels carry no branch on the table's form.
    #[inline(always)]
    pub fn eval_lanes_rational<const S: usize, const P1: usize, const L: usize>(
        &self,
        seg: usize,
        pw: &Powers<P1, L>,
    ) -> [[f64; L]; S] {
        debug_assert!(!self.differences);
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

    /// [`BezierSegments::eval_lanes`] of a polynomial curve's table (plain Bezier points):
    /// the sum as differences from the nearer end point, `C = o + Σ_k B_k (b_k - o)` since
    /// the `B_k` sum to 1. The roundings of the weights and of the sum are then relative to
    /// the spread of the span's Bezier points rather than to their size, and at either end of
    /// the span the result is that end point exactly (an interpolant's residual halves).
    #[inline(always)]
    fn eval_lanes_polynomial<const S: usize, const P1: usize, const L: usize>(
        &self,
        seg: usize,
        pw: &Powers<P1, L>,
    ) -> [[f64; L]; S] {
        let p = P1 - 1;
        let b = &self.blocks[seg * self.block + 3..][..P1 * S];
        let (first, last) = (&b[..S], &b[p * S..]);
        let mut origin = [[0.0f64; L]; S];
        for (c, o) in origin.iter_mut().enumerate() {
            for (l, ol) in o.iter_mut().enumerate() {
                *ol = if P1 > 1 && pw.s[1][l] > pw.s1[1][l] {
                    last[c]
                } else {
                    first[c]
                };
            }
        }
        let mut acc = [[0.0f64; L]; S];
        for (((h, sk), s1k), binom) in b
            .chunks_exact(S)
            .zip(&pw.s)
            .zip(pw.s1.iter().rev())
            .zip(&BINOM[p])
        {
            let mut bk = [0.0f64; L];
            for ((w, a), b) in bk.iter_mut().zip(sk).zip(s1k) {
                *w = binom * a * b;
            }
            for ((a, x), o) in acc.iter_mut().zip(h).zip(&origin) {
                for ((al, w), ol) in a.iter_mut().zip(&bk).zip(o) {
                    *al += w * (x - ol);
                }
            }
        }
        // The end point is added last, so that the sum rounds only once at its size.
        for (a, o) in acc.iter_mut().zip(&origin) {
            for (al, ol) in a.iter_mut().zip(o) {
                *al += ol;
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

#[cfg(test)]
mod tests {
    use crate::curve::NurbsCurve;
    use crate::math::test_dd::de_boor;
    use crate::math::test_rng::Rng;

    /// The polynomial table sums differences from an end point of the span, so a curve far
    /// from the origin (offset 1e4, spread of a few units) evaluates to within one ulp of its
    /// exact value in every coordinate: the difference sum's rounding is relative to the
    /// spread, and only the final addition of the end point rounds at the coordinates' size.
    /// A plain Bernstein sum rounds its weights relative to 1 and multiplies by the size,
    /// which leaves a few ulps here. Every table shape (degrees 1-5, dimensions 1-3), random
    /// knots with multiplicities, parameters at knots included.
    #[test]
    fn polynomial_points_far_from_the_origin_are_within_an_ulp() {
        let mut rng = Rng(0x5EED_0FC0_FFEE);
        for case in 0..150 {
            let p = 1 + case % 5;
            let d = 1 + (case / 5) % 3;
            let n = p + 1 + rng.below(12);
            let mut u = vec![0.0; p + 1];
            let mut x = 0.0;
            while u.len() < n {
                // Occasionally a repeated knot (up to multiplicity p).
                if rng.f() > 0.2 || u[u.len() - 1] == 0.0 {
                    x += 0.1 + rng.f();
                }
                let m = u.iter().rev().take_while(|&&k| k == x).count();
                if m < p {
                    u.push(x);
                }
            }
            x += 0.1 + rng.f();
            u.extend(std::iter::repeat_n(x, p + 1));
            let offset: Vec<f64> = (0..d).map(|e| [1e4, -3e4, 7e3][e]).collect();
            let ctrl: Vec<f64> = (0..n * d)
                .map(|i| offset[i % d] + 5.0 * (rng.f() - 0.5))
                .collect();
            let curve = NurbsCurve::try_new(d, p, &u, &ctrl, None).unwrap();
            let kv = curve.knots();
            let ts: Vec<f64> = (0..40)
                .map(|k| match k % 8 {
                    0 => u[p + rng.below(n - p)],
                    _ => x * rng.f(),
                })
                .collect();
            for &t in &ts {
                let got = curve.evaluate(t).unwrap();
                let exact = de_boor(&u, p, kv.find_span(t), &ctrl, d, t);
                for e in 0..d {
                    let ulp = exact[e].0.abs() * f64::EPSILON;
                    let err = (exact[e].sub(got[e].into())).0.abs() / ulp;
                    assert!(err <= 1.0, "case {case} (p {p}, d {d}) t {t}: {err} ulps");
                }
            }
        }
    }
}
