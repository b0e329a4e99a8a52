//! Benchmark on the paper's Fig. 6 setup at EA = 1e8 N (fixed ends, l0 = 0.5 m, rho = 1,
//! end weight 100 N, gravity tension, pay-out 1 m/s, b = 0.005 sine, 2-D nonlinear):
//! wall time, RHS/residual evaluations and steps per method, and CVODE orders 2-5 with and
//! without stability-limit detection; the accuracy of each run is the largest difference
//! of the transverse midpoint displacement from a tight RK45 reference, in units of b.
//!
//! `cargo run --release --example stiff_bench -- [ELEMENTS=64] [T_END=0.1] [EA=1e8] [RTOL=1e-6]
//! [ATOL_Q=1e-9] [ATOL_P=1e-7] [INITIAL_STEP=0 (CVODE's choice)]
//! [CVODE_ORDERS=2,3,4,5]`

use drumline::config::*;
use drumline::model::CableModel;
use drumline::problem::FirstOrderSystem;
use drumline::solver::cvode::Cvode;
use drumline::solver::ida::Ida;
use drumline::solver::rk45::Rk45;
use drumline::solver::{Integrator, Recorder, Stats};
use std::time::Instant;

const B: f64 = 0.005;

pub fn case(elements: usize, t_end: f64, ea: f64) -> Case {
    let gravity = 9.81;
    Case {
        title: "Fig. 6, stiff".into(),
        cable: Cable {
            length: 0.5,
            mass_per_length: 1.0,
            axial_stiffness: ea,
            diameter: None,
        },
        end: End {
            condition: EndCondition::Fixed,
            mass: 100.0 / gravity,
        },
        tension: Tension::Gravity,
        gravity,
        motion: Motion::ConstantSpeed { v0: 1.0 },
        min_length: 0.0,
        model: Discretisation {
            dimension: Dimension::Two,
            strain: Strain::Nonlinear,
            elements,
        },
        initial: Initial {
            rate: RateConvention::FixedX,
            u: Shape::TensionConsistent { b: B },
            v: Shape::Sine { amplitude: B },
            w: Shape::Zero,
        },
        fluid: None,
        solver: SolverOptions {
            method: Method::Cvode,
            rtol: 1e-6,
            atol_q: 1e-9,
            atol_p: 1e-7,
            t_end,
            max_steps: 50_000_000,
            max_order: 5,
            initial_step: 0.0,
            max_step: 0.0,
            stab_lim_det: false,
        },
        output: Output {
            interval: 0.005,
            probes: vec![],
        },
    }
}

fn run(
    model: &CableModel,
    integrator: &mut dyn Integrator,
    opts: &SolverOptions,
) -> (Vec<f64>, Stats, f64, Option<String>) {
    let y0 = model.initial_state();
    let mut sys = FirstOrderSystem::new(model);
    let mut rec = Recorder::default();
    let start = Instant::now();
    let r = integrator.integrate(&mut sys, 0.0, &y0, opts, 0.005, &mut rec);
    let wall = start.elapsed().as_secs_f64();
    let nq = sys.nq();
    let mid: Vec<f64> = rec
        .y
        .iter()
        .map(|y| model.displacement_at(&y[..nq], 0.5)[1])
        .collect();
    match r {
        Ok(s) => (mid, s.stats, wall, None),
        Err(e) => (mid, e.stats, wall, Some(e.to_string())),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let elements = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(64);
    let t_end = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.1);
    let ea = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1e8);
    let mut case = case(elements, t_end, ea);
    // Tolerances of the implicit methods (RK45 is stability-limited: it runs at these too).
    case.solver.rtol = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(1e-6);
    case.solver.atol_q = args.get(5).and_then(|s| s.parse().ok()).unwrap_or(1e-9);
    case.solver.atol_p = args.get(6).and_then(|s| s.parse().ok()).unwrap_or(1e-7);
    case.solver.initial_step = args.get(7).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    let model = CableModel::new(&case).unwrap();
    println!(
        "Fig. 6 setup, EA = {ea:e} N, {elements} elements, t_end = {t_end} s, rtol {:e}, \
         atol_q {:e}, atol_p {:e}, SUNDIALS {}",
        case.solver.rtol,
        case.solver.atol_q,
        case.solver.atol_p,
        drumline::sundials::version::linked()
    );

    let mut reference_opts = case.solver;
    reference_opts.rtol = 1e-10;
    reference_opts.atol_q = 1e-13;
    reference_opts.atol_p = 1e-11;
    let (reference, ..) = run(&model, &mut Rk45::new(), &reference_opts);

    println!(
        "{:<28} {:>9} {:>10} {:>9} {:>8} {:>10}",
        "method", "wall [s]", "f evals", "steps", "J evals", "err / b"
    );
    let report = |name: &str, r: (Vec<f64>, Stats, f64, Option<String>)| {
        let (mid, s, wall, err) = r;
        let dev = mid
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / B;
        println!(
            "{name:<28} {wall:>9.3} {:>10} {:>9} {:>8} {dev:>10.2e}{}",
            s.rhs_evals + s.residual_evals,
            s.steps,
            s.jacobian_evals,
            err.map(|e| format!("  FAILED: {e}")).unwrap_or_default()
        );
    };
    let mut rk_opts = case.solver;
    rk_opts.initial_step = 0.0;
    report("rk45", run(&model, &mut Rk45::new(), &rk_opts));
    let orders: Vec<u32> = args
        .get(8)
        .map(|s| s.split(',').filter_map(|o| o.parse().ok()).collect())
        .unwrap_or_else(|| (2..=5).collect());
    for stab in [false, true] {
        for &order in &orders {
            let mut opts = case.solver;
            opts.max_order = order;
            opts.stab_lim_det = stab;
            let name = format!("cvode q<={order} stab_lim_det={stab}");
            report(&name, run(&model, &mut Cvode::new(), &opts));
        }
    }
    for order in [2, 5] {
        let mut opts = case.solver;
        opts.max_order = order;
        report(
            &format!("ida q<={order}"),
            run(&model, &mut Ida::new(), &opts),
        );
    }
}
