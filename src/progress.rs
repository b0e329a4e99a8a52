//! A progress line on stderr for long runs: simulated time against `t_end`, the length, the
//! drum tension, wall time and the time left (docs/long-runs-and-checkpoints.md).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::Write;
use std::time::{Duration, Instant};

/// How often the progress bar is redrawn on a terminal.
pub(crate) const REDRAW_EVERY: Duration = Duration::from_millis(200);
/// How often a progress line is printed where stderr is not a terminal.
pub(crate) const LINE_EVERY: Duration = Duration::from_secs(1);
/// Bar positions: the fraction of simulated time done, in these units.
const TICKS: u64 = 10_000;

/// What the progress line shows of the run's current state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Snapshot {
    /// Simulated time [s].
    pub t: f64,
    /// Cable length [m].
    pub length: f64,
    /// Tension at the drum [N].
    pub drum_tension: f64,
}

/// The progress line of one run: a bar on a terminal, periodic lines otherwise. On a
/// terminal `indicatif` fits the line to the width and redraws it in place (at most every
/// [`REDRAW_EVERY`]); when stderr is a file or pipe (`--progress`), plain lines are printed
/// at most once per [`LINE_EVERY`], so logs stay readable. Runs that finish within the
/// first interval print nothing on a terminal.
pub(crate) struct Progress {
    label: String,
    t0: f64,
    t_end: f64,
    start: Instant,
    last_draw: Option<Instant>,
    terminal: bool,
    bar: Option<ProgressBar>,
    drawn: bool,
    /// Shown at the end of the line once the run is found far slower than its estimate
    /// ([`Self::slow`]).
    note: Option<String>,
}

impl Progress {
    /// `terminal`: redraw in place (otherwise print whole lines).
    pub(crate) fn new(label: &str, t0: f64, t_end: f64, terminal: bool) -> Self {
        Self {
            label: label.to_string(),
            t0,
            t_end,
            start: Instant::now(),
            last_draw: None,
            terminal,
            bar: None,
            drawn: false,
            note: None,
        }
    }

    /// Replace the note at the end of the line (the pace of a slow run, as it goes).
    pub(crate) fn set_note(&mut self, note: String) {
        self.note = Some(note);
    }

    /// The run goes far slower than its estimate: show `note` on the line from now on and
    /// print `warning` at once (above the bar on a terminal), not only at the end.
    pub(crate) fn slow(&mut self, note: &str, warning: &str) {
        self.note = Some(note.to_string());
        let text = format!("warning: {warning}");
        match &self.bar {
            Some(bar) => bar.println(text),
            None => {
                let mut err = std::io::stderr().lock();
                let _ = writeln!(err, "{text}");
                let _ = err.flush();
            }
        }
    }

    /// Report the run's state (drawn only if the throttle allows).
    pub(crate) fn update(&mut self, s: Snapshot) {
        let every = if self.terminal {
            REDRAW_EVERY
        } else {
            LINE_EVERY
        };
        let now = Instant::now();
        if self.last_draw.is_some_and(|d| now - d < every) {
            return;
        }
        if self.last_draw.is_none() && now - self.start < every {
            // Runs that finish quickly print nothing.
            return;
        }
        self.last_draw = Some(now);
        self.draw(s);
    }

    /// Draw the final state and end the line. On a terminal a run too short to have
    /// drawn anything stays silent; a requested line-mode progress always ends with one.
    pub(crate) fn finish(&mut self, s: Snapshot) {
        if self.drawn || !self.terminal {
            self.draw(s);
        }
        if let Some(bar) = self.bar.take() {
            bar.finish();
            // indicatif leaves the cursor on the bar's line: end it.
            eprintln!();
        }
    }

    fn fraction(&self, t: f64) -> f64 {
        fraction(t, self.t0, self.t_end)
    }

    fn draw(&mut self, s: Snapshot) {
        let wall = self.start.elapsed().as_secs_f64();
        if self.terminal {
            let frac = self.fraction(s.t);
            let mut message = format!("{}  {}", state_text(s, self.t_end), eta_text(frac, wall));
            if let Some(note) = &self.note {
                message.push_str(&format!("  {note}"));
            }
            let label = &self.label;
            let bar = self.bar.get_or_insert_with(|| new_bar(label));
            bar.set_message(message);
            bar.set_position((frac * TICKS as f64).round() as u64);
        } else {
            let mut line = render(&self.label, s, self.t0, self.t_end, wall);
            if let Some(note) = &self.note {
                line.push_str(&format!("  {note}"));
            }
            // Progress is advisory: a closed stderr must not stop the run.
            let mut err = std::io::stderr().lock();
            let _ = writeln!(err, "{line}");
            let _ = err.flush();
        }
        self.drawn = true;
    }
}

