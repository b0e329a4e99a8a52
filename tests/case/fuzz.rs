//! Property tests over the case parser and validator (issue #5 item 3): noise and mutated cases
//! never panic, and every accepted case has a finite RHS at t = 0 (`PROPTEST_CASES` for longer).

use drumline::case::parse;
use drumline::model::CableModel;
use drumline::problem::FirstOrderSystem;
use proptest::prelude::*;
use proptest::test_runner::{FileFailurePersistence, TestRunner};

/// Valid starting points: the catalogue base and every paper figure's kind of case.
const SEEDS: &[&str] = &[
    include_str!("../bad-cases/base.toml.ok"),
    include_str!("../../cases/paper/fig04_2d_tension_consistent.toml"),
    include_str!("../../cases/paper/fig07_pendulum.toml"),
    include_str!("../../cases/paper/fig08_guided.toml"),
    include_str!("../../cases/paper/fig09_retract.toml"),
    include_str!("../../cases/paper/fig10_current_z.toml"),
    include_str!("../../cases/paper/fig12_payout.toml"),
    include_str!("../../cases/paper/fig13_underwater.toml"),
    include_str!("../../cases/stiff/fig06_retract_ea1e10.toml"),
];

/// Every valid key path, and a few invalid ones.
const KEYS: &[&str] = &[
    "title",
    "cable.length",
    "cable.mass_per_length",
    "cable.axial_stiffness",
    "cable.diameter",
    "end.condition",
    "end.mass",
    "end.weight",
    "tension.model",
    "tension.gravity",
    "tension.value",
    "motion.law",
    "motion.v0",
    "motion.v1",
    "motion.omega",
    "motion.omega_ratio",
    "motion.min_length",
    "model.dimension",
    "model.strain",
    "model.elements",
    "initial.rate",
    "initial.u",
    "initial.v",
    "initial.w",
    "initial.u.shape",
    "initial.v.amplitude",
    "fluid",
    "fluid.density",
    "fluid.viscosity",
    "fluid.current",
    "fluid.current.depths",
    "fluid.current.velocities",
    "fluid.coefficients",
    "fluid.coefficients.normal",
    "solver.method",
    "solver.rtol",
    "solver.atol",
    "solver.atol_q",
    "solver.atol_p",
    "solver.t_end",
    "solver.max_steps",
    "solver.max_order",
    "solver.initial_step",
    "solver.max_step",
    "solver.stab_lim_det",
    "output.interval",
    "output.probes",
    "cable",
    "solver",
    "cable.lenght",
    "nonsense.key",
];

const WORDS: &[&str] = &[
    "fixed",
    "free",
    "guided",
    "gravity",
    "constant",
    "constant-speed",
    "sinusoidal",
    "nonlinear",
    "linear",
    "fixed-x",
    "fixed-node",
    "zero",
    "sine",
    "tension-consistent",
    "rk45",
    "cvode",
    "ida",
    "webster",
    "",
    "0.5",
    "nan",
];

/// A float written in TOML syntax.
fn toml_float(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:e}")
    }
}

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            1e-12,
            1e-9,
            1e-6,
            1e-3,
            0.005,
            0.01,
            0.25,
            0.5,
            1.0,
            -1.0,
            2.0,
            9.81,
            100.0,
            1025.0,
            1e4,
            1e5,
            1e10,
            1e15,
            1e16,
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ])
        .prop_map(toml_float),
        any::<f64>().prop_map(toml_float),
        (-1e3..1e3f64).prop_map(toml_float),
        prop::sample::select(vec![
            -1i64,
            0,
            1,
            2,
            3,
            4,
            5,
            6,
            17,
            64,
            4096,
            100_000_000,
            i64::MAX,
            i64::MIN
        ])
        .prop_map(|i| i.to_string()),
    ]
}

