//! ARKODE's ImEx split by component and its Newton settings: `f_E + f_I = f`, the implicit
//! Jacobian and Newton solve, the deduced implicit RHS in effect (docs/verification.md).

use crate::config::*;
use crate::model::CableModel;
use crate::problem::{FirstOrderSystem, SecondOrderProblem};
use crate::solver::{integrator_for, OdeNewton, Recorder};
use crate::tests::support::*;
use faer::linalg::solvers::DenseSolveCore;
use faer::prelude::*;
use faer::Mat;

/// The configurations: 2-D and 3-D, every end, EA 1e4 and 1e8 (nonlinear strain, paid
/// out), and two with added mass and drag in a current (a fluid that couples the
/// components of `M` and `h`).
fn models() -> Vec<CableModel> {
    let mut v = Vec::new();
    for dimension in [Dimension::Two, Dimension::Three] {
        for end in [
            EndCondition::Fixed,
            EndCondition::Free,
            EndCondition::Guided,
        ] {
            for ea in [1e4, 1e8] {
                let motion = Motion::ConstantSpeed { v0: 1.0 };
                let case = cable_case(dimension, Strain::Nonlinear, end, motion, 6, ea);
                v.push(CableModel::new(&case).unwrap());
            }
        }
        let fluid = water(Current::Uniform([0.0, 0.3, 0.0]), constant(1.2, 0.02, 1.0));
        let case = fluid_case(
            dimension,
            EndCondition::Free,
            Strain::Nonlinear,
            Motion::ConstantSpeed { v0: 0.5 },
            6,
            100.0,
            Some(fluid),
        );
        v.push(CableModel::new(&case).unwrap());
    }
    v
}

/// A state near the initial one: displacements perturbed by `1e-3`, rates by `1e-2`.
fn perturbed(model: &CableModel, seed: u64) -> Vec<f64> {
    let mut s = Stream::new(seed);
    let y0 = model.initial_state();
    let nq = y0.len() / 2;
    y0.iter()
        .enumerate()
        .map(|(i, v)| v + s.signed() * if i < nq { 1e-3 } else { 1e-2 })
        .collect()
}

fn dense_mass(model: &CableModel, t: f64, q: &[f64]) -> Mat<f64> {
    let n = model.nq();
    let b = model.half_bandwidth();
    let mut m = crate::banded::Banded::zeros(n, b, b);
    model.mass(t, q, &mut m);
    m.to_dense()
}

