//! Added mass lowers the transverse frequencies of the fixed-fixed string and the axial added mass
//! the axial ones, each leaving the other alone, by the ratios of docs/verification.md.

use crate::config::{Case, Coefficients, Dimension, EndCondition, Motion, Strain};
use crate::model::CableModel;
use crate::tests::support::{component_fraction, modes};
use crate::tests::support::{constant, fluid_case, water, with_axial_added_mass, RHO_F};
use std::f64::consts::PI;

const D: f64 = 0.01;
const H: f64 = 100.0;
const N: usize = 16;

fn string(dimension: Dimension, wet: bool) -> Case {
    string_with(dimension, wet.then(|| constant(0.0, 0.0, 1.0)))
}

fn string_with(dimension: Dimension, coefficients: Option<Coefficients>) -> Case {
    let fluid = coefficients.map(|c| water(crate::config::Current::Uniform([0.0; 3]), c));
    fluid_case(
        dimension,
        EndCondition::Fixed,
        Strain::Linear,
        Motion::Fixed,
        N,
        H,
        fluid,
    )
}

/// `(omega, fraction in u, v, w)` of every mode.
fn spectrum(c: &Case) -> Vec<(f64, [f64; 3])> {
    let model = CableModel::new(c).expect("valid case");
    modes(&model)
        .into_iter()
        .map(|(w, m)| (w, [0, 1, 2].map(|k| component_fraction(&model, &m, k))))
        .collect()
}

fn first_transverse(s: &[(f64, [f64; 3])]) -> f64 {
    s.iter()
        .find(|(_, f)| f[1] + f[2] > 0.5)
        .expect("a transverse mode")
        .0
}

/// The `M` and `K` of the wet string at `q = 0` are the dry ones with `rho -> rho + m_a`
/// in the transverse blocks (`t = e_x`, and `K` has no fluid part at rest: drag
/// derivatives vanish with the relative velocity, `d(M_f p')/dq` with `p'`). So the ratio
/// is exact up to the eigen-solver's round-off, `~ 1e-13` relative for these well-scaled
/// 30-45 unknown problems: `1e-10` is a safe bound. The dry frequency itself is the exact
/// discrete one, `omega_h^2 = (6 H / (rho h^2)) (1 - cos kh) / (2 + cos kh)`, `k = pi / l`
/// (linear elements with consistent mass on a uniform mesh), `(kh)^2/24 = 1.6e-3` above
/// the continuum `pi/l sqrt(H/rho)`.
#[test]
fn transverse_frequency_ratio() {
    for dimension in [Dimension::Two, Dimension::Three] {
        let dry_case = string(dimension, false);
        let (rho, l) = (dry_case.cable.mass_per_length, dry_case.cable.length);
        let m_a = RHO_F * PI * D * D / 4.0;
        let expect = (rho / (rho + m_a)).sqrt();
        let dry = spectrum(&dry_case);
        let wet = spectrum(&string(dimension, true));
        let (w_dry, w_wet) = (first_transverse(&dry), first_transverse(&wet));
        let ratio = w_wet / w_dry;
        let h = l / N as f64;
        let kh = PI / l * h;
        let discrete = (6.0 * H / (rho * h * h) * (1.0 - kh.cos()) / (2.0 + kh.cos())).sqrt();
        let continuum = PI / l * (H / rho).sqrt();
        println!(
            "{dimension:?}: dry {:.6} Hz (discrete theory {:.6}, continuum {:.6}), wet {:.6} Hz, \
             ratio {ratio:.12} vs sqrt(rho/(rho+m_a)) = {expect:.12}",
            w_dry / (2.0 * PI),
            discrete / (2.0 * PI),
            continuum / (2.0 * PI),
            w_wet / (2.0 * PI)
        );
        assert!(
            (ratio / expect - 1.0).abs() < 1e-10,
            "ratio {ratio} vs {expect}"
        );
        assert!((w_dry / discrete - 1.0).abs() < 1e-10);
        assert!((w_dry / continuum - 1.0).abs() < kh * kh / 24.0 * 1.01);
        // Axial modes feel no added mass at rest (t = e_x is in the projection's kernel).
        let axial = |s: &[(f64, [f64; 3])]| s.iter().find(|(_, f)| f[0] > 0.5).unwrap().0;
        assert!((axial(&wet) / axial(&dry) - 1.0).abs() < 1e-10);
        // Every transverse mode is lowered by the same factor.
        let transverse = |s: &[(f64, [f64; 3])]| -> Vec<f64> {
            s.iter()
                .filter(|(_, f)| f[1] + f[2] > 0.5)
                .map(|m| m.0)
                .collect()
        };
        let (td, tw) = (transverse(&dry), transverse(&wet));
        assert_eq!(td.len(), tw.len());
        for (a, b) in td.iter().zip(&tw) {
            assert!((b / a / expect - 1.0).abs() < 1e-9, "{b} / {a}");
        }
    }
}

/// The axial added mass at rest: `M_a = m_a P + m_t t t^T` with `t = e_x` puts `m_t` on the
/// axial block and `m_a` on the transverse ones, so (as above, exact up to the eigen-solver's
/// round-off, `1e-10`) every axial frequency is the dry one times `sqrt(rho / (rho + m_t))`
/// and every transverse one times `sqrt(rho / (rho + m_a))`, with `C_MT = 0.5` (OrcaFlex's
/// chain) and `C_M = 1`.
#[test]
fn axial_added_mass_lowers_the_axial_frequencies() {
    let dimension = Dimension::Two;
    let dry_case = string(dimension, false);
    let rho = dry_case.cable.mass_per_length;
    let displaced = RHO_F * PI * D * D / 4.0;
    let (normal, axial) = (
        (rho / (rho + displaced)).sqrt(),
        (rho / (rho + 0.5 * displaced)).sqrt(),
    );
    let dry = spectrum(&dry_case);
    let wet = spectrum(&string_with(
        dimension,
        Some(with_axial_added_mass(0.0, 0.0, 1.0, 0.5)),
    ));
    assert_eq!(dry.len(), wet.len());
    let of = |s: &[(f64, [f64; 3])], along: bool| -> Vec<f64> {
        s.iter()
            .filter(|(_, f)| (f[0] > 0.5) == along)
            .map(|m| m.0)
            .collect()
    };
    for (along, expect) in [(true, axial), (false, normal)] {
        let (d, w) = (of(&dry, along), of(&wet, along));
        assert!(!d.is_empty() && d.len() == w.len());
        for (a, b) in d.iter().zip(&w) {
            assert!(
                (b / a / expect - 1.0).abs() < 1e-9,
                "axial {along}: {b} / {a} vs {expect}"
            );
        }
    }
}
