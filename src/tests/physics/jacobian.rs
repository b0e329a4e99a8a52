//! Every Jacobian block of the cable model against central differences of `R_p(q, p, p') = M(q) p'
//! + h(t, q, p)` at random states, every model variant and motion law (docs/model.md section 8.1).

use crate::banded::Banded;
use crate::config::*;
use crate::model::CableModel;
use crate::problem::{JacobianBlocks, SecondOrderProblem};
use crate::tests::support::*;

fn residual(model: &CableModel, t: f64, q: &[f64], p: &[f64], pd: &[f64]) -> Vec<f64> {
    let n = model.nq();
    let mut r = vec![0.0; n];
    model.forces(t, q, p, &mut r);
    let mut m = Banded::zeros(n, model.half_bandwidth(), model.half_bandwidth());
    model.mass(t, q, &mut m);
    m.mul_add(1.0, pd, &mut r);
    r
}

/// Central difference of `R_p` along unknown `j` of argument `which` (0 = q, 1 = p, 2 = p').
pub(crate) fn central(
    model: &CableModel,
    t: f64,
    y: [&[f64]; 3],
    which: usize,
    j: usize,
    d: f64,
) -> Vec<f64> {
    let mut plus: Vec<Vec<f64>> = y.iter().map(|v| v.to_vec()).collect();
    let mut minus = plus.clone();
    plus[which][j] += d;
    minus[which][j] -= d;
    let rp = residual(model, t, &plus[0], &plus[1], &plus[2]);
    let rm = residual(model, t, &minus[0], &minus[1], &minus[2]);
    rp.iter()
        .zip(&rm)
        .map(|(a, b)| (a - b) / (2.0 * d))
        .collect()
}

/// Compare `block` with a Richardson-extrapolated central difference of `R_p`,
/// `(4 D(d/2) - D(d)) / 3`. Without fluid the residual is a cubic polynomial in `q` and
/// linear in `p, p'`, so the extrapolation has no truncation error at all; what remains
/// is round-off, about `eps max|R| / d` per difference, amplified by at most
/// `(4 * 2 + 1) / 3 = 3` by the extrapolation: the bound `8 eps max|R| / d` covers it.
pub(crate) fn check_block(
    model: &CableModel,
    t: f64,
    y: [&[f64]; 3],
    which: usize,
    block: &Banded,
    what: &str,
) {
    let n = model.nq();
    let d = 1e-5;
    let r0 = residual(model, t, y[0], y[1], y[2]);
    let rmax = r0.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(1.0);
    let scale = block.max_abs().max(1.0);
    let tol = 1e-10 * scale + 8.0 * f64::EPSILON * rmax / d;
    for j in 0..n {
        let coarse = central(model, t, y, which, j, d);
        let fine = central(model, t, y, which, j, d / 2.0);
        for i in 0..n {
            let fd = (4.0 * fine[i] - coarse[i]) / 3.0;
            let an = block.get(i, j);
            assert!(
                (fd - an).abs() <= tol,
                "{what}: ({i},{j}) analytic {an:e} vs finite difference {fd:e} (scale {scale:e}, tol {tol:e})"
            );
        }
    }
}

/// Every variant under every motion law, at random states, with axial damping `c`;
/// returns how many models were checked.
fn check_variants(motions: &[Motion], damping: f64, vessel: &Vessel, mut seed: u64) -> usize {
    let mut checked = 0;
    for (dimension, strain, end) in variants() {
        for motion in motions {
            let mut c = paper_case();
            c.model = Discretisation {
                dimension,
                strain,
                elements: 5,
                max_element_length: None,
                min_element_length: None,
                end_element_length: None,
            };
            c.end.condition = end;
            c.motion = motion.clone();
            c.cable.axial_damping = damping;
            c.vessel = vessel.clone();
            let model = CableModel::new(&c).unwrap();
            let n = model.nq();
            // Displacements of a few cm (large slopes: the non-linear terms matter),
            // rates of O(1 m/s).
            let q: Vec<f64> = (0..n).map(|_| 0.05 * lcg(&mut seed)).collect();
            let p: Vec<f64> = (0..n).map(|_| lcg(&mut seed)).collect();
            let pd: Vec<f64> = (0..n).map(|_| 100.0 * lcg(&mut seed)).collect();
            let t = 0.137;
            let mut jac = JacobianBlocks::zeros(n, model.half_bandwidth());
            model.jacobian(t, &q, &p, &pd, &mut jac);
            let name = format!(
                "c = {damping} {dimension:?} {strain:?} {end:?} {motion:?} vessel {}",
                vessel.moves()
            );
            check_block(&model, t, [&q, &p, &pd], 0, &jac.k, &format!("K {name}"));
            check_block(&model, t, [&q, &p, &pd], 1, &jac.c, &format!("C {name}"));
            check_block(&model, t, [&q, &p, &pd], 2, &jac.m, &format!("M {name}"));
            checked += 1;
        }
    }
    checked
}

