//! A run of a staged program with a tension stage: one integrator call per stage, ended by a stop
//! time or by the stage's condition as a located switch (docs/model.md section 19.4).

use crate::config::{LengthProgram, SolverOptions, Stage, StageEnd};
use crate::mesh::segments::{add as add_stats, on_grid};
use crate::mesh::MeshSink;
use crate::model::CableModel;
use crate::problem::FirstOrderSystem;
use crate::solver::{FailureKind, Integrator, SampleSink, Solution, SolveError, StepState};
use serde::{Deserialize, Serialize};
use std::cell::OnceCell;
use std::io;

/// What `summary.json` says of one stage: its law, its end, and when it started and
/// ended (`None`: the run did not get there).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageRecord {
    /// The law, as `drumline check` prints it.
    pub law: String,
    /// The end condition, as `drumline check` prints it.
    pub until: String,
    /// The time the stage started [s].
    pub start: Option<f64>,
    /// The length at its start [m].
    pub start_length: Option<f64>,
    /// The time it ended [s] (`None`: still running at the end of the run).
    pub end: Option<f64>,
}

impl StageRecord {
    /// The record of `stage` before it runs.
    fn new(stage: &Stage) -> Self {
        Self {
            law: crate::case::stage_law_text(&stage.law),
            until: crate::case::stage_end_text(stage.end),
            start: None,
            start_length: None,
            end: None,
        }
    }
}

/// The records of a program of length stages, a prescribed `l(t)` whose stages start at
/// times known before the run, for a run that reached `t_reached`: as [`integrate`]'s, a
/// stage has started if it did before `t_reached` (the first always), and ended if the
/// next did.
pub(crate) fn prescribed_records(program: &LengthProgram, t_reached: f64) -> Vec<StageRecord> {
    let started = |k: usize| {
        program
            .starts
            .get(k)
            .filter(|s| k == 0 || s.0 < t_reached)
            .copied()
    };
    program
        .stages
        .iter()
        .enumerate()
        .map(|(k, s)| StageRecord {
            start: started(k).map(|s| s.0),
            start_length: started(k).map(|s| s.1),
            end: program
                .starts
                .get(k + 1)
                .filter(|s| s.0 < t_reached)
                .map(|s| s.0),
            ..StageRecord::new(s)
        })
        .collect()
}

/// The models of the stages, made as each stage starts (a length stage's path starts
/// where the previous stage left the length): they live as long as the run's sink.
pub(crate) struct StageModels {
    cells: Vec<OnceCell<CableModel>>,
}

impl StageModels {
    /// Room for the models of `stages` stages and of the hold after the last.
    pub(crate) fn new(stages: usize) -> Self {
        Self {
            cells: (0..=stages).map(|_| OnceCell::new()).collect(),
        }
    }
}

/// The message of the sink's stop at a stage's end (not a failure: [`integrate`] takes it).
const STAGE_END: &str = "the stage's end condition holds";

/// One stage's samples as the run's (without the repeated start, nor an end that is not
/// a sample time), and its end condition's event taken as the end of the stage.
struct StageSamples<'s, 'm> {
    inner: &'s mut dyn MeshSink<'m>,
    skip_first: bool,
    drop: Option<f64>,
    /// The index of the stage's switching function.
    end_switch: Option<usize>,
    /// Where the condition was met.
    ended: Option<(f64, Vec<f64>)>,
}

impl SampleSink for StageSamples<'_, '_> {
    fn sample(&mut self, t: f64, y: &[f64]) -> io::Result<()> {
        if std::mem::take(&mut self.skip_first) || self.drop == Some(t) {
            return Ok(());
        }
        self.inner.sample(t, y)
    }

    fn step(&mut self, t: f64, state: &dyn Fn() -> StepState) -> io::Result<()> {
        self.inner.step(t, state)
    }

    fn accepted(&mut self, t: f64, y: &[f64]) -> io::Result<()> {
        self.inner.accepted(t, y)
    }

    fn event(&mut self, t: f64, y: &[f64], index: usize, rising: bool) -> io::Result<()> {
        if Some(index) == self.end_switch && rising {
            self.inner.accepted(t, y)?;
            self.ended = Some((t, y.to_vec()));
            return Err(io::Error::other(STAGE_END));
        }
        self.inner.event(t, y, index, rising)
    }
}