fn value() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        4 => number(),
        2 => prop::sample::select(WORDS).prop_map(|w| format!("\"{w}\"")),
        1 => any::<bool>().prop_map(|b| b.to_string()),
        1 => "[a-z\"\\[\\]{}=, .0-9-]{0,12}",
    ];
    leaf.prop_recursive(2, 12, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(|v| format!("[{}]", v.join(", "))),
            (prop::sample::select(WORDS), prop::option::of(number()),).prop_map(|(shape, amp)| {
                match amp {
                    Some(a) => format!("{{ shape = \"{shape}\", amplitude = {a} }}"),
                    None => format!("{{ shape = \"{shape}\" }}"),
                }
            }),
            prop::collection::vec(
                (
                    prop::sample::select(
                        &[
                            "density",
                            "viscosity",
                            "current",
                            "normal",
                            "depths",
                            "velocities",
                            "shape"
                        ][..]
                    ),
                    inner
                ),
                0..3
            )
            .prop_map(|kv| {
                let body: Vec<String> = kv.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                format!("{{ {} }}", body.join(", "))
            }),
        ]
    })
}

/// One edit of a valid case: an override, or a change to the text.
#[derive(Debug, Clone)]
enum Mutation {
    Set(String),
    DeleteLine(usize),
    ReplaceNumber(usize, String),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (prop::sample::select(KEYS), value()).prop_map(|(k, v)| Mutation::Set(format!("{k}={v}"))),
        2 => any::<usize>().prop_map(Mutation::DeleteLine),
        2 => (any::<usize>(), number()).prop_map(|(i, n)| Mutation::ReplaceNumber(i, n)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn apply(text: &str, mutations: &[Mutation]) -> (String, Vec<String>) {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut sets = Vec::new();
    for m in mutations {
        match m {
            Mutation::Set(s) => sets.push(s.clone()),
            Mutation::DeleteLine(i) if !lines.is_empty() => {
                let i = i % lines.len();
                lines.remove(i);
            }
            Mutation::ReplaceNumber(i, n) => {
                // The i-th `= <number>` assignment gets a new value.
                let numeric: Vec<usize> = (0..lines.len())
                    .filter(|&k| {
                        lines[k].split_once('=').is_some_and(|(_, v)| {
                            v.trim()
                                .starts_with(|c: char| c.is_ascii_digit() || c == '-')
                        })
                    })
                    .collect();
                if !numeric.is_empty() {
                    let k = numeric[i % numeric.len()];
                    let key = lines[k].split_once('=').unwrap().0.to_string();
                    lines[k] = format!("{key}= {n}");
                }
            }
            Mutation::Truncate(i) if !lines.is_empty() => {
                let keep = i % lines.len();
                lines.truncate(keep.max(1));
            }
            _ => {}
        }
    }
    (lines.join("\n"), sets)
}

/// An accepted case must build and evaluate: the property the fuzzing guards.
fn accepted_case_evaluates(text: &str, sets: &[String]) -> Result<(), TestCaseError> {
    let Ok(case) = parse(text, sets) else {
        return Ok(());
    };
    let model = CableModel::new(&case)
        .map_err(|e| TestCaseError::fail(format!("accepted case does not build: {e}\n{case:?}")))?;
    let mut system = FirstOrderSystem::new(&model);
    let y = model.initial_state();
    let mut ydot = vec![0.0; y.len()];
    system
        .rhs(0.0, &y, &mut ydot)
        .map_err(|e| TestCaseError::fail(format!("rhs fails: {e}\n{case:?}")))?;
    prop_assert!(
        ydot.iter().all(|v| v.is_finite()),
        "non-finite rhs for an accepted case\n{case:?}"
    );
    Ok(())
}

/// `default` cases, or `PROPTEST_CASES` if set; failures are kept in
/// `tests/case/fuzz.proptest-regressions` and replayed first.
fn config(default: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "tests/case/fuzz.proptest-regressions",
        ))),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config(2048))]

    #[test]
    fn arbitrary_text_never_panics(text in any::<String>()) {
        let _ = parse(&text, &[]);
    }

    #[test]
    fn toml_shaped_noise_never_panics(
        lines in prop::collection::vec(
            prop_oneof![
                prop::sample::select(&["[cable]", "[end]", "[motion]", "[model]", "[initial]", "[fluid]", "[solver]", "[output]", "[[cable]]", "[fluid.current]"][..]).prop_map(String::from),
                (prop::sample::select(KEYS), value()).prop_map(|(k, v)| format!("{} = {v}", k.rsplit('.').next().unwrap())),
                (prop::sample::select(KEYS), value()).prop_map(|(k, v)| format!("{k} = {v}")),
            ],
            0..30,
        ),
        sets in prop::collection::vec((prop::sample::select(KEYS), value()).prop_map(|(k, v)| format!("{k}={v}")), 0..3),
    ) {
        let text = lines.join("\n");
        accepted_case_evaluates(&text, &sets)?;
    }
}

