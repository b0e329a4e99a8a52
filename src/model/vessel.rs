//! The prescribed motion of the sheave, `D(t)` and the two derivatives the equations need:
//! sinusoids, a record and the sea, faded in by the ramp (docs/model.md sections 5.4-5.5).

use super::ramp::ramp;
use super::sampled::SampledSinusoids;
use super::spline::NaturalSpline;
use crate::config::{Sinusoid, Vessel};
use std::sync::Arc;

/// Wave components beyond which the sum is sampled (below it the exact sum is cheaper
/// than the interpolation: a few `sin_cos` against ~60 flops per axis).
const SAMPLE_ABOVE: usize = 16;
/// The sampled span beyond `t_end` (a solver may step a little past it).
const HORIZON_MARGIN: f64 = 1.05;
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// `D`, `D'`, `D''` at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VesselState {
    /// `D` \[m\].
    pub d: Vector3<f64>,
    /// `D'` [m/s].
    pub dd: Vector3<f64>,
    /// `D''` [m/s^2].
    pub ddd: Vector3<f64>,
}

/// The sheave's prescribed motion of one run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VesselMotion {
    components: [Vec<Sinusoid>; 3],
    /// The recorded motion per component (`None`: not recorded).
    recorded: [Option<NaturalSpline>; 3],
    /// The motion in the waves, per axis.
    waves: [Vec<Sinusoid>; 3],
    /// A random sea (sized by its statistics) rather than regular waves.
    random: bool,
    /// The waves sampled over the run (shared: a model's clones need not copy it).
    sampled: Option<Arc<SampledSinusoids>>,
    /// `vessel.ramp` \[s\].
    ramp: f64,
}

/// Add `sum A sin(w t + phase)` and its derivatives to `s[c]`.
fn add_sinusoids(s: &mut VesselState, c: usize, terms: &[Sinusoid], t: f64) {
    for term in terms {
        let w = TAU / term.period;
        let (sin, cos) = (w * t + term.phase).sin_cos();
        s.d[c] += term.amplitude * sin;
        s.dd[c] += term.amplitude * w * cos;
        s.ddd[c] -= term.amplitude * w * w * sin;
    }
}

impl VesselMotion {
    /// The motion `vessel` prescribes, evaluated exactly.
    pub fn new(vessel: &Vessel) -> Self {
        let recorded = std::array::from_fn(|c| {
            let r = vessel.record.as_ref()?;
            (!r.d[c].is_empty()).then(|| NaturalSpline::new(&r.t, &r.d[c]))
        });
        let (waves, random) = match &vessel.waves {
            Some(w) => (w.components.clone(), w.random),
            None => Default::default(),
        };
        Self {
            components: [vessel.x.clone(), vessel.y.clone(), vessel.z.clone()],
            recorded,
            waves,
            random,
            sampled: None,
            ramp: vessel.ramp,
        }
    }

    /// The same motion with many wave components sampled over a run to `t_end` (see
    /// `SampledSinusoids`): the right-hand side's cost no longer grows with them.
    pub fn sampled(mut self, t_end: f64) -> Self {
        if self.waves.iter().map(Vec::len).sum::<usize>() > SAMPLE_ABOVE {
            let table = SampledSinusoids::new(&self.waves, HORIZON_MARGIN * t_end);
            self.sampled = Some(Arc::new(table));
        }
        self
    }

    /// The shortest time scale of the motion \[s\]: the shortest sinusoid's or wave's
    /// period, or four record intervals (infinite for a still sheave).
    pub(crate) fn shortest_period(&self) -> f64 {
        let periods = self.components.iter().chain(&self.waves).flatten();
        let mut t = periods.map(|s| s.period).fold(f64::INFINITY, f64::min);
        for spline in self.recorded.iter().flatten() {
            t = t.min(4.0 * spline.shortest_interval());
        }
        t
    }

    /// Does the sheave move at all (otherwise every term is an exact zero)?
    pub(crate) fn moves(&self) -> bool {
        self.components.iter().any(|c| !c.is_empty())
            || self.recorded.iter().any(Option::is_some)
            || self.waves.iter().any(|c| !c.is_empty())
    }

