//! Dependency-free SVG plots of the run outputs (`probes.svg`, `shape.svg`: docs/case-keys.md,
//! "Outputs"), columns found by their typed [`Channel`]; the same data give the same file.

pub(crate) mod envelope;
pub(crate) mod raster;

use crate::config::{Case, Tension};
use crate::output::channels::Point;
use crate::output::{Channel, ProbeTable};
use std::borrow::Cow;
use std::fmt::Write;
use std::io;
use std::path::Path;

const WIDTH: f64 = 1000.0;
const LEFT: f64 = 90.0;
const PLOT_W: f64 = 700.0;
const PANEL_H: f64 = 190.0;
/// The panel of a hanging cable's profile.
const TALL_PANEL_H: f64 = 560.0;
const PANEL_GAP: f64 = 62.0;
const TOP: f64 = 56.0;
const PALETTE: [&str; 10] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// A line's dash pattern (the paper's line styles among them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Dash {
    #[default]
    /// A continuous line.
    Solid,
    /// Long dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// Alternating dashes and dots.
    DashDot,
}

impl Dash {
    /// The SVG `stroke-dasharray`, `None` for a solid line.
    pub(crate) fn dasharray(self) -> Option<&'static str> {
        match self {
            Dash::Solid => None,
            Dash::Dashed => Some("7 4"),
            Dash::Dotted => Some("1.5 3"),
            Dash::DashDot => Some("8 3 2 3"),
        }
    }

    /// The pattern's name, as the paper's captions give it.
    pub fn name(self) -> &'static str {
        match self {
            Dash::Solid => "solid",
            Dash::Dashed => "dashed",
            Dash::Dotted => "dotted",
            Dash::DashDot => "dash-dot",
        }
    }

    /// ` stroke-dasharray="..."` for an SVG element, empty when solid.
    fn attribute(self) -> String {
        self.dasharray()
            .map_or_else(String::new, |d| format!(r#" stroke-dasharray="{d}""#))
    }
}

/// The symbol drawn at each point of a series (a work-precision diagram's tolerances).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Marker {
    #[default]
    /// A line only.
    None,
    /// A filled circle.
    Circle,
    /// A filled square.
    Square,
    /// A filled diamond.
    Diamond,
    /// A filled triangle, point up.
    Triangle,
}

impl Marker {
    /// The visible markers, in the order series take them (so that lines that cross stay
    /// distinguishable without colour).
    pub(crate) const CYCLE: [Marker; 4] = [
        Marker::Circle,
        Marker::Square,
        Marker::Diamond,
        Marker::Triangle,
    ];

    /// The `k`-th marker of [`Self::CYCLE`], repeating.
    pub(crate) fn nth(k: usize) -> Self {
        Self::CYCLE[k % Self::CYCLE.len()]
    }

    /// The SVG element of the marker centred at `(x, y)`, empty for [`Marker::None`].
    fn element(self, x: f64, y: f64, color: &str) -> String {
        const R: f64 = 4.0;
        let polygon = |points: &[(f64, f64)]| {
            let p: Vec<String> = points
                .iter()
                .map(|(dx, dy)| format!("{:.2},{:.2}", x + dx, y + dy))
                .collect();
            format!(
                r#"<polygon class="marker" points="{}" fill="{color}"/>"#,
                p.join(" ")
            )
        };
        match self {
            Marker::None => String::new(),
            Marker::Circle => {
                format!(
                    r#"<circle class="marker" cx="{x:.2}" cy="{y:.2}" r="{R}" fill="{color}"/>"#
                )
            }
            Marker::Square => format!(
                r#"<rect class="marker" x="{:.2}" y="{:.2}" width="{}" height="{}" fill="{color}"/>"#,
                x - 0.85 * R,
                y - 0.85 * R,
                1.7 * R,
                1.7 * R
            ),
            Marker::Diamond => polygon(&[
                (0.0, -1.2 * R),
                (1.2 * R, 0.0),
                (0.0, 1.2 * R),
                (-1.2 * R, 0.0),
            ]),
            Marker::Triangle => {
                polygon(&[(0.0, -1.2 * R), (1.1 * R, 0.9 * R), (-1.1 * R, 0.9 * R)])
            }
        }
    }
}

/// How values are placed along an axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) enum Scale {
    #[default]
    /// Proportionally, ticks at round 1-2-5 steps, an SI prefix on the unit.
    Linear,
    /// By their base-10 logarithm, ticks at the decades (`1e-4`, `1e-3`, ...); values
    /// `<= 0` are not drawn.
    Log,
}

impl Scale {
    /// The coordinate along the axis of a value (NaN, i.e. not drawn, for a value `<= 0`
    /// on a log axis).
    fn coordinate(self, v: f64) -> f64 {
        match self {
            Scale::Linear => v,
            Scale::Log if v > 0.0 => v.log10(),
            Scale::Log => f64::NAN,
        }
    }

    /// The drawn range of coordinates for data over `range` (`pad`: a margin for data).
    /// A log axis runs from decade to decade, so that at least two decades are labelled.
    fn span(self, range: Option<(f64, f64)>, pad: bool) -> (f64, f64) {
        match self {
            Scale::Linear => widen(range.unwrap_or((-1.0, 1.0)), pad),
            Scale::Log => {
                let (lo, hi) = range.unwrap_or((0.0, 1.0));
                // A point within a marker's size of a decade (0.03 decade: 4 px of a
                // decade's ~140 px) gets the next decade as its margin.
                let m = 0.03;
                let (lo, hi) = ((lo - m).floor(), (hi + m).ceil());
                (lo, hi.max(lo + 1.0))
            }
        }
    }
}

/// An axis's tick marks: the SI prefix of its labels, the labelled ticks (coordinate,
/// label) and unlabelled minor ones (a log axis's 2..9 within each decade).
struct Ticks {
    prefix: &'static str,
    major: Vec<(f64, String)>,
    minor: Vec<f64>,
}

/// The label of the decade `10^k`: `1e-4`, ..., `1`, `10`, `1e2`, ...
fn decade_label(k: i64) -> String {
    match k {
        0 => "1".into(),
        1 => "10".into(),
        _ => format!("1e{k}"),
    }
}

fn axis_ticks(scale: Scale, lo: f64, hi: f64) -> Ticks {
    match scale {
        Scale::Linear => {
            let (factor, prefix) = si_prefix(lo.abs().max(hi.abs()));
            let (step, at) = ticks(lo, hi);
            Ticks {
                prefix,
                major: at
                    .into_iter()
                    .map(|v| (v, tick_label(v / factor, step / factor)))
                    .collect(),
                minor: Vec::new(),
            }
        }
        Scale::Log => {
            let (k0, k1) = (lo.ceil() as i64, hi.floor() as i64);
            // At most about eight labels: every decade, or every second, fifth, ...
            let every = ((k1 - k0) / 8 + 1).max(1);
            let major = (k0..=k1)
                .filter(|k| k.rem_euclid(every) == 0)
                .map(|k| (k as f64, decade_label(k)))
                .collect();
            // Minor ticks only where a decade is wide enough to show them.
            let minor = if every == 1 {
                (lo.floor() as i64..=k1)
                    .flat_map(|k| (2..10).map(move |m| k as f64 + f64::from(m).log10()))
                    .filter(|c| (lo..=hi).contains(c))
                    .collect()
            } else {
                Vec::new()
            };
            Ticks {
                prefix: "",
                major,
                minor,
            }
        }
    }
}

/// One line of a panel.
pub struct Series<'a> {
    /// The legend's text.
    pub label: String,
    /// Borrowed from a table, or owned when computed for the plot (an envelope's windows).
    pub t: Cow<'a, [f64]>,
    /// The values, one per abscissa.
    pub y: Vec<f64>,
    /// Index into the palette.
    pub color: usize,
    /// The line's dash pattern.
    pub dash: Dash,
    /// The symbol at each point ([`Marker::None`]: a line only).
    pub marker: Marker,
    /// Text beside each point's marker (empty: none), one per point.
    pub point_labels: Vec<String>,
    /// The points are joined by a line (false: markers alone, a scatter of samples).
    pub line: bool,
}

impl<'a> Series<'a> {
    /// A solid line.
    pub fn new(
        label: impl Into<String>,
        t: impl Into<Cow<'a, [f64]>>,
        y: Vec<f64>,
        color: usize,
    ) -> Self {
        Self {
            label: label.into(),
            t: t.into(),
            y,
            color,
            dash: Dash::Solid,
            marker: Marker::None,
            point_labels: Vec::new(),
            line: true,
        }
    }

