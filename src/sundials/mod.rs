//! The SUNDIALS integration layer: everything that talks to `sundials-sys`, and nothing
//! that knows the cable (this module imports nothing else from the crate).
//!
//! - owners, each freed exactly once on drop: [`Context`], [`SerialVector`],
//!   [`memory::Memory`], the custom [`MatrixEmbeddedSolver`];
//! - what the integrated equations must provide: [`system`] (`OdeSystem`, `DaeSystem`,
//!   the Newton solves they carry out themselves);
//! - the per-integrator trait [`Integrator`] and its three implementations [`Cvode`],
//!   [`Ida`], [`Arkode`];
//! - the shared run: [`driver::solve`] (callbacks with `catch_unwind`, the embedded
//!   linear solve and its Jacobian policy, the sampling loop), and [`failure`], why a
//!   run stopped, as data;
//! - [`version`], the guard against linking a SUNDIALS other than the one intended (see
//!   `vendor-notes.md`).

mod arkode;
mod arkode_ffi;
pub mod callback;
pub mod context;
mod cvode;
pub mod driver;
pub mod failure;
mod ida;
pub mod integrator;
pub mod linsol;
pub mod memory;
pub mod nvector;
pub mod system;
pub mod version;

pub use arkode::Arkode;
pub use context::Context;
pub use cvode::Cvode;
pub use driver::{solve, Counters, Finished, Observer, Settings, Stopped};
pub use failure::Failure;
pub use ida::Ida;
pub use integrator::Integrator;
pub use linsol::{EmbeddedSolve, MatrixEmbeddedSolver};
pub use nvector::SerialVector;
pub use system::{CallbackError, DaeSystem, NewtonPoint, NewtonSystem, OdeSystem};

/// Turn a SUNDIALS return flag into `Err` with the call's name.
pub(crate) fn check_flag(flag: std::ffi::c_int, call: &str) -> Result<(), String> {
    if flag < 0 {
        Err(format!("{call} failed with flag {flag}"))
    } else {
        Ok(())
    }
}
