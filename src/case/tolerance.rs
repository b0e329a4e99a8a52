//! Absolute tolerances from the case's own scales (README "Tolerances", docs/model.md).
//!
//! An error test `|e_i| <= rtol |y_i| + atol_i` with one `atol` for every unknown cannot
//! fit a 0.5 m laboratory string (5 mm amplitudes) and a 1000 m ocean cable (tens of
//! metres of offset) at once: `atol = 1e-10 m` is needlessly tight on the second by six
//! orders of magnitude. Here each displacement component `c` (u axial, v, w transverse)
//! gets a characteristic size `s_c` from the case, its rates a characteristic speed
//! `s_c (omega_slow + |l'|max / l_min)`, and
//!
//! `atol_q[c] = rtol * s_c`, `atol_p[c] = rtol * s_c (omega_slow + |l'|max / l_min)`,
//!
//! so that every unknown is controlled to the relative accuracy `rtol` of its own scale,
//! whatever the case's size. The scales:
//!
//! - transverse `s_v`, `s_w`: the largest of the initial amplitude of that component and
//!   the static deflection the current's component would cause (uniform normal drag
//!   `f = 0.5 rho_f C_N d U^2` per length on a string under the static tension: midspan
//!   `f L^2 / (8 Hbar)` with the lower end held, end offset
//!   `Int_0^L f s / (H_end + w s) ds` with a free end);
//!   and, with a moving sheave, the excursion `max |D_c|` of the sheave in that direction
//!   (the cable lags behind the sheave by up to its whole excursion, relative to the frame
//!   that moves with it);
//! - axial `s_u`: the largest of the initial axial amplitude, the static stretch
//!   `Hbar L / EA`, the geometric shortening `s_t^2 / L` of the largest transverse scale
//!   and, with a heaving sheave, the stretch it causes: `max |D_x|` with the lower end
//!   held, the dynamic stretch `(m + rho L) max |D_x''| L / EA` with it free;
//! - every scale is at least `1e-3` of the largest (an error below a thousandth of the
//!   largest motion is irrelevant), and at least `1e-9 L` when nothing moves;
//! - `omega_slow` is the slowest transverse natural frequency over the run (at the longest
//!   length): the taut string `(pi / L) sqrt(Hbar / rho)` with the lower end held, the
//!   pendulum `sqrt(Hbar / (L (m + rho L / 3)))` (Rayleigh, cable mass included) with a
//!   free end; `|l'|max / l_min` is the transport rate of the variable domain.
//!
//! `L` is the longest length over the run and `Hbar` the mean static tension there.

use super::ranges::short;
use crate::config::{
    AbsTolerance, Case, Coefficients, Current, EndCondition, Motion, Shape, Tension,
};
use crate::model::fluid::webster;
use crate::model::motion::AxialMotion;
use crate::model::prestress::submerged_masses;
use crate::model::vessel::VesselMotion;

/// Ratio of the smallest to the largest component scale.
const SCALE_FLOOR_RATIO: f64 = 1e-3;
/// Scale of a case in which nothing moves, relative to its length.
const STILL_SCALE_RATIO: f64 = 1e-9;
/// Samples of the length history when it is not monotone.
const LENGTH_SAMPLES: usize = 4096;

/// The scales of one case (the tolerances are `rtol` times these).
#[derive(Debug, Clone, PartialEq)]
pub struct DerivedTolerances {
    /// `s_c` [m] for u, v, w.
    pub scale_q: [f64; 3],
    /// `s_c (omega_slow + |l'|max / l_min)` [m/s] for u, v, w.
    pub scale_p: [f64; 3],
    /// How each scale was found, one line each (for `drumline check`).
    pub reasons: Vec<String>,
}

/// The length range and the largest pay-out speed over `[0, t_end]`.
pub(super) struct LengthRange {
    pub(super) min: f64,
    pub(super) max: f64,
    pub(super) max_speed: f64,
}

pub(super) fn length_range(l0: f64, motion: &Motion, t_end: f64) -> LengthRange {
    let axial = AxialMotion::new(l0, motion.clone());
    let samples = match motion {
        Motion::Fixed | Motion::ConstantSpeed { .. } => 1,
        Motion::Sinusoidal { .. } | Motion::Profile { .. } | Motion::Table(_) => LENGTH_SAMPLES,
    };
    let mut r = LengthRange {
        min: f64::INFINITY,
        max: 0.0,
        max_speed: 0.0,
    };
    for k in 0..=samples {
        let s = axial.at(t_end * k as f64 / samples as f64);
        r.min = r.min.min(s.l);
        r.max = r.max.max(s.l);
        r.max_speed = r.max_speed.max(s.dl.abs());
    }
    match *motion {
        Motion::Sinusoidal { v0, v1, .. } => r.max_speed = r.max_speed.max(v0.abs() + v1.abs()),
        Motion::Profile { v0, .. } => r.max_speed = r.max_speed.max(v0.abs()),
        _ => {}
    }
    r
}