fn inf_norm(a: &Mat<f64>) -> f64 {
    (0..a.nrows())
        .map(|i| (0..a.ncols()).map(|j| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// `kappa_inf(A) = ||A|| ||A^{-1}||`.
fn condition(a: &Mat<f64>) -> f64 {
    inf_norm(a) * inf_norm(&a.partial_piv_lu().inverse())
}

fn implicit(sys: &mut FirstOrderSystem, t: f64, y: &[f64]) -> Vec<f64> {
    let mut f = vec![0.0; y.len()];
    sys.rhs_implicit(t, y, &mut f).unwrap();
    f
}

#[test]
fn explicit_and_implicit_parts_sum_to_the_right_hand_side() {
    let t = 0.03;
    for (k, model) in models().iter().enumerate() {
        let mut sys = FirstOrderSystem::new(model);
        let n = sys.nq();
        for seed in 0..3 {
            let y = perturbed(model, 100 * k as u64 + seed);
            let (mut fe, mut fi, mut f) = (vec![0.0; 2 * n], vec![0.0; 2 * n], vec![0.0; 2 * n]);
            let before = sys.counts.rhs_evals;
            sys.rhs_explicit(t, &y, &mut fe).unwrap();
            sys.rhs_implicit(t, &y, &mut fi).unwrap();
            // Both parts at one (t, y) are one force evaluation.
            assert_eq!(sys.counts.rhs_evals, before + 1, "model {k}");
            sys.rhs(t, &y, &mut f).unwrap();
            // The q rows: f_I carries the rates, f_E nothing, exactly.
            assert_eq!(&fi[..n], &y[n..], "model {k}");
            assert!(fe[..n].iter().all(|v| *v == 0.0), "model {k}");
            // The p rows are three banded solves with one matrix of the same forces:
            // each backward stable, so each is within `c n eps kappa(M) |x|` of exact
            // (c = 10 covers the factorisation's constant): the sum's difference is the
            // sum of the three.
            let kappa = condition(&dense_mass(model, t, &y[..n]));
            let unit = 10.0 * n as f64 * f64::EPSILON * kappa;
            let bound = unit * (max_abs(&fe[n..]) + max_abs(&fi[n..]) + max_abs(&f[n..]));
            for i in n..2 * n {
                let d = (fe[i] + fi[i] - f[i]).abs();
                assert!(d <= bound, "model {k}, row {i}: {d:e} > {bound:e}");
            }
            // Where M does not couple the components (no added mass), the parts keep
            // to their rows exactly: M^{-1} of axial-only forces has no transverse rows.
            if model.case().fluid.is_none() {
                for i in 0..n {
                    let axial = model.component(i) == 0;
                    let other = if axial { fe[n + i] } else { fi[n + i] };
                    assert!(other.abs() <= bound, "model {k}, row {i}: {other:e}");
                }
            }
        }
    }
}

#[test]
fn implicit_jacobian_matches_finite_differences_and_its_newton_solve_a_dense_one() {
    let t = 0.03;
    let mut checked = 0;
    for (k, model) in models().iter().enumerate() {
        // Without fluid `h` is a cubic in `q` and linear in `p`, and `M` depends on `t`
        // only: `f_I` is a cubic, so the extrapolated difference below has no truncation
        // error and `setup_implicit_part`'s Jacobian is exact. (With added mass `M` depends on `q`
        // and the Newton matrix leaves out `dM/dq`: not an exact Jacobian, not checked.)
        if model.case().fluid.is_some() {
            continue;
        }
        let mut sys = FirstOrderSystem::new(model);
        let n = sys.nq();
        let y = perturbed(model, 7 + k as u64);
        let gamma = 1e-4;
        let mut newton = OdeNewton::new(n);
        newton.setup_implicit_part(&mut sys, t, &y, gamma).unwrap();
        let blocks = sys.blocks().clone();
        let (m, c, ka) = (
            blocks.m.to_dense(),
            blocks.c.to_dense(),
            blocks.k.to_dense(),
        );
        let lu = m.partial_piv_lu();
        let minv_k = lu.solve(&ka);
        let minv_c = lu.solve(&c);
        // J_I = [[0, I], [-M^{-1} K_a, -M^{-1} C_a]].
        let jac = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => 0.0,
            (true, false) => f64::from(u8::from(j - n == i)),
            (false, true) => -minv_k[(i - n, j)],
            (false, false) => -minv_c[(i - n, j - n)],
        });
        // Round-off of one difference: `kappa(M) eps max|f_I| / d` (the evaluation is a
        // banded solve of the forces), times 3 for the extrapolation `(4 D(d/2) - D(d)) /
        // 3`; 8 of it as in src/tests/physics/jacobian.rs, plus 1e-10 of the largest entry.
        let f0 = implicit(&mut sys, t, &y);
        let kappa = condition(&m);
        let d = 1e-5;
        let scale = inf_norm(&jac).max(1.0);
        let tol = 1e-10 * scale + 8.0 * kappa * f64::EPSILON * max_abs(&f0).max(1.0) / d;
        let central = |sys: &mut FirstOrderSystem, j: usize, d: f64| {
            let (mut yp, mut ym) = (y.clone(), y.clone());
            yp[j] += d;
            ym[j] -= d;
            let (fp, fm) = (implicit(sys, t, &yp), implicit(sys, t, &ym));
            fp.iter()
                .zip(&fm)
                .map(|(a, b)| (a - b) / (2.0 * d))
                .collect::<Vec<_>>()
        };
        for j in 0..2 * n {
            let (coarse, fine) = (central(&mut sys, j, d), central(&mut sys, j, d / 2.0));
            for i in 0..2 * n {
                let fd = (4.0 * fine[i] - coarse[i]) / 3.0;
                let an = jac[(i, j)];
                assert!(
                    (fd - an).abs() <= tol,
                    "model {k}: J_I({i},{j}) = {an:e}, finite difference {fd:e} (tol {tol:e})"
                );
            }
        }
        // The transverse rows of J_I's p-block vanish only through the masking: check
        // that the mask did something (the full J has them).
        let transverse = (0..n).find(|&i| model.component(i) != 0).unwrap();
        assert!((0..n).all(|j| blocks.k.get(transverse, j) == 0.0));

        // The Newton solve through `M + gamma C_a + gamma^2 K_a` against the dense
        // `(I - gamma J_I) x = b`: both backward stable, so they differ by at most
        // `u (kappa(A) + (1 + gamma) kappa(S)) |x|` (src/tests/solvers/sundials_linear_solve.rs).
        let a = Mat::from_fn(2 * n, 2 * n, |i, j| {
            f64::from(u8::from(i == j)) - gamma * jac[(i, j)]
        });
        let mut s = Stream::new(99 + k as u64);
        let b = s.vec(2 * n, 1.0);
        let rhs = Mat::from_fn(2 * n, 1, |i, _| b[i]);
        let xd = a.partial_piv_lu().solve(&rhs);
        let xd: Vec<f64> = (0..2 * n).map(|i| xd[(i, 0)]).collect();
        let mut x = b.clone();
        newton.solve(&mut sys, &mut x);
        let schur = Mat::from_fn(n, n, |i, j| {
            m[(i, j)] + gamma * c[(i, j)] + gamma * gamma * ka[(i, j)]
        });
        let u = 10.0 * (2 * n) as f64 * f64::EPSILON;
        let bound = u * (condition(&a) + (1.0 + gamma) * condition(&schur)) * max_abs(&xd);
        let diff = x
            .iter()
            .zip(&xd)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(
            diff <= bound,
            "model {k}: Newton solve {diff:e} > {bound:e}"
        );
        checked += 1;
    }
    assert_eq!(checked, 12);
}

/// ARKODE's implicit stages with `ARK*SetDeduceImplicitRhs`: each Newton iteration
/// evaluates `f` once (its residual), and the stage's `f` is then deduced from the
/// solution instead of evaluated, so the evaluations are the iterations plus about one
/// per step (the step's first, explicit stage; the initial step's estimate). Without it
/// each of the 7 implicit stages of ESDIRK5 adds one more: at least `nni + 7 steps`.
#[test]
fn arkode_deduces_the_implicit_right_hand_side() {
    let case = cable_case(
        Dimension::Two,
        Strain::Nonlinear,
        EndCondition::Fixed,
        Motion::ConstantSpeed { v0: 1.0 },
        8,
        1e4,
    );
    let model = CableModel::new(&case).unwrap();
    let mut opts = solver_options(Method::Arkode, 0.05);
    opts.order = 5;
    let mut sys = FirstOrderSystem::new(&model);
    let mut rec = Recorder::default();
    let sol = integrator_for(Method::Arkode)
        .integrate(&mut sys, 0.0, &model.initial_state(), &opts, 0.01, &mut rec)
        .unwrap();
    let s = sol.stats;
    let attempts = s.steps + s.rejected_steps;
    assert!(s.steps > 10, "{s:?}");
    let beyond_newton = s.rhs_evals - s.nonlinear_iterations;
    println!(
        "{beyond_newton} beyond {} iterations, {attempts} attempts",
        s.nonlinear_iterations
    );
    assert!(
        beyond_newton < 7 * s.steps,
        "{beyond_newton} evaluations beyond the Newton iterations over {attempts} attempts: \
         the implicit RHS is evaluated, not deduced ({s:?})"
    );
}
