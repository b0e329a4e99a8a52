//! ARKODE's ARKStep, fully implicit (`fi = f`, `fe = NULL`), with an L-stable, stiffly
//! accurate ESDIRK table of order 3, 4 or 5 (Kennedy & Carpenter's ARK*L2SA implicit
//! parts: `ARK324L2SA_DIRK_4_2_3`, `ARK436L2SA_DIRK_6_3_4`, `ARK548L2SA_DIRK_8_4_5`; the
//! same ones ARKStep uses for ImEx at those orders). Without a mass matrix the Newton
//! matrix is `I - gamma J`, as in CVODE, with `gamma = h a_ii` the same for every
//! implicit stage: the system's CVODE Newton solve serves unchanged.

use super::arkode_ffi as ark;
use super::check_flag;
use super::driver::{ode_rhs, ode_root};
use super::failure::Column;
use super::integrator::{calls, Advance, Calls, Create, Mem, Package, RawPoint, Roots};
use super::system::OdeSystem;
use std::ffi::{c_int, c_void};
use std::ptr;
use sundials_sys::N_Vector;

/// ARKStep with the ESDIRK table of `order` (3, 4 or 5).
#[derive(Debug, Clone, Copy)]
pub struct ArkodeEsdirk {
    pub order: u32,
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
    pub fn table(order: u32) -> Result<c_int, String> {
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
    Create::Implicit { create: ark::ARKStepCreate, fi: ode_rhs::<S> },
    Advance::Ode(ark::ARKStepEvolve, ark::ARK_ONE_STEP),
    Roots::Ode(ark::ARKStepRootInit, ode_root::<S>), None };

    unsafe fn configure(&self, mem: Mem) -> Result<(), String> {
        let table = Self::table(self.order)?;
        // SAFETY: per the trait's contract. No explicit table: purely implicit.
        let flag = unsafe { ark::ARKStepSetTableNum(mem, table, ark::ARKODE_ERK_NONE) };
        check_flag(flag, "ARKStepSetTableNum")?;
        // SAFETY: as above.
        let flag = unsafe { ark::ARKStepSetPredictorMethod(mem, Self::PREDICTOR) };
        check_flag(flag, "ARKStepSetPredictorMethod")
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
        let (mut t, mut gamma) = (0.0, 0.0);
        let [mut zpred, mut z, mut fi, mut sdata]: [N_Vector; 4] = [ptr::null_mut(); 4];
        let mut ud: *mut c_void = ptr::null_mut();
        // SAFETY: per the trait's contract; out-pointers valid. `zpred` is the predicted
        // stage at `t`, where ARKLS itself would evaluate the Jacobian.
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

    fn fixed_order(&self) -> u32 {
        self.order
    }
}
