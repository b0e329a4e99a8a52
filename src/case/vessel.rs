//! The `[vessel]` section: the prescribed displacement of the sheave, per component a sum
//! of sinusoids `vessel.x = [{ amplitude = 2.0, period = 8.0, phase = 0.0 }, ...]`
//! (docs/model.md section 5.4), and `vessel.file`, a recorded motion (src/case/record.rs)
//! added to them.

use super::ranges::{check, Range};
use super::reader::{value_number, wrong_type, wrong_value_type, Section};
use super::CaseError;
use crate::config::{Dimension, Sinusoid, Vessel};
use std::path::Path;
use toml_edit::{Item, Value};

/// A heave beyond a kilometre is no ship's.
const AMPLITUDE: Range = super::record::DISPLACEMENT;
const PERIOD: Range = Range::positive(1e9, "s");
const PHASE: Range = Range::magnitude(1e6, "rad");
const KEYS: [&str; 3] = ["amplitude", "period", "phase"];

/// The `[vessel]` section of a run of `dimension` from 0 to `t_end`, with a record file
/// relative to `base` (the case file's directory).
pub(crate) fn vessel(
    s: &Section,
    dimension: Dimension,
    t_end: f64,
    base: &Path,
) -> Result<Vessel, CaseError> {
    let mut out = [Vec::new(), Vec::new(), Vec::new()];
    for (c, name) in ["x", "y", "z"].into_iter().enumerate() {
        let Some(item) = s.item(name) else {
            continue;
        };
        let key = s.key(name);
        let terms = sinusoids(&key, item)?;
        if !terms.is_empty() && !dimension.components().contains(&c) {
            return Err(CaseError::new(
                &key,
                format!(
                    "the model has no `{}` displacement (model.dimension = {}): this motion \
                     of the sheave cannot be represented",
                    ["u", "v", "w"][c],
                    dimension.components().len()
                ),
            ));
        }
        out[c] = terms;
    }
    let record = match s.string("file")? {
        Some(file) => Some(super::record::read(
            &s.key("file"),
            file,
            base,
            dimension,
            t_end,
        )?),
        None => None,
    };
    let [x, y, z] = out;
    Ok(Vessel { x, y, z, record })
}

/// An array of `{ amplitude, period, phase }` tables (inline or `[[vessel.x]]`).
fn sinusoids(key: &str, item: &Item) -> Result<Vec<Sinusoid>, CaseError> {
    if let Some(tables) = item.as_array_of_tables() {
        return tables
            .iter()
            .enumerate()
            .map(|(i, t)| {
                sinusoid(
                    &format!("{key}[{i}]"),
                    &|k| t.get(k)?.as_value().cloned(),
                    t.iter().map(|(k, _)| k.to_string()).collect(),
                )
            })
            .collect();
    }
    let Some(array) = item.as_array() else {
        return Err(wrong_type(
            key,
            "an array of { amplitude, period, phase } tables",
            item,
        ));
    };
    array
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let k = format!("{key}[{i}]");
            let Some(t) = v.as_inline_table() else {
                return Err(wrong_value_type(
                    &k,
                    "a table { amplitude, period, phase }",
                    v,
                ));
            };
            sinusoid(
                &k,
                &|name| t.get(name).cloned(),
                t.iter().map(|(k, _)| k.to_string()).collect(),
            )
        })
        .collect()
}

fn sinusoid(
    key: &str,
    get: &dyn Fn(&str) -> Option<Value>,
    names: Vec<String>,
) -> Result<Sinusoid, CaseError> {
    if let Some(bad) = names.iter().find(|n| !KEYS.contains(&n.as_str())) {
        return Err(CaseError::new(
            &format!("{key}.{bad}"),
            "unknown key: a vessel sinusoid has amplitude [m], period [s] and phase [rad]",
        ));
    }
    let field = |name: &str, range: Range, default: Option<f64>| -> Result<f64, CaseError> {
        let k = format!("{key}.{name}");
        match get(name) {
            Some(v) => check(&k, value_number(&k, &v)?, range),
            None => default.ok_or_else(|| CaseError::new(&k, "missing")),
        }
    };
    Ok(Sinusoid {
        amplitude: field("amplitude", AMPLITUDE, None)?,
        period: field("period", PERIOD, None)?,
        phase: field("phase", PHASE, Some(0.0))?,
    })
}
