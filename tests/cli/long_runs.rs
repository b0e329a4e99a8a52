//! Long runs (issue 9 item 5): checkpoints and `drumline resume`, Ctrl-C.

use crate::support::{drumline, stderr, temporaries};
use drumline::output::ProbeTable;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The paper's flexible pendulum (Fig. 7, 8 elements): 100 N on 0.5 m of cable, 2-D,
/// non-linear, swinging from `v = b x/l`. `max_step` caps the step below what the
/// controller picks on its own (about 1e-4 s), so that the step sequence does not
/// depend on `t_end` (RK45 caps the step at `t_end - t0` otherwise) and a run may be
/// resumed with a later end.
const PENDULUM: &str = r#"
title = "pendulum"
[cable]
length = 0.5
mass_per_length = 1.0
axial_stiffness = 1.0e4
[end]
condition = "free"
weight = 100.0
[tension]
model = "gravity"
gravity = 9.81
[motion]
law = "fixed"
[model]
dimension = 2
strain = "nonlinear"
elements = 8
[initial]
v = { shape = "linear", amplitude = 0.005 }
[solver]
method = "rk45"
rtol = 1e-8
atol = 1e-10
max_step = 2e-4
t_end = 1.0
[output]
interval = 1e-3
shape_interval = 0.1
probes = [0.5, 1.0]
"#;

/// `drumline run case.toml --out NAME -q ARGS...` in `dir`.
fn run(dir: &Path, name: &str, args: &[&str]) -> PathBuf {
    let mut all = vec!["run", "case.toml", "--out", name, "-q"];
    all.extend_from_slice(args);
    let o = drumline(&all, dir);
    assert!(o.status.success(), "{}", stderr(&o));
    dir.join(name)
}

fn setup() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("case.toml"), PENDULUM).unwrap();
    dir
}

fn checkpoint_time(out: &Path) -> f64 {
    let cp: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("checkpoint.json")).unwrap())
            .unwrap();
    cp["t"].as_f64().unwrap()
}

