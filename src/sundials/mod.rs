//! Safe owners over the `sundials-sys` bindings, one per SUNDIALS object, each freed
//! exactly once on drop: [`Context`], [`SerialVector`], [`CvodeMemory`], [`IdaMemory`] and
//! the custom [`MatrixEmbeddedSolver`]. The integrators built on them are
//! `crate::solver::cvode` and `crate::solver::ida`; `version` guards against linking a
//! SUNDIALS other than the one intended (see `vendor-notes.md`).

pub mod callback;
pub mod context;
pub mod failure;
pub mod linsol;
pub mod memory;
pub mod nvector;
pub mod version;

pub use context::Context;
pub use linsol::{EmbeddedSolve, MatrixEmbeddedSolver};
pub use memory::{CvodeMemory, IdaMemory, RawBox};
pub use nvector::SerialVector;

/// Turn a SUNDIALS return flag into `Err` with the call's name.
pub(crate) fn check_flag(flag: std::ffi::c_int, call: &str) -> Result<(), String> {
    if flag < 0 {
        Err(format!("{call} failed with flag {flag}"))
    } else {
        Ok(())
    }
}
