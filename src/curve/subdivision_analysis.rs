//! Analysis of binary stationary curve subdivision schemes given by a mask (the convention of
//! [`crate::curve::subdivision`]: `Q_i = Σ_j a_{i-2j} P_j`, symbol `a(z) = Σ_k a_k z^k`):
//! the local subdivision matrix and its spectrum, necessary smoothness conditions from the
//! eigenvalues, sufficient ones from the difference schemes, and the limit-point and
//! limit-tangent masks.
//!
//! **Parameters.** Old point `P_j` sits at parameter `j`, new point `Q_i` at `(i - s) / 2`
//! with `s = (f + l) / 2` the centre of the mask's non-zero support `a_f … a_l` (exact for
//! symmetric masks). If `f + l` is even the scheme is *primal*: `Q_{2j+s}` sits on `P_j` and
//! the analysis centres on a vertex (parameter 0). If it is odd the scheme is *dual*
//! (Chaikin, even-degree Lane–Riesenfeld): no new point sits on an old one, and the analysis
//! centres on the midpoint of the edge `P_0 P_1` (parameter 1/2), which is a vertex of no level
//! but the same location at every level.
//!
//! **Invariant neighbourhood.** The `N` points nearest the centre at one level (`N = 2r + 1`
//! primal, `N = 2r` dual) are mapped by the scheme to the `N` points nearest it at the next
//! level if every one of those new points has all its non-zero taps among the old `N`. The
//! smallest such `N` is used; it follows from the support: roughly `N ≈ l - f` (3 for the
//! cubic B-spline, 5 for the 4-point scheme, 2 for Chaikin). The local subdivision matrix `S`
//! is that `N × N` block of the refinement operator; the limit of the centre is `l · P` with
//! `l` the left eigenvector of `S` for eigenvalue 1, and the tangent there is along `t · P`
//! with `t` the left eigenvector for the subdominant eigenvalue (Warren & Weimer,
//! *Subdivision Methods for Geometric Design*, ch. 6; Reif, CAGD 1995).
//!
//! **Smoothness.** Necessary (for a non-degenerate scheme): affine invariance (even and odd
//! sub-masks each sum to 1), `λ_0 = 1` simple and dominant, and for `C^k` the eigenvalues
//! `1, 1/2, …, 1/2^k` followed by moduli below `1/2^k`. Sufficient (Dyn, *Subdivision schemes
//! in CAGD*, 1992, theorems 2.3 and 2.4): with `a(z) = (1+z)^{k+1} c(z)`, the scheme is `C^k`
//! if the scheme with symbol `b_k(z) = 2^k c(z)` (the scheme for `k`-th divided differences,
//! divided once more) is contractive, `||S_{b_k}^L||_∞ < 1` for some `L`, where
//! `||S_b^L||_∞ = max_ρ Σ_j |b^{[L]}_{ρ + 2^L j}|` and `b^{[L]}(z) = Π_{i<L} b(z^{2^i})`.
//! `L` runs up to [`MAX_CONTRACTION_POWER`]; a scheme that needs more is reported at a lower
//! order (the test is sufficient only).

use crate::error::{Error, Result};
use crate::math::eigen::{self, Eigenvalue};

/// Longest mask accepted by [`analyze_mask`] (the local matrix is about that size).
pub const MAX_ANALYSIS_MASK_LEN: usize = 64;
/// Highest power `L` tried in the contraction test `||S^L||_∞ < 1`.
pub const MAX_CONTRACTION_POWER: usize = 10;
/// Tolerance for comparing eigenvalues with `1, 1/2, 1/4, …` and with each other. Multiple
/// eigenvalues in a Jordan block are only computed to about `sqrt(eps)`, so this is looser
/// than rounding. Being absolute, it also bounds what the eigenvalue conditions can decide:
/// eigenvalues near or below it are not told apart, so `necessary_smoothness` of very smooth
/// schemes stops early (18 for Lane–Riesenfeld of degree 25, whose difference schemes verify
/// `C^24`).
pub const EIGENVALUE_TOLERANCE: f64 = 1e-6;

/// The contraction test of one difference scheme.
#[derive(Debug, Clone, PartialEq)]
pub struct DifferenceTest {
    /// The smoothness order `k` tested (`C^k`).
    pub order: usize,
    /// The power `L` at which `||S_{b_k}^L||_∞` first fell below 1, or the one with the
    /// smallest norm if none did.
    pub power: usize,
    /// `||S_{b_k}^L||_∞` at that power.
    pub norm: f64,
    /// Whether the norm is below 1 (`C^k` verified).
    pub contracts: bool,
}

