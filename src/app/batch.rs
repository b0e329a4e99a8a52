//! Running many cases at once, each an ordinary `drumline run` into its own directory (to inspect
//! or re-plot later), one progress line per case; the probe tables are read back for drawing.

use drumline::config::Case;
use drumline::exit::Failure;
use drumline::output::{ProbeTable, Status, Summary, PROBES_CSV};
use drumline::run::{run_case, RunError, RunOptions};
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// One case to run.
#[derive(Debug, Clone)]
pub(crate) struct Job {
    /// Short name, used in progress lines and as the run directory's name.
    pub name: String,
    /// The resolved case.
    pub case: Case,
    /// The run's output directory.
    pub dir: PathBuf,
}

/// A finished run: its summary and the probe table it wrote.
#[derive(Debug, Clone)]
pub(crate) struct Done {
    /// The job's name.
    pub name: String,
    /// Its `summary.json`.
    pub summary: Summary,
    /// Its `probes.csv`, read back.
    pub table: ProbeTable,
}

/// Number of worker threads: the machine's cores, at most one per job.
pub(crate) fn workers(jobs: usize) -> usize {
    std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(jobs)
        .max(1)
}

/// Run every job; the results are in job order. A job whose integration failed still
/// returns its (partial) table; `Err` only for jobs that could not run at all (bad input,
/// unwritable output) or whose outputs cannot be read back. With `progress`, one line
/// per finished job goes to stderr. Workers take the next job from a shared counter
/// (`std::thread::scope`), so a slow case does not hold up the others.
pub(crate) fn run_all(jobs: &[Job], progress: bool) -> Vec<Result<Done, Failure>> {
    let finished = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<Done, Failure>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    drumline::parallel::for_each(jobs.len(), workers(jobs.len()), |i| {
        let job = &jobs[i];
        let result = run_one(job);
        if progress {
            let k = finished.fetch_add(1, Ordering::SeqCst) + 1;
            let line = progress_line(k, jobs.len(), job, &result);
            let _ = writeln!(std::io::stderr().lock(), "{line}");
        }
        results.lock().unwrap_or_else(|e| e.into_inner())[i] = Some(result);
    });
    results
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err(Failure::failed("a worker stopped"))))
        .collect()
}

fn run_one(job: &Job) -> Result<Done, Failure> {
    let options = RunOptions {
        plot: false,
        ..Default::default()
    };
    let summary = match run_case(&job.case, &job.dir, &options) {
        Ok(r) => r.summary,
        Err(RunError::Failed { report, .. }) => report.summary,
        Err(e) => return Err(Failure::new(e.status(), format!("{}: {e}", job.name))),
    };
    let csv = job.dir.join(PROBES_CSV);
    let table = ProbeTable::read(&csv)
        .map_err(|e| Failure::failed(format!("{}: {}: {e}", job.name, csv.display())))?;
    Ok(Done {
        name: job.name.clone(),
        summary,
        table,
    })
}

fn progress_line(k: usize, n: usize, job: &Job, result: &Result<Done, Failure>) -> String {
    match result {
        Ok(d) => {
            let s = &d.summary;
            let status = match s.status {
                Status::Ok => "ok".to_string(),
                Status::Failed => format!("FAILED ({})", s.reason.as_deref().unwrap_or("")),
                Status::Interrupted => "interrupted".to_string(),
                Status::Running => "running".to_string(),
            };
            format!(
                "[{k}/{n}] {}: {} {status}, t = {} of {} s, {} steps, {:.2} s wall",
                job.name, s.method, s.t_reached, s.t_end, s.stats.steps, s.wall_seconds
            )
        }
        Err(e) => format!("[{k}/{n}] {}: error: {e}", job.name),
    }
}
