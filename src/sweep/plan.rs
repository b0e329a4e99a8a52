//! What a sweep runs: a case, the swept keys and their values at each point (a grid's product or a
//! samples file's rows), and the seeds; every run's case is validated before any run starts.

use crate::case;
use crate::config::Case;
use crate::exit::Failure;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The key a sweep's `--seeds` varies.
pub(crate) const SEED_KEY: &str = "sea.seed";

/// The runs of a sweep, before any is run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Plan {
    /// The case text (TOML).
    pub case_text: String,
    /// The directory the files the case names are read from (its file's directory).
    #[serde(skip)]
    pub base: PathBuf,
    /// The case file, named in the refusals of the case itself.
    #[serde(skip)]
    pub source: Option<PathBuf>,
    /// `key=value` overrides applied to every run (before the swept keys).
    pub overrides: Vec<String>,
    /// The swept keys, in column order.
    pub keys: Vec<String>,
    /// The values (TOML text) of the keys at each point.
    pub points: Vec<Vec<String>>,
    /// Sea-state seeds `1..=seeds` repeated at every point (0: no seeds).
    pub seeds: u64,
}

/// One run of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedRun {
    /// Its name: the directory `runs/<id>` and the `run` column (zero-padded index).
    pub id: String,
    /// Index of its grid point in [`Plan::points`].
    pub point: usize,
    /// The values of the swept keys (TOML text).
    pub values: Vec<String>,
    /// The sea-state seed, with `--seeds`.
    pub seed: Option<u64>,
    /// The validated case.
    pub case: Case,
}

