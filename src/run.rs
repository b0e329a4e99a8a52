//! One run of one case into a directory (model, integrator, streamed outputs, summary, final
//! state, plot), and its continuation from a checkpoint (`resume`).

use crate::case::CaseError;
use crate::config::{Case, Method, OptionError};
use crate::exit::ExitStatus;
use crate::mesh::{MeshSink, Meshes};
use crate::model::CableModel;
use crate::output::checkpoint::{first_difference, Checkpoint, FORMAT};
use crate::output::files::{OpenError, RunFiles};
use crate::output::seabed::SeabedMonitor;
use crate::output::tension_statistics::TensionObserver;
use crate::output::{
    Physics, ProbeTable, ProbeWriter, ShapeWriter, State, Status, Summary, CHECKPOINT_JSON,
    PROBES_CSV, PROBES_SVG, SHAPE_CSV, SHAPE_SVG, SOURCE_COMMIT, SUMMARY_JSON,
};
use crate::problem::SecondOrderProblem;
use crate::progress::{Progress, Snapshot};
pub(crate) use crate::solver::hint::describe;
use crate::solver::rk45::Rk45;
use crate::solver::StepState;
use crate::solver::{integrator_for, Integrator, SampleSink};
use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Where progress goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProgressMode {
    /// None.
    #[default]
    Off,
    /// Redrawn in place (stderr is a terminal).
    Terminal,
    /// Whole lines (forced with `--progress` while stderr is not a terminal).
    Lines,
}

/// How a run is carried out, apart from the case (progress, plots, checkpoints, stop).
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Where the progress line goes.
    pub progress: ProgressMode,
    /// Prefix of the progress line (e.g. the method in `compare`).
    pub label: String,
    /// Write `probes.svg` and `shape.svg` at the end.
    pub plot: bool,
    /// Write `checkpoint.json` every this many seconds of simulated time (a resumed run
    /// keeps its checkpoint's schedule unless this is given).
    pub checkpoint_every: Option<f64>,
    /// The directory the case's own files (`vessel.file`) are relative to: the case
    /// file's, for the resolved case in `summary.json` and `case.toml` (default: the
    /// working directory).
    pub case_dir: Option<PathBuf>,
    /// Set from elsewhere (the SIGINT handler) to stop after the current step: the
    /// outputs are flushed, a checkpoint written, `summary.json` says "interrupted".
    pub stop: Option<Arc<AtomicBool>>,
    /// Keep the rows of `probes.csv` and `shape.csv` in memory too
    /// ([`RunReport::probes`], [`RunReport::shape`]); always so for `run_in_memory`.
    pub keep: bool,
}

/// A finished (or failed, see [`RunError::Failed`]) run.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The output directory (empty for a run held in memory).
    pub dir: PathBuf,
    /// What `summary.json` says (also for a run held in memory).
    pub summary: Summary,
    /// Things worth telling the user that did not stop the run.
    pub warnings: Vec<String>,
    /// The rows of `probes.csv`, the same numbers (when kept: [`RunOptions::keep`]).
    pub probes: Option<ProbeTable>,
    /// The rows of `shape.csv`, the same numbers (when kept).
    pub shape: Option<ProbeTable>,
}

