//! The prescribed axial motion `l(t)`: the winch's nominal law and, on top of it, the heave
//! compensation (docs/model.md sections 5.1, 5.6 and 5.7).

use super::profile::Profile;
use super::spline::NaturalSpline;
use super::vessel::VesselMotion;
use crate::config::{Case, Compensation, Motion};

/// `l`, `l'`, `l''` at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxialState {
    /// `l` [m].
    pub l: f64,
    /// `l'` [m/s].
    pub dl: f64,
    /// `l''` [m/s^2].
    pub ddl: f64,
}

/// The length history of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct AxialMotion {
    /// The initial length [m].
    pub l0: f64,
    /// The nominal law.
    pub law: Motion,
    /// The profile or the table of the law, prepared once.
    prepared: Prepared,
    /// The heave compensation on top of the law.
    compensation: Option<Compensator>,
    /// The program's stage starts where `l'` or `l''` jumps, increasing (empty for a
    /// single law): the integrators stop there ([`Self::breakpoints`]).
    breaks: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq)]
enum Prepared {
    None,
    Profile(Profile),
    Table(NaturalSpline),
    /// A program's stages, each its law's path from where it starts, by start time.
    Program(Vec<LengthDrive>),
}

/// The drum's response to the sheave's heave.
#[derive(Debug, Clone, PartialEq)]
struct Compensator {
    /// `g e`: the efficiency times the limits' gain.
    gain: f64,
    lag: f64,
    /// `D_x(-lag)`, taken off so that `l(0) = l0`.
    offset: f64,
    vessel: VesselMotion,
}

/// What the winch's limits leave of the compensation (docs/model.md section 5.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CompensationGain {
    /// `g` in `[0, 1]`: the compensation is `g e D_x`.
    pub gain: f64,
    /// The largest `|l'|`, `|l''|` of the nominal law over the run.
    pub nominal: (f64, f64),
    /// The largest `e |D_x'|`, `e |D_x''|` over the run (the full compensation's demand).
    pub demand: (f64, f64),
}

/// The relative amount by which a sinusoid's peak can exceed the largest of samples
/// `T / 32` apart: `1 - cos(pi / 32) < (pi / 32)^2 / 2 = 0.0048`.
const BETWEEN_SAMPLES: f64 = 1.0048;
/// The most samples of a run's motion when its largest speed is sought.
const MAX_SAMPLES: f64 = 2e6;

/// The largest `|l'|` and `|l''|` of `f` sampled every `dt` over `[0, t_end]` (raised by
/// [`BETWEEN_SAMPLES`] for the peaks between samples).
pub(crate) fn largest_rates(f: &dyn Fn(f64) -> (f64, f64), t_end: f64, dt: f64) -> (f64, f64) {
    let n = (t_end / dt).ceil().clamp(1.0, MAX_SAMPLES) as usize;
    let (mut v, mut a) = (0.0_f64, 0.0_f64);
    for k in 0..=n {
        let (dv, da) = f(t_end * k as f64 / n as f64);
        v = v.max(dv.abs());
        a = a.max(da.abs());
    }
    (v * BETWEEN_SAMPLES, a * BETWEEN_SAMPLES)
}

/// The gain `g = min(1, (max_speed - |l'_nom|) / (e |D_x'|), (max_accel - |l''_nom|) /
/// (e |D_x''|))`: the compensation scaled once for the whole run so that the drum never
/// exceeds its limits (a uniform gain keeps `l` C2; a clipped demand would not).
pub(crate) fn compensation_gain(
    nominal: &AxialMotion,
    c: &Compensation,
    vessel: &VesselMotion,
    t_end: f64,
) -> CompensationGain {
    let dt = vessel.shortest_period().min(t_end) / 32.0;
    let nominal_rates = largest_rates(
        &|t| {
            let s = nominal.at(t);
            (s.dl, s.ddl)
        },
        t_end,
        dt,
    );
    let heave = largest_rates(
        &|t| {
            let s = vessel.at(t - c.lag);
            (c.efficiency * s.dd.x, c.efficiency * s.ddd.x)
        },
        t_end,
        dt,
    );
    let ratio = |room: f64, demand: f64| {
        if demand > 0.0 {
            (room / demand).max(0.0)
        } else {
            1.0
        }
    };
    let gain = 1f64
        .min(ratio(c.max_speed - nominal_rates.0, heave.0))
        .min(ratio(c.max_accel - nominal_rates.1, heave.1));
    CompensationGain {
        gain,
        nominal: nominal_rates,
        demand: heave,
    }
}

