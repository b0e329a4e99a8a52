//! The per-integrator trait: what CVODE, IDA and ARKODE do differently. Everything else (owners,
//! callbacks, linear solve, failures, sampling loop) is shared, in [`super::driver`].

use super::failure::Column;
use super::system::NewtonSystem;
use std::ffi::{c_int, c_long, c_void};
use sundials_sys::{sunrealtype, N_Vector, SUNContext, SUNLinearSolver, SUNMatrix};

/// An integrator memory (`void *` in SUNDIALS).
pub(crate) type Mem = *mut c_void;
pub(crate) type GetLong = unsafe extern "C" fn(Mem, *mut c_long) -> c_int;
pub(crate) type GetReal = unsafe extern "C" fn(Mem, *mut sunrealtype) -> c_int;
pub(crate) type SetReal = unsafe extern "C" fn(Mem, sunrealtype) -> c_int;
pub(crate) type GetInt = unsafe extern "C" fn(Mem, *mut c_int) -> c_int;

/// `CVRhsFn` = `ARKRhsFn`, without the `Option`.
pub(crate) type RhsFn = unsafe extern "C" fn(sunrealtype, N_Vector, N_Vector, *mut c_void) -> c_int;
/// `IDAResFn`, without the `Option`.
pub(crate) type ResFn =
    unsafe extern "C" fn(sunrealtype, N_Vector, N_Vector, N_Vector, *mut c_void) -> c_int;

/// `CVRootFn` = `ARKRootFn`, without the `Option`.
pub(crate) type OdeRootFn =
    unsafe extern "C" fn(sunrealtype, N_Vector, *mut sunrealtype, *mut c_void) -> c_int;
/// `IDARootFn`, without the `Option`.
pub(crate) type DaeRootFn =
    unsafe extern "C" fn(sunrealtype, N_Vector, N_Vector, *mut sunrealtype, *mut c_void) -> c_int;

/// How an integrator is given its switching functions (`*RootInit(mem, nrtfn, g)`).
#[derive(Clone, Copy)]
pub(crate) enum Roots {
    /// `CVodeRootInit`, `ARKStepRootInit`: `g(t, y, gout, user_data)`.
    Ode(
        unsafe extern "C" fn(Mem, c_int, sundials_sys::CVRootFn) -> c_int,
        OdeRootFn,
    ),
    /// `IDARootInit`: `g(t, y, yp, gout, user_data)`.
    Dae(
        unsafe extern "C" fn(Mem, c_int, sundials_sys::IDARootFn) -> c_int,
        DaeRootFn,
    ),
}

/// How an integrator's memory is made and given the system and the initial state.
#[derive(Clone, Copy)]
pub(crate) enum Create {
    /// `CVodeCreate(lmm, ctx)`, then `CVodeInit(mem, f, t0, y0)`.
    Ode {
        create: unsafe extern "C" fn(c_int, SUNContext) -> Mem,
        lmm: c_int,
        init: unsafe extern "C" fn(Mem, sundials_sys::CVRhsFn, sunrealtype, N_Vector) -> c_int,
        rhs: RhsFn,
    },
    /// `IDACreate(ctx)`, then `IDAInit(mem, res, t0, yy0, yp0)`.
    Dae {
        create: unsafe extern "C" fn(SUNContext) -> Mem,
        init: unsafe extern "C" fn(
            Mem,
            sundials_sys::IDAResFn,
            sunrealtype,
            N_Vector,
            N_Vector,
        ) -> c_int,
        residual: ResFn,
    },
    /// `ARKStepCreate(fe, fi, t0, y0, ctx)`: an implicit part `fi`, and an explicit one
    /// `fe` for ImEx (`None`: fully implicit).
    Implicit {
        create: unsafe extern "C" fn(
            sundials_sys::CVRhsFn,
            sundials_sys::CVRhsFn,
            sunrealtype,
            N_Vector,
            SUNContext,
        ) -> Mem,
        fe: Option<RhsFn>,
        fi: RhsFn,
    },
}

/// An integrator's solve call, with its one-step `itask` (one internal step per call, so
/// that the driver sees every accepted step; samples are interpolated).
#[derive(Clone, Copy)]
pub(crate) enum Advance {
    /// `CVode`, `ARKStepEvolve`: `(mem, tout, yout, &tret, itask)`.
    Ode(
        unsafe extern "C" fn(Mem, sunrealtype, N_Vector, *mut sunrealtype, c_int) -> c_int,
        c_int,
    ),
    /// `IDASolve`: `(mem, tout, &tret, yy, yp, itask)`.
    Dae(
        unsafe extern "C" fn(
            Mem,
            sunrealtype,
            *mut sunrealtype,
            N_Vector,
            N_Vector,
            c_int,
        ) -> c_int,
        c_int,
    ),
}

