//! The cost of the sea's sheave motion in the right-hand side (issue 19; what is timed:
//! docs/verification.md; numbers in BENCHMARKS.md, "Sea states: the cost of D''").

#[path = "common/mod.rs"]
mod common;

use drumline::model::vessel::VesselMotion;
use drumline::model::CableModel;
use drumline::problem::SecondOrderProblem;
use std::hint::black_box;
use std::time::Instant;

/// Seconds per call of `f`, over at least 0.3 s.
fn per_call(f: &mut dyn FnMut(f64)) -> f64 {
    let mut calls = 0u64;
    let start = Instant::now();
    while start.elapsed().as_secs_f64() < 0.3 {
        for k in 0..1000 {
            f(100.0 + 0.0137 * k as f64);
        }
        calls += 1000;
    }
    start.elapsed().as_secs_f64() / calls as f64
}

const USAGE: &str = "usage: cargo run --release --example sea_bench
The cost of the sea's sheave motion in the right-hand side (cases/ocean/lift-jonswap.toml).";

fn main() {
    common::help(USAGE);
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ocean/lift-jonswap.toml");
    let case = drumline::case::load(&path, &["model.elements=20".into()]).expect("the case loads");
    let model = CableModel::new(&case).expect("the model builds");
    let y = model.initial_state();
    let nq = model.nq();
    let (q, p) = y.split_at(nq);
    let mut h = vec![0.0; nq];
    let rhs = per_call(&mut |t| model.forces(black_box(t), q, p, &mut h));
    let sampled = model.vessel().clone();
    let exact = VesselMotion::new(&case.vessel);
    let tab = per_call(&mut |t| {
        black_box(sampled.at(black_box(t)));
    });
    let sum = per_call(&mut |t| {
        black_box(exact.at(black_box(t)));
    });
    println!("20-element RHS (forces): {:.2} us", rhs * 1e6);
    println!(
        "sampled D, D', D'': {:.3} us ({:.1} % of the RHS)",
        tab * 1e6,
        100.0 * tab / rhs
    );
    println!(
        "exact sum of the sinusoids: {:.2} us ({:.0} % of the RHS)",
        sum * 1e6,
        100.0 * sum / rhs
    );
}
