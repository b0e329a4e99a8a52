//! The paper's claims measured on the runs of `drumline figures`: each [`Claim`] a number with a
//! stable key, listed in `DIR/claims.txt` and quoted in REPRODUCTION.md.

use super::batch::Done;
use super::measure::{band_peak, crossing_frequency, half_periods, half_range, peak};
use drumline::signal::max_abs_diff;
use std::collections::HashMap;
use std::fmt::Write;

/// One measured number. Measurements are taken on the probe channels with
/// [`super::measure`]: local frequencies from the first and the last half period (mean
/// crossings), amplitudes as peaks in a window. A claim whose run is missing or too short to
/// measure is left out.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Claim {
    /// Stable key, as REPRODUCTION.md marks it (`fig06.out_nl_c.f_first`).
    pub key: String,
    /// What is measured.
    pub what: String,
    /// The measured value, SI.
    pub value: f64,
    /// Its unit.
    pub unit: &'static str,
}

struct Claims<'a> {
    runs: &'a HashMap<String, Done>,
    out: Vec<Claim>,
}

impl<'a> Claims<'a> {
    fn series(&self, run: &str, channel: &str) -> Option<(&'a [f64], &'a [f64])> {
        let d = self.runs.get(run)?;
        Some((d.table.time(), d.table.column(channel)?))
    }

    fn push(&mut self, key: &str, what: impl Into<String>, value: Option<f64>, unit: &'static str) {
        if let Some(value) = value.filter(|v| v.is_finite()) {
            self.out.push(Claim {
                key: key.to_string(),
                what: what.into(),
                value,
                unit,
            });
        }
    }

    fn t_end(&self, run: &str) -> f64 {
        self.runs
            .get(run)
            .and_then(|d| d.table.time().last().copied())
            .unwrap_or(0.0)
    }

    /// Local frequency and peak amplitude of the first and last half periods, and the
    /// length at the middle of each.
    fn half_period_claims(&mut self, key: &str, run: &str, channel: &str) {
        let Some((t, x)) = self.series(run, channel) else {
            return;
        };
        let hp = half_periods(t, x, 0.0, f64::INFINITY, level(channel));
        let l = self.runs[run].table.column("l");
        let length_at = |tm: f64| {
            let l = l?;
            let i = t.partition_point(|&s| s < tm).min(l.len() - 1);
            Some(l[i])
        };
        for (which, half) in [("first", hp.first()), ("last", hp.last())] {
            let Some(&(a, b)) = half else { continue };
            self.push(
                &format!("{key}.f_{which}"),
                format!("{run} {channel}: frequency of the {which} half period ({a:.3}-{b:.3} s)"),
                Some(1.0 / (2.0 * (b - a))),
                "Hz",
            );
            self.push(
                &format!("{key}.amp_{which}"),
                format!("{run} {channel}: peak |x| in the {which} half period"),
                Some(peak(t, x, a, b)),
                "m",
            );
            self.push(
                &format!("{key}.l_{which}"),
                format!("{run}: length in the middle of the {which} half period"),
                length_at(0.5 * (a + b)),
                "m",
            );
        }
    }

    /// The bounds of a window of a run.
    fn bounds(&self, run: &str, w: Win) -> (f64, f64) {
        let end = self.t_end(run);
        match w {
            Win::All => (0.0, end),
            Win::Span(a, b) => (a, b),
            Win::Last(d) => (end - d, end),
        }
    }

    /// A measurement `f(t, x, t0, t1)` of a channel in a window, as a claim.
    #[allow(clippy::too_many_arguments)]
    fn measure(
        &mut self,
        key: &str,
        what: &str,
        run: &str,
        channel: &str,
        w: Win,
        unit: &'static str,
        f: impl Fn(&[f64], &[f64], f64, f64) -> Option<f64>,
    ) {
        let Some((t, x)) = self.series(run, channel) else {
            return;
        };
        let (a, b) = self.bounds(run, w);
        let value = f(t, x, a, b);
        self.push(
            key,
            format!("{run} {channel}: {what} in [{a}, {b}] s"),
            value,
            unit,
        );
    }

    fn peak_claim(&mut self, key: &str, run: &str, channel: &str, w: Win) {
        self.measure(key, "peak |x|", run, channel, w, "m", |t, x, a, b| {
            Some(peak(t, x, a, b))
        });
    }

    fn range_claim(&mut self, key: &str, run: &str, channel: &str, w: Win) {
        self.measure(key, "half range", run, channel, w, "m", |t, x, a, b| {
            Some(half_range(t, x, a, b))
        });
    }

    fn frequency_claim(&mut self, key: &str, run: &str, channel: &str, w: Win) {
        let lv = level(channel);
        self.measure(
            key,
            "crossing frequency",
            run,
            channel,
            w,
            "Hz",
            |t, x, a, b| crossing_frequency(t, x, a, b, lv),
        );
    }

