//! docs/case-keys.md lists every key a case file may hold, and only those: a key added to the
//! reader without a line there (or a line left behind by a key that is gone) fails this test.

use std::collections::BTreeSet;

/// A name no key is near (the refusal suggests a near miss instead of listing the names
/// when one is within a third of its length in edits).
const NONSENSE: &str = "zzzzzzzz";

/// The valid keys directly under `prefix` (`""`: the top level), `None` when `prefix` is
/// a plain value.
fn keys_under(prefix: &str) -> Option<Vec<String>> {
    let path = if prefix.is_empty() {
        NONSENSE.to_string()
    } else {
        format!("{prefix}.{NONSENSE}")
    };
    let e = crate::case::parse("", &[format!("{path}=1")]).expect_err("a nonsense key");
    if e.reason.contains("is a value, it has no sub-keys") {
        return None;
    }
    let (_, names) = e
        .reason
        .split_once("valid keys ")
        .and_then(|(_, rest)| rest.split_once(": "))
        .unwrap_or_else(|| panic!("{path}: no list of valid keys in {:?}", e.reason));
    let names = names.split(" (in override").next().unwrap_or(names);
    Some(names.split(", ").map(str::to_string).collect())
}

/// Every key path of the schema, with whether it can be a table.
fn schema_keys(prefix: &str, out: &mut Vec<(String, bool)>) {
    for name in keys_under(prefix).unwrap_or_default() {
        let path = if prefix.is_empty() {
            name
        } else {
            format!("{prefix}.{name}")
        };
        let table = keys_under(&path).is_some();
        out.push((path.clone(), table));
        if table {
            schema_keys(&path, out);
        }
    }
}

/// The cells of a Markdown table row, trimmed (`\|` is a `|` inside a cell).
fn cells(row: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut escaped = false;
    for c in row.trim().trim_start_matches('|').chars() {
        match c {
            '|' if !escaped => out.push(String::new()),
            _ => out.last_mut().expect("a cell").push(c),
        }
        escaped = c == '\\';
    }
    if out.last().is_some_and(|c| c.trim().is_empty()) {
        out.pop();
    }
    out.iter().map(|c| c.trim().to_string()).collect()
}

/// The section headings (`### `[cable]``) and the keys of the table rows of the
/// `## Keys` part of the reference.
fn documented(doc: &str) -> (BTreeSet<String>, BTreeSet<String>) {
    let start = doc.find("\n## Keys\n").expect("a `## Keys` part");
    let part = &doc[start + 1..];
    let part = &part[..part[1..].find("\n## ").map_or(part.len(), |e| e + 1)];
    let mut sections = BTreeSet::new();
    let mut keys = BTreeSet::new();
    for line in part.lines() {
        if let Some(heading) = line.strip_prefix("### `[") {
            let name = heading.split_once("]`").expect("### `[section]`").0;
            sections.insert(name.to_string());
        } else if line.starts_with("| `") {
            let cells = cells(line);
            assert!(
                cells.len() == 4 && !cells[3].is_empty(),
                "a row is key | unit | default | meaning: {line}"
            );
            for key in cells[0].split(", ") {
                let key = key.trim_matches('`');
                assert!(!key.contains(['`', ' ']), "one key per name: {line}");
                keys.insert(key.to_string());
            }
        }
    }
    (sections, keys)
}

/// The keys are read from the case reader itself, through the public [`crate::case::parse`]:
/// an override of a key that does not exist is refused with the valid names beside it
/// ("valid keys in `end.drag`: area, coefficient"), and one below a plain value with "is a
/// value", so asking for a nonsense name under every key walks the whole schema. In the
/// reference, the sections are `### [section]` headings of its `## Keys` part and every
/// other key (sub-tables such as `end.drag` and their keys included) the first cell of a
/// table row there, as `` `section.key` ``.
#[test]
fn the_key_reference_lists_every_case_key_and_no_other() {
    let mut schema = Vec::new();
    schema_keys("", &mut schema);
    // The walk reads the reader's messages: it must have found the reader's keys.
    for known in [
        "cable.length",
        "end.drag.area",
        "motion.compensation.lag",
        "solver.t_end",
    ] {
        assert!(
            schema.iter().any(|(k, _)| k == known),
            "{known}: {schema:?}"
        );
    }
    // The top-level tables are the sections; everything else is a key.
    let (sections, keys): (BTreeSet<String>, BTreeSet<String>) = schema
        .iter()
        .map(|(k, _)| k.clone())
        .partition(|k| schema.contains(&(k.clone(), true)) && !k.contains('.'));
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/case-keys.md");
    let doc = std::fs::read_to_string(path).unwrap();
    let (doc_sections, doc_keys) = documented(&doc);
    let missing: Vec<_> = keys.difference(&doc_keys).collect();
    let unknown: Vec<_> = doc_keys.difference(&keys).collect();
    assert!(
        missing.is_empty() && unknown.is_empty(),
        "docs/case-keys.md: keys not listed {missing:?}; listed but not case keys {unknown:?}"
    );
    let missing: Vec<_> = sections.difference(&doc_sections).collect();
    let unknown: Vec<_> = doc_sections.difference(&sections).collect();
    assert!(
        missing.is_empty() && unknown.is_empty(),
        "docs/case-keys.md: sections without a heading {missing:?}; headings that are not \
         sections {unknown:?}"
    );
}

#[test]
fn the_reference_reader_finds_headings_and_every_key_of_a_row() {
    let doc = "intro\n| `x` | | | not in the part |\n## Keys\n\n### `[a]`: the a\n\n\
               | key | unit | default | meaning |\n|---|---|---|---|\n\
               | `a.b`, `a.c` | m | | two keys, \\|x\\| |\n## Outputs\n| `t` | s | | time |\n";
    let (sections, keys) = documented(doc);
    assert_eq!(sections, BTreeSet::from(["a".to_string()]));
    assert_eq!(keys, BTreeSet::from(["a.b".to_string(), "a.c".to_string()]));
    assert_eq!(
        cells("| `a.b` | m | | \\|x\\| |"),
        ["`a.b`", "m", "", "\\|x\\|"]
    );
}