/// The result of [`analyze_mask`].
#[derive(Debug, Clone, PartialEq)]
pub struct MaskAnalysis {
    /// Even and odd coefficients each sum to 1 (within 1e-12).
    pub affine_invariant: bool,
    /// Vertex-centred (`true`) or edge-midpoint-centred (`false`) analysis; see the module
    /// documentation.
    pub primal: bool,
    /// Parameters of the neighbourhood points relative to the centre, in units of the
    /// level's spacing (`-1, 0, 1` for the cubic B-spline, `-1/2, 1/2` for Chaikin).
    pub neighbourhood: Vec<f64>,
    /// The local subdivision matrix, row-major `N × N` (rows: new points, columns: old points,
    /// both in the order of `neighbourhood`).
    pub matrix: Vec<f64>,
    /// Eigenvalues of `matrix`, by decreasing modulus.
    pub eigenvalues: Vec<Eigenvalue>,
    /// Highest `k` for which the eigenvalue conditions for `C^k` hold (`None`: `λ_0 = 1` is
    /// not simple and dominant, or the mask is not affine invariant).
    pub necessary_smoothness: Option<usize>,
    /// One entry per order tested, from 0 up to the first that fails.
    pub difference_tests: Vec<DifferenceTest>,
    /// Highest `k` verified by the difference schemes (`None`: convergence not verified).
    pub smoothness: Option<usize>,
    /// Weights giving the limit position of the centre from the neighbourhood (sum 1): the
    /// left eigenvector of `λ_0 = 1`. `None` if `λ_0 = 1` is not simple and dominant.
    pub limit_mask: Option<Vec<f64>>,
    /// Weights giving the derivative of the limit curve at the centre with respect to the
    /// parameter (old points at integers): the left eigenvector `t` of the subdominant
    /// eigenvalue, scaled so that `t · neighbourhood = 1` (exact when the scheme reproduces
    /// linear data on those parameters). `None` if that eigenvalue is not real, simple and
    /// strictly subdominant, or `t · neighbourhood` vanishes.
    pub tangent_mask: Option<Vec<f64>>,
}

impl MaskAnalysis {
    /// The scheme converges (uniformly, for all initial data), as verified by the
    /// difference scheme test.
    pub fn converges(&self) -> bool {
        self.smoothness.is_some()
    }
}

/// Integer floor division.
fn floor_div(a: isize, b: isize) -> isize {
    a.div_euclid(b)
}

/// `-floor(-a / b)`.
fn ceil_div(a: isize, b: isize) -> isize {
    -(-a).div_euclid(b)
}

/// The local subdivision matrix of the mask with non-zero support `f..=l` (see the module
/// documentation): `(primal, row indices i, column indices j)`.
fn neighbourhood(f: isize, l: isize) -> (bool, Vec<isize>, Vec<isize>) {
    let sigma = f + l;
    let primal = sigma % 2 == 0;
    let mut r: isize = if primal { 0 } else { 1 };
    loop {
        let (rows, cols): (Vec<isize>, Vec<isize>) = if primal {
            (
                (0..=2 * r).map(|t| sigma / 2 - r + t).collect(),
                (-r..=r).collect(),
            )
        } else {
            (
                (0..2 * r).map(|t| (sigma + 3) / 2 - r + t).collect(),
                (1 - r..=r).collect(),
            )
        };
        let (lo, hi) = (cols[0], cols[cols.len() - 1]);
        // Row i uses P_j for f <= i - 2j <= l.
        if rows
            .iter()
            .all(|&i| ceil_div(i - l, 2) >= lo && floor_div(i - f, 2) <= hi)
        {
            return (primal, rows, cols);
        }
        r += 1;
    }
}

/// `a / (1 + z)` if `a(-1)` vanishes (relative to `scale`), else `None`.
fn divide_by_one_plus_z(a: &[f64], scale: f64) -> Option<Vec<f64>> {
    if a.len() < 2 {
        return None;
    }
    let mut q = vec![0.0; a.len() - 1];
    q[a.len() - 2] = a[a.len() - 1];
    for i in (1..a.len() - 1).rev() {
        q[i - 1] = a[i] - q[i];
    }
    let remainder = a[0] - q[0];
    (remainder.abs() <= 1e-12 * scale).then_some(q)
}

