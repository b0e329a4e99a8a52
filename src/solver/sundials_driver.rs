//! What the CVODE and IDA integrators share beyond their callbacks: the pre-flight checks,
//! the optional step-size set-calls, the `Stats` shape, and the sampling loop that spends
//! one step budget over the whole run. Each integrator supplies its SUNDIALS calls through
//! a [`SundialsHandle`]; the logic around them lives here once.

use super::cvode::validate;
use super::{sample_times, FailureKind, SampleSink, Solution, SolveError, Stats};
use crate::config::SolverOptions;
use crate::problem::{EvalCounts, FirstOrderSystem};
use crate::sundials::callback::Outcome;
use crate::sundials::failure::{self, Source};
use crate::sundials::{check_flag, version, Context};
use std::ffi::{c_int, c_long, c_void};
use sundials_sys::sunrealtype;

/// One live SUNDIALS integrator memory with its solution vector(s) and user data, seen by
/// [`sample`]. A handle exists only between solver calls: the methods take `self` and
/// the solver call itself is [`SundialsHandle::advance`] (`&mut self`), so no callback can
/// be running while any other method reads the memory or the user data.
pub(super) trait SundialsHandle {
    /// The method name in errors (`SolveError::method`).
    const METHOD: &'static str;
    /// Which flag table [`failure::describe`] reads.
    const SOURCE: Source;
    /// The solver's `*_TOO_MUCH_WORK` flag, reported when the run's step budget is spent.
    const TOO_MUCH_WORK: c_int;

    /// Steps taken since the start of the run.
    fn num_steps(&self) -> c_long;
    /// The time the integrator has reached (the end of its last step).
    fn current_time(&self) -> sunrealtype;
    /// Limit the steps of the next [`SundialsHandle::advance`].
    fn set_max_num_steps(&mut self, steps: c_long);
    /// Integrate to `tout` (normal mode) into the solution vector(s); the solver writes
    /// the time reached into `t_reached`. Returns its flag.
    fn advance(&mut self, tout: sunrealtype, t_reached: &mut sunrealtype) -> c_int;
    /// Interpolate the solution vector(s) at `tout`, which lies within the last step.
    fn interpolate(&mut self, tout: sunrealtype) -> c_int;
    /// The solution vector `y`.
    fn solution(&self) -> &[f64];
    /// What the callbacks recorded (failures that outrank the flag).
    fn outcome(&mut self) -> &Outcome;
    /// The counters of the run so far.
    fn stats(&mut self) -> Stats;
    /// The last message SUNDIALS logged, taken.
    fn take_message(&self) -> Option<String>;
}

/// Report `y0` at `t0`, then the solution at each later sample time, spending at most
/// `opts.max_steps` steps over the whole run (SUNDIALS' own limit is per call).
pub(super) fn sample<H: SundialsHandle>(
    h: &mut H,
    t0: f64,
    y0: &[f64],
    opts: &SolverOptions,
    interval: f64,
    sink: &mut dyn SampleSink,
) -> Result<Solution, SolveError> {
    let mut t_reached = t0;
    for tout in sample_times(t0, opts.t_end, interval) {
        if tout > t0 {
            let steps = h.num_steps();
            let tcur = h.current_time();
            let remaining = opts.max_steps.saturating_sub(steps as u64);
            let flag = if remaining == 0 && tout > tcur {
                H::TOO_MUCH_WORK
            } else if remaining == 0 {
                // Within the last step: interpolate, as the solver itself would.
                t_reached = tout;
                h.interpolate(tout)
            } else {
                h.set_max_num_steps(remaining.min(c_long::MAX as u64) as c_long);
                h.advance(tout, &mut t_reached)
            };
            if flag < 0 {
                let message = h.take_message();
                let (kind, hint) = failure::describe(
                    H::SOURCE,
                    flag,
                    h.outcome(),
                    opts.max_steps,
                    message.as_deref(),
                );
                return Err(SolveError {
                    method: H::METHOD,
                    t: t_reached,
                    kind,
                    hint,
                    stats: h.stats(),
                });
            }
        }
        let (t, values) = if tout > t0 {
            (t_reached, h.solution())
        } else {
            (t0, y0)
        };
        if let Err(e) = sink.sample(t, values) {
            return Err(SolveError {
                method: H::METHOD,
                t,
                kind: FailureKind::Output(e.to_string()),
                hint: "Check the output directory (space, permissions).".into(),
                stats: h.stats(),
            });
        }
    }
    let stats = h.stats();
    Ok(Solution {
        t_end: t_reached,
        y_end: h.solution().to_vec(),
        stats,
    })
}

