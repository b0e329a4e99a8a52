//! `checkpoint.json`: everything `drumline resume` needs to continue a run and append to the same
//! outputs (docs/long-runs-and-checkpoints.md).

use crate::config::Case;
use crate::solver::StepState;
use serde::{Deserialize, Serialize};
use std::io;
use std::path::Path;

/// Bumped whenever the fields below change meaning.
pub(crate) const FORMAT: u32 = 1;

/// Everything needed to continue a run where it stopped (`checkpoint.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Checkpoint {
    /// The layout version, [`FORMAT`].
    pub format: u32,
    /// The version of drumline that wrote it.
    pub drumline_version: String,
    /// The integrator's name (as in `summary.json`).
    pub method: String,
    /// The time of the state [s].
    pub t: f64,
    /// The state `y = (q, p)` at `t`.
    pub y: Vec<f64>,
    /// The case of the run.
    pub case: Case,
    /// RK45's state after the step that ended at `t` (absent for CVODE and IDA).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rk45: Option<StepState>,
    /// `probes.csv`: bytes (header included) and sample rows.
    pub probes_bytes: u64,
    /// The sample rows of `probes.csv` (see `probes_bytes`).
    pub probes_rows: u64,
    /// `shape.csv`: bytes, and the index of the next due snapshot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<(u64, u64)>,
    /// Simulated seconds between checkpoints, and the index of the next one due.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_every: Option<f64>,
    /// The index of the next checkpoint due (see `checkpoint_every`).
    pub next_checkpoint: u64,
    /// Wall time spent on the run so far [s].
    pub wall_seconds: f64,
    /// The run reached `case.solver.t_end`: `(t, y)` is its final state and the outputs
    /// are complete. Resuming it to the same end changes nothing; a later end continues.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub finished: bool,
    /// The `solver.t_end` at which the defaults derived from it (`output.interval`,
    /// `output.shape_interval`) were resolved, when a resume has moved the end on since
    /// (absent: `case.solver.t_end`). The run keeps those defaults to its new end, so the
    /// case given to a later resume is resolved at this end to compare equal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub defaults_t_end: Option<f64>,
}

/// A checkpoint that cannot be used: which key, and why.
#[derive(Debug, thiserror::Error)]
pub(crate) enum CheckpointError {
    #[error("{path}: {source}")]
    /// The file cannot be read or written.
    Io {
        /// The checkpoint file.
        path: String,
        /// The I/O error.
        source: io::Error,
    },
    #[error("{path}: `{key}`: {reason}")]
    /// The file is readable but does not fit this run.
    Refused {
        /// The checkpoint file.
        path: String,
        /// The key it refuses on.
        key: String,
        /// Why.
        reason: String,
    },
}

impl Checkpoint {
    /// The `solver.t_end` the case's defaults were resolved at (see `defaults_t_end`).
    pub(crate) fn defaults_resolved_at(&self) -> f64 {
        self.defaults_t_end.unwrap_or(self.case.solver.t_end)
    }

    /// Write `path` whole or not at all (temporary file, then rename).
    pub(crate) fn write(&self, path: &Path) -> io::Result<()> {
        super::write_json(self, path, false).map_err(|e| super::rows::named(path, e))
    }

    /// Read a checkpoint written by this drumline version.
    pub(crate) fn read(path: &Path) -> Result<Self, CheckpointError> {
        let shown = path.display().to_string();
        let io = |source| CheckpointError::Io {
            path: shown.clone(),
            source,
        };
        let refused = |key: &str, reason: String| CheckpointError::Refused {
            path: shown.clone(),
            key: key.into(),
            reason,
        };
        let text = std::fs::read_to_string(path).map_err(io)?;
        let value: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| refused("format", format!("not a drumline checkpoint ({e})")))?;
        match value.get("format").and_then(|v| v.as_u64()) {
            Some(f) if f == u64::from(FORMAT) => {}
            Some(f) => {
                return Err(refused(
                    "format",
                    format!("checkpoint format {f}, this drumline reads format {FORMAT}"),
                ))
            }
            None => {
                return Err(refused(
                    "format",
                    "missing: not a drumline checkpoint".into(),
                ))
            }
        }
        let version = value
            .get("drumline_version")
            .and_then(|v| v.as_str())
            .unwrap_or("");
        let ours = env!("CARGO_PKG_VERSION");
        if version != ours {
            return Err(refused(
                "drumline_version",
                format!(
                    "written by drumline {version:?}, this is {ours}: resume with that version"
                ),
            ));
        }
        serde_json::from_value(value).map_err(|e| refused("case", e.to_string()))
    }
}

