//! The ARKStep functions and constants drumline uses, declared by hand and checked against SUNDIALS
//! 6.4.1's and 7.1.1's `arkode_arkstep.h` (vendor-notes.md, "ARKODE is linked but not bound").

#![allow(non_snake_case, non_upper_case_globals)]

// The signatures are the same in SUNDIALS 6 and 7 (`realtype` and `sunrealtype` are `double`,
// `long int` is `c_long`); in 7 the `ARKStep*` names are deprecated wrappers of `ARKode*`, still
// exported, and `ARKStepSetErrHandlerFn` exists only in 6 (7 reports errors through the
// context's handler stack).

use std::ffi::{c_int, c_long, c_void};
use sundials_sys::{sunrealtype, N_Vector, SUNContext, SUNLinearSolver, SUNMatrix};

/// `ARKRhsFn`: the same signature as `CVRhsFn`.
pub(super) type ARKRhsFn = sundials_sys::CVRhsFn;
/// `ARKRootFn`: the same signature as `CVRootFn`.
pub(super) type ARKRootFn = sundials_sys::CVRootFn;

// arkode.h: return flags (the values CVODE uses for the same conditions).
pub(super) const ARK_ONE_STEP: c_int = 2;
pub(super) const ARK_ROOT_RETURN: c_int = 2;
pub(super) const ARK_TOO_MUCH_WORK: c_int = -1;
pub(super) const ARK_TOO_MUCH_ACC: c_int = -2;
pub(super) const ARK_ERR_FAILURE: c_int = -3;
pub(super) const ARK_CONV_FAILURE: c_int = -4;
pub(super) const ARK_LINIT_FAIL: c_int = -5;
pub(super) const ARK_LSETUP_FAIL: c_int = -6;
pub(super) const ARK_LSOLVE_FAIL: c_int = -7;
pub(super) const ARK_RHSFUNC_FAIL: c_int = -8;
pub(super) const ARK_FIRST_RHSFUNC_ERR: c_int = -9;
pub(super) const ARK_REPTD_RHSFUNC_ERR: c_int = -10;
pub(super) const ARK_UNREC_RHSFUNC_ERR: c_int = -11;
pub(super) const ARK_ILL_INPUT: c_int = -22;
pub(super) const ARK_BAD_T: c_int = -25;
pub(super) const ARK_TOO_CLOSE: c_int = -27;

// arkode_butcher_dirk.h / arkode_butcher_erk.h: table ids (`ARKODE_DIRKTableID`, an int
// enum; the same numbers in 6.4.1 and 7.1.1).
pub(super) const ARKODE_ERK_NONE: c_int = -1;
pub(super) const ARKODE_ARK324L2SA_DIRK_4_2_3: c_int = 104;
pub(super) const ARKODE_ARK436L2SA_DIRK_6_3_4: c_int = 109;
pub(super) const ARKODE_ARK548L2SA_DIRK_8_4_5: c_int = 111;
/// The explicit halves of the same ARK pairs (`ARKODE_ERKTableID`), for ImEx.
pub(super) const ARKODE_ARK324L2SA_ERK_4_2_3: c_int = 2;
pub(super) const ARKODE_ARK436L2SA_ERK_6_3_4: c_int = 4;
pub(super) const ARKODE_ARK548L2SA_ERK_8_4_5: c_int = 9;

