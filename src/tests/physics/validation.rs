//! The validation cases of `cases/validation/` held to issue 26's targets over short windows (the
//! full comparisons: docs/validation.md); the data are `../shared/reference/validation-data/`.

use crate::model::catenary::Catenary;
use crate::model::CableModel;
use crate::tests::support::simulate;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

fn data(path: &str) -> Vec<Vec<f64>> {
    let file = root()
        .join("../shared/reference/validation-data")
        .join(path);
    let text = std::fs::read_to_string(&file)
        .unwrap_or_else(|e| panic!("{}: {e} (the validation data)", file.display()));
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect()
}

/// The model of a case file of `cases/validation/`, with `overrides`.
pub(crate) fn model(case: &str, overrides: &[&str]) -> CableModel {
    let path = root().join("cases/validation").join(case);
    let text = std::fs::read_to_string(&path).unwrap();
    let sets: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let case = crate::case::parse_file(&text, &path, &sets).unwrap();
    CableModel::new(&case).unwrap()
}

#[test]
fn the_orcaflex_chains_start_at_their_catenarys_fairlead_tension() {
    // Issue 26's target: the static fairlead tension within 0.5 %. The reference is the
    // closed-form catenary on a rigid seabed through the anchor, which the cases put at
    // the grounded chain's resting centreline, 0.1637 m above the deck's -WD (OrcaFlex's
    // contact geometry: the cases' comment). The rope's rest on the soft seabed near
    // touchdown (w / k_c = 0.07 m) moves the tension by 0.1 % at most (docs/validation.md).
    let w = (390.0 - 1025.0 * std::f64::consts::PI / 4.0 * 0.252 * 0.252) * 9.80665;
    for (case, length, span, depth) in [
        ("orcaflex-wd0050-a1.toml", 410.0, 400.0, 50.0),
        ("orcaflex-wd0200-a1.toml", 760.0, 700.0, 200.0),
        ("orcaflex-wd0600-a1.toml", 1700.0, 1500.0, 600.0),
    ] {
        // The sheave at rest (the cases start it at full speed: the damping c eps' would add).
        let model = model(
            case,
            &["vessel.x=[{ amplitude = 0.0, period = 10.0, phase = 0.0 }]"],
        );
        let line = Catenary {
            length,
            weight: w,
            ea: 1.674e9,
            span,
            height: depth - 0.1637,
            seabed: true,
        };
        let sol = line.solve().unwrap();
        let exact = sol.horizontal.hypot(sol.vertical);
        let got = model.node_tension(0.0, &model.initial_state(), 0);
        assert!(
            (got / exact - 1.0).abs() <= 5e-3,
            "{case}: {got} N vs the catenary's {exact} N"
        );
    }
}

/// Mean and double amplitude (max - min) of the fairlead tension [kN] over OrcaFlex's two
/// periods, `t_OF` in `[0, 20)` s (drumline's `t = t_OF + 10`: the record starts one
/// period after the motion; the sample at 20 s repeats the phase of 0 s and is left out
/// so that the mean is over whole periods), drumline's and OrcaFlex's (column 4).
fn orcaflex(depth: &str, amplitude: &str, overrides: &[&str]) -> ([f64; 2], [f64; 2]) {
    let model = model(
        &format!("orcaflex-wd{depth}-{}.toml", amplitude.to_lowercase()),
        overrides,
    );
    let (rec, _) = simulate(&model, 0.1);
    let tension: Vec<f64> = rec
        .t
        .iter()
        .zip(&rec.y)
        .filter(|(t, _)| (10.0 - 1e-9..30.0 - 1e-9).contains(*t))
        .map(|(t, y)| model.node_tension(*t, y, 0) / 1e3)
        .collect();
    let reference: Vec<f64> = data(&format!(
        "moordyn_orcaflex_chain/WD{depth}_Chain_ZZP1_{amplitude}.txt"
    ))
    .iter()
    .filter(|row| row[0] < 20.0 - 1e-9)
    .map(|row| row[3])
    .collect();
    let stats = |v: &[f64]| {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let max = v.iter().cloned().fold(f64::MIN, f64::max);
        let min = v.iter().cloned().fold(f64::MAX, f64::min);
        [mean, max - min]
    };
    (stats(&tension), stats(&reference))
}

