//! The vessel's displacement RAOs and the sheave's motion they cause (docs/model.md section 5.5;
//! the conventions in docs/sea-and-winch.md, "The vessel").

use nalgebra::Complex;

/// A complex RAO or displacement.
pub(crate) type Complex64 = Complex<f64>;

/// The six motions, in the table's order.
pub(crate) const MOTIONS: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// A vessel's RAO table: per heading, per period, the six complex RAOs (translations
/// m/m, rotations rad/m).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RaoTable {
    /// Wave periods [s], strictly increasing (the same at every heading).
    pub periods: Vec<f64>,
    /// Headings [deg], strictly increasing (one for a table without headings).
    pub headings: Vec<f64>,
    /// `values[h][p][m]`: heading `h`, period `p`, motion `m`.
    pub values: Vec<Vec<[Complex64; 6]>>,
}

/// Linear interpolation weights of `x` on the increasing `grid`, ends held.
fn weights(grid: &[f64], x: f64) -> (usize, usize, f64) {
    let n = grid.len();
    if n == 1 || x <= grid[0] {
        return (0, 0, 0.0);
    }
    if x >= grid[n - 1] {
        return (n - 1, n - 1, 0.0);
    }
    let k = grid.partition_point(|&g| g <= x) - 1;
    (k, k + 1, (x - grid[k]) / (grid[k + 1] - grid[k]))
}

impl RaoTable {
    /// The six complex RAOs at `period` [s] and `heading` [deg].
    pub(crate) fn at(&self, period: f64, heading: f64) -> [Complex64; 6] {
        let (h0, h1, wh) = weights(&self.headings, heading);
        let (p0, p1, wp) = weights(&self.periods, period);
        let at_heading = |h: usize| -> [Complex64; 6] {
            std::array::from_fn(|m| self.values[h][p0][m] * (1.0 - wp) + self.values[h][p1][m] * wp)
        };
        let (a, b) = (at_heading(h0), at_heading(h1));
        std::array::from_fn(|m| a[m] * (1.0 - wh) + b[m] * wh)
    }
}

/// Where the sheave is and how the vessel is turned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SheaveGeometry {
    /// The sheave from the reference point in vessel axes [m].
    pub lever: [f64; 3],
    /// The bow's direction in drumline's `y`-`z` plane [deg], from `+y` towards `+z`.
    pub vessel_heading: f64,
}

impl SheaveGeometry {
    /// The sheave's complex displacement in drumline axes (x down, y, z) for the vessel's
    /// six complex motions `m` (rotations in rad): the translation plus the rotation
    /// vector times the lever arm, `T + Theta x r` (small angles), then turned into
    /// drumline's axes: down `= -z_v`, the bow `b = (cos psi, sin psi)` and port
    /// `p = (sin psi, -cos psi)` in (`y`, `z`), so that (forward, port, up) is
    /// right-handed in drumline's right-handed (down, `y`, `z`).
    pub(crate) fn displacement(&self, m: &[Complex64; 6]) -> [Complex64; 3] {
        let r = self.lever;
        let (t, th) = ([m[0], m[1], m[2]], [m[3], m[4], m[5]]);
        let v = [
            t[0] + th[1] * r[2] - th[2] * r[1],
            t[1] + th[2] * r[0] - th[0] * r[2],
            t[2] + th[0] * r[1] - th[1] * r[0],
        ];
        let (s, c) = self.vessel_heading.to_radians().sin_cos();
        [-v[2], v[0] * c + v[1] * s, v[0] * s - v[1] * c]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> RaoTable {
        let one = |re: f64, im: f64| Complex64::new(re, im);
        RaoTable {
            periods: vec![4.0, 8.0],
            headings: vec![0.0, 90.0],
            values: vec![
                vec![[one(1.0, 0.0); 6], [one(0.0, 1.0); 6]],
                vec![[one(3.0, 0.0); 6], [one(0.0, 3.0); 6]],
            ],
        }
    }

    /// Complex (not amplitude-and-phase) interpolation: midway between `1` and `i` is
    /// `(1 + i) / 2`, of amplitude `0.707`; the ends hold outside.
    #[test]
    fn interpolates_as_complex_numbers() {
        let t = table();
        let mid = t.at(6.0, 0.0)[2];
        assert!((mid - Complex64::new(0.5, 0.5)).norm() < 1e-15);
        assert!((t.at(6.0, 45.0)[0] - Complex64::new(1.0, 1.0)).norm() < 1e-15);
        assert_eq!(t.at(1.0, 0.0)[0], Complex64::new(1.0, 0.0));
        assert_eq!(t.at(20.0, 200.0)[0], Complex64::new(0.0, 3.0));
    }

    /// Small-angle lever arms: roll `theta` with the sheave `r_y` to port lifts it by
    /// `theta r_y` (down `-theta r_y`) and, `r_z` above the reference point, sways it by
    /// `-theta r_z`; pitch `phi` with `r_x` forward lowers it by `phi r_x` (bow down).
    #[test]
    fn rotations_through_the_lever_arm() {
        let unit = |i: usize| {
            let mut m = [Complex64::new(0.0, 0.0); 6];
            m[i] = Complex64::new(1.0, 0.0);
            m
        };
        let g = SheaveGeometry {
            lever: [10.0, 4.0, 6.0],
            vessel_heading: 0.0,
        };
        let roll = g.displacement(&unit(3));
        // Bow along +y, port along -z: sway -theta r_z to port is +6 along z.
        assert_eq!(roll.map(|c| c.re), [-4.0, 0.0, 6.0]);
        let pitch = g.displacement(&unit(4));
        assert_eq!(pitch.map(|c| c.re), [10.0, 6.0, 0.0]);
        let turned = SheaveGeometry {
            vessel_heading: 90.0,
            ..g
        };
        let surge = turned.displacement(&unit(0));
        assert!((surge[1].re).abs() < 1e-15 && (surge[2].re - 1.0).abs() < 1e-15);
    }
}
