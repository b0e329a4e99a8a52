//! The steady current `U_c(x)`, uniform or a depth profile, taken at the static depth
//! `x = xi l(t)` (docs/model.md section 9.8).

use crate::config::Current;
use nalgebra::Vector3;

/// A current field, ready to be evaluated without allocation.
#[derive(Debug, Clone, PartialEq)]
pub enum CurrentField {
    /// The same current [m/s] at every depth.
    Uniform(Vector3<f64>),
    /// `depths` strictly increasing (validated by the case layer), same length as
    /// `velocities`, at least one entry.
    Profile {
        /// Depths [m] below the drum.
        depths: Vec<f64>,
        /// The current [m/s] at each depth.
        velocities: Vec<Vector3<f64>>,
    },
}

impl CurrentField {
    /// The field of a case's `current`.
    pub fn new(current: &Current) -> Self {
        match current {
            Current::Uniform(u) => Self::Uniform(Vector3::from(*u)),
            Current::Profile { depths, velocities } => {
                assert!(
                    !depths.is_empty() && depths.len() == velocities.len(),
                    "a current profile needs as many velocities as depths (at least one)"
                );
                Self::Profile {
                    depths: depths.clone(),
                    velocities: velocities.iter().map(|v| Vector3::from(*v)).collect(),
                }
            }
        }
    }

    /// Is the fluid at rest everywhere?
    #[cfg(test)] // used only by the tests
    pub(crate) fn is_still(&self) -> bool {
        match self {
            Self::Uniform(u) => *u == Vector3::zeros(),
            Self::Profile { velocities, .. } => velocities.iter().all(|v| *v == Vector3::zeros()),
        }
    }

    /// `U_c` at depth `x` [m].
    #[inline]
    pub fn at(&self, x: f64) -> Vector3<f64> {
        match self {
            Self::Uniform(u) => *u,
            Self::Profile { depths, velocities } => {
                let last = depths.len() - 1;
                if x <= depths[0] {
                    return velocities[0];
                }
                if x >= depths[last] {
                    return velocities[last];
                }
                // First tabulated depth strictly above x: depths[k-1] < x <= depths[k]
                // (a binary search; profiles are short but this is called per Gauss point).
                let k = depths.partition_point(|&d| d < x);
                let (d0, d1) = (depths[k - 1], depths[k]);
                let s = (x - d0) / (d1 - d0);
                velocities[k - 1] * (1.0 - s) + velocities[k] * s
            }
        }
    }

    /// `dU_c/dx` at depth `x` [1/s]: the slope of the segment [`Self::at`] interpolates on
    /// (zero beyond the profile's ends and for a uniform current).
    #[inline]
    pub(crate) fn gradient(&self, x: f64) -> Vector3<f64> {
        match self {
            Self::Uniform(_) => Vector3::zeros(),
            Self::Profile { depths, velocities } => {
                let last = depths.len() - 1;
                if x <= depths[0] || x >= depths[last] {
                    return Vector3::zeros();
                }
                let k = depths.partition_point(|&d| d < x);
                (velocities[k] - velocities[k - 1]) / (depths[k] - depths[k - 1])
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_is_linear_inside_and_constant_outside() {
        let c = CurrentField::new(&Current::Profile {
            depths: vec![1.0, 2.0, 4.0],
            velocities: vec![[0.0, 1.0, 0.0], [0.0, 3.0, 0.0], [0.0, 0.0, 2.0]],
        });
        assert_eq!(c.at(0.0), Vector3::new(0.0, 1.0, 0.0));
        assert_eq!(c.at(1.0), Vector3::new(0.0, 1.0, 0.0));
        assert!((c.at(1.5) - Vector3::new(0.0, 2.0, 0.0)).norm() < 1e-15);
        assert_eq!(c.at(2.0), Vector3::new(0.0, 3.0, 0.0));
        assert!((c.at(3.0) - Vector3::new(0.0, 1.5, 1.0)).norm() < 1e-15);
        assert_eq!(c.at(9.0), Vector3::new(0.0, 0.0, 2.0));
        assert!(!c.is_still());
        assert!(CurrentField::new(&Current::Uniform([0.0; 3])).is_still());
    }
}
