//! The generalized-alpha method on the model's own second-order form, adaptive, with dense output
//! and located switches (docs/methods.md, "Generalized-alpha"). Vectors allocated once per call.

use super::driver::{drive, Attempt, Start, Stepper};
use super::{FailureKind, Integrator, SampleSink, Solution, SolveError, Stats};
use crate::config::{Method, SolverOptions};
use crate::problem::{EvalError, FirstOrderSystem, NewtonMatrix};

/// The parameters of the generalized-alpha method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Coefficients {
    /// Weight of the old acceleration at the intermediate point.
    pub alpha_m: f64,
    /// Weight of the old displacement and velocity at the intermediate point.
    pub alpha_f: f64,
    /// Newmark's `gamma`.
    pub gamma: f64,
    /// Newmark's `beta`.
    pub beta: f64,
}

impl Coefficients {
    /// Chung & Hulbert's optimal choice for the spectral radius `rho_inf` in [0, 1] at
    /// `omega h -> infinity`: `alpha_m = (2 rho - 1) / (rho + 1)`, `alpha_f = rho / (rho +
    /// 1)`, `gamma = 1/2 - alpha_m + alpha_f` (second order), `beta = (1 - alpha_m +
    /// alpha_f)^2 / 4` (unconditional stability with the most high-frequency dissipation
    /// for the least low-frequency dissipation). `rho_inf = 1` is the trapezoidal rule.
    pub(crate) fn from_rho_inf(rho: f64) -> Self {
        let alpha_m = (2.0 * rho - 1.0) / (rho + 1.0);
        let alpha_f = rho / (rho + 1.0);
        let gamma = 0.5 - alpha_m + alpha_f;
        let beta = 0.25 * (1.0 - alpha_m + alpha_f).powi(2);
        Self {
            alpha_m,
            alpha_f,
            gamma,
            beta,
        }
    }

    /// The constant `C` of the displacement's local error `C h^3 q'''`.
    ///
    /// The algorithmic acceleration lags the true one: `a_n = q''(t_n + delta h) + O(h^2)`
    /// with `delta = alpha_m - alpha_f` (substitute it into the balance at the
    /// intermediate point). Then the update of `q` reproduces the Taylor series up to
    /// `h^2 q''` and leaves `(beta + delta / 2 - 1/6) h^3 q'''`. For `delta = 0`
    /// (`rho_inf = 1`) this is Zienkiewicz & Xie's `(beta - 1/6)`; for `rho_inf < 1` their
    /// constant would overestimate the error (5/18 against 1/9 at `rho_inf = 0.5`).
    pub(crate) fn error_constant(&self) -> f64 {
        self.beta + 0.5 * (self.alpha_m - self.alpha_f) - 1.0 / 6.0
    }

    /// The constant `C_v` of the velocity's local error `C_v h^3 q''''`.
    ///
    /// With the same lag (`a_n = q''(t_n + delta h)`), the update
    /// `v_n + h ((1 - gamma) a_n + gamma a_{n+1})` reproduces the Taylor series of `v` up
    /// to `h^2 q'''` (second order: `gamma + delta = 1/2`) and leaves
    /// `(((1 - gamma) delta^2 + gamma (1 + delta)^2) / 2 - 1/6) h^3 q''''`, which is
    /// `1/12 - delta^2 / 2` on the second-order family. Without this term in the test the
    /// velocities, whose error is as large as the displacements' times the frequency,
    /// go unchecked: on the undamped stiff target (BENCHMARKS.md) galpha was 3x less
    /// accurate than IDA at one rtol.
    pub(crate) fn velocity_error_constant(&self) -> f64 {
        let delta = self.alpha_m - self.alpha_f;
        ((1.0 - self.gamma) * delta * delta + self.gamma * (1.0 + delta).powi(2)) / 2.0 - 1.0 / 6.0
    }
}

