//! `drumline compare CASE --methods ... --rtols ...`: work-precision diagrams.

use crate::support::*;
use std::path::Path;

fn fig06() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases/paper/fig06_payout_nonlinear_gravity.toml")
        .display()
        .to_string()
}

fn csv_rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (head, rows)
}

#[test]
fn work_precision_of_the_paper_pay_out() {
    let dir = tempfile::tempdir().unwrap();
    let case = fig06();
    // Fig. 6 over its first 0.05 s (an eighth of the run: ten axial periods of the
    // 0.5 m string) keeps the tight reference cheap.
    let base = [
        "compare",
        case.as_str(),
        "--set",
        "solver.t_end=0.05",
        "--methods",
        "rk45,ida",
        "--out",
        "wp",
    ];
    let mut a = base.to_vec();
    a.extend(["--rtols", "1e-4,1e-6,1e-8"]);
    let o = drumline(&a, dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = dir.path().join("wp");
    let (head, rows) = csv_rows(&out.join("work_precision.csv"));
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    // One row per method x rtol, method-major.
    assert_eq!(rows.len(), 6);
    let keys: Vec<(&str, f64)> = rows
        .iter()
        .map(|r| (r[col("method")].as_str(), r[col("rtol")].parse().unwrap()))
        .collect();
    assert_eq!(
        keys,
        [
            ("rk45", 1e-4),
            ("rk45", 1e-6),
            ("rk45", 1e-8),
            ("ida", 1e-4),
            ("ida", 1e-6),
            ("ida", 1e-8)
        ]
    );
    let error = |r: &Vec<String>| r[col("error")].parse::<f64>().unwrap();
    let evals = |r: &Vec<String>| r[col("evaluations")].parse::<u64>().unwrap();
    // Theory: RK45's step control keeps the local error per unit step near rtol, so the
    // global error of a tolerance-proportional method falls about in proportion to
    // rtol; every 100x tighter tolerance must cut it at least 10x (rtol^(1/2): half the
    // proportional slope, room for the transient of the first steps and the sampling).
    for w in rows[..3].windows(2) {
        assert!(
            error(&w[1]) * 10.0 <= error(&w[0]),
            "{:?} -> {:?}",
            w[0],
            w[1]
        );
    }
    // Tighter costs more, for each method.
    for m in [&rows[..3], &rows[3..]] {
        assert!(evals(&m[0]) < evals(&m[1]) && evals(&m[1]) < evals(&m[2]));
    }
    // The reference (default: rk45 at 1e-2 of the tightest rtol) and its check at 1e-11.
    let j = json(&out.join("work_precision.json"));
    let r = &j["reference"];
    assert_eq!(r["method"], "rk45");
    assert_eq!(r["rtol"].as_f64().unwrap(), 1e-10);
    assert_eq!(r["check_rtol"].as_f64().unwrap(), 1e-11);
    assert!(out.join("reference-rk45-1e-10/probes.csv").exists());
    assert!(out.join("reference-rk45-1e-11/probes.csv").exists());
    // The reference must be well below what it measures: its own error (against the
    // check) under the tightest point's.
    let own = r["error"].as_f64().unwrap();
    assert!(own.is_finite() && own < error(&rows[2]), "{own}");
    let table = stdout(&o);
    assert!(
        table.contains("reference rk45 at rtol 1e-10: differs from rtol 1e-11"),
        "{table}"
    );
    // The diagrams: one line per method, and PNGs.
    for name in ["work_precision.svg", "work_precision_evaluations.svg"] {
        let svg = std::fs::read_to_string(out.join(name)).unwrap();
        assert_eq!(svg.matches("<polyline").count(), 2, "{name}");
    }
    for name in ["work_precision.png", "work_precision_evaluations.png"] {
        let png = std::fs::read(out.join(name)).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    }
    // A second measurement with the same reference reads it from the directory.
    let mut a = base.to_vec();
    a.extend(["--rtols", "1e-5", "--reference", "rk45:1e-10"]);
    let o = drumline(&a, dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("[cached]"), "{}", stdout(&o));
    assert_eq!(csv_rows(&out.join("work_precision.csv")).1.len(), 2);
}

#[test]
fn bad_work_precision_options_are_refused_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "tiny.toml", TINY);
    let case = case.to_str().unwrap();
    let cases: [(&[&str], &str); 6] = [
        (&["--rtols", ""], "--rtols"),
        (&["--rtols"], "--rtols"),
        (&["--rtols", "1e-4,-1e-6"], "--rtols"),
        (&["--rtols", "1e-4,0"], "--rtols"),
        (
            &["--rtols", "1e-4,1e-8", "--reference", "rk45:1e-7"],
            "--reference",
        ),
        (&["--rtols", "1e-4", "--reps", "0"], "--reps"),
    ];
    for (extra, option) in cases {
        let mut a = vec!["compare", case, "--methods", "rk45,ida", "--out", "x"];
        a.extend_from_slice(extra);
        let o = drumline(&a, dir.path());
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(option), "{extra:?}: {}", stderr(&o));
        assert!(!dir.path().join("x").exists(), "{extra:?}");
    }
}
