//! The native half of the `drumline` Python package: thin bindings of [`drumline::api`], whose
//! results `python/drumline/` turns into pandas / xarray objects (docs/python.md).

use drumline::api::{self, LoadedCase, RunResult, RunSettings};
use drumline::case::CaseError;
use drumline::config::{Method, MethodSetting};
use drumline::output::ProbeTable;
use drumline::run::RunError;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

/// How often a waiting run looks for a signal (Ctrl-C) from Python.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// `drumline._errors.CaseError(message, key, line, column, file)`.
fn case_error(py: Python<'_>, e: &CaseError) -> PyErr {
    let at = e.location.as_ref();
    let args = (
        e.to_string(),
        e.key.clone(),
        at.map(|l| l.line),
        at.map(|l| l.column),
        at.and_then(|l| l.file.clone()),
    );
    let made = py
        .import("drumline._errors")
        .and_then(|m| m.getattr("CaseError"))
        .and_then(|c| c.call1(args));
    match made {
        Ok(err) => PyErr::from_value(err),
        Err(e) => e,
    }
}

/// A loaded case (text, overrides, the validated case).
#[pyclass(module = "drumline._native", frozen)]
struct Case {
    inner: LoadedCase,
}

#[pymethods]
impl Case {
    /// The case file's text with the overrides written in.
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// This case with more `key.path=value` overrides.
    fn with_overrides(&self, py: Python<'_>, overrides: Vec<String>) -> PyResult<Case> {
        let inner = self
            .inner
            .with_overrides(&overrides)
            .map_err(|e| case_error(py, &e))?;
        Ok(Case { inner })
    }

    /// `(text, source file or None, overrides)`.
    fn parts(&self) -> (String, Option<String>, Vec<String>) {
        let (text, source, overrides) = self.inner.parts();
        (
            text.to_string(),
            source.map(|p| p.display().to_string()),
            overrides.to_vec(),
        )
    }

    /// The resolved case as JSON: what `drumline check --json` prints (every default
    /// filled in, case-file spellings), itself a case file's content.
    fn resolved_json(&self) -> String {
        // The directory the case's own file names are relative to, as `check` takes it.
        let base = self
            .inner
            .source()
            .and_then(std::path::Path::parent)
            .unwrap_or(std::path::Path::new(""));
        drumline::case::resolved::to_json(self.inner.case(), base).to_string()
    }

    /// The case's title.
    #[getter]
    fn title(&self) -> String {
        self.inner.case().title.clone()
    }
}

/// A flag that stops the runs given it (a sweep's Ctrl-C, set from the main thread).
#[pyclass(module = "drumline._native", frozen)]
#[derive(Default)]
struct Stop {
    flag: Arc<AtomicBool>,
}

#[pymethods]
impl Stop {
    #[new]
    fn new() -> Self {
        Self::default()
    }

    /// Ask every run holding this flag to stop after its current step.
    fn set(&self) {
        self.flag.store(true, Ordering::SeqCst);
    }

    fn is_set(&self) -> bool {
        self.flag.load(Ordering::SeqCst)
    }
}

/// A case given as JSON (a dict of sections, as `Case.resolved()` gives) as TOML text.
#[pyfunction]
fn toml_of_json(json: &str) -> PyResult<String> {
    use serde::Deserialize;
    let value: serde_json::Value =
        serde_json::from_str(json).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let table = toml::Table::deserialize(value)
        .map_err(|e| PyValueError::new_err(format!("not a case (a dict of sections): {e}")))?;
    toml::to_string(&table).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Load a case file (`is_path`) or case text, with overrides.
#[pyfunction]
#[pyo3(signature = (text, source=None, overrides=Vec::new()))]
fn load(
    py: Python<'_>,
    text: Option<String>,
    source: Option<String>,
    overrides: Vec<String>,
) -> PyResult<Case> {
    let loaded = match (text, source) {
        (Some(text), source) => LoadedCase::from_parts(text, source.map(PathBuf::from), overrides),
        (None, Some(path)) => {
            api::load(std::path::Path::new(&path)).and_then(|c| c.with_overrides(&overrides))
        }
        (None, None) => return Err(PyValueError::new_err("neither case text nor a file")),
    };
    loaded
        .map(|inner| Case { inner })
        .map_err(|e| case_error(py, &e))
}

/// A table as `(names, columns)`, each column the bytes of its little-endian `f64`s.
fn table<'py>(py: Python<'py>, t: &ProbeTable) -> (Vec<String>, Vec<Bound<'py, PyBytes>>) {
    let columns = t
        .columns
        .iter()
        .map(|c| {
            let bytes: Vec<u8> = c.iter().flat_map(|x| x.to_le_bytes()).collect();
            PyBytes::new(py, &bytes)
        })
        .collect();
    (t.names.clone(), columns)
}

