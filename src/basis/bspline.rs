//! B-spline basis functions and their derivatives (Cox–de Boor recurrence).

use crate::limits::MAX_DEGREE;

/// Scratch size for the fixed-size work arrays (degree + 1 at most).
pub const ORDER_MAX: usize = MAX_DEGREE + 1;

/// The `p + 1` non-vanishing basis functions `N_{span-p,p}(t) … N_{span,p}(t)` into `out`
/// (The NURBS Book A2.2, the triangular scheme that avoids 0/0).
///
/// `out.len()` must be at least `p + 1`; `span` must satisfy `u_span <= t <= u_{span+1}`.
#[inline]
pub fn basis_funs(knots: &[f64], span: usize, t: f64, p: usize, out: &mut [f64]) {
    let mut left = [0.0f64; ORDER_MAX];
    let mut right = [0.0f64; ORDER_MAX];
    out[0] = 1.0;
    for j in 1..=p {
        left[j] = t - knots[span + 1 - j];
        right[j] = knots[span + j] - t;
        let mut saved = 0.0;
        for r in 0..j {
            let temp = out[r] / (right[r + 1] + left[j - r]);
            out[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        out[j] = saved;
    }
}

/// Basis functions and their derivatives up to order `k` (The NURBS Book A2.3).
///
/// `ders` is row-major `(k + 1) × (p + 1)`: `ders[d * (p + 1) + j]` is the `d`-th derivative of
/// `N_{span-p+j,p}` at `t`. Rows above `p` are zero (a degree-`p` piece has no higher
/// derivatives).
pub fn ders_basis_funs(knots: &[f64], span: usize, t: f64, p: usize, k: usize, ders: &mut [f64]) {
    let w = p + 1;
    debug_assert!(ders.len() >= (k + 1) * w);
    // ndu[j][r]: upper triangle holds basis functions, lower triangle knot differences.
    let mut ndu = [[0.0f64; ORDER_MAX]; ORDER_MAX];
    let mut left = [0.0f64; ORDER_MAX];
    let mut right = [0.0f64; ORDER_MAX];
    ndu[0][0] = 1.0;
    for j in 1..=p {
        left[j] = t - knots[span + 1 - j];
        right[j] = knots[span + j] - t;
        let mut saved = 0.0;
        for r in 0..j {
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    for v in ders[..(k + 1) * w].iter_mut() {
        *v = 0.0;
    }
    for j in 0..=p {
        ders[j] = ndu[j][p];
    }
    let kd = k.min(p);
    let mut a = [[0.0f64; ORDER_MAX]; 2];
    for r in 0..=p {
        let (mut s1, mut s2) = (0usize, 1usize);
        a[0][0] = 1.0;
        for kk in 1..=kd {
            let mut d = 0.0;
            let rk = r as isize - kk as isize;
            let pk = p - kk;
            if r >= kk {
                let rk = rk as usize;
                a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
                d = a[s2][0] * ndu[rk][pk];
            }
            let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
            let j2 = if r as isize - 1 <= pk as isize {
                kk - 1
            } else {
                p - r
            };
            for j in j1..=j2 {
                let idx = (rk + j as isize) as usize;
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][idx];
                d += a[s2][j] * ndu[idx][pk];
            }
            if r <= pk {
                a[s2][kk] = -a[s1][kk - 1] / ndu[pk + 1][r];
                d += a[s2][kk] * ndu[r][pk];
            }
            ders[kk * w + r] = d;
            std::mem::swap(&mut s1, &mut s2);
        }
    }
    // Multiply by p! / (p - k)!.
    let mut factor = p as f64;
    for kk in 1..=kd {
        for j in 0..=p {
            ders[kk * w + j] *= factor;
        }
        factor *= (p - kk) as f64;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::basis::KnotVector;

    fn knots() -> KnotVector {
        KnotVector::try_new(
            3,
            vec![0., 0., 0., 0., 0.2, 0.2, 0.5, 0.55, 0.9, 1., 1., 1., 1.],
        )
        .unwrap()
    }

    /// Partition of unity and non-negativity at many parameters, knots included.
    #[test]
    fn partition_of_unity() {
        let kv = knots();
        let p = kv.degree();
        for i in 0..=500 {
            let t = i as f64 / 500.0;
            let span = kv.find_span(t);
            let mut n = [0.0; ORDER_MAX];
            basis_funs(kv.as_slice(), span, t, p, &mut n);
            let s: f64 = n[..=p].iter().sum();
            assert!((s - 1.0).abs() < 1e-15, "t={t} sum={s}");
            assert!(n[..=p].iter().all(|&x| x >= 0.0));
        }
    }

    /// Derivatives agree with central differences of the basis functions, and the derivative
    /// rows sum to zero (derivative of the constant 1).
    #[test]
    fn derivatives_match_finite_differences() {
        let kv = knots();
        let p = kv.degree();
        let h = 1e-6;
        for &t in &[0.05, 0.3, 0.52, 0.7, 0.95] {
            let span = kv.find_span(t);
            let mut d = vec![0.0; 4 * (p + 1)];
            ders_basis_funs(kv.as_slice(), span, t, p, 3, &mut d);
            let mut np = [0.0; ORDER_MAX];
            let mut nm = [0.0; ORDER_MAX];
            basis_funs(kv.as_slice(), span, t + h, p, &mut np);
            basis_funs(kv.as_slice(), span, t - h, p, &mut nm);
            for j in 0..=p {
                let fd = (np[j] - nm[j]) / (2.0 * h);
                assert!((fd - d[p + 1 + j]).abs() < 1e-6 * (1.0 + fd.abs()));
            }
            for r in 1..=3 {
                let s: f64 = d[r * (p + 1)..(r + 1) * (p + 1)].iter().sum();
                assert!(s.abs() < 1e-9, "row {r} sums to {s}");
            }
        }
    }
}
