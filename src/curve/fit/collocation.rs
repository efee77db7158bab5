//! The collocation solve of global interpolation (The NURBS Book A9.1, eq. 9.5) in three
//! sweeps over the rows, storing `p + 1` basis values and `p` entries of `U` per row.
//!
//! Row `k` of the collocation matrix `A_kj = N_{j,p}(t_k)` is nonzero only in columns
//! `f_k ..= f_k + p` (`f_k` = span − p), and the Schoenberg–Whitney conditions put the
//! diagonal among them, so the matrix has `p` sub- and super-diagonals. Gaussian elimination
//! without pivoting (stable for this totally positive matrix, de Boor & Pinkus 1977) keeps the
//! band. It runs row by row (Doolittle order) in the `L D Ũ` form, with the forward
//! substitution of the right-hand side fused in: the multipliers of `L` are used at once and
//! never stored, and one reciprocal per row is the only division of the solve. The result is
//! that of [`crate::math::banded::BandedLu`] (the same eliminations in the same order) to
//! rounding.
//!
//! The unknowns are the differences `D_j = P_j − Q_j` from the data points, with a
//! right-hand side of differences of nearby points ([`difference_rhs`]), so that the solve's
//! roundings scale with the points' local spread rather than their size.
//!
//! The sweeps: (1) spans (no search: the conditions leave `p + 1` candidates) and the basis
//! rows (A2.2 with reciprocal knot differences), kept for the residual; (2) elimination and
//! forward substitution, written straight into the homogeneous points of the result;
//! (3) back substitution, the residual `A P − Q` of each row once its control points are known
//! (the check that the interpolant passes through the points), and `P_j = Q_j + D_j`.

/// Why the collocation system was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Failure {
    /// Some parameter `t_k` lies outside the support of the diagonal basis function `N_{k,p}`
    /// (the Schoenberg–Whitney conditions fail): the row leaves the band.
    OutsideBand,
    /// A zero or non-finite pivot.
    Singular,
}

/// The solved system: homogeneous control points (stride `D + 1`, weights 1) and the largest
/// coordinate miss `|(A P)_k − Q_k|` over the points.
pub(super) struct Solution {
    pub hpoints: Vec<f64>,
    pub miss: f64,
}

/// Solves `Σ_j N_{j,p}(t_k) P_j = Q_k` for the `n = t.len()` control points of `knots`
/// (clamped, `n + p + 1` values) and the points `Q` (`n * D` coordinates).
///
/// `ORDER` is `p + 1` when the degree is fixed at compile time (the loops then unroll and the
/// scratch rows live in registers), or 0 for the degree `p` given at run time; both run the
/// same code. `CAP >= 2 p + 1` sizes the scratch rows (zeroing them costs as much as using
/// them when the degree is small).
pub(super) fn solve<const ORDER: usize, const CAP: usize, const D: usize>(
    knots: &[f64],
    p: usize,
    t: &[f64],
    points: &[f64],
) -> Result<Solution, Failure> {
    let p = if ORDER == 0 { p } else { ORDER - 1 };
    assert!(CAP > 2 * p && (ORDER == 0 || ORDER == p + 1) && D < 5);
    let n = t.len();
    debug_assert!(n > p && knots.len() == n + p + 1 && points.len() == n * D);
    let rows = basis_rows::<ORDER, CAP>(knots, p, t)?;
    let (up, mut hpoints) = eliminate::<ORDER, CAP, D>(p, &rows, points)?;
    let miss = back_substitute::<ORDER, D>(p, &rows, &up, points, &mut hpoints);
    Ok(Solution { hpoints, miss })
}

/// The collocation matrix by rows: row `k` holds `N_{f_k + j, p}(t_k)` for `j = 0 ..= p`.
struct Rows {
    values: Vec<f64>,
    first: Vec<u32>,
}

