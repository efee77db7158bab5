//! Eigenvalues and eigenvectors of small dense non-symmetric real matrices: reduction to upper
//! Hessenberg form by Householder reflections, then the implicitly shifted QR algorithm with
//! Francis double shifts (Golub & Van Loan, *Matrix Computations*, 4th ed., algorithms 7.4.2
//! and 7.5.2; deflation and exceptional shifts as in EISPACK's `hqr`), which keeps complex
//! conjugate pairs in real arithmetic. Eigenvectors of real eigenvalues come from inverse
//! iteration (Golub & Van Loan §7.6.1).
//!
//! Matrices are row-major `n * n` slices. Meant for the small matrices of subdivision analysis
//! (`n` up to a few dozen): `O(n^3)` with no blocking.

use crate::error::{Error, Result};

/// One eigenvalue `re + i im`; complex ones come in conjugate pairs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eigenvalue {
    /// Real part.
    pub re: f64,
    /// Imaginary part (0 for a real eigenvalue).
    pub im: f64,
}

impl Eigenvalue {
    /// The modulus `|λ|`.
    pub fn modulus(&self) -> f64 {
        self.re.hypot(self.im)
    }
}

fn check_square(a: &[f64], n: usize) -> Result<()> {
    if n == 0 || a.len() != n.saturating_mul(n) {
        return Err(Error::CountMismatch {
            what: "matrix entries",
            expected: n.saturating_mul(n),
            found: a.len(),
        });
    }
    if let Some((index, &value)) = a.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::NonFinite {
            kind: crate::error::InputKind::Point,
            index,
            value,
        });
    }
    Ok(())
}

/// Reduces `a` (row-major `n * n`) in place to upper Hessenberg form `H = Q^T A Q` by
/// Householder reflections (similar, so the eigenvalues are unchanged).
fn hessenberg(a: &mut [f64], n: usize) {
    for k in 0..n.saturating_sub(2) {
        // Reflect rows/columns k+1.. so that column k is zero below the subdiagonal.
        let alpha: f64 = (k + 1..n).map(|i| a[i * n + k].powi(2)).sum::<f64>().sqrt();
        if alpha == 0.0 {
            continue;
        }
        let x0 = a[(k + 1) * n + k];
        let beta = if x0 >= 0.0 { -alpha } else { alpha };
        let mut v: Vec<f64> = (k + 1..n).map(|i| a[i * n + k]).collect();
        v[0] -= beta;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        if vv == 0.0 {
            continue;
        }
        // A <- (I - 2 v v^T / v^T v) A (I - 2 v v^T / v^T v).
        for j in 0..n {
            let d: f64 = (0..v.len()).map(|t| v[t] * a[(k + 1 + t) * n + j]).sum();
            let f = 2.0 * d / vv;
            for (t, vt) in v.iter().enumerate() {
                a[(k + 1 + t) * n + j] -= f * vt;
            }
        }
        for i in 0..n {
            let d: f64 = (0..v.len()).map(|t| a[i * n + k + 1 + t] * v[t]).sum();
            let f = 2.0 * d / vv;
            for (t, vt) in v.iter().enumerate() {
                a[i * n + k + 1 + t] -= f * vt;
            }
        }
        for i in k + 2..n {
            a[i * n + k] = 0.0;
        }
    }
}

/// Magnitude of `a` with the sign of `b`.
fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 {
        a.abs()
    } else {
        -a.abs()
    }
}

/// All eigenvalues of the row-major `n * n` matrix `a`, sorted by decreasing modulus (ties:
/// larger real part first, then positive imaginary part first).
///
/// Accuracy: a simple eigenvalue to about `eps ||A||` over its condition; an eigenvalue of
/// multiplicity `m` in a Jordan block only to about `(eps ||A||)^(1/m)`.
///
/// Errors: `a.len() != n * n` or `n == 0` ([`Error::CountMismatch`]), non-finite entries,
/// no convergence within 60 iterations per eigenvalue ([`Error::NotConverged`]).
pub fn eigenvalues(a: &[f64], n: usize) -> Result<Vec<Eigenvalue>> {
    check_square(a, n)?;
    let mut h = a.to_vec();
    hessenberg(&mut h, n);
    let mut ev = francis_qr(&mut h, n)?;
    ev.sort_by(|x, y| {
        y.modulus()
            .total_cmp(&x.modulus())
            .then(y.re.total_cmp(&x.re))
            .then(y.im.total_cmp(&x.im))
    });
    Ok(ev)
}