    /// The period from the crossing frequency over the whole run.
    fn period_claim(&mut self, key: &str, run: &str, channel: &str) {
        let lv = level(channel);
        self.measure(
            key,
            "crossing period",
            run,
            channel,
            Win::All,
            "s",
            |t, x, a, b| crossing_frequency(t, x, a, b, lv).map(|f| 1.0 / f),
        );
    }

    /// The strongest tone in a band over the whole run, on a grid of `steps` frequencies.
    fn band_claim(&mut self, key: &str, run: &str, channel: &str, band: (f64, f64), steps: usize) {
        let what = format!("strongest tone in {}-{} Hz", band.0, band.1);
        self.measure(key, &what, run, channel, Win::All, "Hz", |t, x, a, b| {
            band_peak(t, x, a, b, band, steps)
        });
    }

    /// Half ranges in the first and last `span` seconds.
    fn range_claims(&mut self, key: &str, run: &str, channel: &str, span: f64) {
        self.range_claim(
            &format!("{key}.range_first"),
            run,
            channel,
            Win::Span(0.0, span),
        );
        self.range_claim(&format!("{key}.range_last"), run, channel, Win::Last(span));
    }

    /// Vibration energy `E - rho l l'^2 / 2` (the total minus the transport kinetic
    /// energy of the cable) at the first and the last sample, for a fixed lower end.
    fn energy_claims(&mut self, key: &str, run: &str, rho: f64, speed: f64) {
        let Some(d) = self.runs.get(run) else { return };
        let (Some(e), Some(l)) = (d.table.column("energy"), d.table.column("l")) else {
            return;
        };
        let vib = |i: usize| e[i] - 0.5 * rho * l[i] * speed * speed;
        let n = e.len();
        if n < 2 {
            return;
        }
        self.push(
            &format!("{key}.e_first"),
            format!("{run}: vibration energy E - rho l c^2/2 at t = 0"),
            Some(vib(0)),
            "J",
        );
        self.push(
            &format!("{key}.e_last"),
            format!("{run}: vibration energy E - rho l c^2/2 at the end"),
            Some(vib(n - 1)),
            "J",
        );
    }
}

/// A time window of a run.
#[derive(Debug, Clone, Copy)]
enum Win {
    All,
    Span(f64, f64),
    /// The last `d` seconds.
    Last(f64),
}

/// The crossing level of a channel: zero for transverse, the mean for axial.
fn level(channel: &str) -> Option<f64> {
    (!channel.starts_with("u@")).then_some(0.0)
}

