//! `summary.json`'s `tension_statistics`: the extremes of the tension over the run, the
//! slack intervals and the snap loads, observed at every accepted step of the integrator
//! (not only at samples: a snap lasts a fraction of the first axial period), and the
//! warnings they call for (docs/slack.md).
//!
//! - Tensions are the node tensions ([`CableModel::node_tension`], clamped with the
//!   tension-only law), at `t >= output.statistics_from`.
//! - "Slack" means some element is slack. Each step of a run with located switches lies on
//!   one side of every switch, so the state at a step's start says whether the cable was
//!   slack during the step (`slack_seconds` adds such steps).
//! - A slack interval that starts less than one first axial period after the previous one
//!   ended continues it: after a snap an undamped rope chatters about zero tension on the
//!   time scale of its axial waves, and that is one slack event, not many.
//! - `snap_max_N`: the largest tension within one first axial period after the end of a
//!   slack interval (the snap).

use crate::model::CableModel;
use serde::{Deserialize, Serialize};

/// The tension statistics of a run (`summary.json` `tension_statistics`). Tensions [N],
/// times [s]; `None` (null) where nothing was observed.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[allow(non_snake_case)]
pub struct TensionStatistics {
    /// The largest tension anywhere on the cable, when and where (`x / l`).
    pub max_N: Option<f64>,
    pub max_t: Option<f64>,
    pub max_xi: Option<f64>,
    /// The smallest tension anywhere on the cable.
    pub min_N: Option<f64>,
    /// The extremes of the tension at the drum.
    pub drum_max_N: Option<f64>,
    pub drum_min_N: Option<f64>,
    /// How many times some part of the cable went slack (intervals closer than one first
    /// axial period merged).
    pub slack_events: u64,
    /// Total time with some part of the cable slack.
    pub slack_seconds: f64,
    /// When the cable first went slack (null if never).
    pub first_slack_t: Option<f64>,
    /// The largest tension within one first axial period after a re-tensioning (null if
    /// the cable never went slack and taut again).
    pub snap_max_N: Option<f64>,
    /// The drum tension of the static state (the submerged weight of cable and end).
    pub static_drum_N: f64,
}

/// Thresholds of the loop warning: the model keeps a slack part straight (no bending
/// stiffness, no transverse stiffness there), where a real rope falls into loops.
const LOOP_FRACTION: f64 = 0.25;
/// ... or one element slack without interruption for this many first axial periods.
const LOOP_PERIODS: f64 = 20.0;

/// Accumulates [`TensionStatistics`] from the states at accepted steps.
pub struct TensionObserver<'m> {
    model: &'m CableModel,
    from: f64,
    /// The first axial period [s]: the merge gap and the snap window.
    period: f64,
    stats: TensionStatistics,
    /// The previous accepted step: time, and whether some element was slack.
    previous: Option<(f64, bool)>,
    /// End of the last slack interval (when the cable became fully taut).
    taut_since: Option<f64>,
    /// Per element, since when it has been slack.
    slack_since: Vec<Option<f64>>,
    first_slack_xi: Option<f64>,
    /// The largest slack fraction of the cable's length seen, and when.
    max_fraction: (f64, f64),
    /// The longest uninterrupted slack of one element seen: duration, element.
    longest: (f64, usize),
}

impl<'m> TensionObserver<'m> {
    /// For `model`'s run, counting from `output.statistics_from`.
    pub fn new(model: &'m CableModel) -> Self {
        let case = model.case();
        Self {
            model,
            from: case.output.statistics_from,
            period: first_axial_period(model),
            stats: TensionStatistics {
                static_drum_N: model.prestress(0.0, case.cable.length),
                ..Default::default()
            },
            previous: None,
            taut_since: None,
            slack_since: vec![None; model.layout().elements()],
            first_slack_xi: None,
            max_fraction: (0.0, 0.0),
            longest: (0.0, 0),
        }
    }

