//! Subdivision surfaces through the C ABI: a refiner handle built from a topology descriptor
//! (faces, creases, corners, holes, face-varying channels) and options, refined uniformly;
//! read back any level's faces, interpolate vertex data to any level, and evaluate limit
//! positions and tangents at the last level. Output buffers must be large enough
//! (`KW_STATUS_BUFFER_TOO_SMALL` otherwise); nothing is written on error.

use std::sync::Arc;

use super::handle::{construct, free, shared, Opaque};
use super::status::{guard, kw_status};
use super::util::{ensure_room, non_null, optional_slice, slice, slice_mut, write_out};
use crate::error::{Error, Result};
use crate::subdiv::{
    CreasingMethod, EdgeCrease, FVarChannel, FVarLinearInterpolation, Options, Refiner, Scheme,
    TopologyDescriptor, TriangleSubdivision, VertexCorner, VtxBoundaryInterpolation,
};

/// Catmull–Clark (`kw_subdiv_options.scheme`).
pub const KW_SUBDIV_SCHEME_CATMARK: u32 = 0;
/// Loop (triangles only).
pub const KW_SUBDIV_SCHEME_LOOP: u32 = 1;
/// Bilinear.
pub const KW_SUBDIV_SCHEME_BILINEAR: u32 = 2;
/// `vtx_boundary`: boundary faces leave the limit surface (`VTX_BOUNDARY_NONE`).
pub const KW_VTX_BOUNDARY_NONE: u32 = 0;
/// `vtx_boundary`: sharp boundary edges (the default, `VTX_BOUNDARY_EDGE_ONLY`).
pub const KW_VTX_BOUNDARY_EDGE_ONLY: u32 = 1;
/// `vtx_boundary`: sharp boundary edges and corners (`VTX_BOUNDARY_EDGE_AND_CORNER`).
pub const KW_VTX_BOUNDARY_EDGE_AND_CORNER: u32 = 2;
/// `fvar_linear`: `FVAR_LINEAR_NONE`.
pub const KW_FVAR_LINEAR_NONE: u32 = 0;
/// `fvar_linear`: `FVAR_LINEAR_CORNERS_ONLY`.
pub const KW_FVAR_LINEAR_CORNERS_ONLY: u32 = 1;
/// `fvar_linear`: `FVAR_LINEAR_CORNERS_PLUS1`.
pub const KW_FVAR_LINEAR_CORNERS_PLUS1: u32 = 2;
/// `fvar_linear`: `FVAR_LINEAR_CORNERS_PLUS2`.
pub const KW_FVAR_LINEAR_CORNERS_PLUS2: u32 = 3;
/// `fvar_linear`: `FVAR_LINEAR_BOUNDARIES`.
pub const KW_FVAR_LINEAR_BOUNDARIES: u32 = 4;
/// `fvar_linear`: `FVAR_LINEAR_ALL` (the default).
pub const KW_FVAR_LINEAR_ALL: u32 = 5;
/// `creasing`: sharpness decays by one per level (the default).
pub const KW_CREASING_UNIFORM: u32 = 0;
/// `creasing`: Chaikin's rule.
pub const KW_CREASING_CHAIKIN: u32 = 1;
/// `triangle_subdivision`: the ordinary Catmull–Clark weights (the default).
pub const KW_TRI_SUB_CATMARK: u32 = 0;
/// `triangle_subdivision`: OpenSubdiv's "smooth triangle" weights.
pub const KW_TRI_SUB_SMOOTH: u32 = 1;

/// Scheme and options. `scheme` takes `KW_SUBDIV_SCHEME_*`; the other fields use the
/// numbering of OpenSubdiv's `Sdc::Options` enums. Fill with `kw_subdiv_options_default`
/// (which sets `struct_size`) and change what you need.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct kw_subdiv_options {
    /// `sizeof(kw_subdiv_options)`, so the struct can grow without breaking the ABI.
    pub struct_size: usize,
    /// `KW_SUBDIV_SCHEME_*`.
    pub scheme: u32,
    /// `KW_VTX_BOUNDARY_*`.
    pub vtx_boundary: u32,
    /// `KW_FVAR_LINEAR_*`.
    pub fvar_linear: u32,
    /// `KW_CREASING_*`.
    pub creasing: u32,
    /// `KW_TRI_SUB_*`.
    pub triangle_subdivision: u32,
}

