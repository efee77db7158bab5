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

/// Fails with [`Error::InvalidDimension`] unless `dimension` is in `1..=MAX_DIMENSION`.
pub fn check_dimension(dimension: usize) -> Result<()> {
    if dimension == 0 || dimension > MAX_DIMENSION {
        return Err(Error::InvalidDimension { dimension });
    }
    Ok(())
}

/// The number of points of `dimension` coordinates in the flat array `coords`, after
/// [`check_dimension`]; [`Error::CountMismatch`] naming `what` when `coords` does not hold a
/// whole number of points.
pub fn point_count(coords: &[f64], dimension: usize, what: &'static str) -> Result<usize> {
    check_dimension(dimension)?;
    if coords.len() % dimension != 0 {
        return Err(Error::CountMismatch {
            what,
            expected: coords.len().next_multiple_of(dimension),
            found: coords.len(),
        });
    }
    Ok(coords.len() / dimension)
}

/// Fails with [`Error::BufferTooSmall`] when an output of `provided` values cannot hold
/// `needed`; checked before anything is written, so a short buffer is left untouched.
pub fn ensure_room(provided: usize, needed: usize) -> Result<()> {
    if provided < needed {
        return Err(Error::BufferTooSmall { needed, provided });
    }
    Ok(())
}

/// A zeroed `Vec<f64>` of length `n`, reporting a size beyond the machine's memory (or an
/// allocation failure) as an error. The zeroes come from a zeroed allocation, not a pass of
/// writes, so fresh pages fault in where the values are first written (in parallel, for the
/// callers that fill them in parallel).
pub fn try_zeroed(n: usize) -> Result<Vec<f64>> {
    let bytes = n.saturating_mul(std::mem::size_of::<f64>());
    if bytes > memory_budget(isize::MAX as usize) {
        return Err(Error::AllocationFailed { bytes });
    }
    Ok(vec![0.0; n])
}

/// The memory a single result may take: the machine's physical memory where it can be read
/// (`/proc/meminfo` on Linux), else `fallback`, and never more than `fallback`. Sizes are
/// checked against it before allocating, so an oversized request is an error, not an abort.
pub fn memory_budget(fallback: usize) -> usize {
    static TOTAL: std::sync::OnceLock<Option<usize>> = std::sync::OnceLock::new();
    let total = *TOTAL.get_or_init(|| {
        let text = std::fs::read_to_string("/proc/meminfo").ok()?;
        let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
        let kib: usize = line.split_whitespace().nth(1)?.parse().ok()?;
        kib.checked_mul(1024)
    });
    total.map_or(fallback, |t| t.min(fallback))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_count_checks_dimension_then_whole_points() {
        assert_eq!(point_count(&[0.0; 6], 3, "x"), Ok(2));
        assert_eq!(point_count(&[], 4, "x"), Ok(0));
        assert_eq!(
            point_count(&[0.0; 6], 0, "x"),
            Err(Error::InvalidDimension { dimension: 0 })
        );
        assert_eq!(
            point_count(&[0.0; 6], MAX_DIMENSION + 1, "x"),
            Err(Error::InvalidDimension { dimension: 5 })
        );
        assert_eq!(
            point_count(&[0.0; 7], 3, "x"),
            Err(Error::CountMismatch {
                what: "x",
                expected: 9,
                found: 7
            })
        );
    }

    #[test]
    fn ensure_room_compares_provided_with_needed() {
        assert_eq!(ensure_room(3, 3), Ok(()));
        assert_eq!(
            ensure_room(2, 3),
            Err(Error::BufferTooSmall {
                needed: 3,
                provided: 2
            })
        );
    }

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
