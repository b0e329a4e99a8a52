//! The anchored lower end (docs/model.md section 18): the grounded catenary against an independent
//! integration, the prescribed end node's Jacobian, the static state in discrete equilibrium.

use super::validation::model as validation_model;
use crate::model::catenary::{Catenary, Solution};
use crate::model::CableModel;
use crate::problem::{JacobianBlocks, SecondOrderProblem};

/// Integrate the elastic catenary's equilibrium from the anchor with classical RK4, as an
/// ODE in the unstretched arc length `s`: with `(H, V)` the tension's components (`H`
/// constant, `dV/ds = w` where suspended), `T = |(H, V)|`,
/// `dx/ds = (H/T)(1 + T/EA)`, `dz/ds = (V/T)(1 + T/EA)`. On the seabed (`V` would be
/// negative) the rope lies flat: `V = 0`, `dx/ds = 1 + H/EA`. Returns the fairlead's
/// `(x, z)`. Independent of the closed form: no asinh, no touchdown length.
fn integrate(line: &Catenary, h: f64, vf: f64, steps: usize) -> (f64, f64) {
    let (w, l, ea) = (line.weight, line.length, line.ea);
    let v_anchor = vf - w * l;
    let rhs = |s: f64| {
        let mut v = v_anchor + w * s;
        if line.seabed && v < 0.0 {
            v = 0.0;
        }
        let t = h.hypot(v);
        ((h / t) * (1.0 + t / ea), (v / t) * (1.0 + t / ea))
    };
    // The touchdown point is a kink of the integrand: split the integration there so RK4
    // keeps its order on both sides.
    let touchdown = if line.seabed && v_anchor < 0.0 {
        -v_anchor / w
    } else {
        0.0
    };
    let (mut x, mut z) = (0.0, 0.0);
    for (a, b) in [(0.0, touchdown), (touchdown, l)] {
        let ds = (b - a) / steps as f64;
        for k in 0..steps {
            let s = a + k as f64 * ds;
            let k1 = rhs(s);
            let k2 = rhs(s + 0.5 * ds);
            let k4 = rhs(s + ds);
            // k3 = k2: the integrand depends on s only.
            x += ds / 6.0 * (k1.0 + 4.0 * k2.0 + k4.0);
            z += ds / 6.0 * (k1.1 + 4.0 * k2.1 + k4.1);
        }
    }
    (x, z)
}

fn solved(line: Catenary) -> Solution {
    line.solve().unwrap_or_else(|e| panic!("{line:?}: {e}"))
}

#[test]
fn the_catenary_with_touchdown_lands_on_the_fairlead() {
    // The chain of the OrcaFlex cases, the Lindahl chain (nearly taut), a line mostly on
    // the seabed, one barely slack at the anchor (H small), and free-hanging ones.
    let w = 3323.3;
    let lines = [
        (410.0, w, 1.674e9, 400.0, 50.0, true),
        (1700.0, w, 1.674e9, 1500.0, 600.0, true),
        (33.0, 0.6996, 1e4, 32.554, 3.3, true),
        (1000.0, w, 1.674e9, 960.0, 50.0, true),
        // X_F(H = 0) = L - Z_F = 40 m: a span of 40.05 m leaves the anchor nearly slack.
        (100.0, 10.0, 1e6, 40.05, 60.0, true),
        (410.0, w, 1.674e9, 400.0, 50.0, false),
        (100.0, 10.0, 1e6, 60.0, 20.0, false),
    ];
    for (length, weight, ea, span, height, seabed) in lines {
        let line = Catenary {
            length,
            weight,
            ea,
            span,
            height,
            seabed,
        };
        let sol = solved(line);
        // RK4 with 20,000 steps per part: error ~ (ds)^4 |f''''| L, below 1e-12 L for
        // these smooth integrands (curvature radius H/w >= 1 m over steps of <= 0.1 m).
        let (x, z) = integrate(&line, sol.horizontal, sol.vertical, 20_000);
        let scale = span.max(height);
        assert!(
            (x - span).abs() <= 1e-6 * scale && (z - height).abs() <= 1e-6 * scale,
            "{line:?}: H {} V {} reaches ({x}, {z})",
            sol.horizontal,
            sol.vertical
        );
        // The closed-form shape agrees with the integration at the fairlead, and the
        // grounded length is where the vertical tension vanishes.
        let top = sol.point(length);
        assert!((top.x - span).abs() <= 1e-9 * scale && (top.z - height).abs() <= 1e-9 * scale);
        assert!((top.tension - sol.horizontal.hypot(sol.vertical)).abs() <= 1e-9 * top.tension);
        if length == 100.0 && seabed {
            assert!(
                sol.horizontal < 1e-2 * weight * length,
                "not slack: {sol:?}"
            );
        }
        if seabed {
            let grounded = (length - sol.vertical / weight).max(0.0);
            assert!((sol.grounded - grounded).abs() <= 1e-9 * length);
        }
    }
}

