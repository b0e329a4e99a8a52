//! Generalized-alpha against theory: second order on an exact oscillator, a stiff mode's spectral
//! radius against `rho_inf`, a tight RK45 within a derived bound, an error that falls with `rtol`.

use crate::case::parse;
use crate::config::{Method, SolverOptions};
use crate::model::CableModel;
use crate::problem::FirstOrderSystem;
use crate::solver::galpha::{Coefficients, GeneralizedAlpha};
use crate::solver::rk45::Rk45;
use crate::solver::{Integrator, Recorder, Solution};
use crate::tests::support::*;

fn options(rho_inf: f64, t_end: f64) -> SolverOptions {
    SolverOptions {
        method: Method::Galpha,
        rho_inf,
        t_end,
        rtol: 1e-6,
        atol_q: 1e-12.into(),
        atol_p: 1e-12.into(),
        max_steps: 10_000_000,
        ..SolverOptions::default()
    }
}

fn integrate(
    problem: &Oscillators,
    q0: &[f64],
    integrator: &mut dyn Integrator,
    opts: &SolverOptions,
    interval: f64,
) -> (Recorder, Solution) {
    let mut sys = FirstOrderSystem::new(problem);
    let mut y0 = q0.to_vec();
    y0.extend(vec![0.0; q0.len()]);
    let mut rec = Recorder::default();
    let sol = integrator
        .integrate(&mut sys, 0.0, &y0, opts, interval, &mut rec)
        .unwrap_or_else(|e| panic!("{e}"));
    (rec, sol)
}

/// The largest displacement error over the samples against the exact solution.
fn max_error(problem: &Oscillators, q0: &[f64], rec: &Recorder) -> f64 {
    rec.t
        .iter()
        .zip(&rec.y)
        .map(|(t, y)| {
            let exact = problem.exact(*t, q0);
            (y[0] - exact[0]).abs()
        })
        .fold(0.0, f64::max)
}

/// Fixed steps on `q'' + q = 0`: the error falls 4x per halving of `h` (second order) for
/// every `rho_inf`, and for `rho_inf = 1` (the trapezoidal rule, no amplitude error) the
/// discrete solution is the exact rotation of the trapezoidal propagator.
#[test]
fn fixed_steps_converge_at_second_order() {
    let problem = Oscillators::new(vec![1.0], vec![0.0], vec![1.0]);
    let q0 = [1.0];
    let t_end = 10.0;
    for rho in [1.0, 0.8, 0.5, 0.0] {
        let opts = options(rho, t_end);
        let errors: Vec<f64> = [0.04, 0.02, 0.01, 0.005]
            .iter()
            .map(|&h| {
                // Sampled at the steps: no interpolation error.
                let (rec, _) = integrate(
                    &problem,
                    &q0,
                    &mut GeneralizedAlpha::with_fixed_step(h),
                    &opts,
                    8.0 * h,
                );
                max_error(&problem, &q0, &rec)
            })
            .collect();
        for (h, pair) in [0.04, 0.02, 0.01].iter().zip(errors.windows(2)) {
            let ratio = pair[0] / pair[1];
            // 4 (1 + O(omega h)): the next term of the error, relative, is of the order of
            // omega h <= 0.04; allowed: 4 %.
            println!("rho_inf {rho}, h {h}: error {:e}, ratio {ratio}", pair[0]);
            assert!(
                (3.84..4.16).contains(&ratio),
                "rho_inf {rho}, h {h}: error ratio {ratio} per halving ({errors:?})"
            );
        }
        if rho == 1.0 {
            // The trapezoidal rule's propagator of `(q, q')` is the Cayley transform of the
            // rotation's generator: a rotation by `theta = 2 atan(omega h / 2)` per step,
            // so `q_n = cos(n theta)` exactly (with the exact `a_0`), to round-off.
            for h in [0.04, 0.01] {
                let (rec, _) = integrate(
                    &problem,
                    &q0,
                    &mut GeneralizedAlpha::with_fixed_step(h),
                    &opts,
                    8.0 * h,
                );
                let theta = 2.0 * (h / 2.0_f64).atan();
                for (t, y) in rec.t.iter().zip(&rec.y) {
                    let discrete = (t / h * theta).cos();
                    assert!(
                        (y[0] - discrete).abs() < 1e-11,
                        "h {h}, t {t}: {} against the rotation's {discrete}",
                        y[0]
                    );
                }
            }
        }
    }
}

