//! Locating the sign changes of a problem's switching functions inside one step of RK45 or
//! generalized-alpha, on its continuous extension (docs/model.md section 15.2).

use super::{SampleSink, Stats};
use crate::problem::FirstOrderSystem;

/// The switching functions at the start and end of a step, and scratch for bisection. A step
/// switches when some function's side at its end differs from its side at the start; the
/// time is bisected to CVODE's root tolerance `100 eps (|t| + |h|)` and the state restarted
/// at the bracket's upper end, where the side has changed (as CVODE returns `thi`). The step
/// loop that ends a step there and restarts is [`super::driver`]'s.
#[derive(Debug, Clone, Default)]
pub(super) struct SwitchState {
    /// `g` at the start of the current step.
    pub start: Vec<f64>,
    /// `g` at a trial point (the end of the step, then the bisection's upper end).
    pub trial: Vec<f64>,
    probe: Vec<f64>,
    /// `g` at the end of the step while its switches are walked.
    end: Vec<f64>,
    /// Restart at every switch, `C^1` or not: for a method whose error estimate uses the
    /// history of its accelerations (generalized-alpha), which a kink in the acceleration
    /// invalidates.
    pub restart_always: bool,
}

/// Is `g` on its negative side? `g >= 0` is the other side: the two force laws agree at
/// `g = 0`, and SUNDIALS' `*RootInit` uses the same convention.
#[inline]
fn negative(g: f64) -> bool {
    g < 0.0
}

impl SwitchState {
    /// Empty for a problem without switching functions (then nothing is evaluated).
    pub(super) fn new(sys: &FirstOrderSystem, t0: f64, y0: &[f64]) -> Self {
        let m = sys.switch_count();
        let mut s = Self {
            start: vec![0.0; m],
            trial: vec![0.0; m],
            probe: vec![0.0; m],
            end: vec![0.0; m],
            restart_always: false,
        };
        sys.switches(t0, y0, &mut s.start);
        s
    }

    /// Whether the problem has switching functions.
    pub(super) fn active(&self) -> bool {
        !self.start.is_empty()
    }

    /// Did some function change side between `start` and `g`?
    fn changed(start: &[f64], g: &[f64]) -> bool {
        start
            .iter()
            .zip(g)
            .any(|(a, b)| negative(*a) != negative(*b))
    }

    /// Evaluate `g` at the end `(t, y)` of a step into `trial`; true if a side changed.
    pub(super) fn step_switches(&mut self, sys: &FirstOrderSystem, t: f64, y: &[f64]) -> bool {
        sys.switches(t, y, &mut self.trial);
        Self::changed(&self.start, &self.trial)
    }

    /// The first switch in the step `[t, t + h]` after the step fraction `lo` (where `g`
    /// is `start`; the end switched): bisection in the step fraction `theta` with
    /// `state(theta, out)` writing the continuous extension at `theta` into `out`. Returns
    /// the `theta` of the bracket's upper end, with `trial` holding `g` there.
    pub(super) fn locate(
        &mut self,
        sys: &FirstOrderSystem,
        (t, h, lo): (f64, f64, f64),
        out: &mut [f64],
        mut state: impl FnMut(f64, &mut [f64]),
    ) -> f64 {
        let tol = 100.0 * f64::EPSILON * (t.abs() + h.abs());
        let (mut lo, mut hi) = (lo, 1.0);
        self.trial.copy_from_slice(&self.end);
        while (hi - lo) * h > tol {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            state(mid, out);
            sys.switches(t + mid * h, out, &mut self.probe);
            if Self::changed(&self.start, &self.probe) {
                hi = mid;
                std::mem::swap(&mut self.trial, &mut self.probe);
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// The functions whose side differs between `start` and `trial`, with their
    /// direction (`true`: rising, to `g >= 0`).
    pub(super) fn crossings(&self) -> impl Iterator<Item = (usize, bool)> + '_ {
        self.start
            .iter()
            .zip(&self.trial)
            .enumerate()
            .filter(|(_, (a, b))| negative(**a) != negative(**b))
            .map(|(i, (_, b))| (i, !negative(*b)))
    }

    /// Hand each crossing of the located switch at `t` (state `y`) to the sink, counted
    /// in `stats.events`.
    pub(super) fn report(
        &self,
        t: f64,
        y: &[f64],
        stats: &mut Stats,
        sink: &mut dyn SampleSink,
    ) -> std::io::Result<()> {
        for (i, rising) in self.crossings() {
            stats.events += 1;
            sink.event(t, y, i, rising)?;
        }
        Ok(())
    }

    /// A step switched ([`Self::step_switches`]): keep `g` at its end while `trial`
    /// follows the bisection.
    pub(super) fn begin_walk(&mut self) {
        std::mem::swap(&mut self.trial, &mut self.end);
    }

    /// Does the located switch (the crossings between `start` and `trial`) need a
    /// restart?
    pub(super) fn needs_restart(&self, sys: &FirstOrderSystem) -> bool {
        self.restart_always || self.crossings().any(|(i, _)| sys.restarts_at(i))
    }

    /// Go on past a located switch that needs no restart: true if no other function
    /// changes side between it and the step's end (then `trial` holds `g` at the end).
    pub(super) fn pass_crossing(&mut self) -> bool {
        std::mem::swap(&mut self.start, &mut self.trial);
        if Self::changed(&self.start, &self.end) {
            return false;
        }
        self.trial.copy_from_slice(&self.end);
        true
    }

    /// The step ended (at a switch or not): its end is the next step's start.
    pub(super) fn advance(&mut self) {
        std::mem::swap(&mut self.start, &mut self.trial);
    }
}
