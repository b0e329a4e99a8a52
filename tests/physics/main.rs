//! Physics of the discrete cable model: natural frequencies, the Jacobian blocks, energy,
//! planarity and the moving-length string, the static axial initial state.

#[path = "../support/mod.rs"]
mod support;

mod damping;
mod dynamics;
mod frequencies;
mod jacobian;
mod slack;
mod static_init;
mod vessel;
