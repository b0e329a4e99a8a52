//! The fluid forces on one element (drag, added mass, the waterline) with their exact Jacobians
//! (docs/model.md section 9; docs/fluid.md).

pub(crate) mod current;
mod length_rates;
pub(crate) mod webster;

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
    /// `m_a = C_M rho_f pi d^2 / 4` [kg/m]: the normal added mass.
    pub added_mass: f64,
    /// `m_t = C_MT rho_f pi d^2 / 4` [kg/m]: the axial (tangential) added mass.
    pub axial_added_mass: f64,
    /// `c_d = rho_f d / 2` [kg/m^2]: drag per unit length is `C c_d |v| v`.
    pub drag_factor: f64,
    /// `rho_f d / mu` [s/m]: `Re = reynolds_per_speed * |v|`.
    pub reynolds_per_speed: f64,
    /// The current field `U_c(x)`.
    pub current: CurrentField,
    /// `fluid.surface`: the water surface's earth-fixed depth [m] (`None`: all in water).
    pub surface: Option<f64>,
    /// The load per length of P on the cable above the surface [N/m]: the buoyancy
    /// `g rho_f pi d^2 / 4` the static tension counted (0 unless the gravity tension with
    /// `fluid.buoyancy`).
    pub dry_weight: f64,
}

/// The part of an element in the water, `[lo, hi]` in its local coordinate `tau`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Wet {
    lo: f64,
    hi: f64,
    /// `d lo / d tau_c` and `d hi / d tau_c`: one of them is 1 on an element that crosses
    /// the surface at `tau_c`, both are 0 otherwise.
    dlo: f64,
    dhi: f64,
    /// `tau_c`, where the element crosses the surface.
    tau_c: f64,
    /// `d tau_c / d u_a` and `d tau_c / d u_b` (the nodes' axial displacements).
    dtau: [f64; 2],
}

impl Wet {
    /// The whole element.
    const ALL: Wet = Wet {
        lo: 0.0,
        hi: 1.0,
        dlo: 0.0,
        dhi: 0.0,
        tau_c: 0.0,
        dtau: [0.0; 2],
    };

    /// Does the element cross the surface?
    fn crosses(&self) -> bool {
        self.dlo != 0.0 || self.dhi != 0.0
    }

    /// The three Gauss points mapped onto `[lo, hi]`: `(sigma, tau, weight)` with `sigma`
    /// the point on `[0, 1]` (on the whole element `tau = sigma` and the weights are
    /// [`GAUSS3`]'s, exactly).
    fn points(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        let span = self.hi - self.lo;
        GAUSS3
            .iter()
            .map(move |&(sigma, w)| (sigma, self.lo + span * sigma, w * span))
    }

    /// `Int N_i N_j dtau` over `[lo, hi]`: `(aa, ab, bb)`.
    fn mass_integrals(&self) -> (f64, f64, f64) {
        let f = |t: f64| {
            (
                -(1.0 - t).powi(3) / 3.0,
                t * t / 2.0 - t * t * t / 3.0,
                t.powi(3) / 3.0,
            )
        };
        let (a1, b1, c1) = f(self.hi);
        let (a0, b0, c0) = f(self.lo);
        (a1 - a0, b1 - b0, c1 - c0)
    }
}

/// The drag at a quadrature point and its derivatives ([`FluidModel::point_drag`]).
struct PointDrag {
    /// `f_D`.
    force: Vector3<f64>,
    /// `df_D/dV_r`.
    d_r: Matrix3<f64>,
    /// `df_D/dt`.
    d_t: Matrix3<f64>,
}

/// Per node pair `[i][j]` 3x3 blocks of one element.
pub(crate) type ElementBlocks = [[Matrix3<f64>; 2]; 2];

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
    /// The added-mass operator `M_a = m_a P + m_t t t^T` [kg/m].
    inertia: Matrix3<f64>,
}

