//! A prescribed program's jumps in `l'`: every method ends a step just before each and
//! restarts at it (docs/methods.md, "Breakpoints"), and generalized-alpha then sees the kink.

use super::length_program::PAYOUT_HOLD_RECOVER;
use super::stages::{package, run};
use crate::config::Method;
use crate::model::CableModel;
use crate::problem::{FirstOrderSystem, SecondOrderProblem};
use crate::solver::{integrator_for, SampleSink};

/// The pay-out at 1 m/s stops at 210 m (t = 10 s): `l'` jumps to 0 there. The recovery's
/// profile starts and stops at rest with `l''` continuous (its jerk limit), so 10 s is
/// the program's only breakpoint.
const KINK: f64 = 10.0;

/// The program's case over `t_end` at `rtol` (the stages test's package).
fn program(t_end: f64, rtol: &str) -> String {
    package(PAYOUT_HOLD_RECOVER, t_end, "").replace("rtol = 1e-8", &format!("rtol = {rtol}"))
}

/// The accepted step ends a run reports.
#[derive(Default)]
struct StepEnds(Vec<f64>);

impl SampleSink for StepEnds {
    fn sample(&mut self, _t: f64, _y: &[f64]) -> std::io::Result<()> {
        Ok(())
    }
    fn accepted(&mut self, t: f64, _y: &[f64]) -> std::io::Result<()> {
        self.0.push(t);
        Ok(())
    }
}

/// The model knows its breakpoint before the run: the stage start where `l'` jumps, and
/// not those where the law goes on at the same rates (exact: closed forms).
#[test]
fn a_program_knows_where_its_rates_jump() {
    let case = crate::case::parse(&program(30.0, "1e-6"), &[]).unwrap_or_else(|e| panic!("{e}"));
    let model = CableModel::new(&case).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.breakpoints(), &[KINK]);
    // A constant-speed pay-out split into two stages has none.
    let split = "[[motion.stage]]\nlaw = \"constant-speed\"\nv0 = 1.0\nuntil_time = 2.0\n\
        [[motion.stage]]\nlaw = \"constant-speed\"\nv0 = 1.0\n";
    let case = crate::case::parse(&package(split, 4.0, ""), &[]).unwrap_or_else(|e| panic!("{e}"));
    let model = CableModel::new(&case).unwrap_or_else(|e| panic!("{e}"));
    assert!(model.breakpoints().is_empty());
}

/// Every method ends a step at the largest time below the breakpoint (so no stage of it
/// evaluates the hold's law) and the next one starts at the breakpoint itself, after one
/// restart: exact, the stop is a time the driver sets, not one it finds.
#[test]
fn every_method_stops_just_before_the_jump_and_restarts_at_it() {
    let case = crate::case::parse(&program(10.5, "1e-6"), &[]).unwrap_or_else(|e| panic!("{e}"));
    let model = CableModel::new(&case).unwrap_or_else(|e| panic!("{e}"));
    let y0 = model.initial_state();
    for method in [
        Method::Ida,
        Method::Cvode,
        Method::Arkode,
        Method::Rk45,
        Method::Galpha,
    ] {
        let mut sys = FirstOrderSystem::new(&model);
        let mut ends = StepEnds::default();
        let sol = integrator_for(method)
            .integrate(&mut sys, 0.0, &y0, &case.solver, 0.01, &mut ends)
            .unwrap_or_else(|e| panic!("{method:?}: {e}"));
        let k = ends.0.partition_point(|&t| t < KINK);
        assert_eq!(
            (ends.0[k - 1], ends.0[k]),
            (KINK.next_down(), KINK),
            "{method:?}: the steps around the kink"
        );
        assert_eq!(sol.stats.restarts, 1, "{method:?}: one restart");
    }
}

/// Generalized-alpha's largest drum tension is rk45's (at `rtol = 1e-10`, the reference)
/// when it stops at the kink. Stepping over it, its error estimate (the difference of its
/// last accelerations) missed the transient the jump excites: 50,381.8 N against
/// 50,825.8 N, 0.87 % low (BENCHMARKS.md "Breakpoints").
///
/// Tolerance: the peak is where `N' = 0`, so the method's phase error, which dominates a
/// second-order method's, moves it only to second order; what is left is the amplitude
/// error, each run within its error control, `rtol` relative per step, over the about 10
/// steps between samples, for both runs: `2 x 10 rtol max N` (1.0 N at `rtol = 1e-6`, as
/// in length_program.rs). Measured: 0.26 N.
#[test]
fn generalized_alpha_sees_the_kink() {
    let rtol = 1e-6;
    let largest = |method, rtol: f64| {
        let (_, report) = run(&program(30.0, &rtol.to_string()), method);
        let stats = report.summary.tension_statistics.as_ref();
        stats
            .and_then(|s| s.drum_max_N)
            .unwrap_or_else(|| panic!("{method:?}: no drum tension"))
    };
    let (galpha, reference) = (largest(Method::Galpha, rtol), largest(Method::Rk45, 1e-10));
    let bound = 2.0 * 10.0 * rtol * reference;
    assert!(
        (galpha - reference).abs() <= bound,
        "generalized-alpha's largest N(0) {galpha} N against rk45's {reference} N (bound {bound} N)"
    );
}
