//! Banded matrices and their LU and `L D L^T` factorisations, for every global matrix of
//! the model and its Newton matrices (docs/model.md section 8.5).

/// A square banded matrix with `kl` sub- and `ku` super-diagonals. Every global matrix of
/// the model is banded because the unknowns are ordered node by node. Storage is LAPACK's
/// band layout (`dgbtrf`): column `j` holds rows `j - ku ..= j + kl` plus `kl` extra rows
/// on top for the fill-in of row interchanges, so a matrix can be factored in place of a
/// copy without reallocating. faer 0.24 has no banded factorisation; this
/// `O(n (kl + ku) kl)` kernel keeps the cost per step linear in the number of elements.
/// Dense copies (`to_dense`) are faer matrices, used to verify it.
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
    pub(crate) fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        let ldab = 2 * kl + ku + 1;
        Self {
            n,
            kl,
            ku,
            ldab,
            data: vec![0.0; ldab * n],
        }
    }

    /// Number of rows (and columns).
    pub fn n(&self) -> usize {
        self.n
    }
    /// Number of sub-diagonals.
    pub(crate) fn kl(&self) -> usize {
        self.kl
    }
    /// Number of super-diagonals.
    pub(crate) fn ku(&self) -> usize {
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
    pub(crate) fn in_band(&self, i: usize, j: usize) -> bool {
        i < self.n && j < self.n && i + self.ku >= j && j + self.kl >= i
    }

    /// Zero every entry in the band.
    pub fn set_zero(&mut self) {
        self.data.fill(0.0);
    }

    /// Entry `(i, j)` (zero outside the band).
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if self.in_band(i, j) {
            self.data[self.index(i, j)]
        } else {
            0.0
        }
    }

    /// Set entry `(i, j)`, which must lie inside the band.
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        let k = self.index(i, j);
        self.data[k] = v;
    }

    /// Add `v` to entry `(i, j)`, which must lie inside the band.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let k = self.index(i, j);
        self.data[k] += v;
    }

    /// `A[i0 + r][j0 + c] += b[3 c + r]` for a 3x3 block (column-major, as nalgebra stores
    /// it) inside the band: each column of the block is contiguous in the band storage.
    #[inline]
    pub(crate) fn add_block3(&mut self, i0: usize, j0: usize, b: &[f64]) {
        debug_assert!(self.in_band(i0, j0 + 2) && self.in_band(i0 + 2, j0));
        for (c, col) in b.chunks_exact(3).take(3).enumerate() {
            let k = self.index(i0, j0 + c);
            for (a, v) in self.data[k..k + 3].iter_mut().zip(col) {
                *a += v;
            }
        }
    }

    /// `y += alpha A x` (column by column: each column of the band is contiguous).
    pub(crate) fn mul_add(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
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
            let a = &self.data[col + lo - j..=col + hi - j];
            for (yi, aij) in y[lo..=hi].iter_mut().zip(a) {
                *yi += aij * ax;
            }
        }
    }

    /// `self = a A + b B + c C` for matrices of the same shape (the Newton combinations).
    pub(crate) fn assign_combination(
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

    /// Same size and bandwidths?
    pub(crate) fn same_shape(&self, other: &Banded) -> bool {
        self.n == other.n && self.kl == other.kl && self.ku == other.ku
    }

    /// Largest absolute entry (for scaling finite-difference checks).
    pub(crate) fn max_abs(&self) -> f64 {
        self.data.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    /// A dense faer copy, for verification and small problems.
    pub(crate) fn to_dense(&self) -> faer::Mat<f64> {
        faer::Mat::from_fn(self.n, self.n, |i, j| self.get(i, j))
    }
}

/// The matrix is singular: the pivot of this column is exactly zero (or, for
/// `BandedLdl`, not positive: the matrix is not positive definite).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("banded matrix is singular (zero pivot in column {column})")]
pub struct Singular {
    /// The column (0-based) whose pivot failed.
    pub column: usize,
}

/// An LU factorisation `P A = L U` of a banded matrix, reusable without allocation.
#[derive(Debug, Clone)]
pub(crate) struct BandedLu {
    lu: Banded,
    pivots: Vec<usize>,
    /// Upper bandwidth of `U`: `ku` plus the longest row interchange (at most `kl + ku`).
    /// Entries beyond it are exact zeros, which the back substitution skips.
    u_width: usize,
}

impl BandedLu {
    /// Workspace for matrices shaped like `template`.
    pub(crate) fn new_for(template: &Banded) -> Self {
        Self {
            lu: Banded::zeros(template.n, template.kl, template.ku),
            pivots: vec![0; template.n],
            u_width: template.kl + template.ku,
        }
    }

    /// Factor a copy of `a` (LAPACK `dgbtf2`: unblocked, partial pivoting).
    pub(crate) fn factor(&mut self, a: &Banded) -> Result<(), Singular> {
        assert!(self.lu.same_shape(a));
        self.lu.data.copy_from_slice(&a.data);
        let (n, kl, ku, ld) = (a.n, a.kl, a.ku, a.ldab);
        let kv = kl + ku;
        let data = &mut self.lu.data;
        // The fill-in rows must start at zero (callers may have left values there).
        for j in 0..n {
            data[j * ld..j * ld + kl].fill(0.0);
        }
        let at = |i: usize, j: usize| j * ld + kv + i - j;
        let mut ju = 0usize;
        let mut longest = 0usize;
        for j in 0..n {
            let km = kl.min(n - 1 - j);
            let diag = at(j, j);
            // Column j, rows j..=j+km, is contiguous.
            let mut jp = 0usize;
            let mut best = data[diag].abs();
            for (r, v) in data[diag + 1..=diag + km].iter().enumerate() {
                if v.abs() > best {
                    best = v.abs();
                    jp = r + 1;
                }
            }
            self.pivots[j] = j + jp;
            if best == 0.0 || !best.is_finite() {
                return Err(Singular { column: j });
            }
            ju = ju.max((j + ku + jp).min(n - 1));
            if jp != 0 {
                longest = longest.max(jp);
                for c in j..=ju {
                    data.swap(at(j, c), at(j + jp, c));
                }
            }
            let inv = 1.0 / data[diag];
            for v in &mut data[diag + 1..=diag + km] {
                *v *= inv;
            }
            for c in j + 1..=ju {
                let top = at(j, c);
                let ujc = data[top];
                if ujc == 0.0 {
                    continue;
                }
                // The multipliers (column j) lie before row j of column c in storage.
                let (head, tail) = data.split_at_mut(top + 1);
                let multipliers = &head[diag + 1..=diag + km];
                for (v, l) in tail[..km].iter_mut().zip(multipliers) {
                    *v -= l * ujc;
                }
            }
        }
        self.u_width = ku + longest;
        Ok(())
    }

    /// Solve `A x = b` in place with the factorisation.
    pub(crate) fn solve_in_place(&self, b: &mut [f64]) {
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
                let diag = at(j, j);
                for (bi, l) in b[j + 1..=j + lm]
                    .iter_mut()
                    .zip(&data[diag + 1..=diag + lm])
                {
                    *bi -= l * bj;
                }
            }
        }
        for j in (0..n).rev() {
            b[j] /= data[at(j, j)];
            let bj = b[j];
            let lo = j.saturating_sub(self.u_width);
            for (bi, u) in b[lo..j].iter_mut().zip(&data[at(lo, j)..at(j, j)]) {
                *bi -= u * bj;
            }
        }
    }
}

