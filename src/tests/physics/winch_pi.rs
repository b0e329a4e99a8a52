//! The PI tension winch (docs/model.md section 19.5): its Jacobian with the controller and brake,
//! and the heave-to-tension transfer function of a rigid rope with a mass against its closed form.

use crate::model::CableModel;
use crate::tests::support::*;
use nalgebra::Complex;

/// A `mass` kg body on `length` m of a stiff light rope (EA = 1e8 N, 0.01 kg/m, axial
/// damping `c`) under a constant static tension `tension` (its weight: `tension.model =
/// "constant"`, so that the weight does not change with the length), held by a PI winch
/// (`J / r^2` = 2000 kg, gains `[kp, ki]`), the sheave heaving by `amplitude` m at
/// `period` s, faded in over two periods.
#[allow(clippy::too_many_arguments)]
fn pi_case(
    length: f64,
    mass: f64,
    tension: f64,
    damping: f64,
    gains: [f64; 2],
    amplitude: f64,
    period: f64,
    t_end: f64,
) -> String {
    format!(
        r#"
title = "PI winch on a rigid rope"
[cable]
length = {length}
mass_per_length = 0.01
axial_stiffness = 1.0e8
axial_damping = {damping}
[end]
condition = "free"
mass = {mass}
[tension]
model = "constant"
value = {tension}
[motion]
law = "tension"
tension = {tension}
inertia = 2000.0
drum_radius = 1.0
max_accel = 100.0
min_length = 1.0
max_length = {max_length}
gains = [{kp}, {ki}]
[initial]
u = "static"
[model]
dimension = 2
elements = 4
[vessel]
x = [ {{ amplitude = {amplitude}, period = {period}, phase = 0.0 }} ]
ramp = {ramp}
[solver]
t_end = {t_end}
method = "ida"
rtol = 1e-8
"#,
        max_length = 20.0 * length,
        kp = gains[0],
        ki = gains[1],
        ramp = 2.0 * period,
    )
}

/// The complex amplitude `X` (`x(t) = Re(X e^{i w t})`) of samples `x` at times `t`, by
/// least squares on `1, cos(w t), sin(w t)` (the constant takes the mean).
fn phasor(t: &[f64], x: &[f64], w: f64) -> Complex<f64> {
    // Normal equations of the three-column basis: 3 x 3, solved by Cramer's rule.
    let mut a = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for (&ti, &xi) in t.iter().zip(x) {
        let f = [1.0, (w * ti).cos(), (w * ti).sin()];
        for i in 0..3 {
            b[i] += f[i] * xi;
            for j in 0..3 {
                a[i][j] += f[i] * f[j];
            }
        }
    }
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&a);
    let coef = |k: usize| {
        let mut m = a;
        for (row, bi) in m.iter_mut().zip(&b) {
            row[k] = *bi;
        }
        det(&m) / d
    };
    Complex::new(coef(1), -coef(2))
}

/// A PI winch on a rigid rope with a mass: the transfer function from the sheave's heave
/// `D` to the drum tension's error `e = N(0) - T_set`, amplitude and phase, within 1 %
/// over periods of 4 to 16 s.
///
/// The reference. The body (`M_e` = the body and the rope, rigid: every point of it moves
/// with `D + l`, plus the rope's stretch `e / k_r`, `k_r = (EA + i w c) / l` with its
/// damping) and the drum (`mu = J / r^2`), linearised about the set point:
/// `e = -M_e (D + L + e / k_r)''` and `mu L'' = (1 + kp) e + I`, `I' = ki e`. In phasors,
/// `s = i w`: `mu s^2 L = K e`, `K = 1 + kp + ki / s`, so
///
/// `e / D = -M_e s^2 / (1 + M_e s^2 / k_r + M_e K / mu)`.
///
/// What it leaves out, and the 1 %: the rope is not rigid (its own modes at
/// `pi sqrt(EA / rho) / l` ~ 6e3 rad/s: `(w / 6e3)^2` ~ 1e-7), its mass `rho l` = 0.5 kg
/// is distributed (5e-4 of `M_e` at most), the length drifts with the start (the double
/// pole of `L` at 0: `M_e`, `k_r` change by `rho dl / M_e` and `dl / l`, 1e-4 and
/// `(w / w_n)^2 dl / l` < 1e-4 for the drift of a few metres), the transport terms are
/// second order in `l'` (`rho l'^2` ~ 0.01 N against ~100 N); the start's transient
/// decays at `M_e ki / (mu + M_e (1 + kp))` = 0.5 /s, `e^-15` 30 s after the ramp, and the
/// integration's error is `rtol` = 1e-8. All of it is below 1e-3; the bound is the issue's
/// 1 %, on `|e/D - G| / |G|` (amplitude and phase in radians both within it).
#[test]
fn a_pi_winch_on_a_rigid_rope_has_its_linear_transfer_function() {
    let (length, mass, tension, damping) = (50.0, 1000.0, 9810.0, 1.3e6);
    let (kp, ki) = (1.0, 2.0);
    let mu = 2000.0;
    let m_e = mass + 0.01 * length;
    let amplitude = 0.5;
    for period in [4.0, 8.0, 16.0] {
        let w = 2.0 * std::f64::consts::PI / period;
        let settle = 2.0 * period + 30.0;
        let t_end = settle + 2.0 * period;
        let text = pi_case(
            length,
            mass,
            tension,
            damping,
            [kp, ki],
            amplitude,
            period,
            t_end,
        );
        let case = crate::case::parse(&text, &[]).unwrap_or_else(|e| panic!("{e}"));
        let model = CableModel::new(&case).unwrap_or_else(|e| panic!("{e}"));
        assert!(model.layout().controller_index().is_some());
        let (rec, _) = simulate(&model, period / 64.0);
        let (mut t, mut e, mut d) = (vec![], vec![], vec![]);
        for (&ti, y) in rec.t.iter().zip(&rec.y) {
            // The last two periods, 128 samples (the last one once).
            if ti >= settle - 1e-9 && ti < t_end - 1e-6 {
                t.push(ti);
                e.push(model.node_tension(ti, y, 0) - tension);
                d.push(model.vessel().at(ti).d.x);
            }
        }
        assert_eq!(t.len(), 128, "samples over the last two periods");
        let run = phasor(&t, &e, w) / phasor(&t, &d, w);
        let s = Complex::new(0.0, w);
        let k_r = (Complex::new(1.0e8, 0.0) + s * damping) / length;
        let k = Complex::new(1.0 + kp, 0.0) + ki / s;
        let g = -m_e * s * s / (1.0 + m_e * s * s / k_r + m_e * k / mu);
        let error = (run - g).norm() / g.norm();
        eprintln!(
            "T = {period} s: |e/D| {:.6e} N/m (reference {:.6e}), phase {:.6} rad ({:.6}), \
             relative error {error:.2e}",
            run.norm(),
            g.norm(),
            run.arg(),
            g.arg()
        );
        assert!(error < 0.01, "T = {period} s: {run} against {g}");
    }
}
