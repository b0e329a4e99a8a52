//! Statistics across runs for design: the most probable maximum (MPM) from several seeds'
//! maxima by a Gumbel fit, its interval, and peaks over threshold (docs/sweeps.md).

pub(crate) mod estimate;
pub mod gumbel_interval;
pub(crate) mod peaks;
pub(crate) mod quantiles;
pub(crate) mod rng;
pub(crate) mod weibull;

pub(crate) use estimate::Estimate;

/// Euler-Mascheroni constant: the mean of the standard Gumbel law.
pub(crate) const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// A fitted Gumbel (extreme value type I, maxima) distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gumbel {
    /// Location `mu`: the mode, i.e. the most probable maximum.
    pub location: f64,
    /// Scale `beta` (> 0, or 0 for maxima that are all equal).
    pub scale: f64,
}

/// Maxima from which no Gumbel law can be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StatsError {
    /// Fewer than two maxima: no spread to fit.
    #[error("a Gumbel fit needs at least 2 maxima, got {0}")]
    TooFew(usize),
    /// A maximum is NaN or infinite (a failed run's).
    #[error("maximum {index} is not a finite number ({value})")]
    NotFinite {
        /// Its position in the list.
        index: usize,
        /// The value.
        value: f64,
    },
}

impl Gumbel {
    /// Fit by the method of moments (Gumbel 1958, §6.2). The maximum of a response over a
    /// long run of a stationary process with light tails follows Gumbel's law (extreme
    /// value type I), `F(x) = exp(-exp(-(x - mu)/beta))`, of mean `mu + gamma beta` and
    /// variance `pi^2 beta^2 / 6`; so with the sample mean `m` and the sample standard
    /// deviation `s` (`n - 1` in the denominator) of the `n` maxima,
    /// `beta = s sqrt(6) / pi` and `mu = m - gamma beta` (`gamma` = `EULER_GAMMA`).
    ///
    /// It is the fit the offshore standards use for the MPM line tension from a few seeds
    /// (e.g. DNV-OS-E301, Position Mooring: a Gumbel fit to the maxima of several
    /// realisations of one sea state). With 5-10 seeds maximum likelihood is not more
    /// accurate and has no closed form; the method of moments is unbiased in the mean and
    /// needs no iteration. Reference: E. J. Gumbel, *Statistics of Extremes*, Columbia
    /// University Press, 1958.
    pub fn fit_moments(maxima: &[f64]) -> Result<Gumbel, StatsError> {
        let n = check_sample(maxima)?;
        let mean = maxima.iter().sum::<f64>() / n as f64;
        let var = maxima.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let scale = var.sqrt() * 6f64.sqrt() / std::f64::consts::PI;
        Ok(Gumbel {
            location: mean - EULER_GAMMA * scale,
            scale,
        })
    }

    /// The law of the largest of `ratio` independent maxima of this law (`ratio` need
    /// not be whole): the maximum over `ratio` times the duration, when the durations'
    /// maxima are independent (blocks longer than the response's correlation time).
    /// `F^n(x) = exp(-n exp(-(x - mu)/beta)) = exp(-exp(-(x - mu - beta ln n)/beta))`:
    /// a Gumbel law of location `mu + beta ln n` and the same scale.
    pub(crate) fn over(&self, ratio: f64) -> Gumbel {
        Gumbel {
            location: self.location + self.scale * ratio.ln(),
            scale: self.scale,
        }
    }

    /// The mode of the law: the most probable maximum.
    pub fn mode(&self) -> f64 {
        self.location
    }

    /// The mean of the law, `mu + gamma beta`.
    pub fn mean(&self) -> f64 {
        self.location + EULER_GAMMA * self.scale
    }

    /// `P(max <= x)`.
    pub fn cdf(&self, x: f64) -> f64 {
        if self.scale == 0.0 {
            return if x >= self.location { 1.0 } else { 0.0 };
        }
        (-(-(x - self.location) / self.scale).exp()).exp()
    }

    /// The maximum not exceeded with probability `p` (0 < p < 1).
    #[cfg(test)] // used only by the tests
    pub(crate) fn quantile(&self, p: f64) -> f64 {
        self.location - self.scale * (-p.ln()).ln()
    }
}

/// The length of a sample of at least two finite values, or why it is none.
pub(crate) fn check_sample(x: &[f64]) -> Result<usize, StatsError> {
    let n = x.len();
    if n < 2 {
        return Err(StatsError::TooFew(n));
    }
    if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(StatsError::NotFinite { index, value });
    }
    Ok(n)
}

