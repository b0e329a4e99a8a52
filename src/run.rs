//! One run of one case: model, integrator, streamed outputs, summary, final state, plot.
//!
//! Whatever happens after the output directory exists, `summary.json` is written (with
//! `status = "failed"` and the reason when the integration stops early), `probes.csv`
//! keeps every row written before the stop, and `state.json` holds the last good state.

use crate::case::CaseError;
use crate::config::Case;
use crate::model::CableModel;
use crate::output::{
    ProbeWriter, State, Status, Summary, PROBES_CSV, PROBES_SVG, STATE_JSON, SUMMARY_JSON,
};
use crate::problem::FirstOrderSystem;
use crate::progress::Progress;
use crate::solver::{integrator_for, Integrator, SampleSink, Solution, SolveError};
use std::io;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Where progress goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProgressMode {
    #[default]
    Off,
    /// Redrawn in place (stderr is a terminal).
    Terminal,
    /// Whole lines (forced with `--progress` while stderr is not a terminal).
    Lines,
}

#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    pub progress: ProgressMode,
    /// Prefix of the progress line (e.g. the method in `compare`).
    pub label: String,
    /// Write `probes.svg` at the end.
    pub plot: bool,
}

/// A finished (or failed, see [`RunError::Failed`]) run.
#[derive(Debug, Clone)]
pub struct RunReport {
    pub dir: PathBuf,
    pub summary: Summary,
    /// Things worth telling the user that did not stop the run.
    pub warnings: Vec<String>,
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The case file was refused.
    #[error("{0}")]
    Case(#[from] CaseError),
    /// The case cannot be run as given (model or method refused it) before any work.
    #[error("{0}")]
    Input(String),
    /// The outputs could not be created.
    #[error("{what}: {source}")]
    Io { what: String, source: io::Error },
    /// The integration stopped early; outputs up to the failure are on disk.
    #[error("{reason}")]
    Failed {
        report: Box<RunReport>,
        reason: String,
    },
}

impl RunError {
    /// Process exit status: 2 for input refused before any work, 1 for a failed run.
    pub fn exit_code(&self) -> i32 {
        match self {
            RunError::Case(_) | RunError::Input(_) => 2,
            RunError::Io { .. } | RunError::Failed { .. } => 1,
        }
    }