    /// The same series as markers alone, not joined (samples, not a curve).
    pub(crate) fn points_only(self, marker: Marker) -> Self {
        Self {
            marker,
            line: false,
            ..self
        }
    }

    /// The same line with the dash pattern `dash`.
    pub(crate) fn dashed(self, dash: Dash) -> Self {
        Self { dash, ..self }
    }

    /// The same line with `marker` at each point and `labels` (one per point, or none)
    /// beside them.
    pub(crate) fn marked(self, marker: Marker, labels: Vec<String>) -> Self {
        Self {
            marker,
            point_labels: labels,
            ..self
        }
    }
}

/// A filled band between two curves: the range (min to max) of a signal per window of a
/// long run (`envelope`).
pub struct Band {
    /// The legend's text.
    pub label: String,
    /// The abscissae (window centres).
    pub t: Vec<f64>,
    /// The lower curve.
    pub lo: Vec<f64>,
    /// The upper curve.
    pub hi: Vec<f64>,
    /// Index into the palette.
    pub color: usize,
}

/// A horizontal line at a value (a limit such as slack, `N = 0`).
pub struct Level {
    /// The legend's text.
    pub label: String,
    /// Where the line is, in the panel's unit.
    pub value: f64,
    /// Index into the palette.
    pub color: usize,
    /// The line's dash pattern.
    pub dash: Dash,
}

/// One set of axes.
pub struct Panel<'a> {
    /// What is plotted, e.g. `v` or `energy - E(0)`.
    pub quantity: String,
    /// SI unit of the values, e.g. `m`, `J`.
    pub unit: &'static str,
    /// The lines.
    pub series: Vec<Series<'a>>,
    /// Filled bands, drawn under the lines.
    pub bands: Vec<Band>,
    /// Horizontal lines, drawn over the data; their values are in the axis range.
    pub levels: Vec<Level>,
    /// A line of text under the legend.
    pub note: Option<String>,
}

impl<'a> Panel<'a> {
    /// A panel of lines only.
    pub fn new(quantity: impl Into<String>, unit: &'static str, series: Vec<Series<'a>>) -> Self {
        Self {
            quantity: quantity.into(),
            unit,
            series,
            bands: Vec::new(),
            levels: Vec::new(),
            note: None,
        }
    }
}

/// A figure: a title and panels stacked over one horizontal axis.
pub struct Figure<'a> {
    /// The heading (the case's title).
    pub title: String,
    /// The line under it (what is shown).
    pub subtitle: String,
    /// The panels, top to bottom, sharing the horizontal axis.
    pub panels: Vec<Panel<'a>>,
}

/// Plot a `probes.csv` into an SVG file and a PNG beside it; `case` (when known) adds what the table cannot
/// tell: the static drum tension, whether the sheave moves.
pub(crate) fn plot_probes(
    csv: &Path,
    svg: &Path,
    title: &str,
    case: Option<&Case>,
) -> io::Result<()> {
    let table = ProbeTable::read(csv)?;
    write_svg_and_png(svg, &render(&probes_figure(&table, title, case)))
}

/// Write `text` to `svg` and its rasterisation beside it (`.png`, [`WIDTH`] pixels wide:
/// a figure widened for a long legend is scaled to fit).
pub(crate) fn write_svg_and_png(svg: &Path, text: &str) -> io::Result<()> {
    std::fs::write(svg, text)?;
    let png = raster::Rasteriser::shared()
        .png(text, WIDTH as u32)
        .map_err(|e| io::Error::other(format!("{}: {e}", svg.display())))?;
    std::fs::write(svg.with_extension("png"), png)
}

/// The figure for a probe table: one panel per displacement component that is not identically
/// zero, the tensions, the length when it varies, and the energy (docs/case-keys.md, "Outputs").
pub(crate) fn probes_figure<'a>(
    table: &'a ProbeTable,
    title: &str,
    case: Option<&Case>,
) -> Figure<'a> {
    let t = table.time();
    let channels = table.channels();
    let probes = table.probes();
    let mut displacements = Vec::new();
    for (c, name) in crate::output::channels::COMPONENTS.iter().enumerate() {
        let series: Vec<Series> = channels
            .iter()
            .zip(&table.columns)
            .filter_map(|(ch, y)| match ch {
                Channel::Displacement { component, at } if *component == c => {
                    let color = probes.iter().position(|p| p.label == at.label)?;
                    Some(Series::new(
                        format!("x/l = {}", at.label),
                        t,
                        y.clone(),
                        color,
                    ))
                }
                _ => None,
            })
            .collect();
        if series.iter().any(|s| s.y.iter().any(|&v| v != 0.0)) {
            displacements.push(Panel::new(*name, "m", series));
        }
    }
    let mut panels = Vec::new();
    let mut tensions: Vec<(&Point, &Vec<f64>)> = channels
        .iter()
        .zip(&table.columns)
        .filter_map(|(ch, y)| match ch {
            Channel::Tension { at } => Some((at, y)),
            _ => None,
        })
        .collect();
    // A probe at x/l = 0 (`N@0.0`) is the drum's own `N@0`: one curve, one legend entry.
    let mut seen: Vec<f64> = Vec::new();
    tensions.retain(|(at, _)| {
        let first = !seen.contains(&at.xi);
        seen.push(at.xi);
        first
    });
    let drum = tensions.iter().find(|(at, _)| at.xi == 0.0);
    let along: Vec<Series> = tensions
        .iter()
        .enumerate()
        .filter(|(_, (at, _))| at.xi != 0.0 || long_oscillation(t, drum.map(|d| d.1)).is_none())
        .map(|(color, (at, y))| {
            let label = if at.xi == 0.0 {
                "drum (x/l = 0)".to_string()
            } else {
                format!("x/l = {}", at.label)
            };
            Series::new(label, t, (*y).clone(), color)
        })
        .collect();
    if let Some((_, y)) = drum {
        if let Some(oscillations) = long_oscillation(t, Some(y)) {
            let windows = ((oscillations as f64 / PERIODS_PER_WINDOW) as usize).min(MAX_WINDOWS);
            panels.push(drum_tension_panel(t, y, windows, table.column("l"), case));
        }
    }
    if !along.is_empty() {
        panels.push(Panel::new("tension N", "N", along));
    }
    if let Some(l) = table.column("l") {
        if l.iter().any(|&v| v != l[0]) {
            panels.push(single("l", "m", t, l.to_vec()));
        }
    }
    panels.extend(end_panels(table));
    panels.extend(sheave_panel(table, case));
    panels.extend(displacements);
    if let Some(e) = table.column("energy") {
        panels.extend(energy_panel(t, e, table.column("l"), case));
    }
    Figure {
        title: title.to_string(),
        subtitle: format!("{} samples, t in [{}, {}] s", t.len(), first(t), last(t)),
        panels,
    }
}

/// The sheave's displacement `D(t)` (x down, y, z): the `x@sheave` ... columns when the
/// run wrote them, else computed from the case's vessel motion; nothing when it is still.
fn sheave_panel<'a>(table: &'a ProbeTable, case: Option<&Case>) -> Option<Panel<'a>> {
    let t = table.time();
    let axes = ["x", "y", "z"];
    let mut columns: Vec<Option<Vec<f64>>> = axes
        .iter()
        .map(|a| table.column(&format!("{a}@sheave")).map(<[f64]>::to_vec))
        .collect();
    if columns.iter().all(Option::is_none) {
        let case = case.filter(|c| c.vessel.moves())?;
        let motion = crate::model::vessel::VesselMotion::new(&case.vessel);
        let d: Vec<_> = t.iter().map(|&t| motion.at(t).d).collect();
        columns = (0..3)
            .map(|c| Some(d.iter().map(|d| d[c]).collect()))
            .collect();
    }
    let series: Vec<Series> = columns
        .into_iter()
        .enumerate()
        .filter_map(|(c, y)| {
            let y = y.filter(|y| y.iter().any(|&v| v != 0.0))?;
            let label = if c == 0 { "x (heave, down)" } else { axes[c] };
            Some(Series::new(label, t, y, c))
        })
        .collect();
    (!series.is_empty()).then(|| Panel::new("sheave displacement D", "m", series))
}

/// A long signal is drawn as an envelope when it makes more than this many oscillations
/// (two crossings of its mean each): a line would fill the plot with ink.
const ENVELOPE_OSCILLATIONS: usize = 40;
/// An envelope's windows hold at least this many oscillations, so that each window's
/// range is the signal's range there and its mean a mean over whole periods (nearly).
const PERIODS_PER_WINDOW: f64 = 3.0;
/// ... and there are at most this many windows (3.5 pixels each).
const MAX_WINDOWS: usize = 200;

