//! Programs of length stages alone: a prescribed `l(t)`, each stage's law from where the
//! previous one left the length, against the same laws written alone.

use super::stages::{column, package, probes, run};
use crate::config::{Method, Motion};
use crate::model::motion::{AxialMotion, AxialState};
use crate::model::profile::Profile;

/// Pay out at 1 m/s to 210 m, hold until 15 s, recover with a profile to 205 m.
pub(super) const PAYOUT_HOLD_RECOVER: &str =
    "[[motion.stage]]\nlaw = \"constant-speed\"\nv0 = 1.0\n\
    until_length = 210.0\n\
    [[motion.stage]]\nlaw = \"fixed\"\nuntil_time = 15.0\n\
    [[motion.stage]]\nlaw = \"profile\"\nv0 = -0.5\nmax_accel = 0.5\nmax_jerk = 0.5\n\
    until_length = 205.0\n";

/// The recovery's profile from 210 m, as a single law would run it.
fn recovery() -> Motion {
    Motion::Profile {
        v0: -0.5,
        max_accel: 0.5,
        max_jerk: 0.5,
        target_length: Some(205.0),
    }
}

fn held(l: f64) -> AxialState {
    AxialState {
        l,
        dl: 0.0,
        ddl: 0.0,
    }
}

fn parse(text: &str) -> crate::config::Case {
    crate::case::parse(text, &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// The program's `l, l', l''` are each stage's law alone, from the stage's start, at
/// every time, and the stages start where the reader says (exact: closed forms).
///
/// Tolerance 1e-9: the same closed forms, evaluated at `t - t0` instead of `t`; they
/// differ by the rounding of `t - t0` (1e-16 x 40 s) times the speeds (<= 1 m/s) and the
/// profile's jerk, far below it.
#[test]
fn a_length_program_is_its_stages_laws_one_after_the_other() {
    let case = parse(&package(PAYOUT_HOLD_RECOVER, 40.0, ""));
    assert!(case.stages.is_empty(), "no winch unknowns");
    let Motion::Program(p) = &case.motion else {
        panic!("a program: {:?}", case.motion)
    };
    let stop = Profile::new(210.0, -0.5, 0.5, 0.5, Some(205.0)).stop_time();
    let starts = vec![
        (0.0, 200.0),
        (10.0, 210.0),
        (15.0, 210.0),
        (15.0 + stop, 205.0),
    ];
    assert_eq!(p.starts, starts);
    // `check` prints it as a tension program's: one row a stage.
    let table = crate::case::describe_sea_and_winch(&case);
    for row in [
        "constant-speed 1 m/s",
        "l = 210 m",
        "fixed",
        "t = 15 s",
        "l = 205 m",
    ] {
        assert!(table.contains(row), "{row} not in\n{table}");
    }
    let program = AxialMotion::new(case.cable.length, case.motion.clone());
    let payout = AxialMotion::new(200.0, Motion::ConstantSpeed { v0: 1.0 });
    let recover = AxialMotion::new(210.0, recovery());
    let expected = |t: f64| match t {
        t if t < 10.0 => payout.at(t),
        t if t < 15.0 => held(210.0),
        t if t < 15.0 + stop => recover.at(t - 15.0),
        _ => held(205.0),
    };
    let times = (0..=4000)
        .map(|k| k as f64 * 0.01)
        .chain(starts.iter().map(|s| s.0));
    for t in times {
        let (a, b) = (program.at(t), expected(t));
        for (x, y, name) in [(a.l, b.l, "l"), (a.dl, b.dl, "l'"), (a.ddl, b.ddl, "l''")] {
            assert!((x - y).abs() < 1e-9, "{name}({t}) = {x}, the law's {y}");
        }
    }
    // The recovery starts and stops at rest: l, l', l'' continuous at 15 s and at its
    // stop (the profile's jerk limit), l continuous at 10 s (the pay-out's speed drops).
    for &(t0, l0) in &starts[1..] {
        let before = program.at(t0 - 1e-9);
        assert!((before.l - l0).abs() < 1e-8, "l jumps at {t0}");
    }
    for t0 in [15.0, 15.0 + stop] {
        let (a, b) = (program.at(t0 - 1e-9), program.at(t0));
        assert!((a.dl - b.dl).abs() < 1e-8 && (a.ddl - b.ddl).abs() < 1e-8);
    }
}

/// A table stage ends where its path first reaches its length: the table crossing
/// search (motion.rs `first_table_time`). A linear table is its own natural spline, so
/// from 205 m at 0.5 m/s the path reaches 212 m at 14 s of the stage's clock, and the
/// bisection finds it to rounding (1e-9 s allows 1e-16 relative over 100 bisections).
#[test]
fn a_table_stage_ends_at_its_tables_crossing() {
    let dir = std::env::temp_dir().join(format!("drumline-length-program-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rows: String = (0..=60)
        .map(|k| format!("{},{}\n", k, 0.5 * k as f64))
        .collect();
    std::fs::write(dir.join("ramp.csv"), format!("t,l\n{rows}")).unwrap();
    let stages = "[[motion.stage]]\nlaw = \"constant-speed\"\nv0 = 1.0\nuntil_length = 205.0\n\
        [[motion.stage]]\nlaw = \"table\"\nfile = \"ramp.csv\"\nuntil_length = 212.0\n";
    let case = crate::case::parse_in(&package(stages, 30.0, ""), &[], &dir)
        .unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).ok();
    let Motion::Program(p) = &case.motion else {
        panic!("a program")
    };
    assert_eq!(p.starts[1], (5.0, 205.0));
    let (t_end, l_end) = p.starts[2];
    assert!(
        (t_end - 19.0).abs() < 1e-9,
        "the table's crossing at {t_end} s"
    );
    assert_eq!(l_end, 212.0);
    let program = AxialMotion::new(case.cable.length, case.motion.clone());
    // On the table: 205 m + 0.5 m/s from the stage's start (the spline of a line is the
    // line, to rounding of its solve).
    let s = program.at(12.0);
    assert!(
        (s.l - 208.5).abs() < 1e-9 && (s.dl - 0.5).abs() < 1e-9,
        "{s:?}"
    );
    assert_eq!(program.at(25.0), held(212.0));
}

/// Two programs and the single laws with the same `l(t)`: a constant-speed pay-out split
/// into two stages at 2 s, and a profile to 205 m followed by a hold (the profile law with
/// that target holds there too). The runs' drum tensions agree to the integrators'
/// tolerance, with IDA and with rk45, and the programs cost the same steps.
///
/// Tolerance: each pair integrates the same equations, whose `l(t)` differ by the
/// rounding of `t - t0` (1e-14 m); each run is within its error control, `rtol` relative
/// per step, of the exact drum tension, and their difference is at most the sum of the
/// two global errors, each bounded by `rtol |N|` times the number of steps between
/// samples (about 10 at the 0.01 s grid): `2 x 10 rtol max|N|`. Steps within 5 %.
#[test]
fn length_programs_run_as_the_single_laws() {
    let profile = "law = \"profile\"\nv0 = 1.0\nmax_accel = 0.5\nmax_jerk = 0.5\n";
    let pairs = [
        (
            "[[motion.stage]]\nlaw = \"constant-speed\"\nv0 = 1.0\nuntil_time = 2.0\n\
             [[motion.stage]]\nlaw = \"constant-speed\"\nv0 = 1.0\n"
                .to_string(),
            "law = \"constant-speed\"\nv0 = 1.0\n".to_string(),
            4.0,
        ),
        (
            format!(
                "[[motion.stage]]\n{profile}until_length = 205.0\n\
                 [[motion.stage]]\nlaw = \"fixed\"\nuntil_time = 9.0\n"
            ),
            format!("{profile}target_length = 205.0\n"),
            10.0,
        ),
    ];
    for (stages, single, t_end) in &pairs {
        for method in [Method::Ida, Method::Rk45] {
            let (case, program) = run(&package(stages, *t_end, ""), method);
            let (_, alone) = run(&package(single, *t_end, ""), method);
            let (a, b) = (probes(&program), probes(&alone));
            let (na, nb) = (column(a, "N@0"), column(b, "N@0"));
            assert_eq!(na.len(), nb.len());
            let largest = nb.iter().fold(0.0_f64, |m, n| m.max(n.abs()));
            let bound = 2.0 * 10.0 * case.solver.rtol * largest;
            for (k, (x, y)) in na.iter().zip(nb).enumerate() {
                assert!(
                    (x - y).abs() <= bound,
                    "{method:?}: N(0) {x} vs {y} at sample {k}"
                );
            }
            let (sa, sb) = (program.summary.stats.steps, alone.summary.stats.steps);
            assert!(
                sa.abs_diff(sb) * 20 <= sb,
                "{method:?}: {sa} steps against the law's {sb}"
            );
        }
    }
}

/// summary.json has each stage's start, start length and end, known before the run: a
/// profile to 205 m ends at its stop time (closed form), a recovery at its `until_time`;
/// the run's `l` is the program's (held after the last stage).
#[test]
fn a_program_reports_its_stages_in_the_summary() {
    let (a, j) = (0.5, 0.5);
    let stages = format!(
        "[[motion.stage]]\nlaw = \"profile\"\nv0 = 1.0\nmax_accel = {a}\nmax_jerk = {j}\n\
         until_length = 205.0\n\
         [[motion.stage]]\nlaw = \"constant-speed\"\nv0 = -1.0\nuntil_time = 12.0\n"
    );
    let stop = Profile::new(200.0, 1.0, a, j, Some(205.0)).stop_time();
    let (_, report) = run(&package(&stages, 14.0, ""), Method::Rk45);
    let prog = &report.summary.program;
    assert_eq!(prog.len(), 2);
    assert_eq!(
        (prog[0].start, prog[0].start_length),
        (Some(0.0), Some(200.0))
    );
    assert_eq!(prog[0].end, Some(stop));
    assert_eq!(
        (prog[1].start, prog[1].start_length),
        (Some(stop), Some(205.0))
    );
    assert_eq!(prog[1].end, Some(12.0));
    // The run's own l at the end: 205 m less 1 m/s from the stop to 12 s, then held.
    let l = column(probes(&report), "l");
    let expected = 205.0 - (12.0 - stop);
    assert!(
        (l[l.len() - 1] - expected).abs() < 1e-9,
        "{}",
        l[l.len() - 1]
    );
}
