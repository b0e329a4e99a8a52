//! `probes.csv`, one row per sample and one typed column per [`Channel`], streamed to disk while
//! the integration runs (the columns: docs/case-keys.md, "Outputs").

use super::channels::{probe_columns, Channel, ColumnUnit, Extras, Point};
use super::format::push_f64;
use super::physics::Physics;
use super::rows::RowFile;
use crate::config::Probe;
use crate::solver::SampleSink;
use std::io;
use std::path::Path;

/// The CSV header for a case's probes, with or without a seabed, with the sheave's
/// columns if it moves, the anchor's for an anchored line and a tension-controlled winch's
/// (see `probe_columns`).
pub fn header(probes: &[Probe], extras: Extras) -> String {
    let names: Vec<String> = probe_columns(probes, extras)
        .iter()
        .map(Channel::name)
        .collect();
    names.join(",")
}

/// A [`SampleSink`] that appends one CSV row per sample and remembers the last one;
/// optionally it also keeps every row's values in memory ([`ProbeWriter::keep`]), the very
/// numbers it prints, so that a run held in memory and its file agree bit for bit.
pub struct ProbeWriter<'m> {
    physics: &'m dyn Physics,
    columns: Vec<Channel>,
    file: RowFile,
    /// Reused row buffers (no allocation per sample once they have grown).
    line: String,
    values: Vec<f64>,
    last_t: Option<f64>,
    last_y: Vec<f64>,
    /// The rows written, column-major, when asked for.
    kept: Option<ProbeTable>,
}

impl<'m> ProbeWriter<'m> {
    /// Create (truncate) `path` and write the header.
    pub(crate) fn create(
        path: &Path,
        physics: &'m dyn Physics,
        probes: &[Probe],
    ) -> io::Result<Self> {
        Self::start(RowFile::create(path)?, physics, probes)
    }

    /// A writer that writes no file: with [`ProbeWriter::keep`], a run held in memory.
    pub(crate) fn in_memory(physics: &'m dyn Physics, probes: &[Probe]) -> Self {
        let file = RowFile::discarding();
        Self::start(file, physics, probes).expect("a discarding file does not fail")
    }

    /// Write the header to a new file.
    fn start(mut file: RowFile, physics: &'m dyn Physics, probes: &[Probe]) -> io::Result<Self> {
        file.push(&(header(probes, Extras::of(physics)) + "\n"))?;
        file.flush()?;
        Ok(Self::with_file(file, physics, probes))
    }

    /// Also keep the values of every row written from now on ([`ProbeWriter::kept`]).
    pub fn keep(mut self) -> Self {
        self.kept = Some(ProbeTable {
            names: self.columns.iter().map(Channel::name).collect(),
            columns: vec![Vec::new(); self.columns.len()],
        });
        self
    }

    /// The rows kept since [`ProbeWriter::keep`]: every row accepted (after a write error
    /// the file may hold fewer, see [`ProbeWriter::rows`]).
    pub fn kept(&self) -> Option<&ProbeTable> {
        self.kept.as_ref()
    }

    /// Take the kept rows.
    pub(crate) fn take_kept(&mut self) -> Option<ProbeTable> {
        self.kept.take()
    }

