//! A heaving sheave (docs/model.md section 5.4) with a light cable and an end body against the
//! linear SDOF, off and at resonance (the SDOF and the tolerance: docs/verification.md).

use crate::config::*;
use crate::model::CableModel;
use crate::tests::support::*;
use std::f64::consts::PI;

const EPS: f64 = 0.01;
const MASS: f64 = 1.0;
const LENGTH: f64 = 1.0;
const HEAVE: f64 = 1e-3;

fn heave_case(omega: f64, t_end: f64) -> Case {
    let mut c = cable_case(
        Dimension::Two,
        Strain::Linear,
        EndCondition::Free,
        Motion::Fixed,
        8,
        1.0e4,
    );
    c.cable.length = LENGTH;
    c.cable.mass_per_length = EPS * MASS / LENGTH;
    c.end.mass = MASS;
    c.tension = Tension::Constant { value: 10.0 };
    c.initial.u = Shape::Zero;
    c.initial.v = Shape::Zero;
    c.vessel.x = vec![Sinusoid {
        amplitude: HEAVE,
        period: 2.0 * PI / omega,
        phase: 0.0,
    }];
    c.solver = SolverOptions {
        rtol: 1e-9,
        atol_q: (1e-14).into(),
        atol_p: (1e-12).into(),
        max_steps: 10_000_000,
        ..solver_options(Method::Rk45, t_end)
    };
    c
}

/// `(wn, beta)` of the SDOF for the model's prestressed modulus.
fn sdof(model: &CableModel) -> (f64, f64) {
    let k = (10.0 + model.axial_modulus(10.0)) / LENGTH;
    let rho_l = EPS * MASS;
    let wn = (k / (MASS + rho_l / 3.0)).sqrt();
    (wn, (MASS + rho_l / 2.0) / (MASS + rho_l / 3.0))
}

/// The end's axial displacement relative to the sheave, sampled every `dt`.
fn run(case: &Case, dt: f64) -> (Vec<f64>, Vec<f64>) {
    let model = CableModel::new(case).unwrap();
    let (rec, _) = simulate(&model, dt);
    let nq = model.layout().nq();
    let u = rec
        .y
        .iter()
        .map(|y| model.displacement_at(&y[..nq], 1.0)[0])
        .collect();
    (rec.t, u)
}

#[test]
fn heave_away_from_resonance_matches_the_sdof() {
    let probe = CableModel::new(&heave_case(1.0, 1.0)).unwrap();
    let (wn, beta) = sdof(&probe);
    let r = 0.5;
    let w = r * wn;
    let t_end = 5.0 * 2.0 * PI / w;
    let (t, u) = run(&heave_case(w, t_end), t_end / 1000.0);
    let amp = beta * HEAVE * r * r / (1.0 - r * r);
    let worst = t
        .iter()
        .zip(&u)
        .map(|(&t, &u)| (u - amp * ((w * t).sin() - r * (wn * t).sin())).abs())
        .fold(0.0, f64::max);
    println!(
        "off resonance: wn = {wn:.4} rad/s, r = {r}, amplitude {amp:.4e} m, worst error {:.3e} of it",
        worst / amp
    );
    assert!(
        worst < 10.0 * EPS * EPS * amp,
        "worst error {worst:e} vs amplitude {amp:e}"
    );
    // The body's absolute steady amplitude against the ground, for the record.
    let ground = HEAVE * (1.0 + beta * r * r / (1.0 - r * r));
    assert!((ground / HEAVE - 1.0 / (1.0 - r * r)).abs() < EPS);
}

