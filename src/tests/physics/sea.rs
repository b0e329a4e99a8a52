//! The sea, the RAOs and the sheave (docs/model.md section 5.5): a random sea's statistics through
//! a unit RAO, a regular wave, rotations through the lever arm, the seed's reproducibility.

use crate::case::parse_in;
use crate::config::Case;
use crate::model::spectrum::{SeaSpectrum, Spectrum};
use crate::model::vessel::VesselMotion;
use crate::tests::support::*;
use std::f64::consts::TAU;
use std::path::Path;

/// A 2-D (or 3-D) string case with the sea lines `sea` and the vessel lines `vessel`, its
/// RAO file `rao` written beside it.
fn sea_case(dir: &Path, dimension: u8, sea: &str, vessel: &str, rao: &str) -> Case {
    std::fs::write(dir.join("rao.csv"), rao).unwrap();
    let text = format!(
        r#"{}
[solver]
t_end = 10.0
[sea]
{sea}
[vessel]
rao = "rao.csv"
{vessel}
"#,
        stiff_rope_with_2t(dimension)
    );
    parse_in(&text, &[], dir).unwrap_or_else(|e| panic!("{e}"))
}

const HEADER: &str = "period,heave_amp,heave_phase\n";

/// A unit heave RAO (the sheave follows the surface up: `D_x = -eta`) over 1 ... 40 s.
fn unit_heave() -> String {
    format!("{HEADER}1,1,0\n40,1,0\n")
}

/// **The standard deviation is `Hs / 4` and the spectrum peaks at `Tp`.**
///
/// The realisation's variance over the whole time axis is `sum a_k^2 / 2`. Three
/// derived differences separate it from `(Hs / 4)^2`:
/// - truncation: the band holds the fraction `f` of `m0` (computed; `1 - f < 1e-3`);
/// - quadrature: `a_k^2 / 2 = S(w_k) dw` with `w_k` uniform in its bin is a stratified
///   estimate of the band's integral, of variance `sum dw^2 Var_bin(S) ~ sum dw^4 S'^2 / 12`;
/// - finite record: the sample variance over `T` differs from `sum a^2 / 2` by the
///   time averages of the cross terms `a_j a_k cos((w_j -+ w_k) t + psi)`, of variance
///   `a_j^2 a_k^2 (A(w_j - w_k)^2 + A(w_j + w_k)^2) / 2` per pair (and
///   `a_k^4 A(2 w_k)^2 / 8` per component), `A(x) = |sinc(x T / 2)|`, for random phases.
///
/// The bound is 4 standard deviations of the last two (a seed fails with probability
/// 6e-5) plus the truncation.
#[test]
fn unit_heave_rao_has_std_hs_over_four_and_peaks_at_tp() {
    let dir = tempfile::tempdir().unwrap();
    let (hs, tp) = (2.0, 9.0);
    let case = sea_case(
        dir.path(),
        2,
        &format!("hs = {hs}\ntp = {tp}\nseed = 7"),
        "ramp = 0.0",
        &unit_heave(),
    );
    let waves = case.vessel.waves.as_ref().unwrap();
    let comps = &waves.components[0];
    assert_eq!(comps.len(), 200);
    let (t_total, dt) = (10_800.0, 0.25);
    let motion = VesselMotion::new(&case.vessel).sampled(t_total);
    let n = (t_total / dt) as usize;
    let x: Vec<f64> = (0..n).map(|k| motion.at(k as f64 * dt).d.x).collect();
    let mean = x.iter().sum::<f64>() / n as f64;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;

    let spectrum = SeaSpectrum::new(Spectrum::Jonswap { gamma: 3.3 }, hs, tp);
    let wp = TAU / tp;
    let (lo, hi) = (wp / 2.0, 4.0 * wp);
    let m0 = hs * hs / 16.0;
    let f = spectrum.fraction(lo, hi);
    assert!(1.0 - f < 5e-3, "{f}");
    let dw = (hi - lo) / 200.0;
    let quadrature_var: f64 = (0..200)
        .map(|k| {
            let w = lo + (k as f64 + 0.5) * dw;
            let slope = (spectrum.density(w + 1e-4) - spectrum.density(w - 1e-4)) / 2e-4;
            dw.powi(4) * slope * slope / 12.0
        })
        .sum();
    let sinc = |x: f64| {
        if x.abs() < 1e-12 {
            1.0
        } else {
            (x.sin() / x).abs()
        }
    };
    let a = |w: f64| sinc(w * t_total / 2.0);
    let mut record_var = 0.0;
    for (j, p) in comps.iter().enumerate() {
        let (aj, wj) = (p.amplitude, TAU / p.period);
        record_var += aj.powi(4) * a(2.0 * wj).powi(2) / 8.0;
        for q in &comps[j + 1..] {
            let (ak, wk) = (q.amplitude, TAU / q.period);
            record_var += (aj * ak).powi(2) * (a(wj - wk).powi(2) + a(wj + wk).powi(2)) / 2.0;
        }
    }
    let bound = m0 * (1.0 - f) + 4.0 * (quadrature_var + record_var).sqrt() + mean * mean;
    println!(
        "std {} m against Hs/4 = {} m: variance {var:.5} against {m0:.5}, bound {bound:.5} \
         (truncation {:.5}, quadrature sd {:.2e}, record sd {:.2e})",
        var.sqrt(),
        hs / 4.0,
        m0 * (1.0 - f),
        quadrature_var.sqrt(),
        record_var.sqrt()
    );
    assert!(
        (var - m0).abs() <= bound,
        "variance {var} against (Hs/4)^2 = {m0}: bound {bound}"
    );
    assert!(((var.sqrt() - hs / 4.0) / (hs / 4.0)).abs() < 0.05);

    // The periodogram, smoothed over a box of 0.1 wp, peaks within half the box of wp.
    let grid: Vec<f64> = (0..=160).map(|i| wp * (0.6 + 0.005 * i as f64)).collect();
    let power: Vec<f64> = grid
        .iter()
        .map(|&w| {
            let (mut re, mut im) = (0.0, 0.0);
            let (s, c) = (w * dt).sin_cos();
            let (mut zr, mut zi) = (1.0, 0.0);
            for v in &x {
                re += v * zr;
                im -= v * zi;
                (zr, zi) = (zr * c - zi * s, zr * s + zi * c);
            }
            re * re + im * im
        })
        .collect();
    let smooth: Vec<f64> = (10..power.len() - 10)
        .map(|i| power[i - 10..=i + 10].iter().sum::<f64>())
        .collect();
    let best = (0..smooth.len())
        .max_by(|&i, &j| smooth[i].total_cmp(&smooth[j]))
        .unwrap();
    let w_peak = grid[best + 10];
    println!("smoothed periodogram peaks at {} wp", w_peak / wp);
    assert!(
        (w_peak - wp).abs() <= 0.05 * wp,
        "peak at {w_peak}, wp = {wp}"
    );
}

