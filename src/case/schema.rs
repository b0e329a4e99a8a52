//! The set of valid case-file keys, and the refusal of every other key with the nearest
//! valid name suggested (docs/case-keys.md).

use super::error::CaseError;
use toml_edit::TableLike;

/// One valid key and, if it can be a table, its valid sub-keys.
pub(crate) struct Key {
    pub name: &'static str,
    pub children: &'static [Key],
}

const fn leaf(name: &'static str) -> Key {
    Key {
        name,
        children: &[],
    }
}

const fn table(name: &'static str, children: &'static [Key]) -> Key {
    Key { name, children }
}

const SHAPE: &[Key] = &[leaf("shape"), leaf("amplitude")];

/// Every key a case file may contain.
pub(crate) const ROOT: &[Key] = &[
    leaf("title"),
    table(
        "cable",
        &[
            leaf("length"),
            leaf("unstretched_length"),
            leaf("mass_per_length"),
            leaf("axial_stiffness"),
            leaf("diameter"),
            leaf("axial_damping"),
            leaf("axial_damping_ratio"),
            leaf("segment_damping_ratio"),
            leaf("compression"),
        ],
    ),
    table(
        "end",
        &[
            leaf("condition"),
            leaf("mass"),
            leaf("weight"),
            leaf("volume"),
            leaf("added_mass"),
            table("drag", &[leaf("area"), leaf("coefficient")]),
            leaf("anchor"),
        ],
    ),
    table("tension", &[leaf("model"), leaf("gravity"), leaf("value")]),
    table(
        "motion",
        &[
            leaf("law"),
            leaf("v0"),
            leaf("v1"),
            leaf("omega"),
            leaf("omega_ratio"),
            leaf("min_length"),
            leaf("max_accel"),
            leaf("max_jerk"),
            leaf("target_length"),
            leaf("file"),
            leaf("tension"),
            leaf("inertia"),
            leaf("drum_radius"),
            leaf("max_speed"),
            leaf("deadband"),
            leaf("max_length"),
            leaf("gains"),
            // `[[motion.stage]]`: an array of tables, whose keys case/stages.rs checks
            // stage by stage (each law has its own).
            leaf("stage"),
            table(
                "compensation",
                &[
                    leaf("efficiency"),
                    leaf("lag"),
                    leaf("max_speed"),
                    leaf("max_accel"),
                ],
            ),
        ],
    ),
    table(
        "model",
        &[
            leaf("dimension"),
            leaf("strain"),
            leaf("elements"),
            leaf("max_element_length"),
            leaf("min_element_length"),
            leaf("end_element_length"),
        ],
    ),
    table(
        "initial",
        &[
            leaf("rate"),
            table("u", SHAPE),
            table("v", SHAPE),
            table("w", SHAPE),
        ],
    ),
    table(
        "fluid",
        &[
            leaf("density"),
            leaf("viscosity"),
            table("current", &[leaf("depths"), leaf("velocities")]),
            table(
                "coefficients",
                &[
                    leaf("normal"),
                    leaf("tangential"),
                    leaf("added_mass"),
                    leaf("axial_added_mass"),
                ],
            ),
            leaf("buoyancy"),
            leaf("surface"),
        ],
    ),
    table(
        "vessel",
        &[
            leaf("x"),
            leaf("y"),
            leaf("z"),
            leaf("file"),
            leaf("rao"),
            leaf("sheave"),
            leaf("heading"),
            leaf("ramp"),
            table(
                "compensator",
                &[
                    leaf("stroke"),
                    leaf("gas_volume"),
                    leaf("precharge"),
                    leaf("polytropic"),
                    leaf("piston_area"),
                    leaf("mass"),
                    leaf("damping"),
                    leaf("friction"),
                ],
            ),
        ],
    ),
    table(
        "sea",
        &[
            leaf("spectrum"),
            leaf("gamma"),
            leaf("hs"),
            leaf("tp"),
            leaf("heading"),
            leaf("seed"),
            leaf("components"),
            leaf("min_period"),
            leaf("max_period"),
            leaf("waves"),
        ],
    ),
    table(
        "seabed",
        &[
            leaf("depth"),
            leaf("body_stiffness"),
            leaf("cable_stiffness"),
            leaf("body_damping"),
            leaf("cable_damping"),
            leaf("friction"),
            leaf("friction_speed"),
        ],
    ),
    table(
        "solver",
        &[
            leaf("method"),
            leaf("rtol"),
            leaf("atol"),
            leaf("atol_q"),
            leaf("atol_p"),
            leaf("t_end"),
            leaf("max_steps"),
            leaf("max_order"),
            leaf("order"),
            leaf("rho_inf"),
            leaf("initial_step"),
            leaf("max_step"),
            leaf("stab_lim_det"),
        ],
    ),
    table(
        "output",
        &[
            leaf("interval"),
            leaf("probes"),
            leaf("shape_interval"),
            leaf("statistics_from"),
        ],
    ),
];