fn summary(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// The number of steps `summary.json` of `out` records.
fn steps(out: &Path) -> u64 {
    summary(out)["steps"].as_u64().unwrap()
}

/// `--set solver.max_steps=N` for a run stopped by its step limit near 45 % of the
/// uninterrupted run `full` (past the checkpoint at 0.3 s, before the end): a run that
/// stops half-way, deterministically, and keeps its last checkpoint.
fn stop_half_way(full: &Path) -> String {
    format!("solver.max_steps={}", steps(full) * 45 / 100)
}

/// A run stopped half-way (by its step limit, past its checkpoint at 0.3 s, with rows
/// written past it), then resumed with the step limit of the case: every output is the
/// uninterrupted run's, byte for byte, and so are the step counts.
#[test]
fn a_resumed_rk45_run_is_the_uninterrupted_run() {
    let dir = setup();
    let d = dir.path();
    // Part and whole end at the same time: the step cap is not needed, and a step limit
    // below what the cap would need is refused before the run.
    let uncapped = ["--set", "solver.max_step=0"];
    let full = run(d, "full", &uncapped);
    let limit = stop_half_way(&full);
    let mut args = vec!["run", "case.toml", "--out", "part", "-q"];
    args.extend(uncapped);
    args.extend(["--set", &limit, "--checkpoint-every", "0.3"]);
    let o = drumline(&args, d);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let part = d.join("part");
    let tc = checkpoint_time(&part);
    assert!((0.3..0.31).contains(&tc), "{tc}");
    assert!(summary(&part)["t_reached"].as_f64().unwrap() > tc + 0.05);
    let mut args = vec!["resume", "part/checkpoint.json", "case.toml", "-q"];
    args.extend(uncapped);
    let o = drumline(&args, d);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["probes.csv", "shape.csv", "state.json"] {
        let (a, b) = (
            std::fs::read(full.join(f)).unwrap(),
            std::fs::read(part.join(f)).unwrap(),
        );
        assert!(a == b, "{f} differs after resuming");
    }
    let (a, b) = (summary(&full), summary(&part));
    for key in [
        "steps",
        "rejected_steps",
        "rhs_evals",
        "samples",
        "t_reached",
    ] {
        assert_eq!(a[key], b[key], "{key}");
    }
    assert_eq!(b["status"], "ok");
}

/// CVODE restarts from the checkpoint's state (its order and step history are not
/// kept): the resumed run must agree with the uninterrupted one as closely as that run
/// agrees with itself at a tolerance ten times tighter, twice over (both carry an
/// error of that size).
#[test]
fn a_resumed_cvode_run_agrees_within_the_solver_tolerance() {
    let dir = setup();
    let d = dir.path();
    let cvode = ["--method", "cvode"];
    let full = run(d, "full", &cvode);
    let tight = run(
        d,
        "tight",
        &[
            "--method",
            "cvode",
            "--set",
            "solver.rtol=1e-9",
            "--set",
            "solver.atol=1e-11",
        ],
    );
    let limit = stop_half_way(&full);
    let mut args = vec![
        "run",
        "case.toml",
        "--out",
        "part",
        "-q",
        "--method",
        "cvode",
    ];
    args.extend(["--set", &limit, "--checkpoint-every", "0.3"]);
    let o = drumline(&args, d);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let part = d.join("part");
    assert_eq!(checkpoint_time(&part), 0.3);
    let o = drumline(
        &[
            "resume",
            "part/checkpoint.json",
            "case.toml",
            "-q",
            "--set",
            "solver.method=cvode",
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let resumed = ProbeTable::read(&part.join("probes.csv")).unwrap();
    let (a, b) = (
        ProbeTable::read(&full.join("probes.csv")).unwrap(),
        ProbeTable::read(&tight.join("probes.csv")).unwrap(),
    );
    assert_eq!(resumed.rows(), a.rows());
    assert_eq!(resumed.time(), a.time());
    for name in ["u@0.5", "v@0.5", "u@1.0", "v@1.0", "N@0", "x@end"] {
        let (r, u, t) = (
            resumed.column(name).unwrap(),
            a.column(name).unwrap(),
            b.column(name).unwrap(),
        );
        let diff = |x: &[f64], y: &[f64]| {
            x.iter()
                .zip(y)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max)
        };
        let self_error = diff(u, t);
        let restart = diff(r, u);
        assert!(
            restart <= 2.0 * self_error,
            "{name}: resumed differs by {restart:e}, the run's own error {self_error:e}"
        );
    }
}

#[test]
fn a_checkpoint_of_another_case_or_version_is_refused() {
    let dir = setup();
    let d = dir.path();
    run(d, "out", &["--checkpoint-every", "0.5"]);
    let o = drumline(
        &[
            "resume",
            "out/checkpoint.json",
            "case.toml",
            "--set",
            "cable.length=0.6",
        ],
        d,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("another case") && e.contains("`cable.length` is 0.5 there, 0.6"),
        "{e}"
    );
    let o = drumline(
        &[
            "resume",
            "out/checkpoint.json",
            "case.toml",
            "--set",
            "solver.t_end=0.2",
        ],
        d,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("`solver.t_end`"), "{}", stderr(&o));
    // Outputs that lost rows the checkpoint counts on.
    let csv = d.join("out/probes.csv");
    let rows = std::fs::read_to_string(&csv).unwrap();
    std::fs::write(&csv, &rows[..200]).unwrap();
    // (The run is finished: continued past its end, the outputs are checked.)
    let later = ["--set", "solver.t_end=1.5"];
    let mut args = vec!["resume", "out/checkpoint.json", "case.toml"];
    args.extend(later);
    let o = drumline(&args, d);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("probes.csv: holds 200 bytes"),
        "{}",
        stderr(&o)
    );
    std::fs::write(&csv, rows).unwrap();
    let path = d.join("out/checkpoint.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let version = format!("\"drumline_version\":\"{}\"", env!("CARGO_PKG_VERSION"));
    assert!(text.contains(&version));
    std::fs::write(
        &path,
        text.replace(&version, "\"drumline_version\":\"0.0.0\""),
    )
    .unwrap();
    let o = drumline(&["resume", "out/checkpoint.json"], d);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("`drumline_version`") && stderr(&o).contains("0.0.0"),
        "{}",
        stderr(&o)
    );
    std::fs::write(&path, "{}").unwrap();
    let o = drumline(&["resume", "out/checkpoint.json"], d);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("`format`"), "{}", stderr(&o));
}

