//! SUNDIALS IDA: variable-order BDF on the implicit residual `R(t, y, y') = 0` itself, the
//! Newton systems `(dR/dy + cj dR/dy') x = b` solved through the banded
//! `K + cj C + cj^2 M` of [`FirstOrderSystem::solve_ida`] by a matrix-embedded linear
//! solver. The initial `y'` is the consistent one, `(p, -M^{-1} h)`.

use super::cvode::fill_abs_tolerances;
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
    check_flag, Context, EmbeddedSolve, IdaMemory, MatrixEmbeddedSolver, RawBox, SerialVector,
};
use std::ffi::{c_int, c_long, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;
use sundials_sys::{sunrealtype, N_Vector};

/// The IDA integrator (no state between runs).
#[derive(Debug, Default, Clone, Copy)]
pub struct Ida;

impl Ida {
    pub fn new() -> Self {
        Self
    }
}

/// What the callbacks reach through the user-data pointer.
struct IdaData<'s, 'a> {
    sys: &'s mut FirstOrderSystem<'a>,
    mem: *mut c_void,
    n: usize,
    outcome: Outcome,
    policy: JacobianPolicy,
}

/// `IDAResFn`: `r = R(t, y, y')`.
unsafe extern "C" fn residual(
    t: sunrealtype,
    y: N_Vector,
    yp: N_Vector,
    r: N_Vector,
    ud: *mut c_void,
) -> c_int {
    // SAFETY: `ud` is the `IdaData` given to IDASetUserData; IDA runs callbacks one at a
    // time and the Rust side does not touch the data while IDASolve runs.
    let data = unsafe { &mut *(ud as *mut IdaData<'_, '_>) };
    let n = data.n;
    let sys = &mut *data.sys;
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: IDA passes three distinct serial vectors of length n.
        let (y, yp, r) = unsafe { (slice(y, n), slice(yp, n), slice_mut(r, n)) };
        sys.residual(t, y, yp, r)
    }));
    data.outcome.code(result)
}

impl EmbeddedSolve for IdaData<'_, '_> {
    fn vector_len(&self) -> usize {
        self.n
    }

    fn setup(&mut self) -> c_int {
        // Not called by IDALS for a matrix-embedded solver (see crate::sundials::linsol).
        self.policy.invalidate();
        0
    }

    fn solve(&mut self, x: &mut [f64], b: &[f64]) -> c_int {
        let (mem, n) = (self.mem, self.n);
        let (sys, policy) = (&mut *self.sys, &mut self.policy);
        let result = catch_unwind(AssertUnwindSafe(|| -> Result<(), EvalError> {
            let (mut tcur, mut cj) = (0.0, 0.0);
            let (mut yypred, mut yppred, mut yyn, mut ypn, mut res): (
                N_Vector,
                N_Vector,
                N_Vector,
                N_Vector,
                N_Vector,
            ) = (
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
            );
            let mut ud: *mut c_void = ptr::null_mut();
            let (mut steps, mut ncfn, mut netf): (c_long, c_long, c_long) = (0, 0, 0);
            // SAFETY: `mem` is the live IDA memory running this solve; out-pointers valid.
            unsafe {
                sundials_sys::IDAGetNonlinearSystemData(
                    mem,
                    &mut tcur,
                    &mut yypred,
                    &mut yppred,
                    &mut yyn,
                    &mut ypn,
                    &mut res,
                    &mut cj,
                    &mut ud,
                );
                sundials_sys::IDAGetNumSteps(mem, &mut steps);
                sundials_sys::IDAGetNumNonlinSolvConvFails(mem, &mut ncfn);
                sundials_sys::IDAGetNumErrTestFails(mem, &mut netf);
            }
            let failures = wide(ncfn) + wide(netf);
            if policy.needs_evaluation(wide(steps), failures) {
                policy.invalidate();
                // SAFETY: the predicted y and y' are serial vectors of length n that IDA
                // does not modify during the linear solve.
                let (y, yp) = unsafe { (slice(yypred, n), slice(yppred, n)) };
                sys.setup_ida(tcur, y, yp, cj)?;
                policy.evaluated(wide(steps), failures);
            } else if sys.ida_cj() != Some(cj) {
                // Used unscaled (no 2/(1+cjratio) for this solver type): refactor for the
                // current cj exactly.
                sys.refactor_ida(tcur, cj)?;
            }
            x.copy_from_slice(b);
            sys.solve_ida(x);
            Ok(())
        }));
        self.outcome.code(result)
    }
}

