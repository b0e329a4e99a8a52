//! The `drumline` executable: `run`, `compare`, `plot`, bad input.

#[path = "../support/mod.rs"]
mod support;

mod compare;
mod input;
mod run;
