//! The resolved case written back as a case file (`check --resolved`, `--json`, `summary.json`):
//! loading it gives the same [`Case`] (docs/case-keys.md, "Commands and exit codes").

use super::names::*;
use crate::config::*;
use std::path::Path;
use toml_edit::{value, Array, DocumentMut, InlineTable, Item, Table, Value};

/// The case file of `case`; `base` is the directory the original case's files
/// (`vessel.file`) are relative to. Absolute tolerances derived from the case's scales
/// (`crate::estimate::tolerance`) are left out, since loading the file derives them again
/// from the same values (a comment states them); a recorded vessel motion is named by its
/// file's absolute path, so that the file can be read from anywhere.
pub fn to_toml(case: &Case, base: &Path) -> String {
    let mut doc = DocumentMut::new();
    doc["title"] = value(case.title.as_str());
    doc["cable"] = Item::Table(cable(&case.cable));
    doc["end"] = Item::Table(end(&case.end));
    doc["tension"] = Item::Table(tension(case));
    let mut motion_table = motion(case);
    if let Some(c) = &case.compensation {
        motion_table.insert("compensation", Item::Table(compensation(c)));
    }
    doc["motion"] = Item::Table(motion_table);
    doc["model"] = Item::Table(model(&case.model));
    doc["initial"] = Item::Table(initial(&case.initial));
    if let Some(f) = &case.fluid {
        doc["fluid"] = Item::Table(fluid(f));
    }
    if let Some(w) = &case.vessel.waves {
        doc["sea"] = Item::Table(sea(&w.source));
    }
    if case.vessel.moves() || case.vessel.compensator.is_some() {
        doc["vessel"] = Item::Table(vessel(&case.vessel, base));
    }
    if let Some(b) = &case.seabed {
        doc["seabed"] = Item::Table(seabed(b));
    }
    doc["solver"] = Item::Table(solver(&case.solver, case.request.method.is_none()));
    doc["output"] = Item::Table(output(&case.output));
    let mut text = format!(
        "# The resolved case (drumline {}): every default filled in, SI units.\n",
        env!("CARGO_PKG_VERSION")
    );
    text.push_str(&doc.to_string());
    text
}

/// The resolved case as JSON: the case file of [`to_toml`], key for key.
pub fn to_json(case: &Case, base: &Path) -> serde_json::Value {
    let table: toml::Table = toml::from_str(&to_toml(case, base))
        .expect("the resolved case is valid TOML: it is written by toml_edit");
    serde_json::to_value(table).expect("a TOML table has a JSON form")
}

/// A number as a person writes it: plain for moderate magnitudes, with an exponent
/// otherwise (`4e7`, `1e-6`); both are the shortest text that reads back to the same
/// `f64`.
fn number(x: f64) -> Value {
    let text = if x == 0.0 || (1e-4..1e6).contains(&x.abs()) {
        format!("{x:?}")
    } else {
        format!("{x:e}")
    };
    text.parse()
        .unwrap_or_else(|_| unreachable!("`{text}` is a TOML float"))
}

fn num(x: f64) -> Item {
    Item::Value(number(x))
}

fn table(entries: Vec<(&str, Item)>) -> Table {
    let mut t = Table::new();
    for (k, v) in entries {
        t.insert(k, v);
    }
    t
}

fn inline(entries: Vec<(&str, Value)>) -> Value {
    let mut t = InlineTable::new();
    for (k, v) in entries {
        t.insert(k, v);
    }
    Value::InlineTable(t)
}

fn vector(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|&x| number(x)).collect::<Array>())
}

fn cable(c: &Cable) -> Table {
    let mut entries = vec![
        ("length", num(c.length)),
        ("mass_per_length", num(c.mass_per_length)),
        ("axial_stiffness", num(c.axial_stiffness)),
    ];
    if let Some(d) = c.diameter {
        entries.push(("diameter", num(d)));
    }
    // The damping as the case gave it, so that it resolves the same again; drumline's
    // default (`check` says so on its own line) is left to be derived again.
    match c.damping_source {
        DampingSource::Given => entries.push(("axial_damping", num(c.axial_damping))),
        DampingSource::FirstMode { ratio } => entries.push(("axial_damping_ratio", num(ratio))),
        DampingSource::Segment {
            ratio,
            by_default: false,
        } => entries.push(("segment_damping_ratio", num(ratio))),
        DampingSource::Segment {
            by_default: true, ..
        } => {}
    }
    entries.push(("compression", value(name_of(&COMPRESSIONS, c.compression))));
    table(entries)
}