/// The number of oscillations of `y` (half its crossings of its mean), when it is a long
/// oscillation ([`ENVELOPE_OSCILLATIONS`]).
fn long_oscillation(t: &[f64], y: Option<&Vec<f64>>) -> Option<usize> {
    let y = y?;
    if t.len() != y.len() {
        return None;
    }
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    // Changes of side, a sample on the mean belonging to neither.
    let mut side = 0.0;
    let mut crossings = 0;
    for &v in y {
        let s = if v > mean {
            1.0
        } else if v < mean {
            -1.0
        } else {
            side
        };
        if s != side && side != 0.0 {
            crossings += 1;
        }
        side = s;
    }
    (crossings / 2 > ENVELOPE_OSCILLATIONS).then_some(crossings / 2)
}

/// The drum tension of a long run: its range per window, its mean per window, the
/// static drum tension (when the case is known) and the slack line `N = 0`.
fn drum_tension_panel<'a>(
    t: &'a [f64],
    y: &[f64],
    windows: usize,
    length: Option<&[f64]>,
    case: Option<&Case>,
) -> Panel<'a> {
    let env = envelope::Envelope::of(t, y, windows);
    let mut panel = Panel::new("drum tension N@0", "N", Vec::new());
    // Each window's range drawn flat over the whole window (steps).
    let half = env.window / 2.0;
    let steps = |v: &[f64]| v.iter().flat_map(|&x| [x, x]).collect::<Vec<f64>>();
    panel.bands.push(Band {
        label: format!("range per {} s", short_time(env.window)),
        t: env.t.iter().flat_map(|&m| [m - half, m + half]).collect(),
        lo: steps(&env.lo),
        hi: steps(&env.hi),
        color: 0,
    });
    panel
        .series
        .push(Series::new("mean per window", env.t, env.mean, 0));
    if let (Some(case), Some(l)) = (case, length) {
        let (m, rho) = crate::model::prestress::submerged_masses(case);
        let static_n: Vec<f64> = match case.tension {
            Tension::Gravity => l.iter().map(|l| case.gravity * (m + rho * l)).collect(),
            Tension::Constant { value } => vec![value; l.len()],
        };
        panel
            .series
            .push(Series::new("static", t, static_n, 2).dashed(Dash::Dashed));
    }
    panel.levels.push(Level {
        label: "slack (N = 0)".to_string(),
        value: 0.0,
        color: 1,
        dash: Dash::DashDot,
    });
    panel
}

/// A window length for a legend: `2.5 s`, `30 s`.
fn short_time(dt: f64) -> String {
    let digits = if dt >= 10.0 {
        0
    } else if dt >= 1.0 {
        1
    } else {
        3
    };
    format!("{dt:.digits$}")
}

/// The lower end's depth and layback (horizontal distance from the sheave), each when it
/// changes.
fn end_panels(table: &ProbeTable) -> Vec<Panel<'_>> {
    let t = table.time();
    let mut out = Vec::new();
    let end = |axis: &str| table.column(&format!("{axis}@{}", crate::output::channels::END));
    if let Some(x) = end("x") {
        if x.iter().any(|&v| v != x[0]) {
            out.push(single("lower end depth x@end", "m", t, x.to_vec()));
        }
    }
    if let (Some(y), Some(z)) = (end("y"), end("z")) {
        let layback: Vec<f64> = y.iter().zip(z).map(|(a, b)| a.hypot(*b)).collect();
        if layback.iter().any(|&v| v != 0.0) {
            out.push(single("layback sqrt(y^2 + z^2)@end", "m", t, layback));
        }
    }
    out
}

fn first(t: &[f64]) -> f64 {
    t.first().copied().unwrap_or(0.0)
}
fn last(t: &[f64]) -> f64 {
    t.last().copied().unwrap_or(0.0)
}

fn single<'a>(quantity: &str, unit: &'static str, t: &'a [f64], y: Vec<f64>) -> Panel<'a> {
    Panel::new(quantity, unit, vec![Series::new(quantity, t, y, 0)])
}

/// The energy, or its change from `E(0)` when the change is too small to see against
/// the total (a conserving run), with `E(0)` stated. Left out when the sheave moves (the
/// vessel's work on the cable is not in it); labelled when the length changes (the winch
/// pays out or hauls in cable with its energy).
fn energy_panel<'a>(
    t: &'a [f64],
    e: &[f64],
    length: Option<&[f64]>,
    case: Option<&Case>,
) -> Option<Panel<'a>> {
    if case.is_some_and(|c| c.vessel.moves()) {
        return None;
    }
    let (lo, hi) = finite_range(e.iter().copied()).unwrap_or((0.0, 0.0));
    let e0 = e.first().copied().unwrap_or(0.0);
    let mut p = if hi - lo <= 1e-3 * lo.abs().max(hi.abs()) && e0 != 0.0 {
        let mut p = single("energy - E(0)", "J", t, e.iter().map(|v| v - e0).collect());
        let mut note = String::from("E(0) = ");
        crate::output::format::push_f64(&mut note, e0);
        note.push_str(" J");
        p.note = Some(note);
        p
    } else {
        single("energy", "J", t, e.to_vec())
    };
    if length.is_some_and(|l| l.iter().any(|&v| v != l[0])) {
        p.note = Some("not conserved: the winch moves cable in or out".to_string());
    }
    Some(p)
}

/// One channel of several methods overlaid (each its own dash pattern), and their
/// differences from the first.
pub(crate) fn comparison_figure<'a>(
    channel: &str,
    runs: &[(String, &'a [f64], &[f64])],
    title: &str,
) -> Figure<'a> {
    // Results that agree draw on top of each other: each method its own dash pattern, the
    // same in the overlay and in the differences panel (where the first, the base, is absent).
    const DASHES: [Dash; 4] = [Dash::Solid, Dash::Dashed, Dash::DashDot, Dash::Dotted];
    let dash = |i: usize| DASHES[i % DASHES.len()];
    let unit = unit_of(channel);
    let overlay = Panel::new(
        channel,
        unit,
        runs.iter()
            .enumerate()
            .map(|(i, (m, t, y))| Series::new(m.clone(), *t, y.to_vec(), i).dashed(dash(i)))
            .collect(),
    );
    let mut panels = vec![overlay];
    if let Some((base, _, y0)) = runs.first() {
        let diffs: Vec<Series> = runs
            .iter()
            .enumerate()
            .skip(1)
            .map(|(i, (m, t, y))| {
                let n = y.len().min(y0.len());
                let diff = (0..n).map(|k| y[k] - y0[k]).collect();
                Series::new(format!("{m} - {base}"), &t[..n], diff, i).dashed(dash(i))
            })
            .collect();
        if !diffs.is_empty() {
            panels.push(Panel::new(format!("difference in {channel}"), unit, diffs));
        }
    }
    Figure {
        title: title.to_string(),
        subtitle: format!(
            "{channel}: the {} where the methods differ most, relative to its amplitude",
            // The fallback when no displacement differs (compare's worst_channel).
            if Channel::parse(channel).is_displacement() {
                "displacement"
            } else {
                "channel"
            }
        ),
        panels,
    }
}

/// Snapshots drawn by [`plot_shape`] at most (evenly spread, first and last included).
pub(crate) const PROFILES: usize = 6;

/// `shape.csv` read back for plotting: per snapshot, the depth `x` and the horizontal
/// offset of every node.
pub(crate) struct Profiles {
    /// `(t, first row, rows)` per snapshot.
    snapshots: Vec<(f64, usize, usize)>,
    depth: Vec<f64>,
    offset: Vec<f64>,
    /// What `offset` is: `y` when the cable stays in the x-y plane, else `sqrt(y^2 + z^2)`.
    offset_name: &'static str,
    /// Horizontal lines drawn across the profiles: `(label, depth)` (the seabed, the water
    /// surface).
    levels: Vec<(String, f64)>,
}

