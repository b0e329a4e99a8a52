//! `drumline sweep`: one case over a grid of key values (or a samples file) and sea-state seeds, on
//! threads, into one directory, resumable, sharded and merged (docs/sweeps.md).

pub mod cells;
pub mod extremes;
pub(crate) mod extremes_plot;
pub(crate) mod heatmap;
pub(crate) mod plan;
pub mod summary;
pub(crate) mod table;

pub(crate) use plan::{Plan, PlannedRun};
pub use table::Table;

use crate::exit::{ExitStatus, Failure};
use crate::output::files::{refuse_a_file, OpenError};
use crate::output::lock::{DirLock, LockError};
use crate::output::{read_json, write_json, Status, Summary, SUMMARY_JSON};
use crate::run::{run_case, RunError, RunOptions};
use extremes::ExtremesOptions;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use table::Row;

/// `sweep.csv`: one row per run.
pub(crate) const SWEEP_CSV: &str = "sweep.csv";
/// `summary.csv`: one row per grid point (with `--seeds`).
pub(crate) const SUMMARY_CSV: &str = "summary.csv";
/// `sweep.json`: the plan of the sweep in a directory.
pub(crate) const SWEEP_JSON: &str = "sweep.json";
/// The folder of the run directories.
pub(crate) const RUNS_DIR: &str = "runs";

/// How to run a sweep.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// The sweep's directory.
    pub out: PathBuf,
    /// Runs at once (threads); 0: the machine's cores.
    pub jobs: usize,
    /// `(i, n)`: run only the i-th (1-based) of n shards: runs i, i + n, i + 2n, ...
    pub shard: Option<(usize, usize)>,
    /// One line per finished run on stderr.
    pub progress: bool,
    /// Set (by Ctrl-C) to stop: running runs are interrupted, no new one starts.
    pub stop: Option<Arc<AtomicBool>>,
    /// What `summary.csv`'s extremes are stated for (with seeds).
    pub extremes: ExtremesOptions,
}

/// What a sweep did.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// `sweep.csv` as written.
    pub table: Table,
    /// `summary.csv` as written (with seeds).
    pub summary: Option<Table>,
    /// The swept keys (the summary's first columns).
    pub keys: Vec<String>,
    /// Runs done now.
    pub ran: usize,
    /// Runs found finished (`status = ok`) and skipped.
    pub skipped: usize,
    /// The runs that did not finish, `id: reason`.
    pub failed: Vec<String>,
    /// Stopped on request before every run was done.
    pub interrupted: bool,
}

impl Outcome {
    /// Success, or the exit status of the first kind of trouble (interrupted before
    /// failed): the failures are listed in the message.
    pub fn result(&self) -> Result<(), Failure> {
        if self.interrupted {
            return Err(Failure::new(
                ExitStatus::Interrupted,
                "sweep interrupted: rerun the same command to finish it",
            ));
        }
        if self.failed.is_empty() {
            return Ok(());
        }
        Err(Failure::failed(format!(
            "{} of {} runs did not finish: {}",
            self.failed.len(),
            self.table.rows.len(),
            self.failed.join("; ")
        )))
    }
}

/// `sweep.json`: what a sweep directory holds, to resume it, refuse another sweep into
/// it, and merge shards.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Record {
    /// The drumline version that ran it.
    pub drumline_version: String,
    /// The case text.
    pub case: String,
    /// Overrides applied to every run.
    pub overrides: Vec<String>,
    /// The swept keys.
    pub keys: Vec<String>,
    /// Their values at each point.
    pub points: Vec<Vec<String>>,
    /// Seeds per point (0: none).
    pub seeds: u64,
    /// `[i, n]` for a shard.
    pub shard: Option<(usize, usize)>,
}

impl Record {
    fn of(plan: &Plan, shard: Option<(usize, usize)>) -> Record {
        Record {
            drumline_version: env!("CARGO_PKG_VERSION").into(),
            case: plan.case_text.clone(),
            overrides: plan.overrides.clone(),
            keys: plan.keys.clone(),
            points: plan.points.clone(),
            seeds: plan.seeds,
            shard,
        }
    }