/// One face-varying channel: a value index per face corner.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct kw_subdiv_fvar_channel {
    /// Number of values of the channel.
    pub value_count: usize,
    /// One index per face corner (the sum of the face sizes).
    pub value_indices: *const u32,
}

/// A mesh's topology and tags, in the manner of `Far::TopologyDescriptor`. Arrays whose
/// count is 0 may be NULL. Indices are 0-based. Start from `kw_subdiv_topology_desc_default`
/// (which sets `struct_size` and empties everything else).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct kw_subdiv_topology_desc {
    /// `sizeof(kw_subdiv_topology_desc)`, so the struct can grow without breaking the ABI.
    pub struct_size: usize,
    /// Number of vertices (unused ones are kept).
    pub vertex_count: usize,
    /// Number of faces.
    pub face_count: usize,
    /// `face_count` face sizes (each at least 3).
    pub face_counts: *const u32,
    /// The faces' vertices, face after face (the sum of `face_counts`).
    pub face_vertices: *const u32,
    /// Number of creased edges.
    pub crease_count: usize,
    /// `2 * crease_count` vertex indices, one pair per edge.
    pub crease_vertices: *const u32,
    /// `crease_count` sharpness values (≥ 0; 10 and above is infinitely sharp).
    pub crease_sharpness: *const f64,
    /// Number of sharp vertices.
    pub corner_count: usize,
    /// `corner_count` vertex indices.
    pub corner_vertices: *const u32,
    /// `corner_count` sharpness values.
    pub corner_sharpness: *const f64,
    /// Number of hole faces.
    pub hole_count: usize,
    /// `hole_count` face indices.
    pub holes: *const u32,
    /// Number of face-varying channels.
    pub fvar_channel_count: usize,
    /// `fvar_channel_count` channels.
    pub fvar_channels: *const kw_subdiv_fvar_channel,
    /// 1 (`true`): faces are wound clockwise. 0 or 1, else `KW_STATUS_INVALID_ARGUMENT` (a
    /// byte rather than a C `bool`, so that an uninitialized field is reported, not read
    /// as an invalid `bool`).
    pub left_handed: u8,
    /// 1 (`true`): accept faces that visit a vertex again away from itself (`[a, b, a, c]`)
    /// and refine them as OpenSubdiv does (the doubled edges become non-manifold). 0 (the
    /// default): such a face is `KW_STATUS_REPEATED_FACE_VERTEX`. A vertex repeated next to
    /// itself (a degenerate edge) is always accepted. 0 or 1, as `left_handed`.
    pub allow_repeated_vertices: u8,
}

/// Counts of one refinement level.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct kw_subdiv_level_info {
    /// Vertices.
    pub vertex_count: usize,
    /// Faces, holes included.
    pub face_count: usize,
    /// Face corners (sum of face sizes).
    pub face_vertex_count: usize,
    /// Edges.
    pub edge_count: usize,
    /// Hole faces.
    pub hole_count: usize,
}

/// Opaque handle to a mesh refined uniformly to a fixed number of levels. Immutable: safe to
/// read from many threads at once. Create with `kw_subdiv_refiner_new`, release with
/// `kw_subdiv_refiner_free`.
pub struct kw_subdiv_refiner {
    _private: [u8; 0],
}

// SAFETY: an opaque type never constructed in Rust.
unsafe impl Opaque for kw_subdiv_refiner {
    type Inner = Arc<Refiner>;
    const ARGUMENT: &'static str = "refiner";
}

/// A 0-or-1 byte of a caller's struct.
fn flag(field: &'static str, value: u8) -> Result<bool> {
    match value {
        0 => Ok(false),
        1 => Ok(true),
        _ => Err(Error::InvalidArgument(format!(
            "{field} is {value}, not 0 or 1 (false or true)"
        ))),
    }
}

