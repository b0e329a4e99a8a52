//! The tension winch (docs/model.md section 19): bordered Jacobian, the drum tension against its
//! set point under heave, the speed limit, the energy balance, the cost against a prescribed length.

use crate::config::{Case, LengthTable, Motion};
use crate::model::CableModel;
use crate::problem::SecondOrderProblem;
use crate::tests::support::*;

/// A 5 t package (4.3 t submerged) on `length` m of 25 mm wire in sea water, the winch set
/// to `tension` N; `extra` is appended to the case (more keys, sections).
pub(in crate::tests) fn package(length: f64, tension: f64, extra: &str) -> String {
    format!(
        r#"
title = "winch test"
[cable]
length = {length}
mass_per_length = 2.6
axial_stiffness = 8.0e7
diameter = 0.025
[end]
condition = "free"
mass = 5000.0
volume = 0.64
[tension]
model = "gravity"
[motion]
law = "tension"
tension = {tension}
inertia = 2000.0
drum_radius = 1.0
max_accel = 1.5
min_length = 10.0
[initial]
u = "static"
[model]
dimension = 2
elements = 8
[fluid]
density = 1025.0
viscosity = 1.08e-3
coefficients = {{ normal = 1.2, tangential = 0.008, added_mass = 1.0 }}
[solver]
t_end = 20.0
method = "rk45"
{extra}
"#
    )
}

fn model_of(text: &str) -> CableModel {
    let case = crate::case::parse(text, &[]).unwrap_or_else(|e| panic!("{e}"));
    CableModel::new(&case).unwrap_or_else(|e| panic!("{e}"))
}

/// Every column of `K`, `C`, `M` (banded part and border, through
/// [`JacobianBlocks::mul_add`]) against a Richardson-extrapolated central difference of
/// `R_p = M p' + h` along that unknown, in which `l''` is the drum's equation's at every
/// state (so the differences see the whole chain `h(l''(q, p))`). Returns the worst error
/// relative to its column's scale, of all columns and of the winch's `l`, `l'` columns.
///
/// Tolerance: the border's `l` and `l'` columns are analytic (model/winch_length_rates.rs),
/// its `da/dq`, `da/dp` central differences of `l''` (model/winch_border.rs
/// `BORDER_STEP` = 6e-6 of `l`, `l'`), with a truncation error of `step^2 / 6 |a'''|` ~
/// 6e-12 of the column's scale and a round-off of `eps |a| / step` ~ 4e-11; the test's
/// extrapolated differences (step `d` = 1e-5 of the unknown's scale) err by `d^4 |R^(5)|`
/// and add a round-off of `8 eps |R| / d` (in the bound). `1e-8` of the column's scale
/// leaves two orders of magnitude over the border's differences for the higher
/// derivatives of the fluid forces, and fails a missing term of the analytic columns
/// larger than that.
fn check_bordered_jacobian(
    model: &CableModel,
    q: &[f64],
    p: &[f64],
    pd: &[f64],
    t: f64,
) -> (f64, f64) {
    let w = model.layout().winch_index().expect("the winch's unknown");
    let (ax, limit) = model.axial_and_limit(t, q, p);
    use crate::model::winch::WinchLimit;
    assert!(
        matches!(limit, WinchLimit::Free | WinchLimit::Brake),
        "{limit:?} at {ax:?}"
    );
    // The natural step of each unknown: 1e-5 of the length for l, else 1e-5.
    let step = |which: usize, j: usize| {
        if j == w && which == 0 {
            1e-5 * q[w]
        } else {
            1e-5
        }
    };
    check_jacobian_blocks(model, t, (q, p, pd), w, step)
}

#[test]
fn the_bordered_jacobian_matches_finite_differences() {
    let model = model_of(&package(200.0, 48000.0, HEAVE));
    let n = model.nq();
    let w = model.layout().winch_index().expect("the winch's unknown");
    assert_eq!(w, n - 1);
    let y0 = model.initial_state();
    let mut rng = Stream::new(7);
    let mut q = y0[..n].to_vec();
    let dq = rng.vec(n, 1e-3);
    for i in 0..n - 1 {
        q[i] += dq[i];
    }
    let mut p = rng.vec(n, 0.1);
    p[w] = -0.4; // recovering, within the limits
    let pd = rng.vec(n, 0.2);
    let (worst, worst_w) = check_bordered_jacobian(&model, &q, &p, &pd, 3.3);
    eprintln!("bordered Jacobian: worst relative error {worst:e}, l and l' columns {worst_w:e}");
}