    /// Continue `path` after its first `len` bytes (header included), as a resumed run.
    pub(crate) fn resume(
        path: &Path,
        physics: &'m dyn Physics,
        probes: &[Probe],
        len: u64,
        rows: u64,
    ) -> io::Result<Self> {
        let head = header(probes, Extras::of(physics));
        let mut first = String::new();
        std::fs::File::open(path)
            .and_then(|f| io::BufRead::read_line(&mut io::BufReader::new(f), &mut first))
            .map_err(|e| super::rows::named(path, e))?;
        if first.trim_end() != head {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!("{}: its columns are not this case's", path.display()),
            ));
        }
        // The header is a row of the file, not a sample.
        let file = RowFile::resume(path, len, rows + 1)?;
        Ok(Self::with_file(file, physics, probes))
    }

    fn with_file(file: RowFile, physics: &'m dyn Physics, probes: &[Probe]) -> Self {
        let columns = probe_columns(probes, Extras::of(physics));
        Self {
            physics,
            line: String::with_capacity(24 * columns.len()),
            values: Vec::with_capacity(columns.len()),
            columns,
            file,
            last_t: None,
            last_y: Vec::new(),
            kept: None,
        }
    }

    /// From now on the samples are states of `physics` (a run whose mesh changes).
    pub(crate) fn set_physics(&mut self, physics: &'m dyn Physics) {
        self.physics = physics;
    }

    /// The file written (`probes.csv`).
    pub fn path(&self) -> &Path {
        self.file.path()
    }

    /// The columns, in file order.
    pub fn columns(&self) -> &[Channel] {
        &self.columns
    }

    /// The columns with their units (for `summary.json`).
    pub(crate) fn column_units(&self) -> Vec<ColumnUnit> {
        self.columns.iter().map(ColumnUnit::from).collect()
    }

    /// Rows written so far (header excluded); after a write error, the rows in the file.
    pub fn rows(&self) -> u64 {
        self.file.rows() - 1
    }

    /// Bytes and rows (header excluded) in the file after the last flush.
    pub(crate) fn committed(&self) -> (u64, u64) {
        let (bytes, rows) = self.file.committed();
        (bytes, rows.saturating_sub(1))
    }

    /// The last sample written, `(t, y)`.
    pub fn last(&self) -> Option<(f64, &[f64])> {
        self.last_t.map(|t| (t, self.last_y.as_slice()))
    }

    /// Push everything buffered to the file.
    pub(crate) fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }

    fn value(&self, column: &Channel, t: f64, y: &[f64]) -> f64 {
        let p = self.physics;
        match column {
            Channel::Time => t,
            Channel::Length => p.length(t, y),
            Channel::Energy => p.energy(t, y),
            Channel::Displacement { component, at } => p.displacement(t, y, at.xi)[*component],
            Channel::Tension { at } => p.tension(t, y, at.xi),
            Channel::EndPosition { axis } => p.node_position(t, y, p.elements())[*axis],
            Channel::EndSpeed => {
                let v = p.end_velocity(t, y);
                (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
            }
            Channel::SheavePosition { axis } => p.sheave(t)[*axis],
            Channel::Slack => f64::from(u8::from(p.slack(t, y))),
            Channel::EndContact => p.end_contact(t, y),
            Channel::AnchorTension => p.anchor_load(t, y)[0],
            Channel::AnchorAngle => p.anchor_load(t, y)[1],
            Channel::TouchdownArc => p.touchdown(t, y).map_or(f64::NAN, |d| d.arc),
            Channel::TouchdownPosition { axis } => {
                p.touchdown(t, y).map_or(f64::NAN, |d| d.position[*axis])
            }
            Channel::Laid => p.touchdown(t, y).map_or(f64::NAN, |d| d.laid),
            Channel::Winch { quantity } => p.winch(t, y)[*quantity],
            Channel::Compensator { quantity } => p.compensator(y)[*quantity],
            Channel::Other(_) => f64::NAN,
        }
    }
}

impl SampleSink for ProbeWriter<'_> {
    fn sample(&mut self, t: f64, y: &[f64]) -> io::Result<()> {
        let mut line = std::mem::take(&mut self.line);
        let mut values = std::mem::take(&mut self.values);
        line.clear();
        values.clear();
        for (i, column) in self.columns.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            let v = self.value(column, t, y);
            push_f64(&mut line, v);
            values.push(v);
        }
        line.push('\n');
        let pushed = self.file.push(&line);
        self.line = line;
        pushed?;
        if let Some(kept) = &mut self.kept {
            for (col, &v) in kept.columns.iter_mut().zip(&values) {
                col.push(v);
            }
        }
        self.values = values;
        self.last_t = Some(t);
        if self.last_y.len() == y.len() {
            self.last_y.copy_from_slice(y);
        } else {
            self.last_y = y.to_vec();
        }
        Ok(())
    }
}

