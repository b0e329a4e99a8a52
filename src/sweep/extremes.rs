//! The extremes a lifting analysis states per grid point (`summary.csv`): MPMs of each tension's
//! maximum and minimum, intervals, seeds needed, the 0.9 rule (docs/sweeps.md, "Extremes").

use super::table::{number, Row, Table, POT_FIELDS, POT_SIDES};
use crate::exit::Failure;
use crate::stats::gumbel_interval::Pivot;
use crate::stats::weibull::{self, PeakFit};
use crate::stats::{Estimate, Gumbel};

/// The estimator of the extremes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Gumbel fit to the seeds' maxima.
    #[default]
    Gumbel,
    /// Weibull fit to each seed's peaks over a threshold.
    Pot,
}

impl Method {
    /// Its name in `--stats-method` and the `method` column.
    pub fn name(self) -> &'static str {
        match self {
            Method::Gumbel => "gumbel",
            Method::Pot => "pot",
        }
    }

    /// Parse `--stats-method`.
    pub fn parse(text: &str) -> Result<Method, Failure> {
        match text {
            "gumbel" => Ok(Method::Gumbel),
            "pot" => Ok(Method::Pot),
            _ => Err(Failure::bad_input(format!(
                "--stats-method {text}: expected gumbel (a Gumbel fit to the seeds' \
                 maxima) or pot (peaks over threshold, a Weibull fit to each seed's peaks)"
            ))),
        }
    }
}

/// What the extremes of a sweep with seeds are stated for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtremesOptions {
    /// The duration of the MPMs \[s\]; `None`: the simulated one (each point's
    /// `duration_s`).
    pub duration: Option<f64>,
    /// The estimator.
    pub method: Method,
    /// The intervals' two-sided confidence level.
    pub confidence: f64,
    /// The relative half-width the seeds needed are counted for.
    pub half_width: f64,
}

impl Default for ExtremesOptions {
    fn default() -> Self {
        Self {
            duration: None,
            method: Method::Gumbel,
            confidence: 0.9,
            half_width: 0.02,
        }
    }
}

/// Parse `--duration`: a number of seconds, or with a unit `s`, `min`, `h` (`3h`,
/// `30min`, `1800s`, `1800`).
pub(crate) fn parse_duration(text: &str) -> Result<f64, Failure> {
    let t = text.trim();
    let (number, unit) = [("min", 60.0), ("h", 3600.0), ("s", 1.0)]
        .iter()
        .find_map(|(suffix, unit)| Some((t.strip_suffix(suffix)?, *unit)))
        .unwrap_or((t, 1.0));
    match number.trim().parse::<f64>() {
        Ok(x) if x > 0.0 && x.is_finite() => Ok(x * unit),
        _ => Err(Failure::bad_input(format!(
            "--duration {text}: expected a positive duration in s, min or h (e.g. 3h, \
             30min, 1800s)"
        ))),
    }
}

/// Parse a fraction for `flag` (`0.9` or `90%`) strictly between 0 and 1.
pub(crate) fn parse_fraction(flag: &str, text: &str) -> Result<f64, Failure> {
    let t = text.trim();
    let value = match t.strip_suffix('%') {
        Some(p) => p.trim().parse::<f64>().map(|x| x / 100.0),
        None => t.parse::<f64>(),
    };
    match value {
        Ok(x) if x > 0.0 && x < 1.0 => Ok(x),
        _ => Err(Failure::bad_input(format!(
            "{flag} {text}: expected a fraction between 0 and 1 (e.g. 0.9 or 90%)"
        ))),
    }
}

/// The drum's channel, whose static value the 0.9 rule is stated against.
pub(crate) const DRUM: &str = "N@0";
/// The column of the static drum tension (from each run's `summary.json`).
const STATIC_DRUM: &str = "tension_statistics.static_drum_N";
/// The design rule's limit on the dynamic load against the static one.
pub(crate) const RULE: f64 = 0.9;

/// The per-seed cells of one record for the `pot` estimator: the fits to its peaks
/// and to its troughs (`channel` is `N@P`); none where a fit is impossible.
pub(crate) fn pot_cells(channel: &str, x: &[f64], duration: f64, row: &mut Row) {
    let mut scratch = Vec::new();
    let negated: Vec<f64> = x.iter().map(|v| -v).collect();
    for (side, record) in POT_SIDES.iter().zip([x, &negated[..]]) {
        if let Some((_, fit)) = PeakFit::of_record(record, duration, &mut scratch) {
            for (field, v) in POT_FIELDS
                .iter()
                .zip([fit.threshold, fit.scale, fit.shape, fit.rate])
            {
                row.insert(format!("{channel}.{side}.{field}"), number(v));
            }
        }
    }
}

