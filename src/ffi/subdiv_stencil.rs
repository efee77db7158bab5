//! Stencil tables of a refiner through the C ABI: the refined points of a level, or the limit
//! positions and tangents of the last level, as sparse rows of weights on the base vertices
//! (compressed rows: `offsets`, `indices`, `weights`), and their application to base vertex
//! data. Tables are returned with the two-call convention: the sizes are always reported in
//! `needed_offsets` (stencil count + 1) and `needed_entries`; the arrays are written only
//! when all three are large enough (NULL with length 0 queries the sizes).
//!
//! A table can also be kept as a `kw_subdiv_stencil_table` handle (like OpenSubdiv's
//! `Far::StencilTable`): built once, applied many times without re-validating it, and read
//! back with `kw_subdiv_stencil_table_sizes` / `_arrays`.

use std::sync::Arc;

use super::handle::{construct, free, shared, Opaque};
use super::status::{guard, kw_status};
use super::subdiv::kw_subdiv_refiner;
use super::util::{ensure_room, non_null, slice, slice_mut};
use crate::error::{Error, Result};
use crate::limits::checked_len;
use crate::subdiv::stencil::{apply_csr, StencilTable};
use crate::subdiv::Refiner;

/// `kw_subdiv_refiner_limit_stencils` component: limit positions.
pub const KW_SUBDIV_LIMIT_POSITION: u32 = 0;
/// `kw_subdiv_refiner_limit_stencils` component: first limit tangents.
pub const KW_SUBDIV_LIMIT_TANGENT1: u32 = 1;
/// `kw_subdiv_refiner_limit_stencils` component: second limit tangents.
pub const KW_SUBDIV_LIMIT_TANGENT2: u32 = 2;

/// Opaque handle to a stencil table (rows of weights on the base vertices). Immutable: safe to
/// apply from many threads at once. Create with `kw_subdiv_stencil_table_new` or
/// `kw_subdiv_limit_stencil_table_new`, release with `kw_subdiv_stencil_table_free`.
pub struct kw_subdiv_stencil_table {
    _private: [u8; 0],
}

// SAFETY: an opaque type never constructed in Rust.
unsafe impl Opaque for kw_subdiv_stencil_table {
    type Inner = Arc<StencilTable>;
    const ARGUMENT: &'static str = "table";
}

/// One limit component's stencils.
fn limit_table(r: &Refiner, component: u32) -> Result<StencilTable> {
    if component > KW_SUBDIV_LIMIT_TANGENT2 {
        return Err(Error::InvalidArgument(format!(
            "unknown limit component {component}"
        )));
    }
    let all = r.limit_stencils()?;
    Ok(match component {
        KW_SUBDIV_LIMIT_POSITION => all.positions,
        KW_SUBDIV_LIMIT_TANGENT1 => all.tangent1,
        _ => all.tangent2,
    })
}

/// The output arrays of a table, as passed by the caller.
struct Out {
    offsets: *mut u32,
    offsets_len: usize,
    indices: *mut u32,
    indices_len: usize,
    weights: *mut f64,
    weights_len: usize,
    needed_offsets: *mut usize,
    needed_entries: *mut usize,
}

impl Out {
    /// The pointer checks, done before any work: `needed_*` non-NULL, each array NULL only
    /// with length 0.
    fn check(&self) -> Result<()> {
        non_null(self.needed_offsets, "needed_offsets")?;
        non_null(self.needed_entries, "needed_entries")?;
        for (null, len, argument) in [
            (self.offsets.is_null(), self.offsets_len, "offsets"),
            (self.indices.is_null(), self.indices_len, "indices"),
            (self.weights.is_null(), self.weights_len, "weights"),
        ] {
            if null && len != 0 {
                return Err(Error::NullPointer { argument });
            }
        }
        Ok(())
    }

    /// Reports the sizes, then copies the table when every array has room.
    ///
    /// # Safety
    /// Each array writable for its length (or NULL with length 0); `needed_*` writable.
    unsafe fn write(&self, t: &StencilTable) -> Result<()> {
        let (n_off, n_ent) = (t.len() + 1, t.entries());
        // SAFETY: checked non-NULL; caller contract.
        unsafe {
            self.needed_offsets.write(n_off);
            self.needed_entries.write(n_ent);
        }
        ensure_room(self.offsets_len, n_off)?;
        ensure_room(self.indices_len, n_ent)?;
        ensure_room(self.weights_len, n_ent)?;
        // SAFETY: caller contract; lengths checked above (offsets has at least one value).
        unsafe {
            let offsets = &mut slice_mut(self.offsets, self.offsets_len, "offsets")?[..n_off];
            let (indices, weights) = if n_ent > 0 {
                (
                    &mut slice_mut(self.indices, self.indices_len, "indices")?[..n_ent],
                    &mut slice_mut(self.weights, self.weights_len, "weights")?[..n_ent],
                )
            } else {
                (&mut [][..], &mut [][..])
            };
            t.copy_into(offsets, indices, weights);
        }
        Ok(())
    }
}

