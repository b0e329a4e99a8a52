//! The confidence interval of a Gumbel MPM fitted to `K` seeds' maxima, carried to another
//! duration, by a parametric bootstrap of a pivot (`Pivot::new`; docs/sweeps.md).

use super::rng::SplitMix64;
use super::{Estimate, Gumbel, StatsError};

/// Bootstrap replicates of the pivot.
pub(crate) const REPLICATES: usize = 5000;
/// The bootstrap's fixed seed.
const SEED: u64 = 0x6775_6d62_656c;

/// The pivot's quantiles for `samples` maxima, the duration ratio `ratio` and a
/// two-sided `confidence`: computed once, applied to every channel of a grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pivot {
    samples: usize,
    ratio: f64,
    confidence: f64,
    q_lo: f64,
    q_hi: f64,
}

impl Pivot {
    /// Bootstrap the pivot. The moment fit is location-scale equivariant: maxima
    /// `x = mu + beta g` (`g` standard Gumbel) give `mu^ = mu + beta mu^_g`,
    /// `beta^ = beta beta^_g`. So the error of the MPM over `n` times the duration,
    /// `x^_n = mu^ + beta^ ln n` against the true `x_n = mu + beta ln n`, in units of the
    /// fitted scale, `Q = (x^_n - x_n) / beta^ = (mu^_g + (beta^_g - 1) ln n) / beta^_g`,
    /// has a law that depends on `K` and `n` only: a pivot. Its quantiles `q_lo`, `q_hi`
    /// come from [`REPLICATES`] samples of `K` standard Gumbel variates (fixed seed), and
    /// `x_n` lies in `[x^_n - q_hi beta^, x^_n - q_lo beta^]` with the stated probability,
    /// exactly for Gumbel maxima and any `K >= 2` (up to the bootstrap's own sampling
    /// error, about 0.3 % in the coverage). The asymptotic standard error of the moment
    /// quantile, `beta sqrt(1.1 c^2 + 1.14 c + 1) pi / sqrt(6 K)` (Gumbel's
    /// frequency-factor variance), is this interval's large-`K` limit, too narrow for the
    /// 5-20 seeds of practice (its normal approximation ignores the skew of `beta^`).
    pub(crate) fn new(samples: usize, ratio: f64, confidence: f64) -> Result<Pivot, StatsError> {
        if samples < 2 {
            return Err(StatsError::TooFew(samples));
        }
        let ln_n = ratio.ln();
        let mut rng = SplitMix64::new(SEED);
        let mut g = vec![0.0; samples];
        let mut q: Vec<f64> = (0..REPLICATES)
            .map(|_| {
                g.iter_mut().for_each(|x| *x = rng.gumbel());
                let fit = Gumbel::fit_moments(&g).expect("finite standard Gumbel samples");
                (fit.location + (fit.scale - 1.0) * ln_n) / fit.scale
            })
            .collect();
        q.sort_by(f64::total_cmp);
        let tail = 0.5 * (1.0 - confidence);
        Ok(Pivot {
            samples,
            ratio,
            confidence,
            q_lo: sorted_quantile(&q, tail),
            q_hi: sorted_quantile(&q, 1.0 - tail),
        })
    }

    /// Whether this is the pivot of `samples`, `ratio` and `confidence`.
    pub(crate) fn is_for(&self, samples: usize, ratio: f64, confidence: f64) -> bool {
        (self.samples, self.ratio, self.confidence) == (samples, ratio, confidence)
    }

    /// The MPM over `ratio` times the maxima's duration with its interval.
    pub(crate) fn mpm(&self, fit: &Gumbel) -> Estimate {
        let value = fit.over(self.ratio).mode();
        Estimate {
            value,
            lo: value - self.q_hi * fit.scale,
            hi: value - self.q_lo * fit.scale,
            confidence: self.confidence,
            samples: self.samples,
        }
    }
}

/// The `p`-quantile of sorted values, interpolated linearly between order statistics.
pub fn sorted_quantile(sorted: &[f64], p: f64) -> f64 {
    let h = p * (sorted.len() - 1) as f64;
    let (i, f) = (h.floor() as usize, h.fract());
    let j = (i + 1).min(sorted.len() - 1);
    sorted[i] + f * (sorted[j] - sorted[i])
}

/// The MPM over `ratio` times the duration of `maxima` (one per seed), by the
/// method-of-moments Gumbel fit, with its `confidence` interval.
pub fn mpm(maxima: &[f64], ratio: f64, confidence: f64) -> Result<Estimate, StatsError> {
    let fit = Gumbel::fit_moments(maxima)?;
    Ok(Pivot::new(maxima.len(), ratio, confidence)?.mpm(&fit))
}

/// The MPM of the minimum (the most probable smallest value) over `ratio` times the
/// duration of `minima`: the Gumbel law for minima is that of the negated values'
/// maxima, so the fit and the interval are those of `-minima`, negated back.
pub fn mpm_of_minimum(minima: &[f64], ratio: f64, confidence: f64) -> Result<Estimate, StatsError> {
    let negated: Vec<f64> = minima.iter().map(|x| -x).collect();
    Ok(mpm(&negated, ratio, confidence)?.negated())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Draws of a known Gumbel law: the stated 90 % interval of the MPM over six times
    /// the duration (3 h from 30-minute seeds), from 10 seeds, must hold the exact mode
    /// `mu + beta ln 6` in 90 % of 2000 independent sets of seeds: within 3 binomial
    /// standard deviations, `3 sqrt(0.9 0.1 / 2000) = 0.020`.
    #[test]
    fn the_interval_covers_the_exact_mpm_as_often_as_it_says() {
        let truth = Gumbel {
            location: 8000.0,
            scale: 150.0,
        };
        let (k, ratio, sets) = (10, 6.0, 2000);
        let exact = truth.over(ratio).mode();
        assert!((exact - (8000.0 + 150.0 * 6f64.ln())).abs() < 1e-9);
        let pivot = Pivot::new(k, ratio, 0.9).unwrap();
        let mut rng = SplitMix64::new(11);
        let mut inside = 0;
        for _ in 0..sets {
            let x: Vec<f64> = (0..k)
                .map(|_| truth.location + truth.scale * rng.gumbel())
                .collect();
            let e = pivot.mpm(&Gumbel::fit_moments(&x).unwrap());
            inside += usize::from(e.contains(exact));
        }
        // Too wide an interval fails as surely as too narrow a one.
        let coverage = inside as f64 / sets as f64;
        assert!((coverage - 0.9).abs() < 0.020, "coverage {coverage}");
        // The same through the one-call function, and for minima by symmetry.
        let x = [7900.0, 8100.0, 8050.0, 8300.0, 7950.0];
        let a = mpm(&x, ratio, 0.9).unwrap();
        let neg: Vec<f64> = x.iter().map(|v| -v).collect();
        let b = mpm_of_minimum(&neg, ratio, 0.9).unwrap();
        assert_eq!((a.value, a.lo, a.hi), (-b.value, -b.hi, -b.lo));
        assert!(a.lo < a.value && a.value < a.hi);
        // Over the maxima's own duration the MPM is the plain fit's mode.
        assert_eq!(
            mpm(&x, 1.0, 0.9).unwrap().value,
            super::super::mpm(&x).unwrap()
        );
    }
}
