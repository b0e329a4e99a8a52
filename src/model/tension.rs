//! The total tension `N = H + k eps + c eps'` along the discrete cable, the winch load and the
//! quantity a marine engineer checks first (docs/model.md section 3.5, "The reported tension").

use super::motion::AxialState;
use super::{damping, CableModel};
use crate::config::Strain;
use nalgebra::Vector3;

impl CableModel {
    /// Additional Green strain `eps` of element `e` (constant on it): `s_x + |s|^2/2`
    /// (non-linear) or `s_x` (linear model: its axial stiffness is `H + k` on `u_x`, so
    /// its tension is `H + k u_x`).
    fn element_strain(&self, q: &[f64], e: usize, l: f64) -> f64 {
        let width = self.elements[e].width();
        let s = (Vector3::from(self.layout.nodal(q, e + 1))
            - Vector3::from(self.layout.nodal(q, e)))
            / (width * l);
        match self.case.model.strain {
            Strain::Nonlinear => s.x + 0.5 * s.norm_squared(),
            Strain::Linear => s.x,
        }
    }

    /// `N = H + k eps + c eps'` at `xi` from the strain of element `e` [N], clamped with
    /// the tension-only law.
    fn element_tension(&self, y: &[f64], e: usize, xi: f64, ax: &AxialState) -> f64 {
        let (q, p) = y.split_at(self.layout.lifted_nq());
        self.element_tension_of(q, p, e, xi, ax)
    }

    /// The drum tension `N(0)` at `(q, p)` with `l`, `l'` of `ax` (the winch's load; its
    /// `l''` is not read).
    pub(super) fn drum_tension_of(&self, q: &[f64], p: &[f64], ax: &AxialState) -> f64 {
        self.element_tension_of(q, p, 0, 0.0, ax)
    }

    /// [`Self::element_tension`] from `q` and `p`.
    pub(super) fn element_tension_of(
        &self,
        q: &[f64],
        p: &[f64],
        e: usize,
        xi: f64,
        ax: &AxialState,
    ) -> f64 {
        let h = self.prestress(xi, ax.l);
        let mut n = h + self.axial_modulus(h) * self.element_strain(q, e, ax.l);
        if self.axial_damping == 0.0 && !self.slack {
            return n;
        }
        let (s, r) = self.element_gradients(e, ax, q, p);
        if self.axial_damping != 0.0 {
            n += self.axial_damping * damping::strain_rate(self.case.model.strain, &s, &r);
        }
        if self.slack {
            n.max(0.0)
        } else {
            n
        }
    }

    /// Is some part of some element slack (the tension at its lower end negative) in the state `y` at `t`?
    /// Always false for a cable that carries compression.
    pub(crate) fn any_slack(&self, t: f64, y: &[f64]) -> bool {
        self.slack_elements(t, y).next().is_some()
    }

    /// Is some part of element `e` slack (its lower end tension negative) in the state `y` at `t`?
    pub(crate) fn element_slack(&self, t: f64, y: &[f64], e: usize) -> bool {
        if !self.slack {
            return false;
        }
        let y = self.lifted_state(t, y);
        let (q, p) = y.split_at(self.layout.lifted_nq());
        let ax = self.axial(t, q, p);
        let (s, r) = self.element_gradients(e, &ax, q, p);
        self.element_switch(e, ax.l, &s, &r) < 0.0
    }