/// The first key (dotted path) at which two cases differ, with both values, ignoring
/// `solver.t_end` (a resumed run may be continued further than it was planned) and
/// `solver.max_steps` (a run stopped by its step limit may be given a larger one).
pub(crate) fn first_difference(
    checkpoint: &Case,
    given: &Case,
) -> Option<(String, String, String)> {
    let mut a = serde_json::to_value(checkpoint).ok()?;
    let mut b = serde_json::to_value(given).ok()?;
    for v in [&mut a, &mut b] {
        // A resumed run may end later, and may take more steps (a run that hit its step
        // limit continues with a larger one), whether asked for or resolved.
        for section in ["solver", "request"] {
            if let Some(s) = v.get_mut(section).and_then(|s| s.as_object_mut()) {
                s.remove("t_end");
                s.remove("max_steps");
            }
        }
    }
    diff("", &a, &b)
}

fn diff(
    key: &str,
    a: &serde_json::Value,
    b: &serde_json::Value,
) -> Option<(String, String, String)> {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter().find_map(|k| {
                let sub = if key.is_empty() {
                    k.clone()
                } else {
                    format!("{key}.{k}")
                };
                diff(
                    &sub,
                    x.get(k).unwrap_or(&Value::Null),
                    y.get(k).unwrap_or(&Value::Null),
                )
            })
        }
        _ if a == b => None,
        _ => Some((key.to_string(), a.to_string(), b.to_string())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::fixtures::string_case;

    fn checkpoint() -> Checkpoint {
        Checkpoint {
            format: FORMAT,
            drumline_version: env!("CARGO_PKG_VERSION").into(),
            method: "rk45".into(),
            t: 0.1 + 0.2,
            y: vec![1.0 / 3.0, -2.5e-300],
            case: string_case(),
            rk45: None,
            probes_bytes: 1234,
            probes_rows: 7,
            shape: Some((99, 3)),
            checkpoint_every: Some(0.5),
            next_checkpoint: 1,
            wall_seconds: 0.25,
            finished: false,
            defaults_t_end: None,
        }
    }

    #[test]
    fn round_trips_and_refuses_other_versions() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("checkpoint.json");
        let c = checkpoint();
        c.write(&p).unwrap();
        assert!(!dir.path().join("checkpoint.json.tmp").exists());
        assert_eq!(Checkpoint::read(&p).unwrap(), c);
        let old = Checkpoint {
            drumline_version: "0.0.1".into(),
            ..c.clone()
        };
        old.write(&p).unwrap();
        let e = Checkpoint::read(&p).unwrap_err().to_string();
        assert!(
            e.contains("`drumline_version`") && e.contains("0.0.1"),
            "{e}"
        );
        std::fs::write(&p, "{\"format\": 99}").unwrap();
        let e = Checkpoint::read(&p).unwrap_err().to_string();
        assert!(e.contains("`format`") && e.contains("99"), "{e}");
    }

    /// RK45's step state sits in `rk45` with the method's memory beside the neutral
    /// fields (the layout of the file before the state became method-neutral).
    #[test]
    fn a_step_state_round_trips_with_its_memory_inline() {
        use crate::solver::{MethodMemory, Rk45Memory, StepState};
        let state = StepState {
            t: 0.3,
            y: vec![1.0, -2.0],
            h: 1e-3,
            h_max: 0.5,
            attempts: 12,
            stats: crate::solver::Stats::default(),
            memory: MethodMemory::Rk45(Rk45Memory {
                k1: vec![0.25, 1.0 / 3.0],
                err_old: 0.125,
                stiff_run: 2,
                nonstiff_run: 1,
                stiff_fired: false,
            }),
        };
        let c = Checkpoint {
            rk45: Some(state),
            ..checkpoint()
        };
        let value = serde_json::to_value(&c).unwrap();
        let keys: Vec<&str> = value["rk45"]
            .as_object()
            .unwrap()
            .keys()
            .map(|k| k.as_str())
            .collect();
        for k in [
            "t",
            "y",
            "k1",
            "h",
            "h_max",
            "err_old",
            "attempts",
            "stiff_run",
        ] {
            assert!(keys.contains(&k), "{k} in {keys:?}");
        }
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("checkpoint.json");
        c.write(&p).unwrap();
        assert_eq!(Checkpoint::read(&p).unwrap(), c);
    }

    #[test]
    fn the_first_differing_key_is_named_and_t_end_may_grow() {
        let a = string_case();
        let mut b = a.clone();
        b.solver.t_end = 10.0;
        assert_eq!(first_difference(&a, &b), None);
        b.cable.length = 0.75;
        let (key, was, is) = first_difference(&a, &b).unwrap();
        assert_eq!(
            (key.as_str(), was.as_str(), is.as_str()),
            ("cable.length", "0.5", "0.75")
        );
    }
}
