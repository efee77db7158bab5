//! Curves. For now: B-spline and NURBS curves ([`NurbsCurve`]).

pub mod blossom;
pub mod conic;
pub mod fit;
pub mod flow;
pub mod frenet;
pub mod geometry;
pub mod nurbs;
pub mod ops;
pub mod segments;
pub mod subdivision;

pub use nurbs::NurbsCurve;
