//! The numbering of the unknowns, node by node with the constrained components left out, so that
//! every global matrix is banded (docs/model.md sections 4.3 and 18.1).

use crate::config::{Dimension, EndCondition};

/// Where each nodal component lives in `q` (`None` where it is constrained or not modelled).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    elements: usize,
    /// `index[node][c]`, nodes `0..=elements`, components `c` = 0 (u), 1 (v), 2 (w).
    index: Vec<[Option<usize>; 3]>,
    half_bandwidth: usize,
    /// `(node, component)` of each unknown: the inverse of `index`.
    owner: Vec<(usize, usize)>,
    /// `Some(i)` where all three components of the node are unknowns `i, i+1, i+2` (every
    /// inner node in 3-D): the fast path of [`Self::nodal`] and [`Self::store`].
    full: Vec<Option<usize>>,
    /// The lower end is anchored: its prescribed displacement follows `q` in a lifted vector.
    anchored: bool,
    /// A tension-controlled winch: the length `l` is the last unknown of `q`
    /// ([`Self::winch_index`]).
    winch: bool,
    /// A passive heave compensator: its stroke `s` is the last unknown of `q`
    /// ([`Self::compensator_index`]).
    compensator: bool,
    /// A PI-controlled winch: its integral `I` is the rate of one more unknown, after the
    /// length ([`Self::controller_index`]).
    controller: bool,
}

impl Layout {
    /// The numbering for `elements` elements of the given dimension and lower end.
    pub(crate) fn new(elements: usize, dimension: Dimension, end: EndCondition) -> Self {
        let comps = dimension.components();
        let mut index = vec![[None; 3]; elements + 1];
        let mut owner = Vec::new();
        for (node, slots) in index.iter_mut().enumerate().skip(1) {
            for &c in comps {
                if node < elements || end.is_free(c) {
                    slots[c] = Some(owner.len());
                    owner.push((node, c));
                }
            }
        }
        let mut half_bandwidth = 0;
        for e in 0..elements {
            for a in index[e].iter().chain(&index[e + 1]).flatten() {
                for b in index[e].iter().chain(&index[e + 1]).flatten() {
                    half_bandwidth = half_bandwidth.max(usize::abs_diff(*a, *b));
                }
            }
        }
        let full = index
            .iter()
            .map(|ix| match *ix {
                [Some(a), Some(b), Some(c)] if b == a + 1 && c == a + 2 => Some(a),
                _ => None,
            })
            .collect();
        Self {
            elements,
            index,
            half_bandwidth,
            owner,
            full,
            anchored: end == EndCondition::Anchored,
            winch: false,
            compensator: false,
            controller: false,
        }
    }

    /// The same numbering with the winch's length `l` after the cable's unknowns (a
    /// tension-controlled winch; never with an anchored end).
    pub(crate) fn with_winch(mut self) -> Self {
        assert!(!self.anchored, "a winch's length with an anchored end");
        self.winch = true;
        self
    }

    /// The same numbering with the compensator's stroke `s` after every other unknown.
    pub(crate) fn with_compensator(mut self) -> Self {
        self.compensator = true;
        self
    }

    /// The index of the compensator's stroke `s` in `q` (its rate `s'` in `p`), if there
    /// is one.
    pub(crate) fn compensator_index(&self) -> Option<usize> {
        self.compensator
            .then_some(self.owner.len() + usize::from(self.winch) + usize::from(self.controller))
    }

    /// The same numbering with the PI controller's unknown after the winch's length (its
    /// rate in `p` is the integral `I`; its displacement in `q`, `Int I dt`, enters no law).
    pub(crate) fn with_controller(mut self) -> Self {
        assert!(self.winch, "a controller without a winch");
        self.controller = true;
        self
    }

    /// The index of the winch's length `l` in `q` (its rate `l'` in `p`), if it is an
    /// unknown.
    pub(crate) fn winch_index(&self) -> Option<usize> {
        self.winch.then_some(self.owner.len())
    }