/// A mode with `omega h = 1e4` decays per step by the spectral radius `rho_inf` (the
/// eigenvalues of the amplification matrix all tend to `-rho_inf` as `omega h -> infinity`,
/// Chung & Hulbert's optimal choice). With a repeated eigenvalue the decay over `n` steps
/// is `rho^n` times a polynomial of degree at most 2 in `n`, so the measured rate between
/// steps `n1` and `n2` lies in `[rho, rho (n2 / n1)^(2 / (n2 - n1))]`; the finite
/// `omega h` moves the eigenvalues by `O((omega h)^-1)`, 1e-4.
#[test]
fn a_very_stiff_mode_decays_by_rho_inf_per_step() {
    let (omega, h) = (1e6, 1e-2);
    let problem = Oscillators::new(vec![1.0], vec![0.0], vec![omega * omega]);
    let q0 = [1.0];
    let (n1, n2) = (100u32, 200u32);
    for rho in [1.0, 0.8, 0.5] {
        let size = |steps: u32| {
            let opts = options(rho, f64::from(steps) * h);
            let (_, sol) = integrate(
                &problem,
                &q0,
                &mut GeneralizedAlpha::with_fixed_step(h),
                &opts,
                opts.t_end,
            );
            sol.y_end[0].hypot(sol.y_end[1] / omega)
        };
        let rate = (size(n2) / size(n1)).powf(1.0 / f64::from(n2 - n1));
        let polynomial = (f64::from(n2) / f64::from(n1)).powf(2.0 / f64::from(n2 - n1));
        println!("rho_inf {rho}: measured {rate}, polynomial factor {polynomial}");
        assert!(
            rate >= rho * (1.0 - 1e-4) && rate <= rho * polynomial * (1.0 + 1e-4),
            "rho_inf {rho}: measured spectral radius {rate}"
        );
    }
    // rho_inf = 0 annihilates it: after 3 steps (the triple eigenvalue 0) nothing is left
    // but round-off of the step's terms (~ omega^2 h^2 eps relative).
    let opts = options(0.0, 10.0 * h);
    let (_, sol) = integrate(
        &problem,
        &q0,
        &mut GeneralizedAlpha::with_fixed_step(h),
        &opts,
        opts.t_end,
    );
    let left = sol.y_end[0].hypot(sol.y_end[1] / omega);
    assert!(left < 1e-6, "rho_inf 0: {left:e} left after 10 steps");
}

/// The case the test runs: the plucked string of tests/fixtures (constant tension,
/// fixed ends, 6 elements), lengthened to 0.05 s.
fn plucked_string() -> CableModel {
    let text = include_str!("../../../tests/fixtures/plucked-string.toml");
    let case = parse(text, &["solver.t_end = 0.05".to_string()]).expect("valid fixture");
    CableModel::new(&case).unwrap()
}

struct CableRun {
    /// Transverse displacement at midspan per sample.
    mid: Vec<f64>,
    steps: u64,
    /// The largest `|q_i|` over the samples.
    q_max: f64,
}

fn run_cable(
    model: &CableModel,
    integrator: &mut dyn Integrator,
    opts: &SolverOptions,
) -> CableRun {
    let y0 = model.initial_state();
    let mut sys = FirstOrderSystem::new(model);
    let mut rec = Recorder::default();
    let sol = integrator
        .integrate(&mut sys, 0.0, &y0, opts, 1e-3, &mut rec)
        .unwrap_or_else(|e| panic!("{e}"));
    let nq = sys.nq();
    CableRun {
        mid: rec
            .y
            .iter()
            .map(|y| model.displacement_at(&y[..nq], 0.5)[1])
            .collect(),
        steps: sol.stats.steps,
        q_max: rec.y.iter().map(|y| max_abs(&y[..nq])).fold(0.0, f64::max),
    }
}

fn max_difference(a: &CableRun, b: &CableRun) -> f64 {
    assert_eq!(a.mid.len(), b.mid.len());
    a.mid
        .iter()
        .zip(&b.mid)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The bound from galpha's tolerances: every accepted step passes `||e||_WRMS <= 1` over
/// the `2 nq` displacements and velocities (over the `nq` displacements on the first step),
/// so its displacement error is `|e_i| <= sqrt(2 nq) (rtol |q_i| + atol_q)`. The velocity's
/// local error, on a mode of frequency `omega`, is at leading order `C_v h^3 omega^4 A`
/// against the displacement's `C h^3 omega^3 A`, so its share of the displacement
/// (`e_v / omega`, an undamped oscillation being a rotation in `(q, p / omega)`) is at most
/// `C_v / C` of the displacement's. The global error is at most the sum of the local ones.
fn galpha_bound(run: &CableRun, opts: &SolverOptions, nq: usize) -> f64 {
    let c = Coefficients::from_rho_inf(opts.rho_inf);
    let share = 1.0 + (c.velocity_error_constant() / c.error_constant()).abs();
    let per_step =
        (2.0 * nq as f64).sqrt() * (opts.rtol * run.q_max + opts.atol_q.of(1, opts.rtol));
    run.steps as f64 * per_step * share
}

#[test]
fn agrees_with_rk45_on_the_plucked_string_and_converges_with_rtol() {
    let model = plucked_string();
    let nq = model.layout().nq();
    let base = model.case().solver;
    let mut tight = base;
    tight.rtol = 1e-11;
    tight.atol_q = 1e-15.into();
    tight.atol_p = 1e-12.into();
    let reference = run_cable(&model, &mut Rk45::new(), &tight);
    let mut previous = f64::INFINITY;
    for rtol in [1e-5, 1e-6, 1e-7] {
        let opts = SolverOptions {
            method: Method::Galpha,
            rtol,
            ..base
        };
        let r = run_cable(&model, &mut GeneralizedAlpha::new(), &opts);
        let diff = max_difference(&r, &reference);
        let bound = galpha_bound(&r, &opts, nq);
        println!(
            "rtol {rtol}: {} steps, difference {diff:e}, bound {bound:e}",
            r.steps
        );
        assert!(
            diff <= bound,
            "rtol {rtol}: difference {diff:e} > bound {bound:e}"
        );
        // Local error ~ h^3 held at rtol: h ~ rtol^(1/3), global ~ h^2 ~ rtol^(2/3), 4.6x
        // per decade; at least 2x asked (the step count is an integer, the controller has
        // a dead band).
        assert!(
            diff * 2.0 <= previous,
            "rtol {rtol}: difference {diff:e}, at the 10x looser rtol {previous:e}"
        );
        previous = diff;
    }
}
