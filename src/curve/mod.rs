//! Curves: B-spline and NURBS curves ([`NurbsCurve`]) and Bezier curves ([`BezierCurve`]).

pub mod approx;
pub mod bezier;
pub mod blossom;
pub mod conic;
mod curvature;
pub mod fit;
pub mod flow;
pub mod frenet;
pub mod geometry;
pub mod interp;
pub mod nurbs;
pub mod ops;
pub mod reparam;
pub mod segments;
pub mod subdivision;
pub mod subdivision_analysis;

pub use bezier::BezierCurve;
pub use nurbs::NurbsCurve;
