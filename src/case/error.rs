//! The refusal of a case ([`CaseError`]): the key, the reason, and where the key is written.

use super::location::Location;
use crate::exit::ExitStatus;

/// A case refused before any work: which key, why, and where it is written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaseError {
    /// Dotted key path, e.g. `cable.length` (empty for whole-file problems).
    pub key: String,
    /// Why the value is refused.
    pub reason: String,
    /// Where the key (or the deepest written section of its path, or a syntax error) is
    /// in the case text; `None` for a value given by an override or not written at all.
    pub location: Option<Location>,
}

impl CaseError {
    /// A refusal of `key` for `reason`, at no location yet.
    pub fn new(key: &str, reason: impl Into<String>) -> Self {
        Self {
            key: key.to_string(),
            reason: reason.into(),
            location: None,
        }
    }

    /// The process exit status for this error: always bad input
    /// ([`ExitStatus::BadInput`], 2).
    pub fn exit_code(&self) -> i32 {
        ExitStatus::BadInput.code()
    }
}

impl std::fmt::Display for CaseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(at) = &self.location {
            write!(f, "{at}: ")?;
        }
        if self.key.is_empty() {
            write!(f, "{}", self.reason)
        } else {
            write!(f, "`{}`: {}", self.key, self.reason)
        }
    }
}

impl std::error::Error for CaseError {}
