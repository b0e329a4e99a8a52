//! The files of one run directory, from opening (checked, created, locked, or continued from a
//! checkpoint) to the end; a run held in memory has the same writers writing no file.

use super::lock::{DirLock, LockError};
use super::{
    Physics, ProbeWriter, ShapeWriter, State, Status, Summary, CASE_TOML, CHECKPOINT_JSON,
    PROBES_CSV, SHAPE_CSV, STATE_JSON, SUMMARY_JSON,
};
use crate::config::Case;
use crate::output::Checkpoint;
use std::io;
use std::path::{Path, PathBuf};

/// Why a run directory could not be opened.
#[derive(Debug, thiserror::Error)]
pub(crate) enum OpenError {
    /// Bad input (exit 2): the path is a file, the directory is busy, or its outputs do
    /// not match the checkpoint.
    #[error("{0}")]
    Refused(String),
    /// The outputs could not be created.
    #[error("{what}: {source}")]
    Io {
        /// What was being done.
        what: String,
        /// What the OS said.
        source: io::Error,
    },
}

fn io_error(what: String) -> impl FnOnce(io::Error) -> OpenError {
    move |source| OpenError::Io { what, source }
}

/// An open run directory: held (locked) until dropped, with its two CSV writers; or, for
/// a run held in memory, the writers alone (nothing is written, so that both compute the
/// same numbers). `state.json` and `summary.json` are written at the start (a run killed
/// outright says "running") and at the end.
pub(crate) struct RunFiles<'m> {
    dir: Option<PathBuf>,
    /// The probe table, one row per sample.
    pub probes: ProbeWriter<'m>,
    /// The shape table, every node at intervals.
    pub shape: ShapeWriter<'m>,
    _lock: Option<DirLock>,
}

impl<'m> RunFiles<'m> {
    /// Open `dir` for the run of `case` (continuing `from`, a checkpoint in `dir`).
    /// Refused at once when `dir` names an existing file or another process writes it.
    /// A new run removes a checkpoint left in `dir` by an earlier run, which would
    /// otherwise resume into this run's files.
    pub(crate) fn open(
        dir: &Path,
        physics: &'m dyn Physics,
        case: &Case,
        from: Option<&Checkpoint>,
    ) -> Result<Self, OpenError> {
        refuse_a_file(dir)?;
        std::fs::create_dir_all(dir)
            .map_err(io_error(format!("cannot create {}", dir.display())))?;
        let lock = DirLock::acquire(dir).map_err(|e| match e {
            LockError::Busy { .. } => OpenError::Refused(e.to_string()),
            LockError::Io { path, source } => OpenError::Io {
                what: format!("cannot lock {path}"),
                source,
            },
        })?;
        let (csv, shape_csv) = (dir.join(PROBES_CSV), dir.join(SHAPE_CSV));
        let probes = &case.output.probes;
        let (shape_every, t_end) = (case.output.shape_interval, case.solver.t_end);
        let (probes, shape) = match from {
            None => {
                remove_if_present(&dir.join(CHECKPOINT_JSON))?;
                (
                    ProbeWriter::create(&csv, physics, probes)
                        .map_err(io_error(format!("cannot write {}", csv.display())))?,
                    ShapeWriter::create(&shape_csv, physics, shape_every, t_end)
                        .map_err(io_error(format!("cannot write {}", shape_csv.display())))?,
                )
            }
            Some(cp) => (
                ProbeWriter::resume(&csv, physics, probes, cp.probes_bytes, cp.probes_rows)
                    .map_err(cannot_resume)?,
                ShapeWriter::resume(
                    &shape_csv,
                    physics,
                    shape_every,
                    t_end,
                    cp.shape.unwrap_or((0, 0)),
                )
                .map_err(cannot_resume)?,
            ),
        };
        Ok(RunFiles {
            dir: Some(dir.to_path_buf()),
            probes,
            shape,
            _lock: Some(lock),
        })
    }

    /// The writers of a run held in memory: no directory, nothing written.
    pub(crate) fn in_memory(physics: &'m dyn Physics, case: &Case) -> Self {
        RunFiles {
            dir: None,
            probes: ProbeWriter::in_memory(physics, &case.output.probes),
            shape: ShapeWriter::in_memory(physics, case.output.shape_interval, case.solver.t_end),
            _lock: None,
        }
    }

    /// Keep the rows in memory too (`take_kept` of the writers).
    pub(crate) fn keep(self) -> Self {
        RunFiles {
            probes: self.probes.keep(),
            shape: self.shape.keep(),
            ..self
        }
    }

