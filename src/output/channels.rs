//! The typed columns of `probes.csv` and `shape.csv` (what, where, which unit): built from the case
//! by the writer, recovered from the header by the readers, named and parsed in one place each.

use crate::config::Probe;
use serde::{Deserialize, Serialize};

/// Displacement components `(u, v, w)` and body axes `(x, y, z)`, in that order.
pub(crate) const COMPONENTS: [&str; 3] = ["u", "v", "w"];
/// Axis names `(x, y, z)`: x down, y and z horizontal.
pub(crate) const AXES: [&str; 3] = ["x", "y", "z"];

/// The label of the drum point in tension columns (`N@0`).
pub(crate) const DRUM: &str = "0";
/// The label of the lower end in body columns (`x@end`).
pub(crate) const END: &str = "end";
/// The label of the sheave in its displacement columns (`x@sheave`).
pub(crate) const SHEAVE: &str = "sheave";
/// The label of the anchor in its columns (`N@anchor`).
pub(crate) const ANCHOR: &str = "anchor";
/// The label of the touchdown point in its columns (`x@touchdown`).
pub(crate) const TOUCHDOWN: &str = "touchdown";

/// The columns of a tension-controlled winch (docs/model.md section 19): `l'`, `l''`, the
/// rope's torque on the drum `r N(0)` and the power it delivers to the drum `N(0) l'`
/// (positive while paying out), with their units.
pub(crate) const WINCH: [(&str, &str); 4] = [
    ("dl", "m/s"),
    ("ddl", "m/s^2"),
    ("torque@drum", "N m"),
    ("power@drum", "W"),
];

/// The columns of a passive heave compensator (`[vessel.compensator]`): its stroke `s`
/// (x down, 0 at mid-stroke) and its rate `s'`, with their units.
pub(crate) const COMPENSATOR: [(&str, &str); 2] =
    [("s@compensator", "m"), ("ds@compensator", "m/s")];

/// A point along the cable: a probe (its label as written, its `x/l`).
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// The label as written in the case (the drum: `0`).
    pub label: String,
    /// Position as a fraction `x / l(t)` in `[0, 1]`.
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
    /// `t` \[s\].
    Time,
    /// `l`, the cable length \[m\].
    Length,
    /// `energy`, kinetic plus strain \[J\].
    Energy,
    /// `u@P`, `v@P`, `w@P`: dynamic displacement component (0 = u, axial) at probe `P` \[m\].
    Displacement {
        /// 0 = u, 1 = v, 2 = w.
        component: usize,
        /// The probe.
        at: Point,
    },
    /// `N@P`: total tension `H + k eps` at probe `P` (`N@0`: at the drum) \[N\].
    Tension {
        /// The probe (or the drum).
        at: Point,
    },
    /// `x@end` (depth below the drum), `y@end`, `z@end` (horizontal offsets): the
    /// position of the lower end \[m\].
    EndPosition {
        /// 0 = x, 1 = y, 2 = z.
        axis: usize,
    },
    /// `speed@end`: the speed of the lower end [m/s].
    EndSpeed,
    /// `x@sheave`, `y@sheave`, `z@sheave`: the sheave's earth-fixed displacement from its
    /// mean position \[m\] (written when the sheave moves).
    SheavePosition {
        /// 0 = x, 1 = y, 2 = z.
        axis: usize,
    },
    /// `slack`: 1 if some part of the cable is slack, else 0 (the tension-only law).
    Slack,
    /// `contact@end`: the seabed's normal force on the end node (the body and the cable lumped
    /// there) \[N\] (with `[seabed]`).
    EndContact,
    /// `N@anchor`: the tension at the anchor \[N\] (an anchored line; the same as `N@1`).
    AnchorTension,
    /// `angle@anchor`: the uplift angle of the line leaving the anchor, above the
    /// horizontal \[deg\] (an anchored line).
    AnchorAngle,
    /// `s@touchdown`: the arc length of the line from the anchor to its touchdown point,
    /// where it leaves the seabed \[m\] (anchored, with `[seabed]`).
    TouchdownArc,
    /// `x@touchdown`, `y@touchdown`, `z@touchdown`: the touchdown point, earth-fixed \[m\].
    TouchdownPosition {
        /// 0 = x, 1 = y, 2 = z.
        axis: usize,
    },
    /// `laid`: the length of line lying on the seabed \[m\] (anchored, with `[seabed]`).
    Laid,
    /// `dl`, `ddl`, `torque@drum`, `power@drum`: a tension-controlled winch's
    /// quantities (`WINCH`).
    Winch {
        /// The index in `WINCH`.
        quantity: usize,
    },
    /// `s@compensator`, `ds@compensator`: a passive heave compensator's stroke and its
    /// rate (`COMPENSATOR`).
    Compensator {
        /// The index in `COMPENSATOR`.
        quantity: usize,
    },
    /// A column this version does not know (kept when reading).
    Other(String),
}