    /// The same sweep, whichever shard.
    fn same_sweep(&self, other: &Record) -> bool {
        Record {
            shard: None,
            ..self.clone()
        } == Record {
            shard: None,
            ..other.clone()
        }
    }
}

fn lock(dir: &Path) -> Result<DirLock, Failure> {
    refuse_a_file(dir).map_err(|e| match e {
        OpenError::Refused(m) => Failure::bad_input(m),
        OpenError::Io { what, source } => Failure::failed(format!("{what}: {source}")),
    })?;
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::failed(format!("cannot create {}: {e}", dir.display())))?;
    DirLock::acquire(dir).map_err(|e| match e {
        LockError::Busy { .. } => Failure::bad_input(e.to_string()),
        LockError::Io { .. } => Failure::failed(e.to_string()),
    })
}

/// Parse `--shard I/N`.
pub(crate) fn parse_shard(text: &str) -> Result<(usize, usize), Failure> {
    let bad = || {
        Failure::bad_input(format!(
            "--shard {text}: expected I/N with 1 <= I <= N (e.g. 3/8, or \
             $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)"
        ))
    };
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if i == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

/// Run the sweep `plan` into `options.out`: every run's case is validated first (bad
/// input refused before any work), the directory is locked, finished runs are skipped,
/// the others run on `jobs` threads; `sweep.csv` (and `summary.csv` with seeds) is
/// rewritten after each run. A failed run does not stop the sweep: it is listed in
/// [`Outcome::failed`] (see [`Outcome::result`] for the exit status).
pub fn run(plan: &Plan, options: &SweepOptions) -> Result<Outcome, Failure> {
    let runs = plan.runs()?;
    let mine: Vec<&PlannedRun> = match options.shard {
        None => runs.iter().collect(),
        Some((i, n)) => runs.iter().skip(i - 1).step_by(n).collect(),
    };
    let out = &options.out;
    let _lock = lock(out)?;
    let record = Record::of(plan, options.shard);
    let record_path = out.join(SWEEP_JSON);
    match read_json::<Record>(&record_path) {
        Ok(old) if old != record => {
            return Err(Failure::bad_input(format!(
                "{} holds another sweep (its {SWEEP_JSON} differs: another case, keys, \
                 values, seeds, shard or drumline version): give a new --out",
                out.display()
            )))
        }
        Ok(_) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            write_json(&record, &record_path, true)
                .map_err(|e| Failure::failed(format!("{}: {e}", record_path.display())))?
        }
        Err(e) => return Err(Failure::bad_input(e.to_string())),
    }
    let dir_of = |r: &PlannedRun| out.join(RUNS_DIR).join(&r.id);
    // Finished runs are kept; the rest run (again, from the start).
    let mut rows: Vec<Row> = Vec::with_capacity(mine.len());
    let mut todo = Vec::new();
    for (k, r) in mine.iter().enumerate() {
        let finished = Summary::read(&dir_of(r).join(SUMMARY_JSON))
            .is_ok_and(|s| s.status == Status::Ok && s.t_reached == r.case.solver.t_end);
        let cells = if finished {
            cells::run_cells(&dir_of(r)).ok().flatten()
        } else {
            None
        };
        match cells {
            Some(c) => rows.push(with_plan_cells(&plan.keys, r, c)),
            None => {
                rows.push(pending(&plan.keys, r));
                todo.push(k);
            }
        }
    }
    let skipped = mine.len() - todo.len();
    if options.progress && skipped > 0 {
        eprintln!(
            "{skipped} of {} runs already finished in {}: skipped",
            mine.len(),
            out.display()
        );
    }
    let rows = Mutex::new(rows);
    let write_tables = |rows: &[Row]| -> Result<(Table, Option<Table>), Failure> {
        let t = Table::from_rows(&plan.keys, plan.seeds > 0, rows);
        let path = out.join(SWEEP_CSV);
        t.write(&path)
            .map_err(|e| Failure::failed(format!("{}: {e}", path.display())))?;
        let s = (plan.seeds > 0).then(|| summary::summary_with(&plan.keys, &t, &options.extremes));
        if let Some(s) = &s {
            let path = out.join(SUMMARY_CSV);
            s.write(&path)
                .map_err(|e| Failure::failed(format!("{}: {e}", path.display())))?;
        }
        Ok((t, s))
    };
    write_tables(&lock_rows(&rows))?;
    let stop = options.stop.clone();
    let stopped = || stop.as_ref().is_some_and(|s| s.load(Ordering::SeqCst));
    let done = AtomicUsize::new(0);
    let write_error = Mutex::new(None);
    let jobs = match options.jobs {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        j => j,
    };
    crate::parallel::for_each(todo.len(), jobs, |t| {
        if stopped() {
            return;
        }
        let k = todo[t];
        let r = mine[k];
        let run_options = RunOptions {
            plot: false,
            stop: stop.clone(),
            ..Default::default()
        };
        let dir = dir_of(r);
        let result = run_case(&r.case, &dir, &run_options);
        let cells = match &result {
            Err(
                e @ (RunError::Case(_)
                | RunError::Setting(_)
                | RunError::Input(_)
                | RunError::Io { .. }),
            ) => {
                let mut c = pending(&plan.keys, r);
                c.insert("status".into(), "error".into());
                c.insert("message".into(), e.to_string());
                c
            }
            _ => match cells::run_cells(&dir) {
                Ok(Some(c)) => with_plan_cells(&plan.keys, r, c),
                Ok(None) => pending(&plan.keys, r),
                Err(e) => {
                    let mut c = pending(&plan.keys, r);
                    c.insert("status".into(), "error".into());
                    c.insert("message".into(), e.to_string());
                    c
                }
            },
        };
        let n = done.fetch_add(1, Ordering::SeqCst) + 1;
        if options.progress {
            let line = progress_line(n, todo.len(), &cells);
            let _ = writeln!(std::io::stderr().lock(), "{line}");
        }
        let mut all = lock_rows(&rows);
        all[k] = cells;
        if let Err(e) = write_tables(&all) {
            *write_error.lock().unwrap_or_else(|e| e.into_inner()) = Some(e);
        }
    });
    if let Some(e) = write_error.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(e);
    }
    let rows = rows.into_inner().unwrap_or_else(|e| e.into_inner());
    let (table, summary) = write_tables(&rows)?;
    if plan.seeds > 0 {
        extremes_plot::draw(out, &plan.keys, &table, &options.extremes)?;
    }
    let failed = rows
        .iter()
        .filter(|r| r.get("status").map(String::as_str) != Some("ok"))
        .filter(|r| r.get("status").map(String::as_str) != Some("pending"))
        .map(|r| {
            format!(
                "run {}: {}",
                r.get("run").map_or("", String::as_str),
                r.get("message")
                    .or(r.get("status"))
                    .map_or("", String::as_str)
            )
        })
        .collect();
    let interrupted = stopped()
        && rows
            .iter()
            .any(|r| matches!(r["status"].as_str(), "pending" | "interrupted"));
    Ok(Outcome {
        table,
        summary,
        keys: plan.keys.clone(),
        ran: done.load(Ordering::SeqCst),
        skipped,
        failed,
        interrupted,
    })
}

