//! What the cost estimate knows of the machinery (compensator friction, a staged drum) against
//! IDA's steps on the two shipped cases: within 0.2-1 of the estimate (docs/verification.md).

use drumline::config::Case;
use drumline::estimate::method_choice;
use drumline::run::{run_in_memory, RunOptions};
use drumline::solver::integrator_for;
use std::path::Path;

fn shipped(file: &str, overrides: &[&str]) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    drumline::case::load(&path, &o).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// The steps of the case's own method over its run, against the estimate's.
fn measured_and_estimated(case: &Case) -> (f64, f64) {
    let mut integrator = integrator_for(case.solver.method);
    let report = run_in_memory(case, integrator.as_mut(), &RunOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let e = method_choice::estimate(case);
    (report.summary.stats.steps as f64, e.ida_steps)
}

/// The compensator's 500 N of seal friction over `v_f` = 1 cm/s at each stroke reversal:
/// the estimate needs `a / v_f` (the stroke's 0.93 m/s^2 through the gas spring), where
/// the first axial mode alone (6.7 rad/s) put it at 1/8.5 of the steps.
#[test]
fn the_compensators_friction_sets_the_estimate_of_phc_lift() {
    let case = shipped("cases/ocean/phc-lift.toml", &[]);
    let e = method_choice::estimate(&case);
    assert!(e.need.contains("compensator's friction"), "{}", e.need);
    let (measured, estimated) = measured_and_estimated(&case);
    let ratio = measured / estimated;
    assert!(
        (0.2..=1.0).contains(&ratio),
        "phc-lift: {measured} steps against the estimate's {estimated}: {ratio}"
    );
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
    let (measured, estimated) = measured_and_estimated(&case);
    let ratio = measured / estimated;
    assert!(
        (0.2..=1.0).contains(&ratio),
        "render-recover: {measured} steps against the estimate's {estimated}: {ratio}"
    );
}