/// The same check with the PI controller (its unknown, the integral `I`, the last; its
/// row `I' = ki (mu l'' + B - I) / (1 + kp)`) and the brake creeping (`|l'|` within its
/// regularisation speed, where `B` depends on `l'`).
#[test]
fn the_bordered_jacobian_holds_with_a_pi_controller_and_the_brake() {
    let text = package(200.0, 48000.0, HEAVE).replace(
        "max_accel = 1.5",
        "max_accel = 10.0\ngains = [0.5, 0.8]\ndeadband = 200.0",
    );
    let model = model_of(&text);
    let n = model.nq();
    let w = model.layout().winch_index().expect("the winch's unknown");
    let z = model
        .layout()
        .controller_index()
        .expect("the controller's unknown");
    assert_eq!((w, z), (n - 2, n - 1));
    let y0 = model.initial_state();
    let mut rng = Stream::new(5);
    let mut q = y0[..n].to_vec();
    let dq = rng.vec(n, 1e-3);
    for i in 0..w {
        q[i] += dq[i];
    }
    let mut p = rng.vec(n, 0.1);
    p[w] = 0.004; // within the brake's 0.01 m/s
    p[z] = 300.0;
    let pd = rng.vec(n, 0.2);
    let (worst, worst_w) = check_bordered_jacobian(&model, &q, &p, &pd, 3.3);
    eprintln!(
        "bordered Jacobian, PI: worst relative error {worst:e}, l and l' columns {worst_w:e}"
    );
}

/// The same check with every other term that depends on `l` or `l'`: axial damping, the
/// tension-only law with the lowest element partly slack, a sheared current, axial added
/// mass, the end
/// body's drag, the water surface crossing the first element, and the seabed under the
/// two lowest nodes (the cable's and the body's contact), in 3-D.
#[test]
fn the_analytic_length_columns_hold_with_every_force() {
    // Node 7 (175 m) 1 m into the seabed, the body 26 m: forces of 2.5e4 N, of the order
    // of the tension, so that the differences' round-off stays at that scale.
    let extra = "[seabed]\ndepth = 174.0\nbody_stiffness = 1.0e3\ncable_stiffness = 1.0e3\n";
    // Built at 160 m (the seabed below the body at the start), evaluated at l = 200 m.
    let text = package(160.0, 4000.0, &format!("{HEAVE}{extra}"))
        .replace("mass = 5000.0", "mass = 60.0")
        .replace("max_accel = 1.5", "max_accel = 100.0")
        .replace(
            "volume = 0.64",
            "volume = 0.01\ndrag = { area = 0.5, coefficient = 1.0 }",
        )
        .replace("dimension = 2", "dimension = 3")
        .replace("u = \"static\"", "u = \"zero\"")
        .replace(
            "mass_per_length = 2.6",
            "mass_per_length = 2.6\naxial_damping = 2.0e4\ncompression = \"slack\"",
        )
        .replace(
            "added_mass = 1.0 }",
            "added_mass = 1.0, axial_added_mass = 0.5 }\nsurface = 10.0\n\
             current = { depths = [0.0, 300.0], velocities = [[0.0, 1.0, 0.2], [0.0, 0.2, -0.1]] }",
        );
    let model = model_of(&text);
    let n = model.nq();
    let w = model.layout().winch_index().expect("the winch's unknown");
    let mut rng = Stream::new(11);
    let mut q = rng.vec(n, 1e-3);
    q[w] = 200.0;
    let mut p = rng.vec(n, 0.1);
    p[w] = -0.3;
    let pd = rng.vec(n, 0.2);
    // The lowest element's mean tension near zero (partly slack: its ends at -+ half the
    // spread g rho_sub h l ~ 500 N), from its strain: k s_x = -H at its middle.
    let layout = model.layout();
    let ne = layout.elements();
    let (hl, xi) = (200.0 / ne as f64, 1.0 - 0.5 / ne as f64);
    let h = model.prestress(xi, 200.0);
    let k = model.axial_modulus(h);
    for c in 1..3 {
        let (i, j) = (layout.dof(ne - 1, c).unwrap(), layout.dof(ne, c).unwrap());
        q[j] = q[i];
    }
    let (a, b) = (layout.dof(ne - 1, 0).unwrap(), layout.dof(ne, 0).unwrap());
    q[b] = q[a] - h / k * hl;
    let t = 3.3;
    let y: Vec<f64> = q.iter().chain(&p).copied().collect();
    assert!(model.any_slack(t, &y), "the lowest element partly slack");
    let (worst, worst_w) = check_bordered_jacobian(&model, &q, &p, &pd, t);
    eprintln!(
        "bordered Jacobian, every force: worst relative error {worst:e}, l and l' columns \
         {worst_w:e}"
    );
}

