//! Stiff-case benchmark and accuracy study against a tight RK45 reference (issue #3, item 9; the
//! modes: docs/verification.md; numbers in BENCHMARKS.md).

#[path = "common/mod.rs"]
mod common;

use drumline::config::{Case, Method, Shape, SolverOptions};
use drumline::model::CableModel;
use drumline::problem::FirstOrderSystem;
use drumline::solver::{integrator_for, Integrator, Recorder, Stats};
use std::path::PathBuf;
use std::time::Instant;

struct Args {
    mode: String,
    case: PathBuf,
    sets: Vec<String>,
    xi: f64,
    rtols: Vec<f64>,
    orders: Vec<u32>,
    reps: usize,
    methods: Vec<Method>,
    /// Absolute tolerances for the study (empty: derived from rtol, see `tolerances`).
    atol_q: Vec<f64>,
    atol_p: Vec<f64>,
    /// Overrides for the traced run only (`trace` mode).
    psets: Vec<String>,
}

fn list<T: std::str::FromStr>(s: &str) -> Vec<T> {
    s.split(',').filter_map(|x| x.trim().parse().ok()).collect()
}

fn parse_args() -> Args {
    let mut it = std::env::args().skip(1);
    let usage = USAGE;
    let mode = it
        .next()
        .unwrap_or_else(|| common::refuse("no MODE", usage));
    let case = PathBuf::from(
        it.next()
            .unwrap_or_else(|| common::refuse("no CASE.toml", usage)),
    );
    let mut a = Args {
        mode,
        case,
        sets: vec![],
        xi: 0.5,
        rtols: vec![1e-4, 1e-5, 1e-6, 1e-7],
        orders: vec![2, 3, 4, 5],
        reps: 5,
        methods: vec![Method::Rk45, Method::Cvode, Method::Ida],
        atol_q: vec![],
        atol_p: vec![],
        psets: vec![],
    };
    while let Some(flag) = it.next() {
        let v = it
            .next()
            .unwrap_or_else(|| common::refuse(format!("{flag} needs a value"), usage));
        match flag.as_str() {
            "--set" => a.sets.push(v),
            "--pset" => a.psets.push(v),
            "--xi" => a.xi = v.parse().expect("--xi"),
            "--rtols" => a.rtols = list(&v),
            "--orders" => a.orders = list(&v),
            "--atol-q" => a.atol_q = list(&v),
            "--atol-p" => a.atol_p = list(&v),
            "--reps" => a.reps = v.parse().expect("--reps"),
            "--methods" => {
                a.methods = v
                    .split(',')
                    .map(|m| match m {
                        "rk45" => Method::Rk45,
                        "cvode" => Method::Cvode,
                        "ida" => Method::Ida,
                        _ => common::refuse(format!("unknown method {m}"), usage),
                    })
                    .collect()
            }
            _ => common::refuse(format!("unknown option {flag}"), usage),
        }
    }
    a
}

/// One run: the transverse probe history, the statistics, the wall time, a failure.
struct RunResult {
    probe: Vec<f64>,
    stats: Stats,
    wall: f64,
    failure: Option<String>,
}

fn run(model: &CableModel, opts: &SolverOptions, interval: f64, xi: f64) -> RunResult {
    let y0 = model.initial_state();
    let mut sys = FirstOrderSystem::new(model);
    let mut rec = Recorder::default();
    let mut integrator: Box<dyn Integrator> = integrator_for(opts.method);
    let start = Instant::now();
    let r = integrator.integrate(&mut sys, 0.0, &y0, opts, interval, &mut rec);
    let wall = start.elapsed().as_secs_f64();
    let nq = sys.nq();
    let probe = rec
        .y
        .iter()
        .map(|y| model.displacement_at(&y[..nq], xi)[1])
        .collect();
    match r {
        Ok(s) => RunResult {
            probe,
            stats: s.stats,
            wall,
            failure: None,
        },
        Err(e) => RunResult {
            probe,
            stats: e.stats,
            wall,
            failure: Some(e.to_string()),
        },
    }
}

/// The largest probe difference from the reference, over the common samples, in units of b
/// (infinite when the run stopped early).
fn error_in_b(r: &RunResult, reference: &[f64], b: f64) -> f64 {
    if r.probe.len() < reference.len() {
        return f64::INFINITY;
    }
    r.probe
        .iter()
        .zip(reference)
        .map(|(a, c)| (a - c).abs())
        .fold(0.0, f64::max)
        / b
}

/// The amplitude of the transverse initial shape (the paper's `b`).
fn amplitude(case: &Case) -> f64 {
    match case.initial.v {
        Shape::Sine { amplitude } | Shape::Linear { amplitude } => amplitude,
        other => panic!("initial.v = {other:?} has no amplitude b"),
    }
}

/// Absolute tolerances that go with a relative tolerance: displacements to `rtol b`,
/// velocities to `rtol b omega` with omega = 1e3 rad/s (the transverse mode of the stiff
/// Fig. 6 case is ~730 rad/s), so the absolute floor never dominates the b-scale signal.
fn tolerances(opts: &mut SolverOptions, rtol: f64, b: f64) {
    opts.rtol = rtol;
    opts.atol_q = (rtol * b).into();
    opts.atol_p = (rtol * b * 1e3).into();
}

fn stats_evals(s: &Stats) -> u64 {
    s.rhs_evals + s.residual_evals
}

fn print_header() {
    println!(
        "{:<34} {:>10} {:>10} {:>9} {:>7} {:>10}",
        "run", "wall [ms]", "f evals", "steps", "J evals", "err / b"
    );
}

