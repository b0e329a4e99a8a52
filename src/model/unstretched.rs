//! The unstretched length `L0(l)` of the cable in P and its inverse, the convention of other cable
//! codes and of a winch's pay-out counter (docs/model.md section 17).

use crate::config::Tension;

/// The static tension of a case as `H = H_end + w (l - x)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StaticTension {
    /// The tension at the body [N].
    pub h_end: f64,
    /// Its growth per metre towards the drum [N/m].
    pub w: f64,
    /// The axial stiffness `EA` [N].
    pub ea: f64,
}

impl StaticTension {
    /// The static tension of `tension` under `gravity` with the end's and the cable's
    /// weights over `g`, `end_mass` [kg] and `rho` [kg/m] (the submerged ones in water with
    /// buoyancy), for a cable of axial stiffness `ea`.
    pub(crate) fn new(tension: Tension, gravity: f64, end_mass: f64, rho: f64, ea: f64) -> Self {
        let (h_end, w) = match tension {
            Tension::Gravity => (gravity * end_mass, gravity * rho),
            Tension::Constant { value } => (value, 0.0),
        };
        Self { h_end, w, ea }
    }

    /// `L0(l)`: the unstretched length of `l` metres of cable in P.
    pub(crate) fn unstretched(&self, l: f64) -> f64 {
        let s = self.ea + self.h_end;
        if self.w == 0.0 {
            return l * self.ea / s;
        }
        // ln_1p keeps every digit when w l is small against EA + H_end.
        self.ea / self.w * (self.w * l / s).ln_1p()
    }

    /// `l(L0)`: the length in P of `unstretched` metres of rope, `L0(l) = unstretched`.
    pub(crate) fn prestressed(&self, unstretched: f64) -> f64 {
        let mut l = unstretched;
        // Newton on L0(l) - unstretched with dL0/dl = EA / (EA + H(0)); the function is
        // concave (dL0/dl falls as l grows), so from l = L0 <= l* the iterates rise
        // monotonically to the root. The strain is below 1 (EA > H is checked), a few
        // iterations give every digit.
        for _ in 0..50 {
            let slope = self.ea / (self.ea + self.h_end + self.w * l);
            let step = (self.unstretched(l) - unstretched) / slope;
            l -= step;
            if step.abs() <= 4.0 * f64::EPSILON * l {
                break;
            }
        }
        l
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `L0` by the midpoint rule on 20,000 intervals of `H(x)` itself (an independent
    /// evaluation of the integral). Its truncation error `l^3 max|f''| / (24 n^2)`, with
    /// `f = 1/(1 + H/EA)` and `f'' <= 2 (w/EA)^2`, is below 1e-13 l for the ropes below
    /// (the synthetic one: `w/EA = 3.9e-6 /m` at 3000 m); the sum of `n` rounded terms adds
    /// up to `n eps = 4.4e-12` relative: the bound is 1e-11 l.
    fn midpoint(t: &StaticTension, l: f64) -> f64 {
        let n = 20_000;
        let dx = l / n as f64;
        (0..n)
            .map(|k| {
                let x = (k as f64 + 0.5) * dx;
                dx / (1.0 + (t.h_end + t.w * (l - x)) / t.ea)
            })
            .sum()
    }

    #[test]
    fn unstretched_length_is_the_integral_and_inverts() {
        let cases = [
            // The heave-600s rope: 500 m, 0.859 kg/m submerged, 500 kg, EA 4e7 N.
            StaticTension::new(Tension::Gravity, 9.81, 500.0, 0.859, 4e7),
            // A synthetic rope at a few per cent strain.
            StaticTension::new(Tension::Gravity, 9.81, 2000.0, 8.0, 2e7),
            StaticTension::new(Tension::Constant { value: 100.0 }, 9.81, 0.0, 1.0, 1e4),
        ];
        for t in cases {
            for l in [0.5, 500.0, 3000.0] {
                let l0 = t.unstretched(l);
                let reference = midpoint(&t, l);
                assert!(
                    (l0 - reference).abs() <= 1e-11 * l,
                    "{t:?} {l}: {l0} vs {reference}"
                );
                let back = t.prestressed(l0);
                assert!((back - l).abs() <= 1e-13 * l, "{t:?} {l}: {back}");
            }
        }
        // The constant tension's exact ratio.
        let t = StaticTension::new(Tension::Constant { value: 100.0 }, 9.81, 0.0, 1.0, 1e4);
        assert_eq!(t.prestressed(0.5), 0.5 * (1.0 + 100.0 / 1e4));
    }
}
