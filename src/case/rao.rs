//! `vessel.rao`: the vessel's displacement RAOs, a CSV file relative to the case file
//! (docs/sea-and-winch.md for the columns and conventions; docs/case-keys.md, `[sea]`).

use super::csv::CsvTable;
use super::error::CaseError;
use super::ranges::short;
use crate::model::rao::{Complex64, RaoTable, MOTIONS};
use std::path::Path;

/// The accepted columns: `period`, `heading`, then `<motion>_amp`, `<motion>_phase`.
fn names() -> Vec<String> {
    let mut n = vec!["period".to_string(), "heading".to_string()];
    for m in MOTIONS {
        n.push(format!("{m}_amp"));
        n.push(format!("{m}_phase"));
    }
    n
}

/// Read the RAO table `file` (relative to `base`); every refusal names `key`.
pub(crate) fn read(key: &str, file: &str, base: &Path) -> Result<RaoTable, CaseError> {
    let owned = names();
    let names: Vec<&str> = owned.iter().map(String::as_str).collect();
    let csv = super::csv::read(
        key,
        file,
        base,
        &names,
        "period, heading and <motion>_amp, <motion>_phase for surge, sway, heave, roll, pitch, yaw",
    )?;
    let Some(cp) = csv.column(0) else {
        return Err(csv.refuse(key, csv.header_line, "the header has no `period` column"));
    };
    let ch = csv.column(1);
    // Per motion, the columns of its amplitude and phase (both or neither).
    let mut motions: [Option<(usize, usize)>; 6] = [None; 6];
    for (m, name) in MOTIONS.iter().enumerate() {
        match (csv.column(2 + 2 * m), csv.column(3 + 2 * m)) {
            (Some(a), Some(p)) => motions[m] = Some((a, p)),
            (None, None) => {}
            (Some(_), None) | (None, Some(_)) => {
                return Err(csv.refuse(
                    key,
                    csv.header_line,
                    format!(
                        "missing column: give both `{name}_amp` and `{name}_phase`, or neither"
                    ),
                ))
            }
        }
    }
    let mut table = RaoTable {
        periods: Vec::new(),
        headings: Vec::new(),
        values: Vec::new(),
    };
    let mut block: Vec<f64> = Vec::new();
    let mut last_line = csv.header_line;
    for (line, row) in &csv.rows {
        let (line, period) = (*line, row[cp]);
        let heading = ch.map_or(0.0, |c| row[c]);
        if period <= 0.0 {
            return Err(csv.refuse(
                key,
                line,
                format!("period = {} s must be > 0", short(period)),
            ));
        }
        let new_heading = table.headings.last() != Some(&heading);
        if new_heading {
            if let Some(&previous) = table.headings.last() {
                if heading < previous {
                    return Err(csv.refuse(
                        key,
                        line,
                        format!(
                            "heading {} deg after heading {} deg: give the rows heading by \
                             heading, headings increasing",
                            short(heading),
                            short(previous)
                        ),
                    ));
                }
                close_block(&csv, key, line, &mut table, &block, previous)?;
            }
            table.headings.push(heading);
            table.values.push(Vec::new());
            block.clear();
        } else if let Some(&previous) = block.last() {
            if period <= previous {
                return Err(csv.refuse(
                    key,
                    line,
                    format!(
                        "period {} s does not follow period {} s of line {last_line}: the \
                         periods must increase strictly (sort the file, drop repeated periods)",
                        short(period),
                        short(previous)
                    ),
                ));
            }
        }
        block.push(period);
        let mut rao = [Complex64::new(0.0, 0.0); 6];
        for (m, cols) in motions.iter().enumerate() {
            let Some((ca, cph)) = *cols else { continue };
            let (amp, phase) = (row[ca], row[cph]);
            if amp < 0.0 {
                return Err(csv.refuse(
                    key,
                    line,
                    format!("{}_amp = {} is negative", MOTIONS[m], short(amp)),
                ));
            }
            // Rotations in deg/m become rad/m; a lag phi is the factor e^(-i phi).
            let amp = if m >= 3 { amp.to_radians() } else { amp };
            rao[m] = Complex64::from_polar(amp, -phase.to_radians());
        }
        table.values.last_mut().expect("a heading block").push(rao);
        last_line = line;
    }
    let end = csv.rows.last().map_or(csv.header_line, |r| r.0) + 1;
    if let Some(&h) = table.headings.last() {
        close_block(&csv, key, end, &mut table, &block, h)?;
    }
    if table.periods.len() < 2 {
        return Err(CaseError::new(
            key,
            format!(
                "{} has {} period(s): at least two are needed to interpolate",
                csv.shown,
                table.periods.len()
            ),
        ));
    }
    Ok(table)
}

/// The heading block just ended (before `line`): the first block sets the periods, every
/// other must have the same.
fn close_block(
    csv: &CsvTable,
    key: &str,
    line: usize,
    table: &mut RaoTable,
    block: &[f64],
    heading: f64,
) -> Result<(), CaseError> {
    if table.periods.is_empty() {
        table.periods = block.to_vec();
        return Ok(());
    }
    if block != table.periods.as_slice() {
        return Err(csv.refuse(
            key,
            line,
            format!(
                "heading {} deg ends with {} periods that are not those of heading {} deg \
                 ({} periods): every heading needs the same periods",
                short(heading),
                block.len(),
                short(table.headings[0]),
                table.periods.len()
            ),
        ));
    }
    Ok(())
}
