//! Work-precision diagrams: each method at each relative tolerance against one tight cached
//! reference, error against cost (`drumline compare --rtols`; docs/methods.md).

use crate::compare::{
    at_tolerance, error_channels, reference_run, MethodErrors, Reference, ReferenceSpec,
    TIGHTEST_REFERENCE_RTOL,
};
use crate::config::{Case, Method};
use crate::output::{ProbeTable, Status};
use crate::plot::{Axes, Figure, Marker, Panel, Scale, Series};
use crate::run::{run_in_memory, RunError, RunOptions};
use crate::solver::integrator_for;
use serde::Serialize;
use std::fmt::Write;
use std::path::Path;

/// `work_precision.csv`: one row per method and tolerance.
pub(crate) const WORK_PRECISION_CSV: &str = "work_precision.csv";
/// `work_precision.svg`: error against cost, log-log.
pub(crate) const WORK_PRECISION_SVG: &str = "work_precision.svg";
/// `work_precision.png`: the same, rasterised.
pub(crate) const WORK_PRECISION_PNG: &str = "work_precision.png";
/// `work_precision_evaluations.svg`: error against the evaluations, log-log.
pub(crate) const EVALUATIONS_SVG: &str = "work_precision_evaluations.svg";
/// `work_precision_evaluations.png`: the same, rasterised.
pub(crate) const EVALUATIONS_PNG: &str = "work_precision_evaluations.png";
/// `work_precision.json`: everything the CSV holds, and the reference check.
pub(crate) const WORK_PRECISION_JSON: &str = "work_precision.json";

/// Height [px] of a diagram's plotting area: about a decade per 70 px over the five or
/// six decades a diagram spans on each axis.
const DIAGRAM_HEIGHT: f64 = 420.0;

/// Width [px] of [`WORK_PRECISION_PNG`] (as the convergence study's).
pub(crate) const PNG_WIDTH: u32 = 1000;

/// The convergence check of the reference runs this much tighter than the reference.
pub(crate) const CHECK_TIGHTENING: f64 = 0.1;

/// Without `--reference`: RK45 (no linear algebra whose convergence could hide an error)
/// this many times tighter than the tightest tolerance asked.
pub(crate) const DEFAULT_REFERENCE_MARGIN: f64 = 1e-2;

/// The check's tolerance for a reference at `rtol`, rounded to 12 digits (`1e-10 * 0.1`
/// is `1.0000000000000001e-11` in binary; the directory and the report say `1e-11`).
pub(crate) fn check_rtol(rtol: f64) -> f64 {
    let r = rtol * CHECK_TIGHTENING;
    format!("{r:.12e}").parse().unwrap_or(r)
}

/// What to measure. The error of a run is the largest over the chosen channels of its
/// maximum absolute difference from the reference relative to the channel's range in the
/// reference (`crate::compare::MethodErrors`); the cost is the median wall time of `reps`
/// runs and the number of right-hand-side plus residual evaluations (the same in every
/// repetition: the integration is deterministic). The reference's own convergence is
/// checked against one [`CHECK_TIGHTENING`] times tighter, so that a reader knows down to
/// which error the diagram means anything.
#[derive(Debug, Clone)]
pub(crate) struct Settings {
    /// The methods compared (at least one).
    pub methods: Vec<Method>,
    /// The relative tolerances (at least one, each in (0, 1)).
    pub rtols: Vec<f64>,
    /// The reference; `None`: RK45 at [`DEFAULT_REFERENCE_MARGIN`] times the tightest rtol.
    pub reference: Option<ReferenceSpec>,
    /// Timed repetitions of each run (the median is reported).
    pub reps: usize,
    /// The channels measured (empty: the default of [`error_channels`]).
    pub channels: Vec<String>,
}

