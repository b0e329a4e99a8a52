//! Signal measures shared by `compare` and `converge`: the largest difference of two records,
//! an amplitude, the uniformly sampled part, whether a signal oscillates, its frequency.

/// `max_k |a_k - b_k|` over the common length; NaN if any difference is NaN.
pub(crate) fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m: f64, (x, y)| {
        let d = (x - y).abs();
        if d.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(d)
        }
    })
}

/// `max_k |a_k|`.
pub(crate) fn amplitude(a: &[f64]) -> f64 {
    a.iter().fold(0.0, |m: f64, x| m.max(x.abs()))
}

/// How many leading samples of `t` are uniformly spaced (the last sample of a run is
/// clipped to `t_end` and may be closer to its predecessor).
pub(crate) fn uniform_len(t: &[f64]) -> usize {
    if t.len() < 3 {
        return t.len();
    }
    let dt = t[1] - t[0];
    let mut n = 2;
    while n < t.len() && ((t[n] - t[n - 1]) - dt).abs() <= 1e-6 * dt {
        n += 1;
    }
    n
}

/// The dominant frequency [Hz] of `x` sampled every `dt` seconds: the peak of the
/// magnitude of the DFT of the mean-removed signal (zero-padded to a power of two, which
/// only samples the same spectrum more finely), refined by a parabola through the peak bin
/// and its neighbours. `None` for a constant or too short signal.
///
/// Accuracy: the peak bin alone is within half a padded bin `1/(2 M dt) <= 1/(2 N dt)` of
/// the spectral maximum; the parabola reduces that further for a clean tone.
pub(crate) fn dominant_frequency(x: &[f64], dt: f64) -> Option<f64> {
    let n = x.len();
    if n < 4 || dt.is_nan() || dt <= 0.0 {
        return None;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    if x.iter().all(|&v| v == x[0]) || !mean.is_finite() {
        return None;
    }
    let m = n.next_power_of_two();
    let mag = padded_spectrum_magnitude(x, mean, m);
    // Skip the mean bin (zero up to round-off after removing the mean).
    let (k, &peak) = mag
        .iter()
        .enumerate()
        .skip(1)
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    if peak.is_nan() || peak <= 0.0 {
        return None;
    }
    let delta = if k + 1 < mag.len() {
        let (a, b, c) = (mag[k - 1], peak, mag[k + 1]);
        let den = a - 2.0 * b + c;
        if den < 0.0 {
            (0.5 * (a - c) / den).clamp(-0.5, 0.5)
        } else {
            0.0
        }
    } else {
        0.0
    };
    Some((k as f64 + delta) / (m as f64 * dt))
}

/// `|X_k|`, `k = 0..=m/2`, of `x - mean` zero-padded to `m` (a power of two) samples,
/// `X_k = sum x_j e^{-2 pi i jk/m}` (the signal is real: the other half is the conjugate).
fn padded_spectrum_magnitude(x: &[f64], mean: f64, m: usize) -> Vec<f64> {
    use rustfft::{num_complex::Complex, Fft};
    let mut signal: Vec<Complex<f64>> = x.iter().map(|v| Complex::new(v - mean, 0.0)).collect();
    signal.resize(m, Complex::new(0.0, 0.0));
    rustfft::algorithm::Radix4::new(m, rustfft::FftDirection::Forward).process(&mut signal);
    signal[..=m / 2].iter().map(|c| c.re.hypot(c.im)).collect()
}

/// The dominant frequency [Hz] of each of `columns` over its first `uniform` samples
/// (spacing `dt`), `None` where the column does not [`oscillates`]: the frequency column
/// of `compare` and `converge`.
pub(crate) fn frequencies_hz(columns: &[&[f64]], uniform: usize, dt: f64) -> Vec<Option<f64>> {
    columns
        .iter()
        .map(|c| {
            let c = &c[..uniform];
            oscillates(c).then(|| dominant_frequency(c, dt)).flatten()
        })
        .collect()
}

/// Does `x` oscillate about its trend? The least-squares line through the samples is
/// removed and the residual must swing from above `+OSCILLATION_BAND` of its largest
/// magnitude to below its negative (or back) at least `MIN_SWINGS` times: two full cycles.
/// A ramp (a pay-out's growing offset: residual zero, or one bow for a curved ramp),
/// a constant and round-off noise on either are not oscillations, so they get no
/// frequency.
pub(crate) fn oscillates(x: &[f64]) -> bool {
    let n = x.len();
    if n < 4 {
        return false;
    }
    // Least squares on the sample index (the samples are uniform in time).
    let nf = n as f64;
    let mean_k = (nf - 1.0) / 2.0;
    let mean_x = x.iter().sum::<f64>() / nf;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (k, &v) in x.iter().enumerate() {
        let dk = k as f64 - mean_k;
        sxy += dk * (v - mean_x);
        sxx += dk * dk;
    }
    let slope = sxy / sxx;
    let residual = |k: usize| x[k] - mean_x - slope * (k as f64 - mean_k);
    let peak = (0..n).map(|k| residual(k).abs()).fold(0.0, f64::max);
    // Below this the residual is the round-off of the fit itself.
    let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !peak.is_finite() || peak <= 1e-9 * scale {
        return false;
    }
    let band = OSCILLATION_BAND * peak;
    let mut side = 0i8;
    let mut swings = 0;
    for k in 0..n {
        let r = residual(k);
        let now = if r > band {
            1
        } else if r < -band {
            -1
        } else {
            0
        };
        if now != 0 && now != side {
            if side != 0 {
                swings += 1;
            }
            side = now;
        }
    }
    swings >= MIN_SWINGS
}

/// The band around the trend a swing must cross, relative to the largest residual.
const OSCILLATION_BAND: f64 = 0.1;
/// Swings from one side of the trend to the other in two cycles.
const MIN_SWINGS: usize = 4;

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn dominant_frequency_of_a_sine_within_resolution() {
        // N = 1000 samples at dt = 1 ms: DFT resolution 1/(N dt) = 1 Hz. The estimate must
        // be within half a bin, 0.5 Hz, whatever the frequency's position between bins;
        // an offset and a phase must not matter.
        let (n, dt) = (1000, 1e-3);
        for f in [7.3, 10.0, 49.77, 123.5] {
            let x: Vec<f64> = (0..n)
                .map(|k| 3.0 + 0.2 * (2.0 * PI * f * k as f64 * dt + 0.7).sin())
                .collect();
            let est = dominant_frequency(&x, dt).unwrap();
            assert!((est - f).abs() <= 0.5 / (n as f64 * dt), "f = {f}: {est}");
        }
        // Exactly periodic in a power-of-two record: the tone is on a bin, no leakage,
        // the parabola stays on it.
        let x: Vec<f64> = (0..1024)
            .map(|k| (2.0 * PI * 16.0 * k as f64 / 1024.0).cos())
            .collect();
        let est = dominant_frequency(&x, 1.0 / 1024.0).unwrap();
        assert!((est - 16.0).abs() < 1e-9, "{est}");
    }

    #[test]
    fn the_stronger_of_two_tones_wins() {
        let dt = 1e-3;
        let x: Vec<f64> = (0..2000)
            .map(|k| {
                let t = k as f64 * dt;
                0.3 * (2.0 * PI * 5.0 * t).sin() + 1.0 * (2.0 * PI * 70.0 * t).sin()
            })
            .collect();
        let est = dominant_frequency(&x, dt).unwrap();
        assert!((est - 70.0).abs() <= 0.5 / (2000.0 * dt), "{est}");
    }

    #[test]
    fn constant_signals_have_no_frequency() {
        assert_eq!(dominant_frequency(&[2.0; 64], 0.1), None);
        assert_eq!(dominant_frequency(&[0.0, 1.0], 0.1), None);
    }

    #[test]
    fn spectrum_matches_a_direct_dft() {
        // 13 samples padded to 16: the zero padding is part of the transform.
        let x: Vec<f64> = (0..13).map(|k| ((k * k) % 7) as f64 - 2.5).collect();
        let mean = x.iter().sum::<f64>() / 13.0;
        let mag = padded_spectrum_magnitude(&x, mean, 16);
        assert_eq!(mag.len(), 9);
        for (k, got) in mag.iter().enumerate() {
            let (mut a, mut b) = (0.0, 0.0);
            for (j, v) in x.iter().enumerate() {
                let ang = -2.0 * PI * (j * k) as f64 / 16.0;
                a += (v - mean) * ang.cos();
                b += (v - mean) * ang.sin();
            }
            // 13 terms of size <= 4.5: round-off well below 1e-12.
            assert!((got - a.hypot(b)).abs() < 1e-12, "bin {k}");
        }
    }

    #[test]
    fn a_sampled_cosine_has_its_amplitude_on_its_bin() {
        // A cos(2 pi 5 j/64) over 64 samples: |X_5| = A m/2, every other bin ~ 0.
        let x: Vec<f64> = (0..64)
            .map(|j| 1.5 * (2.0 * PI * 5.0 * j as f64 / 64.0).cos())
            .collect();
        let mag = padded_spectrum_magnitude(&x, 0.0, 64);
        for (k, v) in mag.iter().enumerate() {
            let want = if k == 5 { 1.5 * 32.0 } else { 0.0 };
            assert!((v - want).abs() < 1e-12, "bin {k}: {v}");
        }
    }

    #[test]
    fn max_diff_and_amplitude() {
        assert_eq!(max_abs_diff(&[1.0, 2.0, 3.0], &[1.0, 2.5, 2.0, 9.0]), 1.0);
        assert!(max_abs_diff(&[1.0, f64::NAN], &[1.0, 1.0]).is_nan());
        assert_eq!(amplitude(&[0.5, -2.0, 1.0]), 2.0);
        assert_eq!(uniform_len(&[0.0, 0.1, 0.2, 0.3, 0.35]), 4);
    }

    #[test]
    fn ramps_do_not_oscillate_tones_on_ramps_do() {
        let ramp: Vec<f64> = (0..500).map(|k| 10.0 + 0.02 * k as f64).collect();
        assert!(!oscillates(&ramp));
        // A pay-out's offset growing like t^2: one bow about the line, no cycle.
        let bow: Vec<f64> = (0..500).map(|k| (k as f64 / 500.0).powi(2)).collect();
        assert!(!oscillates(&bow));
        assert!(!oscillates(&[3.0; 100]));
        // Two and a half cycles of a small tone on a large ramp.
        let tone: Vec<f64> = (0..500)
            .map(|k| {
                let t = k as f64 / 500.0;
                100.0 * t + 0.01 * (2.0 * PI * 2.5 * t).sin()
            })
            .collect();
        assert!(oscillates(&tone));
        // One cycle only: two swings, not enough for a frequency.
        let once: Vec<f64> = (0..500)
            .map(|k| (2.0 * PI * k as f64 / 500.0).sin())
            .collect();
        assert!(!oscillates(&once));
    }
}