/// `(t, l, l', N(0))` of a run of `model` sampled every `interval`.
pub(super) fn history(model: &CableModel, interval: f64) -> (Vec<f64>, Vec<[f64; 3]>, u64) {
    let (rec, sol) = simulate(model, interval);
    let n = model.nq();
    let w = model.layout().winch_index();
    let rows = rec
        .t
        .iter()
        .zip(&rec.y)
        .map(|(&t, y)| {
            let (l, dl) = match w {
                Some(w) => (y[w], y[n + w]),
                None => (model.axial_of_state(t, y).l, model.axial_of_state(t, y).dl),
            };
            [l, dl, model.node_tension(t, y, 0)]
        })
        .collect();
    (rec.t, rows, sol.stats.steps)
}

/// The case `text` of [`package`] with its drum fixed (`law = "fixed"`, the winch's keys
/// removed).
pub(super) fn fixed_drum(text: &str) -> String {
    text.lines()
        .filter(|l| {
            !["tension =", "inertia =", "drum_radius =", "max_accel ="]
                .iter()
                .any(|k| l.starts_with(k))
        })
        .collect::<Vec<_>>()
        .join("\n")
        .replace("law = \"tension\"", "law = \"fixed\"")
}

const HEAVE: &str = "[vessel]\nx = [ { amplitude = 2.0, period = 10.0, phase = 0.0 } ]\n";

/// The ideal winch under a 2 m / 10 s heave, within its limits: the drum tension is
/// `T_set + (J / r^2) l''` at every sample, with `l''` from the run's own `l'` samples
/// (central differences), and the package stays nearly still, so `|N(0) - T_set|` is
/// about `(J / r^2) A w^2`.
///
/// Tolerances. The identity: the central difference of `l'` over `dt` errs by
/// `dt^2 / 6 |l''''|`, bounded here by the fourth differences of the samples (times 1.5
/// for the peaks between them), plus the integration's `rtol |N|` (1e-6 of 63 kN,
/// 0.06 N). The swing: the package is still only to `O(mu / M)`, `mu = J / r^2 = 2000 kg`
/// against `M` = 5 t + 0.64 t added + 2.6 t of rope = 8.2 t: the bound is
/// `mu A w^2 (1 -+ mu / M)` (a fixed length would swing by `M A w^2`, 5 times more).
#[test]
fn the_ideal_winch_holds_its_set_point_under_a_heave() {
    let text = package(1000.0, 63400.0, HEAVE);
    let case = crate::case::parse(
        &text,
        &["motion.max_accel=100.0".into(), "solver.t_end=40.0".into()],
    )
    .unwrap();
    let model = CableModel::new(&case).unwrap();
    let mu = 2000.0;
    let t_set = 63400.0;
    let dt = 0.01;
    let (t, rows, _) = history(&model, dt);
    let mut worst_identity = 0.0_f64;
    let mut swing = 0.0_f64;
    for k in 2..t.len() - 2 {
        let ddl = (rows[k + 1][1] - rows[k - 1][1]) / (2.0 * dt);
        // l'''' ~ fourth difference of l' / dt^3 (l' is one derivative up).
        let d4 = (rows[k + 2][1] - 2.0 * rows[k + 1][1] + 2.0 * rows[k - 1][1] - rows[k - 2][1])
            / (2.0 * dt * dt * dt);
        let tol = mu * 1.5 * dt * dt / 6.0 * d4.abs() + 1e-6 * rows[k][2] + 1e-3 * mu;
        let err = (rows[k][2] - t_set - mu * ddl).abs();
        worst_identity = worst_identity.max(err);
        assert!(
            err <= tol,
            "t = {}: N(0) = {} N, T_set + mu l'' = {} N (tol {tol})",
            t[k],
            rows[k][2],
            t_set + mu * ddl
        );
        if t[k] > 20.0 {
            swing = swing.max((rows[k][2] - t_set).abs());
        }
    }
    let w = 2.0 * std::f64::consts::PI / 10.0;
    let bound = mu * 2.0 * w * w * (1.0 + mu / 8200.0);
    let floor = mu * 2.0 * w * w * (1.0 - mu / 8200.0);
    eprintln!(
        "ideal winch: |N(0) - T_set - mu l''| <= {worst_identity:.3} N; swing after the ramp \
         {swing:.0} N, mu A w^2 (1 + mu/M) = {bound:.0} N"
    );
    assert!(
        (floor..=bound).contains(&swing),
        "swing {swing} N outside {floor} ... {bound} N"
    );
}