impl Plan {
    /// A plan of one run of the case file at `path` with `overrides`; add keys with
    /// [`Plan::grid`] or [`Plan::samples`].
    pub(crate) fn from_file(path: &Path, overrides: &[String]) -> Result<Plan, Failure> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Failure::bad_input(format!("cannot read {}: {e}", path.display())))?;
        let base = path.parent().unwrap_or(Path::new("")).to_path_buf();
        Ok(Plan {
            source: Some(path.to_path_buf()),
            ..Plan::from_text(&text, &base, overrides)
        })
    }

    /// A plan of one run of the case `text` (its files read relative to `base`).
    pub(crate) fn from_text(text: &str, base: &Path, overrides: &[String]) -> Plan {
        Plan {
            case_text: text.to_string(),
            base: base.to_path_buf(),
            source: None,
            overrides: overrides.to_vec(),
            keys: Vec::new(),
            points: vec![Vec::new()],
            seeds: 0,
        }
    }

    /// Add `--grid KEY=V1,V2,...` axes: the Cartesian product with the points so far
    /// (the last key varies fastest). Values are TOML, split at top-level commas only.
    pub(crate) fn grid(mut self, specs: &[String]) -> Result<Plan, Failure> {
        for spec in specs {
            let bad = |why: &str| Failure::bad_input(format!("--grid {spec}: {why}"));
            let (key, values) = spec
                .split_once('=')
                .ok_or_else(|| bad("expected KEY=V1,V2,... (e.g. cable.length=500,1000)"))?;
            let key = key.trim();
            let values = split_top_level(values);
            if key.is_empty() {
                return Err(bad("no key before `=`"));
            }
            if values.iter().any(|v| v.is_empty()) {
                return Err(bad("an empty value (two commas, or one at an end)"));
            }
            self.add_key(key).map_err(|why| bad(&why))?;
            self.points = self
                .points
                .iter()
                .flat_map(|p| {
                    values.iter().map(move |v| {
                        let mut q = p.clone();
                        q.push(v.clone());
                        q
                    })
                })
                .collect();
        }
        Ok(self)
    }

    /// Take the points from a samples file: a header of keys, then one row of values per
    /// run, CSV as spreadsheets and pandas write it ([`csv_records`]: a UTF-8 byte-order
    /// mark, RFC 4180 quoted cells) with the cells TOML values as `--grid` takes them.
    /// `name` is the file's name in messages.
    pub fn samples(mut self, text: &str, name: &str) -> Result<Plan, Failure> {
        let records = csv_records(text).map_err(|e| Failure::bad_input(format!("{name}:{e}")))?;
        let mut records = records.into_iter();
        let Some((header_line, header)) = records.next() else {
            return Err(Failure::bad_input(format!(
                "{name}: empty: expected a header of case keys, then one row per run"
            )));
        };
        for key in header {
            self.add_key(&key)
                .map_err(|why| Failure::bad_input(format!("{name}:{header_line}: {why}")))?;
        }
        let width = self.keys.len();
        let mut points = Vec::new();
        for (line, row) in records {
            if row.len() != width || row.iter().any(|v| v.is_empty()) {
                return Err(Failure::bad_input(format!(
                    "{name}:{line}: {} values for {width} keys ({})",
                    row.len(),
                    self.keys.join(", ")
                )));
            }
            points.push(row);
        }
        if points.is_empty() {
            return Err(Failure::bad_input(format!(
                "{name}: no rows after the header"
            )));
        }
        self.points = points;
        Ok(self)
    }

    /// Repeat every point with the sea-state seeds `1..=k` (`sea.seed`); refused when the
    /// case has no `[sea]` section, or for fewer than two seeds (a Gumbel fit needs two
    /// maxima).
    pub(crate) fn with_seeds(mut self, k: u64) -> Result<Plan, Failure> {
        if k < 2 {
            return Err(Failure::bad_input(format!(
                "--seeds {k}: at least 2 (the most probable maximum is fitted to the maxima \
                 of several seeds)"
            )));
        }
        let doc: toml_edit::DocumentMut = self
            .case_text
            .parse()
            .map_err(|e| Failure::bad_input(format!("the case is not valid TOML: {e}")))?;
        if !doc.get("sea").is_some_and(|s| s.is_table_like()) {
            return Err(Failure::bad_input(
                "--seeds: the case has no [sea] section: seeds vary the irregular sea \
                 state's `sea.seed`, and this case has none",
            ));
        }
        if self.keys.iter().any(|key| key == SEED_KEY) {
            return Err(Failure::bad_input(format!(
                "--seeds: `{SEED_KEY}` is also a swept key"
            )));
        }
        self.seeds = k;
        Ok(self)
    }

    fn add_key(&mut self, key: &str) -> Result<(), String> {
        if key.is_empty() {
            return Err("an empty key".into());
        }
        if key == SEED_KEY && self.seeds > 0 || self.keys.iter().any(|k| k == key) {
            return Err(format!("`{key}` is swept twice"));
        }
        self.keys.push(key.to_string());
        Ok(())
    }

    /// How many runs.
    pub fn len(&self) -> usize {
        self.points.len() * self.seeds.max(1) as usize
    }

    /// A plan always has at least one run.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The run ids, zero-padded to one width (`01` ... `16`), in run order.
    pub(crate) fn ids(&self) -> Vec<String> {
        let width = self.len().to_string().len();
        (1..=self.len()).map(|i| format!("{i:0width$}")).collect()
    }

    /// Every run with its case, loaded and validated: the first refused one is bad input
    /// naming the run, its values and the key.
    pub fn runs(&self) -> Result<Vec<PlannedRun>, Failure> {
        let seeds: Vec<Option<u64>> = if self.seeds == 0 {
            vec![None]
        } else {
            (1..=self.seeds).map(Some).collect()
        };
        let ids = self.ids();
        let mut runs = Vec::with_capacity(ids.len());
        for (point, values) in self.points.iter().enumerate() {
            for seed in &seeds {
                let id = ids[runs.len()].clone();
                let mut overrides = self.overrides.clone();
                overrides.extend(
                    self.keys
                        .iter()
                        .zip(values)
                        .map(|(k, v)| format!("{k}={v}")),
                );
                if let Some(s) = seed {
                    overrides.push(format!("{SEED_KEY}={s}"));
                }
                let case = case::parse_in(&self.case_text, &overrides, &self.base)
                    .map_err(|e| self.refusal(&id, &overrides, e))?;
                runs.push(PlannedRun {
                    id,
                    point,
                    values: values.clone(),
                    seed: *seed,
                    case,
                });
            }
        }
        Ok(runs)
    }
}

impl Plan {
    /// A run's refused case as bad input: the case file's own refusal (its file, line and
    /// key) when the case without the swept values is refused alike, so that a mistake in
    /// the file is not blamed on a swept value; otherwise the run, its values and the key.
    fn refusal(&self, id: &str, overrides: &[String], e: case::CaseError) -> Failure {
        let base = match &self.source {
            Some(path) => case::parse_file(&self.case_text, path, &self.overrides),
            None => case::parse_in(&self.case_text, &self.overrides, &self.base),
        };
        match base {
            Err(b) if b.key == e.key && b.reason == e.reason => {
                Failure::bad_input(format!("{b} (the case itself, before any swept value)"))
            }
            _ => Failure::bad_input(format!("run {id} ({}): {e}", overrides.join(", "))),
        }
    }
}