/// An `L D L^T` factorisation of a symmetric positive definite banded matrix (no pivoting:
/// none is needed, the factorisation of an SPD matrix is backward stable without it).
///
/// Half the work of [`BandedLu`] and no pivot search. Only the lower band of the matrix is
/// read. Rows are factored top to bottom, so a matrix that changes only in its last rows
/// and columns is refactored from the first changed row ([`Self::factor_from`]).
#[derive(Debug, Clone)]
pub(crate) struct BandedLdl {
    n: usize,
    b: usize,
    /// Row `i` holds `L[i][i-b..i]` at `l[i b..(i+1) b]` (entries left of column 0 are 0).
    l: Vec<f64>,
    /// `1 / D[i]`.
    dinv: Vec<f64>,
    /// Scratch for one row of `L D`.
    w: Vec<f64>,
}

impl BandedLdl {
    /// Workspace for symmetric matrices shaped like `template` (bandwidth `kl`).
    pub(crate) fn new_for(template: &Banded) -> Self {
        let (n, b) = (template.n, template.kl);
        Self {
            n,
            b,
            l: vec![0.0; n * b],
            dinv: vec![0.0; n],
            w: vec![0.0; b],
        }
    }

    /// Factor `a`.
    pub(crate) fn factor(&mut self, a: &Banded) -> Result<(), Singular> {
        self.factor_from(a, 0)
    }

