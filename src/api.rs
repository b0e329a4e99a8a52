//! The library's entry point: load a case, run it in memory (or into a directory) and read
//! what it computed ([`run`] has an example); natural modes; comparisons of methods.

use crate::case::{self, CaseError};
use crate::compare::Comparison;
use crate::config::{Case, Method, MethodSetting};
use crate::output::{ProbeTable, Summary, SHAPE_CSV};
use crate::run::{run_in_memory, run_with, ProgressMode, RunError, RunOptions, RunReport};
use crate::solver::integrator_for;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

pub use crate::modes::{compute as modes, Mode, ModeKind, Modes, ModesError};

/// A case as loaded: its text, the overrides applied to it, and the validated [`Case`].
///
/// Overrides are `key.path=value` with the value in TOML syntax, exactly as the command
/// line's `--set` (a bare word such as `fixed` is read as a string).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedCase {
    text: String,
    /// The file the text was read from (refusals name it; the files a case names are
    /// read relative to its directory).
    source: Option<PathBuf>,
    overrides: Vec<String>,
    case: Case,
}

/// Read and validate a case file, as `drumline run FILE` does.
pub fn load(path: &Path) -> Result<LoadedCase, CaseError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CaseError::new("", format!("cannot read {}: {e}", path.display())))?;
    LoadedCase::new(text, Some(path.to_path_buf()), Vec::new())
}

/// Validate case text (TOML); files it names are read relative to the working directory.
pub fn load_str(text: &str) -> Result<LoadedCase, CaseError> {
    LoadedCase::new(text.to_string(), None, Vec::new())
}

impl LoadedCase {
    fn new(
        text: String,
        source: Option<PathBuf>,
        overrides: Vec<String>,
    ) -> Result<Self, CaseError> {
        let case = match &source {
            Some(path) => case::parse_file(&text, path, &overrides)?,
            None => case::parse(&text, &overrides)?,
        };
        Ok(Self {
            text,
            source,
            overrides,
            case,
        })
    }

    /// Re-create a case from what [`LoadedCase::parts`] gave (e.g. in another process).
    pub fn from_parts(
        text: String,
        source: Option<PathBuf>,
        overrides: Vec<String>,
    ) -> Result<Self, CaseError> {
        Self::new(text, source, overrides)
    }

    /// The text, the file it came from and the overrides: everything the case is made of.
    pub fn parts(&self) -> (&str, Option<&Path>, &[String]) {
        (&self.text, self.source.as_deref(), &self.overrides)
    }

    /// This case with `key` set to `value` (TOML syntax), validated like the rest.
    pub fn with(&self, key: &str, value: &str) -> Result<Self, CaseError> {
        self.with_overrides(&[format!("{key}={value}")])
    }

    /// This case with more overrides (`key.path=value`), applied after those it has.
    pub fn with_overrides(&self, more: &[String]) -> Result<Self, CaseError> {
        let mut overrides = self.overrides.clone();
        overrides.extend_from_slice(more);
        Self::new(self.text.clone(), self.source.clone(), overrides)
    }

    /// The validated case.
    pub fn case(&self) -> &Case {
        &self.case
    }

    /// The overrides applied, in order.
    pub fn overrides(&self) -> &[String] {
        &self.overrides
    }

    /// The file the case was read from, if any.
    pub fn source(&self) -> Option<&Path> {
        self.source.as_deref()
    }

    /// The case file's text with the overrides written in (comments and layout kept): a
    /// case file that loads to the same case (a file it names relative to its own
    /// directory is then relative to wherever the text is saved).
    pub fn to_toml(&self) -> String {
        case::overridden_text(&self.text, &self.overrides)
            .expect("the overrides applied once when the case was loaded")
    }
}

/// How to run a case.
#[derive(Debug, Clone, Default)]
pub struct RunSettings {
    /// The integration method (or `auto`: the case's estimate chooses), instead of the
    /// case's `solver.method`.
    pub method: Option<MethodSetting>,
    /// Write the outputs into this directory as `drumline run --out` does (the samples
    /// are returned all the same); `None`: no file is written.
    pub out: Option<PathBuf>,
    /// Set from elsewhere (another thread, a signal handler) to stop the run after the
    /// current step: it ends as [`RunError::Interrupted`] with what it computed.
    pub stop: Option<Arc<AtomicBool>>,
    /// A progress line on stderr.
    pub progress: ProgressMode,
}