/// The records of a CSV file as spreadsheets and pandas write it, each with the line it
/// starts on: a UTF-8 byte-order mark (Excel's "CSV UTF-8") dropped; a cell in double
/// quotes (RFC 4180) may hold commas, line breaks and doubled quotes `""`; an unquoted
/// cell ends at the next comma outside brackets, braces and quotes, so that a TOML array
/// or inline table written by hand stays whole (`[1, 2]`); cells trimmed; blank lines and
/// `#` comment lines skipped. An error is `line: why`.
pub(crate) fn csv_records(text: &str) -> Result<Vec<(usize, Vec<String>)>, String> {
    let text = case::without_bom(text);
    let mut records = Vec::new();
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    while let Some((start, line)) = lines.next() {
        if line.trim().is_empty() || line.trim_start().starts_with('#') {
            continue;
        }
        let mut record = line.to_string();
        loop {
            match split_record(&record) {
                Ok(Some(cells)) => break records.push((start, cells)),
                // A quoted cell goes on: its line break is part of it.
                Ok(None) => match lines.next() {
                    Some((_, more)) => {
                        record.push('\n');
                        record.push_str(more);
                    }
                    None => return Err(format!("{start}: a quoted cell is not closed")),
                },
                Err(why) => return Err(format!("{start}: {why}")),
            }
        }
    }
    Ok(records)
}

/// The cells of one record ([`csv_records`]); `None` when a quoted cell is still open.
fn split_record(record: &str) -> Result<Option<Vec<String>>, String> {
    let mut cells = Vec::new();
    let mut rest = record;
    loop {
        let cell = rest.trim_start();
        let after = if let Some(quoted) = cell.strip_prefix('"') {
            let mut value = String::new();
            let mut chars = quoted.char_indices().peekable();
            let mut end = None;
            while let Some((i, c)) = chars.next() {
                match c {
                    '"' if chars.peek().is_some_and(|&(_, n)| n == '"') => {
                        chars.next();
                        value.push('"');
                    }
                    '"' => {
                        end = Some(i + 1);
                        break;
                    }
                    _ => value.push(c),
                }
            }
            let Some(end) = end else { return Ok(None) };
            cells.push(value.trim().to_string());
            let after = quoted[end..].trim_start();
            if !after.is_empty() && !after.starts_with(',') {
                return Err(format!(
                    "`{after}` after a quoted cell (a quote inside one is doubled: \"\")"
                ));
            }
            after
        } else {
            let end = first_top_level_comma(cell).unwrap_or(cell.len());
            cells.push(cell[..end].trim().to_string());
            &cell[end..]
        };
        match after.strip_prefix(',') {
            Some(more) => rest = more,
            None => return Ok(Some(cells)),
        }
    }
}

/// Split at the commas outside brackets, braces and quoted strings, trimming each part:
/// `500,[1, 2],"a,b"` is `500`, `[1, 2]`, `"a,b"`.
pub(crate) fn split_top_level(text: &str) -> Vec<String> {
    let mut parts = Vec::new();
    let mut rest = text;
    while let Some(i) = first_top_level_comma(rest) {
        parts.push(rest[..i].trim().to_string());
        rest = &rest[i + 1..];
    }
    parts.push(rest.trim().to_string());
    parts
}