    fn io(what: impl Into<String>) -> impl FnOnce(io::Error) -> RunError {
        let what = what.into();
        move |source| RunError::Io { what, source }
    }
}

/// Run `case` with its configured method, writing into `out_dir` (created if needed).
pub fn run_case(case: &Case, out_dir: &Path, options: &RunOptions) -> Result<RunReport, RunError> {
    let mut integrator = integrator_for(case.solver.method).map_err(RunError::Input)?;
    run_with(case, integrator.as_mut(), out_dir, options)
}

/// Forwards samples to the CSV writer and the progress line.
struct Tee<'a, 'm> {
    writer: &'a mut ProbeWriter<'m>,
    progress: Option<&'a mut Progress>,
}

impl SampleSink for Tee<'_, '_> {
    fn sample(&mut self, t: f64, y: &[f64]) -> io::Result<()> {
        self.writer.sample(t, y)?;
        if let Some(p) = self.progress.as_deref_mut() {
            p.update(t);
        }
        Ok(())
    }
}

/// Run `case` with a given integrator (its `name()` is what `summary.json` reports).
pub fn run_with(
    case: &Case,
    integrator: &mut dyn Integrator,
    out_dir: &Path,
    options: &RunOptions,
) -> Result<RunReport, RunError> {
    let model = CableModel::new(case).map_err(|e| RunError::Input(e.to_string()))?;
    std::fs::create_dir_all(out_dir)
        .map_err(RunError::io(format!("cannot create {}", out_dir.display())))?;
    let csv = out_dir.join(PROBES_CSV);
    let mut writer = ProbeWriter::create(&csv, &model)
        .map_err(RunError::io(format!("cannot write {}", csv.display())))?;
    let y0 = model.initial_state();
    let mut sys = FirstOrderSystem::new(&model);
    let t0 = 0.0;
    let mut progress = match options.progress {
        ProgressMode::Off => None,
        mode => Some(Progress::new(
            &options.label,
            t0,
            case.solver.t_end,
            mode == ProgressMode::Terminal,
        )),
    };

    let start = Instant::now();
    let result = integrator.integrate(
        &mut sys,
        t0,
        &y0,
        &case.solver,
        case.output.interval,
        &mut Tee {
            writer: &mut writer,
            progress: progress.as_mut(),
        },
    );
    let wall_seconds = start.elapsed().as_secs_f64();
    let flushed = writer.flush();
    let (t_last, y_last) = match writer.last() {
        Some((t, y)) => (t, y.to_vec()),
        None => (t0, y0),
    };
    if let Some(p) = progress.as_mut() {
        p.finish(t_last);
    }

    let mut summary = Summary {
        title: case.title.clone(),
        drumline_version: env!("CARGO_PKG_VERSION").to_string(),
        method: integrator.name().to_string(),
        status: Status::Ok,
        reason: None,
        t_end: case.solver.t_end,
        t_reached: t_last,
        samples: writer.rows(),
        elements: case.model.elements,
        unknowns: sys.len(),
        stats: Default::default(),
        wall_seconds,
    };
    let mut state = State {
        t: t_last,
        y: y_last,
        case: case.clone(),
    };
    let failure = match (result, flushed) {
        (
            Ok(Solution {
                t_end,
                y_end,
                stats,
            }),
            Ok(()),
        ) => {
            summary.stats = stats;
            state.t = t_end;
            state.y = y_end;
            None
        }
        (Ok(sol), Err(e)) => {
            summary.stats = sol.stats;
            Some(format!("writing {} failed: {e}", csv.display()))
        }
        (Err(e), _) => {
            summary.stats = e.stats;
            Some(describe(&e))
        }
    };
    if let Some(reason) = &failure {
        summary.status = Status::Failed;
        summary.reason = Some(reason.clone());
    }
    drop(writer);

    let mut warnings = Vec::new();
    if summary.stats.stiffness_detected {
        warnings.push(format!(
            "{} detected stiffness: the implicit methods (cvode, ida) should be much cheaper here",
            summary.method
        ));
    }
    // The final state first: if the summary cannot be written either, it is still there.
    state
        .write(&out_dir.join(STATE_JSON))
        .map_err(RunError::io(format!("cannot write {STATE_JSON}")))?;
    summary
        .write(&out_dir.join(SUMMARY_JSON))
        .map_err(RunError::io(format!("cannot write {SUMMARY_JSON}")))?;
    if options.plot {
        if let Err(e) = crate::plot::plot_probes(&csv, &out_dir.join(PROBES_SVG), &case.title) {
            warnings.push(format!("cannot plot {}: {e}", csv.display()));
        }
    }
    let report = RunReport {
        dir: out_dir.to_path_buf(),
        summary,
        warnings,
    };
    match failure {
        None => Ok(report),
        Some(reason) => Err(RunError::Failed {
            report: Box::new(report),
            reason,
        }),
    }
}

/// The reason recorded for a solver failure: what, where, what to try.
fn describe(e: &SolveError) -> String {
    e.to_string().trim_end_matches(". ").trim().to_string()
}

#[cfg(test)]
pub(crate) mod fixtures {
    use crate::config::*;

