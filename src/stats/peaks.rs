//! The peaks of a response record for a peaks-over-threshold fit: the largest value of
//! each cycle about the mean ([`cycle_maxima`]).

/// Push onto `out` the largest value of each complete cycle of `x` about `level`: the
/// values from one up-crossing (`x[i-1] < level <= x[i]`) to the next. The partial cycles
/// before the first and after the last up-crossing are left out. This is the usual
/// "global" peak: the local wiggles of a broad-band record inside one cycle are not peaks
/// of their own, so the peaks are close to independent.
pub(crate) fn cycle_maxima(x: &[f64], level: f64, out: &mut Vec<f64>) {
    let mut peak: Option<f64> = None;
    for (i, &v) in x.iter().enumerate() {
        let up = i > 0 && x[i - 1] < level && v >= level;
        if up {
            if let Some(p) = peak {
                out.push(p);
            }
            peak = Some(v);
        } else if let Some(p) = &mut peak {
            *p = p.max(v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_whole_cycle_gives_its_largest_value() {
        // Two whole cycles about 0 (up-crossings at 1 and 5, 9), ripple inside the first.
        let x = [-1.0, 0.5, 2.0, 1.5, 3.0, -2.0, 0.0, 4.0, -1.0, 1.0, 9.0];
        let mut out = Vec::new();
        cycle_maxima(&x, 0.0, &mut out);
        assert_eq!(out, [3.0, 4.0]);
        // A sine sampled 40 times a period over 10 periods, from just after an up-crossing: 9
        // more up-crossings, 8 whole cycles, peaks at 1.
        let s: Vec<f64> = (0..400)
            .map(|i| (std::f64::consts::TAU * (i as f64 + 0.5) / 40.0).sin())
            .collect();
        out.clear();
        cycle_maxima(&s, 0.0, &mut out);
        assert_eq!(out.len(), 8);
        assert!(out.iter().all(|p| (p - 1.0).abs() < 1e-2), "{out:?}");
    }
}
