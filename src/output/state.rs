//! `state.json`: a state `y = (q, p)` at time `t` together with the case that produced
//! it, enough to resume the integration later (checkpoint / restart).

use crate::config::Case;
use serde::{Deserialize, Serialize};
use std::io;
use std::path::Path;

/// A state of a run and its case (`state.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// The time of the state \[s\].
    pub t: f64,
    /// The state `y = (q, p)` at `t`.
    pub y: Vec<f64>,
    /// The case that produced it.
    pub case: Case,
}

impl State {
    /// Compact JSON; `read` gives back the same bits.
    pub fn write(&self, path: &Path) -> io::Result<()> {
        super::write_json(self, path, false)
    }

    /// Read a file written by [`Self::write`].
    pub fn read(path: &Path) -> io::Result<Self> {
        super::read_json(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::fixtures::string_case;

    #[test]
    fn round_trips_exactly() {
        let s = State {
            t: 0.1 + 0.2,
            y: vec![1.0 / 3.0, -2.5e-300, 0.0, 7e22],
            case: string_case(),
        };
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("state.json");
        s.write(&p).unwrap();
        let back = State::read(&p).unwrap();
        assert_eq!(back, s);
        assert_eq!(back.t.to_bits(), s.t.to_bits());
    }
}
