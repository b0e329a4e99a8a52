//! What the output writers need of the physics, as a small trait: a state `y = (q, p)` turned into
//! typed column values, so the writers can be tested with a stand-in.

use crate::model::{CableModel, Touchdown};

/// The quantities the outputs report, for a state `y = (q, p)` at time `t`.
pub trait Physics {
    /// Cable length `l(t)` [m] in the state `y` (a tension-controlled winch's is state).
    fn length(&self, t: f64, y: &[f64]) -> f64;
    /// Total mechanical energy [J].
    fn energy(&self, t: f64, y: &[f64]) -> f64;
    /// Dynamic displacement `(u, v, w)` at `x / l = xi` [m].
    fn displacement(&self, t: f64, y: &[f64], xi: f64) -> [f64; 3];
    /// Total tension at `x / l = xi` [N].
    fn tension(&self, t: f64, y: &[f64], xi: f64) -> f64;
    /// Number of elements `n` (nodes `0..=n`).
    fn elements(&self) -> usize;
    /// `xi` of `node` (`k/n` on a uniform mesh; `model.end_element_length` grades it).
    fn node_xi(&self, node: usize) -> f64 {
        node as f64 / self.elements() as f64
    }
    /// Position `(x, y, z)` of `node` (`x` down) [m], earth-fixed: the origin is the
    /// sheave's mean position (with a fixed sheave, the sheave itself).
    fn node_position(&self, t: f64, y: &[f64], node: usize) -> [f64; 3];
    /// Total tension at `node` [N].
    fn node_tension(&self, t: f64, y: &[f64], node: usize) -> f64;
    /// Absolute velocity of the lower end (earth-fixed axes) [m/s].
    fn end_velocity(&self, t: f64, y: &[f64]) -> [f64; 3];
    /// Does the sheave move (then `probes.csv` shows its displacement)?
    fn sheave_moves(&self) -> bool {
        false
    }
    /// The sheave's earth-fixed displacement `D(t)` from its mean position [m].
    fn sheave(&self, _t: f64) -> [f64; 3] {
        [0.0; 3]
    }
    /// Is some part of the cable slack (the tension-only law)?
    fn slack(&self, _t: f64, _y: &[f64]) -> bool {
        false
    }
    /// Is there a seabed (and so a `contact@end` column)?
    fn has_seabed(&self) -> bool {
        false
    }
    /// The seabed's normal force on the end body [N] (0 without a seabed).
    fn end_contact(&self, _t: f64, _y: &[f64]) -> f64 {
        0.0
    }
    /// Is the lower end anchored (and so the anchor's and touchdown columns written)?
    fn anchored(&self) -> bool {
        false
    }
    /// The tension at the anchor [N] and the uplift angle of the line there [deg].
    fn anchor_load(&self, _t: f64, _y: &[f64]) -> [f64; 2] {
        [f64::NAN; 2]
    }
    /// Where an anchored line leaves the seabed, and the length laid on it.
    fn touchdown(&self, _t: f64, _y: &[f64]) -> Option<Touchdown> {
        None
    }
    /// Is the length a tension-controlled winch's (then `probes.csv` has its columns)?
    fn has_winch(&self) -> bool {
        false
    }
    /// `l'`, `l''`, the drum torque `r N(0)` and power `N(0) l'` (channels.rs `WINCH`).
    fn winch(&self, _t: f64, _y: &[f64]) -> [f64; 4] {
        [f64::NAN; 4]
    }
    /// Is there a passive heave compensator (then `probes.csv` has its columns)?
    fn has_compensator(&self) -> bool {
        false
    }
    /// Its stroke `s` [m] and rate `s'` [m/s] (channels.rs `COMPENSATOR`).
    fn compensator(&self, _y: &[f64]) -> [f64; 2] {
        [f64::NAN; 2]
    }
}

impl Physics for CableModel {
    fn length(&self, t: f64, y: &[f64]) -> f64 {
        self.axial_of_state(t, y).l
    }

    fn has_seabed(&self) -> bool {
        self.seabed().is_some()
    }