/// What a run computed.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// The content of `summary.json`: what ran, how it ended, the solver's statistics, the
    /// columns of each table with their units.
    pub summary: Summary,
    /// The rows of `probes.csv`: one column per channel (`t`, `l`, `energy`, `v@0.5`,
    /// `N@0`, ...), the same numbers as the file's, bit for bit.
    pub probes: ProbeTable,
    /// The rows of `shape.csv` (long format: `t, node, xi, x, y, z, tension`, one row per
    /// node and snapshot).
    pub shape: ProbeTable,
    /// Things worth telling the user that did not stop the run.
    pub warnings: Vec<String>,
    /// The output directory, when one was asked for.
    pub dir: Option<PathBuf>,
}

impl RunResult {
    /// The SI unit of a column of [`RunResult::probes`] (or, failing that, of
    /// [`RunResult::shape`]), as `summary.json` lists it.
    pub fn unit(&self, column: &str) -> Option<&str> {
        self.summary
            .columns
            .values()
            .flatten()
            .find(|c| c.name == column)
            .map(|c| c.unit.as_str())
    }

    /// The unit of a column of [`RunResult::shape`].
    pub fn shape_unit(&self, column: &str) -> Option<&str> {
        self.summary
            .columns
            .get(SHAPE_CSV)?
            .iter()
            .find(|c| c.name == column)
            .map(|c| c.unit.as_str())
    }
}

impl From<RunReport> for RunResult {
    /// The result of a run's report (a failed or interrupted run's included); a report of
    /// a run that kept no samples gives empty tables.
    fn from(r: RunReport) -> Self {
        let dir = (!r.dir.as_os_str().is_empty()).then_some(r.dir);
        let empty = |names: Vec<String>| ProbeTable {
            columns: vec![Vec::new(); names.len()],
            names,
        };
        let names = |file: &str| -> Vec<String> {
            r.summary
                .columns
                .get(file)
                .map(|cols| cols.iter().map(|c| c.name.clone()).collect())
                .unwrap_or_default()
        };
        let probes = r
            .probes
            .unwrap_or_else(|| empty(names(crate::output::PROBES_CSV)));
        let shape = r.shape.unwrap_or_else(|| empty(names(SHAPE_CSV)));
        RunResult {
            summary: r.summary,
            probes,
            shape,
            warnings: r.warnings,
            dir,
        }
    }
}

/// Run a case: in memory, or also into [`RunSettings::out`]. A case the model refuses is
/// [`RunError::Input`] (nothing run); a run that stops early is [`RunError::Failed`] or
/// [`RunError::Interrupted`], with what it computed.
/// [`RunResult::from`] turns that report into the same result as a finished run's. Runs
/// are independent of one another (each has its own model, integrator and SUNDIALS
/// context): several may run on several threads at once.
///
/// ```
/// use drumline::api::{self, RunSettings};
///
/// // The paper's 0.5 m laboratory string, its first mode plucked, on 8 elements.
/// let case = api::load_str(
///     r#"
///     title = "plucked string"
///     [cable]
///     length = 0.5
///     mass_per_length = 0.1
///     axial_stiffness = 1e4
///     [end]
///     condition = "fixed"
///     [tension]
///     model = "constant"
///     value = 40.0
///     [initial]
///     v = { shape = "sine", amplitude = 0.002 }
///     [solver]
///     t_end = 0.05
///     "#,
/// )?
/// .with("model.elements", "8")?;
///
/// // In memory: no file is written.
/// let result = api::run(&case, &RunSettings::default())?;
/// assert_eq!(result.summary.status, drumline::output::Status::Ok);
/// let t = result.probes.time();
/// let v_mid = result.probes.column("v@0.5").expect("a probe at x/l = 0.5");
/// assert_eq!(result.unit("v@0.5"), Some("m"));
/// assert_eq!(t.len(), v_mid.len());
/// // Transverse period 2 l / sqrt(H / rho) = 0.05 s: back near the start after one period.
/// assert!((v_mid[t.len() - 1] - v_mid[0]).abs() < 0.1 * v_mid[0]);
///
/// // The lowest natural frequency: the string's sqrt(H / rho) / (2 l) = 20 Hz.
/// let modes = api::modes(case.case(), 1)?;
/// assert!((modes.modes[0].frequency_hz - 20.0).abs() < 0.5);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run(case: &LoadedCase, settings: &RunSettings) -> Result<RunResult, RunError> {
    let case_dir = case.source().and_then(Path::parent).map(Path::to_path_buf);
    run_resolved(case.case(), settings, case_dir)
}

