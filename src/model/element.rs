//! One linear element on the fixed mesh in `xi = x / l(t)`: its kinematics and its inertia
//! integrals, computed once (docs/model.md section 6).

use nalgebra::Vector3;

/// Two-point Gauss rule on `[0, 1]` (exact for cubics: the prestress `k(x)` is cubic).
pub(crate) const GAUSS2: [(f64, f64); 2] = [
    (0.211_324_865_405_187_1, 0.5),
    (0.788_675_134_594_812_9, 0.5),
];

/// Three-point Gauss rule on `[0, 1]` (exact for quintics), for the fluid forces.
pub(crate) const GAUSS3: [(f64, f64); 3] = [
    (0.112_701_665_379_258_3, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

/// Constant integrals of one element between `xi_a` and `xi_b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ElementConstants {
    /// Left end of the element in `xi` (dimensionless, `0 <= xi_a < xi_b`).
    pub xi_a: f64,
    /// Right end of the element in `xi` (`<= 1`).
    pub xi_b: f64,
    /// `M0 = Int N N^T`, the mass integral.
    pub m0: [[f64; 2]; 2],
    /// `M0 + G1 - G1^T` (the gyroscopic-plus-transport factor of `rho l'`).
    pub gyro: [[f64; 2]; 2],
    /// `G1 = Int (1 - xi) N N_xi^T`, the transport integral.
    pub g1: [[f64; 2]; 2],
    /// `K2 = Int (1 - xi)^2 N_xi N_xi^T`, the transport stiffness integral.
    pub k2: [[f64; 2]; 2],
    /// `f0 = Int N`, the load integral.
    pub f0: [f64; 2],
}

impl ElementConstants {
    /// The integrals of the element `[xi_a, xi_b]`, computed exactly.
    pub(crate) fn new(xi_a: f64, xi_b: f64) -> Self {
        let h = xi_b - xi_a;
        let ca = 1.0 - xi_a;
        // Int (1 - xi) N_a and Int (1 - xi) N_b over the element.
        let wa = h * (ca / 2.0 - h / 6.0);
        let wb = h * (ca / 2.0 - h / 3.0);
        // N_xi = (-1/h, 1/h).
        let g1 = [[-wa / h, wa / h], [-wb / h, wb / h]];
        let int_c2 = (ca.powi(3) - (1.0 - xi_b).powi(3)) / 3.0;
        let k = int_c2 / (h * h);
        let m0 = [[h / 3.0, h / 6.0], [h / 6.0, h / 3.0]];
        let gyro = [0, 1].map(|i| [0, 1].map(|j| m0[i][j] + g1[i][j] - g1[j][i]));
        Self {
            xi_a,
            xi_b,
            m0,
            gyro,
            g1,
            k2: [[k, -k], [-k, k]],
            f0: [h / 2.0, h / 2.0],
        }
    }

    /// `xi_b - xi_a`.
    pub(crate) fn width(&self) -> f64 {
        self.xi_b - self.xi_a
    }
}

/// Everything a point-force law needs about one element at one instant: the axial motion
/// and the nodal displacements and rates (3-vectors, zero where constrained).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ElementKinematics {
    /// Left end of the element in `xi`.
    pub xi_a: f64,
    /// Right end of the element in `xi`.
    pub xi_b: f64,
    /// `l(t)` [m].
    pub l: f64,
    /// `l'(t)` [m/s].
    pub dl: f64,
    /// `l''(t)` [m/s^2].
    pub ddl: f64,
    /// Nodal displacements `(u, v, w)` [m] of the left and right node.
    pub q: [Vector3<f64>; 2],
    /// Nodal rates `d_t (u, v, w)|_xi` [m/s] of the left and right node.
    pub p: [Vector3<f64>; 2],
    /// The sheave's velocity `D'` (the frame's, docs/model.md section 5.4; zero if fixed).
    pub frame_velocity: Vector3<f64>,
    /// The sheave's acceleration `D''`.
    pub frame_acceleration: Vector3<f64>,
    /// The sheave's depth `D_x` [m] (earth-fixed; where the water surface is, relative to
    /// the nodes).
    pub frame_depth: f64,
}

impl ElementKinematics {
    /// `xi_b - xi_a`.
    pub(crate) fn width(&self) -> f64 {
        self.xi_b - self.xi_a
    }
    /// `xi` at local coordinate `tau` in `[0, 1]`.
    pub(crate) fn xi(&self, tau: f64) -> f64 {
        self.xi_a + tau * self.width()
    }
    /// `d_xi` (constant over a linear element).
    pub(crate) fn d_xi(&self) -> Vector3<f64> {
        (self.q[1] - self.q[0]) / self.width()
    }
    /// `d_x = d_xi / l`.
    #[cfg(test)] // used only by the in-crate tests (src/tests)
    pub(crate) fn d_x(&self) -> Vector3<f64> {
        self.d_xi() / self.l
    }
    /// The transport coefficient `beta = l' (1 - xi) / l` of `D = d/dt|_xi + beta d/dxi`.
    pub(crate) fn beta(&self, tau: f64) -> f64 {
        self.dl * (1.0 - self.xi(tau)) / self.l
    }
    /// Earth-fixed depth `D_x + xi l + u` of the left (`k = 0`) or right node [m].
    pub(crate) fn depth(&self, k: usize) -> f64 {
        self.frame_depth + [self.xi_a, self.xi_b][k] * self.l + self.q[k].x
    }
    /// Shape functions `(N_a, N_b)` at `tau`.
    pub(crate) fn shape(tau: f64) -> [f64; 2] {
        [1.0 - tau, tau]
    }
    /// Absolute particle velocity `V = D' + l' e_x + d_t|_xi + beta d_xi` at `tau`.
    pub(crate) fn velocity(&self, tau: f64) -> Vector3<f64> {
        let [na, nb] = Self::shape(tau);
        self.frame_velocity
            + Vector3::new(self.dl, 0.0, 0.0)
            + na * self.p[0]
            + nb * self.p[1]
            + self.beta(tau) * self.d_xi()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Check the closed forms against Gauss quadrature of the definitions.
    #[test]
    fn closed_forms_match_quadrature() {
        let (a, b) = (0.25, 0.375);
        let e = ElementConstants::new(a, b);
        let h = b - a;
        let nx = [-1.0 / h, 1.0 / h];
        let mut m0 = [[0.0; 2]; 2];
        let mut g1 = [[0.0; 2]; 2];
        let mut k2 = [[0.0; 2]; 2];
        for (tau, w) in GAUSS3 {
            let xi = a + tau * h;
            let n = ElementKinematics::shape(tau);
            for i in 0..2 {
                for j in 0..2 {
                    m0[i][j] += w * h * n[i] * n[j];
                    g1[i][j] += w * h * (1.0 - xi) * n[i] * nx[j];
                    k2[i][j] += w * h * (1.0 - xi).powi(2) * nx[i] * nx[j];
                }
            }
        }
        for i in 0..2 {
            for j in 0..2 {
                assert!((m0[i][j] - e.m0[i][j]).abs() < 1e-15);
                assert!((g1[i][j] - e.g1[i][j]).abs() < 1e-14);
                assert!((k2[i][j] - e.k2[i][j]).abs() < 1e-13);
            }
        }
    }
}