fn print_row(name: &str, r: &RunResult, err: f64) {
    println!(
        "{name:<34} {:>10.2} {:>10} {:>9} {:>7} {err:>10.2e}{}",
        r.wall * 1e3,
        stats_evals(&r.stats),
        r.stats.steps,
        r.stats.jacobian_evals,
        r.failure
            .as_ref()
            .map(|e| format!("  FAILED: {}", e.lines().next().unwrap_or("")))
            .unwrap_or_default()
    );
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

const USAGE: &str =
    "usage: cargo run --release --example stiff_bench -- study|grid|once|wall CASE.toml
    [--set KEY=VALUE]... [--xi 0.5] [--rtols 1e-5,1e-6] [--orders 2,3,4,5] [--reps 5]
    [--methods rk45,cvode,ida]
Stiff-case benchmark and accuracy study against a tight RK45 reference (BENCHMARKS.md).";

fn main() {
    common::help(USAGE);
    let args = parse_args();
    let case =
        drumline::case::load(&args.case, &args.sets).unwrap_or_else(|e| common::refuse(e, USAGE));
    let model = CableModel::new(&case).unwrap_or_else(|e| panic!("{e}"));
    let b = amplitude(&case);
    let interval = case.output.interval;
    println!(
        "{}: {} elements, EA = {:e} N, t_end = {} s, samples every {} s, xi = {}, SUNDIALS {}",
        case.title,
        case.model.elements,
        case.cable.axial_stiffness,
        case.solver.t_end,
        interval,
        args.xi,
        drumline::sundials::version::linked()
    );
    if args.mode == "once" {
        // One run at the case's settings, no reference (for callgrind instruction counts).
        let r = run(&model, &case.solver, interval, args.xi);
        print_header();
        print_row(
            &format!("{:?} (no reference)", case.solver.method),
            &r,
            f64::NAN,
        );
        return;
    }
    // Reference: RK45 far tighter than any run compared with it (its own error at rtol
    // 1e-11 is ~1e-9 b or less, three decades below the 1e-3 b criterion).
    let mut ref_opts = case.solver;
    ref_opts.method = Method::Rk45;
    ref_opts.max_steps = u64::MAX / 2;
    tolerances(&mut ref_opts, 1e-11, b);
    let reference = run(&model, &ref_opts, interval, args.xi);
    assert!(reference.failure.is_none(), "reference failed");
    println!(
        "reference rk45 rtol 1e-11: {} f evals, {:.2} s",
        reference.stats.rhs_evals, reference.wall
    );
    print_header();
    match args.mode.as_str() {
        "study" => {
            for &rtol in &args.rtols {
                let mut o = case.solver;
                o.method = Method::Rk45;
                o.max_steps = u64::MAX / 2;
                tolerances(&mut o, rtol, b);
                let r = run(&model, &o, interval, args.xi);
                print_row(
                    &format!("rk45 rtol {rtol:e}"),
                    &r,
                    error_in_b(&r, &reference.probe, b),
                );
            }
            for stab in [false, true] {
                for &order in &args.orders {
                    for &rtol in &args.rtols {
                        let mut o = case.solver;
                        o.method = Method::Cvode;
                        o.max_order = order;
                        o.stab_lim_det = stab;
                        tolerances(&mut o, rtol, b);
                        let r = run(&model, &o, interval, args.xi);
                        let name = format!("cvode q<={order} sld={} rtol {rtol:e}", stab as u8);
                        print_row(&name, &r, error_in_b(&r, &reference.probe, b));
                    }
                }
            }
        }
        "grid" => {
            // CVODE at every (order, rtol, atol_q, atol_p); stab_lim_det as in the case.
            for &order in &args.orders {
                for &rtol in &args.rtols {
                    for &aq in &args.atol_q {
                        for &ap in &args.atol_p {
                            let mut o = case.solver;
                            o.method = Method::Cvode;
                            o.max_order = order;
                            o.rtol = rtol;
                            o.atol_q = (aq).into();
                            o.atol_p = (ap).into();
                            let r = run(&model, &o, interval, args.xi);
                            let name = format!("cvode q<={order} {rtol:.0e} {aq:.0e} {ap:.0e}");
                            print_row(&name, &r, error_in_b(&r, &reference.probe, b));
                        }
                    }
                }
            }
        }
        "trace" => {
            // The case's own [solver] settings: the probe error / b at every sample; the
            // traced run's case takes the `--pset` overrides too (e.g. a perturbed initial
            // amplitude, to measure how the dynamics amplifies a perturbation).
            let mut sets = args.sets.clone();
            sets.extend(args.psets.iter().cloned());
            let pcase = drumline::case::load(&args.case, &sets).unwrap_or_else(|e| panic!("{e}"));
            let pmodel = CableModel::new(&pcase).unwrap_or_else(|e| panic!("{e}"));
            let r = run(&pmodel, &pcase.solver, interval, args.xi);
            print_row("case settings", &r, error_in_b(&r, &reference.probe, b));
            for (k, (a, c)) in r.probe.iter().zip(&reference.probe).enumerate() {
                println!(
                    "{:.5} {:+.3e} {:+.3e}",
                    k as f64 * interval,
                    (a - c) / b,
                    c / b
                );
            }
        }
        "wall" => {
            for &method in &args.methods {
                let mut o = case.solver;
                o.method = method;
                let warm = run(&model, &o, interval, args.xi);
                let walls: Vec<f64> = (0..args.reps)
                    .map(|_| run(&model, &o, interval, args.xi).wall)
                    .collect();
                let med = median(walls);
                let r = RunResult { wall: med, ..warm };
                let name = format!("{method:?} (median of {})", args.reps);
                print_row(&name, &r, error_in_b(&r, &reference.probe, b));
            }
        }
        m => common::refuse(format!("unknown mode {m}"), USAGE),
    }
}
