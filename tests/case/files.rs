//! Every case file under `cases/` is accepted, builds a model, and gives a finite
//! right-hand side at t = 0.

use drumline::case::load;
use drumline::config::{Dimension, Motion};
use drumline::model::CableModel;
use drumline::problem::FirstOrderSystem;
use std::path::{Path, PathBuf};

fn case_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            case_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "toml") {
            out.push(path);
        }
    }
}

fn all_cases() -> Vec<PathBuf> {
    let mut files = Vec::new();
    case_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("cases"),
        &mut files,
    );
    files.sort();
    files
}

fn first_rhs_is_finite(path: &Path, overrides: &[String]) {
    let case = load(path, overrides).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let model = CableModel::new(&case).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut system = FirstOrderSystem::new(&model);
    let y = model.initial_state();
    let mut ydot = vec![0.0; y.len()];
    system
        .rhs(0.0, &y, &mut ydot)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(ydot.iter().all(|v| v.is_finite()), "{}", path.display());
}

#[test]
fn every_case_file_parses_and_builds_a_model() {
    let files = all_cases();
    // 26 paper cases (Figs. 3-13) and 8 stiff ones.
    assert!(files.len() >= 34, "{} case files", files.len());
    for path in &files {
        first_rhs_is_finite(path, &[]);
    }
}

#[test]
fn fig3_runs_at_every_element_count_of_the_figure() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper/fig03_convergence.toml");
    for n in [4, 8, 16, 32] {
        first_rhs_is_finite(&path, &[format!("model.elements={n}")]);
    }
}

#[test]
fn paper_cases_carry_the_paper_data() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper");
    for path in all_cases().iter().filter(|p| p.starts_with(&root)) {
        let c = load(path, &[]).unwrap();
        let name = path.display();
        assert_eq!(c.cable.length, 0.5, "{name}");
        assert_eq!(c.cable.mass_per_length, 1.0, "{name}");
        assert_eq!(c.cable.axial_stiffness, 1.0e4, "{name}");
        assert_eq!(c.model.elements, 16, "{name}");
        if let Some(f) = &c.fluid {
            assert_eq!((f.density, f.viscosity), (1025.0, 1.08e-3), "{name}");
            assert_eq!(c.cable.diameter, Some(0.01), "{name}");
        }
    }
    let fig13 = load(&root.join("fig13_linear.toml"), &[]).unwrap();
    assert_eq!(fig13.model.dimension, Dimension::One);
    let Motion::Sinusoidal { omega, .. } = fig13.motion else {
        panic!()
    };
    // omega = 2 Omega, Omega = 2 pi / (0.1 s) to 1.2 % (Hbar = 102.45 N, not 100 N).
    assert!(
        (omega / (2.0 * 20.0 * std::f64::consts::PI) - 1.0).abs() < 0.013,
        "{omega}"
    );
}
