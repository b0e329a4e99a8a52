//! The near-massless rope: where one element carries it exactly enough (the default mesh
//! of a light rope in air on a free body; docs/slack.md, "A light rope").

use crate::config::{Case, EndCondition};
use crate::model::motion::AxialMotion;
use crate::short_number::short;

/// The rope's mass, at its longest over the run, below this share of the body's (with added
/// mass) gets one element by default. The same share bounds the rope of the element at the
/// body in the snap-mesh rule (`slack::END_MASS_FRACTION` is this share): below it the rope's own
/// axial modes lie at least `(pi / 2) / sqrt(0.01)` = 15.7 times above the body's, it holds
/// a third of its share (0.33 %) of the first mode's kinetic energy, and one element, whose
/// linear shape is that mode's Rayleigh shape, errs in its frequency by `mu^2 / 90` (1e-6;
/// docs/slack.md, "A light rope").
pub(crate) const LIGHT_ROPE_SHARE: f64 = 0.01;

/// Why a case's rope is light enough for one element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LightRope {
    /// The rope's mass at its longest length over the run [kg].
    pub rope_mass: f64,
    /// The body's mass with its added mass [kg].
    pub body_mass: f64,
}

impl LightRope {
    /// The rope's share of the body's mass.
    pub(crate) fn share(&self) -> f64 {
        self.rope_mass / self.body_mass
    }

    /// The line `drumline check` prints for a one-element mesh.
    pub(crate) fn describe(&self) -> String {
        format!(
            "mesh: one element (model.elements = 1, the default for a light rope in air on a \
             free body): the rope ({} kg at its longest) is {} % of the body's {} kg, \
             below {:.0} %: its own axial modes lie at least {:.0}x above the body's and it is \
             quasi-static through a snap; no segment damping by default, the one axial mode \
             is the body on the rope (docs/slack.md, \"A light rope\")\n",
            short(self.rope_mass),
            short(100.0 * self.share()),
            short(self.body_mass),
            100.0 * LIGHT_ROPE_SHARE,
            0.5 * std::f64::consts::PI / self.share().sqrt(),
        )
    }
}

/// The case's rope if one element carries it: a free body on a fixed mesh, neither graded
/// nor changed during the run, in air (a fluid's drag and added mass act along the rope and
/// need its nodes), off the seabed (the landed rope needs them too), its length prescribed
/// (a tension-controlled winch's longest length is not known before the run), the rope at
/// its longest below [`LIGHT_ROPE_SHARE`] of the body.
pub(crate) fn light_rope(case: &Case) -> Option<LightRope> {
    let m = &case.model;
    let body_mass = case.end.mass + case.end.body.added_mass;
    if !matches!(case.end.condition, EndCondition::Free)
        || case.fluid.is_some()
        || case.seabed.is_some()
        || m.max_element_length.is_some()
        || m.min_element_length.is_some()
        || m.end_element_length.is_some()
        || matches!(case.motion, crate::config::Motion::Tension(_))
        || body_mass <= 0.0
    {
        return None;
    }
    let (_, longest) =
        AxialMotion::new(case.cable.length, case.motion.clone()).length_range(case.solver.t_end);
    let rope_mass = case.cable.mass_per_length * longest.max(case.cable.length);
    (rope_mass < LIGHT_ROPE_SHARE * body_mass).then_some(LightRope {
        rope_mass,
        body_mass,
    })
}
