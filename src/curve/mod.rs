//! Curves. For now: B-spline and NURBS curves ([`NurbsCurve`]).

pub mod nurbs;

pub use nurbs::NurbsCurve;
