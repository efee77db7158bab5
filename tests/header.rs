//! The checked-in C header must equal what cbindgen generates from `src/ffi`.
//! `KNOTWORK_BLESS=1 cargo test --test header` rewrites it after an intended ABI change.

use std::path::Path;

#[test]
fn header_matches_generated() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(root.join("src/ffi/mod.rs"))
        .generate()
        .expect("cbindgen failed");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let path = root.join("include/knotwork.h");
    if std::env::var_os("KNOTWORK_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let checked_in = std::fs::read(&path).unwrap_or_default();
    assert!(
        checked_in == generated,
        "include/knotwork.h is out of date with src/ffi; regenerate with \
         `KNOTWORK_BLESS=1 cargo test --test header` and review the diff"
    );
}