// The Newton iteration (after IDA's, Hindmarsh et al. 2005): converged when the
// correction's weighted norm times `rate / (1 - rate)` (the distance left to the solution
// of a contraction of that rate) is below NEWTON_TOL of the error tolerance; the rate is
// carried from step to step, so that a step whose first correction is small enough ends
// after one iteration; FRESH_RATE_FACTOR is `rate / (1 - rate)` assumed after fresh blocks
// (IDA's 20). At most NEWTON_MAX_ITERS iterations; a rate above NEWTON_DIVERGENCE fails.
const NEWTON_TOL: f64 = 0.33;
const FRESH_RATE_FACTOR: f64 = 20.0;
const NEWTON_MAX_ITERS: u32 = 4;
const NEWTON_DIVERGENCE: f64 = 0.9;
/// The least contraction rate assumed: a rate measured on a nearly linear step (1e-8)
/// would otherwise let the next steps end after one correction of any size.
const RATE_FLOOR: f64 = 0.1;
/// A converged iteration slower than this asks for fresh blocks at the next step.
const SLOW_RATE: f64 = 0.5;
/// Steps after which the blocks are re-evaluated in any case (CVODE's `MSBP`): the
/// carried rate is only measured on steps of two or more iterations.
const JACOBIAN_MAX_AGE: u32 = 20;
/// Step reduction after a Newton failure with fresh blocks (CVODE's `ETACF`).
const CONVERGENCE_CUT: f64 = 0.25;
/// Failures of one step before the run fails (CVODE's `MXNCF`, `MXNEF`).
const MAX_CONVERGENCE_FAILURES: u32 = 10;
const MAX_ERROR_FAILURES: u32 = 7;
/// Error-test failures of one step after which the step starts afresh from the true
/// acceleration at its start, without history (`Alpha::reset_history`).
///
/// The method's acceleration `a_n` is its own (algorithmic) one: smooth, it trails the
/// true `f(q_n, v_n)` by `O(h)`, but after a kink of the force (a slack element
/// re-tensioning, the element-scale ringing a snap leaves) by a finite amount. Then as
/// `h -> 0` the step's `a_{n+1} - a_n` tends to `(f - a_n) / (1 - alpha_m)`, not to zero, and
/// the error estimate (`h^3` times the second difference of the accelerations) falls only
/// like `h`: measured on `cases/slack/air-lift.toml` at t = 5.5157 s, seven rejections
/// each shrinking `h` by 0.8 took the estimate from 1.46 to 1.02 and the run failed. The
/// true acceleration there restores the `h^3` fall (what a restart at a located switch
/// does already).
const HISTORY_RESET_FAILURES: u32 = 2;

// The step-size controller on the error estimate (local error O(h^3), k = 3): Gustafsson's
// PI controller, h_new = h SAFETY err^(-0.7/k) err_old^(0.4/k) (Hairer & Wanner II,
// section IV.2), within [FAC_MIN, FAC_MAX] of h; after a rejection the elementary
// h SAFETY err^(-1/k), never growing. The elementary controller alone, measured on
// `heave-600s`, rejected 25-40 % of the steps (the estimate jumps 10x for 1.5x in h where
// the first axial mode is at omega h ~ 1.5); the PI one 1-4 % at the same error.
// An increase below GROWTH_DEADBAND is not taken (each change of h costs a
// refactorisation and unsettles the modified Newton iteration).
const SAFETY: f64 = 0.9;
const PI_INTEGRAL: f64 = 0.7 / 3.0;
const PI_PROPORTIONAL: f64 = 0.4 / 3.0;
/// Floor of the previous error in the PI term (as RK45's).
const ERR_OLD_MIN: f64 = 1e-4;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 5.0;
const GROWTH_DEADBAND: f64 = 1.2;

/// The generalized-alpha integrator (`method = "galpha"`). `opts.rho_inf` selects the
/// dissipation, `opts.max_steps` bounds the attempted steps (accepted or rejected).
#[derive(Debug, Clone, Default)]
pub(crate) struct GeneralizedAlpha {
    fixed_step: Option<f64>,
}

impl GeneralizedAlpha {
    /// The adaptive method.
    pub(crate) fn new() -> Self {
        Self::default()
    }

