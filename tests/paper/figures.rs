//! `drumline figures`: every figure drawn (SVG and PNG), a missing cases directory refused
//! (REPRODUCTION.md's numbers: `src/app/figures/reproduction.rs`).

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn quick_figures_draw_every_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_drumline"))
        .args([
            "figures",
            "--quick",
            "--png-width",
            "400",
            "--png-palette",
            "--out",
        ])
        .arg(dir.path())
        .current_dir(repo())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // One progress line per run, `[k/N] NAME: ...`: k = 1 ... N once each, and the names
    // are the run directories written under runs/.
    let progress: Vec<&str> = stderr.lines().filter(|l| l.starts_with('[')).collect();
    let total = progress.len();
    let mut counted = BTreeSet::new();
    let mut named = BTreeSet::new();
    for line in &progress {
        let (k, rest) = line[1..].split_once('/').expect("[k/N]");
        let (n, rest) = rest.split_once("] ").expect("[k/N] NAME");
        assert_eq!(n.parse::<usize>().unwrap(), total, "{line}");
        counted.insert(k.parse::<usize>().unwrap());
        named.insert(rest.split_once(':').expect("NAME:").0.to_string());
    }
    assert_eq!(counted, (1..=total).collect(), "{stderr}");
    let dirs: BTreeSet<String> = std::fs::read_dir(dir.path().join("runs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(named, dirs, "{stderr}");
    for k in 3..=13 {
        let svg = std::fs::read_to_string(dir.path().join(format!("fig{k:02}.svg"))).unwrap();
        assert!(svg.starts_with("<?xml") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("<polyline"), "fig{k:02}: no data");
        let png = std::fs::read(dir.path().join(format!("fig{k:02}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "fig{k:02}.png");
        // IHDR: the width asked for.
        assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 400);
        assert!(png.len() > 2000, "fig{k:02}.png is {} bytes", png.len());
    }
    // The dashed styles of the paper are drawn.
    let fig06 = std::fs::read_to_string(dir.path().join("fig06.svg")).unwrap();
    assert!(fig06.contains("stroke-dasharray"));
    assert!(dir.path().join("claims.txt").exists());
    assert!(dir.path().join("runs/fig03_n4/probes.csv").exists());
}

#[test]
fn bad_cases_directory_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_drumline"))
        .args(["figures", "--quick", "--cases", "no/such/dir", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("fig03_convergence.toml"));
}
