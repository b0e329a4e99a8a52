//! `[sea]` and the vessel keys that turn waves into the sheave's motion: `vessel.rao`,
//! `vessel.sheave`, `vessel.heading` (docs/case-keys.md; docs/model.md section 5.5).

use super::error::CaseError;
use super::ranges::{check, short, Range};
use super::reader::{entries, number, Section};
use crate::config::{Dimension, RandomSea, SeaSource, Sinusoid, WaveMotion};
use crate::model::rao::{Complex64, RaoTable, SheaveGeometry};
use crate::model::spectrum::{SeaSpectrum, Spectrum, WaveComponent};
use std::f64::consts::{FRAC_PI_2, TAU};
use std::path::Path;

const HS: Range = Range::positive(30.0, "m");
const WAVE_HEIGHT: Range = Range::positive(60.0, "m");
const WAVE_PERIOD: Range = Range::size(0.1, 1e3, "s");
const GAMMA: Range = Range::size(1.0, 7.0, "");
const HEADING: Range = Range::magnitude(360.0, "deg");
const PHASE: Range = Range::magnitude(1e6, "deg");
const LEVER: Range = Range::magnitude(1e3, "m");
/// The default number of components (docs/model.md section 5.5: 200 components, jittered).
const DEFAULT_COMPONENTS: i64 = 200;
const MAX_COMPONENTS: i64 = 20_000;
/// The default heading: head seas.
const DEFAULT_HEADING: f64 = 180.0;
const WAVE_KEYS: [&str; 4] = ["height", "period", "heading", "phase"];

