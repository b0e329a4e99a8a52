//! IDA: variable-order BDF on the implicit residual `R(t, y, y') = 0`; the Newton matrix
//! `dR/dy + cj dR/dy'` is the system's (matrix-embedded).

use super::check_flag;
use super::driver::dae_residual;
use super::failure::Column;
use super::integrator::{calls, Advance, Calls, Create, Integrator, Mem, RawPoint};
use super::system::DaeSystem;
use std::ffi::{c_int, c_void};
use std::ptr;
use sundials_sys::{self as s, N_Vector};

/// IDA's BDF with its maximum order (1 to 5).
#[derive(Debug, Clone, Copy)]
pub struct Ida {
    pub max_order: u32,
}

impl<S: DaeSystem> Integrator<S> for Ida {
    const CALLS: Calls = calls! { s, IDA; Column::Ida,
    Create::Dae { create: s::IDACreate, init: s::IDAInit, residual: dae_residual::<S> },
    Advance::Dae(s::IDASolve, s::IDA_NORMAL), Some(s::IDAGetLastOrder) };

    unsafe fn configure(&self, mem: Mem) -> Result<(), String> {
        // SAFETY: per the trait's contract.
        let flag = unsafe { s::IDASetMaxOrd(mem, self.max_order as c_int) };
        check_flag(flag, "IDASetMaxOrd")
    }

    unsafe fn newton_point(mem: Mem) -> RawPoint {
        let (mut t, mut cj) = (0.0, 0.0);
        let [mut yy, mut yp, mut yyn, mut ypn, mut res]: [N_Vector; 5] = [ptr::null_mut(); 5];
        let mut ud: *mut c_void = ptr::null_mut();
        // SAFETY: per the trait's contract; out-pointers valid. `yy`, `yp` are the
        // predicted state and rates.
        unsafe {
            s::IDAGetNonlinearSystemData(
                mem, &mut t, &mut yy, &mut yp, &mut yyn, &mut ypn, &mut res, &mut cj, &mut ud,
            )
        };
        RawPoint {
            t,
            gamma: cj,
            y: yy,
            yp,
        }
    }
}
