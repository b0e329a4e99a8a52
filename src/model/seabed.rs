//! Contact with a flat seabed: the penalty spring-damper, the regularised Coulomb friction and the
//! switching functions of the end body and the cable's nodes (docs/model.md section 16).

use super::layout::Layout;
use super::motion::AxialState;
use super::vessel::VesselState;
use crate::config::Seabed;
use nalgebra::{Matrix3, Vector3};

/// The force law at one kind of contact point.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PointLaw {
    /// Stiffness per unit weight (the body's `K`; the cable's per metre, times `l w_j`).
    stiffness: f64,
    /// `c / K` [s]: the damper's time constant.
    tau: f64,
}

/// The seabed and its contact laws for one model.
#[derive(Debug, Clone, PartialEq)]
pub struct SeabedContact {
    depth: f64,
    body: PointLaw,
    cable: PointLaw,
    friction: f64,
    friction_speed: f64,
    /// `w_j`: node `j`'s share of the mesh in `xi` (nodes `0..=n`).
    share: Vec<f64>,
    /// Element widths in `xi`.
    widths: Vec<f64>,
    /// The nodes' `xi` (uniform or graded mesh, [`super::grid`]).
    nodes: Vec<f64>,
}

/// Where [`SeabedContact::add_jacobian`] puts a 3x3 block: `(is_k, row_node, col_node,
/// block)`, into `K` when `is_k`, else into `C`.
pub(crate) type Scatter<'a> = dyn FnMut(bool, usize, usize, &Matrix3<f64>) + 'a;

/// The state the contact laws are evaluated at.
#[derive(Debug, Clone, Copy)]
pub(crate) struct At<'a> {
    /// Where each unknown lives.
    pub layout: &'a Layout,
    /// `l`, `l'`, `l''`.
    pub ax: AxialState,
    /// The sheave's `D`, `D'`, `D''`.
    pub vs: VesselState,
    /// Displacements.
    pub q: &'a [f64],
    /// Rates.
    pub p: &'a [f64],
}

/// Where a contact point is and how fast its material moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PointKinematics {
    /// Penetration `d` [m] (positive below the seabed).
    pub penetration: f64,
    /// Material velocity `V` [m/s], earth-fixed axes.
    pub velocity: Vector3<f64>,
}

/// The seabed's load on a contact point in contact and its derivatives, as they enter
/// `R_p = M p' + h`: `h += r` with `r = -(external force)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PointReaction {
    /// The normal force `N >= 0` [N] (upwards, along `-e_x`).
    pub normal: f64,
    /// `r = (N, mu N phi_y, mu N phi_z)`.
    pub r: Vector3<f64>,
    /// `dr/dd`.
    pub dr_dpenetration: Vector3<f64>,
    /// `dr/dV`.
    pub dr_dvelocity: Matrix3<f64>,
}

impl SeabedContact {
    /// The contact of a case's seabed; `body_mass` is the end's inertia (end mass plus added
    /// mass), `cable_mass` the cable's per length (plus its added mass) [kg, kg/m];
    /// `nodes` the nodes' `xi` and `widths` the elements'.
    pub fn new(
        seabed: &Seabed,
        nodes: Vec<f64>,
        widths: Vec<f64>,
        body_mass: f64,
        cable_mass: f64,
    ) -> Self {
        let n = widths.len();
        let mut share = vec![0.0; n + 1];
        for (e, w) in widths.iter().enumerate() {
            share[e] += 0.5 * w;
            share[e + 1] += 0.5 * w;
        }
        let tau = |zeta: f64, mass: f64, k: f64| 2.0 * zeta * (mass / k).sqrt();
        Self {
            depth: seabed.depth,
            body: PointLaw {
                stiffness: seabed.body_stiffness,
                tau: tau(seabed.body_damping, body_mass, seabed.body_stiffness),
            },
            cable: PointLaw {
                stiffness: seabed.cable_stiffness,
                tau: tau(seabed.cable_damping, cable_mass, seabed.cable_stiffness),
            },
            friction: seabed.friction,
            friction_speed: seabed.friction_speed,
            share,
            widths,
            nodes,
        }
    }

    /// Number of switching functions: the body's (index 0), then one per cable node
    /// `1..=n` (index `j` for node `j`).
    pub fn count(&self) -> usize {
        self.widths.len() + 1
    }

    /// Earth-fixed depth of the seabed [m].
    pub(crate) fn depth(&self) -> f64 {
        self.depth
    }

