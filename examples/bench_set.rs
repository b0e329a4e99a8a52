//! The benchmark set of BENCHMARKS.md: every case at its default solver settings with each method,
//! against a cached tight reference (what is measured, and how: docs/verification.md).

#[path = "common/mod.rs"]
mod common;

use drumline::case;
use drumline::config::{Case, Method};
use drumline::model::CableModel;
use drumline::problem::FirstOrderSystem;
use drumline::solver::{integrator_for, Integrator, Recorder, Stats};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A case of the set, its reference method and relative tolerance, whether RK45 is
/// slow on it (axial stability limit), and a shorter duration where the case file's has no
/// converged reference.
struct BenchCase {
    file: &'static str,
    reference: (Method, f64),
    rk45_slow: bool,
    t_end: Option<f64>,
}

const REFERENCES: &[BenchCase] = &[
    BenchCase {
        file: "cases/paper/fig06_payout_nonlinear_gravity.toml",
        reference: (Method::Rk45, 1e-11),
        rk45_slow: false,
        t_end: None,
    },
    BenchCase {
        file: "cases/paper/fig09_payout.toml",
        reference: (Method::Rk45, 1e-11),
        rk45_slow: false,
        t_end: None,
    },
    BenchCase {
        file: "cases/paper/fig10_current_z.toml",
        reference: (Method::Rk45, 1e-11),
        rk45_slow: false,
        t_end: None,
    },
    BenchCase {
        file: "cases/paper/fig13_nonlinear.toml",
        reference: (Method::Rk45, 1e-11),
        rk45_slow: false,
        t_end: None,
    },
    BenchCase {
        file: "cases/paper/fig13_underwater.toml",
        reference: (Method::Rk45, 1e-11),
        rk45_slow: false,
        t_end: None,
    },
    BenchCase {
        file: "cases/stiff/fig06_payout_ea1e6.toml",
        reference: (Method::Rk45, 1e-11),
        rk45_slow: false,
        t_end: None,
    },
    BenchCase {
        file: "cases/stiff/fig06_payout_ea1e8.toml",
        reference: (Method::Rk45, 1e-11),
        rk45_slow: true,
        t_end: None,
    },
    BenchCase {
        file: "cases/stiff/fig06_payout_ea1e10.toml",
        reference: (Method::Rk45, 1e-11),
        rk45_slow: true,
        // From ~0.037 s on perturbations grow tenfold every 4 ms: RK45 at 1e-11 and 1e-12
        // part by 1.44 b at 0.4 s, agree to 1.5e-8 b up to 0.03 s (BENCHMARKS.md).
        t_end: Some(0.03),
    },
    BenchCase {
        file: "cases/ocean/deploy-1000m.toml",
        // BDF orders 3-5 crawl on its undamped axial modes; ESDIRK5 orders 4 and 5 agree
        // to 1e-8 of the end offset at the default rtol.
        reference: (Method::Arkode, 1e-9),
        rk45_slow: true,
        t_end: None,
    },
];

/// `[solver]` keys kept from the case file: everything else takes its default.
const KEPT_SOLVER_KEYS: &[&str] = &["t_end", "max_steps"];

struct Args {
    methods: Vec<Method>,
    cases: Vec<String>,
    sets: Vec<String>,
    skip_slow: bool,
    ref_dir: PathBuf,
}

fn parse_args() -> Args {
    let mut a = Args {
        methods: Method::ALL.to_vec(),
        cases: vec![],
        sets: vec![],
        skip_slow: false,
        ref_dir: PathBuf::from("out/bench-ref"),
    };
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        match k.as_str() {
            "--skip-slow" => a.skip_slow = true,
            _ => {
                let v = it
                    .next()
                    .unwrap_or_else(|| common::refuse(format!("{k} needs a value"), USAGE));
                match k.as_str() {
                    "--methods" => {
                        a.methods = v
                            .split(',')
                            .map(|m| m.parse().unwrap_or_else(|e| common::refuse(e, USAGE)))
                            .collect()
                    }
                    "--cases" => a.cases = v.split(',').map(str::to_string).collect(),
                    "--set" => a.sets.push(v),
                    "--ref-dir" => a.ref_dir = PathBuf::from(v),
                    _ => common::refuse(format!("unknown option {k}"), USAGE),
                }
            }
        }
    }
    a
}

/// The case text with its `[solver]` section reduced to [`KEPT_SOLVER_KEYS`] (and the
/// bench's duration, if it sets one).
fn default_settings(bench: &BenchCase) -> String {
    let path = bench.file;
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut doc: toml_edit::DocumentMut = text.parse().expect("valid TOML");
    if let Some(solver) = doc.get_mut("solver").and_then(|s| s.as_table_like_mut()) {
        let keys: Vec<String> = solver.iter().map(|(k, _)| k.to_string()).collect();
        for k in keys {
            if !KEPT_SOLVER_KEYS.contains(&k.as_str()) {
                solver.remove(&k);
            }
        }
        if let Some(t) = bench.t_end {
            solver.insert("t_end", toml_edit::value(t));
        }
    }
    doc.to_string()
}