    fn has_winch(&self) -> bool {
        CableModel::winch(self).is_some()
    }

    fn winch(&self, t: f64, y: &[f64]) -> [f64; 4] {
        let Some(w) = CableModel::winch(self) else {
            return [f64::NAN; 4];
        };
        let ax = self.axial_of_state(t, y);
        let n0 = self.node_tension(t, y, 0);
        [ax.dl, ax.ddl, w.control.drum_radius * n0, n0 * ax.dl]
    }

    fn end_contact(&self, t: f64, y: &[f64]) -> f64 {
        CableModel::end_contact(self, t, y)
    }

    fn has_compensator(&self) -> bool {
        CableModel::compensator(self).is_some()
    }

    fn compensator(&self, y: &[f64]) -> [f64; 2] {
        self.stroke_of_state(y)
            .map_or([f64::NAN; 2], |(s, ds)| [s, ds])
    }

    fn anchored(&self) -> bool {
        self.anchor().is_some()
    }

    fn anchor_load(&self, t: f64, y: &[f64]) -> [f64; 2] {
        self.anchor_load(t, y)
            .map_or([f64::NAN; 2], |(n, angle)| [n, angle.to_degrees()])
    }

    fn touchdown(&self, t: f64, y: &[f64]) -> Option<Touchdown> {
        CableModel::touchdown(self, t, y)
    }

    fn energy(&self, t: f64, y: &[f64]) -> f64 {
        CableModel::energy(self, t, y)
    }

    fn displacement(&self, t: f64, y: &[f64], xi: f64) -> [f64; 3] {
        self.displacement_at_time(t, &y[..self.layout().nq()], xi)
    }

    fn tension(&self, t: f64, y: &[f64], xi: f64) -> f64 {
        self.tension_at(t, y, xi)
    }

    fn elements(&self) -> usize {
        self.layout().elements()
    }

    fn node_xi(&self, node: usize) -> f64 {
        CableModel::node_xi(self, node)
    }

    /// `r = D(t) + (x + u, v, w)` with `x = xi l` (docs/model.md sections 2.1, 5.4).
    fn node_position(&self, t: f64, y: &[f64], node: usize) -> [f64; 3] {
        let q = self.lifted(
            t,
            crate::model::anchor::Order::Displacement,
            &y[..self.layout().nq()],
        );
        let d = self.layout().nodal(&q, node);
        let xi = CableModel::node_xi(self, node);
        let mut sheave = self.vessel().at(t).d;
        // With a compensator the sheave rides its stroke on the vessel.
        sheave.x += self.stroke_of_state(y).map_or(0.0, |(s, _)| s);
        [
            sheave.x + xi * self.axial_of_state(t, y).l + d[0],
            sheave.y + d[1],
            sheave.z + d[2],
        ]
    }

    fn node_tension(&self, t: f64, y: &[f64], node: usize) -> f64 {
        CableModel::node_tension(self, t, y, node)
    }

    fn sheave_moves(&self) -> bool {
        self.vessel().moves()
    }

    fn sheave(&self, t: f64) -> [f64; 3] {
        self.vessel().at(t).d.into()
    }

    fn slack(&self, t: f64, y: &[f64]) -> bool {
        self.any_slack(t, y)
    }

    /// `V = D' + l' e_x + d_t|_xi` at the lower end, where the transport term `beta d_xi`
    /// vanishes (the end moves with the material).
    fn end_velocity(&self, t: f64, y: &[f64]) -> [f64; 3] {
        let nq = self.layout().nq();
        let p = self.lifted(t, crate::model::anchor::Order::Rate, &y[nq..]);
        let p = self.layout().nodal(&p, self.layout().elements());
        let mut frame = self.vessel().at(t).dd;
        frame.x += self.stroke_of_state(y).map_or(0.0, |(_, ds)| ds);
        [
            frame.x + self.axial_of_state(t, y).dl + p[0],
            frame.y + p[1],
            frame.z + p[2],
        ]
    }
}
