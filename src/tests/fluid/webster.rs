//! Webster's coefficient table (docs/model.md section 9.3): values at and around every breakpoint,
//! continuity where the table is continuous, and `dC/dRe` against finite differences.

use crate::model::fluid::webster::{self, Coefficient};

fn c_n(re: f64) -> f64 {
    webster::normal(re).value
}
fn c_t(re: f64) -> f64 {
    webster::tangential(re).value
}

/// Relative distance.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A value just above `x` (one part in 1e12: far below any change of the power laws).
fn above(x: f64) -> f64 {
    x * (1.0 + 1e-12)
}

#[test]
fn normal_coefficient_at_and_around_its_breakpoints() {
    let law = |re: f64| 0.45 + 5.93 * re.powf(-0.33);
    assert_eq!(crate::config::Coefficients::WEBSTER_ADDED_MASS, 1.0);
    // Below and at 0.1: zero.
    for re in [0.0, 1e-6, 0.05, 0.1] {
        assert_eq!(
            webster::normal(re),
            Coefficient {
                value: 0.0,
                slope: 0.0
            }
        );
    }
    // Just above 0.1: the power law (a jump from 0 to 13.128; the force ~ Re^2 is tiny there).
    assert!(rel(c_n(above(0.1)), law(0.1)) < 1e-11);
    assert!(
        (c_n(above(0.1)) - 13.128115).abs() < 1e-6,
        "{}",
        c_n(above(0.1))
    );
    for re in [0.5, 1.0, 10.0, 100.0, 399.0, 400.0] {
        assert!(rel(c_n(re), law(re)) < 1e-15, "Re {re}");
    }
    for re in [above(400.0), 1e3, 5e4, 1e5] {
        assert_eq!(c_n(re), 1.27, "Re {re}");
    }
    for re in [above(1e5), 1e6, 1e8] {
        assert_eq!(c_n(re), 0.3, "Re {re}");
    }
    // Continuity at 400: 0.45 + 5.93 * 400^-0.33 = 1.271060 against 1.27, a relative jump
    // of 8.3e-4: continuous at the table's 3 significant digits (relative jump < 1e-3).
    let left = c_n(400.0);
    let right = c_n(above(400.0));
    println!("C_N(400-) = {left:.6}, C_N(400+) = {right:.6}");
    assert!((left - 1.271060).abs() < 1e-6, "{left}");
    assert!(rel(left, right) < 1e-3);
}

#[test]
fn tangential_coefficient_at_and_around_its_breakpoints() {
    let law = |re: f64| 1.88 * re.powf(-0.74);
    // Held at its value at 0.1 below 0.1 (10.331368), with zero slope.
    let held = law(0.1);
    assert!((held - 10.331368).abs() < 1e-6, "{held}");
    for re in [0.0, 1e-6, 0.05, 0.1] {
        assert_eq!(
            webster::tangential(re),
            Coefficient {
                value: held,
                slope: 0.0
            }
        );
    }
    // Continuous at 0.1 (the hold is the law's value there).
    assert!(rel(c_t(above(0.1)), held) < 1e-11);
    for re in [0.5, 1.0, 10.0, 100.0, 100.55] {
        assert!(rel(c_t(re), law(re)) < 1e-15, "Re {re}");
    }
    for re in [above(100.55), 1e3, 1e6] {
        assert_eq!(c_t(re), 0.062, "Re {re}");
    }
    // Continuity at 100.55: 1.88 * 100.55^-0.74 = 0.06200049 against 0.062, a relative
    // jump of 7.9e-6 (100.55 is where the law meets the plateau): below 1e-5.
    let left = c_t(100.55);
    let right = c_t(above(100.55));
    println!("C_T(100.55-) = {left:.8}, C_T(100.55+) = {right:.8}");
    assert!((left - 0.06200049).abs() < 1e-8, "{left}");
    assert!(rel(left, right) < 1e-5);
}

/// `dC/dRe` against central differences inside every interval (never straddling a
/// breakpoint). The power laws are smooth with `C''' ~ C / Re^3`; with the relative step
/// `h = 1e-5 Re` the truncation error is `~ h^2 C''' / 6 ~ 2e-11 C / Re` and the rounding
/// error `eps C / h ~ 1e-11 C / Re`, so `1e-8 C / Re` (relative to the slope's natural
/// scale `C / Re`) bounds both with a wide margin.
#[test]
fn slopes_match_finite_differences() {
    let normal_points = [0.11, 0.3, 1.0, 7.0, 55.0, 250.0, 399.0, 401.0, 3e4, 2e5];
    let tangential_points = [0.01, 0.09, 0.11, 1.0, 20.0, 100.0, 101.0, 1e4];
    let check = |f: fn(f64) -> Coefficient, re: f64| {
        let h = 1e-5 * re;
        let fd = (f(re + h).value - f(re - h).value) / (2.0 * h);
        let c = f(re);
        let scale = c.value.abs().max(1e-300) / re;
        assert!(
            (fd - c.slope).abs() <= 1e-8 * scale,
            "Re {re}: slope {:.6e}, fd {fd:.6e}",
            c.slope
        );
    };
    for re in normal_points {
        check(webster::normal, re);
    }
    for re in tangential_points {
        check(webster::tangential, re);
    }
    // The slopes are those of the power laws (not zero) inside them.
    assert!(webster::normal(10.0).slope < 0.0);
    assert!(webster::tangential(10.0).slope < 0.0);
    assert_eq!(webster::normal(1e3).slope, 0.0);
    assert_eq!(webster::tangential(1e3).slope, 0.0);
}