/// [`run`] for a case built in code (a [`Case`] value rather than a case file).
pub fn run_case(case: &Case, settings: &RunSettings) -> Result<RunResult, RunError> {
    run_resolved(case, settings, None)
}

/// [`run_case`] with the folder that the case's relative file names (a vessel record)
/// resolve against, for the resolved case the summary records.
fn run_resolved(
    case: &Case,
    settings: &RunSettings,
    case_dir: Option<PathBuf>,
) -> Result<RunResult, RunError> {
    let mut case = case.clone();
    if let Some(setting) = settings.method {
        case = crate::estimate::settings::with_method(&case, setting.method())?;
    }
    let options = RunOptions {
        progress: settings.progress,
        label: String::new(),
        plot: settings.out.is_some(),
        checkpoint_every: None,
        stop: settings.stop.clone(),
        keep: true,
        case_dir,
    };
    let mut integrator = integrator_for(case.solver.method);
    let report = match &settings.out {
        Some(dir) => run_with(&case, integrator.as_mut(), dir, &options),
        None => run_in_memory(&case, integrator.as_mut(), &options),
    };
    report.map(RunResult::from)
}

/// One case computed by several methods, and how their results differ.
#[derive(Debug, Clone, PartialEq)]
pub struct Compared {
    /// Per channel, the largest difference between each pair of methods; per method, the
    /// cost (the content of `comparison.json`).
    pub comparison: Comparison,
    /// Each method's result, in the order given (a failed run's samples up to its failure).
    pub runs: Vec<RunResult>,
    /// `method: reason` of each run that failed.
    pub failed: Vec<String>,
}

/// Run `case` with each of `methods` (at least two, each once) and compare the results
/// over their common samples. With [`RunSettings::out`], each run writes into
/// `out/<method>/` (as `drumline compare --out` does).
pub fn compare(
    case: &LoadedCase,
    methods: &[Method],
    settings: &RunSettings,
) -> Result<Compared, RunError> {
    check_methods(methods)?;
    let mut runs = Vec::new();
    let mut failed = Vec::new();
    for &m in methods {
        let each = RunSettings {
            method: Some(m.into()),
            out: settings.out.as_ref().map(|d| d.join(m.name())),
            ..settings.clone()
        };
        let result = match run(case, &each) {
            Ok(r) => r,
            Err(RunError::Failed { report, reason }) => {
                failed.push(format!("{}: {reason}", m.name()));
                RunResult::from(*report)
            }
            Err(e) => return Err(e),
        };
        runs.push(result);
    }
    let tables: Vec<(Summary, ProbeTable)> = runs
        .iter()
        .map(|r| (r.summary.clone(), r.probes.clone()))
        .collect();
    Ok(Compared {
        comparison: Comparison::new(&case.case().title, &tables),
        runs,
        failed,
    })
}

