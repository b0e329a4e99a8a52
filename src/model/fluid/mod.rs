//! Fluid forces on one element (docs/model.md section 9; the paper's section 2.2.1 and
//! Appendix), with their exact Jacobians.
//!
//! Per unit length of P, with `m_a = C_M rho_f pi d^2 / 4` and `c_d = rho_f d / 2`:
//!
//! - unit tangent `t = a / |a|`, `a = e_x + d_x = e_x + d_xi / l` (constant over a linear
//!   element), projection `P = I - t t^T`;
//! - particle velocity `V = l' e_x + d_t|xi + beta d_xi`, `beta = l' (1 - xi) / l`
//!   ([`ElementKinematics::velocity`]); relative velocity `V_r = U_c(x = xi l) - V`;
//! - `v_T = (V_r . t) t`, `v_N = V_r - v_T = P V_r`;
//! - drag `f_D = C_N c_d |v_N| v_N + C_T c_d |v_T| v_T`, the coefficients constant or
//!   Webster's laws of `Re = rho_f d |v| / mu` ([`webster`]);
//! - added mass `f_AM = m_a a_N`, `a_N = -P A` (steady current: the fluid's own
//!   acceleration `U_c . grad U_c` vanishes for a horizontal current that varies with depth
//!   only, so the relative acceleration is minus the particle's).
//!
//! **The particle acceleration in the `xi` frame.** With `D = d/dt|xi + beta d/dxi` and
//! `V = l' e_x + D d`:
//! `A = D V = l'' e_x + D^2 d`, and
//! `D^2 d = d_tt + 2 beta d_xi,t + (beta_t + beta beta_xi) d_xi + beta^2 d_xixi`, where
//! `beta_t = (1 - xi)(l''/l - l'^2/l^2)` and `beta beta_xi = -(1 - xi) l'^2 / l^2`, so
//! `A = l'' e_x + d_tt + 2 beta d_xi,t + (1 - xi)(l''/l - 2 l'^2/l^2) d_xi + beta^2 d_xixi`.
//! (Check at fixed `x`: `c = l'`, `d_x = d_xi / l`, this is docs/model.md section 2.3's
//! `c' e_x + d_tt + 2c d_xt + c^2 d_xx + c' d_x` rewritten with `d/dt|x = d/dt|xi -
//! xi (l'/l) d/dxi`.) Inside a linear element `d_xixi = 0`, so the last term is dropped
//! for the added mass: the element sees its nodes' accelerations and the transport terms
//! only (and, with vessel motion, the sheave's `D''` in `A` and `D'` in `V`: section 5.4) (the neglected part is the curvature term `c^2 d_xx`, second order in `c` over the
//! wave speed). Written `A = N p' + B` with
//! `B = l'' e_x + 2 beta (p_b - p_a)/h + gamma d_xi`, `gamma = (1 - xi)(l''/l - 2 l'^2/l^2)`.
//!
//! **Generalised forces.** `Q_i = Int f N_i l dxi` enters `R_p = M p' + h` as `-Q`, so the
//! element's contribution is `r_i = Int N_i (m_a P A - f_D) l dxi`: the inertia block
//! `M_f[i][j] = m_a l P Int N_i N_j dxi` (state-dependent through `t`) multiplies `p'`,
//! and [`FluidModel::element_forces`] returns the rest, `Int N_i (m_a P B - f_D) l dxi`.
//!
//! **Quadrature.** Three Gauss points per element ([`GAUSS3`], exact to degree 5). `P` is
//! constant on an element and `B`, `V` are linear in `xi`, so the added-mass terms (degree
//! 2 with `N_i`) and the entrained fluid's kinetic energy (degree 2) are integrated exactly
//! for a uniform current. The drag integrand `|v| v` is smooth where `v` does not vanish
//! (Gauss-3 error `O(h^6)` per unit length) and `C^1` where a velocity component changes
//! sign inside the element (error `O(h^3)` on that element): both are below the `O(h^2)`
//! error of linear elements. The Jacobian is the exact derivative of this same quadrature.
//!
//! **Buoyancy** enters the static tension only (`prestress.rs`: the submerged weights with
//! `fluid.buoyancy`, the paper's in-air ones without): the static configuration P is an
//! equilibrium under gravity, buoyancy and the static tension together, so only dynamic
//! loads enter here.