#[test]
fn jacobian_blocks_match_finite_differences_for_every_variant_and_motion() {
    let motions = [
        Motion::Fixed,
        Motion::ConstantSpeed { v0: 1.0 },
        Motion::ConstantSpeed { v0: -1.0 },
        Motion::Sinusoidal {
            v0: 0.2,
            v1: 0.5,
            omega: 40.0,
        },
    ];
    assert_eq!(
        check_variants(&motions, 0.0, &Vessel::default(), 42),
        18 * 4
    );
}

/// The same check with Kelvin-Voigt axial damping (`cable.axial_damping`): its force is
/// cubic in `q` and linear in `p`, so the extrapolated differences are still exact. `c`
/// gives the first axial mode a damping ratio ~0.1: comparable to the elastic and inertial
/// terms at these rates.
#[test]
fn jacobian_blocks_with_axial_damping_match_finite_differences() {
    let motions = [
        Motion::Fixed,
        Motion::ConstantSpeed { v0: 1.0 },
        Motion::Sinusoidal {
            v0: 0.2,
            v1: 0.5,
            omega: 40.0,
        },
    ];
    assert_eq!(check_variants(&motions, 3.0, &Vessel::default(), 7), 18 * 3);
}

/// A moving sheave (docs/model.md section 5.4) in all three directions, with damping:
/// `D` depends on `t` only, so the blocks are those of the fixed sheave, and the base
/// excitation must not break them.
#[test]
fn jacobian_blocks_with_vessel_motion_match_finite_differences() {
    let vessel = Vessel {
        x: vec![wave(0.02, 0.1, 0.4), wave(0.01, 0.07, 0.0)],
        y: vec![wave(0.03, 0.2, 1.0)],
        z: vec![wave(0.01, 0.05, -0.5)],
        record: None,
        ..Vessel::default()
    };
    let motions = [
        Motion::Fixed,
        Motion::Sinusoidal {
            v0: 0.2,
            v1: 0.5,
            omega: 40.0,
        },
    ];
    assert_eq!(check_variants(&motions, 3.0, &vessel, 11), 18 * 2);
}

/// Every block against Richardson-extrapolated central differences of `R_p` for a residual
/// that is smooth but not polynomial (the fluid's drag, the seabed's friction): steps
/// `d = 1e-6 X` and `d / 2` (`X` = `scales[which]`, the argument's natural scale) err by
/// `O(d^4 |R^(5)|) + 8 eps |R| / d`; drag and friction are smooth on the scales `X` and
/// `v_s`, so the error scaled by `max |J_col| + max |R| / X` is far below `1e-6`.
pub(crate) fn check_smooth_blocks(
    model: &CableModel,
    t: f64,
    y: [&[f64]; 3],
    jac: &JacobianBlocks,
    scales: [f64; 3],
    what: &str,
) {
    let nq = model.nq();
    let r0 = residual(model, t, y[0], y[1], y[2]);
    let rmax = r0.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for (which, block, name) in [(0, &jac.k, "K"), (1, &jac.c, "C"), (2, &jac.m, "M")] {
        let x = scales[which];
        let d = 1e-6 * x;
        for j in 0..nq {
            let coarse = central(model, t, y, which, j, d);
            let fine = central(model, t, y, which, j, d / 2.0);
            let col = (0..nq).fold(0.0_f64, |m, i| m.max(block.get(i, j).abs()));
            let scale = col + rmax / x;
            for i in 0..nq {
                let fd = (4.0 * fine[i] - coarse[i]) / 3.0;
                let an = block.get(i, j);
                assert!(
                    (fd - an).abs() <= 1e-6 * scale,
                    "{what} {name}: ({i},{j}) analytic {an:e} vs finite difference {fd:e} (scale {scale:e})"
                );
            }
        }
    }
}

