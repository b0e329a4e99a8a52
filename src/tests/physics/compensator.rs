//! The passive heave compensator (docs/sea-and-winch.md): the bordered Jacobian against finite
//! differences, the gas spring's natural period (every method), the isolation above that period.

use crate::config::Method;
use crate::model::compensator::GasSpring;
use crate::model::CableModel;
use crate::problem::SecondOrderProblem;
use crate::tests::support::*;

/// A 5 t package on `length` m of 25 mm wire (`EA` 8e7 N, 2.6 kg/m) hanging from an
/// in-line compensator (3 m stroke, 0.05 m^2 piston, 0.5 m^3 of gas, 500 kg rod); the
/// pre-charge `precharge` [Pa]; `more` adds keys to `[cable]`, `[vessel]` and
/// `[vessel.compensator]`, and sections after them.
fn lift(length: f64, precharge: f64, more: &More) -> String {
    let More {
        cable,
        vessel,
        rod,
        extra,
    } = more;
    format!(
        r#"
title = "compensator test"
[cable]
length = {length}
mass_per_length = 2.6
axial_stiffness = 8.0e7
{cable}
[end]
condition = "free"
mass = 5000.0
[tension]
model = "gravity"
[initial]
u = "static"
[model]
dimension = 2
elements = 8
[solver]
t_end = 20.0
method = "ida"
[vessel]
{vessel}
[vessel.compensator]
stroke = 3.0
gas_volume = 0.5
precharge = {precharge}
polytropic = 1.4
piston_area = 0.05
mass = 500.0
{rod}
{extra}
"#
    )
}

/// More keys for [`lift`].
#[derive(Default)]
struct More<'a> {
    cable: &'a str,
    vessel: &'a str,
    rod: &'a str,
    extra: &'a str,
}

/// The package at 200 m in water, the vessel heaving, the rod damped and with friction:
/// the case whose Jacobian and hot path are checked.
const WATER: More<'static> = More {
    cable: "diameter = 0.025",
    vessel: "x = [ { amplitude = 1.0, period = 9.0, phase = 0.3 } ]",
    rod: "damping = 2.0e4\nfriction = 3.0e3",
    extra: r#"
[fluid]
density = 1025.0
viscosity = 1.08e-3
coefficients = { normal = 1.2, tangential = 0.008, added_mass = 1.0 }
[end.drag]
area = 1.0
coefficient = 1.0
"#,
};

fn model_of(text: &str) -> CableModel {
    let case = crate::case::parse(text, &[]).unwrap_or_else(|e| panic!("{e}"));
    CableModel::new(&case).unwrap_or_else(|e| panic!("{e}"))
}

/// Every column of `K`, `C`, `M` (banded part and border) against a
/// Richardson-extrapolated central difference of `R_p = M p' + h`, in which the sheave's
/// acceleration is the rod's equation's at every state (the whole chain `h(a(q, p))`).
/// In water (added mass and drag see the sheave's motion), with damping and friction in
/// the rod and the sheave moving within its free stroke.
///
/// Tolerance as the winch's border test (src/tests/physics/winch.rs): the border's central
/// differences (`BORDER_STEP` = 6e-6 of the half stroke) carry `step^2 / 6 |R'''|` ~
/// 1e-11 of a column's scale, the test's own differences `8 eps |R| / d`; `1e-8` of the
/// column's scale leaves three orders for the fluid's third derivatives.
#[test]
fn the_bordered_jacobian_matches_finite_differences() {
    let model = model_of(&lift(200.0, 1.0e6, &WATER));
    let n = model.nq();
    let i = model
        .layout()
        .compensator_index()
        .expect("the stroke's unknown");
    assert_eq!(i, n - 1);
    let y0 = model.initial_state();
    let mut rng = Stream::new(11);
    let mut q = y0[..n].to_vec();
    let dq = rng.vec(n, 1e-3);
    for j in 0..n - 1 {
        q[j] += dq[j];
    }
    q[i] += 0.3;
    let mut p = rng.vec(n, 0.1);
    p[i] = 0.02; // inside the friction's band: its slope is the largest there
    let pd = rng.vec(n, 0.2);
    let t = 3.3;
    // 1e-6: well inside the friction band (1 cm/s) and the stroke.
    let (worst, _) = check_jacobian_blocks(&model, t, (&q, &p, &pd), i, |_, _| 1e-6);
    eprintln!("compensator's bordered Jacobian: worst relative error {worst:e}");
}

/// The lowest natural frequency [rad/s] of two masses in a chain: `m1` on the spring `k1`
/// to the vessel, `m2` hanging from it on `k2`: the smaller root of
/// `m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0`.
fn chain_frequency(m1: f64, k1: f64, m2: f64, k2: f64) -> f64 {
    let (a, b, c) = (m1 * m2, m1 * k2 + m2 * (k1 + k2), k1 * k2);
    // The smaller root in the form free of cancellation.
    (2.0 * c / (b + (b * b - 4.0 * a * c).sqrt())).sqrt()
}

