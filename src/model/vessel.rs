//! The prescribed motion of the sheave (docs/model.md section 5.4): its displacement
//! `D(t)` from the mean position and the two derivatives the equations need.
//!
//! The `xi` frame translates with `D(t)`, so every particle's absolute velocity gains `D'`
//! and its acceleration `D''`: a base excitation (the inertial load `rho l Int N D''` on
//! every node and `m D''` on the end mass), and the fluid sees the relative velocity
//! `U_c - V - D'`. `D` depends on `t` only: no Jacobian block of its own.
//!
//! `D` is a sum of sinusoids per component plus, optionally, a recorded motion
//! interpolated by a natural cubic spline ([`NaturalSpline`]).

use super::spline::NaturalSpline;
use crate::config::{Sinusoid, Vessel};
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// `D`, `D'`, `D''` at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VesselState {
    pub d: Vector3<f64>,
    pub dd: Vector3<f64>,
    pub ddd: Vector3<f64>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct VesselMotion {
    components: [Vec<Sinusoid>; 3],
    /// The recorded motion per component (`None`: not recorded).
    recorded: [Option<NaturalSpline>; 3],
}

impl VesselMotion {
    pub fn new(vessel: &Vessel) -> Self {
        let recorded = std::array::from_fn(|c| {
            let r = vessel.record.as_ref()?;
            (!r.d[c].is_empty()).then(|| NaturalSpline::new(&r.t, &r.d[c]))
        });
        Self {
            components: [vessel.x.clone(), vessel.y.clone(), vessel.z.clone()],
            recorded,
        }
    }

    /// Does the sheave move at all (otherwise every term is an exact zero)?
    pub fn moves(&self) -> bool {
        self.components.iter().any(|c| !c.is_empty()) || self.recorded.iter().any(Option::is_some)
    }

    /// Per component, bounds of `|D|` and `|D''|` over all time: `sum |A|` and
    /// `sum |A| w^2` of the sinusoids plus the record's largest sample and curvature.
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
        }
        (d, ddd)
    }

    /// `D(t) = sum A sin(w t + phase)`, `w = 2 pi / T`, and its derivatives.
    pub fn at(&self, t: f64) -> VesselState {
        let mut s = VesselState::default();
        for (c, terms) in self.components.iter().enumerate() {
            for term in terms {
                let w = TAU / term.period;
                let (sin, cos) = (w * t + term.phase).sin_cos();
                s.d[c] += term.amplitude * sin;
                s.dd[c] += term.amplitude * w * cos;
                s.ddd[c] -= term.amplitude * w * w * sin;
            }
        }
        for (c, spline) in self.recorded.iter().enumerate() {
            if let Some(spline) = spline {
                let (d, dd, ddd) = spline.at(t);
                s.d[c] += d;
                s.dd[c] += dd;
                s.ddd[c] += ddd;
            }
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
