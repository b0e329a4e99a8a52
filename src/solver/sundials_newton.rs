//! The SUNDIALS methods' Newton systems on `y = (q, p)` (CVODE's and ARKODE's `I - gamma J`,
//! IDA's), each reduced to the one banded [`NewtonMatrix`] with its scratch: no solve allocates.

use crate::problem::{Block, EvalError, FirstOrderSystem, NewtonMatrix};

/// CVODE's and ARKODE's Newton system `(I - gamma J) x = b`, `J = df/dy` of the explicit
/// form `f = (p, -M^{-1} h)`: `(M + gamma C + gamma^2 K) x_p = M b_p - gamma K b_q`,
/// `x_q = b_q + gamma x_p`.
#[derive(Debug, Clone)]
pub struct OdeNewton {
    rhs: Vec<f64>,
}

impl OdeNewton {
    /// The reduction for a system of `nq` displacements.
    pub fn new(nq: usize) -> Self {
        Self { rhs: vec![0.0; nq] }
    }

    /// `M + gamma C + gamma^2 K`.
    fn matrix(gamma: f64) -> NewtonMatrix {
        NewtonMatrix {
            m: 1.0,
            c: gamma,
            k: gamma * gamma,
        }
    }

    /// Evaluate the blocks at `(t, y)` and factor for `gamma`.
    pub fn setup(
        &mut self,
        sys: &mut FirstOrderSystem,
        t: f64,
        y: &[f64],
        gamma: f64,
    ) -> Result<(), EvalError> {
        sys.jacobian_of_rhs(t, y)?;
        self.refactor(sys, t, gamma)
    }

    /// The ImEx split's setup: the blocks at `(t, y)` with only their axial rows of `C` and
    /// `K` ([`FirstOrderSystem::keep_axial_rows`]), factored for `gamma`: [`Self::solve`]
    /// then solves `(I - gamma J_I) x = b`.
    pub(crate) fn setup_implicit_part(
        &mut self,
        sys: &mut FirstOrderSystem,
        t: f64,
        y: &[f64],
        gamma: f64,
    ) -> Result<(), EvalError> {
        sys.jacobian_of_rhs(t, y)?;
        sys.keep_axial_rows();
        self.refactor(sys, t, gamma)
    }

    /// Refactor the last blocks for a new `gamma` (cheap: `O(n)`).
    pub(crate) fn refactor(
        &mut self,
        sys: &mut FirstOrderSystem,
        t: f64,
        gamma: f64,
    ) -> Result<(), EvalError> {
        sys.factor_newton(t, Self::matrix(gamma))
    }

    /// The `gamma` the system's factored matrix is this reduction's for, if any.
    pub(crate) fn factored(&self, sys: &FirstOrderSystem) -> Option<f64> {
        factored_for(sys, Self::matrix)
    }

    /// Solve `(I - gamma J) x = b` in place with the factored `gamma`.
    pub fn solve(&mut self, sys: &mut FirstOrderSystem, b: &mut [f64]) {
        let gamma = self.factored(sys).expect("OdeNewton::solve before setup");
        let (bq, bp) = b.split_at_mut(sys.nq());
        let r = &mut self.rhs;
        r.fill(0.0);
        sys.blocks().mul_add(Block::M, 1.0, bp, r);
        sys.blocks().mul_add(Block::K, -gamma, bq, r);
        sys.solve_newton(r);
        for ((xq, xp), x) in bq.iter_mut().zip(bp.iter_mut()).zip(r.iter()) {
            *xp = *x;
            *xq += gamma * x;
        }
    }
}

/// IDA's Newton system `(dR/dy + cj dR/dy') x = b` of the residual
/// `R = (q' - p, M p' + h)`, i.e. `[[cj I, -I], [K, C + cj M]] x = b`:
/// `(K + cj C + cj^2 M) x_q = b_p + (C + cj M) b_q`, `x_p = cj x_q - b_q`.
#[derive(Debug, Clone)]
pub struct DaeNewton {
    rhs: Vec<f64>,
}

impl DaeNewton {
    /// The reduction for a system of `nq` displacements.
    pub fn new(nq: usize) -> Self {
        Self { rhs: vec![0.0; nq] }
    }

    /// `K + cj C + cj^2 M`.
    fn matrix(cj: f64) -> NewtonMatrix {
        NewtonMatrix {
            m: cj * cj,
            c: cj,
            k: 1.0,
        }
    }

    /// Evaluate the blocks at `(t, y, y')` and factor for `cj`.
    pub fn setup(
        &mut self,
        sys: &mut FirstOrderSystem,
        t: f64,
        y: &[f64],
        yp: &[f64],
        cj: f64,
    ) -> Result<(), EvalError> {
        let n = sys.nq();
        let (q, p) = y.split_at(n);
        sys.jacobian(t, q, p, &yp[n..])?;
        self.refactor(sys, t, cj)
    }

    /// Refactor the last blocks for a new `cj` (cheap: `O(n)`).
    pub(crate) fn refactor(
        &mut self,
        sys: &mut FirstOrderSystem,
        t: f64,
        cj: f64,
    ) -> Result<(), EvalError> {
        sys.factor_newton(t, Self::matrix(cj))
    }

    /// The `cj` the system's factored matrix is this reduction's for, if any.
    pub(crate) fn factored(&self, sys: &FirstOrderSystem) -> Option<f64> {
        factored_for(sys, Self::matrix)
    }

    /// Solve `[[cj I, -I], [K, C + cj M]] x = b` in place with the factored `cj`.
    pub fn solve(&mut self, sys: &mut FirstOrderSystem, b: &mut [f64]) {
        let cj = self.factored(sys).expect("DaeNewton::solve before setup");
        let (bq, bp) = b.split_at_mut(sys.nq());
        let r = &mut self.rhs;
        r.copy_from_slice(bp);
        sys.blocks().mul_add(Block::C, 1.0, bq, r);
        sys.blocks().mul_add(Block::M, cj, bq, r);
        sys.solve_newton(r);
        for ((xq, xp), x) in bq.iter_mut().zip(bp.iter_mut()).zip(r.iter()) {
            *xp = cj * x - *xq;
            *xq = *x;
        }
    }
}

/// The parameter `x` (`gamma`, `cj`: the damping coefficient `c` of both) for which the
/// system's factored matrix is `matrix(x)`, if it is one: the products are formed the same
/// way, so the comparison is exact. Another reduction's matrix that is the same matrix
/// (IDA's at `cj = 1` is CVODE's at `gamma = 1`) serves as well.
fn factored_for(sys: &FirstOrderSystem, matrix: fn(f64) -> NewtonMatrix) -> Option<f64> {
    sys.newton_matrix()
        .filter(|a| *a == matrix(a.c))
        .map(|a| a.c)
}
