//! Polynomial and piecewise interpolation through the C ABI: Lagrange (barycentric),
//! Neville and Aitken at a fixed parameter (with an incremental `kw_neville` handle), cubic
//! Hermite, Catmull–Rom and C2 cubic splines. Curve results are `kw_nurbs_curve` handles.

use super::curve::kw_nurbs_curve;
use super::fit::{KW_PARAM_CENTRIPETAL, KW_PARAM_CHORD_LENGTH, KW_PARAM_UNIFORM};
use super::handle::{borrow, borrow_mut, construct, create, free, Opaque};
use super::status::{guard, kw_status};
use super::util::{check_dimension, copy_prefix, ensure_room, non_null, polygon, slice, slice_mut};
use crate::curve::fit::Parameterization;
use crate::curve::interp::{self, EndCondition, Lagrange, LagrangeBasis, Neville};
use crate::error::{Error, Result};
use crate::limits::checked_len;

/// Cubic spline end condition: second derivative zero at both ends.
pub const KW_SPLINE_END_NATURAL: u32 = 0;
/// Cubic spline end condition: first derivatives given at both ends.
pub const KW_SPLINE_END_CLAMPED: u32 = 1;
/// Cubic spline end condition: third derivative continuous at the second and last-but-one
/// abscissae.
pub const KW_SPLINE_END_NOT_A_KNOT: u32 = 2;
/// Cubic spline end condition: first and second derivatives equal at the two ends.
pub const KW_SPLINE_END_PERIODIC: u32 = 3;

/// Incremental Neville tableau at a fixed parameter. Create with `kw_neville_new`, release
/// with `kw_neville_free`. Mutable: `kw_neville_push` must not run concurrently with any other
/// call on the same handle.
pub struct kw_neville {
    _private: [u8; 0],
}

// SAFETY: never constructed in Rust; its handles come from `handle::into_raw`.
unsafe impl Opaque for kw_neville {
    /// Mutable, so owned by its box rather than shared.
    type Inner = Neville;
    const ARGUMENT: &'static str = "neville";
}

/// The Lagrange basis functions `L_j` of the `param_count` distinct `params` at each of the
/// `t_count` parameters `ts`: `out[k * param_count + j] = L_j(ts[k])` (barycentric form;
/// exactly 1 and 0 at the nodes; a partition of unity). Errors: no parameters
/// (`KW_STATUS_TOO_FEW_CONTROL_POINTS`), a repeated parameter (`KW_STATUS_REPEATED_PARAMETER`,
/// naming the later index), non-finite `params` or `ts` (`KW_STATUS_NON_FINITE`), `out_len`
/// below `t_count * param_count` (`KW_STATUS_BUFFER_TOO_SMALL`), weights out of double range
/// (`KW_STATUS_ILL_CONDITIONED`).
///
/// # Safety
/// `params` holds `param_count` doubles, `ts` `t_count` doubles, `out` `out_len` writable
/// doubles not overlapping the inputs.
#[no_mangle]
pub unsafe extern "C" fn kw_lagrange_basis(
    params: *const f64,
    param_count: usize,
    ts: *const f64,
    t_count: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let params = unsafe { slice(params, param_count, "params")? };
        // SAFETY: caller contract.
        let ts = unsafe { slice(ts, t_count, "ts")? };
        // SAFETY: caller contract.
        let out = unsafe { slice_mut(out, out_len, "out")? };
        checked_len(t_count, param_count, "out")?;
        LagrangeBasis::new(params)?.basis_many_into(ts, out)
    })
}

/// Points of the polynomial curve through the `point_count` points (`dimension` 1..=4
/// coordinates each) at the distinct `params` (`point_count` values), at each of the `t_count`
/// parameters `ts` (any finite values; outside the parameter range this extrapolates):
/// `out[k * dimension + i]`. Errors: those of `kw_lagrange_basis`, bad dimension, non-finite
/// coordinates.
///
/// # Safety
/// `params` holds `point_count` doubles, `points` `point_count * dimension`, `ts` `t_count`;
/// `out` `out_len` writable doubles not overlapping the inputs.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_lagrange_evaluate(
    params: *const f64,
    points: *const f64,
    point_count: usize,
    dimension: usize,
    ts: *const f64,
    t_count: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let params = unsafe { slice(params, point_count, "params")? };
        // SAFETY: caller contract.
        let points = unsafe { polygon(points, point_count, dimension)? };
        // SAFETY: caller contract.
        let ts = unsafe { slice(ts, t_count, "ts")? };
        // SAFETY: caller contract.
        let out = unsafe { slice_mut(out, out_len, "out")? };
        checked_len(t_count, dimension, "out")?;
        Lagrange::new(params, points, dimension)?.evaluate_many_into(ts, out)
    })
}