/// When stage `stage` of model `model`, started at `t`, is stopped by its stop time (the
/// run's end for a condition), within `t_end`.
fn stop_time(model: &CableModel, stage: &Stage, t_end: f64) -> f64 {
    let end = match stage.end {
        StageEnd::Time(x) => x,
        StageEnd::Length(l) => model
            .stage()
            .and_then(|s| s.drive.as_ref())
            .and_then(|d| d.time_at_length(l))
            .unwrap_or(t_end),
        StageEnd::Landed | StageEnd::Slack | StageEnd::Tension(_) => t_end,
    };
    end.min(t_end)
}

/// Integrate the program `stages` of `base` from `(0, y0)` to `opts.t_end`, one stage
/// after the other (docs/model.md section 19.4). Returns the solution and what each stage did.
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate<'m>(
    base: &CableModel,
    stages: &[Stage],
    models: &'m StageModels,
    integrator: &mut dyn Integrator,
    (t0, y0): (f64, &[f64]),
    opts: &SolverOptions,
    interval: f64,
    sink: &mut dyn MeshSink<'m>,
) -> (Result<Solution, SolveError>, Vec<StageRecord>) {
    let mut records: Vec<StageRecord> = stages.iter().map(StageRecord::new).collect();
    let mut total = crate::solver::Stats::default();
    let fail = |t: f64, kind: FailureKind, stats| SolveError::new(opts.method, t, kind, stats);
    if t0 != 0.0 {
        let kind = FailureKind::Input(
            "a staged winch program cannot be resumed from a checkpoint (the stage reached \
             is not in it): run it again from the start"
                .to_string(),
        );
        return (Err(fail(t0, kind, total)), records);
    }
    let wi = base.layout().winch_index().expect("a program has a winch");
    // After the last stage's end the drum stops and holds: a length stage at rest.
    let hold = Stage {
        law: crate::config::Motion::Fixed,
        end: StageEnd::Time(f64::INFINITY),
    };
    let (mut t, mut y) = (t0, y0.to_vec());
    let mut started = false;
    for (k, stage) in stages.iter().chain([&hold]).enumerate() {
        if t >= opts.t_end {
            break;
        }
        let model = models.cells[k].get_or_init(|| base.for_stage(k, stage, t, &y));
        sink.use_model(model);
        let stop = stop_time(model, stage, opts.t_end);
        if let Some(r) = records.get_mut(k) {
            r.start = Some(t);
            r.start_length = Some(y[wi]);
        }
        if stop <= t || model.stage_condition_holds(t, &y) {
            // Its end already passed (a condition stage before it ran late) or its
            // condition already holds: it ends where it starts.
            if let Some(r) = records.get_mut(k) {
                r.end = Some(t);
            }
            continue;
        }
        let mut samples = StageSamples {
            inner: &mut *sink,
            skip_first: started,
            drop: (stop < opts.t_end && !on_grid(stop, interval)).then_some(stop),
            end_switch: model.stage_switch_index(),
            ended: None,
        };
        started = true;
        let stage_opts = SolverOptions {
            t_end: stop,
            ..*opts
        };
        let mut sys = FirstOrderSystem::new(model);
        let result = integrator.integrate(&mut sys, t, &y, &stage_opts, interval, &mut samples);
        let ended = samples.ended.take();
        match (result, ended) {
            (Ok(sol), _) => {
                add_stats(&mut total, &sol.stats);
                (t, y) = (sol.t_end, sol.y_end);
            }
            (Err(e), Some((te, ye))) if is_stage_end(&e.kind) => {
                add_stats(&mut total, &e.stats);
                (t, y) = (te, ye);
            }
            (Err(mut e), _) => {
                add_stats(&mut total, &e.stats);
                e.stats = total;
                return (Err(e), records);
            }
        }
        if let Some(r) = records.get_mut(k) {
            r.end = (t < opts.t_end).then_some(t);
        }
    }
    let sol = Solution {
        t_end: t,
        y_end: y,
        stats: total,
    };
    (Ok(sol), records)
}

/// Is `kind` the stop of [`StageSamples`] at a stage's end?
fn is_stage_end(kind: &FailureKind) -> bool {
    matches!(kind, FailureKind::Output(m) if m.contains(STAGE_END))
}
