//! When the mesh changes, computed ahead from the known `l(t)`: each integrator is stopped
//! exactly there by its stop time (docs/long-payouts.md; docs/model.md section 14).

use crate::config::Case;
use crate::model::motion::AxialMotion;
use serde::{Deserialize, Serialize};

/// Points of the scan of `l(t)` over the run. Between two of them a crossing that
/// returns within `t_end / SCAN_POINTS` is missed: the element length then exceeds its
/// limit for less than that time, which is harmless (the limit is an accuracy target).
const SCAN_POINTS: u64 = 8192;

/// More segments than this is a length history that keeps crossing the limits (a
/// sinusoidal law around them): refused rather than restarted thousands of times.
pub(crate) const MAX_SEGMENTS: usize = 256;

/// The element-length limits of a case (`None`: no limit of that kind).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Limits {
    /// `model.max_element_length` [m].
    pub max: Option<f64>,
    /// `model.min_element_length` [m].
    pub min: Option<f64>,
}

/// A time interval on one mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Segment {
    /// Start time [s] (0 or the time of a mesh change).
    pub start: f64,
    /// End time [s] (a mesh change or `solver.t_end`).
    pub end: f64,
    /// Number of elements on this interval.
    pub elements: usize,
}

/// One change of the mesh, as `summary.json` lists it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeshChange {
    /// Time of the change [s].
    pub t: f64,
    /// Elements before the change.
    pub elements_before: usize,
    /// Elements after the change.
    pub elements_after: usize,
}

/// Why a case's mesh cannot follow its length history.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {reason}")]
pub(crate) struct PlanError {
    /// The case key at fault.
    pub key: &'static str,
    /// What is wrong, and what to do.
    pub reason: String,
}

/// The meshes of a run: consecutive segments covering `[0, t_end]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Plan {
    segments: Vec<Segment>,
}

impl Plan {
    /// The plan of `case` (one segment when it sets no limit or its length is fixed).
    pub(crate) fn of_case(case: &Case) -> Result<Self, PlanError> {
        let m = &case.model;
        Self::new(
            &AxialMotion::new(case.cable.length, case.motion.clone()),
            m.elements,
            Limits {
                max: m.max_element_length,
                min: m.min_element_length,
            },
            case.solver.t_end,
            case.output.interval,
        )
    }

    /// The segments of a run of `n0` elements at the start over `[0, t_end]`. A change
    /// time within `1e-9` sampling intervals of a sample is moved onto it, so that the
    /// samples stay on their grid (the element length is then off its limit by
    /// `1e-9 interval |l'|`).
    pub(crate) fn new(
        motion: &AxialMotion,
        n0: usize,
        limits: Limits,
        t_end: f64,
        interval: f64,
    ) -> Result<Self, PlanError> {
        let l0 = motion.at(0.0).l;
        let h0 = l0 / n0 as f64;
        // Equal counts as broken: the change would be due at once, before the first step.
        if let Some(max) = limits.max.filter(|&m| h0 >= m) {
            return Err(PlanError {
                key: "model.max_element_length",
                reason: format!(
                    "{max} m is not above the element length at the start, l0 / n = {h0} m: \
                     set model.elements to at least {}",
                    (l0 / max).floor() + 1.0
                ),
            });
        }
        if let Some(min) = limits.min.filter(|&m| h0 <= m) {
            return Err(PlanError {
                key: "model.min_element_length",
                reason: format!(
                    "{min} m is not below the element length at the start, l0 / n = {h0} m: \
                     set model.elements to at most {}",
                    (l0 / min).ceil() - 1.0
                ),
            });
        }
        let mut segments = Vec::new();
        let (mut start, mut n) = (0.0, n0);
        while let Some((t, after)) = next_change(motion, n, limits, start, t_end, interval) {
            segments.push(Segment {
                start,
                end: t,
                elements: n,
            });
            if segments.len() >= MAX_SEGMENTS {
                return Err(PlanError {
                    key: "model.min_element_length",
                    reason: format!(
                        "the length history crosses the element-length limits more than {} \
                         times before t = {t} s: widen the gap between \
                         model.min_element_length and model.max_element_length / 2",
                        MAX_SEGMENTS - 1
                    ),
                });
            }
            (start, n) = (t, after);
        }
        segments.push(Segment {
            start,
            end: t_end,
            elements: n,
        });
        Ok(Self { segments })
    }

    /// The segments, in time order.
    pub(crate) fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The largest mesh of the run.
    pub(crate) fn max_elements(&self) -> usize {
        self.segments.iter().map(|s| s.elements).max().unwrap_or(0)
    }

    /// The changes between consecutive segments.
    pub(crate) fn changes(&self) -> Vec<MeshChange> {
        self.segments
            .windows(2)
            .map(|w| MeshChange {
                t: w[0].end,
                elements_before: w[0].elements,
                elements_after: w[1].elements,
            })
            .collect()
    }

    /// The changes made up to and including `t`.
    pub(crate) fn changes_until(&self, t: f64) -> Vec<MeshChange> {
        self.changes().into_iter().filter(|c| c.t <= t).collect()
    }

    /// The segment a state of `elements` elements at time `t` belongs to (a checkpoint):
    /// `start <= t <= end` on that mesh.
    pub(crate) fn segment_of(&self, t: f64, elements: usize) -> Option<usize> {
        self.segments
            .iter()
            .position(|s| s.elements == elements && s.start <= t && t <= s.end)
    }
}