/// The polynomial through the points at `params` (as for `kw_lagrange_evaluate`) as a Bezier
/// curve of degree `point_count - 1` on `[min params, max params]`. Exact in exact arithmetic;
/// the conversion (Newton divided differences) loses accuracy as the degree grows, so it is
/// meant for low degrees. Errors: fewer than 2 points, more than 26
/// (`KW_STATUS_INVALID_DEGREE`), and those of `kw_lagrange_evaluate`.
///
/// # Safety
/// `params` holds `point_count` doubles, `points` `point_count * dimension`; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_lagrange_to_bezier(
    params: *const f64,
    points: *const f64,
    point_count: usize,
    dimension: usize,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: caller contract.
    unsafe {
        construct(out, || {
            let params = slice(params, point_count, "params")?;
            let points = polygon(points, point_count, dimension)?;
            Lagrange::new(params, points, dimension)?.to_bezier()
        })
    }
}

/// `neville` or `aitken`: (params, points, dimension, t) to the value.
type TableauFn = fn(&[f64], &[f64], usize, f64) -> Result<Vec<f64>>;

/// Shared body of the Neville and Aitken evaluations.
///
/// # Safety
/// As for `kw_neville_evaluate`.
#[allow(clippy::too_many_arguments)]
unsafe fn tableau(
    params: *const f64,
    points: *const f64,
    point_count: usize,
    dimension: usize,
    t: f64,
    out: *mut f64,
    out_len: usize,
    f: TableauFn,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let params = unsafe { slice(params, point_count, "params")? };
        // SAFETY: caller contract.
        let points = unsafe { polygon(points, point_count, dimension)? };
        // SAFETY: caller contract.
        let out = unsafe { slice_mut(out, out_len, "out")? };
        copy_prefix(&f(params, points, dimension, t)?, out)
    })
}

/// The value at `t` of the polynomial through the `point_count >= 1` points (`dimension`
/// coordinates) at the distinct `params`, by Neville's scheme, into `out` (`dimension`
/// doubles). Errors: no points, a repeated parameter (`KW_STATUS_REPEATED_PARAMETER`),
/// non-finite input, bad dimension, `out_len < dimension`.
///
/// # Safety
/// `params` holds `point_count` doubles, `points` `point_count * dimension`; `out` `out_len`
/// writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_neville_evaluate(
    params: *const f64,
    points: *const f64,
    point_count: usize,
    dimension: usize,
    t: f64,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        tableau(
            params,
            points,
            point_count,
            dimension,
            t,
            out,
            out_len,
            interp::neville,
        )
    }
}

/// The same value as `kw_neville_evaluate` by Aitken's scheme (another tableau order; equal
/// to rounding). Same arguments and errors.
///
/// # Safety
/// As for `kw_neville_evaluate`.
#[no_mangle]
pub unsafe extern "C" fn kw_aitken_evaluate(
    params: *const f64,
    points: *const f64,
    point_count: usize,
    dimension: usize,
    t: f64,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        tableau(
            params,
            points,
            point_count,
            dimension,
            t,
            out,
            out_len,
            interp::aitken,
        )
    }
}

/// A new, empty Neville tableau at `t` for points of `dimension` (1..=4). Errors: bad
/// dimension, `t` not finite.
///
/// # Safety
/// `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_neville_new(
    t: f64,
    dimension: usize,
    out: *mut *mut kw_neville,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { create(out, || Neville::new(t, dimension)) }
}

/// Appends the point `point` (`dimension` doubles) at `param` and writes to `out`
/// (`dimension` doubles) the value at `t` of the polynomial through every point pushed so far;
/// O(n · dimension). On error the tableau is unchanged. Errors: NULL pointers, `out_len`
/// below the dimension, non-finite input, `param` equal to an earlier one
/// (`KW_STATUS_REPEATED_PARAMETER`).
///
/// # Safety
/// `neville` a live handle not used concurrently; `point` holds `dimension` doubles; `out`
/// `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_neville_push(
    neville: *mut kw_neville,
    param: f64,
    point: *const f64,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    guard(|| {
        // SAFETY: a live handle by contract, used by nobody else during the call.
        let nv = unsafe { borrow_mut(neville)? };
        let d = nv.dimension();
        // SAFETY: caller contract.
        let point = unsafe { slice(point, d, "point")? };
        // SAFETY: caller contract.
        let out = unsafe { slice_mut(out, out_len, "out")? };
        ensure_room(out.len(), d)?;
        let v = nv.push(param, point)?;
        out[..d].copy_from_slice(v);
        Ok(())
    })
}