/// Every claim that the available runs allow.
pub(crate) fn evaluate(runs: &HashMap<String, Done>) -> Vec<Claim> {
    let mut c = Claims {
        runs,
        out: Vec::new(),
    };
    // Fig. 3: distance of each mesh from n = 32 at the midpoint.
    if let Some((_, fine)) = c.series("fig03_n32", "v@0.5") {
        let amp = drumline::signal::amplitude(fine);
        for n in [4, 8, 16] {
            let d = c
                .series(&format!("fig03_n{n}"), "v@0.5")
                .map(|(_, x)| max_abs_diff(x, fine) / amp);
            c.push(
                &format!("fig03.rel_diff_n{n}"),
                format!("max |v_{n} - v_32| / max |v_32| at l/2"),
                d,
                "",
            );
        }
    }
    // Fig. 4: periods; 1-D against 2-D.
    c.period_claim("fig04.period_v", "fig04_1d", "v@0.5");
    for (run, name) in [("fig04_2d_tc", "tc"), ("fig04_2d_u0", "u0")] {
        for (probe, p) in [("u@0.25", "q"), ("u@0.5", "m")] {
            c.band_claim(
                &format!("fig04.{name}.f_u_{p}"),
                run,
                probe,
                (5.0, 400.0),
                3951,
            );
        }
    }
    if let (Some((_, a)), Some((_, b))) = (
        c.series("fig04_1d", "v@0.5"),
        c.series("fig04_2d_tc", "v@0.5"),
    ) {
        c.push(
            "fig04.v_1d_vs_2d",
            "max |v_1D - v_2D| / b at l/2",
            Some(max_abs_diff(a, b) / 0.005),
            "",
        );
    }
    // Fig. 5: the 1-D frequency above the 2-D ones.
    for (run, name) in [
        ("fig05_1d", "1d"),
        ("fig05_2d_tc", "2d_tc"),
        ("fig05_2d_u0", "2d_u0"),
    ] {
        c.frequency_claim(&format!("fig05.f_{name}"), run, "v@0.5", Win::All);
    }
    // Fig. 6: frequency and amplitude at the start and the end of the motion.
    for run in [
        "fig06_out_nl_c",
        "fig06_out_nl_g",
        "fig06_out_lin_g",
        "fig06_in_nl_c",
        "fig06_in_nl_g",
        "fig06_in_lin_g",
    ] {
        let key = run.replace("fig06_", "fig06.");
        c.half_period_claims(&key, run, "v@0.5");
        c.range_claims(&format!("{key}.u"), run, "u@0.5", 0.05);
        let speed = if run.contains("_out_") { 1.0 } else { -1.0 };
        c.energy_claims(&key, run, 1.0, speed);
        c.frequency_claim(&format!("{key}.f_mean"), run, "v@0.5", Win::All);
    }
    // Figs. 7, 8: pendulum and guided end.
    c.period_claim("fig07.period_v", "fig07", "v@1.0");
    for run in ["fig07", "fig08"] {
        c.band_claim(&format!("{run}.f_u_end"), run, "u@1.0", (1.0, 30.0), 2901);
    }
    c.band_claim("fig07.f_u_mid_high", "fig07", "u@0.5", (30.0, 400.0), 3701);
    c.peak_claim("fig08.v_end", "fig08", "v@1.0", Win::All);
    c.frequency_claim("fig08.f_v_mid", "fig08", "v@0.5", Win::All);
    // Fig. 9: the pendulum paid out and retracted; windows after the start-up transient
    // of the axial response (its first half period).
    for (run, key, early, late) in [
        ("fig09_out", "fig09.out", (0.15, 0.55), (0.55, 0.95)),
        ("fig09_in", "fig09.in", (0.0, 0.2), (0.2, 0.35)),
    ] {
        for (which, (a, b)) in [("early", early), ("late", late)] {
            let w = Win::Span(a, b);
            c.frequency_claim(&format!("{key}.f_u_{which}"), run, "u@1.0", w);
            c.range_claim(&format!("{key}.u_{which}"), run, "u@1.0", w);
        }
        c.peak_claim(&format!("{key}.v_end_last"), run, "v@1.0", Win::Last(0.1));
    }
    // Fig. 10: current against still water, and the same cable in vacuo (Fig. 5's 2-D
    // tension-consistent run).
    for (run, key) in [
        ("fig10_current", "fig10.current"),
        ("fig10_still", "fig10.still"),
        ("fig05_2d_tc", "fig10.vacuum"),
    ] {
        c.peak_claim(&format!("{key}.v_last"), run, "v@0.5", Win::Last(0.1));
        c.peak_claim(&format!("{key}.w_max"), run, "w@0.5", Win::All);
        c.frequency_claim(&format!("{key}.f_v"), run, "v@0.5", Win::Span(0.0, 0.3));
    }
    // Fig. 11: still water against vacuum (Fig. 6, non-linear, gravity tension).
    for (run, key) in [
        ("fig11_out", "fig11.out"),
        ("fig11_in", "fig11.in"),
        ("fig06_out_nl_g", "fig11.vacuum_out"),
        ("fig06_in_nl_g", "fig11.vacuum_in"),
    ] {
        c.half_period_claims(key, run, "v@0.5");
        c.range_claims(&format!("{key}.u"), run, "u@0.5", 0.05);
    }
    // Fig. 12: driven by the current.
    for (run, key) in [("fig12_out", "fig12.out"), ("fig12_in", "fig12.in")] {
        c.range_claims(&format!("{key}.v"), run, "v@0.5", 0.1);
        c.range_claims(&format!("{key}.u"), run, "u@0.5", 0.1);
        c.peak_claim(&format!("{key}.v_last"), run, "v@0.5", Win::Last(0.1));
        c.peak_claim(&format!("{key}.v_max"), run, "v@0.5", Win::All);
    }
    // Fig. 13: growth, beating, decay.
    for (run, key) in [
        ("fig13_lin", "fig13.lin"),
        ("fig13_nl", "fig13.nl"),
        ("fig13_water", "fig13.water"),
        ("fig13_lin_tuned", "fig13.lin_tuned"),
    ] {
        c.peak_claim(&format!("{key}.max"), run, "v@0.5", Win::All);
        c.peak_claim(&format!("{key}.first"), run, "v@0.5", Win::Span(0.5, 1.0));
        c.peak_claim(&format!("{key}.last"), run, "v@0.5", Win::Last(0.5));
        // The envelope's smallest value after the first period (beating: it comes back).
        c.measure(
            &format!("{key}.env_min"),
            "smallest half-period peak after the first period",
            run,
            "v@0.5",
            Win::All,
            "m",
            |t, x, a, b| {
                half_periods(t, x, a, b, Some(0.0))
                    .iter()
                    .skip(2)
                    .map(|&(p, q)| peak(t, x, p, q))
                    .reduce(f64::min)
            },
        );
    }
    c.out
}

/// `claims.txt`: one claim a line, `key = value unit  # what`.
pub(crate) fn report(claims: &[Claim]) -> String {
    let mut s = String::new();
    for c in claims {
        let _ = writeln!(s, "{} = {:.6e} {}  # {}", c.key, c.value, c.unit, c.what);
    }
    s
}
