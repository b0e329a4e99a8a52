//! The command line over the library: what the `drumline` binary (`src/app/main.rs`) runs, its one
//! public item being [`main`]; a program that embeds drumline uses [`crate::api`] instead.

// The modules (`cli`: the subcommands, options and exit statuses; `figures`; `converge`;
// `batch`, the runner of many runs both use) are declared at the crate root (`src/lib.rs`),
// where their `crate::batch`, `crate::cli`... paths point; they name the library's items as
// `drumline::...`. Their tests are the library's unit tests (`cargo test --release --lib
// cli::`) and the integration tests that run the executable (`tests/cli`, `tests/paper`).

/// Run the command line on the process's arguments; the exit status.
pub fn main() -> i32 {
    crate::cli::main()
}
