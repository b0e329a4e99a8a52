//! Banded matrices and their LU factorisation with partial pivoting.
//!
//! Every global matrix of the model (`M`, `C`, `K` of docs/model.md section 8, and the Newton
//! matrices `M + gamma C + gamma^2 K`) is banded because the unknowns are ordered node by
//! node. Storage is LAPACK's band layout (`dgbtrf`): column `j` holds rows
//! `j - ku ..= j + kl` plus `kl` extra rows on top for the fill-in of row interchanges,
//! so a matrix can be factored in place of a copy without reallocating.
//!
//! faer 0.24 has dense and general sparse factorisations but no banded one; this
//! `O(n (kl + ku) kl)` kernel is what keeps the cost per step linear in the number of
//! elements. Dense copies (`to_dense`) are faer matrices, used to verify it.

/// A square banded matrix with `kl` sub- and `ku` super-diagonals.
#[derive(Debug, Clone, PartialEq)]
pub struct Banded {
    n: usize,
    kl: usize,
    ku: usize,
    ldab: usize,
    data: Vec<f64>,
}

impl Banded {
    /// A zero `n x n` matrix with `kl` sub- and `ku` super-diagonals.
    pub fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        let ldab = 2 * kl + ku + 1;
        Self {
            n,
            kl,
            ku,
            ldab,
            data: vec![0.0; ldab * n],
        }
    }

    pub fn n(&self) -> usize {
        self.n
    }
    pub fn kl(&self) -> usize {
        self.kl
    }
    pub fn ku(&self) -> usize {
        self.ku
    }

    #[inline]
    fn index(&self, i: usize, j: usize) -> usize {
        debug_assert!(i < self.n && j < self.n);
        debug_assert!(
            i + self.ku >= j && j + self.kl >= i,
            "({i},{j}) outside the band"
        );
        j * self.ldab + self.kl + self.ku + i - j
    }

    /// Is `(i, j)` inside the band?
    #[inline]
    pub fn in_band(&self, i: usize, j: usize) -> bool {
        i < self.n && j < self.n && i + self.ku >= j && j + self.kl >= i
    }

    pub fn set_zero(&mut self) {
        self.data.fill(0.0);
    }

    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if self.in_band(i, j) {
            self.data[self.index(i, j)]
        } else {
            0.0
        }
    }

    #[inline]
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        let k = self.index(i, j);
        self.data[k] = v;
    }

    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let k = self.index(i, j);
        self.data[k] += v;
    }

    /// `y += alpha A x`.
    pub fn mul_add(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        assert_eq!(x.len(), self.n);
        assert_eq!(y.len(), self.n);
        for (j, &xj) in x.iter().enumerate() {
            if xj == 0.0 {
                continue;
            }
            let lo = j.saturating_sub(self.ku);
            let hi = (j + self.kl).min(self.n - 1);
            let col = j * self.ldab + self.kl + self.ku;
            let ax = alpha * xj;
            for (i, yi) in y.iter_mut().enumerate().take(hi + 1).skip(lo) {
                *yi += self.data[col + i - j] * ax;
            }
        }
    }

    /// `self = a A + b B + c C` for matrices of the same shape (the Newton combinations).
    pub fn assign_combination(
        &mut self,
        a: f64,
        am: &Banded,
        b: f64,
        bm: &Banded,
        c: f64,
        cm: &Banded,
    ) {
        assert!(self.same_shape(am) && self.same_shape(bm) && self.same_shape(cm));
        for (((s, x), y), z) in self
            .data
            .iter_mut()
            .zip(&am.data)
            .zip(&bm.data)
            .zip(&cm.data)
        {
            *s = a * x + b * y + c * z;
        }
    }

    pub fn same_shape(&self, other: &Banded) -> bool {
        self.n == other.n && self.kl == other.kl && self.ku == other.ku
    }

    /// Largest absolute entry (for scaling finite-difference checks).
    pub fn max_abs(&self) -> f64 {
        self.data.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    /// A dense faer copy, for verification and small problems.
    pub fn to_dense(&self) -> faer::Mat<f64> {
        faer::Mat::from_fn(self.n, self.n, |i, j| self.get(i, j))
    }
}

/// The matrix is singular: the pivot of this column is exactly zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("banded matrix is singular (zero pivot in column {column})")]
pub struct Singular {
    pub column: usize,
}

/// An LU factorisation `P A = L U` of a banded matrix, reusable without allocation.
#[derive(Debug, Clone)]
pub struct BandedLu {
    lu: Banded,
    pivots: Vec<usize>,
}

impl BandedLu {
    /// Workspace for matrices shaped like `template`.
    pub fn new_for(template: &Banded) -> Self {
        Self {
            lu: Banded::zeros(template.n, template.kl, template.ku),
            pivots: vec![0; template.n],
        }
    }

