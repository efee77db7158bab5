//! Status codes, the thread-local error message and the panic boundary.

use libc::c_char;
use std::cell::RefCell;
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::error::Error;

/// Result of every fallible knotwork function. Codes are numbered in blocks and never reused:
/// 0 success; 1xx arguments, buffers and sizes; 2xx curve definitions; 3xx curve operations;
/// 4xx meshes and subdivision; 9xx internal errors.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum kw_status {
    /// Success.
    KW_STATUS_OK = 0,
    /// A required pointer argument was NULL.
    KW_STATUS_NULL_POINTER = 100,
    /// An output buffer is too small; the message (and `needed`, where the function has it)
    /// gives the size required.
    KW_STATUS_BUFFER_TOO_SMALL = 101,
    /// A count whose size in bytes would overflow, or that exceeds a resource limit.
    KW_STATUS_SIZE_OVERFLOW = 102,
    /// Memory could not be allocated.
    KW_STATUS_ALLOCATION_FAILED = 103,
    /// An argument is invalid (see the message).
    KW_STATUS_INVALID_ARGUMENT = 104,
    /// Two counts that must agree do not (e.g. weights vs control points).
    KW_STATUS_COUNT_MISMATCH = 105,
    /// NaN or infinity in knots, points or weights.
    KW_STATUS_NON_FINITE = 106,
    /// An evaluation parameter outside the domain, or NaN. Parameters are never clamped.
    KW_STATUS_PARAMETER_OUT_OF_DOMAIN = 107,
    /// A result (point or derivative) overflows double precision; nothing was written. Only
    /// input at the limits of the range (huge weight ratios, knot spacings near 1e-300) does
    /// this.
    KW_STATUS_RESULT_NOT_FINITE = 108,
    /// An index outside the valid range (the message gives index and length).
    KW_STATUS_INDEX_OUT_OF_RANGE = 109,
    /// The operation is not implemented for this input; the message says what is missing.
    KW_STATUS_UNSUPPORTED = 110,
    /// Dimension outside 1..=4.
    KW_STATUS_INVALID_DIMENSION = 200,
    /// Degree 0 or above 25.
    KW_STATUS_INVALID_DEGREE = 201,
    /// Knot count differs from control points + degree + 1.
    KW_STATUS_KNOT_COUNT_MISMATCH = 202,
    /// Fewer control points than degree + 1.
    KW_STATUS_TOO_FEW_CONTROL_POINTS = 203,
    /// Knots not non-decreasing (the message names the index).
    KW_STATUS_KNOTS_DECREASING = 204,
    /// Interior knot multiplicity above the degree, or end multiplicity above degree + 1.
    KW_STATUS_KNOT_MULTIPLICITY = 205,
    /// A weight is zero or negative.
    KW_STATUS_INVALID_WEIGHT = 206,
    /// The parametric domain has zero length.
    KW_STATUS_EMPTY_DOMAIN = 207,
    /// A tolerance is zero, negative, infinite or NaN.
    KW_STATUS_INVALID_TOLERANCE = 300,
    /// The value is not an interior knot of the curve.
    KW_STATUS_KNOT_NOT_FOUND = 301,
    /// A knot is to be removed more times than its multiplicity.
    KW_STATUS_MULTIPLICITY_EXCEEDED = 302,
    /// Two parameters (or abscissae) that must be distinct are equal.
    KW_STATUS_REPEATED_PARAMETER = 303,
    /// Two consecutive points coincide where the parameterization needs distinct points.
    KW_STATUS_COINCIDENT_POINTS = 304,
    /// More subdivision or refinement levels than the documented limit.
    KW_STATUS_TOO_MANY_LEVELS = 305,
    /// An iteration or a tolerance-driven search did not reach the requested accuracy.
    KW_STATUS_NOT_CONVERGED = 306,
    /// A linear system is singular or too ill-conditioned for a trustworthy result.
    KW_STATUS_ILL_CONDITIONED = 307,
    /// A face refers to a vertex index outside the mesh.
    KW_STATUS_FACE_VERTEX_OUT_OF_RANGE = 400,
    /// A face has fewer than three vertices.
    KW_STATUS_FACE_TOO_SMALL = 401,
    /// A vertex occurs twice in one face.
    KW_STATUS_REPEATED_FACE_VERTEX = 402,
    /// A crease names two vertices that no edge joins.
    KW_STATUS_CREASE_NOT_AN_EDGE = 403,
    /// A crease or corner sharpness is negative or NaN.
    KW_STATUS_INVALID_SHARPNESS = 404,
    /// A hole names a face outside the mesh.
    KW_STATUS_HOLE_OUT_OF_RANGE = 405,
    /// A triangle-only scheme (Loop, sqrt3, butterfly) was given another polygon.
    KW_STATUS_NON_TRIANGLE_FACE = 406,
    /// A face-varying value index is outside its channel.
    KW_STATUS_FVAR_INDEX_OUT_OF_RANGE = 407,
    /// A malformed record in a mesh file; the message gives file:line.
    KW_STATUS_PARSE_ERROR = 408,
    /// A file could not be read or written.
    KW_STATUS_IO_ERROR = 409,
    /// The face has no limit surface (a hole, a smooth boundary face under boundary
    /// interpolation none, or a Loop face next to a non-triangle).
    KW_STATUS_NO_LIMIT_SURFACE = 410,
    /// A panic was caught at the ABI boundary. Always a knotwork bug; please report it.
    KW_STATUS_PANIC = 900,
}