/// Why a run did not finish: refused before any work, or stopped (with what it did).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The case file was refused.
    #[error("{0}")]
    Case(#[from] CaseError),
    /// A solver setting is out of range for the method the run resolved to.
    #[error("{0}")]
    Setting(#[from] OptionError),
    /// The case cannot be run as given (model or method refused it) before any work.
    #[error("{0}")]
    Input(String),
    /// The outputs could not be created.
    #[error("{what}: {source}")]
    Io {
        /// Which output (the path, or what was being done).
        what: String,
        /// The I/O error.
        source: io::Error,
    },
    /// The integration stopped early; outputs up to the failure are on disk.
    #[error("{reason}")]
    Failed {
        /// What was done up to the failure.
        report: Box<RunReport>,
        /// Why it failed (what, when, what to try).
        reason: String,
    },
    /// Stopped on request (SIGINT); outputs and a checkpoint up to the stop are on disk.
    #[error("{reason}")]
    Interrupted {
        /// What was done up to the stop.
        report: Box<RunReport>,
        /// The message that says where it stopped.
        reason: String,
    },
}

/// A run's error as the process reports it: its message and exit status.
impl From<RunError> for crate::exit::Failure {
    fn from(e: RunError) -> Self {
        crate::exit::Failure::new(e.status(), e.to_string())
    }
}

/// A refused case as the process reports it (bad input, exit status 2).
impl From<CaseError> for crate::exit::Failure {
    fn from(e: CaseError) -> Self {
        RunError::Case(e).into()
    }
}

impl RunError {
    /// What kind of failure: bad input refused before any work, a failed run, or an
    /// interrupted one.
    pub fn status(&self) -> ExitStatus {
        match self {
            RunError::Case(_) | RunError::Setting(_) | RunError::Input(_) => ExitStatus::BadInput,
            RunError::Io { .. } | RunError::Failed { .. } => ExitStatus::Failed,
            RunError::Interrupted { .. } => ExitStatus::Interrupted,
        }
    }

    /// The case key that the input error names (`solver.rtol`), for a caller that
    /// points at it (the Python package's `CaseError.key`); `None` for other errors and
    /// for input refused as a whole.
    pub fn key(&self) -> Option<&str> {
        match self {
            RunError::Case(e) if !e.key.is_empty() => Some(&e.key),
            RunError::Setting(e) => Some(e.key),
            _ => None,
        }
    }

    /// Process exit status: 2 for input refused before any work, 1 for a failed run,
    /// 130 for an interrupted one.
    pub fn exit_code(&self) -> i32 {
        self.status().code()
    }
}

impl From<OpenError> for RunError {
    fn from(e: OpenError) -> Self {
        match e {
            OpenError::Refused(reason) => RunError::Input(reason),
            OpenError::Io { what, source } => RunError::Io { what, source },
        }
    }
}

/// Run `case` with its configured method, writing into `out_dir` (created if needed).
/// Whatever happens after the directory exists, `summary.json` is written (with
/// `status = "failed"` and the reason when the integration stops early, `"interrupted"`
/// after a stop request), `probes.csv` and `shape.csv` keep every whole row written before
/// the stop, and `state.json` holds the last good state. The reason reported is the first
/// thing that went wrong (a full disk fails `probes.csv` before `state.json`).
pub fn run_case(case: &Case, out_dir: &Path, options: &RunOptions) -> Result<RunReport, RunError> {
    let mut integrator = integrator_for(case.solver.method);
    run_with(case, integrator.as_mut(), out_dir, options)
}

/// Run `case` with a given integrator (its `name()` is what `summary.json` reports).
pub(crate) fn run_with(
    case: &Case,
    integrator: &mut dyn Integrator,
    out_dir: &Path,
    options: &RunOptions,
) -> Result<RunReport, RunError> {
    execute(case, integrator, Some(out_dir), options, None)
}

/// Run `case` with a given integrator writing no file: the samples come back in the
/// report ([`RunReport::probes`], [`RunReport::shape`]) and `summary.json`'s content in
/// [`RunReport::summary`]. The same code path as [`run_with`], so that the numbers are
/// those the files would hold, bit for bit. A stop request ends the run as
/// [`RunError::Interrupted`] with no checkpoint.
pub(crate) fn run_in_memory(
    case: &Case,
    integrator: &mut dyn Integrator,
    options: &RunOptions,
) -> Result<RunReport, RunError> {
    let options = RunOptions {
        keep: true,
        plot: false,
        checkpoint_every: None,
        ..options.clone()
    };
    execute(case, integrator, None, &options, None)
}

/// Read a checkpoint; a file of another format or version is bad input (exit 2).
pub(crate) fn load_checkpoint(path: &Path) -> Result<Checkpoint, RunError> {
    Checkpoint::read(path).map_err(|e| RunError::Input(e.to_string()))
}

/// Continue the run saved in `cp` (read from `path`, a `checkpoint.json`), appending to
/// the outputs in its directory. `given`, when present, is the case the user names: it
/// must be the checkpoint's, and its `solver.t_end` (which may be later: the run then
/// goes on further) and `solver.max_steps` are the ones used. Pass `given` resolved at
/// [`Checkpoint::defaults_resolved_at`] in `same` (so that defaults derived from `t_end`,
/// such as `output.interval`, compare equal, however often the end was moved on) and the
/// requested end in `t_end`.
pub(crate) fn resume(
    path: &Path,
    cp: Checkpoint,
    given: Option<(&Case, f64)>,
    options: &RunOptions,
) -> Result<RunReport, RunError> {
    let mut case = cp.case.clone();
    if let Some((same, t_end)) = given {
        if let Some((key, was, is)) = first_difference(&cp.case, same) {
            return Err(RunError::Input(format!(
                "{}: a checkpoint of another case: `{key}` is {was} there, {is} in the case given",
                path.display()
            )));
        }
        if t_end < cp.t {
            return Err(RunError::Input(format!(
                "{}: `solver.t_end` = {t_end} s is before the checkpoint's time {} s",
                path.display(),
                cp.t
            )));
        }
        case.solver.t_end = t_end;
        case.solver.max_steps = same.solver.max_steps;
        case.request.max_steps = same.request.max_steps;
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    // At a mesh change the run goes on from the next mesh: RK45's step state is the old
    // mesh's, and the integrator starts afresh there.
    let at_change = crate::mesh::Plan::of_case(&case)
        .is_ok_and(|plan| plan.changes().iter().any(|c| c.t == cp.t));
    if cp.finished && case.solver.t_end <= cp.t {
        // Nothing to do, and nothing is touched (not even the lock file).
        let summary_json = dir.join(SUMMARY_JSON);
        let summary = Summary::read(&summary_json).map_err(|source| RunError::Io {
            what: format!("cannot read {}", summary_json.display()),
            source,
        })?;
        return Ok(RunReport {
            warnings: vec![format!(
                "{}: the run is finished (t = {} s, its solver.t_end): nothing to do; give \
                 the case with a later solver.t_end to continue it",
                path.display(),
                cp.t
            )],
            dir,
            summary,
            probes: None,
            shape: None,
        });
    }
    let mut integrator: Box<dyn Integrator> = match (&cp.rk45, case.solver.method) {
        (Some(state), Method::Rk45) if !at_change => Box::new(Rk45::resuming(state.clone())),
        _ => integrator_for(case.solver.method),
    };
    execute(&case, integrator.as_mut(), Some(&dir), options, Some(cp))
}

/// When checkpoints are due and where they go.
struct Checkpoints<'a> {
    /// None for a run held in memory: none are written.
    path: Option<PathBuf>,
    case: &'a Case,
    method: &'static str,
    every: Option<f64>,
    /// The next one is due at `next * every`.
    next: u64,
    /// The integrator reports its exact state after each step (RK45): checkpoint there;
    /// otherwise at samples.
    exact: bool,
    wall_before: f64,
    start: Instant,
    /// The `t_end` the case's defaults were resolved at (see [`Checkpoint::defaults_t_end`]).
    defaults_t_end: f64,
}

impl Checkpoints<'_> {
    fn due(&self, t: f64) -> bool {
        self.every
            .is_some_and(|e| t >= self.next as f64 * e * (1.0 - 1e-12))
    }

    /// The checkpoint of `(t, y)` with the outputs as far as they are flushed; the next
    /// one is then due at the first multiple of `every` after `t`.
    fn make(
        &mut self,
        t: f64,
        y: &[f64],
        rk45: Option<StepState>,
        probes: &ProbeWriter,
        shape: &ShapeWriter,
    ) -> Checkpoint {
        let (probes_bytes, probes_rows) = probes.committed();
        if let Some(e) = self.every {
            self.next = (t / e * (1.0 + 1e-12)).floor() as u64 + 1;
        }
        Checkpoint {
            format: FORMAT,
            drumline_version: env!("CARGO_PKG_VERSION").to_string(),
            method: self.method.to_string(),
            t,
            y: y.to_vec(),
            case: self.case.clone(),
            rk45,
            probes_bytes,
            probes_rows,
            shape: Some(shape.position()),
            checkpoint_every: self.every,
            next_checkpoint: self.next,
            wall_seconds: self.wall_before + self.start.elapsed().as_secs_f64(),
            finished: false,
            defaults_t_end: Some(self.defaults_t_end).filter(|&t| t != self.case.solver.t_end),
        }
    }
}

