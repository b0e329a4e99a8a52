//! What the example binaries share: `--help`, and bad arguments refused as `drumline` refuses them
//! (exit 2, never a panic); included by each example with `#[path = "common/mod.rs"] mod common;`.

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
