//! `DIR/extremes-N@0.svg` and `.png`: the seeds' drum tension maxima on Gumbel paper, a colour per
//! grid point, with the fitted line and the MPM over the target duration (docs/sweeps.md).

use super::extremes::{ExtremesOptions, PivotCache, DRUM};
use super::summary::finished_points;
use super::table::Table;
use crate::exit::Failure;
use crate::plot::{Axes, Band, Figure, Marker, Panel, Scale, Series};
use crate::stats::Gumbel;
use std::path::{Path, PathBuf};

/// Grid points drawn (more would not be told apart).
pub(crate) const MAX_POINTS: usize = 6;
/// Half the height of an interval's band, in reduced variate.
const BAND: f64 = 0.12;

/// Gringorten's plotting positions' reduced variates for `k` sorted maxima.
pub(crate) fn reduced_variates(k: usize) -> Vec<f64> {
    (1..=k)
        .map(|i| {
            let f = (i as f64 - 0.44) / (k as f64 + 0.12);
            -(-f.ln()).ln()
        })
        .collect()
}

/// Draw the figure for the sweep table `sweep` into `dir`; `None` when no point has two
/// finished seeds with drum tension maxima.
pub(crate) fn draw(
    dir: &Path,
    keys: &[String],
    sweep: &Table,
    options: &ExtremesOptions,
) -> Result<Option<PathBuf>, Failure> {
    let Some((figure, axes)) = figure(keys, sweep, options) else {
        return Ok(None);
    };
    let svg = dir.join(format!("extremes-{DRUM}.svg"));
    let text = crate::plot::render_on(&figure, &axes);
    crate::plot::write_svg_and_png(&svg, &text)
        .map_err(|e| Failure::failed(format!("{}: {e}", svg.display())))?;
    Ok(Some(svg))
}

/// The figure and its axes: the seeds' maxima on Gumbel paper (docs/sweeps.md).
pub(crate) fn figure(
    keys: &[String],
    sweep: &Table,
    options: &ExtremesOptions,
) -> Option<(Figure<'static>, Axes<'static>)> {
    let column = format!("{DRUM}.max");
    let mut series = Vec::new();
    let mut bands = Vec::new();
    let mut pivots = PivotCache::default();
    let mut about = None;
    let mut first = None;
    for (p, (values, seeds)) in finished_points(keys, sweep)
        .into_iter()
        .filter(|(_, s)| s.values(&column).len() >= 2 && s.duration.is_finite())
        .take(MAX_POINTS)
        .enumerate()
    {
        let mut maxima = seeds.values(&column);
        maxima.sort_by(f64::total_cmp);
        let fit = Gumbel::fit_moments(&maxima).ok()?;
        let target = options.duration.unwrap_or(seeds.duration);
        let ln_n = (target / seeds.duration).ln();
        let name: Vec<String> = keys
            .iter()
            .zip(&values)
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        let name = if name.is_empty() {
            String::new()
        } else {
            format!("{}: ", name.join(", "))
        };
        let y = reduced_variates(maxima.len());
        let estimate = seeds.extremes(DRUM, target, options, &mut pivots)[0];
        // The fitted line spans the seeds and the interval, with a margin.
        let (mut x0, mut x1) = (maxima[0], maxima[maxima.len() - 1]);
        if let Some(e) = estimate {
            (x0, x1) = (x0.min(e.lo), x1.max(e.hi));
        }
        let pad = 0.08 * (x1 - x0).max(f64::EPSILON * x1.abs());
        let (x0, x1) = (x0 - pad, x1 + pad);
        let reduced = |x: f64| (x - fit.location) / fit.scale;
        let line = if fit.scale > 0.0 {
            (vec![x0, x1], vec![reduced(x0), reduced(x1)])
        } else {
            (vec![fit.location; 2], vec![y[0], y[y.len() - 1]])
        };
        series.push(
            Series::new(format!("{name}seeds' maxima"), maxima, y, p).points_only(Marker::nth(p)),
        );
        series.push(Series::new(format!("{name}Gumbel fit"), line.0, line.1, p));
        if let Some(e) = estimate {
            about.get_or_insert(format!(
                "{name}MPM over {target} s {:.0} N, {:.0} % interval {:.0} to {:.0} N ({}); \
                 fit mu {:.0} N, beta {:.1} N",
                e.value,
                100.0 * options.confidence,
                e.lo,
                e.hi,
                options.method.name(),
                fit.location,
                fit.scale
            ));
            bands.push(Band {
                label: format!("{name}MPM interval"),
                t: vec![e.lo, e.hi],
                lo: vec![ln_n - BAND; 2],
                hi: vec![ln_n + BAND; 2],
                color: p,
            });
            series.push(
                Series::new(
                    format!("{name}MPM over {target} s"),
                    vec![e.value],
                    vec![ln_n],
                    p,
                )
                .points_only(Marker::Diamond),
            );
        }
        first.get_or_insert((seeds.rows.len(), seeds.duration));
    }
    let (k, duration) = first?;
    let mut panel = Panel::new("reduced variate -ln(-ln F)", "1", series);
    panel.bands = bands;
    let figure = Figure {
        title: format!("Drum tension {DRUM}: the seeds' maxima on Gumbel paper"),
        subtitle: format!(
            "{k} seeds of {duration} s (F: Gringorten); {}",
            about.unwrap_or_default()
        ),
        panels: vec![panel],
    };
    let axes = Axes {
        x_quantity: "largest drum tension of a seed",
        x_unit: "N",
        y_down: false,
        time_series: false,
        panel_height: 420.0,
        x_scale: Scale::Linear,
        y_scale: Scale::Linear,
    };
    Some((figure, axes))
}
