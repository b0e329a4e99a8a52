//! The SUNDIALS integration layer: everything that talks to `sundials-sys`, and nothing that knows
//! the cable (it imports nothing else from the crate; its structure: vendor-notes.md).

mod arkode;
mod arkode_ffi;
pub(crate) mod callback;
pub(crate) mod context;
mod cvode;
pub(crate) mod driver;
pub(crate) mod failure;
mod ida;
pub(crate) mod integrator;
pub(crate) mod linsol;
pub(crate) mod memory;
pub(crate) mod nvector;
pub(crate) mod system;
// Only `version` is public (the tests and examples check the linked library); the rest holds
// raw SUNDIALS pointers and extern tables, and the crate offers SUNDIALS through
// `crate::solver` and `crate::api`.
pub mod version;

pub(crate) use arkode::{ArkNewton, ArkodeEsdirk, ArkodeImex};
pub(crate) use context::Context;
pub(crate) use cvode::CvodeBdf;
pub(crate) use driver::{solve, Counters, Observer, Settings};
pub(crate) use failure::RunFailure;
pub(crate) use ida::IdaBdf;
pub(crate) use integrator::Package;
pub(crate) use system::{
    CallbackError, DaeSystem, ImexSystem, NewtonPoint, NewtonSystem, OdeSystem,
};

/// Turn a SUNDIALS return flag into `Err` with the call's name.
pub(crate) fn check_flag(flag: std::ffi::c_int, call: &str) -> Result<(), String> {
    if flag < 0 {
        Err(format!("{call} failed with flag {flag}"))
    } else {
        Ok(())
    }
}
