//! The natural cubic spline through samples: the interpolant of a recorded vessel motion and of a
//! winch table, C2 as the base excitation needs (docs/model.md sections 5.4 and 5.6).

/// A natural cubic spline through samples `(t_k, y_k)`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct NaturalSpline {
    t: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl NaturalSpline {
    /// The spline through `(t[k], y[k])`. `t` must increase strictly and hold at least two
    /// samples (the case reader refuses anything else, naming the file's line).
    pub(crate) fn new(t: &[f64], y: &[f64]) -> Self {
        assert!(t.len() >= 2 && t.len() == y.len(), "two or more samples");
        let n = t.len();
        let mut m = vec![0.0; n];
        // Thomas algorithm on rows 1..n-1:
        // h_{k-1} m_{k-1} + 2 (h_{k-1} + h_k) m_k + h_k m_{k+1} = 6 (d_k - d_{k-1}),
        // d_k = (y_{k+1} - y_k)/h_k; diagonally dominant, so no pivoting.
        let mut upper = vec![0.0; n];
        let mut rhs = vec![0.0; n];
        for k in 1..n - 1 {
            let (h0, h1) = (t[k] - t[k - 1], t[k + 1] - t[k]);
            let r = 6.0 * ((y[k + 1] - y[k]) / h1 - (y[k] - y[k - 1]) / h0);
            let diag = 2.0 * (h0 + h1) - h0 * upper[k - 1];
            upper[k] = h1 / diag;
            rhs[k] = (r - h0 * rhs[k - 1]) / diag;
        }
        for k in (1..n - 1).rev() {
            m[k] = rhs[k] - upper[k] * m[k + 1];
        }
        Self {
            t: t.to_vec(),
            y: y.to_vec(),
            m,
        }
    }

    /// The largest `|y_k|` and the largest `|S''|` (`S''` is piecewise linear, so its
    /// largest magnitude is at a knot).
    pub(crate) fn extremes(&self) -> (f64, f64) {
        let max_abs = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        (max_abs(&self.y), max_abs(&self.m))
    }

    /// The second derivatives `m_k` at the knots.
    pub(crate) fn curvatures(&self) -> &[f64] {
        &self.m
    }

    /// A bound on `|S|` over the samples' span: the largest sample plus the most the
    /// spline leaves its chords by, `h^2 max|m| / 8` (on an interval `S - chord` vanishes
    /// at both ends and its second derivative is `S''`, so `|S - chord| <= h^2 |S''| / 8`).
    pub(crate) fn bound(&self) -> f64 {
        let (y, m) = self.extremes();
        let h = self.t.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
        y + h * h * m / 8.0
    }

    /// The shortest interval between samples [s].
    pub(crate) fn shortest_interval(&self) -> f64 {
        self.t
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min)
    }

    /// `(S, S', S'')` at `t`.
    pub(crate) fn at(&self, t: f64) -> (f64, f64, f64) {
        if t.is_nan() {
            // No interval holds it; a NaN forcing lets the integrator fail as for any NaN.
            return (f64::NAN, f64::NAN, f64::NAN);
        }
        let n = self.t.len();
        let (first, last) = (self.t[0], self.t[n - 1]);
        if t <= first || t >= last {
            // The end line: value and slope of the end (the curvature there is zero).
            let (k, tk) = if t <= first {
                (0, first)
            } else {
                (n - 2, last)
            };
            let (y, slope, _) = self.on_interval(k, tk);
            return (y + slope * (t - tk), slope, 0.0);
        }
        // The interval holding t: the last knot not after it.
        let k = self.t.partition_point(|&tk| tk <= t) - 1;
        self.on_interval(k, t)
    }

    fn on_interval(&self, k: usize, t: f64) -> (f64, f64, f64) {
        let (t0, t1) = (self.t[k], self.t[k + 1]);
        let (y0, y1) = (self.y[k], self.y[k + 1]);
        let (m0, m1) = (self.m[k], self.m[k + 1]);
        let h = t1 - t0;
        let a = (t1 - t) / h;
        let b = 1.0 - a;
        let s = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let ds = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
        let dds = a * m0 + b * m1;
        (s, ds, dds)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// Straight-line data: the spline is that line (every `m_k` = 0), inside and outside.
    #[test]
    fn reproduces_a_straight_line_on_an_uneven_grid() {
        let t = [0.0, 0.3, 1.0, 1.1, 2.5];
        let y: Vec<f64> = t.iter().map(|t| 2.0 - 3.0 * t).collect();
        let s = NaturalSpline::new(&t, &y);
        for x in [-1.0, 0.0, 0.15, 0.3, 0.7, 1.05, 2.0, 2.5, 4.0] {
            let (v, d, dd) = s.at(x);
            assert!((v - (2.0 - 3.0 * x)).abs() < 1e-14, "{x}");
            assert!((d + 3.0).abs() < 1e-14 && dd.abs() < 1e-14, "{x}");
        }
        assert!(s.at(f64::NAN).0.is_nan());
    }

    /// Continuity at every knot and at the ends: the left and right limits of `S`, `S'`,
    /// `S''` agree to the round-off of the evaluation (`S'''` is bounded, so a step of
    /// 1e-9 moves `S''` by at most ~1e-9 max|S'''|).
    #[test]
    fn value_slope_and_curvature_are_continuous() {
        let t = [0.0, 0.5, 0.7, 1.6, 2.0, 3.1];
        let y = [0.0, 1.0, -0.5, 0.3, 2.0, 1.0];
        let s = NaturalSpline::new(&t, &y);
        let e = 1e-9;
        for &k in &t {
            let (l, r) = (s.at(k - e), s.at(k + e));
            assert!((l.0 - r.0).abs() < 1e-7, "S at {k}");
            assert!((l.1 - r.1).abs() < 1e-6, "S' at {k}");
            assert!((l.2 - r.2).abs() < 1e-5, "S'' at {k}: {} {}", l.2, r.2);
        }
        for (k, &yk) in t.iter().zip(&y) {
            assert!((s.at(*k).0 - yk).abs() < 1e-14, "interpolates at {k}");
        }
    }

    /// `2 sin(2 pi t / 8)` on two periods (zero curvature at both ends, as the natural
    /// spline assumes): halving `h` divides the errors by 16, 8 and 4 (orders 4, 3, 2).
    #[test]
    fn converges_at_orders_four_three_two() {
        let w = TAU / 8.0;
        let errors = |n: usize| {
            let t: Vec<f64> = (0..=n).map(|k| 16.0 * k as f64 / n as f64).collect();
            let y: Vec<f64> = t.iter().map(|t| 2.0 * (w * t).sin()).collect();
            let s = NaturalSpline::new(&t, &y);
            let mut e = [0.0_f64; 3];
            for j in 0..=1000 {
                let x = 16.0 * j as f64 / 1000.0;
                let (v, d, dd) = s.at(x);
                let exact = [
                    2.0 * (w * x).sin(),
                    2.0 * w * (w * x).cos(),
                    -2.0 * w * w * (w * x).sin(),
                ];
                for (ei, (got, want)) in e.iter_mut().zip([v, d, dd].iter().zip(exact)) {
                    *ei = ei.max((got - want).abs());
                }
            }
            e
        };
        let (coarse, fine) = (errors(64), errors(128));
        for (i, order) in [4.0, 3.0, 2.0].into_iter().enumerate() {
            let observed = (coarse[i] / fine[i]).log2();
            assert!(
                (observed - order).abs() < 0.25,
                "derivative {i}: {observed}"
            );
        }
    }
}
