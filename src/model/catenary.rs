//! The elastic catenary of an anchored line with a grounded part on a frictionless seabed (the
//! closed form of MAP++ and MoorPy) and its bracketed solve (docs/model.md section 18.3).

/// An anchored line between its anchor and its fairlead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Catenary {
    /// Unstretched length `L` [m].
    pub length: f64,
    /// Submerged weight per unstretched length `w` [N/m] (> 0).
    pub weight: f64,
    /// `EA` [N].
    pub ea: f64,
    /// Horizontal span `X_F` [m] (>= 0).
    pub span: f64,
    /// Height of the fairlead above the anchor `Z_F` [m].
    pub height: f64,
    /// Is the anchor on a seabed that can carry the rope (the grounded equations apply)?
    pub seabed: bool,
}

/// The fairlead tensions of a solved catenary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Solution {
    /// The line it solves.
    pub line: Catenary,
    /// `H_F` [N].
    pub horizontal: f64,
    /// `V_F` [N].
    pub vertical: f64,
    /// `L_B` [m], the unstretched length on the seabed (0 when hanging free).
    pub grounded: f64,
}

/// A point of the line at unstretched arc length `s` from the anchor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Point {
    /// Horizontal distance from the anchor [m].
    pub x: f64,
    /// Height above the anchor [m].
    pub z: f64,
    /// Tension [N].
    pub tension: f64,
}

/// Bisection steps: halving a bracket of `1e300` to below one ulp takes fewer than 1100.
const BISECTIONS: usize = 1200;

impl Catenary {
    /// `X_F`, `Z_F` of the grounded line at `(H_F, V_F)`.
    fn grounded_ends(&self, h: f64, v: f64) -> (f64, f64) {
        let (w, l, ea) = (self.weight, self.length, self.ea);
        let x = l - v / w + h / w * (v / h).asinh() + h * l / ea;
        (x, grounded_height(h, v, w, ea))
    }

    /// `X_F`, `Z_F` of the free-hanging line at `(H_F, V_F)`.
    fn free_ends(&self, h: f64, v: f64) -> (f64, f64) {
        let (w, l, ea) = (self.weight, self.length, self.ea);
        let va = v - w * l;
        let x = h / w * ((v / h).asinh() - (va / h).asinh()) + h * l / ea;
        let z = (h.hypot(v) - h.hypot(va)) / w + (v * l - 0.5 * w * l * l) / ea;
        (x, z)
    }

    /// `V_F` at which the grounded line reaches the height `Z_F` with `H_F = h`.
    fn grounded_vertical(&self, h: f64) -> f64 {
        let (w, ea, z) = (self.weight, self.ea, self.height);
        // Z_F(V) is increasing from 0 at V = 0; V = w Z_F + sqrt(2 EA w Z_F) + ... bounds it.
        let mut hi = w * z + (2.0 * ea * w * z).sqrt() + (2.0 * h * w * z).sqrt() + h;
        while grounded_height(h, hi, w, ea) < z {
            hi *= 2.0;
        }
        bisect(0.0, hi, |v| grounded_height(h, v, w, ea) - z)
    }

    /// Solve for the fairlead tensions.
    pub(crate) fn solve(&self) -> Result<Solution, String> {
        let (w, l) = (self.weight, self.length);
        if !(w > 0.0 && l > 0.0 && self.ea > 0.0 && self.span >= 0.0) {
            return Err(format!("catenary: bad line {self:?}"));
        }
        if self.seabed && self.height > 0.0 {
            // X_F(H) along V_F(H) increases; bracket H_F in (0, hi].
            let x_of = |h: f64| self.grounded_ends(h, self.grounded_vertical(h)).0;
            let mut hi = w * l;
            let mut tries = 0;
            while x_of(hi) < self.span {
                hi *= 2.0;
                tries += 1;
                if tries > 200 {
                    return Err("catenary: no horizontal tension reaches the span".into());
                }
            }
            let lo = f64::MIN_POSITIVE.sqrt();
            if x_of(lo) >= self.span {
                return Err(format!(
                    "the line is too long for its anchor: even without tension it reaches \
                     {:.6} m from the anchor along the seabed and up to the fairlead, beyond the \
                     horizontal span {:.6} m (the rope would pile up on the seabed: move the \
                     anchor away or shorten the line)",
                    x_of(lo),
                    self.span
                ));
            }
            let h = bisect(lo, hi, |h| x_of(h) - self.span);
            let v = self.grounded_vertical(h);
            if v <= w * l {
                return Ok(Solution {
                    line: *self,
                    horizontal: h,
                    vertical: v,
                    grounded: l - v / w,
                });
            }
            // No rope left on the seabed: the line hangs free from (H, w L) on.
            return self.newton_free(h, w * l);
        }
        // A first guess (MoorPy's): a parabola with the line's sag.
        let chord = (self.span * self.span + self.height * self.height).sqrt();
        let lambda = if l > chord && self.span > 0.0 {
            (3.0 * ((l * l - self.height * self.height) / (self.span * self.span) - 1.0)).sqrt()
        } else {
            0.2
        };
        let h0 = (w * self.span / (2.0 * lambda)).abs().max(1e-3 * w * l);
        let v0 = 0.5 * w * (self.height / lambda.tanh() + l);
        self.newton_free(h0, v0)
    }

