//! Every number REPRODUCTION.md quotes from the figures' runs, checked against the same runs to
//! its printed precision (`cargo test --release --lib reproduction`; docs/verification.md).

use super::claims::{self, Claim};
use super::{jobs, Options};
use crate::batch;
use crate::converge::{self, Convergence};
use drumline::modes::{self, ModeKind};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::OnceLock;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The value of a claim by key.
fn value(claims: &[Claim], key: &str) -> Option<f64> {
    claims.iter().find(|c| c.key == key).map(|c| c.value)
}

/// Every run of the figures at full length, measured (once for all tests).
fn full_claims() -> &'static [Claim] {
    static CLAIMS: OnceLock<Vec<Claim>> = OnceLock::new();
    CLAIMS.get_or_init(run_and_measure)
}

fn run_and_measure() -> Vec<Claim> {
    let dir = tempfile::tempdir().unwrap();
    let opts = Options {
        out: dir.path().to_path_buf(),
        cases: repo().join("cases/paper"),
        method: None,
        quick: false,
        png_width: 100,
        png_palette: false,
        progress: false,
    };
    let jobs = jobs(&opts).unwrap();
    let mut runs = HashMap::new();
    for (job, r) in jobs.iter().zip(batch::run_all(&jobs, false)) {
        let done = r.unwrap();
        assert!(done.summary.reason.is_none(), "{}", job.name);
        runs.insert(job.name.clone(), done);
    }
    claims::evaluate(&runs)
}

/// `(number, unit, key)` of every marked number in a text.
fn marked_numbers(text: &str) -> Vec<(String, String, String)> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(open) = rest.find("<!--") {
        let Some(close) = rest[open..].find("-->") else {
            break;
        };
        let key = rest[open + 4..open + close].trim().to_string();
        let clean = |s: &str| s.trim_start_matches(['(', '|', '*', '~']).to_string();
        let before: Vec<&str> = rest[..open].split_whitespace().rev().take(2).collect();
        let (number, unit) = match before.as_slice() {
            [last, ..] if clean(last).parse::<f64>().is_ok() => (clean(last), String::new()),
            [unit, number, ..] => (clean(number), unit.to_string()),
            _ => panic!("no number before <!--{key}-->"),
        };
        out.push((number, unit, key));
        rest = &rest[open + close + 3..];
    }
    out
}

/// Scale of an SI value to the printed unit.
fn scale(unit: &str) -> f64 {
    match unit {
        "mm" | "ms" => 1e3,
        "µm" => 1e6,
        "%" => 1e2,
        _ => 1.0,
    }
}

/// `modes/CASE[@key=value]/KIND/K[/continuum]`: the `K`-th mode of a kind of the case
/// file (with one override), or its continuum value.
fn modes_value(key: &str) -> f64 {
    let parts: Vec<&str> = key.split('/').collect();
    let (case, kind, k, continuum) = match parts.as_slice() {
        [_, case, kind, k] => (*case, *kind, *k, false),
        [_, case, kind, k, "continuum"] => (*case, *kind, *k, true),
        _ => panic!("bad modes key {key}"),
    };
    let (case, sets) = match case.split_once('@') {
        Some((case, set)) => (case, vec![set.to_string()]),
        None => (case, vec![]),
    };
    let c = drumline::case::load(&repo().join(format!("cases/paper/{case}.toml")), &sets).unwrap();
    let m = modes::compute(&c, 60).unwrap();
    let kind = if kind == "axial" {
        ModeKind::Axial
    } else {
        ModeKind::Transverse
    };
    let k: usize = k.parse().unwrap();
    let mode = m
        .modes
        .iter()
        .find(|m| m.kind == kind && m.order == k)
        .unwrap_or_else(|| panic!("{key}: no such mode"));
    if continuum {
        mode.continuum_hz
            .unwrap_or_else(|| panic!("{key}: no closed form"))
    } else {
        mode.frequency_hz
    }
}

/// The convergence studies REPRODUCTION.md quotes (`drumline converge` with n = 4 ... 64
/// on the midpoint `v@0.5`), by name: the case file and its overrides.
const STUDIES: &[(&str, &str, &[&str])] = &[
    ("fig03", "fig03_convergence", &[]),
    ("fig04_1d_0.1s", "fig04_1d", &["solver.t_end=0.1"]),
    ("fig05_1d", "fig05_1d", &[]),
    (
        "fig06_fixed_x",
        "fig06_payout_nonlinear_constant",
        &[
            "model.dimension=1",
            "model.strain=\"linear\"",
            "initial.rate=\"fixed-x\"",
        ],
    ),
    (
        "fig06_fixed_node",
        "fig06_payout_nonlinear_constant",
        &[
            "model.dimension=1",
            "model.strain=\"linear\"",
            "initial.rate=\"fixed-node\"",
        ],
    ),
    ("fig11_out_fixed_x", "fig11_payout", &[]),
    (
        "fig11_out_fixed_node",
        "fig11_payout",
        &["initial.rate=\"fixed-node\""],
    ),
    ("fig11_in_fixed_x", "fig11_retract", &[]),
    (
        "fig11_in_fixed_node",
        "fig11_retract",
        &["initial.rate=\"fixed-node\""],
    ),
];

/// The convergence study of `drumline converge cases/paper/CASE.toml --set ... --elements
/// 4,8,16,32,64` (the case's own method) into `out`.
fn study(case: &str, set: &[&str], out: &std::path::Path) -> Convergence {
    let path = repo().join(format!("cases/paper/{case}.toml"));
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let load = |n| converge::case_on_mesh(&path, &set, n, None);
    let (study, _) = converge::study(&[4, 8, 16, 32, 64], load, out, false).unwrap();
    assert!(study.failed.is_empty(), "{case}: {:?}", study.failed);
    study
}

