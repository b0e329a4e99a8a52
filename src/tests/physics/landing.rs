//! Landing a package on the seabed and lifting it off (issue 15, section 3): the drum tension and
//! rest depth against statics, the landing and lift-off times against the length history.

use crate::api::{load_str, run, RunSettings};

/// A 50 kg package (0.01 m^3, so `W_b = (50 - 10.25) g = 389.9 N` in water) on 10 m of
/// 1 kg/m rope, lowered by `l = l0 + A (1 - cos(omega t))` (`A = v1 / omega = 0.8 m`, period
/// 60 s) onto a seabed at 10.8 m, and recovered: at the top (`t = 30 s`, `l = 11.6 m`,
/// `l' = 0`) 0.8 m of rope (0.7 element lengths) has been paid out beyond landing.
const CASE: &str = r#"
title = "landing test"
[cable]
length = 10.0
mass_per_length = 1.0
axial_stiffness = 1.0e6
diameter = 0.01
axial_damping = 2.0e3
[end]
condition = "free"
mass = 50.0
volume = 0.01
added_mass = 20.0
drag = { area = 0.2, coefficient = 1.0 }
[tension]
model = "gravity"
[motion]
law = "sinusoidal"
v1 = 0.08377580409572781
omega = 0.10471975511965977
[initial]
u = "static"
[model]
dimension = 2
elements = 10
[fluid]
density = 1025.0
viscosity = 1.08e-3
coefficients = { normal = 1.2, tangential = 0.01, added_mass = 1.0 }
[seabed]
depth = 10.8
body_stiffness = 1.0e5
cable_stiffness = 1.0e4
[solver]
t_end = 60.0
[output]
interval = 0.5
probes = [1.0]
"#;

const G: f64 = 9.81;

#[test]
fn a_package_lands_rests_on_the_seabed_and_lifts_off_on_recovery() {
    let case = load_str(CASE).unwrap();
    let r = run(&case, &RunSettings::default()).unwrap();
    let c = case.case();
    let sb = c.seabed.unwrap();
    let n = c.model.elements as f64;
    let rho_sub = 1.0 - 1025.0 * std::f64::consts::PI * 0.01_f64.powi(2) / 4.0;
    let w_body = (50.0 - 1025.0 * 0.01) * G;
    let col = |name: &str| r.probes.column(name).unwrap();
    let t = r.probes.time();
    let top = t.iter().position(|&t| t == 30.0).unwrap();
    let l_top = col("l")[top];
    assert!((l_top - 11.6).abs() < 1e-9, "l = {l_top}");

    // Rest depth. At the top the body is at rest (l' = 0; the landing transient decays
    // within a few contact periods 2 pi sqrt(m_b / k_b) = 0.17 s at half critical). The rope
    // just above it is slack, so the end node carries the body's submerged weight and the
    // half element of rope that rests on it (its weight returns to the nodes), on the two
    // seabed springs there: d = (W_b + w_c l h/2) / (k_b + k_c l h/2), within 1 % (the
    // residual motion of the heap of rope beside it, drag on it).
    let half = 0.5 * l_top / n;
    let d_ref = (w_body + rho_sub * G * half) / (sb.body_stiffness + sb.cable_stiffness * half);
    let x_end = col("x@end")[top];
    let d = x_end - sb.depth;
    assert!(
        (d - d_ref).abs() <= 0.01 * d_ref,
        "rest depth {x_end} m: penetration {d:e} m, statics {d_ref:e} m \
         (W_b / k_b = {:e} m)",
        w_body / sb.body_stiffness
    );
    let contact = col("contact@end")[top];
    let springs = sb.body_stiffness + sb.cable_stiffness * half;
    assert!(
        (contact - springs * d).abs() <= 1e-6 * contact,
        "contact@end {contact} N is (k_b + k_c l h / 2) d at rest"
    );

    // Drum tension: the submerged weight of the hanging rope, from the sheave to the seabed
    // (its length in P is the depth less the rope's penetration), within one element's
    // weight: which node's share carries the touch-down point is a matter of the mesh.
    let d_rope = rho_sub * G / sb.cable_stiffness;
    let hanging = rho_sub * G * (sb.depth - d_rope);
    let drum = col("N@0")[top];
    let element = rho_sub * G * l_top / n;
    assert!(
        (drum - hanging).abs() <= element,
        "drum {drum} N after landing, hanging rope {hanging} N, one element {element} N"
    );
    let slack = col("slack")[top];
    assert_eq!(slack, 1.0, "the rope above the landed body is slack");

    // Landing and lift-off: the body (at x = l, the static stretch is in P) reaches the
    // seabed when l(t) = depth, on the way down and up: t1 = acos(1 - (depth - l0)/A)/omega
    // and T - t1. The dynamic stretch (drag at 0.08 m/s, l'' inertia: N/EA < 1e-6 m) and the
    // penetration (4 mm) shift the contact by at most 1 cm of length, at l' = v1 sin(omega t1).
    let s = r.summary.seabed.as_ref().expect("a seabed summary");
    let (a, omega) = (0.8, 0.10471975511965977);
    let t1 = (1.0 - (sb.depth - 10.0) / a).acos() / omega;
    let t2 = 60.0 - t1;
    let dt = 0.01 / (a * omega * (omega * t1).sin());
    let landed = s.landed_t.expect("landed");
    let lifted = s.lift_off_t.expect("lifted off");
    assert!(
        (landed - t1).abs() <= dt,
        "landed at {landed} s, expected {t1} +- {dt} s"
    );
    assert!(
        (lifted - t2).abs() <= dt,
        "lifted off at {lifted} s, expected {t2} +- {dt} s"
    );
    assert!(s.max_contact_n >= w_body, "{s:?}");
    assert!(
        s.max_piled_m < 5.0 * l_top / n && s.piled_t.is_none(),
        "{s:?}"
    );
    assert!(
        !r.warnings.iter().any(|w| w.contains("piled")),
        "{:?}",
        r.warnings
    );
    // The slack rope above the landed body (30 s, ~250 first axial periods) is the landed
    // length, not a loop: no long-slack warning (its free-hanging counterpart warns:
    // src/tests/physics/slack.rs).
    assert!(
        !r.warnings.iter().any(|w| w.contains("long slack")),
        "{:?}",
        r.warnings
    );

    // Recovered: hanging clear at t = 60 s (l = l0, l' = 0), the drum carries the whole
    // submerged weight again, to the drag and inertia of the slow recovery (< 1 %).
    let last = t.len() - 1;
    assert_eq!(col("contact@end")[last], 0.0);
    let full = rho_sub * G * 10.0 + w_body;
    let drum = col("N@0")[last];
    assert!(
        (drum - full).abs() <= 0.01 * full,
        "drum {drum} N, static {full} N"
    );
}

