//! The `drumline` binary: everything lives in the library ([`drumline::cli`]).

fn main() {
    std::process::exit(drumline::cli::main());
}