    /// A taut string (H = 100 N, rho = 1 kg/m, l = 0.5 m), fixed ends, 1-D, 4 elements,
    /// first mode `v = 5 mm sin(pi x/l)`: transverse period 2 l / sqrt(H/rho) = 0.1 s.
    pub fn string_case() -> Case {
        Case {
            title: "string, 4 elements".into(),
            cable: Cable {
                length: 0.5,
                mass_per_length: 1.0,
                axial_stiffness: 1e4,
                diameter: None,
                axial_damping: 0.0,
            },
            end: End {
                condition: EndCondition::Fixed,
                mass: 0.0,
                body: Body::default(),
            },
            tension: Tension::Constant { value: 100.0 },
            gravity: 9.81,
            motion: Motion::Fixed,
            min_length: 0.0,
            model: Discretisation {
                dimension: Dimension::One,
                strain: Strain::Linear,
                elements: 4,
            },
            initial: Initial {
                rate: RateConvention::FixedX,
                u: Shape::Zero,
                v: Shape::Sine { amplitude: 0.005 },
                w: Shape::Zero,
            },
            fluid: None,
            solver: SolverOptions {
                method: Method::Rk45,
                rtol: 1e-8,
                atol_q: 1e-10,
                atol_p: 1e-8,
                t_end: 0.01,
                max_steps: 100_000,
                max_order: 5,
                initial_step: 0.0,
                max_step: 0.0,
                stab_lim_det: false,
            },
            output: Output {
                interval: 1e-3,
                probes: [("0.25", 0.25), ("0.5", 0.5), ("1.0", 1.0)]
                    .map(|(label, xi)| Probe {
                        label: label.into(),
                        xi,
                    })
                    .to_vec(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::fixtures::string_case;
    use super::*;
    use crate::output::ProbeTable;
    use crate::solver::{sample_times, FailureKind, Stats};

    /// Semi-implicit Euler with 20 substeps per sample: just enough of an integrator to
    /// exercise the run plumbing (samples, failure at `max_steps`) independently of RK45.
    struct Euler;

    impl Integrator for Euler {
        fn name(&self) -> &'static str {
            "euler-test"
        }
        fn integrate(
            &mut self,
            sys: &mut FirstOrderSystem,
            t0: f64,
            y0: &[f64],
            opts: &crate::config::SolverOptions,
            interval: f64,
            sink: &mut dyn SampleSink,
        ) -> Result<Solution, SolveError> {
            let nq = sys.nq();
            let mut y = y0.to_vec();
            let mut f = vec![0.0; y.len()];
            let mut stats = Stats::default();
            let mut t = t0;
            let fail = |t, kind, stats| SolveError {
                method: "euler-test",
                t,
                kind,
                hint: "raise solver.max_steps".into(),
                stats,
            };
            for ts in sample_times(t0, opts.t_end, interval) {
                let h = (ts - t) / 20.0;
                for k in 0..20 {
                    if ts <= t0 {
                        break;
                    }
                    if stats.steps >= opts.max_steps {
                        return Err(fail(t, FailureKind::TooManySteps(opts.max_steps), stats));
                    }
                    sys.rhs(t, &y, &mut f)
                        .map_err(|e| fail(t, FailureKind::Eval(e), stats))?;
                    for i in 0..nq {
                        y[nq + i] += h * f[nq + i];
                        y[i] += h * y[nq + i];
                    }
                    t = if k == 19 { ts } else { t + h };
                    stats.steps += 1;
                }
                sink.sample(t, &y)
                    .map_err(|e| fail(t, FailureKind::Output(e.to_string()), stats))?;
            }
            stats.absorb_counts(sys);
            Ok(Solution {
                t_end: t,
                y_end: y,
                stats,
            })
        }
    }

    fn opts() -> RunOptions {
        RunOptions {
            plot: true,
            ..Default::default()
        }
    }

    #[test]
    fn a_run_writes_rows_summary_state_and_plot() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("nested/run");
        let case = string_case();
        let report = run_with(&case, &mut Euler, &out, &opts()).unwrap();
        // 0.01 s at 1 ms: 11 samples, 20 steps each after the first.
        assert_eq!(report.summary.samples, 11);
        assert_eq!(report.summary.stats.steps, 200);
        let table = ProbeTable::read(&out.join(PROBES_CSV)).unwrap();
        assert_eq!(table.rows(), 11);
        let s = Summary::read(&out.join(SUMMARY_JSON)).unwrap();
        assert_eq!(s.status, Status::Ok);
        assert_eq!(s.method, "euler-test");
        assert_eq!(s.t_reached, 0.01);
        assert_eq!(s.unknowns, 6); // 3 interior nodes, v and its rate
        let state = State::read(&out.join(STATE_JSON)).unwrap();
        assert_eq!(state.t, 0.01);
        assert_eq!(state.case, case);
        assert!(std::fs::read_to_string(out.join(PROBES_SVG))
            .unwrap()
            .contains("<polyline"));
    }

    #[test]
    fn a_failure_keeps_rows_and_says_why() {
        let dir = tempfile::tempdir().unwrap();
        let mut case = string_case();
        // 20 steps per 1 ms sample: 50 steps reach t = 2.5 ms, after the samples at
        // 0, 1 and 2 ms.
        case.solver.max_steps = 50;
        let err = run_with(&case, &mut Euler, dir.path(), &opts()).unwrap_err();
        assert_eq!(err.exit_code(), 1);
        let RunError::Failed { report, reason } = err else {
            panic!("expected a failed run");
        };
        assert!(reason.contains("maximum number of steps (50)"), "{reason}");
        let s = Summary::read(&dir.path().join(SUMMARY_JSON)).unwrap();
        assert_eq!(s.status, Status::Failed);
        assert_eq!(s.reason.as_deref(), Some(reason.as_str()));
        assert_eq!(s.samples, 3);
        assert_eq!(report.summary.t_reached, 2e-3);
        let table = ProbeTable::read(&dir.path().join(PROBES_CSV)).unwrap();
        assert_eq!(table.time(), &[0.0, 1e-3, 2e-3]);
        let state = State::read(&dir.path().join(STATE_JSON)).unwrap();
        assert_eq!(state.t, 2e-3);
        assert!(dir.path().join(PROBES_SVG).exists());
    }

    #[test]
    fn identical_runs_write_identical_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let case = string_case();
        let a = dir.path().join("a");
        let b = dir.path().join("b");
        run_with(&case, &mut Euler, &a, &opts()).unwrap();
        run_with(&case, &mut Euler, &b, &opts()).unwrap();
        let read = |d: &Path, f| std::fs::read(d.join(f)).unwrap();
        assert_eq!(read(&a, PROBES_CSV), read(&b, PROBES_CSV));
        assert_eq!(read(&a, PROBES_SVG), read(&b, PROBES_SVG));
    }

    #[test]
    fn a_model_refusal_is_bad_input() {
        let mut case = string_case();
        case.model.elements = 1;
        let dir = tempfile::tempdir().unwrap();
        let err = run_with(&case, &mut Euler, dir.path(), &opts()).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().contains("model.elements"), "{err}");
    }

