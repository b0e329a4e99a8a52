//! Case files: TOML in, a validated [`Case`](crate::config::Case) out.
//!
//! (Contract only: the parser and validator are being written.)

use crate::config::Case;
use std::path::Path;

/// A case refused before any work: which key, and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{key}`: {reason}")]
pub struct CaseError {
    /// Dotted key path, e.g. `cable.length` (empty for whole-file problems).
    pub key: String,
    pub reason: String,
}

/// Read, override (`key.path=value`, TOML syntax) and validate a case file.
pub fn load(path: &Path, overrides: &[String]) -> Result<Case, CaseError> {
    let text = std::fs::read_to_string(path).map_err(|e| CaseError {
        key: String::new(),
        reason: format!("cannot read {}: {e}", path.display()),
    })?;
    parse(&text, overrides)
}

/// Parse, override and validate case text.
pub fn parse(_text: &str, _overrides: &[String]) -> Result<Case, CaseError> {
    Err(CaseError {
        key: String::new(),
        reason: "case parsing is not implemented yet".into(),
    })
}
