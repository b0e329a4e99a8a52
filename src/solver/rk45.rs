//! Dormand-Prince 5(4) after Hairer's DOPRI5, with continuous extension, stiffness test and located
//! switches (docs/methods.md, "The methods"). All vectors are allocated once per call.

use super::driver::{drive, Attempt, Start, Stepper};
use super::step_state::{MethodMemory, Rk45Memory, StepState};
use super::{FailureKind, Integrator, SampleSink, Solution, SolveError, Stats};
use crate::config::{Method, SolverOptions};
use crate::problem::{EvalError, FirstOrderSystem};

// The Butcher tableau (Dormand & Prince 1980; Hairer I, table II.5.2).
const C2: f64 = 0.2;
const C3: f64 = 0.3;
const C4: f64 = 0.8;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 0.2;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// The 5th-order weights (also row 7 of A: FSAL).
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// 5th-order minus embedded 4th-order weights: the local error estimate.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// The dense-output coefficients of the 4th-order continuous extension (dopri5.f).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// DOPRI5's controller: h_new = h / fac with fac = err^alpha / err_old^beta / safety,
// clamped so that FAC_MIN <= h_new / h <= FAC_MAX.
const BETA: f64 = 0.04;
const ALPHA: f64 = 0.2 - 0.75 * BETA;
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
/// Floor of the previous error in the PI term (DOPRI5's `FACOLD`).
const ERR_OLD_MIN: f64 = 1e-4;

/// `h |lambda|` above this on the stability boundary of DOPRI5 (about 3.3 on the negative
/// real axis) counts as a stiff step. Undamped fast modes (imaginary eigenvalues) hold the
/// step lower, near `h omega ~ 1` where `|R(i h omega)|` starts to exceed 1, so for them
/// the test fires only when the tolerance is loose enough for stability, not accuracy,
/// to limit the step (measured on the test's stiff pair without its damper: fires at
/// rtol 1e-4 and 1e-6, not at 1e-9).
const STIFF_H_LAMBDA: f64 = 3.25;
/// Consecutive stiff steps before the warning.
const STIFF_STEPS: u32 = 15;
/// Consecutive non-stiff steps that clear the count.
const NONSTIFF_STEPS: u32 = 6;

/// The in-house explicit method (`method = "rk45"`). `opts.max_steps` bounds the attempted
/// steps, accepted or rejected (DOPRI5's `NMAX`).
#[derive(Debug, Clone, Default)]
pub(crate) struct Rk45 {
    resume: Option<StepState>,
}

impl Rk45 {
    /// A fresh integrator (starting from the given initial state).
    pub(crate) fn new() -> Self {
        Self::default()
    }

    /// An integrator whose next [`Integrator::integrate`] continues from `state` (taken
    /// after an accepted step of an earlier run): the steps, samples and statistics are
    /// those the earlier run would have produced had it not stopped. `t0` and `y0` must be
    /// `state.t` and `state.y`.
    pub(crate) fn resuming(state: StepState) -> Self {
        Self {
            resume: Some(state),
        }
    }
}

/// Stage vectors of one step (allocated once per integration).
struct Workspace {
    /// The state at the start of the step.
    y: Vec<f64>,
    /// The 5th-order solution at the end of the step (also the argument of stage 7).
    y_new: Vec<f64>,
    /// Arguments of stages 2-5.
    y_stage: Vec<f64>,
    /// Argument of stage 6 (kept for the stiffness test).
    y6: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    k5: Vec<f64>,
    k6: Vec<f64>,
    k7: Vec<f64>,
    /// Absolute tolerance per component ([`super::abs_tolerances`]).
    atol: Vec<f64>,
}

impl Workspace {
    fn new(atol: Vec<f64>) -> Self {
        let n = atol.len();
        let z = vec![0.0; n];
        Self {
            y: z.clone(),
            y_new: z.clone(),
            y_stage: z.clone(),
            y6: z.clone(),
            k1: z.clone(),
            k2: z.clone(),
            k3: z.clone(),
            k4: z.clone(),
            k5: z.clone(),
            k6: z.clone(),
            k7: z,
            atol,
        }
    }

