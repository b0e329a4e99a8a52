//! The catalogue of refused cases, `tests/bad-cases/*.toml`: each one defect on an accepted base,
//! refused with the expected message and key (the file format: docs/verification.md).

use drumline::case::{parse, CaseError};
use drumline::exit::ExitStatus;
use std::path::{Path, PathBuf};

struct Expectation {
    expect: String,
    key: String,
    sets: Vec<String>,
}

fn header(path: &Path, text: &str) -> Expectation {
    let mut lines = text.lines();
    let first = lines.next().unwrap_or_default();
    let expect = first
        .strip_prefix("# expect: ")
        .unwrap_or_else(|| panic!("{}: first line must be `# expect: ...`", path.display()))
        .to_string();
    let mut key = None;
    let mut sets = Vec::new();
    for line in lines.take_while(|l| l.starts_with('#')) {
        if let Some(k) = line.strip_prefix("# key:") {
            key = Some(k.trim().to_string());
        } else if let Some(s) = line.strip_prefix("# set: ") {
            sets.push(s.to_string());
        }
    }
    let key = key.unwrap_or_else(|| panic!("{}: no `# key:` line", path.display()));
    Expectation { expect, key, sets }
}

fn catalogue() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad-cases");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/bad-cases exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn the_base_of_the_catalogue_is_accepted() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad-cases/base.toml.ok");
    let text = std::fs::read_to_string(path).unwrap();
    parse(&text, &[]).expect("the base case is valid");
}

#[test]
fn every_bad_case_is_refused_with_its_message_and_key() {
    let files = catalogue();
    assert!(files.len() >= 40, "only {} bad cases", files.len());
    let mut failures = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let want = header(path, &text);
        let name = path.file_name().unwrap().to_string_lossy();
        match drumline::case::load(path, &want.sets) {
            Ok(_) => failures.push(format!("{name}: accepted")),
            Err(e) => {
                let shown = e.to_string();
                if !shown.contains(&want.expect) {
                    failures.push(format!("{name}: message {shown:?} lacks {:?}", want.expect));
                }
                if e.key != want.key {
                    failures.push(format!("{name}: key {:?}, expected {:?}", e.key, want.key));
                }
                if !want.key.is_empty() && !shown.contains(&want.key) {
                    failures.push(format!("{name}: message {shown:?} does not name the key"));
                }
                if e.exit_code() != ExitStatus::BadInput.code() {
                    failures.push(format!("{name}: exit code {}", e.exit_code()));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn load_names_the_file_it_cannot_read() {
    let e: CaseError = drumline::case::load(Path::new("/nonexistent/case.toml"), &[]).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/case.toml"), "{e}");
}

/// A refusal starts with `file:line:column` of the key, like a compiler's message; a
/// value given by `--set` is not in the file and has no position; a syntax error has its
/// own.
#[test]
fn a_refusal_says_where_in_the_file_the_key_is() {
    let base = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad-cases/base.toml.ok"),
    )
    .unwrap();
    let line = 1 + base
        .lines()
        .position(|l| l.starts_with("length = "))
        .expect("base has cable.length");
    let text = base.replace("length = 0.5", "length = -0.5");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("negative.toml");
    std::fs::write(&path, &text).unwrap();

    let e = drumline::case::load(&path, &[]).unwrap_err();
    let at = format!("{}:{line}:1: `cable.length`: ", path.display());
    assert!(e.to_string().starts_with(&at), "{e}");
    let loc = e.location.as_ref().expect("a position");
    assert_eq!((loc.line, loc.column), (line, 1));

    let e = drumline::case::load(&path, &["cable.length=-2.0".into()]).unwrap_err();
    assert!(e.location.is_none(), "{e}");
    assert!(e.to_string().starts_with("`cable.length`: "), "{e}");

    std::fs::write(&path, "title = \"x\"\n[cable\n").unwrap();
    let e = drumline::case::load(&path, &[]).unwrap_err();
    assert!(
        e.to_string().starts_with(&format!("{}:2:", path.display())),
        "{e}"
    );
}