const CASE: &str = r#"
title = "anchored test"
[cable]
unstretched_length = 33.0
mass_per_length = 0.0818
axial_stiffness = 1.0e4
diameter = 3.654e-3
axial_damping = 2.0
[end]
condition = "anchored"
anchor = [3.3, 32.0, 2.0]
[tension]
model = "gravity"
[fluid]
density = 1000.0
viscosity = 1.0e-3
coefficients = { normal = 1.5, tangential = 0.3, added_mass = 1.4 }
[seabed]
depth = 3.3
cable_stiffness = 1.0e5
friction = 0.3
friction_speed = 0.3
[initial]
u = "static"
[model]
dimension = 3
elements = 12
[solver]
t_end = 1.0
[output]
interval = 0.1
"#;

fn model(overrides: &[&str]) -> CableModel {
    let sets: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let case = crate::case::parse(CASE, &sets).unwrap();
    CableModel::new(&case).unwrap()
}

#[test]
fn the_jacobian_of_an_anchored_line_matches_finite_differences() {
    // A winch paying out, a sheave moving in three directions, water and a seabed: the
    // prescribed node's displacement, rate and acceleration all change in time, and its
    // acceleration enters node n - 1 through the (tangent-dependent) added mass.
    for dims in ["model.dimension=3", "model.dimension=2"] {
        let mut set = vec![dims];
        if dims.ends_with('2') {
            set.push("end.anchor=[3.3, 32.0, 0.0]");
        }
        // The state: the static line, disturbed.
        let y0 = model(&set).initial_state();
        set.extend([
            "initial.u=\"zero\"",
            "motion.law=\"constant-speed\"",
            "motion.v0=0.2",
            "vessel.x=[{ amplitude = 0.2, period = 1.25, phase = 0.3 }]",
            "vessel.y=[{ amplitude = 0.2, period = 1.25, phase = 1.9 }]",
            "vessel.ramp=0.0",
        ]);
        if dims.ends_with('3') {
            set.push("vessel.z=[{ amplitude = 0.1, period = 1.7, phase = 0.0 }]");
            // The waterline 1 m down crosses the fourth element (docs/model.md 9.10).
            set.push("fluid.surface=1.0");
        }
        let model = model(&set);
        let nq = model.nq();
        let mut rng = crate::tests::support::Stream::new(7);
        let (q0, p0) = y0.split_at(nq);
        let q: Vec<f64> = q0
            .iter()
            .zip(rng.vec(nq, 0.02))
            .map(|(a, b)| a + b)
            .collect();
        let p: Vec<f64> = p0
            .iter()
            .zip(rng.vec(nq, 0.3))
            .map(|(a, b)| a + b)
            .collect();
        let pd = rng.vec(nq, 1.0);
        let t = 0.37;
        let mut jac = JacobianBlocks::zeros(nq, model.half_bandwidth());
        model.jacobian(t, &q, &p, &pd, &mut jac);
        super::jacobian::check_smooth_blocks(
            &model,
            t,
            [&q[..], &p[..], &pd[..]],
            &jac,
            [0.02, 0.3, 1.0],
            dims,
        );
    }
}

#[test]
fn the_static_anchored_line_is_in_discrete_equilibrium() {
    let model = model(&[]);
    let y = model.initial_state();
    let nq = model.nq();
    let mut h = vec![0.0; nq];
    model.forces(0.0, &y[..nq], &y[nq..], &mut h);
    // Newton stops at the round-off of the forces: a few ulps of the largest element
    // force (the fairlead tension, ~20 N) per row.
    let weight = 9.81 * 0.0818 * 33.0;
    let r = h.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(r <= 1e-9 * weight, "residual {r:e} N");
}

#[test]
fn a_line_too_long_for_its_anchor_is_refused() {
    // 1000 m of chain, 304 m from the anchor: 696 m would have to pile up on the seabed.
    let line = Catenary {
        length: 1000.0,
        weight: 3323.3,
        ea: 1.674e9,
        span: 300.0,
        height: 50.0,
        seabed: true,
    };
    let e = line.solve().unwrap_err();
    assert!(e.contains("too long") && e.contains("950"), "{e}");
}

