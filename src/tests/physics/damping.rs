//! Kelvin-Voigt axial damping (docs/damping.md): an axial mode's decay against its analytic rate,
//! the energy balance, and CVODE at high BDF order on a stiff cable (its Jacobian: `jacobian.rs`).

use crate::banded::Banded;
use crate::config::*;
use crate::model::CableModel;
use crate::problem::{FirstOrderSystem, JacobianBlocks, SecondOrderProblem};
use crate::solver::{integrator_for, Recorder, Stats};
use crate::tests::support::*;
use std::f64::consts::PI;
use std::path::Path;

fn integrate(
    model: &CableModel,
    y0: &[f64],
    opts: &SolverOptions,
    interval: f64,
) -> (Recorder, Stats) {
    let mut sys = FirstOrderSystem::new(model);
    let mut rec = Recorder::default();
    let mut method = integrator_for(opts.method);
    let sol = method
        .integrate(&mut sys, 0.0, y0, opts, interval, &mut rec)
        .unwrap_or_else(|e| panic!("{:?}: {e}", opts.method));
    (rec, sol.stats)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn mul(m: &Banded, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    m.mul_add(1.0, x, &mut y);
    y
}

/// A taut string with uniform `H + k` (constant tension), linear strain so that the axial
/// modes are exactly decoupled from the transverse ones: the damping matrix is then
/// `C = c/(H + k) K` on the axial unknowns, and every axial mode `K x = omega^2 M x` decays
/// as a damped oscillator with `zeta = c omega / (2 (H + k))`.
///
/// Continuum (`rho u_tt = (H + k) u_xx + c u_xxt`, fixed ends): mode 1 has
/// `omega_c = (pi/l) sqrt((H + k)/rho)` and the same `zeta(omega)`. Linear elements with the
/// consistent mass give `omega_h^2 = 6 (H + k)/(rho h^2) (1 - cos theta)/(2 + cos theta)`,
/// `theta = pi h / l`, so `zeta_h / zeta_c = omega_h / omega_c = 1 + theta^2/24 + O(theta^4)`.
#[test]
fn an_axial_mode_decays_at_its_modal_rate() {
    let n = 16;
    let h0 = 100.0;
    let c_damp = 0.5; // N s: zeta ~ 0.015 on the first axial mode
    let mut case = paper_case();
    case.model = Discretisation {
        dimension: Dimension::Two,
        strain: Strain::Linear,
        elements: n,
        max_element_length: None,
        min_element_length: None,
        end_element_length: None,
    };
    case.tension = Tension::Constant { value: h0 };
    case.cable.axial_damping = c_damp;
    let model = CableModel::new(&case).unwrap();
    let stiffness = h0 + model.axial_modulus(h0);
    let nq = model.nq();

    // The first axial mode of the undamped problem (M-normalised), and C at rest.
    let (omega, x) = modes(&model)
        .into_iter()
        .find(|(w, m)| *w > 0.0 && component_fraction(&model, m, 0) > 0.5)
        .unwrap();
    let z = vec![0.0; nq];
    let mut jac = JacobianBlocks::zeros(nq, model.half_bandwidth());
    model.jacobian(0.0, &z, &z, &z, &mut jac);
    assert!((dot(&x, &mul(&jac.m, &x)) - 1.0).abs() < 1e-12);
    let zeta = dot(&x, &mul(&jac.c, &x)) / (2.0 * omega);

    // The discrete modal value, and the discrete dispersion relation.
    let theta = PI / n as f64;
    let h = L0 / n as f64;
    let omega_h =
        (6.0 * stiffness / (RHO * h * h) * (1.0 - theta.cos()) / (2.0 + theta.cos())).sqrt();
    let omega_c = PI / L0 * (stiffness / RHO).sqrt();
    let zeta_h = c_damp * omega_h / (2.0 * stiffness);
    let zeta_c = c_damp * omega_c / (2.0 * stiffness);
    println!("omega {omega:.6} (discrete formula {omega_h:.6}, continuum {omega_c:.6})");
    println!("zeta {zeta:.6e} (discrete {zeta_h:.6e}, continuum {zeta_c:.6e})");
    // Eigen-solver and closed forms agree to round-off (condition ~ n^2).
    assert!((omega / omega_h - 1.0).abs() < 1e-10);
    assert!((zeta / zeta_h - 1.0).abs() < 1e-10);
    // C x = 2 zeta omega M x: the mode is an exact mode of the damped problem too.
    let cx = mul(&jac.c, &x);
    let mx = mul(&jac.m, &x);
    let off = cx
        .iter()
        .zip(&mx)
        .map(|(a, b)| (a - 2.0 * zeta * omega * b).abs())
        .fold(0.0, f64::max);
    assert!(off < 1e-10 * cx.iter().fold(0.0_f64, |m, v| m.max(v.abs())));
    // Against the continuum: the O(theta^2) consistent-mass dispersion, to its next order.
    let rel = (zeta_h / zeta_c - 1.0) / (theta * theta / 24.0);
    assert!(
        (rel - 1.0).abs() < theta * theta,
        "zeta_h/zeta_c - 1 = {rel} theta^2/24"
    );

    // Time domain: start in the mode at rest and follow its modal coordinate.
    let amp = 1e-4;
    let mut y0 = vec![0.0; 2 * nq];
    for (yi, xi) in y0.iter_mut().zip(&x) {
        *yi = amp * xi;
    }
    let period = 2.0 * PI / omega;
    let mut opts = case.solver;
    opts.t_end = 8.0 * period;
    opts.atol_q = (1e-10 * amp).into();
    opts.atol_p = (1e-10 * amp * omega).into();
    let (rec, stats) = integrate(&model, &y0, &opts, period / 20.0);
    let sigma = zeta * omega;
    let omega_d = omega * (1.0 - zeta * zeta).sqrt();
    let mut worst = 0.0_f64;
    for (t, y) in rec.t.iter().zip(&rec.y) {
        let eta = dot(&mx, &y[..nq]) / amp;
        let exact =
            (-sigma * t).exp() * ((omega_d * t).cos() + sigma / omega_d * (omega_d * t).sin());
        worst = worst.max((eta - exact).abs());
    }
    let decay = (-sigma * opts.t_end).exp();
    println!(
        "amplitude after 8 periods {decay:.4}; max modal error {worst:.2e} over {} steps",
        stats.steps
    );
    // The decay is visible (a wrong rate fails) ...
    assert!(decay < 0.6);
    // ... and followed to the integrator's accuracy: each step's local error is below
    // rtol of the state (here of the unit amplitude), and a damped mode does not amplify
    // them, so the global error is at most steps * rtol.
    assert!(
        worst <= stats.steps as f64 * opts.rtol,
        "modal error {worst:e}"
    );
}

/// Large-amplitude 3-D motion at constant length, gravity tension, non-linear strain: the
/// mechanical energy never increases, and what it loses is the dissipation
/// `Int c eps'^2 dx` integrated over time.
#[test]
fn energy_never_increases_and_its_loss_is_the_dissipation() {
    for end in [EndCondition::Fixed, EndCondition::Free] {
        let mut c = paper_case();
        c.model = Discretisation {
            dimension: Dimension::Three,
            strain: Strain::Nonlinear,
            elements: 8,
            max_element_length: None,
            min_element_length: None,
            end_element_length: None,
        };
        c.end.condition = end;
        c.cable.axial_damping = 0.5;
        c.initial.v = match end {
            EndCondition::Free => Shape::Linear { amplitude: 0.02 },
            _ => Shape::Sine { amplitude: 0.02 },
        };
        c.initial.u = Shape::Sine { amplitude: 1e-4 };
        c.initial.w = Shape::Sine { amplitude: 0.005 };
        c.solver.t_end = 0.03;
        let model = CableModel::new(&c).unwrap();
        let interval = 2e-5;
        let (rec, stats) = integrate(&model, &model.initial_state(), &c.solver, interval);
        let energy: Vec<f64> = rec
            .t
            .iter()
            .zip(&rec.y)
            .map(|(t, y)| model.energy(*t, y))
            .collect();
        let power: Vec<f64> = rec
            .t
            .iter()
            .zip(&rec.y)
            .map(|(t, y)| model.dissipation_rate(*t, y))
            .collect();
        let e0 = energy[0];
        // Solver error in the energy: at most steps * rtol of it (as in physics_dynamics).
        let solver_tol = stats.steps as f64 * c.solver.rtol * e0;
        let rise = energy
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::MIN, f64::max);
        // Dissipated energy by the trapezoidal rule; its error is ~ T dt^2 max|D''| / 12,
        // with D oscillating at up to twice the highest axial frequency of the mesh
        // (~2 * 2n/pi * 641 rad/s ~ 6.5e3 rad/s): (6.5e3 * 2e-5)^2 / 12 ~ 1.4e-3 of it.
        let mut dissipated = 0.0;
        let mut worst: f64 = 0.0;
        let mut largest_term = 0.0_f64;
        for k in 1..rec.t.len() {
            dissipated += 0.5 * (power[k] + power[k - 1]) * (rec.t[k] - rec.t[k - 1]);
            worst = worst.max((e0 - energy[k] - dissipated).abs());
            largest_term = largest_term.max(dissipated);
        }
        let quad_tol = 1.4e-3 * largest_term;
        println!(
            "{end:?}: E0 {e0:.4e} J, lost {:.4e} J, dissipated {dissipated:.4e} J, balance error \
             {worst:.2e} (tol {:.2e}), largest rise {rise:.2e}",
            e0 - energy.last().unwrap(),
            quad_tol + solver_tol
        );
        assert!(
            dissipated > 1e-3 * e0,
            "{end:?}: the damping must be doing something"
        );
        assert!(rise <= solver_tol, "{end:?}: energy rose by {rise:e}");
        assert!(
            worst <= quad_tol + solver_tol,
            "{end:?}: balance off by {worst:e}"
        );
    }
}