impl Profiles {
    /// The profiles of a `shape.csv`.
    pub(crate) fn read(csv: &Path) -> io::Result<Self> {
        let table = ProbeTable::read(csv)?;
        let col = |name: &str| {
            table.column(name).ok_or_else(|| {
                io::Error::new(
                    io::ErrorKind::InvalidData,
                    format!("{}: no column `{name}`", csv.display()),
                )
            })
        };
        let (t, x, y, z) = (col("t")?, col("x")?, col("y")?, col("z")?);
        let planar = z.iter().all(|&v| v == 0.0);
        let offset = if planar {
            y.to_vec()
        } else {
            y.iter().zip(z).map(|(a, b)| a.hypot(*b)).collect()
        };
        let mut snapshots: Vec<(f64, usize, usize)> = Vec::new();
        for (i, &ti) in t.iter().enumerate() {
            match snapshots.last_mut() {
                Some((t0, _, n)) if *t0 == ti => *n += 1,
                _ => snapshots.push((ti, i, 1)),
            }
        }
        Ok(Self {
            snapshots,
            depth: x.to_vec(),
            offset,
            offset_name: if planar {
                "horizontal offset y"
            } else {
                "horizontal offset sqrt(y^2 + z^2)"
            },
            levels: Vec::new(),
        })
    }

    /// The same profiles with the horizontal lines of a case: its seabed and its water
    /// surface (`fluid.surface`), where it has them.
    pub(crate) fn with_levels_of(mut self, case: &Case) -> Self {
        if let Some(f) = case.fluid.as_ref().and_then(|f| f.surface) {
            self.levels.push(("water surface".into(), f));
        }
        if let Some(s) = &case.seabed {
            self.levels.push(("seabed".into(), s.depth));
        }
        self
    }

    /// The figure: depth (downwards) against the offset, one line per chosen snapshot.
    pub(crate) fn figure(&self, title: &str) -> Figure<'_> {
        let m = self.snapshots.len();
        let mut chosen: Vec<usize> = (0..m.min(PROFILES))
            .map(|i| {
                if m <= PROFILES {
                    i
                } else {
                    (i * (m - 1) + (PROFILES - 1) / 2) / (PROFILES - 1)
                }
            })
            .collect();
        chosen.dedup();
        let mut series: Vec<Series> = chosen
            .iter()
            .enumerate()
            .map(|(color, &k)| {
                let (t, start, n) = self.snapshots[k];
                let mut label = String::from("t = ");
                crate::output::format::push_f64(&mut label, t);
                label.push_str(" s");
                let offset = &self.offset[start..start + n];
                Series::new(label, offset, self.depth[start..start + n].to_vec(), color)
            })
            .collect();
        if let Some((lo, hi)) = finite_range(self.offset.iter().copied()) {
            for (i, (label, depth)) in self.levels.iter().enumerate() {
                let across = vec![lo, hi];
                let color = chosen.len() + i;
                series.push(
                    Series::new(label.clone(), across, vec![*depth; 2], color).dashed(Dash::Dashed),
                );
            }
        }
        let mut panel = Panel::new("depth x", "m", series);
        let exaggeration = self.exaggeration();
        if exaggeration > 1.5 {
            panel.note = Some(format!("horizontal scale {exaggeration:.0}x the vertical"));
        }
        Figure {
            title: title.to_string(),
            subtitle: format!("the cable's profile at {} of {m} snapshots", chosen.len()),
            panels: vec![panel],
        }
    }

    /// Spans of the offsets and depths drawn [m].
    fn spans(&self) -> (f64, f64) {
        let span =
            |v: &mut dyn Iterator<Item = f64>| finite_range(v).map_or(0.0, |(lo, hi)| hi - lo);
        let levels = self.levels.iter().map(|(_, d)| *d);
        (
            span(&mut self.offset.iter().copied()),
            span(&mut self.depth.iter().copied().chain(levels)),
        )
    }

    /// A cable that hangs (deeper than it is wide) gets a tall panel, so that a 1500 m
    /// profile is not squeezed into a strip.
    fn panel_height(&self) -> f64 {
        let (wide, deep) = self.spans();
        if deep > wide {
            TALL_PANEL_H
        } else {
            PANEL_H
        }
    }

    /// How many times the horizontal scale [px/m] exceeds the vertical one.
    fn exaggeration(&self) -> f64 {
        let (wide, deep) = self.spans();
        if wide <= 0.0 || deep <= 0.0 {
            return 1.0;
        }
        (PLOT_W / wide) / (self.panel_height() / deep)
    }

    /// Axes for the profiles: offset across, depth downwards.
    pub(crate) fn axes(&self) -> Axes<'static> {
        Axes {
            x_quantity: self.offset_name,
            x_unit: "m",
            y_down: true,
            time_series: false,
            panel_height: self.panel_height(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
        }
    }
}

/// Plot a `shape.csv` (the profile at a few times) into an SVG file and a PNG beside it,
/// with the case's seabed and water surface drawn when the `case` is known.
pub(crate) fn plot_shape(
    csv: &Path,
    svg: &Path,
    title: &str,
    case: Option<&Case>,
) -> io::Result<()> {
    let mut profiles = Profiles::read(csv)?;
    if let Some(case) = case {
        profiles = profiles.with_levels_of(case);
    }
    write_svg_and_png(svg, &render_on(&profiles.figure(title), &profiles.axes()))
}

/// The SI unit of a `probes.csv` column.
pub(crate) fn unit_of(column: &str) -> &'static str {
    Channel::parse(column).unit()
}

/// How a figure's horizontal axis and vertical direction are drawn.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Axes<'s> {
    /// Quantity and SI unit on the horizontal axis (common to every panel).
    pub x_quantity: &'s str,
    /// The horizontal axis's SI unit.
    pub x_unit: &'static str,
    /// Values grow downwards (a depth).
    pub y_down: bool,
    /// The series are time series: reduce long ones per pixel column.
    pub time_series: bool,
    /// Height of each panel's plotting area [px] (the width is fixed).
    pub panel_height: f64,
    /// How the horizontal axis places values.
    pub x_scale: Scale,
    /// How every panel's vertical axis places values.
    pub y_scale: Scale,
}

/// Time on the horizontal axis, values upwards: the time-series plots.
pub(crate) const TIME_AXES: Axes<'static> = Axes {
    x_quantity: "t",
    x_unit: "s",
    y_down: false,
    time_series: true,
    panel_height: PANEL_H,
    x_scale: Scale::Linear,
    y_scale: Scale::Linear,
};

/// The SVG text of a figure of time series.
pub(crate) fn render(fig: &Figure) -> String {
    render_on(fig, &TIME_AXES)
}

/// The width of a figure: [`WIDTH`], or more where its title or a legend entry (right
/// of the plots) would run past it, measured at 0.6 em per character (DejaVu Sans
/// averages 0.56 to 0.58 on these labels, bold included) with a margin, so that nothing
/// is cut off at the right edge.
fn figure_width(fig: &Figure) -> f64 {
    let text = |t: &str, em: f64| t.chars().count() as f64 * em;
    let legend_x = LEFT + PLOT_W + 18.0 + 28.0;
    let legends = fig.panels.iter().flat_map(|p| {
        p.bands
            .iter()
            .map(|b| b.label.as_str())
            .chain(p.series.iter().map(|l| l.label.as_str()))
            .chain(p.levels.iter().map(|l| l.label.as_str()))
            .chain(p.note.as_deref())
    });
    let widest_legend = legends
        .map(|l| legend_x + text(l, 0.6 * 12.0))
        .fold(0.0, f64::max);
    let title = LEFT + text(&fig.title, 0.6 * 16.0).max(text(&fig.subtitle, 0.6 * 12.0));
    WIDTH.max(widest_legend + 24.0).max(title + 24.0).ceil()
}

/// The SVG text of a figure whose series' `t` are drawn on the axis `axes` describes.
pub(crate) fn render_on(fig: &Figure, axes: &Axes) -> String {
    let panel_h = axes.panel_height;
    let height = TOP + fig.panels.len() as f64 * (panel_h + PANEL_GAP) + 10.0;
    let width = figure_width(fig);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r##"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height}" viewBox="0 0 {width:.0} {height}" font-family="sans-serif" font-size="12">
<rect x="0" y="0" width="{width:.0}" height="{height}" fill="white"/>
<text x="{}" y="22" font-size="16" font-weight="bold">{}</text>
<text x="{}" y="40" fill="#555">{}</text>"##,
        LEFT,
        esc(&fig.title),
        LEFT,
        esc(&fig.subtitle)
    );
    // A common time axis for every panel.
    let t_range = finite_range(fig.panels.iter().flat_map(|p| {
        p.series
            .iter()
            .flat_map(|s| s.t.iter().map(|&t| axes.x_scale.coordinate(t)))
    }));
    let (t_lo, t_hi) = match axes.x_scale {
        Scale::Linear => widen(t_range.unwrap_or((0.0, 1.0)), false),
        Scale::Log => Scale::Log.span(t_range, true),
    };
    for (k, panel) in fig.panels.iter().enumerate() {
        let top = TOP + k as f64 * (panel_h + PANEL_GAP);
        draw_panel(&mut s, panel, k, top, (t_lo, t_hi), axes);
    }
    s.push_str("</svg>\n");
    s
}