    /// Newton on the free-hanging equations from `(h, v)`, with backtracking (the step is
    /// halved until the residual falls and `H_F` stays positive).
    fn newton_free(&self, mut h: f64, mut v: f64) -> Result<Solution, String> {
        let scale = self.span.abs() + self.height.abs() + self.length;
        let residual = |h: f64, v: f64| {
            let (x, z) = self.free_ends(h, v);
            (x - self.span, z - self.height)
        };
        for _ in 0..200 {
            let (rx, rz) = residual(h, v);
            let norm = rx.hypot(rz);
            if norm <= 1e-14 * scale {
                break;
            }
            // Jacobian by central differences of relative size 1e-7 (the equations are
            // smooth in H > 0; the step's own error ~1e-14 relative is below the tolerance
            // Newton needs, which only sets the convergence rate).
            let (dh, dv) = (1e-7 * h, 1e-7 * (v.abs() + h));
            let (xhp, zhp) = self.free_ends(h + dh, v);
            let (xhm, zhm) = self.free_ends(h - dh, v);
            let (xvp, zvp) = self.free_ends(h, v + dv);
            let (xvm, zvm) = self.free_ends(h, v - dv);
            let (a, b) = ((xhp - xhm) / (2.0 * dh), (xvp - xvm) / (2.0 * dv));
            let (c, d) = ((zhp - zhm) / (2.0 * dh), (zvp - zvm) / (2.0 * dv));
            let det = a * d - b * c;
            let step_h = (d * rx - b * rz) / det;
            let step_v = (a * rz - c * rx) / det;
            let mut t = 1.0;
            loop {
                let (nh, nv) = (h - t * step_h, v - t * step_v);
                if nh > 0.0 {
                    let (nx, nz) = residual(nh, nv);
                    if nx.hypot(nz) < norm || t < 1e-12 {
                        h = nh;
                        v = nv;
                        break;
                    }
                }
                t *= 0.5;
                if t < 1e-12 {
                    return Err("catenary: Newton stalled on the free-hanging line".into());
                }
            }
        }
        let (rx, rz) = residual(h, v);
        if rx.hypot(rz) > 1e-9 * scale || !h.is_finite() {
            return Err(format!(
                "catenary: the free-hanging line did not converge (residual {:.3e} m)",
                rx.hypot(rz)
            ));
        }
        Ok(Solution {
            line: *self,
            horizontal: h,
            vertical: v,
            grounded: 0.0,
        })
    }
}

impl Solution {
    /// The point at unstretched arc length `s` from the anchor (`0 <= s <= L`).
    pub(crate) fn point(&self, s: f64) -> Point {
        let Catenary { weight: w, ea, .. } = self.line;
        let h = self.horizontal;
        if self.grounded > 0.0 || (self.line.seabed && self.vertical <= w * self.line.length) {
            let lb = self.grounded;
            if s <= lb {
                return Point {
                    x: s * (1.0 + h / ea),
                    z: 0.0,
                    tension: h,
                };
            }
            let va = w * (s - lb);
            return Point {
                x: lb + h / w * (va / h).asinh() + h * s / ea,
                z: grounded_height(h, va, w, ea),
                tension: h.hypot(va),
            };
        }
        let v0 = self.vertical - w * self.line.length;
        let va = v0 + w * s;
        Point {
            x: h / w * ((va / h).asinh() - (v0 / h).asinh()) + h * s / ea,
            z: (h.hypot(va) - h.hypot(v0)) / w + (v0 * s + 0.5 * w * s * s) / ea,
            tension: h.hypot(va),
        }
    }
}

/// `Z_F` of the suspended part of a grounded line: `H/w (sqrt(1 + (V/H)^2) - 1) + V^2/(2 EA w)`,
/// written as `V^2 / (w (|(H, V)| + H))`: no cancellation at small `V/H`, no overflow of
/// `(V/H)^2` as `H -> 0` (a line slack at the anchor).
fn grounded_height(h: f64, v: f64, w: f64, ea: f64) -> f64 {
    v * v / (w * (h.hypot(v) + h)) + v * v / (2.0 * ea * w)
}

/// The root of the increasing `f` on `[lo, hi]` (`f(lo) <= 0 <= f(hi)`), to round-off.
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}
