//! The Jacobian's border of a tension-controlled winch (problem.rs [`Border`], docs/model.md
//! section 19.1), in the model's own scratch buffers: after the first call no Jacobian allocates.

use super::motion::AxialState;
use super::winch::WinchLimit;
use super::CableModel;
use crate::problem::Border;
use std::sync::{Mutex, MutexGuard, PoisonError};

/// The relative step of the central differences of the winch's border: `eps^(1/3)`, the
/// step that balances their truncation error `O(step^2)` against round-off
/// `O(eps / step)` for a smooth function (both ~4e-11 relative).
pub(super) const BORDER_STEP: f64 = 6e-6;

/// The perturbed states and forces of the border's differences, sized at the first use
/// (the compensator's border, compensator_border.rs, uses its state copies too: a model
/// has one border or the other).
#[derive(Debug, Default)]
pub(super) struct Buffers {
    pub(super) plus: Vec<f64>,
    pub(super) minus: Vec<f64>,
    pub(super) q: Vec<f64>,
    pub(super) p: Vec<f64>,
}

/// The border's scratch, owned by the model (the model's functions take `&self`).
#[derive(Debug, Default)]
pub(super) struct BorderScratch(Mutex<Buffers>);

impl BorderScratch {
    /// The buffers, with the force buffers sized to `q` and the state copies set to
    /// `(q, p)` (a poisoned lock only means an earlier caller panicked mid-fill: every
    /// use overwrites what it reads).
    pub(super) fn prepared(&self, q: &[f64], p: &[f64]) -> MutexGuard<'_, Buffers> {
        let mut b = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        let buffers = &mut *b;
        for v in [&mut buffers.plus, &mut buffers.minus] {
            v.resize(q.len(), 0.0);
        }
        b.q.clear();
        b.q.extend_from_slice(q);
        b.p.clear();
        b.p.extend_from_slice(p);
        b
    }
}

impl Clone for BorderScratch {
    /// A clone gets buffers of its own.
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl CableModel {
    /// The border at `(t, q, p, p')` into `b` (zeroed by the caller), unknown `w` the
    /// length, `ax` the axial state there.
    ///
    /// `g_a = dR_p/dl''`: `R_p` is linear in `l''`, so the difference of `R_p` at `l'' + 1`
    /// and `l''` is exact (to round-off). `g_l`, `g_dl` (every element's forces and `M`
    /// depend on `l`; the transport and fluid forces on `l'`) are analytic
    /// ([`CableModel::winch_length_rates_into`]). `da/dq`, `da/dp` (the drum tension's
    /// dependence on the first element and on `l`, `l'`) are central differences of the
    /// model's own `l''` ([`BORDER_STEP`]): `N(0)` is quadratic in the first element's
    /// displacements (Green strain), for which they are exact, and `l''` is piecewise
    /// (the winch's limits), which a difference across a kink would smear.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn winch_border_into(
        &self,
        t: f64,
        q: &[f64],
        p: &[f64],
        pdot: &[f64],
        w: usize,
        ax: &AxialState,
        b: &mut Border,
    ) {
        let mut guard = self.border_scratch.prepared(q, p);
        let Buffers {
            plus: hp,
            minus: hm,
            q: qs,
            p: ps,
            ..
        } = &mut *guard;
        b.index = w;
        // g_a.
        let lifted = AxialState {
            ddl: ax.ddl + 1.0,
            ..*ax
        };
        self.forces_at(t, q, p, &lifted, hp);
        self.forces_at(t, q, p, ax, hm);
        for (g, (a, c)) in b.g_a.iter_mut().zip(hp.iter().zip(hm.iter())) {
            *g = a - c;
        }
        // g_l (with d(M p')/dl) and g_dl, analytic (winch_length_rates.rs).
        self.winch_length_rates_into(t, q, p, pdot, ax, &mut b.g_l, &mut b.g_dl);
        let dl = BORDER_STEP * ax.l;
        let dv = BORDER_STEP * ax.dl.abs().max(1.0);
        // da/dq, da/dp: the first element's free node, and l, l'.
        let hl = self.elements[0].width() * ax.l;
        let unknowns = (0..3).filter_map(|c| self.layout.dof(1, c));
        for j in unknowns.chain([w]) {
            let step_q = if j == w { dl } else { BORDER_STEP * hl };
            qs[j] = q[j] + step_q;
            let up = self.axial(t, qs, p).ddl;
            qs[j] = q[j] - step_q;
            let down = self.axial(t, qs, p).ddl;
            qs[j] = q[j];
            b.a_q[j] = (up - down) / (2.0 * step_q);
            let step_p = if j == w { dv } else { BORDER_STEP * hl };
            ps[j] = p[j] + step_p;
            let up = self.axial(t, q, ps).ddl;
            ps[j] = p[j] - step_p;
            let down = self.axial(t, q, ps).ddl;
            ps[j] = p[j];
            b.a_p[j] = (up - down) / (2.0 * step_p);
        }
        if let (Some(z), Some(winch)) = (self.layout.controller_index(), &self.winch) {
            // l'' = ((1 + kp) e + I - B) / mu within the limits (and the brake's creep); a
            // limit's bound does not depend on I. Exact, where a difference of l'' would
            // lose digits to N(0) (I is a small part of it).
            let (_, limit) = self.axial_and_limit(t, q, p);
            b.a_p[z] = match limit {
                WinchLimit::Free | WinchLimit::Brake => 1.0 / winch.rope_inertia,
                _ => 0.0,
            };
        }
    }
}
