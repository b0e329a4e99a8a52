//! CVODE, IDA, ARKODE (ESDIRK, ImEx) and RK45 agree on the paper's cable, fixed and paid out, 1-D
//! to 3-D, within a bound from each method's tolerances and steps (docs/verification.md).

use crate::config::*;
use crate::model::CableModel;
use crate::problem::FirstOrderSystem;
use crate::solver::rk45::Rk45;
use crate::solver::{integrator_for, Integrator, Recorder, Stats};
use crate::tests::support::*;

const T_END: f64 = 0.05;
const INTERVAL: f64 = 0.005;

struct Run {
    /// Transverse midpoint displacements per sample (`v`, `w`).
    mid: Vec<[f64; 2]>,
    stats: Stats,
    /// Per-step local-error bound on the displacement (docs/verification.md).
    per_step: f64,
}

fn run(model: &CableModel, integrator: &mut dyn Integrator, opts: &SolverOptions) -> Run {
    let y0 = model.initial_state();
    let mut sys = FirstOrderSystem::new(model);
    let mut rec = Recorder::default();
    let sol = integrator
        .integrate(&mut sys, 0.0, &y0, opts, INTERVAL, &mut rec)
        .unwrap_or_else(|e| panic!("{e}"));
    let nq = sys.nq();
    let n = (2 * nq) as f64;
    let ymax = rec.y.iter().map(|y| max_abs(&y[..nq])).fold(0.0, f64::max);
    let pmax = rec.y.iter().map(|y| max_abs(&y[nq..])).fold(0.0, f64::max);
    // Lowest transverse frequency: the string's pi/l sqrt(H_min/rho), H_min = 100 N at the
    // end, l at most l0 + v0 t_end.
    let case = model.case();
    let l_max = model.motion().at(T_END).l.max(case.cable.length);
    let omega_min = std::f64::consts::PI / l_max * (100.0 / case.cable.mass_per_length).sqrt();
    let per_step = n.sqrt()
        * (opts.rtol * ymax.max(pmax / omega_min)
            + opts
                .atol_q
                .of(0, opts.rtol)
                .max(opts.atol_p.of(0, opts.rtol) / omega_min))
        * (l_max / case.cable.length);
    Run {
        mid: rec
            .y
            .iter()
            .map(|y| {
                let d = model.displacement_at(&y[..nq], 0.5);
                [d[1], d[2]]
            })
            .collect(),
        stats: sol.stats,
        per_step,
    }
}

fn bound(r: &Run) -> f64 {
    r.stats.steps as f64 * r.per_step
}

fn check(dimension: Dimension, motion: Motion) {
    let mut case = cable_case(
        dimension,
        Strain::Nonlinear,
        EndCondition::Fixed,
        motion.clone(),
        8,
        1e4,
    );
    case.solver.t_end = T_END;
    let model = CableModel::new(&case).unwrap();
    let mut tight = case.solver;
    tight.rtol = 1e-11;
    tight.atol_q = (1e-14).into();
    tight.atol_p = (1e-12).into();
    let reference = run(&model, &mut Rk45::new(), &tight);
    let mut opts = case.solver;
    opts.rtol = 1e-7;
    opts.atol_q = (1e-10).into();
    opts.atol_p = (1e-8).into();
    for name in [
        Method::Cvode,
        Method::Ida,
        Method::Arkode,
        Method::Imex,
        Method::Rk45,
    ] {
        let r = run(&model, integrator_for(name).as_mut(), &opts);
        assert_eq!(r.mid.len(), reference.mid.len());
        let diff = r
            .mid
            .iter()
            .zip(&reference.mid)
            .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
            .fold(0.0, f64::max);
        let limit = bound(&r) + bound(&reference);
        println!(
            "{dimension:?} {motion:?} {name}: difference {diff:e}, bound {limit:e}, {:?}",
            r.stats
        );
        assert!(
            diff <= limit,
            "{dimension:?} {motion:?} {name}: difference {diff:e} > bound {limit:e}"
        );
    }
}

#[test]
fn methods_agree_constant_length() {
    for d in [Dimension::One, Dimension::Two, Dimension::Three] {
        check(d, Motion::Fixed);
    }
}

#[test]
fn methods_agree_paid_out_length() {
    for d in [Dimension::One, Dimension::Two, Dimension::Three] {
        check(d, Motion::ConstantSpeed { v0: 1.0 });
    }
}