/// (1) The basis rows, or [`Failure::OutsideBand`].
///
/// **Spans.** The span is the largest `i` in `p..n` with `u_i <= t` (`KnotVector::find_span`'s
/// convention; at `t = u_n` the last span, non-empty for a valid clamped vector). Column k
/// must lie among the row's columns `span - p ..= span`, so the span can only be one of
/// `lo ..= hi` below: it is found by counting the knots of that window at or below `t` (the
/// knots are sorted), without a data-dependent branch, and the knots just outside the window
/// tell whether the conditions fail.
///
/// **Rows** (A2.2, the triangular scheme of `basis::bspline::basis_funs`). Its denominators
/// `(u_{i+d} - t) + (t - u_i)` are the knot differences `u_{i+d} - u_i` (positive wherever
/// A2.2 reads them, as they contain the non-empty span); their reciprocals are taken for a
/// block of rows at a time, in loops that vectorise, which leaves the rows without divisions.
#[inline(never)]
fn basis_rows<const ORDER: usize, const CAP: usize>(
    u: &[f64],
    p: usize,
    t: &[f64],
) -> Result<Rows, Failure> {
    let p = if ORDER == 0 { p } else { ORDER - 1 };
    let (n, w) = (t.len(), p + 1);
    let mut values = vec![0.0; n * w];
    let mut first = vec![0u32; n];
    const B: usize = 128;
    let stride = B + 2 * p;
    let mut inv = vec![0.0; p * stride];
    for k0 in (0..n).step_by(B) {
        let k1 = (k0 + B).min(n);
        let base = k0.saturating_sub(p - 1);
        let len = k1 - k0 + 2 * p;
        for d in 1..p + 1 {
            let tab = &mut inv[(d - 1) * stride..][..len];
            for (x, (a, b)) in tab.iter_mut().zip(u[base + d..].iter().zip(&u[base..])) {
                *x = 1.0 / (a - b);
            }
        }
        for k in k0..k1 {
            let tk = t[k];
            let span = if k >= p && k + p + 1 < n {
                // The window u_k ..= u_{k+p+1} decides (the usual case: neither end clamps).
                let win = &u[k..k + p + 2];
                if (win[0] > tk) | (win[p + 1] <= tk) {
                    return Err(Failure::OutsideBand);
                }
                k + win[1..p + 1]
                    .iter()
                    .map(|&x| (x <= tk) as usize)
                    .sum::<usize>()
            } else {
                let (lo, hi) = (k.max(p), (k + p).min(n - 1));
                if u[lo] > tk || (hi + 1 < n && u[hi + 1] <= tk) {
                    return Err(Failure::OutsideBand);
                }
                // Past `hi` lie knots above t (else the check above failed) or, at the end,
                // the clamped end values, cut off by `min`.
                let count = u[lo + 1..lo + 1 + p].iter().map(|&x| (x <= tk) as usize);
                (lo + count.sum::<usize>()).min(hi)
            };
            first[k] = (span - p) as u32;
            // uu[i] = u_{span + 1 - p + i}, the 2p knots A2.2 reads.
            let uu = &u[span + 1 - p..span + 1 + p];
            let mut left = [0.0f64; CAP];
            let mut right = [0.0f64; CAP];
            let mut row = [0.0f64; CAP];
            row[0] = 1.0;
            // inv_j[span + 1 - j + r - base], r < j, at tabs[(j - 1) * stride + p - j + r].
            let tabs = &inv[span + 1 - p - base..][..(p - 1) * stride + p];
            for j in 1..p + 1 {
                left[j] = tk - uu[p - j];
                right[j] = uu[p - 1 + j] - tk;
                let mut saved = 0.0;
                for r in 0..j {
                    let temp = row[r] * tabs[(j - 1) * stride + p - j + r];
                    row[r] = saved + right[r + 1] * temp;
                    saved = left[j - r] * temp;
                }
                row[j] = saved;
            }
            values[k * w..(k + 1) * w].copy_from_slice(&row[..w]);
        }
    }
    Ok(Rows { values, first })
}

