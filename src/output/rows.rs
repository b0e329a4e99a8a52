//! A CSV file that only ever holds whole rows, also after a `kill -9` or a full disk.

use std::fs::{File, OpenOptions};
use std::io::{self, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How often buffered rows reach the file at the latest (wall time), so that a run that
/// is killed or hangs loses at most this much of its output.
pub(crate) const FLUSH_EVERY: Duration = Duration::from_secs(1);
/// Buffered bytes that trigger a write (as `BufWriter`'s default capacity).
const CHUNK: usize = 8 * 1024;

/// Where the rows go: a file, or a stand-in in tests.
pub(crate) trait Target: Write {
    /// Cut the data back to `len` bytes and continue writing there.
    fn truncate_to(&mut self, len: u64) -> io::Result<()>;
}

impl Target for io::Sink {
    fn truncate_to(&mut self, _len: u64) -> io::Result<()> {
        Ok(())
    }
}

impl Target for File {
    fn truncate_to(&mut self, len: u64) -> io::Result<()> {
        self.set_len(len)?;
        self.seek(SeekFrom::Start(len)).map(|_| ())
    }
}

/// A CSV file written in whole rows. Rows are buffered in memory and written in whole-row
/// chunks, so after a `kill -9` the file ends on a row boundary. When a write fails (a full
/// disk) the file is cut back to the last chunk written completely, the error (naming the
/// file) is returned, and every later write returns that same first error: what the run
/// reports is the cause, not a consequence.
pub(crate) struct RowFile {
    path: PathBuf,
    target: Box<dyn Target>,
    buf: Vec<u8>,
    buffered_rows: u64,
    /// Bytes and rows known to be in the file, whole.
    committed: u64,
    committed_rows: u64,
    last_flush: Instant,
    /// The first write error, repeated to every later call.
    failed: Option<(io::ErrorKind, String)>,
}

impl RowFile {
    /// Create (truncate) `path`.
    pub(crate) fn create(path: &Path) -> io::Result<Self> {
        let file = File::create(path).map_err(|e| named(path, e))?;
        Ok(Self::new(path, Box::new(file), 0))
    }

    /// Open `path` to continue it after its first `len` bytes (`rows` whole rows; a
    /// resumed run drops what was written after its checkpoint).
    pub(crate) fn resume(path: &Path, len: u64, rows: u64) -> io::Result<Self> {
        let mut file = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| named(path, e))?;
        let actual = file.metadata().map_err(|e| named(path, e))?.len();
        if actual < len {
            return Err(named(
                path,
                io::Error::new(
                    io::ErrorKind::InvalidData,
                    format!("holds {actual} bytes, the checkpoint expects at least {len}"),
                ),
            ));
        }
        file.truncate_to(len).map_err(|e| named(path, e))?;
        let mut f = Self::new(path, Box::new(file), len);
        f.committed_rows = rows;
        Ok(f)
    }

    /// A file that writes nowhere (a run held in memory): every write succeeds.
    pub(crate) fn discarding() -> Self {
        Self::new(Path::new("(memory)"), Box::new(io::sink()), 0)
    }

    /// A file writing to `target`, `committed` bytes of it already whole (reported as `path`).
    pub(crate) fn new(path: &Path, target: Box<dyn Target>, committed: u64) -> Self {
        Self {
            path: path.to_path_buf(),
            target,
            buf: Vec::with_capacity(2 * CHUNK),
            buffered_rows: 0,
            committed,
            committed_rows: 0,
            last_flush: Instant::now(),
            failed: None,
        }
    }

    /// The file's path (as given; `(memory)` for a discarding one).
    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// Append one row (with its newline); written when enough is buffered or
    /// [`FLUSH_EVERY`] has passed.
    pub(crate) fn push(&mut self, row: &str) -> io::Result<()> {
        self.check()?;
        self.buf.extend_from_slice(row.as_bytes());
        self.buffered_rows += 1;
        if self.buf.len() >= CHUNK || self.last_flush.elapsed() >= FLUSH_EVERY {
            self.flush()?;
        }
        Ok(())
    }

    /// Write everything buffered. On failure the file is cut back to its last whole row.
    pub(crate) fn flush(&mut self) -> io::Result<()> {
        self.check()?;
        self.last_flush = Instant::now();
        if self.buf.is_empty() {
            return Ok(());
        }
        let result = self
            .target
            .write_all(&self.buf)
            .and_then(|()| self.target.flush());
        match result {
            Ok(()) => {
                self.committed += self.buf.len() as u64;
                self.committed_rows += self.buffered_rows;
                self.buf.clear();
                self.buffered_rows = 0;
                Ok(())
            }
            Err(e) => {
                // Whatever part of the chunk reached the file goes: whole rows only.
                // (Shrinking a file needs no space, so this works on a full disk.)
                let _ = self.target.truncate_to(self.committed);
                self.buf.clear();
                self.buffered_rows = 0;
                let e = named(&self.path, e);
                self.failed = Some((e.kind(), e.to_string()));
                Err(e)
            }
        }
    }

    fn check(&self) -> io::Result<()> {
        match &self.failed {
            Some((kind, msg)) => Err(io::Error::new(*kind, msg.clone())),
            None => Ok(()),
        }
    }

    /// Bytes and rows that are in the file, whole (after the last successful flush).
    pub(crate) fn committed(&self) -> (u64, u64) {
        (self.committed, self.committed_rows)
    }

    /// Rows accepted so far, written or buffered (after a write error: those in the file).
    pub(crate) fn rows(&self) -> u64 {
        self.committed_rows + self.buffered_rows
    }
}