/// `converge/STUDY/QUANTITY/K`: of the study's `v@0.5`, `rel` the largest difference of
/// mesh `K` (0 = n = 4) from the finest relative to the amplitude, `order` the `K`-th
/// observed order, `f` the dominant frequency [Hz] of mesh `K`.
fn converge_value(key: &str) -> f64 {
    static STUDIED: OnceLock<HashMap<&'static str, Convergence>> = OnceLock::new();
    let studied = STUDIED.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        STUDIES
            .iter()
            .map(|&(name, case, set)| (name, study(case, set, &dir.path().join(name))))
            .collect()
    });
    let parts: Vec<&str> = key.split('/').collect();
    let [_, study, quantity, k] = parts.as_slice() else {
        panic!("bad converge key {key}");
    };
    let c = studied
        .get(study)
        .unwrap_or_else(|| panic!("{key}: no study {study} in STUDIES"));
    let ch = c.channels.iter().find(|c| c.channel == "v@0.5").unwrap();
    let k: usize = k.parse().unwrap();
    match *quantity {
        "rel" => ch.relative[k],
        "order" => ch.observed_order[k],
        "f" => ch.frequency_hz[k],
        _ => panic!("{key}: unknown quantity {quantity}"),
    }
    .unwrap_or_else(|| panic!("{key}: not measured"))
}

#[test]
fn every_number_quoted_in_reproduction_md_is_measured() {
    let text = std::fs::read_to_string(repo().join("REPRODUCTION.md")).unwrap();
    let marked = marked_numbers(&text);
    assert!(marked.len() >= 30, "only {} marked numbers", marked.len());
    let claims = full_claims();
    let mut failures = Vec::new();
    for (number, unit, key) in &marked {
        let printed: f64 = number.parse().unwrap_or_else(|_| panic!("{key}: {number}"));
        let value = if key.starts_with("modes/") {
            let f = modes_value(key);
            if unit == "s" || unit == "ms" {
                1.0 / f
            } else {
                f
            }
        } else if key.starts_with("converge/") {
            converge_value(key)
        } else {
            value(claims, key).unwrap_or_else(|| panic!("no claim {key}"))
        } * scale(unit);
        // Half a unit in the last printed digit.
        let decimals = number.split('.').nth(1).map_or(0, str::len);
        let tol = 0.5 * 10f64.powi(-(decimals as i32)) * (1.0 + 1e-9);
        if (value - printed).abs() > tol {
            failures.push(format!("{key}: printed {number} {unit}, measured {value}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_papers_qualitative_claims_on_the_full_runs() {
    let c = full_claims();
    let v = |k: &str| value(c, k).unwrap_or_else(|| panic!("no claim {k}"));
    // Fig. 5: the 1-D frequency is above both 2-D ones.
    assert!(v("fig05.f_1d") > v("fig05.f_2d_tc") && v("fig05.f_1d") > v("fig05.f_2d_u0"));
    // Fig. 6: frequency falls during pay-out, rises during retraction; gravity tension
    // raises it over constant tension; non-linear above linear.
    for r in ["out_nl_c", "out_nl_g", "out_lin_g"] {
        assert!(v(&format!("fig06.{r}.f_last")) < 0.7 * v(&format!("fig06.{r}.f_first")));
    }
    for r in ["in_nl_c", "in_nl_g", "in_lin_g"] {
        assert!(v(&format!("fig06.{r}.f_last")) > 3.0 * v(&format!("fig06.{r}.f_first")));
    }
    for dir in ["out", "in"] {
        assert!(v(&format!("fig06.{dir}_nl_g.f_mean")) > v(&format!("fig06.{dir}_nl_c.f_mean")));
        assert!(v(&format!("fig06.{dir}_nl_g.f_mean")) > v(&format!("fig06.{dir}_lin_g.f_mean")));
    }
    // The d'Alembert point: the transverse amplitude stays within 1 % during pay-out while
    // the vibration energy falls like 1/l (E l constant within 2 %).
    let a = v("fig06.out_nl_c.amp_last") / v("fig06.out_nl_c.amp_first");
    assert!((a - 1.0).abs() < 0.01, "{a}");
    let el = (v("fig06.out_nl_c.e_last") * 0.9) / (v("fig06.out_nl_c.e_first") * 0.5);
    assert!((el - 1.0).abs() < 0.02, "{el}");
    // Figs. 10-12: water damps (still water below vacuum at the end of the motion).
    assert!(v("fig11.out.amp_last") < 0.9 * v("fig11.vacuum_out.amp_last"));
    assert!(v("fig11.in.amp_last") < 0.75 * v("fig11.vacuum_in.amp_last"));
    assert!(v("fig10.still.f_v") < v("fig10.vacuum.f_v"));
    assert!(v("fig10.current.w_max") > 1e-3 && v("fig10.still.w_max") == 0.0);
    // Fig. 13: the retuned linear run grows, the underwater one decays, the non-linear
    // one stays bounded.
    assert!(v("fig13.lin_tuned.last") > 1.4 * v("fig13.lin_tuned.first"));
    assert!(v("fig13.water.last") < 0.5 * 0.005);
    assert!(v("fig13.nl.max") < 1.5 * 0.005);
}

#[test]
fn marked_numbers_parse() {
    let m = marked_numbers("a 9.23 Hz<!--k1--> and (0.5<!-- k2 --> | 3 mm <!--k3-->");
    let want = [("9.23", "Hz", "k1"), ("0.5", "", "k2"), ("3", "mm", "k3")];
    assert_eq!(m.len(), 3);
    for ((n, u, k), (wn, wu, wk)) in m.iter().zip(want) {
        assert_eq!((n.as_str(), u.as_str(), k.as_str()), (wn, wu, wk));
    }
}