/// The calls every integrator has, with the same signature, under its own prefix
/// (`CVode`, `IDA`, `ARKStep`): built by [`calls!`].
#[derive(Clone, Copy)]
pub(crate) struct Calls {
    /// The prefix, for error messages (`CVodeSetMaxStep failed ...`).
    pub prefix: &'static str,
    pub sv_tolerances: unsafe extern "C" fn(Mem, sunrealtype, N_Vector) -> c_int,
    pub set_user_data: unsafe extern "C" fn(Mem, *mut c_void) -> c_int,
    pub set_linear_solver: unsafe extern "C" fn(Mem, SUNLinearSolver, SUNMatrix) -> c_int,
    pub set_stop_time: SetReal,
    pub set_init_step: SetReal,
    pub set_max_step: SetReal,
    pub get_num_steps: GetLong,
    pub get_num_err_test_fails: GetLong,
    pub get_num_nonlin_solv_iters: GetLong,
    pub get_num_nonlin_solv_conv_fails: GetLong,
    pub get_last_step: GetReal,
    pub get_dky: unsafe extern "C" fn(Mem, sunrealtype, c_int, N_Vector) -> c_int,
    pub free: unsafe extern "C" fn(*mut Mem),
    /// Which column of the flag table its return flags are in.
    pub column: Column,
    /// Creating and initialising the memory.
    pub create: Create,
    /// The solve call.
    pub advance: Advance,
    /// Root finding on the switching functions.
    pub roots: Roots,
    pub get_root_info: unsafe extern "C" fn(Mem, *mut c_int) -> c_int,
    pub set_no_inactive_root_warn: unsafe extern "C" fn(Mem) -> c_int,
    /// `*GetLastOrder` of a variable-order method (`None`: a fixed order, see
    /// [`Package::fixed_order`]).
    pub get_last_order: Option<GetInt>,
    /// SUNDIALS 6: the per-memory error handler (7 has one on the context).
    #[cfg(drumline_sundials = "6")]
    pub set_err_handler_fn:
        unsafe extern "C" fn(Mem, sundials_sys::CVErrHandlerFn, *mut c_void) -> c_int,
}

/// The [`Calls`] of the integrator whose functions are `$module::$prefix*`, with the
/// calls whose names do not follow the pattern.
macro_rules! calls {
    ($module:ident, $prefix:ident; $column:expr, $create:expr, $advance:expr, $roots:expr,
     $last_order:expr) => {
        paste::paste! {
            $crate::sundials::integrator::Calls {
                prefix: stringify!($prefix),
                column: $column,
                create: $create,
                advance: $advance,
                roots: $roots,
                get_root_info: $module::[<$prefix GetRootInfo>],
                set_no_inactive_root_warn: $module::[<$prefix SetNoInactiveRootWarn>],
                get_last_order: $last_order,
                sv_tolerances: $module::[<$prefix SVtolerances>],
                set_user_data: $module::[<$prefix SetUserData>],
                set_linear_solver: $module::[<$prefix SetLinearSolver>],
                set_stop_time: $module::[<$prefix SetStopTime>],
                set_init_step: $module::[<$prefix SetInitStep>],
                set_max_step: $module::[<$prefix SetMaxStep>],
                get_num_steps: $module::[<$prefix GetNumSteps>],
                get_num_err_test_fails: $module::[<$prefix GetNumErrTestFails>],
                get_num_nonlin_solv_iters: $module::[<$prefix GetNumNonlinSolvIters>],
                get_num_nonlin_solv_conv_fails: $module::[<$prefix GetNumNonlinSolvConvFails>],
                get_last_step: $module::[<$prefix GetLastStep>],
                get_dky: $module::[<$prefix GetDky>],
                free: $module::[<$prefix Free>],
                #[cfg(drumline_sundials = "6")]
                set_err_handler_fn: $module::[<$prefix SetErrHandlerFn>],
            }
        }
    };
}
pub(crate) use calls;

/// The Newton point as SUNDIALS hands it out (vectors it owns; `yp` NULL for an ODE).
#[derive(Debug, Clone, Copy)]
pub(crate) struct RawPoint {
    pub t: sunrealtype,
    pub gamma: sunrealtype,
    pub y: N_Vector,
    pub yp: N_Vector,
}

/// One SUNDIALS integrator for systems `S`, as the shared driver sees it.
///
/// The contract of every method (its `# Safety`): `mem` is a live memory of this
/// integrator, made as [`Calls::create`] says; the vectors
/// are live serial vectors of the system's length; no other call on `mem` is running
/// except where a method says it is called from inside one (`newton_point`).
pub(crate) trait Package<S: NewtonSystem> {
    const CALLS: Calls;
    /// Does it integrate `y'` alongside `y` (IDA)? Then the driver keeps a second vector.
    const RATES: bool = matches!(Self::CALLS.advance, Advance::Dae(..));

    /// The method's own settings (order, table, stability-limit detection).
    ///
    /// # Safety
    /// See the trait.
    unsafe fn configure(&self, mem: Mem) -> Result<(), String>;
    /// The Newton point of the nonlinear solve in progress (called from inside the
    /// linear solve).
    ///
    /// # Safety
    /// See the trait.
    unsafe fn newton_point(mem: Mem) -> RawPoint;

    /// Restart the integration at `(t, y)` after a located switch (`*ReInit`: the step
    /// history, which spans the old force law, is discarded; options and root finding are
    /// kept). `yp` is the rates vector of an integrator with [`Self::RATES`], which this
    /// sets consistent with `y` first (NULL otherwise). Returns the `*ReInit` flag.
    ///
    /// # Safety
    /// See the trait; `sys` is the system behind the memory's user data, not otherwise
    /// borrowed.
    unsafe fn restart(
        &self,
        mem: Mem,
        sys: &mut S,
        t: f64,
        y: N_Vector,
        yp: N_Vector,
        n: usize,
    ) -> Result<c_int, S::Error>;

    /// The order of a fixed-order method.
    fn fixed_order(&self) -> u32 {
        0
    }
}
