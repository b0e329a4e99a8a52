//! The end body in water: its added mass and its quadratic drag relative to the current, with
//! their Jacobian blocks and energy (docs/fluid.md, "The end body").

use crate::config::Case;
use nalgebra::{Matrix3, Vector3};

/// The end body's added mass and drag in water (docs/fluid.md, "The end body").
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EndBody {
    /// `m_a` [kg].
    pub added_mass: f64,
    /// `0.5 rho_f C_d A` [kg/m] (0: no drag).
    pub drag_factor: f64,
}

impl EndBody {
    /// The body of a case in water (`None` without a fluid, or with nothing to add).
    pub(crate) fn new(case: &Case) -> Option<Self> {
        let fluid = case.fluid.as_ref()?;
        let body = &case.end.body;
        let drag_factor = body
            .drag
            .map_or(0.0, |d| 0.5 * fluid.density * d.coefficient * d.area);
        (body.added_mass > 0.0 || drag_factor > 0.0).then_some(Self {
            added_mass: body.added_mass,
            drag_factor,
        })
    }

    /// `F = k |V_r| V_r` and `dF/dV_r = k (|V_r| I + V_r V_r^T / |V_r|)`.
    #[inline]
    pub(crate) fn drag(&self, vr: &Vector3<f64>) -> (Vector3<f64>, Matrix3<f64>) {
        let speed = vr.norm();
        if speed == 0.0 || self.drag_factor == 0.0 {
            return (Vector3::zeros(), Matrix3::zeros());
        }
        let k = self.drag_factor;
        (
            (k * speed) * vr,
            Matrix3::from_diagonal_element(k * speed) + (k / speed) * vr * vr.transpose(),
        )
    }
}
