//! Comparing the same case computed by several methods: per channel, the largest
//! difference between each pair, that difference relative to the channel's amplitude,
//! and each result's dominant frequency; per method, the cost.

use crate::config::{Case, Method};
use crate::output::{Channel, ProbeTable, Status, Summary, PROBES_CSV};
use crate::run::{run_case, RunError, RunOptions, RunReport};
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
    c.solver.method = method;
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

/// `max_k |a_k - b_k|` over the common length; NaN if any difference is NaN.
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m: f64, (x, y)| {
        let d = (x - y).abs();
        if d.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(d)
        }
    })
}

/// `max_k |a_k|`.
pub fn amplitude(a: &[f64]) -> f64 {
    a.iter().fold(0.0, |m: f64, x| m.max(x.abs()))
}

/// How many leading samples of `t` are uniformly spaced (the last sample of a run is
/// clipped to `t_end` and may be closer to its predecessor).
pub fn uniform_len(t: &[f64]) -> usize {
    if t.len() < 3 {
        return t.len();
    }
    let dt = t[1] - t[0];
    let mut n = 2;
    while n < t.len() && ((t[n] - t[n - 1]) - dt).abs() <= 1e-6 * dt {
        n += 1;
    }
    n
}

/// The dominant frequency [Hz] of `x` sampled every `dt` seconds: the peak of the
/// magnitude of the DFT of the mean-removed signal (zero-padded to a power of two, which
/// only samples the same spectrum more finely), refined by a parabola through the peak bin
/// and its neighbours. `None` for a constant or too short signal.
///
/// Accuracy: the peak bin alone is within half a padded bin `1/(2 M dt) <= 1/(2 N dt)` of
/// the spectral maximum; the parabola reduces that further for a clean tone.
pub fn dominant_frequency(x: &[f64], dt: f64) -> Option<f64> {
    let n = x.len();
    if n < 4 || dt.is_nan() || dt <= 0.0 {
        return None;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    if x.iter().all(|&v| v == x[0]) || !mean.is_finite() {
        return None;
    }
    let m = n.next_power_of_two();
    let mag = padded_spectrum_magnitude(x, mean, m);
    // Skip the mean bin (zero up to round-off after removing the mean).
    let (k, &peak) = mag
        .iter()
        .enumerate()
        .skip(1)
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    if peak.is_nan() || peak <= 0.0 {
        return None;
    }
    let delta = if k + 1 < mag.len() {
        let (a, b, c) = (mag[k - 1], peak, mag[k + 1]);
        let den = a - 2.0 * b + c;
        if den < 0.0 {
            (0.5 * (a - c) / den).clamp(-0.5, 0.5)
        } else {
            0.0
        }
    } else {
        0.0
    };
    Some((k as f64 + delta) / (m as f64 * dt))
}

/// `|X_k|`, `k = 0..=m/2`, of `x - mean` zero-padded to `m` (a power of two) samples,
/// `X_k = sum x_j e^{-2 pi i jk/m}` (the signal is real: the other half is the conjugate).
fn padded_spectrum_magnitude(x: &[f64], mean: f64, m: usize) -> Vec<f64> {
    use rustfft::{num_complex::Complex, Fft};
    let mut signal: Vec<Complex<f64>> = x.iter().map(|v| Complex::new(v - mean, 0.0)).collect();
    signal.resize(m, Complex::new(0.0, 0.0));
    rustfft::algorithm::Radix4::new(m, rustfft::FftDirection::Forward).process(&mut signal);
    signal[..=m / 2].iter().map(|c| c.re.hypot(c.im)).collect()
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
    /// Dominant frequency [Hz] per method, in method order (`None`: constant signal).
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
                if cols.len() != runs.len() {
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
                        .map(|c| dominant_frequency(&c[..uniform], dt))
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
                let _ = writeln!(
                    s,
                    "{:<14} {:<14} {:>12.4e} {:>12.4e} {:>12}{}",
                    if k == 0 { c.channel.as_str() } else { "" },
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
    fn dominant_frequency_of_a_sine_within_resolution() {
        // N = 1000 samples at dt = 1 ms: DFT resolution 1/(N dt) = 1 Hz. The estimate must
        // be within half a bin, 0.5 Hz, whatever the frequency's position between bins;
        // an offset and a phase must not matter.
        let (n, dt) = (1000, 1e-3);
        for f in [7.3, 10.0, 49.77, 123.5] {
            let x: Vec<f64> = (0..n)
                .map(|k| 3.0 + 0.2 * (2.0 * PI * f * k as f64 * dt + 0.7).sin())
                .collect();
            let est = dominant_frequency(&x, dt).unwrap();
            assert!((est - f).abs() <= 0.5 / (n as f64 * dt), "f = {f}: {est}");
        }
        // Exactly periodic in a power-of-two record: the tone is on a bin, no leakage,
        // the parabola stays on it.
        let x: Vec<f64> = (0..1024)
            .map(|k| (2.0 * PI * 16.0 * k as f64 / 1024.0).cos())
            .collect();
        let est = dominant_frequency(&x, 1.0 / 1024.0).unwrap();
        assert!((est - 16.0).abs() < 1e-9, "{est}");
    }

    #[test]
    fn the_stronger_of_two_tones_wins() {
        let dt = 1e-3;
        let x: Vec<f64> = (0..2000)
            .map(|k| {
                let t = k as f64 * dt;
                0.3 * (2.0 * PI * 5.0 * t).sin() + 1.0 * (2.0 * PI * 70.0 * t).sin()
            })
            .collect();
        let est = dominant_frequency(&x, dt).unwrap();
        assert!((est - 70.0).abs() <= 0.5 / (2000.0 * dt), "{est}");
    }

    #[test]
    fn constant_signals_have_no_frequency() {
        assert_eq!(dominant_frequency(&[2.0; 64], 0.1), None);
        assert_eq!(dominant_frequency(&[0.0, 1.0], 0.1), None);
    }

    #[test]
    fn spectrum_matches_a_direct_dft() {
        // 13 samples padded to 16: the zero padding is part of the transform.
        let x: Vec<f64> = (0..13).map(|k| ((k * k) % 7) as f64 - 2.5).collect();
        let mean = x.iter().sum::<f64>() / 13.0;
        let mag = padded_spectrum_magnitude(&x, mean, 16);
        assert_eq!(mag.len(), 9);
        for (k, got) in mag.iter().enumerate() {
            let (mut a, mut b) = (0.0, 0.0);
            for (j, v) in x.iter().enumerate() {
                let ang = -2.0 * PI * (j * k) as f64 / 16.0;
                a += (v - mean) * ang.cos();
                b += (v - mean) * ang.sin();
            }
            // 13 terms of size <= 4.5: round-off well below 1e-12.
            assert!((got - a.hypot(b)).abs() < 1e-12, "bin {k}");
        }
    }

    #[test]
    fn a_sampled_cosine_has_its_amplitude_on_its_bin() {
        // A cos(2 pi 5 j/64) over 64 samples: |X_5| = A m/2, every other bin ~ 0.
        let x: Vec<f64> = (0..64)
            .map(|j| 1.5 * (2.0 * PI * 5.0 * j as f64 / 64.0).cos())
            .collect();
        let mag = padded_spectrum_magnitude(&x, 0.0, 64);
        for (k, v) in mag.iter().enumerate() {
            let want = if k == 5 { 1.5 * 32.0 } else { 0.0 };
            assert!((v - want).abs() < 1e-12, "bin {k}: {v}");
        }
    }

    #[test]
    fn max_diff_and_amplitude() {
        assert_eq!(max_abs_diff(&[1.0, 2.0, 3.0], &[1.0, 2.5, 2.0, 9.0]), 1.0);
        assert!(max_abs_diff(&[1.0, f64::NAN], &[1.0, 1.0]).is_nan());
        assert_eq!(amplitude(&[0.5, -2.0, 1.0]), 2.0);
        assert_eq!(uniform_len(&[0.0, 0.1, 0.2, 0.3, 0.35]), 4);
    }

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
                status: Status::Ok,
                reason: None,
                t_end: 1.99,
                t_reached: 1.99,
                samples: 200,
                elements: 4,
                unknowns: 6,
                stats: Default::default(),
                wall_seconds: 0.0,
                columns: Default::default(),
                case: None,
                tension_statistics: None,
                warnings: Vec::new(),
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
        let u = c.channels.iter().find(|c| c.channel == "u@m").unwrap();
        assert_eq!(u.pairs[0].relative, None);
        assert_eq!(c.worst_channel().unwrap().channel, "v@m");
        // Identical results: no displacement differs, the energy is the fallback.
        let same = Comparison::new("t", &[mk("cvode", 0.0), mk("ida", 0.0)]);
        assert_eq!(same.worst_channel().unwrap().channel, "v@m");
        assert_eq!(same.channels[0].pairs[0].max_abs_diff, 0.0);
        let table = c.table();
        assert!(table.contains("cvode-rk45"), "{table}");
    }
}
