//! Where `cases/slack/air-lift.toml`'s switches come from: re-tensions of a finite size (the rope's
//! own axial waves at zero mean tension), not Zeno bounces; an explicit fixed step pays none of them.

use crate::api::{load, run, LoadedCase, RunResult, RunSettings};
use crate::estimate::method_choice::{estimate, RK45_REAL_H};
use crate::model::CableModel;
use crate::output::Status;
use crate::problem::{FirstOrderSystem, SecondOrderProblem};
use crate::solver::{integrator_for, SampleSink};
use std::path::Path;

/// The window of `src/tests/physics/slack_set.rs` (four heave cycles after the ramp, 2,120
/// switches), in which the case's references converge (BENCHMARKS.md, "air-lift's window").
const WINDOW: f64 = 6.0;

/// A re-tension whose peak stays below this fraction of the element's static tension has
/// below `1e-4` of its static strain energy (`N^2 / 2k`): the negligible bounce a Zeno hold
/// would hold slack (a ball coming to rest on the element).
const NEGLIGIBLE: f64 = 0.01;

fn air_lift(extra: &[String]) -> LoadedCase {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/slack/air-lift.toml");
    let mut sets = vec![format!("solver.t_end={WINDOW}")];
    sets.extend_from_slice(extra);
    load(&path)
        .and_then(|c| c.with_overrides(&sets))
        .unwrap_or_else(|e| panic!("air-lift: {e}"))
}

/// One re-tension of an element: the largest lower-end tension until it goes slack again
/// [N], and the solver's returns (steps and located roots) that followed it or the fall
/// that ended it before the next switch anywhere.
#[derive(Debug, Clone, Copy)]
struct Rise {
    element: usize,
    peak: f64,
    returns: u64,
}

/// Follows every element's switching function (its lower end tension) through the run.
struct Switches<'m> {
    model: &'m CableModel,
    /// Each element's lower-end tension at the start (the static state).
    static_tension: Vec<f64>,
    g: Vec<f64>,
    /// The rise each element is in, while taut after a re-tension.
    open: Vec<Option<usize>>,
    rises: Vec<Rise>,
    /// The rise the last located switch began or ended (none: a fall from the static state).
    latest: Option<usize>,
    returns: u64,
}

impl<'m> Switches<'m> {
    fn new(model: &'m CableModel, y0: &[f64]) -> Self {
        let mut s = Self {
            model,
            static_tension: Vec::new(),
            g: vec![0.0; model.switch_count()],
            open: vec![None; model.layout().elements()],
            rises: Vec::new(),
            latest: None,
            returns: 0,
        };
        s.evaluate(0.0, y0);
        s.static_tension = s.g[..model.layout().elements()].to_vec();
        s
    }

    fn evaluate(&mut self, t: f64, y: &[f64]) {
        let (q, p) = y.split_at(self.model.layout().nq());
        self.model.switches(t, q, p, &mut self.g);
    }
}

impl SampleSink for Switches<'_> {
    fn sample(&mut self, _t: f64, _y: &[f64]) -> std::io::Result<()> {
        Ok(())
    }

    fn accepted(&mut self, t: f64, y: &[f64]) -> std::io::Result<()> {
        self.evaluate(t, y);
        for (e, open) in self.open.iter().enumerate() {
            if let Some(k) = *open {
                let r = &mut self.rises[k];
                r.peak = r.peak.max(self.g[e]);
            }
        }
        if let Some(k) = self.latest {
            self.rises[k].returns += 1;
        }
        self.returns += 1;
        Ok(())
    }

    fn event(&mut self, _t: f64, _y: &[f64], index: usize, rising: bool) -> std::io::Result<()> {
        let Some(open) = self.open.get_mut(index) else {
            return Ok(());
        };
        if rising {
            self.rises.push(Rise {
                element: index,
                peak: 0.0,
                returns: 0,
            });
            *open = Some(self.rises.len() - 1);
        }
        // A fall: the steps after it belong to the bounce it ends (a hold removes both).
        self.latest = *open;
        if !rising {
            *open = None;
        }
        Ok(())
    }
}

