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

#[test]
fn compare_reports_each_method_against_a_cached_reference() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "tiny.toml", TINY);
    let args = |reference: &str| {
        vec![
            "compare".to_string(),
            case.to_str().unwrap().to_string(),
            "--methods".into(),
            "rk45,cvode".into(),
            "--reference".into(),
            reference.into(),
            "--out".into(),
            "cmp".into(),
        ]
    };
    let run = |a: Vec<String>| {
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        drumline(&a, dir.path())
    };
    // Refused before any run: an unknown method, a tolerance that is not one.
    for bad in ["foo:1e-9", "rk45:2", "rk45:x"] {
        let o = run(args(bad));
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", stderr(&o));
        assert!(stderr(&o).contains("--reference"), "{}", stderr(&o));
        assert!(!dir.path().join("cmp").exists());
    }
    let o = run(args("rk45:1e-11"));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = dir.path().join("cmp");
    assert!(out.join("reference-rk45-1e-11/probes.csv").exists());
    let c = json(&out.join("comparison.json"));
    let r = &c["reference"];
    assert_eq!(r["method"], "rk45");
    assert_eq!(r["cached"], false);
    // The default channels: the displacements that move (v only, 1-D) and N@0.
    let channels: Vec<&str> = r["channels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    assert_eq!(channels, ["v@0.25", "v@0.5", "N@0"]);
    // Both at rtol 1e-8 against rtol 1e-11: a global error of a modest multiple of rtol
    // relative to the range; 1e-5 leaves a factor 1000 for error growth (as above) and
    // still fails on any real disagreement. The linear string's tension is constant:
    // no range, no relative error.
    for e in r["errors"].as_array().unwrap() {
        for ch in e["channels"].as_array().unwrap() {
            match ch["relative"].as_f64() {
                Some(rel) => assert!(rel < 1e-5, "{ch}"),
                None => assert!(ch["channel"] == "N@0" && ch["range"] == 0.0, "{ch}"),
            }
        }
    }
    assert!(stdout(&o).contains("error against the reference (rk45 at rtol 1e-11)"));
    // The same reference again: read from the output directory, the same numbers.
    let o = run(args("rk45:1e-11"));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let again = json(&out.join("comparison.json"));
    assert_eq!(again["reference"]["cached"], true);
    assert_eq!(again["reference"]["errors"], r["errors"]);
    // A changed case is not the cached reference's.
    let mut a = args("rk45:1e-11");
    a.extend(["--set".into(), "initial.v.amplitude=0.004".into()]);
    let o = run(a);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        json(&out.join("comparison.json"))["reference"]["cached"],
        false
    );
}