fn enum_value<T: Copy>(field: &'static str, value: u32, table: &[T]) -> Result<T> {
    table.get(value as usize).copied().ok_or_else(|| {
        Error::InvalidArgument(format!(
            "{field} {value} is not one of 0..={}",
            table.len() - 1
        ))
    })
}

/// Fails unless a caller's struct is at least as large as the one this library reads.
fn check_struct_size(name: &'static str, given: usize, ours: usize) -> Result<()> {
    if given < ours {
        return Err(Error::InvalidArgument(format!(
            "{name}.struct_size is {given}, at least sizeof({name}) = {ours} needed (initialize it with {name}_default)"
        )));
    }
    Ok(())
}

/// The caller's descriptor, after the NULL and struct-size checks (the size field is read
/// first, before anything that may lie beyond a smaller, older struct).
///
/// # Safety
/// `desc` NULL or valid, with arrays of the documented lengths.
pub(crate) unsafe fn read_descriptor(
    desc: *const kw_subdiv_topology_desc,
) -> Result<TopologyDescriptor> {
    non_null(desc, "desc")?;
    // SAFETY: non-NULL and valid by the caller's contract; struct_size is the first field.
    unsafe {
        let size = std::ptr::addr_of!((*desc).struct_size).read();
        check_struct_size(
            "kw_subdiv_topology_desc",
            size,
            std::mem::size_of::<kw_subdiv_topology_desc>(),
        )?;
        descriptor_from_c(&*desc)
    }
}

/// The caller's scheme and options, after the NULL and struct-size checks.
///
/// # Safety
/// `options` NULL or valid.
pub(crate) unsafe fn read_options(options: *const kw_subdiv_options) -> Result<(Scheme, Options)> {
    non_null(options, "options")?;
    // SAFETY: as in `read_descriptor`.
    unsafe {
        let size = std::ptr::addr_of!((*options).struct_size).read();
        check_struct_size(
            "kw_subdiv_options",
            size,
            std::mem::size_of::<kw_subdiv_options>(),
        )?;
        options_from_c(&*options)
    }
}

fn options_from_c(o: &kw_subdiv_options) -> Result<(Scheme, Options)> {
    use FVarLinearInterpolation as F;
    let scheme = enum_value(
        "scheme",
        o.scheme,
        &[Scheme::Catmark, Scheme::Loop, Scheme::Bilinear],
    )?;
    let vtx_boundary = enum_value(
        "vtx_boundary",
        o.vtx_boundary,
        &[
            VtxBoundaryInterpolation::None,
            VtxBoundaryInterpolation::EdgeOnly,
            VtxBoundaryInterpolation::EdgeAndCorner,
        ],
    )?;
    let fvar_linear = enum_value(
        "fvar_linear",
        o.fvar_linear,
        &[
            F::None,
            F::CornersOnly,
            F::CornersPlus1,
            F::CornersPlus2,
            F::Boundaries,
            F::All,
        ],
    )?;
    let creasing = enum_value(
        "creasing",
        o.creasing,
        &[CreasingMethod::Uniform, CreasingMethod::Chaikin],
    )?;
    let triangle_subdivision = enum_value(
        "triangle_subdivision",
        o.triangle_subdivision,
        &[TriangleSubdivision::Catmark, TriangleSubdivision::Smooth],
    )?;
    Ok((
        scheme,
        Options {
            vtx_boundary,
            fvar_linear,
            creasing,
            triangle_subdivision,
        },
    ))
}

fn indices(v: &[u32]) -> Vec<usize> {
    v.iter().map(|&i| i as usize).collect()
}

