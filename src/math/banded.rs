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
            // Rows below as slices: the same updates, without an index check per entry.
            let end = (k + bw + 1).min(m);
            let (head, tail) = self.band.split_at_mut((k + 1) * w);
            let pivot_row = &head[k * w + bw + 1..k * w + bw + (end - k)];
            for (r, row) in (k + 1..end).zip(tail.chunks_exact_mut(w)) {
                let off = k + bw - r;
                let f = row[off] / piv;
                row[off] = f;
                if f != 0.0 {
                    for (x, y) in row[off + 1..off + (end - k)].iter_mut().zip(pivot_row) {
                        *x -= f * y;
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

/// Linear least squares `min |A x - b|` for a tall matrix whose rows each hold at most
/// `bw + 1` consecutive nonzeros, by Givens rotations applied row by row into an upper
/// triangular band `R` of width `bw + 1` (the sequential scheme of Dierckx's FITPACK).
/// `O(rows · bw²)` work, `O(cols · bw)` memory, and the condition number is that of `A`, not
/// its square as with the normal equations.
#[derive(Debug, Clone)]
pub struct BandedLeastSquares {
    bw: usize,
    n: usize,
    s: usize,
    /// Row j holds columns `j ..= j + bw` of `R`.
    r: Vec<f64>,
    /// The rotated right-hand sides, `s` per row.
    z: Vec<f64>,
}

impl BandedLeastSquares {
    /// An empty problem in `n` unknowns, each with `s` right-hand-side components.
    pub fn new(n: usize, bw: usize, s: usize) -> Self {
        BandedLeastSquares {
            bw,
            n,
            s,
            r: vec![0.0; n * (bw + 1)],
            z: vec![0.0; n * s],
        }
    }

    /// Adds the equation `Σ_j row[j] x[col0 + j] = rhs` (`row.len() <= bw + 1`, in range).
    pub fn add_row(&mut self, col0: usize, row: &[f64], rhs: &[f64]) {
        let (w, s) = (self.bw + 1, self.s);
        debug_assert!(row.len() <= w && col0 + row.len() <= self.n && rhs.len() == s);
        let mut h = [0.0; crate::basis::bspline::ORDER_MAX + 1];
        let h = &mut h[..row.len()];
        h.copy_from_slice(row);
        let mut b = rhs.to_vec();
        for i in 0..h.len() {
            let piv = h[i];
            if piv == 0.0 {
                continue;
            }
            let col = col0 + i;
            let rr = &mut self.r[col * w..(col + 1) * w];
            let d = rr[0].hypot(piv);
            let (c, sn) = (rr[0] / d, piv / d);
            rr[0] = d;
            for l in i + 1..h.len() {
                let (a, x) = (rr[l - i], h[l]);
                rr[l - i] = c * a + sn * x;
                h[l] = c * x - sn * a;
            }
            for (zk, bk) in self.z[col * s..(col + 1) * s].iter_mut().zip(b.iter_mut()) {
                let (a, x) = (*zk, *bk);
                *zk = c * a + sn * x;
                *bk = c * x - sn * a;
            }
        }
    }

    /// The least-squares solution (`n * s` values, row-major), or `None` if `A` is rank
    /// deficient (a zero diagonal in `R`: some unknown appears in no equation) or the
    /// solution is not finite.
    pub fn solve(&self) -> Option<Vec<f64>> {
        let (w, s, n) = (self.bw + 1, self.s, self.n);
        let mut x = self.z.clone();
        for j in (0..n).rev() {
            let rr = &self.r[j * w..(j + 1) * w];
            if rr[0] == 0.0 {
                return None;
            }
            for l in 1..w.min(n - j) {
                for c in 0..s {
                    x[j * s + c] -= rr[l] * x[(j + l) * s + c];
                }
            }
            for c in 0..s {
                x[j * s + c] /= rr[0];
            }
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A diagonally dominant band of half-width 3 with three right-hand sides and a known
    /// solution.
    #[test]
    fn banded_solve_recovers_a_known_solution() {
        let (m, bw) = (40usize, 3usize);
        let mut a = BandedLu::zeros(m, bw);
        let entry = |k: usize, j: usize| {
            if k == j {
                10.0
            } else {
                1.0 / (1.0 + (k * 7 + j * 3) as f64 % 5.0)
            }
        };
        for k in 0..m {
            let col0 = k.saturating_sub(bw);
            let vals: Vec<f64> = (col0..(k + bw + 1).min(m)).map(|j| entry(k, j)).collect();
            assert!(a.set_row(k, col0, &vals));
        }
        let x: Vec<[f64; 3]> = (0..m)
            .map(|i| [i as f64, 1.0 - i as f64 * 0.5, (i % 7) as f64])
            .collect();
        let b: Vec<[f64; 3]> = (0..m)
            .map(|k| {
                let mut r = [0.0; 3];
                let lo = k.saturating_sub(bw);
                for (j, xj) in (lo..).zip(&x[lo..(k + bw + 1).min(m)]) {
                    for c in 0..3 {
                        r[c] += entry(k, j) * xj[c];
                    }
                }
                r
            })
            .collect();
        let lu = a.factor().unwrap();
        let flat = lu.solve(b.concat(), 3);
        for (s, e) in flat.iter().zip(x.concat()) {
            assert!((s - e).abs() <= 1e-12 * (1.0 + e.abs()), "{s} vs {e}");
        }
    }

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

    /// A banded over-determined system whose exact solution is known: the least-squares
    /// solution is it; with a perturbed right-hand side, the residual is orthogonal to the
    /// columns (the normal equations hold).
    #[test]
    fn banded_least_squares_solves_and_is_orthogonal() {
        let (n, bw) = (7, 2);
        let rows: Vec<(usize, Vec<f64>)> = (0..20)
            .map(|k| {
                let c0 = (k * (n - bw)) / 20;
                let v = (0..=bw)
                    .map(|j| 1.0 + ((k * 7 + j * 3) % 5) as f64)
                    .collect();
                (c0, v)
            })
            .collect();
        let x: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 2.0).collect();
        let rhs: Vec<f64> = rows
            .iter()
            .enumerate()
            .map(|(k, (c0, v))| {
                let e: f64 = v.iter().enumerate().map(|(j, a)| a * x[c0 + j]).sum();
                e + if k % 2 == 0 { 0.25 } else { -0.5 }
            })
            .collect();
        for perturbed in [false, true] {
            let mut ls = BandedLeastSquares::new(n, bw, 1);
            for (k, (c0, v)) in rows.iter().enumerate() {
                let exact: f64 = v.iter().enumerate().map(|(j, a)| a * x[c0 + j]).sum();
                ls.add_row(*c0, v, &[if perturbed { rhs[k] } else { exact }]);
            }
            let sol = ls.solve().unwrap();
            if !perturbed {
                for (s, e) in sol.iter().zip(&x) {
                    assert!((s - e).abs() <= 1e-13);
                }
                continue;
            }
            let mut atr = vec![0.0; n];
            for (k, (c0, v)) in rows.iter().enumerate() {
                let fit: f64 = v.iter().enumerate().map(|(j, a)| a * sol[c0 + j]).sum();
                for (j, a) in v.iter().enumerate() {
                    atr[c0 + j] += a * (rhs[k] - fit);
                }
            }
            assert!(atr.iter().all(|r| r.abs() <= 1e-12), "{atr:?}");
        }
        let mut empty = BandedLeastSquares::new(3, 1, 1);
        empty.add_row(0, &[1.0, 1.0], &[1.0]);
        assert!(empty.solve().is_none());
    }
}