/// Issue 25's candidate "a Zeno hold" would pay only if bounces of negligible energy made
/// the air lift's cost: they do not. Over the window at the case's defaults fewer than half
/// of the re-tensions are negligible ([`NEGLIGIBLE`]), and fewer than half of the solver's
/// returns follow one of them or its fall: "dominate" read as "more than half" (the 5x
/// target would need a hold to remove six of every seven steps). Measured over the window:
/// 112 of 1,060 re-tensions, 10 % of the returns, the median re-tension peaking at 23 % of
/// its static tension (over the case's 10 s: 9 % and 5 %; BENCHMARKS.md, "The air lift's
/// switches").
#[test]
fn the_air_lifts_re_tensions_are_not_zeno_bounces() {
    let loaded = air_lift(&[]);
    let case = loaded.case();
    let model = CableModel::new(case).expect("model");
    let mut sys = FirstOrderSystem::new(&model);
    let y0 = model.initial_state();
    let mut sink = Switches::new(&model, &y0);
    let sol = integrator_for(case.solver.method)
        .integrate(&mut sys, 0.0, &y0, &case.solver, WINDOW, &mut sink)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sol.t_end, WINDOW);
    let rises = &sink.rises;
    assert!(rises.len() > 100, "{} re-tensions", rises.len());
    let negligible = |r: &&Rise| r.peak < NEGLIGIBLE * sink.static_tension[r.element];
    let small = rises.iter().filter(negligible).count();
    let small_returns: u64 = rises.iter().filter(negligible).map(|r| r.returns).sum();
    let mut relative: Vec<f64> = rises
        .iter()
        .map(|r| r.peak / sink.static_tension[r.element])
        .collect();
    relative.sort_by(f64::total_cmp);
    println!(
        "{} re-tensions, {small} negligible, followed by {small_returns} of {} returns; \
         median peak {:.3} of static",
        rises.len(),
        sink.returns,
        relative[relative.len() / 2]
    );
    assert!(2 * small < rises.len(), "{small} of {}", rises.len());
    assert!(
        2 * small_returns < sink.returns,
        "{small_returns} of {}",
        sink.returns
    );
}

fn snap_and_slack(r: &RunResult) -> (f64, f64) {
    assert_eq!(r.summary.status, Status::Ok, "{:?}", r.summary.reason);
    assert_eq!(r.summary.t_reached, WINDOW);
    let s = r.summary.tension_statistics.as_ref().expect("statistics");
    (s.snap_max_N.expect("a snap"), s.slack_seconds)
}

/// An explicit peer at a fixed step pays nothing for the switches: RK45 with its step held
/// just inside its stability limit on the damped element modes (`3.3 / rate`, the rate the
/// method choice estimates, 26,300 1/s) and a tolerance so loose that the error test never
/// shortens a step takes exactly `t_end / h` steps through all the window's switches, and
/// meets issue 25's targets against IDA at rtol 1e-8: the snap within 1 %, the slack time
/// within 2 %, less the reference's own mesh error (0.54 % and 0.21 % against 40 elements
/// at the same `c`: BENCHMARKS.md, "air-lift's window"). Measured: 50,315 steps,
/// 0.002 % and 0.001 % off.
#[test]
fn a_fixed_explicit_step_at_its_stability_limit_meets_the_targets() {
    let rate = estimate(air_lift(&[]).case()).damped_rate;
    // 5 % inside the limit: the end of DOPRI5's real stability interval is about 3.3.
    let h = 0.95 * RK45_REAL_H / rate;
    let fixed = air_lift(&[
        "solver.method=\"rk45\"".to_string(),
        "solver.rtol=0.1".to_string(),
        format!("solver.max_step={h:e}"),
    ]);
    let reference = air_lift(&[
        "solver.method=\"ida\"".to_string(),
        "solver.rtol=1e-8".to_string(),
    ]);
    let f = run(&fixed, &RunSettings::default()).expect("fixed step");
    let r = run(&reference, &RunSettings::default()).expect("reference");
    let ((snap, slack), (snap_ref, slack_ref)) = (snap_and_slack(&f), snap_and_slack(&r));
    let steps = f.summary.stats.steps;
    let switches = f.summary.tension_statistics.as_ref().map(|s| s.switches);
    println!(
        "h {h:.4e} s: {steps} steps, {switches:?} switches; snap {snap:.1} N against \
         {snap_ref:.1}, slack {slack:.5} s against {slack_ref:.5}"
    );
    // Every step at `h`: `t_end / h` of them, and one more where round-off leaves a sliver.
    assert!(
        steps <= (WINDOW / h).ceil() as u64 + 1,
        "a step was shortened"
    );
    assert!(
        (snap / snap_ref - 1.0).abs() < 0.01 - 0.0054,
        "snap {snap} against {snap_ref}"
    );
    assert!(
        (slack / slack_ref - 1.0).abs() < 0.02 - 0.0021,
        "slack {slack} against {slack_ref}"
    );
}
