//! Comparing the same case computed by several methods: per channel, the largest
//! difference between each pair, that difference relative to the channel's amplitude,
//! and each result's dominant frequency (where it oscillates); per method, the cost.
//! Channels that are zero in every result are left out.

use crate::config::{Case, Method};
use crate::output::{Channel, ProbeTable, Status, Summary, PROBES_CSV};
use crate::run::{run_case, RunError, RunOptions, RunReport};
use crate::signal::{amplitude, dominant_frequency, max_abs_diff, oscillates, uniform_len};
use serde::{Deserialize, Serialize};
use std::fmt::Write;
use std::path::Path;

/// One method's run of `case` into `dir`, for a comparison: the run's report (a failed run
/// keeps its samples; its reason comes back beside the report) and the probes it wrote.
pub fn run_method(
    case: &Case,
    method: Method,
    dir: &Path,
    options: &RunOptions,
) -> Result<(RunReport, Option<String>, ProbeTable), RunError> {
    let mut c = case.clone();
    crate::case::method_choice::apply(&mut c, Some(method));
    let (report, failure) = match run_case(&c, dir, options) {
        Ok(r) => (r, None),
        Err(RunError::Failed { report, reason }) => (*report, Some(reason)),
        Err(e) => return Err(e),
    };
    let csv = dir.join(PROBES_CSV);
    let table = ProbeTable::read(&csv).map_err(|source| RunError::Io {
        what: csv.display().to_string(),
        source,
    })?;
    Ok((report, failure, table))
}