    #[test]
    fn rk45_runs_are_deterministic_and_a_forced_failure_keeps_rows() {
        let dir = tempfile::tempdir().unwrap();
        let case = string_case();
        let (a, b) = (dir.path().join("a"), dir.path().join("b"));
        let ra = run_case(&case, &a, &opts()).unwrap();
        run_case(&case, &b, &opts()).unwrap();
        assert_eq!(ra.summary.method, "rk45");
        assert!(ra.summary.stats.rhs_evals > ra.summary.stats.steps);
        let read = |d: &Path, f| std::fs::read(d.join(f)).unwrap();
        assert_eq!(read(&a, PROBES_CSV), read(&b, PROBES_CSV));

        let mut short = case.clone();
        short.solver.max_steps = 5;
        short.solver.t_end = 1.0;
        let f = dir.path().join("f");
        let err = run_case(&short, &f, &opts()).unwrap_err();
        assert_eq!(err.exit_code(), 1);
        let s = Summary::read(&f.join(SUMMARY_JSON)).unwrap();
        assert_eq!(s.status, Status::Failed);
        assert!(s.reason.unwrap().contains("steps"));
        let table = ProbeTable::read(&f.join(PROBES_CSV)).unwrap();
        assert_eq!(table.rows() as u64, s.samples);
        assert!(s.samples >= 1 && s.t_reached < 1.0);
        assert_eq!(*table.time().last().unwrap(), s.t_reached);
    }
}
