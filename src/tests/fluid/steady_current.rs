//! Issue 9, item 7: a cable with a heavy body settles in a uniform current to the steady shape of
//! the classical cable equations, integrated by RK4 in the arc length (docs/verification.md).

use crate::case::parse;
use crate::model::CableModel;
use crate::problem::SecondOrderProblem;
use crate::tests::support::simulate;
use std::f64::consts::PI;

const G: f64 = 9.81;
const RHO_F: f64 = 1025.0;
/// The ocean rope (issue 9): 17.3 mm, 1.1 kg/m, EA = 4e7 N; 150 m with a 500 kg weight.
const L: f64 = 150.0;
const RHO: f64 = 1.1;
const D: f64 = 0.0173;
const MASS: f64 = 500.0;
const C_N: f64 = 1.2;
const ELEMENTS: usize = 30;
/// Long enough to settle: at 1 m/s the offset creeps by 5 mm (2.5e-4 relative) between
/// 250 s and 300 s, decaying with a time constant of ~20 s; 600 s leaves ~1e-8.
const T_END: f64 = 600.0;

/// The steady cable under its submerged weight `w_s` per length, the body's submerged
/// weight at its lower end, and the normal drag `f = 0.5 rho_f C_N d (U cos phi)^2` of a
/// current `U` along y, `phi` the angle from the vertical. From the body up (arc length
/// `s`), the force the upper part exerts on the part below has the vertical component
/// `V` and the horizontal `H`, `tan phi = H / V`, with
/// `dV/ds = w_s - f sin phi` (the normal drag has an upward part on a leaning cable),
/// `dH/ds = f cos phi`, and the offset `dy/ds = sin phi`. (Equivalently
/// `dT/ds = w_s cos phi`, `T dphi/ds = f - w_s sin phi`.) Inextensible: the stretch
/// `T/EA ~ 1.5e-4` is far below the 1 % compared. Returns (offset of the body from the
/// drum, angle at the drum).
fn steady_cable(u: f64) -> (f64, f64) {
    let w_s = (RHO - RHO_F * PI * D * D / 4.0) * G;
    let rhs = |y: [f64; 3]| {
        let phi = y[1].atan2(y[0]);
        let f = 0.5 * RHO_F * C_N * D * (u * phi.cos()).powi(2);
        [w_s - f * phi.sin(), f * phi.cos(), phi.sin()]
    };
    let axpy = |y: [f64; 3], h: f64, k: [f64; 3]| [0, 1, 2].map(|i| y[i] + h * k[i]);
    // Smooth right-hand side: RK4's O(h^4) error at h = 1.5 cm is ~1e-12 relative.
    let steps = 10_000;
    let h = L / steps as f64;
    let mut y = [MASS * G, 0.0, 0.0];
    for _ in 0..steps {
        let k1 = rhs(y);
        let k2 = rhs(axpy(y, 0.5 * h, k1));
        let k3 = rhs(axpy(y, 0.5 * h, k2));
        let k4 = rhs(axpy(y, h, k3));
        y = [0, 1, 2].map(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    (y[2], y[1].atan2(y[0]))
}

/// The model's settled state in a current `u` (default solver settings): the body's
/// offset, the angle at the drum, and the offset's change over the last 100 s.
fn settled(u: f64) -> (f64, f64, f64) {
    let text = format!(
        "[cable]\nlength = {L}\nmass_per_length = {RHO}\naxial_stiffness = 4e7\ndiameter = {D}\n\
         [end]\ncondition = \"free\"\nmass = {MASS}\n\
         [tension]\ngravity = {G}\n\
         [model]\ndimension = 2\nstrain = \"nonlinear\"\nelements = {ELEMENTS}\n\
         [fluid]\ndensity = {RHO_F}\nviscosity = 1.08e-3\ncurrent = [0.0, {u}, 0.0]\n\
         coefficients = {{ normal = {C_N}, tangential = 0, added_mass = 1.0 }}\n\
         [solver]\nt_end = {T_END}\n"
    );
    let case = parse(&text, &[]).unwrap();
    let model = CableModel::new(&case).unwrap();
    let (rec, _) = simulate(&model, 100.0);
    let nq = model.nq();
    let offset = |y: &[f64]| model.displacement_at(&y[..nq], 1.0)[1];
    let last = rec.y.last().unwrap();
    let before = &rec.y[rec.y.len() - 2];
    // Linear elements: the slope of element k is the cable's angle at its midpoint to
    // O(h^2); the two top elements extrapolate it to the drum with an O(h^2) error
    // (one element's slope alone would be off by phi' h / 2, ~1.5 % here).
    let h = L / ELEMENTS as f64;
    let node = |k: usize| model.displacement_at(&last[..nq], k as f64 / ELEMENTS as f64);
    let slope = |k: usize| {
        let (a, b) = (node(k - 1), node(k));
        (b[1] - a[1]).atan2(h + b[0] - a[0])
    };
    let angle = 1.5 * slope(1) - 0.5 * slope(2);
    (offset(last), angle, (offset(last) - offset(before)).abs())
}

#[test]
fn settled_offset_and_drum_angle_match_the_steady_cable_equations() {
    for u in [0.5, 1.0] {
        let (offset, angle) = steady_cable(u);
        let (m_offset, m_angle, creep) = settled(u);
        println!(
            "U = {u} m/s: offset {m_offset:.6} m (steady equations {offset:.6} m), \
             angle at the drum {:.5} deg ({:.5} deg), creep over the last 100 s {creep:.2e} m",
            m_angle.to_degrees(),
            angle.to_degrees()
        );
        // The premise: the run has settled (far below the 1 % compared).
        assert!(creep < 1e-4 * offset, "not settled: {creep} m");
        assert!(
            (m_offset / offset - 1.0).abs() < 0.01,
            "{m_offset} vs {offset}"
        );
        assert!((m_angle / angle - 1.0).abs() < 0.01, "{m_angle} vs {angle}");
    }
}
