//! Decides which SUNDIALS this build means to link, so that the crate can check it got it
//! (vendor-notes.md); records the source commit and adds an rpath for `SUNDIALS_LIBRARY_DIR`.

use std::env;
use std::fs;
use std::path::PathBuf;

/// Hand the commit of the sources to the crate (`DRUMLINE_SOURCE_COMMIT`, for `summary.json`),
/// and rebuild when it changes: `git rev-parse HEAD`, or `unknown` when the sources are not a
/// git checkout (a tarball, a `cargo install` from a registry).
fn source_commit() {
    let git = |args: &[&str]| -> Option<String> {
        let out = std::process::Command::new("git").args(args).output().ok()?;
        let text = String::from_utf8(out.stdout).ok()?;
        (out.status.success() && !text.trim().is_empty()).then(|| text.trim().to_string())
    };
    let commit = git(&["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".to_string());
    println!("cargo:rustc-env=DRUMLINE_SOURCE_COMMIT={commit}");
    // HEAD moves with a checkout (the worktree's own HEAD), the branch it names with a
    // commit (a loose ref or, after `git gc`, packed-refs in the common directory).
    // Only files that exist: cargo reruns the script on every build for a missing one.
    let branch = git(&["symbolic-ref", "-q", "HEAD"]);
    let watched = ["HEAD", branch.as_deref().unwrap_or("HEAD"), "packed-refs"];
    for name in watched {
        if let Some(path) = git(&["rev-parse", "--git-path", name]) {
            if PathBuf::from(&path).exists() {
                println!("cargo:rerun-if-changed={path}");
            }
        }
    }
}

/// The SUNDIALS that sundials-sys 0.6.2 bundles (its `vendor/` directory).
const BUNDLED_MAJOR: u32 = 7;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(drumline_sundials, values(\"6\", \"7\"))");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=SUNDIALS_INCLUDE_DIR");
    println!("cargo:rerun-if-env-changed=SUNDIALS_LIBRARY_DIR");
    source_commit();

    if env::var_os("CARGO_FEATURE_BUNDLED_SUNDIALS").is_some() {
        println!("cargo:rustc-env=DRUMLINE_SUNDIALS_EXPECTED=bundled");
        println!("cargo:rustc-cfg=drumline_sundials=\"{BUNDLED_MAJOR}\"");
        return;
    }

    let include_dirs: Vec<PathBuf> = match env::var_os("SUNDIALS_INCLUDE_DIR") {
        Some(dir) => vec![PathBuf::from(dir)],
        None => vec![
            PathBuf::from("/usr/include"),
            PathBuf::from("/usr/local/include"),
        ],
    };
    let found = include_dirs.iter().find_map(|dir| {
        let header = dir.join("sundials").join("sundials_config.h");
        fs::read_to_string(&header).ok().map(|text| (header, text))
    });
    let Some((header, text)) = found else {
        panic!(
            "SUNDIALS headers not found (looked for sundials/sundials_config.h in {include_dirs:?}). \
             Install them (Debian: `apt-get install libsundials-dev libclang-dev \
             libclang-common-14-dev`), or point SUNDIALS_INCLUDE_DIR and SUNDIALS_LIBRARY_DIR at \
             another installation, or build the bundled copy with `--features bundled-sundials`. \
             See vendor-notes.md."
        );
    };
    println!("cargo:rerun-if-changed={}", header.display());
    let field = |name: &str| -> u32 {
        text.lines()
            .find_map(|line| {
                let mut words = line.split_whitespace();
                (words.next() == Some("#define") && words.next() == Some(name))
                    .then(|| words.next().and_then(|v| v.parse().ok()))
                    .flatten()
            })
            .unwrap_or_else(|| panic!("{} does not define {name}", header.display()))
    };
    let (major, minor, patch) = (
        field("SUNDIALS_VERSION_MAJOR"),
        field("SUNDIALS_VERSION_MINOR"),
        field("SUNDIALS_VERSION_PATCH"),
    );
    if !(6..=7).contains(&major) {
        panic!(
            "SUNDIALS {major}.{minor}.{patch} found in {}: drumline supports 6.x and 7.x \
             (see vendor-notes.md)",
            header.display()
        );
    }
    println!("cargo:rustc-env=DRUMLINE_SUNDIALS_EXPECTED={major}.{minor}.{patch}");
    println!("cargo:rustc-cfg=drumline_sundials=\"{major}\"");

    if let Some(dir) = env::var_os("SUNDIALS_LIBRARY_DIR") {
        // The shared libraries of a SUNDIALS outside the default search path must be found
        // at run time too.
        let dir = PathBuf::from(dir);
        println!("cargo:rustc-link-arg=-Wl,-rpath,{}", dir.display());
    }
}
