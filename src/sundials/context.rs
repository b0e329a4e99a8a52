//! The SUNDIALS context, and the capture of SUNDIALS' own error messages (kept and quoted in the
//! Rust error, never printed): a handler per memory on SUNDIALS 6, the context's stack on 7.

use std::ffi::{c_char, c_int, c_void, CStr};
use std::ptr;
use sundials_sys::SUNContext;

/// Where the error handler writes: the last SUNDIALS message, if any.
#[derive(Debug, Default)]
pub(crate) struct ErrorLog {
    last: Option<String>,
}

impl ErrorLog {
    fn record(&mut self, module: *const c_char, msg: *const c_char) {
        let text = |p: *const c_char| {
            if p.is_null() {
                String::new()
            } else {
                // SAFETY: SUNDIALS passes NUL-terminated strings valid for the call.
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        };
        let (module, msg) = (text(module), text(msg));
        self.last = Some(if module.is_empty() {
            msg
        } else {
            format!("{module}: {msg}")
        });
    }
}

/// An owned `SUNContext` (freed on drop, after everything created from it: the other
/// wrappers borrow the context, so the borrow checker enforces that order).
pub(crate) struct Context {
    raw: SUNContext,
    /// From `Box::into_raw`; reclaimed in `Drop` after the context is freed. SUNDIALS holds
    /// it as the error handler's user data and writes through it only inside SUNDIALS
    /// calls, when no Rust reference to it exists.
    log: *mut ErrorLog,
}

impl Context {
    pub(crate) fn new() -> Result<Self, String> {
        let mut raw: SUNContext = ptr::null_mut();
        // SAFETY: `raw` is a valid out-pointer; `comm_no_mpi` is the "no communicator"
        // value of the SUNDIALS version the bindings were made for.
        let ret = unsafe { sundials_sys::SUNContext_Create(sundials_sys::comm_no_mpi(), &mut raw) };
        if ret != 0 || raw.is_null() {
            return Err(format!("SUNContext_Create failed ({ret})"));
        }
        let ctx = Self {
            raw,
            log: Box::into_raw(Box::<ErrorLog>::default()),
        };
        #[cfg(drumline_sundials = "7")]
        {
            // SAFETY: `ctx.raw` is a live context; the handler's data pointer stays valid
            // until `Drop` frees the context first and the log after.
            unsafe {
                sundials_sys::SUNContext_ClearErrHandlers(ctx.raw);
                sundials_sys::SUNContext_PushErrHandler(
                    ctx.raw,
                    Some(error_handler_v7),
                    ctx.log as *mut c_void,
                );
            }
        }
        Ok(ctx)
    }

    pub(crate) fn as_raw(&self) -> SUNContext {
        self.raw
    }

    /// The last message SUNDIALS reported, taken. Call only between SUNDIALS calls.
    pub(crate) fn take_message(&self) -> Option<String> {
        // SAFETY: SUNDIALS writes the log only during its own calls, which run on this
        // thread (the context is neither Send nor Sync: it holds raw pointers), so none is
        // running now and no other reference to the log exists.
        unsafe { (*self.log).last.take() }
    }

    /// The handler and its data for the SUNDIALS 6 per-integrator `...SetErrHandlerFn`.
    #[cfg(drumline_sundials = "6")]
    pub(crate) fn error_handler(&self) -> (sundials_sys::CVErrHandlerFn, *mut c_void) {
        (Some(error_handler_v6), self.log as *mut c_void)
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        // SAFETY: `raw` came from SUNContext_Create and is freed exactly once; everything
        // created from it borrowed `self` and is gone. Then the log, which only the context's
        // handlers referenced.
        unsafe {
            sundials_sys::SUNContext_Free(&mut self.raw);
            drop(Box::from_raw(self.log));
        }
    }
}

/// SUNDIALS 6 error handler (`CVErrHandlerFn` = `IDAErrHandlerFn`): record, do not print.
#[cfg(drumline_sundials = "6")]
unsafe extern "C" fn error_handler_v6(
    _error_code: c_int,
    module: *const c_char,
    _function: *const c_char,
    msg: *mut c_char,
    data: *mut c_void,
) {
    // No unwinding may cross this boundary: ErrorLog::record does not panic on any input
    // (lossy UTF-8), and allocation failure aborts anyway.
    // SAFETY: `data` is the context's `ErrorLog` (see `Context::error_handler`).
    let log = unsafe { &mut *(data as *mut ErrorLog) };
    log.record(module, msg);
}

/// SUNDIALS 7 error handler (`SUNErrHandlerFn`): record, do not print.
#[cfg(drumline_sundials = "7")]
unsafe extern "C" fn error_handler_v7(
    _line: c_int,
    function: *const c_char,
    _file: *const c_char,
    msg: *const c_char,
    _code: sundials_sys::SUNErrCode,
    data: *mut c_void,
    _ctx: SUNContext,
) {
    // SAFETY: `data` is the context's `ErrorLog` (installed in `Context::new`).
    let log = unsafe { &mut *(data as *mut ErrorLog) };
    log.record(function, msg);
}