    /// The slack elements in the state `y` at `t` (none for a cable that carries
    /// compression).
    pub(crate) fn slack_elements<'a>(
        &'a self,
        t: f64,
        y: &'a [f64],
    ) -> impl Iterator<Item = usize> + 'a {
        let n = if self.slack {
            self.layout.elements()
        } else {
            0
        };
        let y = self.lifted_state(t, y);
        let (q, p) = y.split_at(self.layout.lifted_nq());
        let ax = self.axial(t, q, p);
        let slack: Vec<usize> = (0..n)
            .filter(|&e| {
                let (s, r) = self.element_gradients(e, &ax, q, p);
                self.element_switch(e, ax.l, &s, &r) < 0.0
            })
            .collect();
        slack.into_iter()
    }

    /// Total tension at `x / l(t) = xi` for the state `y = (q, p)` at time `t` [N].
    pub(crate) fn tension_at(&self, t: f64, y: &[f64], xi: f64) -> f64 {
        let xi = xi.clamp(0.0, 1.0);
        let y = &*self.lifted_state(t, y);
        let ax = self.axial_of_state(t, y);
        if self.anchor.is_some() && (xi == 0.0 || xi == 1.0) {
            return self.node_tension(t, y, if xi == 0.0 { 0 } else { self.layout.elements() });
        }
        // A point on an interior node (to round-off): the mean of both sides.
        if let Some(node) = self.grid.interior_node_at(xi) {
            return self.node_tension(t, y, node);
        }
        let (e, _) = self.grid.locate(xi);
        self.element_tension(y, e, xi, &ax)
    }

    /// Total tension at `node` (0 = drum, `n` = lower end) [N].
    pub(crate) fn node_tension(&self, t: f64, y: &[f64], node: usize) -> f64 {
        let n = self.layout.elements();
        let xi = self.grid.node(node);
        let y = &*self.lifted_state(t, y);
        let ax = self.axial_of_state(t, y);
        if self.anchor.is_some() && (node == 0 || node >= n) {
            return self.end_reaction(t, y, node.min(n));
        }
        match node {
            0 => self.element_tension(y, 0, 0.0, &ax),
            k if k >= n => self.element_tension(y, n - 1, 1.0, &ax),
            k => {
                0.5 * (self.element_tension(y, k - 1, xi, &ax)
                    + self.element_tension(y, k, xi, &ax))
            }
        }
    }
}

impl CableModel {
    /// The tension at an end of an anchored line (node 0, the fairlead, or `n`, the
    /// anchor) from the force balance of the end's half element (docs/model.md section
    /// 18.4): the element passes `N a` at its middle (`N` its mean tension, `a = e_x + s`),
    /// its half weight `W = |H(end) - Hbar|` hangs on the end, and at the anchor the
    /// seabed carries `N_s` of it, so the end's reaction is `|N a + W e_x|` at the top and
    /// `|N a - (W - N_s) e_x|` at the anchor. `H(end) + k eps` alone would credit the whole
    /// weight `w h l / 2` of the half element along the P line (vertical) to the tension,
    /// which is right only for a vertical line: for a chain at 50 m depth with 10 m
    /// elements, 2.5 % too high at the fairlead.
    fn end_reaction(&self, t: f64, y: &[f64], node: usize) -> f64 {
        self.end_force(t, y, node).norm()
    }

    /// The vector whose length [`Self::end_reaction`] is: `N a + W e_x` at the top,
    /// `N a - (W - N_s) e_x` at the anchor (`y` lifted).
    fn end_force(&self, t: f64, y: &[f64], node: usize) -> Vector3<f64> {
        let n = self.layout.elements();
        let ax = self.axial_of_state(t, y);
        let e = if node == 0 { 0 } else { n - 1 };
        let (q, p) = y.split_at(self.layout.lifted_nq());
        let (s, r) = self.element_gradients(e, &ax, q, p);
        let mut tension = self.element_total_tension(e, ax.l, &s, &r);
        if self.slack {
            tension = super::slack::positive_mean(tension, self.element_spread(e, ax.l)).0;
        }
        let (hbar, _) = self.prestress.element_means(e, ax.l);
        let a = Vector3::new(1.0 + s.x, s.y, s.z);
        let mut weight = (self.prestress(if node == 0 { 0.0 } else { 1.0 }, ax.l) - hbar).abs();
        if let Some(f) = &self.fluid {
            // Above the waterline the half element's weight lacks its buoyancy.
            let ek = self.kinematics(e, &ax, &self.vessel.at(t), q, p);
            weight += f.dry_load(&ek)[usize::from(node != 0)];
        }
        if node == 0 {
            tension * a + Vector3::new(weight, 0.0, 0.0)
        } else {
            let carried = self.end_contact(t, y);
            tension * a - Vector3::new(weight - carried, 0.0, 0.0)
        }
    }

