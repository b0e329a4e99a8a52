//! A custom matrix-embedded `SUNLinearSolver`: the Newton systems are solved by the system itself
//! ([`super::system::NewtonSystem`]), so it is attached with a NULL `SUNMatrix` (vendor-notes.md).

use super::Context;
use std::ffi::c_int;
use std::marker::PhantomData;
use std::panic::{catch_unwind, AssertUnwindSafe};
use sundials_sys::{sunrealtype, N_Vector, SUNLinearSolver, SUNLinearSolver_Type, SUNMatrix};

/// What the embedded solver does; implemented by the integrators' callback data.
///
/// What CVLS/IDALS/ARKLS do with such a solver (read in the SUNDIALS 6.1-7.1 sources,
/// `cvLsInitialize`/`cvLsSolve`, `idaLsInitialize`/`idaLsSolve`,
/// `arkLsInitialize`/`arkLsSetup`/`arkLsSolve`):
/// - `lsetup` is disabled: `SUNLinSolSetup` is never called, so the solve itself decides
///   when to re-evaluate the Jacobian ([`super::callback::JacobianPolicy`]) and fetches `t`,
///   the predicted state and `gamma`/`cj` with `CVodeGetNonlinearSystemData`/
///   `IDAGetNonlinearSystemData`/`ARKStepGetNonlinearSystemData`;
/// - the solution is *not* scaled by `2/(1 + gamrat)` (`scalesol` is off), so the solve must
///   use the current `gamma`/`cj` exactly (refactor when it changed);
/// - it is treated as an iterative solver: `tol` is a 2-norm tolerance on the residual
///   (ignored here, the solve is direct), and when `||b||_WRMS <= 0.05 tq[4]` CVLS skips the
///   call altogether;
/// - return codes: 0 success, positive recoverable (the step is retried smaller), negative
///   unrecoverable.
pub(crate) trait EmbeddedSolve {
    /// Length of the vectors.
    fn vector_len(&self) -> usize;
    /// `SUNLinSolSetup` (not called by CVODE/IDA for this type; see the trait's docs).
    fn setup(&mut self) -> c_int;
    /// `x = A^{-1} b`. Implementations catch their own panics and record why they fail.
    fn solve(&mut self, x: &mut [f64], b: &[f64]) -> c_int;
}

/// An owned matrix-embedded linear solver whose content is a `*mut T` it does not own.
pub(crate) struct MatrixEmbeddedSolver<'c> {
    raw: SUNLinearSolver,
    _ctx: PhantomData<&'c Context>,
}

impl<'c> MatrixEmbeddedSolver<'c> {
    /// # Safety
    /// `content` must stay valid, and not be accessed through any other reference while a
    /// SUNDIALS call that may call the solver runs, for as long as the solver is attached
    /// to an integrator.
    pub(crate) unsafe fn new<T: EmbeddedSolve>(
        ctx: &'c Context,
        content: *mut T,
    ) -> Result<Self, String> {
        // SAFETY: a live context; SUNLinSolNewEmpty returns NULL on failure, else a solver
        // with a zeroed ops table we fill in.
        let raw = unsafe { sundials_sys::SUNLinSolNewEmpty(ctx.as_raw()) };
        if raw.is_null() {
            return Err("SUNLinSolNewEmpty failed".into());
        }
        // SAFETY: `raw` and its ops table were just allocated by SUNDIALS.
        unsafe {
            (*raw).content = content as *mut std::ffi::c_void;
            let ops = &mut *(*raw).ops;
            ops.gettype = Some(gettype);
            ops.setup = Some(setup::<T>);
            ops.solve = Some(solve::<T>);
            ops.free = Some(free);
        }
        Ok(Self {
            raw,
            _ctx: PhantomData,
        })
    }

    pub(crate) fn as_raw(&self) -> SUNLinearSolver {
        self.raw
    }
}

impl Drop for MatrixEmbeddedSolver<'_> {
    fn drop(&mut self) {
        // SAFETY: `raw` is ours, freed exactly once; SUNLinSolFree calls our `free` op,
        // which releases the struct and ops table but not the content (not owned).
        unsafe {
            sundials_sys::SUNLinSolFree(self.raw);
        }
    }
}

unsafe extern "C" fn gettype(_s: SUNLinearSolver) -> SUNLinearSolver_Type {
    sundials_sys::SUNLinearSolver_Type_SUNLINEARSOLVER_MATRIX_EMBEDDED
}

unsafe extern "C" fn free(s: SUNLinearSolver) -> c_int {
    if !s.is_null() {
        // SAFETY: `s` was made by SUNLinSolNewEmpty; the content belongs to the caller.
        unsafe {
            (*s).content = std::ptr::null_mut();
            sundials_sys::SUNLinSolFreeEmpty(s);
        }
    }
    0
}

/// The content of `s` (see the contract of [`MatrixEmbeddedSolver::new`]).
unsafe fn content<'a, T>(s: SUNLinearSolver) -> &'a mut T {
    // SAFETY: per the constructor's contract, `content` is a valid, unaliased `*mut T`
    // while SUNDIALS runs, and SUNDIALS never calls the solver re-entrantly.
    unsafe { &mut *((*s).content as *mut T) }
}

unsafe extern "C" fn setup<T: EmbeddedSolve>(s: SUNLinearSolver, _a: SUNMatrix) -> c_int {
    // A panic the implementation did not catch must still not unwind into C.
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: see `content`.
        unsafe { content::<T>(s) }.setup()
    }))
    .unwrap_or(-1)
}

unsafe extern "C" fn solve<T: EmbeddedSolve>(
    s: SUNLinearSolver,
    _a: SUNMatrix,
    x: N_Vector,
    b: N_Vector,
    _tol: sunrealtype,
) -> c_int {
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: see `content`.
        let data = unsafe { content::<T>(s) };
        let n = data.vector_len();
        // SAFETY: `x` and `b` are distinct serial vectors of the integrator's length `n`
        // (CVLS/IDALS pass their `x` work vector and the Newton rhs).
        let (x, b) = unsafe { (super::nvector::slice_mut(x, n), super::nvector::slice(b, n)) };
        data.solve(x, b)
    }))
    .unwrap_or(-1)
}
