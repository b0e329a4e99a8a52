//! The ocean cases (issue 9 items 6-7): every `cases/ocean/*.toml` passes `check`, and a short
//! `deploy-1000m` starts with the drum carrying the submerged weight less the steady drag.

use crate::support::{drumline, stderr};
use drumline::output::ProbeTable;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn ocean_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ocean")
}

#[test]
fn every_ocean_case_passes_check() {
    let mut cases: Vec<PathBuf> = std::fs::read_dir(ocean_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    cases.sort();
    // deploy-1000m, deploy-1000m-body, recover-1000m, profile-current (+ heave-600s).
    assert!(cases.len() >= 4, "{cases:?}");
    let dir = tempfile::tempdir().unwrap();
    for case in &cases {
        let o = drumline(&["check", case.to_str().unwrap()], dir.path());
        assert!(o.status.success(), "{}: {}", case.display(), stderr(&o));
    }
}

/// The first 50 s of the 1000 m deployment (10 m to 60 m), as CI can afford.
#[test]
fn shortened_deploy_1000m_runs_and_starts_at_its_steady_tension() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let case = ocean_dir().join("deploy-1000m.toml");
    let o = drumline(
        &[
            "run",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "-q",
            "--set",
            "solver.t_end=50",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let t = ProbeTable::read(&out.join("probes.csv")).unwrap();
    let time = t.column("t").unwrap();
    assert_eq!((time[0], *time.last().unwrap()), (0.0, 50.0));
    // The case's data (cases/ocean/deploy-1000m.toml): 10 m of 17.3 mm rope at 1.1 kg/m
    // and a 500 kg body without displaced volume, in sea water, 100 elements.
    let (g, rho_f, rho, d, l0, m, volume) = (9.81, 1025.0, 1.1, 0.0173, 10.0, 500.0, 0.0);
    let weight = (rho - rho_f * PI * d * d / 4.0) * g * l0 + (m - rho_f * volume) * g;
    // `initial.u = "static"`: the start is the steady state of the cable moving down at
    // l' = 1 m/s, so the drum carries the submerged weight less the tangential drag
    // `C_T rho_f (d/2) v^2` per length (C_T = 0.008) of the 10 m paid out. A linear
    // element's tension is constant, so the drum's value is off the continuum's by at most
    // the drag on one element, `f_T h`.
    let f_t = 0.008 * rho_f * d / 2.0;
    let expected = weight - f_t * l0;
    let n0 = t.column("N@0").unwrap()[0];
    assert!(
        (n0 - expected).abs() <= f_t * l0 / 100.0,
        "N@0 = {n0} N, submerged weight {weight} N less the drag {} N",
        f_t * l0
    );
    // Paid out at 1 m/s: the length is 60 m at the end.
    let l = *t.column("l").unwrap().last().unwrap();
    assert!((l - 60.0).abs() <= 1e-9 * 60.0, "{l}");
}

/// `heave-record.toml`: the sheave moves as its CSV record says (read relative to the case
/// file, whatever the working directory). The winch load follows the quasi-static
/// `N@0 = N_static - (m + rho L) D_x''`: the deviation is bounded by the first axial mode's
/// dynamic amplification (period 0.58 s against the record's shortest component, 3.6 s at
/// 2.5 times the 1/9 Hz peak frequency: `r^2 <= 0.026`)
/// and the tangential drag of the cable dragged along at the heave speed,
/// `C_T rho_f (d/2) max|D'|^2 L` (the model's tangential drag, README "Fluid forces").
/// Moved into another directory without its record, the case is refused naming
/// `vessel.file`.
#[test]
fn recorded_heave_drives_the_winch_load() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let case_path = ocean_dir().join("heave-record.toml");
    let o = drumline(
        &[
            "run",
            case_path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "-q",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let table = ProbeTable::read(&out.join("probes.csv")).unwrap();
    let case = drumline::case::load(&case_path, &[]).unwrap();
    let motion = drumline::model::vessel::VesselMotion::new(&case.vessel);
    let (m, rho, l, d, rho_f, ct) = (500.0, 1.1, 500.0, 0.0173, 1025.0, 0.008);
    let (t, n0) = (table.column("t").unwrap(), table.column("N@0").unwrap());
    let (mut worst, mut swing, mut accel, mut speed) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for (&t, &n) in t.iter().zip(n0) {
        let s = motion.at(t);
        let quasi_static = n0[0] - (m + rho * l) * s.ddd.x;
        worst = worst.max((n - quasi_static).abs());
        swing = swing.max((n - n0[0]).abs());
        accel = accel.max(s.ddd.x.abs());
        speed = speed.max(s.dd.x.abs());
    }
    let inertial = (m + rho * l) * accel;
    let bound = 0.026 * inertial + ct * rho_f * d / 2.0 * speed * speed * l;
    println!(
        "recorded heave: max |D''| {accel:.3} m/s^2, N@0 swing {swing:.0} N, off the \
         quasi-static by {worst:.0} N (bound {bound:.0} N)"
    );
    assert!(swing > 0.5 * inertial, "{swing} vs {inertial}");
    assert!(worst < bound, "{worst} vs {bound}");

    // `check` says what the record holds: 300 s at 4 Hz.
    let o = drumline(&["check", case_path.to_str().unwrap()], dir.path());
    assert!(
        stderr(&o).contains("vessel.file = heave-record.csv: 1201 samples, t = 0 ... 300 s"),
        "{}",
        stderr(&o)
    );

    let moved = dir.path().join("heave-record.toml");
    std::fs::copy(&case_path, &moved).unwrap();
    let o = drumline(&["check", moved.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("`vessel.file`: cannot read"),
        "{}",
        stderr(&o)
    );
}