#[test]
fn the_anchored_rows_are_those_of_a_free_end_moved_as_the_anchor_prescribes() {
    // The same line with a free lower end of negligible mass, its end node given the
    // anchored node's prescribed displacement, rate and acceleration: every row but the
    // end node's (which the anchored model does not have) is the same residual. This
    // checks the lifting, including the prescribed acceleration's inertia in node n - 1
    // (rho l M0 and the added mass).
    let moving = [
        "motion.law=\"constant-speed\"",
        "motion.v0=0.2",
        "vessel.x=[{ amplitude = 0.2, period = 1.25, phase = 0.3 }]",
        "vessel.y=[{ amplitude = 0.2, period = 1.25, phase = 1.9 }]",
        "vessel.z=[{ amplitude = 0.1, period = 1.7, phase = 0.0 }]",
        "vessel.ramp=0.0",
        "initial.u=\"zero\"",
    ];
    // No seabed: the random states reach below it.
    let text = CASE.split("[seabed]").next().unwrap().to_string()
        + &CASE[CASE.find("[initial]").unwrap()..];
    let parse = |text: &str, sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        CableModel::new(&crate::case::parse(text, &sets).unwrap()).unwrap()
    };
    let anchored = parse(&text, &moving);
    let mut free_sets = moving.to_vec();
    free_sets.extend(["end.condition=\"free\"", "end.mass=1e-9"]);
    let free = parse(&text.replace("anchor = [3.3, 32.0, 2.0]\n", ""), &free_sets);
    let nq = anchored.nq();
    assert_eq!(free.nq(), nq + 3);
    let mut s = crate::tests::support::Stream::new(3);
    let t = 0.41;
    use crate::model::anchor::Order;
    let q = s.vec(nq, 1.0);
    let p = s.vec(nq, 0.3);
    let pd = s.vec(nq, 2.0);
    let lift = |order, v: &[f64]| anchored.lifted(t, order, v).into_owned();
    let (ql, pl, pdl) = (
        lift(Order::Displacement, &q),
        lift(Order::Rate, &p),
        lift(Order::Acceleration, &pd),
    );
    let ra = crate::tests::support::residual(&anchored, t, &q, &p, &pd);
    let rf = crate::tests::support::residual(&free, t, &ql, &pl, &pdl);
    let scale = rf.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for i in 0..nq {
        // The end mass's weight g m = 1e-8 N in H, and round-off.
        assert!(
            (ra[i] - rf[i]).abs() <= 1e-7 + 1e-12 * scale,
            "row {i}: anchored {} free {}",
            ra[i],
            rf[i]
        );
    }
}

#[test]
fn the_anchored_hot_path_allocates_nothing() {
    // The force, mass, Jacobian and switch calls lift their arguments (the prescribed end
    // node) into the model's scratch buffers: after a first call, none allocates.
    // The Lindahl case: water, seabed, a moving sheave and the tension-only law.
    let model = validation_model("lindahl-t1.25.toml", &[]);
    let nq = model.nq();
    let y = model.initial_state();
    let (q, p) = y.split_at(nq);
    let pd = vec![0.1; nq];
    let mut h = vec![0.0; nq];
    let mut g = vec![0.0; model.switch_count()];
    let mut jac = JacobianBlocks::zeros(nq, model.half_bandwidth());
    let mut m = crate::banded::Banded::zeros(nq, model.half_bandwidth(), model.half_bandwidth());
    let mut calls = |t: f64| {
        model.forces(t, q, p, &mut h);
        model.mass(t, q, &mut m);
        model.jacobian(t, q, p, &pd, &mut jac);
        model.switches(t, q, p, &mut g);
    };
    calls(0.1);
    let n = super::allocations::counted(|| {
        for k in 0..10 {
            calls(0.1 + 0.01 * k as f64);
        }
    });
    assert_eq!(
        n, 0,
        "{n} allocations in 10 rounds of force, mass, Jacobian and switch calls"
    );
}