    /// Factor rows `first..` of `a`, keeping rows `..first` of the last factorisation (valid
    /// when `a` agrees with the last factored matrix in its first `first` rows). A pivot that
    /// is not positive (or not finite) is reported as [`Singular`].
    pub(crate) fn factor_from(&mut self, a: &Banded, first: usize) -> Result<(), Singular> {
        assert!(a.n == self.n && a.kl == self.b && a.ku == self.b);
        // The model's bandwidths (1-D: 1, 2-D: 3, 3-D: 5) get kernels with a constant
        // bandwidth, whose short inner loops the compiler unrolls.
        match self.b {
            1 => self.factor_const::<1>(a, first),
            3 => self.factor_const::<3>(a, first),
            5 => self.factor_const::<5>(a, first),
            _ => (first..self.n).try_for_each(|i| self.factor_row(a, i)),
        }
    }

    /// Row `i` of `L` and `D` from rows `..i` (any bandwidth, and the first `b` rows).
    fn factor_row(&mut self, a: &Banded, i: usize) -> Result<(), Singular> {
        let b = self.b;
        let j0 = i.saturating_sub(b);
        // w[j - j0] = (L D)[i][j] = a[i][j] - sum_{j0 <= k < j} (L D)[i][k] L[j][k];
        // row j of `l` holds column k at position k + b - j.
        for j in j0..i {
            let m = j - j0;
            let lj = &self.l[j * b + b - m..(j + 1) * b];
            let mut s = a.data[a.index(i, j)];
            for (wk, ljk) in self.w[..m].iter().zip(lj) {
                s -= wk * ljk;
            }
            self.w[m] = s;
        }
        let mut d = a.data[a.index(i, i)];
        let m = i - j0;
        let li = &mut self.l[i * b..(i + 1) * b];
        li[..b - m].fill(0.0);
        for ((lij, wj), dj) in li[b - m..]
            .iter_mut()
            .zip(&self.w[..m])
            .zip(&self.dinv[j0..i])
        {
            *lij = wj * dj;
            d -= wj * *lij;
        }
        self.set_pivot(i, d)
    }

    fn set_pivot(&mut self, i: usize, d: f64) -> Result<(), Singular> {
        if !(d > 0.0 && d.is_finite()) {
            return Err(Singular { column: i });
        }
        self.dinv[i] = 1.0 / d;
        Ok(())
    }

    /// [`Self::factor_row`] with the bandwidth `B` a constant (rows `B..` are full).
    fn factor_const<const B: usize>(&mut self, a: &Banded, first: usize) -> Result<(), Singular> {
        for i in first..B.min(self.n) {
            self.factor_row(a, i)?;
        }
        for i in first.max(B)..self.n {
            let j0 = i - B;
            let mut w = [0.0; B];
            for m in 0..B {
                let j = j0 + m;
                let lj: &[f64; B] = self.l[j * B..(j + 1) * B].try_into().unwrap();
                let mut s = a.data[a.index(i, j)];
                for k in 0..m {
                    s -= w[k] * lj[k + B - m];
                }
                w[m] = s;
            }
            let mut d = a.data[a.index(i, i)];
            let dinv: &[f64; B] = self.dinv[j0..i].try_into().unwrap();
            let li: &mut [f64; B] = (&mut self.l[i * B..(i + 1) * B]).try_into().unwrap();
            for m in 0..B {
                li[m] = w[m] * dinv[m];
                d -= w[m] * li[m];
            }
            self.set_pivot(i, d)?;
        }
        Ok(())
    }

    /// Solve `A x = b` in place with the factorisation.
    pub(crate) fn solve_in_place(&self, x: &mut [f64]) {
        assert_eq!(x.len(), self.n);
        match self.b {
            1 => self.solve_const::<1>(x),
            3 => self.solve_const::<3>(x),
            5 => self.solve_const::<5>(x),
            _ => self.solve_const::<0>(x),
        }
    }