/// Mean period of `x` from its crossings of `level` after `t0` (linear interpolation of
/// the samples): `2 (last - first) / (crossings - 1)`.
fn crossing_period(t: &[f64], x: &[f64], level: f64, t0: f64) -> f64 {
    let mut at = Vec::new();
    for k in 1..t.len() {
        let (a, b) = (x[k - 1] - level, x[k] - level);
        if t[k - 1] >= t0 && (a < 0.0) != (b < 0.0) {
            at.push(t[k - 1] + (t[k] - t[k - 1]) * a / (a - b));
        }
    }
    assert!(at.len() >= 5, "{} crossings", at.len());
    2.0 * (at[at.len() - 1] - at[0]) / (at.len() - 1) as f64
}

/// The free oscillation after a small heave has the gas spring's linear period: `k = n p
/// A^2 / (V0 - A s0)` at the static stroke `s0`, the rod (500 kg plus half the rope) on
/// it, the package (5 t plus half the rope) hanging from it on the rope's `EA / l` (the
/// two-mass chain: the rope's stretch lengthens the period by ~1e-3 here, which the chain
/// includes), in air, undamped. The heave is a step of 1 cm of the vessel at `t = 0`
/// with everything at rest: in the vessel's frame, the stroke starts 1 cm from its
/// equilibrium. The period is read off the package's earth-fixed heave `D + s + u(l)`
/// (the rope's 20 Hz mode, which the step rings, moves the light rod, not the package).
/// Every method.
///
/// Tolerance 2e-3 of the period: the lumping of the rope's 26 kg into the chain's two
/// masses misplaces `O(rho l / 6)` of mass in the rope's stretch (`k / k_rope` = 1e-3 of
/// it: 1e-6), the gas law's non-linearity at a 1 cm stroke shifts the period by
/// `O((A s / V)^2)` ~ 1e-8, the crossings' interpolation at 5 ms samples by
/// `O((w dt)^2)` ~ 1e-5, the integrators' error at rtol 1e-7 by ~1e-6 per period over
/// 8 periods (its atol 1e-8 m is 1e-6 of the stroke's amplitude); the 2e-3 is the order of the rope's own correction, so a model that lost
/// the rope's compliance or the rod's mass (9 % of the period's square) fails.
#[test]
fn the_gas_spring_has_its_linear_natural_period_after_a_small_heave() {
    let t_end = 50.0;
    // The step rings the rope's axial modes up to ~9000 rad/s; Kelvin-Voigt damping at 5 %
    // of critical in the mesh's highest mode lets them decay (in the rope's 126 rad/s mode
    // it is 7e-4 of critical, in the gas spring's, whose strain in the rope is 1e-3 of
    // its stroke, ~1e-7: a period shift of ~1e-14).
    let rope = More {
        cable: "segment_damping_ratio = 0.05",
        ..More::default()
    };
    for method in [Method::Rk45, Method::Galpha, Method::Ida, Method::Cvode] {
        let mut case = crate::case::parse(&lift(10.0, 1.09e6, &rope), &[]).unwrap();
        case.solver = crate::config::SolverOptions {
            rtol: 1e-7,
            atol_q: 1e-8.into(),
            atol_p: 1e-8.into(),
            max_steps: 2_000_000,
            ..solver_options(method, t_end)
        };
        let model = CableModel::new(&case).unwrap();
        let i = model.layout().compensator_index().unwrap();
        let mut y0 = model.initial_state();
        let s0 = y0[i];
        y0[i] += 0.01;
        let spring: &GasSpring = model.compensator().unwrap();
        let k_gas = spring.stiffness(s0);
        let cable_mass = 2.6 * 10.0;
        let k_rope = 8.0e7 / 10.0;
        let w = chain_frequency(
            500.0 + cable_mass / 2.0,
            k_gas,
            5000.0 + cable_mass / 2.0,
            k_rope,
        );
        let expected = std::f64::consts::TAU / w;
        let (rec, sol) = simulate_from(&model, &y0, 0.005);
        let end = model.layout().dof(8, 0).unwrap();
        let heave: Vec<f64> = rec.y.iter().map(|y| y[i] + y[end]).collect();
        let measured = crossing_period(&rec.t, &heave, s0 + y0[end], 0.0);
        let rel = (measured / expected - 1.0).abs();
        eprintln!(
            "{method:?}: natural period {measured:.5} s, linear {expected:.5} s (rel {rel:.1e}), \
             {} steps",
            sol.stats.steps
        );
        assert!(rel < 2e-3, "{method:?}: {measured} s vs {expected} s");
    }
}

/// `(a, b)` of the least-squares fit `a sin(w t) + b cos(w t) + c` to `x(t)` over the
/// samples with `t >= t0`.
fn harmonic_fit(t: &[f64], x: &[f64], w: f64, t0: f64) -> (f64, f64) {
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for (&t, &x) in t.iter().zip(x).filter(|(t, _)| **t >= t0) {
        let f = [(w * t).sin(), (w * t).cos(), 1.0];
        for i in 0..3 {
            r[i] += f[i] * x;
            for j in 0..3 {
                m[i][j] += f[i] * f[j];
            }
        }
    }
    // Cramer's rule on the 3x3 normal equations.
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&m);
    let column = |k: usize| {
        let mut mk = m;
        for i in 0..3 {
            mk[i][k] = r[i];
        }
        det(&mk) / d
    };
    (column(0), column(1))
}