/// Displacements of every probe and component at every sample, and the counters.
struct Run {
    t: Vec<f64>,
    /// `channels[k][s]`: channel `k` (probe-major, u v w) at sample `s`.
    channels: Vec<Vec<f64>>,
    stats: Stats,
    wall: f64,
    failure: Option<String>,
}

fn run(case: &Case) -> Run {
    let model = CableModel::new(case).unwrap_or_else(|e| panic!("{e}"));
    let y0 = model.initial_state();
    let mut sys = FirstOrderSystem::new(&model);
    let mut rec = Recorder::default();
    let mut integrator: Box<dyn Integrator> = integrator_for(case.solver.method);
    let start = Instant::now();
    let r = integrator.integrate(
        &mut sys,
        0.0,
        &y0,
        &case.solver,
        case.output.interval,
        &mut rec,
    );
    let wall = start.elapsed().as_secs_f64();
    let nq = sys.nq();
    let mut channels = vec![];
    for p in &case.output.probes {
        for c in 0..3 {
            channels.push(
                rec.y
                    .iter()
                    .map(|y| model.displacement_at(&y[..nq], p.xi)[c])
                    .collect(),
            );
        }
    }
    let (stats, failure) = match r {
        Ok(s) => (s.stats, None),
        Err(e) => (e.stats, Some(e.to_string())),
    };
    Run {
        t: rec.t,
        channels,
        stats,
        wall,
        failure,
    }
}

/// The reference run of a case, from the cache or computed (and cached).
fn reference(bench: &BenchCase, text: &str, dir: &Path) -> (Vec<f64>, Vec<Vec<f64>>) {
    let (method, rtol) = bench.reference;
    let stem = Path::new(bench.file).file_stem().unwrap().to_string_lossy();
    let span = bench.t_end.map_or(String::new(), |t| format!("-t{t}"));
    let path = dir.join(format!("{stem}-{method}-{rtol:e}{span}.json"));
    if let Ok(s) = std::fs::read_to_string(&path) {
        if let Ok(v) = serde_json::from_str::<(Vec<f64>, Vec<Vec<f64>>)>(&s) {
            return v;
        }
    }
    let sets = [
        format!("solver.method=\"{method}\""),
        format!("solver.rtol={rtol:e}"),
        "solver.max_order=5".to_string(),
        "solver.max_steps=100000000".to_string(),
    ];
    let case = case::parse(text, &sets).unwrap_or_else(|e| panic!("{}: {e}", bench.file));
    eprintln!(
        "computing the reference of {} ({method}, rtol {rtol:e}) ...",
        bench.file
    );
    let r = run(&case);
    if let Some(f) = &r.failure {
        panic!("reference of {} failed: {f}", bench.file);
    }
    eprintln!("  done in {:.1} s", r.wall);
    std::fs::create_dir_all(dir).expect("reference directory");
    let v = (r.t, r.channels);
    std::fs::write(&path, serde_json::to_string(&v).unwrap()).expect("write reference");
    v
}

/// The largest difference from the reference over the common samples, in units of the
/// reference's largest displacement (infinite if the run stopped early).
fn error(run: &Run, reference: &(Vec<f64>, Vec<Vec<f64>>)) -> f64 {
    let (t_ref, ch_ref) = reference;
    if run.t.len() < t_ref.len() {
        return f64::INFINITY;
    }
    let amplitude = ch_ref.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = run
        .channels
        .iter()
        .zip(ch_ref)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
        .fold(0.0f64, f64::max);
    diff / amplitude
}

const USAGE: &str =
    "usage: cargo run --release --example bench_set -- [--methods a,b] [--cases substr,...]
    [--set key=value]... [--skip-slow] [--ref-dir DIR]
The benchmark set of BENCHMARKS.md at default solver settings, against cached references
(out/bench-ref/).";

fn main() {
    common::help(USAGE);
    let args = parse_args();
    println!(
        "| case | method | wall [s] | steps | RHS + residual evals | Jacobians | error / amplitude | status |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---|");
    for bench in REFERENCES {
        if !args.cases.is_empty() && !args.cases.iter().any(|c| bench.file.contains(c.as_str())) {
            continue;
        }
        let text = default_settings(bench);
        let reference = reference(bench, &text, &args.ref_dir);
        let stem = Path::new(bench.file).file_stem().unwrap().to_string_lossy();
        for &method in &args.methods {
            if args.skip_slow && method == Method::Rk45 && bench.rk45_slow {
                println!("| {stem} | {method} | | | | | | skipped (slow) |");
                continue;
            }
            let mut sets = vec![format!("solver.method=\"{method}\"")];
            sets.extend(args.sets.iter().cloned());
            let case = case::parse(&text, &sets).unwrap_or_else(|e| panic!("{}: {e}", bench.file));
            let r = run(&case);
            let s = &r.stats;
            println!(
                "| {stem} | {method} | {:.3} | {} | {} | {} | {:.2e} | {} |",
                r.wall,
                s.steps,
                s.rhs_evals + s.residual_evals,
                s.jacobian_evals,
                error(&r, &reference),
                r.failure
                    .as_deref()
                    .map(|f| f.lines().next().unwrap_or("failed").to_string())
                    .unwrap_or_else(|| "ok".into())
            );
        }
    }
}
