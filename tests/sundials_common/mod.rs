//! Shared by the SUNDIALS tests: cable cases built in code, and toy problems with known
//! solutions or deliberate misbehaviour.
#![allow(dead_code)]

use drumline::banded::Banded;
use drumline::config::*;
use drumline::problem::{JacobianBlocks, SecondOrderProblem};

pub fn solver_options(method: Method, t_end: f64) -> SolverOptions {
    SolverOptions {
        method,
        rtol: 1e-6,
        atol_q: 1e-9,
        atol_p: 1e-8,
        t_end,
        max_steps: 100_000,
        max_order: 5,
        initial_step: 0.0,
        max_step: 0.0,
        stab_lim_det: false,
    }
}

/// A cable case: `length` l0, `ea`, gravity tension from an end weight of 100 N, sine
/// initial transverse shape of amplitude `b` (and `w` in 3-D), the given motion.
pub fn cable_case(
    dimension: Dimension,
    strain: Strain,
    end: EndCondition,
    motion: Motion,
    elements: usize,
    ea: f64,
) -> Case {
    let gravity = 9.81;
    let b = 0.005;
    Case {
        title: "test".into(),
        cable: Cable {
            length: 0.5,
            mass_per_length: 1.0,
            axial_stiffness: ea,
            diameter: None,
            axial_damping: 0.0,
        },
        end: End {
            condition: end,
            mass: 100.0 / gravity,
            body: Body::default(),
        },
        tension: Tension::Gravity,
        gravity,
        motion,
        min_length: 0.0,
        model: Discretisation {
            dimension,
            strain,
            elements,
        },
        initial: Initial {
            rate: RateConvention::FixedX,
            u: match dimension {
                Dimension::One => Shape::Zero,
                _ => Shape::TensionConsistent { b },
            },
            v: Shape::Sine { amplitude: b },
            w: match dimension {
                Dimension::Three => Shape::Sine { amplitude: 0.5 * b },
                _ => Shape::Zero,
            },
        },
        fluid: None,
        solver: solver_options(Method::Cvode, 0.1),
        output: Output {
            interval: 0.01,
            probes: vec![],
        },
    }
}

/// Uncoupled damped oscillators `m_i q'' + c_i q' + k_i q = 0` (diagonal `M`, `C`, `K`),
/// with their exact solution.
pub struct Oscillators {
    pub m: Vec<f64>,
    pub c: Vec<f64>,
    pub k: Vec<f64>,
    /// Panic in `forces` once `t` exceeds this.
    pub panic_after: f64,
    /// Return NaN forces once `t` exceeds this.
    pub nan_after: f64,
}

impl Oscillators {
    pub fn new(m: Vec<f64>, c: Vec<f64>, k: Vec<f64>) -> Self {
        Self {
            m,
            c,
            k,
            panic_after: f64::INFINITY,
            nan_after: f64::INFINITY,
        }
    }

    /// `(q, p)` at `t` from `q(0) = q0`, `p(0) = 0` (underdamped).
    pub fn exact(&self, t: f64, q0: &[f64]) -> Vec<f64> {
        let n = self.m.len();
        let mut y = vec![0.0; 2 * n];
        for i in 0..n {
            let zeta_w = self.c[i] / (2.0 * self.m[i]);
            let w0sq = self.k[i] / self.m[i];
            let wd = (w0sq - zeta_w * zeta_w).sqrt();
            let (s, c) = (wd * t).sin_cos();
            let e = (-zeta_w * t).exp();
            // q = e (A cos + B sin), A = q0, B = zeta_w q0 / wd (so that p(0) = 0).
            let a = q0[i];
            let b = zeta_w * q0[i] / wd;
            y[i] = e * (a * c + b * s);
            y[n + i] = e * ((-zeta_w * a + wd * b) * c + (-zeta_w * b - wd * a) * s);
        }
        y
    }
}

impl SecondOrderProblem for Oscillators {
    fn nq(&self) -> usize {
        self.m.len()
    }
    fn half_bandwidth(&self) -> usize {
        0
    }
    fn forces(&self, t: f64, q: &[f64], p: &[f64], h: &mut [f64]) {
        if t > self.panic_after {
            panic!("deliberate test panic at t = {t}");
        }
        for i in 0..q.len() {
            h[i] = if t > self.nan_after {
                f64::NAN
            } else {
                self.c[i] * p[i] + self.k[i] * q[i]
            };
        }
    }
    fn mass(&self, _t: f64, _q: &[f64], m: &mut Banded) {
        for (i, v) in self.m.iter().enumerate() {
            m.set(i, i, *v);
        }
    }
    fn jacobian(&self, t: f64, q: &[f64], _p: &[f64], _pd: &[f64], jac: &mut JacobianBlocks) {
        jac.set_zero();
        self.mass(t, q, &mut jac.m);
        for i in 0..q.len() {
            jac.c.set(i, i, self.c[i]);
            jac.k.set(i, i, self.k[i]);
        }
    }
}

/// The max-norm of a slice.
pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}
