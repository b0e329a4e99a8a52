//! A progress line on stderr for long runs: simulated time against `t_end`, percent,
//! wall time and an estimate of the time left. Redrawn at most [`REDRAW_EVERY`] on a
//! terminal; as plain lines, at most once per [`LINE_EVERY`], when stderr is a file or
//! pipe (so logs stay readable).

use std::io::Write;
use std::time::{Duration, Instant};

pub const REDRAW_EVERY: Duration = Duration::from_millis(200);
pub const LINE_EVERY: Duration = Duration::from_secs(1);
const BAR_WIDTH: usize = 28;

pub struct Progress {
    label: String,
    t0: f64,
    t_end: f64,
    start: Instant,
    last_draw: Option<Instant>,
    terminal: bool,
    drawn: bool,
}

impl Progress {
    /// `terminal`: redraw in place with `\r` (otherwise print whole lines).
    pub fn new(label: &str, t0: f64, t_end: f64, terminal: bool) -> Self {
        Self {
            label: label.to_string(),
            t0,
            t_end,
            start: Instant::now(),
            last_draw: None,
            terminal,
            drawn: false,
        }
    }

    /// Report that the integration has reached `t` (drawn only if the throttle allows).
    pub fn update(&mut self, t: f64) {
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
        self.draw(t);
    }

    /// Draw the final state and end the line. On a terminal a run too short to have
    /// drawn anything stays silent; a requested line-mode progress always ends with one.
    pub fn finish(&mut self, t: f64) {
        if self.drawn || !self.terminal {
            self.draw(t);
            if self.terminal {
                eprintln!();
            }
        }
    }

    fn draw(&mut self, t: f64) {
        let line = render(
            &self.label,
            t,
            self.t0,
            self.t_end,
            self.start.elapsed().as_secs_f64(),
        );
        let mut err = std::io::stderr().lock();
        // Progress is advisory: a closed stderr must not stop the run.
        let _ = if self.terminal {
            write!(err, "\r{line}\x1b[K")
        } else {
            writeln!(err, "{line}")
        };
        let _ = err.flush();
        self.drawn = true;
    }
}

/// One progress line, e.g. `rk45 [#######.....] t = 0.15/0.3 s  50.0%  wall 1.2 s  ETA 1.2 s`.
pub fn render(label: &str, t: f64, t0: f64, t_end: f64, wall: f64) -> String {
    let span = t_end - t0;
    let frac = if span > 0.0 {
        ((t - t0) / span).clamp(0.0, 1.0)
    } else {
        1.0
    };
    let filled = (frac * BAR_WIDTH as f64).round() as usize;
    let bar: String = "#".repeat(filled) + &".".repeat(BAR_WIDTH - filled);
    let eta = if frac > 0.0 {
        format_duration(wall * (1.0 - frac) / frac)
    } else {
        "?".into()
    };
    let prefix = if label.is_empty() {
        String::new()
    } else {
        format!("{label} ")
    };
    format!(
        "{prefix}[{bar}] t = {t:.4e}/{t_end:.4e} s {:5.1}%  wall {}  ETA {eta}",
        100.0 * frac,
        format_duration(wall)
    )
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
    fn line_shows_fraction_wall_and_eta() {
        let l = render("rk45", 0.15, 0.0, 0.3, 2.0);
        assert!(l.starts_with("rk45 ["), "{l}");
        assert!(l.contains(" 50.0%"), "{l}");
        assert!(l.contains("wall 2.0 s"), "{l}");
        // Half done in 2 s: 2 s to go.
        assert!(l.contains("ETA 2.0 s"), "{l}");
        assert_eq!(l.matches('#').count(), BAR_WIDTH / 2);
        assert!(render("", 0.0, 0.0, 1.0, 0.0).contains("ETA ?"));
        assert_eq!(format_duration(3725.0), "1h02m");
        assert_eq!(format_duration(61.0), "1m01s");
    }
}
