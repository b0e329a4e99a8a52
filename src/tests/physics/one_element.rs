//! One element: exactly the Rayleigh spring-mass of the model's own mass matrix, near the
//! continuum by `mu^2 / 90`; the default mesh of a light rope (docs/slack.md, "A light rope").

use crate::api::load;
use crate::config::*;
use crate::model::CableModel;
use crate::tests::support::*;
use std::f64::consts::PI;
use std::path::Path;

/// The paper's cable hanging a free body, on one element.
fn hanging(tension: Tension) -> Case {
    let mut c = paper_case();
    c.end.condition = EndCondition::Free;
    c.tension = tension;
    c.model.elements = 1;
    c
}

/// The root `x` in (0, pi/2) of the axial frequency equation of a rod fixed at the top with
/// a mass at its foot, `x tan x = mu` (`x = omega l / c`, `mu = rho l / m`), by bisection
/// to round-off.
fn rod_with_tip_mass(mu: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 0.5 * PI - 1e-12);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid * mid.tan() > mu {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    lo
}

/// One element's linear shape is the Rayleigh shape of the first axial mode, and the
/// consistent mass matrix gives the foot `rho l / 3`: its frequency is
/// `sqrt((H + k) / (l (m + rho l / 3)))` to the eigen-solver's round-off. Under a constant
/// tension (`H`, `k` uniform) the continuum's is `x c / l` with `x tan x = mu`; the series
/// of both, `x^2 = mu - mu^2/3 + 4 mu^3/45` against Rayleigh's `mu - mu^2/3 + mu^3/9`, put
/// one element above it by `mu^2 / 90` with a remainder near `0.57 mu` of that (the
/// bisected root measured at mu = 0.001 to 0.1): at the paper's `mu` = 0.049, 2.6e-5.
#[test]
fn one_element_is_the_rayleigh_spring_mass_and_near_the_continuum() {
    let h = 100.0;
    let model = CableModel::new(&hanging(Tension::Constant { value: h })).unwrap();
    let (m, rl) = (END_MASS, RHO * L0);
    let k = EA * (1.0 + h / EA).powi(3);
    let rayleigh = ((h + k) / (L0 * (m + rl / 3.0))).sqrt() / (2.0 * PI);
    let f = first_frequency_hz(&model, 0);
    let mu = rl / m;
    let continuum = rod_with_tip_mass(mu) * ((h + k) / RHO).sqrt() / L0 / (2.0 * PI);
    let rel = f / continuum - 1.0;
    println!(
        "one element: axial {f:.9} Hz, Rayleigh {rayleigh:.9} Hz, continuum {continuum:.9} Hz \
         ({rel:.4e}, mu^2/90 = {:.4e})",
        mu * mu / 90.0
    );
    assert!((f - rayleigh).abs() <= 1e-10 * rayleigh, "{f} {rayleigh}");
    assert!(
        (rel / (mu * mu / 90.0) - 1.0).abs() <= mu,
        "{rel:e} against mu^2/90 = {:e}",
        mu * mu / 90.0
    );

    // The transverse mode: the rigid pendulum with the rope's inertia and weight,
    // `omega^2 = g (m + rho l / 2) / (l (m + rho l / 3))`, exactly (the Rayleigh quotient of
    // the straight shape, the only one).
    let model = CableModel::new(&hanging(Tension::Gravity)).unwrap();
    let pendulum = (G * (m + rl / 2.0) / (L0 * (m + rl / 3.0))).sqrt() / (2.0 * PI);
    let f = first_frequency_hz(&model, 1);
    assert!((f - pendulum).abs() <= 1e-10 * pendulum, "{f} {pendulum}");
}

