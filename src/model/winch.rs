//! The tension-controlled winch (`motion.law = "tension"`): the drum's equation within the
//! winch's limits, and the PI controller (docs/model.md sections 19, 19.2 and 19.5).

use crate::config::WinchControl;

/// The brake's regularisation speed [m/s]: below it the brake's friction grows linearly
/// with the drum's speed (a stopped drum creeps at less than this).
pub(crate) const V_BRAKE: f64 = 1e-2;

/// The time constant [s] of the speed limits' servo: the drum's acceleration toward a
/// speed limit is at most (the speed left to it) / `T_STOP`, so it approaches the limit
/// exponentially and does not exceed it; past it it decelerates at the excess over
/// `T_STOP`, at most `max_accel`.
pub(crate) const T_STOP: f64 = 0.02;

/// Which limit shapes `l''` at an instant (none: the drum follows its equation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum WinchLimit {
    /// Within the limits: `(J / r^2) l'' = N(0) - T_set - B(l')`.
    Free,
    /// `|l''|` at `max_accel`.
    Acceleration,
    /// `|l'|` at `max_speed`.
    Speed,
    /// On the braking curve to `max_length` or `min_length`, or held there.
    Length,
    /// The brake holds the drum (`|l'| < V_BRAKE` and `|N(0) - T_set| <= deadband`).
    Brake,
}

impl WinchLimit {
    /// Every limit, in the order of [`WinchLimit::index`].
    pub(crate) const ALL: [WinchLimit; 5] = [
        WinchLimit::Free,
        WinchLimit::Acceleration,
        WinchLimit::Speed,
        WinchLimit::Length,
        WinchLimit::Brake,
    ];
    /// Its position in [`WinchLimit::ALL`].
    pub(crate) fn index(self) -> usize {
        self as usize
    }
    /// Its name in `summary.json`.
    pub(crate) fn name(self) -> &'static str {
        ["free", "max_accel", "max_speed", "length", "brake"][self.index()]
    }
}

/// The winch of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Winch {
    /// The case's keys.
    pub control: WinchControl,
    /// `J / r^2` [kg].
    pub rope_inertia: f64,
    /// The length at which recovery stops [m] (`motion.min_length`).
    pub min_length: f64,
}

impl Winch {
    /// The winch of `control`, stopping its recovery at `min_length`.
    pub fn new(control: WinchControl, min_length: f64) -> Self {
        Self {
            rope_inertia: control.rope_inertia(),
            control,
            min_length,
        }
    }

    /// The brake's force at the rope at speed `dl` [N].
    pub(crate) fn brake(&self, dl: f64) -> f64 {
        if self.control.deadband == 0.0 {
            return 0.0;
        }
        self.control.deadband * (dl / V_BRAKE).clamp(-1.0, 1.0)
    }

    /// `dB/dl'` at speed `dl` [N s/m].
    pub(crate) fn brake_slope(&self, dl: f64) -> f64 {
        if self.control.deadband == 0.0 || dl.abs() >= V_BRAKE {
            return 0.0;
        }
        self.control.deadband / V_BRAKE
    }

    /// The PI controller's integral `I` [N] is a state (`ki > 0`).
    pub(crate) fn integrates(&self) -> bool {
        self.control.integrates()
    }

    /// `I'` from the drum's acceleration `a = l''` it gets, its speed `dl` and `I`:
    /// `ki (mu a + B(l') - I) / (1 + kp)` (docs/model.md section 19.5). Within the limits
    /// `mu a = (1 + kp) e + I - B`, so this is `ki e`; at a limit it is the back-calculation
    /// of the clipped output, `ki e - ki mu (a_free - a) / (1 + kp)`, which stops the
    /// integral's wind-up (its tracking time `(1 + kp) / ki`).
    #[inline]
    pub(crate) fn integral_rate(&self, a: f64, dl: f64, integral: f64) -> f64 {
        let [kp, ki] = self.control.gains;
        ki * (self.rope_inertia * a + self.brake(dl) - integral) / (1.0 + kp)
    }