/// Number of points pushed into the tableau so far, into `*count`.
///
/// # Safety
/// `neville` a live handle; `count` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_neville_len(
    neville: *const kw_neville,
    count: *mut usize,
) -> kw_status {
    guard(|| {
        non_null(neville, "neville")?;
        non_null(count, "count")?;
        // SAFETY: a live handle by contract; `count` checked non-NULL.
        unsafe { count.write(borrow(neville)?.len()) };
        Ok(())
    })
}

/// Releases a Neville tableau. `NULL` is a no-op.
///
/// # Safety
/// `neville` NULL or a live handle, not used again afterwards.
#[no_mangle]
pub unsafe extern "C" fn kw_neville_free(neville: *mut kw_neville) {
    // SAFETY: forwarded caller contract.
    unsafe { free(neville) }
}

/// The `derivative`-th derivative (0 for the values; zero above 3) with respect to `s` of the
/// cubic Hermite basis `[H0, H1, H2, H3]` at `s` into `out` (4 doubles): `H0 = 2s³ - 3s² + 1`
/// (weight of P0), `H1 = s³ - 2s² + s` (of h·M0), `H2 = -2s³ + 3s²` (of P1), `H3 = s³ - s²`
/// (of h·M1). Errors: `s` not finite, `out_len < 4`.
///
/// # Safety
/// `out` holds `out_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn kw_hermite_basis(
    s: f64,
    derivative: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    guard(|| {
        // SAFETY: caller contract.
        let out = unsafe { slice_mut(out, out_len, "out")? };
        ensure_room(out.len(), 4)?;
        if !s.is_finite() {
            return Err(Error::NonFinite {
                kind: crate::error::InputKind::Parameter,
                index: 0,
                value: s,
            });
        }
        out[..4].copy_from_slice(&interp::hermite_basis(s, derivative));
        Ok(())
    })
}

/// The C1 piecewise cubic through `point_count >= 2` points with the derivatives `tangents`
/// (same layout; with respect to the parameter) at `params` (`param_count == point_count`
/// strictly increasing values), or at `0, 1, …, n-1` when `params` is NULL and `param_count`
/// 0: a cubic B-spline with double interior knots. Errors: bad dimension, too few points,
/// `param_count` differing from `point_count` (`KW_STATUS_COUNT_MISMATCH`), non-finite values,
/// equal consecutive parameters (`KW_STATUS_REPEATED_PARAMETER`), decreasing ones
/// (`KW_STATUS_KNOTS_DECREASING`), `params` NULL with a non-zero count.
///
/// # Safety
/// `points` and `tangents` hold `point_count * dimension` doubles, `params` NULL or
/// `param_count` doubles; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_hermite_spline(
    points: *const f64,
    tangents: *const f64,
    point_count: usize,
    dimension: usize,
    params: *const f64,
    param_count: usize,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: caller contract.
    unsafe {
        construct(out, || {
            let p = polygon(points, point_count, dimension)?;
            let m = match polygon(tangents, point_count, dimension) {
                Err(Error::NullPointer { .. }) => {
                    return Err(Error::NullPointer {
                        argument: "tangents",
                    })
                }
                r => r?,
            };
            let t = if params.is_null() && param_count == 0 {
                None
            } else {
                Some(slice(params, param_count, "params")?)
            };
            interp::hermite_spline(p, m, dimension, t)
        })
    }
}

