//! A staged winch program with a tension stage in the model: the stage being run, how it drives
//! `l, l'`, and the switching function that ends it (docs/model.md section 19.4).

use super::motion::LengthDrive;
use super::winch::Winch;
use super::CableModel;
use crate::config::{Motion, Stage, StageEnd};

/// The servo's rate `w` [rad/s] of a length stage: a start off the path is taken back
/// within `~ 5 / w = 2.5 s` (to `e^-5`), slow against the cable's axial modes (so no
/// stiffness is added) and fast against a stage (minutes).
pub(crate) const SERVO_RATE: f64 = 2.0;

/// The fraction of the end body's submerged weight the seabed carries when the body has
/// "landed" (`until = "landed"`): half, past the first touch of a bouncing landing.
pub(crate) const LANDED_FRACTION: f64 = 0.5;

/// The tension at the lower end, as a fraction of the end body's submerged weight, below
/// which the line is "slack" (`until = "slack"`): a slack element's tension is clipped
/// at zero (section 15), so the switch sits just above it.
pub(crate) const SLACK_FRACTION: f64 = 1e-3;

/// A length stage of a tension program follows its path through a servo.
impl LengthDrive {
    /// `l''` at `(t, l, l')`: the path's own, and the servo's pull onto it.
    #[inline]
    pub(crate) fn acceleration(&self, t: f64, l: f64, dl: f64) -> f64 {
        let p = self.path.at(t - self.t0);
        let w = SERVO_RATE;
        p.ddl + 2.0 * w * (p.dl - dl) + w * w * (p.l - l)
    }
}

/// The switching function that ends a stage on a condition (`g < 0` until it holds).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum StageSwitch {
    /// `g = (seabed's normal force on the body) - LANDED_FRACTION W_body`.
    Landed {
        /// `LANDED_FRACTION W_body` [N].
        force: f64,
    },
    /// `g = SLACK_FRACTION W_body - N(l)`: the lower end's tension falls to zero.
    Slack {
        /// `SLACK_FRACTION W_body` [N] (at least 1e-6 N for a line without a body).
        tension: f64,
    },
    /// `g = (N(0) - x) s`, `s` the sign of `N(0) - x` at the stage's start reversed: the
    /// drum tension reaches `x` from either side.
    Tension {
        /// `x` [N].
        target: f64,
        /// +1 to rise to it, -1 to fall to it.
        direction: f64,
    },
}

/// The stage a model runs: its drive of `l, l'` and its switching function.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ActiveStage {
    /// The stage's index in the program.
    pub index: usize,
    /// A length stage's path (`None`: tension-controlled).
    pub drive: Option<LengthDrive>,
    /// What ends it on the state (`None`: a time).
    pub switch: Option<StageSwitch>,
}

impl CableModel {
    /// The model of stage `index` of the program, `stage`, starting at `(t0, y0)`.
    pub(crate) fn for_stage(&self, index: usize, stage: &Stage, t0: f64, y0: &[f64]) -> Self {
        let mut m = self.clone();
        let w = self.layout.winch_index().expect("a program has a winch");
        let l0 = y0[w];
        let (body, _) = super::prestress::submerged_masses(&self.case);
        let weight = body * self.case.gravity;
        let mut drive = None;
        match &stage.law {
            Motion::Tension(c) => m.winch = Some(Winch::new(c.clone(), self.case.min_length)),
            law => drive = Some(LengthDrive::new(law, t0, l0)),
        }
        let switch = match stage.end {
            StageEnd::Landed => Some(StageSwitch::Landed {
                force: LANDED_FRACTION * weight,
            }),
            StageEnd::Slack => Some(StageSwitch::Slack {
                tension: (SLACK_FRACTION * weight).max(1e-6),
            }),
            StageEnd::Tension(target) => {
                let n0 = m.node_tension(t0, y0, 0);
                Some(StageSwitch::Tension {
                    target,
                    direction: if n0 <= target { 1.0 } else { -1.0 },
                })
            }
            StageEnd::Time(_) | StageEnd::Length(_) => None,
        };
        m.stage = Some(ActiveStage {
            index,
            drive,
            switch,
        });
        m
    }

    /// The stage it runs (`None` outside a program).
    pub(crate) fn stage(&self) -> Option<&ActiveStage> {
        self.stage.as_ref()
    }

    /// A length stage's `l''` at `(t, l, l')` (`None`: the winch's equation sets it).
    #[inline]
    pub(super) fn driven_acceleration(&self, t: f64, l: f64, dl: f64) -> Option<f64> {
        let d = self.stage.as_ref()?.drive.as_ref()?;
        Some(d.acceleration(t, l, dl))
    }

    /// The offset of the stage's switching function, after the cable's and the seabed's.
    pub(crate) fn stage_switch_index(&self) -> Option<usize> {
        self.stage.as_ref()?.switch?;
        Some(self.seabed_switch_offset() + self.seabed_switch_count())
    }

    /// The number of the stage's switching functions (0 or 1).
    pub(super) fn stage_switch_count(&self) -> usize {
        usize::from(self.stage_switch_index().is_some())
    }

    /// The stage's switching function at `(t, q, p)` (lifted; meaningful only with
    /// [`Self::stage_switch_index`]).
    pub(super) fn stage_switch(&self, t: f64, q: &[f64], p: &[f64]) -> f64 {
        let Some(switch) = self.stage.as_ref().and_then(|s| s.switch) else {
            return 0.0;
        };
        let ax = self.axial(t, q, p);
        match switch {
            StageSwitch::Landed { force } => match &self.seabed {
                Some(s) => s.body_normal(&self.contact_state(t, q, p)) - force,
                None => -force,
            },
            StageSwitch::Slack { tension } => {
                let n = self.layout.elements();
                tension - self.element_tension_of(q, p, n - 1, 1.0, &ax)
            }
            StageSwitch::Tension { target, direction } => {
                (self.drum_tension_of(q, p, &ax) - target) * direction
            }
        }
    }

    /// Does the stage's condition hold at `(t, y)` (its switch on the side `g >= 0`)?
    pub(crate) fn stage_condition_holds(&self, t: f64, y: &[f64]) -> bool {
        if self.stage_switch_index().is_none() {
            return false;
        }
        let y = self.lifted_state(t, y);
        let (q, p) = y.split_at(self.layout.lifted_nq());
        self.stage_switch(t, q, p) >= 0.0
    }
}
