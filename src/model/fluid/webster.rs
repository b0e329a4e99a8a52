//! Webster's drag and added-mass coefficients of the Reynolds number, with `dC/dRe` for the
//! exact Jacobian (docs/model.md section 9.3).

/// Lower end of both power laws.
pub(crate) const RE_LOW: f64 = 0.1;
/// End of `C_N`'s power law.
pub(crate) const RE_NORMAL_PLATEAU: f64 = 400.0;
/// The drag crisis of `C_N`.
pub(crate) const RE_NORMAL_CRISIS: f64 = 1.0e5;
/// End of `C_T`'s power law.
pub(crate) const RE_TANGENTIAL_PLATEAU: f64 = 100.55;

/// A coefficient and its slope `dC/dRe` at one Reynolds number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Coefficient {
    /// `C` (dimensionless).
    pub value: f64,
    /// `dC/dRe`.
    pub slope: f64,
}

impl Coefficient {
    const fn constant(value: f64) -> Self {
        Self { value, slope: 0.0 }
    }
    /// `a + b Re^e` and its derivative.
    #[inline]
    fn power_law(a: f64, b: f64, e: f64, re: f64) -> Self {
        let p = b * re.powf(e);
        Self {
            value: a + p,
            slope: e * p / re,
        }
    }
}

/// Normal drag coefficient `C_N(Re_N)`.
#[inline]
pub(crate) fn normal(re: f64) -> Coefficient {
    if re <= RE_LOW {
        Coefficient::constant(0.0)
    } else if re <= RE_NORMAL_PLATEAU {
        Coefficient::power_law(0.45, 5.93, -0.33, re)
    } else if re <= RE_NORMAL_CRISIS {
        Coefficient::constant(1.27)
    } else {
        Coefficient::constant(0.3)
    }
}

/// Tangential drag coefficient `C_T(Re_T)`.
#[inline]
pub(crate) fn tangential(re: f64) -> Coefficient {
    if re <= RE_LOW {
        Coefficient::constant(Coefficient::power_law(0.0, 1.88, -0.74, RE_LOW).value)
    } else if re <= RE_TANGENTIAL_PLATEAU {
        Coefficient::power_law(0.0, 1.88, -0.74, re)
    } else {
        Coefficient::constant(0.062)
    }
}
