//! `[vessel.compensator]`: the passive heave compensator's keys, and the checks that need the
//! whole case: incompatible features, the static stroke (docs/case-keys.md).

use super::error::CaseError;
use super::ranges::{short, Range};
use super::reader::{number, required_number, Section};
use crate::config::{Case, Compensator, Dimension, EndCondition, Motion};
use crate::model::compensator::{GasSpring, END_STOP_BUFFER};

/// A stroke up to 100 m (offshore PHC cylinders have 3-10 m).
const STROKE: Range = Range::positive(100.0, "m");
/// An accumulator bank up to 1000 m^3 (offshore banks hold ~1-20 m^3).
const GAS_VOLUME: Range = Range::positive(1000.0, "m^3");
/// Up to 1 GPa (offshore accumulators work at 5-30 MPa).
const PRESSURE: Range = Range::positive(1e9, "Pa");
/// Isothermal (1) to adiabatic (1.4 for nitrogen).
const POLYTROPIC: Range = Range::size(1.0, 1.4, "");
/// Up to 100 m^2.
const AREA: Range = Range::positive(100.0, "m^2");
/// Up to 10 000 t.
const MASS: Range = Range::positive(1e7, "kg");
const DAMPING: Range = Range::non_negative(1e12, "N s/m");
const FRICTION: Range = Range::non_negative(1e10, "N");

/// `[vessel.compensator]` (absent: `None`).
pub(crate) fn compensator(s: &Section) -> Result<Option<Compensator>, CaseError> {
    if !s.present() {
        return Ok(None);
    }
    let c = Compensator {
        stroke: required_number(s, "stroke", STROKE)?,
        gas_volume: required_number(s, "gas_volume", GAS_VOLUME)?,
        precharge: required_number(s, "precharge", PRESSURE)?,
        // Heave periods (5-20 s) are too short for the gas to exchange its heat with the
        // accumulator's walls: adiabatic unless the case says otherwise.
        polytropic: number(s, "polytropic", POLYTROPIC)?.unwrap_or(1.4),
        piston_area: required_number(s, "piston_area", AREA)?,
        mass: required_number(s, "mass", MASS)?,
        damping: number(s, "damping", DAMPING)?.unwrap_or(0.0),
        friction: number(s, "friction", FRICTION)?.unwrap_or(0.0),
    };
    let swept = c.piston_area * c.stroke;
    if c.gas_volume < swept {
        return Err(CaseError::new(
            &s.key("gas_volume"),
            format!(
                "{} m^3 is below the volume the piston sweeps over the stroke, piston_area x \
                 stroke = {} m^3: at the end of the stroke the gas would be compressed to less \
                 than half its mid-stroke volume (a stiffening of 2^n and more), outside a gas \
                 spring's working range; give a larger accumulator",
                short(c.gas_volume),
                short(swept)
            ),
        ));
    }
    if c.stroke <= 2.0 * END_STOP_BUFFER {
        return Err(CaseError::new(
            &s.key("stroke"),
            format!(
                "{} m leaves no free stroke between the end stops' buffers ({} m at each end)",
                short(c.stroke),
                short(END_STOP_BUFFER)
            ),
        ));
    }
    Ok(Some(c))
}

/// Refuse a compensator in a case it cannot run in, and one whose static equilibrium is
/// outside its free stroke (naming the numbers and the pre-charge that centres it).
pub(crate) fn check(case: &Case, c: &Compensator) -> Result<(), CaseError> {
    let key = "vessel.compensator";
    let refuse = |reason: &str| Err(CaseError::new(key, reason));
    // The winch's length and the stroke would be two coupled states of the border: the
    // drum tension N(0) that sets l'' moves with the sheave, and the rod's load is N(0),
    // so each state's acceleration reads the other's. The bordered solve (problem.rs
    // `Border`) carries one: refused, naming the winch's key beside this one.
    // (A program's motion is a tension winch's too: its stages are named first.)
    let winch = if !case.stages.is_empty() {
        Some("a staged program [[motion.stage]]")
    } else if matches!(case.motion, Motion::Tension(_)) {
        Some("motion.law = \"tension\"")
    } else {
        None
    };
    if let Some(winch) = winch {
        return refuse(&format!(
            "cannot be combined with {winch}: the winch's length l and the compensator's \
             stroke s would both be states of the Jacobian's border, coupled through the \
             drum tension N(0) (it sets l'' and loads the rod), and the bordered Newton \
             solve carries one; give the winch a length law (motion.law = \"fixed\", \
             \"constant-speed\", \"profile\" or \"table\") or leave out \
             [vessel.compensator]"
        ));
    }
    if case.end.condition == EndCondition::Anchored {
        return refuse(
            "cannot be combined with end.condition = \"anchored\" (the anchored end's \
             prescribed position is relative to a prescribed sheave)",
        );
    }
    if case.model.dimension == Dimension::One {
        return refuse(
            "needs the axial displacement u (model.dimension = 2 or 3): the stroke moves the \
             sheave along x",
        );
    }
    if case.model.max_element_length.is_some() || case.model.min_element_length.is_some() {
        return Err(CaseError::new(
            "model.max_element_length",
            "mesh changes during the run cannot carry the compensator's stroke: give \
             model.elements",
        ));
    }
    let spring = GasSpring::new(*c, case.gravity);
    let n0 = crate::model::prestress::Prestress::new(case, &[]).at(0.0, case.cable.length);
    let s = spring.equilibrium(n0);
    if !s.is_finite() || s.abs() >= spring.buffer_start() {
        return Err(CaseError::new(
            "vessel.compensator.precharge",
            format!(
                "{} Pa puts the static equilibrium (the cable's pull {} N plus the rod's \
                 weight {} N) at a stroke of {} m from mid-stroke, outside the free stroke \
                 +-{} m; the pre-charge that centres it is {} Pa",
                short(c.precharge),
                short(n0),
                short(c.mass * case.gravity),
                short(s),
                short(spring.buffer_start()),
                short(spring.centring_precharge(n0))
            ),
        ));
    }
    Ok(())
}
