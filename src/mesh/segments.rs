//! A run over segments of constant mesh: one integrator call per segment, the state carried
//! onto the next mesh and the integrator restarted (docs/long-payouts.md).

use super::plan::{Plan, PlanError};
use super::settle::settle_midpoints;
use super::transfer::transfer;
use crate::config::{Case, SolverOptions};
use crate::model::{initial, CableModel, ModelError};
use crate::problem::{FirstOrderSystem, SecondOrderProblem};
use crate::solver::{Integrator, SampleSink, Solution, SolveError, Stats};
use std::io;

/// Rounds of midpoint settling and axial relaxation after a bisection: three take the
/// accelerations of the 10 -> 1000 m pay-out's new state below 3e-3 m/s^2 (from 5).
const SETTLE_ROUNDS: usize = 3;

/// A sample sink that is told when the samples start coming from another mesh.
pub(crate) trait MeshSink<'m>: SampleSink {
    /// From now on the samples are states of `model`.
    fn use_model(&mut self, model: &'m CableModel);
}

/// Where the new nodes of a bisection go.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) enum NewNodes {
    /// Into the fine mesh's equilibrium ([`super::settle`]): each midpoint where its
    /// equation of motion holds with the coarse acceleration, then the axial part in its
    /// quasi-static state, three times over. No spurious ring (docs/long-payouts.md).
    #[default]
    Settled,
    /// On the coarse field: exactly the same function of `x`, which rings the fine
    /// mesh's shortest waves and the axial mode of the end body.
    #[cfg_attr(not(test), allow(dead_code))] // only the tests choose it (tests::physics::mesh)
    Interpolated,
}

/// The models of every segment of a run.
#[derive(Debug, Clone)]
pub(crate) struct Meshes {
    plan: Plan,
    /// One model per distinct mesh.
    models: Vec<CableModel>,
    /// `models[of_segment[k]]` is segment `k`'s.
    of_segment: Vec<usize>,
    new_nodes: NewNodes,
}

/// Why the meshes of a case cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(crate) enum MeshError {
    /// The plan was refused (the case check refuses it first).
    #[error("{0}")]
    Plan(#[from] PlanError),
    /// A model was refused.
    #[error("{0}")]
    Model(#[from] ModelError),
}

impl Meshes {
    /// The plan of `case` and its models (the first with the case's initial state).
    pub(crate) fn new(case: &Case) -> Result<Self, MeshError> {
        let plan = Plan::of_case(case)?;
        let first = CableModel::new(case)?;
        let mut models: Vec<CableModel> = Vec::new();
        let mut of_segment = Vec::new();
        for s in plan.segments() {
            let at = models
                .iter()
                .position(|m| m.layout().elements() == s.elements);
            let index = match at {
                Some(i) => i,
                None if s.elements == case.model.elements => {
                    models.push(first.clone());
                    models.len() - 1
                }
                None => {
                    models.push(first.with_elements(s.elements)?);
                    models.len() - 1
                }
            };
            of_segment.push(index);
        }
        Ok(Self {
            plan,
            models,
            of_segment,
            new_nodes: NewNodes::default(),
        })
    }

    /// The same meshes with the new nodes of a bisection placed as `new_nodes` says.
    #[cfg(test)] // used only by the in-crate tests (src/tests)
    pub(crate) fn with_new_nodes(mut self, new_nodes: NewNodes) -> Self {
        self.new_nodes = new_nodes;
        self
    }

    /// When the mesh changes.
    pub(crate) fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The model of segment `k`.
    pub(crate) fn model(&self, k: usize) -> &CableModel {
        &self.models[self.of_segment[k]]
    }

    /// The model whose states have `len` entries (meshes differ in size).
    pub(crate) fn model_of_state(&self, len: usize) -> Option<&CableModel> {
        self.models.iter().find(|m| 2 * m.nq() == len)
    }

    /// The segment of a state `y` at time `t` (a checkpoint's).
    pub(crate) fn segment_of(&self, t: f64, y: &[f64]) -> Option<usize> {
        let n = self.model_of_state(y.len())?.layout().elements();
        self.plan.segment_of(t, n)
    }

    /// `y` on segment `from`'s mesh at time `t`, carried onto segment `to`'s.
    pub(crate) fn carry(
        &self,
        from: usize,
        to: usize,
        t: f64,
        y: &[f64],
    ) -> Result<Vec<f64>, ModelError> {
        let (a, b) = (self.model(from), self.model(to));
        let mut out = transfer(a.layout(), b.layout(), y);
        if self.new_nodes != NewNodes::Settled {
            return Ok(out);
        }
        if b.layout().elements() > a.layout().elements() {
            // Settling the midpoints lengthens the cable (the chord of a coarse element
            // becomes an arc): the axial part follows, and the midpoints again.
            for _ in 0..SETTLE_ROUNDS {
                settle_midpoints(a, b, t, y, &mut out)?;
                initial::relax_axial(b, t, &mut out)?;
            }
        } else {
            // A merge replaces each pair's arc by its chord, which shortens the cable and
            // drops the tension (rings the axial mode): the axial part is put back in its
            // quasi-static state on the coarse mesh (docs/long-payouts.md, "Merging").
            initial::relax_axial(b, t, &mut out)?;
        }
        Ok(out)
    }
}

/// Integrate from `(t0, y0)`, a state of segment `first`'s mesh, to `opts.t_end` (the
/// plan's end), restarting `integrator` at every mesh change. The statistics are summed
/// over the segments (the last step and order are the last segment's).
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate<'m>(
    meshes: &'m Meshes,
    first: usize,
    integrator: &mut dyn Integrator,
    t0: f64,
    y0: &[f64],
    opts: &SolverOptions,
    interval: f64,
    sink: &mut dyn MeshSink<'m>,
) -> Result<Solution, SolveError> {
    let segments = meshes.plan().segments();
    let mut total = Stats::default();
    let (mut t, mut y) = (t0, y0.to_vec());
    let mut started = false;
    for (k, seg) in segments.iter().enumerate().skip(first) {
        if k > first {
            y = meshes.carry(k - 1, k, t, &y).map_err(|e| {
                let kind = crate::solver::FailureKind::Input(e.to_string());
                SolveError::new(opts.method, t, kind, total)
            })?;
            sink.use_model(meshes.model(k));
        }
        // A run resumed exactly at a change goes on from the next mesh.
        if t >= seg.end && k + 1 < segments.len() {
            continue;
        }
        let last = k + 1 == segments.len();
        let segment_opts = SolverOptions {
            t_end: if last { opts.t_end } else { seg.end },
            ..*opts
        };
        let mut samples = SegmentSamples {
            inner: &mut *sink,
            skip_first: started,
            drop: (!last && !on_grid(seg.end, interval)).then_some(seg.end),
        };
        started = true;
        let mut sys = FirstOrderSystem::new(meshes.model(k));
        match integrator.integrate(&mut sys, t, &y, &segment_opts, interval, &mut samples) {
            Ok(sol) => {
                add(&mut total, &sol.stats);
                (t, y) = (sol.t_end, sol.y_end);
            }
            Err(mut e) => {
                add(&mut total, &e.stats);
                e.stats = total;
                return Err(e);
            }
        }
    }
    Ok(Solution {
        t_end: t,
        y_end: y,
        stats: total,
    })
}

