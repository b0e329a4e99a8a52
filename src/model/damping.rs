//! Kelvin-Voigt axial internal damping (`cable.axial_damping`): the element kernel of the
//! tension's `c eps'`, its force and Jacobian blocks (docs/damping.md).

use crate::config::Strain;
use nalgebra::{Matrix3, Vector3};

/// The strain rate `eps'` of an element.
#[inline]
pub(crate) fn strain_rate(strain: Strain, s: &Vector3<f64>, r: &Vector3<f64>) -> f64 {
    match strain {
        Strain::Nonlinear => r.x + s.dot(r),
        Strain::Linear => r.x,
    }
}

/// The damping force `f = c eps' dE/ds` on node `b` of an element.
#[inline]
pub(crate) fn force(strain: Strain, c: f64, s: &Vector3<f64>, r: &Vector3<f64>) -> Vector3<f64> {
    let rate = c * strain_rate(strain, s, r);
    match strain {
        Strain::Nonlinear => rate * Vector3::new(1.0 + s.x, s.y, s.z),
        Strain::Linear => Vector3::new(rate, 0.0, 0.0),
    }
}

/// `(df/dr, df/ds)` with `r` depending on `s` through `-(l'/l) s` (`rate_l = l'/l`).
#[inline]
pub(crate) fn derivatives(
    strain: Strain,
    c: f64,
    rate_l: f64,
    s: &Vector3<f64>,
    r: &Vector3<f64>,
) -> (Matrix3<f64>, Matrix3<f64>) {
    match strain {
        Strain::Nonlinear => {
            let a = Vector3::new(1.0 + s.x, s.y, s.z);
            let eps_rate = a.dot(r);
            let df_dr = c * a * a.transpose();
            let df_ds =
                c * (a * (r - rate_l * a).transpose() + Matrix3::from_diagonal_element(eps_rate));
            (df_dr, df_ds)
        }
        Strain::Linear => {
            let exx = Matrix3::from_fn(|i, j| if i == 0 && j == 0 { 1.0 } else { 0.0 });
            (c * exx, (-c * rate_l) * exx)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_central_differences() {
        let s = Vector3::new(0.013, -0.21, 0.07);
        let r = Vector3::new(-0.4, 1.3, 0.25);
        let (c, rate_l) = (3.0, 0.7);
        // f(s) with r = r0 - rate_l (s - s0): the total derivative along s.
        for strain in [Strain::Nonlinear, Strain::Linear] {
            let (df_dr, df_ds) = derivatives(strain, c, rate_l, &s, &r);
            let d = 1e-6;
            for j in 0..3 {
                let e = Vector3::from_fn(|i, _| if i == j { d } else { 0.0 });
                let fr =
                    (force(strain, c, &s, &(r + e)) - force(strain, c, &s, &(r - e))) / (2.0 * d);
                let fs = (force(strain, c, &(s + e), &(r - rate_l * e))
                    - force(strain, c, &(s - e), &(r + rate_l * e)))
                    / (2.0 * d);
                // `f` is quadratic in `s` and linear in `r`: central differences are exact
                // up to round-off, ~eps |f| / d ~ 1e-9.
                for i in 0..3 {
                    assert!((fr[i] - df_dr[(i, j)]).abs() < 1e-8, "{strain:?} df/dr");
                    assert!((fs[i] - df_ds[(i, j)]).abs() < 1e-8, "{strain:?} df/ds");
                }
            }
        }
    }
}
