//! Wave spectra (Pierson-Moskowitz, JONSWAP) and their discretisation into the components of a
//! random sea (docs/model.md section 5.5).

use super::splitmix::SplitMix64;
use std::f64::consts::TAU;

/// The JONSWAP widths below and above the peak.
const SIGMA_BELOW: f64 = 0.07;
const SIGMA_ABOVE: f64 = 0.09;

/// The shape of a sea's spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Spectrum {
    /// Pierson-Moskowitz: a fully developed sea.
    PiersonMoskowitz,
    /// JONSWAP with the peak enhancement `gamma` (1: Pierson-Moskowitz).
    Jonswap {
        /// Peak enhancement factor.
        gamma: f64,
    },
}

/// A spectrum with its sea state: `S(w)` in m^2 s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SeaSpectrum {
    shape: Spectrum,
    hs: f64,
    wp: f64,
    /// The factor that makes `m0 = (Hs / 4)^2`.
    norm: f64,
}

/// One wave component: `eta = amplitude cos(omega t + phase)` at the vessel's reference
/// point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WaveComponent {
    /// Amplitude [m] (half the crest-to-trough height).
    pub amplitude: f64,
    /// Angular frequency [rad/s].
    pub omega: f64,
    /// Phase [rad].
    pub phase: f64,
}

/// The unnormalised shape at `x = w / wp` for `Hs = 1`: `5/16 x^-5 exp(-5/4 x^-4) gamma^r`
/// (in units of `wp^-1`).
fn shape(spectrum: Spectrum, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let x4 = x * x * x * x;
    let pm = 5.0 / 16.0 / (x4 * x) * (-1.25 / x4).exp();
    match spectrum {
        Spectrum::PiersonMoskowitz => pm,
        Spectrum::Jonswap { gamma } => {
            let sigma = if x <= 1.0 { SIGMA_BELOW } else { SIGMA_ABOVE };
            let r = (-(x - 1.0) * (x - 1.0) / (2.0 * sigma * sigma)).exp();
            pm * gamma.powf(r)
        }
    }
}

/// `Int_0^inf shape(x) dx`: Simpson's rule on `[0.2, 20]` (below, `exp(-5/4 x^-4)` is
/// below 1e-300; above, the peak factor is 1 to 1e-16 and the Pierson-Moskowitz tail
/// `Int_X^inf = (1 - exp(-5/4 X^-4)) / 16` is added exactly). 40,000 intervals of 5e-4
/// resolve the JONSWAP peak (width 0.07) to Simpson's `h^4` error, below 1e-12.
fn shape_integral(spectrum: Spectrum) -> f64 {
    let (a, b, n) = (0.2, 20.0, 40_000);
    let h = (b - a) / n as f64;
    let mut sum = shape(spectrum, a) + shape(spectrum, b);
    for k in 1..n {
        let w = if k % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * shape(spectrum, a + k as f64 * h);
    }
    sum * h / 3.0 + (1.0 - (-1.25 / b.powi(4)).exp()) / 16.0
}

impl SeaSpectrum {
    /// The spectrum of `shape` with significant height `hs` [m] and peak period `tp` [s].
    pub(crate) fn new(shape: Spectrum, hs: f64, tp: f64) -> Self {
        // shape() integrates to 1/16 for Pierson-Moskowitz (m0 = Hs^2 / 16).
        let norm = 1.0 / (16.0 * shape_integral(shape));
        Self {
            shape,
            hs,
            wp: TAU / tp,
            norm,
        }
    }

    /// The peak frequency `wp` [rad/s].
    #[cfg(test)] // used only by the in-crate tests (src/tests)
    pub(crate) fn peak(&self) -> f64 {
        self.wp
    }

    /// `S(w)` [m^2 s].
    pub(crate) fn density(&self, omega: f64) -> f64 {
        self.norm * self.hs * self.hs / self.wp * shape(self.shape, omega / self.wp)
    }

    /// The fraction of `m0` between `lo` and `hi` [rad/s] (Simpson, 4000 intervals: for
    /// `drumline check` and the test's truncation error).
    pub(crate) fn fraction(&self, lo: f64, hi: f64) -> f64 {
        let n = 4000;
        let h = (hi - lo) / n as f64;
        let mut sum = self.density(lo) + self.density(hi);
        for k in 1..n {
            let w = if k % 2 == 1 { 4.0 } else { 2.0 };
            sum += w * self.density(lo + k as f64 * h);
        }
        sum * h / 3.0 / (self.hs * self.hs / 16.0)
    }

    /// The `n` components over `[lo, hi]` [rad/s] of the sea of `seed` (see the module
    /// head: equal bins, a frequency drawn in each, then its phase).
    pub(crate) fn components(&self, lo: f64, hi: f64, n: usize, seed: u64) -> Vec<WaveComponent> {
        let mut random = SplitMix64::new(seed);
        let dw = (hi - lo) / n as f64;
        (0..n)
            .map(|k| {
                let omega = lo + (k as f64 + random.next_f64()) * dw;
                let phase = TAU * random.next_f64();
                WaveComponent {
                    amplitude: (2.0 * self.density(omega) * dw).sqrt(),
                    omega,
                    phase,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pierson-Moskowitz integrates to `Hs^2 / 16` in closed form (the substitution
    /// `u = 5/4 x^-4`): the normalisation is 1 to the quadrature's error.
    #[test]
    fn normalisation_and_peak() {
        let pm = SeaSpectrum::new(Spectrum::PiersonMoskowitz, 2.0, 9.0);
        assert!((pm.norm - 1.0).abs() < 1e-10, "{}", pm.norm);
        // The exact band fraction of PM: exp(-5/4 (wp/hi)^4) - exp(-5/4 (wp/lo)^4).
        let wp = pm.peak();
        let exact = (-1.25f64 / 4f64.powi(4)).exp() - (-1.25f64 * 4f64.powi(4)).exp();
        let got = pm.fraction(0.25 * wp, 4.0 * wp);
        assert!((got - exact).abs() < 1e-9, "{got} {exact}");
        // Both peak at wp: S' changes sign there.
        for s in [
            pm,
            SeaSpectrum::new(Spectrum::Jonswap { gamma: 3.3 }, 2.0, 9.0),
        ] {
            assert!(s.density(wp) > s.density(0.99 * wp) && s.density(wp) > s.density(1.01 * wp));
        }
        // JONSWAP's normalisation is near DNV's approximation 1 - 0.287 ln gamma.
        let j = SeaSpectrum::new(Spectrum::Jonswap { gamma: 3.3 }, 2.0, 9.0);
        assert!(
            (j.norm - (1.0 - 0.287 * 3.3f64.ln())).abs() < 0.01,
            "{}",
            j.norm
        );
    }
}
