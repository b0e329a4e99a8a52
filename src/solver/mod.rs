//! Time integrators. Every method consumes a [`FirstOrderSystem`], reports samples at the
//! requested times through a [`SampleSink`] as soon as they are computed, and fills the
//! same [`Stats`].

pub mod cvode;
pub mod ida;
pub mod rk45;
mod sundials_driver;

use crate::config::{Method, SolverOptions};
use crate::problem::{EvalError, FirstOrderSystem};
use serde::{Deserialize, Serialize};

/// Statistics every method fills in the same way (zero where a counter does not apply).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    pub steps: u64,
    pub rejected_steps: u64,
    /// Right-hand-side evaluations `f(t, y)` (RK45, CVODE).
    pub rhs_evals: u64,
    /// Residual evaluations `R(t, y, y')` (IDA).
    pub residual_evals: u64,
    pub jacobian_evals: u64,
    pub linear_setups: u64,
    pub linear_solves: u64,
    pub nonlinear_iterations: u64,
    pub nonlinear_convergence_failures: u64,
    pub error_test_failures: u64,
    /// Order of the last step (5 for RK45).
    pub last_order: u32,
    pub last_step: f64,
    /// Set when the method's stiffness detection fired.
    pub stiffness_detected: bool,
}

impl Stats {
    /// Copy the adapter's evaluation counters into the statistics.
    pub fn absorb_counts(&mut self, sys: &FirstOrderSystem) {
        let c = sys.counts;
        self.rhs_evals = c.rhs_evals;
        self.residual_evals = c.residual_evals;
        self.jacobian_evals = c.jacobian_evals;
        self.linear_setups = c.linear_setups;
        self.linear_solves = c.linear_solves;
    }
}

/// Receives the solution at the sample times, in increasing order, as it is computed.
pub trait SampleSink {
    /// Called with `t` and `y = (q, p)`. An error stops the integration.
    fn sample(&mut self, t: f64, y: &[f64]) -> std::io::Result<()>;

    /// Called by an integrator that can be resumed exactly (RK45) after every accepted
    /// step, once that step's samples are out; `state` builds what continuing from here
    /// needs (a checkpoint). An error stops the integration as a failed sample does (a
    /// stop request: [`std::io::ErrorKind::Interrupted`]).
    fn step(&mut self, _t: f64, _state: &dyn Fn() -> rk45::StepState) -> std::io::Result<()> {
        Ok(())
    }
}

/// Collects samples in memory (tests, comparisons).
#[derive(Debug, Default, Clone)]
pub struct Recorder {
    pub t: Vec<f64>,
    pub y: Vec<Vec<f64>>,
}

impl SampleSink for Recorder {
    fn sample(&mut self, t: f64, y: &[f64]) -> std::io::Result<()> {
        self.t.push(t);
        self.y.push(y.to_vec());
        Ok(())
    }
}

/// The sample times: `t0`, then the multiples `k dt` of the interval after it up to and
/// including `t_end` (the last one clipped to `t_end` exactly). Computed by
/// multiplication to avoid drift over long runs, and anchored at `t = 0` rather than at
/// `t0`, so that a run resumed at `t0 > 0` samples exactly the times of the run it
/// continues (for `t0 = 0` the two are the same).
pub fn sample_times(t0: f64, t_end: f64, interval: f64) -> impl Iterator<Item = f64> {
    let n = (t_end / interval * (1.0 + 1e-12)).floor() as u64;
    let last_is_end = (n as f64 * interval - t_end).abs() <= 1e-9 * interval;
    // The first multiple strictly after t0.
    let mut k0 = (t0 / interval).floor().max(0.0) as u64;
    while (k0 as f64) * interval <= t0 {
        k0 += 1;
    }
    let grid = (k0..=n).map(move |k| {
        if k == n && last_is_end {
            t_end
        } else {
            k as f64 * interval
        }
    });
    // The first sample is t0 itself, even for a run shorter than 1e-9 intervals.
    std::iter::once(t0)
        .chain(grid)
        .chain((!last_is_end && t_end > t0).then_some(t_end))
}

