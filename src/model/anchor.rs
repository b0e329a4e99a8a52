//! The anchored lower end: the end node held at the earth-fixed anchor `A` while the sheave
//! moves and the length changes, carried by lifted vectors (docs/model.md section 18.1).

use super::motion::AxialState;
use super::vessel::VesselState;
use nalgebra::Vector3;
use std::ops::Deref;
use std::sync::{Mutex, PoisonError};

/// The anchor of a case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Anchor {
    /// `A` [m] from the sheave's mean position, earth-fixed axes (`x` down).
    pub position: Vector3<f64>,
    /// Which components the model keeps (the others are zero in every lifted vector).
    pub kept: [bool; 3],
}

/// Which derivative of the prescribed displacement a lifted vector carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Order {
    /// `d_n`.
    Displacement,
    /// `d_n'` (at fixed `xi`).
    Rate,
    /// `d_n''`.
    Acceleration,
}

impl Anchor {
    /// The end node's prescribed displacement (or its rate, or acceleration) at `(ax, vs)`.
    pub(crate) fn prescribed(
        &self,
        order: Order,
        ax: &AxialState,
        vs: &VesselState,
    ) -> Vector3<f64> {
        let mut d = match order {
            Order::Displacement => self.position - vs.d - Vector3::new(ax.l, 0.0, 0.0),
            Order::Rate => -vs.dd - Vector3::new(ax.dl, 0.0, 0.0),
            Order::Acceleration => -vs.ddd - Vector3::new(ax.ddl, 0.0, 0.0),
        };
        for (c, kept) in self.kept.iter().enumerate() {
            if !kept {
                d[c] = 0.0;
            }
        }
        d
    }

    /// `v` (the unknowns) followed by the prescribed components, written into `out`.
    pub(crate) fn lift_into(
        &self,
        order: Order,
        ax: &AxialState,
        vs: &VesselState,
        v: &[f64],
        out: &mut Vec<f64>,
    ) {
        out.clear();
        out.extend_from_slice(v);
        out.extend(self.prescribed(order, ax, vs).iter());
    }

    /// The lifted state `(q, d_n, p, d_n')` of `y = (q, p)`, written into `out`.
    pub(crate) fn lift_state_into(
        &self,
        ax: &AxialState,
        vs: &VesselState,
        y: &[f64],
        out: &mut Vec<f64>,
    ) {
        let (q, p) = y.split_at(y.len() / 2);
        out.clear();
        out.extend_from_slice(q);
        out.extend(self.prescribed(Order::Displacement, ax, vs).iter());
        out.extend_from_slice(p);
        out.extend(self.prescribed(Order::Rate, ax, vs).iter());
    }
}

/// Scratch buffers for lifted vectors, owned by a model: the force, mass, Jacobian and
/// switch calls of an anchored line lift their arguments into buffers taken from here and
/// given back when the [`Lifted`] is dropped, so no call allocates once the pool holds
/// as many buffers as are alive at once (preallocated: [`SCRATCH_BUFFERS`]). A `Mutex`, not
/// a `RefCell`: a model may be shared between threads; uncontended, a lock is two atomic
/// operations, against the element loop of a force call.
#[derive(Debug, Default)]
pub(crate) struct ScratchPool {
    buffers: Mutex<Vec<Vec<f64>>>,
    /// Capacity of each buffer [f64s].
    capacity: usize,
}

/// Buffers preallocated: the Jacobian lifts three vectors at once (`q`, `p`, `p'`), a force
/// call two, and an output call one more on top of those in a nested call.
pub(crate) const SCRATCH_BUFFERS: usize = 4;

impl ScratchPool {
    /// A pool of [`SCRATCH_BUFFERS`] buffers of `capacity` values each.
    pub(crate) fn new(capacity: usize) -> Self {
        Self {
            buffers: Mutex::new(
                (0..SCRATCH_BUFFERS)
                    .map(|_| Vec::with_capacity(capacity))
                    .collect(),
            ),
            capacity,
        }
    }

    fn take(&self) -> Vec<f64> {
        let mut buffers = self.buffers.lock().unwrap_or_else(PoisonError::into_inner);
        buffers
            .pop()
            .unwrap_or_else(|| Vec::with_capacity(self.capacity))
    }

    fn give_back(&self, buffer: Vec<f64>) {
        let mut buffers = self.buffers.lock().unwrap_or_else(PoisonError::into_inner);
        buffers.push(buffer);
    }

    /// `fill` writes a lifted vector into a buffer of the pool.
    pub(crate) fn lifted(&self, fill: impl FnOnce(&mut Vec<f64>)) -> Lifted<'_> {
        let mut buffer = self.take();
        fill(&mut buffer);
        Lifted(Inner::Scratch { buffer, pool: self })
    }
}

impl Clone for ScratchPool {
    /// A clone gets buffers of its own.
    fn clone(&self) -> Self {
        Self::new(self.capacity)
    }
}

/// A lifted vector: the argument itself when nothing had to be lifted, else a buffer of the
/// model's [`ScratchPool`], back in the pool when this is dropped.
pub(crate) struct Lifted<'a>(Inner<'a>);

enum Inner<'a> {
    Borrowed(&'a [f64]),
    Scratch {
        buffer: Vec<f64>,
        pool: &'a ScratchPool,
    },
}

impl<'a> Lifted<'a> {
    /// `v` itself.
    pub(crate) fn borrowed(v: &'a [f64]) -> Self {
        Lifted(Inner::Borrowed(v))
    }

    /// A copy that outlives the pool.
    #[cfg(test)] // used only by the in-crate tests (src/tests)
    pub(crate) fn into_owned(self) -> Vec<f64> {
        self.to_vec()
    }
}

impl Deref for Lifted<'_> {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        match &self.0 {
            Inner::Borrowed(v) => v,
            Inner::Scratch { buffer, .. } => buffer,
        }
    }
}

impl Drop for Lifted<'_> {
    fn drop(&mut self) {
        if let Inner::Scratch { buffer, pool } = &mut self.0 {
            pool.give_back(std::mem::take(buffer));
        }
    }
}
