//! The case file's spelling of every choice, in one place: the builder reads with these tables
//! and [`super::resolved`] writes with them, so a name cannot drift between the two.

use crate::config::{Compression, EndCondition, RateConvention, Strain};

/// `tension.model`: is the prestress constant (`true`) or from gravity (`false`)?
pub(crate) const TENSION_MODELS: [(&str, bool); 2] = [("gravity", false), ("constant", true)];

/// `cable.compression`.
pub(crate) const COMPRESSIONS: [(&str, Compression); 2] = [
    ("slack", Compression::Slack),
    ("elastic", Compression::Elastic),
];

/// `end.condition`.
pub(crate) const END_CONDITIONS: [(&str, EndCondition); 4] = [
    ("fixed", EndCondition::Fixed),
    ("free", EndCondition::Free),
    ("guided", EndCondition::Guided),
    ("anchored", EndCondition::Anchored),
];

/// The laws of `motion.law`, without their parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Law {
    Fixed,
    ConstantSpeed,
    Sinusoidal,
    Profile,
    Table,
    Tension,
}

/// `motion.law`.
pub(crate) const MOTION_LAWS: [(&str, Law); 6] = [
    ("fixed", Law::Fixed),
    ("constant-speed", Law::ConstantSpeed),
    ("sinusoidal", Law::Sinusoidal),
    ("profile", Law::Profile),
    ("table", Law::Table),
    ("tension", Law::Tension),
];

/// `model.strain`.
pub(crate) const STRAINS: [(&str, Strain); 2] =
    [("nonlinear", Strain::Nonlinear), ("linear", Strain::Linear)];

/// The initial shapes of `initial.u|v|w`, without their amplitudes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ShapeKind {
    Zero,
    Sine,
    Linear,
    TensionConsistent,
    Static,
}

/// `initial.<component>.shape`.
pub(crate) const SHAPES: [(&str, ShapeKind); 5] = [
    ("zero", ShapeKind::Zero),
    ("sine", ShapeKind::Sine),
    ("linear", ShapeKind::Linear),
    ("tension-consistent", ShapeKind::TensionConsistent),
    ("static", ShapeKind::Static),
];

/// `initial.rate`.
pub(crate) const RATES: [(&str, RateConvention); 2] = [
    ("fixed-x", RateConvention::FixedX),
    ("fixed-node", RateConvention::FixedNode),
];

/// `fluid.coefficients` as a word (the other form is a table of constants).
pub(crate) const WEBSTER: &str = "webster";

/// The case-file name of `value` in `table`.
pub(crate) fn name_of<T: PartialEq + Copy>(table: &[(&'static str, T)], value: T) -> &'static str {
    table
        .iter()
        .find(|(_, v)| *v == value)
        .map(|(n, _)| *n)
        .expect("every value of a choice has a name in its table")
}
