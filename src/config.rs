//! The resolved, validated description of one run.
//!
//! This is the contract between the case-file layer (`crate::case`, which parses TOML,
//! applies `--set` overrides and refuses bad input) and everything downstream: the
//! model (`crate::model`) and the integrators (`crate::solver`). Every value here is
//! already checked and in SI units; nothing downstream re-validates.

use serde::{Deserialize, Serialize};

/// Which displacement components the model keeps (MODEL.md section 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Dimension {
    /// `v` only.
    One,
    /// `u, v`.
    Two,
    /// `u, v, w`.
    Three,
}

impl Dimension {
    /// Components kept, as indices into `(u, v, w)`.
    pub fn components(self) -> &'static [usize] {
        match self {
            Dimension::One => &[1],
            Dimension::Two => &[0, 1],
            Dimension::Three => &[0, 1, 2],
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Strain {
    /// `U = Int [H S/2 + k eps^2/2]`, `eps = u_x + S/2`.
    Nonlinear,
    /// `U = Int [H S/2 + k u_x^2/2]`.
    Linear,
}

/// Lower-end configuration (MODEL.md section 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum EndCondition {
    /// `u = v = w = 0` at `x = l`.
    Fixed,
    /// All components free, end mass in every direction.
    Free,
    /// `u` free with the end mass, `v = w = 0`.
    Guided,
}

impl EndCondition {
    /// Is component `c` (0 = u, 1 = v, 2 = w) free at the lower end?
    pub fn is_free(self, c: usize) -> bool {
        match self {
            EndCondition::Fixed => false,
            EndCondition::Free => true,
            EndCondition::Guided => c == 0,
        }
    }
}

/// Static prestress `H(x, t)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Tension {
    /// `H = m g + rho g (l(t) - x)`.
    Gravity,
    /// `H = H0`.
    Constant { value: f64 },
}

/// Prescribed axial motion (MODEL.md section 4). `omega` is resolved to rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Motion {
    Fixed,
    ConstantSpeed { v0: f64 },
    Sinusoidal { v0: f64, v1: f64, omega: f64 },
}

/// An initial displacement shape in terms of `s = x / l0` (MODEL.md section 8).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    Zero,
    /// `b sin(pi s)`.
    Sine {
        amplitude: f64,
    },
    /// `b s`.
    Linear {
        amplitude: f64,
    },
    /// `-(pi b^2 / (8 l0)) sin(2 pi s)`, `b` the transverse amplitude; for `u`.
    TensionConsistent {
        b: f64,
    },
    /// For `u`: the axial displacements and rates in equilibrium with the transverse
    /// initial state, solved on the discrete model (the slow manifold of a stiff cable:
    /// no axial waves at `t = 0`).
    Static,
}

/// Where the initial rate `d_t = 0` holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RateConvention {
    /// `d_t|_x = 0` (the paper's): nodal rates are `xi l' d_x`.
    FixedX,
    /// `d_t|_xi = 0`: nodal rates are zero.
    FixedNode,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cable {
    /// `l0` [m].
    pub length: f64,
    /// `rho` [kg/m], in the prestressed configuration P.
    pub mass_per_length: f64,
    /// `EA` [N].
    pub axial_stiffness: f64,
    /// `d` [m]; required with a fluid.
    pub diameter: Option<f64>,
    /// Kelvin-Voigt axial damping `c` [N s]: the tension gains `c d(eps)/dt` (0: none).
    #[serde(default)]
    pub axial_damping: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct End {
    pub condition: EndCondition,
    /// `m` [kg] (a `weight` in the case file is converted with `gravity`).
    pub mass: f64,
    /// The end body in water (all zero: a bare end mass, the paper's).
    #[serde(default)]
    pub body: Body,
}

/// What the end body adds in water (needs `[fluid]`; a fixed end has none of it but the
/// volume).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Body {
    /// `V` [m^3], the displaced volume: the submerged weight is `(m - rho_f V) g`.
    pub volume: f64,
    /// Isotropic added mass [kg], in the end's free directions.
    pub added_mass: f64,
    /// Quadratic drag `0.5 rho_f C_d A |V_r| V_r` on the body's velocity relative to the
    /// current (`None`: no drag).
    pub drag: Option<BodyDrag>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BodyDrag {
    /// `A` [m^2], the reference area.
    pub area: f64,
    /// `C_d`.
    pub coefficient: f64,
}

/// Current as a function of depth `x` [m] below the drum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Current {
    Uniform([f64; 3]),
    /// Depths strictly increasing; linear in between, constant beyond the ends.
    Profile {
        depths: Vec<f64>,
        velocities: Vec<[f64; 3]>,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Coefficients {
    /// Webster's Reynolds-number laws (MODEL.md section 5), `C_M = 1`.
    Webster,
    Constant {
        normal: f64,
        tangential: f64,
        added_mass: f64,
    },
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fluid {
    /// `rho_f` [kg/m^3].
    pub density: f64,
    /// `mu` [Pa s].
    pub viscosity: f64,
    pub current: Current,
    pub coefficients: Coefficients,
    /// Static tension from the submerged weights `(rho - rho_f pi d^2/4) g` and
    /// `(m - rho_f V) g` (false: the in-air weights, the paper's).
    #[serde(default = "default_buoyancy")]
    pub buoyancy: bool,
}

fn default_buoyancy() -> bool {
    true
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Discretisation {
    pub dimension: Dimension,
    pub strain: Strain,
    /// Number of elements `n >= 2`.
    pub elements: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Initial {
    pub rate: RateConvention,
    pub u: Shape,
    pub v: Shape,
    pub w: Shape,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Method {
    Rk45,
    Cvode,
    Ida,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::Rk45 => "rk45",
            Method::Cvode => "cvode",
            Method::Ida => "ida",
        }
    }
}

/// Integrator settings shared by every method (each ignores what it has no use for).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolverOptions {
    pub method: Method,
    pub rtol: f64,
    /// Absolute tolerance on displacements `q` [m].
    pub atol_q: f64,
    /// Absolute tolerance on velocities `p` [m/s].
    pub atol_p: f64,
    pub t_end: f64,
    pub max_steps: u64,
    /// BDF maximum order (CVODE, IDA).
    pub max_order: u32,
    /// 0 = let the method choose.
    pub initial_step: f64,
    /// 0 = unlimited.
    pub max_step: f64,
    /// CVODE's BDF stability-limit detection.
    pub stab_lim_det: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Probe {
    /// The label as written in the case file (used in CSV headers).
    pub label: String,
    /// Position as a fraction `x / l(t)` in `[0, 1]`.
    pub xi: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Output {
    /// Sampling interval [s].
    pub interval: f64,
    pub probes: Vec<Probe>,
}

/// A complete, validated case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Case {
    pub title: String,
    pub cable: Cable,
    pub end: End,
    pub tension: Tension,
    /// Gravitational acceleration `g` [m/s^2] (used by `Tension::Gravity` and `weight`).
    pub gravity: f64,
    pub motion: Motion,
    /// Runs whose length would fall below this [m] are refused (default 0).
    pub min_length: f64,
    pub model: Discretisation,
    pub initial: Initial,
    pub fluid: Option<Fluid>,
    pub solver: SolverOptions,
    pub output: Output,
}
