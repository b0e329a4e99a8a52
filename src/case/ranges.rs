//! Physical ranges of the numeric keys: physical lower bounds, and an envelope far from
//! overflow and underflow beyond any real cable (docs/case-keys.md, "Case format").

use super::error::CaseError;
// The one number formatter of messages, for the case reader next to its ranges.
pub(crate) use crate::short_number::short;

/// `lo <= x <= hi` (or `lo < x` when `lo_open`), in `unit`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Range {
    pub lo: f64,
    pub lo_open: bool,
    pub hi: f64,
    pub unit: &'static str,
}

impl Range {
    /// `0 < x <= hi`.
    pub(super) const fn positive(hi: f64, unit: &'static str) -> Self {
        Self {
            lo: 0.0,
            lo_open: true,
            hi,
            unit,
        }
    }
    /// `lo <= x <= hi` with `lo > 0`: a positive size with a smallest sensible value.
    pub(super) const fn size(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self {
            lo,
            lo_open: false,
            hi,
            unit,
        }
    }
    /// `0 <= x <= hi`.
    pub(super) const fn non_negative(hi: f64, unit: &'static str) -> Self {
        Self {
            lo: 0.0,
            lo_open: false,
            hi,
            unit,
        }
    }
    /// `|x| <= hi`.
    pub(super) const fn magnitude(hi: f64, unit: &'static str) -> Self {
        Self {
            lo: -hi,
            lo_open: false,
            hi,
            unit,
        }
    }
}

/// `x` with its unit, for messages.
pub(crate) fn with_unit(x: f64, unit: &str) -> String {
    if unit.is_empty() {
        short(x)
    } else {
        format!("{} {unit}", short(x))
    }
}

/// Refuse `x` outside `range`, naming `key`.
pub(crate) fn check(key: &str, x: f64, range: Range) -> Result<f64, CaseError> {
    let unit = range.unit;
    let refuse = |reason: String| Err(CaseError::new(key, reason));
    if x.is_nan() {
        return refuse("must be a number, got NaN".into());
    }
    if x.is_infinite() {
        return refuse(format!("must be finite, got {x}"));
    }
    if range.lo == -range.hi && x.abs() > range.hi {
        return refuse(format!(
            "{} is outside the accepted range (magnitude at most {})",
            with_unit(x, unit),
            with_unit(range.hi, unit)
        ));
    }
    if range.lo_open && x <= range.lo {
        return refuse(format!(
            "must be > {}, got {}",
            with_unit(range.lo, unit),
            with_unit(x, unit)
        ));
    }
    if !range.lo_open && x < range.lo {
        return if range.lo > 0.0 && x <= 0.0 {
            refuse(format!("must be > 0, got {}", with_unit(x, unit)))
        } else if range.lo == 0.0 {
            refuse(format!("must be >= 0, got {}", with_unit(x, unit)))
        } else {
            refuse(format!(
                "{} is below the smallest accepted value {}",
                with_unit(x, unit),
                with_unit(range.lo, unit)
            ))
        };
    }
    if x > range.hi {
        return refuse(format!(
            "{} is above the largest accepted value {}",
            with_unit(x, unit),
            with_unit(range.hi, unit)
        ));
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_side_of_a_range_is_refused_with_its_reason() {
        let r = Range::size(1e-6, 1e5, "m");
        assert!(check("k", f64::NAN, r).unwrap_err().reason.contains("NaN"));
        assert!(check("k", f64::INFINITY, r)
            .unwrap_err()
            .reason
            .contains("finite"));
        assert!(check("k", 0.0, r).unwrap_err().reason.contains("> 0"));
        assert!(check("k", 1e-9, r).unwrap_err().reason.contains("smallest"));
        assert!(check("k", 1e6, r).unwrap_err().reason.contains("largest"));
        assert_eq!(check("k", 0.5, r), Ok(0.5));
        let p = Range::positive(1.0, "");
        assert!(check("k", -1.0, p).unwrap_err().reason.contains("> 0"));
        let n = Range::non_negative(1.0, "kg");
        assert!(check("k", -1.0, n).unwrap_err().reason.contains(">= 0"));
        assert_eq!(check("k", 0.0, n), Ok(0.0));
    }
}
