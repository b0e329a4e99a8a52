//! Long pay-outs: the mesh follows the length, a run a sequence of segments of constant mesh
//! (docs/long-payouts.md; docs/model.md section 14).

pub(crate) mod plan;
pub(crate) mod segments;
pub(crate) mod settle;
pub(crate) mod transfer;

pub(crate) use plan::{MeshChange, Plan};
pub(crate) use segments::{integrate, MeshSink, Meshes};
