//! The fluid forces' exact derivatives in the length `l` and its rate `l'`, for the border of a
//! tension-controlled winch (docs/model.md section 19.1, "The fluid's length rates").

use super::{FluidModel, PointDrag, Tangent};
use crate::model::element::ElementKinematics;
use nalgebra::{Matrix3, Vector3};

impl FluidModel {
    /// `(d r_i / dl, d r_i / dl')` of the element's two nodes, `r_i` its contribution to
    /// `R_p = M p' + h` (with the added mass's `M_f p'`, `pdot` the nodes' `p'`).
    pub(crate) fn element_length_rates(
        &self,
        ek: &ElementKinematics,
        pdot: &[Vector3<f64>; 2],
    ) -> ([Vector3<f64>; 2], [Vector3<f64>; 2]) {
        let mut rl = [Vector3::zeros(); 2];
        let mut rv = [Vector3::zeros(); 2];
        let l = ek.l;
        let wet = self.wet(ek);
        let mut dr_dtau = [Vector3::zeros(); 2];
        if self.dry_weight != 0.0 {
            let (dry, d) = self.dry_loads(ek, wet.as_ref());
            // At a fixed tau_c the load in air is proportional to l.
            for i in 0..2 {
                rl[i].x -= dry[i] / l;
                dr_dtau[i].x -= d[i];
            }
        }
        let Some(wet) = wet else {
            return (rl, rv);
        };
        if wet.crosses() {
            let mut bc = [[Matrix3::zeros(); 2]; 2];
            let mut bk = [[Matrix3::zeros(); 2]; 2];
            self.wet_jacobian(ek, pdot, &wet, &mut bc, &mut bk, &mut dr_dtau);
            let dtau_dl = wet.dtau[0] * ek.xi_a + wet.dtau[1] * ek.xi_b;
            for i in 0..2 {
                rl[i] += dr_dtau[i] * dtau_dl;
            }
        }
        let g = Tangent::of(ek, self.added_mass, self.axial_added_mass);
        let h = ek.width();
        let (dl, ddl) = (ek.dl, ek.ddl);
        let dp = (ek.p[1] - ek.p[0]) / h;
        let dt_l = g.dt_ds * (-g.s / l);
        for (_, tau, w) in wet.points() {
            let pt = self.point(ek, tau, w);
            let xi = ek.xi(tau);
            let omx = 1.0 - xi;
            let PointDrag { force, d_r, d_t } = self.point_drag(&g, &pt);
            let a =
                Self::transport_acceleration(ek, &g, &pt) + pt.n[0] * pdot[0] + pt.n[1] * pdot[1];
            let load = g.inertia * a - force;
            let (beta_l, beta_v) = (-pt.beta / l, omx / l);
            let gamma_l = omx * (-ddl / (l * l) + 4.0 * dl * dl / (l * l * l));
            let gamma_v = -4.0 * omx * dl / (l * l);
            let dvr_l = self.current.gradient(xi * l) * xi - beta_l * g.s;
            let dvr_v = -Vector3::x() - beta_v * g.s;
            let da_l = (2.0 * beta_l) * dp + gamma_l * g.s;
            let da_v = (2.0 * beta_v) * dp + gamma_v * g.s;
            // M_a = m_a I + (m_t - m_a) t t^T: d(M_a A)/dt = (m_t - m_a)((t . A) I + t A^T).
            let dma_dt = (Matrix3::from_diagonal_element(g.t.dot(&a)) + g.t * a.transpose())
                * (self.axial_added_mass - self.added_mass);
            let dload_l = g.inertia * da_l + dma_dt * dt_l - (d_r * dvr_l + d_t * dt_l);
            let dload_v = g.inertia * da_v - d_r * dvr_v;
            for i in 0..2 {
                let wi = pt.weight * pt.n[i];
                rl[i] += wi * dload_l + (wi / l) * load;
                rv[i] += wi * dload_v;
            }
        }
        (rl, rv)
    }
}
