//! A state `y = (q, p)` carried from one uniform mesh of `xi = x / l` to another: bisection
//! exact, merging by nodal interpolation (docs/long-payouts.md; docs/model.md section 14).

use crate::model::layout::Layout;

/// `y` on `from` carried onto `to`, where one mesh has twice the elements of the other
/// (either way) and both have the same dimension and end condition.
///
/// # Panics
/// If the meshes are not in a ratio of two, or `y` is not a state of `from`.
pub(crate) fn transfer(from: &Layout, to: &Layout, y: &[f64]) -> Vec<f64> {
    let (nf, nt) = (from.elements(), to.elements());
    assert_eq!(y.len(), 2 * from.nq(), "a state of the mesh it comes from");
    let mut out = vec![0.0; 2 * to.nq()];
    let (q, p) = y.split_at(from.nq());
    let (tq, tp) = out.split_at_mut(to.nq());
    if nt == 2 * nf {
        bisect(from, to, q, tq);
        bisect(from, to, p, tp);
    } else if nf == 2 * nt {
        merge(from, to, q, tq);
        merge(from, to, p, tp);
    } else {
        panic!("a mesh of {nf} elements is not carried onto one of {nt}");
    }
    out
}

/// Fine node `2k` is coarse node `k`; fine node `2k + 1` is the mean of coarse `k, k + 1`
/// (`v` and `out` hold one nodal field: `q`, `p` or an acceleration).
pub(crate) fn bisect(coarse: &Layout, fine: &Layout, v: &[f64], out: &mut [f64]) {
    for k in 0..coarse.elements() {
        let a = coarse.nodal(v, k);
        let b = coarse.nodal(v, k + 1);
        fine.store(out, 2 * k, &a);
        fine.store(out, 2 * k + 1, &[0, 1, 2].map(|c| 0.5 * (a[c] + b[c])));
    }
    let n = coarse.elements();
    fine.store(out, 2 * n, &coarse.nodal(v, n));
}

/// Coarse node `k` is fine node `2k`.
fn merge(fine: &Layout, coarse: &Layout, v: &[f64], out: &mut [f64]) {
    for k in 0..=coarse.elements() {
        coarse.store(out, k, &fine.nodal(v, 2 * k));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{Dimension, EndCondition};

    #[test]
    fn bisecting_then_merging_gives_the_state_back_bit_for_bit() {
        for end in [
            EndCondition::Fixed,
            EndCondition::Free,
            EndCondition::Guided,
        ] {
            let coarse = Layout::new(5, Dimension::Three, end);
            let fine = Layout::new(10, Dimension::Three, end);
            let y: Vec<f64> = (0..2 * coarse.nq()).map(|i| (i as f64).sin()).collect();
            let yf = transfer(&coarse, &fine, &y);
            assert_eq!(yf.len(), 2 * fine.nq());
            // Midpoints are means of their neighbours, in q and in p.
            let (qf, pf) = yf.split_at(fine.nq());
            let (q, p) = y.split_at(coarse.nq());
            for (v, vf) in [(q, qf), (p, pf)] {
                let m = fine.nodal(vf, 3);
                let (a, b) = (coarse.nodal(v, 1), coarse.nodal(v, 2));
                assert_eq!(m, [0, 1, 2].map(|c| 0.5 * (a[c] + b[c])));
            }
            assert_eq!(transfer(&fine, &coarse, &yf), y);
        }
    }
}
