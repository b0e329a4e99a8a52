//! SUNDIALS ARKODE (`method = "arkode"`): ARKStep, fully implicit, with an L-stable ESDIRK
//! table of order `solver.order` (3, 4 or 5; see `crate::sundials::Arkode`). The Newton
//! systems of every stage, `(I - gamma J) x = b`, are CVODE's, solved through the banded
//! `M + gamma C + gamma^2 K` of [`FirstOrderSystem::solve_cvode`].

pub use super::sundials_run::Arkode;
use super::sundials_run::{run, Call, Ode};
use super::{Solution, SolveError};
use crate::config::Method;
use crate::problem::FirstOrderSystem;
use crate::sundials;

pub(super) fn integrate(sys: &mut FirstOrderSystem, call: Call) -> Result<Solution, SolveError> {
    let esdirk = sundials::Arkode {
        order: call.opts.order,
    };
    run(
        Method::Arkode,
        &esdirk,
        &mut Ode(sys),
        |_| Ok(Vec::new()),
        call,
    )
}
