//! `drumline compare` and `drumline plot`.

use crate::support::*;

#[test]
fn compare_writes_each_method_a_json_and_a_table() {
    let methods = ["cvode", "ida", "rk45"];
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "tiny.toml", TINY);
    let list = methods.join(",");
    // A bad method list is refused before any run.
    let o = drumline(
        &[
            "compare",
            case.to_str().unwrap(),
            "--methods",
            "cvode,cvode",
            "--out",
            "x",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(!dir.path().join("x").exists());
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
    // Every pair at rtol = 1e-8: the global error of each is a modest multiple of rtol
    // times the 5 mm amplitude; 1e-5 of the amplitude leaves a factor 1000 for the error
    // growth over the run and still fails on any real disagreement.
    let pairs = v["pairs"].as_array().unwrap();
    assert_eq!(pairs.len(), 3);
    for p in pairs {
        let rel = p["relative"].as_f64().unwrap();
        assert!(rel < 1e-5, "{p}");
    }
    // 0.01 s is a tenth of the string's 0.1 s period: v does not oscillate in the
    // record, so no method's result gets a frequency (a DFT of a tenth of a cycle would
    // report the record's length, not the string).
    let f = v["frequency_hz"].as_array().unwrap();
    assert_eq!(f.len(), 3);
    assert!(f.iter().all(|x| x.is_null()), "{f:?}");
    assert_eq!(c["methods"][0]["method"], "cvode");
    assert!(c["methods"][1]["residual_evals"].as_u64().unwrap() > 0);
    assert!(c["methods"][2]["rhs_evals"].as_u64().unwrap() > 0);
    let table = stdout(&o);
    assert!(table.contains("v@0.5 [m]"), "{table}");
    // 1-D: u and w are zero in every result and left out; the tensions are in N.
    assert!(
        !table.contains("u@0.5") && !table.contains("w@0.5"),
        "{table}"
    );
    assert!(table.contains("N@0 [N]"), "{table}");
    let svg = std::fs::read_to_string(out.join("comparison.svg")).unwrap();
    // Three methods overlaid, two differences; the second and third method dashed in
    // both panels, so that results that agree stay distinguishable.
    assert_eq!(svg.matches("<polyline").count(), 5);
    assert_eq!(svg.matches("<polyline clip-path=").count(), 5);
    assert_eq!(
        svg.matches("stroke-dasharray").count(),
        2 * (2 + 2),
        "{svg}"
    );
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
