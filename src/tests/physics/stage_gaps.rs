//! Staged winch programs in `summary.json`'s `winch.time_at`: a length stage (and the hold after
//! the last) drives the drum along its path, counted as `path`, not `free` (docs/case-keys.md).

use drumline::config::Method;
use drumline::run::{run_in_memory, RunOptions};
use drumline::solver::integrator_for;

/// The program: the package of `stages.rs` (a 5 t package on 200 m of 25 mm wire in still
/// sea water), constant speed 1 m/s to 210 m (10 s), a tension stage at the weight hanging
/// until 14 s, then the drum holds to 16 s.
const STAGES: &str = r#"
[[motion.stage]]
law = "constant-speed"
v0 = 1.0
until_length = 210.0
[[motion.stage]]
law = "tension"
tension = 47000.0
inertia = 2000.0
drum_radius = 1.0
max_speed = 2.0
max_accel = 1.5
until_time = 14.0
"#;

fn program() -> String {
    super::stages::package(STAGES, 16.0, "")
}

/// The length stage's 10 s and the final hold's 2 s are `path`; the tension stage's 4 s
/// are the winch's own (free or at a limit). The stage changes are integration stops
/// (their times are known: the path's closed form, `until_time`), so each step lies in
/// one stage and the sums are exact to rounding (1e-9 s over ~1e3 steps).
#[test]
fn a_programs_length_stages_and_its_hold_are_path_in_time_at() {
    let case = drumline::case::parse(&program(), &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut integrator = integrator_for(Method::Rk45);
    let report = run_in_memory(&case, integrator.as_mut(), &RunOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let winch = report
        .summary
        .winch
        .as_ref()
        .expect("a program has a winch");
    let at = &winch.time_at;
    let path = at["path"];
    assert!((path - 12.0).abs() < 1e-9, "path {path}: {at:?}");
    let winchs_own: f64 = at
        .iter()
        .filter(|(k, _)| *k != "path")
        .map(|(_, v)| v)
        .sum();
    assert!((winchs_own - 4.0).abs() < 1e-9, "{at:?}");
}

/// A `table` stage (`t, l` on the stage's own clock, its lengths counted from where the
/// stage starts): 0 -> 10 m over 20 s, a straight line (the natural spline of two
/// samples), so from 200 m the path reaches `until_length = 205` at t = 10 s. The change
/// is found by bisecting the path (to rounding: 1e-9 s), `l` there is 205 m to the
/// servo's and the integrator's error (1e-5 m, as tests/physics/stages.rs), and before
/// it the drum joins the table's 0.5 m/s as the servo's closed form says.
#[test]
fn a_table_stage_runs_its_table_from_its_start_and_ends_at_its_length() {
    let dir = std::env::temp_dir().join(format!("drumline-stage-table-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("payout.csv"), "t,l\n0,0\n20,10\n").unwrap();
    let program = program();
    let text = program.replace(
        "law = \"constant-speed\"\nv0 = 1.0\nuntil_length = 210.0",
        "law = \"table\"\nfile = \"payout.csv\"\nuntil_length = 205.0",
    );
    assert_ne!(text, program);
    let case = drumline::case::parse_in(&text, &[], &dir).unwrap_or_else(|e| panic!("{e}"));
    let mut integrator = integrator_for(Method::Rk45);
    let report = run_in_memory(&case, integrator.as_mut(), &RunOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let prog = &report.summary.program;
    let change = prog[0].end.expect("the table stage ends");
    assert!((change - 10.0).abs() < 1e-9, "the change at {change}");
    let l = prog[1].start_length.unwrap();
    assert!((l - 205.0).abs() < 1e-5, "l at the change {l}");
    let p = report.probes.as_ref().expect("kept");
    let (t, dl) = (p.column("t").unwrap(), p.column("dl").unwrap());
    // The drum starts at rest on a path that runs at 0.5 m/s: the servo (w = 2 rad/s,
    // critically damped) takes the difference back as e = -0.5 t exp(-w t), so
    // l' = 0.5 + e' = 0.5 - 0.5 (1 - w t) exp(-w t). 1e-6 m/s: well above rtol 1e-8 of the speed
    // and the integration's error summed over ~1e3 steps.
    let w = 2.0;
    for time in [0.5, 1.0, 5.0] {
        let k = t.iter().position(|&s| (s - time).abs() < 1e-9).unwrap();
        let want = 0.5 - 0.5 * (1.0 - w * time) * (-w * time).exp();
        assert!(
            (dl[k] - want).abs() < 1e-6,
            "l'({time}) = {} against {want}",
            dl[k]
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
