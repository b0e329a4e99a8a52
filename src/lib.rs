//! drumline: dynamics of an underwater cable whose length changes in time.
//!
//! **Start at [`api`]**: load a case (a file or TOML text) with overrides, run it in
//! memory (or into a directory) with a chosen method, and read the samples, the summary
//! and the statistics; natural modes; comparisons of methods. The same API backs the
//! Python package (`python/`, `docs/python.md`).
//!
//! The model (equations, as implemented, and the corrections to the paper of Wang, Fung
//! & Lee, J. Sound Vib. 1998) is `docs/model.md`. Layers, from the bottom:
//!
//! - [`banded`]: banded matrices and LU (all global linear algebra is banded);
//! - [`config`]: the validated description of a run (what `case` produces);
//! - [`model`]: the variable-domain finite-element cable, free of any solver type;
//! - [`problem`]: the first-order forms of a second-order model that integrators consume;
//! - [`solver`]: RK45 (in-house) and SUNDIALS CVODE / IDA behind one interface;
//! - [`case`], [`output`], [`cli`]: case files, streamed outputs, the command line.

// Every `unsafe` block states why it is sound (the FFI layer in `sundials` has most of them).
#![deny(clippy::undocumented_unsafe_blocks)]

pub mod api;
pub mod banded;
pub mod case;
pub mod cli;
pub mod compare;
pub mod config;
pub mod converge;
pub mod exit;
pub mod figures;
pub mod mesh;
pub mod model;
pub mod modes;
pub mod output;
pub mod parallel;
pub mod plot;
pub mod problem;
pub mod progress;
pub mod run;
pub mod signal;
pub mod solver;
pub mod stats;
pub mod sundials;
pub mod sweep;
pub mod work_precision;

#[cfg(test)]
mod doc_references;