    /// The method at the constant step `h` without error control (the last step shortened
    /// to land on `t_end`): for convergence and stability studies.
    #[cfg(test)] // used only by the in-crate tests (src/tests)
    pub(crate) fn with_fixed_step(h: f64) -> Self {
        Self {
            fixed_step: Some(h),
        }
    }
}

/// The vectors of one run (allocated once per integration).
struct Workspace {
    n: usize,
    /// The state `(q, v)` at the start of the step.
    y: Vec<f64>,
    /// The algorithmic acceleration at the start of the step.
    a: Vec<f64>,
    /// The state at the end of the step (the Newton iterate).
    y_new: Vec<f64>,
    /// The acceleration at the end of the step.
    a_new: Vec<f64>,
    /// The state and acceleration at the intermediate point.
    y_mid: Vec<f64>,
    a_mid: Vec<f64>,
    /// The residual, then the Newton correction of `q`.
    r: Vec<f64>,
    /// Absolute tolerance per component ([`super::abs_tolerances`]).
    atol: Vec<f64>,
    /// `(a_n - a_{n-1}) / h_{n-1}` of the last accepted step, for the velocity's error.
    jerk_prev: Vec<f64>,
    /// `h_{n-1}`, `None` before the first step and after a restart (no history).
    h_prev: Option<f64>,
}

impl Workspace {
    fn new(atol: Vec<f64>) -> Self {
        let n = atol.len() / 2;
        Self {
            n,
            y: vec![0.0; 2 * n],
            a: vec![0.0; n],
            y_new: vec![0.0; 2 * n],
            a_new: vec![0.0; n],
            y_mid: vec![0.0; 2 * n],
            a_mid: vec![0.0; n],
            r: vec![0.0; n],
            atol,
            jerk_prev: vec![0.0; n],
            h_prev: None,
        }
    }

    /// The predictor `a_{n+1} = a_n`: `q = q_n + h v_n + h^2/2 a_n`, `v = v_n + h a_n`.
    fn predict(&mut self, h: f64) {
        let n = self.n;
        let (q, v) = self.y.split_at(n);
        let (qn, vn) = self.y_new.split_at_mut(n);
        for i in 0..n {
            let a = self.a[i];
            qn[i] = q[i] + h * v[i] + 0.5 * h * h * a;
            vn[i] = v[i] + h * a;
            self.a_new[i] = a;
        }
    }

    /// The intermediate point of the current iterate.
    fn midpoint(&mut self, c: &Coefficients) {
        let (wf, wm) = (1.0 - c.alpha_f, 1.0 - c.alpha_m);
        for ((m, new), old) in self.y_mid.iter_mut().zip(&self.y_new).zip(&self.y) {
            *m = wf * new + c.alpha_f * old;
        }
        for ((m, new), old) in self.a_mid.iter_mut().zip(&self.a_new).zip(&self.a) {
            *m = wm * new + c.alpha_m * old;
        }
    }

    /// Apply the correction `dq = self.r` of `q_{n+1}` (with its consequences for `v` and
    /// `a`); returns its weighted RMS norm over `q`, the iteration's unknown (the velocity
    /// follows from it by `gamma / (beta h)`: measured in the velocity's weights too, the
    /// correction held the iteration to 3.3 residuals per step on the stiff target, against
    /// 1.05, BENCHMARKS.md "Generalized-alpha").
    fn correct(&mut self, c: &Coefficients, h: f64, rtol: f64) -> f64 {
        let n = self.n;
        let dv_dq = c.gamma / (c.beta * h);
        let da_dq = 1.0 / (c.beta * h * h);
        let mut sum = 0.0;
        for i in 0..n {
            let dq = self.r[i];
            self.y_new[i] += dq;
            self.y_new[n + i] += dv_dq * dq;
            self.a_new[i] += da_dq * dq;
            let wq = self.atol[i] + rtol * self.y[i].abs();
            sum += (dq / wq).powi(2);
        }
        (sum / n as f64).sqrt()
    }

