//! Process exit statuses: one type for the binary (its subcommands) and the examples
//! (docs/case-keys.md, "Commands and exit codes").

/// Why a command did not succeed, as its process exit status: `0` success; `1` a run
/// failed (its outputs up to the failure are on disk); `2` bad input refused before any
/// work (case file, options, checkpoint, a busy output directory); `130` a run stopped by
/// Ctrl-C (128 + SIGINT, as the shells report it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ExitStatus {
    /// A run failed, or its outputs could not be written: status 1.
    Failed,
    /// Input refused before any work: status 2.
    BadInput,
    /// Stopped on request (SIGINT): status 130.
    Interrupted,
}

impl ExitStatus {
    /// The process exit status.
    pub const fn code(self) -> i32 {
        match self {
            ExitStatus::Failed => 1,
            ExitStatus::BadInput => 2,
            ExitStatus::Interrupted => 130,
        }
    }
}

/// A command that did not succeed: its exit status and the message for the user.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct Failure {
    /// What kind of failure (the exit status).
    pub status: ExitStatus,
    /// What went wrong, for `error: ...` on stderr.
    pub message: String,
}

impl Failure {
    /// A failure of the given kind.
    pub fn new(status: ExitStatus, message: impl Into<String>) -> Self {
        Self {
            status,
            message: message.into(),
        }
    }

    /// Input refused before any work (exit 2).
    pub(crate) fn bad_input(message: impl Into<String>) -> Self {
        Self::new(ExitStatus::BadInput, message)
    }

    /// A run or an output that failed (exit 1).
    pub fn failed(message: impl Into<String>) -> Self {
        Self::new(ExitStatus::Failed, message)
    }

    /// The process exit status.
    pub fn code(&self) -> i32 {
        self.status.code()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_codes_are_the_documented_ones() {
        // 130 = 128 + SIGINT (2), the status a shell reports for a Ctrl-C.
        assert_eq!(
            [
                ExitStatus::Failed,
                ExitStatus::BadInput,
                ExitStatus::Interrupted
            ]
            .map(|s| s.code()),
            [1, 2, 128 + 2]
        );
        assert_eq!(Failure::bad_input("x").code(), 2);
        assert_eq!(Failure::failed("y").to_string(), "y");
    }
}
