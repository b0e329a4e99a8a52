//! Static drag: a taut fixed-fixed cable in a uniform normal current settles to the string's
//! mid-span deflection `q l^2 / (8 H)`, found by Newton on the statics (docs/verification.md).

use crate::banded::BandedLu;
use crate::config::{Case, Current, Dimension, EndCondition, Motion, Strain};
use crate::model::CableModel;
use crate::problem::{JacobianBlocks, SecondOrderProblem};
use crate::tests::support::{constant, fluid_case, water, RHO_F};
use nalgebra::Vector3;

const D: f64 = 0.01;
const U: f64 = 0.5;
const C_N: f64 = 1.2;
const N_ELEMENTS: usize = 8;

/// Newton on `h(q, 0) = 0`; returns the converged `q` and the number of iterations.
fn static_state(c: &Case) -> (CableModel, Vec<f64>, usize) {
    let model = CableModel::new(c).expect("valid case");
    let n = model.nq();
    let zeros = vec![0.0; n];
    let mut q = vec![0.0; n];
    let mut h = vec![0.0; n];
    let mut jac = JacobianBlocks::zeros(n, model.half_bandwidth());
    let mut lu = BandedLu::new_for(&jac.k);
    for it in 1..=30 {
        model.forces(0.0, &q, &zeros, &mut h);
        model.jacobian(0.0, &q, &zeros, &zeros, &mut jac);
        lu.factor(&jac.k).expect("K is regular for a taut cable");
        for v in h.iter_mut() {
            *v = -*v;
        }
        lu.solve_in_place(&mut h);
        for (qi, dq) in q.iter_mut().zip(&h) {
            *qi += dq;
        }
        // Converged to round-off of the displacements (1e-13 of the 1e-3 m deflection).
        if h.iter().all(|dq| dq.abs() < 1e-16) {
            return (model, q, it);
        }
    }
    panic!("Newton did not converge");
}

fn drag_case(
    dimension: Dimension,
    strain: Strain,
    tension: f64,
    ea: f64,
    current: [f64; 3],
    c_t: f64,
) -> Case {
    let fluid = water(Current::Uniform(current), constant(C_N, c_t, 1.0));
    let mut c = fluid_case(
        dimension,
        EndCondition::Fixed,
        strain,
        Motion::Fixed,
        N_ELEMENTS,
        tension,
        Some(fluid),
    );
    c.cable.axial_stiffness = ea;
    c.cable.diameter = Some(D);
    c
}

/// `q l^2 / (8 H)`.
fn string_deflection(c: &Case) -> f64 {
    let tension = match c.tension {
        crate::config::Tension::Constant { value } => value,
        _ => unreachable!(),
    };
    let load = RHO_F * D * C_N * U * U / 2.0;
    load * c.cable.length.powi(2) / (8.0 * tension)
}

/// Linear strain (transverse stiffness exactly `H`, `EA` large so `u` is negligible).
///
/// Bound. For a constant load the linear-element solution of `-H v'' = q` with the
/// consistent load vector is nodally exact, so `v_lin = q l^2 / (8 H)` at the mid node.
/// The actual transverse load is `f_y = q (1 - t_y^2)^(3/2)` (`|v_N| = U sqrt(1 - t_y^2)`,
/// `v_N . e_y = U (1 - t_y^2)`), which lies in `[q (1 - 3/2 t_y^2), q]` by convexity; with
/// `|t_y| <= |v_x| <= 4 v / l` (the parabola's end slope; the element chords are no
/// steeper) the load deficit is at most `24 (v/l)^2`. The discrete Green's function of the
/// string is positive, so `v_mid / v_lin - 1` lies in `[-24 (v/l)^2, 0]`. (`u` enters
/// `t_y` only at fourth order: `u_x = O(q |t_y| l / (H + k))`; the 2 % margin on 24
/// covers it.) The tangential drag (3-D case) gives `f_y = C_T c_d U^2 |t_y|^3`,
/// another `(C_T / C_N) |t_y|^3`: below `1e-6` here, also inside the margin.
fn check_linear(c: &Case, direction: Vector3<f64>) {
    let (model, q, iterations) = static_state(c);
    let v_lin = string_deflection(c);
    let d = Vector3::from(model.displacement_at(&q, 0.5));
    let along = d.dot(&direction);
    let across = (d - along * direction).norm();
    let slope2 = (v_lin / c.cable.length).powi(2);
    let bound = 24.5 * slope2;
    let rel = along / v_lin - 1.0;
    println!(
        "{:?}: mid-span deflection {along:.6e} m, q l^2/(8H) = {v_lin:.6e} m, relative {rel:.3e}, \
         bound [-{bound:.3e}, 0], across {across:.1e} m, {iterations} Newton iterations",
        c.model.dimension
    );
    assert!(
        rel <= 1e-12 && rel >= -bound,
        "relative deviation {rel:.3e}, bound {bound:.3e}"
    );
    assert!(
        across <= bound * v_lin,
        "deflection across the current: {across:.3e} m"
    );
    // Exact K: quadratic convergence from q = 0 in a handful of iterations.
    assert!(iterations <= 6, "{iterations} Newton iterations");
}

#[test]
fn two_dimensional_linear_strain() {
    let c = drag_case(
        Dimension::Two,
        Strain::Linear,
        20.0,
        1.0e6,
        [0.0, U, 0.0],
        0.0,
    );
    check_linear(&c, Vector3::y());
}

#[test]
fn three_dimensional_oblique_current_with_tangential_drag() {
    let (s, co) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
    let c = drag_case(
        Dimension::Three,
        Strain::Linear,
        20.0,
        1.0e6,
        [0.0, U * co, U * s],
        0.05,
    );
    check_linear(&c, Vector3::new(0.0, co, s));
}

/// Non-linear strain with the paper's `EA = 1e4 N`, `H = 100 N`: the deflection stretches
/// the cable and raises the tension.
///
/// Bound, in units of `(v/l)^2`: the load deficit as above (24); the mean stretch
/// `eps = <v_x^2>/2 = (8/3)(v/l)^2` of the parabola raises the tension by `k eps`, i.e.
/// `(8/3) k/H`; the axial drag `|f_x| <= q |t_y|` makes the tension vary along the span by at
/// most `q v = 8 H (v/l)^2` (8); the prestress acting on `u_x ~ -v_x^2/2` another 8.
#[test]
fn two_dimensional_nonlinear_strain() {
    let c = drag_case(
        Dimension::Two,
        Strain::Nonlinear,
        100.0,
        1.0e4,
        [0.0, U, 0.0],
        0.0,
    );
    let (model, q, iterations) = static_state(&c);
    let v_lin = string_deflection(&c);
    let v = model.displacement_at(&q, 0.5)[1];
    let k_over_h = model.axial_modulus(100.0) / 100.0;
    let slope2 = (v_lin / c.cable.length).powi(2);
    let bound = (24.0 + 8.0 + 8.0 + 8.0 / 3.0 * k_over_h) * slope2;
    let rel = v / v_lin - 1.0;
    println!(
        "nonlinear: mid-span deflection {v:.6e} m, q l^2/(8H) = {v_lin:.6e} m, relative {rel:.3e}, \
         bound {bound:.3e} (stretch part {:.3e}), {iterations} Newton iterations",
        8.0 / 3.0 * k_over_h * slope2
    );
    assert!(
        rel.abs() <= bound,
        "relative deviation {rel:.3e}, bound {bound:.3e}"
    );
    assert!(iterations <= 8, "{iterations} Newton iterations");
}
