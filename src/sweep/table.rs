//! The tables of a sweep, `sweep.csv` (one row per run, [`Table`]; its columns: docs/sweeps.md,
//! "Outputs") and `summary.csv`, built from the run directories alone, so resumed or merged agree.

use crate::output::format::push_f64;
use std::collections::BTreeMap;
use std::io;
use std::path::Path;

/// One run's cells, by column name.
pub(crate) type Row = BTreeMap<String, String>;

/// A table of text cells (numbers in shortest round-trip form), as written to CSV.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Table {
    /// Column names, in order.
    pub columns: Vec<String>,
    /// Rows of cells, one per column (empty: no value).
    pub rows: Vec<Vec<String>>,
}

/// The statistics suffixes of a tension channel's columns, in column order.
pub(crate) const CHANNEL_STATS: [&str; 4] = ["max", "min", "mean", "std"];
/// The body's largest horizontal offset from its position at t = 0 [m].
pub(crate) const OFFSET_MAX: &str = "offset.max";
/// The prefix of the statistics copied from a run's `summary.json`.
pub(crate) const RUN_STATISTICS: &str = "tension_statistics";
/// The per-seed fit fields of the peaks-over-threshold estimator in `sweep.csv`
/// (`super::extremes`).
pub(crate) const POT_FIELDS: [&str; 4] = ["threshold", "scale", "shape", "rate"];
/// Their prefixes: the peaks (maxima) and the troughs (minima, of the negated record).
pub(crate) const POT_SIDES: [&str; 2] = ["pot_max", "pot_min"];

impl Table {
    /// Assemble rows into a table with the canonical column order (see the module
    /// documentation): the same rows give the same table, whatever their origin.
    pub(crate) fn from_rows(keys: &[String], seeds: bool, rows: &[Row]) -> Table {
        let mut head = vec!["run".to_string()];
        head.extend(keys.iter().cloned());
        if seeds {
            head.push("seed".into());
        }
        head.extend(["status", "steps", "wall_seconds", "duration_s"].map(String::from));
        let mut rest: Vec<&String> = rows
            .iter()
            .flat_map(|r| r.keys())
            .filter(|c| !head.contains(c))
            .collect();
        rest.sort_by(|a, b| {
            rank(a)
                .partial_cmp(&rank(b))
                .unwrap_or(std::cmp::Ordering::Equal)
                .then_with(|| a.cmp(b))
        });
        rest.dedup();
        let mut columns: Vec<String> = head.into_iter().chain(rest.into_iter().cloned()).collect();
        // Always there (empty when every run finished), so that readers of the table
        // need not ask whether a run failed to find the column.
        if !columns.iter().any(|c| c == "message") {
            columns.push("message".into());
        }
        let rows = rows
            .iter()
            .map(|r| {
                columns
                    .iter()
                    .map(|c| r.get(c).cloned().unwrap_or_default())
                    .collect()
            })
            .collect();
        Table { columns, rows }
    }

    /// The rows as maps (empty cells left out): the inverse of [`Table::from_rows`].
    pub(crate) fn to_rows(&self) -> Vec<Row> {
        self.rows
            .iter()
            .map(|r| {
                self.columns
                    .iter()
                    .zip(r)
                    .filter(|(_, v)| !v.is_empty())
                    .map(|(c, v)| (c.clone(), v.clone()))
                    .collect()
            })
            .collect()
    }

    /// The cells of a column.
    pub fn column(&self, name: &str) -> Option<Vec<&str>> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[i].as_str()).collect())
    }

    /// CSV text: a header, then one line per row; cells with commas, quotes or line
    /// breaks quoted (`"`, doubled inside).
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        for line in std::iter::once(&self.columns).chain(&self.rows) {
            let cells: Vec<String> = line.iter().map(|c| quote(c)).collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }

    /// Parse [`Table::to_csv`]'s text (or a spreadsheet's save of it, byte-order mark
    /// included).
    pub(crate) fn parse_csv(text: &str) -> Result<Table, String> {
        let mut lines = parse_records(crate::case::without_bom(text))?.into_iter();
        let columns = lines.next().ok_or("empty: no header")?;
        let rows: Vec<Vec<String>> = lines.collect();
        if let Some((i, r)) = rows
            .iter()
            .enumerate()
            .find(|(_, r)| r.len() != columns.len())
        {
            return Err(format!(
                "row {}: {} cells for {} columns",
                i + 2,
                r.len(),
                columns.len()
            ));
        }
        Ok(Table { columns, rows })
    }

    /// Read a CSV file written by [`Table::write`].
    pub fn read(path: &Path) -> io::Result<Table> {
        let text = std::fs::read_to_string(path)?;
        Table::parse_csv(&text).map_err(|e| {
            io::Error::new(
                io::ErrorKind::InvalidData,
                format!("{}: {e}", path.display()),
            )
        })
    }

    /// Write the CSV whole or not at all.
    pub fn write(&self, path: &Path) -> io::Result<()> {
        crate::output::write_atomically(path, self.to_csv().as_bytes())
    }
}