impl Channel {
    /// The column's name in the header (`u@0.5`, `N@0`, ...).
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
            Channel::SheavePosition { axis } => format!("{}@{SHEAVE}", AXES[*axis]),
            Channel::Slack => "slack".into(),
            Channel::EndContact => format!("contact@{END}"),
            Channel::AnchorTension => format!("N@{ANCHOR}"),
            Channel::AnchorAngle => format!("angle@{ANCHOR}"),
            Channel::TouchdownArc => format!("s@{TOUCHDOWN}"),
            Channel::TouchdownPosition { axis } => format!("{}@{TOUCHDOWN}", AXES[*axis]),
            Channel::Laid => "laid".into(),
            Channel::Winch { quantity } => WINCH[*quantity].0.into(),
            Channel::Compensator { quantity } => COMPENSATOR[*quantity].0.into(),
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
            "laid" => return Channel::Laid,
            _ => {}
        }
        if let Some(quantity) = WINCH.iter().position(|(n, _)| *n == name) {
            return Channel::Winch { quantity };
        }
        if let Some(quantity) = COMPENSATOR.iter().position(|(n, _)| *n == name) {
            return Channel::Compensator { quantity };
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
            if quantity == "contact" {
                return Channel::EndContact;
            }
        }
        match (quantity, label) {
            ("N", ANCHOR) => return Channel::AnchorTension,
            ("angle", ANCHOR) => return Channel::AnchorAngle,
            ("s", TOUCHDOWN) => return Channel::TouchdownArc,
            _ => {}
        }
        if label == TOUCHDOWN {
            if let Some(axis) = AXES.iter().position(|a| *a == quantity) {
                return Channel::TouchdownPosition { axis };
            }
        }
        if label == SHEAVE {
            if let Some(axis) = AXES.iter().position(|a| *a == quantity) {
                return Channel::SheavePosition { axis };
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
    pub(crate) fn unit(&self) -> &'static str {
        match self {
            Channel::Time => "s",
            Channel::Length
            | Channel::Displacement { .. }
            | Channel::EndPosition { .. }
            | Channel::SheavePosition { .. }
            | Channel::TouchdownArc
            | Channel::TouchdownPosition { .. }
            | Channel::Laid => "m",
            Channel::AnchorAngle => "deg",
            Channel::Energy => "J",
            Channel::Tension { .. } | Channel::EndContact | Channel::AnchorTension => "N",
            Channel::EndSpeed => "m/s",
            Channel::Slack => "1",
            Channel::Winch { quantity } => WINCH[*quantity].1,
            Channel::Compensator { quantity } => COMPENSATOR[*quantity].1,
            Channel::Other(_) => "",
        }
    }

    /// Is this a displacement column (`u@P`, `v@P`, `w@P`)?
    pub(crate) fn is_displacement(&self) -> bool {
        matches!(self, Channel::Displacement { .. })
    }
}

/// Which optional column groups a run's `probes.csv` has.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Extras {
    /// A seabed: the end's contact force (and an anchored line's touchdown).
    pub seabed: bool,
    /// A moving sheave: its displacement.
    pub sheave: bool,
    /// An anchored lower end: the anchor's tension and uplift angle.
    pub anchored: bool,
    /// A tension-controlled winch: its [`WINCH`] columns.
    pub winch: bool,
    /// A passive heave compensator: its [`COMPENSATOR`] columns.
    pub compensator: bool,
}

impl Extras {
    /// The groups `physics` has.
    pub fn of(physics: &dyn super::physics::Physics) -> Self {
        Extras {
            seabed: physics.has_seabed(),
            sheave: physics.sheave_moves(),
            anchored: physics.anchored(),
            winch: physics.has_winch(),
            compensator: physics.has_compensator(),
        }
    }
}

