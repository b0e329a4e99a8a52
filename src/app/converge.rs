//! `drumline converge`: a mesh-convergence study of any case (the paper's Fig. 3): per channel the
//! frequencies, differences and observed orders across meshes (docs/verification.md).

use crate::batch::{self, Done, Job};
use drumline::config::{Case, MethodSetting};
use drumline::exit::Failure;
use drumline::plot::Dash;
use drumline::plot::{Figure, Panel, Series};
use drumline::signal::{amplitude, frequencies_hz, max_abs_diff, uniform_len};
use serde::{Deserialize, Serialize};
use std::fmt::Write;
use std::path::Path;

/// The study of one probe channel across the meshes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct ChannelConvergence {
    /// The channel (`v@0.5`).
    pub channel: String,
    /// `max |x|` on the finest mesh.
    pub amplitude: f64,
    /// Dominant frequency [Hz] per mesh (`None`: no oscillation about the trend).
    pub frequency_hz: Vec<Option<f64>>,
    /// `max |x_n - x_finest|` per mesh (0 for the finest).
    pub diff_from_finest: Vec<f64>,
    /// `diff_from_finest / amplitude`.
    pub relative: Vec<Option<f64>>,
    /// `max |x_i - x_{i+1}|`, one fewer than the meshes.
    pub successive_diff: Vec<f64>,
    /// Observed order from successive differences, two fewer than the meshes.
    pub observed_order: Vec<Option<f64>>,
}

/// A convergence study, `convergence.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Convergence {
    /// The case's title.
    pub title: String,
    /// The method of the finest mesh's run.
    pub method: String,
    /// The numbers of elements, coarsest first.
    pub elements: Vec<usize>,
    /// Samples compared (the common leading part of all runs).
    pub samples: usize,
    /// The last time compared [s].
    pub t_compared: f64,
    /// Every probe channel that is not identically zero.
    pub channels: Vec<ChannelConvergence>,
    /// Runs that failed (their samples up to the failure are compared).
    pub failed: Vec<String>,
}

/// Check and sort the element counts (at least two distinct, each at least 1; the case
/// reader refuses 1 where the lower end does not move).
pub(crate) fn element_list(elements: &[usize]) -> Result<Vec<usize>, Failure> {
    let mut e = elements.to_vec();
    e.sort_unstable();
    e.dedup();
    if e.len() < 2 {
        return Err(Failure::bad_input(
            "--elements needs at least two different numbers, e.g. 4,8,16,32,64",
        ));
    }
    if e[0] < 1 {
        return Err(Failure::bad_input(format!(
            "--elements: {} is too few (model.elements >= 1)",
            e[0]
        )));
    }
    Ok(e)
}

/// The case file `path` with its `overrides` on a mesh of `elements` elements, run by
/// `method` if one is given (else the case's own): one mesh of a study.
pub(crate) fn case_on_mesh(
    path: &Path,
    overrides: &[String],
    elements: usize,
    method: Option<MethodSetting>,
) -> Result<Case, Failure> {
    let mut set = overrides.to_vec();
    set.push(format!("model.elements={elements}"));
    let mut case =
        drumline::case::load(path, &set).map_err(|e| Failure::bad_input(e.to_string()))?;
    if let Some(m) = method {
        case = drumline::estimate::settings::with_method(&case, m.method())
            .map_err(|e| Failure::bad_input(e.to_string()))?;
    }
    Ok(case)
}

/// Run `load(n)` for every `n` into `out/n<N>/` and study the results.
pub(crate) fn study(
    elements: &[usize],
    load: impl Fn(usize) -> Result<Case, Failure>,
    out: &Path,
    progress: bool,
) -> Result<(Convergence, Vec<Done>), Failure> {
    let elements = element_list(elements)?;
    let jobs: Vec<Job> = elements
        .iter()
        .map(|&n| {
            Ok(Job {
                name: format!("n{n}"),
                case: load(n)?,
                dir: out.join(format!("n{n}")),
            })
        })
        .collect::<Result<_, Failure>>()?;
    let done: Vec<Done> = batch::run_all(&jobs, progress)
        .into_iter()
        .collect::<Result<_, _>>()?;
    let title = jobs[0].case.title.clone();
    Ok((analyse(&title, &elements, &done), done))
}