/// The winch run of `case` and the same case with its `l(t)` (every other sample, `2 dt`
/// apart) prescribed as a table: the samples `(t, [l, l', N(0)])` of both, the winch's
/// `l''` at each sample, and both runs' steps and wall times.
#[allow(clippy::type_complexity)]
fn winch_and_table(
    case: &Case,
    dt: f64,
) -> (
    Vec<f64>,
    Vec<[f64; 3]>,
    Vec<[f64; 3]>,
    Vec<f64>,
    [(u64, f64); 2],
) {
    let model = CableModel::new(case).unwrap();
    let start = std::time::Instant::now();
    let (rec, sol) = simulate(&model, dt);
    let wall = start.elapsed().as_secs_f64();
    let n = model.nq();
    let w = model.layout().winch_index().unwrap();
    let winch: Vec<[f64; 3]> = rec
        .t
        .iter()
        .zip(&rec.y)
        .map(|(&t, y)| [y[w], y[n + w], model.node_tension(t, y, 0)])
        .collect();
    let ddl: Vec<f64> = rec
        .t
        .iter()
        .zip(&rec.y)
        .map(|(&t, y)| model.axial_of_state(t, y).ddl)
        .collect();
    let mut prescribed = case.clone();
    prescribed.motion = Motion::Table(LengthTable {
        file: "winch.csv".into(),
        t: rec.t.iter().step_by(2).copied().collect(),
        l: winch.iter().step_by(2).map(|r| r[0]).collect(),
    });
    let table_model = CableModel::new(&prescribed).unwrap();
    let start = std::time::Instant::now();
    let (_, table_rows, table_steps) = history(&table_model, dt);
    let table_wall = start.elapsed().as_secs_f64();
    (
        rec.t,
        winch,
        table_rows,
        ddl,
        [(sol.stats.steps, wall), (table_steps, table_wall)],
    )
}

/// At its speed limit the winch is a length control. With the limit at 1e-6 m/s the drum
/// is held: its tension follows the fixed-length run of the same case.
///
/// Tolerance: the speed limit's servo (model/winch.rs) keeps `|l'| <= max_speed`, so the
/// lengths differ by at most `max_speed t_end` (30 um): a stretch of the rope, `EA / l`
/// times that (2.4 N); `l''` is bounded by the servo's `2 max_speed / T_STOP` where the
/// drum reverses, `M` = 8.2 t times that (0.8 N); and each run's integration error,
/// `rtol |N|` (0.06 N each).
#[test]
fn at_its_speed_limit_the_winch_holds_like_a_fixed_drum() {
    let text = package(1000.0, 63400.0, HEAVE);
    let winch = crate::case::parse(
        &text,
        &["solver.t_end=30.0".into(), "motion.max_speed=1e-6".into()],
    )
    .unwrap();
    let fixed_text = fixed_drum(&text);
    let fixed = crate::case::parse(&fixed_text, &["solver.t_end=30.0".into()]).unwrap();
    let dt = 0.01;
    let (t, a, _) = history(&CableModel::new(&winch).unwrap(), dt);
    let (_, b, _) = history(&CableModel::new(&fixed).unwrap(), dt);
    let (mut worst, mut drift, mut swing) = (0.0_f64, 0.0_f64, 0.0_f64);
    for k in 0..t.len() {
        worst = worst.max((a[k][2] - b[k][2]).abs());
        drift = drift.max((a[k][0] - 1000.0).abs());
        swing = swing.max((b[k][2] - b[0][2]).abs());
    }
    let (ea_over_l, m, t_stop) = (8.0e7 / 1000.0, 8200.0, crate::model::winch::T_STOP);
    let tol = ea_over_l * 1e-6 * 30.0 + m * 2.0 * 1e-6 / t_stop + 2.0 * 1e-6 * 7e4;
    eprintln!(
        "held winch: |N_winch - N_fixed| <= {worst:.3} N (tol {tol:.2} N), |l - l0| <= \
         {drift:.2e} m, the fixed run's swing {swing:.0} N"
    );
    assert!(drift <= 1e-6 * 30.0 * (1.0 + 1e-9), "drift {drift} m");
    assert!(worst <= tol, "{worst} N > {tol} N");
}

