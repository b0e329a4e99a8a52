//! Time integrators: each consumes a [`FirstOrderSystem`], reports samples through a [`SampleSink`]
//! as soon as they are computed, and fills the same [`Stats`] (docs/methods.md, "The methods").

mod driver;
pub(crate) mod galpha;
pub(crate) mod hint;
pub(crate) mod rk45;
mod step_state;
mod sundials_newton;
mod sundials_run;
mod switches;

pub(crate) use step_state::StepState;
#[cfg(test)] // the checkpoint's round-trip test (src/output/checkpoint.rs) builds one
pub(crate) use step_state::{MethodMemory, Rk45Memory};
pub use sundials_newton::{DaeNewton, OdeNewton};
pub use sundials_run::{Arkode, Cvode, Ida, Imex};

use crate::config::{Method, SolverOptions};
use crate::problem::{EvalError, FirstOrderSystem};
use serde::{Deserialize, Serialize};

/// Statistics every method fills in the same way (zero where a counter does not apply).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected step attempts (error test or convergence failures).
    pub rejected_steps: u64,
    /// Right-hand-side evaluations `f(t, y)` (RK45, CVODE).
    pub rhs_evals: u64,
    /// Residual evaluations `R(t, y, y')` (IDA).
    pub residual_evals: u64,
    /// Jacobian evaluations.
    pub jacobian_evals: u64,
    /// Setups (factorisations) of the Newton matrix.
    pub linear_setups: u64,
    /// Solves with the factored Newton matrix.
    pub linear_solves: u64,
    /// Newton (nonlinear) iterations (CVODE, IDA, ARKODE).
    pub nonlinear_iterations: u64,
    /// Nonlinear convergence failures.
    pub nonlinear_convergence_failures: u64,
    /// Local error test failures.
    pub error_test_failures: u64,
    /// Order of the last step (5 for RK45).
    pub last_order: u32,
    /// Size of the last step \[s\].
    pub last_step: f64,
    /// Set when the method's stiffness detection fired.
    pub stiffness_detected: bool,
    /// Located sign changes of the problem's switching functions (one per function and
    /// crossing; [`crate::problem::SecondOrderProblem::switches`]).
    #[serde(default)]
    pub events: u64,
    /// Restarts of the integrator at located switches (one per switch time: several
    /// functions crossing together cost one) and at the problem's breakpoints.
    #[serde(default)]
    pub restarts: u64,
}

impl Stats {
    /// Copy the adapter's evaluation counters into the statistics.
    pub(crate) fn absorb_counts(&mut self, sys: &FirstOrderSystem) {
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
    fn step(&mut self, _t: f64, _state: &dyn Fn() -> StepState) -> std::io::Result<()> {
        Ok(())
    }

    /// Called with the state at `t0` and at the end of every accepted step of every method
    /// (a located switch ends a step), in increasing time, after that step's samples: for
    /// quantities observed at every step rather than only at samples (tension extremes).
    fn accepted(&mut self, _t: f64, _y: &[f64]) -> std::io::Result<()> {
        Ok(())
    }

    /// Called when switching function `index` changes sign at `t` (`rising`: it
    /// increased through zero), with the state there, before that step's
    /// [`Self::accepted`]; the integrator restarts at `t`.
    fn event(&mut self, _t: f64, _y: &[f64], _index: usize, _rising: bool) -> std::io::Result<()> {
        Ok(())
    }
}

/// Collects samples in memory (tests, comparisons).
#[derive(Debug, Default, Clone)]
pub struct Recorder {
    /// The sample times \[s\].
    pub t: Vec<f64>,
    /// The state `y = (q, p)` at each sample time.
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
pub(crate) fn sample_times(t0: f64, t_end: f64, interval: f64) -> impl Iterator<Item = f64> {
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

/// What went wrong in a run, with its data. What to try is decided by the run layer,
/// which knows the case (`crate::run`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FailureKind {
    /// A model evaluation failed in a way no smaller step can cure.
    #[error("{0}")]
    Eval(#[from] EvalError),
    /// The initial state cannot be evaluated.
    #[error("{0}")]
    Initial(EvalError),
    /// A callback panicked; the panic was caught before it crossed the FFI (its message).
    #[error("a callback panicked: {0}")]
    Panic(String),
    /// `solver.max_steps` (the value) was reached before `t_end`.
    #[error("maximum number of steps ({0}) reached")]
    TooManySteps(u64),
    /// The step size \[s\] fell below what round-off resolves.
    #[error("step size {0:.3e} s fell below the round-off limit")]
    StepTooSmall(f64),
    /// `rtol`/`atol` ask for more than machine precision.
    #[error("the requested accuracy is beyond machine precision")]
    TooMuchAccuracy,
    /// Repeated local error test failures.
    #[error("error test failed repeatedly")]
    ErrorTest {
        /// The last recoverable model error seen while the error test failed, if any.
        last_recoverable: Option<EvalError>,
    },
    /// Repeated Newton convergence failures.
    #[error("Newton iteration failed to converge repeatedly")]
    Convergence {
        /// The last recoverable model error seen while the Newton iteration failed, if any.
        last_recoverable: Option<EvalError>,
    },
    /// The linear solver failed.
    #[error("the linear solver failed")]
    LinearSolver {
        /// The last recoverable model error seen while the linear solver failed, if any.
        last_recoverable: Option<EvalError>,
    },
    /// The model failed repeatedly, each time recoverably (the last error, if any).
    #[error("{}", repeated_eval(.last_recoverable, *.flag))]
    RepeatedEval {
        /// The last recoverable model error, if any.
        last_recoverable: Option<EvalError>,
        /// The solver library's flag.
        flag: i32,
    },
    /// Writing a sample failed (the I/O error's message).
    #[error("writing a sample failed: {0}")]
    Output(String),
    /// The integrator's inputs were invalid (the reason).
    #[error("invalid solver input: {0}")]
    Input(String),
    /// The linked solver library is not the intended one.
    #[error("{0}")]
    Library(String),
    /// Creating the solver's objects failed.
    #[error("{0}")]
    Setup(String),
    /// A SUNDIALS flag this code does not name.
    #[error("SUNDIALS flag {0}")]
    Unknown(i32),
}

fn repeated_eval(last: &Option<EvalError>, flag: i32) -> String {
    match last {
        Some(e) => e.to_string(),
        None => format!("the model evaluation failed (flag {flag})"),
    }
}

/// A failed run: what, when, and the statistics up to the failure. Samples already
/// handed to the [`SampleSink`] stay where the sink put them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{method} failed at t = {t:.6e} s: {kind}")]
pub struct SolveError {
    /// The method that failed.
    pub method: Method,
    /// The time reached \[s\].
    pub t: f64,
    /// What went wrong.
    pub kind: FailureKind,
    /// The statistics up to the failure.
    pub stats: Stats,
    /// What the solver library itself last said, if anything.
    pub detail: Option<String>,
}

impl SolveError {
    /// A failure of `method` at `t` with no library detail.
    pub fn new(method: Method, t: f64, kind: FailureKind, stats: Stats) -> Self {
        Self {
            method,
            t,
            kind,
            stats,
            detail: None,
        }
    }

    /// A failure before the first step.
    pub(crate) fn at_start(method: Method, t0: f64, kind: FailureKind) -> Self {
        Self::new(method, t0, kind, Stats::default())
    }
}

/// A successful run.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The time the run ended \[s\] (`opts.t_end`).
    pub t_end: f64,
    /// The state `y = (q, p)` at `t_end`.
    pub y_end: Vec<f64>,
    /// The statistics of the whole run.
    pub stats: Stats,
}

/// The absolute tolerance of every unknown of `sys`: the `q` part (displacements, `nq`
/// entries), then the `p` part (velocities). Used by every method.
pub(crate) fn abs_tolerances(sys: &FirstOrderSystem, opts: &SolverOptions) -> Vec<f64> {
    let nq = sys.nq();
    let problem = sys.problem();
    // Each unknown takes the tolerance of its displacement component (u, v, w).
    let q = (0..nq).map(|i| opts.atol_q.of(problem.component(i), opts.rtol));
    let p = (0..nq).map(|i| opts.atol_p.of(problem.component(i), opts.rtol));
    q.chain(p).collect()
}

/// The problem's breakpoints ([`crate::problem::SecondOrderProblem::breakpoints`]) strictly
/// inside `(t0, t_end)`: where a run stops, just before each, and restarts.
pub(crate) fn breakpoints_within<'a>(sys: &FirstOrderSystem<'a>, t0: f64, t_end: f64) -> &'a [f64] {
    let all = sys.problem().breakpoints();
    let (a, b) = (
        all.partition_point(|&t| t <= t0),
        all.partition_point(|&t| t < t_end),
    );
    &all[a..b.max(a)]
}