/// The study of finished runs, coarsest first.
pub(crate) fn analyse(title: &str, elements: &[usize], runs: &[Done]) -> Convergence {
    let samples = runs.iter().map(|d| d.table.rows()).min().unwrap_or(0);
    let finest = runs.last().expect("at least two runs");
    let t = &finest.table.time()[..samples];
    let uniform = uniform_len(t);
    let dt = if uniform >= 2 { t[1] - t[0] } else { 0.0 };
    let mut channels = Vec::new();
    for name in finest.table.names.iter().filter(|n| n.contains('@')) {
        let cols: Vec<&[f64]> = runs
            .iter()
            .filter_map(|d| d.table.column(name).map(|c| &c[..samples]))
            .collect();
        if cols.len() != runs.len() || cols.iter().all(|c| c.iter().all(|&v| v == 0.0)) {
            continue;
        }
        let fine = cols[cols.len() - 1];
        let amp = amplitude(fine);
        let diff_from_finest: Vec<f64> = cols.iter().map(|c| max_abs_diff(c, fine)).collect();
        let successive_diff: Vec<f64> = cols.windows(2).map(|w| max_abs_diff(w[0], w[1])).collect();
        let observed_order = (0..successive_diff.len().saturating_sub(1))
            .map(|i| {
                let (a, b) = (successive_diff[i], successive_diff[i + 1]);
                let r = elements[i + 2] as f64 / elements[i + 1] as f64;
                let r0 = elements[i + 1] as f64 / elements[i] as f64;
                // Equal ratios (the usual doubling) give ln(a/b)/ln(r); for unequal
                // ratios this is still the order of a pure power law when r = r0.
                (a > 0.0 && b > 0.0 && (r - r0).abs() < 1e-12).then(|| (a / b).ln() / r.ln())
            })
            .collect();
        channels.push(ChannelConvergence {
            channel: name.clone(),
            amplitude: amp,
            frequency_hz: frequencies_hz(&cols, uniform, dt),
            relative: diff_from_finest
                .iter()
                .map(|d| (amp > 0.0).then(|| d / amp))
                .collect(),
            diff_from_finest,
            successive_diff,
            observed_order,
        });
    }
    Convergence {
        title: title.to_string(),
        method: finest.summary.method.clone(),
        elements: elements.to_vec(),
        samples,
        t_compared: t.last().copied().unwrap_or(0.0),
        channels,
        failed: runs
            .iter()
            .filter_map(|d| {
                d.summary
                    .reason
                    .as_ref()
                    .map(|r| format!("{}: {r}", d.name))
            })
            .collect(),
    }
}

impl Convergence {
    /// The table printed by `drumline converge`.
    pub(crate) fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{} ({}): {} samples compared up to t = {} s",
            self.title, self.method, self.samples, self.t_compared
        );
        for c in &self.channels {
            let _ = writeln!(
                s,
                "\n{} (amplitude {:.4e} {} on n = {})",
                c.channel,
                c.amplitude,
                drumline::output::Channel::parse(&c.channel).unit(),
                self.elements.last().unwrap_or(&0)
            );
            let _ = writeln!(
                s,
                "{:>6} {:>14} {:>16} {:>12} {:>14} {:>8}",
                "n", "f [Hz]", "max|x - x_fine|", "relative", "max|x - x_next|", "order"
            );
            for (i, n) in self.elements.iter().enumerate() {
                let f = c.frequency_hz[i].map_or("-".into(), |f| format!("{f:.6}"));
                let rel = c.relative[i].map_or("-".into(), |r| format!("{r:.3e}"));
                let next = c
                    .successive_diff
                    .get(i)
                    .map_or("-".into(), |d| format!("{d:.4e}"));
                let order = c
                    .observed_order
                    .get(i)
                    .copied()
                    .flatten()
                    .map_or("-".into(), |p| format!("{p:.2}"));
                let _ = writeln!(
                    s,
                    "{n:>6} {f:>14} {:>16.4e} {rel:>12} {next:>14} {order:>8}",
                    c.diff_from_finest[i]
                );
            }
        }
        for f in &self.failed {
            let _ = writeln!(s, "FAILED {f}");
        }
        s
    }

    /// The overlay plot: one panel per channel, finest mesh solid, coarser ones dashed,
    /// dash-dotted, dotted in turn.
    pub(crate) fn plot(&self, runs: &[Done]) -> String {
        const STYLES: [Dash; 3] = [Dash::Dashed, Dash::DashDot, Dash::Dotted];
        let panels = self
            .channels
            .iter()
            .map(|c| {
                let series = runs
                    .iter()
                    .enumerate()
                    .rev()
                    .filter_map(|(i, d)| {
                        let y = d.table.column(&c.channel)?;
                        let k = runs.len() - 1 - i;
                        let style = if k == 0 {
                            Dash::Solid
                        } else {
                            STYLES[(k - 1) % STYLES.len()]
                        };
                        let label = format!("n = {}", self.elements[i]);
                        let t = &d.table.time()[..self.samples];
                        Some(Series::new(label, t, y[..self.samples].to_vec(), k).dashed(style))
                    })
                    .collect();
                let unit = drumline::output::Channel::parse(&c.channel).unit();
                Panel::new(c.channel.clone(), unit, series)
            })
            .collect();
        let fig = Figure {
            title: self.title.clone(),
            subtitle: format!("element convergence ({})", self.method),
            panels,
        };
        drumline::plot::render(&fig)
    }
}
