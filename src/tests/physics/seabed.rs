//! Seabed contact (docs/model.md section 16): the contact forces' Jacobian against finite
//! differences on both sides of the switches, an elastic frictionless seabed's energy in a bounce.

use super::jacobian::central;
use crate::config::*;
use crate::model::CableModel;
use crate::problem::{JacobianBlocks, SecondOrderProblem};
use crate::tests::support::*;

/// A seabed under the paper's cable (`l0 = 0.5 m`): every node below `depth` can touch.
fn seabed(depth: f64, damping: f64, friction: f64) -> Seabed {
    Seabed {
        depth,
        body_stiffness: 2.0e4,
        cable_stiffness: 5.0e4,
        body_damping: damping,
        cable_damping: damping,
        friction,
        friction_speed: 0.3,
    }
}

/// The smallest `|g|` of the seabed's switches at `(t, q, p)`.
fn distance_to_switch(model: &CableModel, t: f64, q: &[f64], p: &[f64]) -> f64 {
    let mut g = vec![0.0; model.seabed_switch_count()];
    model.seabed_switches(t, q, p, &mut g);
    g.iter().fold(f64::INFINITY, |m, v| m.min(v.abs()))
}

/// Richardson-extrapolated central differences `(4 D(d/2) - D(d)) / 3` against the blocks.
/// The contact forces are linear in the penetration, and smooth in the velocity on the
/// friction speed's scale `v_s = 0.3 m/s`: the extrapolation's truncation error is of
/// order `(d / v_s)^4` relative, 1e-18 at `d = 1e-5`, far below round-off, which is at most
/// `8 eps max|R| / d` (as in src/tests/physics/jacobian.rs). The state is kept at least
/// `1e-3` m from every switch, so no difference straddles one (`d` moves `g` by at most
/// `d (1 + tau beta n)`, far less).
fn check(model: &CableModel, t: f64, q: &[f64], p: &[f64], what: &str) {
    let n = model.nq();
    let pd = vec![0.0; n];
    let mut jac = JacobianBlocks::zeros(n, model.half_bandwidth());
    model.jacobian(t, q, p, &pd, &mut jac);
    let d = 1e-5;
    let r0 = residual(model, t, q, p, &pd);
    let rmax = max_abs(&r0).max(1.0);
    for (which, block, name) in [(0, &jac.k, "K"), (1, &jac.c, "C")] {
        let scale = block.max_abs().max(1.0);
        let tol = 1e-10 * scale + 8.0 * f64::EPSILON * rmax / d;
        for j in 0..n {
            let coarse = central(model, t, [q, p, &pd], which, j, d);
            let fine = central(model, t, [q, p, &pd], which, j, d / 2.0);
            for i in 0..n {
                let fd = (4.0 * fine[i] - coarse[i]) / 3.0;
                let an = block.get(i, j);
                assert!(
                    (fd - an).abs() <= tol,
                    "{what} {name}: ({i},{j}) analytic {an:e} vs finite difference {fd:e} (tol {tol:e})"
                );
            }
        }
    }
}