    /// The index of the PI controller's unknown (its rate in `p` the integral `I` [N]), if
    /// there is one: the last.
    pub(crate) fn controller_index(&self) -> Option<usize> {
        self.controller.then_some(self.owner.len() + 1)
    }

    /// Number of the cable's unknowns (`nq` without the winch's length, the controller or the stroke).
    pub(crate) fn cable_nq(&self) -> usize {
        self.owner.len()
    }

    /// Number of elements.
    pub(crate) fn elements(&self) -> usize {
        self.elements
    }
    /// Number of unknowns in `q`.
    pub(crate) fn nq(&self) -> usize {
        self.owner.len()
            + usize::from(self.winch)
            + usize::from(self.controller)
            + usize::from(self.compensator)
    }
    /// Length of the displacement part of a lifted vector: `nq`, plus the anchored end
    /// node's three prescribed components.
    pub(crate) fn lifted_nq(&self) -> usize {
        self.nq() + if self.anchored { 3 } else { 0 }
    }
    /// Is the lower end anchored (its displacement prescribed)?
    pub(crate) fn anchored(&self) -> bool {
        self.anchored
    }
    /// Half-bandwidth of the global matrices.
    pub(crate) fn half_bandwidth(&self) -> usize {
        self.half_bandwidth
    }

    /// Index in `q` of component `c` of `node`.
    #[inline]
    pub(crate) fn dof(&self, node: usize, c: usize) -> Option<usize> {
        self.index[node][c]
    }

    /// Nodal displacement vector (zeros where constrained; an anchored end node's from the
    /// lifted part of `q`, which must then be a lifted vector).
    /// Stores and scatters see no index for that node, so its rows are never written.
    #[inline]
    pub(crate) fn nodal(&self, q: &[f64], node: usize) -> [f64; 3] {
        if let Some(i) = self.full[node] {
            return [q[i], q[i + 1], q[i + 2]];
        }
        if self.anchored && node == self.elements {
            let i = self.owner.len();
            return [q[i], q[i + 1], q[i + 2]];
        }
        let mut v = [0.0; 3];
        for (vc, ix) in v.iter_mut().zip(&self.index[node]) {
            if let Some(i) = ix {
                *vc = q[*i];
            }
        }
        v
    }

    /// Write the free components of `v` into `out` at `node` (the inverse of `nodal`).
    #[inline]
    pub(crate) fn store(&self, out: &mut [f64], node: usize, v: &[f64; 3]) {
        if let Some(i) = self.full[node] {
            out[i..i + 3].copy_from_slice(v);
            return;
        }
        for (vc, ix) in v.iter().zip(&self.index[node]) {
            if let Some(i) = ix {
                out[*i] = *vc;
            }
        }
    }

    /// The first unknown of `node` if all three of its components are unknowns, in order.
    #[inline]
    pub(crate) fn full_node(&self, node: usize) -> Option<usize> {
        self.full[node]
    }

    /// `(node, component)` of the cable's unknown `i` (`i < cable_nq`).
    pub(crate) fn locate(&self, i: usize) -> (usize, usize) {
        self.owner[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_and_bandwidths() {
        let l = Layout::new(4, Dimension::One, EndCondition::Fixed);
        assert_eq!((l.nq(), l.half_bandwidth()), (3, 1));
        let l = Layout::new(4, Dimension::Two, EndCondition::Guided);
        assert_eq!((l.nq(), l.half_bandwidth()), (7, 3));
        let l = Layout::new(4, Dimension::Three, EndCondition::Free);
        assert_eq!((l.nq(), l.half_bandwidth()), (12, 5));
        assert_eq!(l.locate(11), (4, 2));
        let l = Layout::new(4, Dimension::One, EndCondition::Guided);
        assert_eq!(l.nq(), 3);
    }
}