/// The raw result handed to Python: `(summary JSON, probes, shape, warnings, dir, sweep
/// cells)`, the cells as `drumline sweep` tabulates the run (one definition,
/// `drumline::sweep::cells::result_cells`).
type Raw<'py> = (
    String,
    (Vec<String>, Vec<Bound<'py, PyBytes>>),
    (Vec<String>, Vec<Bound<'py, PyBytes>>),
    Vec<String>,
    Option<String>,
    Vec<(String, String)>,
);

fn raw<'py>(py: Python<'py>, r: &RunResult) -> PyResult<Raw<'py>> {
    let value =
        serde_json::to_value(&r.summary).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let cells = drumline::sweep::cells::result_cells(&value, &r.probes)
        .into_iter()
        .collect();
    Ok((
        value.to_string(),
        table(py, &r.probes),
        table(py, &r.shape),
        r.warnings.clone(),
        r.dir.as_ref().map(|d| d.display().to_string()),
        cells,
    ))
}

/// How a run ended, for the Python side: `(kind, message, key, result, pending
/// exception)` with kind `ok`, `failed`, `interrupted`, `input` or `io`; `key` is the case
/// key an `input` error names ([`RunError::key`]), empty for none.
type Outcome<'py> = (
    &'static str,
    String,
    String,
    Option<Raw<'py>>,
    Option<PyErr>,
);

fn outcome<'py>(
    py: Python<'py>,
    result: Result<RunResult, RunError>,
    pending: Option<PyErr>,
) -> PyResult<Outcome<'py>> {
    let none = String::new;
    Ok(match result {
        Ok(r) => ("ok", none(), none(), Some(raw(py, &r)?), pending),
        Err(RunError::Failed { report, reason }) => (
            "failed",
            reason,
            none(),
            Some(raw(py, &RunResult::from(*report))?),
            pending,
        ),
        Err(RunError::Interrupted { report, reason }) => (
            "interrupted",
            reason,
            none(),
            Some(raw(py, &RunResult::from(*report))?),
            pending,
        ),
        Err(e @ (RunError::Case(_) | RunError::Setting(_) | RunError::Input(_))) => {
            let key = e.key().unwrap_or_default().to_string();
            ("input", e.to_string(), key, None, pending)
        }
        Err(e @ RunError::Io { .. }) => ("io", e.to_string(), none(), None, pending),
    })
}

fn method(name: Option<&str>) -> PyResult<Option<MethodSetting>> {
    name.map(|n| n.parse::<MethodSetting>().map_err(PyValueError::new_err))
        .transpose()
}

/// Run `job` on its own thread with the GIL released; every [`SIGNAL_POLL`] look for a
/// Python signal (Ctrl-C in the main thread): on one, ask the run to stop, wait for it
/// (it ends as interrupted, with what it computed) and hand the exception back.
fn run_detached<T: Send + 'static>(
    py: Python<'_>,
    stop: Arc<AtomicBool>,
    job: impl FnOnce() -> T + Send + 'static,
) -> PyResult<(T, Option<PyErr>)> {
    let (tx, rx) = mpsc::channel();
    let worker = std::thread::Builder::new()
        .name("drumline-run".into())
        .spawn(move || {
            // The receiver waits for this; it cannot be gone before.
            let _ = tx.send(job());
        })
        .map_err(|e| PyValueError::new_err(format!("cannot start the run: {e}")))?;
    let mut pending = None;
    let mut rx = rx;
    let value = loop {
        // The receiver travels into the detached closure and back (it is Send, not Sync).
        let (got, back) = py.detach(move || (rx.recv_timeout(SIGNAL_POLL), rx));
        rx = back;
        match got {
            Ok(v) => break v,
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if pending.is_none() {
                    if let Err(e) = py.check_signals() {
                        stop.store(true, Ordering::SeqCst);
                        pending = Some(e);
                    }
                }
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                let _ = worker.join();
                return Err(PyValueError::new_err(
                    "the run stopped unexpectedly (a bug)",
                ));
            }
        }
    };
    let _ = worker.join();
    Ok((value, pending))
}

