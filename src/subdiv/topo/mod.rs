//! Validated index topology in flat arrays (OpenSubdiv's `Vtr::Level`): faces, edges, their
//! incidences and tags. The only source of topology errors; non-manifold aware.

pub mod build;
pub mod descriptor;
mod fans;
mod fvar_check;
pub mod level;

pub(crate) use level::wrap;
pub use level::{EdgeTag, Index, Level, LocalIndex, Relation, VertexTag, MAX_FACE_SIZE};
