//! Fluid forces (MODEL.md section 5): placeholder interface, filled in by the
//! hydrodynamics work. Every function here returns the element's contribution in
//! 3-vectors / 3x3 blocks per node pair; `CableModel` scatters them.

use super::element::ElementKinematics;
use crate::config::Fluid;
use nalgebra::{Matrix3, Vector3};

/// Element-level fluid force law.
#[derive(Debug, Clone, PartialEq)]
pub struct FluidModel {
    pub fluid: Fluid,
    pub diameter: f64,
}

/// Per node pair `[i][j]` 3x3 blocks of one element.
pub type ElementBlocks = [[Matrix3<f64>; 2]; 2];

impl FluidModel {
    pub fn new(fluid: &Fluid, diameter: f64) -> Self {
        Self {
            fluid: fluid.clone(),
            diameter,
        }
    }

    /// Contribution to `R_p` of the element's nodes, everything except `M_f p'`
    /// (i.e. `-Q_drag` plus the added-mass terms that do not multiply `p'`).
    pub fn element_forces(&self, _ek: &ElementKinematics) -> [Vector3<f64>; 2] {
        [Vector3::zeros(); 2]
    }

    /// Added-mass inertia `M_f` blocks.
    pub fn element_mass(&self, _ek: &ElementKinematics) -> ElementBlocks {
        [[Matrix3::zeros(); 2]; 2]
    }

    /// `(dR_p/dp, dR_p/dq)` blocks of the fluid terms, including `d(M_f p')/dq`.
    pub fn element_jacobian(
        &self,
        _ek: &ElementKinematics,
        _pdot: &[Vector3<f64>; 2],
    ) -> (ElementBlocks, ElementBlocks) {
        ([[Matrix3::zeros(); 2]; 2], [[Matrix3::zeros(); 2]; 2])
    }

    /// Kinetic energy of the entrained (added) fluid of one element.
    pub fn element_kinetic_energy(&self, _ek: &ElementKinematics) -> f64 {
        0.0
    }
}