/// The sheave's motion in the waves of `sea`, through the vessel of `vessel`, for a model
/// of `dimension`; files are relative to `base`. Also the default ramp (two peak periods
/// of a random sea, two of the longest regular wave).
pub(crate) fn waves(
    sea: &Section,
    vessel: &Section,
    dimension: Dimension,
    base: &Path,
) -> Result<Option<(WaveMotion, f64)>, CaseError> {
    for name in ["rao", "sheave", "heading"] {
        if !sea.present() && vessel.has(name) {
            return Err(CaseError::new(
                &vessel.key(name),
                "describes how the vessel moves in waves, but there is no [sea] section",
            ));
        }
    }
    if !sea.present() {
        return Ok(None);
    }
    let heading = number(sea, "heading", HEADING)?.unwrap_or(DEFAULT_HEADING);
    let mut components: Vec<Wave> = Vec::new();
    let mut lines = Vec::new();
    let random = sea.has("hs");
    let mut ramp: f64 = 0.0;
    let mut source = SeaSource {
        heading,
        ..SeaSource::default()
    };
    if random {
        let (resolved, list, line) = random_sea(sea)?;
        let tp = resolved.tp;
        source.random = Some(resolved);
        ramp = 2.0 * tp;
        lines.push(line);
        components.extend(list.into_iter().map(|component| Wave {
            component,
            heading,
            heading_key: sea.key("heading"),
            period: tp,
            period_key: sea.key("tp"),
        }));
    } else {
        for name in [
            "spectrum",
            "gamma",
            "tp",
            "seed",
            "components",
            "min_period",
            "max_period",
        ] {
            if sea.has(name) {
                return Err(CaseError::new(
                    &sea.key("hs"),
                    format!(
                        "missing: {} describes a random sea, which needs sea.hs [m] and sea.tp [s]",
                        sea.key(name)
                    ),
                ));
            }
        }
    }
    if let Some(item) = sea.item("waves") {
        let key = sea.key("waves");
        for e in entries(&key, item, "{ height, period, heading, phase }")? {
            let v = e.numbers(
                &WAVE_KEYS,
                "a regular wave has height [m], period [s], heading [deg] and phase [deg]",
                &[
                    ("height", None),
                    ("period", None),
                    ("heading", Some(heading)),
                    ("phase", Some(0.0)),
                ],
            )?;
            let k = |n: &str| format!("{}.{n}", e.key);
            let height = check(&k("height"), v[0], WAVE_HEIGHT)?;
            let period = check(&k("period"), v[1], WAVE_PERIOD)?;
            let wave_heading = check(&k("heading"), v[2], HEADING)?;
            let phase = check(&k("phase"), v[3], PHASE)?;
            ramp = ramp.max(2.0 * period);
            source.waves.push([height, period, wave_heading, phase]);
            lines.push(format!(
                "regular wave {} m, {} s, heading {} deg",
                short(height),
                short(period),
                short(wave_heading)
            ));
            components.push(Wave {
                component: WaveComponent {
                    amplitude: 0.5 * height,
                    omega: TAU / period,
                    phase: phase.to_radians(),
                },
                heading: wave_heading,
                heading_key: k("heading"),
                period,
                period_key: k("period"),
            });
        }
    }
    if components.is_empty() {
        return Err(CaseError::new(
            &sea.key("hs"),
            "missing: [sea] needs a random sea (sea.hs, sea.tp) or regular waves (sea.waves)",
        ));
    }
    let rao_key = vessel.key("rao");
    let rao_file = vessel.string("rao")?;
    let rao_file = vessel.required("rao", rao_file).map_err(|e| {
        CaseError::new(
            &e.key,
            "missing: the sea moves the sheave through the vessel's RAOs (a CSV file)",
        )
    })?;
    let rao = super::rao::read(&rao_key, rao_file, base)?;
    let rao_path = base.join(rao_file);
    source.rao = std::fs::canonicalize(&rao_path)
        .unwrap_or(rao_path)
        .display()
        .to_string();
    check_coverage(&rao, &rao_key, &components)?;
    let lever = match vessel.item("sheave") {
        None => [0.0; 3],
        Some(item) => {
            let key = vessel.key("sheave");
            let v = item
                .as_value()
                .ok_or_else(|| super::reader::wrong_type(&key, "a 3-vector [x, y, z]", item))?;
            let r = super::reader::value_vector3(&key, v)?;
            for (i, x) in r.iter().enumerate() {
                check(&format!("{key}[{i}]"), *x, LEVER)?;
            }
            r
        }
    };
    let geometry = SheaveGeometry {
        lever,
        vessel_heading: number(vessel, "heading", HEADING)?.unwrap_or(0.0),
    };
    source.sheave = lever;
    source.vessel_heading = geometry.vessel_heading;
    let mut axes: [Vec<Sinusoid>; 3] = Default::default();
    for wave in &components {
        let c = &wave.component;
        let period = TAU / c.omega;
        let motions = rao.at(period, wave.heading);
        let wave = Complex64::from_polar(c.amplitude, c.phase);
        let m = motions.map(|r| r * wave);
        for (axis, z) in geometry.displacement(&m).iter().enumerate() {
            if z.norm() > 0.0 {
                axes[axis].push(Sinusoid {
                    amplitude: z.norm(),
                    period,
                    phase: z.arg() + FRAC_PI_2,
                });
            }
        }
    }
    refuse_missing_axes(&mut axes, dimension, &rao_key)?;
    let sigma: Vec<String> = axes
        .iter()
        .zip(["x (down)", "y", "z"])
        .map(|(terms, name)| {
            let var: f64 = terms.iter().map(|s| s.amplitude * s.amplitude / 2.0).sum();
            format!("{name} {} m", short(var.sqrt()))
        })
        .collect();
    let description = format!("sea: {}; sheave std {}", lines.join("; "), sigma.join(", "));
    Ok(Some((
        WaveMotion {
            components: axes,
            random,
            description,
            source,
        },
        ramp,
    )))
}

/// One wave component with the heading and the period the RAO must cover, and the keys
/// that set them.
struct Wave {
    component: WaveComponent,
    heading: f64,
    heading_key: String,
    /// `sea.tp` for the random sea's components, the wave's own period otherwise.
    period: f64,
    period_key: String,
}

