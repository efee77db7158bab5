//! Curvature at many parameters through the per-span Bezier tables of the curve and of its
//! first two derivatives ([`super::segments`]).
//!
//! One dispatch on dimension and degree per batch; per parameter one interval lookup, one set
//! of powers of the local coordinates shared by the point and derivative tables, and the
//! homogeneous curvature formula. The single-parameter [`NurbsCurve::curvature`] runs the same
//! kernel, so single and batch results agree bit for bit.

use super::segments::{BezierSegments, DerivativeSegments};
use crate::curve::NurbsCurve;

/// The curvature from the homogeneous derivatives `(A, w)`, `(A', w')`, `(A'', w'')`, or
/// `None` when an input or the result is not finite (the caller then takes the
/// basis-function path, which scales huge weights).
///
/// With X = w A' - w' A and Y = w A'' - w'' A, C' = X / w² and C' × C'' = X × Y / w⁴ (the term
/// of C'' along C' drops out of the cross product), so κ = w² |X × Y| / |X|³: no quotient-rule
/// C'' whose rounding the cross product would amplify near inflections. 0 where `X × Y`
/// vanishes to rounding (straight pieces, inflections) or the speed is 0.
#[inline(always)]
fn homogeneous_curvature<const S: usize>(rows: &[[f64; S]; 3], rational: bool) -> Option<f64> {
    // Polynomial curves store weight 1; its derivatives are 0 up to the rounding of the
    // table, and exactly 0 here.
    let (w, w1, w2) = if rational {
        (rows[0][S - 1], rows[1][S - 1], rows[2][S - 1])
    } else {
        (1.0, 0.0, 0.0)
    };
    // One sum carries any NaN or infinity of the inputs (a sum of finite values that
    // overflows only sends the parameter to the slower path, which is also correct).
    let mut all = w + w1 + w2;
    for ((a, a1), a2) in rows[0][..S - 1].iter().zip(&rows[1]).zip(&rows[2]) {
        all += (a + a1) + a2;
    }
    if !all.is_finite() {
        return None;
    }
    // X and Y in three coordinates (zero beyond the curve's dimension), on plain arrays:
    // the kernel stays free of shuffles into vector types.
    let (mut x, mut y) = ([0.0f64; 3], [0.0f64; 3]);
    for c in 0..S - 1 {
        x[c] = rows[1][c] * w - rows[0][c] * w1;
        y[c] = rows[2][c] * w - rows[0][c] * w2;
    }
    let cross = [
        x[1] * y[2] - y[1] * x[2],
        x[2] * y[0] - y[2] * x[0],
        x[0] * y[1] - y[0] * x[1],
    ];
    let sq = |v: [f64; 3]| v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    let (xx, cc) = (sq(x), sq(cross));
    let k = if xx == 0.0 || cc <= 1e-28 * xx * sq(y) {
        0.0
    } else {
        w * w * (cc / (xx * xx * xx)).sqrt()
    };
    k.is_finite().then_some(k)
}

impl NurbsCurve {
    /// Curvature at every parameter of `ts` (each in the domain; dimension at most 3) into
    /// `out`, through the tables. Returns how many leading parameters were done: fewer than
    /// `ts.len()` where the tables are absent or a value is not finite, and the caller
    /// continues from there on the basis-function path.
    pub(super) fn curvatures_fast(&self, ts: &[f64], out: &mut [f64]) -> usize {
        let (Some(seg), Some(dseg)) = (self.segments(), self.dsegments()) else {
            return 0;
        };
        macro_rules! by_degree {
            ($s:literal) => {
                match self.degree() {
                    1 => self.curvatures_kernel::<$s, 2>(seg, dseg, ts, out),
                    2 => self.curvatures_kernel::<$s, 3>(seg, dseg, ts, out),
                    3 => self.curvatures_kernel::<$s, 4>(seg, dseg, ts, out),
                    4 => self.curvatures_kernel::<$s, 5>(seg, dseg, ts, out),
                    _ => self.curvatures_kernel::<$s, 6>(seg, dseg, ts, out),
                }
            };
        }
        match self.dimension() {
            1 => by_degree!(2),
            2 => by_degree!(3),
            3 => by_degree!(4),
            _ => 0,
        }
    }

    #[inline(always)]
    fn curvatures_kernel<const S: usize, const P1: usize>(
        &self,
        seg: &BezierSegments,
        dseg: &DerivativeSegments,
        ts: &[f64],
        out: &mut [f64],
    ) -> usize {
        let rational = self.is_rational();
        for (i, (&t, o)) in ts.iter().zip(out.iter_mut()).enumerate() {
            debug_assert!(self.knots().contains(t));
            let j = self.knots().find_interval(t);
            let pw = seg.powers::<P1>(j, t);
            let mut rows = dseg.eval_at::<S, P1, 3>(j, &pw);
            rows[0] = seg.eval_at::<S, P1>(j, &pw);
            match homogeneous_curvature(&rows, rational) {
                Some(k) => *o = k,
                None => return i,
            }
        }
        ts.len().min(out.len())
    }
}
