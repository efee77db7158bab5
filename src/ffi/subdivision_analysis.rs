//! Analysis of stationary subdivision masks and midpoint refinement of curves through the C
//! ABI. Array results use the two-call convention (`*needed` receives the number of doubles;
//! `out = NULL, out_len = 0` queries it); every call analyzes the mask afresh (it is small).

use super::curve::kw_nurbs_curve;
use super::handle::unary;
use super::status::{guard, kw_status};
use super::util::{non_null, slice, two_call};
use crate::curve::subdivision_analysis::{analyze_mask, MaskAnalysis};

/// The scalar results of `kw_subdivision_mask_analyze`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct kw_mask_analysis {
    /// `N`, the size of the invariant neighbourhood (and of the eigenvalue and mask arrays).
    pub neighbourhood_size: usize,
    /// Highest `k` for which the difference-scheme test verified `C^k`, or -1 when not even
    /// convergence was verified.
    pub smoothness: i32,
    /// Highest `k` for which the eigenvalue conditions for `C^k` hold, or -1 when `1` is not a
    /// simple dominant eigenvalue (or the mask is not affine invariant).
    pub necessary_smoothness: i32,
    /// Convergence verified (`smoothness >= 0`).
    pub converges: bool,
    /// Even and odd coefficients each sum to 1.
    pub affine_invariant: bool,
    /// Vertex-centred (true) or edge-midpoint-centred (false, dual schemes like Chaikin).
    pub primal: bool,
    /// `kw_subdivision_mask_limit_mask` gives `N` weights (else 0).
    pub has_limit_mask: bool,
    /// `kw_subdivision_mask_tangent_mask` gives `N` weights (else 0).
    pub has_tangent_mask: bool,
}

/// Analyzes `mask` and copies the array chosen by `pick` out (two-call convention).
///
/// # Safety
/// `mask` holds `mask_len` doubles; `out` `out_len` writable doubles or NULL with 0;
/// `needed` writable.
unsafe fn array_out(
    mask: *const f64,
    mask_len: usize,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
    pick: impl FnOnce(MaskAnalysis) -> Vec<f64>,
) -> kw_status {
    // SAFETY: caller contract on `mask`, `out` and `needed`.
    guard(|| unsafe {
        two_call(out, out_len, needed, || {
            Ok(pick(analyze_mask(slice(mask, mask_len, "mask")?)?))
        })
    })
}

fn to_c(a: &MaskAnalysis) -> kw_mask_analysis {
    let k = |v: Option<usize>| v.map_or(-1, |k| k as i32);
    kw_mask_analysis {
        neighbourhood_size: a.neighbourhood.len(),
        smoothness: k(a.smoothness),
        necessary_smoothness: k(a.necessary_smoothness),
        converges: a.converges(),
        affine_invariant: a.affine_invariant,
        primal: a.primal,
        has_limit_mask: a.limit_mask.is_some(),
        has_tangent_mask: a.tangent_mask.is_some(),
    }
}

/// Analyzes the binary stationary scheme with mask `mask` (`mask_len` coefficients,
/// `Q_i = Σ_j mask[i - 2j] P_j`): the local subdivision matrix of the invariant
/// neighbourhood of a vertex (primal schemes) or an edge midpoint (dual ones), the
/// eigenvalue conditions for `C^k`, and `C^k` verified by Dyn's difference schemes
/// (`||S_k^L||_∞ < 1` for some `L <= 10`). A mask that is not affine invariant or diverges is
/// analyzed too (`converges == false`, `smoothness == -1`).
///
/// Errors: `KW_STATUS_INVALID_ARGUMENT` for an empty or all-zero mask, non-finite
/// coefficients or more than 64 of them; `KW_STATUS_NOT_CONVERGED` if the eigen-solver fails.
///
/// # Safety
/// `mask` holds `mask_len` doubles; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdivision_mask_analyze(
    mask: *const f64,
    mask_len: usize,
    out: *mut kw_mask_analysis,
) -> kw_status {
    guard(|| {
        non_null(out, "out")?;
        // SAFETY: caller contract on `mask`.
        let m = unsafe { slice(mask, mask_len, "mask")? };
        let a = analyze_mask(m)?;
        // SAFETY: checked non-NULL.
        unsafe { out.write(to_c(&a)) };
        Ok(())
    })
}

/// The `N` eigenvalues of the local subdivision matrix by decreasing modulus, as `2N` doubles
/// `re_0, im_0, re_1, im_1, …` (complex ones in conjugate pairs). Two-call convention.
/// Errors as for `kw_subdivision_mask_analyze`.
///
/// # Safety
/// `mask` holds `mask_len` doubles; `out` `out_len` writable doubles (or NULL with
/// `out_len == 0`); `needed` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdivision_mask_eigenvalues(
    mask: *const f64,
    mask_len: usize,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        array_out(mask, mask_len, out, out_len, needed, |a| {
            a.eigenvalues.iter().flat_map(|e| [e.re, e.im]).collect()
        })
    }
}

/// The parameters of the `N` neighbourhood points relative to the centre, in units of the
/// level's spacing (`-1, 0, 1` for the cubic B-spline, `-0.5, 0.5` for Chaikin): the order of
/// the limit and tangent masks. Two-call convention.
///
/// # Safety
/// As for `kw_subdivision_mask_eigenvalues`.
#[no_mangle]
pub unsafe extern "C" fn kw_subdivision_mask_neighbourhood(
    mask: *const f64,
    mask_len: usize,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { array_out(mask, mask_len, out, out_len, needed, |a| a.neighbourhood) }
}

/// The limit-point mask of the centre (`N` weights summing to 1; the left eigenvector of the
/// eigenvalue 1), or nothing (`*needed == 0`) when `has_limit_mask` is false. Two-call
/// convention.
///
/// # Safety
/// As for `kw_subdivision_mask_eigenvalues`.
#[no_mangle]
pub unsafe extern "C" fn kw_subdivision_mask_limit_mask(
    mask: *const f64,
    mask_len: usize,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        array_out(mask, mask_len, out, out_len, needed, |a| {
            a.limit_mask.unwrap_or_default()
        })
    }
}

/// The limit-tangent mask of the centre (`N` weights giving the derivative with respect to
/// the parameter, old points at integers; the left eigenvector of the subdominant
/// eigenvalue), or nothing (`*needed == 0`) when `has_tangent_mask` is false. Two-call
/// convention.
///
/// # Safety
/// As for `kw_subdivision_mask_eigenvalues`.
#[no_mangle]
pub unsafe extern "C" fn kw_subdivision_mask_tangent_mask(
    mask: *const f64,
    mask_len: usize,
    out: *mut f64,
    out_len: usize,
    needed: *mut usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        array_out(mask, mask_len, out, out_len, needed, |a| {
            a.tangent_mask.unwrap_or_default()
        })
    }
}

/// The same curve with the midpoint of every non-empty knot interval of the domain inserted,
/// `levels` times over, by doubling and knot-weighted averaging (Schaefer & Goldman 2009);
/// equal to `kw_nurbs_curve_refine` with those midpoints. Any degree, any knots, rational
/// curves. Errors: `KW_STATUS_TOO_MANY_LEVELS` above 30 levels, `KW_STATUS_SIZE_OVERFLOW`
/// when the result would exceed the control-point limit.
///
/// # Safety
/// `curve` live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_nurbs_curve_refine_midpoints(
    curve: *const kw_nurbs_curve,
    levels: usize,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { unary(curve, out, |c| c.refine_midpoints(levels)) }
}
