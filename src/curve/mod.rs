//! Curves. For now: B-spline and NURBS curves ([`NurbsCurve`]).

pub mod approx;
pub mod blossom;
pub mod conic;
pub mod fit;
pub mod geometry;
pub mod nurbs;
pub mod ops;
pub mod reparam;
pub mod segments;
pub mod subdivision;

pub use nurbs::NurbsCurve;