/// Static tension at the lower end and its gradient `dH/ds` in the distance `s` above it
/// (the submerged weights in water with `fluid.buoyancy`).
pub(super) fn end_tension(case: &Case) -> (f64, f64) {
    match case.tension {
        Tension::Gravity => {
            // In water with buoyancy, the submerged weights (as the model's prestress).
            let (end, per_length) = submerged_masses(case);
            (case.gravity * end, case.gravity * per_length)
        }
        Tension::Constant { value } => (value, 0.0),
    }
}

/// `Int_0^L f s / (h + w s) ds`: the end offset of a free-ended string under a uniform
/// normal load `f` per length, with the tension `h + w s` at distance `s` above the end.
fn free_end_offset(f: f64, length: f64, h: f64, w: f64) -> f64 {
    if w <= 0.0 {
        return if h > 0.0 {
            f * length * length / (2.0 * h)
        } else {
            f64::INFINITY
        };
    }
    if h <= 0.0 {
        return f * length / w;
    }
    let x = w * length / h;
    // (f h / w^2) (x - ln(1 + x)), with the series where the difference cancels.
    let g = if x < 1e-4 {
        x * x / 2.0 - x * x * x / 3.0
    } else {
        x - x.ln_1p()
    };
    f * h / (w * w) * g
}

/// The largest magnitude of each current component over the profile, and of the
/// horizontal (normal to the hanging cable) speed.
pub(super) fn current_extremes(current: &Current) -> ([f64; 3], f64) {
    let velocities = match current {
        Current::Uniform(u) => std::slice::from_ref(u),
        Current::Profile { velocities, .. } => velocities.as_slice(),
    };
    let mut comp = [0.0f64; 3];
    let mut normal = 0.0f64;
    for u in velocities {
        for c in 0..3 {
            comp[c] = comp[c].max(u[c].abs());
        }
        normal = normal.max(u[1].hypot(u[2]));
    }
    (comp, normal)
}

/// Amplitude of an initial transverse shape.
pub(super) fn amplitude(shape: &Shape) -> f64 {
    match *shape {
        Shape::Sine { amplitude } | Shape::Linear { amplitude } => amplitude.abs(),
        Shape::TensionConsistent { .. } | Shape::Zero | Shape::Static => 0.0,
    }
}

/// Amplitude of the initial axial shape.
fn axial_amplitude(shape: &Shape, l0: f64) -> f64 {
    match *shape {
        Shape::TensionConsistent { b } => std::f64::consts::PI * b * b / (8.0 * l0),
        ref s => amplitude(s),
    }
}

