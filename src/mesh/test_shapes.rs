//! The shape folders the unit tests read: the suite's own (`tests/shapes`) and OpenSubdiv's
//! regression corpus (the setting `KNOTWORK_CONFORMANCE_DIR`, default
//! `../shared/conformance`), which a user's clone does not have.

use std::path::{Path, PathBuf};

/// The `.obj` files of `dir`, sorted; none when the folder is absent.
pub(crate) fn obj_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.map(|e| e.unwrap().path()).collect())
        .unwrap_or_default();
    files.retain(|p| p.extension().is_some_and(|e| e == "obj"));
    files.sort();
    files
}

/// The suite's own shapes.
pub(crate) fn own_shapes() -> Vec<PathBuf> {
    obj_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/shapes"))
}

/// The corpus shapes; none, with a line saying the corpus run is skipped, when the folder is
/// absent.
pub(crate) fn corpus_shapes() -> Vec<PathBuf> {
    let dir = std::env::var_os("KNOTWORK_CONFORMANCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/conformance"));
    let files = obj_files(&dir.join("shapes"));
    if files.is_empty() {
        println!("corpus not found, skipped ({})", dir.display());
    }
    files
}
