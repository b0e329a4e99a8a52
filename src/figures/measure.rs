//! Measurements on sampled signals: amplitudes and frequencies in time windows.
//!
//! A window is `[t0, t1]` of the samples `t`. The local frequency is measured by
//! crossings of the window's mean (linear interpolation between samples): `(number of
//! crossings - 1) / (2 (last crossing - first crossing))`, which follows a frequency that
//! drifts (a cable being paid out) where a spectrum would smear. The dominant frequency of
//! a whole record is [`crate::compare::dominant_frequency`].

/// Indices of the samples with `t0 <= t <= t1`.
pub fn window(t: &[f64], t0: f64, t1: f64) -> std::ops::Range<usize> {
    let a = t.partition_point(|&x| x < t0);
    let b = t.partition_point(|&x| x <= t1);
    a..b.max(a)
}

/// Half the peak-to-peak excursion in the window (0 for fewer than two samples).
pub fn half_range(t: &[f64], x: &[f64], t0: f64, t1: f64) -> f64 {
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
pub fn peak(t: &[f64], x: &[f64], t0: f64, t1: f64) -> f64 {
    x[window(t, t0, t1)].iter().fold(0.0, |m: f64, v| m.max(v.abs()))
}

/// Times at which `x` crosses the window's mean (interpolated).
pub fn mean_crossings(t: &[f64], x: &[f64], t0: f64, t1: f64) -> Vec<f64> {
    let r = window(t, t0, t1);
    let (t, x) = (&t[r.clone()], &x[r]);
    if x.len() < 2 {
        return Vec::new();
    }
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let mut out = Vec::new();
    for k in 1..x.len() {
        let (a, b) = (x[k - 1] - mean, x[k] - mean);
        if (a < 0.0 && b >= 0.0) || (a >= 0.0 && b < 0.0) {
            out.push(t[k - 1] + (t[k] - t[k - 1]) * a / (a - b));
        }
    }
    out
}

/// The frequency [Hz] from the mean crossings in the window (`None` with fewer than
/// three crossings).
pub fn crossing_frequency(t: &[f64], x: &[f64], t0: f64, t1: f64) -> Option<f64> {
    let c = mean_crossings(t, x, t0, t1);
    if c.len() < 3 {
        return None;
    }
    let span = c[c.len() - 1] - c[0];
    (span > 0.0).then(|| (c.len() - 1) as f64 / (2.0 * span))
}

/// The dominant frequency [Hz] of the samples in the window (uniform sampling assumed).
pub fn spectral_frequency(t: &[f64], x: &[f64], t0: f64, t1: f64) -> Option<f64> {
    let r = window(t, t0, t1);
    if r.len() < 4 {
        return None;
    }
    let dt = t[r.start + 1] - t[r.start];
    crate::compare::dominant_frequency(&x[r], dt)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn a_sine_measures_its_frequency_and_amplitude() {
        let t: Vec<f64> = (0..=2000).map(|k| k as f64 * 1e-4).collect();
        let x: Vec<f64> = t.iter().map(|t| 0.3 + 2e-3 * (2.0 * PI * 37.0 * t).cos()).collect();
        // Interpolated crossings of a sampled sine: error O((f dt)^2) relative.
        let f = crossing_frequency(&t, &x, 0.0, 0.2).unwrap();
        assert!((f - 37.0).abs() < 37.0 * 1e-3, "{f}");
        // 0.2 s holds 7.4 periods: the spectral estimate is within half a bin, 2.5 Hz.
        let g = spectral_frequency(&t, &x, 0.0, 0.2).unwrap();
        assert!((g - 37.0).abs() < 2.5, "{g}");
        assert!((half_range(&t, &x, 0.0, 0.2) - 2e-3).abs() < 1e-9);
        assert!((peak(&t, &x, 0.0, 0.2) - 0.302).abs() < 1e-9);
        assert_eq!(window(&t, 0.05, 0.1), 500..1001);
    }
}
