//! ARKODE's ARKStep, fully implicit with an ESDIRK table ([`ArkodeEsdirk`]) or as its additive
//! ImEx pair ([`ArkodeImex`]), with the Newton settings of [`ArkNewton`] (docs/methods.md).

use super::arkode_ffi as ark;
use super::check_flag;
use super::driver::{imex_explicit, imex_implicit, ode_rhs, ode_root};
use super::failure::Column;
use super::integrator::{calls, Advance, Calls, Create, Mem, Package, RawPoint, Roots};
use super::system::{ImexSystem, OdeSystem};
use std::ffi::{c_int, c_void};
use std::ptr;
use sundials_sys::N_Vector;

/// ARKStep's Newton settings (the same for both packages).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ArkNewton {
    /// `ARK*SetDeduceImplicitRhs`: after a stage's Newton solve, take `fi` at the stage
    /// from the solve itself (`(z - sdata) / gamma`) instead of evaluating it again: one
    /// right-hand side fewer per implicit stage, at the Newton tolerance's accuracy.
    pub deduce_implicit_rhs: bool,
    /// `ARK*SetNonlinConvCoef`: the Newton iteration stops when its estimated error is
    /// below this fraction of the local error test's weight (ARKODE's default 0.1).
    pub convergence_coefficient: f64,
}

impl ArkNewton {
    /// The settings drumline uses, measured (BENCHMARKS.md, "ARKODE Newton settings and
    /// IMEX"): the deduced RHS saves 23-29 % of the evaluations on `heave-600s` and Fig. 6
    /// at unchanged errors, and on the undamped EA = 1e8 cable it costs 3-12x the error at
    /// one rtol but is cheaper at equal error. The coefficient stays ARKODE's 0.1: 0.3
    /// saved 2-10 % alone, but with the deduced RHS it made the stiff cable's error 10x
    /// worse again (the deduced stage derivative `(z - sdata) / gamma` carries the Newton
    /// error divided by `gamma`, large on the slow transverse components).
    pub(crate) const DEFAULT: ArkNewton = ArkNewton {
        deduce_implicit_rhs: true,
        convergence_coefficient: 0.1,
    };
    /// Apply both to `mem`.
    ///
    /// # Safety
    /// `mem` is a live ARKStep memory with an implicit part.
    unsafe fn apply(&self, mem: Mem) -> Result<(), String> {
        // SAFETY: per the contract.
        let flag = unsafe { ark::set_deduce_implicit_rhs(mem, self.deduce_implicit_rhs) };
        check_flag(flag, "ARKStepSetDeduceImplicitRhs")?;
        // SAFETY: as above.
        let flag = unsafe { ark::set_nonlin_conv_coef(mem, self.convergence_coefficient) };
        check_flag(flag, "ARKStepSetNonlinConvCoef")
    }
}

impl Default for ArkNewton {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// ARKStep with the ESDIRK table of `order` (3, 4 or 5).
#[derive(Debug, Clone, Copy)]
pub(crate) struct ArkodeEsdirk {
    /// The table's order (3, 4 or 5).
    pub order: u32,
    /// The Newton settings.
    pub newton: ArkNewton,
}

impl ArkodeEsdirk {
    /// ARKStep's "variable order" stage predictor (method 2; the default 0 is the
    /// trivial predictor, the last step's solution). The matrix-embedded solve disables
    /// ARKODE's `lsetup`, so its Newton convergence-rate estimate restarts at 1 in every
    /// stage and a better first guess saves iterations. Measured with `drumline run
    /// --method arkode --set solver.order=5` (predictor 0 / 1 / 2): right-hand sides on
    /// `cases/paper/fig10_still.toml` 154,826 / 159,709 / 135,955, on
    /// `cases/paper/fig09_payout.toml` 85,106 / 87,831 / 77,221.
    const PREDICTOR: c_int = 2;

    /// The table of an order: `Err` for one without an L-stable ESDIRK table here.
    pub(crate) fn table(order: u32) -> Result<c_int, String> {
        match order {
            3 => Ok(ark::ARKODE_ARK324L2SA_DIRK_4_2_3),
            4 => Ok(ark::ARKODE_ARK436L2SA_DIRK_6_3_4),
            5 => Ok(ark::ARKODE_ARK548L2SA_DIRK_8_4_5),
            _ => Err(format!("no ESDIRK table of order {order} (3, 4 or 5)")),
        }
    }
}

impl<S: OdeSystem> Package<S> for ArkodeEsdirk {
    // `f` is the implicit part; there is no explicit one.
    const CALLS: Calls = calls! { ark, ARKStep; Column::ArkodeEsdirk,
    Create::Implicit { create: ark::ARKStepCreate, fe: None, fi: ode_rhs::<S> },
    Advance::Ode(ark::ARKStepEvolve, ark::ARK_ONE_STEP),
    Roots::Ode(ark::ARKStepRootInit, ode_root::<S>), None };

    unsafe fn configure(&self, mem: Mem) -> Result<(), String> {
        let table = Self::table(self.order)?;
        // SAFETY: per the trait's contract. No explicit table: purely implicit.
        unsafe { configure_ark(mem, table, ark::ARKODE_ERK_NONE, &self.newton) }
    }

