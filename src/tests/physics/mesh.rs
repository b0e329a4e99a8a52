//! Long pay-outs on a mesh that follows the length (docs/long-payouts.md): bisection carries the
//! state exactly, matches the final mesh, resumes at a mesh change; `shape.csv` stays one table.

use crate::case;
use crate::config::{AbsTolerance, Case};
use crate::mesh::segments::NewNodes;
use crate::mesh::Meshes;
use crate::output::{Physics, ProbeTable, Summary, CHECKPOINT_JSON, SHAPE_CSV, SUMMARY_JSON};
use crate::problem::SecondOrderProblem;
use crate::run::{load_checkpoint, resume, run_case, RunOptions};
use std::path::{Path, PathBuf};

/// cases/ocean/profile-current.toml (10 m -> 1010 m at 1 m/s in a sheared current) with
/// `sets` applied.
fn payout(sets: &[&str]) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ocean/profile-current.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    case::load(&path, &sets).unwrap_or_else(|e| panic!("{e}"))
}

/// The bisected run: 8 elements of 1.25 m at the start, bisected at 40 m elements
/// (t = 310 s, n = 16; t = 630 s, n = 32).
const BISECTED: [&str; 2] = ["model.elements=8", "model.max_element_length=40.0"];

fn quiet() -> RunOptions {
    RunOptions::default()
}

fn run(dir: &Path, name: &str, case: &Case) -> (PathBuf, ProbeTable) {
    let out = dir.join(name);
    run_case(case, &out, &quiet()).unwrap_or_else(|e| panic!("{name}: {e}"));
    let table = ProbeTable::read(&out.join("probes.csv")).unwrap();
    (out, table)
}

/// Ten times tighter (a tolerance scaled by the case is already `rtol` times a scale).
fn tighter(a: AbsTolerance) -> AbsTolerance {
    match a {
        AbsTolerance::Value(v) => AbsTolerance::Value(0.1 * v),
        scaled => scaled,
    }
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_bisection_keeps_displacements_and_velocities_as_functions_of_x() {
    let case = payout(&BISECTED);
    let meshes = Meshes::new(&case)
        .unwrap()
        .with_new_nodes(NewNodes::Interpolated);
    let (coarse, fine) = (meshes.model(0), meshes.model(1));
    // Any state will do: a smooth one with all components.
    let nq = coarse.nq();
    let y: Vec<f64> = (0..2 * nq).map(|i| (0.37 * i as f64).sin()).collect();
    let t = meshes.plan().changes()[0].t;
    let yf = meshes.carry(0, 1, t, &y).unwrap();
    let nf = fine.nq();
    let scale = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for k in 0..=1000 {
        let xi = k as f64 / 1000.0;
        // q at xi, and p (d_t q at fixed xi) through the same interpolation.
        let pairs = [
            (
                coarse.displacement(t, &y, xi),
                fine.displacement(t, &yf, xi),
            ),
            (
                coarse.displacement(t, &y[nq..], xi),
                fine.displacement(t, &yf[nf..], xi),
            ),
        ];
        for (a, b) in pairs {
            for c in 0..3 {
                // Linear interpolation of a linear field: a few roundings of |q|.
                assert!(
                    (a[c] - b[c]).abs() <= 4.0 * f64::EPSILON * scale,
                    "xi = {xi}, component {c}: {} against {}",
                    a[c],
                    b[c]
                );
            }
        }
    }
}

/// The bisected run (8 -> 16 -> 32 elements) against 32 elements from the start, with
/// the discretisation error estimated from the meshes of 16, 32 and 64 elements. For a
/// second-order method `A_n - A = C h^2`, so the error of mesh `n` is
/// `e_n = 4/3 |A_n - A_2n|`. At the end both runs are on the same 32 elements; the
/// bisected one's past coarser meshes are remembered only over the transverse relaxation
/// time (`l / c ~ 10 s`, far less than the 370 s since the last change), so its end values
/// must agree with the 32-element run within `e_32`. The tension is axially quasi-static
/// (the axial modes are 100 times faster than the pay-out): it has the error of the mesh
/// of the moment, and after the first change the run never has fewer than 16 elements,
/// so from then on its drum tension must be within `e_16` of the 32-element run (a ring
/// at the change, as interpolated new nodes give, is 130 N, ten times that). The offsets
/// of the end are transverse, with a memory: after the change they still carry the
/// 8-element mesh's error and relax towards the finer mesh's, so they are held to `e_8`.
#[test]
fn a_bisected_payout_agrees_with_the_final_mesh_from_the_start() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (bis_dir, bis) = run(d, "bisected", &payout(&BISECTED));
    let (_, f8) = run(d, "f8", &payout(&["model.elements=8"]));
    let (_, f16) = run(d, "f16", &payout(&["model.elements=16"]));
    let (_, f32) = run(d, "f32", &payout(&["model.elements=32"]));
    let (_, f64_) = run(d, "f64", &payout(&["model.elements=64"]));
    let summary = Summary::read(&bis_dir.join(SUMMARY_JSON)).unwrap();
    let changes: Vec<(f64, usize, usize)> = summary
        .mesh_changes
        .iter()
        .map(|c| (c.t, c.elements_before, c.elements_after))
        .collect();
    assert_eq!(changes, [(310.0, 8, 16), (630.0, 16, 32)]);
    assert_eq!(bis.time(), f32.time());
    let first = bis.time().iter().position(|&t| t >= 310.0).unwrap();
    for name in ["N@0", "y@end", "x@end"] {
        let (b, a8, a16, a32, a64) = (
            bis.column(name).unwrap(),
            f8.column(name).unwrap(),
            f16.column(name).unwrap(),
            f32.column(name).unwrap(),
            f64_.column(name).unwrap(),
        );
        let last = b.len() - 1;
        let e32 = 4.0 / 3.0 * (a32[last] - a64[last]).abs();
        let end = (b[last] - a32[last]).abs();
        assert!(end <= e32, "{name} at the end: {end} > e_32 = {e32}");
        let bound = if name == "N@0" {
            4.0 / 3.0 * max_diff(&a16[first..], &a32[first..])
        } else {
            4.0 / 3.0 * max_diff(&a8[first..], &a16[first..])
        };
        let after = max_diff(&b[first..], &a32[first..]);
        eprintln!("{name}: end {end} (e_32 {e32}), after the change {after} (bound {bound})");
        assert!(after <= bound, "{name} after the change: {after} > {bound}");
    }
}