    /// The speed limits' servo command toward a stop `s` metres away [m/s] (negative past
    /// it): `max_speed`, or less on the braking curve, chosen so that the drum following it
    /// with the servo's lag decelerates at most at `max_accel` and stops at the stop
    /// (docs/model.md section 19.2). The drum keeps below the trajectory
    /// `g(s) = sqrt(2 max_accel (s - s_0))`, `s_0 = 2 max_accel T_STOP^2`, which meets the
    /// line `g = s / (2 T_STOP)` tangentially at `s_1 = 2 s_0`; the command is
    /// `g - T_STOP g g'`: `g - max_accel T_STOP` on the square root, `s / (4 T_STOP)` on the
    /// line (the critically damped servo of the held drum).
    fn cap(&self, s: f64) -> f64 {
        let accel = self.control.max_accel;
        let s_1 = 4.0 * accel * T_STOP * T_STOP;
        let command = if s <= s_1 {
            s / (4.0 * T_STOP)
        } else {
            (2.0 * accel * (s - 0.5 * s_1)).sqrt() - accel * T_STOP
        };
        command.min(self.control.max_speed)
    }

    /// `l''` and the limit that set it, at time `t`, length `l`, speed `dl`, drum tension
    /// `n0` and the PI controller's integral `integral` (0 for the ideal winch): the motor
    /// pulls `T_set(t) - kp e - I` at the rope, `e = N(0) - T_set`.
    pub(crate) fn acceleration(
        &self,
        t: f64,
        l: f64,
        dl: f64,
        n0: f64,
        integral: f64,
    ) -> (f64, WinchLimit) {
        let c = &self.control;
        let brake = self.brake(dl);
        let error = n0 - c.set_point_at(t);
        let mut a = ((1.0 + c.gains[0]) * error + integral - brake) / self.rope_inertia;
        let mut limit = if brake != 0.0 && dl.abs() < V_BRAKE {
            WinchLimit::Brake
        } else {
            WinchLimit::Free
        };
        if a.abs() > c.max_accel {
            a = a.clamp(-c.max_accel, c.max_accel);
            limit = WinchLimit::Acceleration;
        }
        // The speed limits act through a servo of time constant T_STOP: beyond its cap
        // the drum decelerates at (excess speed) / T_STOP, at most max_accel. The bound
        // is continuous in the state, so is l'' (a bang-bang switch would chatter along
        // the limit, every step of an integrator across it).
        let kind = |cap: f64| {
            if cap < c.max_speed {
                WinchLimit::Length
            } else {
                WinchLimit::Speed
            }
        };
        let up = self.cap(c.max_length.map_or(f64::INFINITY, |m| m - l));
        let bound = (up - dl) / T_STOP;
        if a > bound {
            a = bound;
            limit = kind(up);
        }
        let down = self.cap(l - self.min_length);
        let bound = -(dl + down) / T_STOP;
        if a < bound {
            a = bound;
            limit = kind(down);
        }
        // The drive's limit: from a state under the braking curve the servo asks for no
        // more (section 19.2); above it (a drum handed over too fast) it brakes at this.
        (a.clamp(-c.max_accel, c.max_accel), limit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn winch() -> Winch {
        Winch::new(
            WinchControl {
                tension: 1000.0,
                set_point: None,
                gains: [0.0, 0.0],
                inertia: 50.0,
                drum_radius: 0.5,
                max_speed: 2.0,
                max_accel: 1.0,
                deadband: 0.0,
                max_length: Some(100.0),
            },
            10.0,
        )
    }

    #[test]
    fn the_drum_follows_its_equation_within_the_limits() {
        let w = winch();
        // At t = 0, no integral: (l, l', N(0)) -> (l'', limit).
        let at = |l: f64, dl: f64, n0: f64| w.acceleration(0.0, l, dl, n0, 0.0);
        // J / r^2 = 200 kg: 100 N of excess tension is 0.5 m/s^2.
        assert_eq!(at(50.0, 0.5, 1100.0), (0.5, WinchLimit::Free));
        assert_eq!(at(50.0, 0.5, 900.0), (-0.5, WinchLimit::Free));
        assert_eq!(at(50.0, 0.5, 2000.0), (1.0, WinchLimit::Acceleration));
        // At the speed limit it accelerates no further outward, but may slow down.
        assert_eq!(at(50.0, 2.0, 1100.0), (0.0, WinchLimit::Speed));
        assert_eq!(at(50.0, 2.0, 900.0), (-0.5, WinchLimit::Free));
        assert_eq!(at(50.0, -2.0, 900.0).1, WinchLimit::Speed);
        // Beyond it by 0.01 m/s: decelerated at 0.01 / T_STOP.
        let (a, _) = w.acceleration(0.0, 50.0, 2.01, 1100.0, 0.0);
        assert!((a + 0.01 / T_STOP).abs() < 1e-12, "{a}");
    }

    #[test]
    fn the_drum_stops_at_the_end_of_its_rope() {
        let w = winch();
        // 0.5 m from the end, on the drum's braking trajectory g = sqrt(2 * 1 * (0.5 -
        // 8e-4)): it decelerates at max_accel; at the servo's command g - max_accel T_STOP it
        // holds its speed (the servo's lag); faster, the drive's limit.
        let g = (2.0 * (0.5 - 8e-4_f64)).sqrt();
        let (a, limit) = w.acceleration(0.0, 99.5, g, 1100.0, 0.0);
        assert_eq!(limit, WinchLimit::Length);
        assert!((a + 1.0).abs() < 1e-12, "{a}");
        assert!(w.acceleration(0.0, 99.5, g - T_STOP, 1100.0, 0.0).0.abs() < 1e-12);
        assert_eq!(w.acceleration(0.0, 99.5, 1.5, 1100.0, 0.0).0, -1.0);
        // At rest at the end: held (no outward acceleration), free to recover.
        assert_eq!(w.acceleration(0.0, 100.0, 0.0, 1100.0, 0.0).0, 0.0);
        assert_eq!(w.acceleration(0.0, 100.0, 0.0, 900.0, 0.0).0, -0.5);
        // And at min_length for recovery.
        assert_eq!(w.acceleration(0.0, 10.0, 0.0, 900.0, 0.0).0, 0.0);
    }

    /// A stop from `max_speed` (2 m/s, 10 m from either end) with the motor pulling the
    /// drum at 5 times `max_accel`: the speed limits' own demand (before the drive's clip)
    /// decelerates it at most at `max_accel`, it keeps below the braking curve
    /// `sqrt(2 max_accel s)` and stops at the end without passing it. Without the lag's
    /// allowance (the command `min(sqrt(2 max_accel s), s / T_STOP)`, unclipped) the demand
    /// peaks at 2.09 `max_accel`, the drum runs 4.2 cm/s above the curve and 0.83 mm past
    /// the end.
    ///
    /// Integrated by RK4 at `dt = T_STOP / 200`. On the braking trajectory the demand is
    /// `-max_accel`, the drive's clip: the integration rides a kink of `l''` (slope
    /// `-1 / T_STOP` in `l'` on one side, 0 on the other), where RK4's error per step is
    /// `O(dt^2 max_accel / T_STOP)` in the speed; attracted back at `1 / T_STOP`, the
    /// speed errs by `(dt / T_STOP)^2 max_accel T_STOP` and the demand, `1 / T_STOP` of
    /// it, by `(dt / T_STOP)^2 max_accel` (2.5e-5; measured 1.6e-6). Lengths: `T_STOP`
    /// times the speed's error.
    #[test]
    fn the_servo_stops_the_drum_within_max_accel() {
        let w = winch();
        let (accel, dt) = (w.control.max_accel, T_STOP / 200.0);
        // Toward max_length (outward, N(0) = 2000 N) and toward min_length (N(0) = 0).
        for (l0, v0, n0, toward) in [(90.0, 2.0, 2000.0, 100.0), (20.0, -2.0, 0.0, 10.0)] {
            let sign: f64 = if toward > l0 { 1.0 } else { -1.0 };
            let rate = |y: [f64; 2]| [y[1], w.acceleration(0.0, y[0], y[1], n0, 0.0).0];
            let (mut y, mut hardest, mut above, mut past) = ([l0, v0], 0.0_f64, 0.0_f64, 0.0_f64);
            for _ in 0..(12.0 / dt) as usize {
                // The distance to the stop and the speed toward it; the servo's demand
                // (toward it), which the motor's max_accel bounds from above.
                let (s, u) = (sign * (toward - y[0]), sign * y[1]);
                let demand = (w.cap(s) - u) / T_STOP;
                hardest = hardest.max(-demand.min(accel));
                above = above.max(u - (2.0 * accel * s.max(0.0)).sqrt());
                past = past.max(-s);
                let k1 = rate(y);
                let k2 = rate([y[0] + 0.5 * dt * k1[0], y[1] + 0.5 * dt * k1[1]]);
                let k3 = rate([y[0] + 0.5 * dt * k2[0], y[1] + 0.5 * dt * k2[1]]);
                let k4 = rate([y[0] + dt * k3[0], y[1] + dt * k3[1]]);
                for i in 0..2 {
                    y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
            let tol = (dt / T_STOP).powi(2) * accel * T_STOP;
            eprintln!(
                "stop at {toward} m: decelerated at {hardest:.9} m/s^2, {above:.3e} m/s above \
                 the curve, {past:.3e} m past the end; at 12 s {y:?}"
            );
            assert!(
                hardest <= accel + tol / T_STOP,
                "decelerated at {hardest} m/s^2"
            );
            assert!(above <= tol, "{above} m/s above the braking curve");
            assert!(past <= tol * T_STOP, "{past} m past the end");
            assert!(
                (y[0] - toward).abs() <= tol * T_STOP && y[1].abs() <= tol,
                "not stopped at {toward} m: {y:?}"
            );
        }
    }

    /// The PI law: `mu l'' = (1 + kp) e + I - B`, and `I' = ki e` within the limits; at
    /// the acceleration limit `I'` is wound back by the clipped part, `ki mu (l'' - l''_free)
    /// / (1 + kp)`.
    #[test]
    fn the_pi_controller_answers_the_error_and_winds_back_at_a_limit() {
        let mut w = winch();
        w.control.gains = [1.0, 0.5];
        // e = 100 N, I = 40 N: mu l'' = 2 * 100 + 40 = 240 N, l'' = 1.2 > max_accel.
        let (a, limit) = w.acceleration(0.0, 50.0, 0.5, 1100.0, 40.0);
        assert_eq!((a, limit), (1.0, WinchLimit::Acceleration));
        // Back-calculation: ki e + ki mu (1.0 - 1.2) / 2 = 50 - 0.25 * 200 * 0.2 = 40.
        assert!((w.integral_rate(a, 0.5, 40.0) - 40.0).abs() < 1e-12);
        // Within the limits (e = 20 N: l'' = 0.4): I' = ki e = 10.
        let (a, limit) = w.acceleration(0.0, 50.0, 0.5, 1020.0, 40.0);
        assert_eq!(limit, WinchLimit::Free);
        assert!((a - 0.4).abs() < 1e-12);
        assert!((w.integral_rate(a, 0.5, 40.0) - 10.0).abs() < 1e-12);
    }

    /// A set-point table is linear between its samples and holds its end values.
    #[test]
    fn a_set_point_table_is_linear_between_its_samples() {
        let table = crate::config::SetPointTable {
            file: "t.csv".into(),
            t: vec![0.0, 10.0, 20.0],
            tension: vec![1000.0, 2000.0, 1500.0],
        };
        let mut w = winch();
        w.control.set_point = Some(table);
        let at = |t: f64| w.control.set_point_at(t);
        assert_eq!(
            [at(-1.0), at(0.0), at(5.0), at(10.0), at(15.0), at(25.0)],
            [1000.0, 1000.0, 1500.0, 2000.0, 1750.0, 1500.0]
        );
        assert_eq!(w.control.set_point_range(), (1000.0, 2000.0));
        // e = N(0) - T_set(5 s) = 1600 - 1500: l'' = 100 / 200.
        assert_eq!(w.acceleration(5.0, 50.0, 0.5, 1600.0, 0.0).0, 0.5);
    }
}
