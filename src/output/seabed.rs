//! `summary.json`'s `seabed` object (landing, lift-off, largest contact force) and the warning for
//! cable piling up on the seabed, which the model cannot represent (docs/model.md section 16.4).

use crate::model::CableModel;
use serde::{Deserialize, Serialize};

/// Cable resting on the seabed beyond its horizontal extent by more than this many element
/// lengths is piling up: a real cable forms loops there (issue 15), and this model, without
/// bending stiffness, heaps it onto a few nodes. A landing's over-pay-out of a few element
/// lengths stays below it.
pub(crate) const PILE_ELEMENTS: f64 = 5.0;

/// `summary.json`'s `seabed` object (present with `[seabed]`). Touch-down and lift-off times
/// are the located sign changes of the body's switching function; the extremes are over
/// every accepted step.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SeabedSummary {
    /// The first time the seabed carried the body [s] (null if it never landed).
    pub landed_t: Option<f64>,
    /// The last time the body left the seabed [s] (null if it never did, or is on it at
    /// the end of the run).
    pub lift_off_t: Option<f64>,
    /// The largest normal force of the seabed on the body [N].
    #[serde(rename = "max_contact_N")]
    pub max_contact_n: f64,
    /// How many times the body came down onto the seabed (bounces count).
    pub touchdowns: u64,
    /// The most cable resting on the seabed at once [m].
    pub max_laid_m: f64,
    /// The most cable on the seabed beyond the horizontal extent of the laid cable [m]:
    /// cable heaped rather than laid out.
    pub max_piled_m: f64,
    /// When the heap first exceeded [`PILE_ELEMENTS`] element lengths [s] (null if never).
    pub piled_t: Option<f64>,
}

/// Watches the states of a run with a seabed and fills a [`SeabedSummary`].
#[derive(Debug, Clone)]
pub(crate) struct SeabedMonitor<'m> {
    model: &'m CableModel,
    summary: SeabedSummary,
    in_contact: bool,
    /// [`PILE_ELEMENTS`] element lengths when the heap first exceeded them [m].
    pile_limit: f64,
}

impl<'m> SeabedMonitor<'m> {
    /// From now on the states are `model`'s (a mesh change, docs/long-payouts.md).
    pub(crate) fn use_model(&mut self, model: &'m CableModel) {
        self.model = model;
    }

    /// A monitor for `model` (`None` without a seabed).
    pub(crate) fn new(model: &'m CableModel) -> Option<Self> {
        model.seabed()?;
        Some(Self {
            model,
            summary: SeabedSummary::default(),
            in_contact: false,
            pile_limit: 0.0,
        })
    }

    /// A located sign change of switching function `index` at `t` (`rising`: it increased
    /// through zero). The body's (at the model's seabed offset) falls through zero at a
    /// touch-down and rises at a lift-off.
    pub(crate) fn event(&mut self, t: f64, index: usize, rising: bool) {
        if index == self.model.seabed_switch_offset() {
            self.contact_changes(t, !rising);
        }
    }

    /// The body came down onto the seabed (`touching`) or left it, at `t`.
    fn contact_changes(&mut self, t: f64, touching: bool) {
        let s = &mut self.summary;
        if touching && !self.in_contact {
            s.touchdowns += 1;
            s.landed_t.get_or_insert(t);
            s.lift_off_t = None;
        } else if !touching && self.in_contact {
            s.lift_off_t = Some(t);
        }
        self.in_contact = touching;
    }

    /// Record the state `(t, y)` of an accepted step (every integrator locates the
    /// switches, so touch-downs and lift-offs come from [`Self::event`]).
    pub(crate) fn observe(&mut self, t: f64, y: &[f64]) {
        let s = &mut self.summary;
        s.max_contact_n = s.max_contact_n.max(self.model.end_contact(t, y));
        let (laid, extent) = self.model.laid_cable(t, y);
        let piled = (laid - extent).max(0.0);
        s.max_laid_m = s.max_laid_m.max(laid);
        s.max_piled_m = s.max_piled_m.max(piled);
        let element = self.model.axial_of_state(t, y).l / self.model.layout().elements() as f64;
        if s.piled_t.is_none() && piled > PILE_ELEMENTS * element {
            s.piled_t = Some(t);
            self.pile_limit = PILE_ELEMENTS * element;
        }
    }

    /// What was observed.
    pub(crate) fn summary(&self) -> &SeabedSummary {
        &self.summary
    }

    /// The warning for cable piled up on the seabed, if it did.
    pub(crate) fn warning(&self) -> Option<String> {
        let s = &self.summary;
        let t = s.piled_t?;
        Some(format!(
            "cable piled up on the seabed from t = {t:.6} s: up to {:.3} m of cable rests \
             there beyond its horizontal extent, more than {PILE_ELEMENTS} element lengths \
             ({:.3} m); a real cable forms loops there, which this model (no bending \
             stiffness) cannot represent: its heap and the tensions near it are not \
             physical. Pay out less after landing (the over-pay-out of a landing should be \
             a few element lengths)",
            s.max_piled_m, self.pile_limit
        ))
    }
}
