//! Shared by the integration tests that run the `drumline` executable (`cli`): a tiny
//! case, writing a case file, running the binary and reading its output.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{self, Command};

/// A small, cheap case: 1-D taut string (H = 100 N, rho = 1 kg/m, l = 0.5 m, first
/// transverse period 0.1 s), 4 elements, 0.01 s sampled every 1 ms (11 rows).
pub const TINY: &str = r#"
title = "tiny string"
[cable]
length = 0.5
mass_per_length = 1.0
axial_stiffness = 1.0e4
[end]
condition = "fixed"
mass = 10.194
[tension]
model = "constant"
value = 100.0
[motion]
law = "fixed"
[model]
dimension = 1
strain = "linear"
elements = 4
[initial]
v = { shape = "sine", amplitude = 0.005 }
[solver]
method = "rk45"
rtol = 1e-8
atol = 1e-10
t_end = 0.01
[output]
interval = 1e-3
probes = [0.25, 0.5, 1.0]
"#;

pub fn write_case(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

pub fn drumline(args: &[&str], cwd: &Path) -> process::Output {
    Command::new(env!("CARGO_BIN_EXE_drumline"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("drumline runs")
}

pub fn stderr(o: &process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The names of the `*.tmp` files in `dir`, sorted.
pub fn temporaries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    names.sort();
    names
}