    /// `dir/name` (`None` in memory).
    pub(crate) fn path(&self, name: &str) -> Option<PathBuf> {
        self.dir.as_ref().map(|d| d.join(name))
    }

    /// `case.toml` (the resolved case, `case_toml`), `state.json` and `summary.json`
    /// (status "running") at the start: a run killed outright says so, and its state is
    /// the one it started from.
    pub(crate) fn write_initial(
        &self,
        summary: &Summary,
        state: &State,
        case_toml: &str,
    ) -> Result<(), OpenError> {
        let Some(dir) = &self.dir else {
            return Ok(());
        };
        for (name, written) in [
            (
                CASE_TOML,
                super::write_atomically(&dir.join(CASE_TOML), case_toml.as_bytes()),
            ),
            (STATE_JSON, state.write(&dir.join(STATE_JSON))),
            (SUMMARY_JSON, summary.write(&dir.join(SUMMARY_JSON))),
        ] {
            written.map_err(io_error(format!(
                "cannot write {}",
                dir.join(name).display()
            )))?;
        }
        // The final state differs from this one only in its numbers `t` and `y` (on the
        // run's largest mesh, if a pay-out bisects it), each at most 24 characters (the
        // shortest round-trip form of an f64, `-2.2250738585072014e-308`); the final
        // summary adds the statistics, warnings and tension statistics (a few KiB).
        let largest_y = crate::mesh::Plan::of_case(&state.case).map_or(0, |plan| {
            let m = &state.case.model;
            let layout = crate::model::layout::Layout::new(
                plan.max_elements(),
                m.dimension,
                state.case.end.condition,
            );
            2 * layout.nq()
        });
        for (name, room) in [
            (STATE_JSON, 24 * (largest_y.max(state.y.len()) + 1)),
            (SUMMARY_JSON, 16 << 10),
        ] {
            let path = dir.join(name);
            let written = std::fs::metadata(&path).map_or(0, |m| m.len() as usize);
            super::reserve_rewrite(&path, written + room).map_err(io_error(format!(
                "cannot reserve space for {}",
                path.display()
            )))?;
        }
        Ok(())
    }

    /// Flush both tables; the first error is the one returned.
    pub(crate) fn flush(&mut self) -> io::Result<()> {
        let probes = self.probes.flush();
        probes.and(self.shape.flush())
    }

    /// The final `state.json` and `summary.json` (the state first: if the summary cannot
    /// be written either, the state is still there). `failure` is the first thing that
    /// went wrong, if anything did: the summary then says "failed" with it as the reason.
    /// Returns the reason, with whatever else failed while writing appended.
    pub(crate) fn finish(
        &self,
        state: &State,
        summary: &mut Summary,
        mut failure: Option<String>,
    ) -> Option<String> {
        let mut later = Vec::new();
        let mut note = |failure: &mut Option<String>, what: String| match failure {
            None => *failure = Some(what),
            Some(_) => later.push(what),
        };
        if let Some(Err(e)) = self.path(STATE_JSON).map(|p| state.write(&p)) {
            note(&mut failure, format!("cannot write {STATE_JSON}: {e}"));
        }
        if let Some(reason) = &failure {
            summary.status = Status::Failed;
            summary.reason = Some(reason.clone());
        }
        if let Some(Err(e)) = self.path(SUMMARY_JSON).map(|p| summary.write(&p)) {
            note(&mut failure, format!("cannot write {SUMMARY_JSON}: {e}"));
        }
        failure.map(|first| {
            if later.is_empty() {
                first
            } else {
                format!("{first} (then also: {})", later.join("; "))
            }
        })
    }
}

/// An output path that names an existing file (not a directory) is bad input.
pub(crate) fn refuse_a_file(dir: &Path) -> Result<(), OpenError> {
    match std::fs::metadata(dir) {
        Ok(m) if !m.is_dir() => Err(OpenError::Refused(format!(
            "{}: an existing file, not a directory: the outputs need a directory of their \
             own (--out DIR)",
            dir.display()
        ))),
        _ => Ok(()),
    }
}

fn remove_if_present(path: &Path) -> Result<(), OpenError> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != io::ErrorKind::NotFound => Err(OpenError::Io {
            what: format!("cannot remove the stale {}", path.display()),
            source: e,
        }),
        _ => Ok(()),
    }
}

/// Outputs that do not match their checkpoint (another case's columns, a file shorter
/// than recorded) are bad input; anything else is an I/O failure.
fn cannot_resume(e: io::Error) -> OpenError {
    if e.kind() == io::ErrorKind::InvalidData {
        OpenError::Refused(format!("cannot resume: {e}"))
    } else {
        OpenError::Io {
            what: "cannot resume".into(),
            source: e,
        }
    }
}