#[test]
fn the_decks_axial_drag_on_pi_d_is_what_put_the_double_amplitude_19_percent_high() {
    // The cause of the 19 % found before (docs/validation.md): MoorDyn reads CdAx on
    // pi d, so the deck's 0.64 gives pi times OrcaFlex's axial drag. With it (drumline's
    // tangential = 0.64 pi) 600 m / 5 m is +19.3 %; the sensitivity table's next-largest
    // effect of a documented input (normal Cd x 1.8) is +15 %, every seabed and damping
    // input within 4 %. Held: more than 15 % high with pi d, within 3 % without.
    let ([_, da], [_, of_da]) = orcaflex(
        "0600",
        "A2",
        &[
            "fluid.coefficients={ normal = 1.37, tangential = 2.0106, added_mass = 1.0, \
            axial_added_mass = 0.5 }",
        ],
    );
    assert!(da / of_da - 1.0 > 0.15, "DA {da} kN vs {of_da} kN");
}

#[test]
fn every_orcaflex_chain_meets_the_issues_targets() {
    // Issue 26's targets: the mean within 1 % of OrcaFlex's, the double amplitude (max -
    // min) within 3 %. Met with the chain's axial drag on d (OrcaFlex's convention), its
    // axial added mass 0.5, its contact geometry (the centreline 0.2345 m above the
    // seabed), 2.5 m elements at 50 m, and the seabed friction at its rate-independent
    // (Coulomb) limit, friction_speed 1e-4 m/s (the cases' comments). docs/validation.md,
    // "The seabed friction, decided": means -0.19 to +0.20 %, DA -1.03 to +0.79 %; with
    // the default 0.01 m/s the 600 m / 2 m DA was -3.6 %.
    for depth in ["0050", "0200", "0600"] {
        for amplitude in ["A1", "A2"] {
            let ([mean, da], [of_mean, of_da]) = orcaflex(depth, amplitude, &[]);
            assert!(
                (mean / of_mean - 1.0).abs() <= 1e-2 && (da / of_da - 1.0).abs() <= 3e-2,
                "WD{depth} {amplitude}: mean {mean} vs {of_mean}, DA {da} vs {of_da} kN"
            );
        }
    }
}

#[test]
fn the_orcaflex_chains_seabed_friction_is_at_its_coulomb_limit() {
    // The cases' friction_speed (1e-4 m/s) must be a converged regularisation, not a
    // parameter that carries the comparison: at 600 m / 2 m (the case it moved from -3.6
    // to -0.8 %) a friction_speed three times smaller must leave the DA within 0.5 %, a
    // sixth of the 3 % target (measured: 0.07 %; 0.01 m/s against 1e-4 m/s: 2.9 %).
    let ([_, da], _) = orcaflex("0600", "A1", &[]);
    let ([_, finer], _) = orcaflex("0600", "A1", &["seabed.friction_speed=3e-5"]);
    assert!(
        (da / finer - 1.0).abs() <= 5e-3,
        "DA {da} kN at the case's friction_speed vs {finer} kN at a third of it"
    );
}

