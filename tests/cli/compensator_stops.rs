//! The compensator's end stops (docs/sea-and-winch.md, "End stops"), by the executable: located
//! entries into both buffers, a warning, and the buffer force the rod's momentum balance needs.

use crate::support::drumline;
use drumline::output::ProbeTable;
use std::path::Path;

/// The stroke, the buffer's depth and the rod of [`CASE`].
const STROKE: f64 = 3.0;
const BUFFER: f64 = 0.05;
const PRECHARGE: f64 = 1.09e6;
const GAS_VOLUME: f64 = 0.5;
const PISTON: f64 = 0.05;
const ROD: f64 = 500.0;
const G: f64 = 9.81;
/// The heave: 2.7 m at 9 s, faded in over two periods (the default `vessel.ramp`).
const HEAVE: f64 = 2.7;
const PERIOD: f64 = 9.0;
const RAMP: f64 = 18.0;
/// The sample interval [s]. Each contact rings the rope's axial modes, the rod's on the
/// rope (`sqrt(EA / (l m))` = 126 rad/s) and lightly damped higher ones (Kelvin-Voigt
/// damping at 5 % of critical in the highest, less below), which `N(0)` carries: at 0.5 ms
/// its samples alias them (one contact's balance was off by 2.4e-4, beyond the quadrature
/// estimate below, and more so at a tighter rtol that resolved more of the ring); at
/// 0.1 ms the quadrature converges as `dt^2` (that contact's residual fell 27x).
const DT: f64 = 1e-4;

/// A 5 t package on 10 m of 25 mm wire (EA 8e7 N) in air, hanging from the in-line
/// compensator of src/tests/physics/compensator.rs (3 m stroke, 0.05 m^2 piston, 0.5 m^3 of
/// gas, 500 kg rod; undamped, no friction). Its gas spring (7.6 kN/m) against the package
/// has a natural period of 5.4 s, so a 9 s heave moves the stroke by about
/// `r^2 / (1 - r^2)` = 0.55 of the heave (`r` = 5.4 / 9): 1.49 m at 2.7 m of heave,
/// beyond the free stroke's 1.45 m and into each buffer.
fn case() -> String {
    format!(
        r#"
title = "compensator driven into its end stops"
[cable]
length = 10.0
mass_per_length = 2.6
axial_stiffness = 8.0e7
segment_damping_ratio = 0.05
[end]
condition = "free"
mass = 5000.0
[tension]
model = "gravity"
gravity = {G}
[motion]
law = "fixed"
[initial]
u = "static"
[model]
dimension = 2
elements = 8
[vessel]
x = [ {{ amplitude = {HEAVE}, period = {PERIOD}, phase = 0.0 }} ]
ramp = {RAMP}
[vessel.compensator]
stroke = {STROKE}
gas_volume = {GAS_VOLUME}
precharge = {PRECHARGE}
polytropic = 1.4
piston_area = {PISTON}
mass = {ROD}
[solver]
method = "ida"
rtol = 1e-7
atol = 1e-8
t_end = 30.0
[output]
interval = {DT}
probes = [1.0]
"#
    )
}

/// The vessel's heave rate `D'(t)` after the ramp.
fn heave_rate(t: f64) -> f64 {
    assert!(t >= RAMP);
    let w = std::f64::consts::TAU / PERIOD;
    HEAVE * w * (w * t).cos()
}

/// The buffers' force on the rod along x (docs/sea-and-winch.md): `-sign(s) p0 A (d/B)^2`
/// with `d` the penetration past the free stroke.
fn stop_force(s: f64) -> f64 {
    let start = STROKE / 2.0 - BUFFER;
    let d = (s.abs() - start).max(0.0);
    -s.signum() * PRECHARGE * PISTON * (d / BUFFER).powi(2)
}