/// Forwards samples to the CSV writers and the progress line, writes checkpoints, and
/// turns a stop request into an [`io::ErrorKind::Interrupted`] error, which ends the
/// integration like a failed write.
struct Sink<'a, 'm> {
    physics: &'m dyn Physics,
    probes: &'a mut ProbeWriter<'m>,
    shape: &'a mut ShapeWriter<'m>,
    progress: Option<&'a mut Progress>,
    checkpoints: Checkpoints<'m>,
    stop: Option<&'a AtomicBool>,
    /// A resumed run: its first sample is the checkpoint's state, already written.
    skip_first: bool,
    interrupted: bool,
    /// Time of the last checkpoint written.
    last_checkpoint: Option<f64>,
    /// The tension statistics, fed at every accepted step.
    tension: TensionObserver<'m>,
    /// Landing and lift-off (with a seabed).
    seabed: Option<SeabedMonitor<'m>>,
    /// A tension-controlled winch's speed, power, energy and limits.
    winch: Option<crate::output::winch::WinchMonitor<'m>>,
    /// A passive heave compensator's stroke and end stops.
    compensator: Option<crate::output::compensator::CompensatorMonitor<'m>>,
    /// A run on disk: its `summary.json`, kept up to date while it runs.
    running: Option<RunningSummary>,
    /// Whether the run goes far slower than the estimate of its steps.
    pace: Option<Pace>,
}

/// A run is far slower than estimated when the steps it took project past this many
/// times the estimate of the steps its method needs (`method_choice::expected_steps`,
/// or `solver.max_step`'s cap if more).
pub(crate) const SLOW_FACTOR: f64 = 3.0;
/// The projection is made from this fraction of the run on (before it, the steps must
/// already exceed what the projection allows at it).
pub(crate) const SLOW_FROM: f64 = 0.1;
/// Runs estimated below this many steps are never called slow (they take no time).
const SLOW_MIN_STEPS: f64 = 1e4;

/// Watches the steps of a run against the estimate of them, to say early (the progress
/// line, a warning printed at once, `summary.json` while it runs) that a run is going to
/// take far longer than estimated, instead of at its end or at its step limit.
struct Pace {
    t0: f64,
    t_end: f64,
    /// Estimated steps over `[t0, t_end]`.
    estimate: f64,
    max_steps: u64,
    method: String,
    /// Calls to [`Self::observe`] (the first, at `t0`, is no step).
    calls: u64,
    /// The warning, once found slow.
    warning: Option<String>,
}

impl Pace {
    fn new(case: &Case, t0: f64) -> Option<Self> {
        let t_end = case.solver.t_end;
        let span = t_end - t0;
        let mut full = crate::estimate::method_choice::expected_steps(case);
        if case.solver.max_step > 0.0 {
            full = full.max(t_end / case.solver.max_step);
        }
        let estimate = full * span / t_end;
        (span > 0.0 && estimate.is_finite() && full >= SLOW_MIN_STEPS).then(|| Self {
            t0,
            t_end,
            estimate,
            max_steps: case.solver.max_steps,
            method: case.solver.method.to_string(),
            calls: 0,
            warning: None,
        })
    }

