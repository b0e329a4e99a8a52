//! Cost of one step's building blocks per element (issue 8, item 3; what is timed:
//! docs/verification.md; numbers in BENCHMARKS.md, "RHS and step cost"). Nothing is asserted.

#[path = "common/mod.rs"]
mod common;

use drumline::case;
use drumline::problem::FirstOrderSystem;
use drumline::solver::OdeNewton;
use std::hint::black_box;
use std::time::Instant;

/// The paper's cable in 3-D (Fig. 10's data), with the sections a configuration adds.
fn case_text(end_and_motion: &str, fluid: &str) -> String {
    format!(
        r#"
title = "rhs_bench"
[cable]
length = 0.5
mass_per_length = 1.0
axial_stiffness = 1.0e4
diameter = 0.01
{end_and_motion}
[tension]
model = "gravity"
gravity = 9.81
[model]
dimension = 3
strain = "nonlinear"
elements = 16
[initial]
v = {{ shape = "sine", amplitude = 0.05 }}
u = {{ shape = "tension-consistent" }}
w = {{ shape = "zero" }}
{fluid}
[solver]
method = "rk45"
rtol = 1e-8
atol = 1e-10
t_end = 0.1
[output]
interval = 1e-3
probes = [0.5]
"#
    )
}

const FIXED: &str = "[end]\ncondition = \"fixed\"\nweight = 100.0\n[motion]\nlaw = \"fixed\"";
const PAYOUT: &str =
    "[end]\ncondition = \"free\"\nweight = 100.0\n[motion]\nlaw = \"constant-speed\"\nv0 = 1.0";
const WEBSTER: &str = "[fluid]\ndensity = 1025.0\nviscosity = 1.08e-3\n\
                       current = [0.0, 0.0, 0.5]\ncoefficients = \"webster\"";

struct Config {
    name: &'static str,
    end_and_motion: &'static str,
    fluid: &'static str,
}

const CONFIGS: [Config; 4] = [
    Config {
        name: "3-D nonlinear, fixed ends, constant length, no fluid",
        end_and_motion: FIXED,
        fluid: "",
    },
    Config {
        name: "3-D nonlinear, fixed ends, constant length, Webster fluid, current 0.5 m/s",
        end_and_motion: FIXED,
        fluid: WEBSTER,
    },
    Config {
        name: "3-D nonlinear, free end (10.19 kg), pay-out 1 m/s, no fluid",
        end_and_motion: PAYOUT,
        fluid: "",
    },
    Config {
        name: "3-D nonlinear, free end (10.19 kg), pay-out 1 m/s, Webster fluid",
        end_and_motion: PAYOUT,
        fluid: WEBSTER,
    },
];

/// Seconds per call: the fastest of many short batches (each at least 1 ms, `min_s` in
/// all). The machine is shared: a short batch often runs on an otherwise idle core, and
/// the minimum is the cost of the code rather than of the load. With `calls > 0`, exactly
/// that many calls and no timing (for `valgrind --tool=callgrind`).
fn time_per_call(min_s: f64, calls: u64, f: &mut dyn FnMut()) -> f64 {
    if calls > 0 {
        for _ in 0..calls {
            f();
        }
        return f64::NAN;
    }
    let mut reps = 1u64;
    loop {
        let t0 = Instant::now();
        for _ in 0..reps {
            f();
        }
        if t0.elapsed().as_secs_f64() >= 1e-3 {
            break;
        }
        reps *= 2;
    }
    let start = Instant::now();
    let mut best = f64::INFINITY;
    let mut batches = 0;
    while batches < 5 || start.elapsed().as_secs_f64() < min_s {
        let t0 = Instant::now();
        for _ in 0..reps {
            f();
        }
        best = best.min(t0.elapsed().as_secs_f64() / reps as f64);
        batches += 1;
    }
    best
}