/// (2) Elimination and forward substitution, row by row, in the `L D Ũ` form, or
/// [`Failure::Singular`]: row k of `U` is kept divided by its pivot (`Ũ`, unit diagonal, the
/// `p` entries right of it stored), and so is the forward-substituted right-hand side `ỹ_k`,
/// stored as the homogeneous point k of the result (stride `D + 1`, weight 1). A multiplier
/// `a_rk / u_kk` times row k of `U` is then `a_rk` times row k of `Ũ`.
///
/// Row r, placed in the band's columns `r - p ..= r + p`, is eliminated by the rows before it
/// from its first column `f_r` on (it is zero left of it).
#[inline(never)]
fn eliminate<const ORDER: usize, const CAP: usize, const D: usize>(
    p: usize,
    rows: &Rows,
    points: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), Failure> {
    let p = if ORDER == 0 { p } else { ORDER - 1 };
    let (n, w, s) = (rows.first.len(), p + 1, D + 1);
    // Filled by row (zeroing first costs less than growing them row by row).
    let mut up = vec![0.0; n * p];
    let mut hp = vec![0.0; n * s];
    // The pivot rows of the first p rows.
    let (mut pre_u, mut pre_y) = (vec![0.0; p * p], vec![0.0; p * s]);
    for r in 0..n {
        let (row, f) = (&rows.values[r * w..(r + 1) * w], rows.first[r] as usize);
        // Row r sits in columns r - p + o ..= r + o of the band; the columns left of it need
        // no elimination.
        let o = f + p - r;
        let y = &mut difference_rhs::<ORDER, D>(p, row, f, r, points);
        let (u_done, u_rest) = up.split_at_mut(r * p);
        let (y_done, y_rest) = hp.split_at_mut(r * s);
        let a = if r >= p {
            let (pu, py) = (&u_done[(r - p) * p..], &y_done[(r - p) * s..]);
            // A literal `o` per arm: for a fixed degree the row's place and its pivots are
            // then compile-time constants (for cubics o is 1 or 2 nearly always).
            match (ORDER > 0, o) {
                (true, 0) => eliminate_row::<ORDER, CAP, D>(p, 0, row, y, pu, py),
                (true, 1) => eliminate_row::<ORDER, CAP, D>(p, 1, row, y, pu, py),
                (true, 2) => eliminate_row::<ORDER, CAP, D>(p, 2, row, y, pu, py),
                (true, 3) => eliminate_row::<ORDER, CAP, D>(p, 3, row, y, pu, py),
                _ => eliminate_row::<ORDER, CAP, D>(p, o, row, y, pu, py),
            }
        } else {
            // Only r rows exist: they go last, and the slots before them are never read
            // (o >= p - r there, since f_r >= 0).
            pre_u[(p - r) * p..].copy_from_slice(u_done);
            pre_y[(p - r) * s..].copy_from_slice(y_done);
            eliminate_row::<ORDER, CAP, D>(p, o, row, y, &pre_u, &pre_y)
        };
        // Zero, infinite or NaN: `|piv| <= MAX` fails for the last two.
        let piv = a[p];
        if !((piv != 0.0) & (piv.abs() <= f64::MAX)) {
            return Err(Failure::Singular);
        }
        let inv = 1.0 / piv;
        for (x, v) in u_rest[..p].iter_mut().zip(&a[p + 1..p + w]) {
            *x = v * inv;
        }
        let yrow = &mut y_rest[..s];
        for (x, v) in yrow[..D].iter_mut().zip(&y[..D]) {
            *x = v * inv;
        }
        yrow[D] = 1.0;
    }
    Ok((up, hp))
}