    /// One accepted step ending at `t`: the progress note and the warning the first time
    /// the steps exceed [`SLOW_FACTOR`] times the estimate's share of the run so far (at
    /// least [`SLOW_FROM`] of it), with the total they project to at the pace so far.
    fn observe(&mut self, t: f64) -> Option<(String, String)> {
        self.calls += 1;
        if self.warning.is_some() {
            return None;
        }
        let steps = self.calls.saturating_sub(1) as f64;
        let frac = ((t - self.t0) / (self.t_end - self.t0)).clamp(0.0, 1.0);
        if steps <= SLOW_FACTOR * self.estimate * frac.max(SLOW_FROM) {
            return None;
        }
        // At the pace so far (the test above keeps the fraction away from 0).
        let projected = steps / frac.max(f64::MIN_POSITIVE);
        let ratio = projected / self.estimate;
        let limit = if projected > self.max_steps as f64 {
            format!(
                "; at this pace it stops at its step limit solver.max_steps = {} near t = {:.4} s \
                 (set solver.max_steps to go on)",
                self.max_steps,
                self.t0 + (self.t_end - self.t0) * self.max_steps as f64 / projected
            )
        } else {
            String::new()
        };
        let warning = format!(
            "the run is going far slower than estimated: {steps} {} steps by t = {t:.4} s \
             ({:.1} % of the run) project to {projected:.0} steps, {ratio:.1}x the {:.0} the \
             estimate gave (`drumline check` says where it expects the steps){limit}",
            self.method,
            100.0 * frac,
            self.estimate,
        );
        self.warning = Some(warning.clone());
        Some((slow_note(ratio), warning))
    }

    /// Once found slow, the progress note at `t` with the pace so far.
    fn note(&self, t: f64) -> Option<String> {
        self.warning.as_ref()?;
        let frac = (t - self.t0) / (self.t_end - self.t0);
        let steps = self.calls.saturating_sub(1) as f64;
        (frac > 0.0).then(|| slow_note(steps / frac / self.estimate))
    }
}

/// What the progress line shows of a run far slower than its estimate.
fn slow_note(ratio: f64) -> String {
    format!("SLOW {ratio:.1}x est.")
}

/// How often a running run rewrites its `summary.json` [wall time].
const RUNNING_SUMMARY_EVERY: std::time::Duration = std::time::Duration::from_secs(2);

/// `summary.json` while the run goes on: status "running", rewritten every
/// [`RUNNING_SUMMARY_EVERY`] with the time and samples that `probes.csv` holds then
/// (flushed first). A run killed outright (`kill -9`, a lost node) cannot write its final
/// summary; this way the one it leaves agrees with its outputs, at most that much work
/// behind them, instead of saying `t_reached` = the start.
struct RunningSummary {
    summary: Summary,
    path: PathBuf,
    last: Instant,
    wall_before: f64,
    start: Instant,
}

impl Sink<'_, '_> {
    /// Rewrite the running summary when it is due (at a sample, `t`).
    fn update_running_summary(&mut self, t: f64) -> io::Result<()> {
        let Some(r) = self.running.as_mut() else {
            return Ok(());
        };
        if r.last.elapsed() < RUNNING_SUMMARY_EVERY {
            return Ok(());
        }
        self.probes.flush()?;
        self.shape.flush()?;
        r.summary.t_reached = t;
        r.summary.samples = self.probes.rows();
        r.summary.wall_seconds = r.wall_before + r.start.elapsed().as_secs_f64();
        r.summary.write(&r.path)?;
        // The rename used up the disk space held for the final summary: hold it again.
        let written = std::fs::metadata(&r.path).map_or(0, |m| m.len() as usize);
        crate::output::reserve_rewrite(&r.path, written + (16 << 10))?;
        r.last = Instant::now();
        Ok(())
    }

    fn stop_requested(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::SeqCst))
    }

    fn interrupt(&mut self) -> io::Error {
        self.interrupted = true;
        io::Error::new(io::ErrorKind::Interrupted, "interrupted")
    }

    /// Flush the outputs and write `checkpoint.json` for `(t, y)` (in memory: none).
    fn checkpoint(&mut self, t: f64, y: &[f64], rk45: Option<StepState>) -> io::Result<()> {
        self.probes.flush()?;
        self.shape.flush()?;
        let c = &mut self.checkpoints;
        let checkpoint = c.make(t, y, rk45, self.probes, self.shape);
        let Some(path) = &c.path else {
            return Ok(());
        };
        checkpoint.write(path)?;
        self.last_checkpoint = Some(t);
        Ok(())
    }
}

impl<'m> MeshSink<'m> for Sink<'_, 'm> {
    fn use_model(&mut self, model: &'m CableModel) {
        self.physics = model;
        self.probes.set_physics(model);
        self.shape.set_physics(model);
        self.tension.use_model(model);
        if let Some(m) = self.seabed.as_mut() {
            m.use_model(model);
        }
        if let Some(m) = self.winch.as_mut() {
            m.use_model(model);
        }
        if let Some(m) = self.compensator.as_mut() {
            m.use_model(model);
        }
    }
}