/// The contraction test for the scheme with symbol `b`: the first `L <= MAX` with
/// `||S_b^L||_∞ < 1`, or the smallest norm seen.
fn contraction(b: &[f64]) -> (usize, f64, bool) {
    let mut prod = b.to_vec();
    let mut best = (1, f64::INFINITY);
    for power in 1..=MAX_CONTRACTION_POWER {
        if power > 1 {
            // prod(z) * b(z^{2^{power-1}}).
            let step = 1usize << (power - 1);
            let mut next = vec![0.0; prod.len() + (b.len() - 1) * step];
            for (k, &bk) in b.iter().enumerate() {
                if bk == 0.0 {
                    continue;
                }
                for (i, &p) in prod.iter().enumerate() {
                    next[i + k * step] += bk * p;
                }
            }
            prod = next;
        }
        let period = 1usize << power;
        let norm = (0..period)
            .map(|rho| {
                prod.iter()
                    .skip(rho)
                    .step_by(period)
                    .map(|c| c.abs())
                    .sum::<f64>()
            })
            .fold(0.0, f64::max);
        if norm < 1.0 {
            return (power, norm, true);
        }
        if norm < best.1 {
            best = (power, norm);
        }
    }
    (best.0, best.1, false)
}

fn near(e: Eigenvalue, value: f64) -> bool {
    e.im.abs() <= EIGENVALUE_TOLERANCE && (e.re - value).abs() <= EIGENVALUE_TOLERANCE
}