pub mod current;
pub mod webster;

use super::element::{ElementKinematics, GAUSS3};
use crate::config::{Coefficients, Fluid};
use current::CurrentField;
use nalgebra::{Matrix3, Vector3};
use webster::Coefficient;

/// Element-level fluid force law.
#[derive(Debug, Clone, PartialEq)]
pub struct FluidModel {
    /// The water (`[fluid]`).
    pub fluid: Fluid,
    /// The cable's diameter `d` [m].
    pub diameter: f64,
    /// `m_a = C_M rho_f pi d^2 / 4` [kg/m].
    pub added_mass: f64,
    /// `c_d = rho_f d / 2` [kg/m^2]: drag per unit length is `C c_d |v| v`.
    pub drag_factor: f64,
    /// `rho_f d / mu` [s/m]: `Re = reynolds_per_speed * |v|`.
    pub reynolds_per_speed: f64,
    /// The current field `U_c(x)`.
    pub current: CurrentField,
}

/// Per node pair `[i][j]` 3x3 blocks of one element.
pub type ElementBlocks = [[Matrix3<f64>; 2]; 2];

/// Which drag component a coefficient belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Component {
    Normal,
    Tangential,
}

/// The tangent of one element and its derivative (constant over a linear element).
struct Tangent {
    /// `d_xi`.
    s: Vector3<f64>,
    t: Vector3<f64>,
    /// `I - t t^T`.
    proj: Matrix3<f64>,
    /// `dt/d(d_xi) = P / (|a| l)`.
    dt_ds: Matrix3<f64>,
}

impl Tangent {
    #[inline]
    fn of(ek: &ElementKinematics) -> Self {
        let s = ek.d_xi();
        let a = Vector3::x() + s / ek.l;
        let norm = a.norm();
        let t = a / norm;
        let proj = Matrix3::identity() - t * t.transpose();
        Self {
            s,
            t,
            proj,
            dt_ds: proj / (norm * ek.l),
        }
    }
}

/// What every quadrature point needs: shape functions, weight `w h l`, `beta`, `gamma`
/// and the relative velocity.
struct Point {
    n: [f64; 2],
    weight: f64,
    beta: f64,
    gamma: f64,
    vr: Vector3<f64>,
}

impl FluidModel {
    /// The force law of a cable of diameter `d` [m] in `fluid`.
    pub fn new(fluid: &Fluid, diameter: f64) -> Self {
        let c_m = match fluid.coefficients {
            Coefficients::Webster => webster::ADDED_MASS,
            Coefficients::Constant { added_mass, .. } => added_mass,
        };
        Self {
            fluid: fluid.clone(),
            diameter,
            added_mass: c_m * fluid.density * std::f64::consts::PI * diameter * diameter / 4.0,
            drag_factor: fluid.density * diameter / 2.0,
            reynolds_per_speed: fluid.density * diameter / fluid.viscosity,
            current: CurrentField::new(&fluid.current),
        }
    }

    #[inline]
    fn coefficient(&self, component: Component, re: f64) -> Coefficient {
        match (self.fluid.coefficients, component) {
            (Coefficients::Webster, Component::Normal) => webster::normal(re),
            (Coefficients::Webster, Component::Tangential) => webster::tangential(re),
            (Coefficients::Constant { normal, .. }, Component::Normal) => Coefficient {
                value: normal,
                slope: 0.0,
            },
            (Coefficients::Constant { tangential, .. }, Component::Tangential) => Coefficient {
                value: tangential,
                slope: 0.0,
            },
        }
    }