/// A failure before the first step (no counters yet).
pub(super) fn setup_error(
    method: &'static str,
    t0: f64,
    kind: FailureKind,
    hint: &str,
) -> SolveError {
    SolveError {
        method,
        t: t0,
        kind,
        hint: hint.to_string(),
        stats: Stats::default(),
    }
}

/// The linked SUNDIALS is the intended one and the inputs are ones SUNDIALS accepts.
pub(super) fn preflight(
    method: &'static str,
    sys: &FirstOrderSystem,
    t0: f64,
    y0: &[f64],
    opts: &SolverOptions,
    interval: f64,
) -> Result<(), SolveError> {
    version::ensure()
        .map_err(|e| setup_error(method, t0, FailureKind::Other(e), "Rebuild drumline."))?;
    validate(sys, t0, y0, opts, interval)
        .map_err(|e| setup_error(method, t0, FailureKind::Input(e), "Fix the case file."))
}

/// A failed set-call, with what SUNDIALS logged about it.
pub(super) fn configure_error(
    method: &'static str,
    t0: f64,
    e: String,
    ctx: &Context,
) -> SolveError {
    let msg = ctx.take_message().unwrap_or_default();
    setup_error(
        method,
        t0,
        FailureKind::Input(format!("{e}: {msg}")),
        "Check [solver].",
    )
}

/// A `*Set*(mem, value)` call of CVODE or IDA, with its name for the error.
pub(super) type Setter = (
    unsafe extern "C" fn(*mut c_void, sunrealtype) -> c_int,
    &'static str,
);

/// The stop time, and the initial and maximum step where the case sets them (0 = the
/// solver's own choice), in that order, stopping at the first failure.
///
/// # Safety
/// `mem` is a live integrator memory of the solver the setters belong to, and none of its
/// solver calls is running.
pub(super) unsafe fn set_step_limits(
    mem: *mut c_void,
    opts: &SolverOptions,
    stop_time: Setter,
    initial_step: Setter,
    max_step: Setter,
) -> Result<(), String> {
    let calls = [
        (stop_time, opts.t_end, true),
        (initial_step, opts.initial_step, opts.initial_step > 0.0),
        (max_step, opts.max_step, opts.max_step > 0.0),
    ];
    for ((set, name), value, wanted) in calls {
        if wanted {
            // SAFETY: per the contract, `mem` is live, idle and of the setter's solver.
            check_flag(unsafe { set(mem, value) }, name)?;
        }
    }
    Ok(())
}

/// The solver's own counters, as read from its memory.
pub(super) struct SolverCounters {
    pub steps: c_long,
    pub error_test_failures: c_long,
    pub nonlinear_iterations: c_long,
    pub nonlinear_convergence_failures: c_long,
    pub last_order: c_int,
    pub last_step: sunrealtype,
}

/// The solver's counters, plus the adapter's evaluation counts since `counts0`.
pub(super) fn stats_from(c: SolverCounters, sys: &FirstOrderSystem, counts0: EvalCounts) -> Stats {
    let e = sys.counts;
    Stats {
        steps: c.steps as u64,
        rejected_steps: (c.error_test_failures + c.nonlinear_convergence_failures) as u64,
        rhs_evals: e.rhs_evals - counts0.rhs_evals,
        residual_evals: e.residual_evals - counts0.residual_evals,
        jacobian_evals: e.jacobian_evals - counts0.jacobian_evals,
        linear_setups: e.linear_setups - counts0.linear_setups,
        linear_solves: e.linear_solves - counts0.linear_solves,
        nonlinear_iterations: c.nonlinear_iterations as u64,
        nonlinear_convergence_failures: c.nonlinear_convergence_failures as u64,
        error_test_failures: c.error_test_failures as u64,
        last_order: c.last_order.max(0) as u32,
        last_step: c.last_step,
        stiffness_detected: false,
    }
}
