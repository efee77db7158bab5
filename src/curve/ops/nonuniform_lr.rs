//! Midpoint refinement of a B-spline / NURBS curve of any degree and any knots by doubling the
//! control points and `d` rounds of two-point averaging with knot-dependent weights, in the
//! manner of Schaefer & Goldman, "Non-uniform subdivision for B-splines of arbitrary degree"
//! (CAGD 26, 2009): the Lane–Riesenfeld structure, justified by blossoming instead of by
//! convolution.
//!
//! **Derivation.** Write `b` for the blossom of the curve, `t` for its knots and `s` for the
//! refined knots (`t` with the midpoint of every non-empty interval of the domain
//! `[t_d, t_n]` inserted; positions in `s` are 0-based). The old control points are
//! `P_j = b(t_{j+1}, …, t_{j+d})`, the new ones `Q_k = b(s_{k+1}, …, s_{k+d})`. Every
//! intermediate point of round `r` (`0 <= r <= d`) at index `p` is the blossom value
//!
//! `R^r_p = b( s_{p-d+r}, …, s_{p-d+2r-1},  the first d - r old knots after position p-d+2r-1 )`,
//!
//! so `R^0_p` is an old control point (each one appears about twice: the doubling) and
//! `R^d_p = Q_{p-1}`. Consecutive points `R^{r-1}_p`, `R^{r-1}_{p+1}` share `d - 1`
//! arguments; by multi-affinity `R^r_p` is their affine combination that swaps the differing
//! argument. With `a = p - d + r - 1` two cases occur:
//! - `s_{a+r-1}` is an old knot and `s_{a+r}` a midpoint `u`: the arguments `x = s_a` of the
//!   first and `y` (the `(d - r + 1)`-th old knot after position `a + r - 1`) of the second
//!   are replaced by `u`, so `R^r_p = ((y - u) R^{r-1}_p + (u - x) R^{r-1}_{p+1}) / (y - x)`,
//!   a convex combination since `x <= u <= y`;
//! - otherwise `R^r_p = R^{r-1}_{p+1}` (the blossom arguments already agree).
//!
//! The weights are ratios of knot differences, so the step is exact refinement (the same
//! control points as inserting every midpoint with The NURBS Book A5.4), about `d n` convex
//! combinations per level. Rational curves are refined in homogeneous form. On uniform knots
//! this is Lane–Riesenfeld subdivision in the interior of the polygon; its intermediate rounds
//! differ from Lane–Riesenfeld's plain averages (for `d >= 3` those are blossom values at
//! points that are neither knots nor midpoints, so no knot-argument scheme can reproduce them).

use crate::basis::KnotVector;
use crate::curve::subdivision::MAX_SUBDIVISION_LEVELS;
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};
use crate::limits::{checked_len, try_zeroed, MAX_CONTROL_POINTS};

/// Whether domain interval `j` (`d <= j < n`) of `t` is non-empty and gets a midpoint.
fn refined(t: &[f64], j: usize) -> bool {
    t[j] < t[j + 1]
}

/// One level: knots `t` of degree `d`, homogeneous points `pw` with stride `st`.
fn step(d: usize, t: &[f64], pw: &[f64], st: usize) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = pw.len() / st;
    let mut s = Vec::with_capacity(2 * t.len());
    let mut old = Vec::with_capacity(2 * t.len());
    for j in 0..t.len() {
        s.push(t[j]);
        old.push(true);
        if (d..n).contains(&j) && refined(t, j) {
            s.push(0.5 * (t[j] + t[j + 1]));
            old.push(false);
        }
    }
    // count[q] = number of old knots at positions <= q; virtual positions q < 0 before the
    // vector count as old knots with indices q (only their labels are ever used).
    let mut count = Vec::with_capacity(s.len());
    let mut c = 0isize;
    for &o in &old {
        c += o as isize;
        count.push(c);
    }
    let count_at = |q: isize| if q < 0 { q + 1 } else { count[q as usize] };
    let big_n = s.len() - d - 1;
    // R^0_p for p = 1..=N+d (stored at p - 1): P_j with t_{j+1} the first old knot at a
    // position >= p - d. Indices before the first control point only occur in positions
    // whose weight is zero (they feed copies towards smaller p only); P_0 stands in.
    let len = big_n + d;
    let mut r = try_zeroed(checked_len(len, st, "refined control points")?)?;
    for p in 1..=len {
        let j = count_at(p as isize - d as isize - 1) - 1;
        let j = j.max(0) as usize;
        r[(p - 1) * st..p * st].copy_from_slice(&pw[j * st..(j + 1) * st]);
    }
    for round in 1..=d {
        let rho = round as isize - 1;
        for p in 1..=len - round {
            let a = p as isize - d as isize + rho;
            let (p1, p2) = (a + rho, a + rho + 1);
            let blend = p1 >= 0 && (p2 as usize) < s.len() && old[p1 as usize] && !old[p2 as usize];
            let (lo, hi) = ((p - 1) * st, p * st);
            if blend {
                debug_assert!(a >= 0, "a weighted point left of the knot vector");
                let x = s[a as usize];
                let u = s[p2 as usize];
                let y = t[(count_at(p1) + d as isize - rho - 1) as usize];
                if y > x {
                    let w = (y - u) / (y - x);
                    for c in 0..st {
                        r[lo + c] = w * r[lo + c] + (1.0 - w) * r[hi + c];
                    }
                    continue;
                }
            }
            r.copy_within(hi..hi + st, lo);
        }
    }
    r.truncate(big_n * st);
    Ok((s, r))
}

