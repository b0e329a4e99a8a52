//! REPRODUCTION.md's explicit-against-implicit column: every case file of each figure by RK45 and
//! by an implicit method, their largest difference and wall times (docs/verification.md).

#[path = "common/mod.rs"]
mod common;
// The figures as data (which case files and channels each draws): the binary's module,
// not the library's (`drumline figures` is part of the command line), read here as it
// stands so that this table and the figures cannot disagree. Its drawing fields (labels,
// styles, titles) are the binary's business only.
#[allow(dead_code)]
#[path = "../src/app/figures/spec.rs"]
mod spec;

use drumline::case;
use drumline::compare::{self, Comparison};
use drumline::config::Method;
use drumline::run::RunOptions;
use spec::{FIGURES, RUNS};
use std::path::Path;

const USAGE: &str = "usage: cargo run --release --example explicit_implicit -- [METHOD [FIGURE...]]
RK45 against METHOD (default ida) on every case file each of the paper's figures draws
(FIGURE: fig03 ... fig13); one Markdown row per figure, runs in out/explicit-implicit/.";

fn main() {
    common::help(USAGE);
    let args: Vec<String> = std::env::args().skip(1).collect();
    let implicit: Method = args
        .first()
        .map(|m| m.parse().unwrap_or_else(|e| common::refuse(e, USAGE)))
        .unwrap_or(Method::Ida);
    let only: Vec<&str> = args.iter().skip(1).map(String::as_str).collect();
    println!(
        "| fig. | max \\|rk45 - {m}\\| / amplitude | wall rk45 / {m} [s] |",
        m = implicit.name()
    );
    println!("|---|---|---|");
    for figure in FIGURES {
        if !only.is_empty() && !only.contains(&figure.id) {
            continue;
        }
        let mut cases: Vec<(&str, &str)> = Vec::new(); // (case stem, run name)
        for name in figure.runs() {
            let spec = RUNS.iter().find(|r| r.name == name).expect("a run of RUNS");
            if spec.set.iter().any(|s| !s.starts_with("solver.t_end"))
                || cases.iter().any(|(c, _)| *c == spec.case)
            {
                continue; // a mesh or tuning variant: the case file as it stands only
            }
            cases.push((spec.case, name));
        }
        let (mut worst, mut at) = (0.0_f64, String::new());
        let (mut wall_explicit, mut wall_implicit) = (0.0, 0.0);
        for (stem, run_name) in cases {
            let channels: Vec<&str> = figure
                .panels
                .iter()
                .flat_map(|p| p.lines)
                .filter(|l| RUNS.iter().any(|r| r.name == l.run && r.case == stem))
                .map(|l| l.channel)
                .collect();
            let comparison = compare(stem, implicit);
            wall_explicit += comparison.methods[0].wall_seconds;
            wall_implicit += comparison.methods[1].wall_seconds;
            for c in comparison
                .channels
                .iter()
                .filter(|c| channels.contains(&c.channel.as_str()))
            {
                let relative = c.pairs[0].relative.unwrap_or(0.0);
                if relative > worst {
                    worst = relative;
                    at = format!("{run_name} {}", c.channel);
                }
            }
        }
        println!(
            "| {} | {worst:.2e} ({at}) | {wall_explicit:.2} / {wall_implicit:.2} |",
            &figure.id[3..]
        );
    }
}

/// `drumline compare cases/paper/STEM.toml --methods rk45,IMPLICIT`.
fn compare(stem: &str, implicit: Method) -> Comparison {
    let path = Path::new("cases/paper").join(format!("{stem}.toml"));
    let resolved = case::load(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut runs = Vec::new();
    for method in [Method::Rk45, implicit] {
        let dir = Path::new("out/explicit-implicit")
            .join(stem)
            .join(method.name());
        let (report, failure, table) =
            compare::run_method(&resolved, method, &dir, &RunOptions::default())
                .unwrap_or_else(|e| panic!("{stem} {}: {e}", method.name()));
        if let Some(reason) = failure {
            eprintln!("{stem} {}: {reason}", method.name());
        }
        runs.push((report.summary, table));
    }
    Comparison::new(&resolved.title, &runs)
}
