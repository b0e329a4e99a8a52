//! Physics estimates from a case alone, before or without a run, that both the case reader
//! and the outputs use (docs/estimates.md).

pub(crate) mod frequency;
pub(crate) mod light_rope;
pub(crate) mod machinery;
pub(crate) mod method_choice;
pub(crate) mod program;
pub(crate) mod settings;
pub(crate) mod slack;
pub(crate) mod snap_orbit;
pub(crate) mod tolerance;
