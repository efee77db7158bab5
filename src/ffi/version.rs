//! Version queries.

use libc::c_char;

use super::status::guard_value;

/// Major version of the library (also the SONAME suffix).
pub const KW_VERSION_MAJOR: u32 = 0;
/// Minor version.
pub const KW_VERSION_MINOR: u32 = 1;
/// Patch version.
pub const KW_VERSION_PATCH: u32 = 0;
/// ABI revision of this header. `kw_abi_version()` returns the revision of the loaded library;
/// an application should refuse to run when the two differ.
pub const KW_ABI_VERSION: u32 = 1;

const VERSION_C: &str = concat!(env!("CARGO_PKG_VERSION"), "\0");

/// The library version as a static NUL-terminated string, `"MAJOR.MINOR.PATCH"`.
#[no_mangle]
pub extern "C" fn kw_version_string() -> *const c_char {
    guard_value(std::ptr::null(), || VERSION_C.as_ptr().cast())
}

/// The ABI revision of the loaded library; compare with `KW_ABI_VERSION`.
#[no_mangle]
pub extern "C" fn kw_abi_version() -> u32 {
    guard_value(0, || KW_ABI_VERSION)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn version_constants_match_the_crate() {
        let v = format!("{KW_VERSION_MAJOR}.{KW_VERSION_MINOR}.{KW_VERSION_PATCH}");
        assert_eq!(v, env!("CARGO_PKG_VERSION"));
        // SAFETY: static NUL-terminated string.
        let s = unsafe { std::ffi::CStr::from_ptr(kw_version_string()) };
        assert_eq!(s.to_str().unwrap(), v);
        assert_eq!(kw_abi_version(), KW_ABI_VERSION);
    }
}