fn draw_panel(
    s: &mut String,
    panel: &Panel,
    index: usize,
    top: f64,
    (t_lo, t_hi): (f64, f64),
    axes: &Axes,
) {
    let panel_h = axes.panel_height;
    let ys = axes.y_scale;
    let y_range = finite_range(
        panel
            .series
            .iter()
            .flat_map(|s| s.y.iter().copied())
            .chain(
                panel
                    .bands
                    .iter()
                    .flat_map(|b| b.lo.iter().chain(&b.hi).copied()),
            )
            .chain(panel.levels.iter().map(|l| l.value))
            .map(|y| ys.coordinate(y)),
    );
    let (y_lo, y_hi) = ys.span(y_range, true);
    let bottom = top + panel_h;
    // Positions of coordinates (values mapped by the axes' scales).
    let px = |t: f64| LEFT + (t - t_lo) / (t_hi - t_lo) * PLOT_W;
    let py = |y: f64| {
        let up = (y - y_lo) / (y_hi - y_lo) * panel_h;
        if axes.y_down {
            top + up
        } else {
            bottom - up
        }
    };
    let (xc, yc) = (
        |t: f64| axes.x_scale.coordinate(t),
        |y: f64| ys.coordinate(y),
    );

    let _ = writeln!(
        s,
        r#"<clipPath id="clip{index}"><rect x="{LEFT}" y="{top}" width="{PLOT_W}" height="{panel_h}"/></clipPath>"#
    );
    // Grid, ticks and tick labels.
    let x_ticks = axis_ticks(axes.x_scale, t_lo, t_hi);
    for &t in &x_ticks.minor {
        let x = px(t);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{bottom}" stroke="#f3f3f3"/>"##
        );
    }
    for (t, label) in &x_ticks.major {
        let x = px(*t);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{bottom}" stroke="#e4e4e4"/>
<text class="tick" x="{x:.1}" y="{:.1}" text-anchor="middle">{label}</text>"##,
            bottom + 16.0,
        );
    }
    let y_ticks = axis_ticks(ys, y_lo, y_hi);
    for &y in &y_ticks.minor {
        let yy = py(y);
        let _ = writeln!(
            s,
            r##"<line x1="{LEFT}" y1="{yy:.1}" x2="{:.1}" y2="{yy:.1}" stroke="#f3f3f3"/>"##,
            LEFT + PLOT_W
        );
    }
    for (y, label) in &y_ticks.major {
        let yy = py(*y);
        let _ = writeln!(
            s,
            r##"<line x1="{LEFT}" y1="{yy:.1}" x2="{:.1}" y2="{yy:.1}" stroke="#e4e4e4"/>
<text class="tick" x="{:.1}" y="{:.1}" text-anchor="end">{label}</text>"##,
            LEFT + PLOT_W,
            LEFT - 6.0,
            yy + 4.0,
        );
    }
    if ys == Scale::Linear && y_lo < 0.0 && y_hi > 0.0 {
        let y0 = py(0.0);
        let _ = writeln!(
            s,
            r##"<line x1="{LEFT}" y1="{y0:.1}" x2="{:.1}" y2="{y0:.1}" stroke="#999"/>"##,
            LEFT + PLOT_W
        );
    }
    let _ = writeln!(
        s,
        r#"<rect x="{LEFT}" y="{top}" width="{PLOT_W}" height="{panel_h}" fill="none" stroke="black"/>
<text x="{:.1}" y="{:.1}" text-anchor="middle">{} [{}{}]</text>
<text x="22" y="{:.1}" text-anchor="middle" transform="rotate(-90 22 {:.1})">{} [{}{}]</text>"#,
        LEFT + PLOT_W / 2.0,
        bottom + 34.0,
        esc(axes.x_quantity),
        x_ticks.prefix,
        axes.x_unit,
        top + panel_h / 2.0,
        top + panel_h / 2.0,
        esc(&panel.quantity),
        y_ticks.prefix,
        panel.unit
    );
    // The data: bands under lines, levels over them.
    for band in &panel.bands {
        let color = PALETTE[band.color % PALETTE.len()];
        let _ = write!(
            s,
            r#"<polygon clip-path="url(#clip{index})" fill="{color}" fill-opacity="0.3" stroke="none" points=""#
        );
        let n = band.t.len().min(band.lo.len()).min(band.hi.len());
        let forward = (0..n).map(|i| (band.t[i], band.hi[i]));
        let back = (0..n).rev().map(|i| (band.t[i], band.lo[i]));
        for (t, y) in forward.chain(back) {
            let _ = write!(s, "{:.2},{:.2} ", px(xc(t)), py(yc(y)));
        }
        s.push_str("\"/>\n");
    }
    for series in &panel.series {
        let color = PALETTE[series.color % PALETTE.len()];
        let dash = series.dash.attribute();
        let n = series.y.len().min(series.t.len());
        let drawn = |i: usize| xc(series.t[i]).is_finite() && yc(series.y[i]).is_finite();
        if series.line {
            let _ = write!(
                s,
                r#"<polyline clip-path="url(#clip{index})" fill="none"{dash} stroke="{color}" stroke-width="1.3" stroke-linejoin="round" points=""#
            );
            let points = if axes.time_series && axes.x_scale == Scale::Linear && ys == Scale::Linear
            {
                reduce(&series.t[..n], &series.y[..n], PLOT_W as usize)
            } else {
                (0..n).filter(|&i| drawn(i)).collect()
            };
            for i in points {
                let _ = write!(s, "{:.2},{:.2} ", px(xc(series.t[i])), py(yc(series.y[i])));
            }
            s.push_str("\"/>\n");
        }
        if series.marker != Marker::None {
            for i in (0..n).filter(|&i| drawn(i)) {
                let (x, y) = (px(xc(series.t[i])), py(yc(series.y[i])));
                s.push_str(&series.marker.element(x, y, color));
                s.push('\n');
                if let Some(label) = series.point_labels.get(i) {
                    let _ = writeln!(
                        s,
                        r#"<text class="point-label" x="{:.1}" y="{:.1}" font-size="10" fill="{color}">{}</text>"#,
                        x + 6.0,
                        y - 6.0,
                        esc(label)
                    );
                }
            }
        }
    }
    for level in &panel.levels {
        let color = PALETTE[level.color % PALETTE.len()];
        let y = py(yc(level.value));
        let _ = writeln!(
            s,
            r#"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}"{} stroke="{color}" stroke-width="1.3"/>"#,
            LEFT + PLOT_W,
            level.dash.attribute()
        );
    }
    // Legend: bands, lines, levels.
    let lx = LEFT + PLOT_W + 18.0;
    let entries = panel.bands.len() + panel.series.len() + panel.levels.len();
    let row = |j: usize| top + 14.0 + 18.0 * j as f64;
    for (j, band) in panel.bands.iter().enumerate() {
        let ly = row(j);
        let color = PALETTE[band.color % PALETTE.len()];
        let _ = writeln!(
            s,
            r#"<rect x="{lx}" y="{:.1}" width="22" height="10" fill="{color}" fill-opacity="0.3"/>
<text x="{:.1}" y="{:.1}">{}</text>"#,
            ly - 5.0,
            lx + 28.0,
            ly + 4.0,
            esc(&band.label)
        );
    }
    let lines = panel
        .series
        .iter()
        .map(|l| (&l.label, l.color, l.dash, l.marker))
        .chain(
            panel
                .levels
                .iter()
                .map(|l| (&l.label, l.color, l.dash, Marker::None)),
        );
    for (j, (label, color, dash, marker)) in lines.enumerate() {
        let ly = row(panel.bands.len() + j);
        let color = PALETTE[color % PALETTE.len()];
        s.push_str(&marker.element(lx + 11.0, ly, color));
        let _ = writeln!(
            s,
            r#"<line x1="{lx}" y1="{ly}" x2="{:.1}" y2="{ly}"{} stroke="{color}" stroke-width="2.5"/>
<text x="{:.1}" y="{:.1}">{}</text>"#,
            lx + 22.0,
            dash.attribute(),
            lx + 28.0,
            ly + 4.0,
            esc(label)
        );
    }
    if let Some(note) = &panel.note {
        let ly = row(entries) + 4.0;
        let _ = writeln!(
            s,
            r##"<text x="{lx}" y="{ly:.1}" fill="#555">{}</text>"##,
            esc(note)
        );
    }
}

