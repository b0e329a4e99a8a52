//! SUNDIALS IDA: variable-order BDF on the implicit residual `R(t, y, y') = 0` itself, the
//! Newton systems `(dR/dy + cj dR/dy') x = b` solved through the banded
//! `K + cj C + cj^2 M` of [`FirstOrderSystem::solve_ida`] by a matrix-embedded linear
//! solver. The initial `y'` is the consistent one, `(p, -M^{-1} h)`.

use super::cvode::{fill_abs_tolerances, validate};
use super::{sample_times, FailureKind, Integrator, SampleSink, Solution, SolveError, Stats};
use crate::config::SolverOptions;
use crate::problem::{EvalCounts, EvalError, FirstOrderSystem};
use crate::sundials::callback::{wide, JacobianPolicy, Outcome};
use crate::sundials::failure::{self, Source};
use crate::sundials::nvector::{slice, slice_mut};
use crate::sundials::{
    check_flag, version, Context, EmbeddedSolve, IdaMemory, MatrixEmbeddedSolver, RawBox,
    SerialVector,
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

fn collect_stats(mem: *mut c_void, sys: &FirstOrderSystem, counts0: EvalCounts) -> Stats {
    let (mut nst, mut netf, mut nni, mut ncfn): (c_long, c_long, c_long, c_long) = (0, 0, 0, 0);
    let mut qlast: c_int = 0;
    let mut hlast: sunrealtype = 0.0;
    // SAFETY: `mem` is a live IDA memory and no IDASolve call is running.
    unsafe {
        sundials_sys::IDAGetNumSteps(mem, &mut nst);
        sundials_sys::IDAGetNumErrTestFails(mem, &mut netf);
        sundials_sys::IDAGetNumNonlinSolvIters(mem, &mut nni);
        sundials_sys::IDAGetNumNonlinSolvConvFails(mem, &mut ncfn);
        sundials_sys::IDAGetLastOrder(mem, &mut qlast);
        sundials_sys::IDAGetLastStep(mem, &mut hlast);
    }
    let c = sys.counts;
    Stats {
        steps: nst as u64,
        rejected_steps: (netf + ncfn) as u64,
        rhs_evals: c.rhs_evals - counts0.rhs_evals,
        residual_evals: c.residual_evals - counts0.residual_evals,
        jacobian_evals: c.jacobian_evals - counts0.jacobian_evals,
        linear_setups: c.linear_setups - counts0.linear_setups,
        linear_solves: c.linear_solves - counts0.linear_solves,
        nonlinear_iterations: nni as u64,
        nonlinear_convergence_failures: ncfn as u64,
        error_test_failures: netf as u64,
        last_order: qlast.max(0) as u32,
        last_step: hlast,
        stiffness_detected: false,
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
        let setup_error = |kind: FailureKind, hint: &str| SolveError {
            method: "ida",
            t: t0,
            kind,
            hint: hint.to_string(),
            stats: Stats::default(),
        };
        version::ensure().map_err(|e| setup_error(FailureKind::Other(e), "Rebuild drumline."))?;
        validate(sys, t0, y0, opts, interval)
            .map_err(|e| setup_error(FailureKind::Input(e), "Fix the case file."))?;
        let internal = |e: String| setup_error(FailureKind::Other(e), "SUNDIALS set-up failed.");

        let n = y0.len();
        let ctx = Context::new().map_err(internal)?;
        let yy = SerialVector::from_slice(&ctx, y0).map_err(internal)?;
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
        fill_abs_tolerances(atol.as_mut_slice(), opts);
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
        // user data and solver outlive `mem`; matrix-embedded means a NULL matrix.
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
                check_flag(
                    sundials_sys::IDASetStopTime(m, opts.t_end),
                    "IDASetStopTime",
                )
            })
            .and_then(|_| {
                if opts.initial_step > 0.0 {
                    check_flag(
                        sundials_sys::IDASetInitStep(m, opts.initial_step),
                        "IDASetInitStep",
                    )
                } else {
                    Ok(())
                }
            })
            .and_then(|_| {
                if opts.max_step > 0.0 {
                    check_flag(
                        sundials_sys::IDASetMaxStep(m, opts.max_step),
                        "IDASetMaxStep",
                    )
                } else {
                    Ok(())
                }
            })
        };
        if let Err(e) = configured {
            let msg = ctx.take_message().unwrap_or_default();
            return Err(setup_error(
                FailureKind::Input(format!("{e}: {msg}")),
                "Check [solver].",
            ));
        }

        let stats_now = |data: &mut RawBox<IdaData>| {
            // SAFETY: called only between IDASolve calls.
            collect_stats(m, unsafe { data.get() }.sys, counts0)
        };
        let mut t_reached = t0;
        for tout in sample_times(t0, opts.t_end, interval) {
            if tout > t0 {
                let mut steps: c_long = 0;
                let mut tcur: sunrealtype = t0;
                // SAFETY: `m` is live, no IDASolve call is running.
                unsafe {
                    sundials_sys::IDAGetNumSteps(m, &mut steps);
                    sundials_sys::IDAGetCurrentTime(m, &mut tcur);
                }
                let remaining = opts.max_steps.saturating_sub(steps as u64);
                let flag = if remaining == 0 && tout > tcur {
                    sundials_sys::IDA_TOO_MUCH_WORK
                } else if remaining == 0 {
                    // Within the last step: interpolate, as IDASolve itself would.
                    t_reached = tout;
                    // SAFETY: live vectors of length n; tout within the last step.
                    unsafe {
                        let f = sundials_sys::IDAGetDky(m, tout, 0, yy.as_raw());
                        if f < 0 {
                            f
                        } else {
                            sundials_sys::IDAGetDky(m, tout, 1, yp.as_raw())
                        }
                    }
                } else {
                    // The step budget is for the whole run; IDA's own limit is per call.
                    // SAFETY: `m` live; `yy`, `yp` live vectors IDASolve writes into; the
                    // Rust side does not touch `data` during the call.
                    unsafe {
                        sundials_sys::IDASetMaxNumSteps(
                            m,
                            remaining.min(c_long::MAX as u64) as c_long,
                        );
                        sundials_sys::IDASolve(
                            m,
                            tout,
                            &mut t_reached,
                            yy.as_raw(),
                            yp.as_raw(),
                            sundials_sys::IDA_NORMAL,
                        )
                    }
                };
                if flag < 0 {
                    // SAFETY: between IDASolve calls.
                    let outcome = &unsafe { data.get() }.outcome;
                    let message = ctx.take_message();
                    let (kind, hint) = failure::describe(
                        Source::Ida,
                        flag,
                        outcome,
                        opts.max_steps,
                        message.as_deref(),
                    );
                    let stats = stats_now(&mut data);
                    return Err(SolveError {
                        method: "ida",
                        t: t_reached,
                        kind,
                        hint,
                        stats,
                    });
                }
            }
            let (t, values) = if tout > t0 {
                (t_reached, yy.as_slice())
            } else {
                (t0, y0)
            };
            if let Err(e) = sink.sample(t, values) {
                return Err(SolveError {
                    method: "ida",
                    t,
                    kind: FailureKind::Output(e.to_string()),
                    hint: "Check the output directory (space, permissions).".into(),
                    stats: stats_now(&mut data),
                });
            }
        }
        let stats = stats_now(&mut data);
        let y_end = yy.as_slice().to_vec();
        drop(mem);
        drop(solver);
        Ok(Solution {
            t_end: t_reached,
            y_end,
            stats,
        })
    }
}