#[test]
fn the_static_probes_are_the_grounded_catenarys() {
    // probes.csv at the static start against the closed-form grounded catenary (no
    // friction): the touchdown point's arc length L_B (1 + H_F/EA) and position, the same
    // length laid on the seabed, and the anchor tension H_F, horizontal. The bounds are the
    // discretisation's (docs/model.md section 18.4):
    // - touchdown and laid length: the discrete line's last node on the seabed and first
    //   clear of it bracket the continuous touchdown, so the point where the straight
    //   element between them crosses the seabed's plane is within one element length `h`
    //   of it; the rope's sinking by `delta = w / k_c` moves the crossing a further
    //   `sqrt(2 H delta / w) = sqrt(2 H / k_c)` up the line (the catenary rises as
    //   `w s^2 / (2 H)` from touchdown). Bound: `h + sqrt(2 H / k_c)`.
    // - anchor tension: the end node carries its half element's lumped weight `W = w h / 2`
    //   (the anchor sits on the seabed's plane, where its spring carries nothing), so the
    //   reaction is `|(H, W)|`, above `H` by `W^2 / (2 H)`. The relaxed line's own `H`
    //   differs from the closed form's by the sinking (the grounded rope lies `delta` lower:
    //   the closed form with the fairlead `delta` higher, `|H(Z_F + delta) - H(Z_F)|`) and
    //   by the material law and mass convention of docs/model.md section 18.2, relative
    //   `O(H/EA)` (not a mesh effect: 7.9e-4 and 8.7e-4 on the Lindahl chain's 132 and 264
    //   elements, with `H/EA` = 2.0e-3). Bound: `W^2 / (2 H) + |H(Z_F + delta) - H(Z_F)| +
    //   H^2 / EA`.
    // - uplift angle: `atan(W / H)` below the horizontal from the lumped weight, and the
    //   rope dipping from the anchor on the seabed's plane to its sunk depth `delta` over
    //   the shorter of an element and the string-on-springs length `sqrt(H / k_c)`.
    for (case, sets) in [
        ("lindahl-t1.25.toml", vec![]),
        ("lindahl-t1.25.toml", vec!["model.elements=132"]),
        ("lindahl-t1.25.toml", vec!["model.elements=264"]),
        (
            "orcaflex-wd0200-a1.toml",
            vec![
                "vessel.x=[{ amplitude = 0.0, period = 10.0, phase = 0.0 }]",
                "model.elements=152",
            ],
        ),
        (
            "orcaflex-wd0200-a1.toml",
            vec!["vessel.x=[{ amplitude = 0.0, period = 10.0, phase = 0.0 }]"],
        ),
    ] {
        let model = validation_model(case, &sets);
        let (sol, horizontal) = crate::model::anchored_static::catenary(&model).unwrap();
        let c = model.case();
        let anchor = nalgebra::Vector3::from(c.end.anchor.unwrap());
        let (h_f, ea) = (sol.horizontal, sol.line.ea);
        let grounded = sol.grounded * (1.0 + h_f / ea);
        let exact_td = anchor + grounded * horizontal;
        let w = sol.line.weight;
        let h = c.cable.length / c.model.elements as f64 * (1.0 + h_f / ea);
        let k_c = c.seabed.as_ref().unwrap().cable_stiffness;
        let bound = h + (2.0 * h_f / k_c).sqrt();
        let delta = w / k_c;
        let sunk = crate::model::catenary::Catenary {
            height: sol.line.height + delta,
            ..sol.line
        };
        let sinking = (sunk.solve().unwrap().horizontal - h_f).abs();
        let dip = delta / h.min((h_f / k_c).sqrt());
        let y0 = model.initial_state();
        let mut writer = crate::output::ProbeWriter::in_memory(&model, &c.output.probes).keep();
        use crate::solver::SampleSink;
        writer.sample(0.0, &y0).unwrap();
        let table = writer.kept().unwrap();
        let col = |name: &str| table.column(name).unwrap_or_else(|| panic!("{name}"))[0];
        let (arc, laid) = (col("s@touchdown"), col("laid"));
        let at = [col("x@touchdown"), col("y@touchdown"), col("z@touchdown")];
        let (tension, angle) = (col("N@anchor"), col("angle@anchor"));
        let miss = (nalgebra::Vector3::from(at) - exact_td).norm();
        let half = 0.5 * w * h;
        eprintln!(
            "{case}: touchdown s {arc:.6} m (closed form {grounded:.6}, {:+.4} m), \
             position off by {miss:.4} m, laid {laid:.6} m ({:+.4} m), bound {bound:.4} m; \
             anchor tension {tension:.6} N (H_F {h_f:.6}, {:+.4e} relative, bound {:.4e}), \
             angle {angle:.4} deg (bound {:.4} deg)",
            arc - grounded,
            laid - grounded,
            tension / h_f - 1.0,
            (half * half / (2.0 * h_f) + sinking + h_f * h_f / ea) / h_f,
            ((half / h_f).atan() + dip.atan()).to_degrees()
        );
        assert!((arc - grounded).abs() <= bound, "{case}: touchdown arc");
        assert!(miss <= bound, "{case}: touchdown position");
        assert!((laid - grounded).abs() <= bound, "{case}: laid length");
        assert!(
            (tension - h_f).abs() <= half * half / (2.0 * h_f) + sinking + h_f * h_f / ea,
            "{case}: anchor tension"
        );
        assert!(
            angle.to_radians().abs() <= (half / h_f).atan() + dip.atan(),
            "{case}: uplift angle"
        );
        assert_eq!(tension, model.tension_at(0.0, &y0, 1.0));
    }
}
