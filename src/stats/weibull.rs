//! Peaks over threshold: a Weibull law fitted to the peaks of one seed's record above a
//! threshold, and the most probable maximum over a duration from it (docs/sweeps.md).

use super::estimate::{mean_interval, Estimate};
use super::peaks::cycle_maxima;
use super::StatsError;

/// The threshold: the record's mean plus this many of its standard deviations. For a
/// narrow-band Gaussian response the peaks above the mean are Rayleigh with the record's
/// standard deviation, so this keeps `exp(-1/2)`, 61 %, of them (about 140 in a 30-minute
/// record of 8-second cycles): enough for a two-parameter fit, high enough that the fit
/// follows the upper tail, not the bulk.
pub(crate) const THRESHOLD_STD: f64 = 1.0;
/// Fewer exceedances than this give no fit (two parameters need a handful of points).
pub(crate) const MIN_EXCEEDANCES: usize = 10;
/// The shapes the fit may take: beyond them the profile equation has no root in range
/// (a record of equal peaks, or one outlier), and the bound is taken.
const SHAPE_RANGE: (f64, f64) = (0.05, 200.0);

/// A Weibull law fitted to one record's peak excesses above a threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PeakFit {
    /// The threshold `u` as an excess over the record's mean (> 0).
    pub threshold: f64,
    /// The scale `sigma`.
    pub scale: f64,
    /// The shape `k`.
    pub shape: f64,
    /// Exceedances per unit time (of the record's duration).
    pub rate: f64,
}

impl PeakFit {
    /// Fit the excesses `y > u` of `excesses` (the peaks minus the mean; the others are
    /// left out) over a record of `duration`. `None` with fewer than
    /// [`MIN_EXCEEDANCES`] above `u`, or a threshold that is not positive.
    ///
    /// The law is a Weibull truncated at `u`, `P(Y > y | Y > u) = exp(-((y/sigma)^k -
    /// (u/sigma)^k))` (exact for the Rayleigh peaks of a Gaussian response, `k = 2`; the
    /// shape takes up the nonlinearity of drag and slack), fitted by maximum likelihood: for
    /// a given `k` the likelihood's maximum is at `sigma^k = sum(y^k - u^k) / N`, and `k`
    /// solves the profile equation `N/k - N sum(r^k ln r) / sum(r^k - 1) + sum(ln r) = 0`
    /// (`r = y/u`).
    pub(crate) fn fit(excesses: &[f64], threshold: f64, duration: f64) -> Option<PeakFit> {
        if threshold.is_nan() || threshold <= 0.0 || duration.is_nan() || duration <= 0.0 {
            return None;
        }
        let ln_r: Vec<f64> = excesses
            .iter()
            .filter(|&&y| y > threshold)
            .map(|y| (y / threshold).ln())
            .collect();
        let n = ln_r.len();
        if n < MIN_EXCEEDANCES {
            return None;
        }
        let nf = n as f64;
        let max = ln_r.iter().copied().fold(0.0, f64::max);
        let sum_ln: f64 = ln_r.iter().sum();
        // sum(r^k - 1) / r_max^k and sum(r^k ln r) / r_max^k, without overflow.
        let sums = |k: f64| {
            let floor = (-k * max).exp();
            ln_r.iter().fold((0.0, 0.0), |(b, a), &l| {
                let q = (k * (l - max)).exp();
                (b + q - floor, a + q * l)
            })
        };
        let slope = |k: f64| {
            let (b, a) = sums(k);
            nf / k - nf * a / b + sum_ln
        };
        let (mut lo, mut hi) = (SHAPE_RANGE.0.ln(), SHAPE_RANGE.1.ln());
        let shape = if slope(lo.exp()) <= 0.0 {
            lo.exp()
        } else if slope(hi.exp()) >= 0.0 {
            hi.exp()
        } else {
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if slope(mid.exp()) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            (0.5 * (lo + hi)).exp()
        };
        let (b, _) = sums(shape);
        // sigma^k = u^k sum(r^k - 1) / N.
        let scale = threshold * (max + (b / nf).ln() / shape).exp();
        Some(PeakFit {
            threshold,
            scale,
            shape,
            rate: nf / duration,
        })
    }

    /// The fit to the record `x` (equally spaced samples over `duration`): peaks of
    /// each cycle about the mean, the threshold by [`THRESHOLD_STD`]. Returns the mean
    /// (the excesses' origin) and the fit. `peaks` is scratch space, reused.
    pub(crate) fn of_record(
        x: &[f64],
        duration: f64,
        peaks: &mut Vec<f64>,
    ) -> Option<(f64, PeakFit)> {
        if x.len() < 2 {
            return None;
        }
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let std = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
        peaks.clear();
        cycle_maxima(x, mean, peaks);
        peaks.iter_mut().for_each(|p| *p -= mean);
        Some((mean, PeakFit::fit(peaks, THRESHOLD_STD * std, duration)?))
    }