impl Settings {
    /// Refuse settings that cannot give a diagram, before any run; the message names the
    /// option (`--rtols`, `--reference`, `--reps`).
    pub(crate) fn check(&self) -> Result<(), String> {
        if self.rtols.is_empty() {
            return Err("--rtols: give at least one relative tolerance, e.g. 1e-4,1e-6".into());
        }
        for &r in &self.rtols {
            if !(r > 0.0 && r < 1.0) {
                return Err(format!(
                    "--rtols: {r} is not a relative tolerance (each must be in (0, 1))"
                ));
            }
            if r < f64::EPSILON {
                return Err(format!(
                    "--rtols: {r:e} is below the machine epsilon {:e}",
                    f64::EPSILON
                ));
            }
        }
        for (i, r) in self.rtols.iter().enumerate() {
            if self.rtols[..i].contains(r) {
                return Err(format!("--rtols: {r:e} given twice"));
            }
        }
        for (i, m) in self.methods.iter().enumerate() {
            if self.methods[..i].contains(m) {
                return Err(format!("--methods: `{}` given twice", m.name()));
            }
        }
        if self.methods.is_empty() {
            return Err("--methods: name at least one method".into());
        }
        if self.reps == 0 {
            return Err("--reps: at least one repetition".into());
        }
        let tightest = self.tightest();
        if let Some(ReferenceSpec { rtol: Some(r), .. }) = self.reference {
            if r >= tightest {
                return Err(format!(
                    "--reference: rtol {r:e} is not tighter than the tightest of --rtols \
                     ({tightest:e}); a reference must be more accurate than what it measures"
                ));
            }
        }
        let check = check_rtol(self.reference_rtol());
        if check < TIGHTEST_REFERENCE_RTOL {
            return Err(format!(
                "--reference: its convergence check would run at rtol {check:e}, below \
                 {TIGHTEST_REFERENCE_RTOL:e}; loosen the reference or --rtols"
            ));
        }
        Ok(())
    }

    fn tightest(&self) -> f64 {
        self.rtols.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// The reference's method.
    pub(crate) fn reference_method(&self) -> Method {
        self.reference.map_or(Method::Rk45, |r| r.method)
    }

    /// The reference's relative tolerance.
    pub(crate) fn reference_rtol(&self) -> f64 {
        self.reference
            .and_then(|r| r.rtol)
            .unwrap_or_else(|| self.tightest() * DEFAULT_REFERENCE_MARGIN)
    }
}

/// One method at one tolerance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct Point {
    /// The method.
    pub method: String,
    /// Its `solver.rtol`.
    pub rtol: f64,
    /// How the run ended (a failed run's error covers what it computed).
    pub status: Status,
    /// Median wall time [s] of the repetitions.
    pub wall_seconds: f64,
    /// Accepted steps.
    pub steps: u64,
    /// Right-hand-side evaluations (RK45, CVODE, ARKODE).
    pub rhs_evals: u64,
    /// Residual evaluations (IDA).
    pub residual_evals: u64,
    /// Jacobian evaluations.
    pub jacobian_evals: u64,
    /// The largest relative error over the channels (`max |x - x_ref| / range`).
    pub error: f64,
    /// The channel of that error.
    pub worst_channel: String,
    /// The range `max - min` of the drum tension over the run [N] (from every step:
    /// `tension_statistics` of `summary.json`), where the run records it.
    pub drum_range_newtons: Option<f64>,
    /// `|range - range_ref| / range_ref`: the error of the answer of a long oscillatory run
    /// whose result is the tension's range rather than its history.
    pub drum_range_error: Option<f64>,
    /// Per channel.
    pub errors: MethodErrors,
}

impl Point {
    /// Right-hand-side plus residual evaluations: the model work of the run.
    pub(crate) fn evaluations(&self) -> u64 {
        self.rhs_evals + self.residual_evals
    }
}

/// The cost on a diagram's horizontal axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Cost {
    /// Median wall time [s].
    Wall,
    /// Right-hand-side plus residual evaluations.
    Evaluations,
}

impl Cost {
    fn of(self, p: &Point) -> f64 {
        match self {
            Cost::Wall => p.wall_seconds,
            Cost::Evaluations => p.evaluations() as f64,
        }
    }

    fn axis(self) -> &'static str {
        match self {
            Cost::Wall => "wall time, median",
            Cost::Evaluations => "RHS + residual evaluations",
        }
    }

    fn unit(self) -> &'static str {
        match self {
            Cost::Wall => "s",
            Cost::Evaluations => "1",
        }
    }
}

/// The reference and its convergence check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct ReferenceCheck {
    /// The reference's method.
    pub method: String,
    /// Its relative tolerance.
    pub rtol: f64,
    /// The check's relative tolerance ([`CHECK_TIGHTENING`] times the reference's).
    pub check_rtol: f64,
    /// The reference's largest relative difference from the check: an estimate of the
    /// reference's own error, the floor below which the diagram's errors mean nothing.
    pub error: f64,
    /// Its channel.
    pub worst_channel: String,
    /// Whether each was read from the output directory.
    pub cached: [bool; 2],
    /// The reference's drum tension range [N].
    pub drum_range_newtons: Option<f64>,
    /// Its relative difference from the check's.
    pub drum_range_error: Option<f64>,
}