    /// The anchor's load at `(t, y)`: the tension at the anchor [N] (the `N@1` column) and
    /// the uplift angle [rad] of the line leaving the anchor, above the horizontal
    /// (`atan2(F_x, |F_yz|)` of the end force `F` of [`Self::end_force`], which points from
    /// the line into the anchor: `x` is down). `None` unless the lower end is anchored.
    ///
    /// On a discrete line grounded at the anchor the end node carries its half element's
    /// lumped weight `w h l / 2` unless the anchor sits at the rope's static penetration
    /// below the seabed (then the seabed's spring carries it): a tension higher than the
    /// line's by `(w h l)^2 / (8 H)` and an angle `-atan(w h l / (2 H))` below the
    /// horizontal, both vanishing with the mesh (docs/model.md section 18.4).
    pub(crate) fn anchor_load(&self, t: f64, y: &[f64]) -> Option<(f64, f64)> {
        self.anchor.as_ref()?;
        let y = &*self.lifted_state(t, y);
        let f = self.end_force(t, y, self.layout.elements());
        Some((f.norm(), f.x.atan2(f.y.hypot(f.z))))
    }
}

/// Where an anchored line leaves the seabed ([`CableModel::touchdown`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touchdown {
    /// Arc length of the deformed line from the anchor to the touchdown point [m].
    pub arc: f64,
    /// The touchdown point, earth-fixed (`x` down, the sheave's mean position the origin) [m].
    pub position: [f64; 3],
    /// Length of line below the seabed's plane (in contact), anywhere along it [m].
    pub laid: f64,
}