    /// The most probable maximum excess over `duration`: at least the threshold. The
    /// exceedances arrive at the rate `lambda` as a Poisson process, so over `D`
    /// `P(max <= y) = exp(-lambda D P(Y > y | Y > u))`; its mode is where the density's
    /// logarithmic derivative vanishes, with `w = (y/sigma)^k`:
    /// `lambda D w exp(w_u - w) - w + (k - 1)/k = 0`, solved by bisection.
    pub(crate) fn mpm_excess(&self, duration: f64) -> f64 {
        let k = self.shape;
        let n = self.rate * duration;
        let w_u = (self.threshold / self.scale).powf(k);
        let g = |w: f64| n * w * (w_u - w).exp() - w + (k - 1.0) / k;
        if g(w_u) <= 0.0 {
            return self.threshold;
        }
        let (mut lo, mut hi) = (w_u, w_u + n.max(1.0).ln() + 1.0);
        while g(hi) > 0.0 {
            hi += hi - w_u;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        self.scale * (0.5 * (lo + hi)).powf(1.0 / k)
    }
}

/// The MPM over `duration` from the seeds' fits `(mean, fit)`: the mean of the seeds'
/// own MPMs with its Student-t `confidence` interval (the seeds are independent).
pub(crate) fn mpm(
    fits: &[(f64, PeakFit)],
    duration: f64,
    confidence: f64,
) -> Result<Estimate, StatsError> {
    let each: Vec<f64> = fits
        .iter()
        .map(|(mean, fit)| mean + fit.mpm_excess(duration))
        .collect();
    mean_interval(&each, confidence)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::rng::SplitMix64;

    /// The mode of the largest of `n` independent standard Rayleigh values, exactly:
    /// the density `n f F^(n-1)` peaks where `1/y - y + (n - 1) y e^(-q) / (1 - e^(-q))`
    /// vanishes (`q = y^2 / 2`), found by bisection.
    fn rayleigh_max_mode(n: f64) -> f64 {
        let d = |y: f64| {
            let e = (-0.5 * y * y).exp();
            1.0 / y - y + (n - 1.0) * y * e / (1.0 - e)
        };
        let (mut lo, mut hi) = (1.0, 20.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if d(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// `n` standard Rayleigh values (the peaks of a narrow-band Gaussian record of
    /// unit standard deviation).
    fn rayleigh(rng: &mut SplitMix64, n: usize) -> Vec<f64> {
        (0..n).map(|_| (-2.0 * rng.uniform().ln()).sqrt()).collect()
    }

    #[test]
    fn rayleigh_peaks_give_back_their_weibull_law() {
        // The excesses of Rayleigh values over u are truncated Weibull with k = 2,
        // sigma = sqrt(2), exactly. With ~30,000 exceedances the maximum-likelihood
        // estimates' standard errors are about k sqrt(0.6 / N) ~ 0.009 for the shape:
        // 5 of them is 0.045.
        let mut rng = SplitMix64::new(5);
        let y = rayleigh(&mut rng, 50_000);
        let fit = PeakFit::fit(&y, 1.0, 1.0).unwrap();
        assert!((fit.shape - 2.0).abs() < 0.045, "{fit:?}");
        assert!((fit.scale / 2f64.sqrt() - 1.0).abs() < 0.02, "{fit:?}");
        let kept = (-0.5f64).exp() * 50_000.0;
        assert!((fit.rate - kept).abs() < 5.0 * kept.sqrt(), "{fit:?}");
        // The MPM over the record of a known law is the exact mode of the largest of
        // its N values (the Poisson count's mode differs by O(1/N)).
        let exact = PeakFit {
            threshold: 1.0,
            scale: 2f64.sqrt(),
            shape: 2.0,
            rate: 1000.0 * (-0.5f64).exp(),
        };
        let m = exact.mpm_excess(1.0);
        assert!((m - rayleigh_max_mode(1000.0)).abs() < 1e-3, "{m}");
        assert!(PeakFit::fit(&y[..5], 1.0, 1.0).is_none());
    }

    /// 400 sets of 10 seeds, each of 250 Rayleigh peaks (a 30-minute record of 7.2 s
    /// cycles): the stated 90 % interval of the MPM over six records (3 h, 1500 peaks)
    /// holds the exact mode in 90 % of the sets, within 3 binomial standard deviations,
    /// `3 sqrt(0.9 0.1 / 400) = 0.045`.
    #[test]
    fn the_pot_interval_covers_the_exact_mpm_as_often_as_it_says() {
        let (peaks, k, sets) = (250, 10, 400);
        let exact = rayleigh_max_mode(6.0 * peaks as f64);
        let mut rng = SplitMix64::new(23);
        let mut inside = 0;
        for _ in 0..sets {
            let fits: Vec<(f64, PeakFit)> = (0..k)
                .map(|_| {
                    (
                        0.0,
                        PeakFit::fit(&rayleigh(&mut rng, peaks), 1.0, 1800.0).unwrap(),
                    )
                })
                .collect();
            let e = mpm(&fits, 6.0 * 1800.0, 0.9).unwrap();
            inside += usize::from(e.contains(exact));
        }
        let coverage = inside as f64 / sets as f64;
        assert!((coverage - 0.9).abs() < 0.045, "coverage {coverage}");
    }
}
