//! The border's length columns of a tension-controlled winch, `dR_p/dl` and `dR_p/dl'`, analytic:
//! each term differentiated where it is computed (docs/model.md section 19.1).

use super::motion::AxialState;
use super::{damping, element_kinematics, slack, CableModel};
use crate::config::Strain;
use nalgebra::Vector3;

impl CableModel {
    /// `g_l`, `g_dl` at `(t, q, p, p')` (lifted), `ax` the axial state there; both columns are overwritten.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn winch_length_rates_into(
        &self,
        t: f64,
        q: &[f64],
        p: &[f64],
        pdot: &[f64],
        ax: &AxialState,
        g_l: &mut [f64],
        g_dl: &mut [f64],
    ) {
        g_l.fill(0.0);
        g_dl.fill(0.0);
        let vs = self.vessel.at(t);
        let (rho, l, dl) = (self.rho, ax.l, ax.dl);
        let layout = &self.layout;
        let nodal = |v: &[f64], node| Vector3::from(layout.nodal(v, node));
        let mut add = |node: usize, dl_: &Vector3<f64>, dv: &Vector3<f64>| {
            for c in 0..3 {
                if let Some(i) = layout.dof(node, c) {
                    g_l[i] += dl_[c];
                    g_dl[i] += dv[c];
                }
            }
        };
        for (e, c) in self.elements.iter().enumerate() {
            let qn = [nodal(q, e), nodal(q, e + 1)];
            let pn = [nodal(p, e), nodal(p, e + 1)];
            let an = [nodal(pdot, e), nodal(pdot, e + 1)];
            let mut fl = [Vector3::zeros(); 2];
            let mut fv = [Vector3::zeros(); 2];
            for i in 0..2 {
                for j in 0..2 {
                    fl[i] +=
                        (rho * dl * dl / (l * l) * c.k2[i][j]) * qn[j] + (rho * c.m0[i][j]) * an[j];
                    fv[i] +=
                        (rho * c.gyro[i][j]) * pn[j] - (2.0 * rho * dl / l * c.k2[i][j]) * qn[j];
                }
                fl[i].x += rho * ax.ddl * c.f0[i];
                fl[i] += (rho * c.f0[i]) * vs.ddd;
            }
            let (force_l, force_v) = self.element_force_length_rates(e, ax, &qn, &pn);
            fl[0] -= force_l;
            fl[1] += force_l;
            fv[0] -= force_v;
            fv[1] += force_v;
            if let Some(f) = &self.fluid {
                let (rl, rv) = f.element_length_rates(&element_kinematics(c, ax, &vs, qn, pn), &an);
                for i in 0..2 {
                    fl[i] += rl[i];
                    fv[i] += rv[i];
                }
            }
            add(e, &fl[0], &fv[0]);
            add(e + 1, &fl[1], &fv[1]);
        }
        let n = layout.elements();
        if let Some(b) = &self.body {
            // h -= F(V_r), V_r = U_c(l) - V_end (free directions), V_end's x = l' + p_u.
            let (_, d) = b.drag(&self.body_relative_velocity(ax, &vs, p));
            let du = self
                .fluid
                .as_ref()
                .map_or(Vector3::zeros(), |f| f.current.gradient(l));
            let dv = if self.end_free_axially() {
                Vector3::x()
            } else {
                Vector3::zeros()
            };
            add(n, &(-(d * du)), &(d * dv));
        }
        if let Some(s) = &self.seabed {
            s.add_length_rates(&self.contact_state(t, q, p), g_l, g_dl);
        }
        if let Some(i) = layout.winch_index() {
            g_l[i] = 0.0;
            g_dl[i] = 0.0;
        }
        if let (Some(z), Some(w)) = (layout.controller_index(), &self.winch) {
            // The controller's row -I'(l'', l', I): its brake term's l'.
            let kp = w.control.gains[0];
            g_l[z] = 0.0;
            g_dl[z] = -w.control.gains[1] * w.brake_slope(dl) / (1.0 + kp);
        }
    }

    /// `(df/dl, df/dl')` of element `e`'s internal force `f` on its node `b` (minus on `a`).
    fn element_force_length_rates(
        &self,
        e: usize,
        ax: &AxialState,
        qn: &[Vector3<f64>; 2],
        pn: &[Vector3<f64>; 2],
    ) -> (Vector3<f64>, Vector3<f64>) {
        let (l, dl) = (ax.l, ax.dl);
        let width = self.elements[e].width();
        let hl = width * l;
        let s = (qn[1] - qn[0]) / hl;
        let rate = (pn[1] - pn[0]) / hl;
        let r = rate - (dl / l) * s;
        let s_l = -s / l;
        let r_l = -rate / l + (2.0 * dl / (l * l)) * s;
        let r_v = -s / l;
        let (hbar, kbar) = self.prestress.element_means(e, l);
        let (hbar_l, kbar_l) = self.prestress.element_mean_rates(e, l);
        let c = self.axial_damping;
        match self.case.model.strain {
            Strain::Linear => (
                hbar_l * s + hbar * s_l + Vector3::x() * (kbar_l * s.x + kbar * s_l.x + c * r_l.x),
                Vector3::x() * (c * r_v.x),
            ),
            Strain::Nonlinear => {
                let a = Vector3::x() + s;
                let eps = s.x + 0.5 * s.norm_squared();
                let mut n = hbar + kbar * eps;
                let mut n_l = hbar_l + kbar_l * eps + kbar * a.dot(&s_l);
                let mut n_v = 0.0;
                if c != 0.0 {
                    n += c * damping::strain_rate(Strain::Nonlinear, &s, &r);
                    n_l += c * (s_l.dot(&r) + a.dot(&r_l));
                    n_v += c * a.dot(&r_v);
                }
                let (p, tau, p_spread) = if self.slack {
                    let spread = self.element_spread(e, l);
                    let (p, tau) = slack::positive_mean(n, spread);
                    // Partly slack, P = hi^2 / (2 |spread|), hi = N + |spread| / 2.
                    (p, tau, 0.5 * tau * (1.0 - tau) * spread.abs() / l)
                } else {
                    (n, 1.0, 0.0)
                };
                let p_l = tau * n_l + p_spread;
                (p_l * a + p * s_l - hbar_l * Vector3::x(), (tau * n_v) * a)
            }
        }
    }
}
