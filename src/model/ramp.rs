//! The C2 fade-in of the vessel's motion (`vessel.ramp`, docs/model.md section 5.4, "Ramp").

/// `r`, `r'`, `r''` at `t` for a ramp of `duration` [s] (0: no ramp, `r = 1`).
pub(crate) fn ramp(t: f64, duration: f64) -> (f64, f64, f64) {
    if duration <= 0.0 || t >= duration {
        return (1.0, 0.0, 0.0);
    }
    if t <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    let s = t / duration;
    let r = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
    let dr = 30.0 * s * s * (1.0 - s) * (1.0 - s) / duration;
    let ddr = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (duration * duration);
    (r, dr, ddr)
}

#[cfg(test)]
mod tests {
    use super::ramp;

    /// The derivatives are those of `r` (central differences, error `h^2 |r'''| / 6`
    /// with `|r'''| <= 60 / T^3`), and all three are continuous at both ends.
    #[test]
    fn derivatives_and_continuity() {
        let duration = 4.0;
        let h = 1e-5;
        for &t in &[0.3, 1.0, 2.0, 3.7] {
            let (a, b, c) = (
                ramp(t - h, duration),
                ramp(t, duration),
                ramp(t + h, duration),
            );
            assert!(((c.0 - a.0) / (2.0 * h) - b.1).abs() < 1e-9, "r' at {t}");
            assert!(((c.1 - a.1) / (2.0 * h) - b.2).abs() < 1e-9, "r'' at {t}");
        }
        for &t in &[0.0, duration] {
            let (l, r) = (ramp(t - 1e-9, duration), ramp(t + 1e-9, duration));
            assert!((l.0 - r.0).abs() < 1e-12 && (l.1 - r.1).abs() < 1e-9);
            assert!((l.2 - r.2).abs() < 1e-7, "r'' jumps at {t}");
        }
        assert_eq!(ramp(2.0, duration).0, 0.5);
        assert_eq!(ramp(-1.0, 0.0), (1.0, 0.0, 0.0));
    }
}