extern "C" {
    pub(super) fn ARKStepCreate(
        fe: ARKRhsFn,
        fi: ARKRhsFn,
        t0: sunrealtype,
        y0: N_Vector,
        sunctx: SUNContext,
    ) -> *mut c_void;
    pub(super) fn ARKStepReInit(
        arkode_mem: *mut c_void,
        fe: ARKRhsFn,
        fi: ARKRhsFn,
        t0: sunrealtype,
        y0: N_Vector,
    ) -> c_int;
    pub(super) fn ARKStepRootInit(arkode_mem: *mut c_void, nrtfn: c_int, g: ARKRootFn) -> c_int;
    pub(super) fn ARKStepGetRootInfo(arkode_mem: *mut c_void, rootsfound: *mut c_int) -> c_int;
    pub(super) fn ARKStepSetNoInactiveRootWarn(arkode_mem: *mut c_void) -> c_int;
    pub(super) fn ARKStepFree(arkode_mem: *mut *mut c_void);
    pub(super) fn ARKStepSVtolerances(
        arkode_mem: *mut c_void,
        reltol: sunrealtype,
        abstol: N_Vector,
    ) -> c_int;
    pub(super) fn ARKStepSetUserData(arkode_mem: *mut c_void, user_data: *mut c_void) -> c_int;
    pub(super) fn ARKStepSetLinearSolver(
        arkode_mem: *mut c_void,
        ls: SUNLinearSolver,
        a: SUNMatrix,
    ) -> c_int;
    pub(super) fn ARKStepSetTableNum(
        arkode_mem: *mut c_void,
        itable: c_int,
        etable: c_int,
    ) -> c_int;
    pub(super) fn ARKStepSetPredictorMethod(arkode_mem: *mut c_void, method: c_int) -> c_int;
    pub(super) fn ARKStepSetStopTime(arkode_mem: *mut c_void, tstop: sunrealtype) -> c_int;
    pub(super) fn ARKStepSetInitStep(arkode_mem: *mut c_void, hin: sunrealtype) -> c_int;
    pub(super) fn ARKStepSetMaxStep(arkode_mem: *mut c_void, hmax: sunrealtype) -> c_int;
    #[cfg(drumline_sundials = "6")]
    pub(super) fn ARKStepSetErrHandlerFn(
        arkode_mem: *mut c_void,
        ehfun: sundials_sys::CVErrHandlerFn,
        eh_data: *mut c_void,
    ) -> c_int;
    pub(super) fn ARKStepEvolve(
        arkode_mem: *mut c_void,
        tout: sunrealtype,
        yout: N_Vector,
        tret: *mut sunrealtype,
        itask: c_int,
    ) -> c_int;
    pub(super) fn ARKStepGetDky(
        arkode_mem: *mut c_void,
        t: sunrealtype,
        k: c_int,
        dky: N_Vector,
    ) -> c_int;
    pub(super) fn ARKStepGetNumSteps(arkode_mem: *mut c_void, nsteps: *mut c_long) -> c_int;
    pub(super) fn ARKStepGetNumErrTestFails(
        arkode_mem: *mut c_void,
        netfails: *mut c_long,
    ) -> c_int;
    pub(super) fn ARKStepGetNumNonlinSolvIters(
        arkode_mem: *mut c_void,
        nniters: *mut c_long,
    ) -> c_int;
    pub(super) fn ARKStepGetNumNonlinSolvConvFails(
        arkode_mem: *mut c_void,
        nnfails: *mut c_long,
    ) -> c_int;
    pub(super) fn ARKStepGetLastStep(arkode_mem: *mut c_void, hlast: *mut sunrealtype) -> c_int;
    pub(super) fn ARKStepGetNonlinearSystemData(
        arkode_mem: *mut c_void,
        tcur: *mut sunrealtype,
        zpred: *mut N_Vector,
        z: *mut N_Vector,
        fi: *mut N_Vector,
        gamma: *mut sunrealtype,
        sdata: *mut N_Vector,
        user_data: *mut *mut c_void,
    ) -> c_int;
}

// The Newton options: `ARKStep*` in 6 (`sunbooleantype` is `int` in both), `ARKode*` in 7
// (where the `ARKStep*` names are deprecated wrappers of these).
#[cfg(drumline_sundials = "6")]
extern "C" {
    pub(super) fn ARKStepSetDeduceImplicitRhs(arkode_mem: *mut c_void, deduce: c_int) -> c_int;
    pub(super) fn ARKStepSetNonlinConvCoef(arkode_mem: *mut c_void, nlscoef: sunrealtype) -> c_int;
}
#[cfg(drumline_sundials = "7")]
extern "C" {
    pub(crate) fn ARKodeSetDeduceImplicitRhs(arkode_mem: *mut c_void, deduce: c_int) -> c_int;
    pub(crate) fn ARKodeSetNonlinConvCoef(arkode_mem: *mut c_void, nlscoef: sunrealtype) -> c_int;
}

/// `ARK*SetDeduceImplicitRhs` of the linked generation.
///
/// # Safety
/// `arkode_mem` is a live ARKStep memory.
pub(super) unsafe fn set_deduce_implicit_rhs(arkode_mem: *mut c_void, deduce: bool) -> c_int {
    // SAFETY: per the contract.
    unsafe {
        #[cfg(drumline_sundials = "6")]
        return ARKStepSetDeduceImplicitRhs(arkode_mem, c_int::from(deduce));
        #[cfg(drumline_sundials = "7")]
        return ARKodeSetDeduceImplicitRhs(arkode_mem, c_int::from(deduce));
    }
}

/// `ARK*SetNonlinConvCoef` of the linked generation.
///
/// # Safety
/// `arkode_mem` is a live ARKStep memory.
pub(super) unsafe fn set_nonlin_conv_coef(arkode_mem: *mut c_void, coef: sunrealtype) -> c_int {
    // SAFETY: per the contract.
    unsafe {
        #[cfg(drumline_sundials = "6")]
        return ARKStepSetNonlinConvCoef(arkode_mem, coef);
        #[cfg(drumline_sundials = "7")]
        return ARKodeSetNonlinConvCoef(arkode_mem, coef);
    }
}
