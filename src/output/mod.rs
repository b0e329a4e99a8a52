//! Run outputs, written as they are computed so that a long or failing run leaves everything it got
//! to on disk (the files and their columns: docs/case-keys.md, "Outputs").

pub(crate) mod channels;
pub(crate) mod checkpoint;
pub(crate) mod compensator;
pub(crate) mod files;
pub(crate) mod format;
pub mod lock;
pub(crate) mod physics;
pub mod probes;
pub(crate) mod rows;
pub(crate) mod seabed;
pub(crate) mod shape;
pub(crate) mod state;
pub(crate) mod summary;
pub(crate) mod tension_statistics;
pub(crate) mod winch;

pub use channels::Channel;
pub(crate) use checkpoint::Checkpoint;
pub(crate) use physics::Physics;
pub use probes::{ProbeTable, ProbeWriter};
pub(crate) use shape::ShapeWriter;
pub use state::State;
pub use summary::{Status, Summary, SOURCE_COMMIT};

/// `probes.csv`: one row per sample (in a run directory, as all the names below).
pub const PROBES_CSV: &str = "probes.csv";
/// `probes.svg`: the probe channels against time.
pub(crate) const PROBES_SVG: &str = "probes.svg";
/// `summary.json`: what ran and how it ended ([`Summary`]).
pub(crate) const SUMMARY_JSON: &str = "summary.json";
/// `state.json`: the last good state with its case ([`State`]).
pub(crate) const STATE_JSON: &str = "state.json";
/// `shape.csv`: every node at intervals.
pub(crate) const SHAPE_CSV: &str = "shape.csv";
/// `shape.svg`: the cable's shape at intervals.
pub(crate) const SHAPE_SVG: &str = "shape.svg";
/// `checkpoint.json`: what `drumline resume` continues from ([`Checkpoint`]).
pub(crate) const CHECKPOINT_JSON: &str = "checkpoint.json";
/// `drumline.lock`: the lock of a directory being written ([`lock::DirLock`]).
pub(crate) const LOCK_FILE: &str = "drumline.lock";
/// `comparison.json` of `drumline compare`.
pub(crate) const COMPARISON_JSON: &str = "comparison.json";
/// `comparison.svg` of `drumline compare`.
pub(crate) const COMPARISON_SVG: &str = "comparison.svg";
/// `modes.json` of `drumline modes --out`.
pub(crate) const MODES_JSON: &str = "modes.json";
/// `convergence.json` of `drumline converge`.
pub const CONVERGENCE_JSON: &str = "convergence.json";
/// `convergence.svg` of `drumline converge`.
pub(crate) const CONVERGENCE_SVG: &str = "convergence.svg";
/// `convergence.png` of `drumline converge`.
pub(crate) const CONVERGENCE_PNG: &str = "convergence.png";
/// The resolved case ([`crate::case::resolved`]): `drumline run DIR/case.toml` repeats the
/// run.
pub(crate) const CASE_TOML: &str = "case.toml";

/// Write `value` as JSON (pretty or compact) with a final newline, whole or not at all:
/// into a temporary file beside `path`, then renamed over it (a reader, or a run killed
/// while writing, never sees half a file). serde_json prints floats in shortest
/// round-trip form, so [`read_json`] gives back the same bits.
pub(crate) fn write_json<T: serde::Serialize + ?Sized>(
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
    write_atomically(path, text.as_bytes())
}

/// The temporary file beside `path` that [`write_atomically`] writes and renames.
fn temporary_of(path: &std::path::Path) -> std::path::PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Write `bytes` to `path` through a temporary file in the same directory and a rename,
/// so that `path` holds either its old content or all of the new. A temporary file
/// left by [`reserve_rewrite`] is written over in place: its blocks are already the
/// file's, so that a disk filled meanwhile (by `probes.csv`) cannot refuse the write.
pub(crate) fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let tmp = temporary_of(path);
    let over = || -> std::io::Result<()> {
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(false)
            .open(&tmp)?;
        file.write_all(bytes)?;
        file.set_len(bytes.len() as u64)?;
        file.sync_data()
    };
    let written = over().and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// Hold `bytes` of disk for the next [`write_atomically`] of `path` (the final
/// `summary.json` and `state.json` of a run, whose outputs may fill the disk first).
pub(crate) fn reserve_rewrite(path: &std::path::Path, bytes: usize) -> std::io::Result<()> {
    std::fs::write(temporary_of(path), vec![b' '; bytes])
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
