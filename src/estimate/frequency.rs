//! The first natural frequencies of the cable, in closed form.

use crate::config::{Case, Tension};
use crate::model::prestress::submerged_masses;

/// The first axial period of the cable [s]: with an end mass `m` free to move axially,
/// `2 pi sqrt((m + rho l / 3) / (EA / l))` (Rayleigh); with a fixed lower end, `2 l / c`,
/// `c = sqrt(EA / rho)` (the fixed-fixed bar).
pub(crate) fn first_axial_period(case: &Case) -> f64 {
    first_axial_period_at(case, case.cable.length)
}

/// [`first_axial_period`] of the case's cable at the length `l` [m] (a pay-out or a
/// recovery passes through other lengths than the initial one).
pub(crate) fn first_axial_period_at(case: &Case, l: f64) -> f64 {
    let (rho, ea) = (case.cable.mass_per_length, case.cable.axial_stiffness);
    if case.end.condition.is_free(0) {
        2.0 * std::f64::consts::PI * (axial_mass(case, l) * l / ea).sqrt()
    } else {
        2.0 * l / (ea / rho).sqrt()
    }
}

/// The mass that rides on the rope's axial spring at length `l` [kg] (Rayleigh): the end
/// body, its added mass and a third of the rope.
pub(crate) fn axial_mass(case: &Case, l: f64) -> f64 {
    case.end.mass + case.end.body.added_mass + case.cable.mass_per_length * l / 3.0
}

/// First transverse natural frequency `Omega` [rad/s] that `motion.omega_ratio` multiplies.
///
/// `Omega = (pi / l0) sqrt(Hbar / rho)`: the fundamental of a taut string of length `l0`
/// fixed at both ends under the uniform tension `Hbar`, the mean static tension over the
/// cable at `l0` (as the case reader computes it). It is used for every end condition, as
/// the paper's Fig. 13 does (`omega = 2 Omega` for the simply supported cable); for the
/// paper's data (`m g = 100 N`, `rho = 1 kg/m`, `l0 = 0.5 m`) `Hbar = 102.45 N` and
/// `Omega = 63.6 rad/s`, the 0.1 s transverse period the paper states.
pub(crate) fn first_transverse_frequency(hbar: f64, rho: f64, l0: f64) -> f64 {
    std::f64::consts::PI / l0 * (hbar / rho).sqrt()
}

/// Static tension at the lower end and its gradient `dH/ds` in the distance `s` above it
/// (the submerged weights in water with `fluid.buoyancy`).
pub(super) fn end_tension(case: &Case) -> (f64, f64) {
    match case.tension {
        Tension::Gravity => {
            // In water with buoyancy, the submerged weights (as the model's prestress).
            let (end, per_length) = submerged_masses(case);
            (case.gravity * end, case.gravity * per_length)
        }
        Tension::Constant { value } => (value, 0.0),
    }
}
