//! The static tension `H(xi, l)` and the axial modulus `k = EA (1 + H/EA)^3`, and their element
//! means, cached where they do not change (docs/model.md sections 3.1-3.2 and 9.9).

use super::element::{ElementConstants, GAUSS2};
use crate::config::{Motion, Tension};

/// The static tension `H` and the axial modulus `k` of a case, per element (docs/model.md
/// sections 3.1-3.2).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Prestress {
    tension: Tension,
    gravity: f64,
    /// The end's weight over `g` (`m`, or `m - rho_f V` in water with buoyancy).
    end_mass: f64,
    /// The cable's weight per length over `g` (`rho`, or `rho - rho_f pi d^2/4`).
    rho: f64,
    ea: f64,
    /// `1 - xi` at the two Gauss points of each element (2-point Gauss: the means are exact,
    /// `k` is cubic in `xi`), kept for the means evaluated per call when `l` changes.
    one_minus_xi: Vec<[f64; 2]>,
    /// `(mean H, mean k)` of each element when they do not depend on `l` (a constant
    /// tension or a fixed length), computed once by the same arithmetic as the per-call
    /// means, so cached and uncached means agree bit for bit.
    fixed: Option<Vec<(f64, f64)>>,
}

impl Prestress {
    /// The prestress of `case` on the mesh `elements`.
    pub(crate) fn new(case: &crate::config::Case, elements: &[ElementConstants]) -> Self {
        let (end_mass, rho) = submerged_masses(case);
        let mut p = Self {
            tension: case.tension,
            gravity: case.gravity,
            end_mass,
            rho,
            ea: case.cable.axial_stiffness,
            one_minus_xi: elements
                .iter()
                .map(|e| GAUSS2.map(|(tau, _)| 1.0 - (e.xi_a + tau * e.width())))
                .collect(),
            fixed: None,
        };
        let constant = matches!(case.motion, Motion::Fixed)
            || matches!(case.tension, Tension::Constant { .. });
        if constant {
            let l0 = case.cable.length;
            p.fixed = Some((0..elements.len()).map(|e| p.compute(e, l0)).collect());
        }
        p
    }

    /// Static tension `H` at `xi` when the length is `l`.
    #[inline]
    pub(crate) fn at(&self, xi: f64, l: f64) -> f64 {
        self.at_complement(1.0 - xi, l)
    }

    /// `H` from `1 - xi`.
    #[inline]
    fn at_complement(&self, one_minus_xi: f64, l: f64) -> f64 {
        match self.tension {
            Tension::Gravity => self.gravity * (self.end_mass + self.rho * l * one_minus_xi),
            Tension::Constant { value } => value,
        }
    }

    /// `k = EA (1 + H/EA)^3`.
    #[inline]
    pub(crate) fn modulus(&self, h: f64) -> f64 {
        self.ea * (1.0 + h / self.ea).powi(3)
    }

    /// The fall of `H` along an element of width `width` (in `xi`) at length `l`, from its
    /// upper end to its lower end [N]: `g rho_sub l width` (gravity tension; negative for a
    /// cable lighter than the water), 0 with a constant tension. `H` is linear in `xi`, so
    /// this and the mean give `H` along the element (the tension-only law's profile).
    #[inline]
    pub(crate) fn element_spread(&self, width: f64, l: f64) -> f64 {
        match self.tension {
            Tension::Gravity => self.gravity * self.rho * l * width,
            Tension::Constant { .. } => 0.0,
        }
    }

    /// Does `H` fall along every element (the gravity tension), so that the tension-only
    /// law's element mean is `C^1` ([`super::slack::positive_mean`])?
    pub(crate) fn spread_along_elements(&self) -> bool {
        matches!(self.tension, Tension::Gravity) && self.gravity * self.rho > 0.0
    }

    /// Element means of `H` and `k` of element `e` at length `l`.
    #[inline]
    pub(crate) fn element_means(&self, e: usize, l: f64) -> (f64, f64) {
        match &self.fixed {
            Some(means) => means[e],
            None => self.compute(e, l),
        }
    }

    /// `d/dl` of [`Self::element_means`]: the gravity tension's `H = g (m + rho l (1 - xi))`
    /// grows by `g rho (1 - xi)` per metre, `k = EA (1 + H/EA)^3` by `3 (1 + H/EA)^2` times
    /// that; a constant tension does not change (the winch's border, docs/model.md 19.1).
    #[inline]
    pub(crate) fn element_mean_rates(&self, e: usize, l: f64) -> (f64, f64) {
        let Tension::Gravity = self.tension else {
            return (0.0, 0.0);
        };
        let mut dh = 0.0;
        let mut dk = 0.0;
        for (omx, (_, w)) in self.one_minus_xi[e].iter().zip(GAUSS2) {
            let h = self.at_complement(*omx, l);
            let rate = self.gravity * self.rho * omx;
            dh += w * rate;
            dk += w * 3.0 * (1.0 + h / self.ea).powi(2) * rate;
        }
        (dh, dk)
    }

    #[inline]
    fn compute(&self, e: usize, l: f64) -> (f64, f64) {
        let mut hbar = 0.0;
        let mut kbar = 0.0;
        for (omx, (_, w)) in self.one_minus_xi[e].iter().zip(GAUSS2) {
            let h = self.at_complement(*omx, l);
            hbar += w * h;
            kbar += w * self.modulus(h);
        }
        (hbar, kbar)
    }
}

/// `(m - rho_f V, rho - rho_f pi d^2/4)` in water with buoyancy, `(m, rho)` otherwise.
pub(crate) fn submerged_masses(case: &crate::config::Case) -> (f64, f64) {
    submerged_masses_of(&case.cable, &case.end, case.fluid.as_ref())
}

/// [`submerged_masses`] from the parts of a case (while it is being built).
pub(crate) fn submerged_masses_of(
    cable: &crate::config::Cable,
    end: &crate::config::End,
    fluid: Option<&crate::config::Fluid>,
) -> (f64, f64) {
    let (m, rho) = (end.mass, cable.mass_per_length);
    match fluid {
        Some(f) if f.buoyancy => {
            let d = cable.diameter.unwrap_or(0.0);
            (
                m - f.density * end.body.volume,
                rho - f.density * std::f64::consts::PI * d * d / 4.0,
            )
        }
        _ => (m, rho),
    }
}
