//! Banded LU factorization without pivoting, for B-spline collocation matrices.
//!
//! A collocation matrix `A_kj = N_j(x_k)` at sites satisfying the Schoenberg–Whitney
//! conditions is banded (`p` on each side for degree `p`) and totally positive, so Gaussian
//! elimination without pivoting is numerically stable (de Boor & Pinkus 1977) and keeps the band.

/// An `m × m` matrix with `bw` sub- and super-diagonals, factored in place as `L U`.
#[derive(Debug, Clone)]
pub struct BandedLu {
    bw: usize,
    m: usize,
    /// Row k holds columns `k - bw ..= k + bw` at offsets `0 ..= 2 bw`; after factoring, the
    /// multipliers of `L` below the diagonal and `U` on and above it.
    band: Vec<f64>,
}

impl BandedLu {
    /// An all-zero `m × m` band of half-width `bw`, to be filled with [`BandedLu::set_row`].
    pub fn zeros(m: usize, bw: usize) -> Self {
        BandedLu {
            bw,
            m,
            band: vec![0.0; m * (2 * bw + 1)],
        }
    }

    /// Writes `values` into row `k` starting at column `col0`. Fails (returns `false`) if any
    /// entry falls outside the band.
    pub fn set_row(&mut self, k: usize, col0: usize, values: &[f64]) -> bool {
        let w = 2 * self.bw + 1;
        for (j, &v) in values.iter().enumerate() {
            let Some(off) = (col0 + j + self.bw).checked_sub(k).filter(|&o| o < w) else {
                return false;
            };
            self.band[k * w + off] = v;
        }
        true
    }

    /// Factors in place; `None` if a pivot is zero or not finite.
    pub fn factor(mut self) -> Option<Self> {
        let (bw, m, w) = (self.bw, self.m, 2 * self.bw + 1);
        for k in 0..m {
            let piv = self.band[k * w + bw];
            if piv == 0.0 || !piv.is_finite() {
                return None;
            }
            for r in k + 1..(k + bw + 1).min(m) {
                let f = self.band[r * w + (k + bw - r)] / piv;
                self.band[r * w + (k + bw - r)] = f;
                if f != 0.0 {
                    for col in k + 1..(k + bw + 1).min(m) {
                        self.band[r * w + (col + bw - r)] -= f * self.band[k * w + (col + bw - k)];
                    }
                }
            }
        }
        Some(self)
    }

    /// Solves `A x = r` for `s` right-hand sides stored row-major (`r[k * s + c]`).
    pub fn solve(&self, mut r: Vec<f64>, s: usize) -> Vec<f64> {
        let (bw, m, w) = (self.bw, self.m, 2 * self.bw + 1);
        for k in 1..m {
            let row = &self.band[k * w..(k + 1) * w];
            let (done, rest) = r.split_at_mut(k * s);
            let rk = &mut rest[..s];
            for col in k.saturating_sub(bw)..k {
                let f = row[col + bw - k];
                if f != 0.0 {
                    for (x, y) in rk.iter_mut().zip(&done[col * s..(col + 1) * s]) {
                        *x -= f * y;
                    }
                }
            }
        }
        for k in (0..m).rev() {
            let row = &self.band[k * w..(k + 1) * w];
            let (head, tail) = r.split_at_mut((k + 1) * s);
            let rk = &mut head[k * s..];
            for col in k + 1..(k + bw + 1).min(m) {
                let f = row[col + bw - k];
                for (x, y) in rk.iter_mut().zip(&tail[(col - k - 1) * s..(col - k) * s]) {
                    *x -= f * y;
                }
            }
            let piv = row[bw];
            for x in rk.iter_mut() {
                *x /= piv;
            }
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tridiagonal system with a known solution.
    #[test]
    fn solves_a_tridiagonal_system() {
        let m = 6;
        let mut a = BandedLu::zeros(m, 1);
        for k in 0..m {
            let (col0, vals): (usize, Vec<f64>) = if k == 0 {
                (0, vec![4.0, 1.0])
            } else if k == m - 1 {
                (k - 1, vec![1.0, 4.0])
            } else {
                (k - 1, vec![1.0, 4.0, 1.0])
            };
            assert!(a.set_row(k, col0, &vals));
        }
        let x: Vec<f64> = (0..m).map(|i| i as f64 - 2.5).collect();
        let b: Vec<f64> = (0..m)
            .map(|k| {
                4.0 * x[k]
                    + if k > 0 { x[k - 1] } else { 0.0 }
                    + if k + 1 < m { x[k + 1] } else { 0.0 }
            })
            .collect();
        let sol = a.factor().unwrap().solve(b, 1);
        for (s, e) in sol.iter().zip(&x) {
            assert!((s - e).abs() <= 1e-14);
        }
    }
}
