//! Polygon mesh files: OBJ with OpenSubdiv's tags ([`obj`]).

pub mod obj;
#[cfg(test)]
pub(crate) mod test_shapes;

pub use obj::{scheme_from_file_name, ObjMesh};
