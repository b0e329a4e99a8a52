//! The new nodes of a bisection settled into the fine mesh's equilibrium, so that the change
//! does not ring the cable (docs/long-payouts.md, "What the change does to the state").

use super::transfer::bisect;
use crate::banded::Banded;
use crate::model::{CableModel, ModelError};
use crate::problem::{FirstOrderSystem, JacobianBlocks, SecondOrderProblem};
use nalgebra::{Matrix3, Vector3};

/// Newton iterations before giving up (each midpoint's system is nearly linear).
const MAX_NEWTON: usize = 20;

/// Move the midpoints of `fine_y` (the bisection of `coarse_y`) into equilibrium at `t`.
pub(crate) fn settle_midpoints(
    coarse: &CableModel,
    fine: &CableModel,
    t: f64,
    coarse_y: &[f64],
    fine_y: &mut [f64],
) -> Result<(), ModelError> {
    let (nc, nf) = (coarse.nq(), fine.nq());
    let (cl, fl) = (coarse.layout(), fine.layout());
    // The coarse accelerations, interpolated onto the fine mesh.
    let mut ydot = vec![0.0; 2 * nc];
    FirstOrderSystem::new(coarse)
        .rhs(t, coarse_y, &mut ydot)
        .map_err(|e| ModelError::Invalid(format!("at the mesh change at t = {t} s: {e}")))?;
    let mut accel = vec![0.0; nf];
    bisect(cl, fl, &ydot[nc..], &mut accel);
    let mut h = vec![0.0; nf];
    let mut inertia = vec![0.0; nf];
    let mut mass = Banded::zeros(nf, fine.half_bandwidth(), fine.half_bandwidth());
    let mut jac = JacobianBlocks::zeros(nf, fine.half_bandwidth());
    let scale = fine_y[..nf].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for _ in 0..MAX_NEWTON {
        let (q, p) = fine_y.split_at(nf);
        fine.forces(t, q, p, &mut h);
        fine.mass(t, q, &mut mass);
        inertia.fill(0.0);
        mass.mul_add(1.0, &accel, &mut inertia);
        fine.jacobian(t, q, p, &accel, &mut jac);
        let mut step = 0.0_f64;
        for node in (1..fl.elements()).step_by(2) {
            let dofs = [0, 1, 2].map(|c| fl.dof(node, c));
            // The node's block of dR/dq = K (+ the mass's dependence on q, left out: a
            // quasi-Newton step, it converges all the same).
            let mut k = Matrix3::identity();
            let mut r = Vector3::zeros();
            for (a, ia) in dofs.iter().enumerate() {
                let Some(i) = *ia else { continue };
                r[a] = h[i] + inertia[i];
                for (b, ib) in dofs.iter().enumerate() {
                    if let Some(j) = *ib {
                        k[(a, b)] = jac.k.get(i, j);
                    }
                }
            }
            let Some(d) = k.lu().solve(&(-r)) else {
                return Err(ModelError::Invalid(format!(
                    "at the mesh change at t = {t} s: node {node} has no equilibrium (a slack \
                     cable?)"
                )));
            };
            for (a, ia) in dofs.iter().enumerate() {
                if let Some(i) = *ia {
                    fine_y[i] += d[a];
                    step = step.max(d[a].abs());
                }
            }
        }
        if !step.is_finite() {
            break;
        }
        // Round-off floor of the update relative to the displacements.
        if step <= 1e-12 * scale.max(f64::MIN_POSITIVE) {
            return Ok(());
        }
    }
    Err(ModelError::Invalid(format!(
        "at the mesh change at t = {t} s: the new nodes did not settle in {MAX_NEWTON} Newton \
         iterations"
    )))
}
