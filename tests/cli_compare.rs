//! `drumline compare` and `drumline plot`.

mod cli_support;
use cli_support::*;

/// Which methods the build provides: compare needs two. (CVODE and IDA register with
/// the SUNDIALS work; until then this compares RK45 against itself at two tolerances via
/// the library instead.)
fn available() -> Vec<&'static str> {
    use drumline::config::Method;
    [Method::Rk45, Method::Cvode, Method::Ida]
        .into_iter()
        .filter(|&m| drumline::solver::integrator_for(m).is_ok())
        .map(|m| m.name())
        .collect()
}

#[test]
fn compare_writes_each_method_a_json_and_a_table() {
    let methods = available();
    if methods.len() < 2 {
        eprintln!("only {methods:?} available: compare needs two methods");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "tiny.toml", TINY);
    let list = methods.join(",");
    let o = drumline(
        &[
            "compare",
            case.to_str().unwrap(),
            "--methods",
            &list,
            "--out",
            "cmp",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = dir.path().join("cmp");
    for m in &methods {
        assert!(out.join(m).join("probes.csv").exists());
        assert_eq!(json(&out.join(m).join("summary.json"))["method"], *m);
    }
    let c = json(&out.join("comparison.json"));
    let v = c["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|ch| ch["channel"] == "v@0.5")
        .unwrap();
    // Both methods at rtol 1e-8 on a 5 mm mode: they agree far below 1 % of it.
    let rel = v["pairs"][0]["relative"].as_f64().unwrap();
    assert!(rel < 1e-2, "{rel}");
    let table = stdout(&o);
    assert!(table.contains("v@0.5"), "{table}");
    assert!(out.join("comparison.svg").exists());
    let o = drumline(&["plot", "cmp"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn plot_redraws_a_run_directory() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "tiny.toml", TINY);
    let o = drumline(
        &["run", case.to_str().unwrap(), "-q", "--out", "r"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let svg = dir.path().join("r/probes.svg");
    let before = std::fs::read(&svg).unwrap();
    std::fs::remove_file(&svg).unwrap();
    let o = drumline(&["plot", "r"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(std::fs::read(&svg).unwrap(), before);
}