/// Reads a C descriptor into the core's.
///
/// # Safety
/// Every non-NULL array in `d` holds the count its field documents.
unsafe fn descriptor_from_c(d: &kw_subdiv_topology_desc) -> Result<TopologyDescriptor> {
    // SAFETY (whole block): the caller guarantees the arrays' lengths.
    unsafe {
        let face_counts = indices(optional_slice(d.face_counts, d.face_count, "face_counts")?);
        let total = face_counts
            .iter()
            .try_fold(0usize, |a, &n| a.checked_add(n))
            .ok_or(Error::SizeOverflow {
                what: "face vertices",
            })?;
        let face_vertices = indices(optional_slice(d.face_vertices, total, "face_vertices")?);
        let pairs_len = d
            .crease_count
            .checked_mul(2)
            .ok_or(Error::SizeOverflow { what: "creases" })?;
        let pairs = optional_slice(d.crease_vertices, pairs_len, "crease_vertices")?;
        let cs = optional_slice(d.crease_sharpness, d.crease_count, "crease_sharpness")?;
        let creases = cs
            .iter()
            .enumerate()
            .map(|(i, &s)| EdgeCrease {
                v0: pairs[2 * i] as usize,
                v1: pairs[2 * i + 1] as usize,
                sharpness: s,
            })
            .collect();
        let cv = optional_slice(d.corner_vertices, d.corner_count, "corner_vertices")?;
        let csh = optional_slice(d.corner_sharpness, d.corner_count, "corner_sharpness")?;
        let corners = cv
            .iter()
            .zip(csh)
            .map(|(&v, &s)| VertexCorner {
                vertex: v as usize,
                sharpness: s,
            })
            .collect();
        let holes = indices(optional_slice(d.holes, d.hole_count, "holes")?);
        let channels = optional_slice(d.fvar_channels, d.fvar_channel_count, "fvar_channels")?;
        let mut fvar_channels = Vec::with_capacity(channels.len());
        for ch in channels {
            let idx = optional_slice(ch.value_indices, total, "value_indices")?;
            fvar_channels.push(FVarChannel {
                value_count: ch.value_count,
                value_indices: indices(idx),
            });
        }
        Ok(TopologyDescriptor {
            vertex_count: d.vertex_count,
            face_counts,
            face_vertices,
            creases,
            corners,
            holes,
            fvar_channels,
            left_handed: flag("left_handed", d.left_handed)?,
            allow_repeated_vertices: flag("allow_repeated_vertices", d.allow_repeated_vertices)?,
        })
    }
}

/// Reads `src`, sizes `out` with `needed`, runs `op` and copies its result to the front of
/// `out` (nothing written on error).
///
/// # Safety
/// `refiner` NULL or live; `src` readable for `src_len`; `out` writable for `out_len`.
unsafe fn data_op(
    refiner: *const kw_subdiv_refiner,
    (src, src_len, src_name): (*const f64, usize, &'static str),
    out: *mut f64,
    out_len: usize,
    needed: impl FnOnce(&Refiner) -> Result<usize>,
    op: impl FnOnce(&Refiner, &[f64]) -> Result<Vec<f64>>,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let r = shared(refiner)?;
        let input = slice(src, src_len, src_name)?;
        let dst = slice_mut(out, out_len, "out")?;
        ensure_room(dst.len(), needed(r)?)?;
        let values = op(r, input)?;
        dst[..values.len()].copy_from_slice(&values);
        Ok(())
    })
}

/// Writes the default options (Catmull–Clark, OpenSubdiv's `Sdc::Options` defaults).
///
/// # Safety
/// `out` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_options_default(out: *mut kw_subdiv_options) -> kw_status {
    guard(|| {
        let value = kw_subdiv_options {
            struct_size: std::mem::size_of::<kw_subdiv_options>(),
            scheme: KW_SUBDIV_SCHEME_CATMARK,
            vtx_boundary: KW_VTX_BOUNDARY_EDGE_ONLY,
            fvar_linear: KW_FVAR_LINEAR_ALL,
            creasing: KW_CREASING_UNIFORM,
            triangle_subdivision: KW_TRI_SUB_CATMARK,
        };
        // SAFETY: caller contract.
        unsafe { write_out(out, value, "out") }
    })
}