impl kw_status {
    /// Every status, for iteration in tests and in `kw_status_str`.
    pub const ALL: [kw_status; 40] = [
        kw_status::KW_STATUS_OK,
        kw_status::KW_STATUS_NULL_POINTER,
        kw_status::KW_STATUS_BUFFER_TOO_SMALL,
        kw_status::KW_STATUS_SIZE_OVERFLOW,
        kw_status::KW_STATUS_ALLOCATION_FAILED,
        kw_status::KW_STATUS_INVALID_ARGUMENT,
        kw_status::KW_STATUS_COUNT_MISMATCH,
        kw_status::KW_STATUS_NON_FINITE,
        kw_status::KW_STATUS_PARAMETER_OUT_OF_DOMAIN,
        kw_status::KW_STATUS_RESULT_NOT_FINITE,
        kw_status::KW_STATUS_INDEX_OUT_OF_RANGE,
        kw_status::KW_STATUS_UNSUPPORTED,
        kw_status::KW_STATUS_INVALID_DIMENSION,
        kw_status::KW_STATUS_INVALID_DEGREE,
        kw_status::KW_STATUS_KNOT_COUNT_MISMATCH,
        kw_status::KW_STATUS_TOO_FEW_CONTROL_POINTS,
        kw_status::KW_STATUS_KNOTS_DECREASING,
        kw_status::KW_STATUS_KNOT_MULTIPLICITY,
        kw_status::KW_STATUS_INVALID_WEIGHT,
        kw_status::KW_STATUS_EMPTY_DOMAIN,
        kw_status::KW_STATUS_INVALID_TOLERANCE,
        kw_status::KW_STATUS_KNOT_NOT_FOUND,
        kw_status::KW_STATUS_MULTIPLICITY_EXCEEDED,
        kw_status::KW_STATUS_REPEATED_PARAMETER,
        kw_status::KW_STATUS_COINCIDENT_POINTS,
        kw_status::KW_STATUS_TOO_MANY_LEVELS,
        kw_status::KW_STATUS_NOT_CONVERGED,
        kw_status::KW_STATUS_ILL_CONDITIONED,
        kw_status::KW_STATUS_FACE_VERTEX_OUT_OF_RANGE,
        kw_status::KW_STATUS_FACE_TOO_SMALL,
        kw_status::KW_STATUS_REPEATED_FACE_VERTEX,
        kw_status::KW_STATUS_CREASE_NOT_AN_EDGE,
        kw_status::KW_STATUS_INVALID_SHARPNESS,
        kw_status::KW_STATUS_HOLE_OUT_OF_RANGE,
        kw_status::KW_STATUS_NON_TRIANGLE_FACE,
        kw_status::KW_STATUS_FVAR_INDEX_OUT_OF_RANGE,
        kw_status::KW_STATUS_PARSE_ERROR,
        kw_status::KW_STATUS_IO_ERROR,
        kw_status::KW_STATUS_NO_LIMIT_SURFACE,
        kw_status::KW_STATUS_PANIC,
    ];