/// An I/O error that names the file.
pub(crate) fn named(path: &Path, e: io::Error) -> io::Error {
    io::Error::new(e.kind(), format!("{}: {e}", path.display()))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    /// A disk of `capacity` bytes: writes what fits, then fails like `ENOSPC`.
    #[derive(Clone)]
    pub(crate) struct SmallDisk {
        pub data: Arc<Mutex<Vec<u8>>>,
        pub capacity: usize,
    }

    impl SmallDisk {
        pub(crate) fn new(capacity: usize) -> Self {
            Self {
                data: Arc::default(),
                capacity,
            }
        }
        pub(crate) fn text(&self) -> String {
            String::from_utf8(self.data.lock().unwrap().clone()).unwrap()
        }
    }

    impl Write for SmallDisk {
        fn write(&mut self, b: &[u8]) -> io::Result<usize> {
            let mut d = self.data.lock().unwrap();
            let room = self.capacity - d.len();
            if room == 0 {
                return Err(io::Error::from_raw_os_error(28));
            }
            let n = room.min(b.len());
            d.extend_from_slice(&b[..n]);
            Ok(n)
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    impl Target for SmallDisk {
        fn truncate_to(&mut self, len: u64) -> io::Result<()> {
            self.data.lock().unwrap().truncate(len as usize);
            Ok(())
        }
    }

    #[test]
    fn a_full_disk_keeps_whole_rows_and_repeats_the_first_error() {
        let disk = SmallDisk::new(20_000);
        let mut f = RowFile::new(Path::new("probes.csv"), Box::new(disk.clone()), 0);
        let row = "0.123456789,1.5,-2.25e-7\n"; // 25 bytes
        let mut first = None;
        for _ in 0..2000 {
            if let Err(e) = f.push(row) {
                first = Some(e);
                break;
            }
        }
        let first = first.expect("the disk fills up");
        assert!(first.to_string().starts_with("probes.csv: "), "{first}");
        assert_eq!(first.raw_os_error(), None); // re-wrapped, the kind kept:
        assert_eq!(first.kind(), io::Error::from_raw_os_error(28).kind());
        let text = disk.text();
        assert!(text.ends_with('\n'));
        assert_eq!(text.len() % row.len(), 0);
        assert_eq!(
            f.committed(),
            (text.len() as u64, (text.len() / row.len()) as u64)
        );
        // Later writes and flushes report the first error, not a new one.
        assert_eq!(f.push(row).unwrap_err().to_string(), first.to_string());
        assert_eq!(f.flush().unwrap_err().to_string(), first.to_string());
    }
}
