//! Absolute tolerances from the case's scales (src/estimate/tolerance.rs): a cable scaled by
//! `lambda` takes the same steps; the derived values against the rule (docs/verification.md).

use crate::case::parse;
use crate::config::{AbsTolerance, Case, Method};
use crate::model::CableModel;
use crate::solver::{Recorder, Stats};
use crate::tests::support::simulate;

/// The case text with the `[solver]` tolerance keys removed (so they are derived).
fn without_tolerances(path: &str) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let mut doc: toml_edit::DocumentMut = text.parse().unwrap();
    let solver = doc["solver"].as_table_like_mut().unwrap();
    for k in ["rtol", "atol", "atol_q", "atol_p"] {
        solver.remove(k);
    }
    doc.to_string()
}

fn run(case: &Case) -> (Recorder, Stats, CableModel) {
    let model = CableModel::new(case).unwrap();
    let (rec, sol) = simulate(&model, case.output.interval);
    (rec, sol.stats, model)
}

/// The Fig. 6 string (constant tension 100 N, pay-out 1 m/s, b = 5 mm), scaled by `lambda`.
fn scaled_string(lambda: f64, method: Method, extra: &[String]) -> Case {
    let text = without_tolerances("cases/paper/fig06_payout_nonlinear_constant.toml");
    let mut sets = vec![
        format!("cable.length={:e}", 0.5 * lambda),
        format!("cable.axial_stiffness={:e}", 1.0e4 * lambda * lambda),
        format!("tension.value={:e}", 100.0 * lambda * lambda),
        format!("motion.v0={:e}", lambda),
        format!(
            "initial.v={{shape=\"sine\",amplitude={:e}}}",
            0.005 * lambda
        ),
        "solver.t_end=0.1".to_string(),
        "output.interval=1e-3".to_string(),
        format!("solver.method=\"{}\"", method.name()),
        "solver.rtol=1e-6".to_string(),
    ];
    sets.extend(extra.iter().cloned());
    parse(&text, &sets).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn one_rtol_is_the_same_accuracy_at_every_scale() {
    let lambda = 1.0e3;
    for method in [Method::Rk45, Method::Cvode] {
        let name = method.name();
        let (small, s_small, _) = run(&scaled_string(1.0, method, &[]));
        let (large, s_large, _) = run(&scaled_string(lambda, method, &[]));
        // Same step sequence: the weighted norms are equal up to round-off, and a decision
        // of the step-size controller flips only on an exact tie.
        assert_eq!(s_small.steps, s_large.steps, "{name}: steps differ");
        assert_eq!(s_small.rhs_evals, s_large.rhs_evals, "{name}");
        let amplitude = small.y.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut worst = 0.0f64;
        for (a, b) in small.y.iter().zip(&large.y) {
            // y has displacements (x lambda) and rates (x lambda): the same factor.
            for (x, y) in a.iter().zip(b) {
                worst = worst.max((x - y / lambda).abs());
            }
        }
        // Round-off of the scaled arithmetic over the run, far below rtol.
        assert!(
            worst <= 1e-9 * amplitude.max(1.0),
            "{name}: scaled solutions differ by {worst:e} (amplitude {amplitude:e})"
        );
        // The fixed tolerance of old breaks the invariance: the large cable is then held
        // to 1e-10 m, a million times tighter relatively, and takes more steps.
        let fixed = ["solver.atol=1e-10".to_string()];
        let (_, f_small, _) = run(&scaled_string(1.0, method, &fixed));
        let (_, f_large, _) = run(&scaled_string(lambda, method, &fixed));
        assert!(
            f_large.steps > f_small.steps,
            "{name}: a fixed atol should cost more on the large cable ({} vs {})",
            f_large.steps,
            f_small.steps
        );
    }
}

fn scales(case: &Case) -> ([f64; 3], [f64; 3]) {
    match (case.solver.atol_q, case.solver.atol_p) {
        (AbsTolerance::Scaled(q), AbsTolerance::Scaled(p)) => (q, p),
        other => panic!("expected derived tolerances, got {other:?}"),
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs()
}

#[test]
fn laboratory_string_scales_follow_the_rule() {
    // Fig. 6 (gravity tension, m g = 100 N, pay-out 1 m/s to 0.9 m at t = 0.4 s).
    let text = without_tolerances("cases/paper/fig06_payout_nonlinear_gravity.toml");
    let case = parse(&text, &[]).unwrap();
    let (q, p) = scales(&case);
    let (g, m, rho, ea, b) = (9.81, 100.0 / 9.81, 1.0, 1.0e4, 0.005);
    let l = 0.9;
    let hbar = g * m + 0.5 * rho * g * l;
    // Axial: the static stretch (9.4 mm) exceeds the initial 5 mm amplitude.
    let stretch = hbar * l / ea;
    assert!(stretch > b);
    let expect_q = [stretch, b, 1e-3 * stretch];
    let omega = std::f64::consts::PI / l * (hbar / rho).sqrt();
    let rate = omega + 1.0 / 0.5;
    for c in 0..3 {
        assert!(
            close(q[c], expect_q[c]),
            "q[{c}] = {} vs {}",
            q[c],
            expect_q[c]
        );
        assert!(close(p[c], expect_q[c] * rate), "p[{c}]");
    }
}

#[test]
fn ocean_deployment_scales_follow_the_rule() {
    let case = parse(
        &std::fs::read_to_string("cases/ocean/deploy-1000m.toml").unwrap(),
        &[],
    )
    .unwrap();
    let (q, _) = scales(&case);
    // Free end: offset Int_0^L f s / (m g + w s) ds, f = 0.5 rho_f C_N d U^2, w the submerged
    // weight per length,
    // at the longest length L = 1010 m, by quadrature here (closed form in the code).
    let (rho_f, cn, d, u) = (1025.0, 1.2, 0.0173, 0.3);
    let f = 0.5 * rho_f * cn * d * u * u;
    // Submerged weights (fluid.buoyancy defaults to true): the rope displaces
    // rho_f pi d^2 / 4 = 0.241 kg/m of water; the bare end mass displaces nothing.
    let w_sub = 1.1 - rho_f * std::f64::consts::PI * d * d / 4.0;
    let (h_end, w, l) = (500.0 * 9.81, w_sub * 9.81, 1010.0);
    let n = 100_000;
    let offset: f64 = (0..n)
        .map(|k| {
            let s = (k as f64 + 0.5) * l / n as f64;
            f * s / (h_end + w * s) * l / n as f64
        })
        .sum();
    assert!(
        (q[1] - offset).abs() < 1e-8 * offset,
        "{} vs {offset}",
        q[1]
    );
    // No current along z: 1e-3 of the largest scale.
    assert!(close(q[2], 1e-3 * q[1]));
    // Axial: the geometric shortening of a 42 m offset beats the 0.26 m static stretch.
    assert!(close(q[0], q[1] * q[1] / l));
    // Six orders of magnitude above the laboratory string's: what a fixed atol ignores.
    assert!(q[1] > 1e3 * 0.005);
}

/// A moving sheave: the transverse scales include its excursion (the hanging cable lags
/// behind it by up to all of it); the axial scale the stretch its heave causes, the
/// excursion itself with the lower end held, the dynamic stretch `(m + rho L) a L / EA`
/// with it free, where `a = sum A w^2` bounds the heave acceleration.
#[test]
fn vessel_motion_scales_follow_the_rule() {
    // heave-600s (heave 2 m / 8 s + 0.5 m / 11 s, free 500 kg end) with a sway added.
    let text = std::fs::read_to_string("cases/ocean/heave-600s.toml").unwrap();
    let sway = "vessel.y=[{ amplitude = 0.3, period = 9.0, phase = 1.0 }]".to_string();
    let free = parse(&text, std::slice::from_ref(&sway)).unwrap();
    let (q, _) = scales(&free);
    let accel = 2.0 * (std::f64::consts::TAU / 8.0_f64).powi(2)
        + 0.5 * (std::f64::consts::TAU / 11.0_f64).powi(2);
    let (m, rho, l, ea) = (500.0, 1.1, 500.0, 4.0e7);
    let dynamic = (m + rho * l) * accel * l / ea;
    let hbar_stretch = {
        // Submerged weights: the axial scale keeps the larger static stretch.
        let w = (rho - 1025.0 * std::f64::consts::PI * 0.0173_f64.powi(2) / 4.0) * 9.81;
        (m * 9.81 + 0.5 * w * l) * l / ea
    };
    assert!(close(q[1], 0.3), "v scale {}", q[1]);
    assert!(close(q[2], 1e-3 * 0.3), "w scale {}", q[2]);
    assert!(dynamic < hbar_stretch && close(q[0], hbar_stretch), "{q:?}");
    // The dynamic stretch is below the static one unless the heave acceleration beats the
    // submerged weight's: a nearly neutral body (0.48 m^3 displaces 492 kg) under a short,
    // steep heave (2 m at 3 s: 8.8 m/s^2).
    let steep = [
        sway.clone(),
        "end.volume=0.48".into(),
        "vessel.x=[{ amplitude = 2.0, period = 3.0 }]".into(),
    ];
    let (q, _) = scales(&parse(&text, &steep).unwrap());
    let dynamic = (m + rho * l) * 2.0 * (std::f64::consts::TAU / 3.0_f64).powi(2) * l / ea;
    assert!(close(q[0], dynamic), "{} vs {dynamic}", q[0]);
    // A held lower end is stretched by the whole heave excursion.
    let held = parse(&text, &[sway, "end.condition=\"fixed\"".into()]).unwrap();
    let (q, _) = scales(&held);
    assert!(close(q[0], 2.5), "{}", q[0]);
}