/// `(1 - cos x) / x = sin(x/2) sinc(x/2)`, without the cancellation of `1 - cos x` nor the
/// overflow of `v1 / omega` for a vanishing `omega` (`tests/case/fuzz.rs` found
/// `omega = 1.4e-306`): `v1 (1 - cos(omega t)) / omega = v1 t (1 - cos x) / x`.
fn one_minus_cos_over(x: f64) -> f64 {
    let half = 0.5 * x;
    if half.abs() < 1e-8 {
        // sin(h) sin(h) / h = h (1 - h^2/3 + ...): h alone is exact to 1e-16.
        half
    } else {
        half.sin() * (half.sin() / half)
    }
}

impl AxialMotion {
    /// The nominal law `law` from the length `l0`.
    pub fn new(l0: f64, law: Motion) -> Self {
        let prepared = match &law {
            Motion::Profile {
                v0,
                max_accel,
                max_jerk,
                target_length,
            } => Prepared::Profile(Profile::new(l0, *v0, *max_accel, *max_jerk, *target_length)),
            Motion::Table(table) => Prepared::Table(NaturalSpline::new(&table.t, &table.l)),
            Motion::Program(p) => Prepared::Program(
                p.starts
                    .iter()
                    .enumerate()
                    .map(|(k, &(t0, l))| {
                        // After a last stage that ends, the drum holds.
                        let law = p.stages.get(k).map_or(Motion::Fixed, |s| s.law.clone());
                        LengthDrive::new(&law, t0, l)
                    })
                    .collect(),
            ),
            _ => Prepared::None,
        };
        let breaks = match &prepared {
            Prepared::Program(pieces) => jumps(pieces),
            _ => Vec::new(),
        };
        Self {
            l0,
            law,
            prepared,
            compensation: None,
            breaks,
        }
    }

    /// The times at which `l'` or `l''` jumps (a program's stage starts where the new law
    /// does not go on at the old one's rates), increasing. The compensation on top is
    /// smooth, so these are the motion's only jumps; `l` itself is continuous.
    pub(crate) fn breakpoints(&self) -> &[f64] {
        &self.breaks
    }

    /// The motion of `case`: its law and, if any, the heave compensation of the sheave's
    /// motion `vessel`.
    pub(crate) fn for_case(case: &Case, vessel: &VesselMotion) -> Self {
        let nominal = Self::new(case.cable.length, case.motion.clone());
        match &case.compensation {
            None => nominal,
            Some(c) => {
                let g = compensation_gain(&nominal, c, vessel, case.solver.t_end);
                Self {
                    compensation: Some(Compensator {
                        gain: g.gain * c.efficiency,
                        lag: c.lag,
                        offset: vessel.at(-c.lag).d.x,
                        vessel: vessel.clone(),
                    }),
                    ..nominal
                }
            }
        }
    }

