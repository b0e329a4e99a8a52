//! The Jacobian blocks of a `CableModel` with fluid forces against central differences of
//! `R_p = M(q) p' + h(q, p)`: 2-D and 3-D, with and without current, moving length, end mass.

use crate::config::{Coefficients, Current, Dimension, EndCondition, Motion, Strain, Vessel};
use crate::model::CableModel;
use crate::problem::{JacobianBlocks, SecondOrderProblem};
use crate::tests::support::{
    constant, fluid_case, residual, water, wave, with_axial_added_mass, Stream,
};

/// Natural scales of `q` [m] and `p` [m/s].
const X_Q: f64 = 0.02;
const X_P: f64 = 0.5;

/// Largest scaled discrepancy of `C = dR_p/dp` and `K = dR_p/dq` (and `M = dR_p/dp'`)
/// from central differences.
///
/// Same derivation as the element test: step `h = 1e-6 X`, error
/// `h^2 |R'''|/6 + eps |R|/h ~ (1.7e-13 c + 1e-10) |R|/X`; the tolerance `1e-6` on the
/// error scaled by `max |J_col| + max |R| / X` leaves a factor `1e4` for the nonlinearity
/// constant `c`.
fn blocks_error(
    model: &CableModel,
    dry: &CableModel,
    t: f64,
    q: &[f64],
    p: &[f64],
    pdot: &[f64],
) -> (f64, f64) {
    let n = model.nq();
    let mut jac = JacobianBlocks::zeros(n, model.half_bandwidth());
    model.jacobian(t, q, p, pdot, &mut jac);
    let mut dry_jac = JacobianBlocks::zeros(n, model.half_bandwidth());
    dry.jacobian(t, q, p, pdot, &mut dry_jac);
    let r0 = residual(model, t, q, p, pdot);
    let r_scale = r0.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut worst = 0.0_f64;
    let mut fluid_share = 0.0_f64;
    let blocks = [
        (0, X_Q, &jac.k, &dry_jac.k),
        (1, X_P, &jac.c, &dry_jac.c),
        (2, 5.0, &jac.m, &dry_jac.m),
    ];
    for (which, x, block, dry_block) in blocks {
        for k in 0..n {
            let h = 1e-6 * x;
            let mut plus = [q.to_vec(), p.to_vec(), pdot.to_vec()];
            let mut minus = plus.clone();
            plus[which][k] += h;
            minus[which][k] -= h;
            let rp = residual(model, t, &plus[0], &plus[1], &plus[2]);
            let rm = residual(model, t, &minus[0], &minus[1], &minus[2]);
            let get = |b: &crate::banded::Banded, i: usize| {
                if b.in_band(i, k) {
                    b.get(i, k)
                } else {
                    0.0
                }
            };
            let col_scale = (0..n).fold(0.0_f64, |m, i| m.max(get(block, i).abs()));
            let scale = col_scale + r_scale / x;
            for i in 0..n {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                worst = worst.max((fd - get(block, i)).abs() / scale);
                fluid_share = fluid_share.max((get(block, i) - get(dry_block, i)).abs() / scale);
            }
        }
    }
    (worst, fluid_share)
}

/// The fluid's share of the blocks must be large enough for the tolerance to see a wrong
/// fluid term: with `fluid_share > 1e-2`, a 1 % error in the fluid part is `1e-4`, a
/// hundred times the tolerance. So the cable is made soft (`EA = 10 N`, `H = 1 N`) and
/// thick (`d = 0.05 m`: `m_a = 2 kg/m` against `rho = 1 kg/m`), with a light end mass.
fn check(
    dimension: Dimension,
    end: EndCondition,
    motion: Motion,
    current: Current,
    coefficients: Coefficients,
) {
    check_with_vessel(
        dimension,
        end,
        motion,
        current,
        coefficients,
        &Vessel::default(),
    );
}