    /// Factor a copy of `a` (LAPACK `dgbtf2`: unblocked, partial pivoting).
    pub fn factor(&mut self, a: &Banded) -> Result<(), Singular> {
        assert!(self.lu.same_shape(a));
        self.lu.data.copy_from_slice(&a.data);
        let (n, kl, ku, ld) = (a.n, a.kl, a.ku, a.ldab);
        let kv = kl + ku;
        let data = &mut self.lu.data;
        // The fill-in rows must start at zero (callers may have left values there).
        for j in 0..n {
            for r in 0..kl {
                data[j * ld + r] = 0.0;
            }
        }
        let at = |i: usize, j: usize| j * ld + kv + i - j;
        let mut ju = 0usize;
        for j in 0..n {
            let km = kl.min(n - 1 - j);
            let mut jp = 0usize;
            let mut best = data[at(j, j)].abs();
            for r in 1..=km {
                let v = data[at(j + r, j)].abs();
                if v > best {
                    best = v;
                    jp = r;
                }
            }
            self.pivots[j] = j + jp;
            if best == 0.0 || !best.is_finite() {
                return Err(Singular { column: j });
            }
            ju = ju.max((j + ku + jp).min(n - 1));
            if jp != 0 {
                for c in j..=ju {
                    data.swap(at(j, c), at(j + jp, c));
                }
            }
            let inv = 1.0 / data[at(j, j)];
            for r in 1..=km {
                data[at(j + r, j)] *= inv;
            }
            for c in j + 1..=ju {
                let ujc = data[at(j, c)];
                if ujc == 0.0 {
                    continue;
                }
                for r in 1..=km {
                    let l = data[at(j + r, j)];
                    data[at(j + r, c)] -= l * ujc;
                }
            }
        }
        Ok(())
    }

    /// Solve `A x = b` in place with the factorisation.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let (n, kl, ku, ld) = (self.lu.n, self.lu.kl, self.lu.ku, self.lu.ldab);
        assert_eq!(b.len(), n);
        let kv = kl + ku;
        let data = &self.lu.data;
        let at = |i: usize, j: usize| j * ld + kv + i - j;
        if kl > 0 {
            for j in 0..n.saturating_sub(1) {
                let p = self.pivots[j];
                if p != j {
                    b.swap(p, j);
                }
                let bj = b[j];
                let lm = kl.min(n - 1 - j);
                for r in 1..=lm {
                    b[j + r] -= data[at(j + r, j)] * bj;
                }
            }
        }
        for j in (0..n).rev() {
            b[j] /= data[at(j, j)];
            let bj = b[j];
            for i in j.saturating_sub(kv)..j {
                b[i] -= data[at(i, j)] * bj;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::prelude::Solve;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    }

    #[test]
    fn lu_solve_matches_dense_faer_solve() {
        let mut seed = 7;
        for &(n, kl, ku) in &[(1, 0, 0), (5, 1, 1), (12, 3, 3), (30, 5, 5), (9, 2, 4)] {
            let mut a = Banded::zeros(n, kl, ku);
            for j in 0..n {
                for i in 0..n {
                    if a.in_band(i, j) {
                        // Small diagonal so that pivoting is exercised.
                        a.set(i, j, lcg(&mut seed) + if i == j { 0.01 } else { 0.0 });
                    }
                }
            }
            let b: Vec<f64> = (0..n).map(|_| lcg(&mut seed)).collect();
            let mut x = b.clone();
            let mut lu = BandedLu::new_for(&a);
            lu.factor(&a).unwrap();
            lu.solve_in_place(&mut x);
            let dense = a.to_dense();
            let rhs = faer::Mat::from_fn(n, 1, |i, _| b[i]);
            let reference = dense.partial_piv_lu().solve(&rhs);
            let scale = reference.norm_max().max(1.0);
            for i in 0..n {
                // Both are backward-stable solves of a well-conditioned random system:
                // agreement to a few hundred ulps of the solution's size.
                assert!(
                    (x[i] - reference[(i, 0)]).abs() <= 1e-10 * scale,
                    "n={n} i={i}: {} vs {}",
                    x[i],
                    reference[(i, 0)]
                );
            }
            // And the residual itself.
            let mut r = b.clone();
            a.mul_add(-1.0, &x, &mut r);
            assert!(r.iter().all(|v| v.abs() < 1e-11 * scale));
        }
    }

    #[test]
    fn singular_matrix_is_reported() {
        let mut a = Banded::zeros(3, 1, 1);
        a.set(0, 0, 1.0);
        a.set(1, 1, 1.0);
        let mut lu = BandedLu::new_for(&a);
        assert_eq!(lu.factor(&a), Err(Singular { column: 2 }));
    }
}