    /// Forward, diagonal and backward substitution. Rows `B..` use the constant bandwidth
    /// `B`; the others (all rows when `B = 0`) the general one.
    fn solve_const<const B: usize>(&self, x: &mut [f64]) {
        let (n, b) = (self.n, self.b);
        let head = if B == 0 { n } else { B.min(n) };
        for i in 0..head {
            let j0 = i.saturating_sub(b);
            let li = &self.l[i * b + b - (i - j0)..(i + 1) * b];
            let s: f64 = x[j0..i].iter().zip(li).fold(0.0, |s, (xj, l)| s + xj * l);
            x[i] -= s;
        }
        for i in head..n {
            let li: &[f64; B] = self.l[i * B..(i + 1) * B].try_into().unwrap();
            let xs: &[f64; B] = x[i - B..i].try_into().unwrap();
            let mut s = 0.0;
            for k in 0..B {
                s += xs[k] * li[k];
            }
            x[i] -= s;
        }
        for (xi, d) in x.iter_mut().zip(&self.dinv) {
            *xi *= d;
        }
        for i in (head..n).rev() {
            let li: &[f64; B] = self.l[i * B..(i + 1) * B].try_into().unwrap();
            let xi = x[i];
            let xs: &mut [f64; B] = (&mut x[i - B..i]).try_into().unwrap();
            for k in 0..B {
                xs[k] -= li[k] * xi;
            }
        }
        for i in (0..head).rev() {
            let j0 = i.saturating_sub(b);
            let li = &self.l[i * b + b - (i - j0)..(i + 1) * b];
            let xi = x[i];
            for (xj, l) in x[j0..i].iter_mut().zip(li) {
                *xj -= l * xi;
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

    /// A random symmetric positive definite banded matrix (diagonally dominant).
    fn spd(n: usize, b: usize, seed: &mut u64) -> Banded {
        let mut a = Banded::zeros(n, b, b);
        for i in 0..n {
            for j in i.saturating_sub(b)..i {
                let v = lcg(seed);
                a.set(i, j, v);
                a.set(j, i, v);
            }
        }
        for i in 0..n {
            a.set(i, i, 2.0 * b as f64 + 0.1 + lcg(seed).abs());
        }
        a
    }

    #[test]
    fn ldl_solve_matches_lu_solve_and_refactors_its_last_rows() {
        let mut seed = 11;
        for &(n, b) in &[(1, 0), (4, 0), (5, 1), (12, 3), (30, 5), (7, 6)] {
            let mut a = spd(n, b, &mut seed);
            let rhs: Vec<f64> = (0..n).map(|_| lcg(&mut seed)).collect();
            let solve_both = |a: &Banded, ldl: &BandedLdl| {
                let mut x = rhs.clone();
                ldl.solve_in_place(&mut x);
                let mut lu = BandedLu::new_for(a);
                lu.factor(a).unwrap();
                let mut y = rhs.clone();
                lu.solve_in_place(&mut y);
                // Both backward stable on a matrix of condition number < 10: a few ulps.
                for (u, v) in x.iter().zip(&y) {
                    assert!((u - v).abs() < 1e-13, "n={n} b={b}: {u} vs {v}");
                }
            };
            let mut ldl = BandedLdl::new_for(&a);
            ldl.factor(&a).unwrap();
            solve_both(&a, &ldl);
            // Change the last two diagonal entries and refactor from there only.
            let first = n.saturating_sub(2);
            for i in first..n {
                a.add(i, i, 3.0);
            }
            ldl.factor_from(&a, first).unwrap();
            solve_both(&a, &ldl);
        }
    }

    #[test]
    fn ldl_refuses_an_indefinite_matrix() {
        let mut a = Banded::zeros(3, 1, 1);
        a.set(0, 0, 1.0);
        a.set(1, 1, 1.0);
        a.set(1, 0, 2.0);
        a.set(0, 1, 2.0);
        a.set(2, 2, 1.0);
        let mut ldl = BandedLdl::new_for(&a);
        assert_eq!(ldl.factor(&a), Err(Singular { column: 1 }));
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
