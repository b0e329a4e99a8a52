//! Heave compensation (docs/model.md section 5.7) on a stiff 100 m rope carrying 2 t in air: the
//! body's heave against `|1 - g e^(-i w lag)|` (derivation, tolerance: docs/verification.md).

use crate::case::parse;
use crate::model::CableModel;
use crate::output::Physics;
use crate::tests::support::*;
use std::f64::consts::{PI, TAU};

const PERIOD: f64 = 8.0;

fn case(compensation: &str) -> CableModel {
    let text = format!(
        r#"{}
[vessel]
x = [{{ amplitude = 1.0, period = {PERIOD} }}]
ramp = 16.0
[solver]
t_end = 64.0
rtol = 1e-7
[output]
interval = 0.05
{compensation}
"#,
        stiff_rope_with_2t(2)
    );
    let case = parse(&text, &[]).unwrap_or_else(|e| panic!("{e}"));
    CableModel::new(&case).unwrap()
}

/// The amplitude of the body's earth-fixed heave over the last four periods (a least
/// squares fit of `a cos + b sin + c` at the wave's frequency).
fn body_heave(model: &CableModel) -> f64 {
    let (rec, _) = simulate(model, 0.05);
    let n = model.layout().elements();
    let w = TAU / PERIOD;
    let (mut cc, mut ss, mut cs, mut xc, mut xs, mut c1, mut s1, mut x1, mut k) =
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (t, y) in rec.t.iter().zip(&rec.y) {
        if *t < 64.0 - 4.0 * PERIOD - 1e-9 {
            continue;
        }
        let x = model.node_position(*t, y, n)[0];
        let (s, c) = (w * t).sin_cos();
        cc += c * c;
        ss += s * s;
        cs += c * s;
        xc += x * c;
        xs += x * s;
        c1 += c;
        s1 += s;
        x1 += x;
        k += 1.0;
    }
    // Normal equations of [cos, sin, 1].
    let m = nalgebra::Matrix3::new(cc, cs, c1, cs, ss, s1, c1, s1, k);
    let v = m.lu().solve(&nalgebra::Vector3::new(xc, xs, x1)).unwrap();
    v[0].hypot(v[1])
}

#[test]
fn compensation_removes_the_heave_as_derived() {
    let free = body_heave(&case(""));
    println!("uncompensated body heave {free} m");
    assert!((free - 1.0).abs() < 0.01, "{free}");
    let full = body_heave(&case(
        "[motion.compensation]\nefficiency = 1.0\nmax_speed = 10.0\nmax_accel = 10.0",
    ));
    println!("full compensation: {full} m ({:.4} %)", 100.0 * full / free);
    assert!(full <= 0.1 * free, "{full}");
    assert!(full <= 1e-3 * free, "{full}");

    let lag = PERIOD / 12.0;
    let lagged = body_heave(&case(&format!(
        "[motion.compensation]\nefficiency = 1.0\nlag = {lag}\nmax_speed = 10.0\nmax_accel = 10.0"
    )));
    let want = 2.0 * (TAU / PERIOD * lag / 2.0).sin();
    println!(
        "lag {lag} s: {} against 2 sin(w lag / 2) = {want}",
        lagged / free
    );
    assert!((lagged / free - want).abs() < 1e-3, "{lagged}");

    // A speed limit of 0.5 m/s against the demand A w = 0.785 m/s: the gain g.
    let limited_model =
        case("[motion.compensation]\nefficiency = 1.0\nmax_speed = 0.5\nmax_accel = 10.0");
    let speed = (0..=6400)
        .map(|k| limited_model.motion().at(k as f64 * 0.01).dl.abs())
        .fold(0.0, f64::max);
    assert!(speed <= 0.5, "drum speed {speed}");
    // The gain is the limit over the sampled demand (within (pi/32)^2/2 of A w).
    let g = speed / (TAU / PERIOD);
    let g_max = 0.5 / (PI / 4.0);
    assert!((0.99 * g_max..=g_max).contains(&g), "{g}");
    let limited = body_heave(&limited_model);
    println!(
        "speed-limited (g = {g}): {} against 1 - g = {}",
        limited / free,
        1.0 - g
    );
    assert!((limited / free - (1.0 - g)).abs() < 1e-3, "{limited}");
}
