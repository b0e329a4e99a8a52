//! The structured Newton solves equal dense solves of the full `2n x 2n` systems at random states,
//! within a bound from the condition numbers (docs/verification.md).

use crate::config::*;
use crate::model::CableModel;
use crate::problem::{Block, FirstOrderSystem, JacobianBlocks, SecondOrderProblem};
use crate::solver::{DaeNewton, OdeNewton};
use crate::tests::support::*;
use faer::linalg::solvers::DenseSolveCore;
use faer::prelude::*;
use faer::Mat;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// The whole block `X` of `blocks` (banded part and border) as a dense matrix, column by
/// column through [`JacobianBlocks::mul_add`].
fn dense_block(blocks: &JacobianBlocks, block: Block) -> Mat<f64> {
    let n = blocks.m.n();
    let mut x = Mat::<f64>::zeros(n, n);
    let (mut e, mut col) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        e[j] = 1.0;
        col.fill(0.0);
        blocks.mul_add(block, 1.0, &e, &mut col);
        for (i, v) in col.iter().enumerate() {
            x[(i, j)] = *v;
        }
        e[j] = 0.0;
    }
    x
}

/// `(M, C, K)` of `blocks`, dense, with the border.
fn dense_blocks(blocks: &JacobianBlocks) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
    (
        dense_block(blocks, Block::M),
        dense_block(blocks, Block::C),
        dense_block(blocks, Block::K),
    )
}

/// Dense `I - gamma J` from the blocks.
fn dense_cvode(m: &Mat<f64>, c: &Mat<f64>, k: &Mat<f64>, gamma: f64) -> Mat<f64> {
    let n = m.nrows();
    let lu = m.partial_piv_lu();
    let minv_k = lu.solve(k);
    let minv_c = lu.solve(c);
    Mat::from_fn(2 * n, 2 * n, |i, j| {
        let id = if i == j { 1.0 } else { 0.0 };
        match (i < n, j < n) {
            (true, true) => id,
            (true, false) => {
                if j - n == i {
                    -gamma
                } else {
                    0.0
                }
            }
            (false, true) => gamma * minv_k[(i - n, j)],
            (false, false) => id + gamma * minv_c[(i - n, j - n)],
        }
    })
}

fn dense_ida(m: &Mat<f64>, c: &Mat<f64>, k: &Mat<f64>, cj: f64) -> Mat<f64> {
    let n = m.nrows();
    Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => {
            if i == j {
                cj
            } else {
                0.0
            }
        }
        (true, false) => {
            if j - n == i {
                -1.0
            } else {
                0.0
            }
        }
        (false, true) => k[(i - n, j)],
        (false, false) => c[(i - n, j - n)] + cj * m[(i - n, j - n)],
    })
}

fn inf_norm_mat(a: &Mat<f64>) -> f64 {
    (0..a.nrows())
        .map(|i| (0..a.ncols()).map(|j| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Normwise backward error of `x` for `A x = b` (infinity norms).
fn backward_error(a: &Mat<f64>, x: &[f64], b: &[f64]) -> f64 {
    let n = b.len();
    let r: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| a[(i, j)] * x[j]).sum::<f64>() - b[i])
        .collect();
    max_abs(&r) / (inf_norm_mat(a) * max_abs(x) + max_abs(b))
}

const SCHUR_CVODE: bool = true;
const SCHUR_IDA: bool = false;

/// The banded matrix the structured solve factors: `M + s C + s^2 K` (CVODE, `s = gamma`)
/// or `K + s C + s^2 M` (IDA, `s = cj`).
fn dense_schur(m: &Mat<f64>, c: &Mat<f64>, k: &Mat<f64>, cvode: bool, s: f64) -> Mat<f64> {
    let (a, b) = if cvode { (m, k) } else { (k, m) };
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| {
        a[(i, j)] + s * c[(i, j)] + s * s * b[(i, j)]
    })
}

/// `kappa_inf(A) = ||A|| ||A^{-1}||`.
fn condition(a: &Mat<f64>) -> f64 {
    let inv = a.partial_piv_lu().inverse();
    inf_norm_mat(a) * inf_norm_mat(&inv)
}

fn dense_solve(a: &Mat<f64>, b: &[f64]) -> Vec<f64> {
    let rhs = Mat::from_fn(b.len(), 1, |i, _| b[i]);
    let x = a.partial_piv_lu().solve(&rhs);
    (0..b.len()).map(|i| x[(i, 0)]).collect()
}