/// A checkpoint at the first change (t = 310 s, on the coarse mesh) resumed to 700 s
/// goes on from the next mesh and through the second change: the same samples, the
/// same mesh changes, one `shape.csv` table with each snapshot on its own mesh. The
/// resumed IDA run agrees with the uninterrupted one as closely as that one agrees with
/// a run at ten times tighter tolerances, twice over (both carry an error of that size).
#[test]
fn a_checkpoint_at_a_mesh_change_resumes_and_shape_csv_stays_one_table() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sets = [BISECTED[0], BISECTED[1], "solver.t_end=700"];
    let case700 = payout(&sets);
    let (_, full) = run(d, "full", &case700);
    let mut tight = case700.clone();
    tight.solver.rtol /= 10.0;
    tight.solver.atol_q = tighter(tight.solver.atol_q);
    tight.solver.atol_p = tighter(tight.solver.atol_p);
    let (_, tight) = run(d, "tight", &tight);
    // A run that ends at the first change leaves its final checkpoint there.
    let part_case = payout(&[BISECTED[0], BISECTED[1], "solver.t_end=310"]);
    let part = d.join("part");
    let options = RunOptions {
        checkpoint_every: Some(310.0),
        ..quiet()
    };
    run_case(&part_case, &part, &options).unwrap();
    let path = part.join(CHECKPOINT_JSON);
    let cp = load_checkpoint(&path).unwrap();
    assert_eq!(cp.t, 310.0);
    // Written at the change, on the coarse mesh (8 elements: 2 * (8 * 3) unknowns).
    assert_eq!(cp.y.len(), 48);
    let report = resume(&path, cp, Some((&part_case, 700.0)), &quiet()).unwrap();
    let changes: Vec<f64> = report.summary.mesh_changes.iter().map(|c| c.t).collect();
    assert_eq!(changes, [310.0, 630.0]);
    let resumed = ProbeTable::read(&part.join("probes.csv")).unwrap();
    assert_eq!(resumed.time(), full.time());
    for name in ["N@0", "y@end", "x@end"] {
        let (r, a, t) = (
            resumed.column(name).unwrap(),
            full.column(name).unwrap(),
            tight.column(name).unwrap(),
        );
        let tol = 2.0 * max_diff(a, t);
        let got = max_diff(r, a);
        assert!(got <= tol, "{name}: {got} > {tol}");
    }
    // shape.csv: one header, then long-format rows whose node counts follow the mesh.
    let text = std::fs::read_to_string(part.join(SHAPE_CSV)).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,node,xi,x,y,z,tension"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    assert!(!text[1..].contains("t,node"), "a second header");
    let mut k = 0;
    let mut snapshots = 0;
    while k < rows.len() {
        let t = rows[k][0];
        let n = if t <= 310.0 {
            8
        } else if t <= 630.0 {
            16
        } else {
            32
        };
        for node in 0..=n {
            let r = &rows[k + node];
            assert_eq!((r[0], r[1]), (t, node as f64), "snapshot at t = {t}");
            assert_eq!(r[2], node as f64 / n as f64);
        }
        k += n + 1;
        snapshots += 1;
    }
    // Every 31 s (t_end / 10 of the checkpoint's 310 s case) from 0 to 682 s, and 700 s.
    assert_eq!(snapshots, 24);
}

