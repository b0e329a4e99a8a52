//! What the example binaries share: `--help`, and bad arguments refused as the `drumline`
//! binary refuses them (`error: ...` on stderr, exit status 2), never by a panic.
//!
//! Not an example itself (a folder without `main.rs`): each example includes it with
//! `#[path = "common/mod.rs"] mod common;`.

use drumline::exit::ExitStatus;

/// Print `usage` and exit 0 when the command line asks for help (`--help` or `-h`).
pub fn help(usage: &str) {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{}", usage.trim());
        std::process::exit(0);
    }
}

/// Refuse the command line: `error: message`, the usage, exit status 2.
// Examples that take no arguments include this module too and never refuse.
#[allow(dead_code)]
pub fn refuse(message: impl std::fmt::Display, usage: &str) -> ! {
    eprintln!("error: {message}\n\n{}", usage.trim());
    std::process::exit(ExitStatus::BadInput.code());
}
