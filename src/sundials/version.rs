//! Which SUNDIALS is linked, and the guard against linking another: `build.rs`'s, the bindings' and
//! the loaded library's versions must agree (vendor-notes.md, "The silent fallback").

use std::ffi::{c_char, c_int};

/// What `build.rs` meant to link: `"6.4.1"` (from the system headers) or `"bundled"`.
pub(crate) const EXPECTED: &str = env!("DRUMLINE_SUNDIALS_EXPECTED");

/// The version of the headers the bindings were generated from.
pub(crate) const HEADERS: Version = Version {
    major: sundials_sys::SUNDIALS_VERSION_MAJOR,
    minor: sundials_sys::SUNDIALS_VERSION_MINOR,
    patch: sundials_sys::SUNDIALS_VERSION_PATCH,
};

/// The major version `build.rs` expects (7 for the bundled copy).
const EXPECTED_MAJOR: u32 = if cfg!(drumline_sundials = "7") { 7 } else { 6 };

const _: () = assert!(
    HEADERS.major == EXPECTED_MAJOR,
    "sundials-sys generated its bindings for a different SUNDIALS major version than the \
     one build.rs found. Most likely bindgen could not parse the system headers (stddef.h \
     missing: install libclang-common-14-dev) and sundials-sys silently built its bundled \
     SUNDIALS 7 instead. See vendor-notes.md."
);

/// A SUNDIALS version number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Version {
    /// The major version (6 on Debian, 7 bundled).
    pub major: u32,
    /// The minor version.
    pub minor: u32,
    /// The patch level.
    pub patch: u32,
}

impl std::fmt::Display for Version {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}.{}", self.major, self.minor, self.patch)
    }
}

extern "C" {
    // Declared here because the sundials-sys wrapper header does not include
    // sundials_version.h. Same signature in SUNDIALS 6 and 7 (sundials_version.h); the
    // symbol is in every SUNDIALS 6 library and in libsundials_core in 7.
    fn SUNDIALSGetVersionNumber(
        major: *mut c_int,
        minor: *mut c_int,
        patch: *mut c_int,
        label: *mut c_char,
        len: c_int,
    ) -> c_int;
}

/// The version of the SUNDIALS library loaded at run time.
pub fn linked() -> Version {
    let (mut major, mut minor, mut patch) = (0, 0, 0);
    let mut label = [0 as c_char; 32];
    // SAFETY: all pointers are valid for writes; `label` has `len` bytes and SUNDIALS
    // refuses (returns -1) a label that does not fit instead of overflowing.
    let ret = unsafe {
        SUNDIALSGetVersionNumber(
            &mut major,
            &mut minor,
            &mut patch,
            label.as_mut_ptr(),
            label.len() as c_int,
        )
    };
    debug_assert_eq!(ret, 0, "SUNDIALSGetVersionNumber failed");
    Version {
        major: major as u32,
        minor: minor as u32,
        patch: patch as u32,
    }
}

/// Check that the loaded library is the one the bindings and `build.rs` were made for.
pub fn check() -> Result<Version, String> {
    let lib = linked();
    if lib != HEADERS {
        return Err(format!(
            "SUNDIALS library {lib} loaded, but the bindings were generated from the {HEADERS} \
             headers (a different libsundials on the library path?). See vendor-notes.md."
        ));
    }
    if EXPECTED != "bundled" && EXPECTED != HEADERS.to_string() {
        return Err(format!(
            "SUNDIALS {HEADERS} is linked but build.rs found {EXPECTED}: sundials-sys did not \
             use the system SUNDIALS. See vendor-notes.md."
        ));
    }
    Ok(lib)
}

/// [`check`], done once per process.
pub(crate) fn ensure() -> Result<Version, String> {
    static CHECKED: std::sync::OnceLock<Result<Version, String>> = std::sync::OnceLock::new();
    CHECKED.get_or_init(check).clone()
}