    /// The static, NUL-terminated name of the status.
    fn name(self) -> &'static str {
        use kw_status::*;
        match self {
            KW_STATUS_OK => "KW_STATUS_OK\0",
            KW_STATUS_NULL_POINTER => "KW_STATUS_NULL_POINTER\0",
            KW_STATUS_BUFFER_TOO_SMALL => "KW_STATUS_BUFFER_TOO_SMALL\0",
            KW_STATUS_SIZE_OVERFLOW => "KW_STATUS_SIZE_OVERFLOW\0",
            KW_STATUS_ALLOCATION_FAILED => "KW_STATUS_ALLOCATION_FAILED\0",
            KW_STATUS_INVALID_ARGUMENT => "KW_STATUS_INVALID_ARGUMENT\0",
            KW_STATUS_COUNT_MISMATCH => "KW_STATUS_COUNT_MISMATCH\0",
            KW_STATUS_NON_FINITE => "KW_STATUS_NON_FINITE\0",
            KW_STATUS_PARAMETER_OUT_OF_DOMAIN => "KW_STATUS_PARAMETER_OUT_OF_DOMAIN\0",
            KW_STATUS_RESULT_NOT_FINITE => "KW_STATUS_RESULT_NOT_FINITE\0",
            KW_STATUS_INDEX_OUT_OF_RANGE => "KW_STATUS_INDEX_OUT_OF_RANGE\0",
            KW_STATUS_UNSUPPORTED => "KW_STATUS_UNSUPPORTED\0",
            KW_STATUS_INVALID_DIMENSION => "KW_STATUS_INVALID_DIMENSION\0",
            KW_STATUS_INVALID_DEGREE => "KW_STATUS_INVALID_DEGREE\0",
            KW_STATUS_KNOT_COUNT_MISMATCH => "KW_STATUS_KNOT_COUNT_MISMATCH\0",
            KW_STATUS_TOO_FEW_CONTROL_POINTS => "KW_STATUS_TOO_FEW_CONTROL_POINTS\0",
            KW_STATUS_KNOTS_DECREASING => "KW_STATUS_KNOTS_DECREASING\0",
            KW_STATUS_KNOT_MULTIPLICITY => "KW_STATUS_KNOT_MULTIPLICITY\0",
            KW_STATUS_INVALID_WEIGHT => "KW_STATUS_INVALID_WEIGHT\0",
            KW_STATUS_EMPTY_DOMAIN => "KW_STATUS_EMPTY_DOMAIN\0",
            KW_STATUS_INVALID_TOLERANCE => "KW_STATUS_INVALID_TOLERANCE\0",
            KW_STATUS_KNOT_NOT_FOUND => "KW_STATUS_KNOT_NOT_FOUND\0",
            KW_STATUS_MULTIPLICITY_EXCEEDED => "KW_STATUS_MULTIPLICITY_EXCEEDED\0",
            KW_STATUS_REPEATED_PARAMETER => "KW_STATUS_REPEATED_PARAMETER\0",
            KW_STATUS_COINCIDENT_POINTS => "KW_STATUS_COINCIDENT_POINTS\0",
            KW_STATUS_TOO_MANY_LEVELS => "KW_STATUS_TOO_MANY_LEVELS\0",
            KW_STATUS_NOT_CONVERGED => "KW_STATUS_NOT_CONVERGED\0",
            KW_STATUS_ILL_CONDITIONED => "KW_STATUS_ILL_CONDITIONED\0",
            KW_STATUS_FACE_VERTEX_OUT_OF_RANGE => "KW_STATUS_FACE_VERTEX_OUT_OF_RANGE\0",
            KW_STATUS_FACE_TOO_SMALL => "KW_STATUS_FACE_TOO_SMALL\0",
            KW_STATUS_REPEATED_FACE_VERTEX => "KW_STATUS_REPEATED_FACE_VERTEX\0",
            KW_STATUS_CREASE_NOT_AN_EDGE => "KW_STATUS_CREASE_NOT_AN_EDGE\0",
            KW_STATUS_INVALID_SHARPNESS => "KW_STATUS_INVALID_SHARPNESS\0",
            KW_STATUS_HOLE_OUT_OF_RANGE => "KW_STATUS_HOLE_OUT_OF_RANGE\0",
            KW_STATUS_NON_TRIANGLE_FACE => "KW_STATUS_NON_TRIANGLE_FACE\0",
            KW_STATUS_FVAR_INDEX_OUT_OF_RANGE => "KW_STATUS_FVAR_INDEX_OUT_OF_RANGE\0",
            KW_STATUS_PARSE_ERROR => "KW_STATUS_PARSE_ERROR\0",
            KW_STATUS_IO_ERROR => "KW_STATUS_IO_ERROR\0",
            KW_STATUS_NO_LIMIT_SURFACE => "KW_STATUS_NO_LIMIT_SURFACE\0",
            KW_STATUS_PANIC => "KW_STATUS_PANIC\0",
        }
    }
}

