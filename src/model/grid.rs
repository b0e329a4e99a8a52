//! The mesh's nodes in `xi = x / l(t)`: uniform, or graded toward the lower end
//! (`model.end_element_length`, docs/model.md section 15.3; docs/slack.md "The mesh a snap needs").

/// The nodes of a mesh of `n` elements on `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    n: usize,
    /// The grading exponent `p >= 1` (1: uniform).
    exponent: f64,
}

impl Grid {
    /// The uniform mesh of `n` elements.
    pub(crate) fn uniform(n: usize) -> Self {
        Self { n, exponent: 1.0 }
    }

    /// `n` elements graded so that the last one is `end_length` long on a cable of length
    /// `l0` (uniform when `end_length >= l0 / n`).
    pub(crate) fn graded(n: usize, l0: f64, end_length: f64) -> Self {
        let p = (l0 / end_length).ln() / (n as f64).ln();
        Self {
            n,
            exponent: p.max(1.0),
        }
    }

    /// Is the mesh uniform?
    pub(crate) fn is_uniform(&self) -> bool {
        self.exponent == 1.0
    }

    /// Number of elements.
    pub fn elements(&self) -> usize {
        self.n
    }

    /// `xi` of node `k` (0 at the drum, 1 at the lower end).
    #[inline]
    pub fn node(&self, k: usize) -> f64 {
        let u = k as f64 / self.n as f64;
        if self.is_uniform() {
            u
        } else if k >= self.n {
            1.0
        } else {
            1.0 - (1.0 - u).powf(self.exponent)
        }
    }

    /// The element holding `xi` (clamped to `[0, 1]`) and the local coordinate `tau` in
    /// `[0, 1]` along it.
    pub(crate) fn locate(&self, xi: f64) -> (usize, f64) {
        let xi = xi.clamp(0.0, 1.0);
        let n = self.n;
        let u = if self.is_uniform() {
            xi
        } else {
            1.0 - (1.0 - xi).powf(1.0 / self.exponent)
        };
        let e = ((u * n as f64).floor() as usize).min(n - 1);
        if self.is_uniform() {
            return (e, xi * n as f64 - e as f64);
        }
        // The inverse power may round across a node: step to the element that holds xi.
        let mut e = e;
        while e > 0 && xi < self.node(e) {
            e -= 1;
        }
        while e + 1 < n && xi >= self.node(e + 1) {
            e += 1;
        }
        let (a, b) = (self.node(e), self.node(e + 1));
        (e, ((xi - a) / (b - a)).clamp(0.0, 1.0))
    }

    /// The node at `xi` when `xi` is on an interior node (to round-off), else `None`.
    pub(crate) fn interior_node_at(&self, xi: f64) -> Option<usize> {
        let (e, tau) = self.locate(xi);
        let tol = 4.0 * f64::EPSILON * self.n as f64;
        let node = if tau <= tol {
            e
        } else if tau >= 1.0 - tol {
            e + 1
        } else {
            return None;
        };
        (node > 0 && node < self.n).then_some(node)
    }

    /// The width in `xi` of the last element (at the lower end).
    pub(crate) fn end_width(&self) -> f64 {
        1.0 - self.node(self.n - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uniform_grid_is_k_over_n() {
        let g = Grid::uniform(7);
        for k in 0..=7 {
            assert_eq!(g.node(k), k as f64 / 7.0);
        }
        assert_eq!(g.locate(0.5), (3, 0.5 * 7.0 - 3.0));
        assert_eq!(g.locate(1.0), (6, 1.0));
    }

    #[test]
    fn a_graded_grid_ends_with_the_requested_element_and_locates_its_points() {
        // 300 m in 30 elements ending with 0.3 m: p = ln 1000 / ln 30 = 2.03.
        let g = Grid::graded(30, 300.0, 0.3);
        assert!(
            (300.0 * g.end_width() - 0.3).abs() < 1e-12,
            "{}",
            g.end_width()
        );
        assert_eq!(g.node(0), 0.0);
        assert_eq!(g.node(30), 1.0);
        for k in 0..30 {
            assert!(g.node(k + 1) > g.node(k));
            let mid = 0.5 * (g.node(k) + g.node(k + 1));
            let (e, tau) = g.locate(mid);
            assert_eq!(e, k);
            assert!((tau - 0.5).abs() < 1e-9, "{k}: {tau}");
            if k > 0 {
                assert_eq!(g.interior_node_at(g.node(k)), Some(k));
            }
        }
        assert_eq!(g.interior_node_at(0.0), None);
        assert_eq!(g.interior_node_at(1.0), None);
        // Longer than the uniform element: the uniform mesh.
        assert!(Grid::graded(30, 300.0, 20.0).is_uniform());
    }
}