    /// Stages 2-7 from `y`, `k1` and `h`: fills `k2..k7`, `y6`, `y_new`.
    fn stages(&mut self, sys: &mut FirstOrderSystem, t: f64, h: f64) -> Result<(), EvalError> {
        let w = self;
        combine(&w.y, h, &[(A21, &w.k1)], &mut w.y_stage);
        sys.rhs(t + C2 * h, &w.y_stage, &mut w.k2)?;
        combine(&w.y, h, &[(A31, &w.k1), (A32, &w.k2)], &mut w.y_stage);
        sys.rhs(t + C3 * h, &w.y_stage, &mut w.k3)?;
        combine(
            &w.y,
            h,
            &[(A41, &w.k1), (A42, &w.k2), (A43, &w.k3)],
            &mut w.y_stage,
        );
        sys.rhs(t + C4 * h, &w.y_stage, &mut w.k4)?;
        combine(
            &w.y,
            h,
            &[(A51, &w.k1), (A52, &w.k2), (A53, &w.k3), (A54, &w.k4)],
            &mut w.y_stage,
        );
        sys.rhs(t + C5 * h, &w.y_stage, &mut w.k5)?;
        combine(
            &w.y,
            h,
            &[
                (A61, &w.k1),
                (A62, &w.k2),
                (A63, &w.k3),
                (A64, &w.k4),
                (A65, &w.k5),
            ],
            &mut w.y6,
        );
        sys.rhs(t + h, &w.y6, &mut w.k6)?;
        combine(
            &w.y,
            h,
            &[
                (A71, &w.k1),
                (A73, &w.k3),
                (A74, &w.k4),
                (A75, &w.k5),
                (A76, &w.k6),
            ],
            &mut w.y_new,
        );
        sys.rhs(t + h, &w.y_new, &mut w.k7)
    }

    /// The weighted RMS norm of the local error estimate,
    /// `sqrt(mean((err_i / (atol_i + rtol max(|y_i|, |y_new_i|)))^2))`.
    fn error_norm(&self, h: f64, rtol: f64) -> f64 {
        let w = self;
        let mut sum = 0.0;
        for i in 0..w.y.len() {
            let err = h
                * (E1 * w.k1[i]
                    + E3 * w.k3[i]
                    + E4 * w.k4[i]
                    + E5 * w.k5[i]
                    + E6 * w.k6[i]
                    + E7 * w.k7[i]);
            let scale = w.atol[i] + rtol * w.y[i].abs().max(w.y_new[i].abs());
            sum += (err / scale).powi(2);
        }
        (sum / w.y.len() as f64).sqrt()
    }

    /// DOPRI5's estimate of `h |lambda|`: `h ||k7 - k6|| / ||y_new - y6||` (both stages
    /// are at `t + h`, so the ratio is the Jacobian's gain along `y_new - y6`).
    fn h_lambda(&self, h: f64) -> f64 {
        let w = self;
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..w.y.len() {
            num += (w.k7[i] - w.k6[i]).powi(2);
            den += (w.y_new[i] - w.y6[i]).powi(2);
        }
        // Hairer keeps the previous estimate when the denominator vanishes; a step whose
        // last two stages coincide carries no stiffness information, so count it as
        // non-stiff instead.
        if den > 0.0 {
            h.abs() * (num / den).sqrt()
        } else {
            0.0
        }
    }

    /// The continuous extension at `theta = (t - t_old) / h` into `out` (Hairer I,
    /// section II.6; `CONTD5` of dopri5.f).
    #[allow(clippy::needless_range_loop)] // nine arrays indexed alike
    fn dense_to(&self, theta: f64, h: f64, out: &mut [f64]) {
        let w = self;
        let theta1 = 1.0 - theta;
        for i in 0..w.y.len() {
            let ydiff = w.y_new[i] - w.y[i];
            let bspl = h * w.k1[i] - ydiff;
            let c4 = -h * w.k7[i] + ydiff - bspl;
            let c5 = h
                * (D1 * w.k1[i]
                    + D3 * w.k3[i]
                    + D4 * w.k4[i]
                    + D5 * w.k5[i]
                    + D6 * w.k6[i]
                    + D7 * w.k7[i]);
            out[i] = w.y[i] + theta * (ydiff + theta1 * (bspl + theta * (c4 + theta1 * c5)));
        }
    }

    /// Make the end of the accepted step the start of the next (FSAL: `k7` becomes `k1`).
    fn advance(&mut self) {
        std::mem::swap(&mut self.y, &mut self.y_new);
        std::mem::swap(&mut self.k1, &mut self.k7);
    }
}

/// `out = y + h sum_j a_j k_j`.
fn combine(y: &[f64], h: f64, terms: &[(f64, &Vec<f64>)], out: &mut [f64]) {
    for (i, o) in out.iter_mut().enumerate() {
        let mut s = 0.0;
        for (a, k) in terms {
            s += a * k[i];
        }
        *o = y[i] + h * s;
    }
}

