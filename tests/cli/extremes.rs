//! The extremes' estimators of `drumline sweep --seeds` against Monte Carlo: each MPM from 10
//! seeds, with its interval, against the empirical MPM and its own interval (docs/verification.md).

use crate::support::*;
use crate::sweep::write_sea_case;
use drumline::stats::gumbel_interval::sorted_quantile;
use drumline::sweep::extremes::{ExtremesOptions, Method};
use drumline::sweep::summary::summary_with;
use drumline::sweep::Table;

/// The seeds each estimate comes from.
const K: usize = 10;
/// The intervals' confidence.
const CONFIDENCE: f64 = 0.9;

/// One estimate against its empirical value.
struct Check {
    what: String,
    estimate: [f64; 3],
    empirical: [f64; 3],
    samples: usize,
}

impl Check {
    fn overlap(&self) -> bool {
        self.estimate[1] <= self.empirical[2] && self.empirical[1] <= self.estimate[2]
    }

    fn line(&self) -> String {
        let [v, lo, hi] = self.estimate;
        let [e, elo, ehi] = self.empirical;
        format!(
            "{}: estimate {v:.1} N [{lo:.1}, {hi:.1}]; empirical {e:.1} N [{elo:.1}, {ehi:.1}] \
             from {} samples; empirical inside the estimate's interval: {}",
            self.what,
            self.samples,
            lo <= e && e <= hi
        )
    }
}

/// The sample quantile at `p` of `x` with its distribution-free `CONFIDENCE` interval
/// (order statistics `x_(r)`, `x_(s)` with `P(r <= B < s) >= CONFIDENCE`, `B ~ Bin(n, p)`
/// the count below the true quantile; clamped to the sample's ends for small `n`).
fn empirical(mut x: Vec<f64>, p: f64) -> [f64; 3] {
    x.sort_by(f64::total_cmp);
    let n = x.len();
    let tail = 0.5 * (1.0 - CONFIDENCE);
    let mut cdf = Vec::with_capacity(n + 1);
    let (mut pmf, mut sum) = ((1.0 - p).powi(n as i32), 0.0);
    for k in 0..=n {
        sum += pmf;
        cdf.push(sum);
        pmf *= (n - k) as f64 / (k + 1) as f64 * p / (1.0 - p);
    }
    // x_(r) (1-based) <= quantile with probability P(B >= r) = 1 - cdf(r - 1).
    let r = cdf.iter().take_while(|&&c| c <= tail).count().max(1);
    let s = (cdf.iter().position(|&c| c >= 1.0 - tail).unwrap_or(n) + 1).min(n);
    [sorted_quantile(&x, p), x[r - 1], x[s - 1]]
}

