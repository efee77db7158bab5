//! De Boor's algorithm in its polar (blossom) form.
//!
//! For a span `i` (`u_i < u_{i+1}`) the blossom `b(t_1, …, t_p)` of the curve piece is the
//! generalized de Boor triangle: start from `d_j = P_j`, `j = i-p..=i`, and at level `r`
//! replace `d_j` by `(1 - α) d_{j-1} + α d_j` with
//! `α = (t_r - u_j) / (u_{j+p-r+1} - u_j)` (Ramshaw, "Blossoms are polar forms", 1989;
//! The NURBS Book §3.4 for the case `t_1 = … = t_p = t`, which is ordinary de Boor
//! evaluation). All denominators contain `[u_i, u_{i+1}]` and are positive; with arguments in
//! the span every step is a convex combination, so the scheme is numerically stable.

use crate::limits::MAX_DEGREE;

/// Largest homogeneous stride (dimension 4 + weight).
pub const MAX_STRIDE: usize = 5;

/// Blossom of the piece on `span` at `args` (`p` values) for homogeneous points of stride
/// `stride` (`points[j * stride..]` is `P_j`), written to `out[..stride]`.
pub fn blossom(
    knots: &[f64],
    points: &[f64],
    stride: usize,
    span: usize,
    args: &[f64],
    out: &mut [f64],
) {
    // The triangle lives on the stack, sized for the degree class: zeroing room for degree 25
    // (1 KB) on every call dominated building the Bezier tables of low-degree curves.
    if args.len() < 6 {
        blossom_in::<6>(knots, points, stride, span, args, out);
    } else {
        blossom_in::<{ MAX_DEGREE + 1 }>(knots, points, stride, span, args, out);
    }
}

/// [`blossom`] with room for degrees below `N`.
#[inline(always)]
fn blossom_in<const N: usize>(
    knots: &[f64],
    points: &[f64],
    stride: usize,
    span: usize,
    args: &[f64],
    out: &mut [f64],
) {
    let p = args.len();
    debug_assert!(p < N && p <= MAX_DEGREE && stride <= MAX_STRIDE && span >= p);
    let mut d = [[0.0f64; MAX_STRIDE]; N];
    for (q, dq) in d.iter_mut().enumerate().take(p + 1) {
        let j = span - p + q;
        dq[..stride].copy_from_slice(&points[j * stride..(j + 1) * stride]);
    }
    for (r, &tr) in args.iter().enumerate() {
        let r = r + 1;
        for q in (r..=p).rev() {
            let j = span - p + q;
            let (lo_knot, hi_knot) = (knots[j], knots[j + p - r + 1]);
            // `1 - α` from its own difference keeps full relative precision when `t_r` is near
            // `hi_knot`; forming it as `1 - α` would not.
            let inv = 1.0 / (hi_knot - lo_knot);
            let a = (tr - lo_knot) * inv;
            let a1 = (hi_knot - tr) * inv;
            let (lo, hi) = d.split_at_mut(q);
            let prev = &lo[q - 1];
            for c in 0..stride {
                hi[0][c] = a1 * prev[c] + a * hi[0][c];
            }
        }
    }
    out[..stride].copy_from_slice(&d[p][..stride]);
}

/// De Boor evaluation: the blossom with every argument equal to `t`.
pub fn de_boor(
    knots: &[f64],
    points: &[f64],
    stride: usize,
    span: usize,
    p: usize,
    t: f64,
    out: &mut [f64],
) {
    let args = [t; MAX_DEGREE];
    blossom(knots, points, stride, span, &args[..p], out);
}

/// The `p + 1` Bezier control points of the piece on `span` over `[u_span, u_{span+1}]`:
/// `b_k = blossom(u_span^(p-k), u_{span+1}^k)` (homogeneous, stride `stride`, into `out`).
/// The triangle's reciprocal knot differences depend only on the span, so they are computed
/// once for all `p + 1` blossoms (the same values [`blossom`] computes, hence the same
/// results, with `p (p + 1) / 2` divisions instead of `p (p + 1)²/ 2`).
pub fn bezier_points(
    knots: &[f64],
    points: &[f64],
    stride: usize,
    span: usize,
    p: usize,
    out: &mut [f64],
) {
    if p >= 6 {
        let mut args = [0.0; MAX_DEGREE];
        for k in 0..=p {
            for (m, a) in args[..p].iter_mut().enumerate() {
                *a = if m < p - k {
                    knots[span]
                } else {
                    knots[span + 1]
                };
            }
            blossom(
                knots,
                points,
                stride,
                span,
                &args[..p],
                &mut out[k * stride..(k + 1) * stride],
            );
        }
        return;
    }
    debug_assert!(stride <= MAX_STRIDE && span >= p);
    // inv[r][q]: 1 / (u_{j+p-r+1} - u_j) with j = span - p + q, level r = 1..=p, q = r..=p.
    let mut inv = [[0.0f64; 6]; 6];
    for (r, row) in inv.iter_mut().enumerate().take(p + 1).skip(1) {
        for (q, v) in row.iter_mut().enumerate().take(p + 1).skip(r) {
            let j = span - p + q;
            *v = 1.0 / (knots[j + p - r + 1] - knots[j]);
        }
    }
    let window = &points[(span - p) * stride..(span + 1) * stride];
    let size = window.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let zero = [0.0f64; MAX_STRIDE];
    for k in 0..=p {
        // Relative to control point k of the span where the span's points lie close together
        // (their spread below their size): the triangle then combines differences, whose
        // roundings are relative to the spread (on a finely sampled interpolant the Bezier
        // points come out 2-3 times closer to their exact values). Spread-out points (a
        // coarse, wiggly polygon) gain nothing from it and pay the extra subtraction.
        let near = &points[(span - p + k) * stride..(span - p + k + 1) * stride];
        let spread = window
            .chunks_exact(stride)
            .flat_map(|h| h.iter().zip(near))
            .fold(0.0f64, |m, (&v, &o)| m.max((v - o).abs()));
        let origin = if spread < size { near } else { &zero[..stride] };
        let mut d = [[0.0f64; MAX_STRIDE]; 6];
        for (q, dq) in d.iter_mut().enumerate().take(p + 1) {
            let j = span - p + q;
            for ((x, &v), &o) in dq[..stride]
                .iter_mut()
                .zip(&points[j * stride..(j + 1) * stride])
                .zip(origin)
            {
                *x = v - o;
            }
        }
        for r in 1..=p {
            // Argument r (1-based) of blossom(u_span^(p-k), u_{span+1}^k).
            let tr = if r <= p - k {
                knots[span]
            } else {
                knots[span + 1]
            };
            for q in (r..=p).rev() {
                let j = span - p + q;
                let (lo_knot, hi_knot) = (knots[j], knots[j + p - r + 1]);
                let a = (tr - lo_knot) * inv[r][q];
                let a1 = (hi_knot - tr) * inv[r][q];
                let (lo, hi) = d.split_at_mut(q);
                let prev = &lo[q - 1];
                for c in 0..stride {
                    hi[0][c] = a1 * prev[c] + a * hi[0][c];
                }
            }
        }
        for ((x, &v), &o) in out[k * stride..(k + 1) * stride]
            .iter_mut()
            .zip(&d[p][..stride])
            .zip(origin)
        {
            *x = v + o;
        }
    }
}