/// `max - min` of the drum tension over a run, from its summary.
fn drum_range(s: &crate::output::Summary) -> Option<f64> {
    let t = s.tension_statistics.as_ref()?;
    Some(t.drum_max_N? - t.drum_min_N?)
}

/// `|x - reference| / reference` of two ranges.
fn range_error(x: Option<f64>, reference: Option<f64>) -> Option<f64> {
    let (x, r) = (x?, reference?);
    (r > 0.0).then(|| (x - r).abs() / r)
}

/// A work-precision measurement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct WorkPrecision {
    /// The case's title.
    pub title: String,
    /// The channels measured.
    pub channels: Vec<String>,
    /// The reference and its check.
    pub reference: ReferenceCheck,
    /// Method-major, tolerances in the order given.
    pub points: Vec<Point>,
}

/// The median of `x` (not empty).
fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    let n = x.len();
    if n % 2 == 1 {
        x[n / 2]
    } else {
        0.5 * (x[n / 2 - 1] + x[n / 2])
    }
}

/// Measure `case` as `settings` asks; references are cached under `out`. `options` are
/// the run options of every run (progress, stop flag); the measured runs are kept in
/// memory (no output files: disk writes are not the integrator's cost).
pub(crate) fn measure(
    case: &Case,
    settings: &Settings,
    out: &Path,
    options: &RunOptions,
) -> Result<WorkPrecision, RunError> {
    settings.check().map_err(RunError::Input)?;
    let method = settings.reference_method();
    let rtol = settings.reference_rtol();
    let reference = reference_run(case, method, rtol, out, options)?;
    let check = reference_run(case, method, check_rtol(rtol), out, options)?;
    let channels = error_channels(&reference.table, &settings.channels)
        .map_err(|e| RunError::Input(format!("--channels: {e}")))?;
    let reference_check = check_reference(&reference, &check, &channels);
    let mut points = Vec::new();
    for &m in &settings.methods {
        for &r in &settings.rtols {
            points.push(measure_point(
                case,
                m,
                r,
                settings.reps,
                &reference,
                &channels,
                options,
            )?);
        }
    }
    Ok(WorkPrecision {
        title: case.title.clone(),
        channels,
        reference: reference_check,
        points,
    })
}

fn check_reference(
    reference: &Reference,
    check: &Reference,
    channels: &[String],
) -> ReferenceCheck {
    let e = MethodErrors::new(
        &reference.summary.method,
        &check.table,
        &reference.table,
        channels,
    );
    let (worst_channel, error) = e
        .worst()
        .map_or((String::new(), f64::NAN), |(c, r)| (c.to_string(), r));
    ReferenceCheck {
        method: reference.summary.method.clone(),
        rtol: reference.rtol,
        check_rtol: check.rtol,
        error,
        worst_channel,
        cached: [reference.cached, check.cached],
        drum_range_newtons: drum_range(&reference.summary),
        drum_range_error: range_error(drum_range(&reference.summary), drum_range(&check.summary)),
    }
}

fn measure_point(
    case: &Case,
    method: Method,
    rtol: f64,
    reps: usize,
    reference: &Reference,
    channels: &[String],
    options: &RunOptions,
) -> Result<Point, RunError> {
    let c = at_tolerance(case, method, rtol)?;
    let mut walls = Vec::with_capacity(reps);
    let mut last = None;
    for _ in 0..reps {
        let mut integrator = integrator_for(c.solver.method);
        let report = match run_in_memory(&c, integrator.as_mut(), options) {
            Ok(r) => r,
            Err(RunError::Failed { report, .. }) => *report,
            Err(e) => return Err(e),
        };
        walls.push(report.summary.wall_seconds);
        last = Some(report);
    }
    let report = last.expect("reps >= 1 (Settings::check)");
    let table = report.probes.clone().unwrap_or_else(|| ProbeTable {
        names: Vec::new(),
        columns: Vec::new(),
    });
    let errors = MethodErrors::new(method.name(), &reference.table, &table, channels);
    let (worst_channel, error) = errors
        .worst()
        .map_or((String::new(), f64::NAN), |(c, r)| (c.to_string(), r));
    let s = &report.summary;
    Ok(Point {
        method: method.name().to_string(),
        rtol,
        status: s.status,
        wall_seconds: median(walls),
        steps: s.stats.steps,
        rhs_evals: s.stats.rhs_evals,
        residual_evals: s.stats.residual_evals,
        jacobian_evals: s.stats.jacobian_evals,
        error,
        worst_channel,
        drum_range_newtons: drum_range(s),
        drum_range_error: range_error(drum_range(s), drum_range(&reference.summary)),
        errors,
    })
}

