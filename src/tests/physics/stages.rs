//! Staged winch programs (docs/model.md section 19.4): stage changes on time, `l`, `l'` (`l''`)
//! continuous, tension stages, `until` conditions, `render-recover.toml` (docs/verification.md).

use crate::config::{Case, Method};
use crate::model::profile::Profile;
use crate::output::probes::ProbeTable;
use crate::run::{run_in_memory, RunOptions, RunReport};
use crate::solver::integrator_for;
use crate::stages_run::StageRecord;

/// A 5 t package (4344 kg submerged) on 200 m of 25 mm wire in sea water (2.10 kg/m
/// submerged), 8 elements, still water; `stages` are the `[[motion.stage]]` tables and
/// `extra` more sections.
pub(super) fn package(stages: &str, t_end: f64, extra: &str) -> String {
    format!(
        r#"
title = "stages test"
[cable]
length = 200.0
mass_per_length = 2.6
axial_stiffness = 8.0e7
diameter = 0.025
[end]
condition = "free"
mass = 5000.0
volume = 0.64
drag = {{ area = 4.0, coefficient = 1.0 }}
[tension]
model = "gravity"
[motion]
min_length = 10.0
{stages}
[initial]
u = "static"
[model]
dimension = 2
elements = 8
[fluid]
density = 1025.0
viscosity = 1.08e-3
coefficients = {{ normal = 1.2, tangential = 0.008, added_mass = 1.0 }}
[solver]
t_end = {t_end}
method = "rk45"
rtol = 1e-8
[output]
interval = 0.01
probes = [0.0, 1.0]
{extra}
"#
    )
}

/// A tension stage's keys: set point `tension`, the drum of constant-tension.toml.
fn tension_stage(tension: f64, end: &str) -> String {
    format!(
        "[[motion.stage]]\nlaw = \"tension\"\ntension = {tension}\ninertia = 2000.0\n\
         drum_radius = 1.0\nmax_speed = 2.0\nmax_accel = 1.5\n{end}\n"
    )
}

pub(super) fn run(text: &str, method: Method) -> (Case, RunReport) {
    let case = crate::case::parse(text, &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut integrator = integrator_for(method);
    let report = run_in_memory(&case, integrator.as_mut(), &RunOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    (case, report)
}

pub(super) fn probes(report: &RunReport) -> &ProbeTable {
    report.probes.as_ref().expect("kept")
}

pub(super) fn column<'a>(p: &'a ProbeTable, name: &str) -> &'a [f64] {
    p.column(name)
        .unwrap_or_else(|| panic!("no column {name}: {:?}", p.names))
}