/// The eigenvalues of the upper Hessenberg matrix `h` (destroyed) by the implicit double-shift
/// QR iteration; converged 1x1 and 2x2 blocks are deflated from the bottom.
fn francis_qr(h: &mut [f64], n: usize) -> Result<Vec<Eigenvalue>> {
    const MAX_ITERATIONS: usize = 60;
    let idx = |i: usize, j: usize| i * n + j;
    let mut out = vec![Eigenvalue { re: 0.0, im: 0.0 }; n];
    let mut norm = 0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            norm += h[idx(i, j)].abs();
        }
    }
    // Accumulated exceptional shift.
    let mut shift = 0.0;
    let mut nn = n as isize - 1;
    while nn >= 0 {
        let e = nn as usize;
        let mut its = 0;
        loop {
            // Smallest l such that h[l][l-1] is negligible: the active block is l..=e.
            let mut l = e;
            while l >= 1 {
                let mut s = h[idx(l - 1, l - 1)].abs() + h[idx(l, l)].abs();
                if s == 0.0 {
                    s = norm;
                }
                if h[idx(l, l - 1)].abs() + s == s {
                    h[idx(l, l - 1)] = 0.0;
                    break;
                }
                l -= 1;
            }
            let x = h[idx(e, e)];
            if l == e {
                out[e] = Eigenvalue {
                    re: x + shift,
                    im: 0.0,
                };
                nn -= 1;
                break;
            }
            let y = h[idx(e - 1, e - 1)];
            let w = h[idx(e, e - 1)] * h[idx(e - 1, e)];
            if l == e - 1 {
                // A 2x2 block: its eigenvalues in closed form.
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = q.abs().sqrt();
                let xs = x + shift;
                if q >= 0.0 {
                    let z = p + sign(z, p);
                    out[e - 1] = Eigenvalue {
                        re: xs + z,
                        im: 0.0,
                    };
                    out[e] = Eigenvalue {
                        re: if z != 0.0 { xs - w / z } else { xs + z },
                        im: 0.0,
                    };
                } else {
                    out[e - 1] = Eigenvalue { re: xs + p, im: z };
                    out[e] = Eigenvalue { re: xs + p, im: -z };
                }
                nn -= 2;
                break;
            }
            if its == MAX_ITERATIONS {
                return Err(Error::NotConverged {
                    what: format!("QR iteration for eigenvalue {e} after {its} steps"),
                });
            }
            let (mut x, mut y, mut w) = (x, y, w);
            if its == 10 || its == 20 {
                // Exceptional shift to break cycles (EISPACK hqr).
                shift += x;
                for i in 0..=e {
                    h[idx(i, i)] -= x;
                }
                let s = h[idx(e, e - 1)].abs() + h[idx(e - 1, e - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            // Start the bulge at the lowest m where two consecutive subdiagonals are small.
            let mut m = e - 2;
            let (mut p, mut q, mut r);
            loop {
                let z = h[idx(m, m)];
                let rr = x - z;
                let ss = y - z;
                p = (rr * ss - w) / h[idx(m + 1, m)] + h[idx(m, m + 1)];
                q = h[idx(m + 1, m + 1)] - z - rr - ss;
                r = h[idx(m + 2, m + 1)];
                let s = p.abs() + q.abs() + r.abs();
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = h[idx(m, m - 1)].abs() * (q.abs() + r.abs());
                let v =
                    p.abs() * (h[idx(m - 1, m - 1)].abs() + z.abs() + h[idx(m + 1, m + 1)].abs());
                if u + v == v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=e {
                h[idx(i, i - 2)] = 0.0;
                if i != m + 2 {
                    h[idx(i, i - 3)] = 0.0;
                }
            }
            // Chase the bulge down with 3x3 Householder reflections.
            let mut k = m;
            while k < e {
                let mut xk = 1.0;
                if k != m {
                    p = h[idx(k, k - 1)];
                    q = h[idx(k + 1, k - 1)];
                    r = if k != e - 1 {
                        h[idx(k + 2, k - 1)]
                    } else {
                        0.0
                    };
                    xk = p.abs() + q.abs() + r.abs();
                    if xk != 0.0 {
                        p /= xk;
                        q /= xk;
                        r /= xk;
                    }
                }
                let s = sign((p * p + q * q + r * r).sqrt(), p);
                if s != 0.0 {
                    if k == m {
                        if l != m {
                            h[idx(k, k - 1)] = -h[idx(k, k - 1)];
                        }
                    } else {
                        h[idx(k, k - 1)] = -s * xk;
                    }
                    p += s;
                    let (vx, vy, vz) = (p / s, q / s, r / s);
                    q /= p;
                    r /= p;
                    for j in k..=e {
                        let mut t = h[idx(k, j)] + q * h[idx(k + 1, j)];
                        if k != e - 1 {
                            t += r * h[idx(k + 2, j)];
                            h[idx(k + 2, j)] -= t * vz;
                        }
                        h[idx(k + 1, j)] -= t * vy;
                        h[idx(k, j)] -= t * vx;
                    }
                    let top = e.min(k + 3);
                    for i in l..=top {
                        let mut t = vx * h[idx(i, k)] + vy * h[idx(i, k + 1)];
                        if k != e - 1 {
                            t += vz * h[idx(i, k + 2)];
                            h[idx(i, k + 2)] -= t * r;
                        }
                        h[idx(i, k + 1)] -= t * q;
                        h[idx(i, k)] -= t;
                    }
                }
                k += 1;
            }
        }
    }
    Ok(out)
}

/// LU factorization with partial pivoting of the row-major `n * n` matrix `a` (in place);
/// exactly zero pivots are replaced by `tiny`, as inverse iteration wants (a near-singular
/// shifted matrix is the point of the method).
fn lu_in_place(a: &mut [f64], n: usize, tiny: f64) -> Vec<usize> {
    let mut perm: Vec<usize> = (0..n).collect();
    for k in 0..n {
        let piv = (k..n)
            .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
            .unwrap_or(k);
        if piv != k {
            for j in 0..n {
                a.swap(k * n + j, piv * n + j);
            }
            perm.swap(k, piv);
        }
        if a[k * n + k] == 0.0 {
            a[k * n + k] = tiny;
        }
        for i in k + 1..n {
            let f = a[i * n + k] / a[k * n + k];
            a[i * n + k] = f;
            for j in k + 1..n {
                a[i * n + j] -= f * a[k * n + j];
            }
        }
    }
    perm
}

fn lu_solve(lu: &[f64], perm: &[usize], n: usize, b: &[f64]) -> Vec<f64> {
    let mut x: Vec<f64> = perm.iter().map(|&p| b[p]).collect();
    for i in 0..n {
        for j in 0..i {
            x[i] -= lu[i * n + j] * x[j];
        }
    }
    for i in (0..n).rev() {
        for j in i + 1..n {
            x[i] -= lu[i * n + j] * x[j];
        }
        x[i] /= lu[i * n + i];
    }
    x
}

/// A right eigenvector of the row-major `n * n` matrix `a` for its real eigenvalue `lambda`
/// (as computed by [`eigenvalues`]), by inverse iteration on `A - lambda I`; scaled to unit
/// maximum norm with its largest-magnitude entry positive. For the left eigenvector pass the
/// transpose.
///
/// Errors: bad sizes or non-finite input as for [`eigenvalues`]; a residual
/// `||A v - lambda v||_inf` above `1e-9 (1 + ||A||_inf)` after 20 steps ([`Error::NotConverged`]:
/// `lambda` is not an eigenvalue, or it is defective beyond what inverse iteration resolves).
pub fn eigenvector(a: &[f64], n: usize, lambda: f64) -> Result<Vec<f64>> {
    check_square(a, n)?;
    if !lambda.is_finite() {
        return Err(Error::InvalidArgument(format!(
            "eigenvalue {lambda:?} is not finite"
        )));
    }
    let norm = (0..n)
        .map(|i| a[i * n..(i + 1) * n].iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut m = a.to_vec();
    for i in 0..n {
        m[i * n + i] -= lambda;
    }
    let perm = lu_in_place(&mut m, n, f64::EPSILON * (1.0 + norm));
    // A start vector unlikely to be orthogonal to the eigenvector.
    let mut v: Vec<f64> = (0..n)
        .map(|i| 1.0 + 0.1 * (i as f64 + 1.0).sqrt())
        .collect();
    let tol = 1e-9 * (1.0 + norm);
    let mut residual = f64::INFINITY;
    for _ in 0..20 {
        let mut w = lu_solve(&m, &perm, n, &v);
        let big = w
            .iter()
            .copied()
            .fold(0.0, |acc: f64, x| if x.abs() > acc.abs() { x } else { acc });
        if big == 0.0 || !big.is_finite() {
            break;
        }
        for x in &mut w {
            *x /= big;
        }
        v = w;
        residual = (0..n)
            .map(|i| {
                let av: f64 = (0..n).map(|j| a[i * n + j] * v[j]).sum();
                (av - lambda * v[i]).abs()
            })
            .fold(0.0, f64::max);
        if residual <= tol {
            return Ok(v);
        }
    }
    Err(Error::NotConverged {
        what: format!("inverse iteration for eigenvalue {lambda:?} (residual {residual:e})"),
    })
}

/// The transpose of the row-major `n * n` matrix `a`.
pub fn transpose(a: &[f64], n: usize) -> Vec<f64> {
    let mut t = vec![0.0; a.len()];
    for i in 0..n {
        for j in 0..n {
            t[j * n + i] = a[i * n + j];
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Eigenvalue, re: f64, im: f64, tol: f64) -> bool {
        (a.re - re).abs() <= tol && (a.im - im).abs() <= tol
    }

    /// A matrix built as `V diag(λ) V^-1` with known eigenvalues, including a rotation block.
    #[test]
    fn known_spectra() {
        // Upper triangular: eigenvalues are the diagonal.
        let t = [3.0, 1.0, 2.0, 0.0, -1.0, 5.0, 0.0, 0.0, 0.5];
        let e = eigenvalues(&t, 3).unwrap();
        assert!(close(e[0], 3.0, 0.0, 1e-14) && close(e[1], -1.0, 0.0, 1e-14));
        assert!(close(e[2], 0.5, 0.0, 1e-14));
        // Rotation by θ scaled by 2 has eigenvalues 2 e^{±iθ}; embedded with a 0.25 block and
        // conjugated by a fixed invertible matrix.
        let (c, s) = (2.0 * 0.3f64.cos(), 2.0 * 0.3f64.sin());
        let d = [c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 0.25];
        let v = [1.0, 2.0, 0.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0];
        // V^-1 of this V, by the adjugate (det = 7).
        let vi = [1.0, -2.0, 6.0, 3.0, 1.0, -3.0, -1.0, 2.0, 1.0].map(|x| x / 7.0);
        let mul = |a: &[f64], b: &[f64]| {
            let mut r = [0.0; 9];
            for i in 0..3 {
                for j in 0..3 {
                    r[i * 3 + j] = (0..3).map(|k| a[i * 3 + k] * b[k * 3 + j]).sum();
                }
            }
            r
        };
        let a = mul(&mul(&v, &d), &vi);
        let e = eigenvalues(&a, 3).unwrap();
        assert!(close(e[0], c, s, 1e-13), "{e:?}");
        assert!(close(e[1], c, -s, 1e-13), "{e:?}");
        assert!(close(e[2], 0.25, 0.0, 1e-13), "{e:?}");
        // The eigenvector of 0.25 is the third column of V.
        let x = eigenvector(&a, 3, e[2].re).unwrap();
        for (xi, vi) in x.iter().zip([0.0, 3.0, 1.0]) {
            assert!((xi - vi / 3.0).abs() <= 1e-12, "{x:?}");
        }
    }

    /// The companion matrix of a polynomial with known roots, larger than the 2x2 case.
    #[test]
    fn companion_roots() {
        // (x-1)(x-2)(x-3)(x-4)(x+5)(x^2+1) expanded: roots 1,2,3,4,-5,±i.
        let roots_poly = {
            let mut c = vec![1.0];
            let mul = |c: &[f64], f: &[f64]| {
                let mut r = vec![0.0; c.len() + f.len() - 1];
                for (i, a) in c.iter().enumerate() {
                    for (j, b) in f.iter().enumerate() {
                        r[i + j] += a * b;
                    }
                }
                r
            };
            for f in [
                [-1.0, 1.0],
                [-2.0, 1.0],
                [-3.0, 1.0],
                [-4.0, 1.0],
                [5.0, 1.0],
            ] {
                c = mul(&c, &f);
            }
            mul(&c, &[1.0, 0.0, 1.0])
        };
        let n = roots_poly.len() - 1;
        let mut a = vec![0.0; n * n];
        for i in 1..n {
            a[i * n + i - 1] = 1.0;
        }
        for i in 0..n {
            a[i * n + n - 1] = -roots_poly[i];
        }
        let e = eigenvalues(&a, n).unwrap();
        // Each root found once (moduli tie at 1, so compare as sets).
        let want = [
            (-5.0, 0.0),
            (4.0, 0.0),
            (3.0, 0.0),
            (2.0, 0.0),
            (1.0, 0.0),
            (0.0, 1.0),
            (0.0, -1.0),
        ];
        assert_eq!(e.len(), want.len());
        for (re, im) in want {
            assert_eq!(
                e.iter().filter(|x| close(**x, re, im, 1e-9)).count(),
                1,
                "{e:?}"
            );
        }
        assert!(close(e[0], -5.0, 0.0, 1e-9) && close(e[1], 4.0, 0.0, 1e-9));
    }

    #[test]
    fn bad_input() {
        assert!(matches!(
            eigenvalues(&[1.0, 2.0], 2),
            Err(Error::CountMismatch { .. })
        ));
        assert!(matches!(
            eigenvalues(&[], 0),
            Err(Error::CountMismatch { .. })
        ));
        assert!(matches!(
            eigenvalues(&[f64::NAN], 1),
            Err(Error::NonFinite { .. })
        ));
        // 0.7 is not an eigenvalue of diag(1, 2).
        assert!(matches!(
            eigenvector(&[1.0, 0.0, 0.0, 2.0], 2, 0.7),
            Err(Error::NotConverged { .. })
        ));
    }
}
