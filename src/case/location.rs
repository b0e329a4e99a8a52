//! Where a refused key is written in the case text, so that a message can start with
//! `file:line:column` like a compiler's.

use std::ops::Range;
use toml_edit::{Document, Item, TableLike, Value};

/// A position in a case file: 1-based line and column (in characters).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file, when the text was read from one ([`super::load`]).
    pub file: Option<String>,
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub column: usize,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.file {
            Some(file) => write!(f, "{file}:{}:{}", self.line, self.column),
            None => write!(f, "line {}, column {}", self.line, self.column),
        }
    }
}

/// The position of `key` (a dotted path, possibly with `[i]` indices) in `text`: the key
/// itself, an array element, or, when the key is missing, the deepest section of its path
/// that is written. `None` when the value came from an override (it is not in the file)
/// or nothing of the path is written. The validated document is a `DocumentMut`
/// (overrides edit it), which keeps no spans: only on this failure path is the text parsed
/// once more into a spanned `Document` and the key looked up in it.
pub(crate) fn of_key(text: &str, key: &str, overrides: &[String]) -> Option<Location> {
    if key.is_empty() || overridden(key, overrides) {
        return None;
    }
    let doc = Document::parse(text).ok()?;
    let span = span_of(doc.as_table(), key)?;
    Some(position(text, span.start))
}

/// 1-based line and column (in characters) of byte offset `offset` of `text`.
pub(crate) fn position(text: &str, offset: usize) -> Location {
    let before = &text[..offset.min(text.len())];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    Location {
        file: None,
        line: before.matches('\n').count() + 1,
        column: before[line_start..].chars().count() + 1,
    }
}

/// Does an override (`path=value`) set `key`, one of its parents or one of its children?
fn overridden(key: &str, overrides: &[String]) -> bool {
    overrides.iter().any(|o| {
        let path: Vec<&str> = o
            .split('=')
            .next()
            .unwrap_or("")
            .split('.')
            .map(str::trim)
            .collect();
        let path = path.join(".");
        key == path
            || key.starts_with(&format!("{path}."))
            || key.starts_with(&format!("{path}["))
            || path.starts_with(&format!("{key}."))
    })
}

/// `"probes[2][0]"` -> `("probes", [2, 0])`.
fn split_indices(segment: &str) -> (&str, Vec<usize>) {
    let (name, rest) = segment.split_at(segment.find('[').unwrap_or(segment.len()));
    let indices = rest
        .split(['[', ']'])
        .filter(|s| !s.is_empty())
        .filter_map(|s| s.parse().ok())
        .collect();
    (name, indices)
}

fn span_of(root: &dyn TableLike, key: &str) -> Option<Range<usize>> {
    let mut table = root;
    let mut found = None;
    let mut segments = key.split('.').peekable();
    while let Some(segment) = segments.next() {
        let (name, indices) = split_indices(segment);
        let Some((k, item)) = table.get_key_value(name) else {
            return found;
        };
        found = k.span().or(found);
        if !indices.is_empty() {
            return element_span(item, &indices).or(found);
        }
        match item.as_table_like() {
            Some(t) if segments.peek().is_some() => table = t,
            _ => return found,
        }
    }
    found
}

/// The span of element `indices` of the array `item` (nested arrays for several indices).
fn element_span(item: &Item, indices: &[usize]) -> Option<Range<usize>> {
    let mut value: &Value = item.as_value()?;
    for &i in indices {
        value = value.as_array()?.get(i)?;
    }
    value.span()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "title = \"x\"\n[cable]\nlength = -1.0\n[output]\nprobes = [0.25, 2.0]\n\
                        [initial]\nv = { shape = \"sine\", amplitude = 0.5 }\n";

    fn at(key: &str) -> Option<(usize, usize)> {
        of_key(TEXT, key, &[]).map(|l| (l.line, l.column))
    }

    #[test]
    fn keys_elements_and_inline_tables_are_found() {
        assert_eq!(at("cable.length"), Some((3, 1)));
        assert_eq!(at("output.probes[1]"), Some((5, 17)));
        assert_eq!(at("initial.v.amplitude"), Some((7, 23)));
        assert_eq!(at("title"), Some((1, 1)));
    }

    #[test]
    fn a_missing_key_points_to_its_section_and_an_absent_section_nowhere() {
        assert_eq!(at("cable.mass_per_length"), Some((2, 2)));
        assert_eq!(at("solver.t_end"), None);
        assert_eq!(at(""), None);
    }

    #[test]
    fn an_overridden_key_is_not_in_the_file() {
        let sets = ["cable.length=2.0".to_string()];
        assert_eq!(of_key(TEXT, "cable.length", &sets), None);
        assert!(of_key(TEXT, "output.probes[1]", &sets).is_some());
        let sets = ["initial.v={shape=\"zero\"}".to_string()];
        assert_eq!(of_key(TEXT, "initial.v.amplitude", &sets), None);
    }

    #[test]
    fn positions_count_lines_and_characters() {
        let p = position("a\nbé = 1\n", 6);
        assert_eq!((p.line, p.column), (2, 4));
        assert_eq!((position("", 0).line, position("", 0).column), (1, 1));
    }
}
