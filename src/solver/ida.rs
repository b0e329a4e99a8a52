//! SUNDIALS IDA (`method = "ida"`): variable-order BDF on the implicit residual
//! `R(t, y, y') = 0` itself, the Newton systems `(dR/dy + cj dR/dy') x = b` solved through
//! the banded `K + cj C + cj^2 M` of [`FirstOrderSystem::solve_ida`]. The initial `y'` is
//! the consistent one, `(p, -M^{-1} h)`.

pub use super::sundials_run::Ida;
use super::sundials_run::{run, Call, Dae};
use super::{Solution, SolveError};
use crate::config::Method;
use crate::problem::FirstOrderSystem;
use crate::sundials;

pub(super) fn integrate(sys: &mut FirstOrderSystem, call: Call) -> Result<Solution, SolveError> {
    let residual = sundials::Ida {
        max_order: call.opts.max_order,
    };
    let (t0, y0) = (call.t0, call.y0);
    let consistent = |dae: &mut Dae| {
        let mut yp = vec![0.0; y0.len()];
        dae.0.consistent_rates(t0, y0, &mut yp).map(|()| yp)
    };
    run(Method::Ida, &residual, &mut Dae(sys), consistent, call)
}
