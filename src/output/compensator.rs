//! `summary.json`'s `compensator` object (docs/sea-and-winch.md): the stroke's extremes over every
//! accepted step and the located times its end stops were hit, with their warning.

use crate::model::CableModel;
use serde::{Deserialize, Serialize};

/// What a passive heave compensator did over the run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CompensatorSummary {
    /// The largest stroke `s` [m] (x down: the lowest the sheave rode on the vessel).
    pub max_stroke: f64,
    /// The smallest stroke `s` [m].
    pub min_stroke: f64,
    /// The free stroke `+-` [m]: beyond it the end stops' buffers take the load.
    pub free_stroke: f64,
    /// The times [s] the rod entered the lower (`s` > 0) end stop's buffer.
    pub lower_stop_t: Vec<f64>,
    /// The times [s] the rod entered the upper end stop's buffer.
    pub upper_stop_t: Vec<f64>,
}

/// Accumulates a [`CompensatorSummary`] at every accepted step and located event.
pub(crate) struct CompensatorMonitor<'m> {
    model: &'m CableModel,
    summary: CompensatorSummary,
}

impl<'m> CompensatorMonitor<'m> {
    /// A monitor for `model`'s compensator (`None` without one).
    pub(crate) fn new(model: &'m CableModel) -> Option<Self> {
        let c = model.compensator()?;
        Some(Self {
            model,
            summary: CompensatorSummary {
                max_stroke: f64::NEG_INFINITY,
                min_stroke: f64::INFINITY,
                free_stroke: c.buffer_start(),
                ..CompensatorSummary::default()
            },
        })
    }

    /// From now on the states are `model`'s (a mesh change).
    pub(crate) fn use_model(&mut self, model: &'m CableModel) {
        self.model = model;
    }

    /// Record the accepted step ending at `(t, y)`.
    pub(crate) fn observe(&mut self, _t: f64, y: &[f64]) {
        if let Some((s, _)) = self.model.stroke_of_state(y) {
            let m = &mut self.summary;
            m.max_stroke = m.max_stroke.max(s);
            m.min_stroke = m.min_stroke.min(s);
        }
    }

    /// A located switch `index` at `t` (`rising`: to `g >= 0`, out of a buffer): an
    /// entry into an end stop's buffer is recorded.
    pub(crate) fn event(&mut self, t: f64, index: usize, rising: bool) {
        if rising || !self.model.is_compensator_switch(index) {
            return;
        }
        let total = crate::problem::SecondOrderProblem::switch_count(self.model);
        if index + 2 == total {
            self.summary.lower_stop_t.push(t);
        } else {
            self.summary.upper_stop_t.push(t);
        }
    }

    /// What it recorded.
    pub(crate) fn summary(&self) -> &CompensatorSummary {
        &self.summary
    }

    /// The warning when the rod hit an end stop.
    pub(crate) fn warning(&self) -> Option<String> {
        let m = &self.summary;
        let hits = m.lower_stop_t.len() + m.upper_stop_t.len();
        let first = m
            .lower_stop_t
            .iter()
            .chain(&m.upper_stop_t)
            .fold(f64::INFINITY, |a, &b| a.min(b));
        (hits > 0).then(|| {
            format!(
                "the heave compensator hit its end stops {hits} time(s) (lower {}, upper {}), \
                 first at t = {} s: the stroke ran from {} m to {} m against a free stroke of \
                 +-{} m; a longer stroke, a larger accumulator (softer gas spring) or a \
                 pre-charge that centres the static load keeps it off them",
                m.lower_stop_t.len(),
                m.upper_stop_t.len(),
                crate::short_number::short(first),
                crate::short_number::short(m.min_stroke),
                crate::short_number::short(m.max_stroke),
                crate::short_number::short(m.free_stroke),
            )
        })
    }
}