    unsafe fn restart(
        &self,
        mem: Mem,
        _sys: &mut S,
        t: f64,
        y: N_Vector,
        _yp: N_Vector,
        _n: usize,
    ) -> Result<c_int, S::Error> {
        // SAFETY: per the trait's contract; ARKStep copies `y`. The same `fi` as at
        // creation, no explicit part.
        Ok(unsafe { ark::ARKStepReInit(mem, None, Some(ode_rhs::<S>), t, y) })
    }

    unsafe fn newton_point(mem: Mem) -> RawPoint {
        // SAFETY: per the trait's contract.
        unsafe { stage_point(mem) }
    }

    fn fixed_order(&self) -> u32 {
        self.order
    }
}

/// The tables, the stage predictor ([`ArkodeEsdirk::PREDICTOR`]) and the Newton settings.
///
/// # Safety
/// `mem` is a live, idle ARKStep memory with the parts the tables are for.
unsafe fn configure_ark(
    mem: Mem,
    implicit: c_int,
    explicit: c_int,
    newton: &ArkNewton,
) -> Result<(), String> {
    // SAFETY: per the contract.
    let flag = unsafe { ark::ARKStepSetTableNum(mem, implicit, explicit) };
    check_flag(flag, "ARKStepSetTableNum")?;
    // SAFETY: as above.
    let flag = unsafe { ark::ARKStepSetPredictorMethod(mem, ArkodeEsdirk::PREDICTOR) };
    check_flag(flag, "ARKStepSetPredictorMethod")?;
    // SAFETY: as above.
    unsafe { newton.apply(mem) }
}

/// The Newton point of the stage being solved.
///
/// # Safety
/// `mem` is a live ARKStep memory inside a nonlinear solve.
unsafe fn stage_point(mem: Mem) -> RawPoint {
    let (mut t, mut gamma) = (0.0, 0.0);
    let [mut zpred, mut z, mut fi, mut sdata]: [N_Vector; 4] = [ptr::null_mut(); 4];
    let mut ud: *mut c_void = ptr::null_mut();
    // SAFETY: per the contract; out-pointers valid. `zpred` is the predicted stage at `t`,
    // where ARKLS itself would evaluate the Jacobian.
    unsafe {
        ark::ARKStepGetNonlinearSystemData(
            mem, &mut t, &mut zpred, &mut z, &mut fi, &mut gamma, &mut sdata, &mut ud,
        )
    };
    RawPoint {
        t,
        gamma,
        y: zpred,
        yp: ptr::null_mut(),
    }
}

/// ARKStep's ImEx pair of `order` (3, 4 or 5): the ESDIRK of [`ArkodeEsdirk`] on the
/// implicit part, Kennedy & Carpenter's explicit partner (`ARK324L2SA_ERK_4_2_3`,
/// `ARK436L2SA_ERK_6_3_4`, `ARK548L2SA_ERK_8_4_5`) on the explicit part.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ArkodeImex {
    /// The pair's order (3, 4 or 5).
    pub order: u32,
    /// The Newton settings (of the implicit part).
    pub newton: ArkNewton,
}

impl ArkodeImex {
    /// The (implicit, explicit) tables of an order: `Err` for one without an ARK pair here.
    pub(crate) fn tables(order: u32) -> Result<(c_int, c_int), String> {
        let explicit = match order {
            3 => ark::ARKODE_ARK324L2SA_ERK_4_2_3,
            4 => ark::ARKODE_ARK436L2SA_ERK_6_3_4,
            5 => ark::ARKODE_ARK548L2SA_ERK_8_4_5,
            _ => return Err(format!("no ImEx pair of order {order} (3, 4 or 5)")),
        };
        Ok((ArkodeEsdirk::table(order)?, explicit))
    }
}

impl<S: ImexSystem> Package<S> for ArkodeImex {
    const CALLS: Calls = calls! { ark, ARKStep; Column::ArkodeEsdirk,
    Create::Implicit { create: ark::ARKStepCreate, fe: Some(imex_explicit::<S>),
        fi: imex_implicit::<S> },
    Advance::Ode(ark::ARKStepEvolve, ark::ARK_ONE_STEP),
    Roots::Ode(ark::ARKStepRootInit, ode_root::<S>), None };

    unsafe fn configure(&self, mem: Mem) -> Result<(), String> {
        let (implicit, explicit) = Self::tables(self.order)?;
        // SAFETY: per the trait's contract (both parts given at creation).
        unsafe { configure_ark(mem, implicit, explicit, &self.newton) }
    }

    unsafe fn restart(
        &self,
        mem: Mem,
        _sys: &mut S,
        t: f64,
        y: N_Vector,
        _yp: N_Vector,
        _n: usize,
    ) -> Result<c_int, S::Error> {
        // SAFETY: per the trait's contract; ARKStep copies `y`. The same parts as at
        // creation.
        Ok(unsafe {
            ark::ARKStepReInit(
                mem,
                Some(imex_explicit::<S>),
                Some(imex_implicit::<S>),
                t,
                y,
            )
        })
    }

    unsafe fn newton_point(mem: Mem) -> RawPoint {
        // SAFETY: per the trait's contract.
        unsafe { stage_point(mem) }
    }

    fn fixed_order(&self) -> u32 {
        self.order
    }
}
