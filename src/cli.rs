//! The `drumline` command line: `run`, `check`, `compare`, `plot`.
//!
//! Exit status: 0 success; 1 a run failed (its outputs up to the failure are on disk);
//! 2 bad input refused before any work (case file, options). Errors are printed as
//! `error: ...` on stderr.

use crate::case::{self, CaseError};
use crate::compare::Comparison;
use crate::config::Method;
use crate::output::{ProbeTable, Summary, PROBES_CSV, PROBES_SVG, SUMMARY_JSON};
use crate::run::{run_case, ProgressMode, RunError, RunOptions, RunReport};
use clap::{Args, Parser, Subcommand};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

#[derive(Debug, Parser)]
#[command(
    name = "drumline",
    version,
    about = "Dynamics of an underwater cable of time-varying length"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Args)]
pub struct CaseArgs {
    /// The case file (TOML).
    pub case: PathBuf,
    /// Override a case key with a TOML value, e.g. `--set model.elements=64`.
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub overrides: Vec<String>,
}

#[derive(Debug, Args)]
pub struct DisplayArgs {
    /// Show a progress line on stderr even when it is not a terminal.
    #[arg(long)]
    pub progress: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a case: writes DIR/probes.csv, summary.json, state.json, probes.svg.
    Run {
        #[command(flatten)]
        case: CaseArgs,
        /// Integration method (rk45, cvode, ida); overrides solver.method.
        #[arg(long)]
        method: Option<String>,
        /// Output directory [default: out/<case file stem>].
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        display: DisplayArgs,
    },
    /// Validate a case and print it resolved (JSON, SI units).
    Check {
        #[command(flatten)]
        case: CaseArgs,
    },
    /// Run a case with several methods and compare the results.
    Compare {
        #[command(flatten)]
        case: CaseArgs,
        /// Comma-separated methods, e.g. cvode,rk45.
        #[arg(long, value_delimiter = ',', required = true)]
        methods: Vec<String>,
        /// Output directory [default: out/<case file stem>-compare].
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        display: DisplayArgs,
    },
    /// Re-plot a run directory (DIR/probes.csv to DIR/probes.svg) or a comparison.
    Plot {
        /// A directory written by `drumline run` or `drumline compare`.
        dir: PathBuf,
    },
}

/// A command-line failure with its exit status.
#[derive(Debug)]
pub struct Failure {
    pub code: i32,
    pub message: String,
}

impl From<RunError> for Failure {
    fn from(e: RunError) -> Self {
        Failure {
            code: e.exit_code(),
            message: e.to_string(),
        }
    }
}

impl From<CaseError> for Failure {
    fn from(e: CaseError) -> Self {
        RunError::Case(e).into()
    }
}

fn bad_input(message: impl Into<String>) -> Failure {
    Failure {
        code: 2,
        message: message.into(),
    }
}

fn io_failure(what: &Path) -> impl FnOnce(std::io::Error) -> Failure + '_ {
    move |e| Failure {
        code: 1,
        message: format!("{}: {e}", what.display()),
    }
}

/// Parse the process arguments, run, and return the exit status.
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout with status 0; usage errors are bad input.
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    match execute(cli.command) {
        Ok(()) => 0,
        Err(f) => {
            eprintln!("error: {}", f.message);
            f.code
        }
    }
}

pub fn execute(command: Command) -> Result<(), Failure> {
    match command {
        Command::Run {
            case,
            method,
            out,
            display,
        } => {
            let mut overrides = case.overrides.clone();
            if let Some(m) = method {
                overrides.push(method_override(parse_method(&m)?));
            }
            let resolved = case::load(&case.case, &overrides)?;
            let out = out.unwrap_or_else(|| default_out(&case.case, ""));
            let report = run_case(&resolved, &out, &run_options(&display, ""));
            finish_run(report, &display)
        }
        Command::Check { case } => {
            let resolved = case::load(&case.case, &case.overrides)?;
            let json = serde_json::to_string_pretty(&resolved)
                .map_err(|e| bad_input(format!("cannot print the case: {e}")))?;
            println!("{json}");
            Ok(())
        }
        Command::Compare {
            case,
            methods,
            out,
            display,
        } => compare(&case, &methods, out, &display),
        Command::Plot { dir } => plot(&dir),
    }
}