/// Random `y` around `y0` (displacements scaled to `scale`), random `b`, for both solves,
/// with a refactor for a second `gamma`/`cj` as the integrators do between evaluations.
fn check_problem(problem: &dyn SecondOrderProblem, y0: &[f64], t: f64, scale: f64, seed: u64) {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut sys = FirstOrderSystem::new(problem);
    let (mut ode, mut dae) = (OdeNewton::new(sys.nq()), DaeNewton::new(sys.nq()));
    let n2 = sys.len();
    let n = sys.nq();
    let unit = 10.0 * n2 as f64 * f64::EPSILON;
    for trial in 0..4 {
        let y: Vec<f64> = y0
            .iter()
            .map(|v| v + scale * rng.random_range(-1.0..1.0))
            .collect();
        let b: Vec<f64> = (0..n2).map(|_| rng.random_range(-1.0..1.0)).collect();
        // Steps from 1e-6 to 1e-2 s: the range CVODE and IDA visit on these problems.
        let gamma = 10f64.powf(rng.random_range(-6.0..-2.0));

        ode.setup(&mut sys, t, &y, gamma).unwrap();
        for g in [gamma, 0.37 * gamma] {
            if g != gamma {
                ode.refactor(&mut sys, t, g).unwrap();
            }
            let (m, c, k) = dense_blocks(sys.blocks());
            let a = dense_cvode(&m, &c, &k, g);
            let mut x = b.clone();
            ode.solve(&mut sys, &mut x);
            let xd = dense_solve(&a, &b);
            let schur = dense_schur(&m, &c, &k, SCHUR_CVODE, g);
            let bound = unit
                * (condition(&a) * max_abs(&xd)
                    + (1.0 + g) * condition(&schur) * max_abs(&xd[n..]));
            let diff = max_abs(&x.iter().zip(&xd).map(|(u, v)| u - v).collect::<Vec<_>>());
            let rel = diff;
            // The residual of the dense solution confirms it is the reference.
            assert!(
                backward_error(&a, &xd, &b) <= unit,
                "dense solve not backward stable"
            );
            assert!(
                rel <= bound,
                "CVODE trial {trial}, gamma {g:e}: difference {rel:e} > {bound:e}"
            );
        }

        let mut yp = vec![0.0; n2];
        sys.consistent_rates(t, &y, &mut yp).unwrap();
        let cj = 1.0 / gamma;
        dae.setup(&mut sys, t, &y, &yp, cj).unwrap();
        for c_j in [cj, 1.9 * cj] {
            if c_j != cj {
                dae.refactor(&mut sys, t, c_j).unwrap();
            }
            let (m, c, k) = dense_blocks(sys.blocks());
            let a = dense_ida(&m, &c, &k, c_j);
            let mut x = b.clone();
            dae.solve(&mut sys, &mut x);
            let xd = dense_solve(&a, &b);
            let schur = dense_schur(&m, &c, &k, SCHUR_IDA, c_j);
            let bound = unit
                * (condition(&a) * max_abs(&xd)
                    + (1.0 + c_j) * condition(&schur) * max_abs(&xd[..n]));
            let diff = max_abs(&x.iter().zip(&xd).map(|(u, v)| u - v).collect::<Vec<_>>());
            let rel = diff;
            // The residual of the dense solution confirms it is the reference.
            assert!(
                backward_error(&a, &xd, &b) <= unit,
                "dense solve not backward stable"
            );
            assert!(
                rel <= bound,
                "IDA trial {trial}, cj {c_j:e}: difference {rel:e} > {bound:e}"
            );
        }
    }
}

#[test]
fn toy_oscillators_structured_equals_dense() {
    let p = Oscillators::new(
        vec![1.0, 2.0, 0.5],
        vec![0.1, 0.0, 3.0],
        vec![4.0, 50.0, 1e6],
    );
    check_problem(&p, &[0.1, -0.2, 0.05, 0.0, 0.0, 0.0], 0.0, 0.1, 1);
}

#[test]
fn cable_structured_equals_dense_every_configuration() {
    let motions = [
        Motion::Fixed,
        Motion::ConstantSpeed { v0: 1.0 },
        Motion::Sinusoidal {
            v0: 0.2,
            v1: 0.5,
            omega: 3.0,
        },
    ];
    let mut seed = 10;
    for dimension in [Dimension::Two, Dimension::Three] {
        for end in [
            EndCondition::Fixed,
            EndCondition::Free,
            EndCondition::Guided,
        ] {
            for (strain, motion) in [
                (Strain::Nonlinear, motions[0].clone()),
                (Strain::Nonlinear, motions[1].clone()),
                (Strain::Linear, motions[2].clone()),
            ] {
                for ea in [1e4, 1e8] {
                    let case = cable_case(dimension, strain, end, motion.clone(), 6, ea);
                    let model = CableModel::new(&case).unwrap();
                    let y0 = model.initial_state();
                    seed += 1;
                    check_problem(&model, &y0, 0.05, 1e-3, seed);
                }
            }
        }
    }
}

/// A bordered problem (docs/model.md section 19): a PI tension winch, whose length and
/// controller's integral couple to every row. The dense reference sees the border through
/// [`JacobianBlocks::mul_add`]; the structured solve is the banded factorisation with the
/// Woodbury correction (problem.rs), within the same bound as the banded problems.
#[test]
fn a_bordered_winch_problem_structured_equals_dense() {
    let text = crate::tests::physics::winch::package(200.0, 48000.0, "");
    let keys = [
        "motion.max_accel=10.0".to_string(),
        "motion.gains=[0.5, 0.8]".to_string(),
        "motion.deadband=200.0".to_string(),
    ];
    let case = crate::case::parse(&text, &keys).unwrap_or_else(|e| panic!("{e}"));
    let model = CableModel::new(&case).unwrap_or_else(|e| panic!("{e}"));
    assert!(model.layout().winch_index().is_some() && model.layout().controller_index().is_some());
    let mut sys = FirstOrderSystem::new(&model);
    let y0 = model.initial_state();
    sys.jacobian_of_rhs(0.05, &y0).unwrap();
    assert!(
        sys.blocks().border.is_some(),
        "the winch's problem has a border"
    );
    check_problem(&model, &y0, 0.05, 1e-3, 7);
}