/// [`check`] with a moving sheave (docs/model.md section 5.4).
fn check_with_vessel(
    dimension: Dimension,
    end: EndCondition,
    motion: Motion,
    current: Current,
    coefficients: Coefficients,
    vessel: &Vessel,
) {
    let mut c = fluid_case(
        dimension,
        end,
        Strain::Nonlinear,
        motion.clone(),
        6,
        1.0,
        Some(water(current, coefficients)),
    );
    c.cable.axial_stiffness = 10.0;
    c.cable.diameter = Some(0.05);
    // A light end mass, so that its inertia does not swamp the scale of the residual.
    c.end.mass = c.end.mass.min(1.0);
    c.vessel = vessel.clone();
    let model = CableModel::new(&c).expect("valid case");
    let mut dry_case = c.clone();
    dry_case.fluid = None;
    let dry = CableModel::new(&dry_case).expect("valid case");
    let n = model.nq();
    let mut s = Stream::new(n as u64 + 7);
    let mut worst = 0.0_f64;
    let mut share = 1.0_f64;
    for t in [0.0, 0.037] {
        let q = s.vec(n, X_Q);
        let p = s.vec(n, X_P);
        let pdot = s.vec(n, 5.0);
        let (e, fluid_share) = blocks_error(&model, &dry, t, &q, &p, &pdot);
        let what = format!(
            "{dimension:?} {end:?} {motion:?} {:?} {coefficients:?} vessel {}",
            c.fluid.as_ref().unwrap().current,
            vessel.moves()
        );
        assert!(e < 1e-6, "{what}: scaled error {e:.3e}");
        assert!(
            fluid_share > 1e-2,
            "{what}: fluid share {fluid_share:.3e} too small to test"
        );
        worst = worst.max(e);
        share = share.min(fluid_share);
    }
    println!("{dimension:?} {end:?} {coefficients:?}: worst scaled error {worst:.3e}, fluid share {share:.3e}");
}

const SINE: Motion = Motion::Sinusoidal {
    v0: 0.1,
    v1: 0.3,
    omega: 20.0,
};

#[test]
fn two_dimensional_still_water() {
    for coefficients in [
        Coefficients::Webster,
        constant(1.2, 0.02, 1.0),
        with_axial_added_mass(1.2, 0.02, 1.0, 0.5),
    ] {
        check(
            Dimension::Two,
            EndCondition::Guided,
            SINE,
            Current::Uniform([0.0; 3]),
            coefficients,
        );
        check(
            Dimension::Two,
            EndCondition::Fixed,
            Motion::ConstantSpeed { v0: -0.5 },
            Current::Uniform([0.0; 3]),
            coefficients,
        );
    }
}

#[test]
fn two_dimensional_with_current() {
    for coefficients in [
        Coefficients::Webster,
        constant(1.2, 0.02, 1.0),
        with_axial_added_mass(1.2, 0.02, 1.0, 0.5),
    ] {
        check(
            Dimension::Two,
            EndCondition::Free,
            SINE,
            Current::Uniform([0.0, 0.5, 0.0]),
            coefficients,
        );
    }
}

#[test]
fn three_dimensional_still_water() {
    check(
        Dimension::Three,
        EndCondition::Free,
        Motion::ConstantSpeed { v0: 0.5 },
        Current::Uniform([0.0; 3]),
        Coefficients::Webster,
    );
}

#[test]
fn three_dimensional_with_current() {
    let profile = Current::Profile {
        depths: vec![0.1, 0.3, 0.6],
        velocities: vec![[0.0, 0.2, 0.5], [0.0, -0.1, 0.3], [0.05, 0.4, 0.0]],
    };
    for coefficients in [
        Coefficients::Webster,
        constant(1.2, 0.02, 1.0),
        with_axial_added_mass(1.2, 0.02, 1.0, 0.5),
    ] {
        check(
            Dimension::Three,
            EndCondition::Free,
            SINE,
            Current::Uniform([0.0, 0.0, 0.5]),
            coefficients,
        );
        check(
            Dimension::Three,
            EndCondition::Guided,
            Motion::Fixed,
            profile.clone(),
            coefficients,
        );
    }
}

/// One-dimensional models keep `v` only; the fluid block must scatter consistently.
#[test]
fn one_dimensional_with_current() {
    check(
        Dimension::One,
        EndCondition::Fixed,
        Motion::Fixed,
        Current::Uniform([0.0, 0.5, 0.0]),
        Coefficients::Webster,
    );
}

/// The sheave moving in every direction: its velocity enters the relative velocity of the
/// drag and its acceleration the added mass, both in the `C` and `K` blocks.
#[test]
fn with_vessel_motion() {
    let vessel = Vessel {
        x: vec![wave(0.05, 0.3, 0.4)],
        y: vec![wave(0.1, 0.5, 1.0), wave(0.02, 0.2, 0.0)],
        z: vec![wave(0.05, 0.4, -0.5)],
        record: None,
        ..Vessel::default()
    };
    for coefficients in [
        Coefficients::Webster,
        constant(1.2, 0.02, 1.0),
        with_axial_added_mass(1.2, 0.02, 1.0, 0.5),
    ] {
        check_with_vessel(
            Dimension::Three,
            EndCondition::Free,
            SINE,
            Current::Uniform([0.0, 0.3, 0.0]),
            coefficients,
            &vessel,
        );
        check_with_vessel(
            Dimension::Two,
            EndCondition::Guided,
            Motion::Fixed,
            Current::Uniform([0.0; 3]),
            coefficients,
            &vessel_planar(&vessel),
        );
    }
}

fn vessel_planar(v: &Vessel) -> Vessel {
    Vessel {
        z: vec![],
        ..v.clone()
    }
}
