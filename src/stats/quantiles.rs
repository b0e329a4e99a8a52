//! Quantiles of the standard normal and Student's t laws, for confidence intervals.

/// The standard normal quantile `z` with `P(Z <= z) = p`, `0 < p < 1`: P. J. Acklam's
/// rational approximation (relative error below 1.2e-9 over (0, 1)), enough for an
/// interval's multiplier.
pub(crate) fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let tail = |q: f64| {
        let r = (-2.0 * q.ln()).sqrt();
        (((((C[0] * r + C[1]) * r + C[2]) * r + C[3]) * r + C[4]) * r + C[5])
            / ((((D[0] * r + D[1]) * r + D[2]) * r + D[3]) * r + 1.0)
    };
    const LOW: f64 = 0.024_25;
    if p < LOW {
        tail(p)
    } else if p > 1.0 - LOW {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// Student's t quantile with `nu >= 1` degrees of freedom: `P(T <= t) = p`. Exact for
/// `nu = 1` (Cauchy) and `nu = 2` (closed form); for `nu >= 3` the Cornish-Fisher
/// expansion in `1/nu` about the normal quantile to the fourth order (Abramowitz & Stegun
/// 26.7.5), within 2e-3 of the tables at 95 % for `nu = 3`, far closer for more.
pub(crate) fn student_quantile(p: f64, nu: usize) -> f64 {
    match nu {
        0 => f64::NAN,
        1 => (std::f64::consts::PI * (p - 0.5)).tan(),
        2 => (2.0 * p - 1.0) / (2.0 * p * (1.0 - p)).sqrt(),
        _ => {
            let z = normal_quantile(p);
            let n = nu as f64;
            let z2 = z * z;
            let g1 = (z2 + 1.0) * z / 4.0;
            let g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
            let g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
            let g4 =
                ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) * z / 92_160.0;
            z + g1 / n + g2 / (n * n) + g3 / n.powi(3) + g4 / n.powi(4)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_the_tables() {
        // Standard tables (e.g. Abramowitz & Stegun 26.2 and 26.10), to their 3-4 digits.
        for (p, z) in [
            (0.5, 0.0),
            (0.95, 1.644_854),
            (0.975, 1.959_964),
            (0.01, -2.326_348),
        ] {
            assert!((normal_quantile(p) - z).abs() < 1e-6, "{p}");
        }
        for (nu, t95) in [
            (1, 6.3138),
            (2, 2.9200),
            (3, 2.3534),
            (4, 2.1318),
            (9, 1.8331),
            (29, 1.6991),
            (199, 1.6525),
        ] {
            let t = student_quantile(0.95, nu);
            assert!((t - t95).abs() < 2e-3, "nu = {nu}: {t} vs {t95}");
            assert!((student_quantile(0.05, nu) + t).abs() < 1e-12);
        }
    }
}