    /// The weighted RMS norm of the local error estimate: the displacement's
    /// `C h^2 (a_{n+1} - a_n)` (`C h^3 q'''`, with `q''' ~ (a_{n+1} - a_n) / h`) and, once
    /// a previous step is known, the velocity's `C_v h^3 q''''` with `q''''` the second
    /// divided difference of the accelerations at `t_{n-1}, t_n, t_{n+1}`; over `q` alone
    /// on the first step (and after a restart), over `(q, v)` after it.
    fn error_norm(&self, c: &Coefficients, h: f64, rtol: f64) -> f64 {
        let n = self.n;
        let (c_q, c_v) = (c.error_constant(), c.velocity_error_constant());
        let mut sum = 0.0;
        for i in 0..n {
            let e = c_q * h * h * (self.a_new[i] - self.a[i]);
            let w = self.atol[i] + rtol * self.y[i].abs().max(self.y_new[i].abs());
            sum += (e / w).powi(2);
        }
        let Some(h_prev) = self.h_prev else {
            return (sum / n as f64).sqrt();
        };
        let (v, v_new) = (&self.y[n..], &self.y_new[n..]);
        for i in 0..n {
            let jerk = (self.a_new[i] - self.a[i]) / h;
            let snap = 2.0 * (jerk - self.jerk_prev[i]) / (h + h_prev);
            let e = c_v * h * h * h * snap;
            let w = self.atol[n + i] + rtol * v[i].abs().max(v_new[i].abs());
            sum += (e / w).powi(2);
        }
        (sum / (2 * n) as f64).sqrt()
    }

    /// Keep the accepted step's jerk `(a_{n+1} - a_n) / h` for the next velocity error.
    fn remember_step(&mut self, h: f64) {
        for ((j, new), old) in self.jerk_prev.iter_mut().zip(&self.a_new).zip(&self.a) {
            *j = (new - old) / h;
        }
        self.h_prev = Some(h);
    }

    /// The cubic Hermite interpolant of `(q, v)` at both ends of the step `[t, t + h]`, at
    /// the fraction `theta`, into `out` (`q` to `O(h^4)`, its derivative `v` to `O(h^3)`).
    fn dense_to(&self, theta: f64, h: f64, out: &mut [f64]) {
        let n = self.n;
        let s = theta;
        let (h00, h10, h01, h11) = (
            (2.0 * s - 3.0) * s * s + 1.0,
            ((s - 2.0) * s + 1.0) * s,
            (3.0 - 2.0 * s) * s * s,
            (s - 1.0) * s * s,
        );
        let (d00, d10, d11) = (
            6.0 * (s - 1.0) * s,
            (3.0 * s - 4.0) * s + 1.0,
            (3.0 * s - 2.0) * s,
        );
        let (q0, v0) = self.y.split_at(n);
        let (q1, v1) = self.y_new.split_at(n);
        let (oq, ov) = out.split_at_mut(n);
        for i in 0..n {
            oq[i] = h00 * q0[i] + h10 * h * v0[i] + h01 * q1[i] + h11 * h * v1[i];
            ov[i] = d00 * (q0[i] - q1[i]) / h + d10 * v0[i] + d11 * v1[i];
        }
    }
}

/// How one Newton iteration ended.
enum Newton {
    Converged { iterations: u32, rate: f64 },
    Failed { iterations: u32 },
}

/// The run's state between steps beyond the vectors: the Newton matrix's validity and the
/// iteration's memory.
struct NewtonState {
    /// The step the factored matrix is for (`None`: nothing factored).
    factored_h: Option<f64>,
    /// The blocks must be re-evaluated before the next iteration.
    refresh: bool,
    /// The blocks were evaluated in the current step attempt.
    fresh: bool,
    /// `rate / (1 - rate)` of the last contraction rate measured.
    ss: f64,
    /// Accepted steps since the blocks were evaluated.
    age: u32,
}

/// One run: the method's coefficients and the relative tolerance.
struct Run {
    c: Coefficients,
    rtol: f64,
}

