//! The cells of one run in `sweep.csv`, read from its directory (or, for Python, its results in
//! memory): status, counts, statistics, peak fits, offset (the columns: docs/sweeps.md).

use super::extremes::pot_cells;
use super::table::{number, Row, CHANNEL_STATS, OFFSET_MAX, RUN_STATISTICS};
use crate::output::Channel;
use crate::output::{read_json, ProbeTable, PROBES_CSV, SUMMARY_JSON};
use std::io;
use std::path::Path;

/// The cells a run directory gives: its status, solver counts and statistics from
/// `summary.json`, its channel statistics from `probes.csv` ([`result_cells`]). `None`
/// when the run has not started (no `summary.json`).
pub(crate) fn run_cells(dir: &Path) -> io::Result<Option<Row>> {
    let summary: serde_json::Value = match read_json(&dir.join(SUMMARY_JSON)) {
        Ok(v) => v,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e),
    };
    let table = ProbeTable::read(&dir.join(PROBES_CSV))?;
    Ok(Some(result_cells(&summary, &table)))
}

/// The cells of one run from its summary (the `summary.json` content) and its probe
/// table: one definition for `sweep.csv` and for the rows of the Python package's
/// `drumline.sweep`, which holds its results in memory.
pub fn result_cells(summary: &serde_json::Value, table: &ProbeTable) -> Row {
    let mut row = Row::new();
    let text = |v: &serde_json::Value| match v {
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Number(n) => n.as_f64().map(number).unwrap_or_default(),
        other => other.to_string(),
    };
    for (field, column) in [
        ("status", "status"),
        ("steps", "steps"),
        ("wall_seconds", "wall_seconds"),
        ("reason", "message"),
    ] {
        if let Some(v) = summary.get(field) {
            row.insert(column.into(), text(v));
        }
    }
    if let Some(stats) = summary.get(RUN_STATISTICS) {
        flatten_numbers(RUN_STATISTICS, stats, &mut row);
    }
    // The run's statistics window (`output.statistics_from` of its resolved case): one
    // definition for the run's own statistics and the sweep's channel statistics.
    let from = summary
        .pointer("/case/output/statistics_from")
        .and_then(serde_json::Value::as_f64)
        .unwrap_or(0.0);
    channel_cells(table, from, &mut row);
    row
}

/// Every number below `value`, named by its dotted path under `prefix`.
fn flatten_numbers(prefix: &str, value: &serde_json::Value, row: &mut Row) {
    match value {
        serde_json::Value::Number(n) => {
            if let Some(x) = n.as_f64() {
                row.insert(prefix.to_string(), number(x));
            }
        }
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                flatten_numbers(&format!("{prefix}.{k}"), v, row);
            }
        }
        _ => {}
    }
}

/// `duration_s`, the tension channels' statistics and the body's largest offset, over the
/// samples at `from` [s] onward (the offset measured from the body's position at the
/// first sample, t = 0: the static position of a case that starts in its steady state).
fn channel_cells(table: &ProbeTable, from: f64, row: &mut Row) {
    let t = table.time();
    let start = t.partition_point(|&ti| ti < from);
    let window = &t[start..];
    if let (Some(first), Some(last)) = (window.first(), window.last()) {
        row.insert("duration_s".into(), number(last - first));
    }
    let tensions = table.channels().into_iter().filter_map(|c| match c {
        Channel::Tension { at } => Some(at.label),
        _ => None,
    });
    for name in tensions {
        let Some(x) = table.column(&format!("N@{name}")) else {
            continue;
        };
        let x = &x[start.min(x.len())..];
        if x.is_empty() {
            continue;
        }
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let std = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
        let max = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = x.iter().copied().fold(f64::INFINITY, f64::min);
        for (stat, v) in CHANNEL_STATS.iter().zip([max, min, mean, std]) {
            row.insert(format!("N@{name}.{stat}"), number(v));
        }
        if let (Some(first), Some(last)) = (window.first(), window.last()) {
            pot_cells(&format!("N@{name}"), x, last - first, row);
        }
    }
    let horizontal: Vec<&[f64]> = ["y@end", "z@end"]
        .iter()
        .filter_map(|c| table.column(c))
        .filter(|c| !c.is_empty())
        .collect();
    if !horizontal.is_empty() && start < t.len() {
        let offset = (start..t.len())
            .map(|i| {
                horizontal
                    .iter()
                    .map(|c| (c[i] - c[0]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(0.0, f64::max);
        row.insert(OFFSET_MAX.into(), number(offset));
    }
}
