//! Checks that need several keys at once: the memory a discretisation needs, the first
//! natural frequency `omega_ratio` refers to, the length history above its minimum.

use super::error::CaseError;
use super::ranges::short;
use crate::config::{Dimension, EndCondition, Motion, Tension};
use crate::model::motion::AxialMotion;

/// Largest working set accepted for one run.
pub(crate) const MEMORY_LIMIT_BYTES: f64 = 16.0 * 1024.0 * 1024.0 * 1024.0;

/// Banded matrices kept at once: `M`, its LU, the Newton matrix and its LU, and one
/// spare (the Jacobian blocks `C`, `K` reuse the same shape).
const BANDED_MATRICES: f64 = 5.0;
/// State-sized vectors of length `2 nq` (state, rates, error weights, RK stages, ...).
const STATE_VECTORS: f64 = 20.0;

/// Number of unknowns `nq` of `elements` linear elements (node 0 is clamped, the lower
/// node keeps only its free components), as `f64` so that absurd counts cannot overflow.
pub(crate) fn unknowns(elements: f64, dimension: Dimension, end: EndCondition) -> f64 {
    let comps = dimension.components();
    let free_at_end = comps.iter().filter(|&&c| end.is_free(c)).count();
    (elements - 1.0) * comps.len() as f64 + free_at_end as f64
}

/// Estimated bytes of one run: about five LAPACK-band matrices of `(3 kl + 1) x nq`
/// doubles (`kl = 2 c - 1` for `c` components per node: two neighbouring nodes couple)
/// plus about twenty vectors of `2 nq` doubles.
pub(crate) fn memory_bytes(elements: f64, dimension: Dimension, end: EndCondition) -> f64 {
    let nq = unknowns(elements, dimension, end);
    let kl = 2.0 * dimension.components().len() as f64 - 1.0;
    8.0 * (BANDED_MATRICES * (3.0 * kl + 1.0) * nq + STATE_VECTORS * 2.0 * nq)
}

/// Human-readable bytes.
pub(crate) fn bytes_text(bytes: f64) -> String {
    const GIB: f64 = 1024.0 * 1024.0 * 1024.0;
    if bytes >= GIB {
        format!("{} GiB", short(bytes / GIB))
    } else {
        format!("{} MiB", short(bytes / (1024.0 * 1024.0)))
    }
}

/// Mean static tension `Hbar` over the cable at length `l0`:
/// `m g + rho g l0 / 2` for gravity tension, `H0` for constant tension.
pub(crate) fn mean_prestress(tension: Tension, end_mass: f64, rho: f64, g: f64, l0: f64) -> f64 {
    match tension {
        Tension::Gravity => g * (end_mass + 0.5 * rho * l0),
        Tension::Constant { value } => value,
    }
}

/// More periods than this cannot be resolved by any run (each needs tens of steps), and
/// would make the length check below sample the motion excessively.
pub(crate) const MAX_PERIODS: f64 = 1.0e5;

/// Refuse a run whose length reaches `min_length` (0 by default) at or before `t_end`.
pub(crate) fn check_length(
    l0: f64,
    motion: &Motion,
    min_length: f64,
    t_end: f64,
) -> Result<(), CaseError> {
    if let Motion::Sinusoidal { omega, .. } = *motion {
        let periods = t_end * omega / (2.0 * std::f64::consts::PI);
        if periods > MAX_PERIODS {
            return Err(CaseError::new(
                "solver.t_end",
                format!(
                    "the run spans {} periods of the sinusoidal motion (omega = {} rad/s); \
                     at most {} can be integrated",
                    short(periods),
                    short(omega),
                    short(MAX_PERIODS)
                ),
            ));
        }
    }
    let axial = AxialMotion::new(l0, motion.clone());
    // A program names the stage that gets there.
    let stage = match motion {
        Motion::Program(p) => axial
            .first_time_at_or_below(min_length, t_end)
            .map(|t| p.starts.partition_point(|s| s.0 <= t).saturating_sub(1))
            .filter(|&k| k < p.stages.len()),
        _ => None,
    };
    let key = stage.map_or("solver.t_end".to_string(), |k| format!("motion.stage[{k}]"));
    check_reach(
        &axial,
        min_length,
        t_end,
        &key,
        "shorten the run or change the motion",
    )
}

/// Refuse a run whose length history `axial` (with the heave compensation, if any) reaches
/// `min_length` at or before `t_end`; the error names `key` and ends with `advice`. What
/// the compensation takes off the nominal length there is said too.
pub(crate) fn check_reach(
    axial: &AxialMotion,
    min_length: f64,
    t_end: f64,
    key: &str,
    advice: &str,
) -> Result<(), CaseError> {
    let Some(t) = axial.first_time_at_or_below(min_length, t_end) else {
        return Ok(());
    };
    let nominal = AxialMotion::new(axial.l0, axial.law.clone()).at(t).l;
    let reeled = nominal - axial.at(t).l;
    let by_compensation = if reeled.abs() > 0.0 {
        format!(
            " (the compensation has reeled in {} m of the sheave's heave there)",
            short(reeled)
        )
    } else {
        String::new()
    };
    Err(CaseError::new(
        key,
        format!(
            "the cable length reaches {} m at t = {} s{by_compensation}, before \
             solver.t_end = {} s; {advice}",
            short(min_length),
            short(t),
            short(t_end)
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknowns_follow_the_layout() {
        use crate::model::layout::Layout;
        for dim in [Dimension::One, Dimension::Two, Dimension::Three] {
            for end in [
                EndCondition::Fixed,
                EndCondition::Free,
                EndCondition::Guided,
            ] {
                for n in [2, 3, 16] {
                    let layout = Layout::new(n, dim, end);
                    assert_eq!(unknowns(n as f64, dim, end), layout.nq() as f64);
                    let kl = 2 * dim.components().len() - 1;
                    assert!(layout.half_bandwidth() <= kl, "{dim:?} {end:?} {n}");
                }
            }
        }
    }

    #[test]
    fn paper_frequency_has_the_stated_period() {
        let hbar = mean_prestress(Tension::Gravity, 100.0 / 9.81, 1.0, 9.81, 0.5);
        let omega = crate::estimate::frequency::first_transverse_frequency(hbar, 1.0, 0.5);
        // Paper: first transverse period 0.1 s; Hbar/100 N = 1.0245 changes it by 1.2 %.
        let period = 2.0 * std::f64::consts::PI / omega;
        assert!((period - 0.1).abs() < 0.002, "{period}");
    }
}
