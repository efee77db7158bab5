//! Exact limit-surface evaluation through the C ABI: a surface handle built from a topology
//! descriptor, options and vertex data, evaluated at many `(face, u, v)` at once.

use std::sync::Arc;

use super::handle::{construct, free, shared, Opaque};
use super::status::{guard, kw_status};
use super::subdiv::{kw_subdiv_options, kw_subdiv_topology_desc, read_descriptor, read_options};
use super::util::{ensure_room, non_null, slice, slice_mut};
use crate::error::Error;
use crate::subdiv::{LimitMode, LimitSurface, Parameterization};

/// `mode` of `kw_subdiv_surface_new`: the numbers of OpenSubdiv's `Bfr::Surface` with its
/// default options (regular patches exact, Gregory end caps after isolating irregular
/// features 2 levels deep when smooth, 6 when sharp). The default.
pub const KW_SUBDIV_LIMIT_COMPATIBLE: u32 = 0;
/// `mode` of `kw_subdiv_surface_new`: the true limit surface (local refinement until the
/// patch is regular).
pub const KW_SUBDIV_LIMIT_EXACT: u32 = 1;

/// `kw_subdiv_surface_parameterization`: the face is the unit square.
pub const KW_SUBDIV_PARAM_QUAD: u32 = 0;
/// `kw_subdiv_surface_parameterization`: the face is the unit triangle.
pub const KW_SUBDIV_PARAM_TRIANGLE: u32 = 1;
/// `kw_subdiv_surface_parameterization`: an n-gon split into n quad sub-faces on a grid of
/// `udim` columns; sub-face k covers [k % udim, k % udim + 1/2] × [k / udim, k / udim + 1/2]
/// with its corner 0 at the face's vertex k (as `Bfr::Parameterization::QUAD_SUBFACES`).
pub const KW_SUBDIV_PARAM_QUAD_SUBFACES: u32 = 2;

/// Opaque handle to a mesh's limit surface, evaluated in the mode chosen at creation. Its
/// geometry is immutable: safe to evaluate from many threads. In the compatible mode it keeps
/// the patch trees it builds (by the topology around each face, up to 256 MiB), so later
/// evaluations of faces of a known topology are faster. Create with `kw_subdiv_surface_new`,
/// release with `kw_subdiv_surface_free`.
pub struct kw_subdiv_surface {
    _private: [u8; 0],
}

// SAFETY: an opaque type never constructed in Rust.
unsafe impl Opaque for kw_subdiv_surface {
    type Inner = Arc<LimitSurface>;
    const ARGUMENT: &'static str = "surface";
}

/// The limit surface of a mesh with `width` doubles of vertex data per vertex
/// (`points_len` = vertex count × width), evaluated in `mode` (`KW_SUBDIV_LIMIT_*`). Errors
/// as `kw_subdiv_refiner_new` (e.g. `KW_STATUS_NON_TRIANGLE_FACE` for Loop on other faces),
/// plus `KW_STATUS_INVALID_ARGUMENT` for an unknown mode. Both modes take every scheme.
///
/// # Safety
/// `desc`, `options` NULL or valid; `points` readable for `points_len`; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_surface_new(
    desc: *const kw_subdiv_topology_desc,
    options: *const kw_subdiv_options,
    mode: u32,
    width: usize,
    points: *const f64,
    points_len: usize,
    out: *mut *mut kw_subdiv_surface,
) -> kw_status {
    // SAFETY: caller contract.
    unsafe {
        construct(out, || {
            non_null(desc, "desc")?;
            let (scheme, opts) = read_options(options)?;
            let d = read_descriptor(desc)?;
            let p = slice(points, points_len, "points")?;
            let mode = match mode {
                KW_SUBDIV_LIMIT_COMPATIBLE => LimitMode::Compatible,
                KW_SUBDIV_LIMIT_EXACT => LimitMode::Exact,
                m => return Err(Error::InvalidArgument(format!("limit mode {m} unknown"))),
            };
            LimitSurface::try_new(&d, scheme, opts, mode, width, p)
        })
    }
}

/// Releases a surface. NULL is a no-op.
///
/// # Safety
/// `surface` NULL or live, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_surface_free(surface: *mut kw_subdiv_surface) {
    // SAFETY: caller contract.
    unsafe { free(surface) }
}

