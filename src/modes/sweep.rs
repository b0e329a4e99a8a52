//! `drumline modes CASE --sweep-length`: the natural periods against the deployed length over
//! the case's `l(t)`, with the periods of the vessel's motion shaded.

use super::{compute_at, Mode, ModeKind, ModesError};
use crate::config::Case;
use crate::model::motion::AxialMotion;
use crate::plot::{Axes, Band, Figure, Panel, Series};
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// Lengths of a sweep: enough for smooth curves, few enough for a 3000 m cable of 100
/// elements (a dense eigenproblem of 300 unknowns each) to take seconds.
pub(crate) const LENGTHS: usize = 41;
/// Samples of `l(t)` to find its range (the sinusoidal law is not monotone).
const LENGTH_SAMPLES: usize = 4096;

/// The natural periods at each length of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LengthSweep {
    /// The case's title.
    pub title: String,
    /// The deployed lengths \[m\], increasing.
    pub lengths_m: Vec<f64>,
    /// One curve per mode (kind and order) found at every length.
    pub curves: Vec<Curve>,
    /// The shortest and longest period of the vessel's motion \[s\]: its sinusoids, its
    /// regular waves and a random sea's half-power band; `None` for a still vessel.
    pub forcing_periods_s: Option<(f64, f64)>,
}

/// One mode followed over the lengths.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    /// Axial or transverse.
    pub kind: ModeKind,
    /// The mode's order within its kind (1: the fundamental).
    pub order: usize,
    /// The period at each length \[s\].
    pub periods_s: Vec<f64>,
}

impl Curve {
    fn label(&self) -> String {
        let kind = match self.kind {
            ModeKind::Transverse => "transverse",
            ModeKind::Axial => "axial",
        };
        format!("{kind} {}", self.order)
    }
}

/// The range of `l(t)` over `[0, t_end]`.
pub(crate) fn length_range(case: &Case) -> (f64, f64) {
    let motion = AxialMotion::new(case.cable.length, case.motion.clone());
    let t_end = case.solver.t_end;
    (0..=LENGTH_SAMPLES)
        .map(|i| motion.at(t_end * i as f64 / LENGTH_SAMPLES as f64).l)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), l| {
            (lo.min(l), hi.max(l))
        })
}

/// The shortest and longest period among the vessel's sinusoids.
fn forcing_periods(case: &Case) -> Option<(f64, f64)> {
    let v = &case.vessel;
    let mut periods: Vec<f64> =
        v.x.iter()
            .chain(&v.y)
            .chain(&v.z)
            .map(|s| s.period)
            .collect();
    if let Some(w) = &v.waves {
        // Regular waves by their periods; a random sea by its half-power band (where the
        // wave spectrum is at least half its peak: the periods that carry the sea).
        periods.extend(w.source.waves.iter().map(|wave| wave[1]));
        if let Some(r) = &w.source.random {
            periods.extend(half_power_band(r));
        }
    }
    periods.into_iter().fold(None, |r, p| match r {
        None => Some((p, p)),
        Some((lo, hi)) => Some((lo.min(p), hi.max(p))),
    })
}

/// The shortest and longest period \[s\] at which the sea's spectrum is half its peak,
/// searched over its components' range (`sea.min_period` ... `sea.max_period`).
fn half_power_band(r: &crate::config::RandomSea) -> [f64; 2] {
    use crate::model::spectrum::{SeaSpectrum, Spectrum};
    let shape = match r.jonswap_gamma {
        Some(gamma) => Spectrum::Jonswap { gamma },
        None => Spectrum::PiersonMoskowitz,
    };
    let spectrum = SeaSpectrum::new(shape, r.hs, r.tp);
    let peak = spectrum.density(std::f64::consts::TAU / r.tp);
    const SAMPLES: usize = 2000;
    let (mut lo, mut hi) = (r.tp, r.tp);
    for k in 0..=SAMPLES {
        let t = r.min_period + (r.max_period - r.min_period) * k as f64 / SAMPLES as f64;
        if spectrum.density(std::f64::consts::TAU / t) >= 0.5 * peak {
            lo = lo.min(t);
            hi = hi.max(t);
        }
    }
    [lo, hi]
}