#[test]
fn mutated_valid_cases_are_refused_or_evaluate() {
    let mut runner = TestRunner::new(config(8192));
    let accepted = std::cell::Cell::new(0u32);
    let tried = std::cell::Cell::new(0u32);
    let strategy = (0..SEEDS.len(), prop::collection::vec(mutation(), 1..4));
    let started = std::time::Instant::now();
    let result = runner.run(&strategy, |(seed, mutations)| {
        let (text, sets) = apply(SEEDS[seed], &mutations);
        tried.set(tried.get() + 1);
        if parse(&text, &sets).is_ok() {
            accepted.set(accepted.get() + 1);
        }
        accepted_case_evaluates(&text, &sets)
    });
    eprintln!(
        "mutated cases: {} tried, {} accepted and evaluated, {:.2} s",
        tried.get(),
        accepted.get(),
        started.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("{e}");
    }
    // The mutations must leave a fair share of cases valid, or the property is vacuous:
    // about a third of them are overrides of one key, many to valid values.
    assert!(
        accepted.get() * 20 >= tried.get(),
        "only {} of {} mutated cases accepted",
        accepted.get(),
        tried.get()
    );
}

#[test]
fn every_seed_is_valid() {
    for (i, seed) in SEEDS.iter().enumerate() {
        parse(seed, &[]).unwrap_or_else(|e| panic!("seed {i}: {e}"));
    }
}

