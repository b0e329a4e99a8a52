//! The Jacobian's border of a passive heave compensator on the stroke's unknown, analytic
//! (docs/sea-and-winch.md, "A passive heave compensator", the Jacobian).

use super::motion::AxialState;
use super::winch_border::{Buffers, BORDER_STEP};
use super::CableModel;
use crate::problem::Border;
use nalgebra::{Matrix3, Vector3};

impl CableModel {
    /// The border at `(t, q, p, p')` into `b` (zeroed by the caller), unknown `i` the
    /// stroke, `ax` the (prescribed) axial state.
    ///
    /// The unknown `a` of the border is the sheave's absolute acceleration `D_x'' + s''`:
    /// `g_a = dR_p/da`, `g_l = dR_p/ds` (with `d(M p')/ds`: the added mass's wet part moves
    /// with the waterline) and `g_dl = dR_p/ds'`, analytic (the module's notes); `da/dq` is
    /// `(1/m) dN(0)/dq` on the first element's free node (central differences of the drum
    /// tension alone, exact for the Green strain's quadratic `N(0)`), and `da/ds`, `da/ds'`
    /// are the gas spring's analytic derivatives (compensator.rs).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn compensator_border_into(
        &self,
        t: f64,
        q: &[f64],
        p: &[f64],
        pdot: &[f64],
        i: usize,
        ax: &AxialState,
        b: &mut Border,
    ) {
        let Some(spring) = &self.compensator else {
            return;
        };
        b.index = i;
        self.sheave_columns_into(t, q, p, pdot, ax, b);
        // The rod's row, `s'' - (a - D_x'')`: its `a`.
        b.g_a[i] = -1.0;
        let mut guard = self.border_scratch.prepared(q, p);
        let Buffers { q: qs, p: ps, .. } = &mut *guard;
        // da/dq, da/dp: N(0) through the first element's free node, then s, s'.
        let inv_mass = 1.0 / spring.keys.mass;
        let step = BORDER_STEP * self.elements[0].width() * ax.l;
        for j in (0..3).filter_map(|c| self.layout.dof(1, c)) {
            qs[j] = q[j] + step;
            let up = self.drum_tension_of(qs, p, ax);
            qs[j] = q[j] - step;
            let down = self.drum_tension_of(qs, p, ax);
            qs[j] = q[j];
            b.a_q[j] = inv_mass * (up - down) / (2.0 * step);
            ps[j] = p[j] + step;
            let up = self.drum_tension_of(q, ps, ax);
            ps[j] = p[j] - step;
            let down = self.drum_tension_of(q, ps, ax);
            ps[j] = p[j];
            b.a_p[j] = inv_mass * (up - down) / (2.0 * step);
        }
        let (da_ds, da_dds) = spring.acceleration_derivatives(q[i], p[i]);
        b.a_q[i] = da_ds;
        b.a_p[i] = da_dds;
    }

    /// `dR_p/dD_x''`, `dR_p/dD_x` and `dR_p/dD_x'` of the cable's rows into `b.g_a`,
    /// `b.g_l`, `b.g_dl` (added; the stroke's own row is the caller's).
    fn sheave_columns_into(
        &self,
        t: f64,
        q: &[f64],
        p: &[f64],
        pdot: &[f64],
        ax: &AxialState,
        b: &mut Border,
    ) {
        let layout = &self.layout;
        let Border { g_a, g_l, g_dl, .. } = b;
        // Row node `node` gains the axial columns `(m, k, c)` summed over its blocks.
        let mut add = |node: usize, m: &Vector3<f64>, k: &Vector3<f64>, c: &Vector3<f64>| {
            for comp in 0..3 {
                if let Some(r) = layout.dof(node, comp) {
                    g_a[r] += m[comp];
                    g_l[r] += k[comp];
                    g_dl[r] += c[comp];
                }
            }
        };
        let axial = |blocks: &[Matrix3<f64>; 2]| -> Vector3<f64> {
            blocks[0].column(0) + blocks[1].column(0)
        };
        let vs = self.sheave_at(t, q, p, ax);
        let zero = Vector3::zeros();
        for (e, c) in self.elements.iter().enumerate() {
            // The base excitation rho l Int N_i D''.
            for k in 0..2 {
                let base = Vector3::x() * (self.rho * ax.l * c.f0[k]);
                add(e + k, &base, &zero, &zero);
            }
            let Some(f) = &self.fluid else {
                continue;
            };
            let ek = self.kinematics(e, ax, &vs, q, p);
            let pd = [
                layout.nodal(pdot, e).into(),
                layout.nodal(pdot, e + 1).into(),
            ];
            let (bc, bk) = f.element_jacobian(&ek, &pd);
            let mass = f.element_mass(&ek);
            for k in 0..2 {
                add(e + k, &axial(&mass[k]), &axial(&bk[k]), &axial(&bc[k]));
            }
        }
        let n = layout.elements();
        if self.case.end.condition.is_free(0) {
            // The end's inertia follows the frame's acceleration (its free directions).
            add(n, &(Vector3::x() * self.end_inertia()), &zero, &zero);
        }
        if let Some(body) = &self.body {
            // V_r = U - (D' + l' e_x + p_end): d/dD_x' is d/dp_end's axial column.
            let (_, d) = body.drag(&self.body_relative_velocity(ax, &vs, p));
            add(n, &zero, &zero, &d.column(0).into_owned());
        }
        if let Some(s) = &self.seabed {
            s.add_jacobian(&self.contact_state(t, q, p), &mut |is_k, row, _, block| {
                let col = block.column(0).into_owned();
                if is_k {
                    add(row, &zero, &col, &zero);
                } else {
                    add(row, &zero, &zero, &col);
                }
            });
        }
    }
}
