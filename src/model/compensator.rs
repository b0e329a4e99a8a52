//! The passive heave compensator (`[vessel.compensator]`): the gas spring whose rod carries the
//! sheave, and the rod's equation (docs/sea-and-winch.md, "A passive heave compensator").

use crate::config::Compensator;

/// The speed band `v_f` [m/s] over which the Coulomb friction is regularised:
/// `F tanh(s'/v_f)` is within 0.5 % of `F sign(s')` beyond `3 v_f` = 3 cm/s, two orders
/// below a heave's stroke speeds (~1 m/s), and its slope `F / v_f` keeps the implicit
/// methods' Newton matrix finite through the stick phase.
pub(crate) const FRICTION_SPEED: f64 = 0.01;

/// The depth `B` [m] of each end stop's buffer: over the last 5 cm of the stroke a stiff
/// spring `F = p0 A (d / B)^2` (`d` the penetration into the buffer) takes the load, the
/// whole mid-stroke load at the geometric end. It starts with zero force and zero slope
/// (C1), so no integrator restarts at contact; the contact is located as an event
/// (the switches `stroke/2 - B -+ s`).
pub(crate) const END_STOP_BUFFER: f64 = 0.05;

/// The gas spring of one run, its constants resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GasSpring {
    /// The case's keys.
    pub keys: Compensator,
    gravity: f64,
}

impl GasSpring {
    /// The compensator `keys` under gravity `gravity` [m/s^2].
    pub(crate) fn new(keys: Compensator, gravity: f64) -> Self {
        Self { keys, gravity }
    }

    /// Half the stroke: `s` runs over `[-half, half]`.
    pub(crate) fn half_stroke(&self) -> f64 {
        0.5 * self.keys.stroke
    }

    /// Where each end stop's buffer starts (`|s|` beyond it is in a buffer).
    pub(crate) fn buffer_start(&self) -> f64 {
        self.half_stroke() - END_STOP_BUFFER.min(0.5 * self.half_stroke())
    }

    /// The gas pressure `p(s)` [Pa].
    #[inline]
    pub(crate) fn pressure(&self, s: f64) -> f64 {
        let c = &self.keys;
        c.precharge * (c.gas_volume / (c.gas_volume - c.piston_area * s)).powf(c.polytropic)
    }

    /// The gas spring's stiffness `d(p A)/ds = n p A^2 / (V0 - A s)` [N/m].
    pub(crate) fn stiffness(&self, s: f64) -> f64 {
        let c = &self.keys;
        c.polytropic * self.pressure(s) * c.piston_area * c.piston_area
            / (c.gas_volume - c.piston_area * s)
    }

    /// The end stops' force on the rod along x [N] (up, negative, in the lower buffer;
    /// down in the upper one; 0 between).
    #[inline]
    pub(crate) fn stop_force(&self, s: f64) -> f64 {
        let start = self.buffer_start();
        let depth = self.half_stroke() - start;
        let load = self.keys.precharge * self.keys.piston_area;
        let d = s.abs() - start;
        if d <= 0.0 {
            return 0.0;
        }
        -s.signum() * load * (d / depth) * (d / depth)
    }

    /// The regularised friction on the rod moving at `ds` [N] (opposing it).
    #[inline]
    pub(crate) fn friction_force(&self, ds: f64) -> f64 {
        -self.keys.friction * (ds / FRICTION_SPEED).tanh()
    }

    /// The sheave's absolute acceleration along x [m/s^2] at stroke `s`, its rate `ds`,
    /// with the cable's pull `n0` [N] on it (down).
    /// The rod's equation `m (D_x'' + s'') = m g + N(0) - p(s) A - c s' - F_f(s') - F_stop(s)`
    /// has the absolute acceleration on its left, so its right-hand side over `m` needs no
    /// vessel motion.
    #[inline]
    pub(crate) fn absolute_acceleration(&self, s: f64, ds: f64, n0: f64) -> f64 {
        let c = &self.keys;
        let force = c.mass * self.gravity + n0 - self.pressure(s) * c.piston_area - c.damping * ds
            + self.friction_force(ds)
            + self.stop_force(s);
        force / c.mass
    }

