//! `shape.csv`: the whole cable at the first sample after each `output.shape_interval` and at the
//! end, one row per node and snapshot (the format: docs/case-keys.md, "Outputs").

use super::channels::SHAPE_COLUMNS;
use super::format::push_f64;
use super::physics::Physics;
use super::probes::ProbeTable;
use super::rows::RowFile;
use crate::solver::SampleSink;
use std::io;
use std::path::Path;

/// The header line of `shape.csv` (without its newline).
pub(crate) fn header() -> String {
    let names: Vec<&str> = SHAPE_COLUMNS.iter().map(|(n, _)| *n).collect();
    names.join(",")
}

/// Writes the snapshots of the whole cable into `shape.csv` every `output.shape_interval`.
pub(crate) struct ShapeWriter<'m> {
    physics: &'m dyn Physics,
    file: RowFile,
    interval: f64,
    t_end: f64,
    /// The next snapshot is due at `next * interval`.
    next: u64,
    last_t: Option<f64>,
    snapshots: u64,
    line: String,
    /// The rows written, column-major ([`SHAPE_COLUMNS`]), when asked for.
    kept: Option<ProbeTable>,
}

impl<'m> ShapeWriter<'m> {
    /// Create (truncate) `path` and write the header.
    pub(crate) fn create(
        path: &Path,
        physics: &'m dyn Physics,
        interval: f64,
        t_end: f64,
    ) -> io::Result<Self> {
        Self::start(RowFile::create(path)?, physics, interval, t_end)
    }

    /// A writer that writes no file: with [`ShapeWriter::keep`], a run held in memory.
    pub(crate) fn in_memory(physics: &'m dyn Physics, interval: f64, t_end: f64) -> Self {
        Self::start(RowFile::discarding(), physics, interval, t_end)
            .expect("a discarding file does not fail")
    }

    fn start(
        mut file: RowFile,
        physics: &'m dyn Physics,
        interval: f64,
        t_end: f64,
    ) -> io::Result<Self> {
        file.push(&(header() + "\n"))?;
        file.flush()?;
        Ok(Self::with_file(file, physics, interval, t_end, 0))
    }

    /// Also keep the values of every row written from now on ([`ShapeWriter::take_kept`]).
    pub(crate) fn keep(mut self) -> Self {
        self.kept = Some(ProbeTable {
            names: SHAPE_COLUMNS.iter().map(|(n, _)| n.to_string()).collect(),
            columns: vec![Vec::new(); SHAPE_COLUMNS.len()],
        });
        self
    }

    /// Take the rows kept since [`ShapeWriter::keep`] (every row accepted).
    pub(crate) fn take_kept(&mut self) -> Option<ProbeTable> {
        self.kept.take()
    }

    /// Continue `path` after its first `len` bytes, the next snapshot due at
    /// `next * interval` (a resumed run).
    pub(crate) fn resume(
        path: &Path,
        physics: &'m dyn Physics,
        interval: f64,
        t_end: f64,
        (len, next): (u64, u64),
    ) -> io::Result<Self> {
        let file = RowFile::resume(path, len, 0)?;
        Ok(Self::with_file(file, physics, interval, t_end, next))
    }

    fn with_file(
        file: RowFile,
        physics: &'m dyn Physics,
        interval: f64,
        t_end: f64,
        next: u64,
    ) -> Self {
        Self {
            physics,
            file,
            interval,
            t_end,
            next,
            last_t: None,
            snapshots: 0,
            line: String::new(),
            kept: None,
        }
    }

    /// From now on the samples are states of `physics` (a run whose mesh changes).
    pub(crate) fn set_physics(&mut self, physics: &'m dyn Physics) {
        self.physics = physics;
    }

    /// Snapshots written by this writer (for the tests: the run counts its own).
    #[cfg(test)]
    fn snapshots(&self) -> u64 {
        self.snapshots
    }

    /// Bytes in the file after the last flush, and the index of the next due snapshot:
    /// what a checkpoint needs to continue the file.
    pub(crate) fn position(&self) -> (u64, u64) {
        (self.file.committed().0, self.next)
    }

    /// Write the buffered rows to the file.
    pub(crate) fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }

    fn due(&self, t: f64) -> bool {
        // A sample a hair before the due time (round-off of the sample grid) counts.
        t >= self.next as f64 * self.interval * (1.0 - 1e-12) || t >= self.t_end
    }
}

impl SampleSink for ShapeWriter<'_> {
    fn sample(&mut self, t: f64, y: &[f64]) -> io::Result<()> {
        if !self.due(t) || self.last_t == Some(t) {
            return Ok(());
        }
        let p = self.physics;
        let n = p.elements();
        for node in 0..=n {
            let [x, y_, z] = p.node_position(t, y, node);
            // In the order of SHAPE_COLUMNS; the node index prints as an integer (`2`).
            let row = [
                t,
                node as f64,
                p.node_xi(node),
                x,
                y_,
                z,
                p.node_tension(t, y, node),
            ];
            let line = &mut self.line;
            line.clear();
            for (i, v) in row.iter().enumerate() {
                if i > 0 {
                    line.push(',');
                }
                push_f64(line, *v);
            }
            line.push('\n');
            self.file.push(&self.line)?;
            if let Some(kept) = &mut self.kept {
                for (col, v) in kept.columns.iter_mut().zip(row) {
                    col.push(v);
                }
            }
        }
        self.snapshots += 1;
        self.last_t = Some(t);
        self.next = (t / self.interval * (1.0 + 1e-12)).floor() as u64 + 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::fixtures::string_case;
    use crate::model::CableModel;

    #[test]
    fn snapshots_at_each_interval_and_at_the_end() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("shape.csv");
        let case = string_case();
        let model = CableModel::new(&case).unwrap();
        let y0 = model.initial_state();
        let mut w = ShapeWriter::create(&path, &model, 0.003, 0.01).unwrap();
        for k in 0..=10 {
            w.sample(k as f64 * 1e-3, &y0).unwrap();
        }
        w.flush().unwrap();
        // 0, 3, 6, 9 ms and the end, 10 ms.
        assert_eq!(w.snapshots(), 5);
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("t,node,xi,x,y,z,tension"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 5 * 5);
        let times: Vec<f64> = rows.iter().step_by(5).map(|r| r[0]).collect();
        assert_eq!(times, [0, 3, 6, 9, 10].map(|k| k as f64 * 1e-3));
        // Node 2 of 4 at xi = 0.5: x = l/2, y = the sine's amplitude, tension H.
        let mid = &rows[2];
        assert_eq!((mid[1], mid[2], mid[3]), (2.0, 0.5, 0.25));
        assert!((mid[4] - 0.005).abs() <= 4.0 * f64::EPSILON * 0.005);
        assert_eq!(mid[6], model.node_tension(0.0, &y0, 2));
    }
}