/// Sweep the lowest `count` modes over the case's range of `l(t)`; refused when the
/// length does not change (then `--length` asks for one length). Where a curve crosses
/// the band of the vessel's periods, the cable and its body resonate with the waves at that
/// length: a deployment plan avoids that depth or passes it quickly. Each length is an
/// ordinary `compute_at` (the static state of that length, frozen: no transport terms);
/// the curves follow a mode by its kind and order (`transverse 1`, `axial 1`, ...), not by
/// its rank, so that a curve stays one mode where two cross.
pub fn sweep(case: &Case, count: usize) -> Result<LengthSweep, ModesError> {
    let (lo, hi) = length_range(case);
    if hi <= lo {
        return Err(ModesError::Model(format!(
            "--sweep-length: the length stays {lo} m over the run ({}); give the lengths \
             one at a time with --length L",
            crate::case::resolved::motion_text(&case.motion)
        )));
    }
    let lengths: Vec<f64> = (0..LENGTHS)
        .map(|i| lo + (hi - lo) * i as f64 / (LENGTHS - 1) as f64)
        .collect();
    let mut per_length: Vec<Vec<Mode>> = Vec::with_capacity(LENGTHS);
    for &l in &lengths {
        per_length.push(compute_at(case, count, l)?.modes);
    }
    // The modes present at every length, in the order of the first length.
    let mut curves: Vec<Curve> = Vec::new();
    for m in &per_length[0] {
        if curves
            .iter()
            .any(|c| c.kind == m.kind && c.order == m.order)
        {
            continue; // the second transverse direction of a 3-D model: the same periods
        }
        let periods: Option<Vec<f64>> = per_length
            .iter()
            .map(|modes| {
                modes
                    .iter()
                    .find(|n| n.kind == m.kind && n.order == m.order)
                    .map(|n| 1.0 / n.frequency_hz)
            })
            .collect();
        if let Some(periods_s) = periods {
            curves.push(Curve {
                kind: m.kind,
                order: m.order,
                periods_s,
            });
        }
    }
    Ok(LengthSweep {
        title: case.title.clone(),
        lengths_m: lengths,
        curves,
        forcing_periods_s: forcing_periods(case),
    })
}