/// Writes an empty descriptor with `struct_size` set: no vertices, faces, tags or channels,
/// right-handed.
///
/// # Safety
/// `out` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_topology_desc_default(
    out: *mut kw_subdiv_topology_desc,
) -> kw_status {
    guard(|| {
        let value = kw_subdiv_topology_desc {
            struct_size: std::mem::size_of::<kw_subdiv_topology_desc>(),
            vertex_count: 0,
            face_count: 0,
            face_counts: std::ptr::null(),
            face_vertices: std::ptr::null(),
            crease_count: 0,
            crease_vertices: std::ptr::null(),
            crease_sharpness: std::ptr::null(),
            corner_count: 0,
            corner_vertices: std::ptr::null(),
            corner_sharpness: std::ptr::null(),
            hole_count: 0,
            holes: std::ptr::null(),
            fvar_channel_count: 0,
            fvar_channels: std::ptr::null(),
            left_handed: 0,
            allow_repeated_vertices: 0,
        };
        // SAFETY: caller contract.
        unsafe { write_out(out, value, "out") }
    })
}

/// Validates the topology and refines it uniformly `levels` times (at most 10). Both
/// structs must carry a `struct_size` at least this library's (`KW_STATUS_INVALID_ARGUMENT`
/// otherwise). Errors:
/// the 4xx topology statuses (vertex index out of range, face under 3 vertices, a vertex
/// repeated non-consecutively in a face, crease on a non-edge, negative or NaN sharpness,
/// hole out of range, non-triangle for Loop, face-varying index out of range),
/// `KW_STATUS_INDEX_OUT_OF_RANGE` for a corner vertex, `KW_STATUS_COUNT_MISMATCH`,
/// `KW_STATUS_TOO_MANY_LEVELS`, `KW_STATUS_SIZE_OVERFLOW` when the refined mesh would be too
/// large (checked before refining), `KW_STATUS_INVALID_ARGUMENT` for an unknown option value.
///
/// # Safety
/// `desc` and `options` NULL or valid (with arrays of the documented lengths); `out` NULL or
/// writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_refiner_new(
    desc: *const kw_subdiv_topology_desc,
    options: *const kw_subdiv_options,
    levels: usize,
    out: *mut *mut kw_subdiv_refiner,
) -> kw_status {
    // SAFETY: caller contract.
    unsafe {
        construct(out, || {
            non_null(desc, "desc")?;
            let (scheme, opts) = read_options(options)?;
            let d = read_descriptor(desc)?;
            Refiner::try_new(&d, scheme, opts, levels)
        })
    }
}

/// Releases a refiner. NULL is a no-op.
///
/// # Safety
/// `refiner` NULL or live, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_refiner_free(refiner: *mut kw_subdiv_refiner) {
    // SAFETY: caller contract.
    unsafe { free(refiner) }
}

/// The number of refined levels N (levels 0..=N exist).
///
/// # Safety
/// `refiner` NULL or live; `levels` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_refiner_levels(
    refiner: *const kw_subdiv_refiner,
    levels: *mut usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let r = shared(refiner)?;
        write_out(levels, r.max_level(), "levels")
    })
}

/// The counts of a level.
///
/// # Safety
/// `refiner` NULL or live; `out` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_refiner_level_info(
    refiner: *const kw_subdiv_refiner,
    level: usize,
    out: *mut kw_subdiv_level_info,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let l = shared(refiner)?.level_faces(level)?;
        let info = kw_subdiv_level_info {
            vertex_count: l.vertex_count,
            face_count: l.face_count(),
            face_vertex_count: l.face_vertex_total(),
            edge_count: l.edge_count(),
            hole_count: l.face_holes.iter().filter(|&&h| h).count(),
        };
        write_out(out, info, "out")
    })
}

