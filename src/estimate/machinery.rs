//! The time scales the winch and the heave compensator add to the cost estimate
//! (docs/sea-and-winch.md, "What the estimate knows of the machinery").

use super::frequency::axial_mass;
use super::frequency::end_tension;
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
    // The gain stiffens the drum's answer 1 + kp times: a drum of inertia mu / (1 + kp).
    let proportional = two_mass_axial(k, axial_mass(case, l), mu / (1.0 + kp));
    proportional.max((ki * k / mu).cbrt())
}

/// The mode of two masses `m` and `mu` on a spring `k`: `sqrt(k (1 / m + 1 / mu))`.
fn two_mass_axial(k: f64, m: f64, mu: f64) -> f64 {
    (k * (1.0 / m + 1.0 / mu)).sqrt()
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
    start_offset(case).is_some()
}

/// A tension-controlled winch's start away from its set point (no program): the winch
/// and the step [N] between its set point at `t = 0` and the static drum tension at
/// `cable.length`, where beyond the deadband.
fn start_offset(case: &Case) -> Option<(&WinchControl, f64)> {
    let Motion::Tension(w) = &case.motion else {
        return None;
    };
    if !case.stages.is_empty() {
        return None;
    }
    let (end, per_length) = end_tension(case);
    let step = (w.set_point_at(0.0) - (end + per_length * case.cable.length)).abs();
    (step > w.deadband).then_some((w, step))
}

/// What [`start_ringing_steps`] needs of the estimate: the rest of the answer's need
/// `omega_need` [rad/s], the mesh's highest axial frequency `omega_max` [rad/s], the axial
/// damping over the stiffness `beta = c / EA` [s], the error test's scale of the axial
/// rates [m/s], the effective `rtol`, the shortest length [m] and the heave's largest
/// acceleration [m/s^2] (for the drum's brake).
pub(crate) struct MeshRinging {
    pub(crate) omega_need: f64,
    pub(crate) omega_max: f64,
    pub(crate) beta: f64,
    pub(crate) rate_scale: f64,
    pub(crate) rtol: f64,
    pub(crate) l_min: f64,
    pub(crate) heave: f64,
}