impl SampleSink for Sink<'_, '_> {
    fn sample(&mut self, t: f64, y: &[f64]) -> io::Result<()> {
        if std::mem::take(&mut self.skip_first) {
            return Ok(());
        }
        self.probes.sample(t, y)?;
        self.shape.sample(t, y)?;
        self.update_running_summary(t)?;
        if let Some(p) = self.progress.as_deref_mut() {
            if let Some(note) = self.pace.as_ref().and_then(|pace| pace.note(t)) {
                p.set_note(note);
            }
            p.update(snapshot(self.physics, t, y));
        }
        if !self.checkpoints.exact {
            if self.stop_requested() {
                self.checkpoint(t, y, None)?;
                return Err(self.interrupt());
            }
            if self.checkpoints.due(t) {
                self.checkpoint(t, y, None)?;
            }
        }
        Ok(())
    }

    fn accepted(&mut self, t: f64, y: &[f64]) -> io::Result<()> {
        if let Some((note, warning)) = self.pace.as_mut().and_then(|p| p.observe(t)) {
            if let Some(p) = self.progress.as_deref_mut() {
                p.slow(&note, &warning);
            }
            if let Some(r) = self.running.as_mut() {
                r.summary.warnings.push(warning);
            }
        }
        self.tension.observe(t, y);
        if let Some(m) = self.seabed.as_mut() {
            m.observe(t, y);
        }
        if let Some(m) = self.winch.as_mut() {
            m.observe(t, y);
        }
        if let Some(m) = self.compensator.as_mut() {
            m.observe(t, y);
        }
        Ok(())
    }

    fn event(&mut self, t: f64, _y: &[f64], index: usize, rising: bool) -> io::Result<()> {
        self.tension.event(t, index);
        if let Some(m) = self.seabed.as_mut() {
            m.event(t, index, rising);
        }
        if let Some(m) = self.compensator.as_mut() {
            m.event(t, index, rising);
        }
        Ok(())
    }

    fn step(&mut self, t: f64, state: &dyn Fn() -> StepState) -> io::Result<()> {
        let stop = self.stop_requested();
        if stop || self.checkpoints.due(t) {
            let s = state();
            let y = s.y.clone();
            self.checkpoint(t, &y, Some(s))?;
        }
        if stop {
            return Err(self.interrupt());
        }
        Ok(())
    }
}

/// What the progress line shows at `(t, y)`.
fn snapshot(physics: &dyn Physics, t: f64, y: &[f64]) -> Snapshot {
    Snapshot {
        t,
        length: physics.length(t, y),
        drum_tension: physics.tension(t, y, 0.0),
    }
}

