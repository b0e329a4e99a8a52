//! The incremental strain energy per unit length of P as a function of the displacement gradient
//! `s = d_x`, with the element means of `H` and `k` (docs/model.md sections 3.3-3.5).

use crate::config::Strain;
use nalgebra::{Matrix3, Vector3};

/// Energy density `phi(s)`, internal force `dphi/ds` and tangent `d2phi/ds2`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ElasticPoint {
    /// `phi(s)`: energy per unit length of P [J/m].
    pub energy: f64,
    /// `dphi/ds` [N] (the assembly uses the tangent and the energy; the force is read by
    /// the tests that check the tangent and the energy against it).
    #[cfg_attr(not(test), allow(dead_code))]
    pub force: Vector3<f64>,
    /// `d2phi/ds2` [N].
    pub tangent: Matrix3<f64>,
}

/// Nonlinear: `phi = H |s|^2/2 + k eps^2/2`, `eps = s_x + |s|^2/2`, so
/// `dphi/ds = H s + k eps (e_x + s)` (= `N dr/dx - H e_x` with `N = H + k eps`).
/// Linear: `phi = H |s|^2/2 + k s_x^2/2`.
#[inline]
pub(crate) fn evaluate(strain: Strain, h: f64, k: f64, s: &Vector3<f64>) -> ElasticPoint {
    let s2 = s.norm_squared();
    match strain {
        Strain::Nonlinear => {
            let eps = s.x + 0.5 * s2;
            let a = Vector3::new(1.0 + s.x, s.y, s.z);
            ElasticPoint {
                energy: 0.5 * h * s2 + 0.5 * k * eps * eps,
                force: h * s + k * eps * a,
                tangent: Matrix3::from_diagonal_element(h + k * eps) + k * a * a.transpose(),
            }
        }
        Strain::Linear => ElasticPoint {
            energy: 0.5 * h * s2 + 0.5 * k * s.x * s.x,
            force: h * s + Vector3::new(k * s.x, 0.0, 0.0),
            tangent: Matrix3::from_diagonal_element(h)
                + Matrix3::from_fn(|i, j| if i == 0 && j == 0 { k } else { 0.0 }),
        },
    }
}

/// The internal force `dphi/ds` alone (the right-hand side needs neither the energy nor the
/// tangent): the same arithmetic as [`evaluate`]'s `force`.
#[inline]
pub(crate) fn force(strain: Strain, h: f64, k: f64, s: &Vector3<f64>) -> Vector3<f64> {
    match strain {
        Strain::Nonlinear => {
            let eps = s.x + 0.5 * s.norm_squared();
            h * s + k * eps * Vector3::new(1.0 + s.x, s.y, s.z)
        }
        Strain::Linear => h * s + Vector3::new(k * s.x, 0.0, 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_and_tangent_are_derivatives_of_the_energy() {
        let s = Vector3::new(0.013, -0.21, 0.07);
        for strain in [Strain::Nonlinear, Strain::Linear] {
            let p = evaluate(strain, 100.0, 1e4, &s);
            assert_eq!(force(strain, 100.0, 1e4, &s), p.force);
            let d = 1e-6;
            for j in 0..3 {
                let mut sp = s;
                sp[j] += d;
                let mut sm = s;
                sm[j] -= d;
                let (a, b) = (
                    evaluate(strain, 100.0, 1e4, &sp),
                    evaluate(strain, 100.0, 1e4, &sm),
                );
                // Central differences of a quartic: error ~ d^2 * |phi'''| ~ 1e-12 * k.
                assert!(((a.energy - b.energy) / (2.0 * d) - p.force[j]).abs() < 1e-7);
                for i in 0..3 {
                    assert!(
                        ((a.force[i] - b.force[i]) / (2.0 * d) - p.tangent[(i, j)]).abs() < 1e-6
                    );
                }
            }
        }
    }
}