/// The extremes' columns of `summary.csv` for the tension `channels` (`N@P`), after
/// `duration_s` and the `N@P.mpm` columns.
pub fn columns(channels: &[String]) -> Vec<String> {
    let mut c = vec![
        "mpm_duration_s".to_string(),
        "method".into(),
        "confidence".into(),
    ];
    for ch in channels {
        for side in ["max", "min"] {
            for suffix in ["mpm", "mpm_lo", "mpm_hi", "seeds_needed"] {
                c.push(format!("{ch}.{side}_{suffix}"));
            }
        }
        if ch == DRUM {
            c.extend(
                ["dynamic_ratio", "dynamic_ratio_hi", "rule_0.9"].map(|s| format!("{ch}.{s}")),
            );
        }
    }
    c
}

/// The finished seeds of one grid point: the `sweep.csv` columns and their rows.
pub(crate) struct Seeds<'a> {
    /// The table's column names.
    pub columns: &'a [String],
    /// The rows of the point's finished runs.
    pub rows: Vec<&'a [String]>,
    /// The duration of each seed's statistics \[s\].
    pub duration: f64,
}

impl Seeds<'_> {
    /// The numbers of `column` in the seeds' rows (unparsable cells left out).
    pub(crate) fn values(&self, column: &str) -> Vec<f64> {
        let Some(i) = self.columns.iter().position(|c| c == column) else {
            return Vec::new();
        };
        self.rows.iter().filter_map(|r| r[i].parse().ok()).collect()
    }

    /// The seeds' peak fits of `channel` on `side` (with the record's mean as origin;
    /// the troughs' origin is the negated mean).
    fn pot_fits(&self, channel: &str, side: &str) -> Vec<(f64, PeakFit)> {
        let col = |name: String| self.columns.iter().position(|c| *c == name);
        let mean = col(format!("{channel}.mean"));
        let fields: Vec<Option<usize>> = POT_FIELDS
            .iter()
            .map(|f| col(format!("{channel}.{side}.{f}")))
            .collect();
        let sign = if side == POT_SIDES[0] { 1.0 } else { -1.0 };
        self.rows
            .iter()
            .filter_map(|r| {
                let get = |i: Option<usize>| r[i?].parse::<f64>().ok();
                let fit = PeakFit {
                    threshold: get(fields[0])?,
                    scale: get(fields[1])?,
                    shape: get(fields[2])?,
                    rate: get(fields[3])?,
                };
                Some((sign * get(mean)?, fit))
            })
            .collect()
    }

    /// The MPMs of the maximum and the minimum of `channel` over `target` \[s\].
    pub(crate) fn extremes(
        &self,
        channel: &str,
        target: f64,
        options: &ExtremesOptions,
        pivot: &mut PivotCache,
    ) -> [Option<Estimate>; 2] {
        let c = options.confidence;
        let [max, negated_min] = match options.method {
            Method::Gumbel => {
                let ratio = target / self.duration;
                let max = self.values(&format!("{channel}.max"));
                let min = self.values(&format!("{channel}.min"));
                let negated: Vec<f64> = min.iter().map(|x| -x).collect();
                [max, negated].map(|x| {
                    let fit = Gumbel::fit_moments(&x).ok()?;
                    Some(pivot.get(x.len(), ratio, c)?.mpm(&fit))
                })
            }
            Method::Pot => {
                POT_SIDES.map(|side| weibull::mpm(&self.pot_fits(channel, side), target, c).ok())
            }
        };
        // The minimum was fitted as the maximum of the negated record.
        [max, negated_min.map(Estimate::negated)]
    }

    /// The cells of [`columns`] for this point.
    pub(crate) fn cells(
        &self,
        channels: &[String],
        options: &ExtremesOptions,
        pivot: &mut PivotCache,
    ) -> Vec<String> {
        let target = options.duration.unwrap_or(self.duration);
        let mut cells = vec![
            number(target),
            options.method.name().into(),
            number(options.confidence),
        ];
        let static_drum = self.values(STATIC_DRUM).first().copied();
        for ch in channels {
            let [max, min] = self.extremes(ch, target, options, pivot);
            for e in [max, min] {
                match e {
                    Some(e) => cells.extend([
                        number(e.value),
                        number(e.lo),
                        number(e.hi),
                        e.samples_needed(options.half_width)
                            .map_or(String::new(), |k| k.to_string()),
                    ]),
                    None => cells.extend(std::iter::repeat_n(String::new(), 4)),
                }
            }
            if ch == DRUM {
                match (min, static_drum) {
                    (Some(m), Some(s)) if s > 0.0 => {
                        let [ratio, worst, best] = [m.value, m.lo, m.hi].map(|x| (s - x) / s);
                        let verdict = if worst <= RULE {
                            "met"
                        } else if best > RULE {
                            "not met"
                        } else {
                            "undecided"
                        };
                        cells.extend([number(ratio), number(worst), verdict.into()]);
                    }
                    _ => cells.extend(std::iter::repeat_n(String::new(), 3)),
                }
            }
        }
        cells
    }
}

/// The bootstrapped pivots of a summary, by seed count and duration ratio (every channel
/// of a point, and usually every point, shares one).
#[derive(Default)]
pub(crate) struct PivotCache(Vec<Pivot>);

