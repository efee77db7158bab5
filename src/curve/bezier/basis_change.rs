//! Changes of basis between the Bernstein (Bezier), power (monomial) and cubic Hermite forms
//! of a polynomial on `[0, 1]`.
//!
//! **Convention.** Every matrix `T` from basis `F` to basis `G` is square, row-major, and row
//! `i` expresses the `i`-th function of `F` in `G`: `f_i = Σ_j T_ij g_j`. Coefficients then
//! transform with the transpose: `c_G[j] = Σ_i T_ij c_F[i]` (with points as rows,
//! `c_G = c_Fᵀ T`). The matrices from `F` to `G` and from `G` to `F` are inverses.
//!
//! * Bernstein → power: `B_i^n(t) = Σ_j binom(n, j) binom(j, i) (-1)^(j-i) t^j`
//!   (expand `(1 - t)^(n-i)` binomially), upper triangular.
//! * power → Bernstein: `t^i = Σ_{j>=i} binom(j, i) / binom(n, i) B_j^n(t)` (the inverse:
//!   `t^i` elevated from degree `i` to `n`).
//! * cubic Hermite data `(C(0), C(1), C'(0), C'(1))` ↔ Bezier points: `b_0 = C(0)`,
//!   `b_1 = C(0) + C'(0)/3`, `b_2 = C(1) - C'(1)/3`, `b_3 = C(1)` (since `C'(0) = 3(b_1 - b_0)`).

use crate::error::{Error, InputKind, Result};
use crate::limits::{point_count, MAX_DEGREE};
use crate::math::binomial;

/// Fails unless `degree <= MAX_DEGREE`.
fn check_degree(degree: usize) -> Result<()> {
    if degree > MAX_DEGREE {
        Err(Error::InvalidDegree { degree })
    } else {
        Ok(())
    }
}

/// The `(n+1)×(n+1)` Bernstein → power matrix `M_ij = binom(n, j) binom(j, i) (-1)^(j-i)`
/// (zero for `j < i`), row-major.
pub fn bezier_to_power_matrix(degree: usize) -> Result<Vec<f64>> {
    check_degree(degree)?;
    let m = degree + 1;
    let mut t = vec![0.0; m * m];
    for i in 0..m {
        for j in i..m {
            let sign = if (j - i) % 2 == 0 { 1.0 } else { -1.0 };
            t[i * m + j] = sign * binomial(degree, j) * binomial(j, i);
        }
    }
    Ok(t)
}

/// The inverse of [`bezier_to_power_matrix`]: `N_ij = binom(j, i) / binom(n, i)` for `j >= i`.
pub fn power_to_bezier_matrix(degree: usize) -> Result<Vec<f64>> {
    check_degree(degree)?;
    let m = degree + 1;
    let mut t = vec![0.0; m * m];
    for i in 0..m {
        for j in i..m {
            t[i * m + j] = binomial(j, i) / binomial(degree, i);
        }
    }
    Ok(t)
}

/// The 4×4 cubic Hermite → Bezier matrix. Hermite functions in the order of the data
/// `(C(0), C(1), C'(0), C'(1))`; row `k` is the `k`-th Hermite function in the cubic
/// Bernstein basis.
pub fn hermite_to_bezier_matrix() -> [f64; 16] {
    let third = 1.0 / 3.0;
    [
        1.0, 1.0, 0.0, 0.0, //
        0.0, 0.0, 1.0, 1.0, //
        0.0, third, 0.0, 0.0, //
        0.0, 0.0, -third, 0.0,
    ]
}

/// The inverse of [`hermite_to_bezier_matrix`]: row `j` is `B_j^3` in the Hermite basis
/// (its values at 0 and 1, then its derivatives there).
pub fn bezier_to_hermite_matrix() -> [f64; 16] {
    [
        1.0, 0.0, -3.0, 0.0, //
        0.0, 0.0, 3.0, 0.0, //
        0.0, 0.0, 0.0, -3.0, //
        0.0, 1.0, 0.0, 3.0,
    ]
}

/// Checks a flat coefficient array of `dimension` and returns the degree it implies.
fn degree_of(coeffs: &[f64], dimension: usize) -> Result<usize> {
    let n = point_count(coeffs, dimension, "coefficients")?;
    if n == 0 {
        return Err(Error::TooFewControlPoints {
            needed: 1,
            found: 0,
        });
    }
    check_degree(n - 1)?;
    if let Some((index, &value)) = coeffs.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(Error::NonFinite {
            kind: InputKind::Point,
            index,
            value,
        });
    }
    Ok(n - 1)
}

/// `c_G[j] = Σ_i T_ij c_F[i]` for flat point-major coefficients.
fn apply(t: &[f64], coeffs: &[f64], dimension: usize) -> Result<Vec<f64>> {
    let m = coeffs.len() / dimension;
    let mut out = vec![0.0; coeffs.len()];
    for i in 0..m {
        for j in 0..m {
            let a = t[i * m + j];
            if a != 0.0 {
                for c in 0..dimension {
                    out[j * dimension + c] += a * coeffs[i * dimension + c];
                }
            }
        }
    }
    match out.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::ResultNotFinite {
            what: "coefficient",
            index,
        }),
        None => Ok(out),
    }
}

