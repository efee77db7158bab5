//! Curves. For now: B-spline and NURBS curves ([`NurbsCurve`]).

pub mod blossom;
pub mod nurbs;
pub mod segments;

pub use nurbs::NurbsCurve;