impl CableModel {
    /// The touchdown point and the length laid on the seabed at `(t, y)` (`None` unless
    /// anchored with a seabed). The line is the discrete one: straight elements between the
    /// nodes' earth-fixed positions, so the penetration `d` (depth below the seabed's plane)
    /// is linear along each element. Walking up from the anchor, the touchdown point is
    /// where `d` first falls to zero (the anchor itself when the rope just above it is
    /// clear of the seabed), its arc length the deformed length walked; the laid length is
    /// the length with `d > 0` over the whole line (equal to the arc length while the
    /// grounded part is one stretch from the anchor). Against the continuous line both are
    /// within one element, and the rope's sinking by `w / k_c` moves the point where it
    /// crosses the seabed's plane by `sqrt(2 H / k_c)` (docs/model.md section 18.4).
    pub(crate) fn touchdown(&self, t: f64, y: &[f64]) -> Option<Touchdown> {
        let depth = self.seabed.as_ref()?.depth();
        self.anchor.as_ref()?;
        let nq = self.layout.nq();
        let q = self.lifted(t, super::anchor::Order::Displacement, &y[..nq.min(y.len())]);
        let ax = self.motion.at(t);
        let vs = self.vessel.at(t);
        let position = |k: usize| {
            vs.d + Vector3::new(self.grid.node(k) * ax.l, 0.0, 0.0)
                + Vector3::from(self.layout.nodal(&q, k))
        };
        let n = self.layout.elements();
        let mut lower = position(n);
        let (mut arc, mut laid) = (0.0, 0.0);
        let mut found: Option<Vector3<f64>> = None;
        for e in (0..n).rev() {
            let upper = position(e);
            let length = (upper - lower).norm();
            let (dl, du) = (lower.x - depth, upper.x - depth);
            // The fraction of the element (from its lower node) below the plane.
            let crossing = dl / (dl - du);
            laid += length
                * match (dl > 0.0, du > 0.0) {
                    (true, true) => 1.0,
                    (false, false) => 0.0,
                    (true, false) => crossing,
                    (false, true) => 1.0 - crossing,
                };
            if found.is_none() {
                if dl < 0.0 || (dl == 0.0 && du <= 0.0) {
                    found = Some(lower);
                } else if du <= 0.0 {
                    arc += crossing * length;
                    found = Some(lower + crossing * (upper - lower));
                } else {
                    arc += length;
                }
            }
            lower = upper;
        }
        let at = found.unwrap_or(lower);
        Some(Touchdown {
            arc,
            position: at.into(),
            laid,
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::config::fixtures::string_case;
    use crate::config::{Dimension, EndCondition, Motion, Shape, Strain, Tension};
    use crate::model::CableModel;

    /// A hanging cable with an end mass: `H = g (m + rho l (1 - xi))`.
    fn hanging(strain: Strain) -> crate::config::Case {
        let mut case = string_case();
        case.tension = Tension::Gravity;
        case.end.condition = EndCondition::Free;
        case.end.mass = 10.19;
        case.cable.length = 0.5;
        case.motion = Motion::Fixed;
        case.model.dimension = Dimension::Three;
        case.model.strain = strain;
        case.model.elements = 8;
        case.initial.v = Shape::Zero;
        case
    }

    #[test]
    fn at_rest_the_tension_is_the_static_tension() {
        for strain in [Strain::Nonlinear, Strain::Linear] {
            let case = hanging(strain);
            let model = CableModel::new(&case).unwrap();
            let y = model.initial_state();
            let (g, m, rho, l) = (case.gravity, case.end.mass, 1.0, 0.5);
            let at_drum = model.tension_at(0.0, &y, 0.0);
            assert_eq!(at_drum, g * (m + rho * l));
            assert_eq!(model.node_tension(0.0, &y, 0), at_drum);
            for xi in [0.25, 0.3, 1.0] {
                // H itself, to the round-off of `l (1 - xi)`.
                let h = g * (m + rho * l * (1.0 - xi));
                let n = model.tension_at(0.0, &y, xi);
                assert!((n - h).abs() <= 4.0 * f64::EPSILON * h, "{xi}: {n} vs {h}");
            }
        }
    }

    #[test]
    fn a_uniform_stretch_adds_k_eps() {
        // u = a x (a uniform axial stretch) on every node: s = (a, 0, 0) on every element,
        // eps = a + a^2/2 (non-linear) or a (linear), N = H + k(H) eps everywhere.
        let a = 1e-3;
        for (strain, eps) in [(Strain::Nonlinear, a + 0.5 * a * a), (Strain::Linear, a)] {
            let case = hanging(strain);
            let model = CableModel::new(&case).unwrap();
            let mut y = vec![0.0; 2 * model.layout().nq()];
            let n = model.layout().elements();
            for node in 1..=n {
                let i = model.layout().dof(node, 0).unwrap();
                y[i] = a * case.cable.length * node as f64 / n as f64;
            }
            for xi in [0.0, 0.1, 0.5, 0.77, 1.0] {
                let h = model.prestress(xi, case.cable.length);
                let expect = h + model.axial_modulus(h) * eps;
                let got = model.tension_at(0.0, &y, xi);
                // The gradient (q_b - q_a)/(h l) of an exactly linear field: round-off
                // relative to k eps ~ 10 N, a few ulps of the nodal values.
                assert!(
                    (got - expect).abs() <= 1e-9 * expect,
                    "{strain:?} xi {xi}: {got} vs {expect}"
                );
            }
        }
    }

    #[test]
    fn interior_nodes_average_the_two_sides() {
        let case = hanging(Strain::Linear);
        let model = CableModel::new(&case).unwrap();
        let mut y = vec![0.0; 2 * model.layout().nq()];
        // Only node 4 moves axially: element 3 stretches by d, element 4 shortens by d.
        let d = 1e-4;
        y[model.layout().dof(4, 0).unwrap()] = d;
        let (l, n) = (case.cable.length, 8.0);
        let eps = d / (l / n);
        let xi = 0.5;
        let h = model.prestress(xi, l);
        let k = model.axial_modulus(h);
        assert!((model.node_tension(0.0, &y, 4) - h).abs() <= 1e-12 * h);
        let inside = model.tension_at(0.0, &y, 0.45);
        let h45 = model.prestress(0.45, l);
        assert!((inside - (h45 + model.axial_modulus(h45) * eps)).abs() <= 1e-9 * inside);
        assert!((model.tension_at(0.0, &y, xi) - h).abs() <= 1e-12 * h);
        assert!(k > 0.0);
    }
}