fn join(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_string()
    } else {
        format!("{prefix}.{name}")
    }
}

/// Refuse the first key of `table` (recursively) that the schema does not know. The schema
/// knows names only: types, ranges and combinations are checked while the case is built
/// (`build`). A key whose entry has children may be a table (walked here) or, for the keys
/// that also take a plain value (`fluid.current`, `fluid.coefficients`, the initial
/// shapes), something else, which `build` then type-checks.
pub(crate) fn check_keys(table: &dyn TableLike) -> Result<(), CaseError> {
    check_level(table, ROOT, "")
}

fn check_level(table: &dyn TableLike, valid: &[Key], prefix: &str) -> Result<(), CaseError> {
    for (name, item) in table.iter() {
        let path = join(prefix, name);
        let Some(key) = valid.iter().find(|k| k.name == name) else {
            return Err(unknown(&path, name, valid));
        };
        if key.children.is_empty() {
            continue;
        }
        if let Some(sub) = item.as_table_like() {
            check_level(sub, key.children, &path)?;
        }
    }
    Ok(())
}

/// Check a dotted override path (`--set a.b.c=...`) against the schema.
pub(crate) fn check_path(segments: &[&str]) -> Result<(), CaseError> {
    let mut valid = ROOT;
    let mut prefix = String::new();
    for seg in segments {
        let path = join(&prefix, seg);
        if valid.is_empty() {
            return Err(CaseError::new(
                &path,
                format!("unknown key: `{prefix}` is a value, it has no sub-keys"),
            ));
        }
        let Some(key) = valid.iter().find(|k| k.name == *seg) else {
            return Err(unknown(&path, seg, valid));
        };
        valid = key.children;
        prefix = path;
    }
    Ok(())
}

/// The refusal of an unknown key `name` (at `path`) among `siblings`.
fn unknown(path: &str, name: &str, siblings: &[Key]) -> CaseError {
    let parent = path.strip_suffix(name).unwrap_or("").trim_end_matches('.');
    let hint = suggestion(parent, name, siblings);
    CaseError::new(path, format!("unknown key{hint}"))
}

/// "; did you mean `x`?" or a list of the valid names.
fn suggestion(parent: &str, name: &str, siblings: &[Key]) -> String {
    // 1. A sibling that is a near miss (typo, case, `-` for `_`).
    let wanted = normalise(name);
    let nearest = siblings
        .iter()
        .map(|k| (strsim::levenshtein(&wanted, &normalise(k.name)), k.name))
        .min();
    if let Some((d, best)) = nearest {
        if d <= tolerance(name) {
            return format!("; did you mean `{}`?", join(parent, best));
        }
    }
    // 2. The same name in another section (`cable.weight` -> `end.weight`).
    let mut everywhere = Vec::new();
    collect(ROOT, "", &mut everywhere);
    if let Some((path, _)) = everywhere
        .iter()
        .find(|(_, leaf)| normalise(leaf) == wanted)
    {
        return format!("; did you mean `{path}`?");
    }
    // 3. A near miss anywhere.
    let nearest = everywhere
        .iter()
        .map(|(path, leaf)| (strsim::levenshtein(&wanted, &normalise(leaf)), path))
        .min();
    if let Some((d, path)) = nearest {
        if d <= tolerance(name) {
            return format!("; did you mean `{path}`?");
        }
    }
    let names: Vec<&str> = siblings.iter().map(|k| k.name).collect();
    let place = if parent.is_empty() {
        "at the top level".to_string()
    } else {
        format!("in `{parent}`")
    };
    format!("; valid keys {place}: {}", names.join(", "))
}

fn collect(keys: &[Key], prefix: &str, out: &mut Vec<(String, &'static str)>) {
    for k in keys {
        let path = join(prefix, k.name);
        collect(k.children, &path, out);
        out.push((path, k.name));
    }
}

/// Edits accepted as a typo: about one in three characters, at least one.
fn tolerance(name: &str) -> usize {
    (name.chars().count() / 3).max(1)
}

fn normalise(name: &str) -> String {
    name.to_lowercase().replace('-', "_")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typo_suggests_the_sibling() {
        let e = unknown("cable.axial_stifness", "axial_stifness", ROOT[1].children);
        assert!(
            e.reason.contains("did you mean `cable.axial_stiffness`?"),
            "{e}"
        );
    }

    #[test]
    fn misplaced_key_suggests_its_section() {
        let e = unknown("cable.weight", "weight", ROOT[1].children);
        assert!(e.reason.contains("`end.weight`"), "{e}");
    }

    #[test]
    fn nonsense_lists_the_valid_names() {
        let e = unknown("cable.zzzzzzzz", "zzzzzzzz", ROOT[1].children);
        assert!(e.reason.contains("length, mass_per_length"), "{e}");
    }
}
