//! Vector types (glam's double-precision vectors) used by the typed conveniences of the core;
//! the algorithms themselves work on flat `f64` arrays of any dimension up to 4.

pub use glam::{DVec2, DVec3, DVec4};

pub mod banded;