/// The cost of a constant-tension run against the same case with the winch's `l(t)`
/// prescribed (a table of its samples, 0.01 s apart): steps and wall time, side by side,
/// for an explicit and an implicit method. The speed limit (0.8 m/s, below the heave's
/// 1.26 m/s) is reached twice a period.
#[test]
fn a_constant_tension_run_costs_about_as_much_as_its_prescribed_length() {
    for method in ["rk45", "ida"] {
        let text = package(1000.0, 63400.0, HEAVE);
        let case = crate::case::parse(
            &text,
            &[
                "motion.max_speed=0.8".into(),
                "solver.t_end=30.0".into(),
                format!("solver.method=\"{method}\""),
            ],
        )
        .unwrap();
        let (t, winch, _, _, cost) = winch_and_table(&case, 0.005);
        let at_limit = winch.iter().filter(|r| r[1].abs() >= 0.8 - 1e-6).count();
        let [(steps, wall), (table_steps, table_wall)] = cost;
        eprintln!(
            "{method}: {at_limit} of {} samples at the speed limit; winch {steps} steps \
             {wall:.3} s, table {table_steps} steps {table_wall:.3} s: ratio {:.2} (steps) \
             {:.2} (wall)",
            t.len(),
            steps as f64 / table_steps as f64,
            wall / table_wall
        );
        assert!(
            at_limit > t.len() / 20,
            "{method}: the run never reached the limit"
        );
        // The issue's bound (measured 2026-12-24: rk45 1.07, ida 1.24). Step counts, not
        // wall time: deterministic for a given build.
        let ratio = steps as f64 / table_steps as f64;
        assert!(
            ratio <= 1.3,
            "{method}: {ratio:.2}x the prescribed run's steps"
        );
    }
}

/// Why a constant-tension run can take 10x the steps of the fixed-length one: not the
/// winch's equations but the start. Released from the held static state at a set point
/// other than the static drum tension, the drum and the cable's axial modes start ringing
/// (215 N here, the drum-cable mode at ~0.45 s) and, undamped (`cable.axial_damping` 0),
/// ring for the whole run: BDF resolves them at every step. At the static drum tension the
/// same winch costs no more than the fixed drum (steps, IDA, no limit reached: measured
/// 1,364 against 1,980; off by 215 N, 22,204).
///
/// Bounds: at the static tension, within the issue's 1.3x of the fixed run; off it, more
/// than 5x (the ringing's amplitude, ~1e-4 m, is 100x the axial `atol_q`, so it is
/// resolved: BDF2's local error `(h w)^3 A / 12 <= atol` gives `h w <= 0.05`).
#[test]
fn the_start_transient_is_what_costs_an_undamped_winch_its_steps() {
    let text = package(1000.0, 63400.0, HEAVE);
    let fixed_text = fixed_drum(&text);
    let over = |extra: &[&str], text: &str| {
        let mut keys: Vec<String> =
            vec!["solver.t_end=30.0".into(), "solver.method=\"ida\"".into()];
        keys.extend(extra.iter().map(|k| k.to_string()));
        CableModel::new(&crate::case::parse(text, &keys).unwrap()).unwrap()
    };
    let fixed = over(&[], &fixed_text);
    let static_drum = fixed.node_tension(0.0, &fixed.initial_state(), 0);
    let (_, _, fixed_steps) = history(&fixed, 0.01);
    let at_static = format!("motion.tension={static_drum}");
    let (_, _, balanced) = history(&over(&[&at_static, "motion.max_speed=100.0"], &text), 0.01);
    let (_, _, off) = history(&over(&["motion.max_speed=100.0"], &text), 0.01);
    eprintln!(
        "IDA steps: fixed drum {fixed_steps}; winch at the static drum tension \
         {static_drum:.1} N {balanced}; at 63400 N {off}"
    );
    assert!(
        balanced as f64 <= 1.3 * fixed_steps as f64,
        "{balanced} steps against {fixed_steps}"
    );
    assert!(
        off as f64 > 5.0 * fixed_steps as f64,
        "{off} steps against {fixed_steps}"
    );
}

/// The tension winch's hot path allocates nothing after a first round: the model's force,
/// mass and Jacobian (with its border) calls, and the first-order adapter's right-hand
/// side, residual, IDA and CVODE setups (with the border's Woodbury factor) and solves.
#[test]
fn the_tension_winch_hot_path_allocates_nothing() {
    let n = super::allocations::bordered_hot_path_allocations(&model_of(&package(
        200.0, 48000.0, HEAVE,
    )));
    assert_eq!(
        n, 0,
        "{n} allocations in 10 rounds of the winch's force, mass, Jacobian, RHS and Newton calls"
    );
}