/// The right-hand side of row r for the unknowns `D_j = P_j - Q_j` (control point j less
/// data point j, both `n` of them): `Σ_j N_{j,p}(t_r) (Q_r - Q_j)` over the row's columns
/// `f ..= f + p`. With `Σ_j N_{j,p} = 1` this is the same system, but its values are
/// differences of nearby points, so every rounding of the solve (and of the basis values, whose
/// own error is an ulp or two) is relative to the spread of a few neighbouring points instead
/// of the points' distance from the origin. Measured on 10^4 points: the residual with the
/// control points evaluated in double-double drops from 1.6e-16 to 0.2e-16 of the size
/// (0.3e-16 in `bench_occt_geometry`, against Open CASCADE's 1.0e-16).
#[inline(always)]
fn difference_rhs<const ORDER: usize, const D: usize>(
    p: usize,
    row: &[f64],
    f: usize,
    r: usize,
    points: &[f64],
) -> [f64; 5] {
    let p = if ORDER == 0 { p } else { ORDER - 1 };
    let q = &points[r * D..(r + 1) * D];
    let mut y = [0.0; 5];
    for (b, qj) in row[..p + 1]
        .iter()
        .zip(points[f * D..(f + p + 1) * D].chunks_exact(D))
    {
        for c in 0..D {
            y[c] += b * (q[c] - qj[c]);
        }
    }
    y
}

/// Row r of the band (`row` placed at offset `o`, i.e. in columns `r - p + o ..= r + o`),
/// with columns `r - p + o .. r` eliminated by the `p` rows of `Ũ` before it (`pivots`,
/// `p + 1` values each); its right-hand side `y` updated with their `ỹ` (`ys`, `D + 1`
/// values each).
#[inline(always)]
fn eliminate_row<const ORDER: usize, const CAP: usize, const D: usize>(
    p: usize,
    o: usize,
    row: &[f64],
    y: &mut [f64; 5],
    pivots: &[f64],
    ys: &[f64],
) -> [f64; CAP] {
    let p = if ORDER == 0 { p } else { ORDER - 1 };
    let (w, s) = (p + 1, D + 1);
    let mut a = [0.0; CAP];
    a[o..o + w].copy_from_slice(&row[..w]);
    let (pivots, ys) = (&pivots[..p * p], &ys[..p * s]);
    for i in o..p {
        let m = a[i];
        let urow = &pivots[i * p..(i + 1) * p];
        for j in 1..w {
            a[i + j] -= m * urow[j - 1];
        }
        let yk = &ys[i * s..i * s + D];
        for c in 0..D {
            y[c] -= m * yk[c];
        }
    }
    a
}

/// (3) Back substitution in place in `hp` (`P_k = ỹ_k − Σ_j ũ_kj P_j`, the farthest column
/// first so that the latest `P_{k+1}` enters last), returning the largest coordinate miss of
/// the rows. Row r's residual needs `P_{f_r} … P_{f_r + p}`, known once the sweep has passed
/// column `f_r >= r - p`: it is taken for row `k + p` after `P_k`, while they are in cache.
#[inline(never)]
fn back_substitute<const ORDER: usize, const D: usize>(
    p: usize,
    rows: &Rows,
    up: &[f64],
    points: &[f64],
    hp: &mut [f64],
) -> f64 {
    let p = if ORDER == 0 { p } else { ORDER - 1 };
    let n = rows.first.len();
    let mut miss = 0.0f64;
    let tail = n.saturating_sub(p);
    // The last rows have fewer than p columns right of the diagonal.
    for k in (tail..n).rev() {
        back_row::<ORDER, D>(p, n - 1 - k, k, up, hp);
    }
    for k in (0..tail).rev() {
        back_row::<ORDER, D>(p, p, k, up, hp);
        miss = row_miss::<ORDER, D>(p, rows, hp, points, k + p, miss);
    }
    for r in 0..p.min(n) {
        miss = row_miss::<ORDER, D>(p, rows, hp, points, r, miss);
    }
    // The control points from the solved differences.
    for (h, q) in hp.chunks_exact_mut(D + 1).zip(points.chunks_exact(D)) {
        for c in 0..D {
            h[c] += q[c];
        }
    }
    miss
}

