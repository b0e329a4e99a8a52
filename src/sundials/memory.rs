//! Owned CVODE and IDA integrator memories (freed on drop, before their context).

use super::Context;
use std::ffi::c_void;
use std::marker::PhantomData;

/// An owned `CVodeCreate(CV_BDF)` memory.
pub struct CvodeMemory<'c> {
    raw: *mut c_void,
    _ctx: PhantomData<&'c Context>,
}

impl<'c> CvodeMemory<'c> {
    /// A BDF integrator (Newton iteration is CVODE's default nonlinear solver) whose
    /// error messages go to `ctx`'s log instead of stderr.
    pub fn new_bdf(ctx: &'c Context) -> Result<Self, String> {
        // SAFETY: a live context; CVodeCreate returns NULL on failure.
        let raw = unsafe { sundials_sys::CVodeCreate(sundials_sys::CV_BDF, ctx.as_raw()) };
        if raw.is_null() {
            return Err("CVodeCreate failed".into());
        }
        #[cfg(drumline_sundials = "6")]
        {
            let (handler, data) = ctx.error_handler();
            // SAFETY: `raw` is live; the log outlives it (the context outlives 'c).
            unsafe { sundials_sys::CVodeSetErrHandlerFn(raw, handler, data) };
        }
        Ok(Self {
            raw,
            _ctx: PhantomData,
        })
    }

    pub fn as_raw(&self) -> *mut c_void {
        self.raw
    }
}

impl Drop for CvodeMemory<'_> {
    fn drop(&mut self) {
        // SAFETY: created by CVodeCreate, freed exactly once (CVodeFree frees CVODE's own
        // vectors and its linear-solver interface, not our linear solver or vectors).
        unsafe { sundials_sys::CVodeFree(&mut self.raw) }
    }
}

/// An owned `IDACreate` memory.
pub struct IdaMemory<'c> {
    raw: *mut c_void,
    _ctx: PhantomData<&'c Context>,
}

impl<'c> IdaMemory<'c> {
    pub fn new(ctx: &'c Context) -> Result<Self, String> {
        // SAFETY: a live context; IDACreate returns NULL on failure.
        let raw = unsafe { sundials_sys::IDACreate(ctx.as_raw()) };
        if raw.is_null() {
            return Err("IDACreate failed".into());
        }
        #[cfg(drumline_sundials = "6")]
        {
            let (handler, data) = ctx.error_handler();
            // SAFETY: as for CVODE; IDAErrHandlerFn has the same signature.
            unsafe { sundials_sys::IDASetErrHandlerFn(raw, handler, data) };
        }
        Ok(Self {
            raw,
            _ctx: PhantomData,
        })
    }

    pub fn as_raw(&self) -> *mut c_void {
        self.raw
    }
}

impl Drop for IdaMemory<'_> {
    fn drop(&mut self) {
        // SAFETY: created by IDACreate, freed exactly once.
        unsafe { sundials_sys::IDAFree(&mut self.raw) }
    }
}

/// A `Box` handed to SUNDIALS as a raw pointer (user data, solver content) for the length
/// of a solve, and reclaimed on drop. Declare it before the integrator memory that holds
/// the pointer, so that it is dropped after.
pub struct RawBox<T> {
    ptr: *mut T,
}

impl<T> RawBox<T> {
    pub fn new(value: T) -> Self {
        Self {
            ptr: Box::into_raw(Box::new(value)),
        }
    }

    /// The pointer SUNDIALS gets.
    pub fn as_ptr(&self) -> *mut T {
        self.ptr
    }

    /// Access between SUNDIALS calls.
    ///
    /// # Safety
    /// No SUNDIALS call that may run a callback with this pointer is in progress, and no
    /// other reference from `get` is alive (`&mut self` ensures the latter).
    pub unsafe fn get(&mut self) -> &mut T {
        // SAFETY: per the contract, the Box's value is not aliased.
        unsafe { &mut *self.ptr }
    }
}

impl<T> Drop for RawBox<T> {
    fn drop(&mut self) {
        // SAFETY: from Box::into_raw, reclaimed exactly once, after SUNDIALS let go of it.
        drop(unsafe { Box::from_raw(self.ptr) });
    }
}
