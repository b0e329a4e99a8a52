//! `initial.u = "static"` for an anchored line: the elastic catenary placed on the nodes,
//! then relaxed to the discrete model's equilibrium (docs/model.md section 18.3).

use super::catenary::{Catenary, Solution};
use super::prestress::submerged_masses;
use super::unstretched::StaticTension;
use super::{CableModel, ModelError};
use crate::banded::BandedLu;
use crate::config::Tension;
use crate::problem::{JacobianBlocks, SecondOrderProblem};
use nalgebra::Vector3;

/// Newton iterations of the relaxation (a placed catenary is within the discretisation
/// error of the equilibrium: a handful are needed; touchdown nodes switching contact add a
/// few).
const MAX_NEWTON: usize = 60;

/// The closed-form catenary of the anchored case at `t = 0`, and the plane it lies in:
/// `(solution, horizontal unit vector from the anchor towards the fairlead)`.
pub(crate) fn catenary(model: &CableModel) -> Result<(Solution, Vector3<f64>), ModelError> {
    let case = model.case();
    let anchor = model
        .anchor()
        .ok_or_else(|| ModelError::Invalid("internal: not an anchored case".into()))?;
    if !matches!(case.tension, Tension::Gravity) {
        return Err(ModelError::Invalid(
            "initial.u = \"static\" for an anchored line needs tension.model = \"gravity\" \
             (the static shape is the line's catenary under its weight)"
                .into(),
        ));
    }
    let fairlead = model.vessel().at(0.0).d;
    let a = anchor.position;
    let mut horizontal = Vector3::new(0.0, fairlead.y - a.y, fairlead.z - a.z);
    let span = horizontal.norm();
    horizontal = if span > 0.0 {
        horizontal / span
    } else {
        Vector3::new(0.0, 1.0, 0.0)
    };
    let (_, rho) = submerged_masses(case);
    let line = static_line(case);
    let l = case.cable.length;
    let unstretched = line.unstretched(l);
    let cat = Catenary {
        length: unstretched,
        weight: case.gravity * rho * l / unstretched,
        ea: case.cable.axial_stiffness,
        span,
        height: a.x - fairlead.x,
        seabed: case.seabed.is_some(),
    };
    let solution = cat
        .solve()
        .map_err(|e| ModelError::Invalid(format!("initial.u = \"static\": {e}")))?;
    Ok((solution, horizontal))
}

/// The line's static tension (with its submerged weights).
fn static_line(case: &crate::config::Case) -> StaticTension {
    let (end_mass, rho) = submerged_masses(case);
    StaticTension::new(
        case.tension,
        case.gravity,
        end_mass,
        rho,
        case.cable.axial_stiffness,
    )
}

/// The static initial state `y0 = (q0, p0)` of an anchored line.
pub(crate) fn initial_state(model: &CableModel) -> Result<Vec<f64>, ModelError> {
    let (solution, horizontal) = catenary(model)?;
    let case = model.case();
    let layout = model.layout();
    let nq = layout.nq();
    let mut y = vec![0.0; 2 * nq];
    let line = static_line(case);
    let l = case.cable.length;
    let vs = model.vessel().at(0.0);
    let a = model.anchor().map(|a| a.position).unwrap_or_default();
    for node in 1..layout.elements() {
        let xi = model.node_xi(node);
        let point = solution.point(line.unstretched(l * (1.0 - xi)));
        let r = a + point.x * horizontal - Vector3::new(point.z, 0.0, 0.0);
        let d = r - vs.d - Vector3::new(xi * l, 0.0, 0.0);
        for c in 0..3 {
            if let Some(i) = layout.dof(node, c) {
                y[i] = d[c];
                y[nq + i] = -vs.dd[c];
            }
        }
    }
    relax(model, &mut y)?;
    Ok(y)
}

/// Newton on `h(0, q, p0) = 0` for every unknown, `p0` held (docs/model.md section 18.3), with a
/// Levenberg-Marquardt shift.
fn relax(model: &CableModel, y: &mut [f64]) -> Result<(), ModelError> {
    let nq = model.nq();
    let mut jac = JacobianBlocks::zeros(nq, model.half_bandwidth());
    let mut lu = BandedLu::new_for(&jac.k);
    let mut h = vec![0.0; nq];
    let zero = vec![0.0; nq];
    let norm = |h: &[f64]| h.iter().map(|v| v * v).sum::<f64>().sqrt();
    // Round-off of the forces: a few ulps of the largest tension on each of the n rows.
    let case = model.case();
    let weight = case.gravity * case.cable.mass_per_length * case.cable.length;
    let l = case.cable.length;
    let mut last = f64::INFINITY;
    for _ in 0..MAX_NEWTON {
        let (q, p) = y.split_at(nq);
        model.forces(0.0, q, p, &mut h);
        let r = norm(&h);
        model.jacobian(0.0, q, p, &zero, &mut jac);
        // Levenberg-Marquardt's shift, 1e-10 of the stiffest diagonal: rope lying slack on
        // the seabed (tension-only law, no friction at rest) has no horizontal stiffness,
        // and any position of it is an equilibrium; the shift picks the nearest one and
        // changes a well-posed step by 1e-10 relative.
        let stiffest = (0..nq).fold(0.0_f64, |m, i| m.max(jac.k.get(i, i).abs()));
        for i in 0..nq {
            jac.k.add(i, i, 1e-10 * stiffest);
        }
        lu.factor(&jac.k).map_err(|e| {
            ModelError::Invalid(format!(
                "initial.u = \"static\": the anchored line's stiffness is singular (column {})",
                e.column
            ))
        })?;
        let mut step: Vec<f64> = h.iter().map(|v| -v).collect();
        lu.solve_in_place(&mut step);
        let size = step.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        // Backtracking: the contact of touchdown nodes makes h only piecewise smooth.
        let mut t = 1.0;
        let q0: Vec<f64> = y[..nq].to_vec();
        loop {
            for i in 0..nq {
                y[i] = q0[i] + t * step[i];
            }
            let (q, p) = y.split_at(nq);
            model.forces(0.0, q, p, &mut h);
            if norm(&h) < r || t < 1e-6 {
                break;
            }
            t *= 0.5;
        }
        if t * size <= 1e-13 * l || (norm(&h) >= last && norm(&h) <= 1e-9 * weight) {
            return Ok(());
        }
        last = norm(&h);
    }
    let (q, p) = y.split_at(nq);
    model.forces(0.0, q, p, &mut h);
    if norm(&h) <= 1e-9 * weight {
        return Ok(());
    }
    Err(ModelError::Invalid(format!(
        "initial.u = \"static\": the anchored line's discrete equilibrium did not converge in \
         {MAX_NEWTON} Newton iterations (residual {:.3e} N of a weight {:.3e} N)",
        norm(&h),
        weight
    )))
}
