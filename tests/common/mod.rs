//! Shared builders for the physics tests: the paper's cable (MODEL.md section 10) as a
//! `Case` value, and small linear-algebra helpers on faer.
#![allow(dead_code)]

use drumline::config::*;
use drumline::model::CableModel;
use drumline::problem::{JacobianBlocks, SecondOrderProblem};

pub const L0: f64 = 0.5;
pub const RHO: f64 = 1.0;
pub const EA: f64 = 1.0e4;
pub const G: f64 = 9.81;
/// `m g = 100 N`.
pub const END_MASS: f64 = 100.0 / G;

/// The paper's cable: fixed ends, gravity tension, no motion, 2-D nonlinear, n = 16,
/// zero initial shapes, RK45 at tight tolerances.
pub fn paper_case() -> Case {
    Case {
        title: "test".into(),
        cable: Cable {
            length: L0,
            mass_per_length: RHO,
            axial_stiffness: EA,
            diameter: None,
            axial_damping: 0.0,
        },
        end: End {
            condition: EndCondition::Fixed,
            mass: END_MASS,
            body: Body::default(),
        },
        tension: Tension::Gravity,
        gravity: G,
        motion: Motion::Fixed,
        min_length: 0.0,
        model: Discretisation {
            dimension: Dimension::Two,
            strain: Strain::Nonlinear,
            elements: 16,
        },
        initial: Initial {
            rate: RateConvention::FixedX,
            u: Shape::Zero,
            v: Shape::Zero,
            w: Shape::Zero,
        },
        fluid: None,
        solver: SolverOptions {
            method: Method::Rk45,
            rtol: 1e-10,
            atol_q: 1e-13,
            atol_p: 1e-11,
            t_end: 0.1,
            max_steps: 10_000_000,
            max_order: 5,
            initial_step: 0.0,
            max_step: 0.0,
            stab_lim_det: true,
        },
        output: Output {
            interval: 1e-3,
            probes: vec![Probe {
                label: "0.5".into(),
                xi: 0.5,
            }],
        },
    }
}

/// Every model variant: dimension x strain x end condition.
pub fn variants() -> Vec<(Dimension, Strain, EndCondition)> {
    let mut v = Vec::new();
    for d in [Dimension::One, Dimension::Two, Dimension::Three] {
        for s in [Strain::Linear, Strain::Nonlinear] {
            for e in [
                EndCondition::Fixed,
                EndCondition::Free,
                EndCondition::Guided,
            ] {
                v.push((d, s, e));
            }
        }
    }
    v
}

/// A deterministic pseudo-random number in `[-0.5, 0.5)`.
pub fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
}

/// Linearised generalised eigenproblem `K x = omega^2 M x` at `q = p = 0`, constant
/// length: returns `(omega, mode)` sorted by `omega`. `M` is SPD, so the problem is
/// reduced to the symmetric `M^{-1/2} K M^{-1/2}`.
pub fn modes(model: &CableModel) -> Vec<(f64, Vec<f64>)> {
    let n = model.nq();
    let z = vec![0.0; n];
    let mut jac = JacobianBlocks::zeros(n, model.half_bandwidth());
    model.jacobian(0.0, &z, &z, &z, &mut jac);
    let m = jac.m.to_dense();
    let k = jac.k.to_dense();
    // Symmetrise against round-off only (both are symmetric at constant length).
    let k = faer::Mat::from_fn(n, n, |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
    let em = m.self_adjoint_eigen(faer::Side::Lower).unwrap();
    let (qm, lm) = (em.U(), em.S());
    let inv_sqrt = faer::Mat::from_fn(n, n, |i, j| {
        (0..n)
            .map(|r| qm[(i, r)] * qm[(j, r)] / lm[r].sqrt())
            .sum::<f64>()
    });
    let a = &inv_sqrt * &k * &inv_sqrt;
    let a = faer::Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let ea = a.self_adjoint_eigen(faer::Side::Lower).unwrap();
    let vecs = &inv_sqrt * ea.U();
    (0..n)
        .map(|r| {
            (
                ea.S()[r].max(0.0).sqrt(),
                (0..n).map(|i| vecs[(i, r)]).collect(),
            )
        })
        .collect()
}

/// Fraction of a mode's squared amplitude in component `c` (0 = u, 1 = v, 2 = w).
pub fn component_fraction(model: &CableModel, mode: &[f64], c: usize) -> f64 {
    let total: f64 = mode.iter().map(|x| x * x).sum();
    let mut part = 0.0;
    for (i, x) in mode.iter().enumerate() {
        let (_, comp) = model.layout().locate(i);
        if comp == c {
            part += x * x;
        }
    }
    part / total
}

/// Lowest natural frequency [Hz] of a mode dominated by component `c`.
pub fn first_frequency_hz(model: &CableModel, c: usize) -> f64 {
    modes(model)
        .into_iter()
        .find(|(w, m)| *w > 0.0 && component_fraction(model, m, c) > 0.5)
        .map(|(w, _)| w / (2.0 * std::f64::consts::PI))
        .expect("no mode of that component")
}