/// The landing case in a current `u_c` [m/s] (along y) below 10.85-10.9 m, which the body
/// (at the frame depth `x = l`) meets only after it landed (l = 10.9 m at t = 16.2 s); the
/// rope has no drag (coefficients 0), so the only horizontal loads on the body are its drag
/// and the seabed's friction while the rope above it is slack.
fn in_current(u_c: f64) -> String {
    CASE.replace(
        "coefficients = { normal = 1.2, tangential = 0.01, added_mass = 1.0 }",
        &format!(
            "coefficients = {{ normal = 0.0, tangential = 0.0, added_mass = 1.0 }}\n\
             current = {{ depths = [10.85, 10.9], velocities = [[0.0, 0.0, 0.0], \
             [0.0, {u_c}, 0.0]] }}"
        ),
    )
    .replace("t_end = 60.0", "t_end = 30.0")
    .replace("interval = 0.5", "interval = 0.1")
}

/// Regularised Coulomb friction on the landed body (docs/model.md section 16): the seabed
/// resists sliding with `F_t = mu N V / sqrt(V^2 + v_s^2)`.
///
/// - Held: in a current whose drag `F` on the body is half of `mu N`, the body creeps at
///   the speed where friction balances drag, `V = v_s F / sqrt((mu N)^2 - F^2)` (a few
///   mm/s: "held" to the regularisation), not at the current's.
/// - Sliding: with `F = 1.5 mu N` it slides at the speed where the drag of the relative
///   flow `(U - V)` balances `mu N V / sqrt(V^2 + v_s^2)` (solved below by fixed point).
///
/// `N` is the state's: both contact laws at the end node (the body's `k_b` and the rope's
/// `k_c l h / 2`) at its penetration `d` (the damper's term vanishes at rest vertically).
/// Each prediction is an exact balance of the steady state: the creep is steady from
/// landing on, and the slide's transient decays with `(m + m_a) / (rho_f C_d A (U - V))
/// = 0.25 s` from the current's arrival at t = 16.2 s, below 1e-3 by t = 18.5 s (the rope
/// above is still slack then: it becomes taut, pulled along the seabed, after ~18.7 s).
/// Both within 2e-3 (the transient and the drift of `N` as the rope pays out).
#[test]
fn a_landed_body_is_held_by_friction_below_mu_n_and_slides_above() {
    let (rho_f, cd, area, mu, v_s) = (1025.0, 1.0, 0.2, 0.5, 0.01);
    let q = 0.5 * rho_f * cd * area;
    let w_body = (50.0 - 1025.0 * 0.01) * G;
    // The contact normal is W_b plus about half an element of rope: 395 N (statics of the
    // first test); the currents are sized against it.
    let mu_n0 = mu * (w_body + 0.5 * 1.16 * (1.0 - 1025.0 * 0.25e-4 * std::f64::consts::PI) * G);
    for (ratio, t) in [(0.5, 28.0), (1.5, 18.5)] {
        let u_c = (ratio * mu_n0 / q).sqrt();
        let case = load_str(&in_current(u_c)).unwrap();
        let r = run(&case, &RunSettings::default()).unwrap();
        let c = case.case();
        let sb = c.seabed.unwrap();
        let col = |name: &str| r.probes.column(name).unwrap();
        let i = r
            .probes
            .time()
            .iter()
            .position(|&s| (s - t).abs() < 1e-9)
            .unwrap();
        assert_eq!(
            col("slack")[i],
            1.0,
            "the rope above the body is slack at {t} s"
        );
        let l = col("l")[i];
        let d = col("x@end")[i] - sb.depth;
        let normal = (sb.body_stiffness + sb.cable_stiffness * l / (2.0 * 10.0)) * d;
        let v = col("speed@end")[i];
        let expected = if ratio < 1.0 {
            let f = q * (u_c - v).powi(2);
            v_s * f / ((mu * normal).powi(2) - f * f).sqrt()
        } else {
            let mut s = u_c - (mu * normal / q).sqrt();
            for _ in 0..50 {
                let phi = s / (s * s + v_s * v_s).sqrt();
                s = u_c - (mu * normal * phi / q).sqrt();
            }
            s
        };
        println!(
            "F/(mu N) = {ratio}: current {u_c} m/s, N = {normal} N, speed {v} m/s, expected {expected} m/s"
        );
        assert!(
            (v - expected).abs() <= 2e-3 * expected,
            "F = {ratio} mu N: the body moves at {v} m/s, the friction law says {expected} m/s"
        );
        if ratio < 1.0 {
            assert!(
                v < v_s,
                "held: creeping below v_s = {v_s} m/s, not at {v} m/s"
            );
        }
    }
}

