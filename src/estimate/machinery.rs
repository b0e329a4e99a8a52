//! The time scales the winch and the heave compensator add to the cost estimate
//! (docs/sea-and-winch.md, "What the estimate knows of the machinery").

use super::frequency::axial_mass;
use super::tolerance::end_tension;
use crate::config::{Case, Motion, StageEnd, WinchControl};
use crate::model::compensator::{GasSpring, FRICTION_SPEED};
use crate::short_number::{round3, short};

/// The steps an implicit method spends after a located stage change: it restarts at
/// order 1 from a small step and doubles it back to its stride, `log2(1e6) ~ 20` steps
/// for a first step 1e-6 of the stride (a bound: IDA's first step is `~ rtol` of the
/// stride's scale).
pub(crate) const RESTART_STEPS: f64 = 20.0;

/// The first axial frequency [rad/s] at length `l` with the winch `w`'s drum free
/// (docs/sea-and-winch.md, "What the estimate knows of the machinery"):
/// `sqrt(k (1 / M + (1 + kp) / mu))`, or the integral's root
/// `(ki k / mu)^(1/3)` where larger.
pub(crate) fn free_drum_axial(case: &Case, w: &WinchControl, l: f64) -> f64 {
    let k = case.cable.axial_stiffness / l;
    let mu = w.rope_inertia();
    let [kp, ki] = w.gains;
    let proportional = (k * (1.0 / axial_mass(case, l) + (1.0 + kp) / mu)).sqrt();
    proportional.max((ki * k / mu).cbrt())
}

/// The heave's dynamic tension at the drum [N]: the hanging mass `M + rho l` times the
/// heave's largest acceleration (the estimate's `heave` load on a free end).
fn dynamic_tension(case: &Case, l: f64, heave_acceleration: f64) -> f64 {
    (case.end.mass + case.end.body.added_mass + case.cable.mass_per_length * l) * heave_acceleration
}

/// Does the winch `w` leave its drum free (not braked: no deadband, or one below the
/// heave's dynamic tension, which slips it)?
fn drum_free(case: &Case, w: &WinchControl, l: f64, heave_acceleration: f64) -> bool {
    w.deadband <= dynamic_tension(case, l, heave_acceleration)
}

/// The first axial mode over the run of a case with a winch (a tension law or a
/// program), as the estimate needs it: the frequency [rad/s] averaged over the run's
/// time (a program's stages weighted by their known spans) and what sets it. `fixed` is
/// the fixed drum's first axial frequency, `l` the shortest length over the run (the
/// fastest), `heave` the heave's largest acceleration. `None` without a winch.
pub(crate) fn winch_axial(case: &Case, fixed: f64, l: f64, heave: f64) -> Option<(f64, String)> {
    let stage_axial = |law: &Motion| match law {
        Motion::Tension(w) if drum_free(case, w, l, heave) => free_drum_axial(case, w, l),
        _ => fixed,
    };
    if case.stages.is_empty() {
        let Motion::Tension(w) = &case.motion else {
            return None;
        };
        let omega = stage_axial(&case.motion);
        let how = if omega > fixed {
            format!(
                "the first axial mode with the drum free, sqrt(EA / l (1 / M + (1 + kp) / \
                 (J / r^2))), {} rad/s against the fixed drum's {}",
                short(round3(omega)),
                short(round3(fixed))
            )
        } else {
            format!(
                "the first axial mode on the braked drum (deadband {} N)",
                short(w.deadband)
            )
        };
        return Some((omega, how));
    }
    let t_end = case.solver.t_end;
    let ends = super::program::known_ends(case);
    let (mut t, mut weighted) = (0.0_f64, 0.0_f64);
    for (i, (s, end)) in case.stages.iter().zip(&ends).enumerate() {
        match end {
            Some(e) if t < t_end => {
                let e = e.min(t_end);
                weighted += (e - t) * stage_axial(&s.law);
                t = e;
            }
            Some(_) => {}
            None => {
                // From here on the stages' spans depend on the run: the fastest of those
                // left runs the rest.
                let rest = case.stages[i..]
                    .iter()
                    .map(|s| stage_axial(&s.law))
                    .fold(0.0, f64::max);
                weighted += (t_end - t).max(0.0) * rest;
                t = t_end;
                break;
            }
        }
    }
    if t < t_end {
        // After a last stage that ends, the drum holds.
        weighted += (t_end - t) * fixed;
    }
    let omega = weighted / t_end;
    Some((
        omega,
        format!(
            "the first axial mode over the program, {} rad/s on its time average: {} with \
             the drum free in a tension stage, {} held or driven",
            short(round3(omega)),
            short(round3(
                case.stages
                    .iter()
                    .map(|s| stage_axial(&s.law))
                    .fold(fixed, f64::max)
            )),
            short(round3(fixed))
        ),
    ))
}