    /// The shortest and the longest length over `[0, t_end]`, sampled at 4097 instants:
    /// the estimates' view of a law before the run.
    pub(crate) fn length_range(&self, t_end: f64) -> (f64, f64) {
        (0..=4096).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), k| {
            let l = self.at(t_end * k as f64 / 4096.0).l;
            (lo.min(l), hi.max(l))
        })
    }

    /// `l`, `l'`, `l''` at `t`.
    pub fn at(&self, t: f64) -> AxialState {
        let mut s = self.nominal(t);
        if let Some(c) = &self.compensation {
            let d = c.vessel.at(t - c.lag);
            s.l -= c.gain * (d.d.x - c.offset);
            s.dl -= c.gain * d.dd.x;
            s.ddl -= c.gain * d.ddd.x;
        }
        s
    }

    /// The nominal law at `t`.
    fn nominal(&self, t: f64) -> AxialState {
        match &self.prepared {
            Prepared::Profile(p) => {
                let (l, dl, ddl) = p.at(t);
                return AxialState { l, dl, ddl };
            }
            Prepared::Table(spline) => {
                let (l, dl, ddl) = spline.at(t);
                return AxialState { l, dl, ddl };
            }
            Prepared::Program(pieces) => {
                // The stage that has started by t (the first before the program starts).
                let d = &pieces[pieces.partition_point(|d| d.t0 <= t).saturating_sub(1)];
                return d.path.at(t - d.t0);
            }
            Prepared::None => {}
        }
        match self.law {
            Motion::Fixed => AxialState {
                l: self.l0,
                dl: 0.0,
                ddl: 0.0,
            },
            Motion::ConstantSpeed { v0 } => AxialState {
                l: self.l0 + v0 * t,
                dl: v0,
                ddl: 0.0,
            },
            Motion::Sinusoidal { v0, v1, omega } => {
                let (s, c) = (omega * t).sin_cos();
                AxialState {
                    l: self.l0 + v0 * t + v1 * t * one_minus_cos_over(omega * t),
                    dl: v0 + v1 * s,
                    ddl: omega * v1 * c,
                }
            }
            // The winch's length is state (CableModel::axial): the law alone knows only
            // its start, at rest.
            Motion::Tension(_) => AxialState {
                l: self.l0,
                dl: 0.0,
                ddl: 0.0,
            },
            Motion::Profile { .. } | Motion::Table(_) | Motion::Program(_) => {
                unreachable!("prepared in new")
            }
        }
    }

    /// The first time in `[0, t_end]` at which `l(t) <= l_min`, if any.
    ///
    /// Constant speed is solved exactly. For the sinusoidal law the length is sampled
    /// at 64 points per period (and at least 4096 over the run) and the first crossing
    /// is refined by bisection: between samples `l` can dip by at most
    /// `|v1| * pi / 64 / omega`, which the check adds as a margin before bisecting.
    ///
    /// With heave compensation the length follows the sheave's heave too: it is sampled
    /// 20 times per shortest period of the sheave's motion (the nominal law is smooth on
    /// that scale; at least 1000 and at most 2e6 samples) and the first crossing bisected.
    pub(crate) fn first_time_at_or_below(&self, l_min: f64, t_end: f64) -> Option<f64> {
        if self.l0 <= l_min {
            return Some(0.0);
        }
        if let Some(c) = &self.compensation {
            let samples = (20.0 * t_end / c.vessel.shortest_period()).ceil();
            let samples = samples.clamp(1000.0, 2.0e6) as usize;
            let mut prev = 0.0;
            for k in 1..=samples {
                let t = t_end * k as f64 / samples as f64;
                if self.at(t).l <= l_min {
                    return Some(self.bisect(l_min, prev, t));
                }
                prev = t;
            }
            return None;
        }
        if let Prepared::Program(pieces) = &self.prepared {
            // Stage by stage, each on its own law's search, up to where the next starts.
            return pieces.iter().enumerate().find_map(|(k, d)| {
                let end = pieces.get(k + 1).map_or(t_end, |n| n.t0).min(t_end);
                (d.t0 < end || k == 0)
                    .then(|| d.path.first_time_at_or_below(l_min, end - d.t0))
                    .flatten()
                    .map(|dt| d.t0 + dt)
            });
        }
        match self.law {
            // The winch stops at motion.min_length itself (model/winch.rs).
            Motion::Fixed | Motion::Tension(_) => None,
            Motion::Program(_) => unreachable!("searched above"),
            Motion::Profile { v0, .. } => {
                // Monotone: below l_min at the end, or never.
                if v0 >= 0.0 || self.at(t_end).l > l_min {
                    return None;
                }
                Some(self.bisect(l_min, 0.0, t_end))
            }
            Motion::Table(ref table) => {
                // Eight samples per interval of the table: the spline's dips between its
                // samples are resolved, the first crossing refined by bisection.
                first_table_time(&table.t, t_end, |t| self.at(t).l <= l_min)
            }
            Motion::ConstantSpeed { v0 } => {
                if v0 >= 0.0 {
                    return None;
                }
                let t = (self.l0 - l_min) / -v0;
                (t <= t_end).then_some(t)
            }
            Motion::Sinusoidal { v1, omega, .. } => {
                let period = 2.0 * std::f64::consts::PI / omega;
                let n = ((t_end / period) * 64.0).ceil().max(4096.0) as u64;
                let dt = t_end / n as f64;
                let margin = v1.abs() * dt; // |l'| <= |v0| + |v1|; v0 handled by sampling
                let mut prev = 0.0;
                for k in 1..=n {
                    let t = k as f64 * dt;
                    let l = self.at(t).l;
                    let lmid = self.at(t - 0.5 * dt).l;
                    if l <= l_min || lmid - margin <= l_min {
                        // Refine on the finer grid of the interval.
                        let m = 256;
                        for j in 1..=m {
                            let tj = prev + (t - prev) * j as f64 / m as f64;
                            if self.at(tj).l <= l_min {
                                return Some(self.bisect(
                                    l_min,
                                    prev + (t - prev) * (j - 1) as f64 / m as f64,
                                    tj,
                                ));
                            }
                        }
                    }
                    prev = t;
                }
                None
            }
        }
    }

    fn bisect(&self, l_min: f64, a: f64, b: f64) -> f64 {
        bisect_first(|t| self.at(t).l <= l_min, a, b)
    }
}