/// Run a case (in memory, or also into `out`); `stop` also stops it when set.
#[pyfunction]
#[pyo3(signature = (case, method_name=None, out=None, stop=None))]
fn run<'py>(
    py: Python<'py>,
    case: &Case,
    method_name: Option<&str>,
    out: Option<String>,
    stop: Option<&Stop>,
) -> PyResult<Outcome<'py>> {
    let stop = stop.map_or_else(Arc::default, |s| s.flag.clone());
    let settings = RunSettings {
        method: method(method_name)?,
        out: out.map(PathBuf::from),
        stop: Some(stop.clone()),
        ..Default::default()
    };
    let loaded = case.inner.clone();
    let (result, pending) = run_detached(py, stop, move || api::run(&loaded, &settings))?;
    outcome(py, result, pending)
}

/// Compare methods: `(kind, message, key, (comparison JSON, [outcome per method],
/// failures), pending exception)`.
#[pyfunction]
#[pyo3(signature = (case, methods, out=None))]
#[allow(clippy::type_complexity)]
fn compare<'py>(
    py: Python<'py>,
    case: &Case,
    methods: Vec<String>,
    out: Option<String>,
) -> PyResult<(
    &'static str,
    String,
    String,
    Option<(String, Vec<Raw<'py>>, Vec<String>)>,
    Option<PyErr>,
)> {
    let methods = methods
        .iter()
        .map(|m| m.parse::<Method>().map_err(PyValueError::new_err))
        .collect::<PyResult<Vec<Method>>>()?;
    let stop = Arc::new(AtomicBool::new(false));
    let settings = RunSettings {
        out: out.map(PathBuf::from),
        stop: Some(stop.clone()),
        ..Default::default()
    };
    let loaded = case.inner.clone();
    let (result, pending) =
        run_detached(py, stop, move || api::compare(&loaded, &methods, &settings))?;
    match result {
        Ok(c) => {
            let json = serde_json::to_string(&c.comparison)
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
            let runs = c.runs.iter().map(|r| raw(py, r)).collect::<PyResult<_>>()?;
            Ok((
                "ok",
                String::new(),
                String::new(),
                Some((json, runs, c.failed)),
                pending,
            ))
        }
        Err(e) => {
            let (kind, message, key, _, pending) = outcome(py, Err(e), pending)?;
            Ok((kind, message, key, None, pending))
        }
    }
}

/// The lowest `count` natural modes as `modes.json` (JSON text).
#[pyfunction]
fn modes(case: &Case, count: usize) -> PyResult<String> {
    let m =
        api::modes(case.inner.case(), count).map_err(|e| PyValueError::new_err(e.to_string()))?;
    serde_json::to_string(&m.to_json()).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The most probable maximum of `maxima` (the library's Gumbel fit, [`drumline::stats`]).
#[pyfunction]
fn mpm(maxima: Vec<f64>) -> PyResult<f64> {
    drumline::stats::mpm(&maxima).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The Gumbel law fitted to `maxima`: `(location, scale)`.
#[pyfunction]
fn gumbel_fit(maxima: Vec<f64>) -> PyResult<(f64, f64)> {
    drumline::stats::Gumbel::fit_moments(&maxima)
        .map(|g| (g.location, g.scale))
        .map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The native module `drumline._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Case>()?;
    m.add_class::<Stop>()?;
    m.add_function(wrap_pyfunction!(toml_of_json, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(mpm, m)?)?;
    m.add_function(wrap_pyfunction!(gumbel_fit, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
