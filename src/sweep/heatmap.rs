//! `drumline sweep --plot KEY1 KEY2 STAT`: the operability chart, STAT over two swept keys from
//! `summary.csv` or `sweep.csv`, a cell's largest value where rows share it (docs/sweeps.md).

use super::table::{CHANNEL_STATS, OFFSET_MAX, RUN_STATISTICS};
use super::{Table, SUMMARY_CSV, SWEEP_CSV};
use crate::exit::Failure;
use crate::plot::{render_heatmap, Heatmap};
use std::path::{Path, PathBuf};

/// Refuse a chart that cannot be drawn, before any run: the same key twice (a
/// diagonal, not a chart); with the sweep's `keys` and whether it has seeds: a key not
/// swept, or a statistic the sweep does not tabulate (a column of `sweep.csv`: `steps`,
/// `wall_seconds`, `duration_s`, `tension_statistics.*`, `N@P.max`, `.min`, `.mean`,
/// `.std`, `offset.max`; with seeds also those of `summary.csv`, `N@P.mpm`).
pub(crate) fn check(
    k1: &str,
    k2: &str,
    stat: &str,
    sweep: Option<(&[String], bool)>,
) -> Result<(), Failure> {
    if k1 == k2 {
        return Err(Failure::bad_input(format!(
            "--plot {k1} {k2} {stat}: the same key twice; give two different swept keys"
        )));
    }
    let Some((keys, seeds)) = sweep else {
        return Ok(());
    };
    for k in [k1, k2] {
        let swept = keys.iter().any(|s| s == k) || seeds && k == "seed";
        if !swept {
            return Err(Failure::bad_input(format!(
                "--plot: `{k}` is not a swept key (the keys: {})",
                keys.join(", ")
            )));
        }
    }
    let in_sweep_csv = ["steps", "wall_seconds", "duration_s", OFFSET_MAX].contains(&stat)
        || stat.starts_with(&format!("{RUN_STATISTICS}."))
        || stat
            .rsplit_once('.')
            .is_some_and(|(c, s)| c.starts_with("N@") && CHANNEL_STATS.contains(&s));
    if in_sweep_csv || seeds {
        return Ok(());
    }
    let hint = match stat.strip_suffix(".mpm") {
        Some(channel) => format!(
            "`{stat}` is a column of {SUMMARY_CSV}, which only a sweep with --seeds K writes              (the most probable maximum over the seeds); without seeds plot `{channel}.max`"
        ),
        None => format!(
            "`{stat}` is not a column of {SWEEP_CSV} (steps, wall_seconds, duration_s,              {RUN_STATISTICS}.*, N@P.{}, {OFFSET_MAX})",
            CHANNEL_STATS.join("/")
        ),
    };
    Err(Failure::bad_input(format!("--plot: {hint}")))
}

/// Draw `DIR/operability-KEY1-KEY2-STAT.svg` and `.png`; returns both paths.
pub(crate) fn draw(
    dir: &Path,
    k1: &str,
    k2: &str,
    stat: &str,
) -> Result<(PathBuf, PathBuf), Failure> {
    check(k1, k2, stat, None)?;
    let (table, source) = [SUMMARY_CSV, SWEEP_CSV]
        .iter()
        .filter_map(|name| Some((Table::read(&dir.join(name)).ok()?, *name)))
        .find(|(t, _)| t.column(stat).is_some())
        .ok_or_else(|| {
            let known = Table::read(&dir.join(SWEEP_CSV))
                .map(|t| t.columns.join(", "))
                .unwrap_or_else(|e| e.to_string());
            Failure::bad_input(format!(
                "--plot: no column `{stat}` in {} ({SUMMARY_CSV} or {SWEEP_CSV}); the \
                 columns of {SWEEP_CSV}: {known}",
                dir.display()
            ))
        })?;
    let heatmap = heatmap(&table, k1, k2, stat, source)?;
    let svg = render_heatmap(&heatmap);
    let name: String = format!("operability-{k1}-{k2}-{stat}")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-@".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    let (svg_path, png_path) = (
        dir.join(format!("{name}.svg")),
        dir.join(format!("{name}.png")),
    );
    let io = |p: &Path| {
        let shown = p.display().to_string();
        move |e: std::io::Error| Failure::failed(format!("{shown}: {e}"))
    };
    std::fs::write(&svg_path, &svg).map_err(io(&svg_path))?;
    let png = crate::plot::raster::Rasteriser::shared()
        .png(&svg, 1000)
        .map_err(|e| Failure::failed(format!("{}: {e}", png_path.display())))?;
    std::fs::write(&png_path, png).map_err(io(&png_path))?;
    Ok((svg_path, png_path))
}