    /// `d/ds` and `d/ds'` of [`Self::absolute_acceleration`] (its `d/dn0` is `1 / m`).
    pub(crate) fn acceleration_derivatives(&self, s: f64, ds: f64) -> (f64, f64) {
        let c = &self.keys;
        let start = self.buffer_start();
        let depth = self.half_stroke() - start;
        let d = s.abs() - start;
        let stop = if d > 0.0 {
            -2.0 * c.precharge * c.piston_area * d / (depth * depth)
        } else {
            0.0
        };
        let sech = 1.0 / (ds / FRICTION_SPEED).cosh();
        let friction = -c.friction / FRICTION_SPEED * sech * sech;
        (
            (stop - self.stiffness(s)) / c.mass,
            (friction - c.damping) / c.mass,
        )
    }

    /// The stroke at which the gas carries the static pull `n0` and the rod's weight
    /// (`p(s) A = n0 + m g`), wherever it is (inside the stroke or not).
    pub(crate) fn equilibrium(&self, n0: f64) -> f64 {
        let c = &self.keys;
        let load = n0 + c.mass * self.gravity;
        let ratio = (c.precharge * c.piston_area / load).powf(1.0 / c.polytropic);
        c.gas_volume / c.piston_area * (1.0 - ratio)
    }

    /// The pre-charge that puts the equilibrium under the pull `n0` at mid-stroke [Pa].
    pub(crate) fn centring_precharge(&self, n0: f64) -> f64 {
        (n0 + self.keys.mass * self.gravity) / self.keys.piston_area
    }

    /// The end stops' switching functions at `s`: `buffer_start - s` (the lower stop) and
    /// `buffer_start + s` (the upper one), each negative inside its buffer.
    pub(crate) fn switches(&self, s: f64) -> [f64; 2] {
        [self.buffer_start() - s, self.buffer_start() + s]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spring() -> GasSpring {
        GasSpring::new(
            Compensator {
                stroke: 3.0,
                gas_volume: 0.5,
                precharge: 1.0e6,
                polytropic: 1.4,
                piston_area: 0.05,
                mass: 500.0,
                damping: 0.0,
                friction: 0.0,
            },
            9.81,
        )
    }

    /// The stiffness is the pressure's derivative (central difference, step 1e-4 m: its
    /// truncation `h^2 p''' / 6` is ~1e-9 of `k` for `A s / V0` of order 0.01).
    #[test]
    fn the_stiffness_is_the_gas_force_derivative() {
        let g = spring();
        for s in [-0.7, 0.0, 0.4] {
            let h = 1e-4;
            let fd = (g.pressure(s + h) - g.pressure(s - h)) * 0.05 / (2.0 * h);
            assert!((fd - g.stiffness(s)).abs() <= 1e-7 * g.stiffness(s));
        }
    }

    /// At the equilibrium the net force vanishes (to round-off of the powers).
    #[test]
    fn the_equilibrium_balances_the_pull() {
        let g = spring();
        let n0 = 45_000.0;
        let s = g.equilibrium(n0);
        assert!(s.abs() < g.buffer_start());
        assert!(g.absolute_acceleration(s, 0.0, n0).abs() < 1e-9);
        let centred = GasSpring::new(
            Compensator {
                precharge: g.centring_precharge(n0),
                ..g.keys
            },
            9.81,
        );
        assert!(centred.equilibrium(n0).abs() < 1e-12);
    }

    /// The buffer's force and slope start at zero and push back toward mid-stroke.
    #[test]
    fn the_end_stops_start_smoothly_and_push_back() {
        let g = spring();
        let b = g.buffer_start();
        assert_eq!(g.stop_force(b), 0.0);
        assert!(g.stop_force(b + 1e-6).abs() < 1e-3);
        assert!(g.stop_force(1.5) < 0.0 && g.stop_force(-1.5) > 0.0);
        assert!((g.stop_force(1.5) + 1.0e6 * 0.05).abs() < 1e-6);
    }
}
