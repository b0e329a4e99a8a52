//! The tension winch's render at its speed limit to the end of its rope (`motion.max_length`),
//! and its brake holding the drum within the deadband (docs/sea-and-winch.md, "The winch").

use super::winch::{fixed_drum, history, package};
use crate::model::winch::V_BRAKE;
use crate::model::CableModel;
use crate::run::{run_in_memory, RunOptions};
use crate::solver::integrator_for;

fn model(text: &str, overrides: &[&str]) -> CableModel {
    let keys: Vec<String> = overrides.iter().map(|k| k.to_string()).collect();
    let case = crate::case::parse(text, &keys).unwrap_or_else(|e| panic!("{e}"));
    CableModel::new(&case).unwrap_or_else(|e| panic!("{e}"))
}

/// The static drum tension of [`package`] at `length` m in still water [N].
fn static_drum_tension(length: f64) -> f64 {
    let fixed = model(&fixed_drum(&package(length, 0.0, "")), &[]);
    fixed.node_tension(0.0, &fixed.initial_state(), 0)
}

/// A set tension 20 kN below the static drum tension (the submerged weight hanging) renders:
/// the drum pays out at its speed limit, 0.5 m/s, brakes on `sqrt(2 max_accel s)` and stops
/// at `max_length` = 210 m, the end of its rope (the stop rings the rope, whose tension
/// then dips below the set point: the drum recovers a few cm and pays out again to the
/// end); `summary.json`'s `winch` object says so.
///
/// Why 20 kN: the start at `max_accel` (1.5 m/s^2) rings the undamped rope by about
/// `M max_accel` = 8.2 t x 1.5 = 12 kN about its mean, which must not bring `N(0)` down
/// to the set point during the render (the drum would leave its limit). Tolerances: the
/// servo approaches the speed limit as `e^(-t / T_STOP)` (1e-4 of it within 0.2 s, the
/// window starts 2 s in) and never exceeds it, to the integration's error (`rtol` 1e-8,
/// 1e-6 of the speed allows for its sum). The braking curve allows for the servo's lag
/// (docs/model.md section 19.2): `|l''| <= max_accel` in the samples (the law's clip, to
/// round-off) and in the means over their intervals (the speeds' error, `rtol max_speed`
/// twice over 10 ms: 1e-6 m/s^2), and the drum does not pass `max_length`: by at most the
/// integration's error in `l`, `rtol max_length` (2.1 um). The old curve, which did not
/// allow for the lag, decelerated at 3.0 m/s^2 and ran 1.25 mm past the end. The
/// summary's energies (trapezoids on the steps) against trapezoids on the 10 ms samples:
/// the samples' error is `dt^2 / 12` of `|P''|`, `P` ringing at the rope's first axial
/// mode (~8 rad/s), `(0.01 * 8)^2 / 12` ~ 5e-4 of the ringing's share of the power; 1e-3.
#[test]
fn below_the_weight_the_winch_renders_at_its_speed_limit_to_the_end_of_its_rope() {
    let (l0, max_length, max_speed) = (200.0, 210.0, 0.5);
    // The solver's tolerance, the package's max_accel, the samples' interval.
    let (rtol, max_accel, dt) = (1e-8, 1.5, 0.01);
    let t_set = static_drum_tension(l0) - 20000.0;
    let output = format!("[output]\ninterval = {dt}\nprobes = [0.0, 1.0]\n");
    let case = crate::case::parse(
        &package(l0, t_set, &output),
        &[
            "motion.max_speed=0.5".into(),
            "motion.max_length=210.0".into(),
            "solver.t_end=30.0".into(),
            format!("solver.rtol={rtol}"),
        ],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut integrator = integrator_for(case.solver.method);
    let report = run_in_memory(&case, integrator.as_mut(), &RunOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let p = report.probes.as_ref().expect("kept");
    let col = |name: &str| p.column(name).unwrap_or_else(|| panic!("no {name}"));
    let (t, l, dl, ddl, n0) = (col("t"), col("l"), col("dl"), col("ddl"), col("N@0"));
    // The largest |l''| of the samples, and of the mean over each interval.
    let hardest = ddl.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
    let hardest_mean = (1..t.len())
        .map(|k| ((dl[k] - dl[k - 1]) / (t[k] - t[k - 1])).abs())
        .fold(0.0_f64, f64::max);
    let fastest = dl.iter().copied().fold(f64::MIN, f64::max);
    assert!(
        fastest <= max_speed * (1.0 + 1e-6),
        "l' = {fastest} m/s above the limit"
    );
    let reaches = (max_length - l0) / max_speed;
    let slowest_at_the_limit = t
        .iter()
        .zip(dl)
        .filter(|(&t, _)| (2.0..=0.9 * reaches).contains(&t))
        .map(|(_, &v)| v)
        .fold(f64::MAX, f64::min);
    assert!(
        slowest_at_the_limit >= max_speed * (1.0 - 1e-4),
        "the render left its speed limit: l' = {slowest_at_the_limit} m/s"
    );
    let longest = l.iter().copied().fold(f64::MIN, f64::max);
    let overshoot = rtol * max_length;
    let last = l.len() - 1;
    let w = report.summary.winch.as_ref().expect("a winch");
    // Trapezoids of the power's positive and negative parts on the samples.
    let (mut taken, mut given) = (0.0, 0.0);
    for k in 1..t.len() {
        let (a, b) = (n0[k - 1] * dl[k - 1], n0[k] * dl[k]);
        let h = 0.5 * (t[k] - t[k - 1]);
        taken += h * (a.max(0.0) + b.max(0.0));
        given += h * ((-a).max(0.0) + (-b).max(0.0));
    }
    eprintln!(
        "render: set {t_set:.0} N, l' at the limit >= {slowest_at_the_limit:.8} m/s (max \
         {fastest:.8}); longest {longest:.6} m, l(30 s) = {:.6} m, l' = {:.2e} m/s; \
         summary {w:?}; sampled taken {taken:.1} J, given {given:.1} J; |l''| <= \
         {hardest:.9} m/s^2 (interval means {hardest_mean:.9}), past max_length by {:.3e} m; \
         {} steps",
        l[last],
        dl[last],
        longest - max_length,
        report.summary.stats.steps
    );
    assert!(
        hardest <= max_accel * (1.0 + 1e-12)
            && hardest_mean <= max_accel + 2.0 * rtol * max_speed / dt,
        "|l''| = {hardest} m/s^2 (interval means {hardest_mean}) above max_accel"
    );
    assert!(
        longest <= max_length + overshoot,
        "l = {longest} m past max_length"
    );
    assert!(
        (l[last] - max_length).abs() <= overshoot && dl[last].abs() < 1e-4 * max_speed,
        "not stopped at the end of its rope: l = {} m, l' = {} m/s",
        l[last],
        dl[last]
    );
    // The summary: its speed is the steps' largest (the samples' to the integration's
    // error), the energy the rope gave the drum and the little it took back after the
    // stop, and the time at the speed limit covers the window above; the times add up to
    // the run's.
    assert!(
        (fastest * (1.0 - 1e-6)..=max_speed * (1.0 + 1e-6)).contains(&w.max_speed),
        "{w:?}"
    );
    assert!(
        (w.energy_taken - taken).abs() <= 1e-3 * taken
            && (w.energy_given - given).abs() <= 1e-3 * taken,
        "energy taken {} J, given {} J against the samples' {taken} J, {given} J",
        w.energy_taken,
        w.energy_given
    );
    assert!(
        w.time_at["max_speed"] >= 0.9 * reaches - 2.0 && w.time_at["length"] > 0.0,
        "{:?}",
        w.time_at
    );
    let total: f64 = w.time_at.values().sum();
    assert!((total - 30.0).abs() < 1e-9, "{:?}", w.time_at);
}

/// Within its deadband the brake holds the drum: set at the static drum tension under a
/// 0.2 m / 10 s heave (a dynamic tension of ~0.7 kN at a fixed length) with a 5 kN brake,
/// the drum creeps at most at `V_BRAKE max|e| / deadband`, where the same winch without
/// a brake follows the heave (~0.13 m/s).
///
/// The bound: below `V_BRAKE` the brake is linear, `B = (deadband / V_BRAKE) l'`, and the
/// drum's equation `mu l'' = e - B` is a first-order low-pass of `e` (time constant
/// `mu V_BRAKE / deadband` = 4 ms) starting from rest: its impulse response is positive
/// with unit integral, so `|l'| <= V_BRAKE max|e| / deadband`; 1e-3 of it for the
/// samples' maximum of `e` against its continuous one (10 ms against a 10 s period).
#[test]
fn within_its_deadband_the_brake_holds_the_drum() {
    let (l0, deadband) = (1000.0, 5000.0);
    let t_set = static_drum_tension(l0);
    let heave = "[vessel]\nx = [ { amplitude = 0.2, period = 10.0, phase = 0.0 } ]\n";
    let text = package(l0, t_set, heave);
    let run = |brake: f64| {
        let m = model(
            &text,
            &[&format!("motion.deadband={brake}"), "solver.t_end=20.0"],
        );
        let (_, rows, _) = history(&m, 0.01);
        let creep = rows.iter().map(|r| r[1].abs()).fold(0.0, f64::max);
        let error = rows
            .iter()
            .map(|r| (r[2] - t_set).abs())
            .fold(0.0, f64::max);
        (creep, error)
    };
    let (braked, error) = run(deadband);
    let (free, _) = run(0.0);
    let bound = V_BRAKE * error / deadband * (1.0 + 1e-3);
    eprintln!(
        "brake: |N(0) - T_set| <= {error:.1} N, |l'| <= {braked:.3e} m/s (bound {bound:.3e}); \
         without the brake {free:.3e} m/s"
    );
    assert!(
        error < deadband,
        "the heave's tension {error} N exceeds the deadband"
    );
    assert!(
        braked <= bound,
        "the drum creeps at {braked} m/s > {bound} m/s"
    );
    assert!(
        free > 10.0 * braked,
        "without the brake {free} m/s, with it {braked} m/s"
    );
}