    /// The first axial period used as merge gap and snap window [s].
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The state `y` at an accepted step at `t` (increasing).
    pub fn observe(&mut self, t: f64, y: &[f64]) {
        if t < self.from {
            return;
        }
        let model = self.model;
        let n = model.layout().elements();
        let st = &mut self.stats;
        for node in 0..=n {
            let tension = model.node_tension(t, y, node);
            if st.max_N.is_none_or(|m| tension > m) {
                st.max_N = Some(tension);
                st.max_t = Some(t);
                st.max_xi = Some(node as f64 / n as f64);
            }
            if st.min_N.is_none_or(|m| tension < m) {
                st.min_N = Some(tension);
            }
            if node == 0 {
                st.drum_max_N = Some(st.drum_max_N.map_or(tension, |m| m.max(tension)));
                st.drum_min_N = Some(st.drum_min_N.map_or(tension, |m| m.min(tension)));
            }
            if let Some(since) = self.taut_since {
                if t - since <= self.period {
                    st.snap_max_N = Some(st.snap_max_N.map_or(tension, |m| m.max(tension)));
                }
            }
        }
        let mut slack_count = 0;
        let mut first = None;
        for (e, since) in self.slack_since.iter_mut().enumerate() {
            let slack = model.element_slack(t, y, e);
            match (slack, *since) {
                (true, None) => *since = Some(t),
                (false, Some(s)) => {
                    if t - s > self.longest.0 {
                        self.longest = (t - s, e);
                    }
                    *since = None;
                }
                _ => {}
            }
            if slack {
                slack_count += 1;
                first.get_or_insert(e);
            }
        }
        let slack = slack_count > 0;
        let fraction = slack_count as f64 / n as f64;
        if fraction > self.max_fraction.0 {
            self.max_fraction = (fraction, t);
        }
        let was_slack = self.previous.is_some_and(|(_, s)| s);
        if let Some((t_prev, true)) = self.previous {
            st.slack_seconds += t - t_prev;
        }
        if slack && !was_slack {
            if st.first_slack_t.is_none() {
                st.first_slack_t = Some(t);
                self.first_slack_xi = first.map(|e| (e as f64 + 0.5) / n as f64);
            }
            // A new event unless it continues the chatter of the last one.
            if self.taut_since.is_none_or(|since| t - since > self.period) {
                st.slack_events += 1;
            }
        }
        if !slack && was_slack {
            self.taut_since = Some(t);
        }
        self.previous = Some((t, slack));
    }

    /// The statistics, and the warnings for the user (also for `summary.json`).
    pub fn finish(mut self, t_end: f64) -> (TensionStatistics, Vec<String>) {
        for (e, since) in self.slack_since.iter().enumerate() {
            if let Some(s) = since {
                if t_end - s > self.longest.0 {
                    self.longest = (t_end - s, e);
                }
            }
        }
        let st = self.stats;
        let mut warnings = Vec::new();
        if let Some(t1) = st.first_slack_t {
            let snap = match st.snap_max_N {
                Some(s) => format!(
                    "; the largest snap load {} N is {:.2} times the static drum tension {} N",
                    round(s),
                    s / st.static_drum_N,
                    round(st.static_drum_N)
                ),
                None => String::new(),
            };
            warnings.push(format!(
                "the cable went slack {} time(s) ({:.3} s in all), first at t = {:.3} s near \
                 x/l = {:.3}{snap}",
                st.slack_events,
                st.slack_seconds,
                t1,
                self.first_slack_xi.unwrap_or(f64::NAN),
            ));
        }
        let (fraction, at) = self.max_fraction;
        let (longest, element) = self.longest;
        let n = self.model.layout().elements() as f64;
        if fraction > LOOP_FRACTION || longest > LOOP_PERIODS * self.period {
            warnings.push(format!(
                "long slack: up to {:.0} % of the cable slack at once (t = {at:.3} s), one \
                 part (near x/l = {:.3}) slack for {longest:.3} s without interruption; a real \
                 rope falls into loops there, which this model (a straight slack part, no \
                 bending stiffness) cannot represent: results past that time are not physical \
                 (docs/slack.md)",
                100.0 * fraction,
                (element as f64 + 0.5) / n,
            ));
        }
        (st, warnings)
    }
}

/// A tension rounded for a message (to 1 N).
fn round(x: f64) -> f64 {
    x.round()
}

/// The first axial period of the cable [s]: with an end mass `m` free to move axially,
/// `2 pi sqrt((m + rho l / 3) / (EA / l))` (Rayleigh); with a fixed lower end, `2 l / c`,
/// `c = sqrt(EA / rho)` (the fixed-fixed bar).
pub fn first_axial_period(model: &CableModel) -> f64 {
    let case = model.case();
    let (l, rho, ea) = (
        case.cable.length,
        case.cable.mass_per_length,
        case.cable.axial_stiffness,
    );
    if case.end.condition.is_free(0) {
        let mass = case.end.mass + case.end.body.added_mass + rho * l / 3.0;
        2.0 * std::f64::consts::PI * (mass * l / ea).sqrt()
    } else {
        2.0 * l / (ea / rho).sqrt()
    }
}