/// Indices to draw: all points when there are few, otherwise per pixel column the first,
/// smallest, largest and last finite point, in time order: the drawn envelope stays exact
/// and the file small.
fn reduce(t: &[f64], y: &[f64], columns: usize) -> Vec<usize> {
    let finite: Vec<usize> = (0..t.len())
        .filter(|&i| t[i].is_finite() && y[i].is_finite())
        .collect();
    if finite.len() <= 4 * columns {
        return finite;
    }
    let (t0, t1) = (t[finite[0]], t[*finite.last().unwrap()]);
    let column = |i: usize| (((t[i] - t0) / (t1 - t0)) * columns as f64) as usize;
    let mut out = Vec::with_capacity(4 * columns + 4);
    let mut start = 0;
    while start < finite.len() {
        let c = column(finite[start]);
        let mut end = start;
        while end < finite.len() && column(finite[end]) == c {
            end += 1;
        }
        let bucket = &finite[start..end];
        let lo = *bucket
            .iter()
            .min_by(|&&a, &&b| y[a].total_cmp(&y[b]))
            .unwrap();
        let hi = *bucket
            .iter()
            .max_by(|&&a, &&b| y[a].total_cmp(&y[b]))
            .unwrap();
        let mut picks = [bucket[0], lo, hi, bucket[bucket.len() - 1]];
        picks.sort_unstable();
        for i in picks {
            if out.last() != Some(&i) {
                out.push(i);
            }
        }
        start = end;
    }
    out
}

fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.filter(|v| v.is_finite()).fold(None, |r, v| match r {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// Make a range drawable: never empty; with a 5 % margin for data (`pad`).
fn widen((lo, hi): (f64, f64), pad: bool) -> (f64, f64) {
    if hi > lo {
        let m = if pad { 0.05 * (hi - lo) } else { 0.0 };
        (lo - m, hi + m)
    } else {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - d, hi + d)
    }
}

/// The smallest 1-2-5 step giving at most seven intervals in `[lo, hi]`, and the ticks.
fn ticks(lo: f64, hi: f64) -> (f64, Vec<f64>) {
    let raw = (hi - lo) / 7.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * mag);
    // A tick that the division misses by round-off (0.3 / 0.05 = 5.999...) still counts.
    let k0 = (lo / step - 1e-9).ceil() as i64;
    let k1 = (hi / step + 1e-9).floor() as i64;
    // Multiples of the step, not a running sum, so that 0 is exactly 0.
    (step, (k0..=k1).map(|k| k as f64 * step).collect())
}

/// The scale and SI prefix that keep magnitudes in `[1e-2, 1e4)` unprefixed and put
/// others in `[1, 1000)` prefixed.
fn si_prefix(max_abs: f64) -> (f64, &'static str) {
    if !(max_abs.is_finite() && max_abs > 0.0) || (1e-2..1e4).contains(&max_abs) {
        return (1.0, "");
    }
    const PREFIXES: [(i32, &str); 10] = [
        (-18, "a"),
        (-15, "f"),
        (-12, "p"),
        (-9, "n"),
        (-6, "µ"),
        (-3, "m"),
        (3, "k"),
        (6, "M"),
        (9, "G"),
        (12, "T"),
    ];
    let e = (max_abs.log10() / 3.0).floor() as i32 * 3;
    let e = e.clamp(-18, 12);
    PREFIXES
        .iter()
        .find(|(p, _)| *p == e)
        .map_or((1.0, ""), |&(p, name)| (10f64.powi(p), name))
}

/// A tick value with as many decimals as its step needs.
fn tick_label(v: f64, step: f64) -> String {
    let decimals = (-(step.abs().log10().floor())).max(0.0) as usize;
    let s = format!("{:.*}", decimals.min(12), v);
    // A tiny negative value rounds to "-0.0": print it as zero.
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        _ => s,
    }
}

/// A heatmap: one statistic over two swept keys (an operability chart).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Heatmap {
    /// The title: its first line, then (after `\n`) smaller lines of notes.
    pub title: String,
    /// The key along x, and its values (column labels), left to right.
    pub x: (String, Vec<String>),
    /// The key along y, and its values (row labels), bottom to top.
    pub y: (String, Vec<String>),
    /// `cells[j][i]`: the value at `(x[i], y[j])`; `None` where there is none.
    pub cells: Vec<Vec<Option<f64>>>,
    /// What the colours show (the statistic and its unit).
    pub legend: String,
}

/// Draw a [`Heatmap`] as SVG: cells coloured from low (dark blue) to high (yellow), each
/// labelled with its value (4 significant digits); a cell without a value is grey.
pub(crate) fn render_heatmap(h: &Heatmap) -> String {
    let (nx, ny) = (h.x.1.len().max(1), h.y.1.len().max(1));
    let cw = (640.0 / nx as f64).clamp(48.0, 140.0);
    let ch = (420.0 / ny as f64).clamp(28.0, 80.0);
    let (left, top) = (150.0, 70.0);
    // Wide enough for the title (its first line at 16 px, the others at 13) and the
    // colour bar's legend, by a generous 0.6 em per character: a chart is never cut off.
    let text_width = |text: &str, size: f64| text.chars().count() as f64 * 0.6 * size;
    let title_width = h
        .title
        .lines()
        .enumerate()
        .map(|(k, line)| 20.0 + text_width(line, if k == 0 { 16.0 } else { 13.0 }) + 20.0)
        .fold(0.0, f64::max);
    let bar_x = left + cw * nx as f64 + 30.0;
    let w = (left + cw * nx as f64 + 140.0)
        .max(title_width)
        .max(bar_x + text_width(&h.legend, 13.0) + 20.0);
    let hgt = top + ch * ny as f64 + 80.0;
    let range = finite_range(h.cells.iter().flatten().flatten().copied());
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{hgt:.0}\" \
         font-family=\"sans-serif\" font-size=\"13\">\n<rect width=\"100%\" height=\"100%\" \
         fill=\"white\"/>\n"
    );
    for (k, line) in h.title.lines().enumerate() {
        let (y, size) = if k == 0 {
            (26.0, 16)
        } else {
            (26.0 + 18.0 * k as f64, 13)
        };
        svg.push_str(&format!(
            "<text x=\"20\" y=\"{y:.0}\" font-size=\"{size}\">{}</text>\n",
            esc(line)
        ));
    }
    for (j, row) in h.cells.iter().enumerate() {
        // Row 0 at the bottom.
        let y = top + ch * (ny - 1 - j) as f64;
        for (i, v) in row.iter().enumerate() {
            let x = left + cw * i as f64;
            let (fill, text) = match (v, range) {
                (Some(v), Some((lo, hi))) => {
                    let f = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
                    (colour(f), significant(*v))
                }
                _ => ("#cccccc".to_string(), "-".to_string()),
            };
            svg.push_str(&format!(
                "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{cw:.1}\" height=\"{ch:.1}\" fill=\"{fill}\" \
                 stroke=\"white\"/>\n<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" \
                 fill=\"{}\">{}</text>\n",
                x + cw / 2.0,
                y + ch / 2.0 + 4.0,
                if v.zip(range).is_some_and(|(v, (lo, hi))| hi > lo && (v - lo) / (hi - lo) > 0.6) { "black" } else { "white" },
                esc(&text)
            ));
        }
    }
    for (i, label) in h.x.1.iter().enumerate() {
        svg.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\n",
            left + cw * (i as f64 + 0.5),
            top + ch * ny as f64 + 20.0,
            esc(label)
        ));
    }
    for (j, label) in h.y.1.iter().enumerate() {
        svg.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>\n",
            left - 8.0,
            top + ch * (ny - 1 - j) as f64 + ch / 2.0 + 4.0,
            esc(label)
        ));
    }
    svg.push_str(&format!(
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\n\
         <text x=\"20\" y=\"{:.1}\" transform=\"rotate(-90 20 {:.1})\" text-anchor=\"middle\">{}</text>\n",
        left + cw * nx as f64 / 2.0,
        top + ch * ny as f64 + 45.0,
        esc(&h.x.0),
        top + ch * ny as f64 / 2.0,
        top + ch * ny as f64 / 2.0,
        esc(&h.y.0)
    ));
    // The colour bar: five steps with the values at its ends.
    let bx = bar_x;
    for k in 0..5 {
        svg.push_str(&format!(
            "<rect x=\"{bx:.1}\" y=\"{:.1}\" width=\"20\" height=\"{:.1}\" fill=\"{}\"/>\n",
            top + ch * ny as f64 * (4 - k) as f64 / 5.0,
            ch * ny as f64 / 5.0,
            colour(k as f64 / 4.0)
        ));
    }
    if let Some((lo, hi)) = range {
        for (v, y) in [(hi, top + 10.0), (lo, top + ch * ny as f64)] {
            svg.push_str(&format!(
                "<text x=\"{:.1}\" y=\"{y:.1}\">{}</text>\n",
                bx + 26.0,
                esc(&significant(v))
            ));
        }
    }
    svg.push_str(&format!(
        "<text x=\"{bx:.1}\" y=\"{:.1}\">{}</text>\n</svg>\n",
        top - 10.0,
        esc(&h.legend)
    ));
    svg
}