/// Power coefficients `a_0, …, a_n` (`C(t) = Σ a_j t^j`) of the Bezier curve with control
/// points `points` (point-major, `dimension` coordinates each).
pub fn bezier_to_power(points: &[f64], dimension: usize) -> Result<Vec<f64>> {
    let n = degree_of(points, dimension)?;
    apply(&bezier_to_power_matrix(n)?, points, dimension)
}

/// Bezier control points of the polynomial `Σ a_j t^j` on `[0, 1]`.
pub fn power_to_bezier(coeffs: &[f64], dimension: usize) -> Result<Vec<f64>> {
    let n = degree_of(coeffs, dimension)?;
    apply(&power_to_bezier_matrix(n)?, coeffs, dimension)
}

/// Cubic Bezier points from Hermite data `(C(0), C(1), C'(0), C'(1))` (4 points).
pub fn hermite_to_bezier(data: &[f64], dimension: usize) -> Result<Vec<f64>> {
    if degree_of(data, dimension)? != 3 {
        return Err(Error::CountMismatch {
            what: "Hermite data points",
            expected: 4,
            found: data.len() / dimension,
        });
    }
    apply(&hermite_to_bezier_matrix(), data, dimension)
}

/// Hermite data `(C(0), C(1), C'(0), C'(1))` of a cubic Bezier curve (4 points).
pub fn bezier_to_hermite(points: &[f64], dimension: usize) -> Result<Vec<f64>> {
    if degree_of(points, dimension)? != 3 {
        return Err(Error::CountMismatch {
            what: "cubic control points",
            expected: 4,
            found: points.len() / dimension,
        });
    }
    apply(&bezier_to_hermite_matrix(), points, dimension)
}

/// The power form `Σ a_j t^j` at `t` by Horner's rule, into `out[..dimension]`. `coeffs`
/// must hold a positive multiple of `dimension` values (unchecked beyond debug assertions).
pub fn horner(coeffs: &[f64], dimension: usize, t: f64, out: &mut [f64]) {
    debug_assert!(dimension > 0 && coeffs.len() % dimension == 0 && !coeffs.is_empty());
    let m = coeffs.len() / dimension;
    out[..dimension].copy_from_slice(&coeffs[(m - 1) * dimension..]);
    for j in (0..m - 1).rev() {
        for c in 0..dimension {
            out[c] = out[c] * t + coeffs[j * dimension + c];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn matmul(a: &[f64], b: &[f64], m: usize) -> Vec<f64> {
        let mut c = vec![0.0; m * m];
        for i in 0..m {
            for k in 0..m {
                for j in 0..m {
                    c[i * m + j] += a[i * m + k] * b[k * m + j];
                }
            }
        }
        c
    }

    fn assert_identity(c: &[f64], m: usize, tol: f64) {
        for i in 0..m {
            for j in 0..m {
                let e = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (c[i * m + j] - e).abs() <= tol,
                    "({i},{j}) = {}",
                    c[i * m + j]
                );
            }
        }
    }

    #[test]
    fn power_matrices_are_inverse() {
        for n in 0..=12 {
            let m = n + 1;
            let a = bezier_to_power_matrix(n).unwrap();
            let b = power_to_bezier_matrix(n).unwrap();
            // Integer entries up to ~1e6 at n = 12: the products are exact up to rounding of
            // the power -> Bezier fractions.
            assert_identity(&matmul(&a, &b, m), m, 1e-9);
            assert_identity(&matmul(&b, &a, m), m, 1e-9);
        }
        assert_eq!(
            bezier_to_power_matrix(26),
            Err(Error::InvalidDegree { degree: 26 })
        );
    }

    #[test]
    fn cubic_matrix_matches_textbook() {
        // The cubic Bezier -> power matrix, expanded by hand from (1-t)^3, 3t(1-t)^2, ...
        let expected = [
            1.0, -3.0, 3.0, -1.0, 0.0, 3.0, -6.0, 3.0, 0.0, 0.0, 3.0, -3.0, 0.0, 0.0, 0.0, 1.0,
        ];
        assert_eq!(bezier_to_power_matrix(3).unwrap(), expected);
    }

    #[test]
    fn hermite_matrices_are_inverse() {
        let a = hermite_to_bezier_matrix();
        let b = bezier_to_hermite_matrix();
        assert_identity(&matmul(&a, &b, 4), 4, 1e-15);
        assert_identity(&matmul(&b, &a, 4), 4, 1e-15);
    }

    #[test]
    fn round_trips_and_errors() {
        let p = [0.5, -1.0, 2.0, 3.0, -0.25, 1.5, 4.0, 0.0, 1.0, 1.0];
        let a = bezier_to_power(&p, 2).unwrap();
        let q = power_to_bezier(&a, 2).unwrap();
        for (x, y) in p.iter().zip(&q) {
            assert!((x - y).abs() <= 1e-13);
        }
        assert_eq!(
            bezier_to_power(&p[..9], 2),
            Err(Error::CountMismatch {
                what: "coefficients",
                expected: 10,
                found: 9
            })
        );
        assert!(matches!(
            power_to_bezier(&[], 1),
            Err(Error::TooFewControlPoints { .. })
        ));
        assert!(matches!(
            hermite_to_bezier(&p, 2),
            Err(Error::CountMismatch { expected: 4, .. })
        ));
        assert!(matches!(
            bezier_to_power(&[f64::NAN], 1),
            Err(Error::NonFinite { .. })
        ));
    }
}
