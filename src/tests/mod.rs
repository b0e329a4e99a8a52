//! The in-crate tests of what the library keeps to itself (physics, fluid forces, integrators,
//! method choice), in the crate to reach internals unpublished (docs/verification.md).

// They were the `physics`, `fluid` and `solvers` integration tests (and `case`'s method
// choice). Run one with `cargo test --release --lib tests::physics::slack`.
// `errors`: the typed keys of input errors.
mod errors;
mod fluid;
mod machinery_cost;
mod method_choice;
mod physics;
mod solvers;
mod support;