/// `v` with 4 significant digits (no exponent for moderate magnitudes).
fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    if (1e-3..1e7).contains(&v.abs()) {
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// A sequential colour for `f` in [0, 1]: dark blue, teal, green, yellow.
fn colour(f: f64) -> String {
    const STOPS: [(f64, f64, f64); 4] = [
        (40.0, 40.0, 120.0),
        (30.0, 120.0, 140.0),
        (80.0, 180.0, 90.0),
        (250.0, 220.0, 40.0),
    ];
    let f = f.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let k = (f.floor() as usize).min(STOPS.len() - 2);
    let t = f - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * t).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A minimal XML well-formedness check: every element closes in order, attributes
    /// are quoted, no stray `<` or `&`. Returns the element names in document order.
    pub(crate) fn elements(svg: &str) -> Result<Vec<String>, String> {
        let mut stack: Vec<String> = Vec::new();
        let mut names = Vec::new();
        let mut rest = svg;
        if let Some(r) = rest.strip_prefix("<?xml") {
            rest = &r[r.find("?>").ok_or("unterminated declaration")? + 2..];
        }
        while let Some(open) = rest.find('<') {
            check_text(&rest[..open])?;
            let close = rest[open..].find('>').ok_or("unterminated tag")? + open;
            let tag = &rest[open + 1..close];
            if let Some(name) = tag.strip_prefix('/') {
                let top = stack.pop().ok_or(format!("stray </{name}>"))?;
                if top != name.trim() {
                    return Err(format!("</{name}> closes <{top}>"));
                }
            } else {
                let self_closing = tag.ends_with('/');
                let body = tag.trim_end_matches('/');
                let name = body.split_whitespace().next().ok_or("empty tag")?;
                if !body.matches('"').count().is_multiple_of(2) || body[name.len()..].contains('<')
                {
                    return Err(format!("bad attributes in <{name}>"));
                }
                names.push(name.to_string());
                if !self_closing {
                    stack.push(name.to_string());
                }
            }
            rest = &rest[close + 1..];
        }
        check_text(rest)?;
        match stack.pop() {
            None => Ok(names),
            Some(open) => Err(format!("<{open}> never closed")),
        }
    }

    fn check_text(text: &str) -> Result<(), String> {
        for (i, _) in text.match_indices('&') {
            let entity = &text[i..];
            if !["&amp;", "&lt;", "&gt;", "&quot;"]
                .iter()
                .any(|e| entity.starts_with(e))
            {
                return Err(format!("bare & in {text:?}"));
            }
        }
        Ok(())
    }

    fn table() -> ProbeTable {
        // 1-D data: u and w identically zero; v a sine per probe; energy nearly constant.
        let mut text = String::from("t,l,energy,u@a,v@a,w@a,u@b<&>,v@b<&>,w@b<&>\n");
        for k in 0..=5000 {
            let t = k as f64 * 1e-4;
            let v = 5e-3 * (2.0 * std::f64::consts::PI * 10.0 * t).sin();
            let _ = writeln!(text, "{t},0.5,{},0,{v},0,0,{},0", 1.0 + 1e-6 * v, 0.5 * v);
        }
        ProbeTable::parse(&text).unwrap()
    }

    #[test]
    fn a_long_title_or_legend_widens_the_figure_instead_of_being_cut_off() {
        let t = [0.0, 1.0];
        let figure = |title: &str, label: &str| Figure {
            title: title.into(),
            subtitle: String::new(),
            panels: vec![Panel::new(
                "x",
                "m",
                vec![Series::new(label, &t, vec![0.0, 1.0], 0)],
            )],
        };
        let width = |svg: &str| -> f64 {
            let at = svg.find(" width=\"").unwrap() + 8;
            svg[at..].split('"').next().unwrap().parse().unwrap()
        };
        assert_eq!(width(&render(&figure("short", "x@end"))), WIDTH);
        // The legend of probes.png for a body's depth, at 12 px from x = 836.
        let long = "lower end depth x@end below the drum";
        let w = width(&render(&figure("short", long)));
        assert!(w >= 836.0 + 0.6 * 12.0 * long.chars().count() as f64, "{w}");
        let title = "Ocean: 500 m of 17.3 mm steel rope, 500 kg, constant length, vessel heave 2 m / 8 s + 0.5 m / 11 s";
        let w = width(&render(&figure(title, "x")));
        assert!(w >= LEFT + 0.6 * 16.0 * title.chars().count() as f64, "{w}");
    }

    #[test]
    fn probe_plot_is_well_formed_with_one_line_per_probe_and_nonzero_component() {
        let t = table();
        let svg = render(&probes_figure(&t, "A & B <test>", None));
        let names = elements(&svg).unwrap();
        // Panels: v and energy (u, w identically zero; l constant): 2 + 1 lines.
        assert_eq!(names.iter().filter(|n| *n == "polyline").count(), 3);
        assert!(svg.contains("v [mm]"), "transverse axis in mm");
        assert!(
            svg.contains("energy - E(0) [nJ]"),
            "energy shown as its change"
        );
        assert!(svg.contains("A &amp; B &lt;test&gt;"));
        assert!(svg.contains("x/l = b&lt;&amp;&gt;"));
        assert!(!svg.contains("u [m"));
        // 5001 points reduced to at most 4 per pixel column.
        let longest = svg
            .lines()
            .filter(|l| l.starts_with("<polyline"))
            .map(|l| l.matches(',').count())
            .max()
            .unwrap();
        assert!(longest <= 4 * PLOT_W as usize + 4, "{longest}");
        assert!(longest > 2 * PLOT_W as usize / 2, "{longest}");
    }

    /// 600 s of a drum tension swinging +-1500 N about 9000 N at 8 s (75 oscillations, more
    /// than a line can show): an envelope over windows of at least three periods, its
    /// mean, the static tension of the case and the slack line; 10 s of it stay a line.
    #[test]
    fn a_long_oscillating_drum_tension_is_drawn_as_an_envelope_with_static_and_slack() {
        let table = |t_end: f64| {
            let mut text = String::from("t,l,energy,N@0,N@1,x@end,y@end,z@end,speed@end\n");
            for k in 0..=(t_end * 10.0) as usize {
                let t = k as f64 * 0.1;
                let n = 9000.0 + 1500.0 * (std::f64::consts::TAU * t / 8.0).sin();
                let _ = writeln!(text, "{t},500,1,{n},4900,500,0,0,0");
            }
            ProbeTable::parse(&text).unwrap()
        };
        let mut case = crate::config::fixtures::string_case();
        case.tension = Tension::Constant { value: 9000.0 };
        let long = table(600.0);
        let svg = render(&probes_figure(&long, "heave", Some(&case)));
        elements(&svg).unwrap();
        assert!(svg.contains("drum tension N@0 [kN]"), "{svg}");
        assert_eq!(svg.matches("<polygon").count(), 1);
        // 149 crossings of the mean (the first half period crosses none) are 74 whole
        // oscillations, 3 per window: 24 windows of 25 s.
        assert!(svg.contains("range per 25 s"), "{svg}");
        assert!(
            svg.contains("slack (N = 0)") && svg.contains(">static<"),
            "{svg}"
        );
        let short = table(10.0);
        let svg = render(&probes_figure(&short, "heave", Some(&case)));
        assert!(
            !svg.contains("<polygon") && svg.contains("drum (x/l = 0)"),
            "{svg}"
        );
    }

    #[test]
    fn tension_panel_and_profiles() {
        let mut text = String::from("t,l,energy,u@1,v@1,w@1,N@0,N@1,x@end,y@end,z@end,speed@end\n");
        for k in 0..=100 {
            let t = k as f64 * 0.1;
            let _ = writeln!(text, "{t},10,1,0,0.1,0,{},900,10,0.1,0,0", 1000.0 + t);
        }
        let t = ProbeTable::parse(&text).unwrap();
        let svg = render(&probes_figure(&t, "tension", None));
        elements(&svg).unwrap();
        assert!(svg.contains("tension N [N]"), "{svg}");
        assert!(svg.contains("drum (x/l = 0)"));
        // A probe at x/l = 0 as well (land-package's probes [0.0, 0.9, 1.0]): the drum is
        // drawn and named once.
        let mut text = String::from(
            "t,l,energy,u@0.0,v@0.0,w@0.0,N@0,N@0.0,N@1,x@end,y@end,z@end,speed@end\n",
        );
        for k in 0..=100 {
            let t = k as f64 * 0.1;
            let n = 1000.0 + t;
            let _ = writeln!(text, "{t},10,1,0,0,0,{n},{n},900,10,0.1,0,0");
        }
        let twice = ProbeTable::parse(&text).unwrap();
        let svg = render(&probes_figure(&twice, "tension", None));
        assert_eq!(svg.matches("drum (x/l = 0)").count(), 1, "{svg}");
        // shape.csv: 8 snapshots of a 2-element cable swinging out along y.
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("shape.csv");
        let mut text = String::from("t,node,xi,x,y,z,tension\n");
        for k in 0..8 {
            for node in 0..=2 {
                let xi = node as f64 / 2.0;
                let _ = writeln!(
                    text,
                    "{k},{node},{xi},{},{},0,100",
                    10.0 * xi,
                    0.1 * k as f64 * xi
                );
            }
        }
        std::fs::write(&csv, text).unwrap();
        let svg_path = dir.path().join("shape.svg");
        plot_shape(&csv, &svg_path, "profile", None).unwrap();
        let svg = std::fs::read_to_string(&svg_path).unwrap();
        let names = elements(&svg).unwrap();
        assert_eq!(names.iter().filter(|n| *n == "polyline").count(), PROFILES);
        assert!(svg.contains("horizontal offset y [m]"));
        assert!(svg.contains("t = 0 s") && svg.contains("t = 7 s"));
        // Depth grows downwards: the drum (x = 0) is drawn above the lower end (x = 10).
        let line = svg.lines().find(|l| l.starts_with("<polyline")).unwrap();
        let ys: Vec<f64> = line
            .split("points=\"")
            .nth(1)
            .unwrap()
            .split_whitespace()
            .filter_map(|p| p.split(',').nth(1)?.trim_end_matches('"').parse().ok())
            .collect();
        assert!(ys[0] < ys[2], "{ys:?}");
    }

    #[test]
    fn checker_rejects_broken_xml() {
        assert!(elements("<svg><g></svg>").is_err());
        assert!(elements("<svg><text>a & b</text></svg>").is_err());
        assert!(elements("<svg><rect x=\"1/></svg>").is_err());
        assert_eq!(elements("<svg><g/></svg>").unwrap(), vec!["svg", "g"]);
    }

    #[test]
    fn comparison_plot_overlays_and_differences() {
        let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.01).collect();
        let a: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        let b: Vec<f64> = t.iter().map(|t| t.sin() + 1e-6).collect();
        let runs = vec![
            ("cvode".to_string(), t.as_slice(), a.as_slice()),
            ("rk45".to_string(), t.as_slice(), b.as_slice()),
        ];
        let svg = render(&comparison_figure("v@0.5", &runs, "cmp"));
        let names = elements(&svg).unwrap();
        assert_eq!(names.iter().filter(|n| *n == "polyline").count(), 3);
        assert!(svg.contains("rk45 - cvode"));
    }

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let (step, t) = ticks(0.0, 0.3);
        assert_eq!(step, 0.05);
        assert_eq!(t.len(), 7);
        assert_eq!(t[0], 0.0);
        assert_eq!(tick_label(t[6], step), "0.30");
        let (step, t) = ticks(-5.2e-3, 5.2e-3);
        assert_eq!(step, 2e-3);
        assert_eq!(t.len(), 5);
        assert_eq!(si_prefix(5.2e-3), (1e-3, "m"));
        assert_eq!(si_prefix(0.5), (1.0, ""));
        assert_eq!(tick_label(-1e-17, 0.5), "0.0");
    }

    /// A work-precision style figure: three points per line from 2e-6 to 3e-2 against
    /// 40..9e4, log-log, with markers.
    #[test]
    fn log_axes_tick_the_decades_and_markers_sit_at_the_points() {
        let x = [40.0, 900.0, 9.0e4];
        let series = vec![
            Series::new("a", &x[..], vec![3e-2, 1e-4, 2e-6], 0).marked(
                Marker::Circle,
                vec!["1e-4".into(), "1e-6".into(), "1e-8".into()],
            ),
            Series::new("b", &x[..], vec![1e-2, 1e-3, 1e-5], 1).marked(Marker::Square, vec![]),
            // A non-positive value has no logarithm: it is not drawn (not an error).
            Series::new("c", &x[..], vec![0.0, 1e-3, 1e-4], 2),
        ];
        let fig = Figure {
            title: "wp".into(),
            subtitle: String::new(),
            panels: vec![Panel::new("error", "1", series)],
        };
        let axes = Axes {
            x_quantity: "evaluations",
            x_unit: "1",
            time_series: false,
            x_scale: Scale::Log,
            y_scale: Scale::Log,
            ..TIME_AXES
        };
        let svg = render_on(&fig, &axes);
        let names = elements(&svg).unwrap();
        // One marker per point of the marked series, plus one in the legend each.
        assert_eq!(names.iter().filter(|n| *n == "circle").count(), 3 + 1);
        assert_eq!(svg.matches(r#"<rect class="marker""#).count(), 3 + 1);
        assert!(svg.contains(">1e-6</text>"));
        // Tick labels: the decades spanned, 1e-6 .. 1e-1 (errors) and 10 .. 1e5 (cost).
        let labels: Vec<&str> = svg
            .lines()
            .filter(|l| l.starts_with("<text class=\"tick\""))
            .map(|l| l.split('>').nth(1).unwrap().trim_end_matches("</text"))
            .collect();
        for want in [
            "1e-6", "1e-5", "1e-4", "1e-3", "1e-2", "1e-1", "10", "1e2", "1e5",
        ] {
            assert!(labels.contains(&want), "{want}: {labels:?}");
        }
        assert!(
            !labels.contains(&"1e-7") && !labels.contains(&"1e6"),
            "{labels:?}"
        );
        // Decades are equally spaced: the positions of the x ticks 10, 1e2, 1e3 differ by
        // the same amount, and a marker at 900 lies between the ticks of 1e2 and 1e3 at
        // log10(9) = 0.954 of the way.
        // The number in `attribute="..."` of an element's line.
        let attribute = |line: &str, name: &str| -> f64 {
            let after = line.split(&format!(" {name}=\"")).nth(1).unwrap();
            after.split('"').next().unwrap().parse().unwrap()
        };
        let x_of = |label: &str| -> f64 {
            let line = svg
                .lines()
                .find(|l| {
                    l.starts_with("<text class=\"tick\"")
                        && l.contains("middle")
                        && l.ends_with(&format!(">{label}</text>"))
                })
                .unwrap();
            attribute(line, "x")
        };
        let (x1, x2, x3) = (x_of("10"), x_of("1e2"), x_of("1e3"));
        assert!(((x3 - x2) - (x2 - x1)).abs() < 0.2, "{x1} {x2} {x3}");
        let circles: Vec<f64> = svg
            .lines()
            .filter(|l| l.starts_with("<circle"))
            .map(|l| attribute(l, "cx"))
            .collect();
        let at_900 = x2 + 9f64.log10() * (x3 - x2);
        assert!(
            circles.iter().any(|c| (c - at_900).abs() < 0.2),
            "{circles:?} {at_900}"
        );
        // Minor ticks (2..9 in each decade) are drawn, unlabelled.
        assert!(svg.matches(r##"stroke="#f3f3f3""##).count() >= 8 * 4);
        // Linear axes keep their 1-2-5 ticks and no markers by default.
        let lin = render(&Figure {
            title: "lin".into(),
            subtitle: String::new(),
            panels: vec![Panel::new(
                "v",
                "m",
                vec![Series::new("a", &x[..], vec![1.0, 2.0, 3.0], 0)],
            )],
        });
        assert!(!lin.contains("class=\"marker\"") && !lin.contains(">1e2<"));
    }

    #[test]
    fn reduction_keeps_extremes() {
        let t: Vec<f64> = (0..10_000).map(|k| k as f64).collect();
        let mut y = vec![0.0; 10_000];
        y[1234] = 7.0;
        y[8765] = -3.0;
        let keep = reduce(&t, &y, 100);
        assert!(keep.contains(&1234) && keep.contains(&8765));
        assert!(keep.len() <= 400);
        assert!(keep.windows(2).all(|w| w[0] < w[1]));
    }
}
