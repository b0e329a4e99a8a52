//! drumline: dynamics of an underwater cable whose length changes in time. Start at [`api`];
//! the model is docs/model.md, the modules' floors and the public surface docs/architecture.md.

// Every `unsafe` block states why it is sound (the FFI layer in `sundials` has most of them).
#![deny(clippy::undocumented_unsafe_blocks)]
#![deny(missing_docs)]
#![warn(unreachable_pub)]

// The command line (`src/app/`) names the library as `drumline::...`, as it did when it
// was a crate of its own.
extern crate self as drumline;

pub mod api;
pub mod app;
pub mod banded;
pub mod case;
pub mod compare;
pub mod config;
pub(crate) mod estimate;
pub mod exit;
pub(crate) mod mesh;
pub mod model;
pub mod modes;
pub mod output;
pub(crate) mod parallel;
pub mod plot;
pub mod problem;
pub(crate) mod progress;
pub mod run;
pub(crate) mod signal;
pub mod solver;
pub(crate) mod stages_run;
pub mod stats;
pub mod sundials;
pub mod sweep;
pub(crate) mod work_precision;

mod short_number;

// The command line's modules (`src/app/`, its front door `app`): at the root, where
// their `crate::cli`, `crate::batch`... paths point.
#[path = "app/batch.rs"]
mod batch;
#[path = "app/cli.rs"]
mod cli;
#[path = "app/converge.rs"]
mod converge;
#[path = "app/figures/mod.rs"]
mod figures;

#[cfg(test)]
mod case_key_reference;
#[cfg(test)]
mod doc_references;
#[cfg(test)]
mod tests;