#[test]
fn the_cases_drive_their_fairleads_as_the_data_do() {
    // The OrcaFlex cases: MoorDyn's motion file ZZP1_A*.txt (z up, from t_OF = -10 s, no
    // ramp) is drumline's x = -z at t = t_OF + 10. Held to the file's rounding (three
    // decimals: 5e-4 m) at every one of its samples.
    for (case, file) in [
        ("orcaflex-wd0600-a1.toml", "ZZP1_A1.txt"),
        ("orcaflex-wd0600-a2.toml", "ZZP1_A2.txt"),
    ] {
        let m = model(case, &[]);
        let vessel = m.vessel();
        for row in data(&format!("moordyn_orcaflex_chain/{file}")) {
            let (t_of, z) = (row[0], row[3]);
            let x = vessel.at(t_of + 10.0).d.x;
            assert!(
                (x + z).abs() <= 5e-4 + 1e-12,
                "{file} t_OF = {t_of}: x {x} vs z {z}"
            );
        }
    }
    // The Lindahl orbit (issue 26 and MOODY's deck of the experiment, johannep/moodyAPI
    // tutorials/catenaryValidation/lindahl125.m): horizontal 0.2 sin(w t + 90 deg) away
    // from the anchor (drumline's -y: the anchor is at +y), vertical -0.2 sin(w t) up
    // (drumline's -x), after the two-period ramp. Exact formulas: to rounding, 1e-12 m.
    let w = 2.0 * std::f64::consts::PI / 1.25;
    let m = model("lindahl-t1.25.toml", &[]);
    let vessel = m.vessel();
    for k in 0..250 {
        let t = 2.5 + 0.01 * k as f64;
        let d = vessel.at(t).d;
        let away = 0.2 * (w * t + std::f64::consts::FRAC_PI_2).sin();
        let up = -0.2 * (w * t).sin();
        assert!(
            (-d.y - away).abs() <= 1e-12 && (-d.x - up).abs() <= 1e-12,
            "t = {t}: away {} vs {away}, up {} vs {up}",
            -d.y,
            -d.x
        );
    }
}

#[test]
fn the_lindahl_chain_snaps_to_the_measured_peak() {
    // Issue 26's target: the mean cycle maximum within 3 % of the measured one. Six cycles
    // of the 1.25 s record (record time = t - 5 s) after the two-period ramp and two
    // periods of settling: the cycle maxima of the near-slack chain scatter by about 1 %
    // from cycle to cycle and between tolerances (RK45 at rtol 1e-6: -2.9 %, at 1e-8:
    // -2.7 %; the first two cycles alone -3.2 % and -3.8 %), so two cycles are too few to
    // hold it to 3 %. All submerged this run gave -2.88 %; with the waterline
    // (fluid.surface = 0.3, 0.7 m of chain in air) -1.61 % (194,662 RK45 steps at the
    // case's rtol 1e-4; docs/validation.md, "The waterline and auto's choice").
    let period = 1.25;
    let model = model(
        "lindahl-t1.25.toml",
        &["solver.t_end=12.5", "solver.method=\"rk45\""],
    );
    let (rec, _) = simulate(&model, 1e-3);
    let measured = data("lindahl_bergdahl/expData.dat");
    let cycle_max = |samples: &mut dyn Iterator<Item = (f64, f64)>| {
        let mut max = [0.0_f64; 6];
        for (t, f) in samples {
            let k = (t / period).floor();
            if (0.0..6.0).contains(&k) {
                max[k as usize] = max[k as usize].max(f);
            }
        }
        max.iter().sum::<f64>() / 6.0
    };
    let computed = cycle_max(
        &mut rec
            .t
            .iter()
            .zip(&rec.y)
            .map(|(t, y)| (t - 5.0, model.node_tension(*t, y, 0))),
    );
    let reference = cycle_max(&mut measured.iter().map(|row| (row[0], row[1])));
    eprintln!(
        "Lindahl T = 1.25 s: mean cycle maximum {computed} N, measured {reference} N ({:+.2} %)",
        100.0 * (computed / reference - 1.0)
    );
    assert!(
        (computed / reference - 1.0).abs() <= 3e-2,
        "mean cycle maximum {computed} N vs measured {reference} N"
    );
}

/// Time per cycle, over the whole cycles of `samples` (time from 0, step `dt`), during
/// which the force is below `threshold`.
fn time_below(samples: &[(f64, f64)], threshold: f64, period: f64, cycles: usize) -> f64 {
    let span = period * cycles as f64;
    let dt = samples[1].0 - samples[0].0;
    let n = samples
        .iter()
        .filter(|(t, f)| (0.0..span - 1e-9).contains(t) && *f < threshold)
        .count();
    n as f64 * dt / cycles as f64
}

