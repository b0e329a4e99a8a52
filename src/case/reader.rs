//! Typed access to one section of the TOML document, with refusals that name the key.

use super::error::CaseError;
use super::ranges::{check, Range};
use toml_edit::{Item, TableLike, Value};

/// A table of the document (possibly absent: then every key reads as missing).
pub(crate) struct Section<'a> {
    path: String,
    table: Option<&'a dyn TableLike>,
}

impl<'a> Section<'a> {
    pub(super) fn root(table: &'a dyn TableLike) -> Self {
        Self {
            path: String::new(),
            table: Some(table),
        }
    }

    /// The table `table` at the dotted path `path` (one entry of an array of tables).
    pub(super) fn nested(path: String, table: &'a dyn TableLike) -> Self {
        Self {
            path,
            table: Some(table),
        }
    }

    /// The dotted path of this section (empty at the root).
    pub(super) fn path(&self) -> &str {
        &self.path
    }

    /// The dotted path of `name` in this section.
    pub(super) fn key(&self, name: &str) -> String {
        if self.path.is_empty() {
            name.to_string()
        } else {
            format!("{}.{name}", self.path)
        }
    }

    pub(super) fn item(&self, name: &str) -> Option<&'a Item> {
        self.table?.get(name).filter(|i| !i.is_none())
    }

    pub(super) fn has(&self, name: &str) -> bool {
        self.item(name).is_some()
    }

    /// The names of the keys it holds.
    pub(super) fn names(&self) -> Vec<String> {
        self.table
            .map(|t| t.iter().map(|(k, _)| k.to_string()).collect())
            .unwrap_or_default()
    }

    /// Is the section itself present in the document?
    pub(super) fn present(&self) -> bool {
        self.table.is_some()
    }

    /// The sub-table `name` (absent reads as empty; anything but a table is refused).
    pub(super) fn section(&self, name: &str) -> Result<Section<'a>, CaseError> {
        let path = self.key(name);
        match self.item(name) {
            None => Ok(Section { path, table: None }),
            Some(item) => match item.as_table_like() {
                Some(t) => Ok(Section {
                    path,
                    table: Some(t),
                }),
                None => Err(wrong_type(&path, "a table", item)),
            },
        }
    }

    pub(super) fn number(&self, name: &str) -> Result<Option<f64>, CaseError> {
        match self.item(name) {
            None => Ok(None),
            Some(item) => item_number(&self.key(name), item).map(Some),
        }
    }

    pub(super) fn integer(&self, name: &str) -> Result<Option<i64>, CaseError> {
        match self.item(name) {
            None => Ok(None),
            Some(item) => item
                .as_integer()
                .map(Some)
                .ok_or_else(|| wrong_type(&self.key(name), "an integer", item)),
        }
    }

    pub(super) fn string(&self, name: &str) -> Result<Option<&'a str>, CaseError> {
        match self.item(name) {
            None => Ok(None),
            Some(item) => item
                .as_str()
                .map(Some)
                .ok_or_else(|| wrong_type(&self.key(name), "a string", item)),
        }
    }

    pub(super) fn boolean(&self, name: &str) -> Result<Option<bool>, CaseError> {
        match self.item(name) {
            None => Ok(None),
            Some(item) => item
                .as_bool()
                .map(Some)
                .ok_or_else(|| wrong_type(&self.key(name), "true or false", item)),
        }
    }

    /// A string among `options`; `default` `None` makes the key required.
    pub(super) fn choice<T: Copy>(
        &self,
        name: &str,
        options: &[(&str, T)],
        default: Option<T>,
    ) -> Result<T, CaseError> {
        let names = || {
            options
                .iter()
                .map(|(n, _)| format!("\"{n}\""))
                .collect::<Vec<_>>()
                .join(" | ")
        };
        let Some(text) = self.string(name)? else {
            return default.ok_or_else(|| {
                CaseError::new(
                    &self.key(name),
                    format!("missing required key (one of {})", names()),
                )
            });
        };
        options
            .iter()
            .find(|(n, _)| *n == text)
            .map(|(_, v)| *v)
            .ok_or_else(|| {
                let near = options
                    .iter()
                    .map(|(n, _)| (strsim::levenshtein(&text.to_lowercase(), n), *n))
                    .min()
                    .filter(|(d, n)| *d <= (n.len() / 3).max(1))
                    .map(|(_, n)| format!("; did you mean \"{n}\"?"))
                    .unwrap_or_default();
                CaseError::new(
                    &self.key(name),
                    format!(
                        "unknown value \"{text}\": expected one of {}{near}",
                        names()
                    ),
                )
            })
    }

    /// `value`, or the refusal "missing required key".
    pub(super) fn required<T>(&self, name: &str, value: Option<T>) -> Result<T, CaseError> {
        value.ok_or_else(|| CaseError::new(&self.key(name), "missing required key"))
    }

    /// Refuse `name` if present: it has no meaning here, `why` says so.
    pub(super) fn forbid(&self, name: &str, why: &str) -> Result<(), CaseError> {
        if self.has(name) {
            Err(CaseError::new(&self.key(name), why))
        } else {
            Ok(())
        }
    }
}

