//! The typed columns of `probes.csv` and `shape.csv`: what each one measures, where,
//! and in which unit. The writer builds the list from the case, the readers (plots,
//! comparisons) recover it from the header; the column name is derived from the
//! channel in one place ([`Channel::name`]) and parsed back in one place
//! ([`Channel::parse`]).

use crate::config::Probe;
use serde::{Deserialize, Serialize};

/// Displacement components `(u, v, w)` and body axes `(x, y, z)`, in that order.
pub const COMPONENTS: [&str; 3] = ["u", "v", "w"];
pub const AXES: [&str; 3] = ["x", "y", "z"];

/// The label of the drum point in tension columns (`N@0`).
pub const DRUM: &str = "0";
/// The label of the lower end in body columns (`x@end`).
pub const END: &str = "end";

/// A point along the cable: a probe (its label as written, its `x/l`).
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub label: String,
    pub xi: f64,
}

impl Point {
    fn drum() -> Self {
        Point {
            label: DRUM.into(),
            xi: 0.0,
        }
    }

    /// A point from a column label; probe labels are numbers `x/l` as written.
    fn from_label(label: &str) -> Self {
        Point {
            label: label.to_string(),
            xi: label.parse().unwrap_or(f64::NAN),
        }
    }
}

impl From<&Probe> for Point {
    fn from(p: &Probe) -> Self {
        Point {
            label: p.label.clone(),
            xi: p.xi,
        }
    }
}

/// One column of `probes.csv`.
#[derive(Debug, Clone, PartialEq)]
pub enum Channel {
    /// `t` [s].
    Time,
    /// `l`, the cable length [m].
    Length,
    /// `energy`, kinetic plus strain [J].
    Energy,
    /// `u@P`, `v@P`, `w@P`: dynamic displacement component (0 = u, axial) at probe `P` [m].
    Displacement { component: usize, at: Point },
    /// `N@P`: total tension `H + k eps` at probe `P` (`N@0`: at the drum) [N].
    Tension { at: Point },
    /// `x@end` (depth below the drum), `y@end`, `z@end` (horizontal offsets): the
    /// position of the lower end [m].
    EndPosition { axis: usize },
    /// `speed@end`: the speed of the lower end [m/s].
    EndSpeed,
    /// `slack`: 1 if some part of the cable is slack, else 0 (the tension-only law).
    Slack,
    /// A column this version does not know (kept when reading).
    Other(String),
}

impl Channel {
    pub fn name(&self) -> String {
        match self {
            Channel::Time => "t".into(),
            Channel::Length => "l".into(),
            Channel::Energy => "energy".into(),
            Channel::Displacement { component, at } => {
                format!("{}@{}", COMPONENTS[*component], at.label)
            }
            Channel::Tension { at } => format!("N@{}", at.label),
            Channel::EndPosition { axis } => format!("{}@{END}", AXES[*axis]),
            Channel::EndSpeed => format!("speed@{END}"),
            Channel::Slack => "slack".into(),
            Channel::Other(name) => name.clone(),
        }
    }

    /// The channel a column name denotes (the inverse of [`Channel::name`]).
    pub fn parse(name: &str) -> Channel {
        match name {
            "t" => return Channel::Time,
            "l" => return Channel::Length,
            "energy" => return Channel::Energy,
            "slack" => return Channel::Slack,
            _ => {}
        }
        let Some((quantity, label)) = name.split_once('@') else {
            return Channel::Other(name.to_string());
        };
        if label == END {
            if let Some(axis) = AXES.iter().position(|a| *a == quantity) {
                return Channel::EndPosition { axis };
            }
            if quantity == "speed" {
                return Channel::EndSpeed;
            }
        }
        let at = Point::from_label(label);
        if let Some(component) = COMPONENTS.iter().position(|c| *c == quantity) {
            return Channel::Displacement { component, at };
        }
        if quantity == "N" {
            return Channel::Tension { at };
        }
        Channel::Other(name.to_string())
    }

    /// SI unit.
    pub fn unit(&self) -> &'static str {
        match self {
            Channel::Time => "s",
            Channel::Length | Channel::Displacement { .. } | Channel::EndPosition { .. } => "m",
            Channel::Energy => "J",
            Channel::Tension { .. } => "N",
            Channel::EndSpeed => "m/s",
            Channel::Slack => "1",
            Channel::Other(_) => "",
        }
    }

    pub fn is_displacement(&self) -> bool {
        matches!(self, Channel::Displacement { .. })
    }
}

/// The columns of `probes.csv` for a case's probes, in file order: `t, l, energy`, the
/// displacement triple of every probe (the original columns, unchanged), then the
/// tension at the drum and at every probe, then the lower end's position and speed, and
/// whether some part of the cable is slack.
pub fn probe_columns(probes: &[Probe]) -> Vec<Channel> {
    let mut cols = vec![Channel::Time, Channel::Length, Channel::Energy];
    for p in probes {
        for component in 0..3 {
            cols.push(Channel::Displacement {
                component,
                at: p.into(),
            });
        }
    }
    cols.push(Channel::Tension { at: Point::drum() });
    for p in probes.iter().filter(|p| p.label != DRUM) {
        cols.push(Channel::Tension { at: p.into() });
    }
    for axis in 0..3 {
        cols.push(Channel::EndPosition { axis });
    }
    cols.push(Channel::EndSpeed);
    cols.push(Channel::Slack);
    cols
}

/// A column name with its unit, as listed in `summary.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ColumnUnit {
    pub name: String,
    pub unit: String,
}

impl ColumnUnit {
    pub fn new(name: &str, unit: &str) -> Self {
        ColumnUnit {
            name: name.into(),
            unit: unit.into(),
        }
    }
}

impl From<&Channel> for ColumnUnit {
    fn from(c: &Channel) -> Self {
        ColumnUnit::new(&c.name(), c.unit())
    }
}

/// The columns of `shape.csv` (long format: one row per node and snapshot).
pub const SHAPE_COLUMNS: [(&str, &str); 7] = [
    ("t", "s"),
    ("node", "1"),
    ("xi", "1"),
    ("x", "m"),
    ("y", "m"),
    ("z", "m"),
    ("tension", "N"),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back_to_the_same_channel() {
        let probes = [("0.5", 0.5), ("1", 1.0), ("0", 0.0)].map(|(l, xi)| Probe {
            label: l.into(),
            xi,
        });
        let cols = probe_columns(&probes);
        let names: Vec<String> = cols.iter().map(Channel::name).collect();
        assert_eq!(
            names.join(","),
            "t,l,energy,u@0.5,v@0.5,w@0.5,u@1,v@1,w@1,u@0,v@0,w@0,\
             N@0,N@0.5,N@1,x@end,y@end,z@end,speed@end,slack"
        );
        for c in &cols {
            assert_eq!(&Channel::parse(&c.name()), c, "{}", c.name());
        }
        assert_eq!(Channel::parse("foo"), Channel::Other("foo".into()));
        assert_eq!(Channel::parse("q@end"), Channel::Other("q@end".into()));
        assert_eq!(Channel::parse("N@0").unit(), "N");
        assert_eq!(Channel::parse("speed@end").unit(), "m/s");
    }
}