impl WorkPrecision {
    /// `work_precision.csv`: `method, rtol, status, wall_s, steps, rhs_evals,
    /// residual_evals, jacobian_evals, evaluations, error, worst_channel`, then per channel
    /// its maximum absolute error in its unit (`err_v@0.5 [m]`).
    pub(crate) fn csv(&self) -> String {
        let mut s = String::from(
            "method,rtol,status,wall_s,steps,rhs_evals,residual_evals,jacobian_evals,\
             evaluations,error,worst_channel,drum_range_N,drum_range_error",
        );
        for c in &self.channels {
            let unit = crate::output::Channel::parse(c).unit();
            let _ = write!(s, ",err_{c} [{unit}]");
        }
        s.push('\n');
        for p in &self.points {
            let _ = write!(
                s,
                "{},{:e},{},{:.6},{},{},{},{},{},{:e},{}",
                p.method,
                p.rtol,
                status_name(p.status),
                p.wall_seconds,
                p.steps,
                p.rhs_evals,
                p.residual_evals,
                p.jacobian_evals,
                p.evaluations(),
                p.error,
                p.worst_channel
            );
            for v in [p.drum_range_newtons, p.drum_range_error] {
                let _ = write!(s, ",{}", v.map_or_else(String::new, |v| format!("{v:e}")));
            }
            for c in &self.channels {
                let e = p
                    .errors
                    .channels
                    .iter()
                    .find(|e| &e.channel == c)
                    .map_or(f64::NAN, |e| e.max_abs_error);
                let _ = write!(s, ",{e:e}");
            }
            s.push('\n');
        }
        s
    }

    /// The table `drumline compare --rtols` prints.
    pub(crate) fn table(&self) -> String {
        let mut s = String::new();
        let r = &self.reference;
        let _ = writeln!(
            s,
            "{}: error = max over {} of max|x - x_ref| / range(x_ref)",
            self.title,
            self.channels.join(", ")
        );
        let _ = writeln!(
            s,
            "reference {} at rtol {:e}: differs from rtol {:e} by {:.3e} ({}); drum tension \
             range {} N, differs by {}{}",
            r.method,
            r.rtol,
            r.check_rtol,
            r.error,
            r.worst_channel,
            r.drum_range_newtons
                .map_or_else(|| "-".to_string(), |v| format!("{v:.6e}")),
            r.drum_range_error
                .map_or_else(|| "-".to_string(), |v| format!("{v:.2e}")),
            if r.cached[0] { " [cached]" } else { "" }
        );
        let _ = writeln!(
            s,
            "\n{:<8} {:>8} {:>8} {:>10} {:>10} {:>12} {:>11} {:<10} {:>12}",
            "method",
            "rtol",
            "status",
            "wall [s]",
            "steps",
            "evaluations",
            "error",
            "channel",
            "drum range"
        );
        for p in &self.points {
            let _ = writeln!(
                s,
                "{:<8} {:>8.0e} {:>8} {:>10.4} {:>10} {:>12} {:>11.3e} {:<10} {:>12}",
                p.method,
                p.rtol,
                status_name(p.status),
                p.wall_seconds,
                p.steps,
                p.evaluations(),
                p.error,
                p.worst_channel,
                p.drum_range_error
                    .map_or_else(|| "-".to_string(), |e| format!("{e:.2e}"))
            );
        }
        s
    }

