//! A global allocator counting each thread's allocations, so a test can check that a hot path
//! allocates nothing (the tests run in parallel threads: a per-thread counter sees only its own).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded to the system allocator unchanged; the counter is a
// const-initialised thread-local `Cell` (no allocation, no destructor to register).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations (and reallocations) made on this thread while `f` runs.
pub(crate) fn counted(f: impl FnOnce()) -> u64 {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

/// Allocations in ten rounds of the bordered hot path of `model` (a tension winch or a
/// compensator), after a first round: the model's force, mass and Jacobian calls (the
/// border included), and the first-order adapter's right-hand side, residual, IDA and
/// CVODE setups (with the border's Woodbury factor) and solves.
pub(crate) fn bordered_hot_path_allocations(model: &crate::model::CableModel) -> u64 {
    use crate::banded::Banded;
    use crate::problem::{FirstOrderSystem, JacobianBlocks, SecondOrderProblem};
    use crate::solver::{DaeNewton, OdeNewton};
    let nq = model.nq();
    let hb = model.half_bandwidth();
    let y = model.initial_state();
    let (q, p) = y.split_at(nq);
    let mut yp = vec![0.0; 2 * nq];
    let mut r = vec![0.0; 2 * nq];
    let mut h = vec![0.0; nq];
    let mut jac = JacobianBlocks::zeros(nq, hb);
    let mut m = Banded::zeros(nq, hb, hb);
    let mut sys = FirstOrderSystem::new(model);
    let (mut ode, mut dae) = (OdeNewton::new(nq), DaeNewton::new(nq));
    let mut round = |t: f64| {
        model.forces(t, q, p, &mut h);
        model.mass(t, q, &mut m);
        model.jacobian(t, q, p, &yp[nq..], &mut jac);
        assert!(jac.border.is_some(), "a model without a border");
        sys.rhs(t, &y, &mut yp).unwrap();
        sys.residual(t, &y, &yp, &mut r).unwrap();
        dae.setup(&mut sys, t, &y, &yp, 50.0).unwrap();
        dae.solve(&mut sys, &mut r);
        ode.setup(&mut sys, t, &y, 0.02).unwrap();
        ode.solve(&mut sys, &mut r);
    };
    round(0.1);
    counted(|| {
        for k in 0..10 {
            round(0.1 + 0.01 * k as f64);
        }
    })
}