    /// The switching functions `g = -min(d, d + tau V_x)` (docs/model.md section 16.3) into
    /// `g` (length [`Self::count`]).
    pub(crate) fn fill(&self, at: &At, g: &mut [f64]) {
        let n = self.widths.len();
        for node in 1..=n {
            if node == n && at.layout.anchored() {
                // The anchored node is held: its contact changes nothing, and its switching
                // function would be a constant (often exactly zero, an anchor on the bed),
                // which a root finder must not be handed.
                g[n] = 1.0;
                g[0] = 1.0;
                continue;
            }
            let k = self.kinematics(at, node);
            g[node] = switch(&k, self.cable.tau);
            if node == n {
                g[0] = switch(&k, self.body.tau);
            }
        }
    }

    /// Kinematics of node `node >= 1` (docs/model.md section 16.1).
    pub(crate) fn kinematics(&self, at: &At, node: usize) -> PointKinematics {
        let (layout, ax) = (at.layout, &at.ax);
        let n = self.widths.len();
        let xi = self.nodes[node];
        let qj = Vector3::from(layout.nodal(at.q, node));
        let mut velocity =
            at.vs.dd + Vector3::new(ax.dl, 0.0, 0.0) + Vector3::from(layout.nodal(at.p, node));
        if node < n {
            let beta = ax.dl * (1.0 - xi) / ax.l;
            if beta != 0.0 {
                let before =
                    (qj - Vector3::from(layout.nodal(at.q, node - 1))) / self.widths[node - 1];
                let after = (Vector3::from(layout.nodal(at.q, node + 1)) - qj) / self.widths[node];
                velocity += 0.5 * beta * (before + after);
            }
        }
        PointKinematics {
            penetration: at.vs.d.x + xi * ax.l + qj.x - self.depth,
            velocity,
        }
    }

