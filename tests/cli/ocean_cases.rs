//! The ocean cases (issue 9 items 6-7): every `cases/ocean/*.toml` passes `drumline check`,
//! and a shortened `deploy-1000m` runs to the end with the drum carrying, at t = 0, the
//! submerged weight of the cable and the body.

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
fn shortened_deploy_1000m_runs_and_starts_at_the_submerged_weight() {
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
    // and a 500 kg body without displaced volume, in sea water.
    let (g, rho_f, rho, d, l0, m, volume) = (9.81, 1025.0, 1.1, 0.0173, 10.0, 500.0, 0.0);
    let weight = (rho - rho_f * PI * d * d / 4.0) * g * l0 + (m - rho_f * volume) * g;
    let n0 = t.column("N@0").unwrap()[0];
    assert!(
        ((n0 - weight) / weight).abs() <= 1e-9,
        "N@0 = {n0} N, submerged weight {weight} N"
    );
    // Paid out at 1 m/s: the length is 60 m at the end.
    let l = *t.column("l").unwrap().last().unwrap();
    assert!((l - 60.0).abs() <= 1e-9 * 60.0, "{l}");
}
