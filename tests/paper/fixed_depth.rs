//! Fig. 6's "amplitudes increase during deployment" at a fixed depth: the probe reads
//! `A sin(pi x / l(t))`, from `shape.csv`, within 2 % of `A` (the tolerance: docs/verification.md).

use drumline::case;
use drumline::run::{run_case, RunOptions};
use std::path::Path;

const DEPTH: f64 = 0.45;
const A: f64 = 0.005;

/// `(t, v)` at the fixed depth from `shape.csv` (long format t,node,xi,x,y,z,tension).
fn at_depth(shape: &Path) -> Vec<(f64, f64)> {
    let text = std::fs::read_to_string(shape).unwrap();
    let mut snapshots: Vec<(f64, Vec<(f64, f64)>)> = Vec::new();
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (t, x, y) = (f[0], f[3], f[4]);
        match snapshots.last_mut() {
            Some((s, nodes)) if *s == t => nodes.push((x, y)),
            _ => snapshots.push((t, vec![(x, y)])),
        }
    }
    snapshots
        .into_iter()
        .map(|(t, nodes)| {
            let k = nodes
                .windows(2)
                .position(|w| w[0].0 <= DEPTH && DEPTH <= w[1].0);
            let [(x0, y0), (x1, y1)] = nodes[k.unwrap()..][..2] else {
                unreachable!()
            };
            (t, y0 + (y1 - y0) * (DEPTH - x0) / (x1 - x0))
        })
        .collect()
}

#[test]
fn a_probe_at_fixed_depth_reads_a_growing_amplitude_during_pay_out() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases/paper/fig06_payout_nonlinear_constant.toml");
    let c = case::load(&path, &["output.shape_interval=1e-3".into()]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    run_case(&c, dir.path(), &RunOptions::default()).unwrap();
    let v = at_depth(&dir.path().join("shape.csv"));
    // l(t) = 0.5 + t (1 m/s): the expected local amplitude at the peak of each window.
    let window_peak = |t0: f64, t1: f64| {
        v.iter()
            .filter(|(t, _)| (t0..=t1).contains(t))
            .map(|&(t, y)| (y.abs(), t))
            .fold((0.0, 0.0), |m, p| if p.0 > m.0 { p } else { m })
    };
    let expected = |t: f64| A * (std::f64::consts::PI * DEPTH / (0.5 + t)).sin();
    let (first, t_first) = window_peak(0.0, 0.02);
    let (last, t_last) = window_peak(0.3, 0.4);
    println!(
        "v at x = {DEPTH} m: {:.3} mm at t = {t_first} s (expected {:.3}), {:.3} mm at \
         t = {t_last} s (expected {:.3})",
        first * 1e3,
        expected(t_first) * 1e3,
        last * 1e3,
        expected(t_last) * 1e3
    );
    assert!((first - expected(t_first)).abs() < 0.02 * A, "{first}");
    assert!((last - expected(t_last)).abs() < 0.02 * A, "{last}");
    assert!(last > 3.0 * first, "growth {first} -> {last}");
}
