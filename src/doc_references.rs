//! Every citation of docs/model.md (`section N`, `sections N-M`, `section 12, item I`) in the
//! sources, tests, case files and README names a section or item the document has.

use std::path::{Path, PathBuf};

const CITATION: &str = "docs/model.md";

/// Section numbers of the document's headings: `## 9. Fluid forces` -> `9`,
/// `### 9.3 Coefficients` -> `9.3`.
fn headings(doc: &str) -> Vec<String> {
    doc.lines()
        .filter(|l| l.starts_with("## ") || l.starts_with("### "))
        .filter_map(|l| {
            let number = l.trim_start_matches('#').trim_start().split(' ').next()?;
            let number = number.trim_end_matches('.');
            number
                .starts_with(|c: char| c.is_ascii_digit())
                .then(|| number.to_string())
        })
        .collect()
}

/// Item numbers of the numbered list in section 12 (the corrections).
fn correction_items(doc: &str) -> Vec<String> {
    let start = doc.find("\n## 12.").expect("section 12 exists");
    let end = doc[start + 1..]
        .find("\n## ")
        .map_or(doc.len(), |e| start + 1 + e);
    doc[start..end]
        .lines()
        .filter_map(|l| {
            let (n, rest) = l.split_once(". ")?;
            (!n.is_empty() && n.chars().all(|c| c.is_ascii_digit()) && rest.starts_with("**"))
                .then(|| n.to_string())
        })
        .collect()
}

/// A leading section number (`9`, `9.3`) of `s`, and the rest.
fn number(s: &str) -> Option<(String, &str)> {
    let end = s
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(s.len());
    let n = s[..end].trim_end_matches('.');
    (!n.is_empty()).then(|| (n.to_string(), &s[n.len()..]))
}

/// `(sections, items)` cited in `text`.
fn citations(text: &str) -> Vec<(Vec<String>, Option<String>)> {
    let mut out = Vec::new();
    for (i, _) in text.match_indices(CITATION) {
        let rest = text[i + CITATION.len()..].trim_start_matches(['`', ')']);
        let Some(rest) = rest
            .strip_prefix(" sections ")
            .or_else(|| rest.strip_prefix(" section "))
        else {
            continue; // the document named as a whole
        };
        let mut sections = Vec::new();
        let Some((first, mut rest)) = number(rest) else {
            continue;
        };
        sections.push(first);
        while let Some(next) = rest
            .strip_prefix('-')
            .or_else(|| rest.strip_prefix(" and "))
        {
            let Some((n, r)) = number(next) else { break };
            sections.push(n);
            rest = r;
        }
        let item = rest
            .strip_prefix(", item ")
            .and_then(number)
            .map(|(n, _)| n);
        out.push((sections, item));
    }
    out
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            files(&path, out);
        } else if path
            .extension()
            .is_some_and(|e| e == "rs" || e == "toml" || e == "md")
        {
            out.push(path);
        }
    }
}

#[test]
fn every_citation_of_the_model_document_resolves() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("docs/model.md")).expect("docs/model.md");
    let sections = headings(&doc);
    let items = correction_items(&doc);
    assert!(
        sections.len() > 20 && items.len() >= 10,
        "{sections:?} {items:?}"
    );
    let mut paths = vec![root.join("README.md")];
    for dir in ["src", "tests", "cases"] {
        files(&root.join(dir), &mut paths);
    }
    let mut bad = Vec::new();
    let mut count = 0;
    for path in &paths {
        let text = std::fs::read_to_string(path).unwrap();
        for (cited, item) in citations(&text) {
            count += 1;
            for s in &cited {
                if !sections.contains(s) {
                    bad.push(format!("{}: section {s}", path.display()));
                }
            }
            if let Some(i) = item {
                if cited != ["12"] || !items.contains(&i) {
                    bad.push(format!("{}: section {cited:?}, item {i}", path.display()));
                }
            }
        }
    }
    // (The examples in this file's own tests are real sections too, so they pass.)
    assert!(count >= 18, "only {count} citations found");
    assert!(bad.is_empty(), "unresolved citations:\n{}", bad.join("\n"));
}

#[test]
fn citations_are_parsed_in_every_form() {
    let text = "docs/model.md section 9.3; docs/model.md sections 2-11; \
                `docs/model.md` section 12, item 2; docs/model.md sections 7.2 and 8; \
                see docs/model.md.";
    let c = citations(text);
    assert_eq!(c.len(), 4);
    assert_eq!(c[0], (vec!["9.3".to_string()], None));
    assert_eq!(c[1].0, ["2", "11"]);
    assert_eq!(c[2], (vec!["12".to_string()], Some("2".to_string())));
    assert_eq!(c[3].0, ["7.2", "8"]);
}