/// Where a column after the fixed head goes: the run's own statistics, then the tension
/// channels by position along the cable (drum first) and statistic, then the offset,
/// then anything else by name, and `message` last.
fn rank(column: &str) -> (u8, f64, usize, String) {
    if column.starts_with(RUN_STATISTICS) {
        return (0, 0.0, 0, column.into());
    }
    if let Some((channel, stat)) = column.rsplit_once('.') {
        if let (Some(at), Some(k)) = (
            channel.strip_prefix("N@"),
            CHANNEL_STATS.iter().position(|s| *s == stat),
        ) {
            return (1, at.parse().unwrap_or(f64::INFINITY), k, channel.into());
        }
        // A channel's peak fits (`N@P.pot_max.shape`) follow its statistics.
        if let Some((channel, side)) = channel.rsplit_once('.') {
            if let (Some(at), Some(i), Some(j)) = (
                channel.strip_prefix("N@"),
                POT_SIDES.iter().position(|s| *s == side),
                POT_FIELDS.iter().position(|f| *f == stat),
            ) {
                let k = CHANNEL_STATS.len() + i * POT_FIELDS.len() + j;
                return (1, at.parse().unwrap_or(f64::INFINITY), k, channel.into());
            }
        }
    }
    match column {
        OFFSET_MAX => (2, 0.0, 0, String::new()),
        "message" => (4, 0.0, 0, String::new()),
        _ => (3, 0.0, 0, column.into()),
    }
}

fn quote(cell: &str) -> String {
    if cell.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", cell.replace('"', "\"\""))
    } else {
        cell.to_string()
    }
}

/// CSV records (RFC 4180 quoting).
fn parse_records(text: &str) -> Result<Vec<Vec<String>>, String> {
    let mut records = Vec::new();
    let (mut record, mut cell) = (Vec::new(), String::new());
    let mut chars = text.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                cell.push('"');
            }
            (true, '"') => quoted = false,
            (true, _) => cell.push(c),
            (false, '"') if cell.is_empty() => quoted = true,
            (false, ',') => record.push(std::mem::take(&mut cell)),
            (false, '\n') => {
                record.push(std::mem::take(&mut cell));
                records.push(std::mem::take(&mut record));
            }
            (false, '\r') => {}
            (false, _) => cell.push(c),
        }
    }
    if quoted {
        return Err("an unterminated quoted cell".into());
    }
    if !cell.is_empty() || !record.is_empty() {
        record.push(cell);
        records.push(record);
    }
    Ok(records)
}

/// A number as the tables print it.
pub(crate) fn number(x: f64) -> String {
    let mut s = String::new();
    push_f64(&mut s, x);
    s
}

/// A row from `(column, cell)` pairs, for the sweep's tests.
#[cfg(test)]
pub(crate) fn row(cells: &[(&str, &str)]) -> Row {
    cells
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_take_one_order_whatever_the_rows_and_csv_round_trips() {
        let keys = vec!["cable.length".to_string()];
        let a = row(&[
            ("run", "1"),
            ("cable.length", "500"),
            ("message", "boom, \"bad\""),
            ("N@1.0.max", "2"),
            ("N@0.std", "1"),
            ("N@0.max", "3"),
            ("N@0.pot_max.shape", "2"),
            ("offset.max", "4"),
            ("tension_statistics.slack_seconds", "0"),
            ("status", "failed"),
        ]);
        let b = row(&[("run", "2"), ("cable.length", "[1, 2]"), ("status", "ok")]);
        let t = Table::from_rows(&keys, false, &[a.clone(), b.clone()]);
        assert_eq!(
            t.columns,
            [
                "run",
                "cable.length",
                "status",
                "steps",
                "wall_seconds",
                "duration_s",
                "tension_statistics.slack_seconds",
                "N@0.max",
                "N@0.std",
                "N@0.pot_max.shape",
                "N@1.0.max",
                "offset.max",
                "message"
            ]
        );
        assert_eq!(Table::from_rows(&keys, false, &[a, b]), t);
        let back = Table::parse_csv(&t.to_csv()).unwrap();
        assert_eq!(back, t);
        assert_eq!(Table::from_rows(&keys, false, &back.to_rows()), t);
    }
}
