//! The step loop of the in-house methods (RK45, generalized-alpha): sample grid, switches, step
//! limit, statistics and failures; a method supplies a [`Stepper`] (step, dense output, restart).

use super::step_state::{MethodMemory, StepState};
use super::switches::SwitchState;
use super::{
    abs_tolerances, breakpoints_within, check_inputs, sample_times, FailureKind, SampleSink,
    Solution, SolveError, Stats,
};
use crate::config::{Method, SolverOptions};
use crate::problem::{EvalError, FirstOrderSystem};
use std::iter::Peekable;

/// The verdict on one attempted step.
pub(super) enum Attempt {
    /// Accepted: the step's end is [`Stepper::end`]; `next_h` is the step to try next.
    Accepted {
        /// The next step size [s].
        next_h: f64,
    },
    /// Rejected (counted in `rejected_steps`): retry from the same state with the step,
    /// or the run fails.
    Rejected(Result<f64, FailureKind>),
    /// Not a rejection: the same planned step once more (after fresh Jacobian blocks).
    Again,
}

/// What a one-step method supplies to [`drive`].
pub(super) trait Stepper {
    /// The method, for its failures.
    const METHOD: Method;
    /// Its order (`Stats::last_order`).
    const ORDER: u32;
    /// Restart at every switch, `C^1` or not ([`SwitchState::restart_always`]).
    const RESTART_ALWAYS: bool;

    /// The method's own checks of its settings (after [`check_inputs`]).
    fn check(&self) -> Result<(), String> {
        Ok(())
    }
    /// Take the initial state `y0`, with the absolute tolerance per component.
    fn init(&mut self, y0: &[f64], atol: Vec<f64>);
    /// Continue from a [`StepState`]'s memory instead of [`Self::start`] (false: it does
    /// not fit this system).
    fn resume(&mut self, _memory: &MethodMemory) -> bool {
        false
    }
    /// Can the method be resumed bit for bit from a [`StepState`] ([`Self::memory`])?
    const RESUMABLE: bool = false;
    /// The memory for a [`StepState`] after an accepted step (a method that is not
    /// [`Self::RESUMABLE`] has none).
    fn memory(&self) -> Option<MethodMemory> {
        None
    }
    /// Prepare the first step at `t0` (the derivatives there); returns its size.
    fn start(
        &mut self,
        sys: &mut FirstOrderSystem,
        t0: f64,
        h_max: f64,
    ) -> Result<f64, FailureKind>;
    /// Is the step `h` at `t` below what round-off resolves?
    fn too_small(&self, t: f64, h: f64, t_end: f64) -> bool;
    /// Attempt the step `[t, t + h]` from [`Self::state`]; no step may exceed `h_max`.
    fn attempt(
        &mut self,
        sys: &mut FirstOrderSystem,
        step: (f64, f64),
        h_max: f64,
        stats: &mut Stats,
    ) -> Result<Attempt, FailureKind>;
    /// The state at the start of the step.
    fn state(&self) -> &[f64];
    /// The state at the end of the accepted step.
    fn end(&self) -> &[f64];
    /// The continuous extension of the accepted step of size `h` at the fraction `theta`.
    fn dense(&self, theta: f64, h: f64, out: &mut [f64]);
    /// The accepted step of size `h` ended as planned: its end is the next step's start.
    fn advance(&mut self, h: f64);
    /// The accepted step ended at a switch at `t` in `y`: start afresh from there.
    fn restart(&mut self, sys: &mut FirstOrderSystem, t: f64, y: &[f64]) -> Result<(), EvalError>;
}

/// Where an accepted step ended ([`Outputs::finish_step`]).
struct StepEnd {
    /// The time it ended at: the planned end, or the switch before it.
    t: f64,
    /// It ended at a located switch (the state there is `Outputs::y_switch`).
    switched: bool,
    /// The switch came before the planned end, which is then still ahead.
    shortened: bool,
}

