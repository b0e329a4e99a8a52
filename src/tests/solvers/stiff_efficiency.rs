//! Issue #3, item 8: on the EA = 1e8 N cases CVODE needs at least 20x fewer RHS evaluations than
//! RK45 for transverse results within 1e-3 b (the settings and why: docs/verification.md).

use crate::config::{Case, Method, Shape, SolverOptions};
use crate::model::CableModel;
use crate::problem::FirstOrderSystem;
use crate::solver::{integrator_for, Recorder, Stats};
use std::path::Path;

/// The criterion: transverse agreement within 1e-3 b.
const ACCURACY_IN_B: f64 = 1e-3;
/// The target ratio of RHS evaluations (RK45 / CVODE).
const TARGET_RATIO: f64 = 20.0;

fn load(file: &str, extra: &[&str]) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases/stiff")
        .join(file);
    let mut sets: Vec<String> = [
        "initial.u=\"static\"",
        "model.elements=16",
        "solver.t_end=0.05",
        "output.interval=1e-3",
        "solver.max_steps=10000000",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    sets.extend(extra.iter().map(|s| s.to_string()));
    crate::case::load(&path, &sets).expect("stiff case loads")
}

/// Transverse midpoint displacement at every sample, and the statistics.
fn run(model: &CableModel, opts: &SolverOptions, interval: f64) -> (Vec<f64>, Stats) {
    let (v, stats) = probes(model, opts, interval);
    (v.iter().map(|p| p[1]).collect(), stats)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Runs RK45 and CVODE (with `cvode_sets` on top of the case) against the reference;
/// returns (RK45 evaluations, CVODE evaluations).
fn measure(file: &str, cvode_sets: &[&str]) -> (u64, u64) {
    let case = load(file, &[]);
    let b = match case.initial.v {
        Shape::Sine { amplitude } | Shape::Linear { amplitude } => amplitude,
        other => panic!("{other:?}"),
    };
    let model = CableModel::new(&case).unwrap();
    let interval = case.output.interval;
    let mut reference = case.solver;
    reference.method = Method::Rk45;
    reference.max_step = 0.0;
    reference.rtol = 1e-10;
    reference.atol_q = (1e-10 * b).into();
    reference.atol_p = (1e-7 * b).into();
    let (ref_mid, _) = run(&model, &reference, interval);

    let mut rk = reference;
    rk.rtol = 1e-4;
    rk.atol_q = (1e-4 * b).into();
    rk.atol_p = (1e-1 * b).into();
    let (rk_mid, rk_stats) = run(&model, &rk, interval);
    let rk_err = max_diff(&rk_mid, &ref_mid) / b;

    let cv_case = load(file, cvode_sets);
    let cv_model = CableModel::new(&cv_case).unwrap();
    let mut cv = cv_case.solver;
    cv.method = Method::Cvode;
    let (cv_mid, cv_stats) = run(&cv_model, &cv, interval);
    let cv_err = max_diff(&cv_mid, &ref_mid) / b;
    eprintln!(
        "{file}: rk45 {} f evals, err {rk_err:.2e} b; cvode {} f evals ({} steps, {} J evals), \
         err {cv_err:.2e} b; ratio {:.1}",
        rk_stats.rhs_evals,
        cv_stats.rhs_evals,
        cv_stats.steps,
        cv_stats.jacobian_evals,
        rk_stats.rhs_evals as f64 / cv_stats.rhs_evals as f64
    );
    assert!(rk_err <= ACCURACY_IN_B, "{file}: rk45 error {rk_err:e} b");
    assert!(cv_err <= ACCURACY_IN_B, "{file}: cvode error {cv_err:e} b");
    (rk_stats.rhs_evals, cv_stats.rhs_evals)
}

fn assert_ratio(file: &str, (rk, cv): (u64, u64)) {
    let ratio = rk as f64 / cv as f64;
    assert!(
        ratio >= TARGET_RATIO,
        "{file}: RK45 {rk} / CVODE {cv} RHS evaluations = {ratio:.1} < {TARGET_RATIO}"
    );
}

/// BDF2, rtol 1e-5, atol_q 1e-8 m, atol_p 1e-5 m/s, max_step 4e-6 s (docs/verification.md).
const FIG06_CVODE: [&str; 5] = [
    "solver.max_order=2",
    "solver.rtol=1e-5",
    "solver.atol_q=1e-8",
    "solver.atol_p=1e-5",
    "solver.max_step=4e-6",
];

#[test]
fn fig06_payout_ea1e8_cvode_needs_20x_fewer_rhs() {
    let file = "fig06_payout_ea1e8.toml";
    assert_ratio(file, measure(file, &FIG06_CVODE));
}

#[test]
fn fig06_retract_ea1e8_cvode_needs_20x_fewer_rhs() {
    let file = "fig06_retract_ea1e8.toml";
    assert_ratio(file, measure(file, &FIG06_CVODE));
}

#[test]
fn fig09_payout_ea1e8_cvode_needs_20x_fewer_rhs() {
    // The free end does not stretch the cable: the transverse motion is the slow pendulum,
    // no step cap is needed.
    let file = "fig09_payout_ea1e8.toml";
    let sets = [
        "solver.max_order=2",
        "solver.rtol=1e-6",
        "solver.atol_q=1e-8",
        "solver.atol_p=1e-5",
    ];
    assert_ratio(file, measure(file, &sets));
}

/// The transverse displacement at the quarter points and the midpoint, per sample.
fn probes(model: &CableModel, opts: &SolverOptions, interval: f64) -> (Vec<[f64; 3]>, Stats) {
    let y0 = model.initial_state();
    let mut sys = FirstOrderSystem::new(model);
    let mut rec = Recorder::default();
    let sol = integrator_for(opts.method)
        .integrate(&mut sys, 0.0, &y0, opts, interval, &mut rec)
        .unwrap_or_else(|e| panic!("{:?} failed: {e}", opts.method));
    let nq = sys.nq();
    let v = rec
        .y
        .iter()
        .map(|y| [0.25, 0.5, 0.75].map(|s| model.displacement_at(&y[..nq], s)[1]))
        .collect();
    (v, sol.stats)
}

fn largest_difference(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| (0..3).map(move |k| (x[k] - y[k]).abs()))
        .fold(0.0, f64::max)
}