/// The run; `out_dir` None: in memory, no file written (and `from` None).
fn execute(
    case: &Case,
    integrator: &mut dyn Integrator,
    out_dir: Option<&Path>,
    options: &RunOptions,
    from: Option<Checkpoint>,
) -> Result<RunReport, RunError> {
    let meshes = Meshes::new(case).map_err(|e| RunError::Input(e.to_string()))?;
    // The models of a staged program's stages, made as each starts (src/stages_run.rs).
    let stage_models = crate::stages_run::StageModels::new(case.stages.len());
    let first = match &from {
        None => 0,
        Some(cp) => meshes.segment_of(cp.t, &cp.y).ok_or_else(|| {
            RunError::Input(format!(
                "cannot resume: the checkpoint's state at t = {} s ({} entries) is on none of \
                 this case's meshes",
                cp.t,
                cp.y.len()
            ))
        })?,
    };
    let model = meshes.model(first);
    let files = match out_dir {
        Some(dir) => RunFiles::open(dir, model, case, from.as_ref())?,
        None => RunFiles::in_memory(model, case),
    };
    let mut files = if options.keep { files.keep() } else { files };
    let (t0, y0) = match &from {
        None => (0.0, model.initial_state()),
        Some(cp) => (cp.t, cp.y.clone()),
    };
    let mut progress = match options.progress {
        ProgressMode::Off => None,
        mode => Some(Progress::new(
            &options.label,
            t0,
            case.solver.t_end,
            mode == ProgressMode::Terminal,
        )),
    };
    let wall_before = from.as_ref().map_or(0.0, |cp| cp.wall_seconds);
    let case_dir = options.case_dir.as_deref().unwrap_or(Path::new(""));
    let mut summary = initial_summary(
        case,
        &files,
        2 * meshes.model(0).nq(),
        t0,
        wall_before,
        case_dir,
    );
    summary.mesh_changes = meshes.plan().changes_until(t0);
    let mut state = State {
        t: t0,
        y: y0.clone(),
        case: case.clone(),
    };
    let case_toml = match out_dir {
        Some(_) => crate::case::resolved::to_toml(case, case_dir),
        None => String::new(),
    };
    files.write_initial(&summary, &state, &case_toml)?;
    let start = Instant::now();
    let checkpoint_path = files.path(CHECKPOINT_JSON);
    let summary_path = files.path(SUMMARY_JSON);
    let mut sink = Sink {
        physics: model,
        probes: &mut files.probes,
        shape: &mut files.shape,
        progress: progress.as_mut(),
        checkpoints: Checkpoints {
            path: checkpoint_path,
            case,
            method: case.solver.method.name(),
            every: options
                .checkpoint_every
                .or(from.as_ref().and_then(|cp| cp.checkpoint_every)),
            next: from.as_ref().map_or(1, |cp| cp.next_checkpoint),
            exact: integrator.reports_step_state(),
            wall_before,
            start,
            defaults_t_end: from
                .as_ref()
                .map_or(case.solver.t_end, Checkpoint::defaults_resolved_at),
        },
        stop: options.stop.as_deref(),
        skip_first: from.is_some(),
        interrupted: false,
        last_checkpoint: None,
        tension: TensionObserver::new(model),
        seabed: SeabedMonitor::new(model),
        winch: crate::output::winch::WinchMonitor::new(model),
        compensator: crate::output::compensator::CompensatorMonitor::new(model),
        running: summary_path.map(|path| RunningSummary {
            summary: summary.clone(),
            path,
            last: start,
            wall_before,
            start,
        }),
        pace: Pace::new(case, t0),
    };
    let result = if case.stages.is_empty() {
        crate::mesh::integrate(
            &meshes,
            first,
            integrator,
            t0,
            &y0,
            &case.solver,
            case.output.interval,
            &mut sink,
        )
    } else {
        // A staged winch program: one integration per stage (src/stages_run.rs).
        let (result, records) = crate::stages_run::integrate(
            model,
            &case.stages,
            &stage_models,
            integrator,
            (t0, &y0),
            &case.solver,
            case.output.interval,
            &mut sink,
        );
        summary.program = records;
        result
    };
    let Sink {
        interrupted,
        last_checkpoint,
        mut checkpoints,
        tension,
        seabed,
        pace,
        winch,
        compensator,
        ..
    } = sink;
    let wall_seconds = wall_before + start.elapsed().as_secs_f64();
    // The first error is the one reported: a writer that failed repeats it here.
    let flushed = files.flush();
    let (t_last, y_last) = match files.probes.last() {
        Some((t, y)) => (t, y.to_vec()),
        None => (t0, y0),
    };
    if let Some(p) = progress.as_mut() {
        let last_model = meshes.model_of_state(y_last.len()).unwrap_or(model);
        p.finish(snapshot(last_model, t_last, &y_last));
    }

    summary.status = Status::Ok;
    summary.seabed = seabed.as_ref().map(|m| m.summary().clone());
    summary.winch = winch.as_ref().map(|m| m.summary().clone());
    summary.compensator = compensator.as_ref().map(|m| m.summary().clone());
    summary.t_reached = t_last;
    if let crate::config::Motion::Program(p) = &case.motion {
        // A program of length stages: each stage's start is known before the run.
        summary.program = crate::stages_run::prescribed_records(p, t_last);
    }
    summary.samples = files.probes.rows();
    summary.wall_seconds = wall_seconds;
    summary.mesh_changes = meshes.plan().changes_until(t_last);
    (state.t, state.y) = (t_last, y_last);
    let mut failure = match (result, flushed) {
        (Ok(solution), Ok(())) => {
            summary.stats = solution.stats;
            (state.t, state.y) = (solution.t_end, solution.y_end);
            None
        }
        (Ok(sol), Err(e)) => {
            summary.stats = sol.stats;
            Some(format!("writing the outputs failed: {e}"))
        }
        (Err(e), _) if interrupted => {
            summary.stats = e.stats;
            summary.status = Status::Interrupted;
            let resume = match (last_checkpoint, &checkpoints.path) {
                (Some(tc), Some(path)) => format!(
                    "; `drumline resume {}` continues from t = {tc} s",
                    path.display()
                ),
                _ => String::new(),
            };
            summary.reason = Some(format!(
                "interrupted at t = {t_last} s (the last sample written){resume}"
            ));
            None
        }
        (Err(e), _) => {
            summary.stats = e.stats;
            Some(describe(&e))
        }
    };
    // A run that keeps checkpoints ends with one marked finished, so that resuming it
    // again says so instead of cutting the outputs back to an earlier checkpoint.
    let keeps_checkpoints = checkpoints.every.is_some() || from.is_some();
    if let Some(path) = checkpoints.path.clone().filter(|_| keeps_checkpoints) {
        if failure.is_none() && !interrupted {
            let last = checkpoints.make(state.t, &state.y, None, &files.probes, &files.shape);
            let finished = Checkpoint {
                finished: true,
                ..last
            };
            if let Err(e) = finished.write(&path) {
                failure = Some(format!("cannot write {CHECKPOINT_JSON}: {e}"));
            }
        }
    }
    let (statistics, mut warnings) = tension.finish(state.t);
    warnings.extend(pace.and_then(|p| p.warning));
    summary.tension_statistics = Some(statistics);
    warnings.extend(seabed.as_ref().and_then(SeabedMonitor::warning));
    warnings.extend(
        compensator
            .as_ref()
            .and_then(crate::output::compensator::CompensatorMonitor::warning),
    );
    // Where `auto` chose RK45 it weighed the stability limit already (method_reason).
    if summary.stats.stiffness_detected && case.request.method.is_some() {
        warnings.push(format!(
            "{} detected stiffness (its step limited by stability, not accuracy): an implicit \
             method (ida, cvode, arkode or galpha), or solver.method = \"auto\", may be much \
             cheaper here",
            summary.method
        ));
    }
    summary.warnings = warnings.clone();
    let failure = files.finish(&state, &mut summary, failure);

    if let Some(out_dir) = out_dir.filter(|_| options.plot) {
        plot_outputs(out_dir, case, &mut warnings);
    }
    let (probes, shape) = (files.probes.take_kept(), files.shape.take_kept());
    drop(files);
    let report = RunReport {
        dir: out_dir.map(Path::to_path_buf).unwrap_or_default(),
        summary,
        warnings,
        probes,
        shape,
    };
    match failure {
        None if interrupted => {
            let reason = report.summary.reason.clone().unwrap_or_default();
            Err(RunError::Interrupted {
                report: Box::new(report),
                reason,
            })
        }
        None => Ok(report),
        Some(reason) => Err(RunError::Failed {
            report: Box::new(report),
            reason,
        }),
    }
}

