//! A numeric CSV file a case names (`motion.file`, `vessel.file`, `vessel.rao`): a BOM, `#` and
//! blank lines skipped, a header of known columns, finite numbers; refusals name key and line.

use super::error::CaseError;
use std::path::Path;

/// `text` without a leading UTF-8 byte-order mark, which Excel writes at the start of a
/// "CSV UTF-8" file: invisible on a terminal, it would otherwise be part of the first
/// column's name. Every CSV drumline reads goes through this.
pub(crate) fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// The rows of a file, with the line each came from.
pub(crate) struct CsvTable {
    /// The file as shown in messages (joined to the case's directory).
    pub shown: String,
    /// The line of the header.
    pub header_line: usize,
    /// Per header column, the index into the accepted names.
    pub columns: Vec<usize>,
    /// `(line, values in header order)`.
    pub rows: Vec<(usize, Vec<f64>)>,
}

impl CsvTable {
    /// The refusal of `why` at `line` of this file, under `key`.
    pub(super) fn refuse(&self, key: &str, line: usize, why: impl std::fmt::Display) -> CaseError {
        CaseError::new(key, format!("{} line {line}: {why}", self.shown))
    }

    /// The position of the accepted name `index` in the header, if given.
    pub(super) fn column(&self, index: usize) -> Option<usize> {
        self.columns.iter().position(|&c| c == index)
    }
}

/// Read `file` (relative to `base`) whose header names columns among `names`; `what`
/// describes them for an unknown column's message.
pub(crate) fn read(
    key: &str,
    file: &str,
    base: &Path,
    names: &[&str],
    what: &str,
) -> Result<CsvTable, CaseError> {
    let path = base.join(file);
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(&path)
        .map_err(|e| CaseError::new(key, format!("cannot read {shown}: {e}")))?;
    let mut lines = without_bom(&text)
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((header_line, header)) = lines.next() else {
        return Err(CaseError::new(
            key,
            format!("{shown} has no header line ({what}) and no rows"),
        ));
    };
    let mut table = CsvTable {
        shown,
        header_line,
        columns: Vec::new(),
        rows: Vec::new(),
    };
    for name in header.split(',').map(str::trim) {
        let Some(c) = names.iter().position(|&k| k == name) else {
            return Err(table.refuse(
                key,
                header_line,
                format!("unknown column `{name}` in the header `{header}`: the columns are {what}"),
            ));
        };
        if table.columns.contains(&c) {
            return Err(table.refuse(
                key,
                header_line,
                format!("column `{name}` appears twice in the header"),
            ));
        }
        table.columns.push(c);
    }
    for (line, row) in lines {
        let fields: Vec<&str> = row.split(',').map(str::trim).collect();
        if fields.len() != table.columns.len() {
            return Err(table.refuse(
                key,
                line,
                format!(
                    "{} field(s), but the header `{header}` names {} columns",
                    fields.len(),
                    table.columns.len()
                ),
            ));
        }
        let mut values = Vec::with_capacity(fields.len());
        for (&c, field) in table.columns.iter().zip(&fields) {
            let value: f64 = match field.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                Ok(v) => {
                    return Err(table.refuse(
                        key,
                        line,
                        format!("{} = {v} in column `{}` is not finite", names[c], names[c]),
                    ))
                }
                Err(_) => {
                    return Err(table.refuse(
                        key,
                        line,
                        format!("`{field}` in column `{}` is not a number", names[c]),
                    ))
                }
            };
            values.push(value);
        }
        table.rows.push((line, values));
    }
    Ok(table)
}