/// Derive the tolerance scales of `case`.
pub fn derive(case: &Case) -> DerivedTolerances {
    let lengths = length_range(case.cable.length, &case.motion, case.solver.t_end);
    let l = lengths.max;
    let rho = case.cable.mass_per_length;
    let (h_end, w) = end_tension(case);
    let hbar = h_end + 0.5 * w * l;
    let held = case.end.condition != EndCondition::Free;
    let mut reasons = vec![format!(
        "length {} to {} m over the run, |l'| <= {} m/s; mean static tension at {} m: {} N",
        short(lengths.min),
        short(lengths.max),
        short(lengths.max_speed),
        short(l),
        short(hbar)
    )];

    let mut scale = [0.0f64; 3];
    let initial = [case.initial.u, case.initial.v, case.initial.w];
    for c in 1..3 {
        scale[c] = amplitude(&initial[c]);
    }
    if let (Some(fluid), Some(d)) = (&case.fluid, case.cable.diameter) {
        let (comp, normal) = current_extremes(&fluid.current);
        if normal > 0.0 {
            let cn = match fluid.coefficients {
                Coefficients::Constant { normal, .. } => normal,
                Coefficients::Webster => {
                    webster::normal(fluid.density * d * normal / fluid.viscosity).value
                }
            };
            let f = 0.5 * fluid.density * cn * d * normal * normal;
            let offset = if held {
                f * l * l / (8.0 * hbar)
            } else {
                free_end_offset(f, l, h_end, w)
            }
            .min(l);
            for c in 1..3 {
                let delta = offset * comp[c] / normal;
                if delta > scale[c] {
                    scale[c] = delta;
                }
            }
            reasons.push(format!(
                "current {} m/s across the cable: drag {} N/m (C_N = {}), static {} {} m",
                short(normal),
                short(f),
                short(cn),
                if held {
                    "midspan deflection"
                } else {
                    "end offset"
                },
                short(offset)
            ));
        }
    }
    let (excursion, acceleration) = VesselMotion::new(&case.vessel).extremes();
    for c in 1..3 {
        scale[c] = scale[c].max(excursion[c]);
    }
    let transverse = scale[1].max(scale[2]);
    let stretch = hbar * l / case.cable.axial_stiffness;
    let geometric = transverse * transverse / l;
    let heave = if held {
        excursion[0]
    } else {
        (case.end.mass + rho * l) * acceleration[0] * l / case.cable.axial_stiffness
    };
    scale[0] = axial_amplitude(&initial[0], case.cable.length)
        .max(stretch)
        .max(geometric)
        .max(heave);
    if case.vessel.moves() {
        reasons.push(format!(
            "vessel: sheave excursion x {}, y {}, z {} m, heave acceleration {} m/s^2: \
             stretch by the heave {} m; {}",
            short(excursion[0]),
            short(excursion[1]),
            short(excursion[2]),
            short(acceleration[0]),
            short(heave),
            if held {
                "the excursion, lower end held"
            } else {
                "(m + rho L) a L / EA, free end"
            }
        ));
    }
    reasons.push(format!(
        "axial: static stretch Hbar L / EA = {} m, geometric shortening s_t^2 / L = {} m",
        short(stretch),
        short(geometric)
    ));
    let largest = scale.iter().copied().fold(0.0, f64::max);
    let floor = (SCALE_FLOOR_RATIO * largest).max(STILL_SCALE_RATIO * l);
    for s in &mut scale {
        *s = s.max(floor);
    }

    let omega = if held {
        std::f64::consts::PI / l * (hbar / rho).sqrt()
    } else {
        (hbar / (l * (case.end.mass + rho * l / 3.0))).sqrt()
    };
    // A validated case keeps its length positive; the guard keeps the rate finite anyway.
    let rate = omega + lengths.max_speed / lengths.min.max(f64::MIN_POSITIVE);
    reasons.push(format!(
        "rates: slowest transverse frequency {} rad/s ({}) + transport |l'| / l_min = {} 1/s",
        short(omega),
        if held { "taut string" } else { "pendulum" },
        short(lengths.max_speed / lengths.min)
    ));
    DerivedTolerances {
        scale_q: scale,
        scale_p: scale.map(|s| s * rate),
        reasons,
    }
}

/// What `drumline check` prints: the tolerances in force and, where derived, why.
pub fn describe(case: &Case) -> String {
    let opts = &case.solver;
    let d = derive(case);
    let mut out = format!("tolerances: solver.rtol = {}\n", short(opts.rtol));
    for (name, unit, atol) in [("atol_q", "m", opts.atol_q), ("atol_p", "m/s", opts.atol_p)] {
        let line = match atol {
            AbsTolerance::Value(v) => format!("  solver.{name} = {} {unit} (set by the case)\n", short(v)),
            AbsTolerance::Scaled(s) => format!(
                "  solver.{name} = rtol x scale: u {}, v {}, w {} {unit} (scales {}, {}, {} {unit})\n",
                short(opts.rtol * s[0]),
                short(opts.rtol * s[1]),
                short(opts.rtol * s[2]),
                short(s[0]),
                short(s[1]),
                short(s[2])
            ),
        };
        out.push_str(&line);
    }
    if matches!(opts.atol_q, AbsTolerance::Scaled(_))
        || matches!(opts.atol_p, AbsTolerance::Scaled(_))
    {
        out.push_str("  scales derived from the case (README \"Tolerances\"):\n");
        for r in &d.reasons {
            out.push_str(&format!("    {r}\n"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_end_offset_limits() {
        // Constant tension: f L^2 / (2 H).
        assert!((free_end_offset(2.0, 10.0, 50.0, 0.0) - 2.0).abs() < 1e-15);
        // Weightless end: f L / w.
        assert!((free_end_offset(2.0, 10.0, 0.0, 4.0) - 5.0).abs() < 1e-15);
        // Small gradient: tends to the constant-tension value.
        let a = free_end_offset(2.0, 10.0, 50.0, 1e-9);
        assert!((a - 2.0).abs() < 1e-9);
        // Against a midpoint-rule quadrature of the integral.
        let (f, len, h, w) = (0.9, 1000.0, 4900.0, 10.8);
        let n = 200_000;
        let ds = len / n as f64;
        let q: f64 = (0..n)
            .map(|k| {
                let s = (k as f64 + 0.5) * ds;
                f * s / (h + w * s) * ds
            })
            .sum();
        assert!((free_end_offset(f, len, h, w) - q).abs() < 1e-8 * q);
    }
}