fn stiff_case(damping: f64) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/stiff/fig06_payout_ea1e8.toml");
    let sets: Vec<String> = [
        "initial.u=\"static\"".to_string(),
        "model.elements=16".into(),
        "solver.t_end=0.05".into(),
        "output.interval=1e-4".into(),
        "solver.max_steps=10000000".into(),
        // The absolute tolerances this study was measured with (the case file now leaves
        // them to the derived defaults).
        "solver.atol_q=1e-8".into(),
        "solver.atol_p=1e-5".into(),
        format!("cable.axial_damping={damping}"),
    ]
    .to_vec();
    crate::case::load(&path, &sets).unwrap()
}

fn midpoint(model: &CableModel, rec: &Recorder) -> Vec<f64> {
    let nq = model.nq();
    rec.y
        .iter()
        .map(|y| model.displacement_at(&y[..nq], 0.5)[1])
        .collect()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Fig. 6 pay-out at EA = 1e8 N (`cases/stiff/`), 16 elements, 0.05 s. Its axial modes span
/// ~6e4-1e6 rad/s and are undamped: BDF orders 3-5 are not A-stable on them, so CVODE at
/// `max_order = 5` without a step cap crawls (~350k RHS evaluations, as many as RK45).
///
/// `c = 100 N s` gives `zeta = c omega / (2 (H + k)) ~ 0.03` on the lowest axial mode and
/// more on the higher ones. The transverse (stretch-dominated, ~730 rad/s) mode is damped
/// only through the strain rate it causes: with the axial field quasi-static the stretch is
/// uniform, `eps = eps_m cos^2(omega_t t)`, `eps_m = (pi b / l)^2 / 4`, so the cable loses
/// `dE/dt = -c l eps_m^2 omega_t^2 / 2` on average of `E ~ EA l eps_m^2 / 2` (the stretch
/// energy dominates); `E ~ A^4` for this quartic potential, so the amplitude `A` decays at
/// `c omega_t^2 / (4 EA) ~ 0.13 /s`: 0.7 % over the run.
#[test]
fn axial_damping_makes_bdf5_efficient_on_a_stiff_cable() {
    let damping = 100.0;
    let case = stiff_case(damping);
    let b = 0.005;
    let model = CableModel::new(&case).unwrap();
    let y0 = model.initial_state();
    let interval = case.output.interval;
    let mut reference = case.solver;
    reference.method = Method::Rk45;
    reference.max_step = 0.0;
    reference.rtol = 1e-10;
    reference.atol_q = (1e-10 * b).into();
    reference.atol_p = (1e-7 * b).into();
    let (ref_rec, _) = integrate(&model, &y0, &reference, interval);
    let ref_mid = midpoint(&model, &ref_rec);

    // RK45's cost at the accuracy that matters, for the record (rtol 1e-4: its step is bound
    // by the stability limit, not by the tolerance; stiff_efficiency.rs).
    let mut rk = reference;
    rk.rtol = 1e-4;
    rk.atol_q = (1e-4 * b).into();
    rk.atol_p = (1e-1 * b).into();
    let (_, rk_stats) = integrate(&model, &y0, &rk, interval);

    let mut cv = case.solver;
    cv.method = Method::Cvode;
    cv.max_order = 5;
    cv.max_step = 0.0;
    cv.rtol = 1e-6;
    let (cv_rec, cv_stats) = integrate(&model, &y0, &cv, interval);
    let cv_err = max_diff(&midpoint(&model, &cv_rec), &ref_mid) / b;
    println!(
        "damped, c = {damping} N s: RK45 {} RHS; CVODE BDF5 {} RHS, {} steps, error {cv_err:.2e} b",
        rk_stats.rhs_evals, cv_stats.rhs_evals, cv_stats.steps
    );
    assert!(cv_err <= 1e-3, "CVODE BDF5 error {cv_err:e} b");

    // Without the damping, the same settings cannot do it in 10x the damped run's steps.
    let undamped = CableModel::new(&stiff_case(0.0)).unwrap();
    let mut capped = cv;
    capped.max_steps = 10 * cv_stats.steps;
    let mut sys = FirstOrderSystem::new(&undamped);
    let mut rec = Recorder::default();
    let r = integrator_for(Method::Cvode).integrate(
        &mut sys,
        0.0,
        &undamped.initial_state(),
        &capped,
        interval,
        &mut rec,
    );
    assert!(
        r.is_err(),
        "undamped BDF5 finished within {} steps",
        capped.max_steps
    );

    // The transverse effect: damped against undamped reference.
    let (und_rec, _) = integrate(&undamped, &undamped.initial_state(), &reference, interval);
    let und_mid = midpoint(&undamped, &und_rec);
    // Amplitude over the last 17 ms (two transverse periods), sampled every 0.1 ms.
    let last = |v: &[f64]| {
        v[v.len() - 170..]
            .iter()
            .fold(0.0_f64, |m, x| m.max(x.abs()))
    };
    let shrink = 1.0 - last(&ref_mid) / last(&und_mid);
    println!(
        "transverse midpoint: damped - undamped up to {:.2e} b; amplitude over the last \
         17 ms {:.2} % smaller",
        max_diff(&ref_mid, &und_mid) / b,
        100.0 * shrink
    );
    // The estimate above, 0.7 %, within a factor of 2 either way (it treats the motion as
    // one mode at the initial length; the run pays out 10 %).
    assert!(
        (0.0033..0.013).contains(&shrink),
        "transverse amplitude {shrink:e} smaller"
    );
}

#[test]
fn negative_or_non_numeric_damping_is_refused_with_its_key() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/stiff/fig06_payout_ea1e8.toml");
    for (value, reason) in [
        ("-1.0", ">= 0"),
        ("\"a lot\"", "number"),
        ("1e13", "above the largest"),
    ] {
        let e = crate::case::load(&path, &[format!("cable.axial_damping={value}")])
            .expect_err("refused");
        assert_eq!(e.key, "cable.axial_damping", "{value}: {e}");
        assert!(e.reason.contains(reason), "{value}: {}", e.reason);
    }
    // The default is no damping.
    let case = crate::case::load(&path, &[]).unwrap();
    assert_eq!(case.cable.axial_damping, 0.0);
}