/// `P_k = ỹ_k − Σ_{j = 1 ..= hi} ũ_{k,k+j} P_{k+j}`, the farthest column first, in place.
#[inline(always)]
fn back_row<const ORDER: usize, const D: usize>(
    p: usize,
    hi: usize,
    k: usize,
    up: &[f64],
    hp: &mut [f64],
) {
    let p = if ORDER == 0 { p } else { ORDER - 1 };
    let s = D + 1;
    let urow = &up[k * p..(k + 1) * p];
    let win = &mut hp[k * s..(k + hi + 1) * s];
    let mut x = [0.0; 4];
    x[..D].copy_from_slice(&win[..D]);
    for j in (1..hi + 1).rev() {
        for c in 0..D {
            x[c] -= urow[j - 1] * win[j * s + c];
        }
    }
    win[..D].copy_from_slice(&x[..D]);
}

/// `max(miss, |(A P)_r - Q_r|)` over the coordinates, the products summed in column order;
/// a NaN is ignored as by `f64::max` (a non-finite control point fails later, as a result).
#[inline(always)]
fn row_miss<const ORDER: usize, const D: usize>(
    p: usize,
    rows: &Rows,
    hp: &[f64],
    points: &[f64],
    r: usize,
    miss: f64,
) -> f64 {
    let p = if ORDER == 0 { p } else { ORDER - 1 };
    let (w, s) = (p + 1, D + 1);
    let f = rows.first[r] as usize;
    let mut at = [-0.0; 4];
    // `hp` still holds the differences D_j; the control points are D_j + Q_j, rounded as
    // they will be stored.
    let x = &hp[f * s..(f + w) * s];
    let qs = &points[f * D..(f + w) * D];
    for ((b, xj), qj) in rows.values[r * w..(r + 1) * w]
        .iter()
        .zip(x.chunks_exact(s))
        .zip(qs.chunks_exact(D))
    {
        for c in 0..D {
            at[c] += b * (xj[c] + qj[c]);
        }
    }
    let mut miss = miss;
    for c in 0..D {
        let d = (at[c] - points[r * D + c]).abs();
        miss = if d > miss { d } else { miss };
    }
    miss
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::basis::bspline::{basis_funs, ORDER_MAX};
    use crate::basis::KnotVector;
    use crate::curve::fit::solve_collocation;
    use crate::math::banded::BandedLu;
    use crate::math::test_dd::{de_boor, Dd};
    use crate::math::test_rng::Rng;

    /// The solve `interpolate` used before this module, an independent implementation: spans
    /// by `KnotVector::find_span`, rows by `basis_funs`, the band LU of `BandedLu` and its
    /// solve, the residual from the rows. Returns the control points (stride `d`) and the miss.
    fn reference(
        knots: &[f64],
        p: usize,
        t: &[f64],
        points: &[f64],
        d: usize,
    ) -> Result<(Vec<f64>, f64), Failure> {
        let n = t.len();
        let kv = KnotVector::try_new(p, knots.to_vec()).unwrap();
        let mut a = BandedLu::zeros(n, p);
        let (mut rows, mut first) = (Vec::new(), Vec::new());
        let mut nb = [0.0; ORDER_MAX];
        for (k, &tk) in t.iter().enumerate() {
            let span = kv.find_span(tk);
            basis_funs(knots, span, tk, p, &mut nb);
            if !a.set_row(k, span - p, &nb[..=p]) {
                return Err(Failure::OutsideBand);
            }
            rows.push(nb[..=p].to_vec());
            first.push(span - p);
        }
        let x = a
            .factor()
            .ok_or(Failure::Singular)?
            .solve(points.to_vec(), d);
        let mut miss = 0.0f64;
        for (k, row) in rows.iter().enumerate() {
            for c in 0..d {
                let at: f64 = (0..=p).map(|j| row[j] * x[(first[k] + j) * d + c]).sum();
                miss = miss.max((at - points[k * d + c]).abs());
            }
        }
        Ok((x, miss))
    }

    fn solve_any(
        knots: &[f64],
        p: usize,
        t: &[f64],
        points: &[f64],
        d: usize,
    ) -> Result<Solution, Failure> {
        match d {
            1 => solve_collocation::<1>(knots, p, t, points),
            2 => solve_collocation::<2>(knots, p, t, points),
            3 => solve_collocation::<3>(knots, p, t, points),
            _ => solve_collocation::<4>(knots, p, t, points),
        }
    }

    /// Both solves fail, with `want`.
    fn both_fail(u: &[f64], p: usize, t: &[f64], q: &[f64], want: Failure) {
        assert_eq!(reference(u, p, t, q, 1).err(), Some(want), "band LU");
        assert_eq!(solve_any(u, p, t, q, 1).err(), Some(want), "collocation");
    }

    /// Against the band LU on random systems: degrees 1-9 (those compiled for their degree,
    /// and both run-time sizes), dimensions 1-4, uneven parameters with averaged knots and
    /// even ones with uniform knots. The control points agree to rounding (scaled by their
    /// size and the system's growth), the weights are 1, and both misses are tiny.
    #[test]
    fn matches_the_band_lu() {
        let mut rng = Rng(0x2545_F491_4F6C_DD1D);
        for case in 0..600 {
            let (p, d) = (1 + case % 9, 1 + (case / 9) % 4);
            let n = p + 1 + (rng.f() * 40.0) as usize;
            let averaged = case % 3 != 0;
            let t: Vec<f64> = if averaged {
                let mut c = vec![0.0];
                for _ in 1..n {
                    c.push(c.last().unwrap() + 0.1 + rng.f());
                }
                c.iter().map(|x| x / c[n - 1]).collect()
            } else {
                (0..n).map(|k| k as f64 / (n - 1) as f64).collect()
            };
            let mut u = vec![0.0; p + 1];
            for j in 1..n - p {
                u.push(if averaged {
                    t[j..j + p].iter().sum::<f64>() / p as f64
                } else {
                    j as f64 / (n - p) as f64
                });
            }
            u.extend(std::iter::repeat_n(1.0, p + 1));
            let q: Vec<f64> = (0..n * d).map(|_| 20.0 * rng.f() - 10.0).collect();
            let (x, ref_miss) = reference(&u, p, &t, &q, d).unwrap();
            let got = solve_any(&u, p, &t, &q, d).unwrap();
            let scale = x.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            for (k, h) in got.hpoints.chunks_exact(d + 1).enumerate() {
                assert_eq!(h[d], 1.0);
                for c in 0..d {
                    let e = (h[c] - x[k * d + c]).abs();
                    assert!(e <= 1e-11 * scale, "case {case} p {p} d {d} n {n}: {e:e}");
                }
            }
            assert!(
                got.miss <= 1e-12 * scale && ref_miss <= 1e-12 * scale,
                "case {case}"
            );
        }
    }

    /// The failures of the band LU, in its order: a parameter outside its band is reported
    /// before a zero pivot earlier on; an exactly zero pivot (two equal rows whose values are
    /// exact in binary) is singular in both.
    #[test]
    fn fails_as_the_band_lu() {
        // Degree 1: rows 1 and 2 at t = 1/2 are (1/2, 1/2) in columns 1, 2.
        let u = [0.0, 0.0, 0.25, 0.75, 1.0, 1.0];
        let t = [0.0, 0.5, 0.5, 1.0];
        let q = [0.0, 1.0, 2.0, 3.0];
        both_fail(&u, 1, &t, &q, Failure::Singular);
        // The same pair, then t_3 = 0.7 below u_3 = 0.75 (outside the support of N_3).
        let u = [0.0, 0.0, 0.25, 0.75, 0.8125, 0.875, 1.0, 1.0];
        let t = [0.0, 0.5, 0.5, 0.7, 0.9, 1.0];
        let q = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        both_fail(&u, 1, &t, &q, Failure::OutsideBand);
        // Degree 1, uniform knots, t_2 = t_3 = 1: row 2 may take the last span (n - 1 = 2 + p,
        // the window's end is clamped), which makes rows 2 and 3 equal.
        let u = [0.0, 0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0, 1.0];
        let t = [0.0, 0.5, 1.0, 1.0];
        let q = [0.0, 1.0, 2.0, 3.0];
        both_fail(&u, 1, &t, &q, Failure::Singular);
        // Cubic, uniform knots, parameters crowded at the start: t_k < u_k in the interior
        // (the fixed-window span), and past u_{k+p+1} near the end (the clamped window).
        let n = 12;
        let mut u = vec![0.0; 4];
        u.extend((1..n - 3).map(|j| j as f64 / (n - 3) as f64));
        u.extend([1.0; 4]);
        for t in [
            (0..n)
                .map(|k| (k as f64 / (n - 1) as f64).powi(4))
                .collect::<Vec<_>>(),
            (0..n)
                .map(|k| 1.0 - ((n - 1 - k) as f64 / (n - 1) as f64).powi(4))
                .collect(),
        ] {
            let q: Vec<f64> = (0..n).map(|k| k as f64).collect();
            both_fail(&u, 3, &t, &q, Failure::OutsideBand);
        }
    }

    /// `|C(t_k) - Q_k|` at every point, with the curve evaluated by de Boor in double-double:
    /// the residual of the solved control points themselves, not of an evaluator.
    fn exact_misses(u: &[f64], p: usize, t: &[f64], q: &[f64], d: usize, h: &[f64]) -> Vec<f64> {
        let kv = KnotVector::try_new(p, u.to_vec()).unwrap();
        // Homogeneous points with weight 1: the coordinates without the weight.
        let ctrl: Vec<f64> = h
            .chunks_exact(d + 1)
            .flat_map(|c| c[..d].iter().copied())
            .collect();
        t.iter()
            .enumerate()
            .map(|(k, &tk)| {
                let c = de_boor(u, p, kv.find_span(tk), &ctrl, d, tk);
                (0..d)
                    .map(|e| c[e].sub(Dd::from(q[k * d + e])).0.abs())
                    .fold(0.0, f64::max)
            })
            .collect()
    }

    /// The solve in differences from the data points: on a finely sampled smooth curve the
    /// exactly evaluated interpolant passes through every point to within one ulp of the
    /// coordinates (the rounding of storing the control points), where solving for the
    /// control points directly left 2.7 ulps here (0.4 now; on 10^4 points 1.6e-16 of the
    /// size against 0.2e-16). One curve lies far from the origin (offset 1e3, spread 10).
    #[test]
    fn interpolant_hits_the_points_to_an_ulp() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        for (case, offset) in [(0, 0.0), (1, 0.0), (2, 1e3)] {
            let n = 3000;
            let d = 3;
            // Samples of a smooth closed-form curve, chord-length parameters, averaged knots.
            let phase: Vec<f64> = (0..3).map(|_| rng.f() * 6.0).collect();
            let q: Vec<f64> = (0..n)
                .flat_map(|k| {
                    let s = 40.0 * k as f64 / (n - 1) as f64;
                    let ph = &phase;
                    (0..3).map(move |e| offset + 10.0 * (s * (1.0 + e as f64 * 0.3) + ph[e]).sin())
                })
                .collect();
            let mut t = vec![0.0];
            for k in 1..n {
                let step: f64 = (0..d)
                    .map(|e| (q[k * d + e] - q[(k - 1) * d + e]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                t.push(t[k - 1] + step);
            }
            let total = t[n - 1];
            t.iter_mut().for_each(|x| *x /= total);
            t[n - 1] = 1.0;
            let p = 3;
            let mut u = vec![0.0; p + 1];
            for j in 1..n - p {
                u.push(t[j..j + p].iter().sum::<f64>() / p as f64);
            }
            u.extend(std::iter::repeat_n(1.0, p + 1));
            let got = solve_any(&u, p, &t, &q, d).unwrap();
            let ulp = |x: f64| x.abs().max(f64::MIN_POSITIVE) * f64::EPSILON;
            let worst = exact_misses(&u, p, &t, &q, d, &got.hpoints)
                .iter()
                .enumerate()
                .map(|(k, m)| {
                    let size = (0..d).map(|e| q[k * d + e].abs()).fold(0.0, f64::max);
                    m / ulp(size)
                })
                .fold(0.0, f64::max);
            assert!(worst <= 1.0, "case {case}: {worst} ulps");
        }
    }
}