impl LengthSweep {
    /// The printed table: the periods \[s\] at every fourth length... all of them, compact.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: natural periods [s] against the deployed length",
            self.title
        );
        let _ = write!(s, "\n{:>10}", "l [m]");
        for c in &self.curves {
            let _ = write!(s, " {:>13}", c.label());
        }
        s.push('\n');
        for (i, l) in self.lengths_m.iter().enumerate() {
            let _ = write!(s, "{l:>10.2}");
            for c in &self.curves {
                let _ = write!(s, " {:>13.5}", c.periods_s[i]);
            }
            s.push('\n');
        }
        if let Some((lo, hi)) = self.forcing_periods_s {
            let _ = writeln!(s, "vessel motion periods: {lo:.3} to {hi:.3} s");
            for c in &self.curves {
                // The segments between neighbouring lengths whose periods overlap the
                // band (a curve may cross a narrow band between two samples).
                let l = &self.lengths_m;
                let inside: Vec<f64> = c
                    .periods_s
                    .windows(2)
                    .enumerate()
                    .filter(|(_, p)| p[0].min(p[1]) <= hi && p[0].max(p[1]) >= lo)
                    .flat_map(|(i, _)| [l[i], l[i + 1]])
                    .collect();
                if let (Some(a), Some(b)) = (inside.first(), inside.last()) {
                    let _ = writeln!(
                        s,
                        "resonance: {} has a period in that band at l = {a:.1} to {b:.1} m",
                        c.label()
                    );
                }
            }
        }
        s
    }

    /// The figure: one curve per mode, the forcing band shaded.
    pub fn figure(&self) -> Figure<'_> {
        let mut panel = Panel::new(
            "natural period",
            "s",
            self.curves
                .iter()
                .enumerate()
                .map(|(i, c)| Series::new(c.label(), &self.lengths_m[..], c.periods_s.clone(), i))
                .collect(),
        );
        if let (Some((lo, hi)), Some(first), Some(last)) = (
            self.forcing_periods_s,
            self.lengths_m.first(),
            self.lengths_m.last(),
        ) {
            panel.bands.push(Band {
                label: format!("vessel motion {lo}-{hi} s"),
                t: vec![*first, *last],
                lo: vec![lo, lo],
                hi: vec![hi, hi],
                color: 7,
            });
        }
        Figure {
            title: self.title.clone(),
            subtitle: "natural periods of the cable and body frozen at each length (static state)"
                .to_string(),
            panels: vec![panel],
        }
    }

    /// The axes of [`Self::figure`]: deployed length across.
    pub(crate) fn axes() -> Axes<'static> {
        Axes {
            x_quantity: "deployed length l",
            x_unit: "m",
            y_down: false,
            time_series: false,
            panel_height: 420.0,
            x_scale: crate::plot::Scale::Linear,
            y_scale: crate::plot::Scale::Linear,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{EndCondition, Motion};

    /// A Pierson-Moskowitz sea's half-power periods solve `x^5 exp(5/4 (1 - x^4)) = 1/2`
    /// with `x = T / Tp` (the spectrum `w^-5 exp(-5/4 (wp/w)^4)` against its peak), found
    /// here by bisection; the band is sampled every `(2 Tp - Tp/4) / 2000`.
    #[test]
    fn a_random_sea_is_shaded_over_its_half_power_band() {
        let ratio = |x: f64| x.powi(5) * (1.25 * (1.0 - x.powi(4))).exp() - 0.5;
        let root = |mut a: f64, mut b: f64| {
            for _ in 0..100 {
                let m = 0.5 * (a + b);
                if (ratio(a) > 0.0) == (ratio(m) > 0.0) {
                    a = m;
                } else {
                    b = m;
                }
            }
            0.5 * (a + b)
        };
        let tp = 10.0;
        let sea = crate::config::RandomSea {
            jonswap_gamma: None,
            hs: 2.0,
            tp,
            seed: 0,
            components: 200,
            min_period: tp / 4.0,
            max_period: 2.0 * tp,
        };
        let [lo, hi] = half_power_band(&sea);
        let step = (2.0 * tp - tp / 4.0) / 2000.0;
        let (x_lo, x_hi) = (root(0.5, 1.0), root(1.0, 2.0));
        assert!((lo - x_lo * tp).abs() <= step, "{lo} vs {}", x_lo * tp);
        assert!((hi - x_hi * tp).abs() <= step, "{hi} vs {}", x_hi * tp);
    }

    /// A pendulum on a light cable deployed 10 -> 100 m: the first transverse period
    /// follows 2 pi sqrt(L (m + rho L / 3) / Hbar) at every length (Rayleigh), the curve
    /// grows with the length and the forcing band is the vessel's periods.
    #[test]
    fn the_pendulum_period_grows_with_the_length_as_rayleigh_says() {
        let mut case = crate::config::fixtures::string_case();
        case.end.condition = EndCondition::Free;
        case.end.mass = 100.0;
        case.tension = crate::config::Tension::Gravity;
        case.cable.length = 10.0;
        case.cable.axial_stiffness = 1e7;
        case.model.dimension = crate::config::Dimension::Two;
        case.model.elements = 8;
        case.motion = Motion::ConstantSpeed { v0: 1.0 };
        case.solver.t_end = 90.0;
        case.vessel.x = vec![crate::config::Sinusoid {
            amplitude: 1.0,
            period: 8.0,
            phase: 0.0,
        }];
        let s = sweep(&case, 2).unwrap();
        assert_eq!(s.lengths_m.len(), LENGTHS);
        assert_eq!((s.lengths_m[0], s.lengths_m[LENGTHS - 1]), (10.0, 100.0));
        assert_eq!(s.forcing_periods_s, Some((8.0, 8.0)));
        let first = s
            .curves
            .iter()
            .find(|c| c.kind == ModeKind::Transverse && c.order == 1)
            .unwrap();
        let (m, rho, g) = (100.0, 1.0, case.gravity);
        for (l, p) in s.lengths_m.iter().zip(&first.periods_s) {
            let hbar = g * (m + rho * l / 2.0);
            let rayleigh = 2.0 * std::f64::consts::PI * (l * (m + rho * l / 3.0) / hbar).sqrt();
            // Rayleigh's quotient with the straight-line shape bounds the period from
            // below and is within 1 % of the exact flexible pendulum for a cable as light
            // as this one (rho l / m <= 1: Irvine, "Cable Structures", the hanging chain
            // with an end mass); the 8-element model adds < 0.1 %.
            assert!(
                (p / rayleigh - 1.0).abs() < 0.01,
                "l = {l}: {p} vs {rayleigh}"
            );
        }
        assert!(first.periods_s.windows(2).all(|w| w[1] > w[0]));
        // The table names the resonance: the period passes 8 s at about
        // l = g (8 / 2 pi)^2 ~ 16 m.
        assert!(
            s.table().contains("resonance: transverse 1"),
            "{}",
            s.table()
        );
        let svg = crate::plot::render_on(&s.figure(), &LengthSweep::axes());
        assert!(
            svg.contains("<polygon") && svg.contains("vessel motion 8-8 s"),
            "{svg}"
        );
    }
}