impl From<&Error> for kw_status {
    fn from(e: &Error) -> Self {
        use kw_status::*;
        match e {
            Error::NullPointer { .. } => KW_STATUS_NULL_POINTER,
            Error::BufferTooSmall { .. } => KW_STATUS_BUFFER_TOO_SMALL,
            Error::SizeOverflow { .. } => KW_STATUS_SIZE_OVERFLOW,
            Error::AllocationFailed { .. } => KW_STATUS_ALLOCATION_FAILED,
            Error::InvalidArgument(_) => KW_STATUS_INVALID_ARGUMENT,
            Error::CountMismatch { .. } => KW_STATUS_COUNT_MISMATCH,
            Error::NonFinite { .. } => KW_STATUS_NON_FINITE,
            Error::ParameterOutOfDomain { .. } => KW_STATUS_PARAMETER_OUT_OF_DOMAIN,
            Error::ResultNotFinite { .. } => KW_STATUS_RESULT_NOT_FINITE,
            Error::InvalidDimension { .. } => KW_STATUS_INVALID_DIMENSION,
            Error::InvalidDegree { .. } => KW_STATUS_INVALID_DEGREE,
            Error::KnotCountMismatch { .. } => KW_STATUS_KNOT_COUNT_MISMATCH,
            Error::TooFewControlPoints { .. } => KW_STATUS_TOO_FEW_CONTROL_POINTS,
            Error::KnotsDecreasing { .. } => KW_STATUS_KNOTS_DECREASING,
            Error::KnotMultiplicity { .. } => KW_STATUS_KNOT_MULTIPLICITY,
            Error::InvalidWeight { .. } => KW_STATUS_INVALID_WEIGHT,
            Error::EmptyDomain { .. } => KW_STATUS_EMPTY_DOMAIN,
            Error::IndexOutOfRange { .. } => KW_STATUS_INDEX_OUT_OF_RANGE,
            Error::InvalidTolerance { .. } => KW_STATUS_INVALID_TOLERANCE,
            Error::KnotNotFound { .. } => KW_STATUS_KNOT_NOT_FOUND,
            Error::MultiplicityExceeded { .. } => KW_STATUS_MULTIPLICITY_EXCEEDED,
            Error::RepeatedParameter { .. } => KW_STATUS_REPEATED_PARAMETER,
            Error::CoincidentPoints { .. } => KW_STATUS_COINCIDENT_POINTS,
            Error::TooManyLevels { .. } => KW_STATUS_TOO_MANY_LEVELS,
            Error::NotConverged { .. } => KW_STATUS_NOT_CONVERGED,
            Error::IllConditioned { .. } => KW_STATUS_ILL_CONDITIONED,
            Error::FaceVertexOutOfRange { .. } => KW_STATUS_FACE_VERTEX_OUT_OF_RANGE,
            Error::FaceTooSmall { .. } => KW_STATUS_FACE_TOO_SMALL,
            Error::RepeatedFaceVertex { .. } => KW_STATUS_REPEATED_FACE_VERTEX,
            Error::CreaseNotAnEdge { .. } => KW_STATUS_CREASE_NOT_AN_EDGE,
            Error::InvalidSharpness { .. } => KW_STATUS_INVALID_SHARPNESS,
            Error::HoleOutOfRange { .. } => KW_STATUS_HOLE_OUT_OF_RANGE,
            Error::NonTriangleFace { .. } => KW_STATUS_NON_TRIANGLE_FACE,
            Error::FVarIndexOutOfRange { .. } => KW_STATUS_FVAR_INDEX_OUT_OF_RANGE,
            Error::Parse { .. } => KW_STATUS_PARSE_ERROR,
            Error::Io { .. } => KW_STATUS_IO_ERROR,
            Error::Unsupported(_) => KW_STATUS_UNSUPPORTED,
            Error::NoLimitSurface { .. } => KW_STATUS_NO_LIMIT_SURFACE,
        }
    }
}

