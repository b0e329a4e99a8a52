//! Run outputs, written as they are computed so that a long or failing run leaves
//! everything it got to on disk:
//!
//! - `probes.csv`: one row per sample ([`ProbeWriter`], a [`SampleSink`](crate::solver::SampleSink)),
//!   one typed column per [`Channel`](channels::Channel);
//! - `shape.csv`: every node at intervals, long format ([`ShapeWriter`]);
//! - `summary.json`: what ran (the resolved case, version, source commit), how it ended,
//!   the solver statistics, the columns and their units ([`Summary`]);
//! - `case.toml`: the resolved case, every default filled in (it runs to the same results);
//! - `state.json`: the last good state with its case ([`State`]);
//! - `checkpoint.json`: what `drumline resume` continues from ([`Checkpoint`]).
//!
//! The CSV files hold whole rows only, also after a full disk or a `kill -9`
//! ([`rows::RowFile`]).
//!
//! Numbers are printed in Rust's shortest round-trip form ([`format::push_f64`]): the files
//! read back bit for bit, and identical runs give identical bytes.

pub mod channels;
pub mod checkpoint;
pub mod format;
pub mod physics;
pub mod probes;
pub mod rows;
pub mod shape;
pub mod state;
pub mod summary;
pub mod tension_statistics;

pub use channels::Channel;
pub use checkpoint::Checkpoint;
pub use physics::Physics;
pub use probes::{ProbeTable, ProbeWriter};
pub use shape::ShapeWriter;
pub use state::State;
pub use summary::{Status, Summary, SOURCE_COMMIT};

/// File names inside a run directory.
pub const PROBES_CSV: &str = "probes.csv";
pub const PROBES_SVG: &str = "probes.svg";
pub const SUMMARY_JSON: &str = "summary.json";
pub const STATE_JSON: &str = "state.json";
pub const SHAPE_CSV: &str = "shape.csv";
pub const SHAPE_SVG: &str = "shape.svg";
pub const CHECKPOINT_JSON: &str = "checkpoint.json";
/// The resolved case ([`crate::case::resolved`]): `drumline run DIR/case.toml` repeats the
/// run.
pub const CASE_TOML: &str = "case.toml";

/// Write `value` as JSON (pretty or compact) with a final newline. serde_json prints
/// floats in shortest round-trip form, so [`read_json`] gives back the same bits.
pub(crate) fn write_json<T: serde::Serialize>(
    value: &T,
    path: &std::path::Path,
    pretty: bool,
) -> std::io::Result<()> {
    let text = if pretty {
        serde_json::to_string_pretty(value)
    } else {
        serde_json::to_string(value)
    };
    let mut text = text.map_err(std::io::Error::other)?;
    text.push('\n');
    std::fs::write(path, text)
}

/// Read a JSON file written by [`write_json`], naming the file in a parse error.
pub(crate) fn read_json<T: serde::de::DeserializeOwned>(
    path: &std::path::Path,
) -> std::io::Result<T> {
    let text = std::fs::read_to_string(path)?;
    serde_json::from_str(&text).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("{}: {e}", path.display()),
        )
    })
}