/// What the loop hands on: the pending samples, the switches, the sink and the statistics.
struct Outputs<'s, I: Iterator<Item = f64>> {
    samples: Peekable<I>,
    sink: &'s mut dyn SampleSink,
    switches: SwitchState,
    /// The state at a located switch (empty without switches).
    y_switch: Vec<f64>,
    /// Scratch for dense output.
    out: Vec<f64>,
    stats: Stats,
}

impl<I: Iterator<Item = f64>> Outputs<'_, I> {
    /// The end of an accepted step `[t, t + h]`, planned to end at `t_new`: hand the
    /// step's samples to the sink and its switches, in time order. A crossing of a switch
    /// whose force is `C^1` ([`FirstOrderSystem::restarts_at`] false) is located and
    /// reported (an event, and an accepted point for the statistics) and the step goes on;
    /// the first crossing that needs a restart ends the step there, its state in
    /// `y_switch`. A failing sink, with the time it failed at.
    fn finish_step<S: Stepper>(
        &mut self,
        sys: &FirstOrderSystem,
        stepper: &S,
        (t, h, t_new): (f64, f64, f64),
    ) -> Result<StepEnd, (f64, std::io::Error)> {
        let at_end = StepEnd {
            t: t_new,
            switched: false,
            shortened: false,
        };
        let dense = |theta: f64, o: &mut [f64]| stepper.dense(theta, h, o);
        let y_new = stepper.end();
        let Self {
            samples,
            sink,
            switches,
            y_switch,
            out,
            stats,
        } = self;
        let sink = &mut **sink;
        if !(switches.active() && switches.step_switches(sys, t_new, y_new)) {
            emit_samples(samples, sink, (t, h, t_new), y_new, out, dense)
                .map_err(|e| (t_new, e))?;
            return Ok(at_end);
        }
        switches.begin_walk();
        let mut lo = 0.0;
        loop {
            let theta = switches.locate(sys, (t, h, lo), y_switch, dense);
            let t_at = if theta < 1.0 { t + theta * h } else { t_new };
            if theta < 1.0 {
                dense(theta, y_switch);
            } else {
                y_switch.copy_from_slice(y_new);
            }
            let restart = switches.needs_restart(sys);
            let fail = |e| (t_at, e);
            emit_samples(samples, sink, (t, h, t_at), y_switch, out, dense).map_err(fail)?;
            switches.report(t_at, y_switch, stats, sink).map_err(fail)?;
            if restart {
                return Ok(StepEnd {
                    t: t_at,
                    switched: true,
                    shortened: theta < 1.0,
                });
            }
            if theta >= 1.0 {
                return Ok(at_end);
            }
            // A smooth crossing inside the step: an accepted point there (the statistics'
            // slack intervals start and end at it), then on from its far side.
            sink.accepted(t_at, y_switch).map_err(fail)?;
            lo = theta;
            if switches.pass_crossing() {
                emit_samples(samples, sink, (t, h, t_new), y_new, out, dense)
                    .map_err(|e| (t_new, e))?;
                return Ok(at_end);
            }
        }
    }
}

/// Hand every pending sample time `<= t_new` of the step `[t_old, t_old + h]` to the sink:
/// `end` (the state at `t_new`) at `t_new` itself, the continuous extension
/// `dense(theta, out)` before it (`out` is scratch).
fn emit_samples(
    samples: &mut Peekable<impl Iterator<Item = f64>>,
    sink: &mut dyn SampleSink,
    (t_old, h, t_new): (f64, f64, f64),
    end: &[f64],
    out: &mut [f64],
    dense: impl Fn(f64, &mut [f64]),
) -> std::io::Result<()> {
    while let Some(&ts) = samples.peek() {
        if ts > t_new {
            break;
        }
        if ts == t_new {
            sink.sample(ts, end)?;
        } else {
            dense((ts - t_old) / h, out);
            sink.sample(ts, out)?;
        }
        samples.next();
    }
    Ok(())
}

/// Where a run starts and how it samples: `(t0, y0)`, the options, the sampling interval,
/// and the [`StepState`] it continues, if any (then `t0`, `y0` are its `t`, `y`).
pub(super) struct Start<'a> {
    pub t0: f64,
    pub y0: &'a [f64],
    pub opts: &'a SolverOptions,
    pub interval: f64,
    pub resume: Option<StepState>,
}