/// The steps a multistep method (BDF, error constant `constant` at effective order
/// `order`) takes over the run where a tension winch starts away from its set point with
/// its drum free, and what sets them; `None` otherwise (docs/sea-and-winch.md, "What the
/// estimate knows of the machinery").
///
/// The start is a step `dF` of the force on the drum. Through the drum's inertia at the
/// rope `mu / (1 + kp)` it rises in `mu / Z` (`Z = sqrt(EA rho)`, the rope's impedance),
/// so it rings an axial mode `omega` above `Z / mu` at the velocity `dF (1 + kp) / (mu
/// omega)`: the error test sees it at `eps = that / rate_scale` (at most 1), and BDF, whose
/// error estimate keeps every mode in its history, follows it at `omega (C eps / rtol)^(1/p)`
/// steps per second. Undamped, the mesh's highest mode costs most, for the whole run;
/// Kelvin-Voigt damping decays each mode as `exp(-beta omega^2 t / 2)`, which moves the
/// costliest mode down to `sqrt((p - 1) / (beta t))` as the run goes on. The steps are the
/// time integral of the larger of that rate and the rest of the answer's.
pub(crate) fn start_ringing_steps(
    case: &Case,
    m: &MeshRinging,
    constant: f64,
    order: f64,
) -> Option<(f64, String)> {
    let (w, step) = start_offset(case)?;
    if m.omega_max <= m.omega_need || !drum_free(case, w, m.l_min, m.heave) {
        return None;
    }
    let mu = w.rope_inertia() / (1.0 + w.gains[0]);
    let rate_at = |omega: f64, t: f64| {
        let eps = (step / (mu * omega) / m.rate_scale).min(1.0);
        omega
            * (constant * eps * (-0.5 * m.beta * omega * omega * t).exp() / m.rtol)
                .powf(1.0 / order)
    };
    // The costliest mode at `t`: `omega^(1 - 1/p) exp(-beta omega^2 t / (2 p))` peaks at
    // `sqrt((p - 1) / (beta t))`, within the mesh's band.
    let costliest = |t: f64| {
        let peak = if m.beta * t > 0.0 {
            ((order - 1.0) / (m.beta * t)).sqrt()
        } else {
            m.omega_max
        };
        peak.clamp(m.omega_need, m.omega_max)
    };
    let base = m.omega_need * (constant / m.rtol).powf(1.0 / order);
    // Midpoints on a grid that is fine where the damping moves the costliest mode fastest.
    const INTERVALS: usize = 64;
    let t_end = case.solver.t_end;
    let at = |i: usize| t_end * (i as f64 / INTERVALS as f64).powi(2);
    let steps: f64 = (0..INTERVALS)
        .map(|i| {
            let t = 0.5 * (at(i) + at(i + 1));
            (at(i + 1) - at(i)) * rate_at(costliest(t), t).max(base)
        })
        .sum();
    (steps > base * t_end).then(|| {
        (
            steps,
            format!(
                "BDF follows the mesh's axial modes the winch's start rings: its {} N step \
                 on the drum, through the drum's inertia, rings a mode omega at {} / omega \
                 m/s, up to {} rad/s{}",
                short(round3(step)),
                short(round3(step / mu)),
                short(round3(m.omega_max)),
                if m.beta > 0.0 {
                    ", each decaying as exp(-beta omega^2 t / 2)"
                } else {
                    ", undamped for the whole run"
                },
            ),
        )
    })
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

/// What the compensator's seal friction needs of each kind of method (docs/sea-and-winch.md,
/// "What the estimate knows of the machinery").
pub(crate) struct FrictionNeed {
    /// What a multistep method (BDF: IDA, CVODE) follows [rad/s]: the axial modes the
    /// switch rings, up to `a / v_f`.
    pub(crate) multistep: f64,
    /// What ARKODE's ESDIRK follows [rad/s]: the slowest mode the switch rings, the rod on
    /// the rope's axial spring against the payload ([`rod_axial`]).
    pub(crate) one_step: f64,
    /// What sets both, with the numbers.
    pub(crate) what: String,
}

/// What the compensator's seal friction needs (docs/sea-and-winch.md): `a / v_f` [rad/s]
/// with `a` the stroke's acceleration at a reversal, from the heave's `excursion` and
/// `acceleration` along x, for a multistep method; the rod's axial mode at the shortest
/// length `l_min` for ARKODE. `None` without a compensator, without friction or heave.
///
/// Why they differ: BDF's error estimate is the corrector's distance from a predictor
/// extrapolated through the past steps, so a mode the switch rings stays in it until the
/// step resolves the mode or the mode has decayed. ARKODE's stages are L-stable and its
/// embedded pair damps, in both solutions, a mode far beyond its step, so its error test
/// follows only the slowest rung mode. Measured on phc-lift (BENCHMARKS.md): ARKODE's
/// steps do not move with the mesh (8,147 / 7,584 / 8,754 on 10 / 20 / 40 elements, where
/// IDA's go 115 k / 164 k / 309 k) and grow with the rod's mode.
pub(crate) fn friction_need(
    case: &Case,
    l: f64,
    l_min: f64,
    excursion: f64,
    acceleration: f64,
) -> Option<FrictionNeed> {
    let c = case.vessel.compensator?;
    if c.friction <= 0.0 || excursion <= 0.0 || acceleration <= 0.0 {
        return None;
    }
    let (omega_n, zeta) = gas_spring_mode(case, l)?;
    let omega = (acceleration / excursion).sqrt();
    let r2 = (omega / omega_n).powi(2);
    let transmissibility = r2 / ((1.0 - r2).powi(2) + 4.0 * zeta * zeta * r2).sqrt();
    let stroke_acceleration = acceleration * transmissibility;
    let multistep = stroke_acceleration / FRICTION_SPEED;
    let one_step = rod_axial(case, l_min)?;
    Some(FrictionNeed {
        multistep,
        one_step,
        what: format!(
            "the compensator's friction: its {} N switch at each stroke reversal, over v_f = \
             {} m/s at the stroke's {} m/s^2 (the heave's through the gas spring of period \
             {} s), rings the axial modes up to a / v_f, which BDF follows; ARKODE's damping \
             stages follow only the slowest it rings, the rod ({} kg) on the rope's axial \
             spring against the payload, sqrt(EA / l (1 / M + 1 / m)) = {} rad/s",
            short(c.friction),
            short(FRICTION_SPEED),
            short(round3(stroke_acceleration)),
            short(round3(2.0 * std::f64::consts::PI / omega_n)),
            short(c.mass),
            short(round3(one_step)),
        ),
    })
}

/// The compensator's rod and sheave (mass `m`) against the payload on the rope's axial
/// spring `EA / l` [rad/s]: the gas spring is soft (its period ~19 s on phc-lift), so the
/// rod is a free mass at the rope's top, as a free drum is (`free_drum_axial`);
/// `None` without a compensator or a rod mass.
pub(crate) fn rod_axial(case: &Case, l: f64) -> Option<f64> {
    let c = case.vessel.compensator?;
    (c.mass > 0.0)
        .then(|| two_mass_axial(case.cable.axial_stiffness / l, axial_mass(case, l), c.mass))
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
        let l = c.cable.length;
        let need = friction_need(&c, l, l, 1.5, 1.5 * w * w).unwrap();
        let r2 = (w / omega_n).powi(2);
        let want = 1.5 * w * w * r2
            / ((1.0 - r2).powi(2) + 4.0 * zeta * zeta * r2).sqrt()
            / FRICTION_SPEED;
        assert!(
            (need.multistep - want).abs() <= 1e-12 * want,
            "{} {want}",
            need.multistep
        );
        // ARKODE's: the 500 kg rod against the 5.9 t payload (with a third of the rope) on
        // EA / l = 2.67e5 N/m, 24 rad/s, well above the fixed sheave's 6.7.
        let k = c.cable.axial_stiffness / l;
        let rod = (k * (1.0 / axial_mass(&c, l) + 1.0 / 500.0)).sqrt();
        assert!(
            (need.one_step - rod).abs() <= 1e-12 * rod,
            "{}",
            need.one_step
        );
        assert!((23.0..25.0).contains(&rod), "{rod}");
    }

    /// Undamped, the costliest mode is the mesh's highest for the whole run: the steps are
    /// `t_end omega_max (C eps / rtol)^(1/p)` with `eps = dF / (mu omega_max)` over the
    /// rate scale. Damping only lowers them; at the set point nothing rings.
    #[test]
    fn an_undamped_start_costs_the_mesh_highest_mode_for_the_whole_run() {
        let c = case("constant-tension.toml", &[]);
        let Motion::Tension(w) = &c.motion else {
            panic!("a tension winch")
        };
        let (end, per_length) = end_tension(&c);
        let step = w.tension - (end + per_length * c.cable.length);
        let m = MeshRinging {
            omega_need: 7.0,
            omega_max: 384.0,
            beta: 0.0,
            rate_scale: 0.064,
            rtol: 1e-6,
            l_min: c.cable.length,
            heave: 0.0,
        };
        let (constant, order) = (2.855e-2, 2.5);
        let (steps, why) = start_ringing_steps(&c, &m, constant, order).unwrap();
        let eps = step / (w.rope_inertia() * 384.0) / 0.064;
        let want = c.solver.t_end * 384.0 * (constant * eps / 1e-6).powf(1.0 / order);
        assert!((steps - want).abs() <= 1e-9 * want, "{steps} {want}");
        assert!(why.contains("undamped"), "{why}");
        let damped = MeshRinging { beta: 4.5e-4, ..m };
        let (fewer, _) = start_ringing_steps(&c, &damped, constant, order).unwrap();
        assert!(fewer < 0.5 * steps, "{fewer} {steps}");
        let balanced = case(
            "constant-tension.toml",
            &[
                &format!("motion.tension={}", end + per_length * c.cable.length + 1.0),
                "motion.deadband=10.0",
            ],
        );
        assert!(start_ringing_steps(&balanced, &m, constant, order).is_none());
    }
}
