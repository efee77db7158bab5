//! Pointer and slice checks shared by every export.

use crate::error::{Error, Result};
use crate::limits::checked_len;

/// A shared slice from a C pointer and an element count, after the NULL and size checks.
///
/// # Safety
/// If non-NULL, `ptr` must point to `len` readable, initialized `f64` values that stay valid and
/// unmodified for `'a`.
pub(crate) unsafe fn slice<'a>(
    ptr: *const f64,
    len: usize,
    argument: &'static str,
) -> Result<&'a [f64]> {
    if ptr.is_null() {
        return Err(Error::NullPointer { argument });
    }
    checked_len(len, 1, argument)?;
    // SAFETY: non-NULL, caller guarantees `len` readable values, and `len * 8 <= isize::MAX`
    // was checked above.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// A mutable slice from a C pointer and an element count, after the NULL and size checks.
///
/// # Safety
/// If non-NULL, `ptr` must point to `len` writable `f64` values not aliased for `'a`.
pub(crate) unsafe fn slice_mut<'a>(
    ptr: *mut f64,
    len: usize,
    argument: &'static str,
) -> Result<&'a mut [f64]> {
    if ptr.is_null() {
        return Err(Error::NullPointer { argument });
    }
    checked_len(len, 1, argument)?;
    // SAFETY: as in `slice`, for writable memory.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, len) })
}

/// Fails with [`Error::NullPointer`] if `ptr` is NULL.
pub(crate) fn non_null<T>(ptr: *const T, argument: &'static str) -> Result<()> {
    if ptr.is_null() {
        Err(Error::NullPointer { argument })
    } else {
        Ok(())
    }
}

/// A polygon of `point_count` points of `dimension` coordinates from a C pointer (the
/// dimension itself is validated by the core; 0 is sized as 1 so that error is the one seen).
///
/// # Safety
/// If non-NULL, `points` must hold `point_count * dimension` readable doubles.
pub(crate) unsafe fn polygon<'a>(
    points: *const f64,
    point_count: usize,
    dimension: usize,
) -> Result<&'a [f64]> {
    let len = checked_len(point_count, dimension.max(1), "points")?;
    // SAFETY: caller contract.
    unsafe { slice(points, len, "points") }
}