/// All faces of a level, holes included: `face_counts` receives face_count sizes and
/// `face_vertices` face_vertex_count vertex indices, in the input's winding.
///
/// # Safety
/// `refiner` NULL or live; the out arrays NULL or writable for their lengths.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_refiner_level_faces(
    refiner: *const kw_subdiv_refiner,
    level: usize,
    face_counts: *mut u32,
    face_counts_len: usize,
    face_vertices: *mut u32,
    face_vertices_len: usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let r = shared(refiner)?;
        let l = r.level_faces(level)?;
        let counts = slice_mut(face_counts, face_counts_len, "face_counts")?;
        let verts = slice_mut(face_vertices, face_vertices_len, "face_vertices")?;
        ensure_room(counts.len(), l.face_count())?;
        ensure_room(verts.len(), l.face_vertex_total())?;
        let (c, v) = r.faces(level)?;
        for (d, s) in counts.iter_mut().zip(&c) {
            *d = *s as u32;
        }
        verts[..v.len()].copy_from_slice(&v);
        Ok(())
    })
}

/// `is_hole[f]` = 1 for the hole faces of a level, 0 for the others.
///
/// # Safety
/// `refiner` NULL or live; `is_hole` NULL or writable for `len` bytes.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_refiner_level_holes(
    refiner: *const kw_subdiv_refiner,
    level: usize,
    is_hole: *mut u8,
    len: usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let l = shared(refiner)?.level_faces(level)?;
        let out = slice_mut(is_hole, len, "is_hole")?;
        ensure_room(out.len(), l.face_count())?;
        for (d, &h) in out.iter_mut().zip(&l.face_holes) {
            *d = h as u8;
        }
        Ok(())
    })
}

/// Vertex data of `width` doubles per vertex, given at the base level (`base_len` =
/// base vertex count × width), interpolated to `level`; `out` receives that level's vertex
/// count × width values. NaN or infinite input gives `KW_STATUS_NON_FINITE`.
///
/// # Safety
/// `refiner` NULL or live; `base_values` NULL or readable for `base_len`; `out` NULL or
/// writable for `out_len`.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_refiner_interpolate(
    refiner: *const kw_subdiv_refiner,
    level: usize,
    width: usize,
    base_values: *const f64,
    base_len: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: caller contract. The values go straight into `out` (no copy); on any error
    // nothing has been written.
    guard(|| unsafe {
        let r = shared(refiner)?;
        let input = slice(base_values, base_len, "base_values")?;
        let dst = slice_mut(out, out_len, "out")?;
        r.interpolate_into(level, width, input, dst)
    })
}

/// Limit positions of the last level's vertices from that level's vertex data (`values`,
/// vertex count × width), and when `tangents1` and `tangents2` are non-NULL (both or neither) the two limit
/// tangents (as `Far::PrimvarRefiner::Limit`). Each output holds vertex count × width values.
///
/// # Safety
/// `refiner` NULL or live; `values` NULL or readable for `values_len`; `positions` (and the
/// tangents when non-NULL) writable for `out_len`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_subdiv_refiner_limit(
    refiner: *const kw_subdiv_refiner,
    width: usize,
    values: *const f64,
    values_len: usize,
    positions: *mut f64,
    tangents1: *mut f64,
    tangents2: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let r = shared(refiner)?;
        let src = slice(values, values_len, "values")?;
        let pos = slice_mut(positions, out_len, "positions")?;
        let want_tangents = !tangents1.is_null() || !tangents2.is_null();
        let tangents = if want_tangents {
            Some((
                slice_mut(tangents1, out_len, "tangents1")?,
                slice_mut(tangents2, out_len, "tangents2")?,
            ))
        } else {
            None
        };
        let n = r.level_faces(r.max_level())?.vertex_count;
        ensure_room(out_len, n.saturating_mul(width))?;
        let limit = r.limit(width, src)?;
        let m = limit.positions.len();
        pos[..m].copy_from_slice(&limit.positions);
        if let Some((t1, t2)) = tangents {
            t1[..m].copy_from_slice(&limit.tangent1);
            t2[..m].copy_from_slice(&limit.tangent2);
        }
        Ok(())
    })
}

/// The number of values of face-varying `channel` at `level`.
///
/// # Safety
/// `refiner` NULL or live; `count` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_refiner_fvar_value_count(
    refiner: *const kw_subdiv_refiner,
    channel: usize,
    level: usize,
    count: *mut usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let n = shared(refiner)?.fvar_value_count(channel, level)?;
        write_out(count, n, "count")
    })
}

