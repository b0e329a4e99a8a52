//! Case files: TOML in (with `--set` overrides), checked against the schema and built section
//! by section, a validated [`Case`] out (docs/case-keys.md).

mod anchor;
mod build;
mod compensator;
mod csv;
mod error;
mod limits;
mod location;
mod names;
mod overrides;
mod ranges;
mod rao;
mod reader;
mod record;
pub mod resolved;
mod schema;
mod sea;
mod seabed;
pub(crate) mod stages;
mod vessel;
mod winch;

use crate::config::Case;
use std::path::Path;
use toml_edit::DocumentMut;

pub use self::{error::CaseError, location::Location};
pub(crate) use build::describe_length;
pub(crate) use csv::without_bom;
pub(crate) use record::describe as describe_record;
pub use stages::{end_text as stage_end_text, law_text as stage_law_text};

/// Lines for `drumline check`: the sea and the sheave, the winch's limits against the
/// compensation, then the winch's staged program (a table), if any. Composed here so that
/// the winch's reader and the stages' reader (which reads its tension stages through the
/// winch's) do not import each other.
pub(crate) fn describe_sea_and_winch(case: &Case) -> String {
    winch::describe(case) + &stages::describe(case)
}

/// The SI unit of a case key as docs/case-keys.md lists it (the test
/// `case_key_reference` checks that list against the keys the reader accepts):
/// `cable.length` is `m`; `None` for a key without a unit, or not a key.
pub(crate) fn unit_of_key(key: &str) -> Option<&'static str> {
    const REFERENCE: &str = include_str!("../../docs/case-keys.md");
    let head = format!("| `{key}` |");
    REFERENCE
        .lines()
        .find_map(|l| l.strip_prefix(head.as_str()))
        .and_then(|rest| rest.split('|').next())
        .map(str::trim)
        .filter(|u| !u.is_empty())
}

/// Read, override (`key.path=value`, TOML syntax) and validate a case file.
pub fn load(path: &Path, overrides: &[String]) -> Result<Case, CaseError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CaseError::new("", format!("cannot read {}: {e}", path.display())))?;
    parse_file(&text, path, overrides)
}

/// [`load`] with the file's text already read: a refusal names `path` (and where in it),
/// and the files the case names are read relative to `path`'s directory.
pub(crate) fn parse_file(text: &str, path: &Path, overrides: &[String]) -> Result<Case, CaseError> {
    let base = path.parent().unwrap_or(Path::new(""));
    parse_in(text, overrides, base).map_err(|mut e| {
        if let Some(at) = &mut e.location {
            at.file = Some(path.display().to_string());
        } else if e.key.is_empty() {
            e.reason = format!("{}: {}", path.display(), e.reason);
        }
        e
    })
}

/// Parse, override and validate case text.
///
/// `overrides` are `key.path=value` with the value in TOML syntax
/// (`model.elements=64`, `initial.v={shape="sine",amplitude=0.01}`; a bare word such
/// as `motion.law=fixed` is read as a string). They are applied to the document before
/// validation, so an overridden value is checked exactly like one in the file, and an
/// unknown override key is refused like an unknown file key. A file the case names
/// (`vessel.file`) is read relative to the working directory.
pub fn parse(text: &str, overrides: &[String]) -> Result<Case, CaseError> {
    parse_in(text, overrides, Path::new(""))
}

/// [`parse`], with the files the case names relative to `base` (as [`load`] reads them
/// relative to the case file).
pub fn parse_in(text: &str, overrides: &[String], base: &Path) -> Result<Case, CaseError> {
    let mut doc = parse_document(text)?;
    let checked = overrides::apply(&mut doc, overrides)
        .and_then(|()| schema::check_keys(doc.as_table()))
        .and_then(|()| build::case(doc.as_table(), base));
    checked.map_err(|mut e| {
        if e.location.is_none() {
            e.location = location::of_key(text, &e.key, overrides);
        }
        e
    })
}

/// The case text with `overrides` applied, as TOML (comments and layout of the text kept;
/// an overridden value is written where the key is, or in its section). Not validated:
/// [`parse`] the result for that.
pub(crate) fn overridden_text(text: &str, overrides: &[String]) -> Result<String, CaseError> {
    let mut doc = parse_document(text)?;
    overrides::apply(&mut doc, overrides)?;
    Ok(doc.to_string())
}

/// The TOML document of `text`; a syntax error says where.
fn parse_document(text: &str) -> Result<DocumentMut, CaseError> {
    text.parse().map_err(|e: toml_edit::TomlError| CaseError {
        location: e.span().map(|s| location::position(text, s.start)),
        ..CaseError::new("", format!("not valid TOML: {}", e.to_string().trim_end()))
    })
}