    /// Drag `g(v) = C(Re) c_d |v| v` of one component and `dg/dv`.
    ///
    /// `dg/dv = c_d [C |v| I + (C + Re dC/dRe) v v^T / |v|]`. Both vanish like `|v|` at
    /// `v = 0` (`C` is bounded there: `C_N = 0`, `C_T` held), so `g` is `C^1` with zero
    /// derivative at rest, which is what is returned there.
    #[inline]
    fn drag(&self, v: &Vector3<f64>, component: Component) -> (Vector3<f64>, Matrix3<f64>) {
        let speed = v.norm();
        if speed == 0.0 {
            return (Vector3::zeros(), Matrix3::zeros());
        }
        let re = self.reynolds_per_speed * speed;
        let c = self.coefficient(component, re);
        let force = (self.drag_factor * c.value * speed) * v;
        let jac = Matrix3::from_diagonal_element(self.drag_factor * c.value * speed)
            + (self.drag_factor * (c.value + re * c.slope) / speed) * v * v.transpose();
        (force, jac)
    }

    /// Quadrature point `tau` of the element.
    #[inline]
    fn point(&self, ek: &ElementKinematics, tau: f64, w: f64) -> Point {
        let xi = ek.xi(tau);
        Point {
            n: ElementKinematics::shape(tau),
            weight: w * ek.width() * ek.l,
            beta: ek.beta(tau),
            gamma: (1.0 - xi) * (ek.ddl / ek.l - 2.0 * ek.dl * ek.dl / (ek.l * ek.l)),
            vr: self.current.at(xi * ek.l) - ek.velocity(tau),
        }
    }

    /// `B = D'' + l'' e_x + 2 beta d_xi,t + gamma d_xi`: the acceleration without `N p'`.
    #[inline]
    fn transport_acceleration(ek: &ElementKinematics, g: &Tangent, pt: &Point) -> Vector3<f64> {
        let dp = (ek.p[1] - ek.p[0]) / ek.width();
        ek.frame_acceleration
            + Vector3::new(ek.ddl, 0.0, 0.0)
            + (2.0 * pt.beta) * dp
            + pt.gamma * g.s
    }

    /// Contribution to `R_p` of the element's nodes, everything except `M_f p'`
    /// (i.e. `-Q_drag` plus the added-mass terms that do not multiply `p'`).
    ///
    /// The hot loop of a fluid case: everything constant over the element is computed once,
    /// and the projections use `a a^T / |a|^2` (`= t t^T`) so that no square root or
    /// projector matrix is needed for the tangent.
    pub fn element_forces(&self, ek: &ElementKinematics) -> [Vector3<f64>; 2] {
        let h = ek.width();
        let s = ek.d_xi();
        let a = Vector3::x() + s / ek.l;
        let inv_a2 = 1.0 / a.norm_squared();
        let dp = (ek.p[1] - ek.p[0]) / h;
        let rate = ek.dl / ek.l;
        let gamma_rate = ek.ddl / ek.l - 2.0 * ek.dl * ek.dl / (ek.l * ek.l);
        let mut r = [Vector3::zeros(); 2];
        for (tau, w) in GAUSS3 {
            let xi = ek.xi(tau);
            let [na, nb] = ElementKinematics::shape(tau);
            let beta = rate * (1.0 - xi);
            let v = ek.frame_velocity
                + Vector3::new(ek.dl, 0.0, 0.0)
                + na * ek.p[0]
                + nb * ek.p[1]
                + beta * s;
            let vr = self.current.at(xi * ek.l) - v;
            // B = D'' + l'' e_x + 2 beta d_xi,t + gamma d_xi (see the module notes).
            let b = ek.frame_acceleration
                + Vector3::new(ek.ddl, 0.0, 0.0)
                + (2.0 * beta) * dp
                + ((1.0 - xi) * gamma_rate) * s;
            let pb = b - a * (a.dot(&b) * inv_a2);
            let vt = a * (a.dot(&vr) * inv_a2);
            let vn = vr - vt;
            let drag =
                self.drag(&vn, Component::Normal).0 + self.drag(&vt, Component::Tangential).0;
            let load = self.added_mass * pb - drag;
            let weight = w * h * ek.l;
            r[0] += (weight * na) * load;
            r[1] += (weight * nb) * load;
        }
        r
    }