/// A bar whose message carries the numbers: `indicatif` shortens the bar (`wide_bar`)
/// to keep the line within the terminal width.
fn new_bar(label: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(TICKS), ProgressDrawTarget::stderr());
    let template = if label.is_empty() {
        "[{wide_bar}] {msg}"
    } else {
        "{prefix} [{wide_bar}] {msg}"
    };
    if let Ok(style) = ProgressStyle::with_template(template) {
        bar.set_style(style.progress_chars("#>."));
    }
    bar.set_prefix(label.to_string());
    bar
}

/// `t = 1.50e2/3.60e3 s  l = 160 m  N0 = 7.68 kN`.
fn state_text(s: Snapshot, t_end: f64) -> String {
    format!(
        "t = {:.3e}/{t_end:.3e} s  l = {} m  N0 = {}N",
        s.t,
        short(s.length),
        si(s.drum_tension)
    )
}

fn eta_text(frac: f64, wall: f64) -> String {
    let eta = if frac > 0.0 {
        format_duration(wall * (1.0 - frac) / frac)
    } else {
        "?".into()
    };
    format!("ETA {eta}")
}

/// One plain progress line (no bar: these go to logs), e.g.
/// `rk45  50.0%  t = 1.500e-1/3.000e-1 s  l = 0.500 m  N0 = 105 N  wall 1.2 s  ETA 1.2 s`.
pub(crate) fn render(label: &str, s: Snapshot, t0: f64, t_end: f64, wall: f64) -> String {
    let frac = fraction(s.t, t0, t_end);
    let prefix = if label.is_empty() {
        String::new()
    } else {
        format!("{label} ")
    };
    format!(
        "{prefix}{:5.1}%  {}  wall {}  {}",
        100.0 * frac,
        state_text(s, t_end),
        format_duration(wall),
        eta_text(frac, wall)
    )
}

/// The part of `[t0, t_end]` done at `t`.
fn fraction(t: f64, t0: f64, t_end: f64) -> f64 {
    let span = t_end - t0;
    if span > 0.0 {
        ((t - t0) / span).clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// Three significant digits, no exponent for everyday magnitudes.
fn short(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || !a.is_finite() {
        format!("{x}")
    } else if !(1e-3..1e6).contains(&a) {
        format!("{x:.2e}")
    } else {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    }
}

/// A force with an SI prefix: `105 `, `7.68 k`, `1.20 M` (the caller appends the unit).
fn si(x: f64) -> String {
    let a = x.abs();
    let (scale, prefix) = if a >= 1e6 {
        (1e6, "M")
    } else if a >= 1e3 {
        (1e3, "k")
    } else {
        (1.0, "")
    };
    format!("{} {prefix}", short(x / scale))
}

fn format_duration(s: f64) -> String {
    if s < 60.0 {
        format!("{s:.1} s")
    } else if s < 3600.0 {
        format!("{}m{:02}s", (s / 60.0) as u64, (s % 60.0) as u64)
    } else {
        format!(
            "{}h{:02}m",
            (s / 3600.0) as u64,
            ((s % 3600.0) / 60.0) as u64
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_shows_time_length_tension_wall_and_eta() {
        let s = Snapshot {
            t: 0.15,
            length: 0.5,
            drum_tension: 104.9,
        };
        let l = render("rk45", s, 0.0, 0.3, 2.0);
        assert!(l.starts_with("rk45  50.0%  t = 1.500e-1/3.000e-1 s"), "{l}");
        assert!(l.contains(" 50.0%"), "{l}");
        assert!(l.contains("l = 0.500 m"), "{l}");
        assert!(l.contains("N0 = 105 N"), "{l}");
        assert!(l.contains("wall 2.0 s"), "{l}");
        // Half done in 2 s: 2 s to go.
        assert!(l.contains("ETA 2.0 s"), "{l}");
        // An ocean run: kN, and a line short enough for a log.
        let ocean = Snapshot {
            t: 1234.5,
            length: 1010.0,
            drum_tension: 16_543.0,
        };
        let l = render("cvode", ocean, 0.0, 3600.0, 125.0);
        assert!(l.contains("N0 = 16.5 kN"), "{l}");
        assert!(l.chars().count() <= 90, "{} {l}", l.len());
        let start = Snapshot { t: 0.0, ..s };
        assert!(render("", start, 0.0, 1.0, 0.0).contains("ETA ?"));
        assert_eq!(format_duration(3725.0), "1h02m");
        assert_eq!(format_duration(61.0), "1m01s");
        assert_eq!(si(1.2e6), "1.20 M");
    }
}
