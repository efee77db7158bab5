//! Basis functions and the knot vectors they live on.

pub mod bspline;
pub mod intervals;
pub mod knots;

pub use knots::KnotVector;