/// **A regular wave through an RAO of amplitude `a` and phase `p`.** Height 3 m (wave
/// amplitude 1.5 m), period 8 s, crest at the reference point at `t = 0`: heave
/// `1.5 a cos(w t - p)` up, so `D_x = -1.5 a cos(w t - p)`; surge (RAO 0.4, lag 100 deg)
/// along the bow, `+y` at `vessel.heading = 0`. Exact to round-off (a few components are
/// summed exactly, not sampled).
#[test]
fn regular_wave_gives_the_rao_amplitude_and_phase() {
    let dir = tempfile::tempdir().unwrap();
    let rao = "period,surge_amp,surge_phase,heave_amp,heave_phase\n\
               4,0,0,0.2,0\n8,0.4,100,0.7,30\n12,0.9,90,0.95,5\n";
    let case = sea_case(
        dir.path(),
        2,
        "waves = [{ height = 3.0, period = 8.0, heading = 180.0 }]",
        "ramp = 0.0",
        rao,
    );
    let m = VesselMotion::new(&case.vessel);
    let w = TAU / 8.0;
    for k in 0..40 {
        let t = 0.37 * k as f64;
        let d = m.at(t).d;
        let heave = 1.5 * 0.7 * (w * t - 30f64.to_radians()).cos();
        let surge = 1.5 * 0.4 * (w * t - 100f64.to_radians()).cos();
        assert!((d.x + heave).abs() < 1e-12, "{t}: {} {}", d.x, -heave);
        assert!((d.y - surge).abs() < 1e-12, "{t}: {} {surge}", d.y);
        assert_eq!(d.z, 0.0);
    }
    // The ramp defaults to two wave periods.
    let ramped = sea_case(
        dir.path(),
        2,
        "waves = [{ height = 3.0, period = 8.0 }]",
        "",
        rao,
    );
    assert_eq!(ramped.vessel.ramp, 16.0);
}

