//! `summary.json`'s `winch` object (docs/model.md section 19): the largest speed and power, the
//! energy taken and given back, and the time at each limit, from every accepted step.

use crate::model::winch::WinchLimit;
use crate::model::CableModel;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// `time_at`'s entry for the time a program's length stage (or the hold after its last
/// stage) drives the drum along its path, where the winch's equation and its limits are
/// not in force.
pub(crate) const PATH: &str = "path";

/// What a tension-controlled winch did over the run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct WinchSummary {
    /// The largest `|l'|` [m/s].
    pub max_speed: f64,
    /// The largest `|N(0) l'|` [W].
    pub max_power: f64,
    /// `Int max(N(0) l', 0) dt` [J]: taken from the rope while paying out (rendering).
    pub energy_taken: f64,
    /// `Int max(-N(0) l', 0) dt` [J]: given back to the rope while recovering.
    pub energy_given: f64,
    /// The time [s] spent with each limit setting `l''` (`free`: none; `path`: a
    /// program's length stage or its final hold drives `l`).
    pub time_at: BTreeMap<String, f64>,
    /// The length at the end of the run [m].
    pub final_length: f64,
}

/// Accumulates a [`WinchSummary`] at every accepted step (trapezoids for the energies,
/// the limit of the step's end for its time).
pub(crate) struct WinchMonitor<'m> {
    model: &'m CableModel,
    last: Option<(f64, f64)>,
    summary: WinchSummary,
}

impl<'m> WinchMonitor<'m> {
    /// A monitor for `model`'s winch (`None` without one).
    pub(crate) fn new(model: &'m CableModel) -> Option<Self> {
        model.winch()?;
        let mut time_at: BTreeMap<String, f64> = WinchLimit::ALL
            .iter()
            .map(|l| (l.name().to_string(), 0.0))
            .collect();
        if !model.case().stages.is_empty() {
            time_at.insert(PATH.to_string(), 0.0);
        }
        Some(Self {
            model,
            last: None,
            summary: WinchSummary {
                time_at,
                ..WinchSummary::default()
            },
        })
    }

    /// From now on the states are `model`'s (a stage of a winch program).
    pub(crate) fn use_model(&mut self, model: &'m CableModel) {
        self.model = model;
    }

    /// Record the accepted step ending at `(t, y)`.
    pub(crate) fn observe(&mut self, t: f64, y: &[f64]) {
        let (q, p) = y.split_at(self.model.layout().lifted_nq());
        let (ax, limit) = self.model.axial_and_limit(t, q, p);
        let power = self.model.node_tension(t, y, 0) * ax.dl;
        let s = &mut self.summary;
        s.max_speed = s.max_speed.max(ax.dl.abs());
        s.max_power = s.max_power.max(power.abs());
        s.final_length = ax.l;
        if let Some((t0, p0)) = self.last {
            let dt = t - t0;
            s.energy_taken += 0.5 * dt * (p0.max(0.0) + power.max(0.0));
            s.energy_given += 0.5 * dt * ((-p0).max(0.0) + (-power).max(0.0));
            // A length stage (and the hold after a program) drives `l` along its path:
            // no limit of the winch's equation sets `l''` there.
            let driven = self.model.stage().is_some_and(|st| st.drive.is_some());
            let name = if driven && limit == WinchLimit::Free {
                PATH
            } else {
                limit.name()
            };
            *s.time_at.entry(name.to_string()).or_default() += dt;
        }
        self.last = Some((t, power));
    }

    /// What it recorded.
    pub(crate) fn summary(&self) -> &WinchSummary {
        &self.summary
    }
}
