//! `summary.csv`: one row per grid point of a sweep with seeds, built from `sweep.csv` alone (each
//! tension channel's MPM over the seeds, then the extremes of [`super::extremes`]).

use super::extremes::{self, ExtremesOptions, PivotCache, Seeds};
use super::table::{number, Table};
use crate::stats;

/// `summary.csv`: one row per grid point (`keys` columns as in `sweep.csv`), with `runs`
/// (the runs that finished), `duration_s` (the duration each maximum refers to: the
/// shortest of the point's runs) and for every tension channel `N@P.mpm`, the most
/// probable maximum over that duration by a Gumbel fit to the runs' `N@P.max`
/// ([`stats::mpm`]); empty where fewer than two runs finished; then the extremes at the
/// default [`ExtremesOptions`] ([`summary_with`]).
pub fn summary(keys: &[String], sweep: &Table) -> Table {
    summary_with(keys, sweep, &ExtremesOptions::default())
}

/// [`summary`] with the extremes' columns ([`extremes::columns`]) for `options`.
pub fn summary_with(keys: &[String], sweep: &Table, options: &ExtremesOptions) -> Table {
    let channels = tension_channels(sweep);
    let mut columns: Vec<String> = keys.to_vec();
    columns.extend(["runs", "duration_s"].map(String::from));
    columns.extend(channels.iter().map(|c| format!("{c}.mpm")));
    let extreme_columns = extremes::columns(&channels);
    columns.extend(extreme_columns.iter().cloned());
    let mut pivots = PivotCache::default();
    let rows = finished_points(keys, sweep)
        .into_iter()
        .map(|(values, seeds)| {
            let mut cells = values;
            cells.push(seeds.rows.len().to_string());
            let duration = seeds.duration.is_finite().then_some(seeds.duration);
            cells.push(duration.map(number).unwrap_or_default());
            for c in &channels {
                let maxima = seeds.values(&format!("{c}.max"));
                cells.push(stats::mpm(&maxima).map(number).unwrap_or_default());
            }
            if duration.is_some() {
                cells.extend(seeds.cells(&channels, options, &mut pivots));
            } else {
                cells.extend(std::iter::repeat_n(String::new(), extreme_columns.len()));
            }
            cells
        })
        .collect();
    Table { columns, rows }
}

/// The tension channels (`N@P`) of a sweep table, in column order.
pub(crate) fn tension_channels(sweep: &Table) -> Vec<String> {
    sweep
        .columns
        .iter()
        .filter_map(|c| c.strip_suffix(".max"))
        .filter(|c| c.starts_with("N@"))
        .map(String::from)
        .collect()
}

/// The grid points of a sweep table in order of first appearance: the values of `keys`
/// and the point's finished runs (`status = ok`), whose duration is the shortest of
/// theirs (infinite when none gives one).
pub(crate) fn finished_points<'a>(
    keys: &[String],
    sweep: &'a Table,
) -> Vec<(Vec<String>, Seeds<'a>)> {
    let col = |name: &str| sweep.columns.iter().position(|c| c == name);
    let status = col("status");
    let key_cols: Vec<Option<usize>> = keys.iter().map(|k| col(k)).collect();
    let mut points: Vec<(Vec<String>, Seeds<'a>)> = Vec::new();
    for r in &sweep.rows {
        let values: Vec<String> = key_cols
            .iter()
            .map(|i| i.map(|i| r[i].clone()).unwrap_or_default())
            .collect();
        let i = match points.iter().position(|(v, _)| *v == values) {
            Some(i) => i,
            None => {
                let seeds = Seeds {
                    columns: &sweep.columns,
                    rows: Vec::new(),
                    duration: f64::INFINITY,
                };
                points.push((values, seeds));
                points.len() - 1
            }
        };
        if status.is_some_and(|s| r[s] == "ok") {
            points[i].1.rows.push(r);
        }
    }
    for (_, seeds) in &mut points {
        seeds.duration = seeds
            .values("duration_s")
            .into_iter()
            .fold(f64::INFINITY, f64::min);
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::table::row;

    #[test]
    fn the_summary_fits_the_maxima_of_the_finished_seeds_of_each_point() {
        let keys = vec!["cable.length".to_string()];
        let mut rows = Vec::new();
        let maxima = [10.0, 12.0, 11.0, 15.0];
        for (i, m) in maxima.iter().enumerate() {
            rows.push(row(&[
                ("run", &(i + 1).to_string()),
                ("cable.length", if i < 3 { "500" } else { "900" }),
                ("status", "ok"),
                ("duration_s", "600"),
                ("N@0.max", &number(*m)),
            ]));
        }
        rows.push(row(&[
            ("run", "5"),
            ("cable.length", "900"),
            ("status", "failed"),
            ("N@0.max", "1e9"),
        ]));
        let t = Table::from_rows(&keys, true, &rows);
        let s = summary(&keys, &t);
        assert_eq!(
            s.columns[..4],
            ["cable.length", "runs", "duration_s", "N@0.mpm"]
        );
        let mpm = stats::mpm(&maxima[..3]).unwrap();
        assert_eq!(s.rows[0][..4], ["500", "3", "600", &number(mpm)]);
        // Over the simulated duration the extremes' MPM is the same fit's mode.
        let i = s.columns.iter().position(|c| c == "N@0.max_mpm").unwrap();
        assert_eq!(s.rows[0][i], number(mpm));
        // One finished run: no fit (the failed run's maximum is not used).
        assert_eq!(s.rows[1][..4], ["900", "1", "600", ""]);
        assert_eq!(s.rows[1][i], "");
    }
}