/// `summary.json` as it is while the run is going ("running" from `t0`).
fn initial_summary(
    case: &Case,
    files: &RunFiles,
    unknowns: usize,
    t0: f64,
    wall_before: f64,
    case_dir: &Path,
) -> Summary {
    Summary {
        title: case.title.clone(),
        drumline_version: env!("CARGO_PKG_VERSION").to_string(),
        source_commit: SOURCE_COMMIT.to_string(),
        method: case.solver.method.to_string(),
        method_reason: crate::estimate::method_choice::reason(case),
        status: Status::Running,
        reason: None,
        t_end: case.solver.t_end,
        t_reached: t0,
        samples: files.probes.rows(),
        elements: case.model.elements,
        unknowns,
        mesh_changes: Vec::new(),
        stats: Default::default(),
        tension_statistics: None,
        winch: None,
        compensator: None,
        program: Vec::new(),
        warnings: Vec::new(),
        seabed: None,
        wall_seconds: wall_before,
        columns: BTreeMap::from([
            (PROBES_CSV.to_string(), files.probes.column_units()),
            (
                SHAPE_CSV.to_string(),
                crate::output::channels::SHAPE_COLUMNS
                    .iter()
                    .map(|(n, u)| crate::output::channels::ColumnUnit::new(n, u))
                    .collect(),
            ),
        ]),
        case: Some(crate::case::resolved::to_json(case, case_dir)),
    }
}