/// A failure of the method at `t`, with the statistics so far.
fn failure<S: Stepper>(
    sys: &FirstOrderSystem,
    mut stats: Stats,
    t: f64,
    kind: FailureKind,
) -> SolveError {
    stats.absorb_counts(sys);
    SolveError::new(S::METHOD, t, kind, stats)
}

/// A failing sink as the run's failure.
fn output(e: std::io::Error) -> FailureKind {
    FailureKind::Output(e.to_string())
}

/// The step loop's state at its start: the next step, the largest one, the attempts.
struct Begun {
    h: f64,
    h_max: f64,
    attempts: u64,
}

/// Check the inputs, take the initial (or resumed) state, hand out the samples at `t0`
/// and prepare the first step.
fn begin<'s, S: Stepper>(
    stepper: &mut S,
    sys: &mut FirstOrderSystem,
    start: Start,
    sink: &'s mut dyn SampleSink,
) -> Result<(Outputs<'s, impl Iterator<Item = f64>>, Begun), SolveError> {
    let failure = failure::<S>;
    let Start {
        t0,
        y0,
        opts,
        interval,
        resume,
    } = start;
    let mut stats = Stats {
        last_order: S::ORDER,
        ..Stats::default()
    };
    if let Err(msg) = check_inputs(sys, t0, y0, opts, interval).and_then(|()| stepper.check()) {
        return Err(failure(sys, stats, t0, FailureKind::Input(msg)));
    }
    let t_end = opts.t_end;
    stepper.init(y0, abs_tolerances(sys, opts));
    if let Some(r) = &resume {
        if r.t != t0 || r.y != y0 || !stepper.resume(&r.memory) {
            let msg = "the resumed state is not the one given as (t0, y0)".to_string();
            return Err(failure(sys, stats, t0, FailureKind::Input(msg)));
        }
        stats = r.stats;
        let c = &mut sys.counts;
        c.rhs_evals = stats.rhs_evals;
        c.residual_evals = stats.residual_evals;
        c.jacobian_evals = stats.jacobian_evals;
        c.linear_setups = stats.linear_setups;
        c.linear_solves = stats.linear_solves;
    }
    let mut samples = sample_times(t0, t_end, interval).peekable();
    while samples.next_if(|&ts| ts <= t0).is_some() {
        if let Err(e) = sink.sample(t0, stepper.state()) {
            return Err(failure(sys, stats, t0, output(e)));
        }
    }
    if let Err(e) = sink.accepted(t0, stepper.state()) {
        return Err(failure(sys, stats, t0, output(e)));
    }
    let (h, h_max) = match &resume {
        Some(r) => (r.h, r.h_max),
        None => {
            let h_max = if opts.max_step > 0.0 {
                opts.max_step.min(t_end - t0)
            } else {
                t_end - t0
            };
            match stepper.start(sys, t0, h_max) {
                Ok(h) => (h, h_max),
                Err(kind) => return Err(failure(sys, stats, t0, kind)),
            }
        }
    };
    let mut switches = SwitchState::new(sys, t0, stepper.state());
    switches.restart_always = S::RESTART_ALWAYS;
    let n = if switches.active() { y0.len() } else { 0 };
    let o = Outputs {
        samples,
        sink,
        switches,
        y_switch: vec![0.0; n],
        out: vec![0.0; y0.len()],
        stats,
    };
    let attempts = resume.as_ref().map_or(0, |r| r.attempts);
    Ok((o, Begun { h, h_max, attempts }))
}

