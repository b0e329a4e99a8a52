//! `end.anchor` of an anchored lower end, and the checks that need the rest of the case,
//! refused before any work with the keys and the numbers (docs/model.md section 18.5).

use super::error::CaseError;
use super::ranges::short;
use super::reader::{value_vector3, Section};
use crate::config::{Case, Dimension, EndCondition};

/// `end.anchor` (`None` for another end; required for `anchored`).
pub(super) fn anchor(s: &Section, condition: EndCondition) -> Result<Option<[f64; 3]>, CaseError> {
    let key = s.key("anchor");
    let value = match s.item("anchor") {
        None if condition == EndCondition::Anchored => {
            return Err(CaseError::new(
                &key,
                "missing: end.condition = \"anchored\" needs end.anchor = [x, y, z] [m], the \
                 anchor from the sheave's mean position (x down)",
            ))
        }
        None => return Ok(None),
        Some(item) => item,
    };
    if condition != EndCondition::Anchored {
        return Err(CaseError::new(
            &key,
            "only used with end.condition = \"anchored\"",
        ));
    }
    let Some(v) = value.as_value() else {
        return Err(CaseError::new(&key, "expected a 3-vector [x, y, z] [m]"));
    };
    let a = value_vector3(&key, v)?;
    if a.iter().any(|c| !c.is_finite()) {
        return Err(CaseError::new(&key, "must be finite"));
    }
    Ok(Some(a))
}

/// The checks of an anchored case that need the whole case (docs/model.md section 18.5).
/// The distance limit: the straight line at the largest tension the rope can carry,
/// strain 1, is the limit no static state reaches; an anchor beyond `L0` is reported with
/// the strain the taut line would need. With a `[seabed]` the anchor may lie below it by
/// the static penetration `w / k_c` of the rope lying on it (`w` its submerged weight per
/// length, `k_c` the seabed's `cable_stiffness`).
pub(super) fn check(case: &Case, unstretched: f64) -> Result<(), CaseError> {
    let Some(a) = case.end.anchor else {
        return Ok(());
    };
    match case.model.dimension {
        Dimension::One => {
            return Err(CaseError::new(
                "end.condition",
                "an anchored end needs model.dimension = 2 or 3 (the 1-D model keeps v only)",
            ))
        }
        Dimension::Two if a[2] != 0.0 => {
            return Err(CaseError::new(
                "end.anchor",
                format!(
                    "z = {} m: the 2-D model keeps x and y only; give z = 0 or model.dimension = 3",
                    short(a[2])
                ),
            ))
        }
        _ => {}
    }
    for (key, given) in [
        (
            "model.max_element_length",
            case.model.max_element_length.is_some(),
        ),
        (
            "model.min_element_length",
            case.model.min_element_length.is_some(),
        ),
    ] {
        if given {
            return Err(CaseError::new(
                key,
                "mesh changes during a run do not carry an anchored end's prescribed node \
                 (not supported for end.condition = \"anchored\")",
            ));
        }
    }
    let distance = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if distance >= unstretched {
        return Err(CaseError::new(
            "end.anchor",
            format!(
                "{} m from the sheave, not closer than the cable's unstretched length {} m \
                 (cable.length {} m in the prestressed state): the line would have to stretch \
                 by {:.3} %, and an anchored line must reach its anchor slack or with a sag",
                short(distance),
                short(unstretched),
                short(case.cable.length),
                100.0 * (distance / unstretched - 1.0)
            ),
        ));
    }
    if let Some(sb) = &case.seabed {
        let (_, rho_sub) = crate::model::prestress::submerged_masses(case);
        let penetration = case.gravity * rho_sub / sb.cable_stiffness;
        // Round-off of a depth written with the anchor's digits.
        let slack = 1e-9 * sb.depth.abs().max(1.0);
        if a[0] < sb.depth - slack {
            return Err(CaseError::new(
                "end.anchor",
                format!(
                    "x = {} m is above the seabed (seabed.depth = {} m): an anchor on a \
                     seabed lies on it",
                    short(a[0]),
                    short(sb.depth)
                ),
            ));
        }
        if a[0] > sb.depth + penetration + slack {
            return Err(CaseError::new(
                "end.anchor",
                format!(
                    "x = {} m is {} m below the seabed (seabed.depth = {} m), deeper than the \
                     rope's static penetration w / seabed.cable_stiffness = {} m",
                    short(a[0]),
                    short(a[0] - sb.depth),
                    short(sb.depth),
                    short(penetration)
                ),
            ));
        }
    }
    Ok(())
}
