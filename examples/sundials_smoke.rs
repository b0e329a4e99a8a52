//! Short CVODE, IDA and ARKODE runs for `scripts/valgrind.sh` (success, a SUNDIALS failure, a
//! panicking callback); exits non-zero if any of them misbehaves.

#[path = "common/mod.rs"]
mod common;

use drumline::banded::Banded;
use drumline::config::*;
use drumline::model::CableModel;
use drumline::problem::{FirstOrderSystem, JacobianBlocks, SecondOrderProblem};
use drumline::solver::{integrator_for, FailureKind, Recorder};

/// `q'' + q = 0`, panicking in the force evaluation once `t > 0.2`.
struct PanickingOscillator;

impl SecondOrderProblem for PanickingOscillator {
    fn nq(&self) -> usize {
        1
    }
    fn half_bandwidth(&self) -> usize {
        0
    }
    fn forces(&self, t: f64, q: &[f64], _p: &[f64], h: &mut [f64]) {
        assert!(
            t <= 0.2,
            "deliberate panic in a callback (valgrind smoke test)"
        );
        h[0] = q[0];
    }
    fn mass(&self, _t: f64, _q: &[f64], m: &mut Banded) {
        m.set(0, 0, 1.0);
    }
    fn jacobian(&self, t: f64, q: &[f64], _p: &[f64], _pd: &[f64], jac: &mut JacobianBlocks) {
        jac.set_zero();
        self.mass(t, q, &mut jac.m);
        jac.k.set(0, 0, 1.0);
    }
}

fn case(method: Method) -> Case {
    let gravity = 9.81;
    Case {
        title: "valgrind smoke".into(),
        cable: Cable {
            length: 0.5,
            mass_per_length: 1.0,
            axial_stiffness: 1e6,
            diameter: None,
            axial_damping: 0.0,
            damping_source: Default::default(),
            compression: Compression::Elastic,
        },
        end: End {
            condition: EndCondition::Fixed,
            mass: 100.0 / gravity,
            body: Body::default(),
            anchor: None,
        },
        tension: Tension::Gravity,
        gravity,
        motion: Motion::ConstantSpeed { v0: 1.0 },
        min_length: 0.0,
        compensation: None,
        stages: Vec::new(),
        model: Discretisation {
            dimension: Dimension::Two,
            strain: Strain::Nonlinear,
            elements: 8,
            max_element_length: None,
            min_element_length: None,
            end_element_length: None,
        },
        initial: Initial {
            rate: RateConvention::FixedX,
            u: Shape::TensionConsistent { b: 0.005 },
            v: Shape::Sine { amplitude: 0.005 },
            w: Shape::Zero,
        },
        fluid: None,
        vessel: Default::default(),
        seabed: None,
        solver: SolverOptions {
            method,
            rtol: 1e-6,
            atol_q: (1e-9).into(),
            atol_p: (1e-8).into(),
            t_end: 0.02,
            max_steps: 100_000,
            max_order: 5,
            ..SolverOptions::default()
        },
        request: Default::default(),
        output: Output {
            interval: 0.005,
            shape_interval: 0.005,
            probes: vec![],
            statistics_from: 0.0,
        },
    }
}

const USAGE: &str = "usage: cargo run --release --example sundials_smoke
Drives CVODE, IDA, ARKODE and IMEX through success, failure and a panicking callback, for
valgrind's memcheck (scripts/valgrind.sh).";

fn main() {
    common::help(USAGE);
    let mut failures = 0;
    for method in [Method::Cvode, Method::Ida, Method::Arkode, Method::Imex] {
        let case = case(method);
        let model = CableModel::new(&case).expect("model");
        let y0 = model.initial_state();

        let mut sys = FirstOrderSystem::new(&model);
        let mut rec = Recorder::default();
        let mut integrator = integrator_for(method);
        match integrator.integrate(&mut sys, 0.0, &y0, &case.solver, 0.005, &mut rec) {
            Ok(sol) => println!(
                "{}: ok, {} samples, {} steps, {} evaluations",
                method.name(),
                rec.t.len(),
                sol.stats.steps,
                sol.stats.rhs_evals + sol.stats.residual_evals
            ),
            Err(e) => {
                println!("{}: unexpected failure: {e}", method.name());
                failures += 1;
            }
        }

        let mut opts = case.solver;
        opts.max_steps = 5;
        let mut sys = FirstOrderSystem::new(&model);
        let mut rec = Recorder::default();
        match integrator.integrate(&mut sys, 0.0, &y0, &opts, 0.005, &mut rec) {
            Err(e) if e.kind == FailureKind::TooManySteps(5) => {
                println!("{}: failed as expected: {e}", method.name())
            }
            other => {
                println!("{}: expected TooManySteps, got {other:?}", method.name());
                failures += 1;
            }
        }

        let toy = PanickingOscillator;
        let mut sys = FirstOrderSystem::new(&toy);
        let mut rec = Recorder::default();
        let mut opts = case.solver;
        opts.t_end = 1.0;
        match integrator.integrate(&mut sys, 0.0, &[1.0, 0.0], &opts, 0.1, &mut rec) {
            Err(e) if matches!(&e.kind, FailureKind::Panic(m) if m.contains("deliberate panic")) => {
                println!("{}: panic reported as an error: {e}", method.name())
            }
            other => {
                println!("{}: expected a panic error, got {other:?}", method.name());
                failures += 1;
            }
        }
    }
    if failures > 0 {
        std::process::exit(drumline::exit::ExitStatus::Failed.code());
    }
}
