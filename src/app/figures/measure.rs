//! Measurements on sampled signals: amplitudes and frequencies in time windows (the whole record's
//! dominant frequency is [`drumline::signal::dominant_frequency`]).

/// Indices of the samples with `t0 <= t <= t1`.
pub(crate) fn window(t: &[f64], t0: f64, t1: f64) -> std::ops::Range<usize> {
    let a = t.partition_point(|&x| x < t0);
    let b = t.partition_point(|&x| x <= t1);
    a..b.max(a)
}

/// Half the peak-to-peak excursion in the window (0 for fewer than two samples).
pub(crate) fn half_range(t: &[f64], x: &[f64], t0: f64, t1: f64) -> f64 {
    let w = &x[window(t, t0, t1)];
    let (lo, hi) = w
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    if w.len() < 2 {
        0.0
    } else {
        0.5 * (hi - lo)
    }
}

/// Largest `|x|` in the window.
pub(crate) fn peak(t: &[f64], x: &[f64], t0: f64, t1: f64) -> f64 {
    x[window(t, t0, t1)]
        .iter()
        .fold(0.0, |m: f64, v| m.max(v.abs()))
}

/// Times at which `x` crosses `level` in the window (interpolated); `None`: the window's
/// mean (for a channel with a static offset, such as `u` of a non-linear cable).
pub(crate) fn crossings(t: &[f64], x: &[f64], t0: f64, t1: f64, level: Option<f64>) -> Vec<f64> {
    let r = window(t, t0, t1);
    let (t, x) = (&t[r.clone()], &x[r]);
    if x.len() < 2 {
        return Vec::new();
    }
    let mean = level.unwrap_or_else(|| x.iter().sum::<f64>() / x.len() as f64);
    let mut out = Vec::new();
    for k in 1..x.len() {
        let (a, b) = (x[k - 1] - mean, x[k] - mean);
        if (a < 0.0 && b >= 0.0) || (a >= 0.0 && b < 0.0) {
            out.push(t[k - 1] + (t[k] - t[k - 1]) * a / (a - b));
        }
    }
    out
}

/// The frequency [Hz] from the crossings of `level` ([`crossings`]) in the window
/// (`None` with fewer than three crossings): `(crossings - 1) / (2 (last - first
/// crossing))`. The level is zero for a transverse displacement (it oscillates about P), the
/// window's mean for an axial one. This follows a frequency that drifts (a cable being paid
/// out) where a spectrum would smear.
pub(crate) fn crossing_frequency(
    t: &[f64],
    x: &[f64],
    t0: f64,
    t1: f64,
    level: Option<f64>,
) -> Option<f64> {
    let c = crossings(t, x, t0, t1, level);
    if c.len() < 3 {
        return None;
    }
    let span = c[c.len() - 1] - c[0];
    (span > 0.0).then(|| (c.len() - 1) as f64 / (2.0 * span))
}

/// The frequency [Hz] in `[f_lo, f_hi]` where the mean-removed window's DFT magnitude
/// peaks, scanned directly on a grid of `steps` frequencies (for a band that a stronger
/// tone elsewhere would hide from the dominant frequency of the whole window,
/// [`drumline::signal::dominant_frequency`]). Resolution: the grid step, and
/// the window's own `1 / (t1 - t0)` in separating tones.
pub(crate) fn band_peak(
    t: &[f64],
    x: &[f64],
    t0: f64,
    t1: f64,
    band: (f64, f64),
    steps: usize,
) -> Option<f64> {
    let r = window(t, t0, t1);
    let (t, x) = (&t[r.clone()], &x[r]);
    if x.len() < 4 || steps < 2 {
        return None;
    }
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let power = |f: f64| {
        let w = 2.0 * std::f64::consts::PI * f;
        let (mut c, mut s) = (0.0, 0.0);
        for (tk, xk) in t.iter().zip(x) {
            let (sn, cs) = (w * tk).sin_cos();
            c += (xk - mean) * cs;
            s += (xk - mean) * sn;
        }
        c * c + s * s
    };
    (0..steps)
        .map(|k| band.0 + (band.1 - band.0) * k as f64 / (steps - 1) as f64)
        .map(|f| (f, power(f)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .filter(|(_, p)| *p > 0.0)
        .map(|(f, _)| f)
}

/// Successive crossings of `level` (half periods) in the window, as `(start, end)`.
pub(crate) fn half_periods(
    t: &[f64],
    x: &[f64],
    t0: f64,
    t1: f64,
    level: Option<f64>,
) -> Vec<(f64, f64)> {
    let c = crossings(t, x, t0, t1, level);
    c.windows(2).map(|w| (w[0], w[1])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn a_sine_measures_its_frequency_and_amplitude() {
        let t: Vec<f64> = (0..=2000).map(|k| k as f64 * 1e-4).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|t| 0.3 + 2e-3 * (2.0 * PI * 37.0 * t).cos())
            .collect();
        // Interpolated crossings of a sampled sine: error O((f dt)^2) relative.
        let f = crossing_frequency(&t, &x, 0.0, 0.2, None).unwrap();
        assert!((f - 37.0).abs() < 37.0 * 1e-3, "{f}");
        assert!((half_range(&t, &x, 0.0, 0.2) - 2e-3).abs() < 1e-9);
        assert!((peak(&t, &x, 0.0, 0.2) - 0.302).abs() < 1e-9);
        assert_eq!(window(&t, 0.05, 0.1), 500..1001);
        // A tone ten times weaker at 150 Hz, found in its band to the grid step (the strong
        // tone's leakage there, ~ 1/(pi 63 Hz 0.2 s) = 2.5 % of its line, is below it).
        let y: Vec<f64> = t
            .iter()
            .zip(&x)
            .map(|(t, x)| x + 2e-4 * (2.0 * PI * 150.0 * t).sin())
            .collect();
        let b = band_peak(&t, &y, 0.0, 0.2, (100.0, 200.0), 201).unwrap();
        assert!((b - 150.0).abs() <= 0.5, "{b}");
    }
}