/// Hairer's initial step (`HINIT` of dopri5.f): `h0 = 0.01 ||y|| / ||f||`, then one Euler
/// step to estimate `||y''||`, and `h = min(100 h0, (0.01 / max(||f||, ||y''||))^(1/5),
/// h_max)`. Norms are DOPRI5's (weighted, summed, not averaged). Uses `y_stage`, `k2`.
fn initial_step(
    w: &mut Workspace,
    sys: &mut FirstOrderSystem,
    t: f64,
    rtol: f64,
    h_max: f64,
) -> Result<f64, EvalError> {
    let n = w.y.len();
    let scale = |w: &Workspace, i: usize| w.atol[i] + rtol * w.y[i].abs();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..n {
        let sk = scale(w, i);
        dnf += (w.k1[i] / sk).powi(2);
        dny += (w.y[i] / sk).powi(2);
    }
    let h0 = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    }
    .min(h_max);
    combine(&w.y, h0, &[(1.0, &w.k1)], &mut w.y_stage);
    sys.rhs(t + h0, &w.y_stage, &mut w.k2)?;
    let mut der2 = 0.0;
    for i in 0..n {
        der2 += ((w.k2[i] - w.k1[i]) / scale(w, i)).powi(2);
    }
    let der2 = der2.sqrt() / h0;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / 5.0)
    };
    Ok((100.0 * h0).min(h1).min(h_max))
}

/// DOPRI5's stiffness test as a small state machine over the accepted steps.
#[derive(Debug, Default)]
struct StiffnessMonitor {
    stiff_run: u32,
    nonstiff_run: u32,
    fired: bool,
}

impl StiffnessMonitor {
    /// Record an accepted step's `h |lambda|`; true exactly once, on the step that
    /// completes the first run of [`STIFF_STEPS`] stiff steps.
    ///
    /// DOPRI5 runs the test every `nstiff`-th step (default 1000) and then on every step
    /// while suspicious; testing every step costs two `O(n)` sums, against six
    /// right-hand sides, and spots stiffness without the 1000-step delay.
    fn observe(&mut self, h_lambda: f64) -> bool {
        if h_lambda > STIFF_H_LAMBDA {
            self.nonstiff_run = 0;
            self.stiff_run += 1;
            if self.stiff_run == STIFF_STEPS && !self.fired {
                self.fired = true;
                return true;
            }
        } else {
            self.nonstiff_run += 1;
            if self.nonstiff_run == NONSTIFF_STEPS {
                self.stiff_run = 0;
            }
        }
        false
    }
}

/// One run of the method: the stages and the controller, stepped by [`drive`].
struct Dopri {
    w: Workspace,
    rtol: f64,
    initial_step: f64,
    err_old: f64,
    rejected_last: bool,
    stiffness: StiffnessMonitor,
}

impl Stepper for Dopri {
    const METHOD: Method = Method::Rk45;
    const ORDER: u32 = 5;
    const RESTART_ALWAYS: bool = false;
    const RESUMABLE: bool = true;

    fn init(&mut self, y0: &[f64], atol: Vec<f64>) {
        self.w = Workspace::new(atol);
        self.w.y.copy_from_slice(y0);
    }

    fn resume(&mut self, memory: &MethodMemory) -> bool {
        let MethodMemory::Rk45(m) = memory;
        if m.k1.len() != self.w.y.len() {
            return false;
        }
        self.w.k1.copy_from_slice(&m.k1);
        self.err_old = m.err_old;
        self.stiffness = StiffnessMonitor {
            stiff_run: m.stiff_run,
            nonstiff_run: m.nonstiff_run,
            fired: m.stiff_fired,
        };
        true
    }

    fn memory(&self) -> Option<MethodMemory> {
        Some(MethodMemory::Rk45(Rk45Memory {
            k1: self.w.k1.clone(),
            err_old: self.err_old,
            stiff_run: self.stiffness.stiff_run,
            nonstiff_run: self.stiffness.nonstiff_run,
            stiff_fired: self.stiffness.fired,
        }))
    }

    fn start(
        &mut self,
        sys: &mut FirstOrderSystem,
        t0: f64,
        h_max: f64,
    ) -> Result<f64, FailureKind> {
        sys.rhs(t0, &self.w.y, &mut self.w.k1)?;
        Ok(if self.initial_step > 0.0 {
            self.initial_step.min(h_max)
        } else {
            initial_step(&mut self.w, sys, t0, self.rtol, h_max)?
        })
    }

    fn too_small(&self, t: f64, h: f64, _t_end: f64) -> bool {
        0.1 * h.abs() <= t.abs() * f64::EPSILON
    }