/// Random states of a free-ended cable whose lower half is below the seabed, in 2-D and
/// 3-D, both strains, paid out and retrieved (the transport term `beta s` of the material
/// velocity), with a heaving and swaying sheave, with and without water: each state has
/// points in contact and points clear of the seabed, and points whose damper has let go
/// (`d > 0` but `d + tau V_x < 0`): both sides of each switch.
#[test]
fn seabed_jacobian_matches_finite_differences_on_both_sides_of_the_switches() {
    let mut seed = 2026;
    let mut checked = 0;
    let mut sides = [0usize; 3]; // clear, in contact, damper let go
    for dimension in [Dimension::Two, Dimension::Three] {
        for strain in [Strain::Linear, Strain::Nonlinear] {
            for motion in [
                Motion::Fixed,
                Motion::ConstantSpeed { v0: 0.8 },
                Motion::ConstantSpeed { v0: -0.8 },
            ] {
                for water in [false, true] {
                    let mut c = paper_case();
                    c.model = Discretisation {
                        dimension,
                        strain,
                        elements: 6,
                        max_element_length: None,
                        min_element_length: None,
                        end_element_length: None,
                    };
                    c.end.condition = EndCondition::Free;
                    c.motion = motion.clone();
                    c.vessel = Vessel {
                        x: vec![wave(0.02, 0.3, 0.4)],
                        y: vec![wave(0.03, 0.5, 1.0)],
                        ..Vessel::default()
                    };
                    if water {
                        c.cable.diameter = Some(0.01);
                        c.fluid = Some(water_fluid());
                        c.end.body.added_mass = 2.0;
                    }
                    // Damping ratio 10 makes tau V_x (0.09 s times O(1 m/s) on the cable) comparable
                    // to the penetrations (up to 0.24 m).
                    c.seabed = Some(seabed(0.26, 10.0, 0.6));
                    let model = CableModel::new(&c).unwrap();
                    let n = model.nq();
                    let t = 0.137;
                    let (q, p) = loop {
                        let q: Vec<f64> = (0..n).map(|_| 0.08 * lcg(&mut seed)).collect();
                        let p: Vec<f64> = (0..n).map(|_| 2.0 * lcg(&mut seed)).collect();
                        if distance_to_switch(&model, t, &q, &p) > 1e-3 {
                            break (q, p);
                        }
                    };
                    let mut g = vec![0.0; model.seabed_switch_count()];
                    model.seabed_switches(t, &q, &p, &mut g);
                    let ax_l = model.motion().at(t).l;
                    let heave = model.vessel().at(t).d.x;
                    for (j, gj) in g.iter().enumerate().skip(1) {
                        let xi = j as f64 / c.model.elements as f64;
                        let u = model.displacement_at(&q, xi)[0];
                        let below = heave + xi * ax_l + u > 0.26;
                        sides[match (below, *gj < 0.0) {
                            (false, _) => 0,
                            (true, true) => 1,
                            (true, false) => 2,
                        }] += 1;
                    }
                    let name = format!("{dimension:?} {strain:?} {motion:?} water {water}");
                    check(&model, t, &q, &p, &name);
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 24);
    assert!(
        sides.iter().all(|&s| s >= 5),
        "sides of the switches seen: {sides:?}"
    );
}

/// Sea water, still, constant coefficients (drag and added mass on the cable).
fn water_fluid() -> Fluid {
    water(Current::Uniform([0.0, 0.2, 0.0]), constant(1.2, 0.01, 1.0))
}

/// An elastic, frictionless seabed (`zeta = 0`, `mu = 0`) conserves `T + U` with the
/// seabed's spring energy `K d^2 / 2` in `U`: the paper's cable with a free end, lifted by
/// 2 cm (`u = -b xi`) and released, falls 4 cm below its rest depth in its axial
/// oscillation and bounces off a stiff seabed 1 cm below it (contact stiffness 50 times
/// the cable's `EA / l`), repeatedly. RK45 at `rtol = 1e-10` steps across the contact's
/// kinks in the force (no events are located here), and its step control keeps the
/// local error at `rtol` of the state; the energy drift over the run is bounded by the
/// sum of the local errors' effect, `steps * rtol * E` (with the magnitude of the energy
/// terms `E`), and must also stay below `1e-6 E`, far below the seabed energy exchanged
/// per bounce (about the body's kinetic energy, `~0.1 E`).
#[test]
fn an_elastic_seabed_conserves_energy_through_bounces() {
    let mut c = paper_case();
    c.end.condition = EndCondition::Free;
    c.model.elements = 8;
    c.initial.u = Shape::Linear { amplitude: -0.02 };
    c.initial.rate = RateConvention::FixedNode;
    c.seabed = Some(Seabed {
        body_stiffness: 1.0e6,
        ..seabed(0.51, 0.0, 0.0)
    });
    c.solver.t_end = 0.5;
    let model = CableModel::new(&c).unwrap();
    let (rec, sol) = simulate(&model, 1e-3);
    let samples = || rec.t.iter().zip(&rec.y);
    let energies: Vec<f64> = samples().map(|(t, y)| model.energy(*t, y)).collect();
    let contacts = samples()
        .filter(|(t, y)| model.end_contact(**t, y) > 0.0)
        .count();
    assert!(
        contacts >= 10,
        "the body touched the seabed at {contacts} samples"
    );
    let e0 = energies[0];
    let scale = energies.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
    let drift = energies.iter().fold(0.0_f64, |m, e| m.max((e - e0).abs()));
    let bound = (sol.stats.steps as f64 * c.solver.rtol * scale).min(1e-6 * scale);
    assert!(
        drift <= bound,
        "energy drift {drift:e} J over {} steps, bound {bound:e} J (E {scale:e} J)",
        sol.stats.steps
    );
}