    /// The nodes below the seabed (the only ones that can be in contact), with their
    /// kinematics and their reactions: the cable's, and at the end node the body's.
    fn below<'s>(
        &'s self,
        at: &'s At,
    ) -> impl Iterator<Item = (usize, PointKinematics, [Option<PointReaction>; 2])> + 's {
        let n = self.widths.len();
        (1..=n).filter_map(move |node| {
            let k = self.kinematics(at, node);
            if k.penetration <= 0.0 {
                return None;
            }
            let cable = PointLaw {
                stiffness: self.cable.stiffness * at.ax.l * self.share[node],
                tau: self.cable.tau,
            };
            let body = if node == n && !at.layout.anchored() {
                self.reaction(&self.body, &k)
            } else {
                None
            };
            Some((node, k, [self.reaction(&cable, &k), body]))
        })
    }

    /// The penalty spring-damper and the regularised friction at one point.
    fn reaction(&self, law: &PointLaw, k: &PointKinematics) -> Option<PointReaction> {
        if switch(k, law.tau) >= 0.0 {
            return None;
        }
        let stretch = k.penetration + law.tau * k.velocity.x;
        let normal = law.stiffness * stretch;
        let vt = Vector3::new(0.0, k.velocity.y, k.velocity.z);
        let root = (vt.norm_squared() + self.friction_speed * self.friction_speed).sqrt();
        // phi = V_t / root and d(phi)/dV_t = (I - phi phi^T) / root on the (y, z) block.
        let phi = vt / root;
        let mu = self.friction;
        let mut dphi = (Matrix3::identity() - phi * phi.transpose()) / root;
        dphi.row_mut(0).fill(0.0);
        dphi.column_mut(0).fill(0.0);
        let direction = Vector3::new(1.0, mu * phi.y, mu * phi.z);
        let dr_dpenetration = law.stiffness * direction;
        let mut dr_dvelocity = (mu * normal) * dphi;
        for row in 0..3 {
            dr_dvelocity[(row, 0)] += dr_dpenetration[row] * law.tau;
        }
        Some(PointReaction {
            normal,
            r: normal * direction,
            dr_dpenetration,
            dr_dvelocity,
        })
    }

    /// Add the seabed's loads to `h` (nodes `1..=n`, free components only).
    pub(crate) fn add_forces(&self, at: &At, h: &mut [f64]) {
        for (node, _, reactions) in self.below(at) {
            let r: Vector3<f64> = reactions.iter().flatten().map(|r| r.r).sum();
            for c in 0..3 {
                if let Some(i) = at.layout.dof(node, c) {
                    h[i] += r[c];
                }
            }
        }
    }

    /// The seabed's `C = dh/dp` and `K = dh/dq` blocks, handed to `scatter(is_k, row_node,
    /// col_node, block)`.
    pub(crate) fn add_jacobian(&self, at: &At, scatter: &mut Scatter) {
        let n = self.widths.len();
        for (node, _, reactions) in self.below(at) {
            if reactions.iter().all(Option::is_none) {
                continue;
            }
            let dr_dd: Vector3<f64> = reactions.iter().flatten().map(|r| r.dr_dpenetration).sum();
            let dr_dv: Matrix3<f64> = reactions.iter().flatten().map(|r| r.dr_dvelocity).sum();
            // d = ... + u_j; V = ... + p_j + beta (s_before + s_after) / 2.
            let mut own = Matrix3::zeros();
            own.set_column(0, &dr_dd);
            scatter(false, node, node, &dr_dv);
            let beta = at.ax.dl * (1.0 - self.nodes[node]) / at.ax.l;
            if node < n && beta != 0.0 {
                let (wb, wa) = (self.widths[node - 1], self.widths[node]);
                own += dr_dv * (0.5 * beta * (1.0 / wb - 1.0 / wa));
                scatter(true, node, node - 1, &(dr_dv * (-0.5 * beta / wb)));
                scatter(true, node, node + 1, &(dr_dv * (0.5 * beta / wa)));
            }
            scatter(true, node, node, &own);
        }
    }

    /// `d h / dl` and `d h / dl'` of the seabed's loads into `g_l`, `g_dl` (added; the
    /// winch's border, docs/model.md 19.1): the penetration grows by `xi` per metre of `l`,
    /// the velocity's `l' e_x + beta s` by `-(beta / l) s` per metre and `e_x + ((1 - xi) /
    /// l) s` per m/s, and the cable's spring `K l w_j` (its reaction) as `l`.
    pub(crate) fn add_length_rates(&self, at: &At, g_l: &mut [f64], g_dl: &mut [f64]) {
        let n = self.widths.len();
        for (node, _, reactions) in self.below(at) {
            if reactions.iter().all(Option::is_none) {
                continue;
            }
            let xi = self.nodes[node];
            let (l, dl) = (at.ax.l, at.ax.dl);
            let slope = if node < n {
                let qj = Vector3::from(at.layout.nodal(at.q, node));
                let before =
                    (qj - Vector3::from(at.layout.nodal(at.q, node - 1))) / self.widths[node - 1];
                let after =
                    (Vector3::from(at.layout.nodal(at.q, node + 1)) - qj) / self.widths[node];
                0.5 * (before + after)
            } else {
                Vector3::zeros()
            };
            let beta = dl * (1.0 - xi) / l;
            let dv_l = slope * (-beta / l);
            let dv_dl = Vector3::x() + slope * ((1.0 - xi) / l);
            let mut rl = Vector3::zeros();
            let mut rv = Vector3::zeros();
            for r in reactions.iter().flatten() {
                rl += r.dr_dpenetration * xi + r.dr_dvelocity * dv_l;
                rv += r.dr_dvelocity * dv_dl;
            }
            if let [Some(cable), _] = &reactions {
                rl += cable.r / l;
            }
            for c in 0..3 {
                if let Some(i) = at.layout.dof(node, c) {
                    g_l[i] += rl[c];
                    g_dl[i] += rv[c];
                }
            }
        }
    }

    /// The seabed's elastic energy `sum K d^2 / 2` over the points in contact [J]
    /// (`dr/dd . e_x = K`).
    pub(crate) fn energy(&self, at: &At) -> f64 {
        self.below(at)
            .map(|(_, k, reactions)| {
                let stiffness: f64 = reactions
                    .iter()
                    .flatten()
                    .map(|r| r.dr_dpenetration.x)
                    .sum();
                0.5 * stiffness * k.penetration * k.penetration
            })
            .sum()
    }

    /// The seabed's normal force on the end node [N] (0 when clear of the seabed): the
    /// body's and that of the half element of cable lumped there, which rests on the
    /// seabed with it at the same penetration. Reporting the body's law alone would split
    /// the node's load between the two springs in the ratio of their stiffnesses (a 10 m
    /// element's `k_c l h / 2` is a quarter of a soft seabed's `k_b`): at rest the sum is
    /// the body's submerged weight plus that half element's.
    pub(crate) fn body_normal(&self, at: &At) -> f64 {
        let n = self.widths.len();
        self.below(at)
            .filter(|(node, _, _)| *node == n)
            .flat_map(|(_, _, reactions)| reactions)
            .flatten()
            .map(|r| r.normal)
            .sum()
    }

    /// The cable resting on the seabed: its length (nodes in contact, each with its share
    /// of the cable) and the largest horizontal distance of those nodes from the body [m].
    pub(crate) fn laid(&self, at: &At) -> (f64, f64) {
        let end = at.layout.nodal(at.q, self.widths.len());
        let (mut length, mut extent) = (0.0, 0.0_f64);
        for (node, _, [cable, _]) in self.below(at) {
            if cable.is_some() {
                length += at.ax.l * self.share[node];
                let d = at.layout.nodal(at.q, node);
                extent = extent.max((d[1] - end[1]).hypot(d[2] - end[2]));
            }
        }
        (length, extent)
    }
}

/// `g = -min(d, d + tau V_x)`: negative exactly when the point is in contact.
#[inline]
fn switch(k: &PointKinematics, tau: f64) -> f64 {
    -(k.penetration.min(k.penetration + tau * k.velocity.x))
}