/// Evaluates `count` queries `(faces[i], u[i], v[i])` on the limit surface. Per query `out`
/// receives the position (width values), then with `derivatives` ≥ 1 dS/du and dS/dv, then
/// with `derivatives` = 2 d²S/du², d²S/du dv and d²S/dv²: `out_len` ≥ count × width ×
/// (1, 3 or 6). `(u, v)` follow the face's parameterization
/// (`kw_subdiv_surface_parameterization`). In the exact mode, at an extraordinary vertex hit
/// exactly the derivatives are NaN (the parameterization does not define them there), and so
/// on a non-manifold edge; next to a vertex they grow without bound, and second derivatives
/// within about 1e-220 of one of high valence overflow to infinity (their true size).
/// Errors: face out of range (`KW_STATUS_INDEX_OUT_OF_RANGE`), (u, v) outside the face's
/// domain or NaN (`KW_STATUS_PARAMETER_OUT_OF_DOMAIN`), a face without limit surface
/// (`KW_STATUS_NO_LIMIT_SURFACE`), `derivatives` > 2 (`KW_STATUS_INVALID_ARGUMENT`). Nothing
/// is written on error.
///
/// # Safety
/// `surface` NULL or live; `faces`, `u`, `v` readable for `count`; `out` writable for
/// `out_len`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_subdiv_surface_evaluate(
    surface: *const kw_subdiv_surface,
    count: usize,
    faces: *const u32,
    u: *const f64,
    v: *const f64,
    derivatives: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let s = shared(surface)?;
        let f = slice(faces, count, "faces")?;
        let us = slice(u, count, "u")?;
        let vs = slice(v, count, "v")?;
        let dst = slice_mut(out, out_len, "out")?;
        ensure_room(dst.len(), count.saturating_mul(s.stride(derivatives)))?;
        let faces: Vec<usize> = f.iter().map(|&x| x as usize).collect();
        let values = s.evaluate_many(&faces, us, vs, derivatives)?;
        dst[..values.len()].copy_from_slice(&values);
        Ok(())
    })
}

/// Whether base face `face` has a limit surface (it is not a hole, and not at a smooth
/// boundary under boundary interpolation none), into `*out`.
///
/// # Safety
/// `surface` NULL or live; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_surface_has_limit(
    surface: *const kw_subdiv_surface,
    face: u32,
    out: *mut bool,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let s = shared(surface)?;
        non_null(out, "out")?;
        out.write(s.has_limit(face as usize)?);
        Ok(())
    })
}

/// The `(u, v)` layout of base face `face`: `*kind` receives `KW_SUBDIV_PARAM_*`, `*udim`
/// the grid's columns for `KW_SUBDIV_PARAM_QUAD_SUBFACES` (0 otherwise); the same in both
/// modes.
///
/// # Safety
/// `surface` NULL or live; `kind`, `udim` writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_surface_parameterization(
    surface: *const kw_subdiv_surface,
    face: u32,
    kind: *mut u32,
    udim: *mut u32,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let s = shared(surface)?;
        non_null(kind, "kind")?;
        non_null(udim, "udim")?;
        let (k, d) = match s.parameterization(face as usize)? {
            Parameterization::Quad => (KW_SUBDIV_PARAM_QUAD, 0),
            Parameterization::Triangle => (KW_SUBDIV_PARAM_TRIANGLE, 0),
            Parameterization::QuadSubFaces { udim, .. } => {
                (KW_SUBDIV_PARAM_QUAD_SUBFACES, udim as u32)
            }
        };
        kind.write(k);
        udim.write(d);
        Ok(())
    })
}

/// How far the OpenSubdiv-compatible limit surface of a mesh is from its exact one: for each
/// base face, into `out[face]`, the largest distance between the two modes' positions over a
/// grid of parameters (`samples` + 1 per side of a quad or of each n-gon sub-face), NaN for a
/// face without a limit surface. `out_len` ≥ the face count. Errors as
/// `kw_subdiv_surface_new`.
///
/// # Safety
/// `desc`, `options` NULL or valid; `points` readable for `points_len`; `out` writable for
/// `out_len`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_subdiv_limit_mode_deviation(
    desc: *const kw_subdiv_topology_desc,
    options: *const kw_subdiv_options,
    width: usize,
    points: *const f64,
    points_len: usize,
    samples: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        non_null(desc, "desc")?;
        let (scheme, opts) = read_options(options)?;
        let d = read_descriptor(desc)?;
        let p = slice(points, points_len, "points")?;
        let dst = slice_mut(out, out_len, "out")?;
        ensure_room(dst.len(), d.face_counts.len())?;
        let dev = crate::subdiv::mode_deviation(&d, scheme, opts, width, p, samples)?;
        dst[..dev.len()].copy_from_slice(&dev);
        Ok(())
    })
}
