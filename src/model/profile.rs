//! The winch's jerk-limited speed profile (`motion.law = "profile"`, docs/model.md section 5.6).

/// The profile of one run, in the direction of the motion (pay-out or recovery).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Profile {
    l0: f64,
    /// +1 pay-out, -1 recovery.
    sign: f64,
    /// The (possibly lowered) peak speed [m/s], > 0.
    v: f64,
    /// The jerk [m/s^3] and the peak acceleration [m/s^2] actually reached.
    j: f64,
    a: f64,
    /// Duration of the jerk phases and of the constant acceleration [s].
    t_j: f64,
    t_a: f64,
    /// The distance run at constant speed (infinite without a target) [m].
    cruise: f64,
}

impl Profile {
    /// The profile from `l0` at the signed cruise speed `v0` (non-zero) within
    /// `max_accel` and `max_jerk`, stopping at `target` (on the side `v0` runs to).
    pub(crate) fn new(
        l0: f64,
        v0: f64,
        max_accel: f64,
        max_jerk: f64,
        target: Option<f64>,
    ) -> Self {
        let (a, j) = (max_accel, max_jerk);
        let mut v = v0.abs();
        let start = |v: f64| -> f64 {
            if v >= a * a / j {
                v / a + a / j
            } else {
                2.0 * (v / j).sqrt()
            }
        };
        let cruise = match target {
            None => f64::INFINITY,
            Some(l) => {
                let d = (l - l0).abs();
                if v * start(v) > d {
                    let high = 0.5 * a * (-(a / j) + ((a / j).powi(2) + 4.0 * d / a).sqrt());
                    v = if high >= a * a / j {
                        high
                    } else {
                        (0.5 * d * j.sqrt()).powf(2.0 / 3.0)
                    };
                }
                (d - v * start(v)).max(0.0)
            }
        };
        let (a, t_j, t_a) = if v >= a * a / j {
            (a, a / j, v / a - a / j)
        } else {
            let t_j = (v / j).sqrt();
            (j * t_j, t_j, 0.0)
        };
        Self {
            l0,
            sign: v0.signum(),
            v,
            j,
            a,
            t_j,
            t_a,
            cruise,
        }
    }

    /// The duration of the start (and of the stop) [s].
    fn start_time(&self) -> f64 {
        2.0 * self.t_j + self.t_a
    }

    /// The time at which the drum stops (infinite without a target) [s].
    pub(crate) fn stop_time(&self) -> f64 {
        2.0 * self.start_time() + self.cruise / self.v
    }

    /// Distance, speed and acceleration `tau` into the start (`0 <= tau <= T`).
    fn start(&self, tau: f64) -> (f64, f64, f64) {
        let (j, a, t_j, t_a) = (self.j, self.a, self.t_j, self.t_a);
        if tau <= t_j {
            (j * tau.powi(3) / 6.0, 0.5 * j * tau * tau, j * tau)
        } else if tau <= t_j + t_a {
            let s = tau - t_j;
            (
                j * t_j.powi(3) / 6.0 + 0.5 * a * t_j * s + 0.5 * a * s * s,
                0.5 * a * t_j + a * s,
                a,
            )
        } else {
            // Mirror of the first jerk phase about the end of the start.
            let total = self.start_time();
            let r = total - tau;
            (
                0.5 * self.v * total - (self.v * r - j * r.powi(3) / 6.0),
                self.v - 0.5 * j * r * r,
                j * r,
            )
        }
    }

    /// `(l, l', l'')` at `t`.
    pub(crate) fn at(&self, t: f64) -> (f64, f64, f64) {
        let t = t.max(0.0);
        let big_t = self.start_time();
        let run = 0.5 * self.v * big_t;
        let (d, v, a) = if t <= big_t {
            self.start(t)
        } else if t <= big_t + self.cruise / self.v {
            (run + self.v * (t - big_t), self.v, 0.0)
        } else {
            let tau = (t - big_t - self.cruise / self.v).min(big_t);
            let (ds, vs, as_) = self.start(tau);
            (run + self.cruise + self.v * tau - ds, self.v - vs, -as_)
        };
        (self.l0 + self.sign * d, self.sign * v, self.sign * a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stops exactly at the target, within the limits, with `l'` and `l''` continuous
    /// (the jumps across a sample step `h` are bounded by `a h` and `j h`), for a run that
    /// cruises, one that never reaches the acceleration limit, one whose target is too
    /// close to reach the speed, and a recovery.
    #[test]
    fn reaches_the_target_within_the_limits() {
        for (l0, v0, a, j, target) in [
            (50.0, 1.5, 0.2, 0.1, 1500.0),
            (50.0, 1.5, 2.0, 0.1, 1500.0),
            (50.0, 1.5, 0.2, 0.1, 55.0),
            (1500.0, -1.0, 0.3, 0.5, 100.0),
        ] {
            let p = Profile::new(l0, v0, a, j, Some(target));
            let stop = p.stop_time();
            let (l, v, acc) = p.at(stop);
            assert!((l - target).abs() < 1e-9 * target, "{l} {target}");
            assert!(v.abs() < 1e-12 && acc.abs() < 1e-12, "{v} {acc}");
            assert_eq!(p.at(stop + 100.0).0, l);
            let h = stop / 20_000.0;
            let mut prev = p.at(0.0);
            assert_eq!(prev, (l0, 0.0, 0.0));
            for k in 1..=20_000 {
                let s = p.at(k as f64 * h);
                assert!(s.1.abs() <= v0.abs() * (1.0 + 1e-12) && s.2.abs() <= a * (1.0 + 1e-12));
                assert!(
                    (s.1 - prev.1).abs() <= a * h * (1.0 + 1e-9),
                    "l' jumps at {k}"
                );
                assert!(
                    (s.2 - prev.2).abs() <= j * h * (1.0 + 1e-9),
                    "l'' jumps at {k}"
                );
                // l' is the derivative of l: trapezoid error h^2 |l'''| / 12 per step.
                let mean = 0.5 * (s.1 + prev.1);
                assert!(((s.0 - prev.0) / h - mean).abs() <= j * h * h / 12.0 * 1.01 + 1e-9);
                prev = s;
            }
        }
    }
}