fn lock_rows(rows: &Mutex<Vec<Row>>) -> std::sync::MutexGuard<'_, Vec<Row>> {
    rows.lock().unwrap_or_else(|e| e.into_inner())
}

/// The cells the plan gives a run: its id, key values and seed.
fn pending(keys: &[String], r: &PlannedRun) -> Row {
    with_plan_cells(keys, r, Row::from([("status".into(), "pending".into())]))
}

fn with_plan_cells(keys: &[String], r: &PlannedRun, mut cells: Row) -> Row {
    cells.insert("run".into(), r.id.clone());
    if let Some(s) = r.seed {
        cells.insert("seed".into(), s.to_string());
    }
    // The values as written in the command or the samples file; a key's column is the
    // key (the table's head puts them in plan order).
    for (k, v) in keys.iter().zip(&r.values) {
        cells.insert(k.clone(), v.clone());
    }
    cells
}

fn progress_line(n: usize, total: usize, cells: &Row) -> String {
    let get = |k: &str| cells.get(k).map_or("", String::as_str);
    let mut line = format!("[{n}/{total}] run {}: {}", get("run"), get("status"));
    if let Some(m) = cells.get("message") {
        line.push_str(&format!(" ({m})"));
    } else {
        line.push_str(&format!(
            ", {} steps, {} s wall",
            get("steps"),
            get("wall_seconds")
        ));
    }
    line
}

