//! The `[seabed]` section and its checks before any work (docs/model.md section 16,
//! docs/slack.md "Seabed").

use super::error::CaseError;
use super::ranges::{short, Range};
use super::reader::{number, required_number, Section};
use crate::config::{Dimension, EndCondition, Seabed, Vessel};

/// Depths as lengths: the cable must reach them.
const DEPTH: Range = Range::size(1e-6, 1e5, "m");
/// Stiffnesses of any soil or test rig, and far beyond (steel on steel, a 1 mm contact
/// patch, is ~1e9 N/m); the bounds keep `k dt^2 / m` away from overflow.
const BODY_STIFFNESS: Range = Range::positive(1e15, "N/m");
const CABLE_STIFFNESS: Range = Range::positive(1e15, "N/m^2");
/// A damping ratio: 1 is critical; beyond 100 the seabed is a dashpot, not a spring.
const DAMPING_RATIO: Range = Range::non_negative(100.0, "");
/// Coulomb coefficients of real soils are 0.1 to 1.5; 100 is a key error.
const FRICTION: Range = Range::non_negative(100.0, "");
const FRICTION_SPEED: Range = Range::size(1e-9, 1e3, "m/s");

/// Default damping ratio of both contacts: half of critical, a soft, dissipative soil. A
/// body landing bounces back with `exp(-pi z / sqrt(1 - z^2)) = 16 %` of its speed
/// (restitution of a linear spring-damper), and comes to rest within one contact period.
pub(crate) const DEFAULT_DAMPING: f64 = 0.5;
/// Default Coulomb coefficient (issue 15: wire rope and steel frames on sand and clay are
/// 0.3 to 0.8).
pub(crate) const DEFAULT_FRICTION: f64 = 0.5;
/// Default regularisation speed [m/s]: 1 cm/s is below the currents and drift speeds of
/// either scale that matter for sliding (tenths of m/s), so a body pushed at half its
/// friction limit creeps at 6 mm/s at most.
pub(crate) const DEFAULT_FRICTION_SPEED: f64 = 0.01;

/// What the seabed needs to know of the rest of the case.
pub(crate) struct Setting<'a> {
    pub condition: EndCondition,
    pub dimension: Dimension,
    /// `l0` [m]: the body's depth in P below the sheave at `t = 0`.
    pub length: f64,
    pub vessel: &'a Vessel,
}

/// The `[seabed]` section (`None` if absent).
pub(crate) fn seabed(s: &Section, setting: &Setting) -> Result<Option<Seabed>, CaseError> {
    if !s.present() {
        return Ok(None);
    }
    let section = s.path();
    let condition = match setting.condition {
        EndCondition::Free | EndCondition::Anchored => None,
        EndCondition::Fixed => Some("fixed"),
        EndCondition::Guided => Some("guided"),
    };
    if let Some(name) = condition {
        return Err(CaseError::new(
            section,
            format!(
                "a {name} lower end moves with the sheave and cannot land: [seabed] needs \
                 end.condition = \"free\""
            ),
        ));
    }
    if setting.dimension == Dimension::One {
        return Err(CaseError::new(
            section,
            "the 1-D model keeps only v, so nothing can move towards the seabed: [seabed] \
             needs model.dimension = 2 or 3",
        ));
    }
    let number = |name: &str, range: Range| number(s, name, range);
    let required = |name: &str, range: Range| required_number(s, name, range);
    let depth = required("depth", DEPTH)?;
    let heave0 = crate::model::vessel::VesselMotion::new(setting.vessel)
        .at(0.0)
        .d
        .x;
    let body_depth = setting.length + heave0;
    let anchored = setting.condition == EndCondition::Anchored;
    if depth <= body_depth && !anchored {
        return Err(CaseError::new(
            &s.key("depth"),
            format!(
                "{} m is not below the body's initial depth {} m (cable.length plus the \
                 sheave's heave at t = 0): the run must start with the body clear of the \
                 seabed",
                short(depth),
                short(body_depth)
            ),
        ));
    }
    Ok(Some(Seabed {
        depth,
        // An anchored end has no body: its stiffness is never used (the anchor holds it).
        body_stiffness: match anchored {
            true => number("body_stiffness", BODY_STIFFNESS)?.unwrap_or(1.0),
            false => required("body_stiffness", BODY_STIFFNESS)?,
        },
        cable_stiffness: required("cable_stiffness", CABLE_STIFFNESS)?,
        body_damping: number("body_damping", DAMPING_RATIO)?.unwrap_or(DEFAULT_DAMPING),
        cable_damping: number("cable_damping", DAMPING_RATIO)?.unwrap_or(DEFAULT_DAMPING),
        friction: number("friction", FRICTION)?.unwrap_or(DEFAULT_FRICTION),
        friction_speed: number("friction_speed", FRICTION_SPEED)?.unwrap_or(DEFAULT_FRICTION_SPEED),
    }))
}