/// The value index of every face corner of `level` for face-varying `channel` (holes
/// included, in the order of `kw_subdiv_refiner_level_faces`); `out_len` ≥ face_vertex_count.
///
/// # Safety
/// `refiner` NULL or live; `out` NULL or writable for `out_len`.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_refiner_fvar_indices(
    refiner: *const kw_subdiv_refiner,
    channel: usize,
    level: usize,
    out: *mut u32,
    out_len: usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let r = shared(refiner)?;
        let dst = slice_mut(out, out_len, "out")?;
        r.fvar_value_count(channel, level)?;
        ensure_room(dst.len(), r.level_faces(level)?.face_vertex_total())?;
        let values = r.fvar_face_values(channel, level)?;
        dst[..values.len()].copy_from_slice(&values);
        Ok(())
    })
}

/// Face-varying `channel`'s values (`width` doubles per value, `base_len` = base value count
/// × width) interpolated to `level` (as `PrimvarRefiner::InterpolateFaceVarying` under the
/// refiner's `fvar_linear` option); `out` receives that level's value count × width values.
///
/// # Safety
/// `refiner` NULL or live; `base_values` readable for `base_len`; `out` writable for
/// `out_len`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_subdiv_refiner_interpolate_fvar(
    refiner: *const kw_subdiv_refiner,
    channel: usize,
    level: usize,
    width: usize,
    base_values: *const f64,
    base_len: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        data_op(
            refiner,
            (base_values, base_len, "base_values"),
            out,
            out_len,
            |r| Ok(r.fvar_value_count(channel, level)?.saturating_mul(width)),
            |r, base| r.interpolate_fvar(channel, level, width, base),
        )
    }
}

/// Limit values of face-varying `channel` at the last level from its values there (as
/// `PrimvarRefiner::LimitFaceVarying`); `out_len` ≥ value count × width.
///
/// # Safety
/// `refiner` NULL or live; `values` readable for `values_len`; `out` writable for `out_len`.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_refiner_limit_fvar(
    refiner: *const kw_subdiv_refiner,
    channel: usize,
    width: usize,
    values: *const f64,
    values_len: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        data_op(
            refiner,
            (values, values_len, "values"),
            out,
            out_len,
            |r| {
                Ok(r.fvar_value_count(channel, r.max_level())?
                    .saturating_mul(width))
            },
            |r, src| r.limit_fvar(channel, width, src),
        )
    }
}

/// Varying data (`width` doubles per base vertex) interpolated bilinearly to `level`
/// (`PrimvarRefiner::InterpolateVarying`); `out_len` ≥ that level's vertex count × width.
///
/// # Safety
/// As for `kw_subdiv_refiner_interpolate`.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_refiner_interpolate_varying(
    refiner: *const kw_subdiv_refiner,
    level: usize,
    width: usize,
    base_values: *const f64,
    base_len: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        data_op(
            refiner,
            (base_values, base_len, "base_values"),
            out,
            out_len,
            |r| Ok(r.level_faces(level)?.vertex_count.saturating_mul(width)),
            |r, base| r.interpolate_varying(level, width, base),
        )
    }
}

/// Per-face data (`width` doubles per base face) copied to the faces of `level`
/// (`PrimvarRefiner::InterpolateFaceUniform`); `out_len` ≥ that level's face count × width.
///
/// # Safety
/// As for `kw_subdiv_refiner_interpolate`.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_refiner_interpolate_face_uniform(
    refiner: *const kw_subdiv_refiner,
    level: usize,
    width: usize,
    base_values: *const f64,
    base_len: usize,
    out: *mut f64,
    out_len: usize,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe {
        data_op(
            refiner,
            (base_values, base_len, "base_values"),
            out,
            out_len,
            |r| Ok(r.level_faces(level)?.face_count().saturating_mul(width)),
            |r, base| r.interpolate_face_uniform(level, width, base),
        )
    }
}