/// Recovery (the pay-out reversed: 1010 m reeled in at 1 m/s) on 32 elements merged at
/// 8 m (`l / n = 8 m` at l = 256 m, t = 754 s: 32 -> 16). After the merge the run is on
/// the 16-element mesh, from a state of the 32-element run: over the next 30 s it follows
/// a 16-element run from the start more closely than the two meshes agree with each
/// other (measured: 1.8 N against 7.8 N). A merge that rang the cable would not: the arcs
/// of the fine mesh become chords, the cable shortens and, without the axial
/// re-projection, the drum tension rang by 72 N. At `rtol` 1e-8, so that the tolerance
/// (derived from the case's scales, 9 N at the default here) does not mask the meshes.
#[test]
fn a_merge_on_recovery_follows_the_coarser_mesh_without_ringing() {
    let recovery = [
        "cable.length=1010.0",
        "motion.v0=-1.0",
        "solver.t_end=790.0",
        "solver.rtol=1e-8",
        "output.interval=0.5",
    ];
    let with = |extra: &[&str]| {
        let mut sets = recovery.to_vec();
        sets.extend_from_slice(extra);
        payout(&sets)
    };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (_, fine) = run(d, "fine", &with(&["model.elements=32"]));
    let (_, coarse) = run(d, "coarse", &with(&["model.elements=16"]));
    let merged_case = with(&[
        "model.elements=32",
        "model.min_element_length=8.0",
        "model.max_element_length=40.0",
    ]);
    let (out, merged) = run(d, "merged", &merged_case);
    let summary = Summary::read(&out.join(SUMMARY_JSON)).unwrap();
    let change = &summary.mesh_changes[0];
    assert_eq!((change.elements_before, change.elements_after), (32, 16));
    assert!((change.t - 754.0).abs() < 1e-9, "{}", change.t);
    let t = fine.time();
    let (i0, i1) = (
        t.iter().position(|&x| x == change.t).unwrap(),
        t.iter().position(|&x| x == change.t + 30.0).unwrap(),
    );
    let drum = |p: &ProbeTable| p.column("N@0").unwrap()[i0..=i1].to_vec();
    let (f, c, m) = (drum(&fine), drum(&coarse), drum(&merged));
    let meshes_differ = max_diff(&c, &f);
    let merged_from_coarse = max_diff(&m, &c);
    assert!(
        merged_from_coarse <= meshes_differ,
        "after the merge the drum tension differs from the 16-element run by \
         {merged_from_coarse} N, the 16- from the 32-element run by {meshes_differ} N"
    );
}