/// The checks every method makes of the call before it starts: the initial state against
/// the system, the time span and the sampling interval. The options are not checked again:
/// they were checked once, where they were resolved (`crate::estimate::settings::resolve`,
/// or [`SolverOptions::check`] by a caller that builds them by hand). A run split into
/// meshes or stages narrows `t_end` to each part, which whole-run rules such as
/// `initial_step <= t_end` would wrongly refuse; an option out of range makes no call
/// unsound either way (SUNDIALS refuses it with a flag, reported as `FailureKind::Input`).
pub(crate) fn check_inputs(
    sys: &FirstOrderSystem,
    t0: f64,
    y0: &[f64],
    opts: &SolverOptions,
    interval: f64,
) -> Result<(), String> {
    if y0.is_empty() || y0.len() != sys.len() {
        return Err(format!(
            "the initial state has {} entries, the system {}",
            y0.len(),
            sys.len()
        ));
    }
    if !(t0.is_finite() && opts.t_end > t0) {
        return Err(format!(
            "solver.t_end = {} must exceed t0 = {t0}",
            opts.t_end
        ));
    }
    if !(interval > 0.0 && interval.is_finite()) {
        return Err(format!("output.interval = {interval} must be positive"));
    }
    Ok(())
}

/// One interface for all methods.
pub trait Integrator {
    /// Integrate from `(t0, y0)` to `opts.t_end`, sampling every `interval` (the first
    /// sample is `t0`, the last `t_end`). `opts` are trusted as checked: resolved from a
    /// case, or passed through [`SolverOptions::check`] by the caller.
    fn integrate(
        &mut self,
        sys: &mut FirstOrderSystem,
        t0: f64,
        y0: &[f64],
        opts: &SolverOptions,
        interval: f64,
        sink: &mut dyn SampleSink,
    ) -> Result<Solution, SolveError>;
    /// Does the method hand its whole step state to [`SampleSink::step`] after every
    /// accepted step, so that a checkpoint of it resumes bit for bit (RK45)? Otherwise
    /// checkpoints are taken at samples.
    fn reports_step_state(&self) -> bool {
        false
    }
}

/// The integrator for a method.
pub fn integrator_for(method: Method) -> Box<dyn Integrator> {
    match method {
        Method::Rk45 => Box::new(rk45::Rk45::new()),
        Method::Cvode => Box::new(Cvode::new()),
        Method::Ida => Box::new(Ida::new()),
        Method::Arkode => Box::new(Arkode::new()),
        Method::Imex => Box::new(Imex::new()),
        Method::Galpha => Box::new(galpha::GeneralizedAlpha::new()),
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
