//! The `[vessel]` section: sinusoids, a recorded motion and the motion in the waves of `[sea]`,
//! all added and faded in over `vessel.ramp` (docs/model.md section 5.4; docs/case-keys.md).

use super::error::CaseError;
use super::ranges::{check, Range};
use super::reader::{entries, Section};
use crate::config::{Dimension, Sinusoid, Vessel};
use std::path::Path;
use toml_edit::Item;

/// A heave beyond a kilometre is no ship's.
const AMPLITUDE: Range = super::record::DISPLACEMENT;
const PERIOD: Range = Range::positive(1e9, "s");
const PHASE: Range = Range::magnitude(1e6, "rad");
const KEYS: [&str; 3] = ["amplitude", "period", "phase"];

/// The ramp's range: up to a day.
const RAMP: Range = Range::non_negative(86_400.0, "s");

/// The `[vessel]` section, with the `[sea]` section `sea`, of a run of `dimension` from 0
/// to `t_end`, with files relative to `base` (the case file's directory).
pub(crate) fn vessel(
    s: &Section,
    sea: &Section,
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
    let waves = super::sea::waves(sea, s, dimension, base)?;
    // Sinusoids are faded in as a sea is: started at full amplitude they set the sheave
    // off with a jump in acceleration (or speed) that a cable at rest cannot follow, a
    // start-up transient (often a slack one) that is no part of the steady motion asked
    // for. `vessel.ramp = 0` keeps the sudden start.
    let longest = out.iter().flatten().map(|s| s.period).fold(0.0, f64::max);
    let default_ramp = waves.as_ref().map_or(0.0, |w| w.1).max(2.0 * longest);
    let ramp = match s.number("ramp")? {
        Some(r) => check(&s.key("ramp"), r, RAMP)?,
        None => default_ramp,
    };
    let [x, y, z] = out;
    Ok(Vessel {
        x,
        y,
        z,
        record,
        waves: waves.map(|w| w.0),
        ramp,
        compensator: super::compensator::compensator(&s.section("compensator")?)?,
    })
}

/// An array of `{ amplitude, period, phase }` tables (inline or `[[vessel.x]]`).
fn sinusoids(key: &str, item: &Item) -> Result<Vec<Sinusoid>, CaseError> {
    entries(key, item, "{ amplitude, period, phase }")?
        .iter()
        .map(|e| {
            let v = e.numbers(
                &KEYS,
                "a vessel sinusoid has amplitude [m], period [s] and phase [rad]",
                &[("amplitude", None), ("period", None), ("phase", Some(0.0))],
            )?;
            Ok(Sinusoid {
                amplitude: check(&format!("{}.amplitude", e.key), v[0], AMPLITUDE)?,
                period: check(&format!("{}.period", e.key), v[1], PERIOD)?,
                phase: check(&format!("{}.phase", e.key), v[2], PHASE)?,
            })
        })
        .collect()
}