    /// Per component, measures of `|D|` and `|D''|`: bounds over all time, `sum |A|` and
    /// `sum |A| w^2`, of the sinusoids and of regular waves, plus the record's largest
    /// sample and curvature; for a random sea twice its standard deviation
    /// (`2 sqrt(sum A^2 / 2)`, the significant amplitude), since the sum of hundreds of
    /// amplitudes is never reached.
    pub fn extremes(&self) -> ([f64; 3], [f64; 3]) {
        let (mut d, mut ddd) = ([0.0; 3], [0.0; 3]);
        for c in 0..3 {
            for term in &self.components[c] {
                let w = TAU / term.period;
                d[c] += term.amplitude.abs();
                ddd[c] += term.amplitude.abs() * w * w;
            }
            if let Some(spline) = &self.recorded[c] {
                let (y, m) = spline.extremes();
                d[c] += y;
                ddd[c] += m;
            }
            let (wave_d, wave_a) = self.wave_size(c);
            d[c] += wave_d;
            ddd[c] += wave_a;
        }
        (d, ddd)
    }

    /// A bound on `|D_x|` over all time: every sinusoid's amplitude summed (the waves'
    /// too, random or not: the sum of their amplitudes is a bound, though never reached),
    /// and a record's [`NaturalSpline::bound`]; the ramp only scales them down.
    pub(crate) fn heave_bound(&self) -> f64 {
        let amplitudes: f64 = self.components[0]
            .iter()
            .chain(&self.waves[0])
            .map(|s| s.amplitude.abs())
            .sum();
        amplitudes + self.recorded[0].as_ref().map_or(0.0, NaturalSpline::bound)
    }

    /// The size of the waves' motion along `c`: `|D|` and `|D''|` as [`Self::extremes`].
    fn wave_size(&self, c: usize) -> (f64, f64) {
        let terms = &self.waves[c];
        let accel = |s: &Sinusoid| s.amplitude.abs() * (TAU / s.period).powi(2);
        if self.random {
            let sigma = |f: &dyn Fn(&Sinusoid) -> f64| {
                (terms.iter().map(|s| f(s).powi(2)).sum::<f64>() / 2.0).sqrt()
            };
            (2.0 * sigma(&|s| s.amplitude), 2.0 * sigma(&accel))
        } else {
            (
                terms.iter().map(|s| s.amplitude.abs()).sum(),
                terms.iter().map(accel).sum(),
            )
        }
    }

    /// `D(t) = r(t) (sum A sin(w t + phase) + record + waves)`, `w = 2 pi / T`, and its
    /// derivatives.
    pub fn at(&self, t: f64) -> VesselState {
        let mut s = VesselState::default();
        for (c, terms) in self.components.iter().enumerate() {
            add_sinusoids(&mut s, c, terms, t);
        }
        for (c, spline) in self.recorded.iter().enumerate() {
            if let Some(spline) = spline {
                let (d, dd, ddd) = spline.at(t);
                s.d[c] += d;
                s.dd[c] += dd;
                s.ddd[c] += ddd;
            }
        }
        match self.sampled.as_ref().and_then(|table| table.at(t)) {
            Some(w) => {
                for (c, [d, dd, ddd]) in w.into_iter().enumerate() {
                    s.d[c] += d;
                    s.dd[c] += dd;
                    s.ddd[c] += ddd;
                }
            }
            None => {
                for (c, terms) in self.waves.iter().enumerate() {
                    add_sinusoids(&mut s, c, terms, t);
                }
            }
        }
        if self.ramp > 0.0 {
            let (r, dr, ddr) = ramp(t, self.ramp);
            s = VesselState {
                d: r * s.d,
                dd: dr * s.d + r * s.dd,
                ddd: ddr * s.d + 2.0 * dr * s.dd + r * s.ddd,
            };
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The derivatives are those of `D`, by central differences (error `O(dt^2)`).
    #[test]
    fn derivatives_match_differences() {
        let v = Vessel {
            x: vec![
                Sinusoid {
                    amplitude: 2.0,
                    period: 8.0,
                    phase: 0.3,
                },
                Sinusoid {
                    amplitude: 0.5,
                    period: 11.0,
                    phase: 0.0,
                },
            ],
            y: vec![],
            z: vec![Sinusoid {
                amplitude: 1.0,
                period: 5.0,
                phase: -1.0,
            }],
            record: None,
            ..Default::default()
        };
        let m = VesselMotion::new(&v);
        let (t, dt) = (3.7, 1e-4);
        let (a, b, c) = (m.at(t - dt), m.at(t), m.at(t + dt));
        // |D'''| dt^2 / 6 with |D'''| <= sum A w^3 < 1: below 1e-8.
        assert!(((c.d - a.d) / (2.0 * dt) - b.dd).norm() < 1e-8);
        assert!(((c.dd - a.dd) / (2.0 * dt) - b.ddd).norm() < 1e-8);
        assert_eq!(b.d.y, 0.0);
    }
}