/// A jump in `l'` [m/s] or `l''` [m/s^2] smaller than this is the rounding of two closed
/// forms meeting (a profile that stops reaches `l' = 0` to about 1e-16 m/s), not a jump.
const RATE_JUMP: f64 = 1e-9;

/// The starts of `pieces` (after the first) where `l'` or `l''` of the stage that ends
/// differs from that of the one that starts.
fn jumps(pieces: &[LengthDrive]) -> Vec<f64> {
    let mut breaks: Vec<f64> = pieces
        .windows(2)
        .filter(|w| {
            let (a, b) = (w[0].path.at(w[1].t0 - w[0].t0), w[1].path.at(0.0));
            (a.dl - b.dl).abs() > RATE_JUMP || (a.ddl - b.ddl).abs() > RATE_JUMP
        })
        .map(|w| w[1].t0)
        .collect();
    breaks.dedup();
    breaks
}

/// A length stage's path: its law from the stage's start `(t0, l0)`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LengthDrive {
    /// The stage's start [s].
    pub t0: f64,
    /// The law, in the stage's own time `t - t0`, from the start length.
    pub path: AxialMotion,
}

impl LengthDrive {
    /// The path of the length law `law` from `l0` at `t0`. A `table` stage's lengths
    /// count from where it starts: its table is shifted by a constant so that its path
    /// passes through `l0` at the stage's start (the natural spline of shifted samples is
    /// the shifted spline, so its `l'`, `l''` are the table's).
    pub(crate) fn new(law: &Motion, t0: f64, l0: f64) -> Self {
        let law = match law {
            Motion::Table(table) => {
                let shift = l0 - AxialMotion::new(l0, law.clone()).at(0.0).l;
                let mut shifted = table.clone();
                shifted.l.iter_mut().for_each(|l| *l += shift);
                Motion::Table(shifted)
            }
            other => other.clone(),
        };
        Self {
            t0,
            path: AxialMotion::new(l0, law),
        }
    }

    /// The time the path reaches `target` [s] (exact for constant speed and the profile:
    /// their closed forms), `None` if it never does.
    pub(crate) fn time_at_length(&self, target: f64) -> Option<f64> {
        let dt = match self.path.law {
            Motion::ConstantSpeed { v0 } => (target - self.path.l0) / v0,
            Motion::Profile {
                v0,
                max_accel,
                max_jerk,
                ..
            } => Profile::new(self.path.l0, v0, max_accel, max_jerk, Some(target)).stop_time(),
            Motion::Table(ref table) => self.table_time_at_length(&table.t, target)?,
            _ => return None,
        };
        (dt >= 0.0).then_some(self.t0 + dt)
    }
}

impl LengthDrive {
    /// The first time on the stage's clock a table's path reaches `target`, within its
    /// samples `t` (`None` if it does not; [`first_table_time`]).
    fn table_time_at_length(&self, t: &[f64], target: f64) -> Option<f64> {
        let gap = |s: f64| self.path.at(s).l - target;
        let side = gap(0.0);
        if side == 0.0 {
            return Some(0.0);
        }
        first_table_time(t, f64::INFINITY, |s| gap(s) * side <= 0.0)
    }
}

