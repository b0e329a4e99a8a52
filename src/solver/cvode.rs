//! SUNDIALS CVODE: variable-order BDF with Newton iteration on `y' = f(t, y)`, the Newton
//! systems `(I - gamma J) x = b` solved through the banded `M + gamma C + gamma^2 K` of
//! [`FirstOrderSystem::solve_cvode`] by a matrix-embedded linear solver (`O(n)` per solve,
//! `M^{-1}` never formed).

use super::sundials_driver::{
    configure_error, preflight, sample, set_step_limits, setup_error, stats_from, SolverCounters,
    SundialsHandle,
};
use super::{FailureKind, Integrator, SampleSink, Solution, SolveError, Stats};
use crate::config::SolverOptions;
use crate::problem::{EvalCounts, EvalError, FirstOrderSystem};
use crate::sundials::callback::{wide, JacobianPolicy, Outcome};
use crate::sundials::failure::Source;
use crate::sundials::nvector::{slice, slice_mut};
use crate::sundials::{
    check_flag, Context, CvodeMemory, EmbeddedSolve, MatrixEmbeddedSolver, RawBox, SerialVector,
};
use std::ffi::{c_int, c_long, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;
use sundials_sys::{sunrealtype, N_Vector};

/// The CVODE integrator (no state between runs).
#[derive(Debug, Default, Clone, Copy)]
pub struct Cvode;

impl Cvode {
    pub fn new() -> Self {
        Self
    }
}

/// What the callbacks reach through the user-data pointer (one `Box`, see [`RawBox`]).
struct CvodeData<'s, 'a> {
    sys: &'s mut FirstOrderSystem<'a>,
    /// The CVODE memory (for the nonlinear-system data and counters in the solve).
    mem: *mut c_void,
    n: usize,
    outcome: Outcome,
    policy: JacobianPolicy,
}

/// `CVRhsFn`: `ydot = f(t, y)`.
unsafe extern "C" fn rhs(t: sunrealtype, y: N_Vector, ydot: N_Vector, ud: *mut c_void) -> c_int {
    // SAFETY: `ud` is the `CvodeData` given to CVodeSetUserData; CVODE runs callbacks one at
    // a time and the Rust side does not touch the data while CVode runs.
    let data = unsafe { &mut *(ud as *mut CvodeData<'_, '_>) };
    let n = data.n;
    let sys = &mut *data.sys;
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: CVODE passes two distinct serial vectors of length n.
        let (y, ydot) = unsafe { (slice(y, n), slice_mut(ydot, n)) };
        sys.rhs(t, y, ydot)
    }));
    data.outcome.code(result)
}

impl EmbeddedSolve for CvodeData<'_, '_> {
    fn vector_len(&self) -> usize {
        self.n
    }

    fn setup(&mut self) -> c_int {
        // Not called by CVLS for a matrix-embedded solver; if a SUNDIALS version does call
        // it, the Jacobian is re-evaluated at the next solve, with the then-current data.
        self.policy.invalidate();
        0
    }

    fn solve(&mut self, x: &mut [f64], b: &[f64]) -> c_int {
        let (mem, n) = (self.mem, self.n);
        let (sys, policy) = (&mut *self.sys, &mut self.policy);
        let result = catch_unwind(AssertUnwindSafe(|| -> Result<(), EvalError> {
            let (mut tcur, mut gamma, mut rl1) = (0.0, 0.0, 0.0);
            let (mut ypred, mut yn, mut fn_, mut zn1): (N_Vector, N_Vector, N_Vector, N_Vector) = (
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
            );
            let mut ud: *mut c_void = ptr::null_mut();
            let (mut steps, mut ncfn, mut netf): (c_long, c_long, c_long) = (0, 0, 0);
            // SAFETY: `mem` is the live CVODE memory running this solve; out-pointers valid.
            unsafe {
                sundials_sys::CVodeGetNonlinearSystemData(
                    mem, &mut tcur, &mut ypred, &mut yn, &mut fn_, &mut gamma, &mut rl1, &mut zn1,
                    &mut ud,
                );
                sundials_sys::CVodeGetNumSteps(mem, &mut steps);
                sundials_sys::CVodeGetNumNonlinSolvConvFails(mem, &mut ncfn);
                sundials_sys::CVodeGetNumErrTestFails(mem, &mut netf);
            }
            let failures = wide(ncfn) + wide(netf);
            if policy.needs_evaluation(wide(steps), failures) {
                policy.invalidate();
                // SAFETY: `ypred` (zn[0], the predictor at tcur) is a serial vector of
                // length n that CVODE does not modify during the linear solve.
                let y = unsafe { slice(ypred, n) };
                sys.setup_cvode(tcur, y, gamma)?;
                policy.evaluated(wide(steps), failures);
            } else if sys.cvode_gamma() != Some(gamma) {
                // The matrix is used unscaled (no 2/(1+gamrat) for this solver type): it
                // must be `I - gamma J` for the current gamma exactly.
                sys.refactor_cvode(tcur, gamma)?;
            }
            x.copy_from_slice(b);
            sys.solve_cvode(x);
            Ok(())
        }));
        self.outcome.code(result)
    }
}