/// One table of an array of tables (`[[a.b]]` or `[{ ... }, ...]`): its key `a.b[i]`,
/// a getter and the names it holds.
pub(crate) struct Entry {
    pub key: String,
    pub table: toml_edit::InlineTable,
}

impl Entry {
    /// Refuse the first name outside `known` (`what` lists them), else the numbers: one
    /// per field of `fields` (`name`, `default`: `None` for required), in that order.
    pub(super) fn numbers(
        &self,
        known: &[&str],
        what: &str,
        fields: &[(&str, Option<f64>)],
    ) -> Result<Vec<f64>, CaseError> {
        if let Some((bad, _)) = self.table.iter().find(|(k, _)| !known.contains(k)) {
            return Err(CaseError::new(
                &format!("{}.{bad}", self.key),
                format!("unknown key: {what}"),
            ));
        }
        fields
            .iter()
            .map(|&(name, default)| {
                let k = format!("{}.{name}", self.key);
                match self.table.get(name) {
                    Some(v) => value_number(&k, v),
                    None => default.ok_or_else(|| CaseError::new(&k, "missing")),
                }
            })
            .collect()
    }
}

/// The tables of an array of tables at `key` (`expected` describes one for the refusal).
pub(crate) fn entries(key: &str, item: &Item, expected: &str) -> Result<Vec<Entry>, CaseError> {
    if let Some(tables) = item.as_array_of_tables() {
        return Ok(tables
            .iter()
            .enumerate()
            .map(|(i, t)| Entry {
                key: format!("{key}[{i}]"),
                table: t.clone().into_inline_table(),
            })
            .collect());
    }
    let Some(array) = item.as_array() else {
        return Err(wrong_type(
            key,
            &format!("an array of {expected} tables"),
            item,
        ));
    };
    array
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let k = format!("{key}[{i}]");
            match v.as_inline_table() {
                Some(t) => Ok(Entry {
                    key: k,
                    table: t.clone(),
                }),
                None => Err(wrong_value_type(&k, &format!("a table {expected}"), v)),
            }
        })
        .collect()
}

/// An integer or a float, as `f64`.
pub(crate) fn item_number(key: &str, item: &Item) -> Result<f64, CaseError> {
    match item.as_value() {
        Some(v) => value_number(key, v),
        None => Err(wrong_type(key, "a number", item)),
    }
}

pub(crate) fn value_number(key: &str, value: &Value) -> Result<f64, CaseError> {
    match value {
        Value::Float(f) => Ok(*f.value()),
        // Exact for |i| <= 2^53; beyond, the nearest double, which the range checks refuse.
        Value::Integer(i) => Ok(*i.value() as f64),
        other => Err(wrong_value_type(key, "a number", other)),
    }
}

/// A 3-vector `[x, y, z]` of numbers.
pub(crate) fn value_vector3(key: &str, value: &Value) -> Result<[f64; 3], CaseError> {
    let Some(array) = value.as_array() else {
        return Err(wrong_value_type(key, "a 3-vector [x, y, z]", value));
    };
    if array.len() != 3 {
        return Err(CaseError::new(
            key,
            format!(
                "expected a 3-vector [x, y, z], found an array of {} values",
                array.len()
            ),
        ));
    }
    let mut out = [0.0; 3];
    for (i, v) in array.iter().enumerate() {
        out[i] = value_number(&format!("{key}[{i}]"), v)?;
    }
    Ok(out)
}

pub(crate) fn wrong_type(key: &str, expected: &str, item: &Item) -> CaseError {
    match item.as_value() {
        Some(v) => wrong_value_type(key, expected, v),
        None => CaseError::new(
            key,
            format!(
                "wrong type: expected {expected}, found {}",
                article(item.type_name())
            ),
        ),
    }
}

pub(crate) fn wrong_value_type(key: &str, expected: &str, value: &Value) -> CaseError {
    let mut text = value.to_string().trim().to_string();
    if text.chars().count() > 40 {
        text = text.chars().take(37).collect::<String>() + "...";
    }
    CaseError::new(
        key,
        format!(
            "wrong type: expected {expected}, found {} {}",
            article(value.type_name()),
            text
        ),
    )
}

fn article(type_name: &str) -> String {
    let vowel = type_name.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {type_name}", if vowel { "an" } else { "a" })
}

/// A number at `name`, checked against `range`.
pub(super) fn number(s: &Section, name: &str, range: Range) -> Result<Option<f64>, CaseError> {
    s.number(name)?
        .map(|x| check(&s.key(name), x, range))
        .transpose()
}

/// The number at `name`, which must be given, checked against `range`.
pub(super) fn required_number(s: &Section, name: &str, range: Range) -> Result<f64, CaseError> {
    let x = number(s, name, range)?;
    s.required(name, x)
}
