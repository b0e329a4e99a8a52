//! `drumline figures`: the paper's Figures 3-13 drawn from the runs of `cases/paper/` with the
//! paper's line styles, as SVG and PNG, and the claims measured on them (docs/verification.md).

mod claims;
mod measure;
#[cfg(test)]
mod reproduction;
// Also included by examples/explicit_implicit.rs (the cases each figure draws).
mod spec;

use crate::batch::{self, Done, Job};
use drumline::config::{Case, MethodSetting};
use drumline::exit::Failure;
use drumline::plot::raster;
use drumline::plot::{Figure, Panel, Series};
use spec::{FigureSpec, FIGURES, RUNS};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// `--quick` keeps this fraction of every run's duration.
pub(crate) const QUICK_FRACTION: f64 = 0.25;

/// What `drumline figures` was asked for.
#[derive(Debug, Clone)]
pub(crate) struct Options {
    /// Output directory (figures at its top, runs under `runs/`).
    pub out: PathBuf,
    /// The directory of the paper's case files.
    pub cases: PathBuf,
    /// Integration method for every run, or `auto` (default: each case's own).
    pub method: Option<MethodSetting>,
    /// Shorten every run ([`shorten`]).
    pub quick: bool,
    /// Width of the PNGs [px].
    pub png_width: u32,
    /// Write palette PNGs (smaller; for committed figures).
    pub png_palette: bool,
    /// One line per finished run on stderr.
    pub progress: bool,
}

/// What `figures` produced.
#[derive(Debug)]
pub(crate) struct Report {
    /// `(svg, png)` per figure drawn.
    pub files: Vec<(PathBuf, PathBuf)>,
    /// Runs that failed or could not run, and figures not drawn.
    pub problems: Vec<String>,
    /// Warnings for the user (no fonts for the PNGs' text).
    pub warnings: Vec<String>,
}

/// Shorten a case for `--quick`: a quarter of its duration, at most 1000 samples.
pub(crate) fn shorten(case: &mut Case) {
    case.solver.t_end *= QUICK_FRACTION;
    case.output.interval = case.output.interval.max(case.solver.t_end / 1000.0);
}

/// Load the case of a run spec (with its overrides and the method).
pub(crate) fn load_run(
    cases: &Path,
    run: &spec::RunSpec,
    method: Option<MethodSetting>,
) -> Result<Case, Failure> {
    let path = cases.join(format!("{}.toml", run.case));
    let mut set: Vec<String> = run.set.iter().map(|s| s.to_string()).collect();
    if let Some(m) = method {
        set.push(format!("solver.method=\"{}\"", m.name()));
    }
    drumline::case::load(&path, &set)
        .map_err(|e| Failure::bad_input(format!("{}: {e}", path.display())))
}

/// The jobs of every run of the figures.
pub(crate) fn jobs(opts: &Options) -> Result<Vec<Job>, Failure> {
    RUNS.iter()
        .map(|r| {
            let mut case = load_run(&opts.cases, r, opts.method)?;
            if opts.quick {
                shorten(&mut case);
            }
            Ok(Job {
                name: r.name.to_string(),
                case,
                dir: opts.out.join("runs").join(r.name),
            })
        })
        .collect()
}

