//! A sum of many sinusoids sampled onto a uniform grid and interpolated by quintic Hermite
//! polynomials: the random sea's sheave motion (docs/model.md section 5.5, "Sampling").

use crate::config::Sinusoid;
use std::f64::consts::TAU;

/// Knots per shortest period.
pub(crate) const KNOTS_PER_PERIOD: f64 = 32.0;
/// The most knots sampled (9 floats each: 72 MB); a longer run evaluates the exact sum
/// beyond them.
const MAX_KNOTS: usize = 1_000_000;
/// Knots between exact restarts of the phasor recurrence.
const RESTART: usize = 256;

/// The sampled sum of one run's wave sinusoids on all three axes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SampledSinusoids {
    h: f64,
    /// `[D, D', D'']` per axis at every knot.
    knots: Vec<[[f64; 3]; 3]>,
}

impl SampledSinusoids {
    /// The components `axes` sampled over `[0, horizon]`.
    pub(crate) fn new(axes: &[Vec<Sinusoid>; 3], horizon: f64) -> Self {
        let t_min = axes
            .iter()
            .flatten()
            .map(|s| s.period)
            .fold(f64::INFINITY, f64::min);
        Self::with_step(axes, horizon, t_min / KNOTS_PER_PERIOD)
    }

    /// The components sampled every `h` over `[0, horizon]`.
    fn with_step(axes: &[Vec<Sinusoid>; 3], horizon: f64, h: f64) -> Self {
        let n = ((horizon / h).ceil() as usize + 2).min(MAX_KNOTS);
        let mut knots = vec![[[0.0; 3]; 3]; n];
        for (c, terms) in axes.iter().enumerate() {
            for s in terms {
                let w = TAU / s.period;
                let (ds, dc) = (w * h).sin_cos();
                let (mut im, mut re) = (0.0, 0.0);
                for (k, knot) in knots.iter_mut().enumerate() {
                    if k % RESTART == 0 {
                        (im, re) = (w * k as f64 * h + s.phase).sin_cos();
                    } else {
                        (re, im) = (re * dc - im * ds, re * ds + im * dc);
                    }
                    let a = s.amplitude;
                    knot[c][0] += a * im;
                    knot[c][1] += a * w * re;
                    knot[c][2] -= a * w * w * im;
                }
            }
        }
        Self { h, knots }
    }

    /// The end of the sampled span [s].
    pub(crate) fn end(&self) -> f64 {
        (self.knots.len() - 1) as f64 * self.h
    }

    /// `[D, D', D'']` per axis at `t` in `[0, end]` (`None` outside).
    #[inline]
    pub(crate) fn at(&self, t: f64) -> Option<[[f64; 3]; 3]> {
        if !(t >= 0.0 && t <= self.end()) {
            return None;
        }
        let x = t / self.h;
        let k = (x.floor() as usize).min(self.knots.len() - 2);
        let s = x - k as f64;
        let (a, b) = (&self.knots[k], &self.knots[k + 1]);
        let h = self.h;
        Some(std::array::from_fn(|c| {
            let (p0, v0, a0) = (a[c][0], a[c][1] * h, a[c][2] * h * h);
            let (p1, v1, a1) = (b[c][0], b[c][1] * h, b[c][2] * h * h);
            let dp = p1 - p0;
            let c2 = 0.5 * a0;
            let c3 = 10.0 * dp - 6.0 * v0 - 4.0 * v1 - 0.5 * (3.0 * a0 - a1);
            let c4 = -15.0 * dp + 8.0 * v0 + 7.0 * v1 + 0.5 * (3.0 * a0 - 2.0 * a1);
            let c5 = 6.0 * dp - 3.0 * v0 - 3.0 * v1 - 0.5 * (a0 - a1);
            let d = p0 + s * (v0 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
            let dd = v0 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)));
            let ddd = 2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5));
            [d, dd / h, ddd / (h * h)]
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact at the knots, and between them within the Hermite bound: the error in `D''`
    /// relative to `sum A w^2` falls as `h^4` (halving `h`: a factor 16).
    #[test]
    fn matches_the_exact_sum() {
        let terms = vec![
            Sinusoid {
                amplitude: 1.0,
                period: 7.0,
                phase: 0.3,
            },
            Sinusoid {
                amplitude: 0.4,
                period: 3.1,
                phase: 2.0,
            },
        ];
        let exact = |t: f64| {
            let mut e = [0.0; 3];
            for s in &terms {
                let w = TAU / s.period;
                let (sn, cs) = (w * t + s.phase).sin_cos();
                e[0] += s.amplitude * sn;
                e[1] += s.amplitude * w * cs;
                e[2] -= s.amplitude * w * w * sn;
            }
            e
        };
        let scale: f64 = terms
            .iter()
            .map(|s| s.amplitude * (TAU / s.period).powi(2))
            .sum();
        let error = |table: &SampledSinusoids| {
            (0..5000)
                .map(|j| {
                    let t = 600.0 * j as f64 / 5000.0 + 0.0123;
                    (table.at(t).unwrap()[1][2] - exact(t)[2]).abs() / scale
                })
                .fold(0.0, f64::max)
        };
        let axes = [vec![], terms.clone(), vec![]];
        let table = SampledSinusoids::new(&axes, 600.0);
        let e = error(&table);
        assert!(e < 1e-5, "{e}");
        let knot = table.at(table.h * 300.0).unwrap()[1];
        let want = exact(table.h * 300.0);
        for i in 0..3 {
            assert!(
                (knot[i] - want[i]).abs() < 1e-12,
                "{i}: {} {}",
                knot[i],
                want[i]
            );
        }
        assert!(table.at(table.end() + 1.0).is_none());
        let coarse = SampledSinusoids::with_step(&axes, 600.0, 2.0 * table.h);
        let order = (error(&coarse) / e).log2();
        assert!((order - 4.0).abs() < 0.5, "order {order}");
    }
}