    /// The diagram: error against `cost` on log-log axes (decade ticks), one line per
    /// method through its tolerances (loosest first, at the left), a marker at each
    /// tolerance's point labelled with its rtol.
    pub(crate) fn svg(&self, cost: Cost) -> String {
        let methods = self.methods();
        let xs: Vec<Vec<f64>> = methods
            .iter()
            .map(|m| self.line(m).map(|p| cost.of(p)).collect())
            .collect();
        let series = methods
            .iter()
            .enumerate()
            .map(|(k, m)| {
                let y = self.line(m).map(|p| p.error).collect();
                let labels = self.line(m).map(|p| format!("{:.0e}", p.rtol)).collect();
                Series::new(m.clone(), xs[k].as_slice(), y, k).marked(Marker::nth(k), labels)
            })
            .collect();
        let rtols = self.rtols();
        let note = match (rtols.first(), rtols.last()) {
            (Some(a), Some(b)) => Some(format!("marked: rtol {a:.0e} .. {b:.0e}")),
            _ => None,
        };
        let figure = Figure {
            title: format!("work-precision: {}", short_title(&self.title)),
            subtitle: format!(
                "error = max|x - x_ref| / range(x_ref) over {}; reference {} at rtol {:e} \
                 (own error {:.1e})",
                self.channels.join(", "),
                self.reference.method,
                self.reference.rtol,
                self.reference.error
            ),
            panels: vec![Panel {
                note,
                ..Panel::new("error", "1", series)
            }],
        };
        let axes = Axes {
            x_quantity: cost.axis(),
            x_unit: cost.unit(),
            y_down: false,
            time_series: false,
            x_scale: Scale::Log,
            y_scale: Scale::Log,
            panel_height: DIAGRAM_HEIGHT,
        };
        crate::plot::render_on(&figure, &axes)
    }

    /// Write [`WORK_PRECISION_CSV`], [`WORK_PRECISION_JSON`], and the diagrams against
    /// wall time ([`WORK_PRECISION_SVG`], [`WORK_PRECISION_PNG`]) and against evaluations
    /// ([`EVALUATIONS_SVG`], [`EVALUATIONS_PNG`]) into `out`.
    pub(crate) fn write(&self, out: &Path) -> Result<(), RunError> {
        let io = |path: &Path| {
            let what = path.display().to_string();
            move |source| RunError::Io { what, source }
        };
        let csv = out.join(WORK_PRECISION_CSV);
        std::fs::write(&csv, self.csv()).map_err(io(&csv))?;
        let json = out.join(WORK_PRECISION_JSON);
        crate::output::write_json(self, &json, true).map_err(io(&json))?;
        let raster = crate::plot::raster::Rasteriser::shared();
        for (cost, svg, png) in [
            (Cost::Wall, WORK_PRECISION_SVG, WORK_PRECISION_PNG),
            (Cost::Evaluations, EVALUATIONS_SVG, EVALUATIONS_PNG),
        ] {
            let svg_text = self.svg(cost);
            let svg = out.join(svg);
            std::fs::write(&svg, &svg_text).map_err(io(&svg))?;
            let png = out.join(png);
            let bytes = raster
                .png(&svg_text, PNG_WIDTH)
                .map_err(|e| io(&png)(std::io::Error::other(e)))?;
            std::fs::write(&png, bytes).map_err(io(&png))?;
        }
        Ok(())
    }

    fn methods(&self) -> Vec<String> {
        let mut m: Vec<String> = Vec::new();
        for p in &self.points {
            if !m.contains(&p.method) {
                m.push(p.method.clone());
            }
        }
        m
    }

    fn rtols(&self) -> Vec<f64> {
        let mut r: Vec<f64> = Vec::new();
        for p in &self.points {
            if !r.contains(&p.rtol) {
                r.push(p.rtol);
            }
        }
        r.sort_by(|a, b| b.total_cmp(a));
        r
    }

    /// The points of `method`, loosest tolerance first.
    fn line<'s>(&'s self, method: &'s str) -> impl Iterator<Item = &'s Point> + 's {
        let mut v: Vec<&Point> = self.points.iter().filter(|p| p.method == method).collect();
        v.sort_by(|a, b| b.rtol.total_cmp(&a.rtol));
        v.into_iter()
    }
}

/// A case title cut to fit the diagram's title line (at a word, with an ellipsis).
fn short_title(title: &str) -> String {
    const MAX: usize = 70;
    if title.chars().count() <= MAX {
        return title.to_string();
    }
    let cut: String = title.chars().take(MAX).collect();
    let cut = cut.rsplit_once(' ').map_or(cut.as_str(), |(a, _)| a);
    format!("{}...", cut.trim_end_matches([',', ':', ';']))
}