/// The initial shapes plus rates from 0.001 to 2 m/s that vary along the cable.
fn bench_state(sys: &FirstOrderSystem, y0: &[f64]) -> Vec<f64> {
    let nq = sys.nq();
    let mut y = y0.to_vec();
    for i in 0..nq {
        let s = (i as f64 + 0.5) / nq as f64;
        let comp = i % 3;
        // Axial rates are small (tangential Reynolds numbers in Webster's power law),
        // transverse ones up to 2 m/s (normal drag on its plateau and power law).
        let amp = [0.005, 2.0, 0.3][comp];
        y[nq + i] = amp * (std::f64::consts::PI * (comp as f64 + 1.0) * s).sin() + 0.001;
        if comp == 2 {
            y[i] += 0.01 * (2.0 * std::f64::consts::PI * s).sin();
        }
    }
    y
}

const USAGE: &str =
    "usage: cargo run --release --example rhs_bench -- [--sizes 16,64,256,1024,4096] [--min-ms 200]
    [--configs 0,1,2,3] [--parts rhs,setup,solve] [--calls 0]
Cost of one step's building blocks (rhs, setup, solve) per element, in ns.";

fn main() {
    common::help(USAGE);
    let mut sizes = vec![16usize, 64, 256, 1024, 4096];
    let mut min_ms = 200.0;
    let mut configs: Vec<usize> = (0..CONFIGS.len()).collect();
    let mut parts = "rhs,setup,solve".to_string();
    let mut calls = 0u64;
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let value = args
            .next()
            .unwrap_or_else(|| common::refuse(format!("{flag} needs a value"), USAGE));
        match flag.as_str() {
            "--sizes" => {
                sizes = value
                    .split(',')
                    .map(|s| s.trim().parse().unwrap())
                    .collect()
            }
            "--min-ms" => min_ms = value.parse().expect("--min-ms"),
            // For profiling one configuration or one part at a time.
            "--configs" => {
                configs = value
                    .split(',')
                    .map(|s| s.trim().parse().unwrap())
                    .collect()
            }
            "--parts" => parts = value,
            "--calls" => calls = value.parse().expect("--calls"),
            _ => common::refuse(format!("unknown option {flag}"), USAGE),
        }
    }
    let min_s = min_ms * 1e-3;
    let timed = |part: &str, f: &mut dyn FnMut()| {
        if parts.split(',').any(|p| p == part) {
            time_per_call(min_s, calls, f)
        } else {
            f64::NAN
        }
    };
    for config in configs.iter().map(|&i| &CONFIGS[i]) {
        println!("\n{}", config.name);
        println!(
            "{:>6} {:>12} {:>12} {:>12}",
            "n", "rhs ns/el", "setup ns/el", "solve ns/el"
        );
        for &n in &sizes {
            let text = case_text(config.end_and_motion, config.fluid);
            let c = case::parse(&text, &[format!("model.elements={n}")])
                .unwrap_or_else(|e| panic!("bench case: {e}"));
            let model = drumline::model::CableModel::new(&c).expect("model");
            let mut sys = FirstOrderSystem::new(&model);
            let y = bench_state(&sys, &model.initial_state());
            let mut ydot = vec![0.0; y.len()];
            let mut b: Vec<f64> = (0..y.len())
                .map(|i| ((i % 7) as f64 - 3.0) * 1e-3)
                .collect();
            let gamma = 1e-5;
            let mut newton = OdeNewton::new(sys.nq());
            let mut t = 0.01;
            let rhs = timed("rhs", &mut || {
                t += 1e-9;
                sys.rhs(black_box(t), black_box(&y), &mut ydot).unwrap();
                black_box(&ydot);
            });
            let setup = timed("setup", &mut || {
                t += 1e-9;
                newton
                    .setup(&mut sys, black_box(t), black_box(&y), gamma)
                    .unwrap();
            });
            let b0 = b.clone();
            newton.setup(&mut sys, t, &y, gamma).unwrap();
            let solve = timed("solve", &mut || {
                b.copy_from_slice(&b0);
                newton.solve(&mut sys, black_box(&mut b));
                black_box(&b);
            });
            let per = 1e9 / n as f64;
            println!(
                "{n:>6} {:>12.1} {:>12.1} {:>12.1}",
                rhs * per,
                setup * per,
                solve * per
            );
        }
    }
}