/// The first time a table's path makes `reached` hold (false at 0), sampled eight times
/// per interval of its samples `t` (clamped to `[0, t_end]`: the spline's excursions
/// between its samples are resolved) and refined by bisection; `None` if no sample does.
pub(crate) fn first_table_time(
    t: &[f64],
    t_end: f64,
    reached: impl Fn(f64) -> bool,
) -> Option<f64> {
    let mut prev = 0.0_f64;
    for w in t.windows(2) {
        for j in 1..=8 {
            let s = (w[0] + (w[1] - w[0]) * j as f64 / 8.0).clamp(0.0, t_end);
            if s > prev && reached(s) {
                return Some(bisect_first(&reached, prev, s));
            }
            prev = prev.max(s);
        }
    }
    None
}

/// The time in `[a, b]` where `reached` starts to hold (false at `a`, true at `b`), to
/// rounding.
fn bisect_first(reached: impl Fn(f64) -> bool, mut a: f64, mut b: f64) -> f64 {
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if reached(m) {
            b = m;
        } else {
            a = m;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    #[test]
    fn sinusoidal_length_is_finite_for_a_vanishing_frequency() {
        use crate::config::Motion;
        let law = Motion::Sinusoidal {
            v0: 0.0,
            v1: 1.0,
            omega: 1.4e-306,
        };
        let s = super::AxialMotion::new(0.5, law).at(0.1);
        // l = l0 + v1 t (omega t / 2) = l0 to all digits.
        assert_eq!(s.l, 0.5);
        // And the closed form away from zero: l0 + v1 (1 - cos(w t)) / w.
        let law = Motion::Sinusoidal {
            v0: 0.2,
            v1: 0.3,
            omega: 7.0,
        };
        let s = super::AxialMotion::new(0.5, law).at(0.4);
        let exact = 0.5 + 0.2 * 0.4 + 0.3 * (1.0 - (7.0f64 * 0.4).cos()) / 7.0;
        assert!((s.l - exact).abs() < 1e-15);
    }

    use super::*;

    #[test]
    fn retraction_from_half_a_metre_at_one_metre_per_second_ends_at_half_a_second() {
        let m = AxialMotion::new(0.5, Motion::ConstantSpeed { v0: -1.0 });
        assert_eq!(m.first_time_at_or_below(0.0, 1.0), Some(0.5));
        assert_eq!(m.first_time_at_or_below(0.0, 0.4), None);
        assert!((m.first_time_at_or_below(0.1, 1.0).unwrap() - 0.4).abs() < 1e-15);
    }

    #[test]
    fn sinusoidal_derivatives_match_finite_differences() {
        let m = AxialMotion::new(
            0.5,
            Motion::Sinusoidal {
                v0: 0.1,
                v1: 0.5,
                omega: 7.0,
            },
        );
        let h = 1e-6;
        for &t in &[0.0, 0.3, 1.1] {
            let s = m.at(t);
            let dl = (m.at(t + h).l - m.at(t - h).l) / (2.0 * h);
            let ddl = (m.at(t + h).dl - m.at(t - h).dl) / (2.0 * h);
            // Central differences: error ~ h^2 |l'''| / 6 ~ 1e-12 * omega^2 v1.
            assert!((dl - s.dl).abs() < 1e-8, "{dl} {}", s.dl);
            assert!((ddl - s.ddl).abs() < 1e-7, "{ddl} {}", s.ddl);
        }
    }

    #[test]
    fn sinusoidal_retraction_crossing_is_found() {
        // v0 = -0.5 drifts down; crossing l = 0 well before 10 s.
        let m = AxialMotion::new(
            0.5,
            Motion::Sinusoidal {
                v0: -0.5,
                v1: 0.5,
                omega: 20.0,
            },
        );
        let t = m.first_time_at_or_below(0.0, 10.0).unwrap();
        assert!(m.at(t).l.abs() < 1e-9);
        assert!(m.at(t * 0.999).l > 0.0);
    }
}
