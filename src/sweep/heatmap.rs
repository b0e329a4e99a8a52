//! `drumline sweep --plot KEY1 KEY2 STAT`: an operability chart, the statistic STAT over
//! two swept keys, drawn from `summary.csv` (when STAT is one of its columns, e.g.
//! `N@0.mpm`) or `sweep.csv`. Where several rows fall in one cell (other keys or seeds
//! vary), the cell shows their largest value, the one that decides operability; the
//! title says so.

use super::{Table, SUMMARY_CSV, SWEEP_CSV};
use crate::exit::Failure;
use crate::plot::{render_heatmap, Heatmap};
use std::path::{Path, PathBuf};

/// Draw `DIR/operability-KEY1-KEY2-STAT.svg` and `.png`; returns both paths.
pub fn draw(dir: &Path, k1: &str, k2: &str, stat: &str) -> Result<(PathBuf, PathBuf), Failure> {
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
pub fn heatmap(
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
    let title = if shared {
        format!("{stat} over {k1} and {k2} (largest of the runs in each cell)")
    } else {
        format!("{stat} over {k1} and {k2}")
    };
    Ok(Heatmap {
        title,
        x: (k1.into(), x),
        y: (k2.into(), y),
        cells,
        legend: format!(
            "{stat} [{}]",
            crate::plot::unit_of(stat.split('.').next().unwrap_or(stat))
        ),
    })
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
    }
}
