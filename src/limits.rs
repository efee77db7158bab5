//! Resource limits and checked size arithmetic. Every size that comes from a caller goes
//! through these helpers before anything is allocated, so a huge count is an error, not an
//! abort.

use crate::error::{Error, Result};

/// Highest supported B-spline / NURBS degree.
pub const MAX_DEGREE: usize = 25;
/// Highest supported Euclidean dimension of control points.
pub const MAX_DIMENSION: usize = 4;
/// Largest number of control points of one curve (keeps every derived size far from overflow).
pub const MAX_CONTROL_POINTS: usize = 1 << 28;
/// Largest derivative order accepted (results beyond it are rarely meaningful and the
/// quotient rule grows quadratically).
pub const MAX_DERIVATIVE_ORDER: usize = 64;

/// `a * b` as an element count, or [`Error::SizeOverflow`]; also checks that the byte size of
/// that many `f64` values fits in `isize` (the largest allocation Rust allows).
pub fn checked_len(a: usize, b: usize, what: &'static str) -> Result<usize> {
    let n = a.checked_mul(b).ok_or(Error::SizeOverflow { what })?;
    let bytes = n
        .checked_mul(std::mem::size_of::<f64>())
        .ok_or(Error::SizeOverflow { what })?;
    if bytes > isize::MAX as usize {
        return Err(Error::SizeOverflow { what });
    }
    Ok(n)
}

/// A zeroed `Vec<f64>` of length `n`, reporting allocation failure as an error.
pub fn try_zeroed(n: usize) -> Result<Vec<f64>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| Error::AllocationFailed {
            bytes: n.saturating_mul(std::mem::size_of::<f64>()),
        })?;
    v.resize(n, 0.0);
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checked_len_detects_overflow() {
        assert_eq!(checked_len(3, 4, "x"), Ok(12));
        assert!(matches!(
            checked_len(usize::MAX / 2, 3, "x"),
            Err(Error::SizeOverflow { .. })
        ));
        // Fits in usize as a count, but not as bytes.
        assert!(matches!(
            checked_len(usize::MAX / 8, 2, "x"),
            Err(Error::SizeOverflow { .. })
        ));
    }
}