/// Does a tension-controlled winch start away from its set point, ringing the drum and
/// the cable's axial modes (the static drum tension at `cable.length` beyond the
/// deadband of the set point at `t = 0`), or does a program's stage change ring them?
pub(crate) fn winch_rings(case: &Case) -> bool {
    if !case.stages.is_empty() {
        return case.stages.len() > 1;
    }
    let Motion::Tension(w) = &case.motion else {
        return false;
    };
    let (end, per_length) = end_tension(case);
    let drum = end + per_length * case.cable.length;
    (w.set_point_at(0.0) - drum).abs() > w.deadband
}

/// The located stage changes an implicit method restarts at: every change but those at a
/// time known before the run, which the integrator reaches by its stop time (also a
/// restart): every change, `stages - 1`, and the last stage's end if it has one.
pub(crate) fn stage_changes(case: &Case) -> f64 {
    let ending = case
        .stages
        .last()
        .is_some_and(|s| !matches!(s.end, StageEnd::Time(t) if t.is_infinite()));
    (case.stages.len().saturating_sub(1) + usize::from(ending)) as f64
}

/// What the compensator's seal friction needs (docs/sea-and-winch.md): `a / v_f` [rad/s]
/// with `a` the stroke's acceleration at a reversal, from the heave's `excursion` and
/// `acceleration` along x; `None` without a compensator, without friction or heave.
pub(crate) fn friction_need(
    case: &Case,
    l: f64,
    excursion: f64,
    acceleration: f64,
) -> Option<(f64, String)> {
    let c = case.vessel.compensator?;
    if c.friction <= 0.0 || excursion <= 0.0 || acceleration <= 0.0 {
        return None;
    }
    let (omega_n, zeta) = gas_spring_mode(case, l)?;
    let omega = (acceleration / excursion).sqrt();
    let r2 = (omega / omega_n).powi(2);
    let transmissibility = r2 / ((1.0 - r2).powi(2) + 4.0 * zeta * zeta * r2).sqrt();
    let stroke_acceleration = acceleration * transmissibility;
    let need = stroke_acceleration / FRICTION_SPEED;
    Some((
        need,
        format!(
            "the compensator's friction: its {} N switch at each stroke reversal, over v_f = \
             {} m/s at the stroke's {} m/s^2 (the heave's through the gas spring of period \
             {} s), rings the axial modes up to a / v_f",
            short(c.friction),
            short(FRICTION_SPEED),
            short(round3(stroke_acceleration)),
            short(round3(2.0 * std::f64::consts::PI / omega_n)),
        ),
    ))
}

