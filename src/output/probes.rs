//! `probes.csv`: `t, l, energy` and `(u, v, w)` at every probe, one row per sample,
//! streamed to disk while the integration runs.

use super::format::push_f64;
use crate::model::CableModel;
use crate::solver::SampleSink;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How often buffered rows reach the file at the latest (wall time), so that a run that
/// is killed or hangs loses at most this much of its output.
const FLUSH_EVERY: Duration = Duration::from_secs(1);

/// The CSV header for a case's probes: `t,l,energy,u@L,v@L,w@L,...` in case order.
pub fn header(labels: &[&str]) -> String {
    let mut h = String::from("t,l,energy");
    for label in labels {
        for c in ["u", "v", "w"] {
            h.push(',');
            h.push_str(c);
            h.push('@');
            h.push_str(label);
        }
    }
    h
}

/// A [`SampleSink`] that appends one CSV row per sample and remembers the last one.
pub struct ProbeWriter<'m> {
    model: &'m CableModel,
    path: PathBuf,
    out: BufWriter<File>,
    /// Reused row buffer (no allocation per sample once it has grown).
    line: String,
    last_flush: Instant,
    rows: u64,
    last_t: Option<f64>,
    last_y: Vec<f64>,
}

impl<'m> ProbeWriter<'m> {
    /// Create (truncate) `path` and write the header.
    pub fn create(path: &Path, model: &'m CableModel) -> io::Result<Self> {
        let mut out = BufWriter::new(File::create(path)?);
        let labels: Vec<&str> = model
            .case()
            .output
            .probes
            .iter()
            .map(|p| p.label.as_str())
            .collect();
        writeln!(out, "{}", header(&labels))?;
        out.flush()?;
        Ok(Self {
            model,
            path: path.to_path_buf(),
            out,
            line: String::with_capacity(64 + 72 * labels.len()),
            last_flush: Instant::now(),
            rows: 0,
            last_t: None,
            last_y: Vec::new(),
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Rows written so far (header excluded).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// The last sample written, `(t, y)`.
    pub fn last(&self) -> Option<(f64, &[f64])> {
        self.last_t.map(|t| (t, self.last_y.as_slice()))
    }

    /// Push everything buffered to the file.
    pub fn flush(&mut self) -> io::Result<()> {
        self.last_flush = Instant::now();
        self.out.flush()
    }
}

impl SampleSink for ProbeWriter<'_> {
    fn sample(&mut self, t: f64, y: &[f64]) -> io::Result<()> {
        let model = self.model;
        let q = &y[..model.layout().nq()];
        let line = &mut self.line;
        line.clear();
        push_f64(line, t);
        line.push(',');
        push_f64(line, model.motion().at(t).l);
        line.push(',');
        push_f64(line, model.energy(t, y));
        for probe in &model.case().output.probes {
            for d in model.displacement_at(q, probe.xi) {
                line.push(',');
                push_f64(line, d);
            }
        }
        line.push('\n');
        self.out.write_all(line.as_bytes())?;
        self.rows += 1;
        self.last_t = Some(t);
        if self.last_y.len() == y.len() {
            self.last_y.copy_from_slice(y);
        } else {
            self.last_y = y.to_vec();
        }
        if self.last_flush.elapsed() >= FLUSH_EVERY {
            self.flush()?;
        }
        Ok(())
    }
}

/// A `probes.csv` read back: column names and column-major values.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeTable {
    pub names: Vec<String>,
    pub columns: Vec<Vec<f64>>,
}

impl ProbeTable {
    /// Read a CSV of numbers with one header line. A truncated last line (a run killed
    /// mid-write) is dropped; any other malformed line is an error.
    pub fn read(path: &Path) -> io::Result<Self> {
        let text = std::fs::read_to_string(path)?;
        Self::parse(&text).map_err(|e| {
            io::Error::new(
                io::ErrorKind::InvalidData,
                format!("{}: {e}", path.display()),
            )
        })
    }

    pub fn parse(text: &str) -> Result<Self, String> {
        let mut lines = text.split_inclusive('\n');
        let header = lines.next().ok_or("empty file")?;
        let names: Vec<String> = header.trim_end().split(',').map(str::to_string).collect();
        if names.first().map(String::as_str) != Some("t") {
            return Err("the first column is not `t`".into());
        }
        let mut columns = vec![Vec::new(); names.len()];
        for (i, line) in lines.enumerate() {
            let complete = line.ends_with('\n');
            let fields: Vec<&str> = line.trim_end().split(',').collect();
            let parsed: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
            match parsed {
                Ok(v) if v.len() == names.len() => {
                    for (col, x) in columns.iter_mut().zip(v) {
                        col.push(x);
                    }
                }
                _ if !complete => break,
                _ => return Err(format!("line {}: malformed row", i + 2)),
            }
        }
        Ok(Self { names, columns })
    }

    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[i])
    }

    pub fn time(&self) -> &[f64] {
        &self.columns[0]
    }

    /// Probe labels in column order (from the `v@LABEL` columns).
    pub fn probe_labels(&self) -> Vec<String> {
        self.names
            .iter()
            .filter_map(|n| n.strip_prefix("v@").map(str::to_string))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::fixtures::string_case;

    #[test]
    fn header_has_one_triple_per_probe_in_case_order() {
        assert_eq!(
            header(&["0.5", "end"]),
            "t,l,energy,u@0.5,v@0.5,w@0.5,u@end,v@end,w@end"
        );
    }

    #[test]
    fn rows_stream_and_read_back_exactly() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("probes.csv");
        let case = string_case();
        let model = CableModel::new(&case).unwrap();
        let y0 = model.initial_state();
        let mut w = ProbeWriter::create(&path, &model).unwrap();
        let times = [0.0, 1e-3, 2.5e-3];
        for &t in &times {
            w.sample(t, &y0).unwrap();
        }
        assert_eq!(w.rows(), 3);
        assert_eq!(w.last().unwrap().0, 2.5e-3);
        w.flush().unwrap();
        let table = ProbeTable::read(&path).unwrap();
        assert_eq!(table.names.len(), 3 + 3 * case.output.probes.len());
        assert_eq!(table.time(), &times);
        // The midpoint probe of a sine of amplitude b on nodes at xi = k/4 reads b exactly
        // (node 2 sits at xi = 0.5); energy is printed exactly as the model computes it.
        let mid = table.column("v@0.5").unwrap();
        let b = 0.005;
        assert!((mid[0] - b).abs() <= 4.0 * f64::EPSILON * b);
        assert_eq!(table.column("energy").unwrap()[1], model.energy(1e-3, &y0));
        assert_eq!(table.column("l").unwrap()[2], model.motion().at(2.5e-3).l);
        assert_eq!(table.probe_labels(), vec!["0.25", "0.5", "1.0"]);
    }

    #[test]
    fn truncated_last_line_is_dropped_but_a_bad_line_is_an_error() {
        let t = ProbeTable::parse("t,x\n0,1\n1,2\n2,").unwrap();
        assert_eq!(t.rows(), 2);
        assert!(ProbeTable::parse("t,x\n0,1\nz,2\n3,4\n").is_err());
        assert!(ProbeTable::parse("x,t\n").is_err());
    }
}