/// What went wrong in a run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FailureKind {
    #[error("{0}")]
    Eval(#[from] EvalError),
    #[error("maximum number of steps ({0}) reached")]
    TooManySteps(u64),
    #[error("step size {0:.3e} s fell below the round-off limit")]
    StepTooSmall(f64),
    #[error("error test failed repeatedly")]
    ErrorTest,
    #[error("Newton iteration failed to converge repeatedly")]
    Convergence,
    #[error("the linear solver failed")]
    LinearSolver,
    #[error("writing a sample failed: {0}")]
    Output(String),
    #[error("invalid solver input: {0}")]
    Input(String),
    #[error("{0}")]
    Other(String),
}

/// A failed run: what, when, what to try, and the statistics up to the failure.
/// Samples already handed to the [`SampleSink`] stay where the sink put them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{method} failed at t = {t:.6e} s: {kind}. {hint}")]
pub struct SolveError {
    pub method: &'static str,
    pub t: f64,
    pub kind: FailureKind,
    pub hint: String,
    pub stats: Stats,
}

/// A successful run.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    pub t_end: f64,
    pub y_end: Vec<f64>,
    pub stats: Stats,
}

/// Checks every method makes of its inputs (a validated case never fails them): the
/// initial state fits the system, and the sampling interval and absolute tolerances are
/// positive. Each method adds its own (time span, `rtol`, BDF order, ...).
pub(crate) fn check_common_inputs(
    sys: &FirstOrderSystem,
    y0: &[f64],
    opts: &SolverOptions,
    interval: f64,
) -> Result<(), String> {
    if y0.len() != sys.len() {
        return Err(format!(
            "the initial state has {} entries, the system {}",
            y0.len(),
            sys.len()
        ));
    }
    if !(interval > 0.0 && interval.is_finite()) {
        return Err(format!("output.interval = {interval} must be positive"));
    }
    for (name, v) in [
        ("solver.atol_q", opts.atol_q),
        ("solver.atol_p", opts.atol_p),
    ] {
        if v.is_nan() || v <= 0.0 {
            return Err(format!("{name} = {v} must be positive"));
        }
    }
    Ok(())
}

/// One interface for all methods.
pub trait Integrator {
    fn name(&self) -> &'static str;
    /// Integrate from `(t0, y0)` to `opts.t_end`, sampling every `interval` (the first
    /// sample is `t0`, the last `t_end`).
    fn integrate(
        &mut self,
        sys: &mut FirstOrderSystem,
        t0: f64,
        y0: &[f64],
        opts: &SolverOptions,
        interval: f64,
        sink: &mut dyn SampleSink,
    ) -> Result<Solution, SolveError>;
}

/// The integrator for a method.
pub fn integrator_for(method: Method) -> Result<Box<dyn Integrator>, String> {
    match method {
        Method::Rk45 => Ok(Box::new(rk45::Rk45::new())),
        Method::Cvode => Ok(Box::new(cvode::Cvode::new())),
        Method::Ida => Ok(Box::new(ida::Ida::new())),
    }
}

#[cfg(test)]
mod tests {
    use super::sample_times;

    #[test]
    fn sample_times_end_exactly_at_t_end() {
        let t: Vec<f64> = sample_times(0.0, 0.3, 0.1).collect();
        assert_eq!(t.len(), 4);
        assert_eq!(*t.last().unwrap(), 0.3);
        let t: Vec<f64> = sample_times(1.0, 1.0 + 1e-12, 0.1).collect();
        assert_eq!(t, vec![1.0]);
        let t: Vec<f64> = sample_times(0.0, 0.35, 0.1).collect();
        assert_eq!(t.len(), 5);
        assert_eq!(*t.last().unwrap(), 0.35);
        assert!((t[3] - 0.3).abs() < 1e-15);
        // Resumed at a sample time or between two: the same grid, bit for bit.
        let all: Vec<f64> = sample_times(0.0, 2.0, 0.01).collect();
        let from_sample: Vec<f64> = sample_times(all[37], 2.0, 0.01).collect();
        assert_eq!(from_sample, all[37..]);
        let between: Vec<f64> = sample_times(0.3751, 2.0, 0.01).collect();
        assert_eq!(between[0], 0.3751);
        assert_eq!(between[1..], all[38..]);
    }
}