/// The cells of `stat` over `(k1, k2)`: the largest value of the rows in each cell.
pub(crate) fn heatmap(
    table: &Table,
    k1: &str,
    k2: &str,
    stat: &str,
    source: &str,
) -> Result<Heatmap, Failure> {
    let col = |k: &str| {
        table
            .column(k)
            .ok_or_else(|| Failure::bad_input(format!("--plot: `{k}` is not a column of {source}")))
    };
    let (xs, ys, vs) = (col(k1)?, col(k2)?, col(stat)?);
    let x = axis(&xs);
    let y = axis(&ys);
    let mut cells = vec![vec![None::<f64>; x.len()]; y.len()];
    let mut shared = false;
    for ((xv, yv), v) in xs.iter().zip(&ys).zip(&vs) {
        let (Some(i), Some(j)) = (
            x.iter().position(|a| a == xv),
            y.iter().position(|a| a == yv),
        ) else {
            continue;
        };
        let Ok(v) = v.parse::<f64>() else { continue };
        let cell = &mut cells[j][i];
        shared |= cell.is_some();
        *cell = Some(cell.map_or(v, |c: f64| c.max(v)));
    }
    // The second title line: the duration the statistic refers to (an MPM grows with it),
    // and how a cell of several runs is read.
    let mut notes = Vec::new();
    if let Some(d) = durations(table) {
        notes.push(if stat.ends_with(".mpm") {
            format!("most probable maximum over {d} s (Gumbel fit to the seeds' maxima)")
        } else {
            format!("over {d} s of each run")
        });
    }
    if shared {
        notes.push("largest of the runs in each cell".into());
    }
    let mut title = format!("{stat} over {k1} and {k2}");
    if !notes.is_empty() {
        title = format!("{title}\n{}", notes.join("; "));
    }
    let labelled = |k: &str| match crate::case::unit_of_key(k) {
        Some(unit) => format!("{k} [{unit}]"),
        None => k.to_string(),
    };
    Ok(Heatmap {
        title,
        x: (labelled(k1), x),
        y: (labelled(k2), y),
        cells,
        legend: match unit_of_statistic(stat) {
            "" => stat.to_string(),
            unit => format!("{stat} [{unit}]"),
        },
    })
}

/// The SI unit of a column of the sweep's tables: a channel's statistic (`N@0.max`: N,
/// `offset.max`: m), a time (`duration_s`, `wall_seconds`), or a run's tension statistic
/// by its name's suffix (`drum_max_N`: N, `max_t`, `slack_seconds`: s); "" for counts and
/// ratios (`steps`, `slack_events`, `max_xi`).
fn unit_of_statistic(stat: &str) -> &'static str {
    if let Some(field) = stat.strip_prefix(RUN_STATISTICS) {
        return match field.rsplit('_').next() {
            Some("N") => "N",
            Some("t" | "seconds") => "s",
            _ => "",
        };
    }
    match stat {
        "duration_s" | "wall_seconds" => "s",
        OFFSET_MAX => "m",
        "steps" => "",
        _ => crate::plot::unit_of(stat.split('.').next().unwrap_or(stat)),
    }
}

/// The `duration_s` of the table's rows: `600` when all agree, `590 to 600` otherwise.
fn durations(table: &Table) -> Option<String> {
    let d: Vec<f64> = table
        .column("duration_s")?
        .iter()
        .filter_map(|c| c.parse().ok())
        .collect();
    let lo = d.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    match (lo.is_finite(), lo == hi) {
        (false, _) => None,
        (true, true) => Some(super::table::number(lo)),
        (true, false) => Some(format!(
            "{} to {}",
            super::table::number(lo),
            super::table::number(hi)
        )),
    }
}