/// The stencils of the vertices of `level` over the base vertices (OpenSubdiv's
/// `Far::StencilTableFactory` with factorized levels, intermediate levels not included):
/// stencil `i` has `indices[offsets[i]..offsets[i + 1]]` with the parallel `weights`.
/// Applying them to base data (`kw_subdiv_stencils_apply`) gives
/// `kw_subdiv_refiner_interpolate` of that level up to rounding. Errors:
/// `KW_STATUS_INDEX_OUT_OF_RANGE` for a level above the refined ones,
/// `KW_STATUS_BUFFER_TOO_SMALL` (sizes still reported), `KW_STATUS_SIZE_OVERFLOW` above
/// 2^32 entries.
///
/// # Safety
/// `refiner` NULL or live; each array NULL (with length 0) or writable for its length;
/// `needed_offsets` and `needed_entries` NULL or writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_subdiv_refiner_stencils(
    refiner: *const kw_subdiv_refiner,
    level: usize,
    offsets: *mut u32,
    offsets_len: usize,
    indices: *mut u32,
    indices_len: usize,
    weights: *mut f64,
    weights_len: usize,
    needed_offsets: *mut usize,
    needed_entries: *mut usize,
) -> kw_status {
    let out = Out {
        offsets,
        offsets_len,
        indices,
        indices_len,
        weights,
        weights_len,
        needed_offsets,
        needed_entries,
    };
    // SAFETY: caller contract.
    guard(|| unsafe {
        let r = shared(refiner)?;
        out.check()?;
        let table = r.stencils(level)?;
        out.write(&table)
    })
}

/// The limit stencils of the last level's vertices over the base vertices, for one
/// `component` (`KW_SUBDIV_LIMIT_*`): applied to base data they give
/// `kw_subdiv_refiner_limit` of the interpolated last level. Arrays and errors as
/// `kw_subdiv_refiner_stencils`, plus `KW_STATUS_INVALID_ARGUMENT` for an unknown component.
///
/// # Safety
/// As for `kw_subdiv_refiner_stencils`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_subdiv_refiner_limit_stencils(
    refiner: *const kw_subdiv_refiner,
    component: u32,
    offsets: *mut u32,
    offsets_len: usize,
    indices: *mut u32,
    indices_len: usize,
    weights: *mut f64,
    weights_len: usize,
    needed_offsets: *mut usize,
    needed_entries: *mut usize,
) -> kw_status {
    let out = Out {
        offsets,
        offsets_len,
        indices,
        indices_len,
        weights,
        weights_len,
        needed_offsets,
        needed_entries,
    };
    // SAFETY: caller contract.
    guard(|| unsafe {
        let r = shared(refiner)?;
        if component > KW_SUBDIV_LIMIT_TANGENT2 {
            return limit_table(r, component).map(|_| ());
        }
        out.check()?;
        out.write(&limit_table(r, component)?)
    })
}

/// Applies `stencil_count` stencils (`offsets`: stencil_count + 1 values from 0 to
/// `entry_count`, non-decreasing; `indices` below `control_vertex_count`; `weights` finite,
/// both `entry_count` long) to `src` (control_vertex_count × width values): `dst` receives
/// stencil_count × width values. Errors: `KW_STATUS_INVALID_ARGUMENT` for width 0 or
/// malformed offsets, `KW_STATUS_COUNT_MISMATCH` for wrong `src_len`, `dst_len` or a last
/// offset other than `entry_count`, `KW_STATUS_INDEX_OUT_OF_RANGE` for an index,
/// `KW_STATUS_NON_FINITE` for NaN or infinite data or weights.
///
/// # Safety
/// `offsets` NULL or readable for stencil_count + 1 values, `indices` and `weights` for
/// `entry_count` (NULL allowed when 0), `src` for `src_len`, `dst` writable for `dst_len`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn kw_subdiv_stencils_apply(
    control_vertex_count: usize,
    stencil_count: usize,
    offsets: *const u32,
    indices: *const u32,
    weights: *const f64,
    entry_count: usize,
    width: usize,
    src: *const f64,
    src_len: usize,
    dst: *mut f64,
    dst_len: usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let offsets_len = checked_len(stencil_count, 1, "offsets")?
            .checked_add(1)
            .ok_or(Error::SizeOverflow { what: "offsets" })?;
        let offsets = slice(offsets, offsets_len, "offsets")?;
        let (indices, weights) = if entry_count == 0 {
            (&[][..], &[][..])
        } else {
            (
                slice(indices, entry_count, "indices")?,
                slice(weights, entry_count, "weights")?,
            )
        };
        let src = slice(src, src_len, "src")?;
        let dst = slice_mut(dst, dst_len, "dst")?;
        apply_csr(
            control_vertex_count,
            offsets,
            indices,
            weights,
            width,
            src,
            dst,
        )
    })
}