/// The default mesh: `bilinear-air` (a 0.5 kg rope under 500 kg in air) gets one element
/// and no segment damping; given `model.elements` is kept and gets the default damping; a
/// fluid (its drag and added mass act along the rope) and a heavier rope keep the default
/// mesh; a fixed end is refused one element, naming the key.
#[test]
fn a_light_rope_in_air_gets_one_element_by_default() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/slack");
    let load_with = |file: &str, sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        load(&dir.join(file))
            .and_then(|c| c.with_overrides(&sets))
            .map(|c| c.case().clone())
    };
    let light = load_with("bilinear-air.toml", &[]).unwrap();
    assert_eq!(light.model.elements, 1);
    assert_eq!(light.cable.axial_damping, 0.0);
    assert_eq!(light.cable.damping_source, DampingSource::Given);
    let described = crate::estimate::slack::describe(&light);
    assert!(described.contains("mesh: one element"), "{described}");

    let given = load_with("bilinear-air.toml", &["model.elements=20"]).unwrap();
    assert_eq!(given.model.elements, 20);
    // 1 of critical in the 2.5 m element's mode: `zeta h sqrt(EA rho)`.
    let c = 2.5 * (4.0e7f64 * 0.01).sqrt();
    assert!((given.cable.axial_damping - c).abs() <= 1e-9 * c);

    let wet = load_with(
        "bilinear-air.toml",
        &[
            "fluid.density=1025.0",
            "fluid.viscosity=1.2e-3",
            // The 0.01 kg/m rope would float: its in-air weight, the drag and added mass
            // still act along it.
            "fluid.buoyancy=false",
        ],
    )
    .unwrap();
    assert_eq!(
        wet.model.elements, 16,
        "a rope in water keeps the default mesh"
    );

    // air-lift: 5.5 kg of rope on 50 kg, 11 %; 10x heavier: 1 %, the threshold.
    for (file, sets) in [
        ("air-lift.toml", vec![]),
        ("bilinear-air.toml", vec!["cable.mass_per_length=0.1"]),
    ] {
        let heavy = load_with(file, &sets).unwrap();
        assert!(heavy.model.elements > 1, "{file} {sets:?}");
    }

    let fixed = load_with(
        "bilinear-air.toml",
        &["end.condition=\"fixed\"", "model.elements=1"],
    )
    .unwrap_err()
    .to_string();
    assert!(
        fixed.contains("model.elements") && fixed.contains("no unknowns"),
        "{fixed}"
    );
}

/// One element under the heave is the model's own bilinear oscillator: the body with a
/// third of the rope's mass (`M + rho l / 3`), on a spring `(Hbar + kbar) / l` that cannot
/// push, pulled by the element's mean static tension `Hbar = (M + rho l / 2) g` (where the
/// element's weight goes), the heave's inertial force on `M + rho l / 2` (the consistent
/// load of a uniform field). `bilinear-air` at rtol 1e-8 (its tolerance share below 1e-5:
/// 1e-8 and 1e-10 agree to 3e-6) over its first five snaps against it, integrated by the
/// oscillator test's RK4 with bisected switches: the first snap within 2.5e-4, the largest
/// relative term the oscillator leaves out (the Green strain's `eps^2 / 2` against `eps`,
/// `eps / 2` at the first snap's strain 4.7e-4; measured 5e-5). The slack time is not
/// compared here: the element's static tension falls from the drum to the body by the
/// rope's weight, so its body end goes slack (which the run counts) 3e-6 m of stretch
/// before the mean does, and the first slack begins at 0.017 m/s: the run's slack time is
/// 3.0e-4 longer, a definition, not an error (`slack_oscillator.rs` holds it to the
/// target). The test's textbook oscillator (weight `M g`, heave on `M + rho l / 3`) sits
/// 0.28 % above on the first snap: that is the rope's share of the weight and of the
/// heave, not the mesh.
#[test]
fn one_element_under_the_heave_is_the_models_own_oscillator() {
    use super::slack_oscillator::Oscillator;
    let t_end = 4.0;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/slack/bilinear-air.toml");
    let case = load(&path)
        .and_then(|c| {
            c.with_overrides(&[
                format!("solver.t_end={t_end}"),
                "solver.rtol=1e-8".to_string(),
                "solver.method=\"ida\"".to_string(),
            ])
        })
        .unwrap_or_else(|e| panic!("{e}"));
    let c = case.case();
    assert_eq!(c.model.elements, 1);
    let (m, l, rho, g, ea) = (
        c.end.mass,
        c.cable.length,
        c.cable.mass_per_length,
        c.gravity,
        c.cable.axial_stiffness,
    );
    let hbar = (m + rho * l / 2.0) * g;
    let kbar = ea * (1.0 + hbar / ea).powi(3);
    let heave = &c.vessel.x[0];
    let osc = Oscillator {
        m: m + rho * l / 3.0,
        weight: hbar,
        k: (hbar + kbar) / l,
        c: c.cable.axial_damping / l,
        heave_mass: m + rho * l / 2.0,
        amplitude: heave.amplitude,
        period: heave.period,
        ramp: c.vessel.ramp,
    };
    let period_1 = 2.0 * PI * (osc.m / osc.k).sqrt();
    let (snaps, slack) = osc.run(t_end, 1e-5, period_1);
    // The drum's tension: half the rope's weight above the element's mean.
    let first = snaps[0] + rho * l * g / 2.0;
    let r = crate::api::run(&case, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
    let s = r.summary.tension_statistics.as_ref().expect("statistics");
    let run_first = s.first_snap_N.expect("a snap");
    println!(
        "one element: first snap {run_first} N (oscillator {first}), slack {} s ({slack})",
        s.slack_seconds
    );
    assert!(
        (run_first - first).abs() <= 2.5e-4 * first,
        "{run_first} N against {first} N"
    );
}
