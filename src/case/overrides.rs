//! `--set key.path=value` overrides, applied to the document before validation, so
//! that an overridden value is checked exactly like one written in the file.

use super::{error::CaseError, schema};
use toml_edit::{DocumentMut, Item, Table, TableLike, Value};

/// Apply every override in order (a later one wins).
pub(crate) fn apply(doc: &mut DocumentMut, overrides: &[String]) -> Result<(), CaseError> {
    for text in overrides {
        apply_one(doc, text)?;
    }
    Ok(())
}

fn apply_one(doc: &mut DocumentMut, text: &str) -> Result<(), CaseError> {
    let Some((path, value)) = text.split_once('=') else {
        return Err(CaseError::new(
            text.trim(),
            format!("override `{text}` is not of the form key.path=value"),
        ));
    };
    let path = path.trim();
    let segments: Vec<&str> = path.split('.').map(str::trim).collect();
    if segments.iter().any(|s| s.is_empty()) {
        return Err(CaseError::new(
            path,
            format!("override `{text}`: the key path has an empty part"),
        ));
    }
    schema::check_path(&segments)
        .map_err(|e| CaseError::new(&e.key, format!("{} (in override `{text}`)", e.reason)))?;
    let value = parse_value(value.trim()).map_err(|reason| {
        CaseError::new(
            path,
            format!("override `{text}`: the value is not TOML: {reason}"),
        )
    })?;
    set(doc.as_table_mut(), &segments, 0, value, path)
}

/// A TOML value; a bare word (`fixed`, `constant-speed`) is taken as a string so that
/// shells need no quoting for the common case.
fn parse_value(text: &str) -> Result<Value, String> {
    match text.parse::<Value>() {
        Ok(v) => Ok(v),
        Err(e) => {
            let bare = !text.is_empty()
                && text
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_.+".contains(c));
            if bare {
                Ok(Value::from(text))
            } else {
                Err(e.message().to_string())
            }
        }
    }
}

/// Set `segments` to `value`; `done` parts of `path` lie above `table`.
fn set(
    table: &mut dyn TableLike,
    segments: &[&str],
    done: usize,
    value: Value,
    path: &str,
) -> Result<(), CaseError> {
    let (first, rest) = segments.split_first().expect("a checked, non-empty path");
    if rest.is_empty() {
        table.insert(first, Item::Value(value));
        return Ok(());
    }
    let absent = table.get(first).is_none_or(Item::is_none);
    if absent {
        table.insert(first, Item::Table(Table::new()));
    }
    let child = table.get_mut(first).expect("present or just inserted");
    match child.as_table_like_mut() {
        Some(sub) => set(sub, rest, done + 1, value, path),
        None => Err(CaseError::new(
            path,
            format!(
                "cannot set `{path}`: `{}` in the case is a {}, not a table",
                path.split('.').take(done + 1).collect::<Vec<_>>().join("."),
                child.type_name()
            ),
        )),
    }
}
