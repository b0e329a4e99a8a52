//! The compensator's analytic border against finite differences with every force that sees the
//! sheave's position or velocity, in 3-D (the list: docs/verification.md).

use crate::tests::support::*;
use drumline::model::CableModel;
use drumline::problem::SecondOrderProblem;

/// A 60 kg body (10 l) on 200 m of 25 mm wire, the sheave on an in-line compensator (3 m
/// stroke, 0.05 m^2 piston, 0.5 m^3 of gas, 500 kg rod, damped, with friction) heaving
/// 1 m at 9 s; the water surface 10 m below the sheave, the seabed at 200.5 m. The
/// pre-charge 1.9e5 Pa is about the centring one: the submerged rope (2.1 kg/m) and body
/// (50 kg) and the rod's weight, 9.5 kN, over the piston.
const CASE: &str = r#"
title = "compensator border, every force"
[cable]
length = 200.0
mass_per_length = 2.6
axial_stiffness = 8.0e7
diameter = 0.025
axial_damping = 2.0e4
[end]
condition = "free"
mass = 60.0
volume = 0.01
drag = { area = 0.5, coefficient = 1.0 }
[tension]
model = "gravity"
[motion]
law = "fixed"
[initial]
u = "zero"
[model]
dimension = 3
elements = 8
[fluid]
density = 1025.0
viscosity = 1.08e-3
coefficients = { normal = 1.2, tangential = 0.008, added_mass = 1.0, axial_added_mass = 0.5 }
surface = 10.0
current = { depths = [0.0, 300.0], velocities = [[0.0, 1.0, 0.2], [0.0, 0.2, -0.1]] }
[seabed]
depth = 200.5
body_stiffness = 1.0e3
cable_stiffness = 1.0e3
[solver]
t_end = 20.0
method = "ida"
[vessel]
x = [ { amplitude = 1.0, period = 9.0, phase = 0.3 } ]
[vessel.compensator]
stroke = 3.0
gas_volume = 0.5
precharge = 1.9e5
polytropic = 1.4
piston_area = 0.05
mass = 500.0
damping = 2.0e4
friction = 3.0e3
"#;

/// Every column of `K`, `C`, `M` (banded and border) against Richardson-extrapolated
/// central differences of `R_p` (tests/support `check_jacobian_blocks`, 1e-8 of each
/// column's scale plus the differences' round-off), at a state with the stroke 0.3 m
/// down (the first element's wet part moves with it) and the body 0.8 m into the seabed.
///
/// Tolerance as the compensator's border test (tests/physics/compensator.rs): the border
/// is analytic but for `da/dq`, central differences of the drum tension alone, exact for
/// its quadratic Green strain; a missing term of a sheave column (the waterline's, the
/// seabed's, the body's) is of the order of the forces it carries (~1e2..1e3 N per metre),
/// far above 1e-8 of the column.
#[test]
fn the_analytic_sheave_columns_hold_with_every_force() {
    let case = drumline::case::parse(CASE, &[]).unwrap_or_else(|e| panic!("{e}"));
    let model = CableModel::new(&case).unwrap_or_else(|e| panic!("{e}"));
    let n = model.nq();
    let i = model.layout().compensator_index().expect("the stroke");
    let mut rng = Stream::new(7);
    let mut q = rng.vec(n, 1e-3);
    q[i] = 0.3;
    let end = model.layout().dof(8, 0).unwrap();
    q[end] = 0.5;
    let mut p = rng.vec(n, 0.1);
    p[i] = 0.02; // inside the friction's band
    let pd = rng.vec(n, 0.2);
    let t = 3.3;
    let y: Vec<f64> = q.iter().chain(&p).copied().collect();
    assert!(model.end_contact(t, &y) > 0.0, "the body on the seabed");
    let (worst, worst_s) = check_jacobian_blocks(&model, t, (&q, &p, &pd), i, |_, _| 1e-6);
    eprintln!(
        "compensator's border, every force: worst relative error {worst:e}, the stroke's \
         columns {worst_s:e}"
    );
}