fn status_name(s: Status) -> &'static str {
    match s {
        Status::Ok => "ok",
        Status::Failed => "failed",
        Status::Interrupted => "stopped",
        Status::Running => "running",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(rtols: &[f64], reference: Option<&str>) -> Settings {
        Settings {
            methods: vec![Method::Rk45],
            rtols: rtols.to_vec(),
            reference: reference.map(|r| ReferenceSpec::parse(r).unwrap()),
            reps: 1,
            channels: Vec::new(),
        }
    }

    #[test]
    fn settings_are_checked_naming_the_option() {
        assert!(settings(&[1e-4, 1e-6], None).check().is_ok());
        assert_eq!(settings(&[1e-4, 1e-6], None).reference_rtol(), 1e-6 * 1e-2);
        let e = settings(&[], None).check().unwrap_err();
        assert!(e.starts_with("--rtols"), "{e}");
        let e = settings(&[1e-4, -1e-6], None).check().unwrap_err();
        assert!(e.starts_with("--rtols"), "{e}");
        let e = settings(&[1e-4, 1e-8], Some("rk45:1e-7"))
            .check()
            .unwrap_err();
        assert!(e.starts_with("--reference"), "{e}");
        let e = settings(&[1e-4], Some("rk45:1e-13")).check().unwrap_err();
        assert!(e.starts_with("--reference"), "{e}");
    }

    /// A diagram of two methods at three tolerances: one marker per point (circles for
    /// the first method, squares for the second), each labelled with its rtol, on log
    /// axes ticked at the decades the points span.
    #[test]
    fn the_diagram_marks_each_tolerance_on_log_axes() {
        let point = |method: &str, rtol: f64, evals: u64, error: f64| Point {
            method: method.into(),
            rtol,
            status: Status::Ok,
            wall_seconds: evals as f64 * 1e-6,
            steps: evals,
            rhs_evals: evals,
            residual_evals: 0,
            jacobian_evals: 0,
            error,
            worst_channel: "v@0.5".into(),
            drum_range_newtons: None,
            drum_range_error: None,
            errors: MethodErrors {
                method: method.into(),
                samples: 0,
                channels: Vec::new(),
            },
        };
        let wp = WorkPrecision {
            title: "t".into(),
            channels: vec!["v@0.5".into()],
            reference: ReferenceCheck {
                method: "rk45".into(),
                rtol: 1e-10,
                check_rtol: 1e-11,
                error: 1e-9,
                worst_channel: "v@0.5".into(),
                cached: [false, false],
                drum_range_newtons: None,
                drum_range_error: None,
            },
            points: vec![
                point("rk45", 1e-4, 2_000, 4e-3),
                point("rk45", 1e-6, 3_000, 1e-4),
                point("rk45", 1e-8, 4_000, 5e-6),
                point("ida", 1e-4, 1_500, 4e-2),
                point("ida", 1e-6, 15_000, 6e-3),
                point("ida", 1e-8, 150_000, 6e-4),
            ],
        };
        let svg = wp.svg(Cost::Evaluations);
        crate::plot::tests::elements(&svg).unwrap();
        // Three points and a legend entry per method.
        assert_eq!(svg.matches("<circle class=\"marker\"").count(), 4);
        assert_eq!(svg.matches("<rect class=\"marker\"").count(), 4);
        for rtol in ["1e-4", "1e-6", "1e-8"] {
            let labels = svg
                .lines()
                .filter(|l| l.starts_with("<text class=\"point-label\""))
                .filter(|l| l.ends_with(&format!(">{rtol}</text>")))
                .count();
            assert_eq!(labels, 2, "{rtol}");
        }
        // Decade ticks on both axes: errors 5e-6 .. 4e-2, evaluations 1500 .. 1.5e5.
        for tick in ["1e-5", "1e-3", "1e-2", "1e3", "1e4", "1e5"] {
            assert!(
                svg.contains(&format!("text-anchor=\"middle\">{tick}</text>"))
                    || svg.contains(&format!("text-anchor=\"end\">{tick}</text>")),
                "{tick}"
            );
        }
        assert!(svg.contains("RHS + residual evaluations [1]"));
        assert!(wp.svg(Cost::Wall).contains("wall time, median [s]"));
    }

    #[test]
    fn median_of_odd_and_even() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
    }
}
