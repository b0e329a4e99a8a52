//! What the cost estimate knows of the machinery (compensator friction, a staged drum, a winch
//! start's ringing) against the steps of the shipped cases: within 0.2-1 of it (docs/verification.md).

use drumline::config::{Case, Method};
use drumline::estimate::method_choice;
use drumline::run::{run_in_memory, RunOptions};
use drumline::solver::integrator_for;
use std::path::Path;

fn shipped(file: &str, overrides: &[&str]) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    drumline::case::load(&path, &o).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// Runs the case with its own method (IDA or ARKODE) and checks its steps against the
/// estimate's for that method: between 0.2 and 1 of it (see the module's head).
fn assert_within_the_band(what: &str, case: &Case) {
    let mut integrator = integrator_for(case.solver.method);
    let report = run_in_memory(case, integrator.as_mut(), &RunOptions::default())
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    let e = method_choice::estimate(case);
    let estimated = match case.solver.method {
        Method::Arkode => e.arkode_steps,
        _ => e.ida_steps,
    };
    let measured = report.summary.stats.steps as f64;
    let ratio = measured / estimated;
    assert!(
        (0.2..=1.0).contains(&ratio),
        "{what}: {measured} steps against the estimate's {estimated}: {ratio}"
    );
}

/// The compensator's 500 N of seal friction over `v_f` = 1 cm/s at each stroke reversal:
/// IDA's estimate needs `a / v_f` (the stroke's 0.93 m/s^2 through the gas spring), where
/// the first axial mode alone (6.7 rad/s) put it at 1/8.5 of the steps; ARKODE's the
/// rod's axial mode (24 rad/s), where `a / v_f` put it 4.7x high (36 k against 7,584)
/// and `auto` chose IDA, 2.9x slower. Both methods are run and held to the band, and
/// `auto` now runs ARKODE.
#[test]
fn the_compensators_friction_sets_the_estimate_of_phc_lift() {
    let case = shipped("cases/ocean/phc-lift.toml", &[]);
    assert_eq!(
        case.solver.method,
        Method::Arkode,
        "auto's choice on phc-lift"
    );
    let e = method_choice::estimate(&case);
    assert!(e.need.contains("compensator's friction"), "{}", e.need);
    for method in ["ida", "arkode"] {
        let chosen = format!("solver.method=\"{method}\"");
        let case = shipped("cases/ocean/phc-lift.toml", &[chosen.as_str()]);
        assert_within_the_band(&format!("phc-lift, {method}"), &case);
    }
    // Without friction the need is gone: the estimate falls to the axial mode's.
    let smooth = method_choice::estimate(&shipped(
        "cases/ocean/phc-lift.toml",
        &["vessel.compensator.friction=0"],
    ));
    assert!(!smooth.need.contains("friction"), "{}", smooth.need);
    assert!(smooth.ida_steps < 0.2 * e.ida_steps);
}

/// The staged lift: a profile pay-out (a driven drum, 212 s), a braked hold (to 850 s),
/// then a render and a slack-off with the drum free (sqrt(EA / l (1 / M + 1 / mu)),
/// twice the fixed drum's first axial frequency) for the rest of the run.
#[test]
fn the_program_sets_the_estimate_of_render_recover() {
    let case = shipped("cases/ocean/render-recover.toml", &[]);
    let e = method_choice::estimate(&case);
    assert!(e.need.contains("over the program"), "{}", e.need);
    assert_within_the_band("render-recover", &case);
}

/// constant-tension.toml starts 815 N above its static drum tension, on a rope without
/// axial damping: the step rings the mesh's axial modes through the drum's inertia, and
/// IDA follows them (machinery.rs, `start_ringing_steps`), where the free drum's first
/// axial mode alone put the estimate at 1/3.4 of the steps (53k against 178,405). Over
/// the first 40 s (the 120 s run takes ~30 s of IDA): undamped, and with the segment
/// damping that decays the high modes (85,775 and 13,342 IDA steps, 6.4x apart: the
/// estimate's 180k and 21k, 8.5x).
#[test]
fn the_winch_start_rings_the_mesh_of_constant_tension() {
    for damping in [None, Some("cable.segment_damping_ratio=0.05")] {
        let mut o = vec!["solver.t_end=40", "solver.method=\"ida\""];
        o.extend(damping);
        let case = shipped("cases/ocean/constant-tension.toml", &o);
        let e = method_choice::estimate(&case);
        assert!(e.need.contains("start rings"), "{damping:?}: {}", e.need);
        assert_within_the_band(&format!("constant-tension, {damping:?}"), &case);
    }
}