/// Builds the stencil table of `level` (as `kw_subdiv_refiner_stencils`) into a new handle.
///
/// # Safety
/// `refiner` NULL or live; `out` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_stencil_table_new(
    refiner: *const kw_subdiv_refiner,
    level: usize,
    out: *mut *mut kw_subdiv_stencil_table,
) -> kw_status {
    // SAFETY: caller contract.
    unsafe { construct(out, || shared(refiner)?.stencils(level)) }
}

/// Builds the limit stencils of one `component` (`KW_SUBDIV_LIMIT_*`, as
/// `kw_subdiv_refiner_limit_stencils`) into a new handle.
///
/// # Safety
/// `refiner` NULL or live; `out` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_limit_stencil_table_new(
    refiner: *const kw_subdiv_refiner,
    component: u32,
    out: *mut *mut kw_subdiv_stencil_table,
) -> kw_status {
    // SAFETY: caller contract.
    unsafe { construct(out, || limit_table(shared(refiner)?, component)) }
}

/// Releases a stencil table. NULL is a no-op.
///
/// # Safety
/// `table` NULL or live, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_stencil_table_free(table: *mut kw_subdiv_stencil_table) {
    // SAFETY: caller contract.
    unsafe { free(table) }
}

/// The control vertex count (the base vertices), the stencil count and the entry count of a
/// table, written together.
///
/// # Safety
/// `table` NULL or live; the out-pointers NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_stencil_table_sizes(
    table: *const kw_subdiv_stencil_table,
    control_vertex_count: *mut usize,
    stencil_count: *mut usize,
    entry_count: *mut usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let t = shared(table)?;
        non_null(control_vertex_count, "control_vertex_count")?;
        non_null(stencil_count, "stencil_count")?;
        non_null(entry_count, "entry_count")?;
        control_vertex_count.write(t.control_vertices);
        stencil_count.write(t.len());
        entry_count.write(t.entries());
        Ok(())
    })
}

/// Copies a table's rows out: `offsets` (stencil count + 1), `indices` and `weights` (entry
/// count each). `KW_STATUS_BUFFER_TOO_SMALL` when any array is short (nothing written).
///
/// # Safety
/// `table` NULL or live; each array NULL (with length 0) or writable for its length.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_stencil_table_arrays(
    table: *const kw_subdiv_stencil_table,
    offsets: *mut u32,
    offsets_len: usize,
    indices: *mut u32,
    indices_len: usize,
    weights: *mut f64,
    weights_len: usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let t = shared(table)?;
        let (mut n_off, mut n_ent) = (0usize, 0usize);
        let out = Out {
            offsets,
            offsets_len,
            indices,
            indices_len,
            weights,
            weights_len,
            needed_offsets: &mut n_off,
            needed_entries: &mut n_ent,
        };
        out.check()?;
        out.write(t)
    })
}

/// Applies a table to `src` (control vertex count × width values): `dst` receives stencil
/// count × width values. The table is known valid, so only the data are checked: width 0
/// (`KW_STATUS_INVALID_ARGUMENT`), lengths (`KW_STATUS_COUNT_MISMATCH`), NaN or infinite
/// input (`KW_STATUS_NON_FINITE`).
///
/// # Safety
/// `table` NULL or live; `src` NULL or readable for `src_len`; `dst` NULL or writable for
/// `dst_len`.
#[no_mangle]
pub unsafe extern "C" fn kw_subdiv_stencil_table_apply(
    table: *const kw_subdiv_stencil_table,
    width: usize,
    src: *const f64,
    src_len: usize,
    dst: *mut f64,
    dst_len: usize,
) -> kw_status {
    // SAFETY: caller contract.
    guard(|| unsafe {
        let t = shared(table)?;
        let src = slice(src, src_len, "src")?;
        let dst = slice_mut(dst, dst_len, "dst")?;
        t.apply_into(width, src, dst)
    })
}