/// Analyzes the binary stationary scheme with mask `coeffs` (see the module documentation).
/// A mask that is not affine invariant, or diverges, is analyzed too and gets a negative
/// verdict (`smoothness == None`).
///
/// Errors: an empty or all-zero mask, non-finite coefficients, more than
/// [`MAX_ANALYSIS_MASK_LEN`] coefficients ([`Error::InvalidArgument`]); the eigen-solver not
/// converging ([`Error::NotConverged`], not seen on subdivision matrices).
pub fn analyze_mask(coeffs: &[f64]) -> Result<MaskAnalysis> {
    if coeffs.is_empty() || coeffs.len() > MAX_ANALYSIS_MASK_LEN {
        return Err(Error::InvalidArgument(format!(
            "mask length {} outside 1..={MAX_ANALYSIS_MASK_LEN}",
            coeffs.len()
        )));
    }
    if let Some(i) = coeffs.iter().position(|c| !c.is_finite()) {
        return Err(Error::InvalidArgument(format!(
            "mask coefficient {i} is not finite ({:?})",
            coeffs[i]
        )));
    }
    let (Some(f), Some(l)) = (
        coeffs.iter().position(|&c| c != 0.0),
        coeffs.iter().rposition(|&c| c != 0.0),
    ) else {
        return Err(Error::InvalidArgument(
            "mask coefficients are all zero".into(),
        ));
    };
    let even: f64 = coeffs.iter().step_by(2).sum();
    let odd: f64 = coeffs.iter().skip(1).step_by(2).sum();
    let affine_invariant = (even - 1.0).abs() <= 1e-12 && (odd - 1.0).abs() <= 1e-12;

    let (primal, rows, cols) = neighbourhood(f as isize, l as isize);
    let n = cols.len();
    let mut matrix = vec![0.0; n * n];
    for (t, &i) in rows.iter().enumerate() {
        for (u, &j) in cols.iter().enumerate() {
            let k = i - 2 * j;
            if k >= 0 && (k as usize) < coeffs.len() {
                matrix[t * n + u] = coeffs[k as usize];
            }
        }
    }
    let positions: Vec<f64> = cols
        .iter()
        .map(|&j| if primal { j as f64 } else { j as f64 - 0.5 })
        .collect();
    let eigenvalues = eigen::eigenvalues(&matrix, n)?;

    // Necessary conditions.
    let dominant = affine_invariant
        && near(eigenvalues[0], 1.0)
        && (n == 1 || eigenvalues[1].modulus() < 1.0 - EIGENVALUE_TOLERANCE);
    let necessary_smoothness = dominant.then(|| {
        let mut k = 0;
        while k + 1 < n {
            let want = 0.5f64.powi(k as i32 + 1);
            let next_ok = k + 2 >= n || eigenvalues[k + 2].modulus() < want - EIGENVALUE_TOLERANCE;
            if near(eigenvalues[k + 1], want) && next_ok {
                k += 1;
            } else {
                break;
            }
        }
        k
    });

    // Sufficient conditions: difference schemes.
    let mut difference_tests = Vec::new();
    let mut smoothness = None;
    if affine_invariant {
        let scale: f64 = coeffs.iter().map(|c| c.abs()).sum();
        let mut c = coeffs[..=l].to_vec();
        let mut order = 0;
        while let Some(q) = divide_by_one_plus_z(&c, scale) {
            let factor = 2f64.powi(order as i32);
            let b: Vec<f64> = q.iter().map(|v| v * factor).collect();
            let (power, norm, contracts) = contraction(&b);
            difference_tests.push(DifferenceTest {
                order,
                power,
                norm,
                contracts,
            });
            if !contracts {
                break;
            }
            smoothness = Some(order);
            c = q;
            order += 1;
        }
    }

    // Limit and tangent masks from left eigenvectors.
    let st = eigen::transpose(&matrix, n);
    let limit_mask = if dominant {
        let v = eigen::eigenvector(&st, n, 1.0)?;
        let sum: f64 = v.iter().sum();
        (sum.abs() > 1e-12).then(|| v.iter().map(|x| x / sum).collect())
    } else {
        None
    };
    let tangent_mask = if dominant && n >= 2 {
        let e1 = eigenvalues[1];
        let simple = n == 2 || eigenvalues[2].modulus() < e1.modulus() - EIGENVALUE_TOLERANCE;
        if e1.im.abs() <= EIGENVALUE_TOLERANCE && simple {
            // Iterate on the nearest dyadic value when it is one (exact for the schemes
            // of interest), else on the computed eigenvalue.
            let lambda = if near(e1, 0.5) { 0.5 } else { e1.re };
            let v = eigen::eigenvector(&st, n, lambda)?;
            let dot: f64 = v.iter().zip(&positions).map(|(a, b)| a * b).sum();
            (dot.abs() > 1e-12).then(|| v.iter().map(|x| x / dot).collect())
        } else {
            None
        }
    } else {
        None
    };

    Ok(MaskAnalysis {
        affine_invariant,
        primal,
        neighbourhood: positions,
        matrix,
        eigenvalues,
        necessary_smoothness,
        difference_tests,
        smoothness,
        limit_mask,
        tangent_mask,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cubic B-spline: the 3x3 matrix [[4,4,0],[1,6,1],[0,4,4]]/8 written out by hand from
    /// the mask (1,4,6,4,1)/8 (rows at parameters -1/2, 0, 1/2).
    #[test]
    fn cubic_bspline_matrix() {
        let a = analyze_mask(&[0.125, 0.5, 0.75, 0.5, 0.125]).unwrap();
        assert!(a.primal);
        assert_eq!(a.neighbourhood, vec![-1.0, 0.0, 1.0]);
        let want = [4.0, 4.0, 0.0, 1.0, 6.0, 1.0, 0.0, 4.0, 4.0].map(|x| x / 8.0);
        assert_eq!(a.matrix, want.to_vec());
    }

    /// Chaikin is dual: the edge-midpoint neighbourhood is the edge's two points, the matrix
    /// [[3,1],[1,3]]/4.
    #[test]
    fn chaikin_matrix() {
        let a = analyze_mask(&[0.25, 0.75, 0.75, 0.25]).unwrap();
        assert!(!a.primal);
        assert_eq!(a.neighbourhood, vec![-0.5, 0.5]);
        assert_eq!(a.matrix, vec![0.75, 0.25, 0.25, 0.75]);
    }

    /// Division by (1 + z) and the contraction norm on masks worked by hand: the linear
    /// B-spline's difference scheme is (1/2, 1/2), norm 1/2.
    #[test]
    fn difference_scheme_of_linear_bspline() {
        let q = divide_by_one_plus_z(&[0.5, 1.0, 0.5], 2.0).unwrap();
        assert_eq!(q, vec![0.5, 0.5]);
        assert_eq!(contraction(&q), (1, 0.5, true));
        // (1 + z) does not divide 1 + 2z.
        assert!(divide_by_one_plus_z(&[1.0, 2.0], 3.0).is_none());
        // The identity never contracts.
        assert!(!contraction(&[1.0]).2);
    }

    #[test]
    fn bad_input() {
        assert!(matches!(analyze_mask(&[]), Err(Error::InvalidArgument(_))));
        assert!(matches!(
            analyze_mask(&[0.0, 0.0]),
            Err(Error::InvalidArgument(_))
        ));
        assert!(matches!(
            analyze_mask(&[1.0, f64::NAN]),
            Err(Error::InvalidArgument(_))
        ));
        assert!(matches!(
            analyze_mask(&vec![0.0; MAX_ANALYSIS_MASK_LEN + 1]),
            Err(Error::InvalidArgument(_))
        ));
    }
}