/// The Catmull–Rom spline through the `point_count` points with tension `tension` (>= 0;
/// 0.5 classical: tangents `2s ×` the Barry–Goldman derivative, `s (P_{i+1} - P_{i-1})` per
/// segment for uniform parameters) and parameters `param` (`KW_PARAM_UNIFORM`,
/// `KW_PARAM_CENTRIPETAL`, or `KW_PARAM_CHORD_LENGTH` for chordal), open or `closed`, as a
/// C1 cubic B-spline on [0, 1] through every point. Open ends use the tangent
/// `2s (P_1 - P_0) / (t_1 - t_0)` (a reflected phantom point). Errors: unknown `param`
/// (`KW_STATUS_INVALID_ARGUMENT`), tension negative or not finite
/// (`KW_STATUS_INVALID_ARGUMENT`), fewer than 2 points (3 closed), coinciding consecutive
/// points with centripetal or chordal parameters (`KW_STATUS_COINCIDENT_POINTS`; closed curves
/// also compare the last and the first), bad dimension, non-finite coordinates.
///
/// # Safety
/// `points` holds `point_count * dimension` doubles; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_catmull_rom(
    points: *const f64,
    point_count: usize,
    dimension: usize,
    tension: f64,
    param: u32,
    closed: bool,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: caller contract.
    unsafe {
        construct(out, || {
            let method = match param {
                KW_PARAM_UNIFORM => Parameterization::Uniform,
                KW_PARAM_CHORD_LENGTH => Parameterization::ChordLength,
                KW_PARAM_CENTRIPETAL => Parameterization::Centripetal,
                other => {
                    return Err(Error::InvalidArgument(format!(
                        "parameterization {other} is not a KW_PARAM_* value (0, 1, 2)"
                    )))
                }
            };
            let p = polygon(points, point_count, dimension)?;
            interp::catmull_rom(p, dimension, tension, method, closed)
        })
    }
}

/// The C2 cubic spline through `values` (`point_count` points of `dimension` coordinates) at
/// the strictly increasing abscissae `x` (`point_count` values), with end condition `end`
/// (`KW_SPLINE_END_*`), as a cubic B-spline with simple interior knots at the `x_i`.
/// `start_tangent` and `end_tangent` (`dimension` doubles each) are required for
/// `KW_SPLINE_END_CLAMPED` and must be NULL otherwise. Errors: unknown `end`
/// (`KW_STATUS_INVALID_ARGUMENT`), tangents given or missing against the end condition
/// (`KW_STATUS_INVALID_ARGUMENT`, `KW_STATUS_NULL_POINTER`), equal consecutive abscissae
/// (`KW_STATUS_REPEATED_PARAMETER`), decreasing ones (`KW_STATUS_KNOTS_DECREASING`), fewer
/// than 2 points (4 for not-a-knot and periodic; `KW_STATUS_TOO_FEW_CONTROL_POINTS`),
/// periodic data whose first and last values differ (`KW_STATUS_INVALID_ARGUMENT`), bad
/// dimension, non-finite values.
///
/// # Safety
/// `x` holds `point_count` doubles, `values` `point_count * dimension`; the tangents NULL or
/// `dimension` doubles each; `out` writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_cubic_spline(
    x: *const f64,
    values: *const f64,
    point_count: usize,
    dimension: usize,
    end: u32,
    start_tangent: *const f64,
    end_tangent: *const f64,
    out: *mut *mut kw_nurbs_curve,
) -> kw_status {
    // SAFETY: caller contract.
    unsafe {
        construct(out, || {
            let x = slice(x, point_count, "x")?;
            let v = polygon(values, point_count, dimension)?;
            check_dimension(dimension)?;
            let given = !start_tangent.is_null() || !end_tangent.is_null();
            let cond = match end {
                KW_SPLINE_END_CLAMPED => EndCondition::Clamped {
                    start: slice(start_tangent, dimension, "start_tangent")?.to_vec(),
                    end: slice(end_tangent, dimension, "end_tangent")?.to_vec(),
                },
                KW_SPLINE_END_NATURAL | KW_SPLINE_END_NOT_A_KNOT | KW_SPLINE_END_PERIODIC
                    if given =>
                {
                    return Err(Error::InvalidArgument(
                        "end tangents are only for KW_SPLINE_END_CLAMPED".into(),
                    ))
                }
                KW_SPLINE_END_NATURAL => EndCondition::Natural,
                KW_SPLINE_END_NOT_A_KNOT => EndCondition::NotAKnot,
                KW_SPLINE_END_PERIODIC => EndCondition::Periodic,
                other => {
                    return Err(Error::InvalidArgument(format!(
                        "end condition {other} is not a KW_SPLINE_END_* value (0..=3)"
                    )))
                }
            };
            interp::cubic_spline(x, v, dimension, &cond)
        })
    }
}