/// IDA's counters, plus the adapter's evaluation counts since `counts0`.
fn collect_stats(mem: *mut c_void, sys: &FirstOrderSystem, counts0: EvalCounts) -> Stats {
    let (mut steps, mut netf, mut nni, mut ncfn): (c_long, c_long, c_long, c_long) = (0, 0, 0, 0);
    let mut last_order: c_int = 0;
    let mut last_step: sunrealtype = 0.0;
    // SAFETY: `mem` is a live IDA memory and no IDASolve call is running.
    unsafe {
        sundials_sys::IDAGetNumSteps(mem, &mut steps);
        sundials_sys::IDAGetNumErrTestFails(mem, &mut netf);
        sundials_sys::IDAGetNumNonlinSolvIters(mem, &mut nni);
        sundials_sys::IDAGetNumNonlinSolvConvFails(mem, &mut ncfn);
        sundials_sys::IDAGetLastOrder(mem, &mut last_order);
        sundials_sys::IDAGetLastStep(mem, &mut last_step);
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

/// A live IDA run between `IDASolve` calls, for the shared sampling loop.
struct IdaHandle<'h, 'c, 's, 'a> {
    ctx: &'h Context,
    mem: &'h IdaMemory<'c>,
    yy: &'h mut SerialVector<'c>,
    yp: &'h mut SerialVector<'c>,
    data: &'h mut RawBox<IdaData<'s, 'a>>,
    counts0: EvalCounts,
}

impl SundialsHandle for IdaHandle<'_, '_, '_, '_> {
    const METHOD: &'static str = "ida";
    const SOURCE: Source = Source::Ida;
    const TOO_MUCH_WORK: c_int = sundials_sys::IDA_TOO_MUCH_WORK;

    fn num_steps(&self) -> c_long {
        let mut steps: c_long = 0;
        // SAFETY: the memory is live and no IDASolve call is running; out-pointer valid.
        unsafe { sundials_sys::IDAGetNumSteps(self.mem.as_raw(), &mut steps) };
        steps
    }

    fn current_time(&self) -> sunrealtype {
        let mut tcur: sunrealtype = 0.0;
        // SAFETY: as in `num_steps`.
        unsafe { sundials_sys::IDAGetCurrentTime(self.mem.as_raw(), &mut tcur) };
        tcur
    }

    fn set_max_num_steps(&mut self, steps: c_long) {
        // SAFETY: the memory is live and no IDASolve call is running.
        unsafe { sundials_sys::IDASetMaxNumSteps(self.mem.as_raw(), steps) };
    }

    fn advance(&mut self, tout: sunrealtype, t_reached: &mut sunrealtype) -> c_int {
        // SAFETY: the memory is live; `yy`, `yp` are live vectors of length n that IDASolve
        // writes into, exclusively borrowed here; the callbacks' `data` outlives the call and
        // the Rust side does not touch it meanwhile (`&mut self`).
        unsafe {
            sundials_sys::IDASolve(
                self.mem.as_raw(),
                tout,
                t_reached,
                self.yy.as_raw(),
                self.yp.as_raw(),
                sundials_sys::IDA_NORMAL,
            )
        }
    }

    fn interpolate(&mut self, tout: sunrealtype) -> c_int {
        let m = self.mem.as_raw();
        // SAFETY: the memory is live and idle; `yy`, `yp` are live vectors of length n,
        // exclusively borrowed here; tout is within the last step.
        unsafe {
            let f = sundials_sys::IDAGetDky(m, tout, 0, self.yy.as_raw());
            if f < 0 {
                f
            } else {
                sundials_sys::IDAGetDky(m, tout, 1, self.yp.as_raw())
            }
        }
    }

    fn solution(&self) -> &[f64] {
        self.yy.as_slice()
    }

    fn outcome(&mut self) -> &Outcome {
        // SAFETY: no IDASolve call is running (`advance` needs `&mut self`).
        &unsafe { self.data.get() }.outcome
    }

    fn stats(&mut self) -> Stats {
        // SAFETY: no IDASolve call is running (`advance` needs `&mut self`).
        let sys = &*unsafe { self.data.get() }.sys;
        collect_stats(self.mem.as_raw(), sys, self.counts0)
    }

    fn take_message(&self) -> Option<String> {
        self.ctx.take_message()
    }
}

impl Integrator for Ida {
    fn name(&self) -> &'static str {
        "ida"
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
        let method = "ida";
        preflight(method, sys, t0, y0, opts, interval)?;
        let internal =
            |e: String| setup_error(method, t0, FailureKind::Other(e), "SUNDIALS set-up failed.");

        let n = y0.len();
        let ctx = Context::new().map_err(internal)?;
        let mut yy = SerialVector::from_slice(&ctx, y0).map_err(internal)?;
        let mut yp = SerialVector::new(&ctx, n).map_err(internal)?;
        sys.consistent_rates(t0, y0, yp.as_mut_slice())
            .map_err(|e| SolveError {
                method: "ida",
                t: t0,
                hint: "The initial state cannot be evaluated; check the case's initial shapes."
                    .into(),
                kind: FailureKind::Eval(e),
                stats: Stats::default(),
            })?;
        let mut atol = SerialVector::new(&ctx, n).map_err(internal)?;
        fill_abs_tolerances(atol.as_mut_slice(), sys, opts);
        // Declared before the solver and memory that hold its pointer: dropped after them.
        let mut data = RawBox::new(IdaData {
            sys,
            mem: ptr::null_mut(),
            n,
            outcome: Outcome::default(),
            policy: JacobianPolicy::default(),
        });
        // SAFETY: the content is the boxed data, valid until `data` drops (after `solver`
        // and `mem`); IDA is the only one using it while IDASolve runs.
        let solver = unsafe { MatrixEmbeddedSolver::new(&ctx, data.as_ptr()) }.map_err(internal)?;
        // Declared last, so freed first.
        let mem = IdaMemory::new(&ctx).map_err(internal)?;
        let m = mem.as_raw();
        // SAFETY: `m` is live; the vectors are live and of length n (IDA copies them); the
        // user data and solver outlive `mem`; matrix-embedded means a NULL matrix; the
        // step-limit setters are IDA's.
        let configured = unsafe {
            (*data.as_ptr()).mem = m;
            check_flag(
                sundials_sys::IDAInit(m, Some(residual), t0, yy.as_raw(), yp.as_raw()),
                "IDAInit",
            )
            .and_then(|_| {
                check_flag(
                    sundials_sys::IDASVtolerances(m, opts.rtol, atol.as_raw()),
                    "IDASVtolerances",
                )
            })
            .and_then(|_| {
                check_flag(
                    sundials_sys::IDASetUserData(m, data.as_ptr() as *mut c_void),
                    "IDASetUserData",
                )
            })
            .and_then(|_| {
                check_flag(
                    sundials_sys::IDASetLinearSolver(m, solver.as_raw(), ptr::null_mut()),
                    "IDASetLinearSolver",
                )
            })
            .and_then(|_| {
                check_flag(
                    sundials_sys::IDASetMaxOrd(m, opts.max_order as c_int),
                    "IDASetMaxOrd",
                )
            })
            .and_then(|_| {
                set_step_limits(
                    m,
                    opts,
                    (sundials_sys::IDASetStopTime, "IDASetStopTime"),
                    (sundials_sys::IDASetInitStep, "IDASetInitStep"),
                    (sundials_sys::IDASetMaxStep, "IDASetMaxStep"),
                )
            })
        };
        if let Err(e) = configured {
            return Err(configure_error(method, t0, e, &ctx));
        }

        let mut handle = IdaHandle {
            ctx: &ctx,
            mem: &mem,
            yy: &mut yy,
            yp: &mut yp,
            data: &mut data,
            counts0,
        };
        let result = sample(&mut handle, t0, y0, opts, interval, sink);
        drop(mem);
        drop(solver);
        result
    }
}
