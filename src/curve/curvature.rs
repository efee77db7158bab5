//! Curvature at many parameters through the per-span Bezier tables of the curve and of its
//! first two derivatives ([`super::segments`]).
//!
//! One dispatch on dimension and degree per batch; per parameter (or per run of [`LANES`]
//! parameters in one knot interval, evaluated together) one interval lookup, one set of powers
//! of the local coordinates shared by the point and derivative tables, and the homogeneous
//! curvature formula. The single-parameter [`NurbsCurve::curvature`] runs the same kernel with
//! one lane, so single and batch results agree bit for bit.

use super::segments::{BezierSegments, DerivativeSegments};
use crate::curve::NurbsCurve;

/// Parameters evaluated together where consecutive ones lie in one knot interval (sorted
/// queries): the table rows are then shared and the lanes independent, so the compiler
/// vectorises across parameters.
const LANES: usize = 4;

/// The curvature from the homogeneous derivatives `(A, w)`, `(A', w')`, `(A'', w'')` of `L`
/// parameters (`rows[d][c][l]`), or `None` when an input or a result is not finite (the
/// caller then takes the basis-function path, which scales huge weights).
///
/// With X = w A' - w' A and Y = w A'' - w'' A, C' = X / w² and C' × C'' = X × Y / w⁴ (the term
/// of C'' along C' drops out of the cross product), so κ = w² |X × Y| / |X|³: no quotient-rule
/// C'' whose rounding the cross product would amplify near inflections. 0 where `X × Y`
/// vanishes to rounding (straight pieces, inflections) or the speed is 0.
// Indexed loops over coordinates and lanes keep the structure of arrays plain for the
// vectoriser.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn homogeneous_curvature<const S: usize, const L: usize>(
    rows: &[[[f64; L]; S]; 3],
    rational: bool,
) -> Option<[f64; L]> {
    // Polynomial curves store weight 1; its derivatives are 0 up to the rounding of the
    // table, and exactly 0 here.
    let (w, w1, w2) = if rational {
        (rows[0][S - 1], rows[1][S - 1], rows[2][S - 1])
    } else {
        ([1.0; L], [0.0; L], [0.0; L])
    };
    // Lane by lane the operations of one parameter, each step a loop over the lanes (a
    // structure of arrays), which the compiler turns into packed arithmetic. One sum carries
    // any NaN or infinity of the inputs (a sum of finite values that overflows only sends the
    // parameter to the slower path, which is also correct).
    let mut all = [0.0f64; L];
    for l in 0..L {
        all[l] = w[l] + w1[l] + w2[l];
    }
    for c in 0..S - 1 {
        for l in 0..L {
            all[l] += (rows[0][c][l] + rows[1][c][l]) + rows[2][c][l];
        }
    }
    // X and Y in three coordinates (zero beyond the curve's dimension).
    let (mut x, mut y) = ([[0.0f64; L]; 3], [[0.0f64; L]; 3]);
    for c in 0..S - 1 {
        for l in 0..L {
            x[c][l] = rows[1][c][l] * w[l] - rows[0][c][l] * w1[l];
            y[c][l] = rows[2][c][l] * w[l] - rows[0][c][l] * w2[l];
        }
    }
    let mut cross = [[0.0f64; L]; 3];
    for l in 0..L {
        cross[0][l] = x[1][l] * y[2][l] - y[1][l] * x[2][l];
        cross[1][l] = x[2][l] * y[0][l] - y[2][l] * x[0][l];
        cross[2][l] = x[0][l] * y[1][l] - y[0][l] * x[1][l];
    }
    let sq = |v: &[[f64; L]; 3]| {
        let mut r = [0.0f64; L];
        for l in 0..L {
            r[l] = v[0][l] * v[0][l] + v[1][l] * v[1][l] + v[2][l] * v[2][l];
        }
        r
    };
    let (xx, yy, cc) = (sq(&x), sq(&y), sq(&cross));
    // Both branches computed and one selected, so the lanes stay branch-free.
    let mut k = [0.0f64; L];
    let mut finite = true;
    for l in 0..L {
        let curved = w[l] * w[l] * (cc[l] / (xx[l] * xx[l] * xx[l])).sqrt();
        let flat = (xx[l] == 0.0) | (cc[l] <= 1e-28 * xx[l] * yy[l]);
        k[l] = if flat { 0.0 } else { curved };
        finite &= all[l].is_finite() & k[l].is_finite();
    }
    finite.then_some(k)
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

    /// Runs of [`LANES`] parameters in one interval go through the lane kernel, the others
    /// (and a run with a non-finite value, to find it) one at a time through the same kernel
    /// with one lane: the results do not depend on how the parameters are grouped.
    #[inline(always)]
    fn curvatures_kernel<const S: usize, const P1: usize>(
        &self,
        seg: &BezierSegments,
        dseg: &DerivativeSegments,
        ts: &[f64],
        out: &mut [f64],
    ) -> usize {
        let rational = self.is_rational();
        let last = self.knots().breakpoints().len() - 2;
        let n = ts.len().min(out.len());
        let mut i = 0;
        while i < n {
            let t = ts[i];
            debug_assert!(self.knots().contains(t));
            let j = self.knots().find_interval(t);
            if let (Some(run), Some(o)) = (ts.get(i..i + LANES), out.get_mut(i..i + LANES)) {
                // The interval test matches `find_interval`: the last interval takes its end.
                let (lo, hi) = seg.ends(j);
                let hi = if j == last { f64::INFINITY } else { hi };
                let inside = run.iter().fold(true, |a, &t| a & (lo <= t) & (t < hi));
                let run: &[f64; LANES] = run.try_into().expect("a run of LANES parameters");
                if let Some(k) = inside
                    .then(|| curvature_lanes::<S, P1, LANES>(seg, dseg, j, run, rational))
                    .flatten()
                {
                    o.copy_from_slice(&k);
                    i += LANES;
                    continue;
                }
            }
            match curvature_lanes::<S, P1, 1>(seg, dseg, j, &[t], rational) {
                Some([k]) => out[i] = k,
                None => return i,
            }
            i += 1;
        }
        n
    }
}

/// Curvature at `L` parameters of interval `j`: one set of powers of the local coordinates
/// shared by the point and derivative tables.
#[inline(always)]
fn curvature_lanes<const S: usize, const P1: usize, const L: usize>(
    seg: &BezierSegments,
    dseg: &DerivativeSegments,
    j: usize,
    ts: &[f64; L],
    rational: bool,
) -> Option<[f64; L]> {
    let pw = seg.powers_lanes::<P1, L>(j, ts);
    // A polynomial curve's curvature needs only C' and C'' (its weight derivatives are 0, so
    // the point row enters X and Y multiplied by 0): the point table is skipped.
    let mut rows = dseg.eval_lanes::<S, P1, 3, L>(j, &pw);
    if rational {
        rows[0] = seg.eval_lanes_rational::<S, P1, L>(j, &pw);
    }
    homogeneous_curvature(&rows, rational)
}