impl PivotCache {
    fn get(&mut self, samples: usize, ratio: f64, confidence: f64) -> Option<Pivot> {
        if let Some(p) = self.0.iter().find(|p| p.is_for(samples, ratio, confidence)) {
            return Some(*p);
        }
        let p = Pivot::new(samples, ratio, confidence).ok()?;
        self.0.push(p);
        Some(p)
    }
}

/// The lines the sweep prints for the drum channel of every point of `summary`.
pub fn report(summary: &Table, keys: &[String], options: &ExtremesOptions) -> Vec<String> {
    let col = |name: &str| summary.columns.iter().position(|c| c == name);
    let mut lines = Vec::new();
    for r in &summary.rows {
        let get = |name: &str| col(name).map_or("", |i| r[i].as_str());
        let num = |name: &str| get(name).parse::<f64>().ok();
        let (Some(mpm), Some(lo), Some(hi)) = (
            num("N@0.max_mpm"),
            num("N@0.max_mpm_lo"),
            num("N@0.max_mpm_hi"),
        ) else {
            continue;
        };
        let point: Vec<String> = keys.iter().map(|k| format!("{k}={}", get(k))).collect();
        let head = if point.is_empty() {
            String::new()
        } else {
            format!("{}: ", point.join(", "))
        };
        let pct = num("confidence").map_or(String::new(), |c| format!("{:.0} %", 100.0 * c));
        let mut line = format!(
            "{head}drum tension N@0 over {} s ({}, {} seeds of {} s): MPM {} N ({pct} \
             interval {} to {} N; a {:.0} % half-width needs {} seeds)",
            get("mpm_duration_s"),
            get("method"),
            get("runs"),
            get("duration_s"),
            mpm.round(),
            lo.round(),
            hi.round(),
            100.0 * options.half_width,
            get("N@0.max_seeds_needed"),
        );
        if let (Some(m), Some(l), Some(h)) = (
            num("N@0.min_mpm"),
            num("N@0.min_mpm_lo"),
            num("N@0.min_mpm_hi"),
        ) {
            line.push_str(&format!(
                "; minimum MPM {} N ({} to {} N)",
                m.round(),
                l.round(),
                h.round()
            ));
        }
        if let Some(ratio) = num("N@0.dynamic_ratio") {
            line.push_str(&format!(
                "; dynamic load {:.3} of the static (at most {:.3} in the interval): \
                 0.9 rule {}",
                ratio,
                num("N@0.dynamic_ratio_hi").unwrap_or(f64::NAN),
                get("N@0.rule_0.9")
            ));
        }
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_and_fractions_parse_with_their_units_and_bad_ones_name_the_flag() {
        for (text, s) in [
            ("3h", 10800.0),
            ("30min", 1800.0),
            ("1800s", 1800.0),
            ("90", 90.0),
        ] {
            assert_eq!(parse_duration(text).unwrap(), s, "{text}");
        }
        for bad in ["3 days", "0h", "-1", "h"] {
            let e = parse_duration(bad).unwrap_err();
            assert!(e.message.starts_with(&format!("--duration {bad}:")), "{e}");
        }
        assert_eq!(parse_fraction("--confidence", "95%").unwrap(), 0.95);
        assert!(parse_fraction("--confidence", "1").is_err());
        assert!(Method::parse("mle").unwrap_err().message.contains("gumbel"));
    }

    /// The 0.9 rule on the drum's minimum against a static tension of 1000 N: minima
    /// near 500 N (dynamic load 0.5) meet it, near 45 N (0.95) do not, and minima
    /// about 100 N put the rule's 0.9 inside the interval: undecided.
    #[test]
    fn the_rule_is_met_not_met_or_undecided_by_the_interval() {
        let columns: Vec<String> = ["N@0.max", "N@0.min", STATIC_DRUM]
            .map(String::from)
            .to_vec();
        let verdict = |minima: [f64; 5]| {
            let rows: Vec<Vec<String>> = minima
                .iter()
                .map(|m| vec![number(2000.0 - m), number(*m), "1000".into()])
                .collect();
            let seeds = Seeds {
                columns: &columns,
                rows: rows.iter().map(|r| r.as_slice()).collect(),
                duration: 1800.0,
            };
            let cells = seeds.cells(
                &[DRUM.into()],
                &ExtremesOptions::default(),
                &mut PivotCache::default(),
            );
            let names = super::columns(&[DRUM.into()]);
            let at = |c: &str| cells[names.iter().position(|n| n == c).unwrap()].clone();
            let ratio: f64 = at("N@0.dynamic_ratio").parse().unwrap();
            let mpm: f64 = at("N@0.min_mpm").parse().unwrap();
            assert!((ratio - (1000.0 - mpm) / 1000.0).abs() < 1e-12);
            at("N@0.rule_0.9")
        };
        assert_eq!(verdict([480.0, 500.0, 520.0, 490.0, 510.0]), "met");
        assert_eq!(verdict([40.0, 45.0, 50.0, 42.0, 48.0]), "not met");
        assert_eq!(verdict([90.0, 110.0, 95.0, 105.0, 100.0]), "undecided");
    }
}