fn run_options(display: &DisplayArgs, label: &str) -> RunOptions {
    let progress = if display.quiet {
        ProgressMode::Off
    } else if std::io::stderr().is_terminal() {
        ProgressMode::Terminal
    } else if display.progress {
        ProgressMode::Lines
    } else {
        ProgressMode::Off
    };
    RunOptions {
        progress,
        label: label.to_string(),
        plot: true,
    }
}

/// Print what a run produced (or why it failed) and map it to the exit status.
fn finish_run(report: Result<RunReport, RunError>, display: &DisplayArgs) -> Result<(), Failure> {
    let (report, error) = match report {
        Ok(r) => (r, None),
        Err(RunError::Failed { report, reason }) => (*report, Some(reason)),
        Err(e) => return Err(e.into()),
    };
    if !display.quiet {
        for w in &report.warnings {
            eprintln!("warning: {w}");
        }
        let s = &report.summary;
        let dir = report.dir.display();
        println!(
            "{} {}: t = {} of {} s, {} samples, {} steps, {} rhs + {} residual evals, {:.3} s wall",
            s.method,
            if error.is_none() { "ok" } else { "FAILED" },
            s.t_reached,
            s.t_end,
            s.samples,
            s.stats.steps,
            s.stats.rhs_evals,
            s.stats.residual_evals,
            s.wall_seconds
        );
        println!(
            "wrote {dir}/{PROBES_CSV}, {dir}/{SUMMARY_JSON}, {dir}/state.json, {dir}/{PROBES_SVG}"
        );
    }
    match error {
        None => Ok(()),
        Some(reason) => Err(Failure {
            code: 1,
            message: reason,
        }),
    }
}

pub fn parse_method(name: &str) -> Result<Method, Failure> {
    [Method::Rk45, Method::Cvode, Method::Ida]
        .into_iter()
        .find(|m| m.name() == name.trim().to_ascii_lowercase())
        .ok_or_else(|| bad_input(format!("unknown method `{name}` (rk45, cvode, ida)")))
}

/// The `--set` that selects a method (validated by the case layer like any key).
fn method_override(m: Method) -> String {
    format!("solver.method=\"{}\"", m.name())
}

