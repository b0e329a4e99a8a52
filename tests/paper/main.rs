//! Reproducing the paper: every figure drawn, its numbers re-measured, the natural
//! frequencies of the discrete model, and convergence studies.

mod converge;
mod figures;
mod fixed_depth;
mod modes;
