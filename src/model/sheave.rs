//! The sheave's state: the vessel's prescribed `D(t)` plus, with a passive heave compensator, its
//! stroke `s e_x`, whose acceleration follows from the rod's equation (compensator.rs).

use super::motion::AxialState;
use super::vessel::VesselState;
use super::CableModel;

impl CableModel {
    /// The passive heave compensator (`None` without `[vessel.compensator]`).
    pub(crate) fn compensator(&self) -> Option<&super::compensator::GasSpring> {
        self.compensator.as_ref()
    }

    /// `D`, `D'`, `D''` of the sheave at `(t, q, p)` (lifted), `ax` the axial state there:
    /// the vessel's, plus the compensator's `s`, `s'` and `s''` along x.
    #[inline]
    pub(super) fn sheave_at(&self, t: f64, q: &[f64], p: &[f64], ax: &AxialState) -> VesselState {
        let mut vs = self.vessel.at(t);
        let (Some(c), Some(i)) = (&self.compensator, self.layout.compensator_index()) else {
            return vs;
        };
        vs.d.x += q[i];
        vs.dd.x += p[i];
        if !self.compensator_held {
            // The rod's equation gives the sheave's absolute acceleration.
            vs.ddd.x = c.absolute_acceleration(q[i], p[i], self.drum_tension_of(q, p, ax));
        }
        vs
    }

    /// The sheave's displacement `D(t) + s e_x` at `(t, q)`.
    pub(super) fn sheave_displacement(&self, t: f64, q: &[f64]) -> nalgebra::Vector3<f64> {
        let mut d = self.vessel.at(t).d;
        if let Some(i) = self.layout.compensator_index() {
            d.x += q[i];
        }
        d
    }

    /// The stroke `s` and its rate `s'` in the state `y` (`None` without a compensator).
    pub(crate) fn stroke_of_state(&self, y: &[f64]) -> Option<(f64, f64)> {
        let i = self.layout.compensator_index()?;
        Some((y[i], y[self.layout.nq() + i]))
    }

    /// Put the stroke of the initial state `y` where the gas carries the cable's static
    /// pull at the top and the rod's weight, at rest. The cable's static state does not
    /// depend on `s` (the stroke only moves it along x), so one evaluation of the discrete
    /// `N(0)` settles it.
    pub(super) fn settle_compensator(&self, y: &mut [f64]) {
        let (Some(c), Some(i)) = (&self.compensator, self.layout.compensator_index()) else {
            return;
        };
        let nq = self.layout.nq();
        let (q, p) = y.split_at(nq);
        let n0 = self.drum_tension_of(q, p, &self.motion.at(0.0));
        y[i] = c.equilibrium(n0);
        y[nq + i] = 0.0;
    }

    /// Number of the end stops' switching functions (2 with a compensator, else 0); they
    /// are the last of the model's switches.
    pub(super) fn compensator_switch_count(&self) -> usize {
        if self.compensator.is_some() {
            2
        } else {
            0
        }
    }

    /// Is switch `i` one of the end stops' (the lower stop first)?
    pub(crate) fn is_compensator_switch(&self, i: usize) -> bool {
        let all = super::SecondOrderProblem::switch_count(self);
        i + self.compensator_switch_count() >= all && i < all
    }

    /// The end stops' switching functions at `q` into `g` (compensator.rs).
    pub(super) fn compensator_switches(&self, q: &[f64], g: &mut [f64]) {
        if let (Some(c), Some(i)) = (&self.compensator, self.layout.compensator_index()) {
            g.copy_from_slice(&c.switches(q[i]));
        }
    }
}