/// A `probes.csv` read back: column names and column-major values.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeTable {
    /// The column names of the header, in file order.
    pub names: Vec<String>,
    /// The values, one vector per column.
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

    /// Parse the text of a `probes.csv` (as [`Self::read`]).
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

    /// Number of rows (samples).
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// The column called `name`, if the file has it.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[i])
    }

    /// The time column `t` \[s\] (the first).
    pub fn time(&self) -> &[f64] {
        &self.columns[0]
    }

    /// The typed column of each name, in column order.
    pub fn channels(&self) -> Vec<Channel> {
        self.names.iter().map(|n| Channel::parse(n)).collect()
    }

    /// The values of a typed column.
    pub fn channel(&self, channel: &Channel) -> Option<&[f64]> {
        self.column(&channel.name())
    }

    /// The probes in column order (those with displacement columns).
    pub fn probes(&self) -> Vec<Point> {
        let mut out: Vec<Point> = Vec::new();
        for c in self.channels() {
            if let Channel::Displacement { at, .. } = c {
                if !out.iter().any(|p| p.label == at.label) {
                    out.push(at);
                }
            }
        }
        out
    }

    /// Probe labels in column order.
    #[cfg(test)] // used only by the tests
    pub(crate) fn probe_labels(&self) -> Vec<String> {
        self.probes().into_iter().map(|p| p.label).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::fixtures::string_case;
    use crate::model::CableModel;

    fn probes(labels: &[&str]) -> Vec<Probe> {
        labels
            .iter()
            .map(|l| Probe {
                label: l.to_string(),
                xi: l.parse().unwrap(),
            })
            .collect()
    }

    #[test]
    fn header_keeps_the_displacement_triples_first_then_the_new_columns() {
        assert_eq!(
            header(&probes(&["0.5", "1"]), Extras::default()),
            "t,l,energy,u@0.5,v@0.5,w@0.5,u@1,v@1,w@1,N@0,N@0.5,N@1,x@end,y@end,z@end,speed@end,slack"
        );
    }

    #[test]
    fn rows_stream_and_read_back_exactly() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("probes.csv");
        let case = string_case();
        let model = CableModel::new(&case).unwrap();
        let y0 = model.initial_state();
        let mut w = ProbeWriter::create(&path, &model, &case.output.probes).unwrap();
        let times = [0.0, 1e-3, 2.5e-3];
        for &t in &times {
            w.sample(t, &y0).unwrap();
        }
        assert_eq!(w.rows(), 3);
        assert_eq!(w.last().unwrap().0, 2.5e-3);
        w.flush().unwrap();
        assert_eq!(w.committed().1, 3);
        let table = ProbeTable::read(&path).unwrap();
        // t, l, energy, 3 per probe, N at the drum and per probe, x, y, z, speed at the end.
        let np = case.output.probes.len();
        assert_eq!(table.names.len(), 3 + 3 * np + 1 + np + 5);
        assert_eq!(table.time(), &times);
        // The midpoint probe of a sine of amplitude b on nodes at xi = k/4 reads b exactly
        // (node 2 sits at xi = 0.5); energy is printed exactly as the model computes it.
        let mid = table.column("v@0.5").unwrap();
        let b = 0.005;
        assert!((mid[0] - b).abs() <= 4.0 * f64::EPSILON * b);
        assert_eq!(table.column("energy").unwrap()[1], model.energy(1e-3, &y0));
        assert_eq!(table.column("l").unwrap()[2], model.motion().at(2.5e-3).l);
        assert_eq!(
            table.column("N@0").unwrap()[0],
            model.tension_at(0.0, &y0, 0.0)
        );
        // A fixed lower end sits at x = l, on the axis, at rest.
        assert_eq!(table.column("x@end").unwrap()[0], case.cable.length);
        assert_eq!(table.column("y@end").unwrap()[0], 0.0);
        assert_eq!(table.column("speed@end").unwrap()[0], 0.0);
        assert_eq!(table.probe_labels(), vec!["0.25", "0.5", "1.0"]);
        assert_eq!(table.channels()[0], Channel::Time);
    }

    /// A stand-in physics: every quantity a simple function of `t` and `xi`, so that
    /// each column can be checked against what the writer must have asked for.
    struct Fake;

    impl Physics for Fake {
        fn length(&self, t: f64, _y: &[f64]) -> f64 {
            10.0 + t
        }
        fn energy(&self, _t: f64, y: &[f64]) -> f64 {
            y[0]
        }
        fn displacement(&self, _t: f64, _y: &[f64], xi: f64) -> [f64; 3] {
            [xi, 2.0 * xi, 3.0 * xi]
        }
        fn tension(&self, t: f64, _y: &[f64], xi: f64) -> f64 {
            1000.0 * (1.0 - xi) + t
        }
        fn elements(&self) -> usize {
            2
        }
        fn node_position(&self, t: f64, _y: &[f64], node: usize) -> [f64; 3] {
            [node as f64 * self.length(t, _y) / 2.0, 0.5, -0.5]
        }
        fn node_tension(&self, t: f64, y: &[f64], node: usize) -> f64 {
            self.tension(t, y, node as f64 / 2.0)
        }
        fn end_velocity(&self, _t: f64, _y: &[f64]) -> [f64; 3] {
            [3.0, 4.0, 0.0]
        }
        fn has_seabed(&self) -> bool {
            true
        }
        fn end_contact(&self, t: f64, _y: &[f64]) -> f64 {
            100.0 * t
        }
    }

    #[test]
    fn every_column_is_the_physics_it_names() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("probes.csv");
        let mut w = ProbeWriter::create(&path, &Fake, &probes(&["0.5"])).unwrap();
        w.sample(2.0, &[7.0]).unwrap();
        w.flush().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text,
            "t,l,energy,u@0.5,v@0.5,w@0.5,N@0,N@0.5,x@end,y@end,z@end,speed@end,slack,contact@end\n\
             2,12,7,0.5,1,1.5,1002,502,12,0.5,-0.5,5,0,200\n"
        );
        let units: Vec<String> = w.column_units().iter().map(|c| c.unit.clone()).collect();
        assert_eq!(units.join(" "), "s m J m m m N N m m m m/s 1 N");
    }

    #[test]
    fn truncated_last_line_is_dropped_but_a_bad_line_is_an_error() {
        let t = ProbeTable::parse("t,x\n0,1\n1,2\n2,").unwrap();
        assert_eq!(t.rows(), 2);
        assert!(ProbeTable::parse("t,x\n0,1\nz,2\n3,4\n").is_err());
        assert!(ProbeTable::parse("x,t\n").is_err());
    }
}