/// CVODE's counters, plus the adapter's evaluation counts since `counts0`.
fn collect_stats(mem: *mut c_void, sys: &FirstOrderSystem, counts0: EvalCounts) -> Stats {
    let (mut steps, mut netf, mut nni, mut ncfn): (c_long, c_long, c_long, c_long) = (0, 0, 0, 0);
    let mut last_order: c_int = 0;
    let mut last_step: sunrealtype = 0.0;
    // SAFETY: `mem` is a live CVODE memory and no CVode call is running; out-pointers valid.
    unsafe {
        sundials_sys::CVodeGetNumSteps(mem, &mut steps);
        sundials_sys::CVodeGetNumErrTestFails(mem, &mut netf);
        sundials_sys::CVodeGetNonlinSolvStats(mem, &mut nni, &mut ncfn);
        sundials_sys::CVodeGetLastOrder(mem, &mut last_order);
        sundials_sys::CVodeGetLastStep(mem, &mut last_step);
    }
    let counters = SolverCounters {
        steps,
        error_test_failures: netf,
        nonlinear_iterations: nni,
        nonlinear_convergence_failures: ncfn,
        last_order,
        last_step,
    };
    stats_from(counters, sys, counts0)
}

/// A live CVODE run between `CVode` calls, for the shared sampling loop.
struct CvodeHandle<'h, 'c, 's, 'a> {
    ctx: &'h Context,
    mem: &'h CvodeMemory<'c>,
    y: &'h mut SerialVector<'c>,
    data: &'h mut RawBox<CvodeData<'s, 'a>>,
    counts0: EvalCounts,
}

impl SundialsHandle for CvodeHandle<'_, '_, '_, '_> {
    const METHOD: &'static str = "cvode";
    const SOURCE: Source = Source::Cvode;
    const TOO_MUCH_WORK: c_int = sundials_sys::CV_TOO_MUCH_WORK;

    fn num_steps(&self) -> c_long {
        let mut steps: c_long = 0;
        // SAFETY: the memory is live and no CVode call is running; out-pointer valid.
        unsafe { sundials_sys::CVodeGetNumSteps(self.mem.as_raw(), &mut steps) };
        steps
    }

    fn current_time(&self) -> sunrealtype {
        let mut tcur: sunrealtype = 0.0;
        // SAFETY: as in `num_steps`.
        unsafe { sundials_sys::CVodeGetCurrentTime(self.mem.as_raw(), &mut tcur) };
        tcur
    }

    fn set_max_num_steps(&mut self, steps: c_long) {
        // SAFETY: the memory is live and no CVode call is running.
        unsafe { sundials_sys::CVodeSetMaxNumSteps(self.mem.as_raw(), steps) };
    }

    fn advance(&mut self, tout: sunrealtype, t_reached: &mut sunrealtype) -> c_int {
        // SAFETY: the memory is live; `y` is a live vector of length n that CVode writes the
        // solution into, exclusively borrowed here; the callbacks' `data` outlives the call
        // and the Rust side does not touch it meanwhile (`&mut self`).
        unsafe {
            sundials_sys::CVode(
                self.mem.as_raw(),
                tout,
                self.y.as_raw(),
                t_reached,
                sundials_sys::CV_NORMAL,
            )
        }
    }

    fn interpolate(&mut self, tout: sunrealtype) -> c_int {
        // SAFETY: the memory is live and idle; `y` is a live vector of length n,
        // exclusively borrowed here; tout is within the last step.
        unsafe { sundials_sys::CVodeGetDky(self.mem.as_raw(), tout, 0, self.y.as_raw()) }
    }

    fn solution(&self) -> &[f64] {
        self.y.as_slice()
    }

    fn outcome(&mut self) -> &Outcome {
        // SAFETY: no CVode call is running (`advance` needs `&mut self`).
        &unsafe { self.data.get() }.outcome
    }

    fn stats(&mut self) -> Stats {
        // SAFETY: no CVode call is running (`advance` needs `&mut self`).
        let sys = &*unsafe { self.data.get() }.sys;
        collect_stats(self.mem.as_raw(), sys, self.counts0)
    }

    fn take_message(&self) -> Option<String> {
        self.ctx.take_message()
    }
}

/// The absolute-tolerance vector ([`super::abs_tolerances`]).
pub(crate) fn fill_abs_tolerances(atol: &mut [f64], sys: &FirstOrderSystem, opts: &SolverOptions) {
    atol.copy_from_slice(&super::abs_tolerances(sys, opts));
}

