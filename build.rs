//! Gives the cdylib a SONAME (`libknotwork.so.<major>`) so that applications link against
//! the ABI major version, not the file name (ARCHITECTURE.md §3).
fn main() {
    let major = std::env::var("CARGO_PKG_VERSION_MAJOR").unwrap_or_else(|_| "0".into());
    let target_os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if target_os == "linux" {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libknotwork.so.{major}");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
