//! The outputs for the job (issue 9 item 4): tension columns, the end body, `shape.csv`,
//! the column list of `summary.json`, the profile plot, and a full disk.

use crate::support::drumline;
use drumline::output::{Channel, ProbeTable};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A 1000 m cable hanging in air with a 500 kg body at rest (d = 17.3 mm, 1.1 kg/m,
/// EA = 4e7 N: the ocean deployment's cable), 3-D, 20 elements.
const HANGING: &str = r#"
title = "1000 m in air, at rest"
[cable]
length = 1000.0
mass_per_length = 1.1
axial_stiffness = 4.0e7
[end]
condition = "free"
mass = 500.0
[tension]
model = "gravity"
gravity = 9.81
[motion]
law = "fixed"
[model]
dimension = 3
strain = "nonlinear"
elements = 20
[initial]
u = "static"
[solver]
method = "rk45"
rtol = 1e-8
atol = 1e-10
t_end = 1.0
[output]
interval = 0.1
shape_interval = 0.25
probes = [0.5, 1.0]
"#;

fn run(case: &str, dir: &Path, extra: &[&str]) -> (Output, PathBuf) {
    std::fs::write(dir.join("case.toml"), case).unwrap();
    let out = dir.join("out");
    let mut args = vec!["run", "case.toml", "--out", out.to_str().unwrap(), "-q"];
    args.extend_from_slice(extra);
    (drumline(&args, dir), out)
}

#[test]
fn at_rest_the_drum_carries_the_weight_of_cable_and_body() {
    let dir = tempfile::tempdir().unwrap();
    let (o, out) = run(HANGING, dir.path(), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = ProbeTable::read(&out.join("probes.csv")).unwrap();
    let (g, m, rho, l) = (9.81, 500.0, 1.1, 1000.0);
    let weight = g * (m + rho * l);
    // P is an equilibrium and nothing disturbs it: the state stays at rest, and the
    // tension is H + k eps with eps at the round-off of the static axial solve.
    for (k, n0) in t.column("N@0").unwrap().iter().enumerate() {
        assert!(
            ((n0 - weight) / weight).abs() <= 1e-9,
            "row {k}: N@0 = {n0}, weight {weight}"
        );
    }
    // At the body: its weight; at mid-length: the body and half the cable.
    let n_end = t.column("N@1.0").unwrap()[0];
    assert!(((n_end - g * m) / (g * m)).abs() <= 1e-9, "{n_end}");
    let n_mid = t.column("N@0.5").unwrap()[0];
    let mid = g * (m + rho * l / 2.0);
    assert!(((n_mid - mid) / mid).abs() <= 1e-9, "{n_mid}");
    // The body hangs 1000 m below the drum, on the axis, at rest (the static stretch is
    // already in P: x@end is l + u(l) with u at round-off).
    for x in t.column("x@end").unwrap() {
        assert!((x - l).abs() <= 1e-9 * l, "{x}");
    }
    for c in ["y@end", "z@end", "speed@end"] {
        assert!(t.column(c).unwrap().iter().all(|v| v.abs() <= 1e-9), "{c}");
    }
}

/// The run's tension statistics are observed at every accepted step, so they bracket
/// the sampled drum tension: its largest sample is at most `drum_max_N` and its smallest
/// at least `drum_min_N`, and a swinging hanging cable changes its drum tension.
#[test]
fn the_tension_statistics_bracket_every_sampled_drum_tension() {
    let dir = tempfile::tempdir().unwrap();
    let swinging = HANGING.replace(
        "u = \"static\"",
        "u = \"static\"\nv = { shape = \"linear\", amplitude = 10.0 }",
    );
    let (o, out) = run(&swinging, dir.path(), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = ProbeTable::read(&out.join("probes.csv")).unwrap();
    let drum = t.column("N@0").unwrap();
    let (lo, hi) = drum
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    assert!(hi > lo, "the drum tension changes: {lo} .. {hi}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let stats = &summary["tension_statistics"];
    let (max, min) = (
        stats["drum_max_N"].as_f64().expect("drum_max_N"),
        stats["drum_min_N"].as_f64().expect("drum_min_N"),
    );
    assert!(
        max >= hi && min <= lo,
        "statistics {min} .. {max}, samples {lo} .. {hi}"
    );
}

#[test]
fn summary_lists_every_column_with_its_unit_in_file_order() {
    let dir = tempfile::tempdir().unwrap();
    let (o, out) = run(HANGING, dir.path(), &[]);
    assert!(o.status.success());
    let header = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let header: Vec<&str> = header.lines().next().unwrap().split(',').collect();
    // The original columns first, unchanged; then the new ones.
    assert_eq!(
        header,
        [
            "t",
            "l",
            "energy",
            "u@0.5",
            "v@0.5",
            "w@0.5",
            "u@1.0",
            "v@1.0",
            "w@1.0",
            "N@0",
            "N@0.5",
            "N@1.0",
            "x@end",
            "y@end",
            "z@end",
            "speed@end",
            "slack"
        ]
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let listed = summary["columns"]["probes.csv"].as_array().unwrap();
    assert_eq!(listed.len(), header.len());
    for (c, name) in listed.iter().zip(&header) {
        assert_eq!(c["name"], *name);
        let want = match Channel::parse(name) {
            Channel::Time => "s",
            Channel::Energy => "J",
            Channel::Tension { .. } => "N",
            Channel::EndSpeed => "m/s",
            Channel::Slack => "1",
            _ => "m",
        };
        assert_eq!(c["unit"], want, "{name}");
    }
    let shape: Vec<&str> = summary["columns"]["shape.csv"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(shape, ["t", "node", "xi", "x", "y", "z", "tension"]);
}

#[test]
fn shape_csv_holds_every_node_at_each_interval_consistent_with_the_probes() {
    let dir = tempfile::tempdir().unwrap();
    // A swinging pendulum, so that the shape moves: 2-D, released from a slope.
    let case = HANGING
        .replace(
            "u = \"static\"",
            "v = { shape = \"linear\", amplitude = 10.0 }",
        )
        .replace("dimension = 3", "dimension = 2");
    let (o, out) = run(&case, dir.path(), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("shape.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,node,xi,x,y,z,tension"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    // Snapshots at 0, 0.25, 0.5, 0.75 and 1 s (samples every 0.1 s: the first sample at
    // or after each multiple, 0.3 and 0.8 for 0.25 and 0.75), 21 nodes each.
    let n = 20;
    assert_eq!(rows.len(), 5 * (n + 1));
    let probes = ProbeTable::read(&out.join("probes.csv")).unwrap();
    let times: Vec<f64> = rows.chunks(n + 1).map(|s| s[0][0]).collect();
    let want: Vec<f64> = [0, 3, 5, 8, 10].iter().map(|&k| probes.time()[k]).collect();
    assert_eq!(times, want);
    for snapshot in rows.chunks(n + 1) {
        let t = snapshot[0][0];
        let k = probes.time().iter().position(|&s| s == t).unwrap();
        for (node, r) in snapshot.iter().enumerate() {
            assert_eq!(r.len(), 7);
            assert_eq!((r[0], r[1], r[2]), (t, node as f64, node as f64 / n as f64));
        }
        // The drum row is at the origin and carries N@0; the last row is the body.
        let (top, end) = (&snapshot[0], &snapshot[n]);
        assert_eq!((top[3], top[4], top[5]), (0.0, 0.0, 0.0));
        assert_eq!(top[6], probes.column("N@0").unwrap()[k]);
        assert_eq!(end[3], probes.column("x@end").unwrap()[k]);
        assert_eq!(end[4], probes.column("y@end").unwrap()[k]);
        assert_eq!(end[6], probes.column("N@1.0").unwrap()[k]);
        // The mid node is the probe at 0.5: its offset is v@0.5.
        assert_eq!(snapshot[n / 2][4], probes.column("v@0.5").unwrap()[k]);
    }
    let svg = std::fs::read_to_string(out.join("shape.svg")).unwrap();
    assert_eq!(svg.matches("<polyline").count(), 5);
    assert!(svg.contains("depth x"));
    let svg = std::fs::read_to_string(out.join("probes.svg")).unwrap();
    assert!(svg.contains("tension N"));
    // `drumline plot` redraws both.
    std::fs::remove_file(out.join("shape.svg")).unwrap();
    let o = drumline(&["plot", out.to_str().unwrap()], dir.path());
    assert!(o.status.success());
    assert!(out.join("shape.svg").exists());
}

#[test]
fn a_shape_interval_shorter_than_the_sampling_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let case = HANGING.replace("shape_interval = 0.25", "shape_interval = 0.01");
    let (o, _) = run(&case, dir.path(), &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("output.shape_interval"));
}

/// A tmpfs of 64 KiB mounted for the test (needs root; `None` where mounting is not
/// allowed, and the test then says so and passes: the whole-row logic itself is
/// covered by `output::rows` unit tests with a writer that fails after N bytes).
struct SmallDisk {
    dir: tempfile::TempDir,
}

impl SmallDisk {
    fn mount() -> Option<Self> {
        let dir = tempfile::tempdir().ok()?;
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", "size=64k", "tmpfs"])
            .arg(dir.path())
            .output()
            .is_ok_and(|o| o.status.success());
        ok.then_some(Self { dir })
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(self.dir.path()).status();
    }
}

#[test]
fn a_full_disk_reports_probes_csv_first_and_keeps_whole_rows() {
    let Some(disk) = SmallDisk::mount() else {
        eprintln!("skipped: cannot mount a tmpfs here (not root)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    // 2000 samples of ~300 bytes: ten times the disk.
    let case = HANGING
        .replace("interval = 0.1", "interval = 5e-4")
        .replace(
            "u = \"static\"",
            "v = { shape = \"linear\", amplitude = 10.0 }",
        );
    std::fs::write(dir.path().join("case.toml"), case).unwrap();
    let out = disk.dir.path().join("run");
    let o = drumline(
        &["run", "case.toml", "--out", out.to_str().unwrap(), "-q"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    let first = err.find("probes.csv: No space left").expect(&err);
    assert!(
        err.find("state.json").is_none_or(|s| s > first),
        "the first error is reported first: {err}"
    );
    let text = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    assert!(text.ends_with('\n'));
    let width = text.lines().next().unwrap().split(',').count();
    assert!(text.lines().all(|l| l.split(',').count() == width));
    let table = ProbeTable::read(&out.join("probes.csv")).unwrap();
    assert!(table.rows() > 10);
    // summary.json and state.json held their space from the start: both are whole.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    assert_eq!(summary["samples"], table.rows() as u64);
    assert!(summary["reason"].as_str().unwrap().contains("probes.csv"));
    drumline::output::State::read(&out.join("state.json")).unwrap();
}