/// Is `t` a sample time `k interval` (as [`crate::solver::sample_times`] computes them)?
pub(crate) fn on_grid(t: f64, interval: f64) -> bool {
    (t / interval).round() * interval == t
}

/// `total` after a further segment's statistics.
pub(crate) fn add(total: &mut Stats, s: &Stats) {
    total.steps += s.steps;
    total.rejected_steps += s.rejected_steps;
    total.rhs_evals += s.rhs_evals;
    total.residual_evals += s.residual_evals;
    total.jacobian_evals += s.jacobian_evals;
    total.linear_setups += s.linear_setups;
    total.linear_solves += s.linear_solves;
    total.nonlinear_iterations += s.nonlinear_iterations;
    total.nonlinear_convergence_failures += s.nonlinear_convergence_failures;
    total.error_test_failures += s.error_test_failures;
    total.last_order = s.last_order;
    total.last_step = s.last_step;
    total.stiffness_detected |= s.stiffness_detected;
    total.events += s.events;
    total.restarts += s.restarts;
}

/// One segment's samples as the run's: without the repeated start, nor the end when it
/// is not a sample time.
struct SegmentSamples<'s, 'm> {
    inner: &'s mut dyn MeshSink<'m>,
    skip_first: bool,
    drop: Option<f64>,
}

impl SampleSink for SegmentSamples<'_, '_> {
    fn sample(&mut self, t: f64, y: &[f64]) -> io::Result<()> {
        if std::mem::take(&mut self.skip_first) || self.drop == Some(t) {
            return Ok(());
        }
        self.inner.sample(t, y)
    }

    fn step(&mut self, t: f64, state: &dyn Fn() -> crate::solver::StepState) -> io::Result<()> {
        self.inner.step(t, state)
    }

    // Every accepted step and located switch reaches the run (tension statistics,
    // seabed contact): they are not samples, and none is repeated at a mesh change.
    fn accepted(&mut self, t: f64, y: &[f64]) -> io::Result<()> {
        self.inner.accepted(t, y)
    }

    fn event(&mut self, t: f64, y: &[f64], index: usize, rising: bool) -> io::Result<()> {
        self.inner.event(t, y, index, rising)
    }
}
