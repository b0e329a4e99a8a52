//! What a winch program's stages say before the run: the lengths it runs between and the
//! times its stages end where those are known (docs/estimates.md).

use crate::config::{Case, Motion, StageEnd};
use crate::model::motion::LengthDrive;

/// The longest the cable of a program can be [m]: the rope on the drum, the seabed's
/// depth, the lengths the stages run to, the initial length.
pub(crate) fn longest_length(case: &Case) -> f64 {
    let mut longest = case.cable.length;
    for s in &case.stages {
        if let Motion::Tension(w) = &s.law {
            longest = longest.max(w.max_length.unwrap_or(0.0));
        }
        if let StageEnd::Length(l) = s.end {
            longest = longest.max(l);
        }
    }
    if let Some(b) = &case.seabed {
        longest = longest.max(b.depth);
    }
    longest
}

/// The shortest length a program's stages run to [m] (the initial length if none runs
/// in; a tension stage's recovery stops at `motion.min_length`, but where it stops is not
/// known before the run).
pub(crate) fn shortest_length(case: &Case) -> f64 {
    case.stages
        .iter()
        .filter_map(|s| match s.end {
            StageEnd::Length(l) => Some(l),
            _ => None,
        })
        .fold(case.cable.length, f64::min)
}

/// The time [s] each stage of the program ends, where it is known before the run: a
/// length stage's `until_length` from a start known ahead (the path's closed form), an
/// `until_time`; `None` from the first stage whose end depends on the run (a condition,
/// or a length reached from a start left by a tension stage) on.
pub(crate) fn known_ends(case: &Case) -> Vec<Option<f64>> {
    // The start of the next stage: its time where known, with its length where known.
    let mut start: Option<(f64, Option<f64>)> = Some((0.0, Some(case.cable.length)));
    case.stages
        .iter()
        .map(|s| {
            start = match (start, s.end) {
                (Some((t0, Some(l))), StageEnd::Length(target)) => {
                    reach_time(&s.law, l, target).map(|dt| (t0 + dt, Some(target)))
                }
                (Some((t0, l)), StageEnd::Time(t)) if t.is_finite() => {
                    let reached = match (&s.law, l) {
                        (Motion::ConstantSpeed { v0 }, Some(l)) => Some(l + v0 * (t - t0)),
                        _ => None,
                    };
                    Some((t, reached))
                }
                _ => None,
            };
            start.map(|k| k.0)
        })
        .collect()
}

/// The time the length law `law` takes from `l` to `target` (`None` for other laws, or
/// if its path never gets there): the model's own [`LengthDrive::time_at_length`].
pub(crate) fn reach_time(law: &Motion, l: f64, target: f64) -> Option<f64> {
    match law {
        Motion::ConstantSpeed { .. } | Motion::Profile { .. } | Motion::Table(_) => {
            LengthDrive::new(law, 0.0, l).time_at_length(target)
        }
        _ => None,
    }
}