    fn attempt(
        &mut self,
        sys: &mut FirstOrderSystem,
        (t, h): (f64, f64),
        h_max: f64,
        stats: &mut Stats,
    ) -> Result<Attempt, FailureKind> {
        self.w.stages(sys, t, h)?;
        let mut err = self.w.error_norm(h, self.rtol);
        if !err.is_finite() {
            // Only an overflow of the sum can get here (the stages are finite): reject
            // with the largest reduction.
            err = f64::MAX;
        }
        let err_alpha = err.powf(ALPHA);
        if err > 1.0 {
            // Pure I-controller after a failure (no credit from the PI term).
            self.rejected_last = true;
            let h_new = h / (1.0 / FAC_MIN).min(err_alpha / SAFETY);
            return Ok(Attempt::Rejected(Ok(h_new)));
        }
        let fac =
            (err_alpha / self.err_old.powf(BETA) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
        self.err_old = err.max(ERR_OLD_MIN);
        // Reported by the run as a warning (summary.json, the CLI), not here: a library
        // prints nothing.
        if self.stiffness.observe(self.w.h_lambda(h)) {
            stats.stiffness_detected = true;
        }
        let mut h_new = (h / fac).min(h_max);
        if self.rejected_last {
            // No growth right after a rejection.
            h_new = h_new.min(h);
        }
        self.rejected_last = false;
        Ok(Attempt::Accepted { next_h: h_new })
    }

    fn state(&self) -> &[f64] {
        &self.w.y
    }

    fn end(&self) -> &[f64] {
        &self.w.y_new
    }

    fn dense(&self, theta: f64, h: f64, out: &mut [f64]) {
        self.w.dense_to(theta, h, out);
    }

    fn advance(&mut self, _h: f64) {
        self.w.advance();
    }

    fn restart(&mut self, sys: &mut FirstOrderSystem, t: f64, y: &[f64]) -> Result<(), EvalError> {
        // A fresh first stage under the new law.
        self.w.y.copy_from_slice(y);
        sys.rhs(t, &self.w.y, &mut self.w.k1)
    }
}

impl Integrator for Rk45 {
    fn reports_step_state(&self) -> bool {
        true
    }

