//! Operations that derive a new B-spline / NURBS curve from another: knot insertion and
//! refinement, knot removal, degree elevation, splitting and Bezier decomposition, clamping,
//! reversal and reparameterization. Every operation works on the homogeneous control points,
//! so it applies to rational curves unchanged (The NURBS Book ch. 5), and returns a new,
//! validated curve; the input is never modified.

mod elevate;
mod insert;
mod nonuniform_lr;
mod remove;
mod split;
mod transform;

pub use remove::KnotRemoval;

/// Homogeneous point `i` of a flat array with stride `s`.
#[inline]
pub(crate) fn point(pts: &[f64], s: usize, i: usize) -> &[f64] {
    &pts[i * s..(i + 1) * s]
}