/// The byte index of the first comma of `text` outside brackets, braces and quoted
/// strings (TOML's `"..."` with its escapes, and `'...'`).
fn first_top_level_comma(text: &str) -> Option<usize> {
    let (mut depth, mut quote, mut escaped) = (0i32, None::<char>, false);
    for (i, c) in text.char_indices() {
        match quote {
            Some(q) => {
                if escaped {
                    escaped = false;
                } else if c == '\\' && q == '"' {
                    escaped = true;
                } else if c == q {
                    quote = None;
                }
            }
            None => match c {
                '"' | '\'' => quote = Some(c),
                '[' | '{' => depth += 1,
                ']' | '}' => depth -= 1,
                ',' if depth == 0 => return Some(i),
                _ => {}
            },
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const CASE: &str = include_str!("../../tests/bad-cases/base.toml.ok");

    #[test]
    fn values_split_at_top_level_commas_only() {
        assert_eq!(
            split_top_level(r#" 500 ,[1, 2],{a = 1, b = [3,4]},"x,\"y",'p,q'"#),
            ["500", "[1, 2]", "{a = 1, b = [3,4]}", r#""x,\"y""#, "'p,q'"]
        );
    }

    #[test]
    fn a_grid_is_the_cartesian_product_with_the_last_key_fastest() {
        let plan = Plan::from_text(CASE, Path::new(""), &[])
            .grid(&[
                "model.elements=4,8".into(),
                "solver.rtol=1e-6,1e-8,1e-9".into(),
            ])
            .unwrap();
        assert_eq!(plan.keys, ["model.elements", "solver.rtol"]);
        assert_eq!(plan.len(), 6);
        assert_eq!(plan.points[1], ["4", "1e-8"]);
        assert_eq!(plan.points[3], ["8", "1e-6"]);
        assert_eq!(plan.ids(), ["1", "2", "3", "4", "5", "6"]);
        let runs = plan.runs().unwrap();
        assert_eq!(runs[4].case.model.elements, 8);
        assert_eq!(runs[4].case.solver.rtol, 1e-8);
    }

    #[test]
    fn a_refused_value_names_the_run_and_the_key_before_any_work() {
        let plan = Plan::from_text(CASE, Path::new(""), &[])
            .grid(&["cable.length=1,-2".into()])
            .unwrap();
        let e = plan.runs().unwrap_err();
        assert_eq!(e.code(), 2);
        assert!(
            e.message.contains("run 2") && e.message.contains("`cable.length`"),
            "{e}"
        );
        for bad in ["cable.length", "=1,2", "cable.length=1,,2"] {
            let e = Plan::from_text(CASE, Path::new(""), &[])
                .grid(&[bad.into()])
                .unwrap_err();
            assert!(e.message.starts_with(&format!("--grid {bad}:")), "{e}");
        }
        let e = Plan::from_text(CASE, Path::new(""), &[])
            .grid(&["model.elements=4".into(), "model.elements=8".into()])
            .unwrap_err();
        assert!(e.message.contains("swept twice"), "{e}");
    }

    #[test]
    fn samples_give_one_run_per_row_and_a_short_row_names_its_line() {
        let text = "model.elements, cable.length\n4, 0.5\n\n8, 0.75\n";
        let plan = Plan::from_text(CASE, Path::new(""), &[])
            .samples(text, "s.csv")
            .unwrap();
        assert_eq!(plan.points, [["4", "0.5"], ["8", "0.75"]]);
        let e = Plan::from_text(CASE, Path::new(""), &[])
            .samples("model.elements, cable.length\n4, 0.5\n8\n", "s.csv")
            .unwrap_err();
        assert!(e.message.starts_with("s.csv:3:"), "{e}");
    }

    #[test]
    fn samples_are_csv_as_pandas_and_sweep_csv_quote_it() {
        // A byte-order mark, RFC 4180 quoting (doubled quotes, a comma, a line break),
        // and TOML written by hand unquoted.
        let text = "\u{feff}initial.v,model.elements,title\n\
                    \"{shape=\"\"sine\"\", amplitude=0.01}\",4,\"a, b\"\n\
                    {shape=\"sine\", amplitude=0.02} , 8 ,\"two\nlines\"\n";
        let plan = Plan::from_text(CASE, Path::new(""), &[])
            .samples(text, "s.csv")
            .unwrap();
        assert_eq!(plan.keys, ["initial.v", "model.elements", "title"]);
        assert_eq!(
            plan.points,
            [
                [r#"{shape="sine", amplitude=0.01}"#, "4", "a, b"],
                [r#"{shape="sine", amplitude=0.02}"#, "8", "two\nlines"]
            ]
        );
        // sweep.csv's own key columns read back as samples.
        let table = crate::sweep::Table {
            columns: vec!["cable.length".into(), "initial.v".into()],
            rows: vec![vec!["[1, 2]".into(), r#"{shape="sine"}"#.into()]],
        };
        let plan = Plan::from_text(CASE, Path::new(""), &[])
            .samples(&table.to_csv(), "s.csv")
            .unwrap();
        assert_eq!(plan.points, [["[1, 2]", r#"{shape="sine"}"#]]);
        let e = Plan::from_text(CASE, Path::new(""), &[])
            .samples("model.elements\n\"4\n", "s.csv")
            .unwrap_err();
        assert!(e.message.starts_with("s.csv:2: a quoted cell"), "{e}");
    }

    #[test]
    fn a_refusal_of_the_case_itself_names_its_file_not_a_swept_value() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.toml");
        let text = CASE.replace("t_end = ", "t_end = -");
        std::fs::write(&path, &text).unwrap();
        let e = Plan::from_file(&path, &[])
            .unwrap()
            .grid(&["model.elements=4,8".into()])
            .unwrap()
            .runs()
            .unwrap_err();
        assert!(
            e.message.starts_with(&path.display().to_string())
                && e.message.contains("`solver.t_end`")
                && !e.message.contains("run 1"),
            "{e}"
        );
    }

    #[test]
    fn seeds_are_refused_for_a_case_without_a_sea() {
        let e = Plan::from_text(CASE, Path::new(""), &[])
            .with_seeds(5)
            .unwrap_err();
        assert_eq!(e.code(), 2);
        assert!(e.message.contains("no [sea] section"), "{e}");
        let with_sea = format!("{CASE}\n[sea]\nseed = 1\n");
        let plan = Plan::from_text(&with_sea, Path::new(""), &[])
            .grid(&["model.elements=4,8".into()])
            .unwrap()
            .with_seeds(3)
            .unwrap();
        assert_eq!((plan.len(), plan.keys.len(), plan.seeds), (6, 1, 3));
        let e = Plan::from_text(&with_sea, Path::new(""), &[])
            .with_seeds(1)
            .unwrap_err();
        assert!(e.message.contains("at least 2"), "{e}");
    }
}