/// The compensator's linear natural frequency [rad/s] and damping ratio: the gas spring
/// `n p0 A^2 / V0` at mid-stroke against the rod and the payload on a stiff rope (rod
/// `m`, end body and its added mass, the whole rope `rho l`), the rod's damping `c`.
pub(crate) fn gas_spring_mode(case: &Case, l: f64) -> Option<(f64, f64)> {
    let c = case.vessel.compensator?;
    let k = GasSpring::new(c, case.gravity).stiffness(0.0);
    let mass = c.mass + case.end.mass + case.end.body.added_mass + case.cable.mass_per_length * l;
    (k > 0.0 && mass > 0.0).then(|| ((k / mass).sqrt(), c.damping / (2.0 * (k * mass).sqrt())))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(name: &str, overrides: &[&str]) -> Case {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("cases/ocean")
            .join(name);
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        crate::case::load(&path, &o).unwrap()
    }

    /// The free drum's mode: the two-mass chain's `k (1 / M + (1 + kp) / mu)`, which an
    /// infinite drum inertia takes to the fixed drum's `k / M`.
    #[test]
    fn the_free_drum_mode_tends_to_the_fixed_drums_as_the_drum_grows() {
        let c = case("constant-tension.toml", &[]);
        let Motion::Tension(w) = &c.motion else {
            panic!("a tension winch")
        };
        let l = c.cable.length;
        let k = c.cable.axial_stiffness / l;
        let m = axial_mass(&c, l);
        let free = free_drum_axial(&c, w, l);
        let want = (k * (1.0 / m + 1.0 / w.rope_inertia())).sqrt();
        assert!((free - want).abs() <= 1e-12 * want, "{free} {want}");
        let mut heavy = w.clone();
        heavy.inertia *= 1e12;
        let fixed = (k / m).sqrt();
        assert!((free_drum_axial(&c, &heavy, l) - fixed).abs() < 1e-6 * fixed);
        // A proportional gain stiffens the drum's answer 1 + kp times.
        let mut pi = w.clone();
        pi.gains = [3.0, 0.0];
        let want = (k * (1.0 / m + 4.0 / w.rope_inertia())).sqrt();
        assert!((free_drum_axial(&c, &pi, l) - want).abs() <= 1e-12 * want);
    }

    /// render-recover's stage ends known before the run: the pay-out's (the profile's
    /// stop at 1200 m, 212 s) and the hold's `until_time`; the landing and the slack-off
    /// depend on the run.
    #[test]
    fn a_programs_known_ends_stop_at_the_first_condition() {
        let c = case("render-recover.toml", &[]);
        let ends = super::super::program::known_ends(&c);
        assert_eq!(ends.len(), 4);
        assert!((ends[0].unwrap() - 212.0).abs() < 1e-9, "{:?}", ends[0]);
        assert_eq!(ends[1], Some(850.0));
        assert_eq!(&ends[2..], &[None, None]);
        assert_eq!(stage_changes(&c), 4.0);
    }

    /// The gas spring's period on phc-lift: the case file's ~19 s (n p A^2 / V0 = 750 N/m
    /// against ~6.9 t), and its friction need `a / v_f` from the stroke's acceleration.
    #[test]
    fn the_compensators_time_scales() {
        let c = case("phc-lift.toml", &[]);
        let (omega_n, zeta) = gas_spring_mode(&c, c.cable.length).unwrap();
        let period = 2.0 * std::f64::consts::PI / omega_n;
        assert!((18.0..20.0).contains(&period), "{period}");
        assert!((0.1..0.12).contains(&zeta), "{zeta}");
        // 1.5 m at 9 s: 0.731 m/s^2 of heave, 1.27x through the spring (r = 2.1).
        let w = 2.0 * std::f64::consts::PI / 9.0;
        let (need, _) = friction_need(&c, c.cable.length, 1.5, 1.5 * w * w).unwrap();
        let r2 = (w / omega_n).powi(2);
        let want = 1.5 * w * w * r2
            / ((1.0 - r2).powi(2) + 4.0 * zeta * zeta * r2).sqrt()
            / FRICTION_SPEED;
        assert!((need - want).abs() <= 1e-12 * want, "{need} {want}");
    }
}