/// Integrate with `stepper` from `start` to `opts.t_end` ([`super::Integrator::integrate`]).
pub(super) fn drive<S: Stepper>(
    stepper: &mut S,
    sys: &mut FirstOrderSystem,
    start: Start,
    sink: &mut dyn SampleSink,
) -> Result<Solution, SolveError> {
    let failure = failure::<S>;
    let (t0, t_end, max_steps) = (start.t0, start.opts.t_end, start.opts.max_steps);
    let (mut o, begun) = begin(stepper, sys, start, sink)?;
    let Begun {
        mut h,
        h_max,
        mut attempts,
    } = begun;
    // Where the law jumps: each step that would pass one ends just before it instead.
    let mut breaks = breakpoints_within(sys, t0, t_end);
    let mut y_break = vec![0.0; if breaks.is_empty() { 0 } else { sys.len() }];
    let mut t = t0;
    loop {
        // Attempts, accepted or not (DOPRI5's NMAX).
        if attempts >= max_steps {
            let kind = FailureKind::TooManySteps(max_steps);
            return Err(failure(sys, o.stats, t, kind));
        }
        if stepper.too_small(t, h, t_end) {
            return Err(failure(sys, o.stats, t, FailureKind::StepTooSmall(h)));
        }
        // Stretch (by at most 1 %) or clip the step to land exactly on t_end, or on the
        // largest time before the next breakpoint (so that no stage of the step evaluates
        // the law after it).
        let stop = breaks.first().map_or(t_end, |b| b.next_down());
        let mut landing = t + 1.01 * h >= stop;
        let h_step = if landing { stop - t } else { h };
        attempts += 1;
        let next_h = match stepper.attempt(sys, (t, h_step), h_max, &mut o.stats) {
            Ok(Attempt::Accepted { next_h }) => next_h,
            Ok(Attempt::Rejected(next)) => {
                o.stats.rejected_steps += 1;
                match next {
                    Ok(next_h) => h = next_h,
                    Err(kind) => return Err(failure(sys, o.stats, t, kind)),
                }
                continue;
            }
            Ok(Attempt::Again) => continue,
            Err(kind) => return Err(failure(sys, o.stats, t, kind)),
        };
        o.stats.steps += 1;
        o.stats.last_step = h_step;
        let planned = if landing { stop } else { t + h_step };
        let (mut t_new, switched) = match o.finish_step(sys, stepper, (t, h_step, planned)) {
            Ok(end) => {
                landing &= !end.shortened;
                (end.t, end.switched)
            }
            Err((t_fail, e)) => return Err(failure(sys, o.stats, t_fail, output(e))),
        };
        if switched {
            if let Err(e) = stepper.restart(sys, t_new, &o.y_switch) {
                return Err(failure(sys, o.stats, t_new, e.into()));
            }
            o.stats.restarts += 1;
        } else {
            stepper.advance(h_step);
        }
        let last = landing && breaks.is_empty();
        if let (true, Some((&tb, rest))) = (landing, breaks.split_first()) {
            // Just before the breakpoint: report the step's end, then go on from its state
            // at the breakpoint itself (one rounding later) under the law after it.
            if let Err(e) = o.sink.accepted(t_new, stepper.state()) {
                return Err(failure(sys, o.stats, t_new, output(e)));
            }
            y_break.copy_from_slice(stepper.state());
            if let Err(e) = stepper.restart(sys, tb, &y_break) {
                return Err(failure(sys, o.stats, tb, e.into()));
            }
            o.stats.restarts += 1;
            breaks = rest;
            t_new = tb;
        }
        if o.switches.active() {
            o.switches.advance();
        }
        t = t_new;
        if let Err(e) = o.sink.accepted(t, stepper.state()) {
            return Err(failure(sys, o.stats, t, output(e)));
        }
        if S::RESUMABLE {
            let state = || {
                let mut s = o.stats;
                s.absorb_counts(sys);
                StepState {
                    t,
                    y: stepper.state().to_vec(),
                    h: next_h,
                    h_max,
                    attempts,
                    stats: s,
                    memory: stepper.memory().expect("a resumable method"),
                }
            };
            if let Err(e) = o.sink.step(t, &state) {
                return Err(failure(sys, o.stats, t, output(e)));
            }
        }
        if last {
            break;
        }
        h = next_h;
    }
    o.stats.absorb_counts(sys);
    Ok(Solution {
        t_end: t,
        y_end: stepper.state().to_vec(),
        stats: o.stats,
    })
}