/// The most probable maximum from the maxima of several realisations: the mode of the
/// Gumbel law fitted by the method of moments ([`Gumbel::fit_moments`]).
pub fn mpm(maxima: &[f64]) -> Result<f64, StatsError> {
    Gumbel::fit_moments(maxima).map(|g| g.mode())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Maxima of `n` independent Exp(1) samples, `m` times.
    fn exponential_maxima(n: usize, m: usize, seed: u64) -> Vec<f64> {
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        (0..m)
            .map(|_| {
                (0..n)
                    .map(|_| -(1.0 - rng.random::<f64>()).ln())
                    .fold(0.0, f64::max)
            })
            .collect()
    }

    #[test]
    fn the_mpm_of_exponential_maxima_is_the_mode_of_their_exact_law() {
        // The maximum of n Exp(1) samples has the exact law F(x) = (1 - e^-x)^n, whose
        // density n e^-x (1 - e^-x)^(n-1) peaks where n e^-x = 1: the exact most probable
        // maximum is ln n. Its exact mean and variance (Renyi's representation of
        // exponential order statistics) are H_n = sum 1/k and V_n = sum 1/k^2, so the
        // method of moments converges to mu* = H_n - gamma sqrt(6 V_n) / pi, which is
        // ln n + O(1/n) (here 7e-4 above it).
        let (n, m) = (1000, 4000);
        let h: f64 = (1..=n).map(|k| 1.0 / k as f64).sum();
        let v: f64 = (1..=n).map(|k| 1.0 / (k as f64).powi(2)).sum();
        let c = EULER_GAMMA * 6f64.sqrt() / std::f64::consts::PI;
        let limit = h - c * v.sqrt();
        let exact_mode = (n as f64).ln();
        assert!((limit - exact_mode).abs() < 1e-3, "{limit} vs {exact_mode}");
        let fit = Gumbel::fit_moments(&exponential_maxima(n, m, 7)).unwrap();
        // Standard error of m - c s for m Gumbel-like maxima: var(mean) = V/m,
        // var(s) ~ V (kurtosis - 1) / (4 m) with the Gumbel kurtosis 5.4, and
        // |cov(mean, s)| ~ skewness V / (2 m) with skewness 1.14; the bound adds the
        // three terms without the sign that reduces it: V/m (1 + 1.1 c^2 + 1.14 c).
        let se = (v / m as f64 * (1.0 + 1.1 * c * c + 1.14 * c)).sqrt();
        assert!(
            (fit.mode() - exact_mode).abs() < 5.0 * se + 1e-3,
            "MPM {} vs exact mode {exact_mode} (5 se = {})",
            fit.mode(),
            5.0 * se
        );
        // The scale of the exponential's extreme law is 1 (Gumbel's limit for Exp(1)),
        // its estimate sqrt(6) s / pi has standard error about sqrt(1.1 / m).
        assert!(
            (fit.scale - 1.0).abs() < 5.0 * (1.1 / m as f64).sqrt(),
            "{fit:?}"
        );
        assert_eq!(mpm(&exponential_maxima(n, m, 7)).unwrap(), fit.mode());
    }

    #[test]
    fn samples_of_a_gumbel_law_give_back_its_parameters() {
        // Inverse transform: x = mu - beta ln(-ln u) is Gumbel(mu, beta) for uniform u.
        let truth = Gumbel {
            location: 12.5e3,
            scale: 800.0,
        };
        let m = 20_000;
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let x: Vec<f64> = (0..m)
            .map(|_| truth.quantile(rng.random::<f64>().max(1e-300)))
            .collect();
        let fit = Gumbel::fit_moments(&x).unwrap();
        // Standard errors as in the exponential test, with V = pi^2 beta^2 / 6.
        let c = EULER_GAMMA * 6f64.sqrt() / std::f64::consts::PI;
        let sd = std::f64::consts::PI * truth.scale / 6f64.sqrt();
        let se = sd * ((1.0 + 1.1 * c * c + 1.14 * c) / m as f64).sqrt();
        assert!((fit.location - truth.location).abs() < 5.0 * se, "{fit:?}");
        assert!((fit.scale - truth.scale).abs() < 5.0 * truth.scale * (1.1 / m as f64).sqrt());
        assert!((fit.cdf(fit.quantile(0.9)) - 0.9).abs() < 1e-12);
        assert!((fit.mean() - x.iter().sum::<f64>() / m as f64).abs() < 1e-9 * truth.location);
    }

    #[test]
    fn the_fit_moves_and_scales_with_the_data() {
        let x = [3.0, 5.5, 4.2, 6.1, 4.9];
        let g = Gumbel::fit_moments(&x).unwrap();
        let y: Vec<f64> = x.iter().map(|v| 1000.0 * v + 250.0).collect();
        let h = Gumbel::fit_moments(&y).unwrap();
        assert!((h.location - (1000.0 * g.location + 250.0)).abs() < 1e-9 * h.location);
        assert!((h.scale - 1000.0 * g.scale).abs() < 1e-9 * h.scale);
        // Equal maxima: no spread, the MPM is that value.
        assert_eq!(mpm(&[7.0, 7.0, 7.0]).unwrap(), 7.0);
    }

    #[test]
    fn too_few_or_non_finite_maxima_are_refused() {
        assert_eq!(mpm(&[1.0]), Err(StatsError::TooFew(1)));
        let e = mpm(&[1.0, f64::NAN]).unwrap_err();
        assert!(e.to_string().contains("maximum 1"), "{e}");
    }
}