/// One method's result and cost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodResult {
    pub method: String,
    pub status: Status,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    pub t_reached: f64,
    pub wall_seconds: f64,
    pub steps: u64,
    pub rhs_evals: u64,
    pub residual_evals: u64,
    pub jacobian_evals: u64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairDiff {
    pub a: String,
    pub b: String,
    pub max_abs_diff: f64,
    /// `max_abs_diff / amplitude` (absent when the amplitude is zero).
    pub relative: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChannelComparison {
    pub channel: String,
    /// `max |x|` of the first method's result.
    pub amplitude: f64,
    pub pairs: Vec<PairDiff>,
    /// Dominant frequency [Hz] per method, in method order (`None`: a signal that does not
    /// oscillate about its trend, [`oscillates`]).
    pub frequency_hz: Vec<Option<f64>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    pub title: String,
    pub methods: Vec<MethodResult>,
    /// Samples compared (the common leading part of all results).
    pub samples: usize,
    pub t_compared: f64,
    pub channels: Vec<ChannelComparison>,
}

impl Comparison {
    /// Compare the results of several methods on one case (`(summary, table)` each).
    pub fn new(title: &str, runs: &[(Summary, ProbeTable)]) -> Self {
        let methods = runs
            .iter()
            .map(|(s, _)| MethodResult {
                method: s.method.clone(),
                status: s.status,
                reason: s.reason.clone(),
                t_reached: s.t_reached,
                wall_seconds: s.wall_seconds,
                steps: s.stats.steps,
                rhs_evals: s.stats.rhs_evals,
                residual_evals: s.stats.residual_evals,
                jacobian_evals: s.stats.jacobian_evals,
            })
            .collect();
        let samples = runs.iter().map(|(_, t)| t.rows()).min().unwrap_or(0);
        let t_compared = runs
            .first()
            .and_then(|(_, t)| t.time().get(samples.wrapping_sub(1)).copied())
            .unwrap_or(0.0);
        let mut channels = Vec::new();
        if let Some((_, first)) = runs.first() {
            let uniform = uniform_len(&first.time()[..samples]);
            let dt = if uniform >= 2 {
                first.time()[1] - first.time()[0]
            } else {
                0.0
            };
            // Every column but the time and the prescribed length.
            let compared = first
                .names
                .iter()
                .filter(|n| !matches!(Channel::parse(n), Channel::Time | Channel::Length));
            for name in compared {
                let cols: Vec<&[f64]> = runs
                    .iter()
                    .filter_map(|(_, t)| t.column(name).map(|c| &c[..samples]))
                    .collect();
                if cols.len() != runs.len() || cols.iter().all(|c| c.iter().all(|&v| v == 0.0)) {
                    continue;
                }
                let amp = amplitude(cols[0]);
                let mut pairs = Vec::new();
                for i in 0..runs.len() {
                    for j in i + 1..runs.len() {
                        let d = max_abs_diff(cols[i], cols[j]);
                        pairs.push(PairDiff {
                            a: runs[i].0.method.clone(),
                            b: runs[j].0.method.clone(),
                            max_abs_diff: d,
                            relative: (amp > 0.0).then(|| d / amp),
                        });
                    }
                }
                channels.push(ChannelComparison {
                    channel: name.clone(),
                    amplitude: amp,
                    pairs,
                    frequency_hz: cols
                        .iter()
                        .map(|c| {
                            let c = &c[..uniform];
                            oscillates(c).then(|| dominant_frequency(c, dt)).flatten()
                        })
                        .collect(),
                });
            }
        }
        Self {
            title: title.to_string(),
            methods,
            samples,
            t_compared,
            channels,
        }
    }

    /// The displacement channel (`u@`, `v@`, `w@`) with the largest difference between any
    /// pair relative to its amplitude; the energy only when no displacement differs.
    /// (Energy is a derived quantity dominated by the static strain energy of a stiff
    /// cable; the displacements are what a user compares.)
    pub fn worst_channel(&self) -> Option<&ChannelComparison> {
        let worst = |c: &ChannelComparison| {
            c.pairs
                .iter()
                .filter_map(|p| p.relative)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let is_displacement = |c: &&ChannelComparison| Channel::parse(&c.channel).is_displacement();
        let pick = |displacements: bool| {
            self.channels
                .iter()
                .filter(|c| is_displacement(c) == displacements)
                .map(|c| (c, worst(c)))
                .filter(|(_, w)| w.is_finite())
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(c, _)| c)
        };
        pick(true).or_else(|| pick(false))
    }

    /// The plain-text tables printed by `drumline compare`.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: {} samples compared up to t = {} s",
            self.title, self.samples, self.t_compared
        );
        let _ = writeln!(
            s,
            "\n{:<8} {:>8} {:>12} {:>10} {:>12} {:>12} {:>10}",
            "method", "status", "wall [s]", "steps", "rhs evals", "res evals", "jac evals"
        );
        for m in &self.methods {
            let _ = writeln!(
                s,
                "{:<8} {:>8} {:>12.4} {:>10} {:>12} {:>12} {:>10}",
                m.method,
                match m.status {
                    Status::Ok => "ok",
                    Status::Failed => "FAILED",
                    Status::Interrupted => "STOPPED",
                    Status::Running => "RUNNING",
                },
                m.wall_seconds,
                m.steps,
                m.rhs_evals,
                m.residual_evals,
                m.jacobian_evals
            );
        }
        let freq_heads: String = self
            .methods
            .iter()
            .map(|m| format!(" {:>13}", format!("f {} [Hz]", m.method)))
            .collect();
        let _ = writeln!(
            s,
            "\n{:<14} {:<14} {:>12} {:>12} {:>12}{freq_heads}",
            "channel", "pair", "amplitude", "max |diff|", "relative"
        );
        for c in &self.channels {
            let freqs: String = c
                .frequency_hz
                .iter()
                .map(|f| match f {
                    Some(f) => format!(" {f:>13.6}"),
                    None => format!(" {:>13}", "-"),
                })
                .collect();
            for (k, p) in c.pairs.iter().enumerate() {
                let rel = p
                    .relative
                    .map_or_else(|| "-".to_string(), |r| format!("{r:.3e}"));
                let label = format!("{} [{}]", c.channel, Channel::parse(&c.channel).unit());
                let _ = writeln!(
                    s,
                    "{:<14} {:<14} {:>12.4e} {:>12.4e} {:>12}{}",
                    if k == 0 { label.as_str() } else { "" },
                    format!("{}-{}", p.a, p.b),
                    c.amplitude,
                    p.max_abs_diff,
                    rel,
                    if k == 0 { freqs.as_str() } else { "" }
                );
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn comparison_of_two_tables() {
        let mk = |method: &str, eps: f64| {
            let mut text = String::from("t,l,energy,u@m,v@m,w@m\n");
            for k in 0..200 {
                let t = k as f64 * 0.01;
                let v = (2.0 * PI * 2.0 * t).sin() + eps;
                let _ = writeln!(text, "{t},1,5,0,{v},0");
            }
            let summary = Summary {
                title: "t".into(),
                drumline_version: "0".into(),
                source_commit: String::new(),
                method: method.into(),
                method_reason: None,
                status: Status::Ok,
                reason: None,
                t_end: 1.99,
                t_reached: 1.99,
                samples: 200,
                elements: 4,
                unknowns: 6,
                mesh_changes: Vec::new(),
                stats: Default::default(),
                tension_statistics: None,
                warnings: Vec::new(),
                wall_seconds: 0.0,
                seabed: None,
                columns: Default::default(),
                case: None,
            };
            (summary, ProbeTable::parse(&text).unwrap())
        };
        let c = Comparison::new("t", &[mk("cvode", 0.0), mk("rk45", 1e-3)]);
        let v = c.channels.iter().find(|c| c.channel == "v@m").unwrap();
        assert!((v.pairs[0].max_abs_diff - 1e-3).abs() < 1e-12);
        // The sampled peak is within dt/2 of the true one: 1 - cos(2 pi f dt/2) below 1.
        let bound = 1.0 - (PI * 2.0 * 0.01).cos();
        assert!(
            v.amplitude <= 1.0 && 1.0 - v.amplitude <= bound,
            "{}",
            v.amplitude
        );
        // 200 samples at 10 ms: resolution 0.5 Hz, half a bin 0.25 Hz.
        for f in &v.frequency_hz {
            assert!((f.unwrap() - 2.0).abs() <= 0.25);
        }
        // u@m and w@m are zero in both: left out. The energy is constant: no frequency.
        assert!(c
            .channels
            .iter()
            .all(|c| c.channel != "u@m" && c.channel != "w@m"));
        let energy = c.channels.iter().find(|c| c.channel == "energy").unwrap();
        assert_eq!(energy.frequency_hz, vec![None, None]);
        assert_eq!(c.worst_channel().unwrap().channel, "v@m");
        // Identical results: no displacement differs, the energy is the fallback.
        let same = Comparison::new("t", &[mk("cvode", 0.0), mk("ida", 0.0)]);
        assert_eq!(same.worst_channel().unwrap().channel, "v@m");
        assert_eq!(same.channels[0].pairs[0].max_abs_diff, 0.0);
        let table = c.table();
        assert!(table.contains("cvode-rk45"), "{table}");
        assert!(
            table.contains("v@m [m]") && table.contains("energy [J]"),
            "{table}"
        );
    }
}