/// A cable crossing the waterline (`fluid.surface`, docs/model.md section 9.10): the wet
/// part of the crossing element ends where the element meets the surface, which moves with
/// its nodes' axial displacements and the sheave's heave; the dry part carries the buoyancy
/// the static tension counted. Soft and thick (`EA = 10 N`, `d = 0.05 m`, as
/// src/tests/fluid/jacobian.rs) so that the fluid's share of the blocks is large; a current
/// profile with a gradient across the crossing, pay-out and a moving sheave.
#[test]
fn jacobian_blocks_across_the_waterline_match_finite_differences() {
    for dimension in [Dimension::Two, Dimension::Three] {
        for coefficients in [
            Coefficients::Webster,
            Coefficients::Constant {
                normal: 1.2,
                tangential: 0.3,
                added_mass: 1.0,
                // The axial added mass's terms across the crossing too.
                axial_added_mass: 0.5,
            },
        ] {
            let current = Current::Profile {
                depths: vec![0.0, 0.6],
                velocities: vec![[0.0, 0.3, 0.0], [0.1, -0.2, 0.1]],
            };
            let mut c = fluid_case(
                dimension,
                EndCondition::Free,
                Strain::Nonlinear,
                Motion::ConstantSpeed { v0: 0.3 },
                6,
                1.0,
                Some(water(current, coefficients)),
            );
            c.tension = Tension::Gravity;
            c.cable.mass_per_length = 5.0;
            c.cable.axial_stiffness = 10.0;
            c.cable.diameter = Some(0.05);
            c.end.mass = 1.0;
            c.vessel = Vessel {
                x: vec![wave(0.01, 0.1, 0.4)],
                y: vec![wave(0.02, 0.2, 1.0)],
                record: None,
                ..Vessel::default()
            };
            let all_wet = c.clone();
            // At t = 0.137 s: l = 0.541 m, nodes 2 and 3 at 0.180 and 0.271 m (plus the
            // sheave's heave of 1 cm and the random 2 cm): the surface crosses element 2.
            c.fluid.as_mut().unwrap().surface = Some(0.225);
            let model = CableModel::new(&c).unwrap();
            let wet_model = CableModel::new(&all_wet).unwrap();
            let n = model.nq();
            let mut s = Stream::new(n as u64 + 3);
            let q = s.vec(n, 0.02);
            let p = s.vec(n, 0.5);
            let pd = s.vec(n, 5.0);
            let t = 0.137;
            let mut jac = JacobianBlocks::zeros(n, model.half_bandwidth());
            model.jacobian(t, &q, &p, &pd, &mut jac);
            let what = format!("waterline {dimension:?} {coefficients:?}");
            check_smooth_blocks(&model, t, [&q, &p, &pd], &jac, [0.02, 0.5, 5.0], &what);
            // The surface must matter to the blocks for the check to see it: the difference
            // from the all-wet cable's K, above 1e-3 of K's largest entry (measured 1e-2:
            // the dry load's `g rho_f pi d^2/4 h l / (X_b - X_a)` ~ 20 N/m and the wet
            // quadrature's end term, ~15 N/m, against a scale of ~5e3 N/m; a 1 % error in
            // either is ~100 times the finite differences' 1e-6).
            let mut wet_jac = JacobianBlocks::zeros(n, model.half_bandwidth());
            wet_model.jacobian(t, &q, &p, &pd, &mut wet_jac);
            let diff = (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .filter(|&(i, j)| jac.k.in_band(i, j))
                .fold(0.0_f64, |m, (i, j)| {
                    m.max((jac.k.get(i, j) - wet_jac.k.get(i, j)).abs())
                });
            assert!(
                diff > 1e-3 * jac.k.max_abs(),
                "{what}: the surface changes K by {diff:e} of {:e}",
                jac.k.max_abs()
            );
        }
    }
}