/// Run everything and draw every figure.
pub(crate) fn make_all(opts: &Options) -> Result<Report, Failure> {
    let jobs = jobs(opts)?;
    std::fs::create_dir_all(&opts.out)
        .map_err(|e| Failure::failed(format!("{}: {e}", opts.out.display())))?;
    let mut runs = HashMap::new();
    let mut problems = Vec::new();
    for (job, result) in jobs.iter().zip(batch::run_all(&jobs, opts.progress)) {
        match result {
            Ok(done) => {
                if let Some(reason) = &done.summary.reason {
                    problems.push(format!("{}: {reason}", job.name));
                }
                runs.insert(job.name.clone(), done);
            }
            Err(e) => problems.push(e.message),
        }
    }
    let raster = raster::Rasteriser::new();
    let mut warnings = Vec::new();
    if !raster.has_fonts() {
        warnings.push(
            "no system fonts found: the PNGs have no text (Debian: apt-get install fonts-dejavu-core)"
                .to_string(),
        );
    }
    let mut files = Vec::new();
    for fig in FIGURES {
        let Some(svg) = draw(fig, &runs, opts) else {
            let missing: Vec<&str> = fig
                .runs()
                .into_iter()
                .filter(|r| !runs.contains_key(*r))
                .collect();
            problems.push(if missing.is_empty() {
                format!(
                    "{}: not drawn, a channel it draws is not in its runs",
                    fig.id
                )
            } else {
                format!("{}: not drawn, no run {}", fig.id, missing.join(", "))
            });
            continue;
        };
        let svg_path = opts.out.join(format!("{}.svg", fig.id));
        let png_path = opts.out.join(format!("{}.png", fig.id));
        let io = |p: &Path| {
            let p = p.display().to_string();
            move |e: std::io::Error| Failure::failed(format!("{p}: {e}"))
        };
        std::fs::write(&svg_path, &svg).map_err(io(&svg_path))?;
        let png = if opts.png_palette {
            raster.palette_png(&svg, opts.png_width)
        } else {
            raster.png(&svg, opts.png_width)
        };
        let png = png.map_err(|e| Failure::failed(format!("{}: {e}", png_path.display())))?;
        std::fs::write(&png_path, png).map_err(io(&png_path))?;
        files.push((svg_path, png_path));
    }
    let claims = claims::evaluate(&runs);
    let text = claims::report(&claims);
    let path = opts.out.join("claims.txt");
    std::fs::write(&path, text).map_err(|e| Failure::failed(format!("{}: {e}", path.display())))?;
    Ok(Report {
        files,
        problems,
        warnings,
    })
}

/// The SVG of one figure, `None` if one of its runs or channels is missing.
pub(crate) fn draw(
    fig: &FigureSpec,
    runs: &HashMap<String, Done>,
    opts: &Options,
) -> Option<String> {
    let mut panels = Vec::new();
    let mut method = None;
    for p in fig.panels {
        let mut series = Vec::new();
        for l in p.lines {
            let done = runs.get(l.run)?;
            method.get_or_insert(done.summary.method.clone());
            let y = done.table.column(l.channel)?;
            series.push(
                Series::new(l.label, done.table.time(), y.to_vec(), l.style as usize)
                    .dashed(l.style),
            );
        }
        panels.push(Panel::new(p.quantity, "m", series));
    }
    let figure = Figure {
        title: fig.title.to_string(),
        subtitle: format!(
            "{}; {}{}",
            fig.caption,
            method.unwrap_or_default(),
            if opts.quick {
                format!(", --quick ({} of t_end)", QUICK_FRACTION)
            } else {
                String::new()
            }
        ),
        panels,
    };
    Some(drumline::plot::render(&figure))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_job_per_run_each_in_its_own_directory_and_quick_shortens() {
        let cases = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper");
        let opts = |quick| Options {
            out: PathBuf::from("figs"),
            cases: cases.clone(),
            method: None,
            quick,
            png_width: 100,
            png_palette: false,
            progress: false,
        };
        let full = jobs(&opts(false)).unwrap();
        let quick = jobs(&opts(true)).unwrap();
        assert_eq!(full.len(), RUNS.len());
        for ((job, run), short) in full.iter().zip(RUNS).zip(&quick) {
            assert_eq!(job.name, run.name);
            assert_eq!(job.dir, Path::new("figs/runs").join(run.name));
            let t_end = job.case.solver.t_end;
            assert_eq!(
                short.case.solver.t_end,
                QUICK_FRACTION * t_end,
                "{}",
                run.name
            );
            // At most 1000 samples of the shortened run, never fewer than the case asks.
            let interval = short.case.output.interval;
            assert!(interval >= job.case.output.interval, "{}", run.name);
            assert!(short.case.solver.t_end / interval <= 1000.0 * (1.0 + 1e-12));
        }
    }
}