thread_local! {
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

fn set_last_error(message: String) {
    LAST_ERROR.with(|m| *m.borrow_mut() = message);
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown payload".into());
    format!("internal panic caught at the C boundary (a knotwork bug): {what}")
}

/// Runs `f` inside the panic boundary and maps its result to a status, recording the message
/// of any error for `kw_last_error_message`.
pub(crate) fn guard(f: impl FnOnce() -> Result<(), Error>) -> kw_status {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => kw_status::KW_STATUS_OK,
        Ok(Err(e)) => {
            let status = kw_status::from(&e);
            set_last_error(e.to_string());
            status
        }
        Err(payload) => {
            set_last_error(panic_message(payload.as_ref()));
            kw_status::KW_STATUS_PANIC
        }
    }
}

/// Runs an infallible body inside the panic boundary, returning `fallback` if it panics.
pub(crate) fn guard_value<T>(fallback: T, f: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        set_last_error(panic_message(payload.as_ref()));
        fallback
    })
}

/// The static name of a status code (e.g. `"KW_STATUS_NULL_POINTER"`), or
/// `"KW_STATUS_UNKNOWN"` for a value that is not a status. Never NULL; do not free.
#[no_mangle]
pub extern "C" fn kw_status_str(code: i32) -> *const c_char {
    guard_value(c"KW_STATUS_UNKNOWN".as_ptr(), || {
        kw_status::ALL
            .iter()
            .find(|s| **s as i32 == code)
            .map_or("KW_STATUS_UNKNOWN\0", |s| s.name())
            .as_ptr()
            .cast()
    })
}

/// Copies the message of the most recent failed call on this thread (empty if none), with a
/// terminating NUL, into `buf`.
///
/// `*needed` (if `needed` is not NULL) receives the buffer size required, NUL included, on
/// success and on `KW_STATUS_BUFFER_TOO_SMALL`. `buf` may be NULL only when `len` is 0 (a size
/// query, answered with `KW_STATUS_BUFFER_TOO_SMALL`). Nothing is written to `buf` unless the
/// whole message fits. This call never replaces the stored message.
///
/// # Safety
/// `buf` must point to `len` writable bytes (or be NULL with `len == 0`); `needed` must be NULL
/// or point to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn kw_last_error_message(
    buf: *mut c_char,
    len: usize,
    needed: *mut usize,
) -> kw_status {
    guard_value(kw_status::KW_STATUS_PANIC, || {
        LAST_ERROR.with(|m| {
            let m = m.borrow();
            let required = m.len() + 1;
            if buf.is_null() && len != 0 {
                return kw_status::KW_STATUS_NULL_POINTER;
            }
            if !needed.is_null() {
                // SAFETY: non-NULL `needed` points to a writable size_t (caller contract).
                unsafe { *needed = required };
            }
            if len < required {
                return kw_status::KW_STATUS_BUFFER_TOO_SMALL;
            }
            // SAFETY: `buf` is non-NULL (len >= required >= 1) and has `len >= required`
            // writable bytes; the source is a live String of `required - 1` bytes.
            unsafe {
                std::ptr::copy_nonoverlapping(m.as_ptr(), buf.cast::<u8>(), m.len());
                *buf.add(m.len()) = 0;
            }
            kw_status::KW_STATUS_OK
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    #[test]
    fn every_status_has_a_distinct_name() {
        let mut names = std::collections::HashSet::new();
        for s in kw_status::ALL {
            // SAFETY: kw_status_str returns a static NUL-terminated string.
            let name = unsafe { CStr::from_ptr(kw_status_str(s as i32)) };
            assert!(name.to_str().unwrap().starts_with("KW_STATUS_"));
            assert!(names.insert(name.to_owned()));
        }
        // SAFETY: as above.
        let unknown = unsafe { CStr::from_ptr(kw_status_str(12345)) };
        assert_eq!(unknown.to_str().unwrap(), "KW_STATUS_UNKNOWN");
    }

    #[test]
    fn panics_become_status_with_message() {
        let s = guard(|| panic!("boom"));
        assert_eq!(s, kw_status::KW_STATUS_PANIC);
        let mut needed = 0usize;
        let mut buf = [0 as c_char; 256];
        // SAFETY: valid buffer and length.
        let r = unsafe { kw_last_error_message(buf.as_mut_ptr(), buf.len(), &mut needed) };
        assert_eq!(r, kw_status::KW_STATUS_OK);
        // SAFETY: written NUL-terminated above.
        let msg = unsafe { CStr::from_ptr(buf.as_ptr()) };
        assert!(msg.to_str().unwrap().contains("boom"));
        assert_eq!(needed, msg.to_bytes().len() + 1);
    }
}