/// The gas force `p(s) A`, `p = p0 (V0 / (V0 - A s))^1.4`.
fn gas_force(s: f64) -> f64 {
    PRECHARGE * (GAS_VOLUME / (GAS_VOLUME - PISTON * s)).powf(1.4) * PISTON
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("a list")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

#[test]
fn the_end_stops_are_located_warned_and_take_the_load() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("case.toml"), case()).unwrap();
    let out = dir.path().join("out");
    let o = drumline(
        &["run", "case.toml", "--out", out.to_str().unwrap(), "-q"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value = crate::support::json(&out.join("summary.json"));
    let table = ProbeTable::read(&out.join("probes.csv")).unwrap();
    check(&summary, &table, &out);
}

fn check(summary: &serde_json::Value, table: &ProbeTable, out: &Path) {
    let c = &summary["compensator"];
    let start = STROKE / 2.0 - BUFFER;
    assert!(
        (c["free_stroke"].as_f64().unwrap() - start).abs() < 1e-12,
        "{c}"
    );
    // The run continues through the contacts to its end.
    let t = table.time();
    assert!((t[t.len() - 1] - 30.0).abs() < 1e-9, "{}", out.display());
    // The warning.
    let warnings = summary["warnings"].to_string();
    assert!(warnings.contains("hit its end stops"), "{warnings}");
    let s = table.column("s@compensator").unwrap();
    let ds = table.column("ds@compensator").unwrap();
    let n0 = table.column("N@0").unwrap();
    // The rod enters each buffer (and here passes its geometric end by a few mm: the
    // buffer is a spring, its penetration set by the package's momentum).
    let (max, min) = (
        c["max_stroke"].as_f64().unwrap(),
        c["min_stroke"].as_f64().unwrap(),
    );
    eprintln!(
        "stroke {min} .. {max} m, free +-{start} m, ends +-{} m",
        STROKE / 2.0
    );
    assert!(max > start && min < -start, "{min} .. {max}");
    // Every entry is a located event: one listed time per entry seen in the samples, each
    // between the two samples that straddle the buffer's start.
    for (key, sign) in [("lower_stop_t", 1.0), ("upper_stop_t", -1.0)] {
        let events = numbers(&c[key]);
        let entries: Vec<usize> = (1..t.len())
            .filter(|&k| sign * s[k - 1] <= start && sign * s[k] > start)
            .collect();
        eprintln!("{key}: {events:?}");
        assert_eq!(events.len(), entries.len(), "{key}: {events:?}");
        assert!(!events.is_empty(), "{key}");
        for (&te, &k) in events.iter().zip(&entries) {
            assert!(
                t[k - 1] <= te && te <= t[k],
                "{key}: {te} not in [{}, {}]",
                t[k - 1],
                t[k]
            );
        }
    }
    // The buffer's force. The rod's equation, `m (D'' + s'') = m g + N(0) - p(s) A +
    // F_stop(s)`, integrated over a contact from a sample before its entry to one after
    // its exit: the buffer's impulse `Int F_stop dt` is the rod's change of momentum
    // `m [D' + s']` less the impulse of the other forces. Only contacts after the ramp
    // (where `D'` is the sinusoid's).
    let mut contacts = 0;
    let mut k = 1;
    while k < t.len() {
        if !(s[k].abs() > start && s[k - 1].abs() <= start && t[k - 1] > RAMP) {
            k += 1;
            continue;
        }
        let first = k - 1;
        let mut last = k;
        while last < t.len() - 1 && s[last].abs() > start {
            last += 1;
        }
        if s[last].abs() > start {
            break; // still in contact at the end of the run
        }
        let other: Vec<f64> = (first..=last)
            .map(|j| ROD * G + n0[j] - gas_force(s[j]))
            .collect();
        let stop: Vec<f64> = (first..=last).map(|j| stop_force(s[j])).collect();
        let trapezoid = |f: &[f64]| f.windows(2).map(|w| 0.5 * (w[0] + w[1]) * DT).sum::<f64>();
        let momentum =
            ROD * ((heave_rate(t[last]) + ds[last]) - (heave_rate(t[first]) + ds[first]));
        let buffer = trapezoid(&stop);
        let needed = momentum - trapezoid(&other);
        // Tolerance: the quadrature's error, estimated by the same rule on every other
        // sample (the trapezoid's error falls as dt^2, so the fine rule's is a third of
        // the two's difference: taken whole, three times the estimate, which also catches
        // a ring the samples do not resolve); and the integrator's error in `s'` at rtol
        // 1e-7 (atol 1e-8), `m (1e-7 |s'| + 1e-8)` at each end.
        let whole: Vec<f64> = other.iter().zip(&stop).map(|(a, b)| a + b).collect();
        let coarse: Vec<f64> = whole.iter().step_by(2).copied().collect();
        let quadrature = if whole.len() % 2 == 1 {
            (trapezoid(&whole) - 2.0 * trapezoid(&coarse)).abs()
        } else {
            // An even count: the coarse rule ends a sample early; close it with the last
            // interval's trapezoid.
            let n = whole.len();
            let tail = 0.5 * (whole[n - 2] + whole[n - 1]) * DT;
            (trapezoid(&whole) - 2.0 * trapezoid(&coarse) - tail).abs()
        };
        let integration = ROD * (1e-7 * (ds[first].abs() + ds[last].abs()) + 2e-8);
        let tol = quadrature + integration;
        eprintln!(
            "contact at {:.4} s .. {:.4} s: buffer impulse {buffer:.6} N s, the rod's balance \
             needs {needed:.6} N s (diff {:.2e}, tol {tol:.2e})",
            t[first],
            t[last],
            buffer - needed
        );
        assert!(
            buffer.abs() > 100.0 * tol,
            "a contact too light to test: {buffer}"
        );
        assert!((buffer - needed).abs() <= tol, "{buffer} vs {needed}");
        contacts += 1;
        k = last + 1;
    }
    assert!(contacts >= 2, "{contacts} contacts after the ramp");
}