    fn integrate(
        &mut self,
        sys: &mut FirstOrderSystem,
        t0: f64,
        y0: &[f64],
        opts: &SolverOptions,
        interval: f64,
        sink: &mut dyn SampleSink,
    ) -> Result<Solution, SolveError> {
        let mut stepper = Dopri {
            w: Workspace::new(Vec::new()),
            rtol: opts.rtol,
            initial_step: opts.initial_step,
            err_old: ERR_OLD_MIN,
            rejected_last: false,
            stiffness: StiffnessMonitor::default(),
        };
        let start = Start {
            t0,
            y0,
            opts,
            interval,
            resume: self.resume.take(),
        };
        drive(&mut stepper, sys, start, sink)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The tableau's order conditions (Hairer I, section II.2) catch a mistyped
    // coefficient: all are identities in exact arithmetic, so the tolerance is round-off
    // (coefficients ~10, a handful of products: 1e-13).
    const TOL: f64 = 1e-13;

    fn tableau() -> ([f64; 7], [[f64; 7]; 7], [f64; 7], [f64; 7]) {
        let c = [0.0, C2, C3, C4, C5, 1.0, 1.0];
        let a = [
            [0.0; 7],
            [A21, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [A31, A32, 0.0, 0.0, 0.0, 0.0, 0.0],
            [A41, A42, A43, 0.0, 0.0, 0.0, 0.0],
            [A51, A52, A53, A54, 0.0, 0.0, 0.0],
            [A61, A62, A63, A64, A65, 0.0, 0.0],
            [A71, 0.0, A73, A74, A75, A76, 0.0],
        ];
        let b = a[6];
        let e = [E1, 0.0, E3, E4, E5, E6, E7];
        let b_hat = std::array::from_fn(|i| b[i] - e[i]);
        (c, a, b, b_hat)
    }

    /// The conditions of order <= 5 that involve only bushy trees and the chain
    /// `b A c` family: enough to pin every entry of the tableau.
    fn order_conditions(c: &[f64; 7], a: &[[f64; 7]; 7], b: &[f64; 7], order: usize) {
        let dot = |u: &[f64; 7], v: &[f64; 7]| u.iter().zip(v).map(|(x, y)| x * y).sum::<f64>();
        let pow = |k: i32| std::array::from_fn::<f64, 7, _>(|i| c[i].powi(k));
        let ac = |v: &[f64; 7]| std::array::from_fn::<f64, 7, _>(|i| dot(&a[i], v));
        for k in 0..order {
            // sum b c^k = 1 / (k + 1)
            let lhs = dot(b, &pow(k as i32));
            assert!((lhs - 1.0 / (k + 1) as f64).abs() < TOL, "b c^{k}: {lhs}");
        }
        if order >= 3 {
            assert!((dot(b, &ac(&pow(1))) - 1.0 / 6.0).abs() < TOL);
        }
        if order >= 4 {
            assert!((dot(b, &ac(&pow(2))) - 1.0 / 12.0).abs() < TOL);
            assert!((dot(b, &ac(&ac(&pow(1)))) - 1.0 / 24.0).abs() < TOL);
            let bc: [f64; 7] = std::array::from_fn(|i| b[i] * c[i]);
            assert!((dot(&bc, &ac(&pow(1))) - 1.0 / 8.0).abs() < TOL);
        }
        if order >= 5 {
            assert!((dot(b, &ac(&pow(3))) - 1.0 / 20.0).abs() < TOL);
            assert!((dot(b, &ac(&ac(&ac(&pow(1))))) - 1.0 / 120.0).abs() < TOL);
            let bc2: [f64; 7] = std::array::from_fn(|i| b[i] * c[i] * c[i]);
            assert!((dot(&bc2, &ac(&pow(1))) - 1.0 / 10.0).abs() < TOL);
        }
    }

    #[test]
    fn tableau_satisfies_order_conditions() {
        let (c, a, b, b_hat) = tableau();
        for i in 1..7 {
            let row: f64 = a[i].iter().sum();
            assert!(
                (row - c[i]).abs() < TOL,
                "row {i} sums to {row}, c = {}",
                c[i]
            );
        }
        order_conditions(&c, &a, &b, 5);
        order_conditions(&c, &a, &b_hat, 4);
        // The embedded pair is really of order 4, not 5: sum b_hat c^4 != 1/5.
        let d: f64 = (0..7).map(|i| b_hat[i] * c[i].powi(4)).sum();
        assert!((d - 0.2).abs() > 1e-4);
    }

    /// The continuous extension, applied to `y' = 1, 2t, 3t^2, 4t^3` over one step,
    /// must be exact (it has order 4) at every theta; checked through `dense_to`.
    #[test]
    fn dense_output_is_exact_for_quartic_solutions() {
        let (c, a, _, _) = tableau();
        let h = 0.7;
        for deg in 0..=3 {
            let f = |t: f64| (deg + 1) as f64 * t.powi(deg);
            let exact = |t: f64| t.powi(deg + 1);
            let mut w = Workspace::new(vec![1.0]);
            // y(0) = 0; the stages of a time-only RHS are f(c_i h).
            let k: Vec<f64> = c.iter().map(|ci| f(ci * h)).collect();
            w.y[0] = 0.0;
            w.y_new[0] = h * (0..7).map(|j| a[6][j] * k[j]).sum::<f64>();
            for (slot, kj) in [
                &mut w.k1, &mut w.k2, &mut w.k3, &mut w.k4, &mut w.k5, &mut w.k6, &mut w.k7,
            ]
            .into_iter()
            .zip(&k)
            {
                slot[0] = *kj;
            }
            for s in 0..=10 {
                let theta = s as f64 / 10.0;
                let mut out = [0.0];
                w.dense_to(theta, h, &mut out);
                let e = (out[0] - exact(theta * h)).abs();
                assert!(e < 1e-14, "degree {deg}, theta {theta}: error {e:e}");
            }
        }
    }

    #[test]
    fn stiffness_monitor_counts_15_stiff_steps_and_resets_after_6_nonstiff() {
        let mut m = StiffnessMonitor::default();
        // 14 stiff, then 5 non-stiff (not enough to reset), then 1 stiff completes 15.
        for _ in 0..14 {
            assert!(!m.observe(4.0));
        }
        for _ in 0..5 {
            assert!(!m.observe(1.0));
        }
        assert!(m.observe(4.0), "the 15th stiff step fires");
        assert!(!m.observe(4.0), "fires once only");
        let mut m = StiffnessMonitor::default();
        for _ in 0..14 {
            m.observe(4.0);
        }
        for _ in 0..6 {
            m.observe(1.0);
        }
        for _ in 0..14 {
            assert!(
                !m.observe(4.0),
                "the count restarted after 6 non-stiff steps"
            );
        }
        assert!(m.observe(4.0));
    }
}