impl Run {
    /// Solve the step `[t, t + h]` from the predictor; `Err` only for an unrecoverable
    /// model failure, a recoverable one (a singular Newton matrix) counts as not converged.
    fn newton(
        &self,
        sys: &mut FirstOrderSystem,
        w: &mut Workspace,
        ns: &mut NewtonState,
        t: f64,
        h: f64,
        last_recoverable: &mut Option<EvalError>,
    ) -> Result<Newton, EvalError> {
        let c = &self.c;
        let n = w.n;
        let a_c = c.gamma / (c.beta * h);
        let b_c = (1.0 - c.alpha_m) / ((1.0 - c.alpha_f) * c.beta * h * h);
        // The step's Newton matrix `K + a_c C + b_c M` (the derivative of the residual at
        // the midpoint with respect to `q_{n+1}`, over `1 - alpha_f`).
        let newton = NewtonMatrix {
            m: b_c,
            c: a_c,
            k: 1.0,
        };
        let t_mid = t + (1.0 - c.alpha_f) * h;
        w.predict(h);
        let mut del_first = 0.0;
        for m in 0..NEWTON_MAX_ITERS {
            w.midpoint(c);
            let (q, v) = w.y_mid.split_at(n);
            if ns.refresh || ns.factored_h.is_none() {
                ns.factored_h = None;
                match sys
                    .jacobian(t_mid, q, v, &w.a_mid)
                    .and_then(|()| sys.factor_newton(t_mid, newton))
                {
                    Ok(()) => {}
                    Err(e) if e.is_recoverable() => {
                        *last_recoverable = Some(e);
                        return Ok(Newton::Failed { iterations: m });
                    }
                    Err(e) => return Err(e),
                }
                ns.factored_h = Some(h);
                ns.refresh = false;
                ns.fresh = true;
                ns.age = 0;
                ns.ss = FRESH_RATE_FACTOR;
            } else if ns.factored_h != Some(h) {
                ns.factored_h = None;
                if let Err(e) = sys.factor_newton(t_mid, newton) {
                    *last_recoverable = Some(e);
                    return Ok(Newton::Failed { iterations: m });
                }
                ns.factored_h = Some(h);
            }
            sys.force_residual(t_mid, q, v, &w.a_mid, &mut w.r)?;
            sys.solve_newton(&mut w.r);
            // d r / d q_{n+1} = (1 - alpha_f) (K + a_c C + b_c M): the correction.
            let scale = -1.0 / (1.0 - c.alpha_f);
            for x in w.r.iter_mut() {
                *x *= scale;
            }
            let del = w.correct(c, h, self.rtol);
            if !del.is_finite() {
                return Ok(Newton::Failed { iterations: m + 1 });
            }

            let mut rate = 0.0;
            if m == 0 {
                del_first = del;
            } else {
                rate = (del / del_first).powf(1.0 / f64::from(m));
                if rate > NEWTON_DIVERGENCE {
                    return Ok(Newton::Failed { iterations: m + 1 });
                }
                let r = rate.max(RATE_FLOOR);
                ns.ss = r / (1.0 - r);
            }
            if ns.ss * del <= NEWTON_TOL || del == 0.0 {
                return Ok(Newton::Converged {
                    iterations: m + 1,
                    rate,
                });
            }
        }
        Ok(Newton::Failed {
            iterations: NEWTON_MAX_ITERS,
        })
    }
}

/// The first step: the larger change, by velocity or by acceleration, of the weighted
/// displacement equals the tolerance (the controller corrects it within a few steps).
fn initial_step(w: &Workspace, rtol: f64, h_max: f64) -> f64 {
    let n = w.n;
    let (mut dv, mut da) = (0.0, 0.0);
    for i in 0..n {
        let wq = w.atol[i] + rtol * w.y[i].abs();
        dv += (w.y[n + i] / wq).powi(2);
        da += (w.a[i] / wq).powi(2);
    }
    let (dv, da) = ((dv / n as f64).sqrt(), (da / n as f64).sqrt());
    let by_v = if dv > 0.0 { 1.0 / dv } else { f64::INFINITY };
    let by_a = if da > 0.0 {
        (2.0 / da).sqrt()
    } else {
        f64::INFINITY
    };
    let h = by_v.min(by_a);
    if h.is_finite() {
        h.min(h_max)
    } else {
        1e-3 * h_max
    }
}