/// **Roll and pitch through the lever arm.** The sheave at `r = (6, 5, 3)` m (forward,
/// port, up) of the reference point; a roll RAO of 2 deg/m alone gives, small angles,
/// `Theta x r = theta (0, -r_z, r_y)`: heave `theta r_y` up and sway `-theta r_z`; a pitch
/// RAO of 1.5 deg/m alone `phi (r_z, 0, -r_x)`: heave `-phi r_x` (bow down) and surge
/// `phi r_z`. With the bow along `+y` port is `-z`: `D_x = -heave`, `D_y = surge`,
/// `D_z = -sway`.
#[test]
fn roll_and_pitch_with_a_lever_arm_give_the_small_angle_motion() {
    let dir = tempfile::tempdir().unwrap();
    let wave = "waves = [{ height = 2.0, period = 10.0, heading = 90.0, phase = 20.0 }]";
    let vessel = "sheave = [6.0, 5.0, 3.0]\nramp = 0.0";
    let eta = |t: f64| (TAU / 10.0 * t + 20f64.to_radians()).cos();
    for (rao, theta, phi) in [
        (
            "period,roll_amp,roll_phase\n5,2,0\n15,2,0\n",
            2f64.to_radians(),
            0.0,
        ),
        (
            "period,pitch_amp,pitch_phase\n5,1.5,0\n15,1.5,0\n",
            0.0,
            1.5f64.to_radians(),
        ),
    ] {
        let case = sea_case(dir.path(), 3, wave, vessel, rao);
        let m = VesselMotion::new(&case.vessel);
        for k in 0..25 {
            let t = 0.77 * k as f64;
            let (th, ph) = (theta * eta(t), phi * eta(t));
            let heave = th * 5.0 - ph * 6.0;
            let surge = ph * 3.0;
            let sway = -th * 3.0;
            let d = m.at(t).d;
            assert!((d.x + heave).abs() < 1e-12, "{rao}: x {} {}", d.x, -heave);
            assert!((d.y - surge).abs() < 1e-12, "{rao}: y {} {surge}", d.y);
            assert!((d.z + sway).abs() < 1e-12, "{rao}: z {} {}", d.z, -sway);
        }
    }
}

/// **A long sea state takes the looser tolerance of a run whose answer is a statistic, and
/// keeps that statistic.** `cases/ocean/hold-jonswap-30min.toml` (the 2 t frame held at
/// 1500 m in a JONSWAP sea, Hs 2.5 m, Tp 9 s) cut to 218 s: the rule
/// (`tolerance::long_heave_run`) counts the waves' longest component (the band's
/// `sea.max_period`, 2 Tp = 18 s), 218 s are at least 10 of them, so the default `rtol` is
/// `LONG_HEAVE_RTOL` (1e-4). The accuracy target of that rule, stated on the statistic: the
/// drum tension's largest and smallest value over the run (what the MPM and the slack
/// margin of a seed are made of) within 1 % of a tight reference of the same seed (ARKODE
/// at rtol 1e-8, itself within 1e-5 of ARKODE at 1e-9 on the 30-minute seed). It must
/// also pay: at least 3x fewer steps than the old default, rtol 1e-6 (measured over the 30
/// minutes: 30,045 against 131,282 steps, the extremes 0.023 % and 0.021 % off;
/// BENCHMARKS.md "Sea states at 1000x real time").
#[test]
fn a_long_sea_state_takes_the_statistic_tolerance_and_keeps_its_extremes() {
    use crate::api::{load, run, RunSettings};
    use crate::config::{Method, MethodSetting};
    use crate::estimate::tolerance::{long_heave_run, LONG_HEAVE_RTOL};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/ocean/hold-jonswap-30min.toml");
    let case = load(&path).unwrap().with("solver.t_end", "218.0").unwrap();
    let period = long_heave_run(case.case()).expect("a long sea state");
    assert!((17.0..=18.0).contains(&period), "{period}");
    assert_eq!(case.case().solver.rtol, LONG_HEAVE_RTOL);
    // A sea state shorter than 10 of its longest components keeps the general default.
    let short = load(&path).unwrap().with("solver.t_end", "150.0").unwrap();
    assert_eq!(short.case().solver.rtol, 1e-6);

    let extremes = |r: &crate::api::RunResult| {
        let s = r.summary.tension_statistics.as_ref().unwrap();
        (
            s.drum_max_N.unwrap(),
            s.drum_min_N.unwrap(),
            r.summary.stats.steps,
        )
    };
    let default = extremes(&run(&case, &RunSettings::default()).unwrap());
    let old = extremes(
        &run(
            &case.with("solver.rtol", "1e-6").unwrap(),
            &RunSettings::default(),
        )
        .unwrap(),
    );
    let tight_case = case.with("solver.rtol", "1e-8").unwrap();
    let settings = RunSettings {
        method: Some(MethodSetting::Named(Method::Arkode)),
        ..RunSettings::default()
    };
    let tight = extremes(&run(&tight_case, &settings).unwrap());
    println!(
        "drum max {} / {} N, min {} / {} N (default / tight); steps {} at the default, {} at \
         rtol 1e-6",
        default.0, tight.0, default.1, tight.1, default.2, old.2
    );
    for (what, got, want) in [("max", default.0, tight.0), ("min", default.1, tight.1)] {
        assert!(
            (got - want).abs() <= 0.01 * want,
            "drum {what} {got} N against the tight {want} N: more than 1 %"
        );
    }
    assert!(
        3 * default.2 <= old.2,
        "{} steps against {}",
        default.2,
        old.2
    );
}