/// Ctrl-C: the run stops after the step in progress, exits 130, says "interrupted",
/// keeps whole rows and leaves a checkpoint that `resume` continues from.
#[test]
fn sigint_stops_cleanly_and_the_run_can_be_resumed() {
    let dir = setup();
    let d = dir.path();
    // Long enough never to finish before the signal.
    let child = Command::new(env!("CARGO_BIN_EXE_drumline"))
        .args([
            "run",
            "case.toml",
            "--out",
            "out",
            "-q",
            "--set",
            "solver.t_end=100",
        ])
        .current_dir(d)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the run is integrating (its first rows are on disk).
    let csv = d.join("out/probes.csv");
    let deadline = Instant::now() + Duration::from_secs(120);
    while std::fs::read_to_string(&csv).map_or(0, |t| t.lines().count()) < 3 {
        assert!(Instant::now() < deadline, "the run never wrote rows");
        std::thread::sleep(Duration::from_millis(20));
    }
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    let out = d.join("out");
    let s = summary(&out);
    assert_eq!(s["status"], "interrupted");
    assert!(s["reason"].as_str().unwrap().contains("drumline resume"));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.ends_with('\n'));
    let table = ProbeTable::read(&csv).unwrap();
    assert_eq!(s["samples"], table.rows() as u64);
    let tc = checkpoint_time(&out);
    let t_last = *table.time().last().unwrap();
    // The checkpoint is the step after the last sample written.
    assert!(tc >= t_last && tc < t_last + 1e-3, "{tc} vs {t_last}");
    // Continue to 5 ms past the checkpoint.
    let end = format!("solver.t_end={:?}", tc + 5e-3);
    let o = drumline(
        &[
            "resume",
            "out/checkpoint.json",
            "case.toml",
            "-q",
            "--set",
            &end,
        ],
        d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let table = ProbeTable::read(&csv).unwrap();
    let t = table.time();
    assert!(
        t.windows(2).all(|w| w[1] > w[0]),
        "rows once each, in order"
    );
    assert_eq!(*t.last().unwrap(), tc + 5e-3);
    assert_eq!(summary(&out)["status"], "ok");
}

/// `resume --set solver.t_end=...` moves the end on again and again: the defaults that
/// follow from `t_end` (here `output.shape_interval`) keep the first run's values, and the
/// case given compares equal to the checkpoint's at each extension.
#[test]
fn the_end_of_a_run_can_be_moved_on_twice() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let case = PENDULUM
        .replace("shape_interval = 0.1\n", "")
        .replace("t_end = 1.0", "t_end = 0.02");
    std::fs::write(d.join("case.toml"), case).unwrap();
    run(d, "out", &["--checkpoint-every", "0.01"]);
    for end in [0.03, 0.04] {
        let set = format!("solver.t_end={end}");
        let args = [
            "resume",
            "out/checkpoint.json",
            "case.toml",
            "-q",
            "--set",
            &set,
        ];
        let o = drumline(&args, d);
        assert!(o.status.success(), "to {end} s: {}", stderr(&o));
        let t = summary(&d.join("out"))["t_reached"].as_f64().unwrap();
        assert!((t - end).abs() < 1e-12, "to {end} s: reached {t}");
    }
}

/// `kill -9` cannot be caught, but the files on disk agree: `summary.json`, rewritten
/// every 2 s while the run goes on, says "running" and a `t_reached` that `probes.csv`
/// holds (not the start).
#[test]
fn after_kill_9_the_summary_agrees_with_the_outputs() {
    let dir = setup();
    let d = dir.path();
    let mut child = Command::new(env!("CARGO_BIN_EXE_drumline"))
        .args([
            "run",
            "case.toml",
            "--out",
            "out",
            "-q",
            "--set",
            "solver.t_end=1000",
        ])
        .current_dir(d)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let out = d.join("out");
    let deadline = Instant::now() + Duration::from_secs(120);
    let reached = || {
        std::fs::read_to_string(out.join("summary.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|s| s["t_reached"].as_f64())
            .unwrap_or(0.0)
    };
    while reached() == 0.0 {
        assert!(Instant::now() < deadline, "summary.json never updated");
        std::thread::sleep(Duration::from_millis(50));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let s = summary(&out);
    assert_eq!(s["status"], "running");
    let t_reached = s["t_reached"].as_f64().unwrap();
    let table = ProbeTable::read(&out.join("probes.csv")).unwrap();
    let rows = s["samples"].as_u64().unwrap() as usize;
    assert!(
        t_reached > 0.0 && rows <= table.rows(),
        "{t_reached} s, {rows} samples"
    );
    assert_eq!(table.time()[rows - 1], t_reached);
    // The only temporary files are the disk held for the final state and summary
    // (docs/long-runs-and-checkpoints.md), which the next run in the directory writes over.
    assert_eq!(
        temporaries(&out),
        ["state.json.tmp", "summary.json.tmp"],
        "after kill -9"
    );
    run(d, "out", &["--set", "solver.t_end=0.05"]);
    assert_eq!(summary(&out)["status"], "ok");
    assert_eq!(
        temporaries(&out),
        Vec::<String>::new(),
        "after the next run"
    );
}