/// `probes.svg` and `shape.svg` with a PNG of each; a plot that fails is a warning, not a
/// failed run.
fn plot_outputs(dir: &Path, case: &Case, warnings: &mut Vec<String>) {
    let title = &case.title;
    let csv = dir.join(PROBES_CSV);
    let svg = dir.join(PROBES_SVG);
    if let Err(e) = crate::plot::plot_probes(&csv, &svg, title, Some(case)) {
        // No half-written picture (a full disk).
        let _ = std::fs::remove_file(&svg);
        warnings.push(format!("cannot plot {}: {e}", csv.display()));
    }
    let shape = dir.join(SHAPE_CSV);
    let svg = dir.join(SHAPE_SVG);
    if let Err(e) = crate::plot::plot_shape(&shape, &svg, title, Some(case)) {
        let _ = std::fs::remove_file(&svg);
        warnings.push(format!("cannot plot {}: {e}", shape.display()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::fixtures::string_case;
    use crate::output::lock::DirLock;
    use crate::output::ProbeTable;
    use crate::output::STATE_JSON;
    use crate::problem::FirstOrderSystem;
    use crate::solver::{sample_times, FailureKind, Solution, SolveError, Stats};

    /// A run whose steps by 10 % of its time already project past 3x the estimate is
    /// called slow then (once), not at the end; one on its estimate never is; before 10 %
    /// it is called slow only once its steps exceed what 10 % allows.
    #[test]
    fn a_run_far_slower_than_its_estimate_says_so_at_ten_percent() {
        // Steps at a steady pace over the run: the first report, the warning kept, and
        // the note at the end.
        let pace = |steps_per_second: f64| {
            let mut p = Pace {
                t0: 0.0,
                t_end: 100.0,
                estimate: 1e5,
                max_steps: 1_000_000,
                method: "ida".into(),
                calls: 0,
                warning: None,
            };
            let n = (100.0 * steps_per_second) as u64;
            let mut found = None;
            for k in 0..=n {
                let t = k as f64 / steps_per_second;
                if let Some(w) = p.observe(t) {
                    assert!(found.is_none(), "reported twice");
                    found = Some((t, w));
                }
            }
            let note = p.note(100.0);
            (found, p.warning, note)
        };
        // On the estimate (1000 steps/s), and at 2.9x: never.
        assert_eq!(pace(1000.0), (None, None, None));
        assert_eq!(pace(2900.0).1, None);
        // At 5x: past 3e4 steps (3x the estimate's share at 10 %), before 10 % of the run.
        let (found, warning, note_at_end) = pace(5000.0);
        let (t, (note, text)) = found.unwrap();
        assert!((6.0..=6.01).contains(&t), "{t}");
        assert_eq!(note, "SLOW 5.0x est.");
        assert_eq!(warning.as_deref(), Some(text.as_str()));
        assert_eq!(note_at_end.as_deref(), Some("SLOW 5.0x est."));
        // At 20x: 2e6 steps projected at 1.5 s, past the step limit, which it names.
        let (found, _, _) = pace(20_000.0);
        let (t, (_, text)) = found.unwrap();
        assert!(t < 10.0, "{t}");
        assert!(
            text.contains("solver.max_steps = 1000000 near t = 50"),
            "{text}"
        );
    }

    /// Semi-implicit Euler with 20 substeps per sample: just enough of an integrator to
    /// exercise the run plumbing (samples, failure at `max_steps`) independently of RK45.
    struct Euler;

    impl Integrator for Euler {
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
            let fail = |t, kind, stats| SolveError::new(opts.method, t, kind, stats);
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
        // The case's method, whichever integrator ran it.
        assert_eq!(s.method, "rk45");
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
    fn a_stop_request_interrupts_with_a_checkpoint_that_resumes() {
        let dir = tempfile::tempdir().unwrap();
        let case = string_case();
        let stop = Arc::new(AtomicBool::new(false));
        let options = RunOptions {
            stop: Some(stop.clone()),
            ..opts()
        };
        stop.store(true, Ordering::SeqCst);
        let err = run_with(&case, &mut Euler, dir.path(), &options).unwrap_err();
        assert_eq!(err.exit_code(), ExitStatus::Interrupted.code());
        let s = Summary::read(&dir.path().join(SUMMARY_JSON)).unwrap();
        assert_eq!(s.status, Status::Interrupted);
        assert_eq!(s.samples, 1);
        let path = dir.path().join(CHECKPOINT_JSON);
        let cp = load_checkpoint(&path).unwrap();
        assert_eq!((cp.t, cp.probes_rows, cp.rk45.is_none()), (0.0, 1, true));
        // Resumed (with the case's own method, RK45), the run completes in place.
        stop.store(false, Ordering::SeqCst);
        let report = resume(&path, cp, Some((&case, case.solver.t_end)), &options).unwrap();
        assert_eq!(report.summary.status, Status::Ok);
        let table = ProbeTable::read(&dir.path().join(PROBES_CSV)).unwrap();
        assert_eq!(table.rows(), 11);
        assert_eq!(table.time()[..2], [0.0, 1e-3]);
    }

    #[test]
    fn a_busy_directory_or_a_file_as_directory_is_refused_before_any_work() {
        let dir = tempfile::tempdir().unwrap();
        let case = string_case();
        let held = DirLock::acquire(dir.path()).unwrap();
        let err = run_with(&case, &mut Euler, dir.path(), &opts()).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        let text = err.to_string();
        assert!(text.contains(&crate::output::lock::holder()), "{text}");
        assert!(!dir.path().join(PROBES_CSV).exists(), "no work done");
        drop(held);
        run_with(&case, &mut Euler, dir.path(), &opts()).unwrap();

        let file = dir.path().join("a-file");
        std::fs::write(&file, "mine").unwrap();
        let err = run_with(&case, &mut Euler, &file, &opts()).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().contains("not a directory"), "{err}");
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
    }

    #[test]
    fn a_finished_resume_says_so_and_changes_nothing_and_a_later_end_continues() {
        let dir = tempfile::tempdir().unwrap();
        let case = string_case();
        let options = RunOptions {
            checkpoint_every: Some(4e-3),
            ..opts()
        };
        run_with(&case, &mut Euler, dir.path(), &options).unwrap();
        let path = dir.path().join(CHECKPOINT_JSON);
        let cp = load_checkpoint(&path).unwrap();
        // The last checkpoint is the end (not the one at 8 ms), marked finished.
        assert!(cp.finished);
        assert_eq!((cp.t, cp.probes_rows), (0.01, 11));
        let files = [
            PROBES_CSV,
            SHAPE_CSV,
            SUMMARY_JSON,
            STATE_JSON,
            CHECKPOINT_JSON,
        ];
        let before: Vec<Vec<u8>> = files
            .iter()
            .map(|f| std::fs::read(dir.path().join(f)).unwrap())
            .collect();
        for _ in 0..2 {
            let cp = load_checkpoint(&path).unwrap();
            let report = resume(&path, cp, Some((&case, case.solver.t_end)), &opts()).unwrap();
            assert!(
                report.warnings[0].contains("finished"),
                "{:?}",
                report.warnings
            );
            assert_eq!(report.summary.t_reached, 0.01);
        }
        let after: Vec<Vec<u8>> = files
            .iter()
            .map(|f| std::fs::read(dir.path().join(f)).unwrap())
            .collect();
        assert!(before == after, "a finished resume changed the outputs");

        // Asked to go on to 15 ms, it appends the 5 samples after 10 ms.
        let cp = load_checkpoint(&path).unwrap();
        let report = resume(&path, cp, Some((&case, 0.015)), &opts()).unwrap();
        assert_eq!(report.summary.t_reached, 0.015);
        let table = ProbeTable::read(&dir.path().join(PROBES_CSV)).unwrap();
        assert_eq!(table.rows(), 16);
        let cp = load_checkpoint(&path).unwrap();
        assert!(cp.finished && cp.t == 0.015 && cp.probes_rows == 16);
    }

    #[test]
    fn a_new_run_removes_an_earlier_runs_checkpoint() {
        let dir = tempfile::tempdir().unwrap();
        let case = string_case();
        let stop = Arc::new(AtomicBool::new(true));
        let stopped = RunOptions {
            stop: Some(stop),
            ..opts()
        };
        let _ = run_with(&case, &mut Euler, dir.path(), &stopped).unwrap_err();
        assert!(dir.path().join(CHECKPOINT_JSON).exists());
        // Resuming the old checkpoint would cut this run's probes.csv back to its rows.
        run_with(&case, &mut Euler, dir.path(), &opts()).unwrap();
        assert!(!dir.path().join(CHECKPOINT_JSON).exists());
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
