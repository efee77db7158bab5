//! Curves. For now: B-spline and NURBS curves ([`NurbsCurve`]).

pub mod blossom;
pub mod conic;
pub mod fit;
pub mod geometry;
pub mod nurbs;
pub mod ops;
pub mod segments;
pub mod subdivision;
pub mod subdivision_analysis;

pub use nurbs::NurbsCurve;