/// The distinct values of a key, in numeric order when they are all numbers, else in
/// order of appearance.
fn axis(values: &[&str]) -> Vec<String> {
    let mut distinct: Vec<String> = Vec::new();
    for v in values {
        if !distinct.iter().any(|d| d == v) {
            distinct.push(v.to_string());
        }
    }
    let numbers: Option<Vec<f64>> = distinct.iter().map(|v| v.parse().ok()).collect();
    if let Some(n) = numbers {
        let mut pairs: Vec<(f64, String)> = n.into_iter().zip(distinct).collect();
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        return pairs.into_iter().map(|(_, v)| v).collect();
    }
    distinct
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_hold_the_largest_value_and_numeric_keys_are_sorted() {
        let t = Table::parse_csv(
            "run,a,b,seed,N@0.max\n1,10,x,1,5\n2,10,x,2,7\n3,2,x,1,3\n4,2,y,1,4\n",
        )
        .unwrap();
        let h = heatmap(&t, "a", "b", "N@0.max", "sweep.csv").unwrap();
        assert_eq!(h.x.1, ["2", "10"]);
        assert_eq!(h.y.1, ["x", "y"]);
        assert_eq!(
            h.cells,
            vec![vec![Some(3.0), Some(7.0)], vec![Some(4.0), None]]
        );
        assert!(h.title.contains("largest"));
        let svg = render_heatmap(&h);
        crate::plot::tests::elements(&svg).unwrap();
        assert!(
            svg.contains(">7.000<") && svg.contains("N@0.max [N]"),
            "{svg}"
        );
        let e = heatmap(&t, "a", "c", "N@0.max", "sweep.csv").unwrap_err();
        assert!(e.message.contains("`c`"), "{e}");
        // Swept keys with their units (docs/case-keys.md); the duration on the title.
        let t = Table::parse_csv(
            "cable.length,end.mass,duration_s,N@0.mpm\n500,1,600,5\n900,1,600,7\n",
        )
        .unwrap();
        let h = heatmap(&t, "cable.length", "end.mass", "N@0.mpm", "summary.csv").unwrap();
        assert_eq!(
            (h.x.0.as_str(), h.y.0.as_str()),
            ("cable.length [m]", "end.mass [kg]")
        );
        assert!(h.title.contains("over 600 s"), "{}", h.title);
        assert_eq!(h.legend, "N@0.mpm [N]");
        for (stat, unit) in [
            ("tension_statistics.drum_max_N", "N"),
            ("tension_statistics.slack_seconds", "s"),
            ("tension_statistics.slack_events", ""),
            ("offset.max", "m"),
            ("steps", ""),
        ] {
            assert_eq!(unit_of_statistic(stat), unit, "{stat}");
        }
    }

    #[test]
    fn a_chart_the_sweep_cannot_give_is_refused_before_any_run() {
        let keys = ["a".to_string(), "b".to_string()];
        let e = check("a", "a", "N@0.max", Some((&keys, false))).unwrap_err();
        assert!(e.message.contains("the same key twice"), "{e}");
        assert!(check("a", "a", "N@0.max", None).is_err());
        let e = check("a", "b", "N@0.mpm", Some((&keys, false))).unwrap_err();
        assert!(
            e.message.contains("--seeds") && e.message.contains("`N@0.max`"),
            "{e}"
        );
        assert!(check("a", "b", "N@0.mpm", Some((&keys, true))).is_ok());
        assert!(check("a", "c", "N@0.max", Some((&keys, false))).is_err());
        for stat in [
            "N@0.max",
            "N@1.0.std",
            "offset.max",
            "steps",
            "tension_statistics.x",
        ] {
            assert!(
                check("b", "a", stat, Some((&keys, false))).is_ok(),
                "{stat}"
            );
        }
    }

    /// The operability chart's title (16 px) is never cut off: the figure is at least as
    /// wide as the title at 0.6 em a character plus its 20 px margins, however few cells.
    #[test]
    fn a_long_title_widens_the_chart_instead_of_being_cut_off() {
        let t = Table::parse_csv(
            "cable.length,end.mass,duration_s,N@0.max\n500,1,600,5\n900,1,600,7\n",
        )
        .unwrap();
        let mut h = heatmap(&t, "cable.length", "end.mass", "N@0.max", "sweep.csv").unwrap();
        h.title = "N@0.max over cable.length and end.mass, the largest of every seed and \
                   stage of a long sweep"
            .into();
        let svg = render_heatmap(&h);
        let at = svg.find(" width=\"").unwrap() + 8;
        let width: f64 = svg[at..].split('"').next().unwrap().parse().unwrap();
        let needed = 40.0 + 0.6 * 16.0 * h.title.chars().count() as f64;
        assert!(width >= needed, "{width} < {needed}");
    }
}