/// One run of the method: its coefficients, vectors, Newton matrix and controller,
/// stepped by [`drive`].
struct Alpha {
    run: Run,
    fixed_step: Option<f64>,
    initial_step: f64,
    w: Workspace,
    ns: NewtonState,
    /// Failures of the current step, by kind.
    convergence_failures: u32,
    error_failures: u32,
    last_recoverable: Option<EvalError>,
    err_old: f64,
}

impl Stepper for Alpha {
    const METHOD: Method = Method::Galpha;
    const ORDER: u32 = 2;
    // Its error estimate differences the last two steps' accelerations, which a switch (a
    // kink of the acceleration even where the force is C^1) can make meaningless: then the
    // error test fails twice and the step starts afresh (HISTORY_RESET_FAILURES). A
    // restart at every switch instead made every step a restart where the rope chatters
    // (`bilinear-air`: 661,020 restarts in 668,904 steps to 2.67 s, stopped at 1e6 attempts).
    const RESTART_ALWAYS: bool = false;

    fn check(&self) -> Result<(), String> {
        match self.fixed_step {
            Some(h) if !(h.is_finite() && h > 0.0) => {
                Err(format!("the fixed step {h} s must be positive"))
            }
            _ => Ok(()),
        }
    }

    fn init(&mut self, y0: &[f64], atol: Vec<f64>) {
        self.w = Workspace::new(atol);
        self.w.y.copy_from_slice(y0);
    }

    fn start(
        &mut self,
        sys: &mut FirstOrderSystem,
        t0: f64,
        h_max: f64,
    ) -> Result<f64, FailureKind> {
        // The initial acceleration from the model (second order needs the true one).
        let w = &mut self.w;
        let (q, v) = w.y.split_at(w.n);
        sys.acceleration(t0, q, v, &mut w.a)
            .map_err(FailureKind::Initial)?;
        Ok(match self.fixed_step {
            Some(h) => h,
            None if self.initial_step > 0.0 => self.initial_step.min(h_max),
            None => initial_step(w, self.run.rtol, h_max),
        })
    }

    fn too_small(&self, t: f64, h: f64, t_end: f64) -> bool {
        h <= 16.0 * f64::EPSILON * t.abs().max(t_end.abs())
    }

