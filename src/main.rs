//! The `drumline` binary: the command line ([`cli`]) over the library (`drumline`).
//!
//! The command line is the binary's own module, not the library's: a program that embeds
//! drumline uses the library API (`drumline::api`). `cli.rs` names the library's modules
//! as `crate::...`; the imports below make those paths resolve in the binary.

mod cli;

use drumline::{
    api, case, compare, config, converge, exit, figures, modes, output, plot, run, sweep,
    work_precision,
};

fn main() {
    std::process::exit(cli::main());
}
