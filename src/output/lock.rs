//! The lock of an output directory, one writer at a time: an OS file lock on `DIR/drumline.lock`
//! that dies with its process (docs/sweeps.md, "Output directories are locked").

use super::LOCK_FILE;
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{self, Read, Seek, Write};
use std::path::{Path, PathBuf};

/// An output directory held for writing; released when dropped (or when the process ends).
///
/// An OS lock (`flock`, [`std::fs::File::try_lock`]) rather than a pid file, which could not
/// be judged from another node of a cluster. The file's text names the holder (process id
/// and host) for the refusal. The file is never removed (removing a lock file while another
/// process waits on it would let two processes hold "the" lock); on release its text is
/// cleared.
#[derive(Debug)]
pub struct DirLock {
    file: File,
    path: PathBuf,
}

/// Why a directory could not be locked.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another process holds the directory (bad input: exit 2).
    #[error(
        "{dir} is in use by {holder} (lock {lock}): wait for it to finish, or write \
         somewhere else (--out)"
    )]
    Busy {
        /// The directory.
        dir: String,
        /// Who holds it, as its lock file says (`process 123 on host node7`).
        holder: String,
        /// The lock file.
        lock: String,
    },
    /// The lock file could not be opened or written.
    #[error("cannot lock {path}: {source}")]
    Io {
        /// The lock file.
        path: String,
        /// What the OS said.
        source: io::Error,
    },
}

impl DirLock {
    /// Lock `dir` (which must exist) for this process, or say who holds it.
    pub fn acquire(dir: &Path) -> Result<DirLock, LockError> {
        let path = dir.join(LOCK_FILE);
        let io = |source| LockError::Io {
            path: path.display().to_string(),
            source,
        };
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(io)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let mut text = String::new();
                let _ = file.read_to_string(&mut text);
                let holder = match text.trim() {
                    "" => "another process (not yet named in its lock file)".to_string(),
                    t => t.to_string(),
                };
                return Err(LockError::Busy {
                    dir: dir.display().to_string(),
                    holder,
                    lock: path.display().to_string(),
                });
            }
            Err(TryLockError::Error(e)) => return Err(io(e)),
        }
        // Ours now (a lock file left by a killed process is simply taken over).
        file.set_len(0)
            .and_then(|()| file.rewind())
            .and_then(|()| writeln!(file, "{}", holder()))
            .and_then(|()| file.flush())
            .map_err(io)?;
        Ok(DirLock { file, path })
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        // Cleared while still held; closing the file then releases the lock.
        let _ = self.file.set_len(0);
    }
}

/// This process as a lock file names it: `process <pid> on host <name>`.
pub fn holder() -> String {
    format!("process {} on host {}", std::process::id(), host_name())
}

/// The machine's name (`/proc/sys/kernel/hostname`, else `$HOSTNAME`), for lock files
/// and refusals: on a cluster it tells which node holds a directory.
pub(crate) fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok().filter(|s| !s.is_empty()))
        .unwrap_or_else(|| "unknown".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_directory_is_refused_naming_the_holder_and_freed_on_drop() {
        let dir = tempfile::tempdir().unwrap();
        let held = DirLock::acquire(dir.path()).unwrap();
        // A second open file description conflicts with the first, as another process's
        // would (flock locks belong to the open file, not the process).
        let e = DirLock::acquire(dir.path()).unwrap_err();
        let text = e.to_string();
        let me = format!("process {} on host {}", std::process::id(), host_name());
        assert!(matches!(e, LockError::Busy { .. }), "{text}");
        assert!(text.contains(&me), "{text}");
        assert!(text.contains(&dir.path().display().to_string()), "{text}");
        drop(held);
        assert_eq!(
            std::fs::read_to_string(dir.path().join(LOCK_FILE)).unwrap(),
            ""
        );
        DirLock::acquire(dir.path()).unwrap();
    }

    #[test]
    fn a_lock_file_left_by_a_dead_process_is_taken_over() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(LOCK_FILE);
        // What `kill -9` leaves: the text, but no OS lock (it died with the process).
        std::fs::write(&path, "process 4000000 on host elsewhere\n").unwrap();
        let lock = DirLock::acquire(dir.path()).unwrap();
        assert_eq!(lock.path(), path);
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            format!("{}\n", holder())
        );
    }
}