fn default_out(case: &Path, suffix: &str) -> PathBuf {
    let stem = case
        .file_stem()
        .map_or_else(|| "case".into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from("out").join(format!("{stem}{suffix}"))
}

fn compare(
    args: &CaseArgs,
    names: &[String],
    out: Option<PathBuf>,
    display: &DisplayArgs,
) -> Result<(), Failure> {
    let mut methods: Vec<Method> = Vec::new();
    for n in names.iter().filter(|n| !n.trim().is_empty()) {
        let m = parse_method(n)?;
        if methods.contains(&m) {
            return Err(bad_input(format!("method `{}` given twice", m.name())));
        }
        methods.push(m);
    }
    if methods.len() < 2 {
        return Err(bad_input(
            "--methods needs at least two methods, e.g. cvode,rk45",
        ));
    }
    // The case is parsed and validated once, before any run, so bad input costs nothing.
    // It is read with the first method set (as `--method` would), so a method written in
    // the file is overridden, not validated; nothing else in a case depends on the method.
    let mut overrides = args.overrides.clone();
    overrides.push(method_override(methods[0]));
    let resolved = case::load(&args.case, &overrides)?;
    let out = out.unwrap_or_else(|| default_out(&args.case, "-compare"));
    let mut runs: Vec<(Summary, ProbeTable)> = Vec::new();
    let mut failed = Vec::new();
    for &m in &methods {
        let mut c = resolved.clone();
        c.solver.method = m;
        let dir = out.join(m.name());
        // The plot is drawn here from the table read for the comparison, so that each
        // `probes.csv` is parsed once.
        let options = RunOptions {
            plot: false,
            ..run_options(display, m.name())
        };
        let mut report = match run_case(&c, &dir, &options) {
            Ok(r) => r,
            Err(RunError::Failed { report, reason }) => {
                failed.push(format!("{}: {reason}", m.name()));
                *report
            }
            Err(e) => return Err(e.into()),
        };
        let csv = dir.join(PROBES_CSV);
        let table = ProbeTable::read(&csv).map_err(io_failure(&csv))?;
        let svg = dir.join(PROBES_SVG);
        let figure = crate::plot::probes_figure(&table, &c.title);
        if let Err(e) = std::fs::write(&svg, crate::plot::render(&figure)) {
            // As `run` reports it.
            report
                .warnings
                .push(format!("cannot plot {}: {e}", csv.display()));
        }
        if !display.quiet {
            for w in &report.warnings {
                eprintln!("warning: {w}");
            }
        }
        runs.push((report.summary, table));
    }
    let title = resolved.title.clone();
    let comparison = Comparison::new(&title, &runs);
    write_comparison(&out, &comparison, &runs)?;
    if !display.quiet {
        print!("{}", comparison.table());
        println!(
            "wrote {}/comparison.json, comparison.svg and one directory per method",
            out.display()
        );
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(Failure {
            code: 1,
            message: failed.join("; "),
        })
    }
}

fn write_comparison(
    out: &Path,
    comparison: &Comparison,
    runs: &[(Summary, ProbeTable)],
) -> Result<(), Failure> {
    let json_path = out.join("comparison.json");
    let mut json = serde_json::to_string_pretty(comparison).map_err(|e| Failure {
        code: 1,
        message: format!("cannot encode the comparison: {e}"),
    })?;
    json.push('\n');
    std::fs::write(&json_path, json).map_err(io_failure(&json_path))?;
    if let Some(worst) = comparison.worst_channel() {
        let n = comparison.samples;
        let series: Vec<(String, &[f64], &[f64])> = runs
            .iter()
            .filter_map(|(s, t)| {
                let col = t.column(&worst.channel)?;
                Some((s.method.clone(), &t.time()[..n], &col[..n]))
            })
            .collect();
        let svg = out.join("comparison.svg");
        crate::plot::plot_comparison(&worst.channel, &series, &svg, &comparison.title)
            .map_err(io_failure(&svg))?;
    }
    Ok(())
}

fn plot(dir: &Path) -> Result<(), Failure> {
    let csv = dir.join(PROBES_CSV);
    if csv.exists() {
        let title = Summary::read(&dir.join(SUMMARY_JSON))
            .map(|s| s.title)
            .unwrap_or_default();
        let svg = dir.join(PROBES_SVG);
        crate::plot::plot_probes(&csv, &svg, &title).map_err(io_failure(&csv))?;
        println!("wrote {}", svg.display());
        return Ok(());
    }
    let json_path = dir.join("comparison.json");
    if json_path.exists() {
        let text = std::fs::read_to_string(&json_path).map_err(io_failure(&json_path))?;
        let comparison: Comparison = serde_json::from_str(&text).map_err(|e| Failure {
            code: 1,
            message: format!("{}: {e}", json_path.display()),
        })?;
        let mut runs = Vec::new();
        for m in &comparison.methods {
            let sub = dir.join(&m.method);
            plot(&sub)?;
            let csv = sub.join(PROBES_CSV);
            let table = ProbeTable::read(&csv).map_err(io_failure(&csv))?;
            let summary = Summary::read(&sub.join(SUMMARY_JSON))
                .map_err(io_failure(&sub.join(SUMMARY_JSON)))?;
            runs.push((summary, table));
        }
        write_comparison(dir, &comparison, &runs)?;
        println!("wrote {}", dir.join("comparison.svg").display());
        return Ok(());
    }
    Err(bad_input(format!(
        "{} holds neither {PROBES_CSV} nor comparison.json",
        dir.display()
    )))
}