    /// Added-mass inertia `M_f[i][j] = m_a l P Int N_i N_j dxi` (exact: `P` is constant),
    /// with `P = I - a a^T / |a|^2`.
    pub fn element_mass(&self, ek: &ElementKinematics) -> ElementBlocks {
        let a = Vector3::x() + ek.d_xi() / ek.l;
        let c = self.added_mass * ek.l * ek.width();
        let block = Matrix3::from_diagonal_element(c) - a * a.transpose() * (c / a.norm_squared());
        [[block / 3.0, block / 6.0], [block / 6.0, block / 3.0]]
    }

    /// `(dR_p/dp, dR_p/dq)` blocks of the fluid terms, including `d(M_f p')/dq`.
    ///
    /// With `r_i = Int N_i (m_a P A - f_D) l dxi` and `s = d_xi = (q_b - q_a)/h`:
    /// - drag: `f_D = g_N(P V_r) + g_T(t t^T V_r)`, `dV_r/dp_j = -N_j I`,
    ///   `dV_r/ds = -beta I`, so `df/dp_j = -N_j D_r` and `df/ds = -beta D_r + D_t dt/ds`,
    ///   `D_r = G_N P + G_T t t^T`, `D_t = (G_T - G_N)((t.V_r) I + t V_r^T)`;
    /// - added mass: `d(P A)/ds = -((t.A) I + t A^T) dt/ds + gamma P`,
    ///   `d(P A)/dp_j = P (-+ 2 beta / h)`.
    pub fn element_jacobian(
        &self,
        ek: &ElementKinematics,
        pdot: &[Vector3<f64>; 2],
    ) -> (ElementBlocks, ElementBlocks) {
        let g = Tangent::of(ek);
        let h = ek.width();
        let tt = g.t * g.t.transpose();
        let sign = [-1.0, 1.0]; // d s / d q_j = sign_j / h
        let mut bc = [[Matrix3::zeros(); 2]; 2];
        let mut bk = [[Matrix3::zeros(); 2]; 2];
        for (tau, w) in GAUSS3 {
            let pt = self.point(ek, tau, w);
            let vt = g.t * g.t.dot(&pt.vr);
            let vn = pt.vr - vt;
            let gn = self.drag(&vn, Component::Normal).1;
            let gt = self.drag(&vt, Component::Tangential).1;
            let d_r = gn * g.proj + gt * tt;
            let d_t = (gt - gn)
                * (Matrix3::from_diagonal_element(g.t.dot(&pt.vr)) + g.t * pt.vr.transpose());
            let df_ds = -pt.beta * d_r + d_t * g.dt_ds;
            let a =
                Self::transport_acceleration(ek, &g, &pt) + pt.n[0] * pdot[0] + pt.n[1] * pdot[1];
            let dpa_ds = -(Matrix3::from_diagonal_element(g.t.dot(&a)) + g.t * a.transpose())
                * g.dt_ds
                + pt.gamma * g.proj;
            let dload_ds = self.added_mass * dpa_ds - df_ds;
            let dload_ddp = g.proj * (self.added_mass * 2.0 * pt.beta / h);
            for i in 0..2 {
                let wi = pt.weight * pt.n[i];
                for j in 0..2 {
                    bc[i][j] += wi * (pt.n[j] * d_r + sign[j] * dload_ddp);
                    bk[i][j] += (wi * sign[j] / h) * dload_ds;
                }
            }
        }
        (bc, bk)
    }

    /// Kinetic energy of the entrained (added) fluid of one element,
    /// `Int m_a |v_N|^2 / 2 l dxi`: the normal relative velocity, i.e. the fluid's motion
    /// in the frame of the current (exact for a uniform current, degree 2 in `xi`).
    pub fn element_kinetic_energy(&self, ek: &ElementKinematics) -> f64 {
        let g = Tangent::of(ek);
        GAUSS3
            .iter()
            .map(|&(tau, w)| {
                let pt = self.point(ek, tau, w);
                0.5 * pt.weight * self.added_mass * (g.proj * pt.vr).norm_squared()
            })
            .sum()
    }
}
