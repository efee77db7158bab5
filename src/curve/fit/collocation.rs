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
//! The sweeps: (1) spans (no search: the conditions leave `p + 1` candidates) and the basis
//! rows (A2.2 with reciprocal knot differences), kept for the residual; (2) elimination and
//! forward substitution, written straight into the homogeneous control points of the result;
//! (3) back substitution, and the residual `A P − Q` of each row once its control points are
//! known (the check that the interpolant passes through the points).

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
            let span = if k >= p && k + p < n {
                // The window u_k ..= u_{k+p+1} decides (the usual case, without clamping).
                let win = &u[k..k + p + 2];
                if (win[0] > tk) | (win[p + 1] <= tk) {
                    return Err(Failure::OutsideBand);
                }
                k + win[1..p + 1].iter().map(|&x| (x <= tk) as usize).sum::<usize>()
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
        let mut y = [0.0; 5];
        y[..D].copy_from_slice(&points[r * D..(r + 1) * D]);
        let (u_done, u_rest) = up.split_at_mut(r * p);
        let (y_done, y_rest) = hp.split_at_mut(r * s);
        let a = if r >= p {
            let (pu, py) = (&u_done[(r - p) * p..], &y_done[(r - p) * s..]);
            // A literal `o` per arm: for a fixed degree the row's place and its pivots are
            // then compile-time constants (for cubics o is 1 or 2 nearly always).
            match (ORDER > 0, o) {
                (true, 0) => eliminate_row::<ORDER, CAP, D>(p, 0, row, &mut y, pu, py),
                (true, 1) => eliminate_row::<ORDER, CAP, D>(p, 1, row, &mut y, pu, py),
                (true, 2) => eliminate_row::<ORDER, CAP, D>(p, 2, row, &mut y, pu, py),
                (true, 3) => eliminate_row::<ORDER, CAP, D>(p, 3, row, &mut y, pu, py),
                _ => eliminate_row::<ORDER, CAP, D>(p, o, row, &mut y, pu, py),
            }
        } else {
            // Only r rows exist: they go last, and the slots before them are never read
            // (o >= p - r there, since f_r >= 0).
            pre_u[(p - r) * p..].copy_from_slice(u_done);
            pre_y[(p - r) * s..].copy_from_slice(y_done);
            eliminate_row::<ORDER, CAP, D>(p, o, row, &mut y, &pre_u, &pre_y)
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
    let x = &hp[f * s..(f + w) * s];
    for (b, xj) in rows.values[r * w..(r + 1) * w].iter().zip(x.chunks_exact(s)) {
        for c in 0..D {
            at[c] += b * xj[c];
        }
    }
    let mut miss = miss;
    for c in 0..D {
        let d = (at[c] - points[r * D + c]).abs();
        miss = if d > miss { d } else { miss };
    }
    miss
}