/// Well above its natural period the compensator isolates the package: under a 0.5 m
/// heave at a third of the natural period the package's earth-fixed heave `D + s + u(l)`
/// has the two-mass chain's transmissibility `|x2 / D|` from
/// `[k1 + k2 + i w c - m1 w^2, -k2; -k2, k2 - m2 w^2] [x1; x2] = [(k1 + i w c) D; 0]`
/// (the gas spring `k1` and the rod's damping `c`, 10 % of critical, to the vessel; the
/// rope `k2` to the package): 0.145 here (the undamped single mass's `1/(r^2 - 1)` is
/// 1/8), against 1 for a fixed sheave.
///
/// Tolerance 5e-3 of the transmissibility: the model's natural period is 4.3e-4 off the
/// chain's (the period test above), which moves `1 / (r^2 - 1)` at `r = 3` by
/// `2 r^2 / (r^2 - 1)` = 2.25 times that, 1e-3; the start's free oscillation has decayed
/// by `exp(-zeta w_n 45 s)` ~ 5e-3 of its size when the fit starts and leaks into a
/// 22-period fit at another frequency by less than 1e-3 of that; rtol 1e-7. 5e-3 is 5x
/// the known part: a transmissibility of the single-mass `1/(r^2 - 1)` without the rod's
/// mass (9 % off) fails.
#[test]
fn well_above_its_natural_period_the_package_is_isolated() {
    let probe = model_of(&lift(10.0, 1.09e6, &More::default()));
    let s0 = probe.initial_state()[probe.layout().compensator_index().unwrap()];
    let k1 = probe.compensator().unwrap().stiffness(s0);
    let cable_mass = 2.6 * 10.0;
    let (m1, m2, k2) = (
        500.0 + cable_mass / 2.0,
        5000.0 + cable_mass / 2.0,
        8.0e7 / 10.0,
    );
    let wn = chain_frequency(m1, k1, m2, k2);
    let c = 0.1 * 2.0 * (k1 * (m1 + m2)).sqrt();
    let w = 3.0 * wn;
    let period = std::f64::consts::TAU / w;
    let heave = 0.5;
    let t_end = 50.0 + 22.0 * period;
    let vessel = format!("x = [ {{ amplitude = {heave}, period = {period}, phase = 0.0 }} ]");
    let rod = format!("damping = {c}");
    let text = lift(
        10.0,
        1.09e6,
        &More {
            cable: "segment_damping_ratio = 0.05",
            vessel: &vessel,
            rod: &rod,
            extra: "",
        },
    );
    let mut case = crate::case::parse(&text, &[]).unwrap();
    case.solver = crate::config::SolverOptions {
        rtol: 1e-7,
        atol_q: 1e-8.into(),
        atol_p: 1e-8.into(),
        max_steps: 2_000_000,
        ..solver_options(Method::Ida, t_end)
    };
    let model = CableModel::new(&case).unwrap();
    let i = model.layout().compensator_index().unwrap();
    let end = model.layout().dof(8, 0).unwrap();
    let (rec, sol) = simulate(&model, period / 40.0);
    let x: Vec<f64> = rec
        .t
        .iter()
        .zip(&rec.y)
        .map(|(&t, y)| model.vessel().at(t).d.x + y[i] + y[end])
        .collect();
    let (a, b) = harmonic_fit(&rec.t, &x, w, t_end - 22.0 * period);
    let measured = (a * a + b * b).sqrt() / heave;
    // The chain's response, in complex arithmetic by hand: z = k1 + k2 - m1 w^2 + i w c.
    let (zr, zi) = (k1 + k2 - m1 * w * w, w * c);
    let d2 = k2 - m2 * w * w;
    // x2 / D = k2 (k1 + i w c) / ((zr + i zi) d2 - k2^2).
    let (nr, ni) = (k2 * k1, k2 * w * c);
    let (dr, di) = (zr * d2 - k2 * k2, zi * d2);
    let expected = ((nr * nr + ni * ni) / (dr * dr + di * di)).sqrt();
    let rel = (measured / expected - 1.0).abs();
    eprintln!(
        "transmissibility at T = {period:.4} s: {measured:.5} against the chain's \
         {expected:.5} (rel {rel:.1e}; single mass {:.5}), {} steps",
        1.0 / (9.0 - 1.0),
        sol.stats.steps
    );
    assert!(rel < 5e-3, "{measured} vs {expected}");
    assert!(measured < 0.2, "not isolated: {measured}");
}

/// After a first call, nothing on the hot path allocates with a compensator: forces,
/// mass and Jacobian (with its border) calls, and the first-order adapter's right-hand
/// side, residual, IDA and CVODE setups (with the border's Woodbury factor) and solves.
#[test]
fn the_compensator_hot_path_allocates_nothing() {
    let n =
        super::allocations::bordered_hot_path_allocations(&model_of(&lift(200.0, 1.0e6, &WATER)));
    assert_eq!(n, 0, "{n} allocations in 10 rounds with a compensator");
}