/// The same heave given as a record (`vessel.file`): `D = A sin(w t)` sampled `N = 50` times
/// per period (`theta = w h = 2 pi / N`) and interpolated by the natural cubic spline (its
/// natural ends are exact here: `D'' = 0` at both ends of whole periods). On a uniform grid
/// the spline's knot curvatures of a sinusoid are `m_k = g D''(t_k)` with
/// `g = 6 (2 - 2 cos theta) / (theta^2 (4 + 2 cos theta)) = 1 + theta^2/12 + ...`, linearly
/// interpolated between knots, which averages `sin` over an interval by
/// `(theta/2) / tan(theta/2) = 1 - theta^2/12 - ...`: the smooth part of the forcing is
/// `D''` times `1 - theta^4/180 + O(theta^6)`, so it changes the response `|u_e| <= amp (1 + r)`
/// by that share. The rest is a ripple of at most `theta^2/8` of `A w^2` at the sampling
/// frequency `N w` and above, far above resonance: forced response (and the free one it
/// starts) at most `beta (theta^2/8) A w^2 / (N w)^2` each, i.e. `(theta^2/8) (1 - r^2) /
/// (r N)^2` of `amp`. Mesh and model errors are the same in both runs; the solver's
/// (RK45, `rtol = 1e-9`) allowance is `100 rtol` of `amp`.
#[test]
fn a_recorded_heave_drives_the_cable_like_the_sinusoid_it_samples() {
    let probe = CableModel::new(&heave_case(1.0, 1.0)).unwrap();
    let (wn, beta) = sdof(&probe);
    let r = 0.5;
    let w = r * wn;
    let t_end = 5.0 * 2.0 * PI / w;
    let sine = heave_case(w, t_end);
    let samples = 50 * 5;
    let h = t_end / samples as f64;
    let t: Vec<f64> = (0..=samples).map(|k| k as f64 * h).collect();
    let mut recorded = sine.clone();
    recorded.vessel.x.clear();
    recorded.vessel.record = Some(VesselRecord {
        file: "sampled.csv".into(),
        d: [
            t.iter().map(|t| HEAVE * (w * t).sin()).collect(),
            vec![],
            vec![],
        ],
        t,
    });
    let dt = t_end / 1000.0;
    let ((_, a), (_, b)) = (run(&sine, dt), run(&recorded, dt));
    let worst = a
        .iter()
        .zip(&b)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let amp = beta * HEAVE * r * r / (1.0 - r * r);
    let theta = h * w;
    let smooth = (1.0 + r) * theta.powi(4) / 180.0;
    let ripple = 2.0 * theta * theta / 8.0 * (1.0 - r * r) / (r * 50.0).powi(2);
    let bound = amp * (smooth + ripple + 100.0 * 1e-9);
    println!(
        "recorded heave, h w = {theta:.4}: worst difference {:.3e} of the amplitude, bound \
         {:.3e} (smooth {smooth:.2e}, ripple {ripple:.2e})",
        worst / amp,
        bound / amp
    );
    assert!(worst < bound, "{worst:e} vs {bound:e}");
    assert!(worst > 0.0, "the record was not used");
}

#[test]
fn heave_at_resonance_grows_linearly() {
    let probe = CableModel::new(&heave_case(1.0, 1.0)).unwrap();
    let (wn, beta) = sdof(&probe);
    let periods = 10.0;
    let t_end = periods * 2.0 * PI / wn;
    let (t, u) = run(&heave_case(wn, t_end), t_end / 2000.0);
    let envelope = beta * HEAVE * wn * t_end / 2.0;
    let worst = t
        .iter()
        .zip(&u)
        .map(|(&t, &u)| (u - beta * HEAVE / 2.0 * ((wn * t).sin() - wn * t * (wn * t).cos())).abs())
        .fold(0.0, f64::max);
    let tol = 10.0 * EPS * EPS * envelope;
    println!(
        "resonance: envelope {envelope:.4e} m after {periods} periods, worst error {:.3e} of it",
        worst / envelope
    );
    assert!(worst < tol, "worst error {worst:e}, tolerance {tol:e}");
    // Linear growth: the peak of the last period against the first, as the SDOF's.
    let exact: Vec<f64> = t
        .iter()
        .map(|&t| beta * HEAVE / 2.0 * ((wn * t).sin() - wn * t * (wn * t).cos()))
        .collect();
    let peaks = |v: &[f64]| {
        let peak = |k: f64| {
            let (t0, t1) = (k * 2.0 * PI / wn, (k + 1.0) * 2.0 * PI / wn);
            t.iter()
                .zip(v)
                .filter(|(&t, _)| t >= t0 && t <= t1)
                .map(|(_, u)| u.abs())
                .fold(0.0, f64::max)
        };
        peak(periods - 1.0) / peak(0.0)
    };
    let (got, want) = (peaks(&u), peaks(&exact));
    println!("peak of the last period / the first: {got:.4} (SDOF {want:.4})");
    assert!(
        (got - want).abs() < tol / envelope * want,
        "{got} vs {want}"
    );
}