impl Tangent {
    #[inline]
    fn of(ek: &ElementKinematics, added_mass: f64, axial_added_mass: f64) -> Self {
        let s = ek.d_xi();
        let a = Vector3::x() + s / ek.l;
        let norm = a.norm();
        let t = a / norm;
        let tt = t * t.transpose();
        let proj = Matrix3::identity() - tt;
        Self {
            s,
            t,
            proj,
            dt_ds: proj / (norm * ek.l),
            inertia: proj * added_mass + tt * axial_added_mass,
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

/// [`FluidModel::element_power`]'s terms [W, N].
#[cfg(test)] // used only by the energy balance, a test
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ElementPower {
    /// `Int f_D . V l dxi` (<= 0 in still water).
    pub drag: f64,
    /// `Int -M_a A . V l dxi`.
    pub added_mass: f64,
    /// `Int f . dV/dl' l dxi`, the fluid's generalised force on `l`.
    pub on_length: f64,
    /// `Int f l dxi`, the fluid's generalised force on the sheave's displacement `D`.
    pub on_frame: Vector3<f64>,
}

impl FluidModel {
    /// The force law of a cable of diameter `d` [m] in `fluid`.
    pub fn new(fluid: &Fluid, diameter: f64) -> Self {
        let (added_mass, axial_added_mass) = fluid.added_masses(diameter);
        Self {
            fluid: fluid.clone(),
            diameter,
            added_mass,
            axial_added_mass,
            drag_factor: fluid.density * diameter / 2.0,
            reynolds_per_speed: fluid.density * diameter / fluid.viscosity,
            current: CurrentField::new(&fluid.current),
            surface: fluid.surface,
            dry_weight: 0.0,
        }
    }

    /// The same law with the load on the cable above the surface: the buoyancy the static
    /// tension counts, with the gravity tension (`weighted`) and `fluid.buoyancy`.
    pub(crate) fn with_weight_in_air(mut self, weighted: bool, gravity: f64) -> Self {
        if weighted && self.fluid.buoyancy && self.surface.is_some() {
            let d = self.diameter;
            self.dry_weight = gravity * self.fluid.density * std::f64::consts::PI * d * d / 4.0;
        }
        self
    }

    /// The element's part in the water (`None`: all of it in air).
    fn wet(&self, ek: &ElementKinematics) -> Option<Wet> {
        let Some(surface) = self.surface else {
            return Some(Wet::ALL);
        };
        let (xa, xb) = (ek.depth(0), ek.depth(1));
        match (xa > surface, xb > surface) {
            (true, true) => Some(Wet::ALL),
            (false, false) => None,
            (_, b_wet) => {
                let dx = xb - xa;
                let tau_c = (surface - xa) / dx;
                let dtau = [-(1.0 - tau_c) / dx, -tau_c / dx];
                let (lo, hi, dlo, dhi) = if b_wet {
                    (tau_c, 1.0, 1.0, 0.0)
                } else {
                    (0.0, tau_c, 0.0, 1.0)
                };
                Some(Wet {
                    lo,
                    hi,
                    dlo,
                    dhi,
                    tau_c,
                    dtau,
                })
            }
        }
    }

    /// The load in air on the element's nodes, `(Int_dry N_a, Int_dry N_b) dry_weight h l`
    /// [N] (downwards, along `e_x`), and its derivative with respect to `tau_c` (zero unless
    /// the element crosses the surface).
    fn dry_loads(&self, ek: &ElementKinematics, wet: Option<&Wet>) -> ([f64; 2], [f64; 2]) {
        if self.dry_weight == 0.0 {
            return ([0.0; 2], [0.0; 2]);
        }
        // The dry part [alpha, beta] is what the wet part leaves of [0, 1].
        let (alpha, beta, sign) = match wet {
            None => (0.0, 1.0, 0.0),
            Some(w) if !w.crosses() => return ([0.0; 2], [0.0; 2]),
            Some(w) if w.dlo != 0.0 => (0.0, w.tau_c, 1.0),
            Some(w) => (w.tau_c, 1.0, -1.0),
        };
        let c = self.dry_weight * ek.width() * ek.l;
        let na = |t: f64| t - t * t / 2.0;
        let nb = |t: f64| t * t / 2.0;
        let n = wet.map_or([0.0; 2], |w| ElementKinematics::shape(w.tau_c));
        (
            [c * (na(beta) - na(alpha)), c * (nb(beta) - nb(alpha))],
            [c * sign * n[0], c * sign * n[1]],
        )
    }

    /// The downward load in air on the element's two nodes [N] (0 in the water, and without
    /// `fluid.surface`).
    pub(crate) fn dry_load(&self, ek: &ElementKinematics) -> [f64; 2] {
        self.dry_loads(ek, self.wet(ek).as_ref()).0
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
    pub(crate) fn element_forces(&self, ek: &ElementKinematics) -> [Vector3<f64>; 2] {
        let mut r = [Vector3::zeros(); 2];
        let wet = self.wet(ek);
        if self.dry_weight != 0.0 {
            let (dry, _) = self.dry_loads(ek, wet.as_ref());
            r[0].x -= dry[0];
            r[1].x -= dry[1];
        }
        let Some(wet) = wet else {
            return r;
        };
        let h = ek.width();
        let s = ek.d_xi();
        let a = Vector3::x() + s / ek.l;
        let inv_a2 = 1.0 / a.norm_squared();
        let dp = (ek.p[1] - ek.p[0]) / h;
        let rate = ek.dl / ek.l;
        let gamma_rate = ek.ddl / ek.l - 2.0 * ek.dl * ek.dl / (ek.l * ek.l);
        for (_, tau, w) in wet.points() {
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
            // M_a B = m_a P B + m_t t t^T B.
            let tb = a * (a.dot(&b) * inv_a2);
            let vt = a * (a.dot(&vr) * inv_a2);
            let vn = vr - vt;
            let drag =
                self.drag(&vn, Component::Normal).0 + self.drag(&vt, Component::Tangential).0;
            let load = self.added_mass * (b - tb) + self.axial_added_mass * tb - drag;
            let weight = w * h * ek.l;
            r[0] += (weight * na) * load;
            r[1] += (weight * nb) * load;
        }
        r
    }

    /// Added-mass inertia `M_f[i][j] = l M_a Int N_i N_j dxi` (exact: `M_a` is constant),
    /// with `M_a = m_a I + (m_t - m_a) a a^T / |a|^2`.
    /// In air nothing; on an element that crosses the surface `Int N_i N_j` over its wet
    /// part.
    pub(crate) fn element_mass(&self, ek: &ElementKinematics) -> ElementBlocks {
        let Some(wet) = self.wet(ek) else {
            return [[Matrix3::zeros(); 2]; 2];
        };
        let a = Vector3::x() + ek.d_xi() / ek.l;
        let c = self.added_mass * ek.l * ek.width();
        let c_t = self.axial_added_mass * ek.l * ek.width();
        let block =
            Matrix3::from_diagonal_element(c) - a * a.transpose() * ((c - c_t) / a.norm_squared());
        if wet == Wet::ALL {
            return [[block / 3.0, block / 6.0], [block / 6.0, block / 3.0]];
        }
        let (aa, ab, bb) = wet.mass_integrals();
        [[block * aa, block * ab], [block * ab, block * bb]]
    }

    /// `(dR_p/dp, dR_p/dq)` blocks of the fluid terms, including `d(M_f p')/dq`.
    ///
    /// With `r_i = Int N_i (M_a A - f_D) l dxi` and `s = d_xi = (q_b - q_a)/h`:
    /// - drag: `f_D = g_N(P V_r) + g_T(t t^T V_r)`, `dV_r/dp_j = -N_j I`,
    ///   `dV_r/ds = -beta I`, so `df/dp_j = -N_j D_r` and `df/ds = -beta D_r + D_t dt/ds`,
    ///   `D_r = G_N P + G_T t t^T`, `D_t = (G_T - G_N)((t.V_r) I + t V_r^T)`;
    /// - added mass: `d(P A)/ds = -((t.A) I + t A^T) dt/ds + gamma P` and
    ///   `d(t t^T A)/ds = ((t.A) I + t A^T) dt/ds + gamma t t^T`, so
    ///   `d(M_a A)/ds = (m_t - m_a)((t.A) I + t A^T) dt/ds + gamma M_a`, and
    ///   `d(M_a A)/dp_j = M_a (-+ 2 beta / h)`.
    pub(crate) fn element_jacobian(
        &self,
        ek: &ElementKinematics,
        pdot: &[Vector3<f64>; 2],
    ) -> (ElementBlocks, ElementBlocks) {
        let mut bc = [[Matrix3::zeros(); 2]; 2];
        let mut bk = [[Matrix3::zeros(); 2]; 2];
        let wet = self.wet(ek);
        // d r / d tau_c on an element crossing the surface (the dry load's, then the wet
        // quadrature's), into the columns of the nodes' axial displacements.
        let mut dr_dtau = [Vector3::zeros(); 2];
        if self.dry_weight != 0.0 {
            let (_, d) = self.dry_loads(ek, wet.as_ref());
            dr_dtau[0].x -= d[0];
            dr_dtau[1].x -= d[1];
        }
        if let Some(wet) = wet {
            self.wet_jacobian(ek, pdot, &wet, &mut bc, &mut bk, &mut dr_dtau);
            if wet.crosses() {
                for (i, row) in bk.iter_mut().enumerate() {
                    for (j, b) in row.iter_mut().enumerate() {
                        let col = dr_dtau[i] * wet.dtau[j];
                        for c in 0..3 {
                            b[(c, 0)] += col[c];
                        }
                    }
                }
            }
        }
        (bc, bk)
    }

    /// The blocks of the wet part's quadrature, and on an element that crosses the surface
    /// the derivative of that quadrature with respect to its moving end `tau_c` into
    /// `dr_dtau`: with `tau_k = lo + (hi - lo) sigma_k`,
    /// `d r_i / d tau_c = Sum_k w_k h l [(dhi - dlo) N_i f + (hi - lo)(dlo (1 - sigma_k) +
    /// dhi sigma_k) d(N_i f)/dtau]`, `f = M_a A - f_D` the integrand at `tau_k`.
    #[allow(clippy::too_many_arguments)]
    fn wet_jacobian(
        &self,
        ek: &ElementKinematics,
        pdot: &[Vector3<f64>; 2],
        wet: &Wet,
        bc: &mut ElementBlocks,
        bk: &mut ElementBlocks,
        dr_dtau: &mut [Vector3<f64>; 2],
    ) {
        let g = Tangent::of(ek, self.added_mass, self.axial_added_mass);
        let h = ek.width();
        let sign = [-1.0, 1.0]; // d s / d q_j = sign_j / h
                                // The tau-derivatives of the integrand's parts (docs above): beta, gamma, the rates
                                // and the current are linear in xi = xi_a + h tau.
        let dbeta = -h * ek.dl / ek.l;
        let dgamma = -h * (ek.ddl / ek.l - 2.0 * ek.dl * ek.dl / (ek.l * ek.l));
        let dp = (ek.p[1] - ek.p[0]) / h;
        let da = (2.0 * dbeta) * dp + dgamma * g.s + (pdot[1] - pdot[0]);
        let dv = (ek.p[1] - ek.p[0]) + dbeta * g.s;
        let span = wet.hi - wet.lo;
        for (sigma, tau, w) in wet.points() {
            let pt = self.point(ek, tau, w);
            let PointDrag { force, d_r, d_t } = self.point_drag(&g, &pt);
            let df_ds = -pt.beta * d_r + d_t * g.dt_ds;
            let a =
                Self::transport_acceleration(ek, &g, &pt) + pt.n[0] * pdot[0] + pt.n[1] * pdot[1];
            let dma_ds = (Matrix3::from_diagonal_element(g.t.dot(&a)) + g.t * a.transpose())
                * g.dt_ds
                * (self.axial_added_mass - self.added_mass)
                + pt.gamma * g.inertia;
            let dload_ds = dma_ds - df_ds;
            let dload_ddp = g.inertia * (2.0 * pt.beta / h);
            for i in 0..2 {
                let wi = pt.weight * pt.n[i];
                for j in 0..2 {
                    bc[i][j] += wi * (pt.n[j] * d_r + sign[j] * dload_ddp);
                    bk[i][j] += (wi * sign[j] / h) * dload_ds;
                }
            }
            if wet.crosses() {
                let load = g.inertia * a - force;
                let du = self.current.gradient(ek.xi(tau) * ek.l) * (h * ek.l);
                let dload = g.inertia * da - d_r * (du - dv);
                let moving = span * (wet.dlo * (1.0 - sigma) + wet.dhi * sigma);
                let base = pt.weight / span;
                for i in 0..2 {
                    dr_dtau[i] += base
                        * ((wet.dhi - wet.dlo) * pt.n[i] * load
                            + moving * (sign[i] * load + pt.n[i] * dload));
                }
            }
        }
    }

    /// The drag at a point and its derivatives: `f_D = g_N(P V_r) + g_T(t t^T V_r)`,
    /// `D_r = df_D/dV_r = G_N P + G_T t t^T` and `D_t = df_D/dt = (G_T - G_N)((t.V_r) I +
    /// t V_r^T)`.
    fn point_drag(&self, g: &Tangent, pt: &Point) -> PointDrag {
        let vt = g.t * g.t.dot(&pt.vr);
        let vn = pt.vr - vt;
        let (fn_, gn) = self.drag(&vn, Component::Normal);
        let (ft, gt) = self.drag(&vt, Component::Tangential);
        PointDrag {
            force: fn_ + ft,
            d_r: gn * g.proj + gt * (g.t * g.t.transpose()),
            d_t: (gt - gn)
                * (Matrix3::from_diagonal_element(g.t.dot(&pt.vr)) + g.t * pt.vr.transpose()),
        }
    }

    /// The fluid's power on the element's material and its generalised forces on the
    /// frame and the length, at the same Gauss points as [`Self::element_forces`]: with
    /// `f = f_D - M_a A` and `V` the absolute velocity (transport included), the drag's
    /// `Int f_D . V`, the added mass's `Int -M_a A . V`, `Int f . dV/dl'` and `Int f`
    /// (`dV/dl' = e_x + (1 - xi) d_xi / l`, `dV/dD' = I`). Still water, all wet.
    #[cfg(test)] // used only by the energy balance, a test
    pub(crate) fn element_power(
        &self,
        ek: &ElementKinematics,
        pdot: &[Vector3<f64>; 2],
    ) -> ElementPower {
        let mut out = ElementPower::default();
        let Some(wet) = self.wet(ek) else {
            return out;
        };
        let g = Tangent::of(ek, self.added_mass, self.axial_added_mass);
        for (_, tau, w) in wet.points() {
            let pt = self.point(ek, tau, w);
            let drag = self.point_drag(&g, &pt).force;
            let a =
                Self::transport_acceleration(ek, &g, &pt) + pt.n[0] * pdot[0] + pt.n[1] * pdot[1];
            let inertia = -(g.inertia * a);
            let v = ek.velocity(tau);
            let f = drag + inertia;
            let dv_dl = Vector3::x() + ((1.0 - ek.xi(tau)) / ek.l) * g.s;
            out.drag += pt.weight * drag.dot(&v);
            out.added_mass += pt.weight * inertia.dot(&v);
            out.on_length += pt.weight * f.dot(&dv_dl);
            out.on_frame += pt.weight * f;
        }
        out
    }

    /// Kinetic energy of the entrained (added) fluid of one element,
    /// `Int V_r . M_a V_r / 2 l dxi = Int (m_a |v_N|^2 + m_t |v_T|^2) / 2 l dxi`: the
    /// relative velocity, i.e. the fluid's motion in the frame of the current (exact for a
    /// uniform current, degree 2 in `xi`).
    pub(crate) fn element_kinetic_energy(&self, ek: &ElementKinematics) -> f64 {
        let Some(wet) = self.wet(ek) else {
            return 0.0;
        };
        let g = Tangent::of(ek, self.added_mass, self.axial_added_mass);
        wet.points()
            .map(|(_, tau, w)| {
                let pt = self.point(ek, tau, w);
                0.5 * pt.weight * pt.vr.dot(&(g.inertia * pt.vr))
            })
            .sum()
    }
}
