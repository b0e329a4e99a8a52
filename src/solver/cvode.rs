//! SUNDIALS CVODE (`method = "cvode"`): variable-order BDF with Newton iteration on
//! `y' = f(t, y)`, the Newton systems `(I - gamma J) x = b` solved through the banded
//! `M + gamma C + gamma^2 K` of [`FirstOrderSystem::solve_cvode`] (`O(n)` per solve,
//! `M^{-1}` never formed).

pub use super::sundials_run::Cvode;
use super::sundials_run::{run, Call, Ode};
use super::{Solution, SolveError};
use crate::config::Method;
use crate::problem::FirstOrderSystem;
use crate::sundials;

pub(super) fn integrate(sys: &mut FirstOrderSystem, call: Call) -> Result<Solution, SolveError> {
    let bdf = sundials::Cvode {
        max_order: call.opts.max_order,
        stab_lim_det: call.opts.stab_lim_det,
    };
    run(Method::Cvode, &bdf, &mut Ode(sys), |_| Ok(Vec::new()), call)
}