/// The corners of the accepted envelope (`src/case/ranges.rs`: the smallest and largest
/// length, mass per length, axial stiffness, end mass and gravity, with the largest
/// initial amplitude, in every model variant) all evaluate: the bounds are where the
/// parser promises that the model's products stay finite.
#[test]
fn corners_of_the_accepted_envelope_evaluate() {
    let lengths = [1e-6, 1e5];
    let rhos = [1e-9, 1e6];
    let eas = [1e-6, 1e15];
    let masses = [1e-12, 1e12];
    let gravities = [1e-3, 1e3];
    let mut evaluated = 0;
    for l in lengths {
        for rho in rhos {
            for ea in eas {
                for m in masses {
                    for g in gravities {
                        for end in ["fixed", "free", "guided"] {
                            for dim in [1, 2, 3] {
                                for strain in ["linear", "nonlinear"] {
                                    let u = if dim > 1 {
                                        "u = { shape = \"tension-consistent\" }"
                                    } else {
                                        ""
                                    };
                                    let text = format!(
                                        "[cable]\nlength = {l:e}\nmass_per_length = {rho:e}\naxial_stiffness = {ea:e}\n\
                                         [end]\ncondition = \"{end}\"\nmass = {m:e}\n\
                                         [tension]\ngravity = {g:e}\n\
                                         [model]\ndimension = {dim}\nstrain = \"{strain}\"\n\
                                         [initial]\nv = {{ shape = \"sine\", amplitude = {l:e} }}\n{u}\n\
                                         [solver]\nt_end = 1.0\n"
                                    );
                                    parse(&text, &[]).unwrap_or_else(|e| panic!("{e}\n{text}"));
                                    accepted_case_evaluates(&text, &[])
                                        .unwrap_or_else(|e| panic!("{e}\n{text}"));
                                    evaluated += 1;
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    assert_eq!(evaluated, 32 * 18);
}

/// The corners of the accepted fluid envelope (density, viscosity, diameter, current,
/// coefficient law) on the lightest and heaviest cables, 2-D and 3-D, with motion.
#[test]
fn corners_of_the_accepted_fluid_envelope_evaluate() {
    let mut evaluated = 0;
    for rho in [1e-9, 1e6] {
        for density in [1e-6, 1e5] {
            for viscosity in [1e-12, 1e6] {
                for d in [1e-6, 1e2] {
                    for current in ["[0, 0, 0]", "[1e3, -1e3, 1e3]"] {
                        for coefficients in [
                            "\"webster\"",
                            "{ normal = 1e3, tangential = 1e3, added_mass = 1e3 }",
                        ] {
                            for dim in [2, 3] {
                                let text = format!(
                                    "[cable]\nlength = 0.5\nmass_per_length = {rho:e}\naxial_stiffness = 1e4\ndiameter = {d:e}\n\
                                     [end]\ncondition = \"free\"\nweight = 100\n\
                                     [motion]\nlaw = \"constant-speed\"\nv0 = -1e4\n\
                                     [model]\ndimension = {dim}\n\
                                     [initial]\nv = {{ shape = \"linear\", amplitude = 0.5 }}\nu = {{ shape = \"tension-consistent\" }}\n\
                                     [fluid]\ndensity = {density:e}\nviscosity = {viscosity:e}\ncurrent = {current}\ncoefficients = {coefficients}\nbuoyancy = false\n\
                                     [solver]\nt_end = 1e-5\n"
                                );
                                parse(&text, &[]).unwrap_or_else(|e| panic!("{e}\n{text}"));
                                accepted_case_evaluates(&text, &[])
                                    .unwrap_or_else(|e| panic!("{e}\n{text}"));
                                evaluated += 1;
                            }
                        }
                    }
                }
            }
        }
    }
    assert_eq!(evaluated, 128);
}

/// Discards samples, counting them.
struct Count(usize);

impl drumline::solver::SampleSink for Count {
    fn sample(&mut self, _t: f64, _y: &[f64]) -> std::io::Result<()> {
        self.0 += 1;
        Ok(())
    }
}

/// Issue #5: a case that `check` accepts either runs or fails with a clear error. Each
/// accepted mutated case is integrated by its own method for at most 40 steps (enough to
/// exercise start-up, step control and sampling; a full run is the CLI's business):
/// the integrator must return, and a failure must say what happened.
#[test]
fn accepted_cases_run_or_fail_with_a_message() {
    let mut runner = TestRunner::new(config(1024));
    let ran = std::cell::Cell::new(0u32);
    let capped = std::cell::Cell::new(0u32);
    let other = std::cell::RefCell::new(Vec::<String>::new());
    let strategy = (0..SEEDS.len(), prop::collection::vec(mutation(), 1..3));
    let started = std::time::Instant::now();
    let result = runner.run(&strategy, |(seed, mutations)| {
        let (text, sets) = apply(SEEDS[seed], &mutations);
        let Ok(case) = parse(&text, &sets) else {
            return Ok(());
        };
        let model = CableModel::new(&case).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let mut system = FirstOrderSystem::new(&model);
        let y0 = model.initial_state();
        let mut opts = case.solver;
        opts.max_steps = opts.max_steps.min(40);
        let mut integrator = drumline::solver::integrator_for(opts.method);
        let mut sink = Count(0); // samples before a failure are the run's business
        ran.set(ran.get() + 1);
        match integrator.integrate(
            &mut system,
            0.0,
            &y0,
            &opts,
            case.output.interval,
            &mut sink,
        ) {
            Ok(s) => {
                prop_assert!(s.y_end.iter().all(|v| v.is_finite()));
                // interval <= t_end is enforced, so a finished run sampled both ends.
                prop_assert!(sink.0 >= 2, "{} samples", sink.0);
            }
            Err(e) => {
                if matches!(e.kind, drumline::solver::FailureKind::TooManySteps(_)) {
                    capped.set(capped.get() + 1);
                } else {
                    other.borrow_mut().push(e.to_string());
                }
                prop_assert!(e.to_string().len() > 20, "terse failure: {e}");
            }
        }
        Ok(())
    });
    let other = other.into_inner();
    eprintln!(
        "accepted mutated cases integrated: {}, {} stopped at the 40-step cap, {} other failures, {:.2} s",
        ran.get(),
        capped.get(),
        other.len(),
        started.elapsed().as_secs_f64()
    );
    for e in other.iter().take(5) {
        eprintln!("  {e}");
    }
    if let Err(e) = result {
        panic!("{e}");
    }
}