/// Refuse options SUNDIALS would reject with a less helpful message.
pub(crate) fn validate(
    sys: &FirstOrderSystem,
    t0: f64,
    y0: &[f64],
    opts: &SolverOptions,
    interval: f64,
) -> Result<(), String> {
    super::check_common_inputs(sys, y0, opts, interval)?;
    if y0.is_empty() {
        return Err("the system has no unknowns".into());
    }
    // SUNDIALS also needs finite tolerances and a positive rtol.
    for (name, v) in [("solver.rtol", opts.rtol)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{name} = {v} must be positive"));
        }
    }
    if opts.t_end.partial_cmp(&t0) != Some(std::cmp::Ordering::Greater) {
        return Err(format!(
            "solver.t_end = {} must exceed t0 = {t0}",
            opts.t_end
        ));
    }
    if !(1..=5).contains(&opts.max_order) {
        return Err(format!(
            "solver.max_order = {} must be 1..=5",
            opts.max_order
        ));
    }
    if opts.max_steps == 0 {
        return Err("solver.max_steps must be at least 1".into());
    }
    if opts.initial_step < 0.0 || opts.max_step < 0.0 {
        return Err("solver.initial_step and solver.max_step must be >= 0".into());
    }
    Ok(())
}

impl Integrator for Cvode {
    fn name(&self) -> &'static str {
        "cvode"
    }

    fn integrate(
        &mut self,
        sys: &mut FirstOrderSystem,
        t0: f64,
        y0: &[f64],
        opts: &SolverOptions,
        interval: f64,
        sink: &mut dyn SampleSink,
    ) -> Result<Solution, SolveError> {
        let counts0 = sys.counts;
        let method = "cvode";
        preflight(method, sys, t0, y0, opts, interval)?;
        let internal =
            |e: String| setup_error(method, t0, FailureKind::Other(e), "SUNDIALS set-up failed.");

        let n = y0.len();
        let ctx = Context::new().map_err(internal)?;
        let mut y = SerialVector::from_slice(&ctx, y0).map_err(internal)?;
        let mut atol = SerialVector::new(&ctx, n).map_err(internal)?;
        fill_abs_tolerances(atol.as_mut_slice(), sys, opts);
        // Declared before the memory and solver that hold its pointer: dropped after them.
        let mut data = RawBox::new(CvodeData {
            sys,
            mem: ptr::null_mut(),
            n,
            outcome: Outcome::default(),
            policy: JacobianPolicy::default(),
        });
        // SAFETY: the solver's content is the boxed data, valid until `data` drops (after
        // `solver` and `mem`); CVODE is the only one using it while CVode runs.
        let solver = unsafe { MatrixEmbeddedSolver::new(&ctx, data.as_ptr()) }.map_err(internal)?;
        // Declared last, so freed first (before the solver and data it points to).
        let mem = CvodeMemory::new_bdf(&ctx).map_err(internal)?;
        let m = mem.as_raw();
        // SAFETY: `m` is live; `y`, `atol` are live vectors of length n (CVODE copies them);
        // the user data and the linear solver outlive `mem`; a matrix-embedded solver is
        // attached with a NULL matrix, as CVLS requires; the step-limit setters are CVODE's.
        let configured = unsafe {
            (*data.as_ptr()).mem = m;
            check_flag(
                sundials_sys::CVodeInit(m, Some(rhs), t0, y.as_raw()),
                "CVodeInit",
            )
            .and_then(|_| {
                check_flag(
                    sundials_sys::CVodeSVtolerances(m, opts.rtol, atol.as_raw()),
                    "CVodeSVtolerances",
                )
            })
            .and_then(|_| {
                check_flag(
                    sundials_sys::CVodeSetUserData(m, data.as_ptr() as *mut c_void),
                    "CVodeSetUserData",
                )
            })
            .and_then(|_| {
                check_flag(
                    sundials_sys::CVodeSetLinearSolver(m, solver.as_raw(), ptr::null_mut()),
                    "CVodeSetLinearSolver",
                )
            })
            .and_then(|_| {
                check_flag(
                    sundials_sys::CVodeSetMaxOrd(m, opts.max_order as c_int),
                    "CVodeSetMaxOrd",
                )
            })
            .and_then(|_| {
                check_flag(
                    sundials_sys::CVodeSetStabLimDet(m, opts.stab_lim_det as c_int),
                    "CVodeSetStabLimDet",
                )
            })
            .and_then(|_| {
                set_step_limits(
                    m,
                    opts,
                    (sundials_sys::CVodeSetStopTime, "CVodeSetStopTime"),
                    (sundials_sys::CVodeSetInitStep, "CVodeSetInitStep"),
                    (sundials_sys::CVodeSetMaxStep, "CVodeSetMaxStep"),
                )
            })
        };
        if let Err(e) = configured {
            return Err(configure_error(method, t0, e, &ctx));
        }

        let mut handle = CvodeHandle {
            ctx: &ctx,
            mem: &mem,
            y: &mut y,
            data: &mut data,
            counts0,
        };
        let result = sample(&mut handle, t0, y0, opts, interval, sink);
        drop(mem);
        drop(solver);
        result
    }
}
