//! `summary.json`: what ran, how it ended, the solver's statistics and the CSV files' columns with
//! their units (docs/case-keys.md, "Outputs").

use super::channels::ColumnUnit;
use super::tension_statistics::TensionStatistics;
use crate::solver::Stats;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io;
use std::path::Path;

/// How a run ended (`summary.json` `status`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Reached `solver.t_end`.
    Ok,
    /// The integrator failed (see `reason`).
    Failed,
    /// Stopped by the user (SIGINT); the outputs hold what was computed.
    Interrupted,
    /// Still running (or killed outright: no final summary was written).
    Running,
}

/// What a run did (`summary.json`), written at the start, updated and rewritten at the end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The case's title.
    pub title: String,
    /// The version of drumline that ran.
    pub drumline_version: String,
    /// The git commit drumline was built from (`unknown` outside a git checkout).
    #[serde(default)]
    pub source_commit: String,
    /// The method used.
    pub method: String,
    /// Why: what `solver.method = "auto"` estimated and chose (absent when the case or
    /// `--method` named the method).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method_reason: Option<String>,
    /// How the run ended.
    pub status: Status,
    /// Why the run failed (what, when, what to try); absent on success.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Requested end time \[s\].
    pub t_end: f64,
    /// Time of the last sample written \[s\].
    pub t_reached: f64,
    /// Rows in `probes.csv`.
    pub samples: u64,
    /// Elements at the start (`model.elements`; see `mesh_changes`).
    pub elements: usize,
    /// Size of the first-order system `y = (q, p)` at the start.
    pub unknowns: usize,
    /// The mesh changes made up to `t_reached` (`model.max_element_length`,
    /// `model.min_element_length`), in time order; empty for a fixed mesh.
    #[serde(default)]
    pub mesh_changes: Vec<crate::mesh::MeshChange>,
    /// The integrator's statistics (flattened into the top level).
    #[serde(flatten)]
    pub stats: Stats,
    /// The tension's extremes, slack and snap loads over the run (at every accepted
    /// step, from `output.statistics_from`); absent while the run is in progress.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tension_statistics: Option<TensionStatistics>,
    /// What the run warned about (also printed on stderr): slack, long slack, stiffness.
    #[serde(default)]
    pub warnings: Vec<String>,
    /// Wall time of the run \[s\].
    pub wall_seconds: f64,
    /// What a tension-controlled winch did (`motion.law = "tension"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub winch: Option<super::winch::WinchSummary>,
    /// What a passive heave compensator did (`[vessel.compensator]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compensator: Option<super::compensator::CompensatorSummary>,
    /// A staged winch program (`[[motion.stage]]`): each stage's law, end, and start.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub program: Vec<crate::stages_run::StageRecord>,
    /// Landing and lift-off of the end body (with `[seabed]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seabed: Option<super::seabed::SeabedSummary>,
    /// The columns of each CSV file written (`probes.csv`, `shape.csv`), in file order,
    /// with their SI units.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub columns: BTreeMap<String, Vec<ColumnUnit>>,
    /// The resolved case, key for key as a case file writes it
    /// ([`crate::case::resolved`]): with it the run can be repeated from this file alone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<serde_json::Value>,
}

/// The commit the running drumline was built from (`unknown` without git at build time).
pub const SOURCE_COMMIT: &str = env!("DRUMLINE_SOURCE_COMMIT");

impl Summary {
    /// Write `path` (pretty JSON).
    pub fn write(&self, path: &Path) -> io::Result<()> {
        super::write_json(self, path, true)
    }

    /// Read a `summary.json`.
    pub fn read(path: &Path) -> io::Result<Self> {
        super::read_json(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_flat_and_status_lowercase() {
        let s = Summary {
            title: "x".into(),
            drumline_version: env!("CARGO_PKG_VERSION").into(),
            source_commit: SOURCE_COMMIT.into(),
            method: "rk45".into(),
            method_reason: None,
            status: Status::Failed,
            reason: Some("boom".into()),
            t_end: 1.0,
            t_reached: 0.5,
            samples: 6,
            elements: 4,
            unknowns: 6,
            mesh_changes: Vec::new(),
            stats: Stats {
                steps: 5,
                ..Stats::default()
            },
            tension_statistics: None,
            winch: None,
            compensator: None,
            program: Vec::new(),
            warnings: Vec::new(),
            wall_seconds: 0.1,
            seabed: None,
            columns: BTreeMap::from([(
                "probes.csv".to_string(),
                vec![ColumnUnit::new("t", "s"), ColumnUnit::new("N@0", "N")],
            )]),
            case: Some(serde_json::json!({ "cable": { "length": 0.5 } })),
        };
        let v: serde_json::Value = serde_json::to_value(&s).unwrap();
        assert_eq!(v["case"]["cable"]["length"], 0.5);
        assert_eq!(v["status"], "failed");
        assert_eq!(v["steps"], 5);
        assert_eq!(v["rhs_evals"], 0);
        assert_eq!(v["reason"], "boom");
        assert_eq!(v["columns"]["probes.csv"][1]["unit"], "N");
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("summary.json");
        s.write(&p).unwrap();
        assert_eq!(Summary::read(&p).unwrap(), s);
        let ok = Summary {
            status: Status::Ok,
            reason: None,
            ..s
        };
        let v: serde_json::Value = serde_json::to_value(&ok).unwrap();
        assert_eq!(v["status"], "ok");
        assert!(v.get("reason").is_none());
    }
}