/// The columns of `probes.csv` for a case's probes, in file order: `t, l, energy`, the
/// displacement triple of every probe (the original columns, unchanged), then the
/// tension at the drum and at every probe, then the lower end's position and speed, and
/// whether some part of the cable is slack, with a seabed the normal force on the end
/// body, for an `anchored` line the anchor's tension and uplift angle (and with a seabed
/// the touchdown point and the length laid on it), when the `sheave` moves its
/// displacement, and with a tension-controlled `winch` its [`WINCH`] columns.
pub(crate) fn probe_columns(probes: &[Probe], extras: Extras) -> Vec<Channel> {
    let Extras {
        seabed,
        sheave,
        anchored,
        winch,
        compensator,
    } = extras;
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
    if seabed {
        cols.push(Channel::EndContact);
    }
    if anchored {
        cols.extend([Channel::AnchorTension, Channel::AnchorAngle]);
        if seabed {
            cols.push(Channel::TouchdownArc);
            cols.extend((0..3).map(|axis| Channel::TouchdownPosition { axis }));
            cols.push(Channel::Laid);
        }
    }
    if sheave {
        cols.extend((0..3).map(|axis| Channel::SheavePosition { axis }));
    }
    if winch {
        cols.extend((0..WINCH.len()).map(|quantity| Channel::Winch { quantity }));
    }
    if compensator {
        cols.extend((0..COMPENSATOR.len()).map(|quantity| Channel::Compensator { quantity }));
    }
    cols
}

/// A column name with its unit, as listed in `summary.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ColumnUnit {
    /// The column's name.
    pub name: String,
    /// Its unit (`m`, `N`, ...; `1`: dimensionless).
    pub unit: String,
}

impl ColumnUnit {
    /// The pair `name`, `unit`.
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
pub(crate) const SHAPE_COLUMNS: [(&str, &str); 7] = [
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
        let all = |seabed, sheave, anchored, winch| Extras {
            seabed,
            sheave,
            anchored,
            winch,
            compensator: false,
        };
        let cols = probe_columns(
            &probes,
            Extras {
                compensator: true,
                ..all(true, true, false, true)
            },
        );
        // The compensator's two columns are the last.
        let without = cols.len() - 2;
        let names: Vec<String> = cols.iter().map(Channel::name).collect();
        assert_eq!(
            names.join(","),
            "t,l,energy,u@0.5,v@0.5,w@0.5,u@1,v@1,w@1,u@0,v@0,w@0,\
             N@0,N@0.5,N@1,x@end,y@end,z@end,speed@end,slack,contact@end,x@sheave,y@sheave,z@sheave,\
             dl,ddl,torque@drum,power@drum,s@compensator,ds@compensator"
        );
        assert_eq!(
            probe_columns(&probes, all(false, true, false, true)).len(),
            without - 1
        );
        assert_eq!(
            probe_columns(&probes, all(true, false, false, true)).len(),
            without - 3
        );
        assert_eq!(
            probe_columns(&probes, all(true, true, false, false)).len(),
            without - 4
        );
        let anchored = probe_columns(&probes, all(true, false, true, false));
        let base = without - 3 - 4;
        let names: Vec<String> = anchored[base..].iter().map(Channel::name).collect();
        assert_eq!(
            names.join(","),
            "N@anchor,angle@anchor,s@touchdown,x@touchdown,y@touchdown,z@touchdown,laid"
        );
        assert_eq!(
            probe_columns(&probes, all(false, false, true, false)).len(),
            base - 1 + 2
        );
        assert_eq!(Channel::parse("power@drum").unit(), "W");
        for c in anchored.iter().chain(&cols) {
            assert_eq!(&Channel::parse(&c.name()), c, "{}", c.name());
        }
        assert_eq!(Channel::parse("foo"), Channel::Other("foo".into()));
        assert_eq!(Channel::parse("q@end"), Channel::Other("q@end".into()));
        assert_eq!(Channel::parse("N@0").unit(), "N");
        assert_eq!(Channel::parse("speed@end").unit(), "m/s");
        assert_eq!(Channel::parse("contact@end").unit(), "N");
        assert_eq!(Channel::parse("angle@anchor").unit(), "deg");
        assert_eq!(Channel::parse("laid").unit(), "m");
    }
}