/// The shipped landing, `cases/ocean/land-package.toml`, run as shipped: a 2 t frame
/// lowered onto the seabed at 1000 m under a 1 m / 8 s heave lands once (it may bounce),
/// stays down, and over the last two heave periods (16 samples each: the mean of the
/// sinusoidal swing vanishes) rests at the statics of its node and leaves the drum the
/// hanging rope's submerged weight, to one element's weight as in the first test. The
/// slack rope above the landed frame is no long-slack warning, and 10 m of over-pay (one
/// element) piles nothing.
#[test]
fn the_shipped_landing_rests_at_statics_under_heave() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ocean/land-package.toml");
    let case = crate::api::load(&path).unwrap();
    let r = run(&case, &RunSettings::default()).unwrap();
    let c = case.case();
    let sb = c.seabed.unwrap();
    let s = r.summary.seabed.as_ref().expect("a seabed summary");
    assert!(s.landed_t.is_some() && s.lift_off_t.is_none(), "{s:?}");
    assert!(s.piled_t.is_none(), "{s:?}");
    assert!(
        !r.warnings
            .iter()
            .any(|w| w.contains("long slack") || w.contains("piled")),
        "{:?}",
        r.warnings
    );
    let t = r.probes.time();
    let window: Vec<usize> = (0..t.len())
        .filter(|&i| t[i] >= c.solver.t_end - 16.0 && t[i] < c.solver.t_end)
        .collect();
    assert_eq!(window.len(), 32);
    let mean = |name: &str| {
        let col = r.probes.column(name).unwrap();
        window.iter().map(|&i| col[i]).sum::<f64>() / window.len() as f64
    };
    let l = mean("l");
    let h = l / c.model.elements as f64;
    let w = (c.cable.mass_per_length
        - 1025.0 * std::f64::consts::PI * c.cable.diameter.unwrap().powi(2) / 4.0)
        * G;
    let w_body = (c.end.mass - 1025.0 * c.end.body.volume) * G;
    let d_ref = (w_body + w * h / 2.0) / (sb.body_stiffness + sb.cable_stiffness * h / 2.0);
    let d = mean("x@end") - sb.depth;
    assert!(
        (d - d_ref).abs() <= 0.01 * d_ref,
        "penetration {d} m, statics {d_ref} m"
    );
    let hanging = w * (sb.depth - w / sb.cable_stiffness);
    let drum = mean("N@0");
    assert!(
        (drum - hanging).abs() <= w * h,
        "mean drum {drum} N, hanging rope {hanging} N, one element {} N",
        w * h
    );
}
