//! Opaque handles. A non-NULL handle pointer is `Box::into_raw` of what it stands for: an
//! `Arc<T>` for immutable objects (so a clone is a distinct pointer, freed on its own, sharing
//! the object), the object itself for mutable ones. The casts live here once; an export only
//! names its handle type.

use std::sync::Arc;

use super::status::{guard, kw_status};
use super::util::non_null;
use crate::error::Result;

/// A zero-sized opaque C type whose non-NULL pointers are `Box<Self::Inner>` from
/// [`into_raw`].
///
/// # Safety
/// Implement only for opaque structs that are never constructed in Rust, so that every
/// pointer of the type handed out comes from [`into_raw`].
pub(crate) unsafe trait Opaque {
    /// What the box holds.
    type Inner;
    /// Parameter name in the NULL-pointer message of a missing handle.
    const ARGUMENT: &'static str;
}

/// A new handle owning `inner`.
pub(crate) fn into_raw<H: Opaque>(inner: H::Inner) -> *mut H {
    Box::into_raw(Box::new(inner)) as *mut H
}

/// What a handle holds, after the NULL check.
///
/// # Safety
/// `ptr` must be NULL or a live handle, not written to for `'a`.
pub(crate) unsafe fn borrow<'a, H: Opaque>(ptr: *const H) -> Result<&'a H::Inner> {
    non_null(ptr, H::ARGUMENT)?;
    // SAFETY: non-NULL handles are `Box<H::Inner>` pointers made by `into_raw`.
    Ok(unsafe { &*(ptr as *const H::Inner) })
}

/// What a handle holds, mutably, after the NULL check.
///
/// # Safety
/// `ptr` must be NULL or a live handle used by nobody else for `'a`.
pub(crate) unsafe fn borrow_mut<'a, H: Opaque>(ptr: *mut H) -> Result<&'a mut H::Inner> {
    non_null(ptr, H::ARGUMENT)?;
    // SAFETY: as in `borrow`; exclusive by the caller's contract.
    Ok(unsafe { &mut *(ptr as *mut H::Inner) })
}

/// The shared object behind an `Arc` handle.
///
/// # Safety
/// As for [`borrow`].
pub(crate) unsafe fn shared<'a, H: Opaque<Inner = Arc<T>>, T>(ptr: *const H) -> Result<&'a T> {
    // SAFETY: caller contract.
    unsafe { borrow(ptr) }.map(Arc::as_ref)
}

/// Releases a handle inside the panic boundary. NULL is a no-op.
///
/// # Safety
/// `ptr` must be NULL or a live handle, not used again afterwards.
pub(crate) unsafe fn free<H: Opaque>(ptr: *mut H) {
    let _ = guard(|| {
        if !ptr.is_null() {
            // SAFETY: a live handle is a `Box<H::Inner>` from `into_raw`, freed once.
            drop(unsafe { Box::from_raw(ptr as *mut H::Inner) });
        }
        Ok(())
    });
}

/// A second handle to the same shared object in `*out`; both must be freed.
///
/// # Safety
/// `ptr` NULL or live; `out` NULL or writable.
pub(crate) unsafe fn clone_into<H: Opaque<Inner = Arc<T>>, T>(
    ptr: *const H,
    out: *mut *mut H,
) -> kw_status {
    guard(|| {
        non_null(out, "out")?;
        // SAFETY: caller contract.
        let shared = unsafe { borrow(ptr)? }.clone();
        // SAFETY: checked non-NULL, writable by contract.
        unsafe { out.write(into_raw(shared)) };
        Ok(())
    })
}

/// Writes a new handle for `value` to the (already checked) out-pointer.
///
/// # Safety
/// `out` must be non-NULL and writable.
pub(crate) unsafe fn emit<H: Opaque<Inner = Arc<T>>, T>(out: *mut *mut H, value: T) {
    // SAFETY: caller contract.
    unsafe { out.write(into_raw(Arc::new(value))) };
}

/// Checks `out`, builds the handle's content with `make` and writes the new handle.
///
/// # Safety
/// `out` NULL or writable.
pub(crate) unsafe fn create<H: Opaque>(
    out: *mut *mut H,
    make: impl FnOnce() -> Result<H::Inner>,
) -> kw_status {
    guard(|| {
        non_null(out, "out")?;
        let inner = make()?;
        // SAFETY: checked non-NULL, writable by contract.
        unsafe { out.write(into_raw(inner)) };
        Ok(())
    })
}

/// [`create`] for a shared object.
///
/// # Safety
/// `out` NULL or writable.
pub(crate) unsafe fn construct<H: Opaque<Inner = Arc<T>>, T>(
    out: *mut *mut H,
    make: impl FnOnce() -> Result<T>,
) -> kw_status {
    // SAFETY: forwarded caller contract.
    unsafe { create(out, || make().map(Arc::new)) }
}

/// Runs `op` on the object behind `input` and writes a handle to the result to `*out`
/// (`out` is checked first).
///
/// # Safety
/// `input` NULL or live; `out` NULL or writable.
pub(crate) unsafe fn unary<A, S, B, R>(
    input: *const A,
    out: *mut *mut B,
    op: impl FnOnce(&S) -> Result<R>,
) -> kw_status
where
    A: Opaque<Inner = Arc<S>>,
    B: Opaque<Inner = Arc<R>>,
{
    // SAFETY: forwarded caller contract.
    unsafe { construct(out, || op(shared(input)?)) }
}

/// Checks `left` and `right`, builds two objects with `make` and writes both handles (or
/// neither).
///
/// # Safety
/// `left`, `right` NULL or writable.
pub(crate) unsafe fn construct_pair<H: Opaque<Inner = Arc<T>>, T>(
    left: *mut *mut H,
    right: *mut *mut H,
    make: impl FnOnce() -> Result<(T, T)>,
) -> kw_status {
    guard(|| {
        non_null(left, "left")?;
        non_null(right, "right")?;
        let (l, r) = make()?;
        // SAFETY: both checked non-NULL.
        unsafe {
            emit(left, l);
            emit(right, r);
        }
        Ok(())
    })
}

/// Checks `out` and `error` (named `names.0`, `names.1`), builds an object and a measured
/// error with `make` and writes both (or neither).
///
/// # Safety
/// `out`, `error` NULL or writable.
pub(crate) unsafe fn construct_measured<H: Opaque<Inner = Arc<T>>, T>(
    out: *mut *mut H,
    error: *mut f64,
    names: (&'static str, &'static str),
    make: impl FnOnce() -> Result<(T, f64)>,
) -> kw_status {
    guard(|| {
        non_null(out, names.0)?;
        non_null(error, names.1)?;
        let (value, e) = make()?;
        // SAFETY: both checked non-NULL.
        unsafe {
            error.write(e);
            emit(out, value);
        }
        Ok(())
    })
}