/// The components of the random sea, with its resolved keys and a line for
/// `drumline check`.
fn random_sea(sea: &Section) -> Result<(RandomSea, Vec<WaveComponent>, String), CaseError> {
    let hs = number(sea, "hs", HS)?.expect("hs is present");
    let tp = number(sea, "tp", WAVE_PERIOD)?;
    let tp = sea.required("tp", tp)?;
    let jonswap = sea.choice(
        "spectrum",
        &[("jonswap", true), ("pierson-moskowitz", false)],
        Some(true),
    )?;
    let shape = if jonswap {
        Spectrum::Jonswap {
            gamma: number(sea, "gamma", GAMMA)?.unwrap_or(3.3),
        }
    } else {
        sea.forbid("gamma", "only used with sea.spectrum = \"jonswap\"")?;
        Spectrum::PiersonMoskowitz
    };
    let seed = match sea.integer("seed")? {
        None => 0,
        Some(s) => u64::try_from(s).map_err(|_| {
            CaseError::new(
                &sea.key("seed"),
                format!("must be a whole number >= 0, got {s}"),
            )
        })?,
    };
    let n = sea.integer("components")?.unwrap_or(DEFAULT_COMPONENTS);
    if !(1..=MAX_COMPONENTS).contains(&n) {
        return Err(CaseError::new(
            &sea.key("components"),
            format!("must be 1 to {MAX_COMPONENTS}, got {n}"),
        ));
    }
    let min_period = number(sea, "min_period", WAVE_PERIOD)?.unwrap_or(tp / 4.0);
    let max_period = number(sea, "max_period", WAVE_PERIOD)?.unwrap_or(2.0 * tp);
    if !(min_period < tp && tp < max_period) {
        return Err(CaseError::new(
            &sea.key("min_period"),
            format!(
                "the periods {} ... {} s must hold sea.tp = {} s inside",
                short(min_period),
                short(max_period),
                short(tp)
            ),
        ));
    }
    let spectrum = SeaSpectrum::new(shape, hs, tp);
    let (lo, hi) = (TAU / max_period, TAU / min_period);
    let list = spectrum.components(lo, hi, n as usize, seed);
    let name = match shape {
        Spectrum::Jonswap { gamma } => format!("JONSWAP gamma {}", short(gamma)),
        Spectrum::PiersonMoskowitz => "Pierson-Moskowitz".to_string(),
    };
    let line = format!(
        "{name}, Hs {} m, Tp {} s, seed {seed}: {n} components over {} ... {} s \
         ({} % of the variance)",
        short(hs),
        short(tp),
        short(min_period),
        short(max_period),
        short((100.0 * spectrum.fraction(lo, hi) * 1e3).round() / 1e3)
    );
    let resolved = RandomSea {
        jonswap_gamma: match shape {
            Spectrum::Jonswap { gamma } => Some(gamma),
            Spectrum::PiersonMoskowitz => None,
        },
        hs,
        tp,
        seed,
        components: n as usize,
        min_period,
        max_period,
    };
    Ok((resolved, list, line))
}

/// The sea's peak period and every regular wave's period lie within the RAO's periods,
/// and their headings within its headings (a table of one heading serves every heading).
fn check_coverage(rao: &RaoTable, rao_key: &str, waves: &[Wave]) -> Result<(), CaseError> {
    let (p0, p1) = (rao.periods[0], rao.periods[rao.periods.len() - 1]);
    let (h0, h1) = (rao.headings[0], rao.headings[rao.headings.len() - 1]);
    for w in waves {
        if !(p0..=p1).contains(&w.period) {
            return Err(CaseError::new(
                &w.period_key,
                format!(
                    "{} s is outside the periods {} ... {} s of {rao_key}",
                    short(w.period),
                    short(p0),
                    short(p1)
                ),
            ));
        }
        if rao.headings.len() > 1 && !(h0..=h1).contains(&w.heading) {
            return Err(CaseError::new(
                &w.heading_key,
                format!(
                    "{} deg is outside the headings {} ... {} deg of {rao_key}",
                    short(w.heading),
                    short(h0),
                    short(h1)
                ),
            ));
        }
    }
    Ok(())
}

/// A model without `w` (or `u`) cannot follow a sheave that moves along `z` (or `x`).
fn refuse_missing_axes(
    axes: &mut [Vec<Sinusoid>; 3],
    dimension: Dimension,
    rao_key: &str,
) -> Result<(), CaseError> {
    let largest = axes
        .iter()
        .flatten()
        .map(|s| s.amplitude)
        .fold(0.0, f64::max);
    for (c, terms) in axes.iter_mut().enumerate() {
        if dimension.components().contains(&c) {
            continue;
        }
        let amplitude = terms.iter().map(|s| s.amplitude).fold(0.0, f64::max);
        // Round-off of the heading's rotation (1e-16 of the largest) is not a motion.
        if amplitude > 1e-12 * largest {
            return Err(CaseError::new(
                rao_key,
                format!(
                    "the waves move the sheave along {} (components up to {} m), which the \
                     model does not have (`{}`, model.dimension = {}): use a 3-D model, or \
                     headings and RAOs that keep the motion in the model's plane",
                    ["x", "y", "z"][c],
                    short(amplitude),
                    ["u", "v", "w"][c],
                    dimension.components().len()
                ),
            ));
        }
        terms.clear();
    }
    Ok(())
}
