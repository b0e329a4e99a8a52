//! `vessel.file`: a recorded motion of the sheave, a CSV file of samples `t,x,y,z` covering
//! the run (docs/ocean-cases.md, "Vessel motion").

use super::error::CaseError;
use super::ranges::{check, short, Range};
use crate::config::{Dimension, VesselRecord};
use std::path::Path;

/// As for the sinusoids' amplitudes (src/case/vessel.rs).
pub(crate) const DISPLACEMENT: Range = Range::magnitude(1e3, "m");
const COLUMNS: [&str; 4] = ["t", "x", "y", "z"];

/// Read and check the record `file` (relative to `base`, the case file's directory) for a
/// run of `dimension` from 0 to `t_end`; every refusal names `key`. The file's syntax (the
/// header, the fields, finite numbers) is `csv::read`'s; the record's own rules follow.
pub(crate) fn read(
    key: &str,
    file: &str,
    base: &Path,
    dimension: Dimension,
    t_end: f64,
) -> Result<VesselRecord, CaseError> {
    let table = super::csv::read(key, file, base, &COLUMNS, "t [s] and any of x, y, z [m]")?;
    let shown = &table.shown;
    let header = |why: String| table.refuse(key, table.header_line, why);
    let Some(time) = table.column(0) else {
        return Err(header("the header has no time column `t`".into()));
    };
    if table.columns.len() < 2 {
        return Err(header(
            "the header has no displacement column (x, y or z)".into(),
        ));
    }

    let mut record = VesselRecord {
        file: file.to_string(),
        t: Vec::with_capacity(table.rows.len()),
        d: Default::default(),
    };
    let mut last_line = table.header_line;
    for (line, values) in &table.rows {
        let t = values[time];
        if let Some(&previous) = record.t.last() {
            if t <= previous {
                return Err(table.refuse(
                    key,
                    *line,
                    format!(
                        "t = {} s does not follow t = {} s of line {last_line}: the times \
                         must increase strictly (sort the file, drop repeated times)",
                        short(t),
                        short(previous)
                    ),
                ));
            }
        }
        record.t.push(t);
        for (&c, &value) in table.columns.iter().zip(values).filter(|(&c, _)| c > 0) {
            let name = COLUMNS[c];
            let d = check(name, value, DISPLACEMENT)
                .map_err(|e| table.refuse(key, *line, format!("{name}: {}", e.reason)))?;
            record.d[c - 1].push(d);
        }
        last_line = *line;
    }

    let n = record.t.len();
    if n < 2 {
        return Err(CaseError::new(
            key,
            format!("{shown} has {n} sample(s): at least two are needed to interpolate"),
        ));
    }
    let (first, last) = (record.t[0], record.t[n - 1]);
    if first > 0.0 || last < t_end {
        return Err(CaseError::new(
            key,
            format!(
                "{shown} covers t = {} ... {} s, the run needs 0 ... {} s (solver.t_end): \
                 extend the record or shorten the run",
                short(first),
                short(last),
                short(t_end)
            ),
        ));
    }
    for c in 0..3 {
        if !dimension.components().contains(&c) && record.d[c].iter().any(|&d| d != 0.0) {
            return Err(CaseError::new(
                key,
                format!(
                    "{shown}: column `{}` moves the sheave along a direction the model does \
                     not have (`{}`, model.dimension = {}): drop the column or zero it",
                    COLUMNS[c + 1],
                    ["u", "v", "w"][c],
                    dimension.components().len()
                ),
            ));
        }
    }
    Ok(record)
}

/// One line for `drumline check`: what the record holds.
pub(crate) fn describe(record: &VesselRecord) -> String {
    let t = &record.t;
    let (mut dt_min, mut dt_max) = (f64::INFINITY, 0.0_f64);
    for w in t.windows(2) {
        dt_min = dt_min.min(w[1] - w[0]);
        dt_max = dt_max.max(w[1] - w[0]);
    }
    let mut out = format!(
        "vessel.file = {}: {} samples, t = {} ... {} s, spacing {} ... {} s",
        record.file,
        t.len(),
        short(t[0]),
        short(t[t.len() - 1]),
        short(dt_min),
        short(dt_max)
    );
    for (c, d) in record.d.iter().enumerate().filter(|(_, d)| !d.is_empty()) {
        let largest = d.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        out.push_str(&format!(", max |{}| {} m", COLUMNS[c + 1], short(largest)));
    }
    out.push('\n');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_text(text: &str, dimension: Dimension, t_end: f64) -> Result<VesselRecord, String> {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("heave.csv"), text).unwrap();
        read("vessel.file", "heave.csv", dir.path(), dimension, t_end).map_err(|e| e.reason)
    }

    #[test]
    fn reads_columns_in_any_order_with_comments() {
        let r = read_text(
            "# source: a test\n z , t,x\n0,0,0.5\n\n0.1,1.0,-0.5\n# end\n0,2,0\n",
            Dimension::Three,
            2.0,
        )
        .unwrap();
        assert_eq!(r.t, [0.0, 1.0, 2.0]);
        assert_eq!(r.d[0], [0.5, -0.5, 0.0]);
        assert!(r.d[1].is_empty());
        assert_eq!(r.d[2], [0.0, 0.1, 0.0]);
    }

    #[test]
    fn refusals_name_the_line_and_the_reason() {
        let cases = [
            (
                "t,x\n0,0\n1,0\n1,0\n",
                "line 4: t = 1 s does not follow t = 1 s of line 3",
            ),
            (
                "t,x\n0,0\n2,0\n1,0\n",
                "line 4: t = 1 s does not follow t = 2 s",
            ),
            (
                "t,x\n0,0\nNaN,0\n",
                "line 3: t = NaN in column `t` is not finite",
            ),
            (
                "t,x\n0,0\ninf,0\n",
                "line 3: t = inf in column `t` is not finite",
            ),
            (
                "t,x\n0,0\n1,nan\n",
                "line 3: x = NaN in column `x` is not finite",
            ),
            (
                "t,x\n0,0\n1,2e3\n",
                "line 3: x: 2000 m is outside the accepted range",
            ),
            (
                "t,x\n0,0\n1,abc\n",
                "line 3: `abc` in column `x` is not a number",
            ),
            (
                "t,x\n0,0\n1\n",
                "line 3: 1 field(s), but the header `t,x` names 2 columns",
            ),
            ("t,heave\n", "line 1: unknown column `heave`"),
            ("x,y\n", "has no time column `t`"),
            ("t\n", "has no displacement column"),
            ("t,x,x\n", "column `x` appears twice"),
            ("# only a comment\n", "has no header line"),
            ("t,x\n0,0\n", "has 1 sample(s)"),
            (
                "t,x\n0.5,0\n3,0\n",
                "covers t = 0.5 ... 3 s, the run needs 0 ... 2 s",
            ),
            (
                "t,x\n0,0\n1.5,0\n",
                "covers t = 0 ... 1.5 s, the run needs 0 ... 2 s",
            ),
        ];
        for (text, want) in cases {
            let got = read_text(text, Dimension::Three, 2.0).unwrap_err();
            assert!(got.contains(want), "{text:?}: {got:?} lacks {want:?}");
        }
        let got = read_text("t,x,z\n0,0,0\n2,0,0.1\n", Dimension::Two, 2.0).unwrap_err();
        assert!(got.contains("column `z` moves the sheave"), "{got}");
        read_text("t,x,z\n0,0,0\n2,1,0\n", Dimension::Two, 2.0).expect("a zero z column is fine");
    }
}