    fn attempt(
        &mut self,
        sys: &mut FirstOrderSystem,
        (t, h): (f64, f64),
        h_max: f64,
        stats: &mut Stats,
    ) -> Result<Attempt, FailureKind> {
        let ns = &mut self.ns;
        ns.fresh = false;
        let outcome = self
            .run
            .newton(sys, &mut self.w, ns, t, h, &mut self.last_recoverable)?;
        let rate = match outcome {
            Newton::Converged { iterations, rate } => {
                stats.nonlinear_iterations += u64::from(iterations);
                rate
            }
            Newton::Failed { iterations } => {
                stats.nonlinear_iterations += u64::from(iterations);
                stats.nonlinear_convergence_failures += 1;
                // Stale blocks: re-evaluate them and retry the same step; fresh ones: a
                // smaller step.
                ns.refresh = true;
                if !ns.fresh {
                    return Ok(Attempt::Again);
                }
                self.convergence_failures += 1;
                if self.fixed_step.is_some()
                    || self.convergence_failures >= MAX_CONVERGENCE_FAILURES
                {
                    return Ok(Attempt::Rejected(Err(FailureKind::Convergence {
                        last_recoverable: self.last_recoverable.take(),
                    })));
                }
                return Ok(Attempt::Rejected(Ok(h * CONVERGENCE_CUT)));
            }
        };

        let err = if self.fixed_step.is_some() {
            0.0
        } else {
            let e = self.w.error_norm(&self.run.c, h, self.run.rtol);
            if e.is_finite() {
                e
            } else {
                f64::MAX
            }
        };
        // The controller's factor for an error O(h^3): PI after an accepted step,
        // elementary (and never growing) after a rejection.
        if err > 1.0 {
            let fac = (SAFETY * err.powf(-1.0 / 3.0)).clamp(FAC_MIN, 1.0);
            stats.error_test_failures += 1;
            self.error_failures += 1;
            if self.error_failures >= MAX_ERROR_FAILURES {
                return Ok(Attempt::Rejected(Err(FailureKind::ErrorTest {
                    last_recoverable: self.last_recoverable.take(),
                })));
            }
            if self.error_failures == HISTORY_RESET_FAILURES {
                self.reset_history(sys, t)?;
            }
            // Smaller steps change the matrix: its blocks need not.
            return Ok(Attempt::Rejected(Ok(h * fac)));
        }
        let fac = (SAFETY * err.powf(-PI_INTEGRAL) * self.err_old.powf(PI_PROPORTIONAL))
            .clamp(FAC_MIN, FAC_MAX);
        self.err_old = err.max(ERR_OLD_MIN);
        let rejected_before = self.error_failures + self.convergence_failures > 0;
        self.convergence_failures = 0;
        self.error_failures = 0;
        ns.age += 1;
        if rate > SLOW_RATE || ns.age >= JACOBIAN_MAX_AGE {
            ns.refresh = true;
        }
        let next_h = match self.fixed_step {
            Some(hf) => hf,
            // The planned step, not the one clipped for a sample or the end.
            // No growth right after a rejection (it would likely be rejected again).
            None if rejected_before && fac > 1.0 => h,
            None if (1.0..GROWTH_DEADBAND).contains(&fac) => h,
            None => (h * fac).min(h_max),
        };
        Ok(Attempt::Accepted { next_h })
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

    fn advance(&mut self, h: f64) {
        let w = &mut self.w;
        w.remember_step(h);
        std::mem::swap(&mut w.y, &mut w.y_new);
        std::mem::swap(&mut w.a, &mut w.a_new);
    }

    fn restart(&mut self, sys: &mut FirstOrderSystem, t: f64, y: &[f64]) -> Result<(), EvalError> {
        // Under the new law: the true acceleration there, fresh blocks, no history.
        self.w.y.copy_from_slice(y);
        self.reset_history(sys, t)
    }
}

impl Alpha {
    /// Start afresh from the current state at `t`: the true acceleration there, fresh
    /// blocks, no history (at a restart, and after [`HISTORY_RESET_FAILURES`]).
    fn reset_history(&mut self, sys: &mut FirstOrderSystem, t: f64) -> Result<(), EvalError> {
        let w = &mut self.w;
        let (q, v) = w.y.split_at(w.n);
        sys.acceleration(t, q, v, &mut w.a)?;
        self.ns.refresh = true;
        w.h_prev = None;
        Ok(())
    }
}

impl Integrator for GeneralizedAlpha {
    fn integrate(
        &mut self,
        sys: &mut FirstOrderSystem,
        t0: f64,
        y0: &[f64],
        opts: &SolverOptions,
        interval: f64,
        sink: &mut dyn SampleSink,
    ) -> Result<Solution, SolveError> {
        let mut stepper = Alpha {
            run: Run {
                c: Coefficients::from_rho_inf(opts.rho_inf),
                rtol: opts.rtol,
            },
            fixed_step: self.fixed_step,
            initial_step: opts.initial_step,
            w: Workspace::new(Vec::new()),
            ns: NewtonState {
                factored_h: None,
                refresh: true,
                fresh: false,
                ss: FRESH_RATE_FACTOR,
                age: 0,
            },
            convergence_failures: 0,
            error_failures: 0,
            last_recoverable: None,
            err_old: 1.0,
        };
        let start = Start {
            t0,
            y0,
            opts,
            interval,
            resume: None,
        };
        drive(&mut stepper, sys, start, sink)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The coefficients of the two ends of the family, from Chung & Hulbert's table:
    /// `rho_inf = 1` is the trapezoidal rule (`alpha_m = alpha_f = 1/2`, `gamma = 1/2`,
    /// `beta = 1/4`); `rho_inf = 0`: `alpha_m = -1`, `alpha_f = 0`, `gamma = 3/2`,
    /// `beta = 1`. Every member is second order (`gamma = 1/2 - alpha_m + alpha_f`).
    #[test]
    fn coefficients_at_the_ends_of_the_family() {
        let c = Coefficients::from_rho_inf(1.0);
        assert_eq!(
            (c.alpha_m, c.alpha_f, c.gamma, c.beta),
            (0.5, 0.5, 0.5, 0.25)
        );
        assert!((c.error_constant() - 1.0 / 12.0).abs() < 1e-15);
        let c = Coefficients::from_rho_inf(0.0);
        assert_eq!(
            (c.alpha_m, c.alpha_f, c.gamma, c.beta),
            (-1.0, 0.0, 1.5, 1.0)
        );
        assert!((c.error_constant() - 1.0 / 3.0).abs() < 1e-15);
        // The velocity's constant, 1/12 - delta^2/2: the trapezoidal rule's 1/12 at
        // delta = 0, -5/12 at rho_inf = 0 (delta = -1).
        assert!((c.velocity_error_constant() + 5.0 / 12.0).abs() < 1e-15);
        let c = Coefficients::from_rho_inf(1.0);
        assert!((c.velocity_error_constant() - 1.0 / 12.0).abs() < 1e-15);
    }

    /// The velocity's error estimate uses the second divided difference of the
    /// accelerations, exact for a quartic `q = t^4 / 24` (`q'''' = 1`, `a = t^2 / 2`) on
    /// uneven steps (`h_prev = 0.2`, `h = 0.1`); the norm is the RMS over `q` and `v`.
    #[test]
    fn velocity_error_estimate_is_exact_for_quartics_on_uneven_steps() {
        let a = |t: f64| 0.5 * t * t;
        let (h_prev, h) = (0.2, 0.1);
        let mut w = Workspace::new(vec![1.0, 1.0]);
        w.a[0] = a(0.0);
        w.a_new[0] = a(h);
        w.jerk_prev[0] = (a(0.0) - a(-h_prev)) / h_prev;
        let c = Coefficients::from_rho_inf(0.9);
        let e_q = c.error_constant() * h * h * (a(h) - a(0.0));
        // Before any step: the displacement alone.
        assert!((w.error_norm(&c, h, 0.0) - e_q.abs()).abs() < 1e-15);
        w.h_prev = Some(h_prev);
        let e_v = c.velocity_error_constant() * h * h * h * 1.0;
        let want = ((e_q * e_q + e_v * e_v) / 2.0).sqrt();
        let got = w.error_norm(&c, h, 0.0);
        assert!((got - want).abs() < 1e-12 * want, "{got} {want}");
    }

    /// The dense output reproduces a cubic `q(t)` exactly (with `v = q'`) at every
    /// theta: the Hermite interpolant's order.
    #[test]
    fn hermite_dense_output_is_exact_for_cubics() {
        let q = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t + 3.0 * t * t * t;
        let v = |t: f64| -2.0 + t + 9.0 * t * t;
        let (t0, h) = (0.3, 0.7);
        let mut w = Workspace::new(vec![1.0, 1.0]);
        w.y.copy_from_slice(&[q(t0), v(t0)]);
        w.y_new.copy_from_slice(&[q(t0 + h), v(t0 + h)]);
        for s in 0..=10 {
            let theta = f64::from(s) / 10.0;
            let mut out = [0.0; 2];
            w.dense_to(theta, h, &mut out);
            let t = t0 + theta * h;
            // Round-off of terms of size ~5: 1e-13.
            assert!((out[0] - q(t)).abs() < 1e-13, "q at {theta}");
            assert!((out[1] - v(t)).abs() < 1e-13, "v at {theta}");
        }
    }
}
