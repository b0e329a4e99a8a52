//! Run outputs, written as they are computed so that a long or failing run leaves
//! everything it got to on disk:
//!
//! - `probes.csv`: one row per sample ([`ProbeWriter`], a [`SampleSink`](crate::solver::SampleSink));
//! - `summary.json`: what ran, how it ended, the solver statistics ([`Summary`]);
//! - `state.json`: the last good state with its case ([`State`]), for a later restart.
//!
//! Numbers are printed in Rust's shortest round-trip form ([`format::push_f64`]): the files
//! read back bit for bit, and identical runs give identical bytes.

pub mod format;
pub mod probes;
pub mod state;
pub mod summary;

pub use probes::{ProbeTable, ProbeWriter};
pub use state::State;
pub use summary::{Status, Summary};

/// File names inside a run directory.
pub const PROBES_CSV: &str = "probes.csv";
pub const PROBES_SVG: &str = "probes.svg";
pub const SUMMARY_JSON: &str = "summary.json";
pub const STATE_JSON: &str = "state.json";