/// At least two methods, none twice (the command line's rule).
pub(crate) fn check_methods(methods: &[Method]) -> Result<(), RunError> {
    for (i, m) in methods.iter().enumerate() {
        if methods[..i].contains(m) {
            return Err(RunError::Input(format!(
                "method `{}` given twice",
                m.name()
            )));
        }
    }
    if methods.len() < 2 {
        return Err(RunError::Input(
            "--methods needs at least two methods, e.g. cvode,rk45".into(),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::{Status, Summary, PROBES_CSV, SUMMARY_JSON};
    use std::sync::atomic::Ordering;

    /// The plucked string shared with the Python package's tests (the file says what it is).
    const STRING: &str = include_str!("../tests/fixtures/plucked-string.toml");

    /// The 1-based line of the first line of `text` that contains `what`.
    fn line_of(text: &str, what: &str) -> usize {
        1 + text.lines().position(|l| l.contains(what)).unwrap()
    }

    fn bits(t: &ProbeTable) -> Vec<Vec<u64>> {
        t.columns
            .iter()
            .map(|c| c.iter().map(|x| x.to_bits()).collect())
            .collect()
    }

    /// The summary with its one measured (not computed) field cleared.
    fn computed(s: &Summary) -> Summary {
        Summary {
            wall_seconds: 0.0,
            ..s.clone()
        }
    }

    #[test]
    fn a_run_in_memory_is_the_run_on_disk_bit_for_bit() {
        let case = load_str(STRING).unwrap();
        let dir = tempfile::tempdir().unwrap();
        for method in Method::ALL {
            let mem = run(
                &case,
                &RunSettings {
                    method: Some(method.into()),
                    ..Default::default()
                },
            )
            .unwrap();
            assert_eq!(mem.dir, None);
            let out = dir.path().join(method.name());
            let disk = run(
                &case,
                &RunSettings {
                    method: Some(method.into()),
                    out: Some(out.clone()),
                    ..Default::default()
                },
            )
            .unwrap();
            // The files, read back (shortest round-trip decimals parse to the same bits).
            let probes = ProbeTable::read(&out.join(PROBES_CSV)).unwrap();
            let shape = ProbeTable::read(&out.join(SHAPE_CSV)).unwrap();
            let summary = Summary::read(&out.join(SUMMARY_JSON)).unwrap();
            assert_eq!(probes.names, mem.probes.names);
            assert_eq!(bits(&probes), bits(&mem.probes), "{method}");
            assert_eq!(shape.names, mem.shape.names);
            assert_eq!(bits(&shape), bits(&mem.shape), "{method}");
            assert_eq!(computed(&summary), computed(&mem.summary), "{method}");
            assert_eq!(bits(&disk.probes), bits(&mem.probes));
            // 0.02 s at 1 ms; snapshots at 0, 5, 10, 15, 20 ms of 7 nodes.
            assert_eq!(mem.probes.rows(), 21);
            assert_eq!(mem.shape.rows(), 5 * 7);
            assert_eq!(mem.summary.samples, 21);
            assert_eq!(mem.unit("N@0"), Some("N"));
            assert_eq!(mem.shape_unit("tension"), Some("N"));
            assert_eq!(mem.shape_unit("N@0"), None);
        }
    }

    #[test]
    fn runs_on_several_threads_give_the_sequential_results() {
        let case = load_str(STRING).unwrap();
        let settings = |m: Method| RunSettings {
            method: Some(m.into()),
            ..Default::default()
        };
        // Every method twice: 8 runs, each integrator type on two threads at once.
        let methods: Vec<Method> = Method::ALL.iter().chain(&Method::ALL).copied().collect();
        let sequential: Vec<RunResult> = methods
            .iter()
            .map(|&m| run(&case, &settings(m)).unwrap())
            .collect();
        let parallel: Vec<RunResult> = std::thread::scope(|s| {
            let handles: Vec<_> = methods
                .iter()
                .map(|&m| {
                    let case = &case;
                    s.spawn(move || run(case, &settings(m)).unwrap())
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for (a, b) in sequential.iter().zip(&parallel) {
            assert_eq!(bits(&a.probes), bits(&b.probes), "{}", a.summary.method);
            assert_eq!(bits(&a.shape), bits(&b.shape));
            assert_eq!(computed(&a.summary), computed(&b.summary));
        }
    }

    #[test]
    fn overrides_are_validated_and_written_into_the_text() {
        let case = load_str(STRING).unwrap();
        let finer = case.with("model.elements", "12").unwrap();
        assert_eq!(finer.case().model.elements, 12);
        assert_eq!(case.case().model.elements, 6);
        assert_eq!(finer.overrides(), ["model.elements=12"]);
        // The text with the override written in loads to the same case.
        let text = finer.to_toml();
        assert!(text.contains("elements = 12"), "{text}");
        assert_eq!(load_str(&text).unwrap().case(), finer.case());
        // A refused override names its key, as `--set` does.
        let e = case.with("model.elements", "1").unwrap_err();
        assert_eq!(e.key, "model.elements");
        let e = case.with("cable.lenght", "1").unwrap_err();
        assert_eq!(e.key, "cable.lenght");
        assert!(e.reason.contains("cable.length"), "{e}");
        // A refusal in the text says where.
        let e = load_str(&STRING.replace("0.1\n", "-0.1\n")).unwrap_err();
        assert_eq!(e.key, "cable.mass_per_length");
        assert_eq!(
            e.location.map(|l| l.line),
            Some(line_of(STRING, "mass_per_length"))
        );
    }

    #[test]
    fn a_case_file_is_named_in_its_refusals() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("string.toml");
        std::fs::write(&path, STRING).unwrap();
        let case = load(&path).unwrap();
        assert_eq!(case.source(), Some(path.as_path()));
        let e = case.with("model.elements", "0").unwrap_err();
        assert_eq!(e.key, "model.elements");
        let bad = path.with_file_name("bad.toml");
        std::fs::write(&bad, STRING.replace("elements = 6", "elements = 0")).unwrap();
        let e = load(&bad).unwrap_err();
        let at = e.location.unwrap();
        let line = line_of(STRING, "elements = 6");
        assert_eq!((at.file.as_deref(), at.line), (bad.to_str(), line));
    }

    #[test]
    fn a_failed_run_keeps_its_samples() {
        // RK45 limited to 30 steps stops before the end, after some samples.
        let case = load_str(STRING)
            .unwrap()
            .with("solver.max_steps", "30")
            .unwrap();
        let settings = RunSettings {
            method: Some(Method::Rk45.into()),
            ..Default::default()
        };
        let Err(RunError::Failed { report, reason }) = run(&case, &settings) else {
            panic!("30 steps do not reach 0.02 s");
        };
        assert!(reason.contains("steps"), "{reason}");
        let r = RunResult::from(*report);
        assert_eq!(r.summary.status, Status::Failed);
        let t = r.probes.time();
        assert!(!t.is_empty() && t.len() < 21);
        assert_eq!(*t.last().unwrap(), r.summary.t_reached);
        assert_eq!(r.probes.rows() as u64, r.summary.samples);
    }

    #[test]
    fn a_stop_request_interrupts_with_the_samples_so_far() {
        let case = load_str(STRING).unwrap();
        let stop = Arc::new(AtomicBool::new(true));
        let settings = RunSettings {
            stop: Some(stop.clone()),
            ..Default::default()
        };
        let Err(RunError::Interrupted { report, .. }) = run(&case, &settings) else {
            panic!("a stop request before the start interrupts the run");
        };
        assert!(stop.load(Ordering::SeqCst));
        let r = RunResult::from(*report);
        assert_eq!(r.summary.status, Status::Interrupted);
        // The initial sample (t = 0) is written before the first step.
        assert!(r.probes.rows() >= 1);
        assert_eq!(r.probes.time()[0], 0.0);
    }

    #[test]
    fn compare_in_memory_is_the_comparison_of_the_runs() {
        let case = load_str(STRING).unwrap();
        let methods = [Method::Rk45, Method::Cvode];
        let c = compare(&case, &methods, &RunSettings::default()).unwrap();
        assert!(c.failed.is_empty());
        assert_eq!(c.comparison.samples, 21);
        let names: Vec<&str> = c
            .comparison
            .methods
            .iter()
            .map(|m| m.method.as_str())
            .collect();
        assert_eq!(names, ["rk45", "cvode"]);
        // The largest difference of v@0.5, recomputed from the two runs' columns.
        let v = |r: &RunResult| r.probes.column("v@0.5").unwrap().to_vec();
        let d = crate::signal::max_abs_diff(&v(&c.runs[0]), &v(&c.runs[1]));
        let ch = c
            .comparison
            .channels
            .iter()
            .find(|c| c.channel == "v@0.5")
            .unwrap();
        assert_eq!(ch.pairs[0].max_abs_diff, d);
        // Both methods meet their tolerances: the 2 mm pluck agrees to far less than 1%.
        assert!(d < 0.01 * 0.002, "{d}");
        assert!(compare(&case, &[Method::Rk45], &RunSettings::default()).is_err());
        let twice = compare(&case, &[Method::Ida, Method::Ida], &RunSettings::default());
        assert!(twice.unwrap_err().to_string().contains("twice"));
    }
}