/// Join the tables of the shards `dirs` of one sweep into `out` (`sweep.csv`, and
/// `summary.csv` with seeds): the table the unsharded sweep gives, but for the wall
/// times. Refused (bad input) when the directories hold different sweeps, a shard is
/// missing, or a run appears twice.
/// `extremes`: what `summary.csv`'s extremes are stated for.
pub(crate) fn merge(
    dirs: &[PathBuf],
    out: &Path,
    extremes: &ExtremesOptions,
) -> Result<Outcome, Failure> {
    let mut record: Option<Record> = None;
    let mut rows: Vec<Row> = Vec::new();
    for dir in dirs {
        let path = dir.join(SWEEP_JSON);
        let r: Record = read_json(&path).map_err(|e| {
            Failure::bad_input(format!("{}: not a sweep directory ({e})", dir.display()))
        })?;
        if let Some(first) = &record {
            if !first.same_sweep(&r) {
                return Err(Failure::bad_input(format!(
                    "{} holds another sweep than {}",
                    dir.display(),
                    dirs[0].display()
                )));
            }
        }
        let csv = dir.join(SWEEP_CSV);
        let t = Table::read(&csv).map_err(|e| Failure::bad_input(e.to_string()))?;
        rows.extend(t.to_rows());
        record.get_or_insert(r);
    }
    let Some(record) = record else {
        return Err(Failure::bad_input("--merge needs at least one directory"));
    };
    let plan = Plan {
        case_text: record.case.clone(),
        base: PathBuf::new(),
        source: None,
        overrides: record.overrides.clone(),
        keys: record.keys.clone(),
        points: record.points.clone(),
        seeds: record.seeds,
    };
    let ids = plan.ids();
    rows.sort_by_key(|r| ids.iter().position(|i| Some(i) == r.get("run")));
    let have: Vec<&str> = rows
        .iter()
        .filter_map(|r| r.get("run"))
        .map(String::as_str)
        .collect();
    if let Some(w) = have.windows(2).find(|w| w[0] == w[1]) {
        return Err(Failure::bad_input(format!(
            "run {} is in two of the directories merged",
            w[0]
        )));
    }
    let missing: Vec<&String> = ids.iter().filter(|i| !have.contains(&i.as_str())).collect();
    if !missing.is_empty() {
        return Err(Failure::bad_input(format!(
            "the shards merged lack {} of {} runs (first: run {}): merge every shard",
            missing.len(),
            ids.len(),
            missing[0]
        )));
    }
    let _lock = lock(out)?;
    let table = Table::from_rows(&plan.keys, plan.seeds > 0, &rows);
    let path = out.join(SWEEP_CSV);
    table
        .write(&path)
        .map_err(|e| Failure::failed(format!("{}: {e}", path.display())))?;
    let summary = (plan.seeds > 0).then(|| summary::summary_with(&plan.keys, &table, extremes));
    if let Some(s) = &summary {
        let path = out.join(SUMMARY_CSV);
        s.write(&path)
            .map_err(|e| Failure::failed(format!("{}: {e}", path.display())))?;
        extremes_plot::draw(out, &plan.keys, &table, extremes)?;
    }
    let failed = rows
        .iter()
        .filter(|r| r.get("status").map(String::as_str) != Some("ok"))
        .map(|r| {
            format!(
                "run {}: {}",
                r["run"],
                r.get("status").map_or("", String::as_str)
            )
        })
        .collect();
    Ok(Outcome {
        table,
        summary,
        keys: plan.keys.clone(),
        ran: 0,
        skipped: rows.len(),
        failed,
        interrupted: false,
    })
}