impl NurbsCurve {
    /// The same curve with the midpoint of every non-empty knot interval of the domain
    /// inserted, `levels` times over (each level halves every interval), by doubling and `d`
    /// rounds of knot-weighted averaging (Schaefer & Goldman 2009; see the module
    /// documentation of `curve::ops::nonuniform_lr`). Equal to [`NurbsCurve::refine`] with
    /// those midpoints, for any degree, any knots (multiplicities, unclamped ends) and
    /// rational curves. `levels == 0` gives a copy.
    ///
    /// Errors: more than [`MAX_SUBDIVISION_LEVELS`] levels ([`Error::TooManyLevels`]); more
    /// than the control-point limit in the result ([`Error::SizeOverflow`]), checked before
    /// anything is computed.
    pub fn refine_midpoints(&self, levels: usize) -> Result<NurbsCurve> {
        if levels > MAX_SUBDIVISION_LEVELS {
            return Err(Error::TooManyLevels {
                levels,
                max: MAX_SUBDIVISION_LEVELS,
            });
        }
        let d = self.degree();
        let n = self.control_point_count();
        let t = self.knots().as_slice();
        let intervals = (d..n).filter(|&j| refined(t, j)).count();
        // After L levels: n + (2^L - 1) * intervals control points.
        let grown = ((1usize << levels) - 1)
            .checked_mul(intervals)
            .and_then(|x| x.checked_add(n));
        if grown.is_none_or(|g| g > MAX_CONTROL_POINTS) {
            return Err(Error::SizeOverflow {
                what: "refined control points",
            });
        }
        let st = self.dimension() + 1;
        let mut knots = t.to_vec();
        let mut pts = self.homogeneous_points().to_vec();
        for _ in 0..levels {
            (knots, pts) = step(d, &knots, &pts, st)?;
        }
        let kv = KnotVector::try_new(d, knots)?;
        NurbsCurve::from_parts(self.dimension(), kv, pts, self.is_rational())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A clamped quadratic with two domain intervals: the same knots and points as inserting
    /// 0.5 and 1.5 with `refine` (the independent A5.4 implementation).
    #[test]
    fn matches_refine_on_a_small_case() {
        let c = NurbsCurve::try_bspline(1, 2, &[0., 0., 0., 1., 2., 2., 2.], &[0., 3., -1., 2.])
            .unwrap();
        let a = c.refine_midpoints(1).unwrap();
        let b = c.refine(&[0.5, 1.5]).unwrap();
        assert_eq!(a.knots().as_slice(), b.knots().as_slice());
        for (x, y) in a.control_points().iter().zip(b.control_points()) {
            assert!((x - y).abs() <= 1e-15);
        }
    }

    #[test]
    fn limits() {
        let c = NurbsCurve::try_bspline(1, 1, &[0., 0., 1., 1.], &[0., 1.]).unwrap();
        assert!(matches!(
            c.refine_midpoints(31),
            Err(Error::TooManyLevels {
                levels: 31,
                max: 30
            })
        ));
        // 2 + (2^30 - 1) control points exceed the 2^28 limit.
        assert!(matches!(
            c.refine_midpoints(30),
            Err(Error::SizeOverflow { .. })
        ));
        assert_eq!(c.refine_midpoints(0).unwrap(), c);
    }
}