/// The next change after `start` on a mesh of `n` elements: its time and the new mesh.
fn next_change(
    motion: &AxialMotion,
    n: usize,
    limits: Limits,
    start: f64,
    t_end: f64,
    interval: f64,
) -> Option<(f64, usize)> {
    let nf = n as f64;
    let too_long = |t: f64| limits.max.is_some_and(|m| motion.at(t).l > nf * m);
    // Pairs can be merged while the mesh has an even number of elements and keeps two.
    let mergeable = n.is_multiple_of(2) && n >= 4;
    let too_short = |t: f64| mergeable && limits.min.is_some_and(|m| motion.at(t).l < nf * m);
    let dt = t_end / SCAN_POINTS as f64;
    let first = (start / dt).floor() as u64 + 1;
    let mut before = start;
    for k in first..=SCAN_POINTS {
        let t = if k == SCAN_POINTS {
            t_end
        } else {
            k as f64 * dt
        };
        let (long, short) = (too_long(t), too_short(t));
        if long || short {
            let crosses = |s: f64| if long { too_long(s) } else { too_short(s) };
            let tc = snap(first_true(crosses, before, t), interval);
            if tc <= start || tc >= t_end {
                return None;
            }
            return Some((tc, if long { 2 * n } else { n / 2 }));
        }
        before = t;
    }
    None
}

/// The first time in `(a, b]` at which `holds` (false at `a`, true at `b`) becomes true,
/// to the last bit of `t`.
fn first_true(holds: impl Fn(f64) -> bool, mut a: f64, mut b: f64) -> f64 {
    loop {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            return b;
        }
        if holds(m) {
            b = m;
        } else {
            a = m;
        }
    }
}

/// `t` moved onto the sample `k interval` if it is within `1e-9` intervals of it.
fn snap(t: f64, interval: f64) -> f64 {
    let k = (t / interval).round();
    if (k * interval - t).abs() <= 1e-9 * interval {
        k * interval
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Motion;

    fn payout(l0: f64, v0: f64) -> AxialMotion {
        AxialMotion::new(l0, Motion::ConstantSpeed { v0 })
    }

    #[test]
    fn a_payout_doubles_the_mesh_where_the_elements_reach_the_limit() {
        // 10 m at 1.5 m/s, 10 elements, at most 2 m: 20 m at t = 20/3 s (n -> 20),
        // 40 m at 20 s (n -> 40); 80 m would be at 140/3 s, after t_end = 40 s.
        let limits = Limits {
            max: Some(2.0),
            min: None,
        };
        let plan = Plan::new(&payout(10.0, 1.5), 10, limits, 40.0, 0.1).unwrap();
        let c = plan.changes();
        assert_eq!(c.len(), 2);
        let exact = [20.0 / 3.0, 20.0];
        for (ch, t) in c.iter().zip(exact) {
            // Bisection to the last bit of t (t = 20 is a sample: exact).
            assert!((ch.t - t).abs() <= 2.0 * f64::EPSILON * t, "{} {t}", ch.t);
        }
        assert_eq!(c[1].t, 20.0);
        assert_eq!(
            (
                c[0].elements_before,
                c[0].elements_after,
                c[1].elements_after
            ),
            (10, 20, 40)
        );
        assert_eq!(plan.segments().last().unwrap().end, 40.0);
        assert_eq!(plan.max_elements(), 40);
        assert_eq!(plan.segment_of(20.0, 20), Some(1));
        assert_eq!(plan.segment_of(20.0, 40), Some(2));
    }

    #[test]
    fn a_recovery_merges_pairs_down_to_what_stays_even() {
        // 100 m at -1 m/s, 40 elements, at least 1 m: 40 m at t = 60 s (n -> 20),
        // 20 m at 80 s (n -> 10), 10 m at 90 s (n -> 5, odd: no further merge).
        let limits = Limits {
            max: Some(4.0),
            min: Some(1.0),
        };
        let plan = Plan::new(&payout(100.0, -1.0), 40, limits, 95.0, 1.0).unwrap();
        let c = plan.changes();
        let got: Vec<(f64, usize)> = c.iter().map(|c| (c.t, c.elements_after)).collect();
        assert_eq!(got, [(60.0, 20), (80.0, 10), (90.0, 5)]);
    }

    #[test]
    fn limits_the_start_already_breaks_are_refused() {
        let m = payout(10.0, 1.0);
        let tight = Limits {
            max: Some(0.5),
            min: None,
        };
        let e = Plan::new(&m, 10, tight, 10.0, 0.1).unwrap_err();
        assert_eq!(e.key, "model.max_element_length");
        assert!(e.reason.contains("at least 21"), "{e}");
        let loose = Limits {
            max: None,
            min: Some(2.0),
        };
        let e = Plan::new(&m, 10, loose, 10.0, 0.1).unwrap_err();
        assert_eq!(e.key, "model.min_element_length");
    }

    #[test]
    fn a_fixed_length_keeps_its_mesh() {
        let m = AxialMotion::new(10.0, Motion::Fixed);
        let limits = Limits {
            max: Some(1.5),
            min: Some(0.4),
        };
        let plan = Plan::new(&m, 10, limits, 10.0, 0.1).unwrap();
        assert!(plan.changes().is_empty());
        assert_eq!(plan.segments().len(), 1);
    }
}
