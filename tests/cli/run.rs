//! `drumline run`: outputs, failure handling, determinism, exit codes.

use crate::support::*;

#[test]
fn a_tiny_run_writes_csv_summary_state_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "tiny.toml", TINY);
    let o = drumline(&["run", case.to_str().unwrap(), "--quiet"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).is_empty(), "--quiet prints nothing");
    // Default output directory: out/<case file stem>.
    let out = dir.path().join("out/tiny");
    let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,l,energy,u@0.25,v@0.25,w@0.25,u@0.5,v@0.5,w@0.5,u@1.0,v@1.0,w@1.0,\
         N@0,N@0.25,N@0.5,N@1.0,x@end,y@end,z@end,speed@end,slack"
    );
    // t = 0, 1, ..., 10 ms.
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 11);
    assert!(rows[0].starts_with("0,0.5,"));
    assert!(rows[10].starts_with("0.01,0.5,"));
    for r in &rows {
        assert_eq!(r.split(',').count(), 21);
        assert!(r.split(',').all(|f| f.parse::<f64>().unwrap().is_finite()));
    }
    let s = json(&out.join("summary.json"));
    assert_eq!(s["status"], "ok");
    assert_eq!(s["method"], "rk45");
    assert_eq!(s["title"], "tiny string");
    assert_eq!(s["t_end"], 0.01);
    assert_eq!(s["t_reached"], 0.01);
    assert_eq!(s["elements"], 4);
    // 1-D, fixed ends: v at 3 interior nodes and their rates.
    assert_eq!(s["unknowns"], 6);
    for key in [
        "steps",
        "rejected_steps",
        "rhs_evals",
        "residual_evals",
        "jacobian_evals",
        "linear_setups",
        "nonlinear_iterations",
        "nonlinear_convergence_failures",
        "error_test_failures",
        "last_order",
        "last_step",
        "stiffness_detected",
        "wall_seconds",
        "drumline_version",
    ] {
        assert!(s.get(key).is_some(), "summary.json lacks {key}");
    }
    assert!(s["steps"].as_u64().unwrap() > 0);
    assert!(s["rhs_evals"].as_u64().unwrap() > s["steps"].as_u64().unwrap());
    let state = json(&out.join("state.json"));
    assert_eq!(state["t"], 0.01);
    assert_eq!(state["y"].as_array().unwrap().len(), 6);
    let svg = std::fs::read_to_string(out.join("probes.svg")).unwrap();
    assert!(svg.starts_with("<?xml") && svg.trim_end().ends_with("</svg>"));
    // v for three probes, the tension at the drum and the three probes, and the energy
    // (u, w identically zero in 1-D).
    assert_eq!(svg.matches("<polyline").count(), 8);
    // The disk held for the final summary and state (`summary.json.tmp`, `state.json.tmp`)
    // is given back by a run that ends: nothing temporary is left behind.
    assert_eq!(temporaries(&out), Vec::<String>::new());
}

#[test]
fn the_same_case_twice_gives_identical_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "tiny.toml", TINY);
    let c = case.to_str().unwrap();
    for out in ["a", "b"] {
        let o = drumline(
            &["run", c, "--out", out, "-q", "--set", "model.elements=8"],
            dir.path(),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let read = |d: &str, f: &str| std::fs::read(dir.path().join(d).join(f)).unwrap();
    assert_eq!(read("a", "probes.csv"), read("b", "probes.csv"));
    assert_eq!(read("a", "state.json"), read("b", "state.json"));
    assert_eq!(read("a", "probes.svg"), read("b", "probes.svg"));
}

#[test]
fn a_forced_failure_exits_1_and_keeps_the_samples() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "tiny.toml", TINY);
    let o = drumline(
        &[
            "run",
            case.to_str().unwrap(),
            "--out",
            "fail",
            "--set",
            "solver.max_steps=5",
            // A long run so that 5 steps cannot reach the end.
            "--set",
            "solver.t_end=1.0",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.starts_with("error: ") || err.contains("\nerror: "),
        "{err}"
    );
    assert!(err.contains("steps"), "{err}");
    let out = dir.path().join("fail");
    let s = json(&out.join("summary.json"));
    assert_eq!(s["status"], "failed");
    assert!(s["reason"].as_str().unwrap().contains("steps"), "{s}");
    let t_reached = s["t_reached"].as_f64().unwrap();
    assert!(t_reached < 1.0);
    // Every sample handed over before the failure is in the file: the rows are the
    // sample times 0, 1 ms, ... up to t_reached.
    let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert!(!rows.is_empty(), "at least the initial sample");
    assert_eq!(rows.len() as u64, s["samples"].as_u64().unwrap());
    let last_t: f64 = rows
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(last_t, t_reached);
    assert_eq!(rows.len(), (t_reached / 1e-3).round() as usize + 1);
    // The last good state, for a restart.
    assert_eq!(
        json(&out.join("state.json"))["t"].as_f64().unwrap(),
        t_reached
    );
    assert!(out.join("probes.svg").exists());
}

#[test]
fn progress_is_shown_on_request_and_never_when_quiet() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "tiny.toml", TINY);
    let c = case.to_str().unwrap();
    // stderr is a pipe here: progress only with --progress, and then at least the final line.
    let o = drumline(&["run", c, "--progress"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("100.0%") && err.contains("ETA"), "{err}");
    let o = drumline(&["run", c], dir.path());
    assert!(
        !stderr(&o).contains("ETA"),
        "no progress into a pipe unless asked"
    );
    let o = drumline(&["run", c, "--progress", "--quiet"], dir.path());
    assert_eq!(o.status.code(), Some(0));
    assert!(stderr(&o).is_empty(), "quiet wins: {}", stderr(&o));
}