fn end(e: &End) -> Table {
    let mut entries = vec![
        ("condition", value(name_of(&END_CONDITIONS, e.condition))),
        ("mass", num(e.mass)),
        ("volume", num(e.body.volume)),
        ("added_mass", num(e.body.added_mass)),
    ];
    if let Some(d) = e.body.drag {
        let drag = inline(vec![
            ("area", number(d.area)),
            ("coefficient", number(d.coefficient)),
        ]);
        entries.push(("drag", Item::Value(drag)));
    }
    if let Some(a) = e.anchor {
        entries.push(("anchor", Item::Value(vector(&a))));
    }
    table(entries)
}

fn tension(case: &Case) -> Table {
    let constant = matches!(case.tension, Tension::Constant { .. });
    let mut entries = vec![
        ("model", value(name_of(&TENSION_MODELS, constant))),
        ("gravity", num(case.gravity)),
    ];
    if let Tension::Constant { value: h } = case.tension {
        entries.push(("value", num(h)));
    }
    table(entries)
}

/// The law of `m` and its numeric parameters with their keys (a table's file is not one:
/// [`motion`] and [`motion_text`] add it).
fn motion_law(m: &Motion) -> (Law, Vec<(&'static str, f64)>) {
    match m {
        // A program's law keys are its stages' (stages.rs resolve_into).
        Motion::Fixed | Motion::Program(_) => (Law::Fixed, vec![]),
        &Motion::Profile {
            v0,
            max_accel,
            max_jerk,
            target_length,
        } => {
            let mut p = vec![("v0", v0), ("max_accel", max_accel), ("max_jerk", max_jerk)];
            p.extend(target_length.map(|l| ("target_length", l)));
            (Law::Profile, p)
        }
        Motion::Table(_) => (Law::Table, vec![]),
        Motion::Tension(w) => {
            let mut p: Vec<(&'static str, f64)> = vec![];
            if w.set_point.is_none() {
                p.push(("tension", w.tension));
            }
            p.extend([
                ("inertia", w.inertia),
                ("drum_radius", w.drum_radius),
                ("max_accel", w.max_accel),
                ("deadband", w.deadband),
            ]);
            p.extend(
                Some(w.max_speed)
                    .filter(|v| v.is_finite())
                    .map(|v| ("max_speed", v)),
            );
            p.extend(w.max_length.map(|l| ("max_length", l)));
            (Law::Tension, p)
        }
        &Motion::ConstantSpeed { v0 } => (Law::ConstantSpeed, vec![("v0", v0)]),
        &Motion::Sinusoidal { v0, v1, omega } => (
            Law::Sinusoidal,
            vec![("v0", v0), ("v1", v1), ("omega", omega)],
        ),
    }
}

fn motion(case: &Case) -> Table {
    let (law, params) = motion_law(&case.motion);
    let mut entries = vec![("law", value(name_of(&MOTION_LAWS, law)))];
    if let Motion::Table(t) = &case.motion {
        entries.push(("file", value(t.file.as_str())));
    }
    if let Motion::Tension(w) = &case.motion {
        if let Some(s) = &w.set_point {
            entries.push(("file", value(s.file.as_str())));
        }
        if w.gains != [0.0, 0.0] {
            let gains: Array = w.gains.iter().map(|&g| number(g)).collect();
            entries.push(("gains", value(gains)));
        }
    }
    entries.extend(params.into_iter().map(|(k, x)| (k, num(x))));
    entries.push(("min_length", num(case.min_length)));
    let mut t = table(entries);
    super::stages::resolve_into(case, &mut t, |m| {
        let (law, params) = motion_law(m);
        let mut entries = vec![("law", value(name_of(&MOTION_LAWS, law)))];
        if let Motion::Table(t) = m {
            entries.push(("file", value(t.file.as_str())));
        }
        entries.extend(params.into_iter().map(|(k, x)| (k, num(x))));
        table(entries)
    });
    t
}

/// The axial motion as a case file gives it, for messages:
/// `motion.law = "constant-speed", v0 = 1 m/s`.
pub(crate) fn motion_text(m: &Motion) -> String {
    if let Motion::Program(p) = m {
        return format!("[[motion.stage]] ({} length stages)", p.stages.len());
    }
    let (law, params) = motion_law(m);
    let mut text = format!("motion.law = \"{}\"", name_of(&MOTION_LAWS, law));
    if let Motion::Table(t) = m {
        text.push_str(&format!(", file = \"{}\"", t.file));
    }
    if let Motion::Tension(w) = m {
        if let Some(s) = &w.set_point {
            text.push_str(&format!(", file = \"{}\" (t, tension)", s.file));
        }
        if w.gains != [0.0, 0.0] {
            text.push_str(&format!(", gains = [{}, {}]", w.gains[0], w.gains[1]));
        }
    }
    for (k, x) in params {
        let unit = match k {
            "omega" => "rad/s",
            "max_accel" => "m/s^2",
            "max_jerk" => "m/s^3",
            "target_length" | "max_length" | "drum_radius" => "m",
            "tension" | "deadband" => "N",
            "inertia" => "kg m^2",
            _ => "m/s",
        };
        text.push_str(&format!(", {k} = {} {unit}", number(x).to_string().trim()));
    }
    text
}

fn model(m: &Discretisation) -> Table {
    let dimension = m.dimension.components().len() as i64;
    let mut entries = vec![
        ("dimension", value(dimension)),
        ("strain", value(name_of(&STRAINS, m.strain))),
        ("elements", value(m.elements as i64)),
    ];
    // The mesh limits only where set (docs/long-payouts.md).
    let limits = [
        ("max_element_length", m.max_element_length),
        ("min_element_length", m.min_element_length),
        ("end_element_length", m.end_element_length),
    ];
    entries.extend(
        limits
            .into_iter()
            .filter_map(|(k, x)| x.map(|x| (k, num(x)))),
    );
    table(entries)
}

fn shape(s: Shape) -> Item {
    let (kind, amplitude) = match s {
        Shape::Zero => (ShapeKind::Zero, None),
        Shape::Sine { amplitude } => (ShapeKind::Sine, Some(amplitude)),
        Shape::Linear { amplitude } => (ShapeKind::Linear, Some(amplitude)),
        Shape::TensionConsistent { b } => (ShapeKind::TensionConsistent, Some(b)),
        Shape::Static => (ShapeKind::Static, None),
    };
    let name = name_of(&SHAPES, kind);
    match amplitude {
        None => value(name),
        Some(a) => Item::Value(inline(vec![
            ("shape", name.into()),
            ("amplitude", number(a)),
        ])),
    }
}

fn initial(i: &Initial) -> Table {
    table(vec![
        ("rate", value(name_of(&RATES, i.rate))),
        ("u", shape(i.u)),
        ("v", shape(i.v)),
        ("w", shape(i.w)),
    ])
}

fn fluid(f: &Fluid) -> Table {
    let current = match &f.current {
        Current::Uniform(c) => vector(c),
        Current::Profile { depths, velocities } => inline(vec![
            ("depths", vector(depths)),
            (
                "velocities",
                Value::Array(velocities.iter().map(|v| vector(v)).collect()),
            ),
        ]),
    };
    let coefficients = match f.coefficients {
        Coefficients::Webster => WEBSTER.into(),
        Coefficients::Constant {
            normal,
            tangential,
            added_mass,
            axial_added_mass,
        } => inline(vec![
            ("normal", number(normal)),
            ("tangential", number(tangential)),
            ("added_mass", number(added_mass)),
            ("axial_added_mass", number(axial_added_mass)),
        ]),
    };
    let mut t = table(vec![
        ("density", num(f.density)),
        ("viscosity", num(f.viscosity)),
        ("current", Item::Value(current)),
        ("coefficients", Item::Value(coefficients)),
        ("buoyancy", value(f.buoyancy)),
    ]);
    if let Some(surface) = f.surface {
        t.insert("surface", num(surface));
    }
    t
}

fn vessel(v: &Vessel, base: &Path) -> Table {
    let mut entries = Vec::new();
    for (name, terms) in [("x", &v.x), ("y", &v.y), ("z", &v.z)] {
        if terms.is_empty() {
            continue;
        }
        let array: Array = terms
            .iter()
            .map(|s| {
                inline(vec![
                    ("amplitude", number(s.amplitude)),
                    ("period", number(s.period)),
                    ("phase", number(s.phase)),
                ])
            })
            .collect();
        entries.push((name, Item::Value(Value::Array(array))));
    }
    if let Some(r) = &v.record {
        let path = base.join(&r.file);
        let path = std::fs::canonicalize(&path).unwrap_or(path);
        entries.push(("file", value(path.display().to_string())));
    }
    if let Some(w) = &v.waves {
        let s = &w.source;
        entries.push(("rao", value(s.rao.as_str())));
        entries.push(("sheave", Item::Value(vector(&s.sheave))));
        entries.push(("heading", num(s.vessel_heading)));
    }
    entries.push(("ramp", num(v.ramp)));
    let mut t = table(entries);
    if let Some(c) = &v.compensator {
        t.insert(
            "compensator",
            Item::Table(table(vec![
                ("stroke", num(c.stroke)),
                ("gas_volume", num(c.gas_volume)),
                ("precharge", num(c.precharge)),
                ("polytropic", num(c.polytropic)),
                ("piston_area", num(c.piston_area)),
                ("mass", num(c.mass)),
                ("damping", num(c.damping)),
                ("friction", num(c.friction)),
            ])),
        );
    }
    t
}

/// `[sea]`, every default filled in (the RAO's keys are in `[vessel]`).
fn sea(s: &SeaSource) -> Table {
    let mut entries = Vec::new();
    if let Some(r) = &s.random {
        match r.jonswap_gamma {
            Some(gamma) => {
                entries.push(("spectrum", value("jonswap")));
                entries.push(("gamma", num(gamma)));
            }
            None => entries.push(("spectrum", value("pierson-moskowitz"))),
        }
        entries.extend([
            ("hs", num(r.hs)),
            ("tp", num(r.tp)),
            ("seed", value(r.seed as i64)),
            ("components", value(r.components as i64)),
            ("min_period", num(r.min_period)),
            ("max_period", num(r.max_period)),
        ]);
    }
    entries.push(("heading", num(s.heading)));
    if !s.waves.is_empty() {
        let waves: Array = s
            .waves
            .iter()
            .map(|&[height, period, heading, phase]| {
                inline(vec![
                    ("height", number(height)),
                    ("period", number(period)),
                    ("heading", number(heading)),
                    ("phase", number(phase)),
                ])
            })
            .collect();
        entries.push(("waves", Item::Value(Value::Array(waves))));
    }
    table(entries)
}

fn compensation(c: &Compensation) -> Table {
    table(vec![
        ("efficiency", num(c.efficiency)),
        ("lag", num(c.lag)),
        ("max_speed", num(c.max_speed)),
        ("max_accel", num(c.max_accel)),
    ])
}

/// The comment above a method `auto` chose.
const AUTO_NOTE: &str =
    "# Chosen by solver.method = \"auto\" (summary.json method_reason says why):\n";

fn solver(s: &SolverOptions, auto: bool) -> Table {
    let mut t = table(vec![
        ("method", value(s.method.name())),
        ("rtol", num(s.rtol)),
    ]);
    // The method `auto` chose is written as the method: the resolved case runs the same
    // way whatever a later version's choice would be.
    if auto {
        if let Some(mut key) = t.key_mut("method") {
            key.leaf_decor_mut().set_prefix(AUTO_NOTE);
        }
    }
    let mut derived = Vec::new();
    for (key, atol) in [("atol_q", s.atol_q), ("atol_p", s.atol_p)] {
        match atol {
            AbsTolerance::Value(a) => {
                t.insert(key, num(a));
            }
            AbsTolerance::Scaled(scale) => derived.push(format!(
                "{key} = rtol * [{}] (u, v, w)",
                scale.map(|x| format!("{x:e}")).join(", ")
            )),
        }
    }
    for (k, v) in [
        ("t_end", num(s.t_end)),
        ("max_steps", value(s.max_steps as i64)),
        ("max_order", value(i64::from(s.max_order))),
        ("order", value(i64::from(s.order))),
        ("rho_inf", num(s.rho_inf)),
        ("initial_step", num(s.initial_step)),
        ("max_step", num(s.max_step)),
        ("stab_lim_det", value(s.stab_lim_det)),
    ] {
        t.insert(k, v);
    }
    if !derived.is_empty() {
        let note = format!(
            "# Derived from the case's scales when left out (as here):\n# {}\n",
            derived.join("\n# ")
        );
        if let Some(mut key) = t.key_mut("t_end") {
            key.leaf_decor_mut().set_prefix(note);
        }
    }
    t
}

/// A probe as the case file wrote it: as a number when its label is how TOML writes that
/// number (`0.5`, `1`), as a string of its label otherwise (`"0.50"`), so that the label
/// survives the round trip.
fn probe(p: &Probe) -> Value {
    match p.label.parse::<Value>() {
        Ok(v @ (Value::Float(_) | Value::Integer(_))) if v.to_string().trim() == p.label => v,
        _ => p.label.as_str().into(),
    }
}

fn output(o: &Output) -> Table {
    let probes: Array = o.probes.iter().map(probe).collect();
    table(vec![
        ("interval", num(o.interval)),
        ("probes", Item::Value(Value::Array(probes))),
        ("shape_interval", num(o.shape_interval)),
        ("statistics_from", num(o.statistics_from)),
    ])
}

fn seabed(b: &Seabed) -> Table {
    table(vec![
        ("depth", num(b.depth)),
        ("body_stiffness", num(b.body_stiffness)),
        ("cable_stiffness", num(b.cable_stiffness)),
        ("body_damping", num(b.body_damping)),
        ("cable_damping", num(b.cable_damping)),
        ("friction", num(b.friction)),
        ("friction_speed", num(b.friction_speed)),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Load every shipped case, write it resolved, load that: the same case (a recorded
    /// vessel motion named by its absolute path, the samples the same).
    #[test]
    fn every_shipped_case_round_trips() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
        let mut count = 0;
        for dir in std::fs::read_dir(&root).unwrap() {
            let dir = dir.unwrap().path();
            for file in std::fs::read_dir(&dir).unwrap() {
                let path = file.unwrap().path();
                if path.extension().is_none_or(|e| e != "toml") {
                    continue;
                }
                let case = super::super::load(&path, &[]).unwrap();
                let text = to_toml(&case, &dir);
                let mut again = super::super::parse(&text, &[])
                    .unwrap_or_else(|e| panic!("{}: {e}\n{text}", path.display()));
                // The method `auto` chose comes back as a method named by the case.
                let mut case = case;
                case.request = again.request;
                if let (Some(a), Some(b)) = (&case.vessel.record, &mut again.vessel.record) {
                    assert!(Path::new(&b.file).is_absolute(), "{}", b.file);
                    b.file = a.file.clone();
                }
                assert_eq!(again, case, "{}\n{text}", path.display());
                // Written again, the text is the same: nothing is lost or re-derived (but
                // the comment on a method `auto` chose).
                let note = AUTO_NOTE;
                assert_eq!(
                    to_toml(&again, &dir),
                    text.replace(note, ""),
                    "{}",
                    path.display()
                );
                count += 1;
            }
        }
        assert!(count >= 30, "{count} cases");
    }

    #[test]
    fn probes_keep_their_labels_and_json_uses_the_file_spellings() {
        let text = "[cable]\nlength = 500.0\nmass_per_length = 1.1\naxial_stiffness = 4e7\n\
                    [end]\ncondition = \"free\"\nweight = 981.0\n\
                    [motion]\nlaw = \"constant-speed\"\nv0 = 1.0\n\
                    [solver]\nt_end = 10.0\nmethod = \"rk45\"\n\
                    [output]\nprobes = [\"0.50\", 1, 1.0e0]\n";
        let case = super::super::parse(text, &[]).unwrap();
        let again = super::super::parse(&to_toml(&case, Path::new("")), &[]).unwrap();
        let labels: Vec<&str> = again
            .output
            .probes
            .iter()
            .map(|p| p.label.as_str())
            .collect();
        assert_eq!(labels, ["0.50", "1", "1.0e0"]);
        let v = to_json(&case, Path::new(""));
        assert_eq!(v["end"]["condition"], "free");
        // The weight is resolved to the mass it stands for.
        assert_eq!(v["end"]["mass"], 981.0 / 9.81);
        assert_eq!(v["motion"]["law"], "constant-speed");
        assert_eq!(v["solver"]["method"], "rk45");
        assert_eq!(v["model"]["dimension"], 2);
        assert_eq!(v["initial"]["u"], "zero");
    }
}