/// Run `seeds` seeds of `record` seconds of statistics of the [`crate::sweep::SEA`] case
/// (Hs 2.5 m, Tp 9 s: `lift-jonswap`'s sea; 200 components; `solver.rtol = 1e-4`, the
/// statistics being those of probes sampled every 0.25 s) and compare, for the maximum
/// and the minimum of the drum tension over one record and over `blocks` records, the
/// estimates of both methods from seeds `1..=K` with the empirical MPM of seeds
/// `empirical_from..` (1-based).
fn monte_carlo(
    seeds: usize,
    record: f64,
    blocks: usize,
    empirical_from: usize,
) -> (Table, Vec<Check>) {
    let dir = tempfile::tempdir().unwrap();
    write_sea_case(dir.path());
    let t_end = format!("solver.t_end={}", 10.0 + record);
    let seeds_text = seeds.to_string();
    let mut args = vec![
        "sweep",
        "sea.toml",
        "--quiet",
        "--seeds",
        &seeds_text,
        "--jobs",
        "2",
    ];
    for set in [
        t_end.as_str(),
        "sea.hs=2.5",
        "sea.tp=9.0",
        "sea.components=200",
        "solver.rtol=1e-4",
    ] {
        args.extend(["--set", set]);
    }
    args.extend(["--out", "mc"]);
    let o = drumline(&args, dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let t = Table::read(&dir.path().join("mc/sweep.csv")).unwrap();
    assert!(t.column("status").unwrap().iter().all(|s| *s == "ok"));
    let checks = compare(&t, record, blocks, 0, empirical_from);
    (t, checks)
}

/// The checks of the estimates from seeds `first + 1 ..= first + K` (0-based rows).
fn compare(
    t: &Table,
    record: f64,
    blocks: usize,
    first: usize,
    empirical_from: usize,
) -> Vec<Check> {
    let column = |c: &str| -> Vec<f64> {
        t.column(c)
            .unwrap()
            .iter()
            .map(|x| x.parse().unwrap())
            .collect()
    };
    let sub = Table {
        columns: t.columns.clone(),
        rows: t.rows[first..first + K].to_vec(),
    };
    let mut checks = Vec::new();
    for (side, p) in [("max", (-1f64).exp()), ("min", 1.0 - (-1f64).exp())] {
        let per_seed = column(&format!("N@0.{side}"))[empirical_from - 1..].to_vec();
        let pick = |a: f64, b: f64| if side == "max" { a.max(b) } else { a.min(b) };
        for n in [1, blocks] {
            let sample: Vec<f64> = per_seed
                .chunks_exact(n)
                .map(|c| c.iter().copied().reduce(pick).unwrap())
                .collect();
            let samples = sample.len();
            let empirical = empirical(sample, p);
            for method in [Method::Gumbel, Method::Pot] {
                let options = ExtremesOptions {
                    duration: Some(n as f64 * record),
                    method,
                    confidence: CONFIDENCE,
                    half_width: 0.02,
                };
                let s = summary_with(&[], &sub, &options);
                let cell = |c: &str| -> f64 {
                    s.column(&format!("N@0.{side}_{c}")).unwrap()[0]
                        .parse()
                        .unwrap()
                };
                checks.push(Check {
                    what: format!("{side} over {} s, {}", n as f64 * record, method.name()),
                    estimate: [cell("mpm"), cell("mpm_lo"), cell("mpm_hi")],
                    empirical,
                    samples,
                });
            }
        }
    }
    checks
}

/// 40 seeds of 300 s: the estimates from seeds 1-10 over 300 s and over 1200 s (blocks
/// of 4 records) against the empirical MPMs of seeds 11-40 (30 records, 7 blocks), for
/// the maximum and the minimum, by both estimators.
#[test]
fn the_estimators_agree_with_monte_carlo() {
    let (_, checks) = monte_carlo(40, 300.0, 4, K + 1);
    let report: Vec<String> = checks.iter().map(Check::line).collect();
    println!("{}", report.join("\n"));
    for c in &checks {
        assert!(c.overlap(), "{}\n{}", c.line(), report.join("\n"));
    }
}

/// The full check for BENCHMARKS.md: 200 seeds of 30 minutes, the 3-hour maximum from
/// blocks of 6 (33 blocks); estimates from seeds 1-10 against the empirical MPMs of all
/// 200, and the fraction of the 20 disjoint groups of 10 seeds whose interval holds the
/// empirical MPM. `cargo test --release --test cli extremes -- --ignored --nocapture`.
#[test]
#[ignore = "minutes: the full Monte Carlo check of BENCHMARKS.md"]
fn the_estimators_agree_with_monte_carlo_over_200_seeds_of_30_minutes() {
    let (seeds, record, blocks) = (200, 1800.0, 6);
    let (t, checks) = monte_carlo(seeds, record, blocks, 1);
    for c in &checks {
        println!("{}", c.line());
    }
    let groups = seeds / K;
    let mut inside = vec![0; checks.len()];
    for g in 0..groups {
        for (i, c) in compare(&t, record, blocks, g * K, 1).iter().enumerate() {
            let [_, lo, hi] = c.estimate;
            inside[i] += usize::from(lo <= c.empirical[0] && c.empirical[0] <= hi);
        }
    }
    for (c, n) in checks.iter().zip(&inside) {
        println!(
            "{}: {n} of {groups} groups' intervals hold the empirical MPM",
            c.what
        );
    }
    let walls: Vec<f64> = t
        .column("wall_seconds")
        .unwrap()
        .iter()
        .map(|x| x.parse().unwrap())
        .collect();
    println!(
        "wall per seed: mean {:.2} s, max {:.2} s",
        walls.iter().sum::<f64>() / walls.len() as f64,
        walls.iter().copied().fold(0.0, f64::max)
    );
    for c in &checks {
        assert!(c.overlap(), "{}", c.line());
    }
}
