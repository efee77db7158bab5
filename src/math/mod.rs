//! Vector types (glam's double-precision vectors) used by the typed conveniences of the core;
//! the algorithms themselves work on flat `f64` arrays of any dimension up to 4.

pub use glam::{DVec2, DVec3, DVec4};

/// The coordinate axis least aligned with `v` (ties go to x, then y): crossing `v` with it
/// gives a well-conditioned perpendicular, the usual way to complete a frame around `v`.
pub fn least_aligned_axis(v: DVec3) -> DVec3 {
    let a = v.abs();
    if a.x <= a.y && a.x <= a.z {
        DVec3::X
    } else if a.y <= a.z {
        DVec3::Y
    } else {
        DVec3::Z
    }
}

pub mod banded;
pub mod eigen;
#[cfg(test)]
pub(crate) mod test_dd;
#[cfg(test)]
pub(crate) mod test_rng;

/// `binomial(n, k)` as a float, by the product formula (exact for the degrees used here).
pub fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}