#[test]
#[ignore = "fails: above the measurement's noise (2-7.5 N) drumline's slack is 15-33 % \
            shorter than the measured, raw or both filtered alike: the computed chain \
            re-tensions 0.15-0.2 s early, with undamped element chatter; no uncertain \
            input (bed, inertia, axial added mass, internal damping, the bed friction at \
            its Coulomb limit) moves it by more than 0.035 s; a take-up of about 0.1 m \
            acting only below a few newtons would be needed (a 0.1 m longer chain brings \
            it within 10 % above 3 N but takes 19 % off the peak); docs/validation.md \
            \"Time slack: the comparison and the orbit checked again\""]
fn the_lindahl_chain_is_slack_as_long_as_measured() {
    // Issue 26's target: the time slack within 10 %. The threshold is three times the
    // measured signal's noise (the rms residual from a centred 21 ms mean where the force
    // is above 20 N: 0.67 N, so about 2 N): below it the measured "slack" counts noise
    // (the record is clipped at zero). Six cycles of the 1.25 s record after settling
    // (record time = t - 5 s), as the peak test.
    let period = 1.25;
    let measured = data("lindahl_bergdahl/expData.dat");
    let force: Vec<f64> = measured.iter().map(|row| row[1]).collect();
    let half = 10;
    let mut squares = 0.0;
    let mut count = 0;
    for i in half..force.len() - half {
        let mean = force[i - half..=i + half].iter().sum::<f64>() / (2 * half + 1) as f64;
        if mean > 20.0 {
            squares += (force[i] - mean).powi(2);
            count += 1;
        }
    }
    let threshold = 3.0 * (squares / count as f64).sqrt();
    let model = model(
        "lindahl-t1.25.toml",
        &["solver.t_end=12.5", "solver.method=\"rk45\""],
    );
    let (rec, _) = simulate(&model, 1e-3);
    let computed: Vec<(f64, f64)> = rec
        .t
        .iter()
        .zip(&rec.y)
        .map(|(t, y)| (t - 5.0, model.node_tension(*t, y, 0)))
        .filter(|(t, _)| *t >= -1e-9)
        .collect();
    let record: Vec<(f64, f64)> = measured.iter().map(|row| (row[0], row[1])).collect();
    let ours = time_below(&computed, threshold, period, 6);
    let theirs = time_below(&record, threshold, period, 6);
    assert!(
        (ours / theirs - 1.0).abs() <= 0.1,
        "below {threshold} N: {ours} s per cycle vs the measured {theirs} s"
    );
}

/// On the Lindahl chain with an undamped bed, one switching function is exactly zero at
/// a root that IDA went on from (t = 1.541 s at rtol 1e-4) and still zero a tiny step
/// later, so SUNDIALS refused to go on ("Root found at and very near t", flag -22). The
/// driver now restarts there. After the restart the run must reach its end on RK45's
/// trajectory. This is a check for gross errors, not for accuracy: undamped, the chain's
/// links bounce on the bed thousands of times a second, and the two methods' trajectories
/// drift apart by about 1.6 cm by 1.8 s even at rtol 1e-6. A stall, a jump, or a lost
/// restart would put nodes a fairlead circle (0.2 m) or more off. So the bound is half
/// that circle, 0.1 m.
#[test]
fn ida_goes_on_where_a_switch_stays_at_zero() {
    let run = |method: &str| {
        let m = model(
            "lindahl-t1.25.toml",
            &[
                "solver.t_end=1.8",
                &format!("solver.method=\"{method}\""),
                "solver.rtol=1e-4",
                "seabed.cable_damping=0.0",
                "output.statistics_from=0.0",
            ],
        );
        let (_, sol) = simulate(&m, 0.1);
        (m.layout().nq(), sol)
    };
    let (nq, ida) = run("ida");
    let (_, rk) = run("rk45");
    assert_eq!(ida.t_end, 1.8);
    let worst = (0..nq)
        .map(|i| (ida.y_end[i] - rk.y_end[i]).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "IDA against RK45 at 1.8 s: {worst:e} m, {} restarts",
        ida.stats.restarts
    );
    assert!(worst < 0.1, "{worst:e}");
}