/// Issue 17's undamped stiff target on the 48-element EA = 1e8 pay-out, at its default
/// settings (`auto`: ARKODE at `STRETCHED_ARKODE_RTOL`, the stretched class's tolerance),
/// over the first 0.05 s (the whole 0.25 s: BENCHMARKS.md, "The stretched class"): within
/// the target's 2e-3 b of a tight RK45 reference at the three probes, at least as accurate
/// as IDA at the case's default rtol with fewer evaluations, and at 20x fewer evaluations
/// than RK45 at its default. Measured: ARKODE 31,935 evaluations, 8.0e-5 b; IDA 92,921,
/// 3.9e-4 b; RK45 994,280 (31x).
#[test]
fn the_stretched_class_default_meets_the_undamped_stiff_target() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/stiff/fig06_payout_ea1e8_n48.toml");
    let case = crate::case::load(&path, &["solver.t_end=0.05".to_string()]).unwrap();
    assert_eq!(case.solver.method, Method::Arkode);
    assert_eq!(
        case.solver.rtol,
        crate::estimate::method_choice::STRETCHED_ARKODE_RTOL
    );
    let b = match case.initial.v {
        Shape::Sine { amplitude } => amplitude,
        other => panic!("{other:?}"),
    };
    let model = CableModel::new(&case).unwrap();
    let interval = case.output.interval;
    let named = |m: Method| {
        crate::estimate::settings::with_method(&case, Some(m))
            .unwrap()
            .solver
    };
    // The reference: RK45, whose step is bound by its stability limit, at rtol 1e-10 (its
    // default 1e-6 is already within 4e-11 b of it).
    let mut reference = named(Method::Rk45);
    reference.rtol = 1e-10;
    reference.max_steps = 100_000_000;
    let (exact, _) = probes(&model, &reference, interval);
    let (auto, auto_stats) = probes(&model, &case.solver, interval);
    let ida_opts = named(Method::Ida);
    assert_eq!(
        ida_opts.rtol, 1e-6,
        "a named method runs at the case's default"
    );
    let (ida, ida_stats) = probes(&model, &ida_opts, interval);
    let (_, rk_stats) = probes(&model, &named(Method::Rk45), interval);
    let (auto_err, ida_err) = (
        largest_difference(&auto, &exact) / b,
        largest_difference(&ida, &exact) / b,
    );
    let evals = |s: &Stats| (s.rhs_evals + s.residual_evals) as f64;
    eprintln!(
        "auto (arkode 1e-3): {} evaluations, {auto_err:.2e} b; ida 1e-6: {}, {ida_err:.2e} b; \
         rk45: {}",
        evals(&auto_stats),
        evals(&ida_stats),
        evals(&rk_stats)
    );
    assert!(auto_err <= 2e-3, "auto's error {auto_err:e} b");
    assert!(
        auto_err <= ida_err,
        "auto {auto_err:e} b, ida {ida_err:e} b"
    );
    assert!(evals(&auto_stats) < evals(&ida_stats));
    assert!(
        evals(&rk_stats) >= TARGET_RATIO * evals(&auto_stats),
        "RK45 {} against auto's {}",
        evals(&rk_stats),
        evals(&auto_stats)
    );
}