/// The sample index at time `t` (the grid is every 0.01 s).
fn at(p: &ProbeTable, t: f64) -> usize {
    let times = column(p, "t");
    times
        .iter()
        .position(|&s| (s - t).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no sample at t = {t}"))
}

fn program(report: &RunReport) -> &[StageRecord] {
    &report.summary.program
}

/// The submerged weight of the package and `l` m of wire [N]: 4344 kg and 2.0977 kg/m
/// (2.6 kg/m less the water displaced by the 25 mm wire) times g.
fn weight(l: f64) -> f64 {
    let rope = 2.6 - 1025.0 * std::f64::consts::PI * 0.025 * 0.025 / 4.0;
    (5000.0 - 1025.0 * 0.64 + rope * l) * 9.81
}

/// Constant speed 1 m/s to 210 m, then a tension stage: the change is at t = 10 s
/// exactly (the path's closed form), `l(10) = 210 m` to the servo's and the
/// integrator's error, `l'` continuous: across `2 h` it changes by at most `2 h
/// max_accel` (a jump would be the whole speed, 1 m/s).
///
/// Tolerance on `l(10)`: the drive starts on its path, so the servo sees only the
/// integration's error, `rtol l = 1e-8 * 210 = 2e-6 m`; 1e-5 m allows for its sum over
/// 1000 steps.
#[test]
fn a_length_stage_ends_at_its_length_exactly_and_the_speed_is_continuous() {
    let stages = format!(
        "[[motion.stage]]\nlaw = \"constant-speed\"\nv0 = 1.0\nuntil_length = 210.0\n{}",
        tension_stage(weight(210.0), "until_time = 14.0")
    );
    let (_, report) = run(&package(&stages, 14.0, ""), Method::Rk45);
    let prog = program(&report);
    assert_eq!(prog.len(), 2);
    assert_eq!(prog[0].end, Some(10.0));
    assert_eq!(prog[1].start, Some(10.0));
    let l_change = prog[1].start_length.unwrap();
    assert!(
        (l_change - 210.0).abs() < 1e-5,
        "l at the change {l_change}"
    );
    let p = probes(&report);
    let (l, dl) = (column(p, "l"), column(p, "dl"));
    let k = at(p, 10.0);
    assert!((l[k] - 210.0).abs() < 1e-5, "l(10) = {}", l[k]);
    let h = 0.01;
    for j in k - 3..k + 3 {
        let jump = (dl[j + 1] - dl[j]).abs();
        assert!(
            jump <= 1.5 * h * 1.001,
            "l' jumps by {jump} at t = {}",
            j as f64 * h
        );
    }
    // Before the change the speed is the law's.
    assert!((dl[k - 100] - 1.0).abs() < 1e-6, "l'(9) = {}", dl[k - 100]);
}

/// A profile out to 205 m, a profile back to 202 m, then a tension stage: both length
/// stages start and stop at rest with `l'' = 0`, so the first change is C2: across it
/// `l''` changes by at most `2 h max_jerk` per sample pair (the profile's own jerk
/// limit), and the change is at the profile's stop time (exact).
#[test]
fn a_change_between_profiles_is_c2_at_the_profiles_stop_time() {
    let (a, j) = (0.5, 0.5);
    let stages = format!(
        "[[motion.stage]]\nlaw = \"profile\"\nv0 = 1.0\nmax_accel = {a}\nmax_jerk = {j}\n\
         until_length = 205.0\n\
         [[motion.stage]]\nlaw = \"profile\"\nv0 = -0.5\nmax_accel = {a}\nmax_jerk = {j}\n\
         until_length = 202.0\n{}",
        tension_stage(weight(202.0), "")
    );
    let stop = Profile::new(200.0, 1.0, a, j, Some(205.0)).stop_time();
    let back = Profile::new(205.0, -0.5, a, j, Some(202.0)).stop_time();
    let t_end = ((stop + back) * 100.0).ceil() / 100.0 + 1.0;
    let (_, report) = run(&package(&stages, t_end, ""), Method::Rk45);
    let prog = program(&report);
    assert_eq!(prog[1].start, Some(stop), "the first change");
    // The second path starts where the first left the length (205 m to the servo's and
    // the integrator's error): its stop time from there, exactly.
    let l1 = prog[1].start_length.unwrap();
    assert!((l1 - 205.0).abs() < 1e-5, "{l1}");
    let back_from = Profile::new(l1, -0.5, a, j, Some(202.0)).stop_time();
    assert_eq!(prog[2].start, Some(stop + back_from), "the second change");
    let p = probes(&report);
    let (t, ddl) = (column(p, "t"), column(p, "ddl"));
    let h = 0.01;
    for w in 1..t.len() {
        if (t[w] - stop).abs() < 0.05 {
            let jump = (ddl[w] - ddl[w - 1]).abs();
            // j h from the jerk; 1e-4 m/s^2 for the servo's correction of the
            // integration's error (w^2 * 2e-6 m + 2 w * 2e-6 m/s, doubled).
            assert!(
                jump <= j * h * 1.001 + 1e-4,
                "l'' jumps by {jump} at t = {}",
                t[w]
            );
        }
    }
    let l = column(p, "l");
    let k = t.iter().position(|&s| s >= stop).unwrap();
    assert!((l[k] - 205.0).abs() < 1e-3, "l at the first stop {}", l[k]);
}

/// A tension stage holds its set point: the ideal winch's drum tension is `T_set +
/// (J / r^2) l''` at every sample of the stage (the drum's equation, as
/// src/tests/physics/winch.rs checks it), with `l''` the central difference of the run's own
/// `l'` samples (not the `ddl` column, which is that equation's). A set point 2 kN above
/// the weight recovers the package, so the drum works (not a trivial rest).
///
/// Tolerance (as src/tests/physics/winch.rs): the central difference over `dt` errs by
/// `dt^2 / 6 |l''''|`, bounded by the fourth differences of the samples (times 1.5 for
/// the peaks between them), plus the integration's `rtol |N|` and `1e-3 mu` m/s^2. The
/// samples are 1 ms apart: the jump of `l''` at the change rings the first element's
/// axial vibration (25 m at 5550 m/s, 9 ms), which they resolve; the stencils across the
/// change itself are left out.
#[test]
fn a_tension_stage_holds_its_set_point() {
    let t_set = weight(205.0) + 2000.0;
    let stages = format!(
        "[[motion.stage]]\nlaw = \"constant-speed\"\nv0 = 0.5\nuntil_length = 205.0\n{}",
        tension_stage(t_set, "until_time = 20.0")
    );
    let text = package(&stages, 20.0, "").replace("interval = 0.01", "interval = 0.001");
    let (_, report) = run(&text, Method::Rk45);
    let p = probes(&report);
    let (t, n0, dl) = (column(p, "t"), column(p, "N@0"), column(p, "dl"));
    let (mu, dt) = (2000.0, 0.001);
    let mut worst = 0.0_f64;
    for k in 2..t.len() - 2 {
        if t[k] <= 10.0 + 2.5 * dt {
            continue;
        }
        let ddl = (dl[k + 1] - dl[k - 1]) / (2.0 * dt);
        let d4 = (dl[k + 2] - 2.0 * dl[k + 1] + 2.0 * dl[k - 1] - dl[k - 2]) / (2.0 * dt.powi(3));
        let tol = mu * 1.5 * dt * dt / 6.0 * d4.abs() + 1e-8 * n0[k] + 1e-3 * mu;
        let err = (n0[k] - t_set - mu * ddl).abs();
        worst = worst.max(err);
        assert!(
            err <= tol,
            "t = {}: N(0) - T_set - mu l'' = {err} (tol {tol})",
            t[k]
        );
    }
    let last = t.len() - 1;
    assert!(
        dl[last] < -0.01,
        "the set point above the weight recovers: l' = {}",
        dl[last]
    );
    eprintln!("tension stage: |N(0) - T_set - mu l''| <= {worst:.3} N");
}

/// `until_tension`: a set point 3 kN above the weight makes the drum tension rise to it;
/// the stage ends where `N(0)` first reaches 1.5 kN above the weight, located on the
/// state (within the switch's root tolerance, so to the samples' interpolation).
/// `until = "slack"` and `"landed"`: lowering onto a seabed at 215 m, then slacking off
/// at 2 kN (below the rope's weight alone) ends at the package's rope going slack.
#[test]
fn tension_and_landing_and_slack_conditions_end_their_stages() {
    let w = weight(200.0);
    let stages = format!(
        "{}{}{}",
        tension_stage(w + 3000.0, &format!("until_tension = {}", w + 1500.0)),
        tension_stage(w - 8000.0, "until = \"landed\""),
        tension_stage(2000.0, "until = \"slack\""),
    );
    let seabed = "[seabed]\ndepth = 215.0\nbody_stiffness = 2.0e5\ncable_stiffness = 1.0e4\n";
    let text = package(&stages, 60.0, seabed);
    let (_, report) = run(&text, Method::Rk45);
    // IDA locates the same changes with its root functions: to the runs' difference
    // (both at rtol 1e-8 on a 0.5 m/s approach: 1e-3 s is 0.5 mm of travel).
    let (_, ida) = run(&text, Method::Ida);
    for (a, b) in program(&report).iter().zip(program(&ida)) {
        let (a, b) = (a.end.expect("ended"), b.end.expect("ended"));
        assert!((a - b).abs() < 1e-3, "rk45 {a} s, ida {b} s");
    }
    let prog = program(&report);
    let p = probes(&report);
    let (t, n0) = (column(p, "t"), column(p, "N@0"));
    // 0: N(0) reaches w + 1500 at the stage's end: samples before it are below.
    let end0 = prog[0].end.expect("until_tension reached");
    assert!(end0 > 0.0);
    for k in 0..t.len() {
        if t[k] < end0 - 0.011 {
            assert!(
                n0[k] < w + 1500.0,
                "N(0) = {} at t = {} before the end",
                n0[k],
                t[k]
            );
        }
    }
    let k = t.iter().position(|&s| s >= end0).unwrap();
    assert!(
        (n0[k] - (w + 1500.0)).abs() < 300.0,
        "N(0) = {} at the end",
        n0[k]
    );
    // 1: landed: the seabed's contact force at the change is half the package's weight.
    let end1 = prog[1].end.expect("landed");
    let contact = column(p, "contact@end");
    let body = (5000.0 - 1025.0 * 0.64) * 9.81;
    let k = t.iter().position(|&s| s >= end1).unwrap();
    assert!(
        contact[k] >= 0.4 * body,
        "contact {} at landing",
        contact[k]
    );
    assert!(contact[..k.saturating_sub(2)]
        .iter()
        .all(|&c| c < 0.5 * body));
    // 2: slack: the rope's tension at the package falls to zero.
    let end2 = prog[2].end.expect("slack");
    let n_end = column(p, "N@1.0");
    let k = t.iter().position(|&s| s >= end2).unwrap();
    assert!(
        n_end[k] < 0.01 * body,
        "N at the package {} at slack",
        n_end[k]
    );
    assert!(end0 < end1 && end1 < end2, "{end0} {end1} {end2}");
    eprintln!("conditions: tension at {end0:.3} s, landed at {end1:.3} s, slack at {end2:.3} s");
}

/// The shipped case over its first 20 s at defaults: it runs, and its program starts.
#[test]
fn render_recover_runs_its_first_stage() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ocean/render-recover.toml");
    let case =
        crate::case::load(&path, &["solver.t_end=20.0".into()]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(case.stages.len(), 4);
    let mut integrator = integrator_for(case.solver.method);
    let report = run_in_memory(&case, integrator.as_mut(), &RunOptions::default()).unwrap();
    let prog = program(&report);
    assert_eq!(prog[0].start, Some(0.0));
    assert_eq!(prog[1].start, None);
    // The profile's path: 0.1 m/s^2 and 0.05 m/s^3 from rest for 20 s.
    let path = Profile::new(1000.0, 1.0, 0.1, 0.05, Some(1200.0));
    let l = *column(probes(&report), "l").last().unwrap();
    assert!((l - path.at(20.0).0).abs() < 1e-3, "l(20) = {l}");
}
