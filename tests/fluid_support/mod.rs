//! Shared builders for the fluid tests: cases in code (no case-file parsing needed) and
//! finite-difference helpers.
#![allow(dead_code)]

use drumline::banded::Banded;
use drumline::config::*;
use drumline::model::CableModel;
use drumline::problem::SecondOrderProblem;

/// Sea water (MODEL.md section 5's default).
pub const RHO_F: f64 = 1025.0;
pub const MU: f64 = 1.08e-3;

pub fn water(current: Current, coefficients: Coefficients) -> Fluid {
    Fluid {
        density: RHO_F,
        viscosity: MU,
        current,
        coefficients,
        buoyancy: true,
    }
}

pub fn constant(normal: f64, tangential: f64, added_mass: f64) -> Coefficients {
    Coefficients::Constant {
        normal,
        tangential,
        added_mass,
    }
}

/// A case with the paper's cable data (`rho = 1 kg/m`, `EA = 1e4 N`, `l0 = 0.5 m`), a
/// constant tension `tension`, `d = 0.01 m` and the given fluid.
pub fn case(
    dimension: Dimension,
    end: EndCondition,
    strain: Strain,
    motion: Motion,
    elements: usize,
    tension: f64,
    fluid: Option<Fluid>,
) -> Case {
    Case {
        title: "fluid test".into(),
        cable: Cable {
            length: 0.5,
            mass_per_length: 1.0,
            axial_stiffness: 1.0e4,
            diameter: Some(0.01),
            axial_damping: 0.0,
        },
        end: End {
            condition: end,
            mass: if end == EndCondition::Fixed {
                0.0
            } else {
                10.19
            },
            body: Body::default(),
        },
        tension: Tension::Constant { value: tension },
        gravity: 9.81,
        motion,
        min_length: 0.0,
        model: Discretisation {
            dimension,
            strain,
            elements,
        },
        initial: Initial {
            rate: RateConvention::FixedX,
            u: Shape::Zero,
            v: Shape::Zero,
            w: Shape::Zero,
        },
        fluid,
        solver: SolverOptions {
            method: Method::Rk45,
            rtol: 1e-8,
            atol_q: 1e-10,
            atol_p: 1e-8,
            t_end: 0.1,
            max_steps: 1_000_000,
            max_order: 5,
            initial_step: 0.0,
            max_step: 0.0,
            stab_lim_det: false,
        },
        output: Output {
            interval: 0.01,
            probes: vec![],
        },
    }
}

/// `R_p = M(q) p' + h(q, p)` of the whole model.
pub fn residual(model: &CableModel, t: f64, q: &[f64], p: &[f64], pdot: &[f64]) -> Vec<f64> {
    let n = model.nq();
    let b = model.half_bandwidth();
    let mut r = vec![0.0; n];
    model.forces(t, q, p, &mut r);
    let mut m = Banded::zeros(n, b, b);
    model.mass(t, q, &mut m);
    m.mul_add(1.0, pdot, &mut r);
    r
}

/// A deterministic pseudo-random stream (xorshift64*), so tests need no seeding policy.
pub struct Stream(u64);

impl Stream {
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    /// Uniform in `[-1, 1)`.
    pub fn signed(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        2.0 * (x as f64 / (1u64 << 53) as f64) - 1.0
    }
    pub fn vec(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| scale * self.signed()).collect()
    }
}
